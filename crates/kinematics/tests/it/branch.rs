//! The `Auto` branch rule of `Robot::select_branch`: a feasible branch, the
//! one that keeps the larger clearance, `Positive` on a tie.

use crate::common::{hip_offset, paper_robot, paper_workspace, rotate};
use proptest::prelude::*;
use std::f64::consts::PI;
use tripod_kinematics::{
    Branch, BranchChoice, Error, JointAngles, JointLimit, LEGS, Leg, LegParams, Real, Robot, Vec2,
};

/// Clearance of leg `i` of the paper's robot at `q`, written out: the least,
/// over knee and foot, of the distance outside the trunk side and inside the
/// 120 deg sector (boundaries at mount -+ 60 deg), m.
fn paper_clearance(i: usize, q: JointAngles) -> Real {
    let m = [30.0f64, 150.0, 270.0][i].to_radians();
    let u = |a: Real| Vec2::new(a.cos(), a.sin());
    let knee = u(m) * hip_offset() + u(m + q[0]) * 0.04;
    let foot = knee + u(m + q[0] + q[1]) * 0.06;
    [knee, foot]
        .into_iter()
        .map(|p| {
            let trunk = p.dot(&u(m)) - hip_offset();
            let cw = rotate(p, -(m - PI / 3.0)).y;
            let ccw = -rotate(p, -(m + PI / 3.0)).y;
            trunk.min(cw).min(ccw)
        })
        .fold(Real::INFINITY, Real::min)
}

fn other(b: Branch) -> Branch {
    match b {
        Branch::Positive => Branch::Negative,
        Branch::Negative => Branch::Positive,
    }
}

/// Checks the `Auto` rule on leg `i` of `robot` for a foot at `target`.
fn check_auto(robot: &Robot, i: usize, target: Vec2) -> Result<(), TestCaseError> {
    let pos = robot.solve(i, target, Branch::Positive);
    let neg = robot.solve(i, target, Branch::Negative);
    match robot.select_branch(i, target, BranchChoice::Auto) {
        Ok(b) => {
            let q = robot.solve(i, target, b);
            prop_assert!(q.is_ok(), "Auto chose infeasible {b}: {q:?}");
            if let Ok(q_other) = robot.solve(i, target, other(b)) {
                let c = robot.clearance_of(i, q.unwrap());
                let c_other = robot.clearance_of(i, q_other);
                prop_assert!(
                    c >= c_other - 1e-12,
                    "{b} keeps {c} < {} keeps {c_other}",
                    other(b)
                );
                if (c - c_other).abs() <= 1e-12 {
                    prop_assert_eq!(b, Branch::Positive, "a tie goes to positive");
                }
            }
        }
        Err(Error::NoFeasibleBranch {
            leg,
            positive,
            negative,
        }) => {
            prop_assert_eq!(leg, i + 1);
            prop_assert_eq!(&Err(*positive), &pos);
            prop_assert_eq!(&Err(*negative), &neg);
        }
        Err(e) => prop_assert!(false, "unexpected error {e:?}"),
    }
    // A fixed choice is feasible exactly when that branch is.
    for (b, r) in [(Branch::Positive, &pos), (Branch::Negative, &neg)] {
        let fixed = robot.select_branch(i, target, BranchChoice::Fixed(b));
        prop_assert_eq!(fixed.is_ok(), r.is_ok());
        if let (Err(e), Err(f)) = (fixed, r) {
            prop_assert_eq!(&e, f);
        }
    }
    Ok(())
}

/// A foot inside leg `i`'s reach annulus (paper lengths).
fn paper_target() -> impl Strategy<Value = (usize, Vec2)> {
    (0..LEGS, 0.02..0.1f64, -PI..PI).prop_map(|(i, rho, psi)| {
        let m = [30.0f64, 150.0, 270.0][i].to_radians();
        let hip = Vec2::new(m.cos(), m.sin()) * hip_offset();
        (i, hip + Vec2::new(psi.cos(), psi.sin()) * rho)
    })
}

