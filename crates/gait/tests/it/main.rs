//! Integration tests of the gait: Table 2, fixed feet, continuity, slide,
//! analytic rates against finite differences, and the motion checks.

mod paper;
mod paths;

use paper::{Paper, paper_robot};
use proptest::prelude::*;
use tripod_gait::{Error, Gait, GaitMode, GaitSample, Phase};
use tripod_geometry::{LEGS, Real, Vec2};

fn gait(cfg: &Paper, mode: GaitMode, cycles: usize) -> Gait {
    let mut p = cfg.gait.clone();
    p.mode = mode;
    Gait::new(&cfg.robot, &p, &cfg.start, cycles).expect("feasible gait")
}

fn sample(g: &Gait, t: Real) -> GaitSample {
    let mut s = GaitSample::default();
    g.sample(t, &mut s).expect("sample");
    s
}

/// Table 2 of the paper, written out: the CG and the feet at k = 0, 1/3, 2/3, 1.
fn table2(cfg: &Paper, k: usize) -> (Vec2, [Vec2; LEGS]) {
    let dy = cfg.gait.stroke;
    let c = cfg.start.body.xy() + Vec2::new(0.0, dy * k as Real / LEGS as Real);
    let f = cfg.start.feet;
    let feet = std::array::from_fn(|i| f[i] + Vec2::new(0.0, if i < k { dy } else { 0.0 }));
    (c, feet)
}

#[test]
fn stage_boundaries_match_table_2_in_both_modes() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let g = gait(&cfg, mode, 1);
        for k in 0..=LEGS {
            let t = k as Real * cfg.gait.cycle_time / LEGS as Real;
            let s = sample(&g, t);
            let (c, feet) = table2(&cfg, k);
            assert!(
                (s.body.xy() - c).norm() < 1e-15,
                "{mode:?} k={k}: body {:?} vs {c:?}",
                s.body
            );
            assert_eq!(s.body.z, 0.05);
            for i in 0..LEGS {
                let d = (s.legs[i].foot_world.xy() - feet[i]).norm();
                assert!(
                    d < 1e-12,
                    "{mode:?} k={k} leg {}: foot off Table 2 by {d:e} m",
                    i + 1
                );
                assert!(s.legs[i].foot_world.z.abs() < 1e-15, "foot on the wall");
            }
        }
    }
}

#[test]
fn fixed_feet_support_feet_stay_put_and_swing_in_order() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::FixedFeet, 2);
    let mut worst: Real = 0.0;
    let mut swings = [0usize; LEGS];
    for k in 0..=12_000 {
        let t = k as Real * 1e-3;
        let s = sample(&g, t);
        let swinging: Vec<usize> = (0..LEGS)
            .filter(|&i| s.legs[i].phase == Phase::Swing)
            .collect();
        assert_eq!(
            swinging,
            vec![s.swing_leg],
            "exactly one leg swings at t = {t}"
        );
        assert_eq!(s.swing_leg, cfg.gait.swing_order[s.stage]);
        swings[s.swing_leg] += 1;
        for i in 0..LEGS {
            if s.legs[i].phase == Phase::Support {
                let d = (s.legs[i].foot_world.xy() - g.contact(i, t).unwrap()).norm();
                worst = worst.max(d);
            }
        }
    }
    assert!(worst < 1e-9, "support foot moved {worst:e} m");
    assert!(swings.iter().all(|&n| n > 3000), "{swings:?}");
}

#[test]
fn paper_mode_support_feet_slide_and_the_slide_is_about_a_millimetre() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::Paper, 1);
    let mut slide = [0.0 as Real; LEGS];
    for k in 0..=6000 {
        let t = k as Real * 1e-3;
        let s = sample(&g, t);
        for i in 0..LEGS {
            if s.legs[i].phase == Phase::Support {
                slide[i] =
                    slide[i].max((s.legs[i].foot_world.xy() - g.contact(i, t).unwrap()).norm());
            }
        }
    }
    for (i, d) in slide.iter().enumerate() {
        assert!(*d > 5e-4 && *d < 5e-3, "leg {} slides {d} m", i + 1);
    }
}

