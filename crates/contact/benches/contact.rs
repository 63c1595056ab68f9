//! Contact solves against the 2 us per tick budget: fixed cases
//! (3 and 2 feet, no limit / a limit active / falling, each objective) and
//! the paper robot's gait cycle (100 Hz), cold ([`solve`]) and warm (one
//! [`Solver`] kept across the ticks, as a controller calls it). Figures:
//! docs/stability.md section 9, docs/performance.md.
//!
//! Run: `cargo bench -p tripod-contact --bench contact`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tripod_contact::{
    Body, Contact, ContactProblem, Foot, Holding, LegTorque, Matrix2, Objective, Path, Solver,
    SuctionCup, Vec2, Vec3, Wrench3, required_wrench, safety_factor, solve, solve_min_torque,
    solve_min_torque_barrier,
};
use tripod_sim::{Controller, Tick, TickData, tick};

fn cup(holding: f64) -> Contact {
    Contact::suction_cup(&SuctionCup {
        radius: 0.01,
        holding: Holding::Force(holding),
        mu: 0.5,
        moment_capacity: None,
    })
    .unwrap()
}

/// A 0.3 kg robot, centre of mass 50 mm off a vertical wall, accelerating a
/// little (seeded inputs: fixed numbers).
fn problem(three: bool, holding: f64) -> ContactProblem {
    let body = Body {
        mass: 0.3,
        com: Vec3::new(0.01, 0.04, 0.05),
        acceleration: Vec3::new(0.2, -0.1, 0.0),
        ..Body::default()
    };
    let required = required_wrench(&[body], Vec3::new(0.0, -9.81, 0.0)).unwrap();
    let c = cup(holding);
    let foot = |x: f64, y: f64, on: bool| Foot {
        position: Vec2::new(x, y),
        contact: c,
        in_contact: on,
    };
    ContactProblem {
        required,
        feet: [
            foot(-0.1, -0.02, true),
            foot(0.1, -0.02, true),
            foot(0.0, 0.12, three),
        ],
        safety_factor: 1.5,
    }
}

/// The paper robot's contact problems over one cycle at 100 Hz with 10 mm
/// cups (mu 0.5) of holding forces `holding` on the wall, safety factor 1.5
/// (the assumptions of examples/paper_robot.rs: every body's centre of mass
/// at the trunk's height).
fn paper_cycle(holding: [f64; 3]) -> Vec<ContactProblem> {
    let cfg = tripod_config::paper_robot();
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
    let mut data = TickData::new();
    let mut out = Tick::default();
    let rate = 100.0;
    let n = ctrl.tick_count(rate).unwrap();
    let c = holding.map(cup);
    (0..n)
        .map(|k| {
            tick(&ctrl, &mut data, ctrl.tick_time(k, rate), &mut out).unwrap();
            let s = &out.gait;
            let req = out.torques.required;
            let cg = Vec3::new(s.body.x, s.body.y, s.body.z);
            let f = Vec3::new(req.force.x, req.force.y, 0.0);
            ContactProblem {
                required: Wrench3 {
                    force: f,
                    moment: cg.cross(&f) + Vec3::new(0.0, 0.0, req.moment),
                },
                feet: std::array::from_fn(|i| Foot {
                    position: Vec2::new(s.legs[i].foot_world.x, s.legs[i].foot_world.y),
                    contact: c[i],
                    in_contact: s.legs[i].phase == tripod_gait::Phase::Support,
                }),
                safety_factor: 1.5,
            }
        })
        .collect()
}

fn tag(p: &ContactProblem, o: Objective) -> String {
    let mut s = Solver::new();
    match (s.solve(p, o), s.last_path()) {
        (Err(_), _) => "falls".into(),
        (Ok(_), Some(Path::Newton { steps, .. })) => format!("newton {steps} steps"),
        (Ok(_), Some(Path::ClosedForm)) => "closed form".into(),
        (Ok(_), Some(Path::Barrier)) => "barrier".into(),
        (Ok(_), Some(Path::Proximal { outer, inner, .. })) => {
            format!("proximal {outer} projections, {inner} newton steps")
        }
        (Ok(_), _) => "trivial".into(),
    }
}

