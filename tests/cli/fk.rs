//! `tripod fk` and `tripod ik` on the command line: negative lists in the
//! space form, `fk --format json` (`tripod.fk.v1`).

use super::*;

#[test]
fn negative_lists_work_in_the_space_form_and_the_usage_shows_it() {
    let dir = tempdir("neglists");
    for (space, equals) in [
        (
            vec!["fk", "--leg", "1", "--joints", "-30,-60"],
            vec!["fk", "--leg", "1", "--joints=-30,-60"],
        ),
        (
            vec!["ik", "--leg", "3", "--foot", "-0.01,-0.11"],
            vec!["ik", "--leg", "3", "--foot=-0.01,-0.11"],
        ),
    ] {
        let a = ok(&dir, &space);
        let b = tripod(&dir, &equals);
        assert_eq!(stdout(&a), stdout(&b), "{space:?}");
    }
    let o = tripod(&dir, &["fk", "--leg", "1", "--joints", "-30,-60"]);
    has(
        &stdout(&o),
        "theta2 =  -30.0000 deg, theta3 =  -60.0000 deg",
    );
    // The usage names the form that works, with a negative example.
    for (cmd, form, example) in [
        ("fk", "--joints <THETA2,THETA3>", "--joints 30,-60"),
        ("ik", "--foot <X,Y>", "--foot 0.09,-0.05"),
    ] {
        let h = stdout(&tripod(&dir, &[cmd, "--help"]));
        has(&h, form);
        has(&h, example);
    }
    // What the example in the help says works.
    ok(&dir, &["ik", "--leg", "1", "--foot", "0.09,-0.05"]);
    // A flag after the list is still a flag; a wrong count is an argument error.
    ok(&dir, &["fk", "--joints", "-30,-60", "--leg", "2"]);
    let o = exits(&dir, 2, &["fk", "--leg", "1", "--joints", "-30"]);
    has(&stderr(&o), "--joints: [-30.0] is not two finite numbers");
}

#[test]
fn fk_json_matches_the_text_and_inverts_ik() {
    let dir = tempdir("fkjson");
    let o = tripod(
        &dir,
        &["fk", "--leg", "2", "--joints", "20,-70", "--format", "json"],
    );
    let j = json(&o);
    assert_eq!(j["schema"], "tripod.fk.v1");
    assert_eq!(j["frame"], "body");
    assert!(j["cg_m"].is_null());
    let leg = &j["legs"][0];
    assert_eq!(leg["leg"], 2);
    assert_eq!(leg["q_deg"][0].as_f64(), Some(20.0));
    let foot = [num(&leg["foot_m"][0]), num(&leg["foot_m"][1])];
    // The text prints the same numbers.
    let t = stdout(&tripod(&dir, &["fk", "--leg", "2", "--joints", "20,-70"]));
    assert!(
        t.contains(&format!("x = {:.6} m, y = {:.6} m, z", foot[0], foot[1])),
        "{t}"
    );
    // IK of that foot gives the angles back on one branch.
    let ik = json(&tripod(
        &dir,
        &[
            "ik",
            "--leg",
            "2",
            "--foot",
            &format!("{},{}", foot[0], foot[1]),
            "--format",
            "json",
        ],
    ));
    let back = ik["legs"][0]["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| {
            (num(&s["q_deg"][0]) - 20.0).abs() < 1e-9 && (num(&s["q_deg"][1]) + 70.0).abs() < 1e-9
        });
    assert!(back, "{ik}");
    assert_eq!(
        leg["feasible"].as_bool(),
        Some(t.contains("pose: feasible"))
    );
    // The start pose, world frame: every leg, its branch, hip/knee/foot in 3-D.
    let w = json(&tripod(&dir, &["fk", "--format", "json"]));
    assert_eq!(w["frame"], "world");
    assert_eq!(w["legs"].as_array().unwrap().len(), 3);
    for l in w["legs"].as_array().unwrap() {
        assert!(l["branch"].is_string());
        for k in ["hip_m", "knee_m", "foot_m"] {
            assert_eq!(l[k].as_array().unwrap().len(), 3, "{k}");
        }
    }
    // The start feet are the config's (world frame, on the wall).
    let c = json(&tripod(&dir, &["check", "--format", "json"]));
    for i in 0..3 {
        for k in 0..2 {
            let a = num(&w["legs"][i]["foot_m"][k]);
            let b = num(&c["legs"][i]["start_foot_m"][k]);
            assert!((a - b).abs() < 1e-12, "leg {}: {a} vs {b}", i + 1);
        }
    }
}

/// No negative zero and no round-trip noise reaches a reader: leg 3 (mount
/// 270 deg) at zero angles has x = r cos 270 deg = -1.8e-16 m, printed
/// `0.000000`, not `-0.000000`; the mounting angles read as the config
/// gives them in JSON (`30.0`, not `29.999999999999996`), and `--foot` far
/// outside any robot is a usage error, not a `null` in the JSON.
#[test]
fn no_negative_zero_or_round_trip_noise_in_fk_and_ik() {
    let dir = tempdir("negzero");
    let out = stdout(&ok(&dir, &["fk", "--leg", "3", "--joints", "0,0"]));
    has(&out, "x = 0.000000 m");
    assert!(!out.contains("-0.000000"), "{out}");
    for cmd in ["fk", "ik"] {
        let out = stdout(&ok(&dir, &[cmd, "--format", "json"]));
        assert!(
            !out.contains("-0.0,") && !out.contains("-0.0\n"),
            "{cmd}: {out}"
        );
    }
    has(
        &stdout(&tripod(&dir, &["ik", "--format", "json"])),
        "\"mount_deg\": 30.0,",
    );
    let o = exits(
        &dir,
        2,
        &["ik", "--leg", "1", "--foot=1e300,1e300", "--format", "json"],
    );
    has(
        &stderr(&o),
        "--foot: 1e300 m is out of range (allowed: -1000 to 1000 m)",
    );
}
