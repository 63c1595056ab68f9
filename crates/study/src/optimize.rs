//! `tripod optimize`: minimise an objective over config values with bounds
//! (and discrete choices), subject to every check tripod has
//! (docs/optimization.md, "tripod optimize").
//!
//! A design is the config with the varied keys set (`tripod_config::edit`,
//! the key spelling of `tripod sweep`). It is feasible when the config
//! validates (ranges, reach of the start pose), the whole gait passes
//! `tripod check`'s gait check (reach, joint limits, clearance, singularity
//! margin at 1 kHz), every motor of `[motors]` follows the cycle (envelope
//! and RMS, at the same samples as `tripod check`), and, with contacts
//! configured, the robot stays on the wall (`tripod check`'s stability
//! analysis). The objective is scored on the same one-cycle run as the
//! motor check. The search is `tripod_optimize::minimize` (CMA-ES, seeded;
//! the population is evaluated in parallel with rayon, and the result does
//! not depend on the thread count).

use crate::{Contacts, Error, Study};
use std::fmt::Write as _;
use tripod_config::RobotConfig;
use tripod_config::edit::{Document, EditError, EditValue, KeyPath};
use tripod_config::fmt::exact as num;
use tripod_geometry::{LEGS, Real};
use tripod_motor::MotorReport;
use tripod_optimize::{Infeasible, Options, Point, Problem, minimize};
use tripod_sim::Stats;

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
const ADHESION: usize = 6;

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

/// Checks `cfg` as `tripod check` does ([`crate::check`] at 1 kHz) and
/// scores it on the same run; `Err` names the first check it fails (the
/// gait, then the motors, then the contacts), with a penalty that orders
/// the failures for the search.
pub fn evaluate(cfg: &RobotConfig) -> Result<Metrics, Infeasible> {
    let gait = |e: Error| match e {
        Error::Gait { cause, .. } => format!("gait: {cause}"),
        e => e.message(),
    };
    let study = Study::checked(cfg).map_err(|e| Infeasible::new(gait(e), 20.0))?;
    let dt = crate::check_step(study.gait().duration(), 1000.0);
    let poses = study
        .check_motion(1.0 / dt)
        .map_err(|e| Infeasible::new(gait(e), 10.0))?;
    let checked = crate::check::run_checks(&study, 1.0 / dt, poses, Contacts::Mark, false)
        .map_err(|e| match e {
            Error::Stability { line, .. } => Infeasible::new(format!("stability: {line}"), 6.0),
            e => Infeasible::new(e.message(), 10.0),
        })?;
    let motors = checked.motors;
    if let Some(report) = &motors
        && let Err(v) = report.verdict()
    {
        let margin = report.limiting_report().margin().0;
        return Err(Infeasible::new(
            format!("motor: {v}"),
            1.0 + (-margin).clamp(0.0, 4.0),
        ));
    }
    if let Some(line) = checked.first_fall {
        return Err(Infeasible::new(format!("stability: {line}"), 6.0));
    }
    let required_adhesion = checked.stability.map(|s| {
        s.stages
            .iter()
            .flat_map(|st| st.required_holding_n.iter().flatten().copied())
            .fold(0.0, Real::max)
    });
    let stats = checked.stats;
    let j = stats.joints.iter().flatten();
    let peak_torque = j.clone().map(|s| s.total.peak()).fold(0.0, Real::max);
    let rms_torque = j.clone().map(|s| s.total.rms()).fold(0.0, Real::max);
    let energy: Real = j.map(|s| s.energy_abs).sum();
    let peak_of = |k: usize| {
        (0..LEGS)
            .map(|l| stats.joints[l][k].total.peak())
            .fold(0.0, Real::max)
    };
    Ok(Metrics {
        peak_torque,
        peak_hip_torque: peak_of(0),
        peak_knee_torque: peak_of(1),
        rms_torque,
        energy_per_metre: energy / cfg.gait.stroke,
        cycle_time: cfg.gait.cycle_time,
        required_adhesion,
        stats,
        motors,
    })
}

/// A varied key: a continuous range or a list of choices.
#[derive(Debug, Clone)]
pub enum Vary {
    /// `KEY=LO:HI` (or the older `KEY=LO..HI`).
    Range {
        /// The key.
        key: KeyPath,
        /// Lower bound.
        lower: Real,
        /// Upper bound.
        upper: Real,
    },
    /// `KEY=A,B,...`.
    Choice {
        /// The key.
        key: KeyPath,
        /// The options (numbers or words).
        options: Vec<EditValue>,
    },
}

