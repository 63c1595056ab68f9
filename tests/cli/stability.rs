//! The stability analysis of `tripod check` / `tripod report` (issue 11,
//! docs/stability.md).

use super::{json, num, stderr, stdout, tempdir, tripod};
use std::path::{Path, PathBuf};

fn cups_config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/hazra-hui-cups.toml")
}

/// The cups config with every foot's contact replaced by `contact`, and the
/// surface's gravity line replaced by `gravity`.
fn variant(dir: &Path, name: &str, contact: &str, gravity: &str) -> PathBuf {
    let text = std::fs::read_to_string(cups_config()).unwrap();
    let cup = "model = \"suction-cup\"\nradius = 0.01\nholding_force = 20.0\nmu = 0.5\n";
    assert_eq!(text.matches(cup).count(), 3);
    let text = text
        .replace(cup, &format!("{contact}\n"))
        .replace("gravity = [0.0, -9.81, 0.0]", gravity);
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn point_feet_with_h_above_the_wall_tip_at_the_first_two_foot_instant() {
    let dir = tempdir("stab-point");
    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nmu = 0.5",
        "gravity = [0.0, -9.81, 0.0]",
    );
    let o = tripod(&dir, &["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    // Every instant has two feet on the wall (fixed-feet gait), the first at t = 0.
    assert!(
        err.contains("t = 0.000 s, stage 1") && err.contains("tip"),
        "{err}"
    );
    assert!(err.contains("feet on the surface: 2 3"), "{err}");
    // W h |u_x| with the support line of feet 2 and 3 is 0.036915 N m; the
    // sample at t = 0 also carries the links' start-of-phase acceleration
    // (the LSPB boundary convention, docs/gait.md), 0.036919 N m in all.
    assert!(err.contains("moment required 0.036919 N m"), "{err}");
    // --allow-falls reports instead.
    let o = tripod(
        &dir,
        &[
            "check",
            p.to_str().unwrap(),
            "--allow-falls",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = &json(&o)["stability"];
    assert_eq!(s["falling_samples"], s["samples"]);
    assert!(
        s["stages"][2]["fall"]
            .as_str()
            .unwrap()
            .contains("t = 4.000 s")
    );
}

#[test]
fn bonded_feet_do_not_fall() {
    let dir = tempdir("stab-bonded");
    let pad = "model = \"pad\"\nholding_force = 1000.0\nmu = 5.0\nmoment_capacity = 100.0";
    let p = variant(&dir, "bonded.toml", pad, "gravity = [0.0, -9.81, 0.0]");
    let o = tripod(&dir, &["check", p.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = &json(&o)["stability"];
    assert_eq!(num(&s["falling_samples"]), 0.0);
    assert!(num(&s["min_safety_factor"]) > 100.0);
}

#[test]
fn ten_mm_cups_hold_and_match_the_hand_case() {
    let dir = tempdir("stab-cups");
    let c = cups_config();
    let o = tripod(&dir, &["check", c.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let s = &v["stability"];
    assert_eq!(num(&s["falling_samples"]), 0.0);
    // Stage 3, support line horizontal: S (W / 2) h / r (docs/stability.md
    // section 7) with W = 1.3930 N, h = 0.05 m, r = 0.01 m: 5.224 N; the
    // motion's accelerations add under 0.1 %.
    let hand = 1.5 * 0.142 * 9.81 / 2.0 * 0.05 / 0.01;
    for i in [0, 1] {
        let r = num(&s["stages"][2]["required_holding_n"][i]);
        assert!((r - hand).abs() / hand < 1e-3, "{r} vs {hand}");
    }
    assert!(s["stages"][2]["required_holding_n"][2].is_null());
    // The smallest holding force for the whole cycle is that same stage's.
    let smallest = num(&s["smallest_holding_n"][0]);
    assert!((smallest - hand).abs() / hand < 1e-3, "{smallest}");
    // Text: one line per stage.
    // (At 100 Hz: the report's run solves the contact problem at every sample.)
    let o = tripod(&dir, &["report", c.to_str().unwrap(), "--rate", "100"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("stage 3 (feet 1 2): required holding force foot 1 5.22"),
        "{out}"
    );
    assert!(
        out.contains("smallest holding force that keeps the cycle on the wall"),
        "{out}"
    );
}

#[test]
fn the_ceiling_prints_its_figures() {
    let dir = tempdir("stab-ceiling");
    let cup = "model = \"suction-cup\"\nradius = 0.01\nholding_force = 20.0\nmu = 0.5";
    let p = variant(&dir, "ceiling.toml", cup, "gravity = [0.0, 0.0, 9.81]");
    let o = tripod(&dir, &["check", p.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["dynamics"]["gravity_m_s2"], serde_json::json!([0.0, 0.0]));
    let s = &v["stability"];
    // Hanging, each of two cups pulls at least W / 2: S W / 2 = 1.045 N,
    // plus the tilt the weight's offset from the support line needs.
    let w = 0.142 * 9.81;
    for k in 0..3 {
        for i in 0..3 {
            if let Some(r) = s["stages"][k]["required_holding_n"][i].as_f64() {
                assert!(r >= 1.5 * w / 2.0 && r < 20.0, "stage {k} foot {i}: {r}");
            }
        }
    }
}

#[test]
fn configs_without_contacts_have_no_stability_output() {
    let dir = tempdir("stab-none");
    let o = tripod(&dir, &["check", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(json(&o).get("stability").is_none());
    let o = tripod(&dir, &["check"]);
    assert!(!stdout(&o).contains("stability"));
}

/// The first data row (0-based) with exactly two support feet, from the
/// phase columns of a run's CSV (the gait alone, not the stability code).
fn first_two_foot_row(header: &[String], rows: &[csv::StringRecord]) -> usize {
    let phase: Vec<usize> = (1..=3)
        .map(|l| super::col(header, &format!("leg{l}_phase")))
        .collect();
    rows.iter()
        .position(|r| phase.iter().filter(|&&c| &r[c] == "support").count() == 2)
        .expect("a sample with two support feet")
}

#[test]
fn simulate_point_feet_tip_at_the_first_two_foot_sample() {
    let dir = tempdir("stab-sim-point");
    // The instant, from a run that holds (bonded pads), by its phases.
    let pad = "model = \"pad\"\nholding_force = 1000.0\nmu = 5.0\nmoment_capacity = 100.0";
    let bonded = variant(&dir, "bonded.toml", pad, "gravity = [0.0, -9.81, 0.0]");
    let o = tripod(
        &dir,
        &[
            "simulate",
            bonded.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "100",
            "-o",
            "bonded",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h, rows) = super::read_csv(&dir.join("bonded/simulation.csv"));
    let k = first_two_foot_row(&h, &rows);
    let t0: f64 = rows[k][super::col(&h, "t_s")].parse().unwrap();
    let falls = super::col(&h, "falls");
    assert!(rows.iter().all(|r| &r[falls] == "0"));

    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nmu = 0.5",
        "gravity = [0.0, -9.81, 0.0]",
    );
    let o = tripod(
        &dir,
        &[
            "simulate",
            p.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "100",
            "-o",
            "point",
        ],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(&format!(
            "t = {t0:.3} s, stage 1: falls by tip about the support line"
        )),
        "{err}"
    );
    // Nothing half-written.
    assert!(!dir.join("point/simulation.csv").exists());

    // --allow-falls: every two-point-foot sample is marked, its feet empty.
    let o = tripod(
        &dir,
        &[
            "simulate",
            p.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "100",
            "-o",
            "point",
            "--allow-falls",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let (h, rows) = super::read_csv(&dir.join("point/simulation.csv"));
    let (falls, normal) = (super::col(&h, "falls"), super::col(&h, "leg1_normal_N"));
    let phase: Vec<usize> = (1..=3)
        .map(|l| super::col(&h, &format!("leg{l}_phase")))
        .collect();
    let mut marked = 0;
    for r in &rows {
        let two = phase.iter().filter(|&&c| &r[c] == "support").count() == 2;
        assert_eq!(&r[falls] == "1", two);
        if two {
            marked += 1;
            assert_eq!(&r[normal], "");
        }
    }
    assert_eq!(num(&v["stability"]["falling_samples"]), marked as f64);
    assert!(
        v["stability"]["first_fall"]
            .as_str()
            .unwrap()
            .starts_with(&format!("t = {t0:.3} s"))
    );
    // The checking reader takes the file back (`tripod plot` loads the run).
    let o = tripod(&dir, &["plot", "point"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn default_config_csv_has_no_stability_columns() {
    let dir = tempdir("stab-sim-default");
    let o = tripod(
        &dir,
        &[
            "simulate",
            "--no-plots",
            "--rate",
            "50",
            "-o",
            "r",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h, _) = super::read_csv(&dir.join("r/simulation.csv"));
    assert!(!h.iter().any(|c| c == "falls" || c.ends_with("_normal_N")));
    let v = json(&o);
    assert!(v.get("stability").is_none() && v.get("warnings").is_none());
}

/// On a floor (gravity into the surface) with resting feet the robot stands
/// exactly when its centre of mass projects inside the support region:
/// two resting point feet (a segment: the CG is never on it) tip at every
/// sample, the moment about the line `W d` with `d` the CG's distance from
/// it; feet that are discs of radius `r` (suction cups with a holding force
/// of 1 uN, 1e-6 of the weight) stand exactly where `d < r`.
#[test]
fn floor_stands_exactly_when_the_cg_projects_inside_the_support() {
    let dir = tempdir("stab-floor");
    let floor = "gravity = [0.0, 0.0, -9.81]";
    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nholding_force = 0.0\nmu = 0.5",
        floor,
    );
    let run = |cfg: &Path, out: &str| {
        let o = tripod(
            &dir,
            &[
                "simulate",
                cfg.to_str().unwrap(),
                "--no-plots",
                "--rate",
                "100",
                "-o",
                out,
                "--allow-falls",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        super::read_csv(&dir.join(out).join("simulation.csv"))
    };
    // The CG's distance from the support line of each row.
    let distance = |h: &[String], r: &csv::StringRecord| {
        let f = |name: &str| -> f64 { r[super::col(h, name)].parse().unwrap() };
        let sup: Vec<usize> = (1..=3)
            .filter(|l| &r[super::col(h, &format!("leg{l}_phase"))] == "support")
            .collect();
        assert_eq!(sup.len(), 2);
        let (a, b) = (sup[0], sup[1]);
        let (ax, ay) = (
            f(&format!("leg{a}_foot_x_m")),
            f(&format!("leg{a}_foot_y_m")),
        );
        let (ux, uy) = (
            f(&format!("leg{b}_foot_x_m")) - ax,
            f(&format!("leg{b}_foot_y_m")) - ay,
        );
        let (cx, cy) = (f("body_x_m") - ax, f("body_y_m") - ay);
        (cx * uy - cy * ux).abs() / ux.hypot(uy)
    };
    let (h, rows) = run(&p, "point");
    let falls = super::col(&h, "falls");
    assert!(rows.iter().all(|r| &r[falls] == "1"));
    // The one line of the first sample: moment required W d (the motion's
    // accelerations at the CG's height add well under 1 %).
    let o = tripod(&dir, &["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    let m: f64 = err
        .split("moment required ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    let w = 0.142 * 9.81;
    let d0 = distance(&h, &rows[0]);
    assert!(
        (m - w * d0).abs() < 0.01 * w * d0,
        "{m} vs W d = {}",
        w * d0
    );

    let r = 0.055;
    let cup = format!("model = \"suction-cup\"\nradius = {r}\nholding_force = 1e-6\nmu = 0.5");
    let p = variant(&dir, "discs.toml", &cup, floor);
    let (h, rows) = run(&p, "discs");
    let falls = super::col(&h, "falls");
    let (mut stand, mut fall) = (0, 0);
    for row in &rows {
        let d = distance(&h, row);
        if d < r * 0.99 {
            assert_eq!(&row[falls], "0", "d = {d}");
            stand += 1;
        } else if d > r * 1.01 {
            assert_eq!(&row[falls], "1", "d = {d}");
            fall += 1;
        }
    }
    assert!(stand > 100 && fall > 100, "{stand} {fall}");
}

#[test]
fn allow_falls_takes_no_value() {
    let dir = tempdir("stab-hostile");
    for args in [
        &["simulate", "--allow-falls=yes"][..],
        &["simulate", "--allow-falls", "--allow-falls", "--no-plots"][..],
    ] {
        let o = tripod(&dir, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

/// `legs[*]` sweeps the three cups alike and the table carries the
/// stability results: at 60 kPa a 6.0 mm cup falls, a 7.0 mm one holds
/// (the hand case `r^3 >= S W h / (2 dp pi)` gives 6.52 mm).
#[test]
fn sweep_carries_the_stability_results() {
    let dir = tempdir("stab-sweep");
    let cfg =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/hazra-hui-cups-vacuum.toml");
    let o = tripod(
        &dir,
        &[
            "sweep",
            cfg.to_str().unwrap(),
            "--rate",
            "20",
            "--set",
            "legs[*].contact.radius=0.006,0.007",
            "-o",
            "s.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("stays on the wall (no falling sample) in 1 of 2 combinations; the first in the grid: legs[*].contact.radius = 0.007"),
        "{}",
        stdout(&o)
    );
    let (h, rows) = super::read_csv(&dir.join("s.csv"));
    let (f, s, hold) = (
        super::col(&h, "falling_samples"),
        super::col(&h, "min_safety_factor"),
        super::col(&h, "leg1_smallest_holding_N"),
    );
    assert_ne!(&rows[0][f], "0");
    assert_eq!(&rows[1][f], "0");
    let s0: f64 = rows[0][s].parse().unwrap();
    let s1: f64 = rows[1][s].parse().unwrap();
    assert!(s0 < 1.5 && s1 > 1.5, "{s0} {s1}");
    // The smallest holding force at 7 mm is below what the cup holds.
    let held = 60000.0 * std::f64::consts::PI * 0.007f64.powi(2);
    let need: f64 = rows[1][hold].parse().unwrap();
    assert!(need < held && need > 0.5 * held, "{need} {held}");
    // A swept key that is not in the config names it.
    let o = tripod(
        &dir,
        &[
            "sweep",
            cfg.to_str().unwrap(),
            "--set",
            "legs[*].contact.radiu=0.01",
            "-o",
            "t.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("legs[*].contact.radiu"),
        "{}",
        stderr(&o)
    );
}

/// The paper gait with foot reactions warns (stderr and JSON), once.
#[test]
fn paper_mode_with_reactions_warns() {
    let dir = tempdir("stab-paper-warn");
    let o = tripod(
        &dir,
        &[
            "simulate",
            "--mode",
            "paper",
            "--no-plots",
            "--rate",
            "10",
            "-o",
            "r",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(
        err.matches("warning: gait mode paper with").count(),
        1,
        "{err}"
    );
    let v = json(&o);
    assert!(
        v["warnings"][0]
            .as_str()
            .unwrap()
            .contains("cannot do positive work")
    );
    // check: a config in paper mode with reactions (the paper reading's
    // file with its reactions switched back on).
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/hazra-hui-paper-reading.toml"),
    )
    .unwrap();
    let p = dir.join("paper.toml");
    std::fs::write(
        &p,
        text.replace("foot_reactions = \"none\"", "foot_reactions = \"min-norm\""),
    )
    .unwrap();
    let o = tripod(&dir, &["check", p.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        json(&o)["warnings"][0]
            .as_str()
            .unwrap()
            .contains("gait mode paper")
    );
    assert!(stderr(&o).contains("warning: gait mode paper"));
    let o = tripod(
        &dir,
        &[
            "simulate",
            "--mode",
            "paper",
            "--reactions",
            "none",
            "--no-plots",
            "--rate",
            "10",
            "-o",
            "n",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"));
}

/// The stability picture: drawn (and in report.html) only with contacts.
#[test]
fn the_stability_picture_only_with_contacts() {
    let dir = tempdir("stab-picture");
    let c = cups_config();
    let o = tripod(
        &dir,
        &[
            "simulate",
            c.to_str().unwrap(),
            "--rate",
            "20",
            "-o",
            "cups",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let png = std::fs::read(dir.join("cups/stability.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(dir.join("cups/stability.svg")).unwrap();
    assert!(svg.contains("Foot 3: tilt margin"));
    let html = std::fs::read_to_string(dir.join("cups/report.html")).unwrap();
    assert!(html.contains("Does it stay on the wall?"));
    // `tripod plot` draws it again from the folder.
    std::fs::remove_file(dir.join("cups/stability.png")).unwrap();
    let o = tripod(&dir, &["plot", "cups"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.join("cups/stability.png").exists());
    // The default robot into the same folder: the stale picture goes.
    let o = tripod(&dir, &["simulate", "--rate", "20", "-o", "cups"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!dir.join("cups/stability.png").exists());
    let html = std::fs::read_to_string(dir.join("cups/report.html")).unwrap();
    assert!(!html.contains("Does it stay on the wall?"));
}

/// `surface.objective = "min-torque"` (the contact solver's lexicographic
/// rule, docs/stability.md section 4) with feet that carry no twist
/// (bonded pads, no limit active) and the joint torques' own
/// `foot_reactions = "min-torque"`: the in-plane foot forces of the two are
/// the same problem (the out-of-plane block is separate), so every support
/// foot's tangential force in the stability columns is the length of the
/// dynamics' foot force, to 1e-9 N. Under `min-norm` they differ (the test
/// can fail), and the torque cost of the contact `min-torque` is below
/// `min-norm`'s.
#[test]
fn min_torque_objective_shares_the_in_plane_forces_like_the_torques_do() {
    let dir = tempdir("stab-min-torque");
    let pad = "model = \"pad\"\nholding_force = 1000.0\nmu = 5.0\nmoment_capacity = 100.0\ntwist_capacity = 0.0";
    let base = variant(&dir, "pads.toml", pad, "gravity = [0.0, -9.81, 0.0]");
    let text = std::fs::read_to_string(&base).unwrap();
    assert_eq!(text.matches("foot_reactions = \"min-norm\"").count(), 1);
    assert_eq!(text.matches("objective = \"min-norm\"").count(), 1);
    let text = text.replace(
        "foot_reactions = \"min-norm\"",
        "foot_reactions = \"min-torque\"",
    );
    let mut gap = [0.0f64; 2];
    for (k, objective) in ["min-torque", "min-norm"].into_iter().enumerate() {
        let cfg = dir.join(format!("{objective}.toml"));
        std::fs::write(
            &cfg,
            text.replace(
                "objective = \"min-norm\"",
                &format!("objective = \"{objective}\""),
            ),
        )
        .unwrap();
        let o = tripod(
            &dir,
            &[
                "simulate",
                cfg.to_str().unwrap(),
                "--no-plots",
                "--rate",
                "100",
                "-o",
                objective,
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let (h, rows) = super::read_csv(&dir.join(objective).join("simulation.csv"));
        let mut support = 0;
        for r in &rows {
            for leg in 1..=3 {
                let v = |name: &str| -> f64 {
                    r[super::col(&h, &format!("leg{leg}_{name}"))]
                        .parse()
                        .unwrap()
                };
                if &r[super::col(&h, &format!("leg{leg}_phase"))] != "support" {
                    continue;
                }
                support += 1;
                let planar = v("force_x_N").hypot(v("force_y_N"));
                gap[k] = gap[k].max((v("tangential_N") - planar).abs());
            }
        }
        assert!(support > 1000, "{support} support samples");
    }
    assert!(
        gap[0] < 1e-9,
        "min-torque: |tangential - planar| up to {} N",
        gap[0]
    );
    assert!(gap[1] > 1e-3, "min-norm shares differently: {} N", gap[1]);
}

/// The same agreement on a trunk that turns (the 90-degree arc with
/// bonded, twist-free pads on every foot): `min-torque`'s leg Jacobians
/// are turned into the wall's axes by the trunk's heading, so a wrong turn
/// shows as a different sharing of the in-plane forces.
#[test]
fn min_torque_objective_on_a_turning_trunk() {
    let dir = tempdir("stab-min-torque-arc");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/hazra-hui-arc90.toml"),
    )
    .unwrap();
    let pad = "[legs.contact]\nmodel = \"pad\"\nholding_force = 1000.0\nmu = 5.0\nmoment_capacity = 100.0\ntwist_capacity = 0.0\n\n";
    let mut parts: Vec<&str> = text.split("[[legs]]\n").collect();
    assert_eq!(parts.len(), 4);
    let last = parts
        .pop()
        .unwrap()
        .replacen("[start]", &format!("{pad}[start]"), 1);
    let mut out = parts[0].to_string();
    for p in &parts[1..] {
        out += "[[legs]]\n";
        out += p;
        out += pad;
    }
    out += "[[legs]]\n";
    out += &last;
    assert_eq!(out.matches("foot_reactions = \"min-norm\"").count(), 1);
    let out = out.replace(
        "foot_reactions = \"min-norm\"",
        "foot_reactions = \"min-torque\"",
    ) + "\n[surface]\nobjective = \"min-torque\"\n";
    let cfg = dir.join("arc-pads.toml");
    std::fs::write(&cfg, out).unwrap();
    let o = tripod(
        &dir,
        &[
            "simulate",
            cfg.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "100",
            "--cycles",
            "3",
            "-o",
            "run",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h, rows) = super::read_csv(&dir.join("run/simulation.csv"));
    let heading = super::col(&h, "heading_rad");
    let (mut gap, mut turned, mut support) = (0.0f64, 0.0f64, 0);
    for r in &rows {
        turned = turned.max(r[heading].parse::<f64>().unwrap().abs());
        for leg in 1..=3 {
            let v = |name: &str| -> f64 {
                r[super::col(&h, &format!("leg{leg}_{name}"))]
                    .parse()
                    .unwrap()
            };
            if &r[super::col(&h, &format!("leg{leg}_phase"))] != "support" {
                continue;
            }
            support += 1;
            gap = gap.max((v("tangential_N") - v("force_x_N").hypot(v("force_y_N"))).abs());
        }
    }
    assert!(turned > 0.4, "the trunk turned {turned} rad");
    assert!(support > 1000, "{support} support samples");
    assert!(gap < 1e-9, "|tangential - planar| up to {gap} N");
}

/// With a load transfer (`gait.transfer_time = 0.2`) each stage opens with
/// three feet on the wall, which carry the moment about any line by their
/// normal forces (point feet holding 50 N each): the robot holds until the
/// leaving foot lifts at 0.2 s into the stage, and tips there, not at the
/// stage's start: the instant is the gait's, not the first sample's.
#[test]
fn point_feet_with_a_load_transfer_tip_when_the_third_foot_lifts() {
    let dir = tempdir("stab-point-transfer");
    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nholding_force = 50.0\nmu = 0.5",
        "gravity = [0.0, -9.81, 0.0]",
    );
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(text.matches("[gait]\n").count(), 1);
    std::fs::write(
        &p,
        text.replacen("[gait]\n", "[gait]\ntransfer_time = 0.2\n", 1),
    )
    .unwrap();
    let o = tripod(&dir, &["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(
            "t = 0.200 s, stage 1: falls by tip about the support line (feet on the surface: 2 3)"
        ),
        "{err}"
    );
    let o = tripod(
        &dir,
        &[
            "check",
            p.to_str().unwrap(),
            "--allow-falls",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = &json(&o)["stability"];
    for (k, t) in [(0, "t = 0.200 s"), (1, "t = 2.200 s"), (2, "t = 4.200 s")] {
        let fall = s["stages"][k]["fall"].as_str().unwrap();
        assert!(
            fall.contains(t) && fall.contains("tip"),
            "stage {}: {fall}",
            k + 1
        );
    }
    // The three-foot samples of the transfers (0, 0.001, ..., 0.199 s of
    // each stage, 600 of 6001 at check's 1 kHz, the rate of `simulate`)
    // hold.
    let (samples, falling) = (
        s["samples"].as_u64().unwrap(),
        s["falling_samples"].as_u64().unwrap(),
    );
    assert_eq!(samples, 6001);
    assert_eq!(
        samples - falling,
        600,
        "{samples} samples, {falling} falling"
    );
}

/// `tripod report`'s smallest holding force of each foot alone (the others
/// keeping their 20 N): `check` holds with 0.1 % more on that foot and
/// falls with 1 % less (a foot that needs none holds with a micronewton);
/// and no foot alone needs more than the all-feet-scaled figure.
#[test]
fn each_foot_alone_holds_with_its_smallest_holding_force() {
    let dir = tempdir("stab-alone");
    let base = std::fs::read_to_string(cups_config()).unwrap();
    let o = tripod(
        &dir,
        &[
            "report",
            cups_config().to_str().unwrap(),
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = &json(&o)["stability"];
    let with = |i: usize, f: f64| {
        let mut parts: Vec<&str> = base.split("holding_force = 20.0").collect();
        assert_eq!(parts.len(), 4);
        let mut text = String::new();
        for (k, part) in parts.drain(..).enumerate() {
            text.push_str(part);
            if k < 3 {
                let v = if k == i {
                    format!("{f:e}")
                } else {
                    "20.0".into()
                };
                text.push_str(&format!("holding_force = {v}"));
            }
        }
        let p = dir.join(format!("alone-{i}-{f:e}.toml"));
        std::fs::write(&p, text).unwrap();
        tripod(&dir, &["check", p.to_str().unwrap()]).status.code()
    };
    let mut positive = 0;
    for i in 0..3 {
        let a = s["smallest_holding_alone_n"][i].as_f64().unwrap();
        let u = s["smallest_holding_n"][i].as_f64().unwrap();
        assert!(
            a <= u + 1e-9,
            "foot {}: alone {a} N, all scaled {u} N",
            i + 1
        );
        if a > 0.0 {
            positive += 1;
            assert_eq!(with(i, a * 1.001), Some(0), "foot {} at {a} N", i + 1);
            assert_eq!(with(i, a * 0.99), Some(4), "foot {} below {a} N", i + 1);
        } else {
            assert_eq!(with(i, 1e-6), Some(0), "foot {} at 1e-6 N", i + 1);
        }
    }
    assert!(positive >= 2, "{s}");
}

/// The stability picture of an `--allow-falls` run shades the falling
/// samples and says so in its legend; a run that holds has no such key.
#[test]
fn the_stability_picture_marks_the_falls() {
    let dir = tempdir("stab-picture-falls");
    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nholding_force = 50.0\nmu = 0.5",
        "gravity = [0.0, -9.81, 0.0]",
    );
    for (cfg, out, falls) in [(p.clone(), "point", true), (cups_config(), "cups", false)] {
        let mut args = vec!["simulate", cfg.to_str().unwrap(), "--rate", "20", "-o", out];
        if falls {
            args.push("--allow-falls");
        }
        let o = tripod(&dir, &args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let svg = std::fs::read_to_string(dir.join(out).join("stability.svg")).unwrap();
        assert_eq!(
            svg.contains("the robot falls (no admissible wrench)"),
            falls,
            "{out}"
        );
    }
}

/// `stability.jsonl`: one JSON object per sample with the CSV's stability
/// columns, the same numbers to the bit; `legs` is `null` at a falling
/// sample; a run that ends in a fall writes neither file.
#[test]
fn the_per_sample_json_is_the_csvs_stability_group() {
    let dir = tempdir("stab-jsonl");
    let o = tripod(
        &dir,
        &[
            "simulate",
            cups_config().to_str().unwrap(),
            "--no-plots",
            "--rate",
            "20",
            "-o",
            "cups",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h, rows) = super::read_csv(&dir.join("cups/simulation.csv"));
    let text = std::fs::read_to_string(dir.join("cups/stability.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), rows.len());
    let field = |r: &csv::StringRecord, name: &str| -> Option<f64> {
        let v = &r[super::col(&h, name)];
        (!v.is_empty()).then(|| v.parse().unwrap())
    };
    for (r, j) in rows.iter().zip(&lines) {
        assert_eq!(j["t_s"].as_f64(), field(r, "t_s"));
        assert_eq!(j["falls"].as_bool(), Some(false));
        assert_eq!(j["safety_factor"].as_f64(), field(r, "safety_factor"));
        assert_eq!(j["line_moment_Nm"].as_f64(), field(r, "line_moment_Nm"));
        for l in 0..3 {
            let leg = &j["legs"][l];
            assert_eq!(leg["leg"], l + 1);
            for name in [
                "normal_N",
                "tangential_N",
                "tilt_Nm",
                "twist_Nm",
                "holding_N",
                "slip_margin_N",
                "tilt_margin_Nm",
                "hip_axial_N",
                "hip_bending_Nm",
                "knee_axial_N",
                "knee_bending_Nm",
            ] {
                assert_eq!(
                    leg[name].as_f64(),
                    field(r, &format!("leg{}_{name}", l + 1)),
                    "{name}"
                );
            }
            assert_eq!(
                leg["support"].as_bool(),
                Some(&r[super::col(&h, &format!("leg{}_phase", l + 1))] == "support")
            );
        }
    }
    // Point feet: a fall ends the run and writes neither file; with
    // --allow-falls the falling samples have no legs.
    let p = variant(
        &dir,
        "point.toml",
        "model = \"point\"\nmu = 0.5",
        "gravity = [0.0, -9.81, 0.0]",
    );
    let o = tripod(
        &dir,
        &[
            "simulate",
            p.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "20",
            "-o",
            "point",
        ],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(!dir.join("point/stability.jsonl").exists());
    assert!(!dir.join("point/simulation.csv").exists());
    let o = tripod(
        &dir,
        &[
            "simulate",
            p.to_str().unwrap(),
            "--no-plots",
            "--rate",
            "20",
            "-o",
            "point",
            "--allow-falls",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("point/stability.jsonl")).unwrap();
    let mut falls = 0;
    for l in text.lines() {
        let j: serde_json::Value = serde_json::from_str(l).unwrap();
        if j["falls"] == true {
            falls += 1;
            assert!(j["legs"].is_null(), "{l}");
        }
    }
    assert_eq!(
        falls, 121,
        "every sample of the fixed-feet gait has two point feet"
    );
    // A later run without contacts into the same folder takes it away
    // with the rest of the earlier run.
    let o = tripod(
        &dir,
        &["simulate", "--no-plots", "--rate", "20", "-o", "point"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.join("point/simulation.csv").exists());
    assert!(!dir.join("point/stability.jsonl").exists());
}

/// `tripod check` and `tripod simulate` drive the same run loop (issue
/// 21): for the same config and rate they report the same smallest safety
/// factor at the same instant, to the bit, and `check` at `--rate 100`
/// samples what `simulate --rate 100` does (601 samples).
#[test]
fn check_and_simulate_agree_on_the_smallest_safety_factor() {
    let dir = tempdir("stab-check-sim");
    let cfg = cups_config();
    for rate in ["1000", "100"] {
        let o = tripod(
            &dir,
            &[
                "check",
                cfg.to_str().unwrap(),
                "--rate",
                rate,
                "--format",
                "json",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let c = json(&o)["stability"].clone();
        let out = dir.join(format!("run-{rate}"));
        let o = tripod(
            &dir,
            &[
                "simulate",
                cfg.to_str().unwrap(),
                "--rate",
                rate,
                "--no-plots",
                "--format",
                "json",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let s = json(&o)["stability"].clone();
        assert_eq!(c["samples"], s["samples"], "rate {rate}");
        let (cv, ct) = (
            c["min_safety_factor"].as_f64().unwrap(),
            c["min_safety_factor_time_s"].as_f64().unwrap(),
        );
        let (sv, st) = (
            s["min_safety_factor"]["value"].as_f64().unwrap(),
            s["min_safety_factor"]["time_s"].as_f64().unwrap(),
        );
        assert_eq!(
            (cv.to_bits(), ct.to_bits()),
            (sv.to_bits(), st.to_bits()),
            "rate {rate}: check {cv} at {ct} s, simulate {sv} at {st} s"
        );
        if rate == "100" {
            assert_eq!(c["samples"].as_u64(), Some(601));
        }
    }
}
