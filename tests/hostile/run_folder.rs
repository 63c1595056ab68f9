//! Mutated simulate runs leave one whole run folder and no temporaries.

use crate::*;

/// Names a run may not leave behind: the run folder's staging sibling and a
/// file's temporary (docs/cli.md, "Run folders").
pub(crate) fn leftover(dir: &Path) -> Option<String> {
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|n| n.starts_with(".tripod-staging") || n.contains(".tmp-"))
}

/// The run folder's files, by name.
pub(crate) fn folder(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    (n, std::fs::read(e.path()).unwrap_or_default())
                })
                .collect()
        })
        .unwrap_or_default()
}

/// `simulate CONFIG --no-plots --rate 10 --out runs/R` over randomly mutated
/// configs, into a folder that holds an earlier run: no panic, no temporary
/// or staging folder left beside or inside it, and the folder holds one
/// whole run: the earlier run byte for byte when the new one fails, the new
/// one when it succeeds (its run.toml names the config it ran and as many
/// samples as its CSV has rows).
#[test]
pub(crate) fn mutated_simulate_runs_leave_one_whole_run_and_no_temporaries() {
    let base = scratch().join("runs");
    let dir = base.join("R");
    std::fs::create_dir_all(&base).unwrap();
    let args = |cfg: &str| -> Vec<String> {
        ["simulate", cfg, "--no-plots", "--rate", "10", "--out"]
            .iter()
            .map(|s| s.to_string())
            .chain([dir.display().to_string()])
            .collect()
    };
    let good = scratch().join("good.toml").display().to_string();
    run(&args(&good)).unwrap().unwrap();
    let (accepted, refused) = (
        std::sync::atomic::AtomicUsize::new(0),
        std::sync::atomic::AtomicUsize::new(0),
    );
    let strategy = prop::collection::vec((prop::sample::select(numeric_keys()), mutation()), 1..3);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(40));
    runner
        .run(&strategy, |edits| {
            // These runs never shorten an array: a `Drop` leaves its key
            // as it is.
            let doc = mutated(edits.iter().filter(|(_, m)| !matches!(m, Mutation::Drop)));
            let Ok(text) = toml::to_string(&doc) else {
                return Ok(());
            };
            // Long runs are only validated: at 10 Hz, a cycle of 60 s is 601 samples.
            if tripod_config::parse("f.toml", &text).is_ok_and(|c| c.gait.cycle_time > 60.0) {
                return Ok(());
            }
            let path = scratch().join("fuzz-run.toml");
            std::fs::write(&path, &text).unwrap();
            let before = folder(&dir);
            let result = run(&args(&path.display().to_string()))?;
            for d in [&base, &dir] {
                let l = leftover(d);
                prop_assert!(l.is_none(), "left {l:?} in {}", d.display());
            }
            let after = folder(&dir);
            let names: Vec<&String> = after.keys().collect();
            prop_assert_eq!(names, vec!["run.toml", "simulation.csv"]);
            match result {
                Err(_) => {
                    refused.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    prop_assert!(after == before, "a failed run changed the folder");
                }
                Ok(_) => {
                    accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let manifest = String::from_utf8_lossy(&after["run.toml"]);
                    let m: Value = manifest
                        .parse::<toml::Table>()
                        .map(Value::Table)
                        .map_err(|e| TestCaseError::fail(format!("run.toml: {e}")))?;
                    prop_assert_eq!(m.get("config").and_then(Value::as_str), Some(text.as_str()));
                    let rows = String::from_utf8_lossy(&after["simulation.csv"])
                        .lines()
                        .count()
                        - 1;
                    prop_assert_eq!(
                        m.get("samples").and_then(Value::as_integer),
                        Some(rows as i64)
                    );
                }
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let (a, r) = (accepted.into_inner(), refused.into_inner());
    eprintln!("{a} mutated runs succeeded, {r} failed");
    assert!(
        a >= 3 && r >= 3,
        "{a} succeeded, {r} failed: too few of one kind"
    );
}
