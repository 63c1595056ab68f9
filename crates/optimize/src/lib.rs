//! A bounded, derivative-free, seeded and reproducible minimiser for tripod's
//! design and gait parameters (under about 20 variables).
//!
//! A [`Problem`] names its continuous variables with their bounds and its
//! discrete choices (an IK branch per leg, a swing order); the objective is a
//! closure returning `Ok(value)` or `Err(`[`Infeasible`]`)` for a point that
//! fails a check (reach, joint limits, clearance, motors ...). [`minimize`]
//! returns the best **feasible** point found: an infeasible point is never
//! returned (the returned point is evaluated once more to make sure).
//!
//! # Method
//! CMA-ES (the covariance matrix adaptation evolution strategy) from the
//! `cmaes` crate, on the unit cube: variable `x_i` in `[lo_i, hi_i]` is
//! searched as `y_i` with `x_i = lo_i + (hi_i - lo_i) tri(y_i)`, where
//! `tri` is the triangle wave that is the identity on `[0, 1]` and reflects
//! at both ends (continuous, so an optimum on a bound is approached from
//! inside, and no sample ever leaves the box). Infeasible points get the
//! death penalty `1e30 (1 + violation)`: CMA-ES ranks, so every infeasible
//! point ranks below every feasible one, and among infeasible points a
//! smaller violation ranks higher, which leads the search back to the
//! feasible set. After the first run, `restarts` more runs with doubled
//! population each (IPOP) search more globally; the best feasible point of
//! all runs wins.
//!
//! **Discrete choices** are enumerated in an outer loop: every combination
//! of choices gets its own continuous search (with its own seed derived from
//! the seed and the combination's index) and the best feasible result over
//! all combinations is returned. This is exact for the discrete part and
//! cheap for what tripod has (2^3 = 8 branch combinations); rounding a
//! continuous variable would make the objective piecewise constant, which no
//! continuous method handles well. The budget is per combination.
//!
//! **Guarantees**: the result is feasible, and the same seed gives the same
//! result bit for bit, serial or parallel (the population is evaluated in
//! parallel with rayon, but every value lands at its sample's index and the
//! update is serial). **Limits**: CMA-ES is a local method with global
//! tendencies; it finds the global optimum of a smooth problem reliably, not
//! of a problem with many isolated feasible islands; tolerances are on the
//! search distribution, not a certificate of optimality (docs/optimization.md).
//!
//! # Why CMA-ES (cmaes 0.2) and not argmin 0.11
//! Both were read (docs.rs and the sources) and run on this crate's tests
//! (docs/optimization.md, "Why a second nalgebra"). `argmin` is the
//! better-kept project (an organisation, regular releases), but of its
//! derivative-free solvers Nelder-Mead has no bounds, no seed and evaluates
//! one point at a time (precise on a smooth problem, it stays in the basin it
//! starts in), and particle swarm has bounds (it clamps), a seeded RNG and
//! parallel evaluation (`rayon` feature) but converges slowly and
//! imprecisely on smooth problems. `cmaes` 0.2 (one maintainer; 0.2.2, of
//! December 2024, is the current release) implements CMA-ES, the standard
//! derivative-free method for smooth problems of a few to a hundred
//! variables: invariant to scaling and rotation of the variables, fast to
//! converge to high precision, seeded (`seed`), with parallel population
//! evaluation (`next_parallel`, rayon) and per-generation stepping (`next`),
//! which drives the progress callback.
//! It has no bounds and no constraints: the reflection and the death penalty
//! above add them. Its default `plotters` feature is turned off.
//!
//! # Example
//! ```
//! use tripod_optimize::{Infeasible, Options, Problem, minimize};
//! // Minimise (x - 0.3)^2 + (y + 2)^2 on [0, 1] x [-1, 1]: optimum (0.3, -1), on a bound.
//! let problem = Problem::new()
//!     .variable("x", 0.0, 1.0).unwrap()
//!     .variable("y", -1.0, 1.0).unwrap();
//! let f = |p: &tripod_optimize::Point| -> Result<f64, Infeasible> {
//!     Ok((p.x[0] - 0.3).powi(2) + (p.x[1] + 2.0).powi(2))
//! };
//! let s = minimize(&problem, f, &Options::default(), |_| {}).unwrap();
//! assert!((s.x[0] - 0.3).abs() < 1e-6 && (s.x[1] + 1.0).abs() < 1e-6);
//! ```
//!
//! # Dependencies
//! `cmaes` (above; it brings its own nalgebra 0.33, rand 0.8 and rayon) and
//! `thiserror`. That nalgebra 0.33 is a second copy beside the workspace's
//! 0.35: no optimiser on crates.io does what `cmaes` does on 0.35 or without
//! nalgebra. `cmaes` with what it brings costs about 44 s of CPU in a clean
//! release build of `tripod` (about half of it the nalgebra copy) and 231 kB
//! of its stripped binary (docs/optimization.md, "Why a second nalgebra").
//! The test `duplicates` (tests/it/duplicates.rs) fails when the duplicates
//! this crate brings change.