fn vary_err(message: String) -> Error {
    Error::Argument {
        arg: "--vary",
        message,
    }
}

const VARY_FORMS: &str = "KEY=LO:HI (a range) or KEY=A,B,... (choices)";

fn bound(text: &str, what: &str, spec: &str) -> Result<Real, Error> {
    let t = text.trim();
    match t.parse::<Real>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(vary_err(format!(
            "`{spec}`: {what} `{t}` is not finite (allowed: finite numbers, LO < HI)"
        ))),
        Err(_) => Err(vary_err(format!(
            "`{spec}`: {what} `{t}` is not a number (allowed: {VARY_FORMS})"
        ))),
    }
}

impl Vary {
    /// Parses one `--vary`.
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let shown = tripod_config::fmt::terminal(spec).into_owned();
        let (key, values) = spec
            .split_once('=')
            .ok_or_else(|| vary_err(format!("`{shown}` is not {VARY_FORMS}")))?;
        let key = KeyPath::parse(key).map_err(|m| vary_err(format!("`{shown}`: {m}")))?;
        // One grammar for ranges with `tripod sweep --set KEY=START:STOP:STEPS`:
        // a range is LO:HI; the older LO..HI is read the same (with a hint,
        // [`Vary::hint`]); steps are a sweep's, not an optimisation's.
        let range = match values.split(':').collect::<Vec<_>>()[..] {
            [lo, hi] => Some((lo, hi)),
            [_, _, _] => {
                return Err(vary_err(format!(
                    "`{shown}`: START:STOP:STEPS is a sweep's grid (`tripod sweep --set`); an optimisation takes bounds, KEY=LO:HI"
                )));
            }
            [_] => values.split_once(".."),
            _ => return Err(vary_err(format!("`{shown}` is not {VARY_FORMS}"))),
        };
        if let Some((lo, hi)) = range {
            let lower = bound(lo, "LO", &shown)?;
            let upper = bound(hi, "HI", &shown)?;
            if lower >= upper {
                return Err(vary_err(format!(
                    "`{shown}`: the range {}:{} is empty (allowed: LO < HI)",
                    num(lower),
                    num(upper)
                )));
            }
            return Ok(Vary::Range { key, lower, upper });
        }
        let options: Vec<EditValue> = values
            .split(',')
            .map(|o| {
                let o = o.trim();
                if o.is_empty() {
                    return Err(vary_err(format!(
                        "`{shown}`: an empty choice (allowed: {VARY_FORMS})"
                    )));
                }
                Ok(match o.parse::<Real>() {
                    Ok(x) if x.is_finite() => EditValue::Number(x),
                    Ok(_) => {
                        return Err(vary_err(format!(
                            "`{shown}`: the choice `{o}` is not finite"
                        )));
                    }
                    Err(_) => EditValue::Text(o.to_string()),
                })
            })
            .collect::<Result<_, _>>()?;
        if options.len() < 2 {
            return Err(vary_err(format!(
                "`{shown}`: one value is nothing to choose from (allowed: {VARY_FORMS}, at least two choices)"
            )));
        }
        for (k, o) in options.iter().enumerate() {
            if options[..k].contains(o) {
                return Err(vary_err(format!("`{shown}`: a choice is given twice")));
            }
        }
        Ok(Vary::Choice { key, options })
    }

    /// A hint for a spec written in the older range form `KEY=LO..HI`
    /// (read as `KEY=LO:HI`, the one range grammar of `tripod sweep --set`
    /// and `tripod optimize --vary`); `None` for any other spec.
    pub fn hint(spec: &str) -> Option<String> {
        let (key, values) = spec.split_once('=')?;
        let (lo, hi) = values.split_once("..").filter(|_| !values.contains(':'))?;
        Some(format!(
            "`{}`: ranges are written {}={}:{} (the grammar of `tripod sweep --set START:STOP:STEPS`); LO..HI is read the same",
            tripod_config::fmt::terminal(spec),
            tripod_config::fmt::terminal(key.trim()),
            tripod_config::fmt::terminal(lo.trim()),
            tripod_config::fmt::terminal(hi.trim())
        ))
    }

    /// The key.
    pub fn key(&self) -> &KeyPath {
        match self {
            Vary::Range { key, .. } | Vary::Choice { key, .. } => key,
        }
    }
}

