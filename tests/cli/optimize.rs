//! `tripod optimize`: reproducible, never returns a design that fails
//! `tripod check`, finds known optima, and refuses hostile flags with one
//! line naming the flag and the allowed values.

use super::*;

/// `tripod optimize --quiet` with `head` (a config, or none) and then
/// `flags`, which must exit with `code`.
#[track_caller]
fn optimize(dir: &Path, code: i32, head: &[&str], flags: &str) -> Output {
    let head = [&["optimize", "--quiet"][..], head].concat();
    exits(dir, code, &argv(&head, flags))
}

/// `tripod optimize`'s JSON answer for a search that must succeed.
#[track_caller]
fn optimum(dir: &Path, head: &[&str], flags: &str) -> serde_json::Value {
    json(&optimize(dir, 0, head, &format!("{flags} --format json")))
}

fn read_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn the_same_seed_gives_byte_identical_output_which_passes_check_and_simulates() {
    let dir = tempdir("optimize-seed");
    let sg90 = servo("sg90");
    let run = |out: &str| {
        optimize(
            &dir,
            0,
            &[&sg90],
            &format!(
                "--objective peak-torque=1,rms-torque=0.5 --vary gait.stroke=0.015:0.04 \
                 --vary legs[3].foot[1]=-0.01:0.03 --vary legs[1].branch=positive,negative \
                 --seed 7 --evaluations 30 -o {out}"
            ),
        )
    };
    let first = run("a");
    run("b");
    for f in ["optimized.toml", "optimize.json"] {
        assert_eq!(
            read_bytes(&dir.join("a").join(f)),
            read_bytes(&dir.join("b").join(f)),
            "{f}"
        );
    }
    let s = stdout(&first);
    has(&s, "objective peak-torque=1,rms-torque=0.5");
    has(&s, "leg 3 joint 2: peak |torque| (N m)");
    // Comments and layout survive: every comment line of the original.
    let original = read(&sg90);
    let edited = read(dir.join("a/optimized.toml"));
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
    let html = read(dir.join("a/report.html"));
    assert!(
        html.contains("Figure 3, after") && html.contains("<table>"),
        "report.html"
    );
    // The optimum passes tripod check and runs with tripod simulate as it is.
    ok(&dir, &["check", "a/optimized.toml"]);
    ok(
        &dir,
        &argv(
            &["simulate", "a/optimized.toml"],
            "--rate 100 --no-plots -o sim",
        ),
    );
    // JSON: the optimum's values within their bounds, and the table's
    // "after" objective no worse than "before".
    let v: serde_json::Value =
        serde_json::from_slice(&read_bytes(&dir.join("a/optimize.json"))).unwrap();
    assert_eq!(v["schema"], "tripod.optimize.v1");
    for var in v["variables"].as_array().unwrap() {
        let x = num(&var["after"]);
        assert!(x >= num(&var["lower"]) && x <= num(&var["upper"]), "{var}");
    }
    let obj = &v["rows"][0];
    assert!(num(&obj["after"]) <= num(&obj["before"]), "{obj}");
    // Another seed is another search (it need not land elsewhere, but it
    // runs and also passes the check).
    let v = optimum(
        &dir,
        &[&sg90],
        "--objective rms-torque --vary gait.stroke=0.015:0.04 --seed 8 --evaluations 20 -o c",
    );
    assert_eq!(v["seed"], 8);
    ok(&dir, &["check", "c/optimized.toml"]);
}

