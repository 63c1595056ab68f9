//! One leg, random geometry: FK against IK, the D-H chain, finite
//! differences, and the mirror symmetry of the two branches.

use crate::common::{angle_diff, leg_and_target, random_leg};
use proptest::prelude::*;
use std::f64::consts::PI;
use tripod_kinematics::{Branch, JointAngles, Leg, Real, Vec2};

/// A joint pair away from the knee singularities: `theta2` anywhere,
/// `|theta3|` in `[1e-3, pi - 1e-3]` on either side.
fn regular_q() -> impl Strategy<Value = JointAngles> {
    (-PI..=PI, 1e-3..(PI - 1e-3), any::<bool>())
        .prop_map(|(q2, q3, neg)| [q2, if neg { -q3 } else { q3 }])
}

/// Any joint pair.
fn any_q() -> impl Strategy<Value = JointAngles> {
    (-PI..=PI, -PI..=PI).prop_map(|(a, b)| [a, b])
}

fn joint_speeds() -> impl Strategy<Value = [Real; 2]> {
    (-5.0..5.0f64, -5.0..5.0f64).prop_map(|(a, b)| [a, b])
}

fn reach_scale(leg: &Leg) -> Real {
    leg.params().l1 + leg.params().l2
}

/// Reflects `p` about the line through `a` and `b`.
fn reflect(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let u = (b - a).normalize();
    let r = p - a;
    a + u * (2.0 * u.dot(&r)) - r
}

