//! Paths, headings and footholds (issue 12).

use crate::paper::{self, Paper, paper_robot, with_plan};
use std::f64::consts::FRAC_PI_2;
use tripod_gait::{
    Along, Error, Footholds, Gait, GaitMode, GaitSample, Heading, Path, Phase, Side,
};
use tripod_geometry::{LEGS, Real, Vec2};

fn sample(g: &Gait, t: Real) -> GaitSample {
    let mut s = GaitSample::default();
    g.sample(t, &mut s).expect("sample");
    s
}

fn plan(cfg: &Paper, cycles: usize) -> Gait {
    Gait::new(&cfg.robot, &cfg.gait, &cfg.start, cycles).expect("feasible gait")
}

/// An explicit `[path]` line along the default direction is today's gait:
/// every sample equal (the CSV to 1e-12 and better: bit for bit).
#[test]
fn an_explicit_straight_path_is_todays_gait() {
    let cfg = paper_robot();
    let explicit = paper::explicit_line();
    assert!(explicit.gait.path.is_some());
    for mode in [GaitMode::FixedFeet, GaitMode::Paper] {
        let (mut a, mut b) = (cfg.gait.clone(), explicit.gait.clone());
        a.mode = mode;
        b.mode = mode;
        let g0 = Gait::new(&cfg.robot, &a, &cfg.start, 3).unwrap();
        let g1 = Gait::new(&cfg.robot, &b, &cfg.start, 3).unwrap();
        assert!(!g1.turns());
        for k in 0..=1800 {
            let t = k as Real * 0.01;
            let (s0, mut s1) = (sample(&g0, t), sample(&g1, t));
            assert_eq!(s1.arc_length, 0.005 * t);
            s1.arc_length = s0.arc_length;
            assert_eq!(s0, s1, "{mode:?} at t = {t}");
        }
    }
}

/// An arc of a very large radius approaches the straight line with the
/// same (automatic) foothold rule: the joint angles differ by O(L^2 / R).
#[test]
fn an_arc_of_very_large_radius_approaches_the_straight_result() {
    let cfg = paper_robot();
    let o = cfg.start.body.xy();
    let up = Vec2::new(0.0, 1.0);
    let auto = Footholds::Auto { radius: 0.0 };
    let line = with_plan(
        &cfg,
        Path::line(o, up, 0.09).unwrap(),
        Heading::Tangent,
        auto,
    );
    let gl = plan(&line, 3);
    let mut last = Real::INFINITY;
    for r in [1e2, 1e4, 1e6] {
        let arc = Path::arc(o, up, r, 0.09 / r, Side::Left).unwrap();
        let ga = plan(&with_plan(&cfg, arc, Heading::Tangent, auto), 3);
        let mut worst: Real = 0.0;
        for k in 0..=180 {
            let t = k as Real * 0.1;
            let (a, b) = (sample(&gl, t), sample(&ga, t));
            for i in 0..LEGS {
                for j in 0..2 {
                    worst = worst.max((a.legs[i].pose.q[j] - b.legs[i].pose.q[j]).abs());
                    worst = worst.max((a.legs[i].qd[j] - b.legs[i].qd[j]).abs());
                }
            }
        }
        assert!(worst < 1e-1 / r, "R = {r}: differs by {worst}");
        assert!(worst < last);
        last = worst;
    }
    // With no search disc the automatic footholds on a line are the given ones.
    let given = plan(&cfg, 3);
    for i in 0..LEGS {
        for (a, b) in gl.footholds(i).iter().zip(given.footholds(i)) {
            assert!((a - b).norm() < 1e-15, "leg {}: {a} vs {b}", i + 1);
        }
    }
}

