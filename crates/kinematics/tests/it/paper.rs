//! The paper's robot (Section 5): mounts 30, 150, 270 deg, hip offset
//! `a / (2 sqrt 3)` with `a = 0.12` m, L1 0.04 m, L2 0.06 m, h 0.05 m, hip
//! +-90 deg, knee +-170 deg, clearance 2 mm, singularity margin 5 deg.

use crate::common::{
    CLEARANCE, H, L1, L2, SIDE, angle_diff, hip_offset, margin, paper_feet, paper_robot, rotate,
};
use proptest::prelude::*;
use std::f64::consts::PI;
use tripod_geometry::math::nalgebra::Vector3;
use tripod_kinematics::{Branch, BranchChoice, JointAngles, LEGS, Real, Vec2, Vec3};

const MOUNTS_DEG: [Real; LEGS] = [30.0, 150.0, 270.0];

fn mount(i: usize) -> Real {
    MOUNTS_DEG[i].to_radians()
}

fn hip(i: usize) -> Vec2 {
    Vec2::new(mount(i).cos(), mount(i).sin()) * hip_offset()
}

/// Independent IK by the law of cosines: the interior knee angle `gamma`
/// (`d^2 = L1^2 + L2^2 - 2 L1 L2 cos gamma`) gives `theta3 = +-(pi - gamma)`,
/// and the angle `beta` at the hip between link 1 and the hip-foot line
/// (`L2^2 = L1^2 + d^2 - 2 L1 d cos beta`) gives `theta2 = atan2(d) - theta1
/// -+ beta`: on the positive branch link 1 lies clockwise of the hip-foot
/// line. `None` when out of reach.
fn hand_ik(i: usize, target: Vec2, branch: Branch) -> Option<JointAngles> {
    let d = target - hip(i);
    let dist = d.norm();
    if !((L2 - L1)..=(L1 + L2)).contains(&dist) {
        return None;
    }
    let gamma = ((L1 * L1 + L2 * L2 - dist * dist) / (2.0 * L1 * L2))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((L1 * L1 + dist * dist - L2 * L2) / (2.0 * L1 * dist))
        .clamp(-1.0, 1.0)
        .acos();
    let s = branch.sign();
    let q2 = d.y.atan2(d.x) - mount(i) - s * beta;
    let q3 = s * (PI - gamma);
    Some([angle_diff(q2, 0.0), q3])
}

/// The smallest slack of the workspace rule for leg `i` at `q`, written out
/// from the paper's geometry: joint limits (rad), distance from the knee
/// singularities less the margin (rad), and for knee and foot the distance
/// outside the leg's trunk side and inside its 120 deg sector (boundaries at
/// mount -+ 60 deg) less the clearance (m). Feasible iff `>= 0`.
fn slack(i: usize, q: JointAngles) -> Real {
    let m = mount(i);
    let knee = hip(i) + Vec2::new((m + q[0]).cos(), (m + q[0]).sin()) * L1;
    let foot = knee + Vec2::new((m + q[0] + q[1]).cos(), (m + q[0] + q[1]).sin()) * L2;
    let mut s = (PI / 2.0 - q[0].abs()).min(170f64.to_radians() - q[1].abs());
    s = s.min(q[1].abs().min(PI - q[1].abs()) - margin());
    let sixty = PI / 3.0;
    for p in [knee, foot] {
        let trunk = p.dot(&Vec2::new(m.cos(), m.sin())) - hip_offset() - CLEARANCE;
        let inside_cw = rotate(p, -(m - sixty)).y - CLEARANCE;
        let inside_ccw = -rotate(p, -(m + sixty)).y - CLEARANCE;
        s = s.min(trunk).min(inside_cw).min(inside_ccw);
    }
    s
}

/// A foot target around leg `i`'s hip, a little beyond the annulus both ways.
fn around_hip() -> impl Strategy<Value = (usize, Vec2)> {
    (0..LEGS, 0.015..0.105f64, -PI..PI)
        .prop_map(|(i, rho, psi)| (i, hip(i) + Vec2::new(psi.cos(), psi.sin()) * rho))
}

fn branch() -> impl Strategy<Value = Branch> {
    prop_oneof![Just(Branch::Positive), Just(Branch::Negative)]
}

/// Whether the independent rule calls the foot feasible, or `None` when it
/// lies within 1e-9 of a threshold (a tie round-off may decide either way).
fn expected_feasible(i: usize, target: Vec2, b: Branch) -> Option<bool> {
    let dist = (target - hip(i)).norm();
    if (dist - (L1 + L2)).abs() < 1e-9 || (dist - (L2 - L1)).abs() < 1e-9 {
        return None;
    }
    match hand_ik(i, target, b) {
        None => Some(false),
        Some(q) => {
            let s = slack(i, q);
            (s.abs() > 1e-9).then_some(s > 0.0)
        }
    }
}

