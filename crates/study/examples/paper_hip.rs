//! The paper's robot: minimise the peak hip torque (joint 1, over the three
//! legs, one cycle) over the start footholds (x, y of each foot, within
//! +-2 cm of the paper's) and the stroke (1 to 5 cm), subject to every
//! kinematic check the gait has (reach, joint limits, clearance, singularity
//! margin, at the stage boundaries and every 1 ms between them) and to a
//! TowerPro SG90 on every joint (envelope and RMS, docs/motors.md).
//!
//! Run: `cargo run -p tripod-study --example paper_hip [SEED]` (tripod-optimize's
//! example once; it needs tripod-config, tripod-sim and tripod-motor, which
//! tripod-optimize cannot see).

use std::time::Instant;
use tripod_config::RobotConfig;
use tripod_geometry::Vec2;
use tripod_motor::{Motor, MotorCheck};
use tripod_optimize::{Infeasible, Options, Point, Problem, minimize};
use tripod_sim::{Controller, Stats, Tick, TickData, tick};

/// Simulation rate, Hz, for the torques.
const RATE: f64 = 500.0;

/// Peak |hip torque| over the legs, N m, or why the design is infeasible.
fn peak_hip(cfg: &RobotConfig, sg90: Motor) -> Result<f64, Infeasible> {
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1)
        .map_err(|e| Infeasible::new(e.to_string(), 1.0))?;
    ctrl.gait()
        .check(1e-3)
        .map_err(|e| Infeasible::new(e.to_string(), 0.5))?;
    let mut data = TickData::new();
    let mut out = Tick::default();
    let mut stats = Stats::default();
    let mut motors = MotorCheck::uniform(sg90);
    let n = ctrl
        .tick_count(RATE)
        .map_err(|e| Infeasible::new(e.to_string(), 1.0))?;
    for k in 0..n {
        let t = ctrl.tick_time(k, RATE);
        tick(&ctrl, &mut data, t, &mut out).map_err(|e| Infeasible::new(e.to_string(), 1.0))?;
        stats.add(&out);
        let speeds = std::array::from_fn(|i| out.gait.legs[i].qd);
        let torques = std::array::from_fn(|i| out.torques.legs[i].total);
        motors
            .add(t, &speeds, &torques)
            .map_err(|e| Infeasible::new(e.to_string(), 1.0))?;
    }
    motors
        .report()
        .verdict()
        .map_err(|v| Infeasible::new(v.to_string(), 0.1))?;
    Ok((0..3)
        .map(|i| stats.joints[i][0].total.peak())
        .fold(0.0, f64::max))
}

fn with(base: &RobotConfig, x: &[f64]) -> RobotConfig {
    let mut cfg = base.clone();
    for i in 0..3 {
        cfg.start.feet[i] = Vec2::new(x[2 * i], x[2 * i + 1]);
    }
    cfg.gait.stroke = x[6];
    cfg
}

fn main() {
    let seed = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let base = tripod_config::paper_robot();
    let sg90 = Motor::from_servo(1.8, 0.10, 0.6).expect("valid SG90 figures");
    let mut problem = Problem::new();
    let mut x0 = Vec::new();
    for i in 0..3 {
        let f = base.start.feet[i];
        for (axis, v) in [("x", f.x), ("y", f.y)] {
            problem = problem
                .variable_from(
                    &format!("legs[{}].foot.{axis}", i + 1),
                    v - 0.02,
                    v + 0.02,
                    v,
                )
                .expect("finite bounds");
            x0.push(v);
        }
    }
    problem = problem
        .variable_from("gait.stroke", 0.01, 0.05, base.gait.stroke)
        .expect("finite bounds");
    x0.push(base.gait.stroke);
    let before = peak_hip(&base, sg90).expect("the paper robot is feasible");
    println!(
        "paper robot: peak |hip torque| = {before:.6e} N m (stroke {} m)",
        base.gait.stroke
    );

    let options = Options {
        seed,
        max_evaluations: 1500,
        tolerance: 1e-9,
        ..Options::default()
    };
    let objective = |p: &Point<'_>| peak_hip(&with(&base, p.x), sg90);
    let started = Instant::now();
    let mut last = 0;
    let s = minimize(&problem, objective, &options, |pr| {
        if pr.evaluations >= last + 500 {
            last = pr.evaluations;
            eprintln!(
                "  {} / {} evaluations, best {:?}",
                pr.evaluations, pr.budget, pr.best
            );
        }
    })
    .expect("a feasible optimum");
    let secs = started.elapsed().as_secs_f64();
    println!(
        "optimum (seed {seed}): peak |hip torque| = {:.6e} N m ({:+.1} %), {} evaluations ({} infeasible) in {secs:.1} s",
        s.value,
        100.0 * (s.value / before - 1.0),
        s.evaluations,
        s.infeasible
    );
    for (v, (x, x0)) in problem.variables.iter().zip(s.x.iter().zip(&x0)) {
        println!(
            "  {:<16} {:>9.5}  (paper {:>8.5}, bounds [{:.3}, {:.3}])",
            v.name, x, x0, v.lower, v.upper
        );
    }
}
