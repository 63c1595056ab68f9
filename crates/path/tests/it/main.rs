//! Tests of tripod-path: shapes, arc length, derivatives by finite differences.

use approx::assert_relative_eq;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use tripod_path::{Along, Heading, Path, Side, Vec2};

/// Central differences of the point, angle and curvature against the
/// tangent, curvature and curvature rate, at `s`.
fn check_derivatives(path: &Path, s: f64, tol: f64) {
    let h = 1e-5;
    let (a, b, c) = (path.point(s - h), path.point(s), path.point(s + h));
    let dp = (c.p - a.p) / (2.0 * h);
    assert!(
        (dp - b.tangent).norm() < tol,
        "tangent at s = {s}: {dp} vs {}",
        b.tangent
    );
    let da = (c.angle - a.angle) / (2.0 * h);
    assert!(
        (da - b.curvature).abs() < tol * (1.0 + b.curvature.abs()),
        "curvature at s = {s}: {da} vs {}",
        b.curvature
    );
    let dk = (c.curvature - a.curvature) / (2.0 * h);
    assert!(
        (dk - b.curvature_rate).abs() < 1e3 * tol * (1.0 + b.curvature_rate.abs()),
        "curvature rate at s = {s}: {dk} vs {}",
        b.curvature_rate
    );
    assert!((b.tangent.norm() - 1.0).abs() < 1e-12);
    assert!((b.tangent - Vec2::new(b.angle.cos(), b.angle.sin())).norm() < 1e-12);
}

#[test]
fn a_line_is_start_plus_direction_times_s() {
    let l = Path::line(Vec2::new(0.1, 0.2), Vec2::new(3.0, 4.0), 1.0).unwrap();
    let p = l.point(0.5);
    assert_eq!(p.p, Vec2::new(0.1, 0.2) + Vec2::new(0.6, 0.8) * 0.5);
    assert_eq!(p.curvature, 0.0);
    assert_eq!(l.length(), 1.0);
}

#[test]
fn an_arc_ends_where_geometry_says_and_its_derivatives_agree() {
    for side in [Side::Left, Side::Right] {
        let r = 0.3;
        let a = Path::arc(Vec2::new(1.0, 2.0), Vec2::new(1.0, 0.0), r, FRAC_PI_2, side).unwrap();
        assert_relative_eq!(a.length(), r * FRAC_PI_2, epsilon = 1e-15);
        let end = a.point(a.length());
        let sign = if side == Side::Left { 1.0 } else { -1.0 };
        assert!((end.p - Vec2::new(1.0 + r, 2.0 + sign * r)).norm() < 1e-14);
        assert!((end.tangent - Vec2::new(0.0, sign)).norm() < 1e-14);
        assert_relative_eq!(end.angle, sign * FRAC_PI_2, epsilon = 1e-14);
        for k in 1..10 {
            check_derivatives(&a, a.length() * k as f64 / 10.0, 1e-8);
        }
    }
}

#[test]
fn a_polyline_blends_its_corners_tangentially() {
    let pts = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.0, 0.2),
        Vec2::new(0.2, 0.4),
        Vec2::new(0.2, 0.7),
    ];
    let r = 0.05;
    let p = Path::polyline(&pts, r).unwrap();
    // Two 45-degree corners: each saves 2 r tan(pi/8) and adds r pi/4.
    let straight = 0.2 + (0.08_f64).sqrt() + 0.3;
    let expect = straight - 2.0 * (2.0 * r * (PI / 8.0).tan()) + 2.0 * r * PI / 4.0;
    assert_relative_eq!(p.length(), expect, epsilon = 1e-14);
    assert_eq!(p.pieces(), 5);
    // Tangent continuous along the whole path, heading back to +y at the end.
    let mut prev = p.point(0.0);
    for k in 1..=2000 {
        let here = p.point(p.length() * k as f64 / 2000.0);
        assert!(
            (here.tangent - prev.tangent).norm() < 0.01,
            "tangent jumps at sample {k}"
        );
        assert!((here.p - prev.p).norm() <= p.length() / 2000.0 + 1e-12);
        prev = here;
    }
    assert!((prev.p - pts[3]).norm() < 1e-14);
    assert_relative_eq!(prev.angle, FRAC_PI_2, epsilon = 1e-14);
}