use cmaes::{CMAESOptions, DVector};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The penalty base of an infeasible point (see the crate docs).
pub const PENALTY: f64 = 1e30;

/// An optimisation error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A variable's bounds or start are out of range.
    #[error("variable {name}: {what} (allowed: {allowed})")]
    Variable {
        /// The variable.
        name: String,
        /// What is wrong, with the numbers.
        what: String,
        /// The allowed range.
        allowed: &'static str,
    },
    /// A discrete choice has no options, or a name is used twice.
    #[error("choice {name}: {what}")]
    Choice {
        /// The choice.
        name: String,
        /// What is wrong.
        what: String,
    },
    /// An option is out of range.
    #[error("optimizer option {name} = {value} is out of range (allowed: {allowed})")]
    Options {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The problem has neither variables nor choices.
    #[error("nothing to optimise: no variables and no choices")]
    Empty,
    /// No evaluated point was feasible.
    #[error("no feasible point in {evaluations} evaluations (the least infeasible: {reason})")]
    NoFeasiblePoint {
        /// Evaluations made.
        evaluations: usize,
        /// Why the least infeasible point was infeasible.
        reason: String,
    },
    /// The best point was infeasible when evaluated again: the objective is
    /// not deterministic.
    #[error(
        "the objective is not deterministic: the best point ({value}) was infeasible when evaluated again: {reason}"
    )]
    NotDeterministic {
        /// Its value the first time.
        value: f64,
        /// Why it failed the second time.
        reason: String,
    },
}

/// Why a point is infeasible, and by how much (for guiding the search back).
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasible {
    /// What failed (shown when no point is feasible).
    pub reason: String,
    /// How badly, `>= 0` (any consistent measure; 0 when unknown).
    pub violation: f64,
}

impl Infeasible {
    /// An infeasible point with `reason` and `violation`.
    pub fn new(reason: impl Into<String>, violation: f64) -> Self {
        Self {
            reason: reason.into(),
            violation,
        }
    }
}

/// A continuous variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name (a config key such as `gait.stroke`).
    pub name: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound, `> lower`.
    pub upper: f64,
    /// Where the search starts (the middle of the bounds unless given).
    pub start: f64,
}

/// A discrete choice among named options (e.g. `legs[1].branch`: positive,
/// negative).
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// Its name.
    pub name: String,
    /// The options.
    pub options: Vec<String>,
}

/// The variables and choices of a problem.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Problem {
    /// The continuous variables, in order.
    pub variables: Vec<Variable>,
    /// The discrete choices, in order.
    pub choices: Vec<Choice>,
}

impl Problem {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a variable in `[lower, upper]`, starting in the middle.
    pub fn variable(self, name: &str, lower: f64, upper: f64) -> Result<Self, Error> {
        self.variable_from(name, lower, upper, 0.5 * (lower + upper))
    }