#[test]
fn initial_feet_are_reachable_on_at_least_one_branch() {
    let robot = paper_robot();
    for (i, foot) in paper_feet().into_iter().enumerate() {
        let feasible: Vec<Branch> = Branch::BOTH
            .into_iter()
            .filter(|&b| robot.is_reachable(i, foot, b))
            .collect();
        assert!(
            !feasible.is_empty(),
            "leg {}: foot {foot} unreachable",
            i + 1
        );
        for &b in &feasible {
            let q = robot.solve(i, foot, b).unwrap();
            assert!((robot.legs()[i].foot(q) - foot).norm() < 1e-12);
            assert!(slack(i, q) >= 0.0, "leg {} {b}: {q:?}", i + 1);
        }
        let auto = robot.select_branch(i, foot, BranchChoice::Auto).unwrap();
        assert!(feasible.contains(&auto));
    }
}

/// Leg 1's IK of the foot (0.09, 0.05) against the law of cosines, and
/// against the figures that hand computation gives: d = 0.0683224 m,
/// positive branch (-62.2078, 96.3640) deg, negative (59.3583, -96.3640) deg.
#[test]
fn leg1_ik_matches_law_of_cosines() {
    let robot = paper_robot();
    let leg = &robot.legs()[0];
    let foot = paper_feet()[0];
    assert!(((foot - leg.hip()).norm() - 0.068_322_391_6).abs() < 1e-10);
    for (b, deg) in [
        (Branch::Positive, [-62.207_782, 96.363_966]),
        (Branch::Negative, [59.358_348, -96.363_966]),
    ] {
        let q = leg.ik_branch(foot, b).unwrap();
        let hand = hand_ik(0, foot, b).unwrap();
        for j in 0..2 {
            assert!(
                angle_diff(q[j], hand[j]).abs() < 1e-12,
                "{b} joint {}: {q:?} vs {hand:?}",
                j + 1
            );
            assert!((q[j].to_degrees() - deg[j]).abs() < 1e-5, "{b}: {q:?}");
        }
    }
}

proptest! {
    /// `Robot::solve` (IK plus `check_pose`) agrees with the workspace rule
    /// written out independently, for random feet around each hip and both
    /// branches, so in particular a foot or knee in a neighbour's sector or
    /// in the trunk is refused.
    #[test]
    fn workspace_rule_matches_independent_rule((i, target) in around_hip(), b in branch()) {
        let got = paper_robot().is_reachable(i, target, b);
        if let Some(expected) = expected_feasible(i, target, b) {
            prop_assert_eq!(got, expected, "leg {} {} at {}: {:?}", i + 1, b, target,
                paper_robot().solve(i, target, b));
        }
    }

    /// The robot has the symmetry of its trunk: turning a foot by 120 deg
    /// moves it to the next leg on the same branch, and mirroring it in
    /// x -> -x swaps legs 1 and 2 (leg 3 maps to itself) and swaps branches.
    #[test]
    fn reachability_has_the_trunk_symmetry((i, target) in around_hip(), b in branch()) {
        let robot = paper_robot();
        let other = match b {
            Branch::Positive => Branch::Negative,
            Branch::Negative => Branch::Positive,
        };
        let turned = rotate(target, 2.0 * PI / 3.0);
        let next = (i + 1) % LEGS;
        let mirrored = Vec2::new(-target.x, target.y);
        let mirror_leg = [1, 0, 2][i];
        let ties = expected_feasible(i, target, b).is_none()
            || expected_feasible(next, turned, b).is_none()
            || expected_feasible(mirror_leg, mirrored, other).is_none();
        prop_assume!(!ties);
        let here = robot.is_reachable(i, target, b);
        prop_assert_eq!(here, robot.is_reachable(next, turned, b));
        prop_assert_eq!(here, robot.is_reachable(mirror_leg, mirrored, other));
        if here {
            let q = robot.solve(i, target, b).unwrap();
            let qm = robot.solve(mirror_leg, mirrored, other).unwrap();
            prop_assert!((q[0] + qm[0]).abs() < 1e-12 && (q[1] + qm[1]).abs() < 1e-12);
        }
    }
}

#[test]
fn trunk_corners_form_an_equilateral_triangle_with_hips_at_side_midpoints() {
    let robot = paper_robot();
    let c = robot.trunk_corners();
    for k in 0..LEGS {
        let side = (c[k] - c[(k + 1) % LEGS]).norm();
        assert!((side - SIDE).abs() < 1e-12, "side {k}: {side}");
        // The circumradius of the trunk is a / sqrt 3.
        assert!((c[k].norm() - SIDE / 3f64.sqrt()).abs() < 1e-12);
    }
    for (i, leg) in robot.legs().iter().enumerate() {
        assert!((leg.hip() - hip(i)).norm() < 1e-15);
        let at_midpoint = (0..LEGS).any(|k| {
            let mid = (c[k] + c[(k + 1) % LEGS]) / 2.0;
            (mid - leg.hip()).norm() < 1e-12
        });
        assert!(at_midpoint, "hip {} is at no side midpoint of {c:?}", i + 1);
    }
    // The corners lie half-way between the mounting directions: 90, 210, 330 deg.
    let mut angles: Vec<Real> = c
        .iter()
        .map(|p| p.y.atan2(p.x).to_degrees().rem_euclid(360.0))
        .collect();
    angles.sort_by(Real::total_cmp);
    for (got, want) in angles.iter().zip([90.0, 210.0, 330.0]) {
        assert!((got - want).abs() < 1e-9, "{angles:?}");
    }
}