/// The trunk's heading, its rate and acceleration, the joint speeds and
/// accelerations (through the differential IK with the turning body) and
/// the body's velocity and acceleration against central differences,
/// along the 90-degree arc and a spline.
#[test]
fn heading_and_joint_rates_match_finite_differences_on_a_turning_path() {
    let arc = paper::arc90();
    let spline = paper::spline();
    for (name, cfg, cycles) in [("arc", &arc, 10), ("spline", &spline, 3)] {
        let g = plan(cfg, cycles);
        assert!(g.turns());
        let h = 1e-5;
        let mut checked = 0;
        let n = 400;
        for k in 1..n {
            let t = g.duration() * k as Real / n as Real;
            let (a, b, c) = (sample(&g, t - h), sample(&g, t), sample(&g, t + h));
            // A stencil across a stage boundary sees the LSPB's acceleration step.
            if a.stage != c.stage || (t / g.stage_time()).fract() < 1e-3 {
                continue;
            }
            let d = |x: Real, z: Real| (z - x) / (2.0 * h);
            let rate = d(a.heading, c.heading);
            let acc = d(a.heading_rate, c.heading_rate);
            assert!(
                (rate - b.heading_rate).abs() < 1e-9,
                "{name} t = {t}: rate {rate} vs {}",
                b.heading_rate
            );
            assert!(
                (acc - b.heading_acc).abs() < 1e-7,
                "{name} t = {t}: acc {acc} vs {}",
                b.heading_acc
            );
            let v = (c.body.xy() - a.body.xy()) / (2.0 * h);
            assert!(
                (v - b.body_vel).norm() < 1e-9,
                "{name} t = {t}: body velocity"
            );
            let acc_b = (c.body_vel - a.body_vel) / (2.0 * h);
            assert!(
                (acc_b - b.body_acc).norm() < 1e-7,
                "{name} t = {t}: body acceleration"
            );
            for i in 0..LEGS {
                // A foot's body-frame position and the joint angles agree (FK after IK).
                let leg = &g.robot().legs()[i];
                assert!((leg.foot(b.legs[i].pose.q) - b.legs[i].foot_body).norm() < 1e-12);
                // Its world position is the body's plus the turned body-frame one.
                let (sn, cs) = b.heading.sin_cos();
                let fb = b.legs[i].foot_body;
                let w = b.body.xy() + Vec2::new(cs * fb.x - sn * fb.y, sn * fb.x + cs * fb.y);
                assert!((w - b.legs[i].foot_world.xy()).norm() < 1e-12);
                for j in 0..2 {
                    let qd = d(a.legs[i].pose.q[j], c.legs[i].pose.q[j]);
                    let qdd = d(a.legs[i].qd[j], c.legs[i].qd[j]);
                    let (e1, e2) = ((qd - b.legs[i].qd[j]).abs(), (qdd - b.legs[i].qdd[j]).abs());
                    assert!(
                        e1 < 1e-7 * (1.0 + b.legs[i].qd[j].abs()),
                        "{name} t = {t} leg {} joint {}: qd {qd} vs {}",
                        i + 1,
                        j + 1,
                        b.legs[i].qd[j]
                    );
                    assert!(
                        e2 < 1e-5 * (1.0 + b.legs[i].qdd[j].abs()),
                        "{name} t = {t} leg {} joint {}: qdd {qdd} vs {}",
                        i + 1,
                        j + 1,
                        b.legs[i].qdd[j]
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > n / 2, "{name}: {checked} points checked");
        let end = sample(&g, g.duration());
        if name == "arc" {
            assert!(
                (end.heading - FRAC_PI_2).abs() < 1e-12,
                "the arc turns the trunk 90 deg"
            );
        }
    }
}

/// Every chosen foothold is inside its leg's workspace for the whole time
/// the foot is in support (every 1 ms), and the support feet stay on it.
#[test]
fn every_chosen_foothold_is_inside_its_workspace_for_its_whole_support_period() {
    for (name, cfg) in [("arc90", paper::arc90()), ("diagonal", paper::diagonal())] {
        let cycles = Gait::planned_cycles(&cfg.gait);
        assert_eq!(cycles, 10, "{name}");
        let g = plan(&cfg, cycles);
        let r = g.robot();
        let mut least = Real::INFINITY;
        let steps = (g.duration() * 1000.0).round() as usize;
        for k in 0..=steps {
            let t = k as Real * 1e-3;
            let s = sample(&g, t);
            for i in 0..LEGS {
                if s.legs[i].phase != Phase::Support {
                    continue;
                }
                let m = r.margin(i, s.legs[i].foot_body, g.branches()[i]);
                r.check_pose(i, s.legs[i].pose.q)
                    .unwrap_or_else(|e| panic!("{name}: t = {t}: {e}"));
                least = least.min(m);
                let on = (s.legs[i].foot_world.xy() - g.contact(i, t).unwrap()).norm();
                assert!(
                    on < 1e-12,
                    "{name}: t = {t}: leg {} support foot moved {on}",
                    i + 1
                );
            }
        }
        assert!(least > 0.0, "{name}: least margin {least}");
        // The search's own figure (at its samples) is no smaller than the
        // margin over every millisecond of the support.
        let searched = (0..LEGS)
            .flat_map(|i| g.foothold_margins(i).iter().copied())
            .fold(Real::INFINITY, Real::min);
        assert!(
            searched > 0.0 && searched < least + 2e-4,
            "{name}: {searched} vs {least}"
        );
        g.check(1e-3).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// The search maximises the least margin: no point of a 0.5 mm grid over
/// its disc does better than the chosen foothold, with the objective
/// recomputed here from the gait's own samples (support and swing).
#[test]
fn a_chosen_foothold_beats_every_point_of_a_fine_grid_over_its_disc() {
    let cfg = paper::arc90();
    let g = plan(&cfg, 2);
    let r = g.robot();
    let stage = g.stage_time();
    let radius = 0.015;
    let mut worst_gain: Real = Real::NEG_INFINITY;
    for i in 0..LEGS {
        let slot = cfg.gait.swing_order.iter().position(|&l| l == i).unwrap();
        let (lift, chosen) = (g.footholds(i)[0], g.footholds(i)[1]);
        let t0 = (slot + 1) as Real * stage;
        let t1 = (t0 + (LEGS - 1) as Real * stage).min(g.duration());
        let margin_at = |t: Real, f: Vec2| {
            let s = sample(&g, t);
            let (sn, cs) = s.heading.sin_cos();
            let d = f - s.body.xy();
            r.margin(
                i,
                Vec2::new(cs * d.x + sn * d.y, -sn * d.x + cs * d.y),
                g.branches()[i],
            )
        };
        let score = |f: Vec2| {
            let mut m = Real::INFINITY;
            let n = tripod_gait::FOOTHOLD_SUPPORT_SAMPLES;
            for k in 0..=n {
                m = m.min(margin_at(t0 + (t1 - t0) * k as Real / n as Real, f));
            }
            let n = tripod_gait::FOOTHOLD_SWING_SAMPLES;
            for k in 1..n {
                let tau = stage * k as Real / n as Real;
                let frac = g.swing_profile().sample(tau).q / cfg.gait.stroke;
                m = m.min(margin_at(t0 - stage + tau, lift + (f - lift) * frac));
            }
            m
        };
        let best = score(chosen);
        assert!(
            (best - g.foothold_margins(i)[0]).abs() < 1e-12,
            "leg {}",
            i + 1
        );
        let centre = g.nominal_foothold(i, 0);
        assert!((chosen - centre).norm() <= radius + 1e-12);
        for ix in -30..=30 {
            for iy in -30..=30 {
                let f = centre + Vec2::new(ix as Real, iy as Real) * 5e-4;
                if (f - centre).norm() <= radius {
                    worst_gain = worst_gain.max(score(f) - best);
                }
            }
        }
    }
    assert!(
        worst_gain < 1e-4,
        "a grid point beats a chosen foothold by {worst_gain} m"
    );
}

/// Turning on the spot: a path of zero length with a heading schedule in time.
#[test]
fn turning_on_the_spot_keeps_the_cg_and_turns_the_trunk() {
    let cfg = paper_robot();
    let spot = Path::spot(cfg.start.body.xy(), Vec2::new(0.0, 1.0)).unwrap();
    let sched =
        Heading::schedule(Along::Time, vec![(0.0, 0.0), (12.0, 15f64.to_radians())]).unwrap();
    let c = with_plan(&cfg, spot, sched, Footholds::Auto { radius: 0.015 });
    assert_eq!(Gait::planned_cycles(&c.gait), 2);
    let g = plan(&c, 2);
    g.check(1e-3).unwrap();
    let end = sample(&g, 12.0);
    assert!((end.body.xy() - cfg.start.body.xy()).norm() < 1e-15);
    assert!((end.heading - 15f64.to_radians()).abs() < 1e-15);
    assert_eq!(sample(&g, 6.0).body_vel, Vec2::zeros());
}

#[test]
fn path_errors_name_what_is_wrong() {
    let cfg = paper_robot();
    let o = cfg.start.body.xy();
    let up = Vec2::new(0.0, 1.0);
    let short = with_plan(
        &cfg,
        Path::line(o, up, 0.05).unwrap(),
        Heading::Fixed,
        Footholds::Given,
    );
    match Gait::new(&short.robot, &short.gait, &short.start, 2) {
        Err(e @ Error::PathTooShort { most: 1, .. }) => {
            assert!(e.to_string().contains("at most 1 cycle"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let arc = Path::arc(o, up, 0.2, 1.0, Side::Right).unwrap();
    let mut paper = with_plan(
        &cfg,
        arc.clone(),
        Heading::Tangent,
        Footholds::Auto { radius: 0.01 },
    );
    paper.gait.mode = GaitMode::Paper;
    assert!(matches!(
        Gait::new(&paper.robot, &paper.gait, &paper.start, 1),
        Err(Error::Path(_))
    ));
    let given = with_plan(&cfg, arc, Heading::Tangent, Footholds::Given);
    assert!(matches!(
        Gait::new(&given.robot, &given.gait, &given.start, 1),
        Err(Error::Path(_))
    ));
    let elsewhere = with_plan(
        &cfg,
        Path::line(o + up, up, 1.0).unwrap(),
        Heading::Fixed,
        Footholds::Given,
    );
    assert!(matches!(
        Gait::new(&elsewhere.robot, &elsewhere.gait, &elsewhere.start, 1),
        Err(Error::Path(_))
    ));
    let bad = with_plan(
        &cfg,
        Path::line(o, up, 1.0).unwrap(),
        Heading::Fixed,
        Footholds::Auto { radius: Real::NAN },
    );
    assert!(matches!(
        Gait::new(&bad.robot, &bad.gait, &bad.start, 1),
        Err(Error::Parameter { .. })
    ));
}

/// A turn too tight for the legs: the check names the arc length, the
/// time, the leg and the rule broken.
#[test]
fn a_path_the_legs_cannot_follow_fails_with_the_arc_length_and_the_rule() {
    let cfg = paper_robot();
    let o = cfg.start.body.xy();
    let arc = Path::arc(o, Vec2::new(0.0, 1.0), 0.02, 4.0, Side::Left).unwrap();
    let c = with_plan(
        &cfg,
        arc,
        Heading::Tangent,
        Footholds::Auto { radius: 0.015 },
    );
    let g = plan(&c, 2);
    match g.check(1e-3) {
        Err(Error::OnPath { s, cause }) => {
            let msg = Error::OnPath {
                s,
                cause: cause.clone(),
            }
            .to_string();
            assert!(s > 0.0 && s <= 0.06 + 1e-12, "{msg}");
            assert!(
                msg.starts_with(&format!("at s = {s:.4} m along the path: at t = ")),
                "{msg}"
            );
            assert!(
                matches!(*cause, Error::Pose { .. } | Error::BranchFlip { .. }),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
}