/// Joint rates at the phase changes: the left and right limits agree.
#[test]
fn fixed_feet_joint_velocity_is_continuous_at_every_phase_change() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::FixedFeet, 2);
    let eps = 1e-7;
    for k in 1..2 * LEGS {
        let tb = k as Real * g.stage_time();
        let (a, b) = (sample(&g, tb - eps), sample(&g, tb + eps));
        assert_ne!(a.swing_leg, b.swing_leg);
        for i in 0..LEGS {
            for j in 0..2 {
                let jump = (a.legs[i].qd[j] - b.legs[i].qd[j]).abs();
                assert!(
                    jump < 1e-5,
                    "t = {tb}: leg {} joint {} speed jumps by {jump}",
                    i + 1,
                    j + 1
                );
            }
        }
    }
}

/// In paper mode every joint is at rest at the boundaries (LSPB end conditions).
#[test]
fn paper_mode_joints_rest_at_boundaries() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::Paper, 1);
    for k in 0..=LEGS {
        let s = sample(&g, k as Real * g.stage_time());
        for leg in s.legs {
            assert_eq!(leg.qd, [0.0, 0.0]);
        }
    }
}

fn check_rates_against_finite_differences(mode: GaitMode) {
    let cfg = paper_robot();
    let g = gait(&cfg, mode, 1);
    let h = 1e-5;
    // Times inside pieces (away from the LSPB blend boundaries and the stage
    // boundaries, where the acceleration is discontinuous).
    let tb = g.swing_profile().blend_time();
    for stage in 0..LEGS {
        let t0 = stage as Real * g.stage_time();
        for t in [
            t0 + 0.3 * tb,
            t0 + 0.5 * g.stage_time(),
            t0 + g.stage_time() - 0.4 * tb,
        ] {
            let (m, p, c) = (sample(&g, t - h), sample(&g, t + h), sample(&g, t));
            for i in 0..LEGS {
                for j in 0..2 {
                    let fd_v = (p.legs[i].pose.q[j] - m.legs[i].pose.q[j]) / (2.0 * h);
                    let fd_a = (p.legs[i].qd[j] - m.legs[i].qd[j]) / (2.0 * h);
                    let (v, a) = (c.legs[i].qd[j], c.legs[i].qdd[j]);
                    assert!(
                        (fd_v - v).abs() < 1e-8 * (1.0 + v.abs()),
                        "{mode:?} t={t} leg {} j {}: v {v} fd {fd_v}",
                        i + 1,
                        j + 1
                    );
                    assert!(
                        (fd_a - a).abs() < 1e-6 * (1.0 + a.abs()),
                        "{mode:?} t={t} leg {} j {}: a {a} fd {fd_a}",
                        i + 1,
                        j + 1
                    );
                }
            }
        }
    }
}

#[test]
fn fixed_feet_rates_match_finite_differences() {
    check_rates_against_finite_differences(GaitMode::FixedFeet);
}

#[test]
fn paper_rates_match_finite_differences() {
    check_rates_against_finite_differences(GaitMode::Paper);
}

#[test]
fn link_directions_in_a_sample_match_its_joint_angles() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let g = gait(&cfg, mode, 1);
        for k in 0..60 {
            let s = sample(&g, k as Real * 0.1 + 0.013);
            for (i, st) in s.legs.iter().enumerate() {
                let p = cfg.robot.legs()[i].pose(st.pose.q);
                assert!(
                    (p.link1 - st.pose.link1).norm() < 1e-12
                        && (p.link2 - st.pose.link2).norm() < 1e-12
                        && (p.c3 - st.pose.c3).abs() < 1e-12
                        && (p.s3 - st.pose.s3).abs() < 1e-12,
                    "{mode:?}"
                );
            }
        }
    }
}

