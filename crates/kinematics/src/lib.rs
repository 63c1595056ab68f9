//! Forward and closed-form inverse kinematics of the three-legged climbing
//! robot (the paper's eqs. 1-3), its two IK branches, and each foot's
//! reachable workspace.
//!
//! A [`Leg`] is the planar two-link chain of Table 1 seen from the body frame
//! `{B}` (origin at the trunk's centroid, x and y in the wall's plane, z out of
//! the wall). A [`Robot`] is the trunk with its three legs and the rules that
//! keep the legs apart ([`WorkspaceRule`]). This crate does no I/O and knows
//! nothing of TOML, time or gaits.
//!
//! Joint angles are `[theta2, theta3]` of Table 1 (hip, knee), rad, wrapped
//! to `(-pi, pi]`. The two IK solutions are named by the sign of the knee
//! angle `theta3` ([`Branch`]).
//!
//! # Example
//! Inverse kinematics of the paper's first foot, then forward kinematics of
//! both branches back to it:
//! ```
//! use tripod_kinematics::{Branch, JointLimit, Leg, LegParams};
//! use tripod_geometry::Vec2;
//! let leg = Leg::new(LegParams {
//!     id: 1,
//!     mount: 30f64.to_radians(),
//!     hip_offset: 0.12 / (2.0 * 3f64.sqrt()),
//!     l1: 0.04,
//!     l2: 0.06,
//!     height: 0.05,
//!     limits: [JointLimit::symmetric(90f64.to_radians()), JointLimit::symmetric(170f64.to_radians())],
//! })
//! .unwrap();
//! let target = Vec2::new(0.09, 0.05); // foot relative to the CG, m
//! for sol in leg.ik(target).unwrap() {
//!     assert!((leg.foot(sol.q) - target).norm() < 1e-12);
//! }
//! let neg = leg.ik_branch(target, Branch::Negative).unwrap();
//! assert!(neg[1] < 0.0);
//! ```

mod leg;
mod robot;

pub use leg::{Branch, IkSolution, JointAngles, JointLimit, JointRates, Leg, LegParams, LegPose};
pub use robot::{BranchChoice, LinkPoint, ReachableRegion, Robot, RobotPose, WorkspaceRule};
pub use tripod_geometry::{LEGS, Named, Real, Vec2, Vec3};

/// Errors of this crate. Each names the leg (1-based, as in the paper).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A geometric parameter is out of its range.
    #[error("leg {leg}: {name} = {value} is out of range (allowed: {allowed})")]
    Parameter {
        /// The leg.
        leg: usize,
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A joint's limits are not `-180 deg <= min < max <= 180 deg`.
    #[error(
        "leg {leg}: joint {joint} limits [{:.3}, {:.3}] deg are out of range (allowed: -180 deg <= min < max <= 180 deg)",
        min.to_degrees(), max.to_degrees()
    )]
    Limits {
        /// The leg.
        leg: usize,
        /// The joint: 1 (hip) or 2 (knee).
        joint: usize,
        /// Lower limit, rad.
        min: Real,
        /// Upper limit, rad.
        max: Real,
    },
    /// A robot-wide workspace parameter is out of its range.
    #[error("workspace: {name} = {value} is out of range (allowed: {allowed})")]
    WorkspaceRule {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The foot target lies outside the reach annulus `|L1 - L2| <= d <= L1 + L2`.
    #[error(
        "leg {leg}: foot out of reach: hip-to-foot distance {distance:.6} m is outside [{min:.6}, {max:.6}] m"
    )]
    Unreachable {
        /// The leg.
        leg: usize,
        /// Hip-to-foot distance, m.
        distance: Real,
        /// Smallest reachable distance `|L1 - L2|`, m.
        min: Real,
        /// Largest reachable distance `L1 + L2`, m.
        max: Real,
    },
    /// A joint angle is outside its limits.
    #[error(
        "leg {leg}: joint {joint} at {:.3} deg is past its limits [{:.3}, {:.3}] deg",
        value.to_degrees(), min.to_degrees(), max.to_degrees()
    )]
    JointLimit {
        /// The leg.
        leg: usize,
        /// The joint: 1 (hip, `theta2`) or 2 (knee, `theta3`).
        joint: usize,
        /// Its angle, rad.
        value: Real,
        /// Lower limit, rad.
        min: Real,
        /// Upper limit, rad.
        max: Real,
    },
    /// The knee is closer to straight (0) or fully folded (pi) than the margin.
    #[error(
        "leg {leg}: knee angle {:.3} deg is within {:.3} deg of a singularity (leg stretched or folded)",
        knee.to_degrees(), margin.to_degrees()
    )]
    Singular {
        /// The leg.
        leg: usize,
        /// Knee angle `theta3`, rad.
        knee: Real,
        /// The margin, rad.
        margin: Real,
    },
    /// A point of the leg leaves the leg's sector toward a neighbouring leg.
    #[error(
        "leg {leg}: {point} is {distance:.6} m from the boundary with leg {neighbour}'s sector (needs at least {clearance:.6} m)"
    )]
    Overlap {
        /// The leg.
        leg: usize,
        /// Which point of the leg.
        point: LinkPoint,
        /// The neighbouring leg on that side.
        neighbour: usize,
        /// Signed distance to the sector boundary (negative: across it), m.
        distance: Real,
        /// The required clearance, m.
        clearance: Real,
    },
    /// A point of the leg is inside (or too close to) the trunk.
    #[error(
        "leg {leg}: {point} is {distance:.6} m outside the trunk's side (needs at least {clearance:.6} m)"
    )]
    Trunk {
        /// The leg.
        leg: usize,
        /// Which point of the leg.
        point: LinkPoint,
        /// Signed distance outside the trunk's side line, m.
        distance: Real,
        /// The required clearance, m.
        clearance: Real,
    },
    /// Neither IK branch gives a feasible pose for this foot.
    #[error("leg {leg}: no feasible branch: positive: {positive}; negative: {negative}")]
    NoFeasibleBranch {
        /// The leg.
        leg: usize,
        /// Why the positive branch fails.
        positive: Box<Error>,
        /// Why the negative branch fails.
        negative: Box<Error>,
    },
    /// A value is NaN or infinite.
    #[error("leg {leg}: {name} is not finite")]
    NotFinite {
        /// The leg.
        leg: usize,
        /// What was not finite.
        name: &'static str,
    },
}

impl Error {
    /// The leg (1-based) the error is about, if it is about one.
    pub fn leg(&self) -> Option<usize> {
        Some(match self {
            Error::Parameter { leg, .. }
            | Error::Unreachable { leg, .. }
            | Error::JointLimit { leg, .. }
            | Error::Singular { leg, .. }
            | Error::Overlap { leg, .. }
            | Error::Trunk { leg, .. }
            | Error::NoFeasibleBranch { leg, .. }
            | Error::Limits { leg, .. }
            | Error::NotFinite { leg, .. } => *leg,
            Error::WorkspaceRule { .. } => return None,
        })
    }
}