fn fixed(c: &mut Criterion) {
    let mut g = c.benchmark_group("contact solve");
    for (name, three, holding) in [
        ("3 feet, no limit active", true, 40.0),
        ("2 feet, no limit active", false, 40.0),
        ("3 feet, limit active", true, 3.5),
        ("2 feet, limit active", false, 12.0),
        ("2 feet, falls", false, 4.0),
    ] {
        let p = problem(three, holding);
        for (oname, o) in [
            ("min-norm", Objective::MinNorm),
            ("max-margin", Objective::MaxMargin),
        ] {
            eprintln!("{name} / {oname}: {}", tag(&p, o));
            g.bench_function(format!("{name} / {oname}"), |b| {
                b.iter(|| solve(black_box(&p), o))
            });
            // Warm: the same problem again from the last solution.
            let mut warm = Solver::new();
            let _ = warm.solve(&p, o);
            g.bench_function(format!("{name} / {oname} warm"), |b| {
                b.iter(|| {
                    let mut s = warm;
                    s.solve(black_box(&p), o)
                })
            });
        }
    }
    g.finish();
}

fn cycle(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper cycle");
    // 30 N: no limit active. Feet 1, 2 at 5.6 N and foot 3 at 2.2 N: the
    // min-norm distribution needs up to 5.23, 3.23 and 2.31 N
    // (examples/paper_robot.rs), so a limit is active at some ticks.
    for (name, holding) in [
        ("30 N cups", [30.0; 3]),
        ("5.6/5.6/2.2 N cups", [5.6, 5.6, 2.2]),
    ] {
        let all = paper_cycle(holding);
        for (oname, o) in [
            ("min-norm", Objective::MinNorm),
            ("max-margin", Objective::MaxMargin),
        ] {
            let ps = all.clone();
            // Per-tick paths (cold and warm), and the hardest tick for the
            // warm solver.
            let mut s = Solver::new();
            let (mut cold_newton, mut warm_newton, mut falls, mut hard, mut hard_steps) =
                (0, 0, 0, 0, 0);
            let (mut projections, mut inner_steps) = (0, 0);
            for (k, p) in ps.iter().enumerate() {
                let mut c = Solver::new();
                let _ = c.solve(p, o);
                cold_newton += usize::from(matches!(
                    c.last_path(),
                    Some(Path::Newton { .. } | Path::Proximal { .. })
                ));
                falls += usize::from(s.solve(p, o).is_err());
                // Newton steps (min-norm) or projections (max-margin).
                let steps = match s.last_path() {
                    Some(Path::Newton { steps, .. }) => Some(steps),
                    Some(Path::Proximal { outer, inner, .. }) => {
                        (projections, inner_steps) = (projections + outer, inner_steps + inner);
                        Some(outer)
                    }
                    _ => None,
                };
                if let Some(steps) = steps {
                    warm_newton += 1;
                    if steps >= hard_steps {
                        (hard, hard_steps) = (k, steps);
                    }
                }
            }
            eprintln!(
                "cycle {name} {oname}: {} ticks, newton or proximal {cold_newton} cold / {warm_newton} warm, {falls} falls, hardest warm tick {hard} ({hard_steps} steps or projections)",
                ps.len()
            );
            if o == Objective::MaxMargin {
                eprintln!(
                    "  warm max-margin: {projections} projections, {inner_steps} newton steps in all"
                );
            }
            let label = format!("{name} {oname}");
            g.bench_function(format!("{label} cold cycle"), |b| {
                b.iter(|| {
                    for p in &ps {
                        let _ = black_box(solve(black_box(p), o));
                    }
                })
            });
            g.bench_function(format!("{label} warm cycle"), |b| {
                b.iter(|| {
                    let mut s = Solver::new();
                    for p in &ps {
                        let _ = black_box(s.solve(black_box(p), o));
                    }
                })
            });
            if o == Objective::MaxMargin {
                // What a caller that solves min-norm for the wrenches calls
                // per sample for the safety factor: cold and warm.
                g.bench_function(format!("{name} safety_factor cold cycle"), |b| {
                    b.iter(|| {
                        for p in &ps {
                            let _ = black_box(safety_factor(black_box(p)));
                        }
                    })
                });
                g.bench_function(format!("{name} safety_factor warm cycle"), |b| {
                    b.iter(|| {
                        let mut s = Solver::new();
                        for p in &ps {
                            let _ = black_box(s.safety_factor(black_box(p)));
                        }
                    })
                });
            }
            if hard > 0 {
                let mut before = Solver::new();
                for p in &ps[..hard] {
                    let _ = before.solve(p, o);
                }
                let p = ps[hard];
                g.bench_function(format!("{label} tick {hard} warm"), |b| {
                    b.iter(|| {
                        let mut s = before;
                        s.solve(black_box(&p), o)
                    })
                });
                g.bench_function(format!("{label} tick {hard} cold"), |b| {
                    b.iter(|| solve(black_box(&p), o))
                });
            }
        }
    }
    g.finish();
}

