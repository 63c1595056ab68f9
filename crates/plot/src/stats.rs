//! The numbers of `tripod report`, computed from a loaded run with the
//! definitions of `tripod_sim::Stats` (crates/sim/src/stats.rs).

use crate::{COMPONENTS, Error, Series};
use serde::Serialize;

/// Minimum, maximum and RMS of one torque component of one joint, N m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ComponentSummary {
    /// Smallest value, N m.
    pub min: f64,
    /// Largest value, N m.
    pub max: f64,
    /// Root mean square over the samples, N m.
    pub rms: f64,
}

impl ComponentSummary {
    /// Largest magnitude, N m.
    pub fn peak(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }

    fn of(v: &[f64]) -> Self {
        let (mut min, mut max, mut sq) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
        for &x in v {
            min = min.min(x);
            max = max.max(x);
            sq += x * x;
        }
        Self {
            min,
            max,
            rms: (sq / v.len().max(1) as f64).sqrt(),
        }
    }
}

/// What one joint's motor must do over the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointSummary {
    /// Per component, in the order of [`COMPONENTS`](crate::COMPONENTS)
    /// (inertial, coriolis, gravity, body, foot, total).
    pub components: [ComponentSummary; 6],
    /// Largest |speed|, rad/s.
    pub peak_speed: f64,
    /// Largest |mechanical power| `|tau q'|`, W.
    pub peak_power: f64,
    /// `integral of |tau q'| dt` over the run (trapezoids), J.
    pub energy_abs: f64,
    /// `integral of max(tau q', 0) dt` over the run: work put in, J.
    pub energy_positive: f64,
}

/// The report's numbers for a whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// `joints[leg][joint]`, index 0 is leg 1 and joint 1 (the hip).
    pub joints: [[JointSummary; 2]; 3],
    /// Largest |foot force| per leg, N.
    pub peak_foot_force: [f64; 3],
    /// Largest support-foot slide per leg, m.
    pub slide: [f64; 3],
    /// Cycles in the run (largest value of the `cycle` column).
    pub cycles: usize,
    /// Samples.
    pub samples: usize,
    /// Time span, s.
    pub duration: f64,
}

impl RunSummary {
    /// Computes the summary of `series`.
    ///
    /// Power is `total torque x speed` at each sample; energies integrate it
    /// with the trapezoid rule between consecutive samples, as
    /// `tripod_sim::Stats` does. The CSV keeps 10 significant digits, so
    /// the figures agree with the in-process ones to better than 1e-7
    /// relative (tested).
    /// Fails with [`Error::MissingColumn`] when a column is missing.
    pub fn from_series(series: &Series) -> Result<Self, Error> {
        let t = series.time()?;
        let zero = ComponentSummary {
            min: 0.0,
            max: 0.0,
            rms: 0.0,
        };
        let mut joints = [[JointSummary {
            components: [zero; 6],
            peak_speed: 0.0,
            peak_power: 0.0,
            energy_abs: 0.0,
            energy_positive: 0.0,
        }; 2]; 3];
        for (l, leg) in joints.iter_mut().enumerate() {
            for (j, slot) in leg.iter_mut().enumerate() {
                let comp = |c: &str| series.require(&format!("leg{}_tau{}_{c}_Nm", l + 1, j + 1));
                let mut components = [zero; 6];
                for (k, c) in COMPONENTS.iter().enumerate() {
                    components[k] = ComponentSummary::of(comp(c.column)?);
                }
                let tau = comp("total")?;
                let qd = series.require(&format!("leg{}_qd{}_rad_s", l + 1, j + 1))?;
                let (mut peak_speed, mut peak_power, mut e_abs, mut e_pos) =
                    (0.0f64, 0.0f64, 0.0, 0.0);
                for k in 0..t.len() {
                    let p = tau[k] * qd[k];
                    peak_speed = peak_speed.max(qd[k].abs());
                    peak_power = peak_power.max(p.abs());
                    if k > 0 {
                        let p0 = tau[k - 1] * qd[k - 1];
                        let dt = t[k] - t[k - 1];
                        e_abs += 0.5 * (p0.abs() + p.abs()) * dt;
                        e_pos += 0.5 * (p0.max(0.0) + p.max(0.0)) * dt;
                    }
                }
                *slot = JointSummary {
                    components,
                    peak_speed,
                    peak_power,
                    energy_abs: e_abs,
                    energy_positive: e_pos,
                };
            }
        }
        let mut peak_foot_force = [0.0; 3];
        let mut slide = [0.0; 3];
        for l in 0..3 {
            let fx = series.require(&format!("leg{}_force_x_N", l + 1))?;
            let fy = series.require(&format!("leg{}_force_y_N", l + 1))?;
            peak_foot_force[l] = fx
                .iter()
                .zip(fy)
                .map(|(x, y)| x.hypot(*y))
                .fold(0.0, f64::max);
            slide[l] = series
                .require(&format!("leg{}_slide_m", l + 1))?
                .iter()
                .copied()
                .fold(0.0, f64::max);
        }
        let cycles = series
            .require("cycle")?
            .iter()
            .copied()
            .fold(1.0, f64::max)
            .round() as usize;
        Ok(Self {
            joints,
            peak_foot_force,
            slide,
            cycles,
            samples: series.len(),
            duration: series.duration()?,
        })
    }
}

/// The paper's reported torque ranges (Section 6), N m, for joint 1 and
/// joint 2 over all legs.
pub const PAPER_RANGES: [(f64, f64); 2] = [(-0.004, 0.00585), (-0.00003, 0.00007)];
