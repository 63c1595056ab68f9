//! The architecture's rules that the compiler does not check (ARCHITECTURE.md
//! "Invariants"): the crate graph points down only, dev-dependencies
//! included, and no library module of the app imports a command.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace's crates, lowest first (the folder names under `crates/`;
/// `tripod` is the app, folder `crates/app`). A crate may depend, normally,
/// as a dev-dependency or as a build-dependency, only on crates strictly
/// earlier in this list. A new crate must be placed here.
const LAYERS: &[&str] = &[
    "files",
    "geometry",
    "trajectory",
    "kinematics",
    "path",
    "gait",
    "dynamics",
    "contact",
    "motor",
    "optimize",
    "config",
    "sim",
    "record",
    "study",
    "export",
    "plot",
    "tripod",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A package's name in [`LAYERS`]: `tripod-contact` is `contact`, the app
/// `tripod` is `tripod`.
fn short(package: &str) -> &str {
    package.strip_prefix("tripod-").unwrap_or(package)
}

/// `cargo metadata --no-deps` of the workspace: its packages are the
/// workspace's members.
fn metadata() -> serde_json::Value {
    let manifest = root().join("Cargo.toml");
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--manifest-path",
        ])
        .arg(&manifest)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

#[test]
fn the_crate_graph_points_down_only_dev_dependencies_included() {
    let meta = metadata();
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .expect("workspace_members")
        .iter()
        .map(|id| id.as_str().expect("a package id"))
        .collect();
    let packages: Vec<&serde_json::Value> = meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .filter(|p| members.contains(&p["id"].as_str().unwrap_or_default()))
        .collect();
    let names: Vec<&str> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("a package name"))
        .collect();
    assert!(names.contains(&"tripod"), "no app package in {names:?}");
    let order = LAYERS.join(", ");
    let place = |name: &str| LAYERS.iter().position(|&l| l == short(name));

    let mut wrong = Vec::new();
    for p in &packages {
        let name = p["name"].as_str().unwrap();
        let Some(at) = place(name) else {
            wrong.push(format!(
                "{} (package {name}) is not in the layer order: place it in LAYERS",
                short(name)
            ));
            continue;
        };
        for d in p["dependencies"].as_array().expect("dependencies") {
            let dep = d["name"].as_str().expect("a dependency name");
            if !names.contains(&dep) {
                continue; // not a workspace crate
            }
            let kind = d["kind"].as_str().unwrap_or("normal");
            match place(dep) {
                Some(below) if below < at => {}
                Some(_) => wrong.push(format!("{} -> {} ({kind})", short(name), short(dep))),
                // Reported once, as a package, above.
                None => {}
            }
        }
    }
    wrong.sort();
    wrong.dedup();
    assert!(
        wrong.is_empty(),
        "the crate graph must point down only (dev- and build-dependencies \
         included); a crate may depend only on crates earlier in the order\n  \
         {order}\nbut:\n  {}",
        wrong.join("\n  ")
    );
}

/// Every `.rs` file under `dir`, recursively, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
}

/// Whether `line` names the `cmd` module through `crate::` or `super::`
/// (`crate::cmd`, `super::cmd::common`, but not `crate::cmdline`).
fn mentions_cmd(line: &str) -> bool {
    ["crate::cmd", "super::cmd"].iter().any(|needle| {
        line.match_indices(needle).any(|(i, _)| {
            let next = line[i + needle.len()..].chars().next();
            !next.is_some_and(|c| c.is_alphanumeric() || c == '_')
        })
    })
}

#[test]
fn no_library_module_of_the_app_imports_a_command() {
    let src = root().join("crates/app/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(!files.is_empty(), "no sources under {}", src.display());
    let mut found = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).expect("under src");
        // Path::starts_with compares whole components: src/cmd/ only.
        let allowed = rel.starts_with("cmd")
            || ["cmd.rs", "lib.rs", "main.rs"]
                .map(Path::new)
                .contains(&rel);
        if allowed {
            continue;
        }
        let text = std::fs::read_to_string(file).expect("a source file");
        for (n, line) in text.lines().enumerate() {
            if mentions_cmd(line) {
                found.push(format!(
                    "crates/app/src/{}:{}: {}",
                    rel.display(),
                    n + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(
        found.is_empty(),
        "library modules of the app must not import a command (crate::cmd, \
         super::cmd); only src/cmd.rs, src/cmd/, src/lib.rs and src/main.rs \
         may:\n  {}",
        found.join("\n  ")
    );
}

/// No command imports another (what several share is in `cmd::common`), and
/// the app stays thin: its sources stay under 2,500 lines (issue 21; the
/// domain work is in tripod-study).
#[test]
fn commands_import_no_other_command_and_the_app_stays_thin() {
    let src = root().join("crates/app/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut lines = 0;
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).expect("a source file");
        lines += text.lines().count();
        let rel = file.strip_prefix(&src).expect("under src");
        if !rel.starts_with("cmd") || rel.ends_with("common.rs") {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            let l = line.trim();
            if let Some(rest) = l.strip_prefix("use super::")
                && !rest.starts_with("common")
            {
                found.push(format!("crates/app/src/{}:{}: {l}", rel.display(), n + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "a command imports another:\n  {}",
        found.join("\n  ")
    );
    assert!(
        lines < 2500,
        "crates/app/src has {lines} lines (allowed: under 2500): move domain work to tripod-study"
    );
}