/// A robot with random mounting angles (gaps between neighbours from 30 to
/// 149 deg, so that the trunk's side lines close a triangle) and random
/// link lengths, the paper's limits and workspace rule.
fn random_robot() -> impl Strategy<Value = Robot> {
    let deg = |d: Real| d.to_radians();
    // g1 >= 62 deg leaves room for g2 and the third gap 360 - g1 - g2
    // within [30, 149] deg.
    (deg(62.0)..deg(149.0))
        .prop_flat_map(move |g1| {
            let lo = deg(30.0).max(deg(211.0) - g1);
            let hi = deg(149.0).min(deg(330.0) - g1);
            (-PI..PI, Just(g1), lo..hi)
        })
        .prop_flat_map(|(m0, g1, g2)| {
            (
                Just(m0),
                Just(g1),
                Just(g2),
                0.0..0.1f64,
                prop::array::uniform::<_, LEGS>((0.01..0.1f64, 0.01..0.1f64)),
            )
        })
        .prop_map(|(m0, g1, g2, r, lengths)| {
            let mounts = [m0, m0 + g1, m0 + g1 + g2];
            let legs: [Leg; LEGS] = std::array::from_fn(|k| {
                Leg::new(LegParams {
                    id: k + 1,
                    mount: mounts[k],
                    hip_offset: r,
                    l1: lengths[k].0,
                    l2: lengths[k].1,
                    height: 0.05,
                    limits: [
                        JointLimit::symmetric(PI / 2.0),
                        JointLimit::symmetric(170f64.to_radians()),
                    ],
                })
                .unwrap()
            });
            Robot::new(legs, paper_workspace()).unwrap()
        })
}

proptest! {
    /// `clearance_of` is the clearance written out from the paper's geometry.
    #[test]
    fn clearance_of_matches_independent_clearance(i in 0..LEGS, q2 in -PI..PI, q3 in -PI..PI) {
        let got = paper_robot().clearance_of(i, [q2, q3]);
        let want = paper_clearance(i, [q2, q3]);
        prop_assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }

    #[test]
    fn auto_picks_a_feasible_branch_with_the_larger_clearance((i, target) in paper_target()) {
        check_auto(&paper_robot(), i, target)?;
    }

    #[test]
    fn auto_rule_holds_on_random_robots(
        robot in random_robot(),
        i in 0..LEGS,
        f in 0.0..=1.0f64,
        psi in -PI..PI,
    ) {
        let leg = &robot.legs()[i];
        let (min, max) = leg.reach();
        let target = leg.hip() + Vec2::new(psi.cos(), psi.sin()) * (min + f * (max - min));
        check_auto(&robot, i, target)?;
    }
}

/// The paper's first foot is feasible on both branches; the negative branch
/// keeps more clearance (0.0204 m against 0.0187 m), so `Auto` picks it. By
/// the mirror symmetry leg 2 picks positive.
#[test]
fn auto_on_the_paper_feet() {
    let robot = paper_robot();
    let feet = crate::common::paper_feet();
    for (i, want) in [(0, Branch::Negative), (1, Branch::Positive)] {
        let [cp, cn] =
            Branch::BOTH.map(|b| paper_clearance(i, robot.solve(i, feet[i], b).unwrap()));
        assert!((cp - cn).abs() > 1e-3, "{cp} {cn}");
        let larger = if cn > cp {
            Branch::Negative
        } else {
            Branch::Positive
        };
        assert_eq!(larger, want);
        assert_eq!(
            robot.select_branch(i, feet[i], BranchChoice::Auto).unwrap(),
            want
        );
    }
}

