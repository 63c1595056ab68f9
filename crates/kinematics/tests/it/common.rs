//! Shared builders, strategies and independent helpers.

use proptest::prelude::*;
use std::f64::consts::PI;
use tripod_kinematics::{JointLimit, LEGS, Leg, LegParams, Real, Robot, Vec2, WorkspaceRule};

/// The paper's trunk side `a`, m.
pub const SIDE: Real = 0.12;
/// The paper's L1, m.
pub const L1: Real = 0.04;
/// The paper's L2, m.
pub const L2: Real = 0.06;
/// The paper's trunk height h, m.
pub const H: Real = 0.05;
/// The workspace clearance, m.
pub const CLEARANCE: Real = 0.002;

/// The paper's hip offset `a / (2 sqrt 3)`, m.
pub fn hip_offset() -> Real {
    SIDE / (2.0 * 3f64.sqrt())
}

/// The singularity margin, rad.
pub fn margin() -> Real {
    5f64.to_radians()
}

/// Hip +-90 deg, knee +-170 deg.
pub fn paper_limits() -> [JointLimit; 2] {
    [
        JointLimit::symmetric(90f64.to_radians()),
        JointLimit::symmetric(170f64.to_radians()),
    ]
}

/// Leg `id` (1-based) of the paper's robot.
pub fn paper_leg(id: usize) -> Leg {
    let mount = [30.0, 150.0, 270.0][id - 1] as Real;
    Leg::new(LegParams {
        id,
        mount: mount.to_radians(),
        hip_offset: hip_offset(),
        l1: L1,
        l2: L2,
        height: H,
        limits: paper_limits(),
    })
    .unwrap()
}

pub fn paper_workspace() -> WorkspaceRule {
    WorkspaceRule {
        clearance: CLEARANCE,
        singularity_margin: margin(),
    }
}

/// The paper's robot: mounts 30, 150, 270 deg.
pub fn paper_robot() -> Robot {
    Robot::new(
        [paper_leg(1), paper_leg(2), paper_leg(3)],
        paper_workspace(),
    )
    .unwrap()
}

/// The initial feet relative to the CG (Section 5), m.
pub fn paper_feet() -> [Vec2; LEGS] {
    [
        Vec2::new(0.09, 0.05),
        Vec2::new(-0.09, 0.05),
        Vec2::new(0.01, -0.11),
    ]
}

/// Valid parameters of a paper-like leg 1, to be spoilt one field at a time.
pub fn paper_params() -> LegParams {
    *paper_leg(1).params()
}

/// The difference `a - b` of two angles, wrapped to `[-pi, pi]` (by atan2,
/// independently of the crate's `wrap_angle`).
pub fn angle_diff(a: Real, b: Real) -> Real {
    let d = a - b;
    d.sin().atan2(d.cos())
}

/// `p` turned by `angle` about the origin.
pub fn rotate(p: Vec2, angle: Real) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// Whether `p` lies inside the triangle `c` (either orientation), to `tol`.
pub fn inside_triangle(c: &[Vec2; 3], p: Vec2, tol: Real) -> bool {
    let side = |a: Vec2, b: Vec2| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    let s = [side(c[0], c[1]), side(c[1], c[2]), side(c[2], c[0])];
    s.iter().all(|&v| v >= -tol) || s.iter().all(|&v| v <= tol)
}

// ---------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------

/// A link length, m: from 5 mm to 0.3 m.
pub fn link_length() -> impl Strategy<Value = Real> {
    0.005..0.3f64
}

/// Random leg geometry `(mount, hip_offset, l1, l2, height)`: `l1 > l2`,
/// `l1 < l2` and `l1 == l2` all occur.
pub fn leg_geometry() -> impl Strategy<Value = (Real, Real, Real, Real, Real)> {
    let lengths = prop_oneof![
        4 => (link_length(), link_length()),
        1 => link_length().prop_map(|l| (l, l)),
    ];
    (-PI..PI, 0.0..0.2f64, lengths, 0.001..0.2f64)
        .prop_map(|(mount, r, (l1, l2), h)| (mount, r, l1, l2, h))
}

/// A random leg with joint limits wide open (`[-pi, pi]`).
pub fn random_leg() -> impl Strategy<Value = Leg> {
    leg_geometry().prop_map(|(mount, hip_offset, l1, l2, height)| {
        Leg::new(LegParams {
            id: 1,
            mount,
            hip_offset,
            l1,
            l2,
            height,
            limits: [JointLimit::symmetric(PI), JointLimit::symmetric(PI)],
        })
        .unwrap()
    })
}

/// A fraction of the reach annulus' width in `[0, 1]`: uniform, both edges
/// exactly, and log-uniformly close to either edge (1e-12 to 1e-3 of the
/// width away).
pub fn annulus_fraction() -> impl Strategy<Value = Real> {
    prop_oneof![
        8 => 0.0..=1.0f64,
        1 => Just(0.0),
        1 => Just(1.0),
        1 => (-12.0..-3.0f64).prop_map(|e| 10f64.powf(e)),
        1 => (-12.0..-3.0f64).prop_map(|e| 1.0 - 10f64.powf(e)),
    ]
}

/// A random leg and a target on its reach annulus: polar coordinates around
/// the hip, the distance uniform in `[|l1 - l2|, l1 + l2]` (edges included).
pub fn leg_and_target() -> impl Strategy<Value = (Leg, Vec2, Real)> {
    (random_leg(), annulus_fraction(), -PI..PI).prop_map(|(leg, f, psi)| {
        let (l1, l2) = (leg.params().l1, leg.params().l2);
        let (min, max) = ((l1 - l2).abs(), l1 + l2);
        let rho = if f == 1.0 { max } else { min + f * (max - min) };
        let target = leg.hip() + Vec2::new(psi.cos(), psi.sin()) * rho;
        (leg, target, rho)
    })
}