#[test]
fn workspace_regions_are_non_empty_and_agree_with_solve_and_the_independent_rule() {
    let robot = paper_robot();
    let n = 41;
    for i in 0..LEGS {
        for b in Branch::BOTH {
            let region = robot.reachable_region(i, b, n);
            assert_eq!((region.leg, region.branch), (i + 1, b));
            assert_eq!(
                (region.xs.len(), region.ys.len(), region.reachable.len()),
                (n, n, n * n)
            );
            // The grid: cell centres over the square of half-side L1 + L2 around the hip.
            let step = 2.0 * (L1 + L2) / n as Real;
            for k in 0..n {
                let off = -(L1 + L2) + step * (k as Real + 0.5);
                assert!((region.xs[k] - (hip(i).x + off)).abs() < 1e-15);
                assert!((region.ys[k] - (hip(i).y + off)).abs() < 1e-15);
            }
            let points: Vec<Vec2> = region.points().collect();
            assert!(!points.is_empty(), "leg {} {b}: empty region", i + 1);
            let count = region.reachable.iter().filter(|r| **r).count();
            assert_eq!(points.len(), count);
            assert!((region.fill() - count as Real / (n * n) as Real).abs() < 1e-15);
            for p in &points {
                let q = robot.solve(i, *p, b).unwrap();
                assert!((robot.legs()[i].foot(q) - p).norm() < 1e-12);
            }
            for (iy, &y) in region.ys.iter().enumerate() {
                for (ix, &x) in region.xs.iter().enumerate() {
                    let got = region.reachable[iy * n + ix];
                    if let Some(want) = expected_feasible(i, Vec2::new(x, y), b) {
                        assert_eq!(got, want, "leg {} {b} cell ({x}, {y})", i + 1);
                    }
                }
            }
        }
    }
}

/// Leg 2 (150 deg) is leg 1 (30 deg) mirrored in x -> -x, with the branches
/// swapped (a mirror turns counter-clockwise into clockwise); leg 3 (270
/// deg) is its own mirror image.
#[test]
fn leg2_region_is_leg1_mirrored_with_branches_swapped() {
    let robot = paper_robot();
    let n = 40;
    let swap = |b| match b {
        Branch::Positive => Branch::Negative,
        Branch::Negative => Branch::Positive,
    };
    for (a, m) in [(0, 1), (2, 2)] {
        for b in Branch::BOTH {
            let ra = robot.reachable_region(a, b, n);
            let rm = robot.reachable_region(m, swap(b), n);
            let mut fill = 0;
            for iy in 0..n {
                assert!((ra.ys[iy] - rm.ys[iy]).abs() < 1e-15);
                for ix in 0..n {
                    let jx = n - 1 - ix;
                    assert!((ra.xs[ix] + rm.xs[jx]).abs() < 1e-15);
                    let (x, y) = (ra.xs[ix], ra.ys[iy]);
                    let here = ra.reachable[iy * n + ix];
                    let there = rm.reachable[iy * n + jx];
                    fill += usize::from(here);
                    if here != there {
                        // Only a cell on a threshold may differ by round-off.
                        assert!(
                            expected_feasible(a, Vec2::new(x, y), b).is_none(),
                            "leg {} {b} ({x}, {y}) = {here}, mirror leg {} = {there}",
                            a + 1,
                            m + 1
                        );
                    }
                }
            }
            assert!(fill > 0);
        }
    }
}

/// Whole-robot FK: hips, knees and feet in the world are the body position
/// plus the D-H chain's frames; the feet are `h` below the body.
#[test]
fn robot_pose_matches_the_dh_chains() {
    let robot = paper_robot();
    let body = Vec3::new(0.3, -1.2, H);
    let q: [JointAngles; LEGS] = [[0.3, 1.2], [-0.7, -2.0], [1.1, 0.4]];
    let pose = robot.pose(body, &q);
    assert_eq!(pose.body, body);
    for (i, (leg, qi)) in robot.legs().iter().zip(&q).enumerate() {
        let mut origins: Vec<Vector3<Real>> = Vec::new();
        leg.chain()
            .for_each_frame(qi, |_, p| origins.push(p.translation.vector))
            .unwrap();
        for (got, want) in [
            (pose.hips[i], origins[1]),
            (pose.knees[i], origins[2]),
            (pose.feet[i], origins[3]),
        ] {
            assert!(
                (got - (body + want)).norm() < 1e-12,
                "leg {}: {got} vs {}",
                i + 1,
                body + want
            );
        }
        assert!(pose.feet[i].z.abs() < 1e-15, "the feet are on the wall");
    }
}