/// Leg `i`'s sector boundaries for arbitrary mounts, computed here: sort the
/// mounting angles around the circle; the boundaries are half-way to the
/// neighbours before and after. Returns (cw, ccw) boundary angles, rad.
fn sector_bounds(robot: &Robot, i: usize) -> (Real, Real) {
    let m: Vec<Real> = robot
        .legs()
        .iter()
        .map(|l| l.params().mount.rem_euclid(2.0 * PI))
        .collect();
    let ahead = |j: usize| (m[j] - m[i]).rem_euclid(2.0 * PI);
    let others: Vec<usize> = (0..LEGS).filter(|&j| j != i).collect();
    let ccw_gap = others
        .iter()
        .map(|&j| ahead(j))
        .fold(Real::INFINITY, Real::min);
    let cw_gap = others
        .iter()
        .map(|&j| 2.0 * PI - ahead(j))
        .fold(Real::INFINITY, Real::min);
    (m[i] - cw_gap / 2.0, m[i] + ccw_gap / 2.0)
}

proptest! {
    /// For uneven mounts too, `clearance_of` is the least distance of knee
    /// and foot outside the trunk side and inside the sector between the
    /// bisectors to the neighbouring mounts, and the trunk corners lie on
    /// both adjacent side lines and enclose the centroid.
    #[test]
    fn sectors_and_corners_of_random_robots(robot in random_robot(), i in 0..LEGS, q2 in -PI..PI, q3 in -PI..PI) {
        let leg = &robot.legs()[i];
        let (cw, ccw) = sector_bounds(&robot, i);
        let q = [q2, q3];
        let want = [leg.knee(q), leg.foot(q)]
            .into_iter()
            .map(|p| {
                let trunk = p.dot(&leg.mount_dir()) - leg.params().hip_offset;
                trunk.min(rotate(p, -cw).y).min(-rotate(p, -ccw).y)
            })
            .fold(Real::INFINITY, Real::min);
        let got = robot.clearance_of(i, q);
        prop_assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        let corners = robot.trunk_corners();
        prop_assert!(crate::common::inside_triangle(&corners, Vec2::zeros(), 1e-15));
        for c in corners {
            let on_sides = robot
                .legs()
                .iter()
                .filter(|l| (c.dot(&l.mount_dir()) - l.params().hip_offset).abs() < 1e-12)
                .count();
            prop_assert!(on_sides >= 2, "corner {c} lies on {on_sides} side lines");
        }
    }
}

proptest! {
    /// `Robot::margin` is positive where `Robot::solve` (IK and
    /// `check_pose`) accepts the foot and negative where it refuses it.
    #[test]
    fn margin_sign_is_check_pose(i in 0..LEGS, x in -0.2f64..0.2, y in -0.2f64..0.2, positive in any::<bool>()) {
        let r = paper_robot();
        let branch = if positive { Branch::Positive } else { Branch::Negative };
        let p = Vec2::new(x, y);
        let m = r.margin(i, p, branch);
        let ok = r.solve(i, p, branch).is_ok();
        prop_assert!(m.is_finite());
        if m > 1e-12 {
            prop_assert!(ok, "margin {m} but the pose fails: {:?}", r.solve(i, p, branch));
        }
        if m < -1e-12 {
            prop_assert!(!ok, "margin {m} but the pose passes");
        }
    }
}

#[test]
fn margin_of_the_paper_feet_is_positive_and_nan_is_refused() {
    let r = paper_robot();
    for (i, f) in crate::common::paper_feet().iter().enumerate() {
        let b = r.select_branch(i, *f, BranchChoice::Auto).unwrap();
        assert!(r.margin(i, *f, b) > 0.0, "leg {}", i + 1);
    }
    assert_eq!(
        r.margin(0, Vec2::new(Real::NAN, 0.0), Branch::Positive),
        Real::NEG_INFINITY
    );
    // Far out of reach: negative by about the distance beyond the reach.
    let far = r.legs()[0].hip() + Vec2::new(0.2, 0.0);
    assert!((r.margin(0, far, Branch::Positive) + 0.1).abs() < 1e-12);
}
