//! Contact kinds (a point, a suction cup, a pad; the config's `legs.contact.model`): what one foot can hold (`docs/stability.md`, section 3).

use crate::{Error, Real};

/// How a suction cup's holding force is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Holding {
    /// The holding force itself, N (a catalogue value, usually at 60 % vacuum).
    Force(Real),
    /// The pressure difference across the cup, Pa: `F_s = dp pi r^2`.
    Vacuum(Real),
}

/// A suction cup's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuctionCup {
    /// Radius of the cup's seal, m (> 0).
    pub radius: Real,
    /// Holding force or vacuum.
    pub holding: Holding,
    /// Friction coefficient against the surface (>= 0).
    pub mu: Real,
    /// Measured moment capacity about an in-surface axis at zero normal
    /// load, N m; `None`: the lip bound `r F_s`.
    pub moment_capacity: Option<Real>,
}

/// A magnet's or dry-adhesive pad's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pad {
    /// Holding force, N (> 0).
    pub holding: Real,
    /// Friction coefficient (>= 0).
    pub mu: Real,
    /// Moment capacity about an in-surface axis at zero normal load, N m (>= 0).
    pub moment_capacity: Real,
    /// Twist capacity about the surface normal at zero normal load, N m;
    /// `None`: `(2/3) mu rho F_s`, with `rho = moment_capacity / holding`.
    pub twist_capacity: Option<Real>,
}

/// One foot's contact limits, validated: the holding force `F_s`, friction
/// `mu`, tilt arm `rho` and twist arm `kappa` of `docs/stability.md`.
///
/// With `N = f_z + F_s / S` (the surface's push plus the derated holding
/// force): `N >= 0`, `|f_t| <= mu N`, `|m_t| <= rho N`, `|m_z| <= kappa N`.
/// An infinite holding force means no limit at all (an ideal, bonded foot);
/// an infinite `mu` means no slip limit. A zero arm means that moment is
/// zero (the foot cannot carry it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    pub(crate) holding: Real,
    pub(crate) mu: Real,
    pub(crate) tilt_arm: Real,
    pub(crate) twist_arm: Real,
    pub(crate) size: Real,
}

impl Default for Contact {
    fn default() -> Self {
        Self::IDEAL_POINT
    }
}

fn nonneg(name: &'static str, value: Real, allow_inf: bool) -> Result<Real, Error> {
    let ok = value >= 0.0 && (value.is_finite() || (allow_inf && value == Real::INFINITY));
    if ok {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name,
            value,
            allowed: if allow_inf {
                ">= 0 (or infinite)"
            } else {
                "finite, >= 0"
            },
        })
    }
}

/// The smallest nonzero moment arm (tilt or twist) a foot may have, as a
/// fraction of its size (a cup's radius, a pad's larger arm): below it the
/// limit's cone is too thin for the solvers' double-precision projections
/// (an arm of 1e-11 of the radius gave a safety factor of 3e-11 where 0
/// gives 2.9), and it carries less than a millionth of what the foot's
/// size would. Give 0 for a foot without that moment capacity.
pub const MIN_ARM_RATIO: Real = 1e-6;

fn arm(name: &'static str, arm: Real, size: Real) -> Result<Real, Error> {
    if arm > 0.0 && arm < MIN_ARM_RATIO * size {
        return Err(Error::Parameter {
            name,
            value: arm,
            allowed: "0, or at least 1e-6 of the foot's size (a cup's radius, a pad's larger arm), m",
        });
    }
    Ok(arm)
}

impl Contact {
    /// The ideal point contact of today's planar model: any force, no
    /// moment, no limit.
    pub const IDEAL_POINT: Contact = Contact {
        holding: Real::INFINITY,
        mu: Real::INFINITY,
        tilt_arm: 0.0,
        twist_arm: 0.0,
        size: 0.0,
    };

    /// A point contact (force only) with holding force `holding` (N, 0 for a
    /// foot that only rests, infinite for no pull-off limit) and friction
    /// `mu` (infinite for no slip limit).
    ///
    /// Fails with [`Error::Parameter`] for a negative or NaN value.
    pub fn point(holding: Real, mu: Real) -> Result<Self, Error> {
        Ok(Self {
            holding: nonneg("holding force", holding, true)?,
            mu: nonneg("friction coefficient", mu, true)?,
            tilt_arm: 0.0,
            twist_arm: 0.0,
            size: 0.0,
        })
    }

