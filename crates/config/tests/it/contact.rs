//! `[surface]` and `legs[i].contact` (issue 11): defaults, ranges, keys.

use super::err;
use tripod_config::{PAPER_ROBOT_TOML, paper_robot, parse};

/// The paper's config with a contact section after each leg (`cup`) and a
/// `[surface]` section (`surface`, may be empty).
fn with(cup: &str, surface: &str) -> String {
    let mut text = PAPER_ROBOT_TOML.replace(
        "branch = \"auto\"\n",
        &format!("branch = \"auto\"\n[legs.contact]\n{cup}\n"),
    );
    text.push_str(&format!("\n{surface}\n"));
    text
}

const CUP: &str = "model = \"suction-cup\"\nradius = 0.01\nholding_force = 20.0\nmu = 0.5";

#[test]
fn without_the_sections_there_is_no_analysis() {
    assert!(paper_robot().stability.is_none());
}

#[test]
fn cups_and_the_default_surface() {
    let r = parse("x.toml", &with(CUP, "")).unwrap();
    let s = r.stability.unwrap();
    assert_eq!(s.gravity, tripod_config::Vec3::new(0.0, -9.81, 0.0));
    assert_eq!(s.safety_factor, 1.5);
    assert_eq!(s.objective, tripod_contact::Distribution::MinNorm);
    for c in s.contacts {
        assert_eq!((c.holding(), c.mu(), c.tilt_arm()), (20.0, 0.5, 0.01));
    }
    // The rest of the robot is today's.
    assert_eq!(r.dynamics, paper_robot().dynamics);
}

#[test]
fn a_ceiling_sets_the_in_plane_gravity() {
    let text = with(
        CUP,
        "[surface]\ngravity = [0.0, 0.0, 9.81]\nobjective = \"max-margin\"",
    )
    .replace("gravity = [0.0, -9.81]\n", "");
    let r = parse("x.toml", &text).unwrap();
    let s = r.stability.unwrap();
    assert_eq!(s.gravity.z, 9.81);
    assert_eq!(r.dynamics.gravity, tripod_geometry::Vec2::new(0.0, 0.0));
    assert_eq!(s.objective, tripod_contact::Distribution::MaxMargin);
    // Both given and different: refused, naming both keys.
    let (_, m) = err(&with(CUP, "[surface]\ngravity = [0.0, 0.0, 9.81]"));
    assert!(
        m.contains("surface.gravity = [0, 0, 9.81]") && m.contains("dynamics.gravity"),
        "{m}"
    );
}

#[test]
fn out_of_range_values_name_key_and_range() {
    let (_, m) = err(&with(&CUP.replace("0.01", "0"), ""));
    assert!(
        m.contains("legs[1].contact.radius = 0") && m.contains("0.0001 to 1 m"),
        "{m}"
    );
    let (_, m) = err(&with(&CUP.replace("mu = 0.5", "mu = -1"), ""));
    assert!(
        m.contains("legs[1].contact.mu = -1") && m.contains("0.01 to 10"),
        "{m}"
    );
    // No friction at all is refused here (the solver needs it), not at the
    // first sample as a fall.
    let (_, m) = err(&with(&CUP.replace("mu = 0.5", "mu = 0"), ""));
    assert!(
        m.contains("legs[1].contact.mu = 0 ") && m.contains("0.01 to 10"),
        "{m}"
    );
    // A moment arm far below the cup's radius (too thin a cone for the
    // solvers): the key, the smallest nonzero value and the arm.
    let (_, m) = err(&with(&format!("{CUP}\nmoment_capacity = 1e-12"), ""));
    assert!(
        m.contains("legs[1].contact.moment_capacity = 1e-12")
            && m.contains("0 (none), or at least 2e-7 N m")
            && m.contains("5e-14 m"),
        "{m}"
    );
    for ok in ["0", "2e-7", "0.2"] {
        parse(
            "x.toml",
            &with(&format!("{CUP}\nmoment_capacity = {ok}"), ""),
        )
        .unwrap();
    }
    let pad = "model = \"pad\"\nholding_force = 10.0\nmu = 0.5\nmoment_capacity = 0.05\ntwist_capacity = 1e-12";
    let (_, m) = err(&with(pad, ""));
    assert!(
        m.contains("legs[1].contact.twist_capacity = 1e-12") && m.contains("at least 5e-8 N m"),
        "{m}"
    );
    // A vacuum so small its holding force is 0 N: named at the vacuum.
    let (_, m) = err(&with(
        &CUP.replace("holding_force = 20.0", "vacuum = 5e-324"),
        "",
    ));
    assert!(
        m.contains("legs[1].contact.vacuum = 5e-324")
            && m.contains("vacuum * pi * radius^2")
            && m.contains("this one is 0 N"),
        "{m}"
    );
    let (_, m) = err(&with(CUP, "[surface]\nsafety_factor = 0.5"));
    assert!(
        m.contains("surface.safety_factor = 0.5") && m.contains("1 to 100"),
        "{m}"
    );
    let (_, m) = err(&with(
        &CUP.replace("holding_force = 20.0", "holding_force = 0"),
        "",
    ));
    assert!(
        m.contains("legs[1].contact.holding_force = 0") && m.contains("more than 0"),
        "{m}"
    );
}

#[test]
fn keys_follow_the_model() {
    let (_, m) = err(&with(&CUP.replace("radius = 0.01\n", ""), ""));
    assert!(
        m.contains("legs[1].contact.radius") && m.contains("required"),
        "{m}"
    );
    let (_, m) = err(&with("model = \"point\"\nmu = 0.5\nradius = 0.01", ""));
    assert!(
        m.contains("legs[1].contact.radius: model \"point\" takes no such key"),
        "{m}"
    );
    let (_, m) = err(&with(&format!("{CUP}\nvacuum = 6e4"), ""));
    assert!(m.contains("not both"), "{m}");
    let (_, m) = err(&with("model = \"magnet\"", ""));
    assert!(m.contains("suction-cup") && m.contains("pad"), "{m}");
    // A vacuum gives dp pi r^2; a point foot rests by default.
    let r = parse(
        "x.toml",
        &with(&CUP.replace("holding_force = 20.0", "vacuum = 60000"), ""),
    )
    .unwrap();
    let h = r.stability.unwrap().contacts[0].holding();
    assert!((h - 6e4 * std::f64::consts::PI * 1e-4).abs() < 1e-9, "{h}");
    let r = parse("x.toml", &with("model = \"point\"\nmu = 0.5", "")).unwrap();
    assert_eq!(r.stability.unwrap().contacts[2].holding(), 0.0);
    let pad = "model = \"pad\"\nholding_force = 10\nmu = 0.4\nmoment_capacity = 0.2";
    let r = parse("x.toml", &with(pad, "")).unwrap();
    assert!((r.stability.unwrap().contacts[1].tilt_arm() - 0.02).abs() < 1e-15);
}
