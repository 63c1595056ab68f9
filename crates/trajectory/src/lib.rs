//! Linear segments with parabolic blends (LSPB, Craig 1986 section 7.3), the
//! profile of the paper's eqs. (4)-(5), with the blend factor `K`.
//!
//! A profile goes from `q0` at `t = 0` to `qf` at `t = tf`, at rest at both
//! ends: a parabola of constant acceleration `+acc` up to the blend time `tb`,
//! a straight line of constant speed `acc * tb`, and a parabola of `-acc` over
//! the last `tb`. The paper sets the blend acceleration from the least one
//! that admits a solution:
//!
//! ```text
//! |acc| = K * 4 |qf - q0| / tf^2,    K > 1,
//! tb    = tf/2 - sqrt(acc^2 tf^2 - 4 acc (qf - q0)) / (2 |acc|)
//!       = tf/2 * (1 - sqrt((K - 1) / K))
//! ```
//!
//! (`tb = 0.3909 tf` for the paper's `K = 1.05`.) The second form does not
//! divide by `qf - q0`, so a joint that does not move stays put with zero
//! speed and acceleration. The profile knows nothing of joints or feet: the
//! same [`Lspb`] serves a joint angle (rad) or a distance along a foot's path
//! (m). Position, speed and acceleration are analytic; outside `[0, tf]` the
//! profile is clamped (at rest at `q0` before, at `qf` after).
//!
//! # Example
//! ```
//! use tripod_trajectory::Lspb;
//! let p = Lspb::new(0.0, 1.0, 2.0, 1.05).unwrap();
//! assert_eq!(p.sample(0.0).q, 0.0);
//! assert!((p.sample(2.0).q - 1.0).abs() < 1e-15);
//! assert!((p.blend_time() - 0.3909 * 2.0).abs() < 1e-4);
//! assert!((p.peak_speed() - p.acceleration() * p.blend_time()).abs() < 1e-15);
//! assert!(Lspb::new(0.0, 1.0, 2.0, 1.0).is_err()); // K must exceed 1
//! ```

/// A scalar type alias kept local so that this crate depends on nothing.
pub type Real = f64;

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// `K` is not greater than 1: no real blend time exists.
    #[error("blend factor K = {k} is out of range (allowed: K > 1, and finite)")]
    BlendFactor {
        /// The value given.
        k: Real,
    },
    /// The duration is not positive and finite.
    #[error("duration tf = {tf} s is out of range (allowed: 0 < tf, finite)")]
    Duration {
        /// The value given, s.
        tf: Real,
    },
    /// The inputs are finite but the profile's acceleration `4 K (qf - q0) / tf^2`
    /// is not representable (overflows or underflows).
    #[error(
        "q0 = {q0}, qf = {qf}, tf = {tf} s give a blend acceleration outside the floating-point range (allowed: |4 K (qf - q0) / tf^2| finite and non-zero for qf != q0)"
    )]
    Scale {
        /// Start value.
        q0: Real,
        /// End value.
        qf: Real,
        /// Duration, s.
        tf: Real,
    },
    /// An end point is NaN or infinite.
    #[error("{name} = {value} is not finite")]
    NotFinite {
        /// Which end point.
        name: &'static str,
        /// The value given.
        value: Real,
    },
}

/// Position, speed and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Position (rad for a joint, m for a path).
    pub q: Real,
    /// Speed, per second.
    pub qd: Real,
    /// Acceleration, per second squared.
    pub qdd: Real,
}

/// One LSPB profile from `q0` to `qf` over `tf` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lspb {
    q0: Real,
    qf: Real,
    tf: Real,
    tb: Real,
    /// Signed blend acceleration.
    acc: Real,
}

impl Lspb {
    /// The profile from `q0` to `qf` over `tf` s with blend factor `k`.
    ///
    /// Fails when `k <= 1` (or not finite), `tf <= 0` (or not finite), or an
    /// end point is not finite.
    pub fn new(q0: Real, qf: Real, tf: Real, k: Real) -> Result<Self, Error> {
        if !(k.is_finite() && k > 1.0) {
            return Err(Error::BlendFactor { k });
        }
        if !(tf.is_finite() && tf > 0.0) {
            return Err(Error::Duration { tf });
        }
        for (name, value) in [("q0", q0), ("qf", qf)] {
            if !value.is_finite() {
                return Err(Error::NotFinite { name, value });
            }
        }
        let delta = qf - q0;
        let acc = k * 4.0 * delta / (tf * tf);
        let tb = 0.5 * tf * (1.0 - ((k - 1.0) / k).sqrt());
        // Extreme but finite inputs can overflow `acc` or `delta`, or
        // underflow `tf^2`; such a profile cannot be evaluated faithfully.
        if !(acc.is_finite() && delta.is_finite() && tb > 0.0 && (acc != 0.0 || delta == 0.0)) {
            return Err(Error::Scale { q0, qf, tf });
        }
        Ok(Self {
            q0,
            qf,
            tf,
            tb,
            acc,
        })
    }

    /// The start value.
    pub fn start(&self) -> Real {
        self.q0
    }

    /// The end value.
    pub fn end(&self) -> Real {
        self.qf
    }

    /// The duration `tf`, s.
    pub fn duration(&self) -> Real {
        self.tf
    }

    /// The blend time `tb`, s: the length of each parabolic piece.
    pub fn blend_time(&self) -> Real {
        self.tb
    }

    /// The signed blend acceleration (`+acc` on the first blend).
    pub fn acceleration(&self) -> Real {
        self.acc
    }

    /// The signed speed on the linear segment, `acc * tb`: the peak speed.
    pub fn peak_speed(&self) -> Real {
        self.acc * self.tb
    }

    /// Position, speed and acceleration at `t` s (clamped to `[0, tf]`; a NaN
    /// `t` counts as before the start).
    ///
    /// The phases are half-open, `[0, tb)`, `[tb, tf - tb)`, `[tf - tb, tf)`,
    /// then rest from `tf` on: a sample at exactly a phase boundary belongs
    /// to the phase that starts there, so its acceleration is that phase's
    /// one-sided limit from the right (`+acc` at `t = 0`, `0` at `tb`, `-acc`
    /// at `tf - tb`, `0` at `tf`; docs/gait.md, "At a phase boundary").
    /// Position and speed are continuous, so only `qdd` depends on this.
    #[inline]
    // `!(t >= 0.0)` on purpose: a NaN time takes the rest-at-start branch.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn sample(&self, t: Real) -> State {
        let (tf, tb, acc) = (self.tf, self.tb, self.acc);
        if t >= tf {
            State {
                q: self.qf,
                qd: 0.0,
                qdd: 0.0,
            }
        } else if !(t >= 0.0) {
            State {
                q: self.q0,
                qd: 0.0,
                qdd: 0.0,
            }
        } else if t < tb {
            State {
                q: self.q0 + 0.5 * acc * t * t,
                qd: acc * t,
                qdd: acc,
            }
        } else if t < tf - tb {
            State {
                q: self.q0 + acc * tb * (t - 0.5 * tb),
                qd: acc * tb,
                qdd: 0.0,
            }
        } else {
            let r = tf - t;
            State {
                q: self.qf - 0.5 * acc * r * r,
                qd: acc * r,
                qdd: -acc,
            }
        }
    }
}
