//! Arbitrary argument vectors to every command, and every flag with every
//! value of its kind.

use crate::*;

pub(crate) const COMMANDS: &[&str] = &[
    "fk", "ik", "check", "simulate", "report", "export", "sweep", "fk", "ik", "simulate", "report",
    "export", "sweep", "sweep", "optimize", "optimize", "help",
];

pub(crate) const CONFIGS: &[&str] = &[
    "good.toml",
    "good.toml",
    "good.toml",
    "infeasible.toml",
    "bad.toml",
    "bytes.toml",
    "missing.toml",
    "file",
    ".",
];

pub(crate) const LEG: &[&str] = &["1", "2", "3", "4", "0", "-1", "x"];
pub(crate) const JOINTS: &[&str] = &[
    "30,-60",
    "0,0",
    "90,170",
    "nan,0",
    "1e308,-1e308",
    "1,2,3",
    "5",
    "",
];
pub(crate) const FOOT: &[&str] = &[
    "0.09,0.05",
    "-0.05,0.05",
    "0.2,0",
    "0,0",
    "nan,1",
    "1e308,1e308",
    "5e-324,0",
    "1",
    "",
];
pub(crate) const RATE: &[&str] = &[
    "1", "2", "10", "0", "-1", "nan", "inf", "1e308", "100000", "0.5", "x",
];
pub(crate) const CYCLES: &[&str] = &["1", "2", "0", "-1", "10000", "1e3", "x"];
pub(crate) const MODE: &[&str] = &["paper", "fixed-feet", "walk"];
pub(crate) const MODEL: &[&str] = &["paper", "rigid-body", "x"];
pub(crate) const REACTIONS: &[&str] = &["min-norm", "min-torque", "none", "x"];
pub(crate) const FORMAT: &[&str] = &["json", "text", "yaml", ""];
pub(crate) const OUT_DIR: &[&str] = &["out", "out2", "file", "file/sub", ".", ""];
pub(crate) const OUT_FILE: &[&str] = &[
    "out/x.csv",
    "out/x.urdf",
    "y.csv",
    "file/sub/x.csv",
    "out",
    ".",
];
pub(crate) const LIMIT: &[&str] = &["0.18", "10", "0", "-1", "nan", "inf", "1e308", "5e-324"];
pub(crate) const SET: &[&str] = &[
    "gait.stroke=0.01:0.03:2",
    "trunk.mass=0.1,0.2",
    "link2.length=0.05,0.06",
    "trunk.mass=1:2:3",
    "legs[1].mount_deg=20:40:2",
    "start.cg[2]=-0.01,0",
    "link1.inertia=0,1e-6",
    "gait.cycle_time=1e9,-1",
    "gait.blend_k=0.5,1,2",
    "dynamics.gravity[2]=-9.81,0",
    "x=1:2:3",
    "gait.stroke=nan:1:2",
    "gait.stroke=1:2:0",
    "=",
    "name=1",
    "legs[9].foot[1]=1",
    "legs[0].foot[1]=1",
    "trunk.mass=1:2:1000000",
    "gait.swing_order[1]=1,2",
    "trunk",
];

pub(crate) const OBJECTIVE: &[&str] = &[
    "peak-torque",
    "rms-torque=1,energy-per-metre=0.5",
    "cycle-time",
    "required-adhesion",
    "peak",
    "peak-torque=-1",
    "peak-torque=nan",
    "peak-torque,peak-torque",
    "",
    "=",
];
pub(crate) const VARY: &[&str] = &[
    "gait.stroke=0.02:0.04",
    "legs[1].branch=positive,negative",
    "legs[3].foot[1]=-0.01:0.03",
    "gait.stroke=0.04:0.02",
    "gait.stroke=0.02:0.02",
    "gait.stroke=nan..1",
    "gait.stroke=1..inf",
    "gait.stroke",
    "gait.mode=1:2",
    "legs[0].foot[1]=0:1",
    "legs[1].branch=up,down",
    "legs[1].branch=positive",
    "trunk.mass=1e300..1e301",
    "..",
    "=",
];
pub(crate) const EVALUATIONS: &[&str] = &["2", "3", "0", "-1", "1e9", "100001", "x"];
pub(crate) const SEED: &[&str] = &["1", "7", "-1", "x", "18446744073709551616"];

/// The flags of `simulate`, with values worth trying; `--out` last.
const SIMULATE: &[(&str, &[&str])] = &[
    ("--rate", RATE),
    ("--cycles", CYCLES),
    ("--mode", MODE),
    ("--model", MODEL),
    ("--reactions", REACTIONS),
    ("--format", FORMAT),
    ("--out", OUT_DIR),
];