// --- min-torque (issue 11, the Newton path with a limit active) ---------

/// Fixed support legs for `min-torque` (a Jacobian of a 0.1 m leg and small
/// torques without the foot's part, the same for the three legs).
fn torque_legs() -> [LegTorque; 3] {
    [LegTorque {
        jacobian: Matrix2::new(0.0, -0.1, 0.12, 0.05),
        torque: [0.01, -0.02],
    }; 3]
}

fn torque_tag(p: &ContactProblem, legs: &[LegTorque; 3]) -> String {
    let mut s = Solver::new();
    match (s.solve_min_torque(p, legs), s.last_path()) {
        (Err(_), _) => "falls".into(),
        (Ok(_), Some(Path::Newton { steps, .. })) => format!("newton {steps} steps"),
        (Ok(_), Some(Path::ClosedForm)) => "closed form".into(),
        (Ok(_), Some(Path::Barrier)) => "barrier".into(),
        (Ok(_), _) => "trivial".into(),
    }
}

/// `min-torque` cold (`solve_min_torque`), warm (a copy of a `Solver` that
/// has just solved the same problem) and on the barrier path alone
/// (`solve_min_torque_barrier`, the path before the Newton method), on the
/// fixed cases; and 20 ticks of a drifting centre of mass (1 mm a tick),
/// a limit active throughout, cold and with one warm `Solver`.
fn min_torque(c: &mut Criterion) {
    let mut g = c.benchmark_group("min-torque");
    let legs = torque_legs();
    for (name, three, holding) in [
        ("3 feet, no limit active", true, 40.0),
        ("3 feet, limit active", true, 3.5),
        ("2 feet, limit active", false, 12.0),
    ] {
        let p = problem(three, holding);
        eprintln!("min-torque {name}: {}", torque_tag(&p, &legs));
        g.bench_function(format!("{name} / min-torque"), |b| {
            b.iter(|| solve_min_torque(black_box(&p), &legs))
        });
        let mut warm = Solver::new();
        let _ = warm.solve_min_torque(&p, &legs);
        g.bench_function(format!("{name} / min-torque warm"), |b| {
            b.iter(|| {
                let mut s = warm;
                s.solve_min_torque(black_box(&p), &legs)
            })
        });
        g.bench_function(format!("{name} / min-torque barrier"), |b| {
            b.iter(|| solve_min_torque_barrier(black_box(&p), &legs))
        });
    }
    let ticks: Vec<ContactProblem> = (0..20)
        .map(|k| {
            let mut p = problem(true, 3.5);
            let body = Body {
                mass: 0.3,
                com: Vec3::new(0.01 + 0.001 * k as f64, 0.04, 0.05),
                ..Body::default()
            };
            p.required = required_wrench(&[body], Vec3::new(0.0, -9.81, 0.0)).unwrap();
            p
        })
        .collect();
    let mut s = Solver::new();
    let mut steps = Vec::new();
    for p in &ticks {
        let _ = s.solve_min_torque(p, &legs);
        steps.push(match s.last_path() {
            Some(Path::Newton { steps, warm }) => format!("{steps}{}", if warm { "w" } else { "" }),
            other => format!("{other:?}"),
        });
    }
    eprintln!(
        "min-torque drift, warm Newton steps per tick: {}",
        steps.join(" ")
    );
    g.bench_function("drift 20 ticks / min-torque cold", |b| {
        b.iter(|| {
            for p in &ticks {
                let _ = black_box(solve_min_torque(black_box(p), &legs));
            }
        })
    });
    g.bench_function("drift 20 ticks / min-torque warm", |b| {
        b.iter(|| {
            let mut s = Solver::new();
            for p in &ticks {
                let _ = black_box(s.solve_min_torque(black_box(p), &legs));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, fixed, cycle, min_torque);
criterion_main!(benches);
