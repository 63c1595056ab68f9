//! `tripod simulate` and `tripod report`: the CSV, the summaries, the limits.

use super::*;

/// The largest number in the column `name`.
fn largest(header: &[String], rows: &[csv::StringRecord], name: &str) -> f64 {
    let c = col(header, name);
    rows.iter()
        .map(|r| r[c].parse::<f64>().unwrap())
        .fold(0.0, f64::max)
}

#[test]
fn simulate_with_no_arguments_writes_results_for_the_paper_robot() {
    let dir = tempdir("default");
    let out = stdout(&ok(&dir, &["simulate"]));
    assert!(
        out.contains("Hazra & Hui") && out.contains("fixed-feet") && out.contains("slide"),
        "{out}"
    );
    let (header, rows) = read_csv(&dir.join("results/simulation.csv"));
    assert_eq!(rows.len(), 6001, "1 kHz over one 6 s cycle, both ends");
    let t = col(&header, "t_s");
    let y = col(&header, "body_y_m");
    let last = rows.last().unwrap();
    assert_eq!(last[t].parse::<f64>().unwrap(), 6.0);
    assert!((last[y].parse::<f64>().unwrap() - 0.03).abs() < 1e-9);
    // Every number in the file is finite.
    for r in &rows {
        for f in r.iter() {
            if let Ok(v) = f.parse::<f64>() {
                assert!(v.is_finite(), "{f}");
            }
        }
    }
    // Support feet stay put in fixed-feet mode.
    let worst = largest(&header, &rows, "leg3_slide_m");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn simulate_with_a_config_file_rate_cycles_and_mode() {
    let dir = tempdir("file");
    let cfg = paper_config();
    let o = ok(
        &dir,
        &argv(
            &["simulate", &cfg],
            "--out o --rate 100 --cycles 2 --mode paper",
        ),
    );
    let (header, rows) = read_csv(&dir.join("o/simulation.csv"));
    assert_eq!(rows.len(), 1201);
    let phase = col(&header, "leg1_phase");
    assert_eq!(&rows[50][phase], "swing");
    assert_eq!(&rows[250][phase], "support");
    let worst = largest(&header, &rows, "leg1_slide_m");
    assert!(worst > 5e-4, "paper mode slides: {worst}");
    assert!(stdout(&o).contains("paper gait"));
}

#[test]
fn an_infeasible_gait_fails_with_exit_4_naming_leg_and_time_and_keeps_old_results() {
    let dir = tempdir("infeasible");
    ok(&dir, &["simulate", "--rate", "10"]);
    let good = std::fs::read(dir.join("results/simulation.csv")).unwrap();
    paper_with(&dir, "long.toml", "stroke = 0.03", "stroke = 0.12");
    let e = stderr(&exits(&dir, 4, &["simulate", "long.toml", "--rate", "10"]));
    has(&e, "long.toml: gait: at t = ");
    has(&e, "leg ");
    assert_eq!(
        std::fs::read(dir.join("results/simulation.csv")).unwrap(),
        good,
        "old results intact"
    );
    let leftovers = hidden(&dir.join("results"));
    assert!(
        leftovers.is_empty(),
        "no temporary files left: {leftovers:?}"
    );
}

#[test]
fn an_unwritable_output_folder_fails_with_exit_5() {
    let dir = tempdir("unwritable");
    std::fs::write(dir.join("file"), "x").unwrap();
    let e = stderr(&exits(
        &dir,
        5,
        &["simulate", "--rate", "10", "--out", "file/sub"],
    ));
    has(&e, "file/sub");
    has(&e, "cannot write");
}

/// Regression: a failure at the last step (the rename onto a folder) used to
/// leave the temporary file behind.
#[test]
fn a_failed_rename_leaves_no_temporary_file() {
    let dir = tempdir("rename");
    std::fs::create_dir_all(dir.join("out/simulation.csv")).unwrap();
    exits(
        &dir,
        5,
        &["simulate", "--rate", "10", "--out", "out", "--no-plots"],
    );
    std::fs::create_dir_all(dir.join("robot.urdf")).unwrap();
    exits(&dir, 5, &["export", "urdf", "-o", "robot.urdf"]);
    for d in [dir.join("out"), dir.clone()] {
        let mut tmp = names(&d);
        tmp.retain(|n| n.contains(".tmp-"));
        assert!(tmp.is_empty(), "{}: {tmp:?}", d.display());
    }
}

#[test]
fn simulate_and_report_json_agree_with_each_other_and_the_csv() {
    let dir = tempdir("json-sim");
    let s = json(&ok(
        &dir,
        &["simulate", "--rate", "100", "--format", "json"],
    ));
    assert_eq!(s["schema"], "tripod.simulate.v1");
    assert_eq!(s["samples"], 601);
    assert_eq!(num(&s["rate_hz"]), 100.0);
    assert_eq!(s["mode"], "fixed-feet");
    assert_eq!(s["csv"], "results/simulation.csv");
    let (header, rows) = read_csv(&dir.join("results/simulation.csv"));
    assert_eq!(rows.len(), 601);
    let joints = s["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 6);
    for (k, jt) in joints.iter().enumerate() {
        let (l, j) = (k / 2 + 1, k % 2 + 1);
        assert_eq!(
            (jt["leg"].as_u64(), jt["joint"].as_u64()),
            (Some(l as u64), Some(j as u64))
        );
        let c = col(&header, &format!("leg{l}_tau{j}_total_Nm"));
        let tau: Vec<f64> = rows.iter().map(|r| r[c].parse().unwrap()).collect();
        let (lo, hi) = tau
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let t = &jt["torque_Nm"];
        assert!(
            (num(&t["min"]) - lo).abs() <= 1e-9 * lo.abs(),
            "{t} vs CSV {lo}"
        );
        assert!(
            (num(&t["max"]) - hi).abs() <= 1e-9 * hi.abs(),
            "{t} vs CSV {hi}"
        );
        assert!(num(&t["peak_support"]) > num(&t["peak_swing"]) * 0.0);
    }
    for l in 0..3 {
        let sl = &s["slide_m"][l];
        assert!(
            num(&sl["this_mode"]) < 1e-9 && num(&sl["paper_mode"]) > 5e-4,
            "{sl}"
        );
    }

    let r = json(&ok(&dir, &["report", "--rate", "100", "--format", "json"]));
    assert_eq!(r["schema"], "tripod.report.v1");
    assert_eq!(r["samples"], 601);
    for k in 0..6 {
        let total = &r["joints"][k]["torque_Nm"]["total"];
        assert_eq!(
            total["min"], s["joints"][k]["torque_Nm"]["min"],
            "same run, same numbers"
        );
        assert_eq!(total["max"], s["joints"][k]["torque_Nm"]["max"]);
        assert!(num(&total["rms"]) <= num(&total["max"]).abs().max(num(&total["min"]).abs()));
        for comp in ["inertial", "coriolis", "gravity", "body", "foot"] {
            assert!(
                r["joints"][k]["torque_Nm"][comp]["rms"].is_number(),
                "{comp}"
            );
        }
        assert!(num(&r["joints"][k]["peak_power_W"]) >= 0.0);
    }
    let swing_leg1_foot = &r["joints"][0]["torque_Nm"]["foot"];
    assert!(
        num(&swing_leg1_foot["max"]) > 0.0 || num(&swing_leg1_foot["min"]) < 0.0,
        "support legs react"
    );
    assert_eq!(
        r["paper_ranges_Nm"][0]["paper"],
        serde_json::json!([-0.004, 0.00585])
    );
    assert_eq!(r["peak_foot_force_N"].as_array().unwrap().len(), 3);
}

#[test]
fn huge_runs_are_refused_at_once_and_long_gaits_still_check() {
    let dir = tempdir("huge");
    let started = std::time::Instant::now();
    for cmd in ["simulate", "report"] {
        let e = stderr(&exits(
            &dir,
            2,
            &[cmd, "--rate", "100000", "--cycles", "10000"],
        ));
        assert!(
            e.contains("6000000001 samples (allowed: up to 10000000"),
            "{cmd}: {e}"
        );
    }
    paper_with(
        &dir,
        "forever.toml",
        "cycle_time = 6.0",
        "cycle_time = 1e300",
    );
    // A cycle of 1e300 s is out of gait.cycle_time's range: an input error.
    for args in [
        &["report", "forever.toml", "--rate", "1"][..],
        &["check", "forever.toml"],
    ] {
        let e = stderr(&exits(&dir, 3, args));
        assert!(
            e.contains("gait.cycle_time = 1e300 is out of range"),
            "{args:?}: {e}"
        );
    }
    assert!(
        started.elapsed().as_secs() < 20,
        "refused at once: {:?}",
        started.elapsed()
    );
    paper_with(&dir, "slow.toml", "cycle_time = 6.0", "cycle_time = 3e4");
    let c = json(&ok(&dir, &["check", "slow.toml", "--format", "json"]));
    assert_eq!(c["gait_check"]["poses"], 10_000_000);
    assert!(num(&c["gait_check"]["rate_hz"]) < 1000.0);
}

#[test]
fn report_says_in_one_line_why_the_papers_ranges_differ() {
    let dir = tempdir("reportwhy");
    let text = stdout(&ok(&dir, &["report", "--rate", "50"]));
    let why: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("why they differ"))
        .collect();
    assert_eq!(why.len(), 1, "{text}");
    assert!(
        why[0].contains("foot reactions") && why[0].contains("docs/dynamics.md"),
        "{}",
        why[0]
    );
    // The ratios are those of the ranges printed (JSON).
    let j = json(&tripod(
        &dir,
        &["report", "--rate", "50", "--format", "json"],
    ));
    let ratio = |k: usize| {
        let r = &j["paper_ranges_Nm"][k];
        let big = |v: &serde_json::Value| num(&v[0]).abs().max(num(&v[1]).abs());
        big(&r["tripod"]) / big(&r["paper"])
    };
    let expected = format!("why they differ ({:.0}x, {:.0}x)", ratio(0), ratio(1));
    assert!(why[0].contains(&expected), "{expected}: {}", why[0]);
    // Without foot reactions (the paper-reading config) they are not named.
    let p = config("hazra-hui-paper-reading.toml");
    let text = stdout(&tripod(&dir, &["report", &p, "--rate", "50"]));
    let line = text
        .lines()
        .find(|l| l.contains("why they differ"))
        .unwrap();
    assert!(!line.contains("foot reactions"), "{line}");
    let docs = read(repo("docs/dynamics.md"));
    assert!(docs.contains("## Reproduction of the paper's figures"));
}

#[test]
fn simulate_takes_o_as_short_for_out() {
    let dir = tempdir("shorto");
    has(
        &stdout(&ok(
            &dir,
            &["simulate", "--rate", "10", "-o", "R", "--no-plots"],
        )),
        "wrote R/simulation.csv",
    );
    assert!(dir.join("R/simulation.csv").exists());
}
