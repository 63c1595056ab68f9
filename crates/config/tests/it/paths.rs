//! `[path]` (issue 12): the shipped examples, every key's errors (file,
//! line, key, value, allowed range), the ranges stated in docs/cli.md.

use proptest::prelude::*;
use tripod_config::{PAPER_ROBOT_TOML, bounds, paper_robot, parse};
use tripod_gait::{Along, Footholds, Heading, PathKind};

const ARC90: &str = include_str!("../../../../configs/hazra-hui-arc90.toml");
const DIAGONAL: &str = include_str!("../../../../configs/hazra-hui-diagonal.toml");

fn with_path(section: &str) -> String {
    format!("{PAPER_ROBOT_TOML}\n[path]\n{section}\n")
}

fn err(section: &str) -> String {
    match parse("robot.toml", &with_path(section)) {
        Ok(_) => panic!("accepted: {section}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_path_examples_are_the_paper_robot_on_a_path() {
    let paper = paper_robot();
    for (name, text, kind) in [
        ("arc90", ARC90, PathKind::Arc),
        ("diagonal", DIAGONAL, PathKind::Line),
    ] {
        let c = parse(name, text).unwrap();
        assert_eq!(c.robot, paper.robot, "{name}");
        assert_eq!(c.start, paper.start, "{name}");
        assert_eq!(c.dynamics, paper.dynamics, "{name}");
        let plan = c.gait.path.as_ref().unwrap();
        assert_eq!(plan.path.kind(), kind);
        assert!(
            (plan.path.length() - 0.3).abs() < 1e-12,
            "{name}: {}",
            plan.path.length()
        );
        assert_eq!(plan.footholds, Footholds::Auto { radius: 0.015 });
        let mut g = c.gait.clone();
        g.path = None;
        g.direction = paper.gait.direction;
        assert_eq!(g, paper.gait, "{name}: the gait but for the path");
    }
    let d = parse("diagonal", DIAGONAL).unwrap();
    let s = 0.5f64.sqrt();
    assert!((d.gait.direction - tripod_geometry::Vec2::new(s, s)).norm() < 1e-15);
}

#[test]
fn the_defaults_of_a_path_section() {
    let line = parse("l", &with_path("kind = \"line\"")).unwrap();
    let plan = line.gait.path.unwrap();
    assert_eq!(plan.footholds, Footholds::Given);
    assert_eq!(plan.heading, Heading::Tangent);
    assert!(plan.path.length().is_infinite());
    let arc = parse(
        "a",
        &with_path("kind = \"arc\"\nradius = 0.3\nsweep_deg = 30\nturn = \"right\""),
    )
    .unwrap();
    let plan = arc.gait.path.unwrap();
    assert_eq!(
        plan.footholds,
        Footholds::Auto {
            radius: bounds::FOOTHOLD_RADIUS_DEFAULT
        }
    );
    assert_eq!(plan.path.start_direction(), paper_robot().gait.direction);
    let spot = parse(
        "s",
        &with_path("kind = \"spot\"\nheading = \"schedule\"\nheading_points = [[0, 0], [12, 20]]"),
    )
    .unwrap();
    match spot.gait.path.unwrap().heading {
        Heading::Schedule { along, points } => {
            assert_eq!(along, Along::Time);
            assert!((points[1].1 - 20f64.to_radians()).abs() < 1e-15);
        }
        h => panic!("{h:?}"),
    }
    let poly = parse(
        "p",
        &with_path("kind = \"polyline\"\npoints = [[0, 0.1], [0.1, 0.2]]\nblend_radius = 0.05"),
    )
    .unwrap();
    assert_eq!(poly.gait.path.unwrap().path.kind(), PathKind::Polyline);
    let sp = parse(
        "p",
        &with_path("kind = \"spline\"\npoints = [[0, 0.1], [0.1, 0.2]]"),
    )
    .unwrap();
    assert_eq!(sp.gait.path.unwrap().path.kind(), PathKind::Spline);
}

#[test]
fn every_bad_path_key_is_named_with_its_allowed_range() {
    let text = with_path("kind = \"arc\"\nradius = 0.0\nsweep_deg = 90\nturn = \"left\"");
    let m = parse("robot.toml", &text).unwrap_err().to_string();
    let line = text.lines().position(|l| l.starts_with("radius")).unwrap() + 1;
    assert!(m.starts_with(&format!("robot.toml:{line}:")), "{m}");
    assert!(
        m.contains("path.radius = 0 is out of range (allowed: 0.001 to 1000 m)"),
        "{m}"
    );
    for (section, want) in [
        ("kind = \"circle\"", "unknown variant"),
        ("kind = \"line\"\nbogus = 1", "unknown field `bogus`"),
        (
            "kind = \"line\"\nradius = 0.2",
            "path.radius = (given) is out of range (allowed: no path.radius for kind = \"line\")",
        ),
        (
            "kind = \"arc\"\nsweep_deg = 90\nturn = \"left\"",
            "path.radius = (missing)",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nturn = \"left\"",
            "path.sweep_deg = (missing)",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nsweep_deg = 90",
            "path.turn = (missing)",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nsweep_deg = 0\nturn = \"left\"",
            "path.sweep_deg = 0 is out of range (allowed: more than 0, up to 3600 deg)",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nsweep_deg = nan\nturn = \"left\"",
            "path.sweep_deg = NaN",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nsweep_deg = 90\nturn = \"up\"",
            "unknown variant",
        ),
        (
            "kind = \"arc\"\nradius = 0.2\nsweep_deg = 90\nturn = \"left\"\nfootholds = \"given\"",
            "path.footholds = \"given\"",
        ),
        (
            "kind = \"line\"\nlength = -1",
            "path.length = -1 is out of range (allowed: 0.0001 to 10000 m)",
        ),
        (
            "kind = \"line\"\ndirection = [0, 0]",
            "path.direction = [0, 0] is out of range",
        ),
        ("kind = \"line\"\ndirection = [0, 1, 2]", "invalid length 3"),
        (
            "kind = \"line\"\ndirection = [inf, 1]",
            "path.direction[1] = inf",
        ),
        (
            "kind = \"polyline\"\nblend_radius = 0.05",
            "path.points = (missing)",
        ),
        (
            "kind = \"polyline\"\npoints = [[0, 0.1]]",
            "path.blend_radius = (missing)",
        ),
        (
            "kind = \"polyline\"\npoints = []\nblend_radius = 0.05",
            "path.points = 0 point(s)",
        ),
        (
            "kind = \"polyline\"\npoints = [[0, 0.1], [0, 0.0]]\nblend_radius = 0.01",
            "turns back on itself",
        ),
        (
            "kind = \"polyline\"\npoints = [[0, 0.02], [0.2, 0.02]]\nblend_radius = 0.05",
            "a blend of radius 0.05 m needs",
        ),
        (
            "kind = \"spline\"\npoints = [[0, 0.1], [0, 0.1]]",
            "coincides with the previous waypoint",
        ),
        (
            "kind = \"spline\"\npoints = [[0, 0.1], [1e9, 0]]",
            "path.points[2][1] = 1e9 is out of range (allowed: -1000 to 1000 m)",
        ),
        (
            "kind = \"line\"\nheading = \"schedule\"",
            "path.heading_points = (missing)",
        ),
        (
            "kind = \"line\"\nheading = \"schedule\"\nheading_points = [[0, 0], [0, 10]]",
            "path.heading_points[2][1] = 0 is out of range (allowed: more than the previous point's 0)",
        ),
        (
            "kind = \"line\"\nheading = \"schedule\"\nheading_points = [[0, 1e5]]",
            "path.heading_points[1][2] = 100000 is out of range (allowed: -3600 to 3600 deg)",
        ),
        (
            "kind = \"line\"\nheading = \"schedule\"\nheading_points = [[-1, 0]]",
            "path.heading_points[1][1] = -1 is out of range (allowed: 0 to 1000000 m or s)",
        ),
        (
            "kind = \"line\"\nheading_points = [[0, 0]]",
            "no path.heading_points unless heading = \"schedule\"",
        ),
        (
            "kind = \"line\"\nheading_along = \"time\"",
            "no path.heading_along unless",
        ),
        (
            "kind = \"spot\"\nheading = \"schedule\"\nheading_along = \"arc\"\nheading_points = [[0, 0]]",
            "path.heading_along = \"arc\"",
        ),
        (
            "kind = \"line\"\nfoothold_radius = 0.01",
            "no path.foothold_radius with given footholds",
        ),
        (
            "kind = \"line\"\nfootholds = \"auto\"\nfoothold_radius = 2",
            "path.foothold_radius = 2 is out of range (allowed: 0 to 1 m)",
        ),
    ] {
        let m = err(section);
        assert!(m.contains(want), "{section:?}: {m}");
        assert!(m.starts_with("robot.toml:"), "{m}");
    }
}

#[test]
fn the_path_ranges_are_stated_in_docs_cli_md() {
    let docs = include_str!("../../../../docs/cli.md");
    for (keys, b) in bounds::PATH {
        let d = b.describe();
        assert!(docs.contains(&format!("| {d}")), "docs/cli.md: {keys}: {d}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Arbitrary numbers in every number of the arc example: an error or a
    /// config, never a panic; an accepted path has a finite length.
    #[test]
    fn arbitrary_numbers_in_a_path_never_panic(
        radius in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), -1.0f64..10.0, any::<f64>()],
        sweep in prop_oneof![Just(f64::NAN), Just(0.0), -10.0f64..4000.0, any::<f64>()],
        fr in prop_oneof![Just(f64::NAN), -1.0f64..2.0, any::<f64>()],
    ) {
        let text = ARC90
            .replace("radius = 0.190985931710274", &format!("radius = {radius:?}"))
            .replace("sweep_deg = 90.0", &format!("sweep_deg = {sweep:?}"))
            .replace("foothold_radius = 0.015", &format!("foothold_radius = {fr:?}"))
            .replace("NaN", "nan");
        if let Ok(c) = parse("fuzz.toml", &text) {
            let l = c.gait.path.unwrap().path.length();
            prop_assert!(l.is_finite() && l > 0.0);
        }
    }
}