/// The text of an option, as the config takes it.
pub fn option_text(v: &EditValue) -> String {
    match v {
        EditValue::Number(x) => num(*x),
        EditValue::Text(t) => t.clone(),
    }
}

/// Checks every varied key against the document: it must exist (or be an
/// optional key of a table that does) and take the values given. Fails
/// with a `--vary` error passed through `context` with the 0-based index
/// of the offending entry (the caller names the config's `optimize.vary[i]`
/// when the entry came from there).
pub fn check_keys(
    doc: &Document,
    vary: &[Vary],
    context: impl Fn(usize, Error) -> Error,
) -> Result<(), Error> {
    for (k, v) in vary.iter().enumerate() {
        if vary[..k].iter().any(|w| w.key() == v.key()) {
            return Err(context(
                k,
                vary_err(format!("`{}` is varied twice", v.key())),
            ));
        }
    }
    for (k, v) in vary.iter().enumerate() {
        let fail = |e| Err(context(k, e));
        let probes: Vec<EditValue> = match v {
            Vary::Range { lower, .. } => vec![EditValue::Number(*lower)],
            Vary::Choice { options, .. } => options.clone(),
        };
        for p in probes {
            match doc.with_values(&[(v.key(), p.clone())]) {
                Err(EditError::Key { message, .. }) => {
                    return fail(vary_err(format!("`{}`: {message}", v.key())));
                }
                Err(EditError::Config(e @ tripod_config::Error::Parse { .. })) => {
                    return fail(vary_err(format!(
                        "`{}` = {}: the config does not take it: {}",
                        v.key(),
                        option_text(&p),
                        e.reason()
                    )));
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// The edits of a point: the ranges' values in order, then each choice's
/// option.
pub fn edits<'a>(vary: &'a [Vary], x: &[Real], choices: &[usize]) -> Vec<(&'a KeyPath, EditValue)> {
    let (mut i, mut c) = (0, 0);
    vary.iter()
        .map(|v| match v {
            Vary::Range { key, .. } => {
                i += 1;
                (key, EditValue::Number(x[i - 1]))
            }
            Vary::Choice { key, options } => {
                c += 1;
                (key, options[choices[c - 1]].clone())
            }
        })
        .collect()
}

/// Why an edited design is not a config, without the edited document's
/// file and line.
pub fn edit_reason(e: &EditError) -> String {
    match e {
        EditError::Config(e) => format!("config: {}", e.reason()),
        e => e.to_string(),
    }
}

/// One row of the before/after table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// What the row shows, with its unit.
    pub name: String,
    /// Before (the config as given); `null` when infeasible or absent.
    pub before: Option<Real>,
    /// After (the optimised config).
    pub after: Option<Real>,
}

/// The rows: the objective, its metrics, then every peak per joint.
pub fn rows(obj: &Objective, before: Option<&Metrics>, after: &Metrics) -> Vec<Row> {
    let mut rows = vec![Row {
        name: format!("objective {}", obj.describe()),
        before: before.map(|m| obj.value(m)),
        after: Some(obj.value(after)),
    }];
    let units = ["N m", "N m", "N m", "N m", "J/m", "s", "N"];
    for (k, name) in OBJECTIVES.iter().enumerate() {
        if k == ADHESION && after.required_adhesion.is_none() {
            continue;
        }
        rows.push(Row {
            name: format!("{name} ({})", units[k]),
            before: before.and_then(|m| m.metric(k)),
            after: after.metric(k),
        });
    }
    for l in 0..LEGS {
        for j in 0..2 {
            let of = |m: &Metrics| {
                let s = &m.stats.joints[l][j];
                [s.total.peak(), s.total.rms(), s.peak_speed, s.peak_power]
            };
            let b = before.map(of);
            let a = of(after);
            for (k, what) in [
                "peak |torque| (N m)",
                "RMS torque (N m)",
                "peak |speed| (rad/s)",
                "peak |power| (W)",
            ]
            .iter()
            .enumerate()
            {
                rows.push(Row {
                    name: format!("leg {} joint {}: {what}", l + 1, j + 1),
                    before: b.map(|b| b[k]),
                    after: Some(a[k]),
                });
            }
        }
    }
    if after.motors.is_some() {
        let m = |m: &Metrics| m.motors.as_ref().map(|r| r.limiting_report().margin().0);
        rows.push(Row {
            name: "smallest motor margin (1 at rest, 0 on the limit)".into(),
            before: before.and_then(m),
            after: m(after),
        });
    }
    rows
}

/// The table as text.
pub fn render_rows(rows: &[Row], before_note: &str) -> String {
    let mut s = String::new();
    let w = rows
        .iter()
        .map(|r| r.name.len())
        .max()
        .unwrap_or(10)
        .max(10);
    let _ = writeln!(
        s,
        "  {:<w$}  {:>13}  {:>13}  {:>8}",
        "", "before", "after", "change"
    );
    let cell = |x: Option<Real>| match x {
        Some(v) => format!("{v:.6e}"),
        None => before_note.to_string(),
    };
    for r in rows {
        let change = match (r.before, r.after) {
            (Some(b), Some(a)) if b != 0.0 => format!("{:+.1} %", 100.0 * (a / b - 1.0)),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "  {:<w$}  {:>13}  {:>13}  {:>8}",
            r.name,
            cell(r.before),
            cell(r.after),
            change
        );
    }
    s
}

/// A varied number in `tripod.optimize.v1`.
#[derive(Debug, serde::Serialize)]
pub struct VariableJson {
    /// The key.
    pub key: String,
    /// Lower bound.
    pub lower: Real,
    /// Upper bound.
    pub upper: Real,
    /// The config's value (`null` when the key is absent).
    pub before: Option<Real>,
    /// The search's start.
    pub start: Real,
    /// The optimum.
    pub after: Real,
}

/// A varied choice in `tripod.optimize.v1`.
#[derive(Debug, serde::Serialize)]
pub struct ChoiceJson {
    /// The key.
    pub key: String,
    /// The options.
    pub options: Vec<String>,
    /// The config's value (`null` when absent or not text).
    pub before: Option<String>,
    /// The optimum's option.
    pub after: String,
}

/// `tripod optimize --format json` (schema `tripod.optimize.v1`).
#[derive(Debug, serde::Serialize)]
pub struct OptimizeJson {
    /// `"tripod.optimize.v1"`.
    pub schema: &'static str,
    /// The config's source.
    pub source: String,
    /// The objective, as given.
    pub objective: String,
    /// The seed.
    pub seed: u64,
    /// Evaluations per combination of choices.
    pub budget: usize,
    /// Evaluations made.
    pub evaluations: usize,
    /// How many of them were infeasible.
    pub infeasible: usize,
    /// The varied numbers.
    pub variables: Vec<VariableJson>,
    /// The varied choices.
    pub choices: Vec<ChoiceJson>,
    /// Whether the config as given passes every check.
    pub before_feasible: bool,
    /// Why not, when it does not.
    pub before_reason: Option<String>,
    /// Whether the config as given scored best (it is then written as it is).
    pub kept_original: bool,
    /// The before/after table.
    pub rows: Vec<Row>,
    /// The files written, in the output folder.
    pub files: Vec<String>,
}

/// A range's value in the config as given (`None`: the key is absent) and
/// the search's start.
pub type Start = (Option<Real>, Real);

/// The search problem of `vary` on `doc`: the ranges in order (each
/// started at the config's value, clamped into its bounds, or the middle),
/// then the choices; with each range's config value and start. `context`
/// names a bad entry `k` (its place in the config).
///
/// # Errors
/// A range or a choice the optimiser refuses.
pub fn problem(
    doc: &Document,
    vary: &[Vary],
    context: impl Fn(usize, Error) -> Error,
) -> Result<(Problem, Vec<Start>), Error> {
    // The problem: ranges in order, then choices.
    let mut problem = Problem::new();
    let mut starts = Vec::new();
    for (k, v) in vary.iter().enumerate() {
        match v {
            Vary::Range { key, lower, upper } => {
                let before = doc.number_at(key);
                let start = before
                    .unwrap_or(0.5 * (lower + upper))
                    .clamp(*lower, *upper);
                starts.push((before, start));
                problem = problem
                    .variable_from(key.as_str(), *lower, *upper, start)
                    .map_err(|e| {
                        context(
                            k,
                            Error::Argument {
                                arg: "--vary",
                                message: e.to_string(),
                            },
                        )
                    })?;
            }
            Vary::Choice { key, options } => {
                let names: Vec<String> = options.iter().map(option_text).collect();
                let refs: Vec<&str> = names.iter().map(String::as_str).collect();
                problem = problem.choice(key.as_str(), &refs).map_err(|e| {
                    context(
                        k,
                        Error::Argument {
                            arg: "--vary",
                            message: e.to_string(),
                        },
                    )
                })?;
            }
        }
    }
    Ok((problem, starts))
}

/// What an optimisation found.
#[derive(Debug)]
pub struct Optimised {
    /// `tripod.optimize.v1`.
    pub report: OptimizeJson,
    /// The optimised config's text (the original, edited, comments kept).
    pub text: String,
    /// The optimised config.
    pub after: RobotConfig,
    /// The config as given, scored (or why it is infeasible).
    pub before: Result<Metrics, Infeasible>,
}

/// A search to run: the base document, the varied keys, the objective, the
/// seed and the budget (evaluations per combination of choices), and the
/// name of where the bounds came from (`--vary` or `optimize.vary`).
#[derive(Debug, Clone, Copy)]
pub struct Search<'a> {
    /// The config as given.
    pub doc: &'a Document,
    /// The varied keys.
    pub vary: &'a [Vary],
    /// What to minimise.
    pub objective: &'a Objective,
    /// The seed.
    pub seed: u64,
    /// Evaluations per combination of choices.
    pub budget: usize,
    /// Where the bounds came from, for the message of a search that finds
    /// nothing.
    pub bounds: &'static str,
    /// The file names the optimisation writes (`files` in the report).
    pub files: &'a [&'a str],
}

/// Minimises the objective over the search's designs (each checked as
/// `tripod check` does, [`evaluate`]), then writes the optimum back into
/// the config's text with its numbers rounded to 6 significant digits where
/// that stays feasible (then 9, 12, exact), never worse than the config as
/// given. `stop` skips the remaining evaluations once it says so;
/// `progress` sees the search's progress.
///
/// # Errors
/// No design passes every check ([`Error::NoFeasibleDesign`]), or the
/// optimum fails when read back from its TOML.
pub fn search(
    s: &Search<'_>,
    problem: &Problem,
    starts: &[Start],
    stop: &(dyn Fn() -> bool + Sync),
    progress: impl FnMut(&tripod_optimize::Progress),
) -> Result<Optimised, Error> {
    let Search {
        doc,
        vary,
        objective,
        seed,
        budget,
        ..
    } = *s;
    let base = doc.config();
    let before = evaluate(base);
    let score = |p: &Point<'_>| -> Result<f64, Infeasible> {
        if stop() {
            return Err(Infeasible::new("interrupted", 100.0));
        }
        let cfg = doc
            .with_values(&edits(vary, p.x, p.choices))
            .map_err(|e| Infeasible::new(edit_reason(&e), 30.0))?;
        evaluate(&cfg).map(|m| objective.value(&m))
    };
    let options = Options {
        seed,
        max_evaluations: budget,
        tolerance: 1e-9,
        ..Options::default()
    };
    let solved = minimize(problem, score, &options, progress);
    let solution = solved.map_err(|e| Error::NoFeasibleDesign {
        config: base.source.clone(),
        message: format!("within the bounds of {}: {e}", s.bounds),
    })?;

    // The optimised config: the original text edited, comments kept, its
    // numbers rounded to 6 significant digits where that stays feasible
    // (then 9, 12, exact); it is checked again from that text.
    let mut found = None;
    let mut last_reason = String::new();
    for digits in [6, 9, 12, 17] {
        let x: Vec<Real> = solution
            .x
            .iter()
            .zip(&problem.variables)
            .map(|(x, v)| round_sig(*x, digits).clamp(v.lower, v.upper))
            .collect();
        let e = edits(vary, &x, &solution.choices);
        match doc.edited_text(&e) {
            Ok((text, cfg)) => match evaluate(&cfg) {
                Ok(m) => {
                    found = Some((x, text, cfg, m));
                    break;
                }
                Err(inf) => last_reason = inf.reason,
            },
            Err(e) => last_reason = edit_reason(&e),
        }
    }
    let Some((mut x_after, mut text, mut cfg_after, mut after)) = found else {
        return Err(Error::Argument {
            arg: "--vary",
            message: format!(
                "the optimum fails a check when read back from its TOML (a bug): {last_reason}"
            ),
        });
    };
    let mut choices_after = solution.choices.clone();
    // Never worse than the config as given: if that scores better (a small
    // budget), it is the answer, unedited.
    let base_options = base_choices(doc, vary);
    let kept = match (&before, base_options) {
        (Ok(b), Some(k)) if objective.value(b) <= objective.value(&after) => {
            x_after = starts.iter().map(|s| s.1).collect();
            text = doc.text().to_string();
            cfg_after = base.clone();
            after = b.clone();
            choices_after = k;
            true
        }
        _ => false,
    };
    let table = rows(objective, before.as_ref().ok(), &after);

    let mut variables = Vec::new();
    let mut choices = Vec::new();
    let (mut i, mut c) = (0, 0);
    for v in vary {
        match v {
            Vary::Range { key, lower, upper } => {
                variables.push(VariableJson {
                    key: key.to_string(),
                    lower: *lower,
                    upper: *upper,
                    before: starts[i].0,
                    start: starts[i].1,
                    after: x_after[i],
                });
                i += 1;
            }
            Vary::Choice { key, options } => {
                choices.push(ChoiceJson {
                    key: key.to_string(),
                    options: options.iter().map(option_text).collect(),
                    before: doc
                        .text_at(key)
                        .map(str::to_string)
                        .or_else(|| doc.number_at(key).map(num)),
                    after: option_text(&options[choices_after[c]]),
                });
                c += 1;
            }
        }
    }
    let report = OptimizeJson {
        schema: "tripod.optimize.v1",
        source: base.source.clone(),
        objective: objective.describe(),
        seed,
        budget,
        evaluations: solution.evaluations,
        infeasible: solution.infeasible,
        variables,
        choices,
        before_feasible: before.is_ok(),
        before_reason: before.as_ref().err().map(|e| e.reason.clone()),
        kept_original: kept,
        rows: table,
        files: s.files.iter().map(|s| s.to_string()).collect(),
    };

    Ok(Optimised {
        report,
        text,
        after: cfg_after,
        before,
    })
}