#[test]
fn whole_motion_check_passes_for_the_paper_robot_in_both_modes() {
    let cfg = paper_robot();
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let n = gait(&cfg, mode, 1).check(1e-3).expect("feasible");
        assert_eq!(n, 6001);
    }
}

#[test]
fn a_stroke_that_pushes_a_foot_out_of_reach_names_the_leg_and_time() {
    let mut cfg = paper_robot();
    cfg.gait.stroke = 0.12;
    let err = Gait::new(&cfg.robot, &cfg.gait, &cfg.start, 1).unwrap_err();
    match &err {
        Error::Pose { leg, time, .. } => {
            assert!((1..=LEGS).contains(leg));
            assert!(time.is_finite());
        }
        other => panic!("unexpected {other:?}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("at t = ") && msg.contains("leg "), "{msg}");
}

#[test]
fn a_joint_limit_crossed_between_boundaries_is_found_by_check() {
    // Find a joint whose largest angle along the motion exceeds its largest
    // angle at the stage boundaries, and put its limit in between: the
    // boundary poses pass, the motion does not.
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::FixedFeet, 1);
    let mut inner = [[Real::NEG_INFINITY; 2]; LEGS];
    for k in 0..=6000 {
        let s = sample(&g, k as Real * 1e-3);
        for i in 0..LEGS {
            for j in 0..2 {
                inner[i][j] = inner[i][j].max(s.legs[i].pose.q[j]);
            }
        }
    }
    let mut bound = [[Real::NEG_INFINITY; 2]; LEGS];
    for row in g.boundary_poses() {
        for i in 0..LEGS {
            for j in 0..2 {
                bound[i][j] = bound[i][j].max(row[i][j]);
            }
        }
    }
    let (i, j) = (0..LEGS)
        .flat_map(|i| (0..2).map(move |j| (i, j)))
        .max_by(|a, b| {
            let da = inner[a.0][a.1] - bound[a.0][a.1];
            let db = inner[b.0][b.1] - bound[b.0][b.1];
            da.total_cmp(&db)
        })
        .unwrap();
    assert!(
        inner[i][j] - bound[i][j] > 1e-3,
        "no joint peaks between boundaries"
    );
    let mut legs = cfg.robot.legs().clone();
    let mut p = *legs[i].params();
    p.limits[j].max = 0.5 * (inner[i][j] + bound[i][j]);
    legs[i] = tripod_kinematics::Leg::new(p).unwrap();
    let robot = tripod_kinematics::Robot::new(legs, *cfg.robot.workspace_rule()).unwrap();
    let g = Gait::new(&robot, &cfg.gait, &cfg.start, 1).expect("boundary poses pass");
    let e = g.check(1e-3).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, Error::Pose { leg, .. } if leg == i + 1),
        "{msg}"
    );
    assert!(
        msg.contains("at t = ")
            && msg.contains(&format!("joint {}", j + 1))
            && msg.contains("limits"),
        "{msg}"
    );
}

#[test]
fn times_outside_the_motion_are_errors_not_nans() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::FixedFeet, 1);
    let mut s = GaitSample::default();
    for t in [-1e-3, 6.001, Real::NAN, Real::INFINITY] {
        let e = g.sample(t, &mut s).unwrap_err();
        assert!(matches!(e, Error::Time { .. }), "{e}");
        assert!(e.to_string().contains("outside the motion [0, 6]"), "{e}");
    }
}

