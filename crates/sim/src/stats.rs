//! Running statistics of a simulated motion: what a motor is chosen by.

use crate::Tick;
use tripod_gait::Phase;
use tripod_geometry::{LEGS, Real};

/// Minimum, maximum and RMS of one torque component of one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComponentStats {
    /// Smallest value, N m.
    pub min: Real,
    /// Largest value, N m.
    pub max: Real,
    sum_sq: Real,
    n: usize,
}

impl Default for ComponentStats {
    fn default() -> Self {
        Self {
            min: Real::INFINITY,
            max: Real::NEG_INFINITY,
            sum_sq: 0.0,
            n: 0,
        }
    }
}

impl ComponentStats {
    fn add(&mut self, x: Real) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sum_sq += x * x;
        self.n += 1;
    }

    /// Root mean square over the samples, N m.
    pub fn rms(&self) -> Real {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as Real).sqrt()
        }
    }

    /// Largest magnitude, N m.
    pub fn peak(&self) -> Real {
        if self.n == 0 {
            0.0
        } else {
            self.min.abs().max(self.max.abs())
        }
    }
}

/// Everything recorded for one joint.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointStats {
    /// Inertial part `M q''`.
    pub inertial: ComponentStats,
    /// Coriolis and centrifugal part.
    pub coriolis: ComponentStats,
    /// Gravity part.
    pub gravity: ComponentStats,
    /// Body-acceleration part.
    pub body: ComponentStats,
    /// Foot-reaction part.
    pub foot: ComponentStats,
    /// Total motor torque.
    pub total: ComponentStats,
    /// Total torque while the leg swings.
    pub total_swing: ComponentStats,
    /// Total torque while the leg supports.
    pub total_support: ComponentStats,
    /// Largest |speed|, rad/s.
    pub peak_speed: Real,
    /// Largest |speed| in swing and in support, rad/s.
    pub peak_speed_phase: [Real; 2],
    /// Largest |acceleration| in swing and in support, rad/s^2.
    pub peak_acc_phase: [Real; 2],
    /// Largest |mechanical power| `|tau q'|`, W.
    pub peak_power: Real,
    /// `integral of |tau q'| dt`, J (over the whole run).
    pub energy_abs: Real,
    /// `integral of max(tau q', 0) dt`: work the motor puts in, J.
    pub energy_positive: Real,
    last_power: Option<(Real, Real)>,
}

/// Statistics of a run, per leg and joint, accumulated tick by tick.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stats {
    /// `joints[leg][joint]`.
    pub joints: [[JointStats; 2]; LEGS],
    /// Largest |foot force| per leg, N.
    pub peak_foot_force: [Real; LEGS],
    /// Largest distance of each support foot from its contact point, m
    /// (filled by the caller through [`Stats::add_slide`]).
    pub slide: [Real; LEGS],
    /// Ticks seen.
    pub ticks: usize,
}

impl Stats {
    /// Adds one tick.
    pub fn add(&mut self, tick: &Tick) {
        self.ticks += 1;
        let t = tick.gait.t;
        for (i, leg) in tick.gait.legs.iter().enumerate() {
            let parts = &tick.torques.legs[i];
            let swing = leg.phase == Phase::Swing;
            let f = tick.torques.feet[i];
            self.peak_foot_force[i] = self.peak_foot_force[i].max(f.norm());
            for j in 0..2 {
                let s = &mut self.joints[i][j];
                s.inertial.add(parts.inertial[j]);
                s.coriolis.add(parts.coriolis[j]);
                s.gravity.add(parts.gravity[j]);
                s.body.add(parts.body[j]);
                s.foot.add(parts.foot[j]);
                s.total.add(parts.total[j]);
                if swing {
                    s.total_swing.add(parts.total[j])
                } else {
                    s.total_support.add(parts.total[j])
                }
                let ph = usize::from(!swing);
                s.peak_speed = s.peak_speed.max(leg.qd[j].abs());
                s.peak_speed_phase[ph] = s.peak_speed_phase[ph].max(leg.qd[j].abs());
                s.peak_acc_phase[ph] = s.peak_acc_phase[ph].max(leg.qdd[j].abs());
                let p = parts.total[j] * leg.qd[j];
                s.peak_power = s.peak_power.max(p.abs());
                if let Some((t0, p0)) = s.last_power {
                    let dt = t - t0;
                    s.energy_abs += 0.5 * (p0.abs() + p.abs()) * dt;
                    s.energy_positive += 0.5 * (p0.max(0.0) + p.max(0.0)) * dt;
                }
                s.last_power = Some((t, p));
            }
        }
    }

    /// Records a support foot's distance from its contact point, m.
    pub fn add_slide(&mut self, leg: usize, distance: Real) {
        self.slide[leg] = self.slide[leg].max(distance);
    }
}
