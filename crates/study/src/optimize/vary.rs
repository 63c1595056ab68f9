//! The varied keys (`--vary`, `[optimize]` `vary`): ranges and choices, their grammar, and the edits they make.

use super::*;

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
