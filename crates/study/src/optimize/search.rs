//! The search: the problem of the varied keys, the minimisation, the optimum read back from its TOML.

use super::*;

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
