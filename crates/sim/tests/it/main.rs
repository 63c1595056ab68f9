//! The control tick: zero allocations, the torque split, the buffer runner,
//! and the energy balance along a simulated cycle.

mod transfer;
mod turning;

use tripod_config::{RobotConfig, paper_robot};
use tripod_dynamics::{ReactionRule, TorqueModel};
use tripod_gait::{GaitMode, Phase};
use tripod_geometry::{LEGS, Real, Vec2};
use tripod_sim::{Controller, Error, Stats, Tick, TickData, run, tick};

fn controller(
    cfg: &RobotConfig,
    mode: GaitMode,
    reactions: ReactionRule,
    model: TorqueModel,
) -> Controller {
    let mut g = cfg.gait.clone();
    g.mode = mode;
    let mut d = cfg.dynamics.clone();
    d.reactions = reactions;
    d.model = model;
    Controller::new(&cfg.robot, &g, &cfg.start, &d, 1).expect("controller")
}

/// Allocations made by this thread while `f` runs (the `allocation-counter`
/// dev-dependency counts per thread, so parallel tests do not interfere).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

#[test]
fn a_tick_allocates_nothing_after_set_up() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        for reactions in [
            ReactionRule::MinNorm,
            ReactionRule::MinTorque,
            ReactionRule::None,
        ] {
            for model in [TorqueModel::RigidBody, TorqueModel::Paper] {
                let ctrl = controller(&cfg, mode, reactions, model);
                let mut data = TickData::new();
                let mut out = Tick::default();
                tick(&ctrl, &mut data, 0.0, &mut out).unwrap();
                let n = allocations_during(|| {
                    for k in 0..=6000 {
                        tick(&ctrl, &mut data, k as Real * 1e-3, &mut out).unwrap();
                    }
                });
                assert_eq!(
                    n, 0,
                    "{mode:?} {reactions:?} {model:?}: {n} allocations in 6001 ticks"
                );
            }
        }
    }
}

#[test]
fn the_counting_allocator_does_count() {
    // Guards the test above against a counter that never moves.
    let n = allocations_during(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        drop(v);
    });
    assert!(n >= 1);
}

#[test]
fn a_whole_cycle_runs_into_a_preallocated_buffer_without_allocating() {
    let cfg = paper_robot();
    let ctrl = controller(
        &cfg,
        GaitMode::FixedFeet,
        ReactionRule::MinNorm,
        TorqueModel::RigidBody,
    );
    let mut data = TickData::new();
    let n = ctrl.tick_count(1000.0).unwrap();
    assert_eq!(n, 6001);
    let mut buf = vec![Tick::default(); n];
    let mut written = 0;
    let allocs = allocations_during(|| written = run(&ctrl, &mut data, 1000.0, &mut buf).unwrap());
    assert_eq!((written, allocs), (6001, 0));
    assert_eq!(buf[6000].gait.t, 6.0);
    let mut small = vec![Tick::default(); 10];
    assert!(matches!(
        run(&ctrl, &mut data, 1000.0, &mut small),
        Err(Error::Buffer {
            needed: 6001,
            given: 10
        })
    ));
    assert!(matches!(ctrl.tick_count(0.0), Err(Error::Rate { .. })));
    assert!(matches!(
        ctrl.tick_count(Real::NAN),
        Err(Error::Rate { .. })
    ));
}

#[test]
fn parts_sum_to_the_total_and_swing_feet_carry_nothing() {
    let cfg = paper_robot();
    let ctrl = controller(
        &cfg,
        GaitMode::FixedFeet,
        ReactionRule::MinNorm,
        TorqueModel::RigidBody,
    );
    let mut data = TickData::new();
    let mut out = Tick::default();
    for k in 0..=600 {
        tick(&ctrl, &mut data, k as Real * 1e-2, &mut out).unwrap();
        for i in 0..LEGS {
            let p = out.torques.legs[i];
            for j in 0..2 {
                let sum = p.inertial[j] + p.coriolis[j] + p.gravity[j] + p.body[j] + p.foot[j];
                assert!((sum - p.total[j]).abs() <= 1e-15 * (1.0 + p.total[j].abs()));
            }
            if out.gait.legs[i].phase == Phase::Swing {
                assert_eq!(out.torques.feet[i], Vec2::zeros());
                assert_eq!(p.foot, [0.0, 0.0]);
            }
        }
        // Two feet hold the robot: their forces sum to its weight (constant
        // body speed, link accelerations are tiny).
        let weight = ctrl.dynamics().total_mass() * 9.81;
        let fy: Real = out.torques.feet.iter().map(|f| f.y).sum();
        assert!(
            (fy - weight).abs() < 1e-3 * weight,
            "t = {}: {fy} vs {weight}",
            out.gait.t
        );
    }
}

