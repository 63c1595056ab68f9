//! The duplicated crates that tripod-optimize's dependencies bring into the
//! workspace, pinned: exactly the second nalgebra (0.33, through `cmaes`)
//! and the crates that come with it (docs/optimization.md, "Why a second
//! nalgebra"). A new duplicate, or the end of this one (a `cmaes` release
//! on the workspace's nalgebra), fails here, so that the docs are updated.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// The packages (name, version) of `cargo tree -e normal` with `args`, at
/// the versions of `Cargo.lock`: what gets built into a binary.
fn packages(args: &[&str]) -> BTreeSet<(String, String)> {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "-e", "normal", "--prefix", "none"])
        .args(["--format", "{p}"])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .expect("cargo tree prints UTF-8")
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            Some((words.next()?.to_string(), words.next()?.to_string()))
        })
        .collect()
}

#[test]
fn the_only_duplicates_it_brings_are_the_second_nalgebra() {
    // What tripod-optimize links, against what the rest of the workspace
    // links without it.
    let ours = packages(&["-p", "tripod-optimize"]);
    let rest = packages(&[
        "--workspace",
        "--exclude",
        "tripod-optimize",
        "--prune",
        "tripod-optimize",
    ]);
    assert!(
        rest.iter().any(|(n, _)| n == "tripod-geometry"),
        "the rest of the workspace is listed: {rest:?}"
    );
    // A duplicate of ours: a version that only tripod-optimize links, of a
    // crate that the rest links in another version.
    let mut duplicates: BTreeMap<&str, (&str, Vec<&str>)> = BTreeMap::new();
    for (name, version) in ours.difference(&rest) {
        let others: Vec<&str> = rest
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
            .collect();
        if !others.is_empty() {
            duplicates.insert(name, (version, others));
        }
    }
    let names: Vec<&str> = duplicates.keys().copied().collect();
    assert_eq!(
        names,
        ["nalgebra", "safe_arch", "simba", "syn", "wide"],
        "the duplicates tripod-optimize brings changed; update \"Why a second \
         nalgebra\" in docs/optimization.md and this test: {duplicates:?}"
    );
    let (ours_nalgebra, theirs) = &duplicates["nalgebra"];
    assert!(
        ours_nalgebra.starts_with("v0.33.") && theirs.iter().all(|v| v.starts_with("v0.35.")),
        "nalgebra: {ours_nalgebra} (cmaes) beside {theirs:?} (the workspace)"
    );
    // syn 2 is there only for nalgebra 0.33's macros (nalgebra-macros).
    assert!(ours.iter().any(|(n, _)| n == "nalgebra-macros"), "{ours:?}");
}
