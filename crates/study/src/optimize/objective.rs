//! The objectives of a design (by their command-line names, weighted sums) and the metrics a run gives them.

use super::*;

/// The most combinations of discrete choices.
pub const MAX_CHOICE_COMBINATIONS: usize = 64;

/// The objectives, by their command-line names.
pub const OBJECTIVES: [&str; 7] = [
    "peak-torque",
    "peak-hip-torque",
    "peak-knee-torque",
    "rms-torque",
    "energy-per-metre",
    "cycle-time",
    "required-adhesion",
];

const ALLOWED_OBJECTIVES: &str = "peak-torque, peak-hip-torque, peak-knee-torque, rms-torque, energy-per-metre, cycle-time, required-adhesion, or NAME=WEIGHT,...";

/// The index of required-adhesion in [`OBJECTIVES`].
pub(crate) const ADHESION: usize = 6;

/// One term of the objective: a metric and its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Index into [`OBJECTIVES`].
    pub metric: usize,
    /// Its weight, `> 0`.
    pub weight: Real,
}

/// The objective: a weighted sum of metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// The terms, in the order given.
    pub terms: Vec<Term>,
}

fn obj_err(message: String) -> Error {
    Error::Argument {
        arg: "--objective",
        message,
    }
}

impl Objective {
    /// Parses `peak-torque` or `peak-torque=1,rms-torque=0.5`.
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let shown = |s: &str| tripod_config::fmt::terminal(s).into_owned();
        let mut terms: Vec<Term> = Vec::new();
        if spec.trim().is_empty() {
            return Err(obj_err(format!(
                "the objective is empty (allowed: {ALLOWED_OBJECTIVES})"
            )));
        }
        for part in spec.split(',') {
            let (name, weight) = match part.split_once('=') {
                Some((n, w)) => (n.trim(), Some(w.trim())),
                None => (part.trim(), None),
            };
            let metric = OBJECTIVES.iter().position(|o| *o == name).ok_or_else(|| {
                obj_err(format!(
                    "`{}` is not an objective (allowed: {ALLOWED_OBJECTIVES})",
                    shown(name)
                ))
            })?;
            let weight = match weight {
                None => 1.0,
                Some(w) => match w.parse::<Real>() {
                    Ok(x) if x.is_finite() && x > 0.0 && x <= 1e12 => x,
                    _ => {
                        return Err(obj_err(format!(
                            "the weight `{}` of {name} is not a number in (0, 1e12] (allowed: NAME=WEIGHT with WEIGHT > 0)",
                            shown(w)
                        )));
                    }
                },
            };
            if terms.iter().any(|t| t.metric == metric) {
                return Err(obj_err(format!("{name} is given twice")));
            }
            terms.push(Term { metric, weight });
        }
        Ok(Self { terms })
    }

    /// Whether a term needs the stability analysis.
    pub fn needs_stability(&self) -> bool {
        self.terms.iter().any(|t| t.metric == ADHESION)
    }

    /// The objective's value for `m`.
    pub fn value(&self, m: &Metrics) -> Real {
        self.terms
            .iter()
            .map(|t| t.weight * m.metric(t.metric).unwrap_or(Real::INFINITY))
            .sum()
    }

    /// `peak-torque=1,rms-torque=0.5`, or `peak-torque` for one term of weight 1.
    pub fn describe(&self) -> String {
        if let [t] = self.terms[..]
            && t.weight == 1.0
        {
            return OBJECTIVES[t.metric].to_string();
        }
        self.terms
            .iter()
            .map(|t| format!("{}={}", OBJECTIVES[t.metric], num(t.weight)))
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// What a feasible design scores.
#[derive(Debug, Clone)]
pub struct Metrics {
    /// Largest |total torque| of any joint over the cycle, N m.
    pub peak_torque: Real,
    /// Largest |torque| of any hip (joint 1) over the cycle, N m.
    pub peak_hip_torque: Real,
    /// Largest |torque| of any knee (joint 2) over the cycle, N m.
    pub peak_knee_torque: Real,
    /// Largest RMS torque of any joint over the cycle, N m.
    pub rms_torque: Real,
    /// `sum over joints of integral |tau q'| dt` over one cycle, divided by
    /// the stroke, J/m.
    pub energy_per_metre: Real,
    /// The cycle time, s.
    pub cycle_time: Real,
    /// The largest required holding force of any support foot over the
    /// cycle, N (with contacts configured).
    pub required_adhesion: Option<Real>,
    /// The run's statistics.
    pub stats: Stats,
    /// The motor check (with `[motors]`).
    pub motors: Option<MotorReport>,
}

impl Metrics {
    /// Metric `k` of [`OBJECTIVES`].
    pub fn metric(&self, k: usize) -> Option<Real> {
        match k {
            0 => Some(self.peak_torque),
            1 => Some(self.peak_hip_torque),
            2 => Some(self.peak_knee_torque),
            3 => Some(self.rms_torque),
            4 => Some(self.energy_per_metre),
            5 => Some(self.cycle_time),
            _ => self.required_adhesion,
        }
    }
}
