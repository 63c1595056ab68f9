//! On-line feasibility: the control tick and its parts, timed with criterion.
//!
//! `cargo bench -p tripod --bench tick` (release). One group per question:
//!
//! - `leg`: one leg's FK, IK (both branches) and torque decomposition;
//! - `trajectory`: one LSPB sample;
//! - `gait`: one whole-robot gait sample (three legs' joint states at a time t);
//! - `tick`: one whole-robot tick (gait sample, IK, torques with foot
//!   reactions for three legs), `fixed-feet` mode, `min-norm` and `min-torque`;
//! - `cycle`: one whole 6 s cycle at 1 kHz (6001 ticks) into a preallocated buffer;
//! - `closed-form vs rnea`: the same leg's torques by the closed form and by
//!   the generic recursive Newton-Euler pass;
//! - `floor`: the transcendental calls one tick cannot avoid, timed alone;
//! - `tick + contact`: the tick of the cups config
//!   (`configs/hazra-hui-cups.toml`) followed by its contact problem
//!   (`tripod_config::Stability::problem`) and the contact solve under
//!   `min-norm`, cold and warm (one `tripod_contact::Solver` across
//!   consecutive 1 kHz ticks, as a controller keeps it), the same with the
//!   safety factor (`max-margin`) as well, cold and warm (what `tripod
//!   simulate` does at every sample), and the warm `min-torque` solve with
//!   the legs' data from the tick (`tripod::contact_solve`).
//!
//! Inputs are seeded: a fixed list of times spread over the cycle, visited in
//! turn, so that every branch of the gait is exercised.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tripod_config::{RobotConfig, paper_robot};
use tripod_dynamics::{
    BaseMotion, JointState, LegDynamics, ReactionRule, RneaChain, RneaData, RneaEnv, TipLoad,
    TorqueModel, TorqueParts, rnea,
};
use tripod_geometry::{Real, Vec2, Vec3};
use tripod_sim::{Controller, Tick, TickData, run, tick};

/// 64 times spread over the cycle by a fixed low-discrepancy sequence.
fn times(duration: Real) -> Vec<Real> {
    (0..64)
        .map(|k| ((k as Real * 0.618_033_988_749_895) % 1.0) * duration)
        .collect()
}

fn controller(cfg: &RobotConfig, reactions: ReactionRule) -> Controller {
    let mut d = cfg.dynamics.clone();
    d.reactions = reactions;
    Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &d, 1).expect("paper robot")
}

/// Joint states of leg 1 over the cycle, from the gait.
fn leg1_states(ctrl: &Controller) -> Vec<JointState> {
    let mut data = TickData::new();
    let mut out = Tick::default();
    times(6.0)
        .into_iter()
        .map(|t| {
            tick(ctrl, &mut data, t, &mut out).unwrap();
            let s = out.gait.legs[0];
            JointState {
                q: s.pose.q,
                qd: s.qd,
                qdd: s.qdd,
            }
        })
        .collect()
}

/// The next of `xs`, in turn: `k` steps on, wrapping.
fn next<'a, T>(xs: &'a [T], k: &mut usize) -> &'a T {
    *k = (*k + 1) % xs.len();
    &xs[*k]
}

/// The tick at the next of the seeded times `ts`, in turn, into `out`.
fn tick_next(ctrl: &Controller, data: &mut TickData, ts: &[Real], k: &mut usize, out: &mut Tick) {
    tick(ctrl, data, black_box(*next(ts, k)), out).unwrap();
}

/// The next of the cycle's `n` consecutive 1 kHz ticks, wrapping, into
/// `out`: what a controller runs.
fn tick_1khz(ctrl: &Controller, data: &mut TickData, j: &mut usize, n: usize, out: &mut Tick) {
    *j = (*j + 1) % n;
    tick(ctrl, data, black_box(ctrl.tick_time(*j, 1000.0)), out).unwrap();
}

/// The closed-form torques of leg 1 at `s`, with `tip` the foot force.
fn leg_torques(dynamics: &LegDynamics, s: &JointState, g: Vec2, tip: Vec2) -> TorqueParts {
    dynamics.torques(TorqueModel::RigidBody, black_box(s), Vec2::zeros(), g, tip)
}