    /// Adds a variable in `[lower, upper]` starting at `start` (e.g. the
    /// config's value). Fails on non-finite or empty bounds, a start outside
    /// them, or a name used twice.
    pub fn variable_from(
        mut self,
        name: &str,
        lower: f64,
        upper: f64,
        start: f64,
    ) -> Result<Self, Error> {
        let err = |what: String, allowed| Error::Variable {
            name: name.into(),
            what,
            allowed,
        };
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(err(
                format!("bounds [{lower}, {upper}]"),
                "finite, lower < upper",
            ));
        }
        if !(start >= lower && start <= upper) {
            return Err(err(
                format!("start {start} outside [{lower}, {upper}]"),
                "lower <= start <= upper",
            ));
        }
        self.check_name(name)?;
        self.variables.push(Variable {
            name: name.into(),
            lower,
            upper,
            start,
        });
        Ok(self)
    }

    /// Adds a discrete choice among `options` (at least one).
    pub fn choice(mut self, name: &str, options: &[&str]) -> Result<Self, Error> {
        if options.is_empty() {
            return Err(Error::Choice {
                name: name.into(),
                what: "has no options".into(),
            });
        }
        self.check_name(name)?;
        self.choices.push(Choice {
            name: name.into(),
            options: options.iter().map(|s| s.to_string()).collect(),
        });
        Ok(self)
    }

    fn check_name(&self, name: &str) -> Result<(), Error> {
        let used = self.variables.iter().any(|v| v.name == name)
            || self.choices.iter().any(|c| c.name == name);
        if used {
            Err(Error::Choice {
                name: name.into(),
                what: "the name is used twice".into(),
            })
        } else {
            Ok(())
        }
    }

    /// The number of combinations of the discrete choices (1 without any).
    pub fn combinations(&self) -> usize {
        self.choices.iter().map(|c| c.options.len()).product()
    }

    /// The `k`-th combination of choices (mixed radix, the first choice
    /// varying fastest).
    pub fn combination(&self, mut k: usize) -> Vec<usize> {
        self.choices
            .iter()
            .map(|c| {
                let i = k % c.options.len();
                k /= c.options.len();
                i
            })
            .collect()
    }

    /// The index of the variable called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }
}

/// A point handed to the objective: the variables' values in order, and the
/// index of the option taken for each choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point<'a> {
    /// Continuous values, within their bounds.
    pub x: &'a [f64],
    /// Option index per choice.
    pub choices: &'a [usize],
}

/// Options of [`minimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The seed: the same seed gives the same result.
    pub seed: u64,
    /// Objective evaluations per combination of choices, per run including
    /// restarts (a run may exceed it by less than one population).
    pub max_evaluations: usize,
    /// Stop a run when the search distribution's step is below `tolerance`
    /// times each variable's range, or the best values of recent generations
    /// differ by less than `tolerance` (absolute, in objective units).
    pub tolerance: f64,
    /// Population size (`None`: CMA-ES's default `4 + 3 ln n`).
    pub population: Option<usize>,
    /// Extra runs with doubled population (IPOP); 0 for a single run.
    pub restarts: usize,
    /// Evaluate each population in parallel (rayon).
    pub parallel: bool,
}

impl Default for Options {
    /// Seed 1, 2000 evaluations, tolerance 1e-10, two restarts, parallel.
    fn default() -> Self {
        Self {
            seed: 1,
            max_evaluations: 2000,
            tolerance: 1e-10,
            population: None,
            restarts: 2,
            parallel: true,
        }
    }
}

/// What the progress callback sees after each generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Evaluations so far, over all combinations.
    pub evaluations: usize,
    /// The total budget: `max_evaluations x combinations`.
    pub budget: usize,
    /// The best feasible value so far.
    pub best: Option<f64>,
    /// The combination being searched (0-based) and how many there are.
    pub combination: (usize, usize),
}

/// One row of the history: after a generation, the best feasible value so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryEntry {
    /// Evaluations so far.
    pub evaluations: usize,
    /// The best feasible value so far (`None` before the first feasible point).
    pub best: Option<f64>,
}