#[test]
fn a_polyline_refuses_overlapping_blends_and_reversals() {
    let pts = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.0, 0.02),
        Vec2::new(0.2, 0.02),
    ];
    assert!(matches!(
        Path::polyline(&pts, 0.05),
        Err(tripod_path::Error::Blend { .. })
    ));
    let back = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.0, 0.2),
        Vec2::new(0.0, 0.1),
    ];
    assert!(matches!(
        Path::polyline(&back, 0.01),
        Err(tripod_path::Error::Waypoint { index: 2, .. })
    ));
    let same = [Vec2::new(0.0, 0.0), Vec2::new(0.0, 0.0)];
    assert!(Path::polyline(&same, 0.01).is_err());
    assert!(Path::polyline(&pts, f64::NAN).is_err());
    assert!(Path::polyline(&pts[..1], 0.01).is_err());
}

#[test]
fn a_spline_passes_its_waypoints_and_its_arc_length_matches_a_fine_polyline() {
    let pts = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.05, 0.1),
        Vec2::new(0.0, 0.2),
        Vec2::new(0.1, 0.35),
    ];
    let sp = Path::spline(&pts).unwrap();
    // Waypoints lie on the path at the accumulated piece lengths.
    let mut found = 0;
    for w in &pts {
        let n = 20000;
        let best = (0..=n)
            .map(|k| (sp.point(sp.length() * k as f64 / n as f64).p - w).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(best < 1e-4 * 2.0, "waypoint {w} not on the spline ({best})");
        found += 1;
    }
    assert_eq!(found, 4);
    assert!((sp.point(0.0).p - pts[0]).norm() < 1e-15);
    assert!((sp.point(sp.length()).p - pts[3]).norm() < 1e-12);
    // Arc length: the chord sum over 20000 equal-s steps equals s (each
    // chord is shorter than its arc by O(h^3)).
    let n = 20000;
    let mut chord = 0.0;
    for k in 0..n {
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        chord += (sp.point(sp.length() * b).p - sp.point(sp.length() * a).p).norm();
    }
    assert_relative_eq!(chord, sp.length(), max_relative = 1e-8);
    for k in 1..40 {
        check_derivatives(&sp, sp.length() * k as f64 / 40.0, 1e-7);
    }
}

#[test]
fn a_spot_has_zero_length() {
    let p = Path::spot(Vec2::new(0.0, 0.1), Vec2::new(0.0, 1.0)).unwrap();
    assert_eq!(p.length(), 0.0);
    assert_eq!(p.point(1.0).p, Vec2::new(0.0, 0.1));
}

fn check_heading(h: &Heading, path: &Path, speed: f64, t: f64) {
    let dt = 1e-5;
    let at = |t: f64| h.at(path, speed * t, speed, t);
    let (a, b, c) = (at(t - dt), at(t), at(t + dt));
    // A cubic spline is C2: kappa' (so the acceleration of a tangent
    // heading) steps at a waypoint; a stencil across one is skipped.
    if (c.acc - a.acc).abs() > 1e-3 * (1.0 + b.acc.abs()) {
        return;
    }
    let rate = (c.psi - a.psi) / (2.0 * dt);
    let acc = (c.rate - a.rate) / (2.0 * dt);
    assert!(
        (rate - b.rate).abs() < 1e-8 * (1.0 + b.rate.abs()),
        "rate at t = {t}: {rate} vs {}",
        b.rate
    );
    assert!(
        (acc - b.acc).abs() < 1e-6 * (1.0 + b.acc.abs()),
        "acc at t = {t}: {acc} vs {}",
        b.acc
    );
}