fn bench_leg(c: &mut Criterion) {
    let cfg = paper_robot();
    let ctrl = controller(&cfg, ReactionRule::MinNorm);
    let leg = &cfg.robot.legs()[0];
    let states = leg1_states(&ctrl);
    let feet: Vec<Vec2> = states.iter().map(|s| leg.foot(s.q)).collect();
    let dynamics = &ctrl.dynamics().legs()[0];
    let g = cfg.dynamics.gravity;
    let mut grp = c.benchmark_group("leg");
    let mut k = 0;
    grp.bench_function("fk", |b| {
        b.iter(|| black_box(leg.foot(black_box(next(&states, &mut k).q))))
    });
    grp.bench_function("ik both branches", |b| {
        b.iter(|| black_box(leg.ik(black_box(*next(&feet, &mut k))).unwrap()))
    });
    grp.bench_function("torque decomposition", |b| {
        b.iter(|| {
            let s = next(&states, &mut k);
            black_box(leg_torques(dynamics, s, g, Vec2::new(0.1, 0.3)))
        })
    });
    grp.finish();
}

fn bench_trajectory_and_gait(c: &mut Criterion) {
    let cfg = paper_robot();
    let ts = times(6.0);
    let lspb = tripod_trajectory::Lspb::new(0.1, 1.2, 2.0, cfg.gait.blend_k).unwrap();
    let mut grp = c.benchmark_group("trajectory");
    let mut k = 0;
    grp.bench_function("lspb sample", |b| {
        b.iter(|| black_box(lspb.sample(black_box(next(&ts, &mut k) / 3.0))))
    });
    grp.finish();
    let mut grp = c.benchmark_group("gait");
    for mode in [
        tripod_gait::GaitMode::FixedFeet,
        tripod_gait::GaitMode::Paper,
    ] {
        let mut p = cfg.gait.clone();
        p.mode = mode;
        let gait = tripod_gait::Gait::new(&cfg.robot, &p, &cfg.start, 1).unwrap();
        let mut out = tripod_gait::GaitSample::default();
        grp.bench_function(format!("whole-robot sample, {}", mode.name()), |b| {
            b.iter(|| {
                gait.sample(black_box(*next(&ts, &mut k)), &mut out)
                    .unwrap();
                black_box(&out);
            })
        });
    }
    grp.finish();
}

fn bench_tick(c: &mut Criterion) {
    let cfg = paper_robot();
    let ts = times(6.0);
    let mut grp = c.benchmark_group("tick");
    for (name, rule) in [
        ("fixed-feet min-norm", ReactionRule::MinNorm),
        ("fixed-feet min-torque", ReactionRule::MinTorque),
    ] {
        let ctrl = controller(&cfg, rule);
        let mut data = TickData::new();
        let mut out = Tick::default();
        let mut k = 0;
        grp.bench_function(name, |b| {
            b.iter(|| {
                tick_next(&ctrl, &mut data, &ts, &mut k, &mut out);
                black_box(&out);
            })
        });
    }
    grp.finish();
}

fn bench_cycle(c: &mut Criterion) {
    let cfg = paper_robot();
    let ctrl = controller(&cfg, ReactionRule::MinNorm);
    let mut data = TickData::new();
    let n = ctrl.tick_count(1000.0).unwrap();
    let mut buf = vec![Tick::default(); n];
    let mut grp = c.benchmark_group("cycle");
    grp.sample_size(30);
    grp.bench_function("6 s at 1 kHz (6001 ticks)", |b| {
        b.iter(|| black_box(run(&ctrl, &mut data, black_box(1000.0), &mut buf).unwrap()))
    });
    grp.finish();
}

fn bench_rnea(c: &mut Criterion) {
    let cfg = paper_robot();
    let ctrl = controller(&cfg, ReactionRule::MinNorm);
    let states = leg1_states(&ctrl);
    let leg = &cfg.robot.legs()[0];
    let dynamics = &ctrl.dynamics().legs()[0];
    let g = cfg.dynamics.gravity;
    let model = RneaChain::leg(leg, &cfg.dynamics.links[0]).unwrap();
    let mut data = RneaData::new(&model);
    let env = RneaEnv {
        base: BaseMotion::default(),
        gravity: Vec3::new(g.x, g.y, 0.0),
        tip: TipLoad::default(),
    };
    let mut grp = c.benchmark_group("closed-form vs rnea");
    let mut k = 0;
    grp.bench_function("closed form", |b| {
        b.iter(|| {
            let s = next(&states, &mut k);
            black_box(leg_torques(dynamics, s, g, Vec2::zeros()))
        })
    });
    grp.bench_function("generic rnea", |b| {
        b.iter(|| {
            let s = black_box(next(&states, &mut k));
            let tau = rnea(&model, &mut data, &s.q, &s.qd, &s.qdd, &env).unwrap();
            black_box(tau[0] + tau[1])
        })
    });
    grp.finish();
}