#[test]
fn bad_parameters_are_rejected_with_the_allowed_range() {
    let cfg = paper_robot();
    type Edit = Box<dyn Fn(&mut tripod_gait::GaitParams)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|p| p.stroke = 0.0), "gait.stroke"),
        (Box::new(|p| p.cycle_time = Real::NAN), "gait.cycle_time"),
        (Box::new(|p| p.swing_order = [0, 0, 2]), "gait.swing_order"),
        (Box::new(|p| p.blend_k = 1.0), "K = 1"),
        (
            Box::new(|p| p.direction = Vec2::new(0.0, 2.0)),
            "gait.direction",
        ),
    ];
    for (f, needle) in cases {
        let mut p = cfg.gait.clone();
        f(&mut p);
        let e = Gait::new(&cfg.robot, &p, &cfg.start, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle) && e.contains("allowed"), "{e}");
    }
    let e = Gait::new(&cfg.robot, &cfg.gait, &cfg.start, 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cycles"), "{e}");
}

#[test]
fn a_check_with_too_many_steps_is_refused_at_once() {
    let cfg = paper_robot();
    let g = gait(&cfg, GaitMode::FixedFeet, 1);
    for dt in [1e-12, 0.0, -1.0, Real::NAN] {
        let e = g.check(dt).unwrap_err().to_string();
        assert!(e.contains("dt = ") && e.contains("allowed"), "{e}");
    }
}

#[test]
fn swing_order_is_followed() {
    let mut cfg = paper_robot();
    cfg.gait.swing_order = [2, 0, 1];
    let g = gait(&cfg, GaitMode::FixedFeet, 1);
    for (stage, leg) in [(0, 2), (1, 0), (2, 1)] {
        let s = sample(&g, (stage as Real + 0.5) * g.stage_time());
        assert_eq!(s.swing_leg, leg);
        assert_eq!(s.legs[leg].phase, Phase::Swing);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// For other strokes and cycle times: Table 2 holds at the boundaries in
    /// both modes, and fixed-feet support feet do not move.
    #[test]
    fn table_2_and_fixed_feet_hold_for_other_strokes(stroke in 0.002..0.03f64, cycle in 0.5..30.0f64, t in 0.0..1.0f64) {
        let mut cfg = paper_robot();
        cfg.gait.stroke = stroke;
        cfg.gait.cycle_time = cycle;
        for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
            let g = gait(&cfg, mode, 1);
            for k in 0..=LEGS {
                let s = sample(&g, k as Real * cycle / LEGS as Real);
                let (c, feet) = table2(&cfg, k);
                prop_assert!((s.body.xy() - c).norm() < 1e-12);
                for i in 0..LEGS {
                    prop_assert!((s.legs[i].foot_world.xy() - feet[i]).norm() < 1e-12);
                }
            }
        }
        let g = gait(&cfg, GaitMode::FixedFeet, 1);
        let s = sample(&g, t * cycle);
        for i in 0..LEGS {
            if s.legs[i].phase == Phase::Support {
                prop_assert!((s.legs[i].foot_world.xy() - g.contact(i, s.t).unwrap()).norm() < 1e-9);
            }
        }
    }
}

/// Every named enum of the domain parses its own names back, and an unknown
/// name is an error listing the allowed ones.
#[test]
fn named_enums_round_trip_and_list_their_values() {
    use tripod_gait::{GaitMode, Phase};
    use tripod_geometry::{Named, UnknownName};
    use tripod_kinematics::{Branch, BranchChoice};
    fn check<T>(allowed: &str)
    where
        T: Named + std::str::FromStr<Err = UnknownName> + PartialEq + std::fmt::Debug,
    {
        for v in T::ALL {
            assert_eq!(&v.name().parse::<T>().unwrap(), v);
        }
        let e = "bogus".parse::<T>().unwrap_err();
        assert_eq!(e.allowed, allowed);
        assert_eq!(
            e.to_string(),
            format!("unknown {} `bogus` (allowed: {allowed})", T::WHAT)
        );
    }
    check::<GaitMode>("paper, fixed-feet");
    check::<Phase>("support, swing");
    check::<Branch>("positive, negative");
    check::<BranchChoice>("positive, negative, auto");
}
