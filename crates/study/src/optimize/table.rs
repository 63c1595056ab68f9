//! The before/after table of an optimisation.

use super::*;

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