/// The flags each command takes, with values worth trying.
pub(crate) fn flags(cmd: &str) -> &'static [(&'static str, &'static [&'static str])] {
    match cmd {
        "fk" => &[("--leg", LEG), ("--joints", JOINTS)],
        "ik" => &[("--leg", LEG), ("--foot", FOOT), ("--format", FORMAT)],
        "check" => &[("--format", FORMAT)],
        "simulate" => SIMULATE,
        // Those of `simulate` but its run folder.
        "report" => &SIMULATE[..SIMULATE.len() - 1],
        "export" => &[
            ("-o", OUT_FILE),
            ("--out", OUT_FILE),
            ("--effort", LIMIT),
            ("--velocity", LIMIT),
        ],
        "sweep" => &[
            ("--set", SET),
            ("--set", SET),
            ("-o", OUT_FILE),
            ("--rate", RATE),
            ("--cycles", CYCLES),
            ("--mode", MODE),
            ("--reactions", REACTIONS),
        ],
        "optimize" => &[
            ("--objective", OBJECTIVE),
            ("--vary", VARY),
            ("--vary", VARY),
            ("--evaluations", EVALUATIONS),
            ("--seed", SEED),
            ("--format", FORMAT),
            ("-o", OUT_DIR),
            ("--quiet", &[""]),
        ],
        _ => &[("--help", &[""])],
    }
}

pub(crate) fn junk() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(
            &[
                "--help",
                "-h",
                "--version",
                "--",
                "-",
                "--leg",
                "--rate",
                "urdf",
                "check"
            ][..]
        )
        .prop_map(String::from),
        "-{0,2}[a-z0-9.=,:_\\[\\]-]{0,10}",
    ]
}

/// An argument vector: a command, maybe a config, flags with values of
/// their kind (or of another flag's), and sometimes junk.
pub(crate) fn argv() -> impl Strategy<Value = Vec<String>> {
    prop::sample::select(COMMANDS).prop_flat_map(|cmd| {
        let cmd = if cmd == "help" { "help" } else { cmd };
        let fl = flags(cmd);
        // Each flag at most once, with a value of its kind, mostly a valid
        // one (the first two or three of each list), sometimes another
        // flag's.
        let value = (any::<prop::sample::Index>(), 0u8..10, any::<bool>());
        let pairs = (
            prop::sample::subsequence((0..fl.len()).collect::<Vec<_>>(), 0..=fl.len().min(4)),
            prop::collection::vec(value, 4),
        )
            .prop_map(move |(chosen, values)| {
                let mut v = Vec::new();
                for (&f, &(pick, kind, glued)) in chosen.iter().zip(&values) {
                    let (flag, pool) = fl[f];
                    let pool = if kind == 0 {
                        flags("simulate")[pick.index(7)].1
                    } else {
                        pool
                    };
                    let value = if kind < 7 {
                        pool[pick.index(pool.len().min(2))]
                    } else {
                        pool[pick.index(pool.len())]
                    };
                    if flag == "--help" || flag == "--quiet" {
                        v.push(flag.to_string());
                    } else if glued {
                        v.push(format!("{flag}={value}"));
                    } else {
                        v.push(flag.to_string());
                        v.push(value.to_string());
                    }
                }
                v
            });
        (
            prop::option::weighted(0.7, prop::sample::select(CONFIGS)),
            pairs,
            prop::option::weighted(0.15, junk()),
            any::<prop::sample::Index>(),
        )
            .prop_map(move |(config, pairs, junk, at)| {
                let mut v = vec![cmd.to_string()];
                if cmd == "export" {
                    v.push("urdf".into());
                }
                if let Some(c) = config {
                    v.push(c.to_string());
                }
                v.extend(pairs);
                if let Some(j) = junk {
                    let i = 1 + at.index(v.len());
                    v.insert(i.min(v.len()), j);
                }
                v
            })
    })
}

/// The value after `flag` (as `flag V` or `flag=V`), if any.
pub(crate) fn value_of<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
    args.iter().enumerate().find_map(|(i, a)| {
        if a == flag {
            args.get(i + 1).map(String::as_str)
        } else {
            a.strip_prefix(flag).and_then(|r| r.strip_prefix('='))
        }
    })
}

/// Whether running `args` is cheap: few control ticks, or so many that the
/// sample cap rejects them at once.
pub(crate) fn cheap(args: &[String]) -> bool {
    let (rate, per) = match args[0].as_str() {
        "simulate" | "report" => (1000.0, 1.0),
        "sweep" => (
            100.0,
            3f64.powi(args.iter().filter(|a| a.starts_with("--set")).count() as i32),
        ),
        // An optimisation is cheap only with a few evaluations (each one
        // cycle at 1 kHz, two choice combinations at most here).
        "optimize" => {
            return value_of(args, "--evaluations")
                .and_then(|v| v.parse::<f64>().ok())
                .is_none_or(|n| n <= 3.0)
                && value_of(args, "--evaluations").is_some()
                || value_of(args, "--objective").is_none()
                || !args.iter().any(|a| a.starts_with("--vary"));
        }
        _ => return true,
    };
    let rate: f64 = value_of(args, "--rate")
        .and_then(|v| v.parse().ok())
        .unwrap_or(rate);
    let cycles: f64 = value_of(args, "--cycles")
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    let ticks = rate * cycles * 6.0;
    !(ticks.is_finite() && ticks * per > 7000.0 && (args[0] == "sweep" || ticks <= 1e7))
}