/// At constant body speed with no foot reactions, each leg's joint power
/// `tau . qd` is the rate of change of its kinetic plus potential energy
/// relative to the trunk. Checked as integrals over every piece of the motion
/// where the accelerations are smooth, and pointwise by central differences.
#[test]
fn joint_power_equals_the_rate_of_change_of_leg_energy() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let ctrl = controller(&cfg, mode, ReactionRule::None, TorqueModel::RigidBody);
        let mut data = TickData::new();
        let mut out = Tick::default();
        let g = cfg.dynamics.gravity;
        let dt = 1e-3;
        let energy = |out: &Tick, i: usize| {
            let leg = &ctrl.dynamics().legs()[i];
            let s = &out.gait.legs[i];
            leg.kinetic_energy(s.pose.q, s.qd, Vec2::zeros()) + leg.potential_energy(s.pose.q, g)
        };
        let power = |out: &Tick, i: usize| {
            let s = &out.gait.legs[i];
            out.torques.legs[i].total[0] * s.qd[0] + out.torques.legs[i].total[1] * s.qd[1]
        };
        // Integral form over the whole cycle (trapezoid, 1 ms): error O(dt^2).
        let mut work = [0.0; LEGS];
        let mut prev: Option<[Real; LEGS]> = None;
        let mut e0 = [0.0; LEGS];
        let mut scale: Real = 0.0;
        for k in 0..=6000 {
            tick(&ctrl, &mut data, k as Real * dt, &mut out).unwrap();
            let p: [Real; LEGS] = std::array::from_fn(|i| power(&out, i));
            if let Some(pp) = prev {
                for i in 0..LEGS {
                    work[i] += 0.5 * (pp[i] + p[i]) * dt;
                }
            } else {
                e0 = std::array::from_fn(|i| energy(&out, i));
            }
            for i in 0..LEGS {
                scale = scale.max(p[i].abs());
            }
            prev = Some(p);
        }
        let e1: [Real; LEGS] = std::array::from_fn(|i| energy(&out, i));
        for i in 0..LEGS {
            let de = e1[i] - e0[i];
            assert!(
                (work[i] - de).abs() < 1e-6 * scale * 6.0,
                "{mode:?} leg {}: work {} vs energy change {de}",
                i + 1,
                work[i]
            );
        }
        // Pointwise, in the middle of each stage's linear segment.
        for stage in 0..LEGS {
            let t = (stage as Real + 0.5) * ctrl.gait().stage_time();
            let h = 1e-4;
            let mut a = Tick::default();
            let mut b = Tick::default();
            tick(&ctrl, &mut data, t - h, &mut a).unwrap();
            tick(&ctrl, &mut data, t + h, &mut b).unwrap();
            tick(&ctrl, &mut data, t, &mut out).unwrap();
            for i in 0..LEGS {
                let rate = (energy(&b, i) - energy(&a, i)) / (2.0 * h);
                let p = power(&out, i);
                assert!(
                    (rate - p).abs() < 1e-6 * (scale + p.abs()),
                    "{mode:?} t={t} leg {}: {p} vs {rate}",
                    i + 1
                );
            }
        }
    }
}

/// The tick hands the gait's link directions to the dynamics to save the
/// trigonometry; the torques equal those computed from the angles alone.
#[test]
fn torques_from_the_gaits_link_directions_equal_torques_from_angles() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let ctrl = controller(&cfg, mode, ReactionRule::MinTorque, TorqueModel::RigidBody);
        let mut data = TickData::new();
        let mut ddata = tripod_dynamics::DynamicsData::new();
        let mut out = Tick::default();
        let mut reference = tripod_dynamics::RobotTorques::default();
        for k in 0..200 {
            let t = k as Real * 0.03;
            tick(&ctrl, &mut data, t, &mut out).unwrap();
            let s = &out.gait;
            let joints = std::array::from_fn(|i| tripod_dynamics::JointState {
                q: s.legs[i].pose.q,
                qd: s.legs[i].qd,
                qdd: s.legs[i].qdd,
            });
            let state = tripod_dynamics::RobotState::from_joints(
                ctrl.dynamics(),
                &joints,
                s.body_acc,
                std::array::from_fn(|i| s.legs[i].phase == Phase::Support),
            );
            tripod_dynamics::robot_torques(ctrl.dynamics(), &mut ddata, &state, &mut reference)
                .unwrap();
            for i in 0..LEGS {
                for j in 0..2 {
                    let (a, b) = (out.torques.legs[i].total[j], reference.legs[i].total[j]);
                    assert!(
                        (a - b).abs() < 1e-12 * (1e-3 + b.abs()),
                        "{mode:?} t={t} leg {} joint {}: {a} vs {b}",
                        i + 1,
                        j + 1
                    );
                }
                assert!((out.torques.feet[i] - reference.feet[i]).norm() < 1e-12);
            }
        }
    }
}

#[test]
fn stats_match_the_ticks_they_saw() {
    let cfg = paper_robot();
    let ctrl = controller(
        &cfg,
        GaitMode::FixedFeet,
        ReactionRule::MinNorm,
        TorqueModel::RigidBody,
    );
    let mut data = TickData::new();
    let n = ctrl.tick_count(100.0).unwrap();
    let mut buf = vec![Tick::default(); n];
    run(&ctrl, &mut data, 100.0, &mut buf).unwrap();
    let mut stats = Stats::default();
    for t in &buf {
        stats.add(t);
    }
    assert_eq!(stats.ticks, n);
    for i in 0..LEGS {
        for j in 0..2 {
            let tot: Vec<Real> = buf.iter().map(|t| t.torques.legs[i].total[j]).collect();
            let max = tot.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
            let min = tot.iter().cloned().fold(Real::INFINITY, Real::min);
            let rms = (tot.iter().map(|x| x * x).sum::<Real>() / n as Real).sqrt();
            let s = &stats.joints[i][j];
            assert_eq!((s.total.min, s.total.max), (min, max));
            assert!((s.total.rms() - rms).abs() <= 1e-15 * rms.max(1e-300));
            let speed = buf
                .iter()
                .map(|t| t.gait.legs[i].qd[j].abs())
                .fold(0.0, Real::max);
            assert_eq!(s.peak_speed, speed);
            assert!(s.energy_abs >= s.energy_positive && s.energy_positive >= 0.0);
        }
    }
}
