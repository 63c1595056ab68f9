//! A value of the wrong shape (issue 16): an array with an element too many
//! or too few, a string where a number belongs, a duplicate key. Each is an
//! `Error::Parse` naming the file, line, column and key.

use super::{edit, err, line_of};
use tripod_config::Error;

/// The error for `text`, checked to be a parse error at `needle`'s line
/// naming `key`, with `words` in its message.
fn shape_error(text: &str, needle: &str, key: &str, words: &str) {
    let (e, m) = err(text);
    let Error::Parse { line, key: got, .. } = &e else {
        panic!("not a parse error: {m}");
    };
    assert_eq!(*line, line_of(text, needle), "{m}");
    assert_eq!(got, key, "{m}");
    assert!(
        m.starts_with(&format!("robot.toml:{line}:")) && m.contains(&format!(": {key}: ")),
        "{m}"
    );
    assert!(m.contains(words), "{m}");
}

/// `shape_error` for each case `[from, to, needle, key, words]`: the
/// template's `from` edited to `to`.
fn shape_errors(cases: &[[&str; 5]]) {
    for [from, to, needle, key, words] in cases {
        shape_error(&edit(from, to), needle, key, words);
    }
}

#[test]
fn an_extra_array_element_is_refused_naming_the_key() {
    for (from, to, key, len) in [
        (
            "limits_deg = [-90.0, 90.0]",
            "limits_deg = [-90.0, 90.0, \"junk\"]",
            "link1.limits_deg",
            3,
        ),
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, -9.81, -9.81, 5.0]",
            "dynamics.gravity",
            4,
        ),
        (
            "foot = [0.09, 0.05, 0.0]",
            "foot = [0.09, 0.05, 0.0, 1.0]",
            "legs[1].foot",
            4,
        ),
        (
            "cg = [0.0, 0.0, 0.05]",
            "cg = [0.0, 0.0, 0.05, 0.0]",
            "start.cg",
            4,
        ),
        (
            "direction = [0.0, 1.0]",
            "direction = [0.0, 1.0, 0.0]",
            "gait.direction",
            3,
        ),
    ] {
        shape_error(
            &edit(from, to),
            to,
            key,
            &format!("invalid length {len}, expected an array of"),
        );
    }
    let text = edit("# com = [0.02, 0.0]", "com = [0.02, 0.0, 0.0]");
    shape_error(
        &text,
        "com = [0.02, 0.0, 0.0]",
        "link1.com",
        "invalid length 3",
    );
}

#[test]
fn a_missing_array_element_is_refused_naming_the_key() {
    shape_errors(&[
        [
            "foot = [0.01, -0.11, 0.0]",
            "foot = [0.01, -0.11]",
            "foot = [0.01, -0.11]",
            "legs[3].foot",
            "invalid length 2, expected an array of 3 numbers",
        ],
        [
            "gravity = [0.0, -9.81]",
            "gravity = []",
            "gravity = []",
            "dynamics.gravity",
            "invalid length 0, expected an array of 2 numbers",
        ],
    ]);
}

#[test]
fn a_wrong_type_names_the_key_and_the_element() {
    shape_errors(&[
        [
            "side = 0.12",
            "side = \"abc\"",
            "side = \"abc\"",
            "trunk.side",
            "invalid type: string \"abc\", expected f64",
        ],
        [
            "foot = [0.09, 0.05, 0.0]",
            "foot = [0.09, \"x\", 0.0]",
            "foot = [0.09, \"x\"",
            "legs[1].foot[2]",
            "invalid type: string \"x\"",
        ],
        [
            "swing_order = [1, 2, 3]",
            "swing_order = [1, 2, 3.5]",
            "swing_order = ",
            "gait.swing_order[3]",
            "invalid type: floating point",
        ],
        [
            "cg = [0.0, 0.0, 0.05]",
            "cg = 1",
            "cg = 1",
            "start.cg",
            "invalid type: integer `1`, expected an array of 3 numbers",
        ],
    ]);
}

#[test]
fn a_duplicate_key_or_table_is_named() {
    shape_error(
        &edit("side = 0.12", "side = 0.12\nside = 0.13"),
        "side = 0.13",
        "trunk.side",
        "duplicate key",
    );
    let text = edit("[start]", "[start]\n[start]");
    let (_, m) = err(&text);
    assert!(m.contains(": start: duplicate key"), "{m}");
    // In the second [[legs]] table.
    let text = edit("mount_deg = 150.0", "mount_deg = 150.0\nmount_deg = 151.0");
    shape_error(
        &text,
        "mount_deg = 151.0",
        "legs[2].mount_deg",
        "duplicate key",
    );
}

#[test]
fn a_missing_or_unknown_key_is_named() {
    shape_errors(&[
        [
            "stroke = 0.03\n",
            "",
            "[gait]",
            "gait.stroke",
            "missing field `stroke`",
        ],
        [
            "length = 0.04",
            "lenght = 0.04",
            "lenght",
            "link1.lenght",
            "unknown field `lenght`",
        ],
    ]);
    let (e, m) = err("");
    assert!(
        matches!(&e, Error::Parse { key, .. } if key == "trunk"),
        "{m}"
    );
}

#[test]
fn malformed_toml_names_the_key_on_its_line() {
    shape_errors(&[
        ["side = 0.12", "side = = 0.12", "side = =", "trunk.side", ""],
        [
            "blend_k = 1.05",
            "blend_k = 1.05.3",
            "blend_k = 1.05.3",
            "gait.blend_k",
            "",
        ],
    ]);
}
