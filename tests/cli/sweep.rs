//! `tripod sweep`.

use super::*;

#[test]
fn sweep_writes_one_row_per_combination_matching_single_runs() {
    let dir = tempdir("sweep");
    let o = ok(
        &dir,
        &argv(
            &["sweep"],
            "--set link2.length=0.05:0.07:3 --set trunk.mass=0.1,0.2 -o s/sweep.csv",
        ),
    );
    let out = stdout(&o);
    assert!(
        out.contains("6 combination(s)") && out.contains("wrote s/sweep.csv"),
        "{out}"
    );
    assert!(out.contains("lowest peak |tau1|"), "{out}");
    let (header, rows) = read_csv(&dir.join("s/sweep.csv"));
    assert_eq!(
        &header[..4],
        ["link2.length", "trunk.mass", "feasible", "reason"]
    );
    assert_eq!(header.len(), 2 + 2 + 2 + 24);
    assert_eq!(rows.len(), 6);
    let keys: Vec<(String, String)> = rows
        .iter()
        .map(|r| (r[0].to_string(), r[1].to_string()))
        .collect();
    let want: Vec<(String, String)> = ["0.05", "0.06", "0.07"]
        .iter()
        .flat_map(|l| ["0.1", "0.2"].map(|m| (l.to_string(), m.to_string())))
        .collect();
    assert_eq!(keys, want, "the last key varies fastest");
    // L2 = 0.05 cannot reach the feet the gait asks for; 0.06 and 0.07 can.
    let feasible = col(&header, "feasible");
    let reason = col(&header, "reason");
    assert_eq!(&rows[0][feasible], "false");
    assert!(
        rows[0][reason].starts_with("gait: at t = ") && rows[0][reason].contains("out of reach"),
        "{:?}",
        &rows[0]
    );
    assert!(rows[0][col(&header, "leg1_tau1_peak_Nm")].is_empty());
    for r in &rows[2..] {
        assert_eq!(&r[feasible], "true", "{r:?}");
        assert!(r[reason].is_empty());
    }
    // The paper robot's row equals a single run at the sweep's rate.
    let rep = json(&ok(&dir, &["report", "--rate", "100", "--format", "json"]));
    let row = &rows[2];
    let mut worst1: f64 = 0.0;
    for k in 0..6 {
        let (l, j) = (k / 2 + 1, k % 2 + 1);
        let t = &rep["joints"][k];
        let peak = num(&t["torque_Nm"]["total"]["min"])
            .abs()
            .max(num(&t["torque_Nm"]["total"]["max"]).abs());
        if j == 1 {
            worst1 = worst1.max(peak);
        }
        for (name, want) in [
            (format!("leg{l}_tau{j}_peak_Nm"), peak),
            (
                format!("leg{l}_tau{j}_rms_Nm"),
                num(&t["torque_Nm"]["total"]["rms"]),
            ),
            (
                format!("leg{l}_qd{j}_peak_rad_s"),
                num(&t["peak_speed_rad_s"]),
            ),
            (format!("leg{l}_power{j}_peak_W"), num(&t["peak_power_W"])),
        ] {
            let got: f64 = row[col(&header, &name)].parse().unwrap();
            assert!(
                (got - want).abs() <= 1e-9 * want.abs(),
                "{name}: {got} vs {want}"
            );
        }
    }
    let got: f64 = row[col(&header, "tau1_peak_max_Nm")].parse().unwrap();
    assert!((got - worst1).abs() <= 1e-9 * worst1, "{got} vs {worst1}");
    // A heavier trunk needs more hip torque.
    let t1 = col(&header, "tau1_peak_max_Nm");
    assert!(rows[3][t1].parse::<f64>().unwrap() > rows[2][t1].parse::<f64>().unwrap());
}

#[test]
fn sweep_rows_name_why_a_combination_is_infeasible_and_array_keys_work() {
    let dir = tempdir("sweep-bad");
    ok(
        &dir,
        &argv(
            &["sweep"],
            "--set gait.cycle_time=-1,1e12,6 --set legs[3].foot[2]=-0.11,-0.5 --rate 10",
        ),
    );
    let (header, rows) = read_csv(&dir.join("results/sweep.csv"));
    assert_eq!(&header[..2], ["gait.cycle_time", "legs[3].foot[2]"]);
    let reasons: Vec<&str> = rows.iter().map(|r| r.get(3).unwrap()).collect();
    assert!(
        reasons[0].starts_with("config: gait.cycle_time = -1 is out of range"),
        "{reasons:?}"
    );
    assert!(
        reasons[2].starts_with("config: gait.cycle_time = 1e12 is out of range"),
        "{reasons:?}"
    );
    assert_eq!(&rows[4][2], "true", "the paper robot: {:?}", &rows[4]);
    assert!(
        reasons[5].starts_with("config: legs[3].foot:") && reasons[5].contains("out of reach"),
        "{reasons:?}"
    );
}

