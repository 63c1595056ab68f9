//! What every command shares: help, usage errors, config errors, stdout.

use super::*;

#[test]
fn every_command_has_help() {
    let dir = tempdir("help");
    for cmd in [
        &["fk"][..],
        &["ik"],
        &["check"],
        &["simulate"],
        &["report"],
        &["sweep"],
        &["export"],
        &["export", "urdf"],
    ] {
        let o = ok(&dir, &[cmd, &["--help"]].concat());
        assert!(stdout(&o).contains("Usage: tripod"), "{cmd:?}");
    }
}

#[test]
fn a_bad_config_fails_with_exit_3_and_names_the_file_line_and_key() {
    let dir = tempdir("bad");
    paper_with(&dir, "bad.toml", "length = 0.04", "lenght = 0.04");
    let e = fails(&dir, 3, &["check", "bad.toml"], "lenght");
    assert!(e.starts_with("error: bad.toml:"), "{e}");
}

#[test]
fn bad_arguments_fail_cleanly() {
    let dir = tempdir("args");
    for (args, code, needle) in [
        (&["simulate", "--rate", "0"][..], 2, "--rate"),
        (&["simulate", "--rate", "nan"][..], 2, "--rate"),
        (&["simulate", "--cycles", "0"][..], 2, "--cycles"),
        (&["ik", "--leg", "4", "--foot=0.1,0.1"][..], 2, "leg 4"),
        (&["fk", "--leg", "1", "--joints=nan,0"][..], 2, "finite"),
        (&["simulate", "--mode", "walk"][..], 2, "walk"),
        (&["frobnicate"][..], 2, "frobnicate"),
        (
            &["check", "missing.toml"][..],
            3,
            "missing.toml: cannot read",
        ),
    ] {
        let e = stderr(&exits(&dir, code, args));
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}");
    }
}

#[test]
fn hostile_configs_fail_every_command_with_exit_3_on_one_line() {
    let dir = tempdir("hostile");
    let paper = read(paper_config());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "malformed.toml",
            b"[trunk\nside = 0.1\n".to_vec(),
            "malformed.toml:1:",
        ),
        (
            "random.toml",
            (0..2000u32)
                .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
                .collect(),
            "random.toml:",
        ),
        (
            "nan.toml",
            paper.replace("mass = 0.002", "mass = nan").into_bytes(),
            "link1.mass = NaN",
        ),
        (
            "inf.toml",
            paper.replace("length = 0.06", "length = inf").into_bytes(),
            "link2.length = inf",
        ),
        (
            "huge.toml",
            paper.replace("side = 0.12", "side = 1e308").into_bytes(),
            "trunk.side = 1e308 is out of range",
        ),
        (
            "tiny.toml",
            paper
                .replace("stroke = 0.03", "stroke = 1e-320")
                .into_bytes(),
            "gait.stroke = 1e-320 is out of range",
        ),
        (
            "negative.toml",
            paper
                .replace("cycle_time = 6.0", "cycle_time = -6.0")
                .into_bytes(),
            "gait.cycle_time = -6",
        ),
        (
            "zero.toml",
            paper
                .replace("cycle_time = 6.0", "cycle_time = 0")
                .into_bytes(),
            "gait.cycle_time",
        ),
    ];
    for (name, bytes, needle) in &cases {
        std::fs::write(dir.join(name), bytes).unwrap();
        for cmd in [
            &["check"][..],
            &["fk"],
            &["ik"],
            &["simulate", "--rate", "10"],
            &["report", "--rate", "10"],
            &["export", "urdf"],
            &["sweep", "--set", "trunk.mass=0.1,0.2", "--rate", "10"],
        ] {
            let mut args = cmd.to_vec();
            args.insert(if cmd[0] == "export" { 2 } else { 1 }, name);
            let e = fails(&dir, 3, &args, needle);
            assert!(e.starts_with("error: "), "{args:?}: {e}");
        }
    }
}

#[test]
fn a_closed_stdout_is_an_output_error_not_a_panic() {
    let dir = tempdir("epipe");
    for args in [
        &["export", "urdf"][..],
        &["check", "--format", "json"],
        &["ik"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_tripod"))
            .args(args)
            .current_dir(&dir)
            .stdout(writer)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(5), "{args:?}: {}", stderr(&o));
        has(&stderr(&o), "<stdout>: cannot write");
    }
}