#[test]
fn heading_derivatives_match_finite_differences() {
    let sp = Path::spline(&[
        Vec2::new(0.0, 0.0),
        Vec2::new(0.05, 0.1),
        Vec2::new(0.0, 0.2),
    ])
    .unwrap();
    let v = 0.005;
    let t_end = sp.length() / v;
    for k in 1..50 {
        check_heading(&Heading::Tangent, &sp, v, t_end * k as f64 / 50.0);
    }
    let arc = Path::arc(
        Vec2::zeros(),
        Vec2::new(0.0, 1.0),
        0.2,
        FRAC_PI_2,
        Side::Right,
    )
    .unwrap();
    let tan = Heading::Tangent.at(&arc, 0.1, v, 20.0);
    assert_relative_eq!(tan.psi, -0.5, epsilon = 1e-14);
    assert_relative_eq!(tan.rate, -v / 0.2, epsilon = 1e-15);
    let sched = Heading::schedule(Along::Time, vec![(0.0, 0.0), (6.0, 0.3), (12.0, -0.1)]).unwrap();
    let spot = Path::spot(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap();
    for k in 1..60 {
        check_heading(&sched, &spot, 0.0, 12.0 * k as f64 / 60.0 + 0.013);
    }
    assert_eq!(sched.at(&spot, 0.0, 0.0, 6.0).psi, 0.3);
    assert_eq!(sched.at(&spot, 0.0, 0.0, 6.0).rate, 0.0);
    assert_eq!(sched.at(&spot, 0.0, 0.0, 99.0).psi, -0.1);
    let by_s = Heading::schedule(Along::Arc, vec![(0.0, 0.0), (0.3, 1.0)]).unwrap();
    for k in 1..30 {
        check_heading(&by_s, &arc, v, 60.0 * k as f64 / 30.0 + 0.01);
    }
}

#[test]
fn bad_schedules_are_refused() {
    assert!(Heading::schedule(Along::Time, vec![]).is_err());
    assert!(Heading::schedule(Along::Time, vec![(1.0, 0.0), (1.0, 0.1)]).is_err());
    assert!(Heading::schedule(Along::Time, vec![(0.0, f64::NAN)]).is_err());
    assert!(Heading::schedule(Along::Arc, vec![(f64::INFINITY, 0.0)]).is_err());
}

proptest! {
    #[test]
    fn arcs_of_any_size_have_consistent_derivatives(r in 0.01f64..10.0, sweep in 0.05f64..6.0, left in any::<bool>(), frac in 0.05f64..0.95, ang in -3.0f64..3.0) {
        let side = if left { Side::Left } else { Side::Right };
        let a = Path::arc(Vec2::new(0.2, -0.1), Vec2::new(ang.cos(), ang.sin()), r, sweep, side).unwrap();
        check_derivatives(&a, a.length() * frac, 1e-7);
        let p = a.point(a.length() * frac);
        // The point stays on the circle through the start.
        let c = Vec2::new(0.2, -0.1) + tripod_path::perp(Vec2::new(ang.cos(), ang.sin())) * (if left { r } else { -r });
        prop_assert!(((p.p - c).norm() - r).abs() < 1e-12 * (1.0 + r));
    }

    #[test]
    fn splines_through_random_waypoints_have_consistent_derivatives(
        dx in proptest::collection::vec(-0.05f64..0.05, 3..6),
        frac in 0.02f64..0.98,
    ) {
        let mut pts = vec![Vec2::zeros()];
        for (k, x) in dx.iter().enumerate() {
            pts.push(Vec2::new(*x, 0.1 * (k + 1) as f64));
        }
        let sp = Path::spline(&pts).unwrap();
        check_derivatives(&sp, sp.length() * frac, 1e-6);
    }
}