/// Most of the box is infeasible (feet out of reach, the wrong IK branch,
/// SG90 limits): the answer still passes `tripod check`.
#[test]
fn a_mostly_infeasible_box_never_gives_a_design_that_fails_check() {
    let dir = tempdir("optimize-infeasible");
    let v = optimum(
        &dir,
        &[&servo("sg90")],
        "--objective peak-torque --vary legs[1].foot[1]=0.0:0.3 \
         --vary legs[1].foot[2]=-0.2:0.3 --vary legs[2].branch=positive,negative \
         --evaluations 40 -o o",
    );
    assert!(v["infeasible"].as_u64().unwrap() > 0, "{v}");
    ok(&dir, &["check", "o/optimized.toml"]);
    // A box with no feasible design at all: exit 4, one line, nothing written.
    let o = optimize(
        &dir,
        4,
        &[],
        "--objective peak-torque --vary legs[1].foot[1]=0.5:0.9 --evaluations 12 -o none",
    );
    let e = stderr(&o);
    has(
        &e,
        "optimize: within the bounds of --vary: no feasible point",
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
    let f = json(&ok(&dir, &["fastest", &sg90, "--format", "json"]));
    let (t, slower_bad) = (num(&f["cycle_time_s"]), num(&f["faster_cycle_time_s"]));
    let v = optimum(
        &dir,
        &[&sg90],
        "--objective cycle-time --vary gait.cycle_time=0.3:3 --evaluations 150 -o o",
    );
    let x = num(&v["variables"][0]["after"]);
    assert!(
        x > slower_bad && x <= t * 1.005,
        "optimum {x} s, fastest {t} s"
    );
    ok(&dir, &["check", "o/optimized.toml"]);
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
    ok(
        &dir,
        &argv(
            &["sweep"],
            "--set legs[3].foot[1]=-0.0175:-0.0155:201 --rate 1000 -o g.csv",
        ),
    );
    let (h, rows) = read_csv(&dir.join("g.csv"));
    let (x, t1, t2, feasible) = (
        col(&h, "legs[3].foot[1]"),
        col(&h, "tau1_peak_max_Nm"),
        col(&h, "tau2_peak_max_Nm"),
        col(&h, "feasible"),
    );
    let (gx, gv) = rows
        .iter()
        .filter(|r| &r[feasible] == "true")
        .map(|r| {
            let v: f64 = r[t1].parse::<f64>().unwrap().max(r[t2].parse().unwrap());
            (r[x].parse::<f64>().unwrap(), v)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    // The grid's best lies inside it, not on its edge.
    assert!(gx > -0.0175 + 1e-5 && gx < -0.0155 - 1e-5, "{gx}");
    let v = optimum(
        &dir,
        &[],
        "--objective peak-torque --vary legs[3].foot[1]=-0.02:0.04 --evaluations 200 -o o",
    );
    let ox = num(&v["variables"][0]["after"]);
    let ov = num(&v["rows"][0]["after"]);
    assert!((ox - gx).abs() <= 2e-5, "optimum {ox}, grid {gx}");
    assert!(ov <= gv * (1.0 + 1e-9), "optimum {ov} N m, grid {gv} N m");
}

#[test]
fn hostile_flags_end_in_one_line_naming_the_flag_and_the_allowed_values() {
    let dir = tempdir("optimize-hostile");
    let refused = |args: &[&str], want: &str| {
        fails(
            &dir,
            2,
            &[&["optimize", "--quiet"][..], args].concat(),
            want,
        );
    };
    // A bad range beside a good objective.
    for (vary, want) in [
        (
            "gait.strok=0.01:0.02",
            "--vary: `gait.strok` = 0.01: the config does not take it: gait.strok: unknown field `strok`, expected one of",
        ),
        (
            "gait.stroke=0.02:0.02",
            "--vary: `gait.stroke=0.02:0.02`: the range 0.02:0.02 is empty (allowed: LO < HI)",
        ),
        ("gait.stroke=0.04:0.02", "is empty (allowed: LO < HI)"),
        (
            "gait.stroke=nan..0.02",
            "--vary: `gait.stroke=nan..0.02`: LO `nan` is not finite",
        ),
        ("gait.stroke=0.01..inf", "HI `inf` is not finite"),
        (
            "gait.stroke",
            "--vary: `gait.stroke` is not KEY=LO:HI (a range) or KEY=A,B,... (choices)",
        ),
        ("gait.stroke=x..1", "LO `x` is not a number"),
        (
            "legs[1].branch=up,down",
            "--vary: `legs[1].branch` = up: the config does not take it",
        ),
        ("legs[1].branch=positive", "at least two choices"),
        ("gait.mode=0.1:0.2", "`gait.mode` is a string, not a number"),
    ] {
        refused(&["--objective", "peak-torque", "--vary", vary], want);
    }
    // A bad objective beside a good range.
    let vary = "gait.stroke=0.01:0.02";
    for (objective, want) in [
        (
            "peak",
            "--objective: `peak` is not an objective (allowed: peak-torque, peak-hip-torque, peak-knee-torque, rms-torque, energy-per-metre, cycle-time, required-adhesion",
        ),
        (
            "peak-torque=-1",
            "--objective: the weight `-1` of peak-torque is not a number in (0, 1e12]",
        ),
        ("peak-torque=nan", "the weight `nan`"),
        ("", "--objective: the objective is empty"),
        (
            "required-adhesion",
            "--objective: required-adhesion needs contacts",
        ),
    ] {
        refused(&["--objective", objective, "--vary", vary], want);
    }
    // A good objective and range, and then a bad flag.
    for (flag, value, want) in [
        (
            "--vary",
            "gait.stroke=0.02:0.03",
            "`gait.stroke` is varied twice",
        ),
        (
            "--evaluations",
            "0",
            "--evaluations: 0 is out of range (allowed: 1 to 100000)",
        ),
        ("--evaluations", "-5", "--evaluations: -5 is out of range"),
    ] {
        refused(
            &["--objective", "peak-torque", "--vary", vary, flag, value],
            want,
        );
    }
    // Without --vary or --objective (and no [optimize]): the flag is named.
    let o = optimize(&dir, 2, &[], "--objective peak-torque");
    has(&stderr(&o), "--vary: nothing to vary");
    let o = optimize(&dir, 2, &[], "--vary gait.stroke=0.01:0.02");
    has(&stderr(&o), "--objective: no objective");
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
    let v = optimum(
        &dir,
        &[&config("hazra-hui-cups.toml")],
        "--objective required-adhesion --vary gait.stroke=0.02:0.04 --evaluations 8 -o o",
    );
    let row = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "required-adhesion (N)")
        .unwrap_or_else(|| panic!("{v}"));
    assert!(num(&row["after"]) > 0.0, "{row}");
    ok(&dir, &["check", "o/optimized.toml"]);
}

/// `[optimize]` in the config: its objective, variables, seed and budget
/// are used when the flags are absent (flags win); bad values are config
/// errors (exit 3) naming the file, line and key.
#[test]
fn the_optimize_section_of_a_config() {
    let dir = tempdir("optimize-section");
    let section = |body: &str| format!("{}\n[optimize]\n{body}\n", tripod_config::PAPER_ROBOT_TOML);
    write(
        &dir,
        "opt.toml",
        &section(
            "objective = \"peak-hip-torque\"\nvary = [\"gait.stroke=0.015:0.04\", \"legs[3].foot[1]=-0.01:0.03\"]\nseed = 3\nevaluations = 16",
        ),
    );
    let v = optimum(&dir, &["opt.toml"], "-o a");
    assert_eq!(v["objective"], "peak-hip-torque");
    assert_eq!(v["seed"], 3);
    assert_eq!(v["budget"], 16);
    assert_eq!(v["variables"].as_array().unwrap().len(), 2);
    // The section survives into optimized.toml, which check and optimize read.
    let edited = read(dir.join("a/optimized.toml"));
    assert!(edited.contains("[optimize]\nobjective = \"peak-hip-torque\""));
    ok(&dir, &["check", "a/optimized.toml"]);
    // Flags win.
    let v = optimum(
        &dir,
        &["opt.toml"],
        "--objective rms-torque --vary gait.stroke=0.02:0.03 --evaluations 8 --seed 4 -o b",
    );
    assert_eq!(v["objective"], "rms-torque");
    assert_eq!(
        (v["seed"].as_u64(), v["budget"].as_u64()),
        (Some(4), Some(8))
    );
    assert_eq!(v["variables"].as_array().unwrap().len(), 1);
    for (i, (body, want)) in [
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
    ]
    .into_iter()
    .enumerate()
    {
        // A file of its own for each case, which the error must name.
        let name = format!("bad{i}.toml");
        write(&dir, &name, &section(body));
        let e = fails(&dir, 3, &["optimize", "--quiet", &name, "-o", "c"], want);
        assert!(e.contains(&name), "{body}: {e}");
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