/// `x` rounded to `digits` significant digits (17: unchanged).
fn round_sig(x: Real, digits: usize) -> Real {
    if digits >= 17 {
        return x;
    }
    format!("{x:.*e}", digits - 1).parse().unwrap_or(x)
}

/// The option index of each choice in the config as given, when every
/// choice's current value is one of its options.
fn base_choices(doc: &Document, vary: &[Vary]) -> Option<Vec<usize>> {
    vary.iter()
        .filter_map(|v| match v {
            Vary::Choice { key, options } => Some((key, options)),
            Vary::Range { .. } => None,
        })
        .map(|(key, options)| {
            options.iter().position(|o| match o {
                tripod_config::edit::EditValue::Number(x) => doc.number_at(key) == Some(*x),
                tripod_config::edit::EditValue::Text(t) => doc.text_at(key) == Some(t.as_str()),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One grammar for ranges: `LO:HI` (sweep's START:STOP without the
    /// steps); the older `LO..HI` reads the same, with a hint; a sweep's
    /// STEPS is refused with a message that says so.
    #[test]
    fn ranges_are_lo_colon_hi_and_the_old_form_reads_the_same_with_a_hint() {
        let range = |s: &str| match Vary::parse(s) {
            Ok(Vary::Range { lower, upper, .. }) => (lower, upper),
            other => panic!("{s}: {other:?}"),
        };
        assert_eq!(range("gait.stroke=0.02:0.04"), (0.02, 0.04));
        assert_eq!(range("gait.stroke=0.02..0.04"), (0.02, 0.04));
        assert_eq!(range("legs[1].foot[1]=-0.01:0.03"), (-0.01, 0.03));
        assert!(Vary::hint("gait.stroke=0.02:0.04").is_none());
        let h = Vary::hint("gait.stroke=0.02..0.04").unwrap();
        assert!(h.contains("gait.stroke=0.02:0.04"), "{h}");
        let e = Vary::parse("gait.stroke=0.02:0.04:5")
            .unwrap_err()
            .to_string();
        assert!(e.contains("sweep's grid") && e.contains("KEY=LO:HI"), "{e}");
        let e = Vary::parse("gait.stroke=0.04:0.02")
            .unwrap_err()
            .to_string();
        assert!(e.contains("0.04:0.02 is empty"), "{e}");
        assert!(matches!(
            Vary::parse("legs[1].branch=positive,negative"),
            Ok(Vary::Choice { .. })
        ));
    }
}
