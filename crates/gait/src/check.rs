//! The checks of a planned gait: one sample against the workspace rule and
//! each leg's branch ([`Gait::check_sample`]), and the whole motion sampled
//! every `dt` ([`Gait::check`]), an error on a path naming its arc length.

use crate::{Error, Gait, GaitSample, Real};
use tripod_kinematics::Branch;

/// The most steps [`Gait::check`] takes, so that a check always ends.
pub const MAX_CHECK_STEPS: Real = 1e9;

impl Gait {
    /// Checks one sample against the workspace rule and the branch of each leg.
    pub fn check_sample(&self, s: &GaitSample) -> Result<(), Error> {
        for (i, st) in s.legs.iter().enumerate() {
            self.robot
                .check_pose(i, st.pose.q)
                .map_err(|cause| Error::Pose {
                    leg: i + 1,
                    time: s.t,
                    cause,
                })?;
            if Branch::of(st.pose.q) != self.branches[i] {
                return Err(Error::BranchFlip {
                    leg: i + 1,
                    time: s.t,
                    knee: st.pose.q[1],
                    branch: self.branches[i],
                });
            }
        }
        Ok(())
    }

    /// Samples the whole motion every `dt` s (and at its end) and checks every
    /// pose: reach, joint limits, singularity margin, overlap, branch.
    /// Returns the number of samples checked.
    pub fn check(&self, dt: Real) -> Result<usize, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Parameter {
                name: "dt",
                value: dt,
                allowed: "> 0 s",
            });
        }
        let steps = (self.duration() / dt).ceil();
        if !steps.is_finite() || steps > MAX_CHECK_STEPS {
            return Err(Error::Parameter {
                name: "dt",
                value: dt,
                allowed: "at most 1e9 steps over the motion (duration / dt)",
            });
        }
        let n = steps as usize;
        let mut s = GaitSample::default();
        for k in 0..=n {
            let t = (k as Real * dt).min(self.duration());
            self.sample(t, &mut s)
                .and_then(|()| self.check_sample(&s))
                .map_err(|cause| self.on_path(t, cause))?;
        }
        Ok(n + 1)
    }

    /// `cause` with the arc length at `t` when the gait follows a `[path]`.
    fn on_path(&self, t: Real, cause: Error) -> Error {
        if self.params.path.is_some() {
            Error::OnPath {
                s: self.arc_length(t),
                cause: Box::new(cause),
            }
        } else {
            cause
        }
    }
}
