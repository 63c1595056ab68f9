//! `[optimize]` (tripod optimize, docs/cli.md): the objective, the
//! variables, the seed and the evaluations, as written.

use super::Ctx;
use crate::bounds;
use crate::fmt::quoted;
use crate::locate::line_col;
use crate::raw::{RawOptimize, S};
use crate::{Error, OptimizeSection};

/// `[optimize]`: printable text of bounded length, at most
/// [`bounds::OPTIMIZE_VARY_MAX`] variables, a seed of 0 or more, and
/// evaluations in [`bounds::OPTIMIZE_EVALUATIONS`]. The words themselves
/// (objective names, key paths, ranges) are checked by `tripod optimize`.
pub(super) fn optimize(cx: &Ctx<'_>, raw: &RawOptimize) -> Result<OptimizeSection, Error> {
    let max = bounds::OPTIMIZE_TEXT_MAX_CHARS;
    let text = |s: &S<String>, key: &str| -> Result<(String, (usize, usize)), Error> {
        let v = s.get_ref();
        if !v.chars().any(crate::fmt::unsafe_char)
            && !v.trim().is_empty()
            && v.chars().count() <= max
        {
            return Ok((v.clone(), line_col(cx.text, s.span().start)));
        }
        let shown: String = v.chars().take(60).collect();
        let more = if shown.len() < v.len() { "..." } else { "" };
        Err(cx.value_err(
            s.span(),
            key,
            format!("{}{more}", quoted(&shown)),
            format!("printable text of 1 to {max} characters"),
        ))
    };
    let objective = match &raw.objective {
        Some(o) => Some(text(o, "optimize.objective")?),
        None => None,
    };
    let mut vary = Vec::new();
    if let Some(list) = &raw.vary {
        if list.get_ref().len() > bounds::OPTIMIZE_VARY_MAX {
            return Err(cx.value_err(
                list.span(),
                "optimize.vary",
                format!("{} entries", list.get_ref().len()),
                format!("up to {} entries", bounds::OPTIMIZE_VARY_MAX),
            ));
        }
        for (i, v) in list.get_ref().iter().enumerate() {
            vary.push(text(v, &format!("optimize.vary[{}]", i + 1))?);
        }
    }
    let seed = match &raw.seed {
        Some(s) if *s.get_ref() >= 0 => Some(*s.get_ref() as u64),
        Some(s) => {
            return Err(cx.value_err(
                s.span(),
                "optimize.seed",
                s.get_ref().to_string(),
                format!("0 to {}", i64::MAX),
            ));
        }
        None => None,
    };
    let (lo, hi) = bounds::OPTIMIZE_EVALUATIONS;
    let evaluations = match &raw.evaluations {
        Some(e) if (lo..=hi).contains(e.get_ref()) => Some(*e.get_ref() as usize),
        Some(e) => {
            return Err(cx.value_err(
                e.span(),
                "optimize.evaluations",
                e.get_ref().to_string(),
                format!("{lo} to {hi}"),
            ));
        }
        None => None,
    };
    Ok(OptimizeSection {
        objective,
        vary,
        seed,
        evaluations,
    })
}
