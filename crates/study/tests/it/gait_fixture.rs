//! tripod-gait's tests build the paper's robot and the example configs'
//! path plans by hand (`crates/gait/tests/it/paper.rs`: tripod-config
//! builds on the gait, so the gait's tests cannot load a config). Here each
//! of them is checked against what tripod-config loads from the same
//! files, field by field and bit for bit, so that the gait's tests keep
//! testing the configs' robot and the config's `[path]` defaults stay
//! covered.

#[path = "../../../gait/tests/it/paper.rs"]
mod paper;

use paper::Paper;
use tripod_config::{PAPER_ROBOT_TOML, RobotConfig, bounds, paper_robot, parse};

const ARC90: &str = include_str!("../../../../configs/hazra-hui-arc90.toml");
const DIAGONAL: &str = include_str!("../../../../configs/hazra-hui-diagonal.toml");

fn assert_same(name: &str, built: &Paper, loaded: &RobotConfig) {
    assert_eq!(built.robot, loaded.robot, "{name}: the robot");
    assert_eq!(built.start, loaded.start, "{name}: the start");
    assert_eq!(built.gait, loaded.gait, "{name}: the gait");
}

#[test]
fn the_gait_tests_paper_robot_is_the_configs() {
    assert_same("hazra-hui.toml", &paper::paper_robot(), &paper_robot());
}

/// An explicit `[path]` line along the default direction (the gait's test
/// `an_explicit_straight_path_is_todays_gait`): the config's defaults for a
/// line are a tangent heading and the given footholds.
#[test]
fn the_gait_tests_explicit_line_is_the_configs() {
    let text = format!(
        "{PAPER_ROBOT_TOML}\n[path]\nkind = \"line\"\ndirection = [0.0, 1.0]\nlength = 0.09\n"
    );
    let loaded = parse("line.toml", &text).unwrap();
    assert!(loaded.gait.path.is_some());
    assert_same("line", &paper::explicit_line(), &loaded);
}

#[test]
fn the_gait_tests_arc_spline_and_diagonal_are_the_configs() {
    assert_same(
        "arc90",
        &paper::arc90(),
        &parse("arc90.toml", ARC90).unwrap(),
    );
    assert_same(
        "diagonal",
        &paper::diagonal(),
        &parse("diagonal.toml", DIAGONAL).unwrap(),
    );
    // The spline of the gait's rate test: the arc90 file with its arc
    // replaced by two waypoints.
    let text = ARC90.replace(
        "kind = \"arc\"\n# Leaves the start's CG along +y (default: gait.direction).\ndirection = [0.0, 1.0]\nradius = 0.190985931710274   # 0.6 / pi: the quarter circle is 0.3 m long\nsweep_deg = 90.0\nturn = \"left\"",
        "kind = \"spline\"\npoints = [[-0.02, 0.06], [-0.03, 0.12]]",
    );
    assert_ne!(text, ARC90, "the arc of hazra-hui-arc90.toml was replaced");
    assert_same(
        "spline",
        &paper::spline(),
        &parse("spline.toml", &text).unwrap(),
    );
    assert_eq!(paper::FOOTHOLD_RADIUS, bounds::FOOTHOLD_RADIUS_DEFAULT);
}
