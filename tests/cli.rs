//! End-to-end tests: run the `tripod` binary as a user would and read back
//! what it writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tripod(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tripod"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run tripod")
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tripod-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn paper_config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/hazra-hui.toml")
}

/// Reads a CSV into its header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(path).expect("csv");
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|x| x.unwrap()).collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn simulate_with_no_arguments_writes_results_for_the_paper_robot() {
    let dir = tempdir("default");
    let o = tripod(&dir, &["simulate"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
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
    let slide = col(&header, "leg3_slide_m");
    let worst = rows
        .iter()
        .map(|r| r[slide].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn simulate_with_a_config_file_rate_cycles_and_mode() {
    let dir = tempdir("file");
    let cfg = paper_config();
    let o = tripod(
        &dir,
        &[
            "simulate",
            cfg.to_str().unwrap(),
            "--out",
            "o",
            "--rate",
            "100",
            "--cycles",
            "2",
            "--mode",
            "paper",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&dir.join("o/simulation.csv"));
    assert_eq!(rows.len(), 1201);
    let phase = col(&header, "leg1_phase");
    assert_eq!(&rows[50][phase], "swing");
    assert_eq!(&rows[250][phase], "support");
    let slide = col(&header, "leg1_slide_m");
    let worst = rows
        .iter()
        .map(|r| r[slide].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(worst > 5e-4, "paper mode slides: {worst}");
    assert!(stdout(&o).contains("paper gait"));
}

#[test]
fn ik_fk_and_check_print_what_they_should() {
    let dir = tempdir("kin");
    let o = tripod(&dir, &["ik"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert_eq!(s.matches("positive").count() >= 3, true, "{s}");
    assert!(s.contains("leg 3") && s.contains("auto picks"), "{s}");
    let o = tripod(&dir, &["ik", "--leg", "1", "--foot=0.2,0.0"]);
    assert!(o.status.success());
    assert!(
        stdout(&o).contains("no solution") && stdout(&o).contains("out of reach"),
        "{}",
        stdout(&o)
    );
    let o = tripod(&dir, &["fk", "--leg", "2", "--joints=0,0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("foot (body frame)"));
    let o = tripod(&dir, &["check"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("all feasible"));
}

#[test]
fn every_command_has_help() {
    let dir = tempdir("help");
    for cmd in ["fk", "ik", "check", "simulate"] {
        let o = tripod(&dir, &[cmd, "--help"]);
        assert!(o.status.success());
        assert!(stdout(&o).contains("Usage: tripod"), "{cmd}");
    }
}

#[test]
fn a_bad_config_fails_with_exit_3_and_names_the_file_line_and_key() {
    let dir = tempdir("bad");
    let text = std::fs::read_to_string(paper_config())
        .unwrap()
        .replace("length = 0.04", "lenght = 0.04");
    std::fs::write(dir.join("bad.toml"), text).unwrap();
    let o = tripod(&dir, &["check", "bad.toml"]);
    assert_eq!(o.status.code(), Some(3));
    let e = stderr(&o);
    assert!(
        e.starts_with("error: bad.toml:") && e.contains("lenght"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
}

#[test]
fn bad_arguments_fail_cleanly() {
    let dir = tempdir("args");
    for (args, code, needle) in [
        (&["simulate", "--rate", "0"][..], 2, "--rate"),
        (&["simulate", "--rate", "nan"][..], 2, "--rate"),
        (&["simulate", "--cycles", "0"][..], 2, "--cycles"),
        (&["ik", "--leg", "4", "--foot=0.1,0.1"][..], 2, "leg 4"),
        (&["fk", "--leg", "1", "--joints=nan,0"][..], 2, "finite"),
        (&["simulate", "--mode", "walk"][..], 2, "walk"),
        (&["frobnicate"][..], 2, "frobnicate"),
        (
            &["check", "missing.toml"][..],
            3,
            "missing.toml: cannot read",
        ),
    ] {
        let o = tripod(&dir, args);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
}

#[test]
fn an_infeasible_gait_fails_with_exit_4_naming_leg_and_time_and_keeps_old_results() {
    let dir = tempdir("infeasible");
    let o = tripod(&dir, &["simulate", "--rate", "10"]);
    assert!(o.status.success());
    let good = std::fs::read(dir.join("results/simulation.csv")).unwrap();
    let text = std::fs::read_to_string(paper_config())
        .unwrap()
        .replace("stroke = 0.03", "stroke = 0.12");
    std::fs::write(dir.join("long.toml"), text).unwrap();
    let o = tripod(&dir, &["simulate", "long.toml", "--rate", "10"]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("long.toml: gait: at t = ") && e.contains("leg "),
        "{e}"
    );
    assert_eq!(
        std::fs::read(dir.join("results/simulation.csv")).unwrap(),
        good,
        "old results intact"
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir.join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "no temporary files left: {leftovers:?}");
}

#[test]
fn an_unwritable_output_folder_fails_with_exit_5() {
    let dir = tempdir("unwritable");
    std::fs::write(dir.join("file"), "x").unwrap();
    let o = tripod(&dir, &["simulate", "--rate", "10", "--out", "file/sub"]);
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("file/sub") && stderr(&o).contains("cannot write"),
        "{}",
        stderr(&o)
    );
}