/// The result of [`minimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The best feasible point's variables.
    pub x: Vec<f64>,
    /// The best feasible point's choices.
    pub choices: Vec<usize>,
    /// Its objective value.
    pub value: f64,
    /// Objective evaluations, including the final re-evaluation.
    pub evaluations: usize,
    /// How many evaluations were infeasible.
    pub infeasible: usize,
    /// The best value after every generation.
    pub history: Vec<HistoryEntry>,
}

/// The triangle wave: identity on [0, 1], reflecting at both ends.
fn tri(y: f64) -> f64 {
    let s = y.rem_euclid(2.0);
    if s <= 1.0 { s } else { 2.0 - s }
}

fn to_box(vars: &[Variable], y: &DVector<f64>, x: &mut [f64]) {
    for ((xi, v), yi) in x.iter_mut().zip(vars).zip(y.iter()) {
        *xi = (v.lower + (v.upper - v.lower) * tri(*yi)).clamp(v.lower, v.upper);
    }
}

/// The least-infeasible point seen (deterministic under parallel evaluation:
/// the least violation, then the first reason in lexical order).
type Least = Mutex<Option<(f64, String)>>;

fn note(least: &Least, inf: &Infeasible) {
    let mut g = least.lock().unwrap_or_else(|e| e.into_inner());
    let better = match &*g {
        None => true,
        Some((v, r)) => inf.violation < *v || (inf.violation == *v && inf.reason < *r),
    };
    if better {
        *g = Some((inf.violation, inf.reason.clone()));
    }
}

type Best = Option<(f64, Vec<f64>, Vec<usize>)>;

/// Keeps the better of `best` and a feasible (`value < PENALTY`) point; on
/// equal values the earlier one stays.
fn consider(best: &mut Best, value: f64, x: Vec<f64>, choices: &[usize]) {
    if value.abs() < PENALTY && best.as_ref().is_none_or(|(b, _, _)| value < *b) {
        *best = Some((value, x, choices.to_vec()));
    }
}

