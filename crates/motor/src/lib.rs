//! Motor models for tripod's joints: will this motor follow this motion?
//!
//! A [`Motor`] is a permanent-magnet DC motor behind a gearbox, or a hobby
//! servo (whose datasheet figures are at its output, gear ratio 1): stall
//! torque, no-load speed, continuous (rated) torque, gear ratio and
//! efficiency. From them, at the joint:
//!
//! - the **torque-speed envelope** ([`Motor::envelope`]): linear from the
//!   stall torque at rest to zero at the no-load speed while the motor drives
//!   the load, the stall torque while the load drives the motor (braking),
//!   nothing beyond the no-load speed;
//! - the **margin** of one (speed, torque) operating point ([`Motor::check`]):
//!   signed, positive inside, zero on the boundary, negative outside, with the
//!   [`Limit`] that sets it;
//! - the **thermal limit**: the RMS torque over a cycle against the rated
//!   torque, accumulated sample by sample without storing the samples
//!   ([`JointLoad`], and [`MotorCheck`] for all six joints), ending in a
//!   [`MotorReport`] whose [`MotorReport::verdict`] is a [`Violation`] naming
//!   the leg, joint, time and numbers when a motor cannot follow.
//!
//! [`fastest_cycle`] finds the shortest feasible cycle time of a monotone
//! feasibility predicate by bracketing and bisection.
//!
//! The model, its two-quadrant assumption for hobby servos and the datasheet
//! conversions are derived in `docs/motors.md`.
//!
//! # Example
//! ```
//! use tripod_motor::{Limit, Motor};
//! // TowerPro SG90 at 4.8 V: 1.8 kgf cm, 0.1 s/60 deg; rated torque assumed stall / 3.
//! let sg90 = Motor::from_servo(1.8, 0.10, 0.6).unwrap();
//! assert!((sg90.stall_torque() - 0.176_519_7).abs() < 1e-7);
//! let range = sg90.envelope(5.0).unwrap(); // at 5 rad/s
//! assert!(range.max < sg90.stall_torque() && range.min == -sg90.stall_torque());
//! let c = sg90.check(5.0, 0.15).unwrap(); // too much torque at that speed
//! assert!(c.margin < 0.0 && c.limit == Limit::TorqueSpeed);
//! ```
//!
//! # Dependencies
//! Only `thiserror` (the error type) and `tripod-geometry` (for `Real`, the
//! scalar every tripod crate speaks, and `LEGS`). The check of the paper's robot with
//! SG90s, which needs `tripod-config` and `tripod-sim`, is a test of
//! `tripod-study` (`crates/study/tests/it/motor_paper.rs`): a crate's
//! dev-dependencies point down the graph as its dependencies do.

mod fastest;
mod load;

pub use fastest::{Fastest, SearchError, SearchOptions, Verdict, fastest_cycle};
pub use load::{
    JointLoad, JointReport, MotorCheck, MotorReport, TimedCheck, Violation, joint_name,
};

use tripod_geometry::LEGS;
pub use tripod_geometry::Real;

/// One kilogram-force centimetre in newton metres (`9.80665 N x 0.01 m`).
pub const KGF_CM: Real = 0.098_066_5;

/// The no-load speed, rad/s, of a servo whose datasheet gives `t60` seconds
/// per 60 degrees of travel: `(pi / 3) / t60`.
pub fn speed_from_s_per_60deg(t60: Real) -> Real {
    std::f64::consts::FRAC_PI_3 / t60
}

/// A motor error: a parameter or an input out of its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A motor parameter is out of range (or NaN).
    #[error("motor {name} = {value} is out of range (allowed: {allowed})")]
    Parameter {
        /// The parameter (`stall_torque`, `no_load_speed`, ...).
        name: &'static str,
        /// The value given.
        value: Real,
        /// The allowed range.
        allowed: String,
    },
    /// An operating point is not finite.
    #[error("{quantity} = {value} is not finite (leg {leg}, joint {joint}, t = {time} s)")]
    NotFinite {
        /// `speed` or `torque` (or `time`).
        quantity: &'static str,
        /// The value given.
        value: Real,
        /// Leg, 1-based (0 when unknown).
        leg: usize,
        /// Joint, 1-based (0 when unknown).
        joint: usize,
        /// The time, s (NaN-free: 0 when unknown).
        time: Real,
    },
    /// A leg or joint index out of range.
    #[error("leg {leg}, joint {joint} does not exist (allowed: legs 1..={LEGS}, joints 1..=2)")]
    Index {
        /// Leg, 1-based.
        leg: usize,
        /// Joint, 1-based.
        joint: usize,
    },
}