#[test]
fn bad_sweeps_fail_before_writing_and_keep_the_old_csv() {
    let dir = tempdir("sweep-keep");
    ok(
        &dir,
        &argv(&["sweep"], "--set trunk.mass=0.1,0.2 --rate 10"),
    );
    let good = std::fs::read(dir.join("results/sweep.csv")).unwrap();
    paper_with(&dir, "nan.toml", "side = 0.12", "side = nan");
    // Each fails before it writes: the CSV of the run before stays.
    let refused = |code: i32, flags: &str, needle: &str| {
        fails(&dir, code, &argv(&["sweep"], flags), needle);
        assert_eq!(
            std::fs::read(dir.join("results/sweep.csv")).unwrap(),
            good,
            "{flags}"
        );
    };
    for (flags, needle) in [
        ("--set trunk.lenght=1:2:3", "unknown field `lenght`"),
        (
            "--set gait.mode=1,2",
            "`gait.mode` is a string, not a number",
        ),
        ("--set legs[4].foot[1]=1", "the array has 3 elements"),
        ("--set trunk.mass=nan:1:3", "not finite"),
        ("--set trunk.mass=1:2", "START:STOP:STEPS"),
        ("--set trunk.mass=1,2 --set trunk.mass=3", "set twice"),
        (
            "--set trunk.mass=1:2:1000 --set trunk.side=1:2:1000",
            "100000",
        ),
        ("--set trunk.mass=1:2:1000 --rate 100000", "samples"),
        ("--set trunk.mass=1,2 --rate 0", "--rate"),
    ] {
        refused(2, flags, needle);
    }
    refused(3, "nan.toml --set trunk.mass=1,2", "trunk.side = NaN");
    refused(
        5,
        "--set trunk.mass=1,2 -o results/sweep.csv/x",
        "cannot write",
    );
    let left = names(&dir.join("results"));
    assert_eq!(left.len(), 1, "no temporary files: {left:?}");
}

#[test]
fn sweep_summary_names_an_optimum_on_the_edge_and_its_effect_against_the_base() {
    let dir = tempdir("sweepedge");
    // The peak hip torque grows with L2 from 0.0575 m (docs/cli.md): the
    // optimum is the first value, on the edge of the grid.
    let sweep = |values: &str, out: &str| {
        let set = format!("link2.length={values}");
        stdout(&ok(
            &dir,
            &["sweep", "--set", &set, "--rate", "50", "-o", out],
        ))
    };
    let out = sweep("0.0575,0.06,0.07", "s.csv");
    has(
        &out,
        "on the edge of the grid (link2.length = 0.0575 is the first value swept)",
    );
    // The effect against the base design: the row at the paper's 0.06 m is
    // the config as given.
    let (header, rows) = read_csv(&dir.join("s.csv"));
    let c = col(&header, "tau1_peak_max_Nm");
    let v: Vec<f64> = rows.iter().map(|r| r[c].parse().unwrap()).collect();
    let expected = format!(
        "{:+.2}% against the base design (the config as given: {:.4e} N m)",
        (v[0] - v[1]) / v[1] * 100.0,
        v[1]
    );
    assert!(out.contains(&expected), "{expected}\n{out}");
    assert!(v[0] < v[1], "{v:?}");
    // Below 0.0575 m the combinations are infeasible: the optimum is then
    // inside the grid, and no edge is named.
    let out = sweep("0.05,0.0575,0.06", "s2.csv");
    assert!(!out.contains("edge of the grid"), "{out}");
    has(&out, "against the base design");
}

/// Issue 16: the sample cap counts what a run takes, `rate x cycles x
/// cycle_time + 1` (both ends), as the docs say: 50 Hz over 2 cycles of
/// 6 s is 601 samples a combination.
#[test]
fn the_sweep_sample_cap_counts_as_the_docs_say() {
    let dir = tempdir("sweepcap");
    let o = exits(
        &dir,
        2,
        &argv(
            &["sweep"],
            "--set trunk.mass=0.1:0.2:80000 --rate 1000 -o x.csv",
        ),
    );
    // 80000 x 6001 = 480080000 samples, as the message says.
    has(&stderr(&o), "are 480080000 samples");
    let docs = read(repo("docs/cli.md"));
    assert!(
        docs.contains("`rate x cycles x gait.cycle_time + 1`"),
        "docs/cli.md states the count"
    );
    assert!(!dir.join("x.csv").exists());
}