/// Minimises `objective` over `problem` (see the crate docs for the method).
///
/// `progress` is called after every generation. Returns the best feasible
/// point, evaluated once more to confirm it is feasible; fails when no point
/// was feasible, naming the least infeasible one's reason.
pub fn minimize<F, P>(
    problem: &Problem,
    objective: F,
    options: &Options,
    mut progress: P,
) -> Result<Solution, Error>
where
    F: Fn(&Point<'_>) -> Result<f64, Infeasible> + Sync,
    P: FnMut(&Progress),
{
    let o = options;
    if problem.variables.is_empty() && problem.choices.is_empty() {
        return Err(Error::Empty);
    }
    if o.max_evaluations < 1 {
        return Err(Error::Options {
            name: "max_evaluations",
            value: o.max_evaluations as f64,
            allowed: ">= 1",
        });
    }
    if !(o.tolerance > 0.0 && o.tolerance < 1.0) {
        return Err(Error::Options {
            name: "tolerance",
            value: o.tolerance,
            allowed: "(0, 1)",
        });
    }
    if o.population.is_some_and(|p| p < 4) {
        return Err(Error::Options {
            name: "population",
            value: o.population.unwrap_or(0) as f64,
            allowed: ">= 4",
        });
    }
    let vars = &problem.variables;
    let n = vars.len();
    let combos = problem.combinations();
    let budget = o.max_evaluations.saturating_mul(combos);
    let infeasible = AtomicUsize::new(0);
    let least: Least = Mutex::new(None);
    let mut evaluations = 0usize;
    let mut history = Vec::new();
    let mut best: Best = None;

    // The objective in CMA-ES's coordinates, for one combination.
    let value_of = |choices: &[usize], x: &[f64]| -> f64 {
        match objective(&Point { x, choices }) {
            Ok(v) if v.is_finite() && v.abs() < PENALTY => v,
            Ok(v) => {
                infeasible.fetch_add(1, Ordering::Relaxed);
                note(
                    &least,
                    &Infeasible::new(
                        format!("the objective is {v}, not a finite value"),
                        f64::MAX,
                    ),
                );
                PENALTY * 2.0
            }
            Err(inf) => {
                infeasible.fetch_add(1, Ordering::Relaxed);
                note(&least, &inf);
                let viol = if inf.violation.is_finite() && inf.violation >= 0.0 {
                    inf.violation.min(1e200)
                } else {
                    0.0
                };
                PENALTY * (1.0 + viol)
            }
        }
    };

    for k in 0..combos {
        let choices = problem.combination(k);
        if n == 0 {
            // Only discrete choices: one evaluation per combination.
            evaluations += 1;
            let v = value_of(&choices, &[]);
            consider(&mut best, v, Vec::new(), &choices);
        } else {
            let y0: Vec<f64> = vars
                .iter()
                .map(|v| (v.start - v.lower) / (v.upper - v.lower))
                .collect();
            let mut used = 0usize;
            let mut pop = o
                .population
                .unwrap_or(4 + (3.0 * (n as f64).ln()).floor() as usize);
            for run in 0..=o.restarts {
                if used >= o.max_evaluations {
                    break;
                }
                let seed = o
                    .seed
                    .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                    .wrapping_add((k as u64) << 16)
                    .wrapping_add(run as u64);
                let f = |y: &DVector<f64>| {
                    let mut x = vec![0.0; n];
                    to_box(vars, y, &mut x);
                    value_of(&choices, &x)
                };
                let mut es = CMAESOptions::new(y0.clone(), 0.3)
                    .population_size(pop)
                    .seed(seed)
                    .max_function_evals(o.max_evaluations - used)
                    .tol_x(o.tolerance)
                    .tol_fun(o.tolerance)
                    .tol_fun_hist(o.tolerance)
                    .fun_target(f64::NEG_INFINITY)
                    .build(&f)
                    .map_err(|e| Error::Options {
                        name: "population",
                        value: pop as f64,
                        allowed: match e {
                            cmaes::options::InvalidOptionsError::PopulationSize => ">= 4",
                            _ => "valid CMA-ES options",
                        },
                    })?;
                loop {
                    let done = if o.parallel {
                        es.next_parallel()
                    } else {
                        es.next()
                    };
                    let gen_evals = es.function_evals();
                    if let Some(ind) = es.current_best_individual() {
                        let mut x = vec![0.0; n];
                        to_box(vars, &ind.point, &mut x);
                        consider(&mut best, ind.value, x, &choices);
                    }
                    let b = best.as_ref().map(|b| b.0);
                    history.push(HistoryEntry {
                        evaluations: evaluations + gen_evals,
                        best: b,
                    });
                    progress(&Progress {
                        evaluations: evaluations + gen_evals,
                        budget,
                        best: b,
                        combination: (k, combos),
                    });
                    if done.is_some() {
                        break;
                    }
                }
                let e = es.function_evals();
                used += e;
                evaluations += e;
                pop *= 2;
            }
        }
    }
    let Some((value, x, choices)) = best else {
        let reason = least
            .into_inner()
            .unwrap_or_else(|e| e.into_inner())
            .map(|(_, r)| r)
            .unwrap_or_else(|| "none evaluated".into());
        return Err(Error::NoFeasiblePoint {
            evaluations,
            reason,
        });
    };
    // Confirm: never return a point the objective rejects.
    evaluations += 1;
    match objective(&Point {
        x: &x,
        choices: &choices,
    }) {
        Ok(v) if v.is_finite() => Ok(Solution {
            x,
            choices,
            value: v,
            evaluations,
            infeasible: infeasible.into_inner(),
            history,
        }),
        Ok(v) => Err(Error::NotDeterministic {
            value,
            reason: format!("the objective is {v}"),
        }),
        Err(inf) => Err(Error::NotDeterministic {
            value,
            reason: inf.reason,
        }),
    }
}
