//! Randomly mutated numbers in the config: no inf, NaN or null in any output.

use crate::*;

/// Whether `text` holds a non-finite number as a word.
pub(crate) fn non_finite_word(text: &str) -> Option<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .find(|w| ["inf", "Infinity", "infinity", "NaN", "nan"].contains(w))
        .map(String::from)
}

/// The JSON fields that are null by design (docs/cli.md's schemas: no error,
/// no reason, no selected branch, no clearance of an unreachable pose).
pub(crate) const NULLABLE: &[&str] = &[
    "error",
    "reason",
    "selection_error",
    "selected",
    "clearance_m",
];

/// The path of a null in `v` other than a [`NULLABLE`] field: serde_json
/// writes a non-finite number as null.
pub(crate) fn unexpected_null(v: &serde_json::Value, at: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(at.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| unexpected_null(x, &format!("{at}[{i}]"))),
        serde_json::Value::Object(o) => o.iter().find_map(|(k, x)| {
            if x.is_null() && NULLABLE.contains(&k.as_str()) {
                None
            } else {
                unexpected_null(x, &format!("{at}.{k}"))
            }
        }),
        _ => None,
    }
}

/// A finite value from anywhere in the f64 range, with the ends and the
/// subnormals often.
pub(crate) fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(
            &[
                1e300,
                -1e300,
                5e-324,
                -5e-324,
                f64::MAX,
                f64::MIN,
                f64::MIN_POSITIVE,
                1e-300,
                1e9,
                -1e9,
                0.0,
                -0.0,
                1e3,
                1e5,
                1e-3,
            ][..]
        ),
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -10.0f64..10.0,
        0.0f64..0.2,
    ]
}

/// A change to one numeric key: a new number, or (on an array) one element
/// more or less.
#[derive(Debug, Clone)]
pub(crate) enum Mutation {
    Number(f64),
    Extra(f64),
    Drop,
}

pub(crate) fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => finite().prop_map(Mutation::Number),
        1 => finite().prop_map(Mutation::Extra),
        1 => Just(Mutation::Drop),
    ]
}

/// Every number and number array of the paper's config, as key paths.
pub(crate) fn numeric_keys() -> Vec<Vec<Seg>> {
    let doc = Value::Table(tripod_config::PAPER_ROBOT_TOML.parse().unwrap());
    keys()
        .into_iter()
        .filter(|p| {
            matches!(
                get(&doc, p),
                Some(Value::Float(_) | Value::Integer(_) | Value::Array(_)) | None
            ) && !matches!(get(&doc, p), Some(Value::Array(a)) if a.iter().any(|v| v.is_table()))
        })
        .collect()
}

/// The paper's config with `edits` applied: a number put at its key (at
/// every element of an array), an element added to or dropped from an
/// array; an edit that does not fit its key leaves it as it is.
pub(crate) fn mutated<'a>(edits: impl IntoIterator<Item = &'a (Vec<Seg>, Mutation)>) -> Value {
    let mut doc = Value::Table(tripod_config::PAPER_ROBOT_TOML.parse().unwrap());
    for (path, m) in edits {
        let new = match (m, get(&doc, path)) {
            (Mutation::Number(x), Some(Value::Array(a))) => {
                Value::Array(a.iter().map(|_| Value::Float(*x)).collect())
            }
            (Mutation::Number(x), _) => Value::Float(*x),
            (Mutation::Extra(x), Some(Value::Array(a))) => {
                let mut a = a.clone();
                a.push(Value::Float(*x));
                Value::Array(a)
            }
            (Mutation::Drop, Some(Value::Array(a))) => {
                let mut a = a.clone();
                a.pop();
                Value::Array(a)
            }
            (_, Some(v)) => v.clone(),
            (_, None) => continue,
        };
        set(&mut doc, path, new);
    }
    doc
}

/// Runs `check`, `report --format json` and `ik --format json` on the
/// paper's config with `edits` applied; returns whether that config was
/// valid.
pub(crate) fn mutated_run(edits: &[(Vec<Seg>, Mutation)]) -> Result<bool, TestCaseError> {
    scratch();
    let doc = mutated(edits);
    let Ok(text) = toml::to_string(&doc) else {
        return Ok(false);
    };
    let path = scratch().join("fuzz-finite.toml");
    std::fs::write(&path, &text).unwrap();
    let p = path.display().to_string();
    let (valid, cheap) = match tripod_config::parse("fuzz.toml", &text) {
        Ok(cfg) => (true, cfg.gait.cycle_time <= 60.0),
        Err(e) => {
            let m = e.to_string();
            prop_assert!(non_finite_word(&m).is_none(), "{m}");
            (false, false)
        }
    };
    let mut runs = vec![vec!["ik", &p, "--format", "json"]];
    if cheap {
        runs.push(vec!["check", &p, "--format", "json"]);
        runs.push(vec!["report", &p, "--rate", "10", "--format", "json"]);
    }
    for args in runs {
        let args = strings(&args);
        match run(&args)? {
            Ok(out) => {
                let word = non_finite_word(&out);
                prop_assert!(word.is_none(), "{args:?}: {word:?}\n{out}");
                let v: serde_json::Value = serde_json::from_str(&out)
                    .map_err(|e| TestCaseError::fail(format!("{args:?}: not JSON: {e}")))?;
                let null = unexpected_null(&v, "");
                prop_assert!(null.is_none(), "{args:?}: null at {null:?}\n{out}");
            }
            Err(e) => {
                let m = e.message();
                prop_assert!(non_finite_word(&m).is_none(), "{args:?}: {m}");
            }
        }
    }
    Ok(valid)
}

/// Randomly mutated configs (numbers from the whole finite f64 range, one
/// to three keys at a time, arrays with an element too many or too few):
/// `check`, `report --format json` and `ik --format json` never panic and
/// never print inf, NaN or null (where a number belongs), neither in their
/// answer nor in their error. Enough of the mutated configs are valid for
/// the commands to have run on them.
#[test]
pub(crate) fn mutated_configs_never_print_inf_nan_or_null() {
    let accepted = std::sync::atomic::AtomicUsize::new(0);
    let strategy = prop::collection::vec((prop::sample::select(numeric_keys()), mutation()), 1..4);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(160));
    runner
        .run(&strategy, |edits| {
            if mutated_run(&edits)? {
                accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let n = accepted.into_inner();
    eprintln!("{n} of 160 mutated configs were valid");
    assert!(n >= 10, "only {n} of 160 mutated configs were valid");
}