/// A motor's datasheet figures, at the motor shaft (before the gearbox).
///
/// For a hobby servo the figures are at its output: `gear_ratio = 1`,
/// `efficiency = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParams {
    /// Stall torque at the supply voltage, N m (motor shaft).
    pub stall_torque: Real,
    /// No-load speed at the supply voltage, rad/s (motor shaft).
    pub no_load_speed: Real,
    /// Continuous (rated) torque, N m (motor shaft), `<= stall_torque`.
    pub rated_torque: Real,
    /// Gear ratio `N`: motor turns per joint turn, `> 0`.
    pub gear_ratio: Real,
    /// Gearbox efficiency `eta`, `(0, 1]`.
    pub efficiency: Real,
}

/// A validated motor; its accessors give the figures at the joint.
///
/// Joint stall torque `eta N tau_s`, no-load speed `w_0 / N`, rated torque
/// `eta N tau_rated` (docs/motors.md, section 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    params: MotorParams,
    stall: Real,
    no_load: Real,
    rated: Real,
}

/// An interval of allowed joint torques at one speed, N m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueRange {
    /// Least (most negative) torque, N m.
    pub min: Real,
    /// Greatest torque, N m.
    pub max: Real,
}

impl TorqueRange {
    /// Whether `torque` lies in the closed interval.
    pub fn contains(&self, torque: Real) -> bool {
        self.min <= torque && torque <= self.max
    }
}

/// Which limit of the envelope (or the thermal limit) is the closest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Limit {
    /// `|tau| <= tau_s`: holding and braking torque.
    StallTorque,
    /// `|tau / tau_s + w / w_0| <= 1`: the torque-speed line while motoring.
    TorqueSpeed,
    /// `|w| <= w_0`: the no-load speed.
    NoLoadSpeed,
    /// `tau_rms <= tau_rated`: the thermal limit over a cycle.
    Rated,
}

impl Limit {
    /// The limit's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Limit::StallTorque => "stall torque",
            Limit::TorqueSpeed => "torque-speed line",
            Limit::NoLoadSpeed => "no-load speed",
            Limit::Rated => "rated torque (RMS)",
        }
    }
}

/// The check of one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// Joint speed, rad/s.
    pub speed: Real,
    /// Joint torque, N m.
    pub torque: Real,
    /// Signed margin, dimensionless: `min(1 - |v|, 1 - |u + v|, 1 - |u|)` with
    /// `u = w / w_0`, `v = tau / tau_s`. Positive inside, 0 on the boundary,
    /// negative outside.
    pub margin: Real,
    /// The limit attaining the margin.
    pub limit: Limit,
    /// The allowed torques at this speed (`None` beyond the no-load speed).
    pub envelope: Option<TorqueRange>,
}

impl Check {
    /// Whether the point is inside the envelope or on its boundary.
    pub fn is_inside(&self) -> bool {
        self.margin >= 0.0
    }
}

fn param(name: &'static str, value: Real, ok: bool, allowed: String) -> Result<(), Error> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(Error::Parameter {
            name,
            value,
            allowed,
        })
    }
}