/// The transcendental calls a fixed-feet tick cannot avoid: per leg, the
/// knee's sine from its cosine (one square root) and the two joint angles it
/// must output (two atan2). Everything else (the cosine of the knee from the
/// squared hip-to-foot distance, the link directions, Jacobians, torques,
/// foot forces) is algebra, which is how `Leg::ik_pose` and the tick do it.
fn bench_floor(c: &mut Criterion) {
    let cfg = paper_robot();
    let ctrl = controller(&cfg, ReactionRule::MinNorm);
    let states = leg1_states(&ctrl);
    let inputs: Vec<[Real; 6]> = states
        .iter()
        .map(|s| {
            [
                s.q[0].cos() * 0.07,
                s.q[0].sin() * 0.07,
                s.q[1].cos(),
                s.q[1].sin(),
                0.03 + s.q[0].abs() * 1e-3,
                0.5 + s.q[1].abs(),
            ]
        })
        .collect();
    let mut grp = c.benchmark_group("floor");
    let mut k = 0;
    grp.bench_function("3 legs x (1 sqrt + 2 atan2)", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for _leg in 0..3 {
                let x = black_box(*next(&inputs, &mut k));
                acc += (x[0] * x[0] + x[1] * x[1]).sqrt()
                    + (x[4] * x[5]).sqrt()
                    + x[3].atan2(x[2])
                    + x[1].atan2(x[0]);
            }
            black_box(acc)
        })
    });
    grp.finish();
}

fn bench_contact(c: &mut Criterion) {
    let cfg = tripod_config::parse(
        "configs/hazra-hui-cups.toml",
        include_str!("../configs/hazra-hui-cups.toml"),
    )
    .expect("cups config");
    let st = cfg.stability.expect("the cups config has contacts");
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
    let mass = ctrl.dynamics().total_mass();
    let ts = times(6.0);
    let mut data = TickData::new();
    let mut out = Tick::default();
    let problem = |out: &Tick| tripod::contact_problem(&st, mass, out);
    let mut grp = c.benchmark_group("tick + contact");
    let mut k = 0;
    grp.bench_function("cups: tick + contact solve (min-norm)", |b| {
        b.iter(|| {
            tick_next(&ctrl, &mut data, &ts, &mut k, &mut out);
            black_box(
                tripod_contact::solve(&problem(&out), tripod_contact::Distribution::MinNorm)
                    .unwrap(),
            )
        })
    });
    // As a controller runs it: consecutive 1 kHz ticks, one
    // `tripod_contact::Solver` kept across them (warm-started from the
    // previous tick's multipliers).
    let mut solver = tripod_contact::Solver::new();
    let mut j = 0usize;
    let n = ctrl.tick_count(1000.0).unwrap();
    grp.bench_function("cups: 1 kHz tick + warm contact solve (min-norm)", |b| {
        b.iter(|| {
            tick_1khz(&ctrl, &mut data, &mut j, n, &mut out);
            black_box(
                solver
                    .solve(&problem(&out), tripod_contact::Distribution::MinNorm)
                    .unwrap(),
            )
        })
    });
    grp.bench_function("cups: tick + contact solve + safety factor", |b| {
        b.iter(|| {
            tick_next(&ctrl, &mut data, &ts, &mut k, &mut out);
            let p = problem(&out);
            black_box(tripod_contact::solve(&p, tripod_contact::Distribution::MinNorm).unwrap());
            black_box(tripod_contact::safety_factor(&p).unwrap())
        })
    });
    // What `tripod simulate` does at every sample of a run with contacts:
    // consecutive 1 kHz ticks, one warm solver for the distribution and
    // the safety factor (docs/stability.md section 11).
    let mut solver = tripod_contact::Solver::new();
    grp.bench_function(
        "cups: 1 kHz tick + warm contact solve + warm safety factor",
        |b| {
            b.iter(|| {
                tick_1khz(&ctrl, &mut data, &mut j, n, &mut out);
                let p = problem(&out);
                black_box(
                    solver
                        .solve(&p, tripod_contact::Distribution::MinNorm)
                        .unwrap(),
                );
                black_box(solver.safety_factor(&p).unwrap())
            })
        },
    );
    // `surface.objective = "min-torque"`: the legs' data from the tick
    // (`tripod::contact_solve`), consecutive 1 kHz ticks, one warm solver.
    let mut solver = tripod_contact::Solver::new();
    grp.bench_function("cups: 1 kHz tick + warm contact solve (min-torque)", |b| {
        b.iter(|| {
            tick_1khz(&ctrl, &mut data, &mut j, n, &mut out);
            black_box(
                tripod::contact_solve(
                    &mut solver,
                    tripod_contact::Distribution::MinTorque,
                    &problem(&out),
                    &out,
                    ctrl.dynamics(),
                )
                .unwrap(),
            )
        })
    });
    grp.finish();
}

criterion_group!(
    benches,
    bench_leg,
    bench_trajectory_and_gait,
    bench_tick,
    bench_cycle,
    bench_rnea,
    bench_floor,
    bench_contact
);
criterion_main!(benches);