/// Every flag of every command with every value of its list, one flag at a
/// time beside the flags it needs (deterministic, so that a value that
/// breaks one flag cannot hide behind the odds of the proptest below).
#[test]
pub(crate) fn every_flag_with_every_value_of_its_kind_fails_cleanly() {
    scratch();
    let mut ran = 0;
    for cmd in [
        "fk", "ik", "check", "simulate", "report", "export", "sweep", "optimize",
    ] {
        for &(flag, values) in flags(cmd) {
            for value in values {
                let mut args: Vec<String> = vec![cmd.into()];
                if cmd == "export" {
                    args.push("urdf".into());
                }
                args.push("good.toml".into());
                let companion = match (cmd, flag) {
                    ("fk", "--leg") => Some(("--joints", "30,-60")),
                    ("fk", "--joints") | ("ik", "--foot") => Some(("--leg", "1")),
                    ("ik", "--leg") => Some(("--foot", "0.09,0.05")),
                    ("ik", _) => Some(("--leg", "2")),
                    ("sweep", "--set") => None,
                    ("optimize", _) => None,
                    ("sweep", _) => Some(("--set", "trunk.mass=0.1,0.2")),
                    ("simulate" | "report", "--rate") => None,
                    ("simulate" | "report", _) => Some(("--rate", "10")),
                    _ => None,
                };
                if let Some((f, v)) = companion {
                    args.extend([f.to_string(), v.to_string()]);
                    if cmd == "ik" && f == "--leg" && flag != "--foot" {
                        args.extend(["--foot".to_string(), "0.09,0.05".to_string()]);
                    }
                }
                if flag == "--quiet" {
                    args.push(flag.to_string());
                } else {
                    args.extend([flag.to_string(), value.to_string()]);
                }
                if cmd == "optimize" {
                    for (f, v) in [
                        ("--objective", "peak-torque"),
                        ("--vary", "gait.stroke=0.02:0.04"),
                        ("--evaluations", "2"),
                    ] {
                        if f != flag {
                            args.extend([f.to_string(), v.to_string()]);
                        }
                    }
                }
                if cheap(&args) {
                    run(&args).unwrap_or_else(|e| panic!("{args:?}: {e}")).ok();
                    ran += 1;
                }
            }
        }
    }
    assert!(ran > 150, "{ran} runs");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any argument vector: parsing never panics; a cheap one is also run,
    /// and a `--format json` answer parses as JSON with its schema.
    #[test]
    fn any_argument_vector_parses_or_fails_cleanly(args in argv()) {
        scratch();
        let argv0 = std::iter::once("tripod".to_string()).chain(args.iter().cloned());
        let _ = <Cli as clap::Parser>::try_parse_from(argv0);
        if !cheap(&args) {
            return Ok(());
        }
        if let Ok(out) = run(&args)? {
            let asks_help = args.iter().any(|a| ["--help", "-h", "--version", "-V", "help"].contains(&a.as_str()));
            if value_of(&args, "--format") == Some("json") && !asks_help {
                let v: serde_json::Value = serde_json::from_str(&out)
                    .map_err(|e| TestCaseError::fail(format!("{args:?}: not JSON: {e}\n{out}")))?;
                let schema = v["schema"].as_str().unwrap_or_default();
                prop_assert!(schema.starts_with("tripod.") && schema.ends_with(".v1"), "{schema}");
            }
        }
    }

    /// Arbitrary bytes as a config: every command fails with exit 3 (or, for
    /// the rare bytes that make a valid config, succeeds).
    #[test]
    fn arbitrary_bytes_as_a_config_fail_with_exit_3(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let path = scratch().join("fuzz-bytes.toml");
        std::fs::write(&path, &bytes).unwrap();
        let _ = tripod_config::load(&path);
        let p = path.display().to_string();
        for cmd in [
            &["check"][..], &["fk"], &["ik"], &["simulate", "--rate", "1"], &["report", "--rate", "1"],
            &["export", "urdf"], &["sweep", "--set", "trunk.mass=1,2", "--rate", "1"],
            &["optimize", "--objective", "peak-torque", "--vary", "gait.stroke=0.02:0.04", "--evaluations", "1", "--quiet"],
        ] {
            let mut args = strings(cmd);
            args.insert(1 + usize::from(cmd[0] == "export"), p.clone());
            if let Err(e) = run(&args)? {
                prop_assert_eq!(e.exit_code(), 3, "{:?}: {}", cmd, e);
            }
        }
    }

    /// Text that looks like TOML: the parser never panics.
    #[test]
    fn toml_like_text_never_panics_the_loader(text in "([a-z_]{1,8}(\\.[a-z_]{1,6})? = ([0-9.e+-]{1,8}|\"[a-z]{0,4}\"|\\[[0-9., -]{0,12}\\]|nan|inf|-inf)\n|\\[\\[?[a-z0-9]{1,8}\\]\\]?\n){0,12}") {
        let _ = tripod_config::parse("fuzz.toml", &text);
        let _ = tripod_config::parse("fuzz.toml", &format!("{}\n{text}", tripod_config::PAPER_ROBOT_TOML));
    }
}
