//! `tripod plot` and the pictures of `tripod simulate`.

use super::*;

#[test]
fn simulate_writes_the_pictures_and_report_and_plot_redraws_them() {
    let dir = tempdir("pictures");
    has(
        &stdout(&ok(&dir, &["simulate", "--rate", "50"])),
        "pictures: 14 files",
    );
    for name in [
        "figure3.png",
        "figure3.svg",
        "joints.png",
        "gait.png",
        "paths.png",
        "workspace.png",
        "climb.svg",
        "report.html",
    ] {
        let p = dir.join("results").join(name);
        assert!(
            std::fs::metadata(&p)
                .map(|m| m.len() > 1000)
                .unwrap_or(false),
            "{name}"
        );
    }
    std::fs::remove_file(dir.join("results/figure3.png")).unwrap();
    ok(&dir, &["plot", "results"]);
    assert!(dir.join("results/figure3.png").exists());
    // --no-plots writes only the CSV.
    ok(
        &dir,
        &["simulate", "--rate", "50", "--out", "bare", "--no-plots"],
    );
    assert_eq!(names(&dir.join("bare")), ["run.toml", "simulation.csv"]);
    // A new run without pictures removes those of the earlier run, which
    // would no longer match its CSV.
    has(
        &stdout(&ok(&dir, &["simulate", "--rate", "40", "--no-plots"])),
        "removed 14 pictures of an earlier run",
    );
    assert!(
        !dir.join("results/report.html").exists() && dir.join("results/simulation.csv").exists()
    );
    ok(&dir, &["plot", "results"]);
    // A folder with no run, or a run of another robot, is an error.
    has(&stderr(&exits(&dir, 5, &["plot", "nowhere"])), "nowhere");
    paper_with(&dir, "other.toml", "length = 0.06", "length = 0.07");
    exits(&dir, 5, &["plot", "results", "other.toml"]);
    // The run folder records what made it (run.toml): another config or
    // other flags would relabel the run, and are refused by name.
    let paper = config("hazra-hui-paper-reading.toml");
    for (args, why) in [
        (
            &["plot", "results", &paper][..],
            "results/run.toml: the run was made with gait mode fixed-feet, not paper",
        ),
        (
            &["plot", "results", "--model", "paper"],
            "torque model rigid-body, not paper",
        ),
    ] {
        has(&stderr(&exits(&dir, 5, args)), why);
    }
    ok(&dir, &["plot", "results", "--model", "rigid-body"]);
}

#[test]
fn plot_without_a_folder_draws_results() {
    let dir = tempdir("plotdefault");
    ok(&dir, &["simulate", "--rate", "50", "--no-plots"]);
    assert!(!dir.join("results/report.html").exists());
    has(&stdout(&ok(&dir, &["plot"])), "files in results");
    let report = read(dir.join("results/report.html"));
    assert!(report.contains("Hazra &amp; Hui") && !report.contains("staging"));
}
