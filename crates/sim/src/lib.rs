//! The control tick of the three-legged climbing robot: for a time `t`, the
//! gait's joint angles, speeds and accelerations and the full torque
//! decomposition with foot reactions, for all three legs.
//!
//! A [`Controller`] is immutable (the planned [`Gait`] and the
//! [`DynamicsModel`]); a [`TickData`] is the caller-owned workspace and
//! [`Tick`] the caller-owned output. [`tick`] allocates nothing, so it can
//! run inside a real-time control loop. [`Stats`] accumulates what a motor
//! designer reads off a run (peaks, RMS, power, energy) without storing the
//! samples.
//!
//! # Example
//! ```
//! use tripod_sim::{Controller, Tick, TickData, tick};
//! let cfg = tripod_config::paper_robot();
//! let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
//! let mut data = TickData::new();
//! let mut out = Tick::default();
//! tick(&ctrl, &mut data, 1.0, &mut out).unwrap(); // mid-swing of leg 1
//! let hip = out.torques.legs[0];
//! assert_eq!(out.torques.feet[0], tripod_geometry::Vec2::zeros()); // leg 1 swings
//! assert!((hip.total[0] - hip.sum()[0]).abs() < 1e-15);
//! ```

mod stats;

pub use stats::{ComponentStats, JointStats, Stats};

use tripod_dynamics::{DynamicsData, DynamicsModel, DynamicsParams, RobotState, RobotTorques};
use tripod_gait::{Gait, GaitParams, GaitSample, Phase, Start};
use tripod_geometry::Real;
use tripod_kinematics::{JointRates, Robot};

/// Errors of a tick, with the time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The gait failed (names the leg and time).
    #[error(transparent)]
    Gait(#[from] tripod_gait::Error),
    /// The dynamics could not be built.
    #[error("dynamics: {0}")]
    Model(tripod_dynamics::Error),
    /// The dynamics failed at a time.
    #[error("at t = {time:.4} s: dynamics: {cause}")]
    Dynamics {
        /// The time, s.
        time: Real,
        /// What failed.
        cause: tripod_dynamics::Error,
    },
    /// A buffer is too small.
    #[error("the buffer holds {given} ticks but the run needs {needed}")]
    Buffer {
        /// Ticks needed.
        needed: usize,
        /// Ticks the buffer holds.
        given: usize,
    },
    /// A sample rate out of range.
    #[error("rate = {rate} Hz is out of range (allowed: > 0, finite)")]
    Rate {
        /// The rate given, Hz.
        rate: Real,
    },
}

/// The immutable part of the control loop: the planned gait and the dynamics.
#[derive(Debug, Clone)]
pub struct Controller {
    gait: Gait,
    dynamics: DynamicsModel,
}

impl Controller {
    /// Plans `cycles` cycles of the gait and builds the dynamics.
    ///
    /// Fails as [`Gait::new`] and [`DynamicsModel::new`] do.
    pub fn new(
        robot: &Robot,
        gait: &GaitParams,
        start: &Start,
        dynamics: &DynamicsParams,
        cycles: usize,
    ) -> Result<Self, Error> {
        let gait = Gait::new(robot, gait, start, cycles)?;
        let dynamics = DynamicsModel::from_robot(robot, dynamics).map_err(Error::Model)?;
        Ok(Self { gait, dynamics })
    }

    /// A controller from an already planned gait and dynamics model.
    pub fn from_parts(gait: Gait, dynamics: DynamicsModel) -> Self {
        Self { gait, dynamics }
    }

    /// The gait.
    pub fn gait(&self) -> &Gait {
        &self.gait
    }

    /// The dynamics model.
    pub fn dynamics(&self) -> &DynamicsModel {
        &self.dynamics
    }

    /// The number of ticks of a run at `rate` Hz: `k / rate` for
    /// `k = 0, 1, ...` up to the end, plus the end itself.
    pub fn tick_count(&self, rate: Real) -> Result<usize, Error> {
        if !(rate.is_finite() && rate > 0.0) {
            return Err(Error::Rate { rate });
        }
        Ok((self.gait.duration() * rate - 1e-9).ceil().max(0.0) as usize + 1)
    }

    /// The time of tick `k` at `rate` Hz (the last tick is the end), s.
    pub fn tick_time(&self, k: usize, rate: Real) -> Real {
        (k as Real / rate).min(self.gait.duration())
    }
}

/// The mutable workspace of [`tick`]: made once, reused every tick. It is
/// fixed-size, so one fits every [`Controller`].
#[derive(Debug, Clone, Default)]
pub struct TickData {
    dynamics: DynamicsData,
    state: RobotState,
}

impl TickData {
    /// An empty workspace (allocates nothing).
    pub fn new() -> Self {
        Self::default()
    }
}

/// What one tick writes: the gait sample and the torques.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tick {
    /// Joint angles, speeds, accelerations, phases, feet and body.
    pub gait: GaitSample,
    /// Every leg's torque parts and every foot's force.
    pub torques: RobotTorques,
}

/// One control tick at time `t` (s): the gait sample, then the torques of all
/// three legs with the foot reactions, written into `out`. Allocates nothing.
///
/// Poses are not checked against the workspace rule here (a controller plans
/// once, with [`Gait::check`], and then only ticks); use [`Gait::check_sample`]
/// on `out.gait` to check one.
pub fn tick(ctrl: &Controller, data: &mut TickData, t: Real, out: &mut Tick) -> Result<(), Error> {
    ctrl.gait.sample(t, &mut out.gait)?;
    let s = &out.gait;
    let st = &mut data.state;
    for (i, leg) in s.legs.iter().enumerate() {
        st.poses[i] = leg.pose;
        st.rates[i] = JointRates {
            qd: leg.qd,
            qdd: leg.qdd,
        };
        st.support[i] = leg.phase == Phase::Support;
        st.load[i] = leg.load;
    }
    st.body_acceleration = s.body_acc;
    st.heading = s.heading;
    st.heading_rate = s.heading_rate;
    st.heading_acc = s.heading_acc;
    tripod_dynamics::robot_torques(&ctrl.dynamics, &mut data.dynamics, st, &mut out.torques)
        .map_err(|cause| Error::Dynamics { time: t, cause })
}

/// Runs the whole motion at `rate` Hz into `buf` (one [`Tick`] per sample,
/// see [`Controller::tick_count`]); returns the number of ticks written.
/// Allocates nothing.
pub fn run(
    ctrl: &Controller,
    data: &mut TickData,
    rate: Real,
    buf: &mut [Tick],
) -> Result<usize, Error> {
    let n = ctrl.tick_count(rate)?;
    if buf.len() < n {
        return Err(Error::Buffer {
            needed: n,
            given: buf.len(),
        });
    }
    for (k, out) in buf[..n].iter_mut().enumerate() {
        tick(ctrl, data, ctrl.tick_time(k, rate), out)?;
    }
    Ok(n)
}