impl Motor {
    /// Validates `params`: every figure finite, `stall_torque > 0`,
    /// `no_load_speed > 0`, `0 < rated_torque <= stall_torque`,
    /// `gear_ratio > 0`, `0 < efficiency <= 1`. NaN is rejected. The error
    /// names the parameter and its allowed range.
    pub fn new(params: MotorParams) -> Result<Self, Error> {
        let p = params;
        param(
            "stall_torque",
            p.stall_torque,
            p.stall_torque > 0.0,
            "> 0 N m, finite".into(),
        )?;
        param(
            "no_load_speed",
            p.no_load_speed,
            p.no_load_speed > 0.0,
            "> 0 rad/s, finite".into(),
        )?;
        param(
            "rated_torque",
            p.rated_torque,
            p.rated_torque > 0.0 && p.rated_torque <= p.stall_torque,
            format!("(0, stall_torque = {}] N m", p.stall_torque),
        )?;
        param(
            "gear_ratio",
            p.gear_ratio,
            p.gear_ratio > 0.0,
            "> 0, finite".into(),
        )?;
        param(
            "efficiency",
            p.efficiency,
            p.efficiency > 0.0 && p.efficiency <= 1.0,
            "(0, 1]".into(),
        )?;
        let g = p.efficiency * p.gear_ratio;
        let (stall, no_load, rated) = (
            g * p.stall_torque,
            p.no_load_speed / p.gear_ratio,
            g * p.rated_torque,
        );
        for (name, v) in [
            ("stall_torque", stall),
            ("no_load_speed", no_load),
            ("rated_torque", rated),
        ] {
            param(
                name,
                v,
                v > 0.0,
                "a joint-level value > 0 and finite after the gearbox".into(),
            )?;
        }
        Ok(Self {
            params,
            stall,
            no_load,
            rated,
        })
    }

    /// A hobby servo from its datasheet units: stall torque and rated torque
    /// in kgf cm, speed in seconds per 60 degrees (all at the output, so gear
    /// ratio and efficiency are 1). Fails as [`Motor::new`] does.
    pub fn from_servo(
        stall_kgf_cm: Real,
        s_per_60deg: Real,
        rated_kgf_cm: Real,
    ) -> Result<Self, Error> {
        param(
            "speed_s_per_60deg",
            s_per_60deg,
            s_per_60deg > 0.0,
            "> 0 s, finite".into(),
        )?;
        Self::new(MotorParams {
            stall_torque: stall_kgf_cm * KGF_CM,
            no_load_speed: speed_from_s_per_60deg(s_per_60deg),
            rated_torque: rated_kgf_cm * KGF_CM,
            gear_ratio: 1.0,
            efficiency: 1.0,
        })
    }

    /// The figures it was made from.
    pub fn params(&self) -> &MotorParams {
        &self.params
    }

    /// Stall torque at the joint, N m.
    pub fn stall_torque(&self) -> Real {
        self.stall
    }

    /// No-load speed at the joint, rad/s.
    pub fn no_load_speed(&self) -> Real {
        self.no_load
    }

    /// Rated (continuous) torque at the joint, N m.
    pub fn rated_torque(&self) -> Real {
        self.rated
    }

    /// The allowed joint torques at joint speed `speed` (rad/s):
    /// `[-tau_s min(1, 1 + w/w_0), tau_s min(1, 1 - w/w_0)]`; `None` when
    /// `|speed|` exceeds the no-load speed or is not finite.
    pub fn envelope(&self, speed: Real) -> Option<TorqueRange> {
        if speed.is_nan() || speed.abs() > self.no_load {
            return None;
        }
        let u = speed / self.no_load;
        Some(TorqueRange {
            min: -self.stall * (1.0 + u).min(1.0),
            max: self.stall * (1.0 - u).min(1.0),
        })
    }

    /// The signed margin of the operating point (`speed` rad/s, `torque` N m)
    /// and the limit that sets it (docs/motors.md, section 2). Allocates
    /// nothing; fails only on a non-finite input.
    pub fn check(&self, speed: Real, torque: Real) -> Result<Check, Error> {
        for (quantity, value) in [("speed", speed), ("torque", torque)] {
            if !value.is_finite() {
                return Err(Error::NotFinite {
                    quantity,
                    value,
                    leg: 0,
                    joint: 0,
                    time: 0.0,
                });
            }
        }
        let u = speed / self.no_load;
        let v = torque / self.stall;
        // Ties go to the first of stall torque, torque-speed line, speed.
        let mut margin = 1.0 - v.abs();
        let mut limit = Limit::StallTorque;
        for (m, l) in [
            (1.0 - (u + v).abs(), Limit::TorqueSpeed),
            (1.0 - u.abs(), Limit::NoLoadSpeed),
        ] {
            if m < margin {
                margin = m;
                limit = l;
            }
        }
        Ok(Check {
            speed,
            torque,
            margin,
            limit,
            envelope: self.envelope(speed),
        })
    }

    /// The thermal margin of an RMS torque over a cycle: `1 - rms / rated`
    /// (positive when the cycle is sustainable).
    pub fn thermal_margin(&self, rms: Real) -> Real {
        1.0 - rms / self.rated
    }
}