    /// A suction cup: `F_s` given or `dp pi r^2`; `rho = r` or
    /// `moment_capacity / F_s`; `kappa = (2/3) mu r`.
    ///
    /// Fails with [`Error::Parameter`] for a non-positive radius or holding
    /// force, a negative friction coefficient or moment capacity, any
    /// non-finite value, or a nonzero arm below [`MIN_ARM_RATIO`] of the
    /// radius.
    pub fn suction_cup(cup: &SuctionCup) -> Result<Self, Error> {
        let r = cup.radius;
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::Parameter {
                name: "cup radius",
                value: r,
                allowed: "finite, > 0 m",
            });
        }
        let holding = match cup.holding {
            Holding::Force(f) => f,
            Holding::Vacuum(dp) => nonneg("vacuum", dp, false)? * std::f64::consts::PI * r * r,
        };
        if !(holding.is_finite() && holding > 0.0) {
            return Err(Error::Parameter {
                name: "holding force",
                value: holding,
                allowed: "finite, > 0 N",
            });
        }
        let mu = nonneg("friction coefficient", cup.mu, false)?;
        let rho = match cup.moment_capacity {
            None => r,
            Some(m) => nonneg("moment capacity", m, false)? / holding,
        };
        Ok(Self {
            holding,
            mu,
            tilt_arm: arm("tilt arm (moment capacity / holding force)", rho, r)?,
            twist_arm: arm("twist arm (2/3 mu r)", 2.0 / 3.0 * mu * r, r)?,
            size: r,
        })
    }

    /// A magnet or dry-adhesive pad: `rho = moment_capacity / F_s`, `kappa =
    /// twist_capacity / F_s` or `(2/3) mu rho`.
    ///
    /// Fails with [`Error::Parameter`] for a non-positive holding force, a
    /// negative value or a non-finite one, or a nonzero arm below
    /// [`MIN_ARM_RATIO`] of the larger arm.
    pub fn pad(pad: &Pad) -> Result<Self, Error> {
        let holding = pad.holding;
        if !(holding.is_finite() && holding > 0.0) {
            return Err(Error::Parameter {
                name: "holding force",
                value: holding,
                allowed: "finite, > 0 N",
            });
        }
        let mu = nonneg("friction coefficient", pad.mu, false)?;
        let rho = nonneg("moment capacity", pad.moment_capacity, false)? / holding;
        let kappa = match pad.twist_capacity {
            None => 2.0 / 3.0 * mu * rho,
            Some(t) => nonneg("twist capacity", t, false)? / holding,
        };
        let size = rho.max(kappa);
        Ok(Self {
            holding,
            mu,
            tilt_arm: arm("tilt arm (moment capacity / holding force)", rho, size)?,
            twist_arm: arm("twist arm (twist capacity / holding force)", kappa, size)?,
            size,
        })
    }

    /// The same foot with another holding force (N, >= 0 or infinite), the
    /// arms kept: what a sweep of the holding force varies.
    ///
    /// Fails with [`Error::Parameter`] for a negative or NaN value.
    pub fn with_holding(mut self, holding: Real) -> Result<Self, Error> {
        self.holding = nonneg("holding force", holding, true)?;
        Ok(self)
    }

    /// Holding force `F_s`, N (infinite: no limit).
    pub fn holding(&self) -> Real {
        self.holding
    }
    /// Friction coefficient (infinite: no slip limit).
    pub fn mu(&self) -> Real {
        self.mu
    }
    /// Tilt arm `rho`, m: moment capacity about in-surface axes per newton of
    /// effective normal load.
    pub fn tilt_arm(&self) -> Real {
        self.tilt_arm
    }
    /// Twist arm `kappa`, m.
    pub fn twist_arm(&self) -> Real {
        self.twist_arm
    }
    /// The length `l` that weighs this foot's moments in `min-norm`
    /// (`|m|^2 / l^2`), m: the cup's radius, a pad's arm.
    pub fn size(&self) -> Real {
        self.size
    }

    /// Whether the foot has any limit (a finite holding force).
    pub(crate) fn limited(&self) -> bool {
        self.holding.is_finite()
    }
    pub(crate) fn has_tilt(&self) -> bool {
        self.tilt_arm > 0.0
    }
    pub(crate) fn has_twist(&self) -> bool {
        self.twist_arm > 0.0
    }
}

/// The safety factor's engineering defaults (vacuum-gripper makers' design
/// rules, e.g. Schmalz's; see `docs/stability.md`).
pub mod safety {
    use crate::Real;
    /// Smooth, dense surfaces (glass, metal, sealed stone).
    pub const SMOOTH: Real = 1.5;
    /// Rough, porous, oily or otherwise critical surfaces (a minimum).
    pub const ROUGH: Real = 2.0;
}
