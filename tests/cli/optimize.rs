//! `tripod optimize`: reproducible, never returns a design that fails
//! `tripod check`, finds known optima, and refuses hostile flags with one
//! line naming the flag and the allowed values.

use super::*;

fn servo(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../configs/servos/{name}.toml"))
        .to_string_lossy()
        .into_owned()
}

fn optimize(dir: &Path, args: &[&str]) -> Output {
    let mut a = vec!["optimize", "--quiet"];
    a.extend_from_slice(args);
    tripod(dir, &a)
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn the_same_seed_gives_byte_identical_output_which_passes_check_and_simulates() {
    let dir = tempdir("optimize-seed");
    let sg90 = servo("sg90");
    let args = |out: &'static str| {
        vec![
            sg90.clone(),
            "--objective".into(),
            "peak-torque=1,rms-torque=0.5".into(),
            "--vary".into(),
            "gait.stroke=0.015:0.04".into(),
            "--vary".into(),
            "legs[3].foot[1]=-0.01:0.03".into(),
            "--vary".into(),
            "legs[1].branch=positive,negative".into(),
            "--seed".into(),
            "7".into(),
            "--evaluations".into(),
            "30".into(),
            "-o".into(),
            out.into(),
        ]
    };
    let run = |out: &'static str| {
        let a = args(out);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = optimize(&dir, &a);
        assert!(o.status.success(), "{}", stderr(&o));
        o
    };
    let first = run("a");
    run("b");
    for f in ["optimized.toml", "optimize.json"] {
        assert_eq!(
            read(&dir.join("a").join(f)),
            read(&dir.join("b").join(f)),
            "{f}"
        );
    }
    let s = stdout(&first);
    assert!(s.contains("objective peak-torque=1,rms-torque=0.5"), "{s}");
    assert!(s.contains("leg 3 joint 2: peak |torque| (N m)"), "{s}");
    // Comments and layout survive: every comment line of the original.
    let original = std::fs::read_to_string(&sg90).unwrap();
    let edited = std::fs::read_to_string(dir.join("a/optimized.toml")).unwrap();
    for line in original.lines().filter(|l| l.trim_start().starts_with('#')) {
        assert!(edited.contains(line), "lost: {line}");
    }
    for f in [
        "figure3-before.png",
        "figure3-after.png",
        "figure3-after.svg",
        "report.html",
    ] {
        assert!(dir.join("a").join(f).is_file(), "{f}");
    }
    let html = std::fs::read_to_string(dir.join("a/report.html")).unwrap();
    assert!(
        html.contains("Figure 3, after") && html.contains("<table>"),
        "report.html"
    );
    // The optimum passes tripod check and runs with tripod simulate as it is.
    let o = tripod(&dir, &["check", "a/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = tripod(
        &dir,
        &[
            "simulate",
            "a/optimized.toml",
            "--rate",
            "100",
            "--no-plots",
            "-o",
            "sim",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // JSON: the optimum's values within their bounds, and the table's
    // "after" objective no worse than "before".
    let v: serde_json::Value = serde_json::from_slice(&read(&dir.join("a/optimize.json"))).unwrap();
    assert_eq!(v["schema"], "tripod.optimize.v1");
    for var in v["variables"].as_array().unwrap() {
        let x = num(&var["after"]);
        assert!(x >= num(&var["lower"]) && x <= num(&var["upper"]), "{var}");
    }
    let obj = &v["rows"][0];
    assert!(num(&obj["after"]) <= num(&obj["before"]), "{obj}");
    // Another seed is another search (it need not land elsewhere, but it
    // runs and also passes the check).
    let o = optimize(
        &dir,
        &[
            &sg90,
            "--objective",
            "rms-torque",
            "--vary",
            "gait.stroke=0.015:0.04",
            "--seed",
            "8",
            "--evaluations",
            "20",
            "-o",
            "c",
            "--format",
            "json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&o)["seed"], 8);
    let o = tripod(&dir, &["check", "c/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Most of the box is infeasible (feet out of reach, the wrong IK branch,
/// SG90 limits): the answer still passes `tripod check`.
#[test]
fn a_mostly_infeasible_box_never_gives_a_design_that_fails_check() {
    let dir = tempdir("optimize-infeasible");
    let sg90 = servo("sg90");
    let o = optimize(
        &dir,
        &[
            &sg90,
            "--objective",
            "peak-torque",
            "--vary",
            "legs[1].foot[1]=0.0:0.3",
            "--vary",
            "legs[1].foot[2]=-0.2:0.3",
            "--vary",
            "legs[2].branch=positive,negative",
            "--evaluations",
            "40",
            "--format",
            "json",
            "-o",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert!(v["infeasible"].as_u64().unwrap() > 0, "{v}");
    let o = tripod(&dir, &["check", "o/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A box with no feasible design at all: exit 4, one line, nothing written.
    let o = optimize(
        &dir,
        &[
            "--objective",
            "peak-torque",
            "--vary",
            "legs[1].foot[1]=0.5:0.9",
            "--evaluations",
            "12",
            "-o",
            "none",
        ],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("optimize: within the bounds of --vary: no feasible point"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(!dir.join("none/optimized.toml").exists());
}

/// Known optimum 1, by an independent method: the shortest cycle time that
/// SG90s follow is `tripod fastest`'s (bisection to 0.1 %, 1 % faster
/// infeasible). `--objective cycle-time` over `gait.cycle_time` must find
/// it: not below `tripod fastest`'s infeasible 0.99 t, and within 0.5 %
/// above its t.
#[test]
fn minimum_cycle_time_agrees_with_tripod_fastest() {
    let dir = tempdir("optimize-fastest");
    let sg90 = servo("sg90");
    let o = tripod(&dir, &["fastest", &sg90, "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let f = json(&o);
    let (t, slower_bad) = (num(&f["cycle_time_s"]), num(&f["faster_cycle_time_s"]));
    let o = optimize(
        &dir,
        &[
            &sg90,
            "--objective",
            "cycle-time",
            "--vary",
            "gait.cycle_time=0.3:3",
            "--evaluations",
            "150",
            "--format",
            "json",
            "-o",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let x = num(&v["variables"][0]["after"]);
    assert!(
        x > slower_bad && x <= t * 1.005,
        "optimum {x} s, fastest {t} s"
    );
    let o = tripod(&dir, &["check", "o/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Known optimum 2, by a fine grid: the peak joint torque of the paper's
/// robot over leg 3's start x. `tripod sweep` at the same rate (1 kHz, the
/// samples the optimiser scores) over 201 points 1e-5 m apart around the
/// optimum gives the grid's best; the optimiser must land within 2e-5 m
/// of it, with a value no worse than the grid's (plus 1e-9 relative, for
/// the 6-digit rounding of the written value).
#[test]
fn peak_torque_over_one_foothold_matches_a_fine_grid() {
    let dir = tempdir("optimize-grid");
    let o = tripod(
        &dir,
        &[
            "sweep",
            "--set",
            "legs[3].foot[1]=-0.0175:-0.0155:201",
            "--rate",
            "1000",
            "-o",
            "g.csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.join("g.csv"));
    let (x, t1, t2, ok) = (
        col(&h, "legs[3].foot[1]"),
        col(&h, "tau1_peak_max_Nm"),
        col(&h, "tau2_peak_max_Nm"),
        col(&h, "feasible"),
    );
    let (gx, gv) = rows
        .iter()
        .filter(|r| &r[ok] == "true")
        .map(|r| {
            let v: f64 = r[t1].parse::<f64>().unwrap().max(r[t2].parse().unwrap());
            (r[x].parse::<f64>().unwrap(), v)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    // The grid's best lies inside it, not on its edge.
    assert!(gx > -0.0175 + 1e-5 && gx < -0.0155 - 1e-5, "{gx}");
    let o = optimize(
        &dir,
        &[
            "--objective",
            "peak-torque",
            "--vary",
            "legs[3].foot[1]=-0.02:0.04",
            "--evaluations",
            "200",
            "--format",
            "json",
            "-o",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let ox = num(&v["variables"][0]["after"]);
    let ov = num(&v["rows"][0]["after"]);
    assert!((ox - gx).abs() <= 2e-5, "optimum {ox}, grid {gx}");
    assert!(ov <= gv * (1.0 + 1e-9), "optimum {ov} N m, grid {gv} N m");
}

#[test]
fn hostile_flags_end_in_one_line_naming_the_flag_and_the_allowed_values() {
    let dir = tempdir("optimize-hostile");
    for (args, code, want) in [
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.strok=0.01:0.02",
            ][..],
            2,
            "--vary: `gait.strok` = 0.01: the config does not take it: gait.strok: unknown field `strok`, expected one of",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.02:0.02",
            ],
            2,
            "--vary: `gait.stroke=0.02:0.02`: the range 0.02:0.02 is empty (allowed: LO < HI)",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.04:0.02",
            ],
            2,
            "is empty (allowed: LO < HI)",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=nan..0.02",
            ],
            2,
            "--vary: `gait.stroke=nan..0.02`: LO `nan` is not finite",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.01..inf",
            ],
            2,
            "HI `inf` is not finite",
        ),
        (
            &["--objective", "peak-torque", "--vary", "gait.stroke"],
            2,
            "--vary: `gait.stroke` is not KEY=LO:HI (a range) or KEY=A,B,... (choices)",
        ),
        (
            &["--objective", "peak-torque", "--vary", "gait.stroke=x..1"],
            2,
            "LO `x` is not a number",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "legs[1].branch=up,down",
            ],
            2,
            "--vary: `legs[1].branch` = up: the config does not take it",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "legs[1].branch=positive",
            ],
            2,
            "at least two choices",
        ),
        (
            &["--objective", "peak-torque", "--vary", "gait.mode=0.1:0.2"],
            2,
            "`gait.mode` is a string, not a number",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.01:0.02",
                "--vary",
                "gait.stroke=0.02:0.03",
            ],
            2,
            "`gait.stroke` is varied twice",
        ),
        (
            &["--objective", "peak", "--vary", "gait.stroke=0.01:0.02"],
            2,
            "--objective: `peak` is not an objective (allowed: peak-torque, peak-hip-torque, peak-knee-torque, rms-torque, energy-per-metre, cycle-time, required-adhesion",
        ),
        (
            &[
                "--objective",
                "peak-torque=-1",
                "--vary",
                "gait.stroke=0.01:0.02",
            ],
            2,
            "--objective: the weight `-1` of peak-torque is not a number in (0, 1e12]",
        ),
        (
            &[
                "--objective",
                "peak-torque=nan",
                "--vary",
                "gait.stroke=0.01:0.02",
            ],
            2,
            "the weight `nan`",
        ),
        (
            &["--objective", "", "--vary", "gait.stroke=0.01:0.02"],
            2,
            "--objective: the objective is empty",
        ),
        (
            &[
                "--objective",
                "required-adhesion",
                "--vary",
                "gait.stroke=0.01:0.02",
            ],
            2,
            "--objective: required-adhesion needs contacts",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.01:0.02",
                "--evaluations",
                "0",
            ],
            2,
            "--evaluations: 0 is out of range (allowed: 1 to 100000)",
        ),
        (
            &[
                "--objective",
                "peak-torque",
                "--vary",
                "gait.stroke=0.01:0.02",
                "--evaluations",
                "-5",
            ],
            2,
            "--evaluations: -5 is out of range",
        ),
    ] {
        let o = optimize(&dir, args);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(want), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
    }
    // Without --vary or --objective (and no [optimize]): the flag is named.
    let o = optimize(&dir, &["--objective", "peak-torque"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--vary: nothing to vary"),
        "{}",
        stderr(&o)
    );
    let o = optimize(&dir, &["--vary", "gait.stroke=0.01:0.02"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--objective: no objective"),
        "{}",
        stderr(&o)
    );
    assert!(
        !dir.join("results").exists(),
        "a failed run wrote its folder"
    );
}

/// required-adhesion where the config has contacts: the objective runs
/// and the answer passes `tripod check`.
#[test]
fn required_adhesion_is_minimised_with_contacts() {
    let dir = tempdir("optimize-adhesion");
    let cups = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/hazra-hui-cups.toml")
        .to_string_lossy()
        .into_owned();
    let o = optimize(
        &dir,
        &[
            &cups,
            "--objective",
            "required-adhesion",
            "--vary",
            "gait.stroke=0.02:0.04",
            "--evaluations",
            "8",
            "--format",
            "json",
            "-o",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let row = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "required-adhesion (N)")
        .unwrap_or_else(|| panic!("{v}"));
    assert!(num(&row["after"]) > 0.0, "{row}");
    let o = tripod(&dir, &["check", "o/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `[optimize]` in the config: its objective, variables, seed and budget
/// are used when the flags are absent (flags win); bad values are config
/// errors (exit 3) naming the file, line and key.
#[test]
fn the_optimize_section_of_a_config() {
    let dir = tempdir("optimize-section");
    let text = format!(
        "{}\n[optimize]\nobjective = \"peak-hip-torque\"\nvary = [\"gait.stroke=0.015:0.04\", \"legs[3].foot[1]=-0.01:0.03\"]\nseed = 3\nevaluations = 16\n",
        tripod_config::PAPER_ROBOT_TOML
    );
    std::fs::write(dir.join("opt.toml"), &text).unwrap();
    let o = optimize(&dir, &["opt.toml", "--format", "json", "-o", "a"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["objective"], "peak-hip-torque");
    assert_eq!(v["seed"], 3);
    assert_eq!(v["budget"], 16);
    assert_eq!(v["variables"].as_array().unwrap().len(), 2);
    // The section survives into optimized.toml, which check and optimize read.
    let edited = std::fs::read_to_string(dir.join("a/optimized.toml")).unwrap();
    assert!(edited.contains("[optimize]\nobjective = \"peak-hip-torque\""));
    let o = tripod(&dir, &["check", "a/optimized.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Flags win.
    let o = optimize(
        &dir,
        &[
            "opt.toml",
            "--objective",
            "rms-torque",
            "--vary",
            "gait.stroke=0.02:0.03",
            "--evaluations",
            "8",
            "--seed",
            "4",
            "--format",
            "json",
            "-o",
            "b",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["objective"], "rms-torque");
    assert_eq!(
        (v["seed"].as_u64(), v["budget"].as_u64()),
        (Some(4), Some(8))
    );
    assert_eq!(v["variables"].as_array().unwrap().len(), 1);
    for (section, want) in [
        (
            "objective = \"peak\"\nvary = [\"gait.stroke=0.01:0.02\"]",
            ":13: optimize.objective: `peak` is not an objective (allowed:",
        ),
        (
            "objective = \"peak-torque\"\nvary = [\"gait.stroke=0.02:0.01\"]",
            ":9: optimize.vary[1]: `gait.stroke=0.02:0.01`: the range 0.02:0.01 is empty",
        ),
        (
            "evaluations = 0",
            "optimize.evaluations = 0 is out of range (allowed: 1 to 100000)",
        ),
        ("seed = -1", "optimize.seed = -1 is out of range"),
        (
            "objective = \"\"",
            "optimize.objective = \"\" is out of range (allowed: printable text",
        ),
        ("budget = 3", "budget"),
    ] {
        let text = format!(
            "{}\n[optimize]\n{section}\n",
            tripod_config::PAPER_ROBOT_TOML
        );
        std::fs::write(dir.join("bad.toml"), &text).unwrap();
        let o = optimize(&dir, &["bad.toml", "-o", "c"]);
        assert_eq!(o.status.code(), Some(3), "{section}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("bad.toml") && e.contains(want), "{section}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    }
}

/// One range grammar (issue 21): `--vary KEY=LO:HI` as `tripod sweep --set`
/// writes START:STOP; the older `KEY=LO..HI` gives the same optimum with a
/// `hint:` line naming the form to write; a sweep's `LO:HI:STEPS` is a
/// usage error that says so.
#[test]
fn the_old_range_form_reads_the_same_with_a_hint() {
    let dir = tempdir("opt-grammar");
    let run = |spec: &str| {
        tripod(
            &dir,
            &[
                "optimize",
                "--objective",
                "peak-torque",
                "--vary",
                spec,
                "--evaluations",
                "8",
                "--quiet",
                "--format",
                "json",
                "-o",
                dir.join(spec.replace(['=', ':', '.', '[', ']'], "_"))
                    .to_str()
                    .unwrap(),
            ],
        )
    };
    let colon = run("gait.stroke=0.02:0.04");
    assert!(colon.status.success(), "{}", stderr(&colon));
    assert!(!stderr(&colon).contains("hint:"), "{}", stderr(&colon));
    let dots = run("gait.stroke=0.02..0.04");
    assert!(dots.status.success(), "{}", stderr(&dots));
    let e = stderr(&dots);
    assert!(
        e.lines().next().unwrap_or("").starts_with(
            "hint: `gait.stroke=0.02..0.04`: ranges are written gait.stroke=0.02:0.04"
        ),
        "{e}"
    );
    assert_eq!(json(&colon)["variables"], json(&dots)["variables"]);
    let steps = run("gait.stroke=0.02:0.04:5");
    assert_eq!(steps.status.code(), Some(2), "{}", stderr(&steps));
    assert!(
        stderr(&steps).contains("sweep's grid"),
        "{}",
        stderr(&steps)
    );
}
