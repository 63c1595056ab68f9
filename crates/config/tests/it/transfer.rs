//! `gait.transfer_time` (issue 12, docs/gait.md "Load transfer"): the
//! default, its errors (file, line, key, value, allowed range), the range
//! stated in docs/cli.md, arbitrary values never panic.

use proptest::prelude::*;
use tripod_config::{PAPER_ROBOT_TOML, Real, bounds, paper_robot, parse};
use tripod_geometry::LEGS;

const MODE: &str = "mode = \"fixed-feet\"\n";

/// The paper config with `line` added to `[gait]`, after its `mode`.
fn with_gait(line: &str) -> String {
    assert!(PAPER_ROBOT_TOML.contains(MODE));
    PAPER_ROBOT_TOML.replacen(MODE, &format!("{MODE}{line}\n"), 1)
}

fn err(line: &str) -> String {
    match parse("robot.toml", &with_gait(line)) {
        Ok(_) => panic!("accepted: {line}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn absent_is_the_instant_switch_and_a_value_is_kept() {
    assert_eq!(paper_robot().gait.transfer_time, 0.0);
    let zero = parse("robot.toml", &with_gait("transfer_time = 0.0")).unwrap();
    assert_eq!(zero.gait, paper_robot().gait);
    let c = parse("robot.toml", &with_gait("transfer_time = 0.2")).unwrap();
    assert_eq!(c.gait.transfer_time, 0.2);
}

#[test]
fn bad_transfer_times_name_the_file_line_key_and_range() {
    let line = PAPER_ROBOT_TOML
        .lines()
        .position(|l| l == MODE.trim_end())
        .unwrap()
        + 2;
    for (value, want) in [
        (
            "-0.1",
            "gait.transfer_time = -0.1 is out of range (allowed: 0 to 100000 s)",
        ),
        (
            "nan",
            "gait.transfer_time = NaN is out of range (allowed: 0 to 100000 s)",
        ),
        (
            "1e300",
            "gait.transfer_time = 1e300 is out of range (allowed: 0 to 100000 s)",
        ),
        (
            "2.0",
            "gait.transfer_time = 2 is out of range (allowed: 0 up to (not including) gait.cycle_time / 3 = 2 s)",
        ),
        (
            "5",
            "gait.transfer_time = 5 is out of range (allowed: 0 up to (not including) gait.cycle_time / 3 = 2 s)",
        ),
    ] {
        let m = err(&format!("transfer_time = {value}"));
        assert!(m.contains(want), "{value}: {m}");
        assert!(
            m.starts_with(&format!("robot.toml:{line}:")),
            "{value}: {m}"
        );
    }
    let m = err("transfer_tme = 0.2");
    assert!(m.contains("unknown field `transfer_tme`"), "{m}");
    assert!(m.contains("transfer_time"), "{m}");
    let m = err("transfer_time = \"0.2\"");
    assert!(m.contains("transfer_time"), "{m}");
}

#[test]
fn the_transfer_range_is_stated_in_docs_cli_md() {
    let docs = include_str!("../../../../docs/cli.md");
    for (keys, b) in bounds::GAIT_OPTIONAL {
        let d = b.describe();
        assert!(
            docs.contains(&format!("| {d}, and less than `gait.cycle_time / 3`")),
            "docs/cli.md: {keys}: {d}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Arbitrary transfer times and cycle times: an error or a config,
    /// never a panic; an accepted one lies in `[0, cycle_time / 3)`.
    #[test]
    fn arbitrary_transfer_times_never_panic(
        x in prop_oneof![Just(f64::NAN), Just(0.0), Just(2.0), -1.0f64..3.0, any::<f64>()],
        cycle in prop_oneof![Just(6.0), 0.001f64..10.0],
    ) {
        let text = with_gait(&format!("transfer_time = {x:?}"))
            .replace("cycle_time = 6.0", &format!("cycle_time = {cycle:?}"))
            .replace("NaN", "nan");
        if let Ok(c) = parse("fuzz.toml", &text) {
            let t = c.gait.transfer_time;
            prop_assert!(t >= 0.0 && t < c.gait.cycle_time / LEGS as Real, "{t}");
        }
    }
}