proptest! {
    /// The algebraic link directions of `ik_pose` equal the trigonometric ones
    /// of `pose(q)`, and the Jacobians at a pose equal those at angles.
    #[test]
    fn ik_pose_directions_match_the_trigonometric_pose((leg, target, _rho) in leg_and_target()) {
        for b in Branch::BOTH {
            let p = leg.ik_pose(target, b).unwrap();
            let t = leg.pose(p.q);
            prop_assert!((p.link1 - t.link1).norm() < 1e-12, "{:?} vs {:?}", p.link1, t.link1);
            prop_assert!((p.link2 - t.link2).norm() < 1e-12);
            prop_assert!((p.c3 - t.c3).abs() < 1e-12 && (p.s3 - t.s3).abs() < 1e-12);
            prop_assert!((leg.foot_at(&p) - target).norm() < 1e-12);
            prop_assert!((leg.jacobian_at(&p) - leg.jacobian(p.q)).norm() < 1e-12);
            let qd = [0.7, -1.3];
            prop_assert!((leg.jacobian_dot_at(&p, qd) - leg.jacobian_dot(p.q, qd)).norm() < 1e-12);
        }
    }

    /// Eqs. (2)-(3) then eq. (1): both branches land on the target, over the
    /// whole reach annulus, edges included, to 1e-12 m (positions are below
    /// 1 m, so this is a few thousand ulps of slack: the algebra is exact).
    #[test]
    fn fk_after_ik_returns_the_target_on_both_branches((leg, target, rho) in leg_and_target()) {
        let tol = 1e-12;
        let sols = leg.ik(target).unwrap();
        prop_assert_eq!(sols[0].branch, Branch::Positive);
        prop_assert_eq!(sols[1].branch, Branch::Negative);
        for sol in sols {
            let err = (leg.foot(sol.q) - target).norm();
            prop_assert!(
                err < tol,
                "{:?}: foot off target by {err:e} m (L1 {}, L2 {}, hip-to-foot {rho:e} m)",
                sol.branch,
                leg.params().l1,
                leg.params().l2
            );
            // The branch is the sign of theta3 (both coincide on the edges).
            prop_assert!(sol.branch.sign() * sol.q[1] >= 0.0 || sol.q[1].abs() == PI);
            for v in sol.q {
                prop_assert!(v > -PI && v <= PI, "angle {v} not wrapped");
            }
            prop_assert_eq!(leg.ik_branch(target, sol.branch).unwrap(), sol.q);
        }
    }

    /// Eq. (1) then eqs. (2)-(3): the IK on the branch the angles came from
    /// recovers them.
    ///
    /// Tolerance: the knee angle comes from `c3 = (d^2 - L1^2 - L2^2) /
    /// (2 L1 L2)`, whose round-off is `~eps (R + d)^2 / (L1 L2)` (R the hip
    /// offset, d the hip-to-foot distance: `d^2` is formed from the foot and
    /// hip in body coordinates); `theta3 = acos(c3)` amplifies it by
    /// `1 / |s3|`, and `theta2` inherits it through `phi` and the direction
    /// `atan2(d)` (round-off `eps R / d`). So the error is bounded by a small
    /// multiple of `eps * cond` with `cond` below; 64 eps leaves room for
    /// the dozen operations involved.
    #[test]
    fn ik_after_fk_recovers_the_angles_on_their_branch(leg in random_leg(), q in regular_q()) {
        let target = leg.foot(q);
        let branch = Branch::of(q);
        let back = leg.ik_branch(target, branch).unwrap();
        let p = leg.params();
        let d = (target - leg.hip()).norm();
        let s3 = q[1].sin().abs();
        let cond = (p.hip_offset + d + p.l1 + p.l2).powi(2) / (p.l1 * p.l2 * s3)
            + (p.hip_offset + d) / d;
        let tol = 64.0 * Real::EPSILON * cond;
        for j in 0..2 {
            let e = angle_diff(back[j], q[j]).abs();
            prop_assert!(e <= tol, "joint {}: {} vs {} (err {e:e}, tol {tol:e})", j + 1, back[j], q[j]);
        }
        prop_assert_eq!(Branch::of(back), branch);
    }

    /// The generic D-H chain of Table 1 (tripod-geometry) and the closed form
    /// agree on the hip, knee and foot (z = -h), to 1e-12 m.
    #[test]
    fn dh_chain_agrees_with_closed_form(leg in random_leg(), q in any_q()) {
        let chain = leg.chain();
        let tip = chain.tip_pose(&q).unwrap().translation.vector;
        prop_assert!((tip - leg.foot3(q)).norm() < 1e-12, "tip {tip} vs foot3 {}", leg.foot3(q));
        prop_assert_eq!(leg.foot3(q).z, -leg.params().height);
        let mut origins = Vec::new();
        chain
            .for_each_frame(&q, |_, pose| origins.push(pose.translation.vector))
            .unwrap();
        prop_assert_eq!(origins.len(), 4);
        let hip = leg.hip();
        let knee = leg.knee(q);
        prop_assert!((origins[1].xy() - hip).norm() < 1e-12 && origins[1].z == 0.0);
        prop_assert!((origins[2].xy() - knee).norm() < 1e-12 && origins[2].z == 0.0);
        // The knee is L1 from the hip, the foot L2 from the knee.
        prop_assert!(((knee - hip).norm() - leg.params().l1).abs() < 1e-12);
        prop_assert!(((leg.foot(q) - knee).norm() - leg.params().l2).abs() < 1e-12);
    }

    /// The planar Jacobian is d foot / d q (central differences, step 1e-6
    /// rad: truncation `h^2/6 * L = 2e-13 L`, round-off `eps L / h = 2e-10 L`,
    /// so 1e-7 relative to the reach `L` is a 500x margin), and it is the
    /// top-left block of the D-H chain's geometric Jacobian.
    #[test]
    fn jacobian_matches_finite_differences(leg in random_leg(), q in any_q()) {
        let h = 1e-6;
        let jac = leg.jacobian(q);
        let scale = reach_scale(&leg);
        for k in 0..2 {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let fd = (leg.foot(qp) - leg.foot(qm)) / (2.0 * h);
            let err = (jac.column(k) - fd).norm() / scale;
            prop_assert!(err < 1e-7, "column {k}: {err:e}");
        }
        let generic = leg.chain().jacobian(&q).unwrap();
        let block = generic.fixed_view::<2, 2>(0, 0).into_owned();
        prop_assert!((block - jac).abs().max() < 1e-12 * scale, "leg {jac} vs chain {block}");
    }

    /// `jacobian_dot(q, qd)` is dJ/dt along `q(t) = q + t qd` (central
    /// difference with a joint-space step of 1e-6 rad: the same tolerance
    /// argument as for the Jacobian, relative to `L |qd|`).
    #[test]
    fn jacobian_dot_matches_finite_differences(leg in random_leg(), q in any_q(), qd in joint_speeds()) {
        // A step of 1e-6 rad in joint space, whatever |qd|.
        let speed = qd[0].abs() + qd[1].abs();
        prop_assume!(speed > 0.0);
        let h = 1e-6 / speed;
        let qp = [q[0] + h * qd[0], q[1] + h * qd[1]];
        let qm = [q[0] - h * qd[0], q[1] - h * qd[1]];
        let fd = (leg.jacobian(qp) - leg.jacobian(qm)) / (2.0 * h);
        let jd = leg.jacobian_dot(q, qd);
        let scale = reach_scale(&leg) * speed;
        let err = (jd - fd).abs().max() / scale;
        prop_assert!(err < 1e-7, "Jdot {jd} vs fd {fd}: {err:e}");
    }

    /// The two branches are mirror images about the hip-foot line: the knees
    /// reflect into each other, the knee angles are opposite, and the hip
    /// angles are symmetric about the hip-foot direction.
    #[test]
    fn branches_are_mirror_images_about_the_hip_foot_line((leg, target, rho) in leg_and_target()) {
        let [pos, neg] = leg.ik(target).unwrap();
        if rho <= 1e-6 * reach_scale(&leg) {
            // On the hip itself (L1 == L2, inner edge) the line is undefined:
            // both knees are anywhere on the circle, both feet on the hip.
            prop_assert!((leg.foot(pos.q) - leg.foot(neg.q)).norm() < 1e-12);
            return Ok(());
        }
        let (kp, kn) = (leg.knee(pos.q), leg.knee(neg.q));
        let mirrored = reflect(kp, leg.hip(), target);
        prop_assert!((mirrored - kn).norm() < 1e-12, "knees {kp} and {kn} do not reflect");
        prop_assert!((pos.q[1] + neg.q[1]).abs() < 1e-12 || (pos.q[1].abs() - PI).abs() < 1e-12);
        let dir = target - leg.hip();
        let base = dir.y.atan2(dir.x) - leg.params().mount;
        prop_assert!(angle_diff(pos.q[0] - base, base - neg.q[0]).abs() < 1e-9);
    }
}

