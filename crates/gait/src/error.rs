//! The gait's errors ([`Error`]).

use crate::Real;
use tripod_kinematics::Branch;

/// Errors of the gait. Each names the leg and the time where it has them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A gait parameter is out of range.
    #[error("{name} = {value} is out of range (allowed: {allowed})")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
        /// The allowed range.
        allowed: &'static str,
    },
    /// An LSPB could not be built.
    #[error(transparent)]
    Trajectory(#[from] tripod_trajectory::Error),
    /// A pose along the motion fails a kinematic check (reach, joint limit,
    /// singularity, overlap).
    #[error("at t = {time:.4} s: {cause}")]
    Pose {
        /// The leg, 1-based.
        leg: usize,
        /// The time, s.
        time: Real,
        /// The failed check (its message names the leg and the value).
        cause: tripod_kinematics::Error,
    },
    /// The knee crossed to the other IK branch.
    #[error("at t = {time:.4} s: leg {leg}: the knee angle {:.3} deg left the {branch} branch", knee.to_degrees())]
    BranchFlip {
        /// The leg, 1-based.
        leg: usize,
        /// The time, s.
        time: Real,
        /// The knee angle, rad.
        knee: Real,
        /// The branch it should be on.
        branch: Branch,
    },
    /// The path cannot be used with these settings.
    #[error("path: {0}")]
    Path(String),
    /// The path is shorter than the motion asked for.
    #[error(
        "the path is {length} m long, but {cycles} cycle(s) of gait.stroke = {stroke} m need {needed} m (allowed: at most {most} cycle(s))"
    )]
    PathTooShort {
        /// The path's length, m.
        length: Real,
        /// The cycles asked for.
        cycles: usize,
        /// The stroke, m.
        stroke: Real,
        /// `cycles x stroke`, m.
        needed: Real,
        /// The most whole cycles the path holds.
        most: usize,
    },
    /// A check failed somewhere along a configured path.
    #[error("at s = {s:.4} m along the path: {cause}")]
    OnPath {
        /// The CG's arc length, m.
        s: Real,
        /// What failed (names the leg, the time, the rule and its numbers).
        cause: Box<Error>,
    },
    /// A time outside the planned motion.
    #[error("t = {t} s is outside the motion [0, {end}] s")]
    Time {
        /// The time asked for, s.
        t: Real,
        /// The end of the motion, s.
        end: Real,
    },
}
