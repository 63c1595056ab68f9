//! The paper's robot with TowerPro SG90 servos on every joint: the motor
//! check of the config's 6 s cycle, and the fastest cycle every SG90 can
//! follow (tripod-motor through tripod-sim's runs of tripod-config's robot;
//! moved here from tripod-motor's tests, which cannot see config or sim).

use tripod_motor::{Motor, MotorReport, SearchOptions, Verdict, fastest_cycle};
use tripod_sim::{Controller, Tick, TickData, tick};

/// SG90 at 4.8 V: 1.8 kgf cm, 0.1 s/60 deg; rated torque assumed stall / 3
/// (docs/motors.md).
fn sg90() -> Motor {
    Motor::from_servo(1.8, 0.10, 0.6).unwrap()
}

/// Samples per cycle, whatever the cycle time.
const SAMPLES: f64 = 600.0;

/// Runs one cycle of the paper's robot at `cycle_time` s (the three stages
/// scale with it) and checks every joint's (speed, torque) against `motor`.
pub fn check_paper(
    cycle_time: f64,
    motor: Motor,
) -> Result<Verdict<MotorReport>, tripod_sim::Error> {
    let mut cfg = tripod_config::paper_robot();
    cfg.gait.cycle_time = cycle_time;
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1)?;
    let mut data = TickData::new();
    let mut out = Tick::default();
    let rate = SAMPLES / cycle_time;
    let mut check = tripod_motor::MotorCheck::uniform(motor);
    for k in 0..ctrl.tick_count(rate)? {
        let t = ctrl.tick_time(k, rate);
        tick(&ctrl, &mut data, t, &mut out)?;
        let speeds = std::array::from_fn(|i| out.gait.legs[i].qd);
        let torques = std::array::from_fn(|i| out.torques.legs[i].total);
        check
            .add(t, &speeds, &torques)
            .expect("the simulation gives finite values");
    }
    let report = check.report();
    Ok(if report.verdict().is_ok() {
        Verdict::Feasible(report)
    } else {
        Verdict::Infeasible(report)
    })
}

#[test]
fn sg90_follows_the_papers_six_second_cycle() {
    let Verdict::Feasible(r) = check_paper(6.0, sg90()).unwrap() else {
        panic!("the SG90 should follow the 6 s cycle");
    };
    let j = r.limiting_report();
    let (m, limit) = j.margin();
    eprintln!(
        "6 s cycle with SG90s: feasible; limiting leg {}, joint {}: margin {m:.4} ({}), peak {:.4e} N m, RMS {:.4e} N m, peak speed {:.4} rad/s",
        j.leg,
        j.joint,
        limit.name(),
        j.peak_torque,
        j.rms,
        j.peak_speed
    );
    // The peak hip torque of the paper robot is about 0.039 N m (README); the
    // SG90 stalls at 0.1765 N m: a wide margin.
    assert!(j.peak_torque < 0.05 && j.margin().0 > 0.3, "{j:?}");
}

#[test]
fn fastest_cycle_for_the_sg90_is_feasible_and_one_percent_faster_is_not() {
    let opts = SearchOptions {
        start: 6.0,
        min: 0.01,
        max: 60.0,
        rel_tol: 1e-3,
        max_evaluations: 60,
    };
    let started = std::time::Instant::now();
    let r = fastest_cycle(opts, |t| check_paper(t, sg90())).unwrap();
    let secs = started.elapsed().as_secs_f64();
    let t = r.cycle_time;
    assert!(t < 6.0 && t > 0.05, "{t}");
    assert!(check_paper(t, sg90()).unwrap().is_feasible());
    let Verdict::Infeasible(fast) = check_paper(0.99 * t, sg90()).unwrap() else {
        panic!("1 % faster than {t} s should be infeasible");
    };
    let v = fast.verdict().unwrap_err();
    let (faster, why) = r.faster.as_ref().unwrap();
    assert!(*faster < t && *faster > 0.99 * t);
    eprintln!(
        "fastest SG90 cycle: {t:.4} s after {} runs in {secs:.2} s; limiting {:?}; 1 % faster: {v}; at {faster:.4} s: {}",
        r.evaluations,
        r.report.limiting(),
        why.verdict().unwrap_err()
    );
}