/// Away from the edges the two branches are distinct (knee on either side
/// of the hip-foot line) and on the outer edge they coincide.
#[test]
fn branches_differ_inside_and_coincide_on_the_outer_edge() {
    let leg = crate::common::paper_leg(1);
    let dir = Vec2::new(0.3f64.cos(), 0.3f64.sin());
    let inside = leg.hip() + dir * 0.07;
    let [pos, neg] = leg.ik(inside).unwrap();
    assert!(pos.q[1] > 0.1 && neg.q[1] < -0.1);
    let side = |k: Vec2| {
        let r = k - leg.hip();
        dir.x * r.y - dir.y * r.x
    };
    // Positive bends the knee counter-clockwise from link 1 to link 2, so the
    // knee lies clockwise (to the right) of the hip-foot line.
    assert!(side(leg.knee(pos.q)) < 0.0 && side(leg.knee(neg.q)) > 0.0);
    let edge = leg.hip() + dir * 0.1;
    let [pos, neg] = leg.ik(edge).unwrap();
    assert!((pos.q[0] - neg.q[0]).abs() < 1e-7 && (pos.q[1] - neg.q[1]).abs() < 1e-7);
    assert!((leg.foot(pos.q) - edge).norm() < 1e-12);
}

#[test]
fn branch_of_and_names() {
    assert_eq!(Branch::of([0.0, 0.5]), Branch::Positive);
    assert_eq!(Branch::of([0.0, -0.5]), Branch::Negative);
    assert_eq!(Branch::of([0.0, 0.0]), Branch::Positive);
    assert_eq!(Branch::Positive.to_string(), "positive");
    assert_eq!(Branch::Negative.to_string(), "negative");
    assert_eq!(Branch::Positive.sign(), 1.0);
    assert_eq!(Branch::Negative.sign(), -1.0);
}

/// Regression: near the inner edge of the annulus with (nearly) equal links
/// the round trip FK(IK(p)) drifts from `p` by about `eps (L1^2 + L2^2) / d`
/// (d the hip-to-foot distance): eq. (2) forms `c3 = (d^2 - L1^2 - L2^2) /
/// (2 L1 L2)` by a cancelling subtraction, so `1 + c3` (and with it the
/// folded knee angle and the foot's distance from the hip) keeps only a
/// fraction `d^2 / L^2` of its digits. The factored forms `1 + c3 = (d -
/// |L1-L2|)(d + |L1-L2|) / (2 L1 L2)` and `1 - c3 = (L1+L2-d)(L1+L2+d) /
/// (2 L1 L2)` keep them all (a Python check of that form over 200 000 such
/// targets stays below 3e-16 m).
#[test]
fn ik_keeps_precision_near_the_inner_edge_with_equal_links() {
    use tripod_kinematics::{JointLimit, LegParams};
    for (l1, l2, d) in [
        (0.2, 0.2, 1e-7),
        (0.05, 0.05, 1e-6),
        (0.2, 0.2, 2e-9),
        (0.1, 0.1 + 1e-9, 2e-9),
    ] {
        let leg = Leg::new(LegParams {
            id: 1,
            mount: 0.3,
            hip_offset: 0.03,
            l1,
            l2,
            height: 0.05,
            limits: [JointLimit::symmetric(PI), JointLimit::symmetric(PI)],
        })
        .unwrap();
        let target = leg.hip() + Vec2::new(0.6f64.cos(), 0.6f64.sin()) * d;
        for sol in leg.ik(target).unwrap() {
            let err = (leg.foot(sol.q) - target).norm();
            assert!(
                err < 1e-12,
                "L1 {l1}, L2 {l2}, d {d:e}, {}: foot off target by {err:e} m",
                sol.branch
            );
        }
    }
}
