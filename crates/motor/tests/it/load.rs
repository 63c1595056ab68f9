//! The per-joint accumulator and the six-joint check with its verdict.

use tripod_geometry::LEGS;
use tripod_motor::{JointLoad, Limit, Motor, MotorCheck, MotorParams, Violation};

fn hand() -> Motor {
    Motor::new(MotorParams {
        stall_torque: 2.0,
        no_load_speed: 8.0,
        rated_torque: 1.0,
        gear_ratio: 1.0,
        efficiency: 1.0,
    })
    .unwrap()
}

#[test]
fn joint_load_accumulates_rms_peaks_worst_and_first_violation() {
    let m = hand();
    let mut l = JointLoad::default();
    assert_eq!(l.rms(), 0.0);
    // (t, w, tau): margins 1 - |u + v|: 0.75, 0.25 (worst inside), -0.25, -0.5
    for (t, w, tau) in [
        (0.0, 0.0, 0.5),
        (0.1, 4.0, 0.5),
        (0.2, 4.0, 1.5),
        (0.3, 4.0, 2.0),
    ] {
        l.add(&m, t, w, tau).unwrap();
    }
    assert_eq!(l.samples(), 4);
    let rms = ((0.25 + 0.25 + 2.25 + 4.0) / 4.0f64).sqrt();
    assert!((l.rms() - rms).abs() < 1e-15);
    assert_eq!(l.peak_torque(), 2.0);
    assert_eq!(l.peak_speed(), 4.0);
    let first = l.first_violation().unwrap();
    assert_eq!(first.time, 0.2);
    assert_eq!(first.check.margin, -0.25);
    let worst = l.worst().unwrap();
    assert_eq!((worst.time, worst.check.margin), (0.3, -0.5));
    assert!(l.add(&m, f64::NAN, 0.0, 0.0).is_err());
    assert_eq!(l.samples(), 4, "a rejected sample is not counted");
}

#[test]
fn verdict_names_leg_joint_time_and_numbers() {
    let mut c = MotorCheck::uniform(hand());
    let zero = [[0.0; 2]; LEGS];
    c.add(0.0, &zero, &zero).unwrap();
    // leg 2 hip brakes beyond stall at t = 0.5; leg 3 knee motors past the
    // line at t = 0.75 (later, so not the one reported).
    c.add_joint(1, 0, 0.5, 2.0, -2.5).unwrap();
    c.add_joint(2, 1, 0.75, 4.0, 1.5).unwrap();
    let r = c.report();
    let v = r.verdict().unwrap_err();
    assert_eq!(v.joint(), (2, 1));
    let msg = v.to_string();
    assert!(
        msg.starts_with("leg 2, joint 1 (hip) at t = 0.5000 s: 2.0000 rad/s at -2.5000 N m"),
        "{msg}"
    );
    assert!(
        msg.contains("allowed -2.0000 to 1.5000 N m") && msg.contains("stall torque"),
        "{msg}"
    );
    match v {
        Violation::Envelope { limit, margin, .. } => {
            assert_eq!(limit, Limit::StallTorque);
            assert_eq!(margin, -0.25);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(r.limiting(), (2, 1));
    // beyond the no-load speed the message says so
    let mut c = MotorCheck::uniform(hand());
    c.add_joint(0, 1, 1.0, 9.0, -1.0).unwrap();
    let msg = c.report().verdict().unwrap_err().to_string();
    assert!(
        msg.contains("beyond the no-load speed 8.0000 rad/s") && msg.contains("(knee)"),
        "{msg}"
    );
}

#[test]
fn thermal_violation_when_rms_exceeds_rated() {
    let mut c = MotorCheck::hip_knee(hand(), hand());
    // Leg 1 knee holds 1.2 N m (inside the envelope, above the 1 N m rating);
    // leg 3 hip holds 1.1 N m.
    for k in 0..10 {
        let t = k as f64 * 0.1;
        let mut tau = [[0.0; 2]; LEGS];
        tau[0][1] = 1.2;
        tau[2][0] = 1.1;
        c.add(t, &[[0.0; 2]; LEGS], &tau).unwrap();
    }
    let r = c.report();
    let v = r.verdict().unwrap_err();
    assert_eq!(v.joint(), (1, 2));
    let msg = v.to_string();
    assert_eq!(
        msg,
        "leg 1, joint 2 (knee): RMS torque 1.2000 N m over the cycle exceeds the motor's rated 1.0000 N m"
    );
    assert_eq!(r.limiting(), (1, 2));
    let (m, limit) = r.joints[0][1].margin();
    assert!((m + 0.2).abs() < 1e-12 && limit == Limit::Rated);
}

#[test]
fn inside_everywhere_is_ok_and_errors_name_the_joint() {
    let mut c = MotorCheck::uniform(hand());
    c.add(0.0, &[[1.0; 2]; LEGS], &[[0.5; 2]; LEGS]).unwrap();
    assert!(c.report().verdict().is_ok());
    let e = c.add_joint(LEGS, 0, 0.0, 0.0, 0.0).unwrap_err().to_string();
    let want = format!("leg {}, joint 1 does not exist", LEGS + 1);
    assert!(e.contains(&want), "{e}");
    let mut speeds = [[0.0; 2]; LEGS];
    speeds[1][1] = f64::NAN;
    let e = c
        .add(0.25, &speeds, &[[0.0; 2]; LEGS])
        .unwrap_err()
        .to_string();
    assert!(e.contains("leg 2, joint 2, t = 0.25 s"), "{e}");
    c.reset();
    assert_eq!(c.load(0, 0).unwrap().samples(), 0);
}
