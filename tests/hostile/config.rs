//! Arbitrary edits of the paper's config keys, the embedded config, the
//! documented ranges and configs that never end.

use crate::*;

/// Every key of the paper's config (and a few absent or unknown ones), as
/// paths of table keys and 0-based array indices.
pub(crate) fn keys() -> Vec<Vec<Seg>> {
    let mut out = Vec::new();
    fn walk(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
        out.push(path.clone());
        match v {
            Value::Table(t) => {
                for (k, v) in t {
                    path.push(Seg::Key(k.clone()));
                    walk(v, path, out);
                    path.pop();
                }
            }
            Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    path.push(Seg::Index(i));
                    walk(v, path, out);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    let doc: Value = Value::Table(tripod_config::PAPER_ROBOT_TOML.parse().unwrap());
    walk(&doc, &mut Vec::new(), &mut out);
    out.retain(|p| !p.is_empty());
    for extra in [
        ["trunk", "inertia"],
        ["link1", "com"],
        ["link2", "inertia"],
        ["trunk", "bogus"],
    ] {
        out.push(extra.iter().map(|k| Seg::Key(k.to_string())).collect());
    }
    out
}

#[derive(Debug, Clone)]
pub(crate) enum Seg {
    Key(String),
    Index(usize),
}

/// A change to one key.
#[derive(Debug, Clone)]
pub(crate) enum Edit {
    /// Multiply the number there (every number of an array) by this.
    Scale(f64),
    /// Put this value there (or add the key).
    Put(Value),
}

pub(crate) fn scale(v: &Value, k: f64) -> Value {
    match v {
        Value::Float(x) => Value::Float(x * k),
        Value::Integer(i) => Value::Float(*i as f64 * k),
        Value::Array(a) => Value::Array(a.iter().map(|x| scale(x, k)).collect()),
        v => v.clone(),
    }
}

pub(crate) fn get<'a>(doc: &'a Value, path: &[Seg]) -> Option<&'a Value> {
    path.iter().try_fold(doc, |cur, s| match (s, cur) {
        (Seg::Key(k), Value::Table(t)) => t.get(k),
        (Seg::Index(i), Value::Array(a)) => a.get(*i),
        _ => None,
    })
}

pub(crate) fn set(doc: &mut Value, path: &[Seg], x: Value) {
    let Some((last, init)) = path.split_last() else {
        return;
    };
    let mut cur = doc;
    for s in init {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Table(t)) => match t.get_mut(k) {
                Some(v) => v,
                None => return,
            },
            (Seg::Index(i), Value::Array(a)) => match a.get_mut(*i) {
                Some(v) => v,
                None => return,
            },
            _ => return,
        };
    }
    match (last, cur) {
        (Seg::Key(k), Value::Table(t)) => {
            t.insert(k.clone(), x);
        }
        (Seg::Index(i), Value::Array(a)) if *i < a.len() => a[*i] = x,
        _ => {}
    }
}

pub(crate) fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(
            &[
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                1e308,
                -1e308,
                1e-308,
                5e-324,
                1e-300,
                1e300,
                f64::MAX,
                f64::MIN_POSITIVE,
                -1.0,
                1.0,
                1e9,
                1e-9,
            ][..]
        ),
        any::<f64>(),
        -1.0f64..1.0,
        0.0f64..0.2,
    ]
}

pub(crate) fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        4 => float().prop_map(Value::Float),
        1 => any::<i64>().prop_map(Value::Integer),
        1 => (-5i64..5).prop_map(Value::Integer),
        1 => prop::sample::select(&["paper", "fixed-feet", "auto", "positive", "negative", "none", "", "x"][..])
            .prop_map(|s| Value::String(s.to_string())),
        1 => any::<bool>().prop_map(Value::Boolean),
        2 => prop::collection::vec(float().prop_map(Value::Float), 0..5).prop_map(Value::Array),
        1 => prop::collection::vec((-4i64..5).prop_map(Value::Integer), 0..5).prop_map(Value::Array),
        1 => Just(Value::Table(Default::default())),
    ]
}

pub(crate) fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        3 => prop::sample::select(&[0.9, 1.1, 0.5, 2.0, -1.0, 0.0, 1e-3, 1e3, 1e-300, 1e300, f64::NAN, f64::INFINITY][..])
            .prop_map(Edit::Scale),
        2 => (0.5f64..1.5).prop_map(Edit::Scale),
        3 => value().prop_map(Edit::Put),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The paper's config with one to three values replaced by arbitrary TOML
    /// values (NaN, infinities, huge and tiny numbers, wrong types): the
    /// loader never panics; a config it accepts goes through check, fk, ik,
    /// a short report and the URDF export without a panic, and its URDF
    /// parses.
    #[test]
    fn arbitrary_values_in_the_config_never_panic(
        edits in prop::collection::vec((prop::sample::select(keys()), edit()), 1..4)
    ) {
        scratch();
        let mut doc = Value::Table(tripod_config::PAPER_ROBOT_TOML.parse().unwrap());
        for (path, e) in &edits {
            let v = match e {
                Edit::Put(v) => v.clone(),
                Edit::Scale(k) => match get(&doc, path) {
                    Some(old) => scale(old, *k),
                    None => Value::Float(*k),
                },
            };
            set(&mut doc, path, v);
        }
        let Ok(text) = toml::to_string(&doc) else { return Ok(()) };
        let Ok(cfg) = tripod_config::parse("fuzz.toml", &text) else { return Ok(()) };
        let path = scratch().join("fuzz-values.toml");
        std::fs::write(&path, &text).unwrap();
        let p = path.display().to_string();
        let cheap = cfg.gait.cycle_time <= 60.0;
        for args in [
            vec!["fk", &p],
            vec!["fk", &p, "--leg", "3", "--joints=10,20"],
            vec!["ik", &p, "--format", "json"],
            vec!["ik", &p, "--leg", "2", "--foot=-0.05,0.05"],
        ] {
            let _ = run(&strings(&args))?;
        }
        if cheap {
            for args in [
            vec!["check", &p, "--format", "json"],
            vec!["report", &p, "--rate", "10", "--format", "json"],
            vec!["simulate", &p, "--rate", "5", "--out", "fuzz-out"],
            vec!["sweep", &p, "--set", "gait.stroke=0.02,0.03", "--rate", "5", "-o", "fuzz-out/sweep.csv"],
        ] {
                let _ = run(&strings(&args))?;
            }
        }
        let urdf = tripod_export::urdf(&cfg, &tripod_export::UrdfOptions::default()).expect("default options");
        let r = urdf_rs::read_from_string(&urdf).map_err(|e| TestCaseError::fail(format!("{e}\n{urdf}")))?;
        let mut numbers: Vec<f64> = Vec::new();
        for l in &r.links {
            let i = &l.inertial;
            numbers.extend([i.mass.value, i.inertia.ixx, i.inertia.iyy, i.inertia.izz]);
            numbers.extend(i.origin.xyz.iter());
        }
        for j in &r.joints {
            numbers.extend(j.origin.xyz.iter().chain(j.origin.rpy.iter()));
            numbers.extend([j.limit.lower, j.limit.upper, j.limit.effort, j.limit.velocity]);
        }
        prop_assert!(numbers.iter().all(|x| x.is_finite()), "{urdf}");
    }
}

/// The embedded config (inside the `tripod-config` package, so that it is
/// published with it) and the user-facing `configs/hazra-hui.toml` are one
/// file in two places: byte-identical.
#[test]
pub(crate) fn the_embedded_config_is_the_user_facing_file() {
    assert!(
        include_str!("../../configs/hazra-hui.toml") == tripod_config::PAPER_ROBOT_TOML,
        "configs/hazra-hui.toml and crates/config/hazra-hui.toml differ: copy one over the other"
    );
}

/// docs/cli.md states every range the config checks, as the message does.
#[test]
pub(crate) fn the_docs_state_every_range_the_config_checks() {
    let docs = include_str!("../../docs/cli.md");
    for (keys, b) in tripod_config::bounds::ALL
        .iter()
        .chain(tripod_config::bounds::GAIT_OPTIONAL)
    {
        assert!(
            docs.contains(&format!("| {} |", b.describe()))
                || docs.contains(&format!("| {}, ", b.describe()))
                || docs.contains(&format!("| {} (", b.describe())),
            "docs/cli.md does not state {keys}: {}",
            b.describe()
        );
    }
}

/// A config that never ends (`/dev/zero`) or is over the size cap is exit 3,
/// at once.
#[cfg(unix)]
#[test]
pub(crate) fn an_endless_config_is_refused_with_exit_3() {
    scratch();
    for cmd in ["check", "report", "sweep"] {
        let mut args = vec![cmd.to_string(), "/dev/zero".to_string()];
        if cmd == "sweep" {
            args.extend(["--set".into(), "trunk.mass=0.1,0.2".into()]);
        }
        let e = run(&args).unwrap().unwrap_err();
        assert_eq!(e.exit_code(), 3, "{e}");
        assert!(e.message().contains("larger than 1048576 bytes"), "{e}");
    }
}

/// The `[path]` keys of `configs/hazra-hui-arc90.toml` (shortened to one
/// cycle's length) and the other path keys, each given arbitrary TOML
/// values: the loader never panics, and a config it accepts goes through
/// `check` and a coarse `simulate` under the error contract.
pub(crate) fn path_keys() -> Vec<Vec<Seg>> {
    [
        "kind",
        "direction",
        "length",
        "radius",
        "sweep_deg",
        "turn",
        "points",
        "blend_radius",
        "heading",
        "heading_along",
        "heading_points",
        "footholds",
        "foothold_radius",
        "bogus",
    ]
    .iter()
    .map(|k| vec![Seg::Key("path".into()), Seg::Key(k.to_string())])
    .collect()
}

/// The config `base` with `edits` put at their keys, as TOML text (none
/// where it does not serialise).
fn edited(base: &str, edits: &[(Vec<Seg>, Value)]) -> Option<String> {
    scratch();
    let mut doc = Value::Table(base.parse().unwrap());
    for (path, v) in edits {
        set(&mut doc, path, v.clone());
    }
    toml::to_string(&doc).ok()
}

/// Writes `text` to `NAME.toml` in the scratch folder and runs `check` and
/// a coarse `simulate` into `NAME-out` on it, under the error contract.
fn check_and_simulate(name: &str, text: &str) -> Result<(), TestCaseError> {
    let path = scratch().join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    let out = format!("{name}-out");
    for args in [
        vec!["check", &p, "--format", "json"],
        vec!["simulate", &p, "--rate", "5", "--out", &out],
    ] {
        let _ = run(&strings(&args))?;
    }
    Ok(())
}

fn path_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        3 => value(),
        2 => prop::sample::select(&["line", "arc", "polyline", "spline", "spot", "left", "right", "tangent", "fixed", "schedule", "arc", "time", "given", "auto"][..])
            .prop_map(|s| Value::String(s.to_string())),
        2 => prop::collection::vec(
            prop::collection::vec(float().prop_map(Value::Float), 0..4).prop_map(Value::Array),
            0..4,
        )
        .prop_map(Value::Array),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn arbitrary_path_values_never_panic(
        edits in prop::collection::vec((prop::sample::select(path_keys()), path_value()), 1..4)
    ) {
        let base = include_str!("../../configs/hazra-hui-arc90.toml").replace("sweep_deg = 90.0", "sweep_deg = 9.0");
        let Some(text) = edited(&base, &edits) else { return Ok(()) };
        let Ok(cfg) = tripod_config::parse("fuzz.toml", &text) else { return Ok(()) };
        // Keep the runs cheap: a path that holds few cycles.
        if tripod_gait::Gait::planned_cycles(&cfg.gait) > 2 {
            return Ok(());
        }
        check_and_simulate("fuzz-path", &text)?;
    }
}

/// The stability keys of `configs/hazra-hui-cups.toml` (`[surface]` and
/// each leg's `[legs.contact]`, and keys a model does not take or nobody
/// does), for the proptest below.
pub(crate) fn contact_keys() -> Vec<Vec<Seg>> {
    let mut out = Vec::new();
    for k in ["gravity", "safety_factor", "objective", "inclination"] {
        out.push(vec![Seg::Key("surface".into()), Seg::Key(k.into())]);
    }
    for i in 0..3 {
        for k in [
            "model",
            "radius",
            "holding_force",
            "vacuum",
            "mu",
            "moment_capacity",
            "twist_capacity",
            "bogus",
        ] {
            out.push(vec![
                Seg::Key("legs".into()),
                Seg::Index(i),
                Seg::Key("contact".into()),
                Seg::Key(k.into()),
            ]);
        }
    }
    out
}

fn contact_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        2 => value(),
        2 => prop::sample::select(&["point", "suction-cup", "pad", "magnet", "min-norm", "min-torque", "max-margin", ""][..])
            .prop_map(|s| Value::String(s.to_string())),
        // Small and tiny positive numbers: the arms, frictions and vacuums
        // that sit at the edges of the ranges.
        6 => prop::sample::select(&[1e-12, 1e-9, 2e-7, 1e-4, 0.005, 0.01, 0.5, 1.0, 3.0, 20.0, 6e4][..])
            .prop_map(Value::Float),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Arbitrary values at the contact and surface keys: the loader never
    /// panics, an accepted config goes through `check` and a coarse
    /// `simulate` under the error contract (a fall is exit 4, with one
    /// line), and a refused one names the file.
    #[test]
    fn arbitrary_contact_values_never_panic(
        edits in prop::collection::vec((prop::sample::select(contact_keys()), contact_value()), 1..3)
    ) {
        let base = include_str!("../../configs/hazra-hui-cups.toml");
        let Some(text) = edited(base, &edits) else { return Ok(()) };
        if let Err(e) = tripod_config::parse("fuzz-contact.toml", &text) {
            prop_assert!(e.to_string().starts_with("fuzz-contact.toml"), "{e}");
            return Ok(());
        }
        check_and_simulate("fuzz-contact", &text)?;
    }
}

/// `gait.transfer_time` (docs/gait.md "Load transfer"): out of range, NaN,
/// not below `cycle_time / 3`, a string or misspelt is exit 3 naming the
/// file and the key; a transfer up to just below the stage time is a
/// config that `check` and `simulate` either run or refuse with exit 4.
#[test]
pub(crate) fn bad_transfer_times_are_exit_3_naming_the_key() {
    let d = scratch();
    let with = |line: &str| {
        tripod_config::PAPER_ROBOT_TOML.replacen(
            "mode = \"fixed-feet\"\n",
            &format!("mode = \"fixed-feet\"\n{line}\n"),
            1,
        )
    };
    for (k, (line, want)) in [
        (
            "transfer_time = -1",
            "gait.transfer_time = -1 is out of range",
        ),
        (
            "transfer_time = nan",
            "gait.transfer_time = NaN is out of range",
        ),
        ("transfer_time = 2.0", "gait.cycle_time / 3 = 2 s"),
        ("transfer_time = 1e300", "(allowed: 0 to 100000 s)"),
        ("transfer_time = \"0.2\"", "transfer_time"),
        ("transfer_tim = 0.2", "unknown field `transfer_tim`"),
    ]
    .into_iter()
    .enumerate()
    {
        let path = d.join(format!("transfer-{k}.toml"));
        std::fs::write(&path, with(line)).unwrap();
        let p = path.display().to_string();
        for cmd in ["check", "simulate"] {
            let args: Vec<String> = vec![cmd.into(), p.clone(), "--rate".into(), "5".into()];
            let args = if cmd == "check" {
                args[..2].to_vec()
            } else {
                args
            };
            let e = run(&args).unwrap().unwrap_err();
            assert_eq!(e.exit_code(), 3, "{line}: {e}");
            assert!(e.message().contains(want), "{line}: {e}");
            assert!(
                e.message().contains(&format!("transfer-{k}.toml")),
                "{line}: {e}"
            );
        }
    }
    for (k, line) in ["transfer_time = 0.2", "transfer_time = 1.999"]
        .iter()
        .enumerate()
    {
        let path = d.join(format!("transfer-ok-{k}.toml"));
        std::fs::write(&path, with(line)).unwrap();
        let p = path.display().to_string();
        for args in [
            vec!["check".to_string(), p.clone()],
            vec![
                "simulate".into(),
                p.clone(),
                "--rate".into(),
                "20".into(),
                "--no-plots".into(),
                "--out".into(),
                format!("transfer-out-{k}"),
            ],
        ] {
            match run(&args).unwrap() {
                Ok(_) => {}
                Err(e) => assert_eq!(e.exit_code(), 4, "{line}: {e}"),
            }
        }
    }
    // The transfer of 0.2 s is feasible.
    let ok = d.join("transfer-ok-0.toml").display().to_string();
    assert!(run(&["check".to_string(), ok]).unwrap().is_ok());
}

/// An `[optimize] vary` entry the config does not take (an unknown key, an
/// element past the array's end, a choice the key does not allow, a word
/// for a number, a key varied twice) is exit 3 naming the file, the line
/// and `optimize.vary[i]` (1-based), not `--vary`; the same entry given as
/// `--vary` stays a usage error (exit 2) naming the flag.
#[test]
pub(crate) fn a_bad_optimize_vary_entry_names_the_file_line_and_entry() {
    let d = scratch();
    for (k, (entry, want)) in [
        ("nosuch=0:1", "unknown field `nosuch`"),
        ("legs[7].foot[1]=0:1", "`legs[7]` does not exist"),
        ("gait.mode=paper,bogus", "unknown variant `bogus`"),
        ("trunk.side=a,b", "is a number, not a string"),
        ("gait.stroke=0.01:0.02", "`gait.stroke` is varied twice"),
    ]
    .into_iter()
    .enumerate()
    {
        let text = format!(
            "{}\n[optimize]\nobjective = \"peak-torque\"\nvary = [\n  \"gait.stroke=0.02:0.03\",\n  \"{entry}\",\n]\n",
            tripod_config::PAPER_ROBOT_TOML
        );
        // The entry's line: the config, a blank line, the section, the
        // objective, `vary = [`, the first entry, then this one.
        let line = tripod_config::PAPER_ROBOT_TOML.lines().count() + 6;
        let name = format!("vary-{k}.toml");
        std::fs::write(d.join(&name), &text).unwrap();
        let args = |extra: &[&str]| -> Vec<String> {
            ["optimize", name.as_str(), "-o", "vary-out"]
                .iter()
                .chain(extra)
                .map(|s| s.to_string())
                .collect()
        };
        let e = run(&args(&[])).unwrap().unwrap_err();
        assert_eq!(e.exit_code(), 3, "{entry}: {e}");
        let m = e.message();
        assert!(
            m.contains(&format!("{name}:{line}:")) && m.contains("optimize.vary[2]: "),
            "{entry}: {m}"
        );
        assert!(m.contains(want) && !m.contains("--vary"), "{entry}: {m}");
        // From the command line: the flag, exit 2 (twice: both flags).
        let flags: Vec<&str> = if entry.starts_with("gait.stroke") {
            vec!["--vary", "gait.stroke=0.02:0.03", "--vary", entry]
        } else {
            vec!["--vary", entry]
        };
        let e = run(&args(&flags)).unwrap().unwrap_err();
        assert_eq!(e.exit_code(), 2, "{entry}: {e}");
        let m = e.message();
        assert!(m.contains("--vary") && m.contains(want), "{entry}: {m}");
        assert!(!m.contains("optimize.vary"), "{entry}: {m}");
    }
    // The whole list: too many combinations of choices (9 x 8 = 72) names
    // `optimize.vary` at its first entry; a box with no feasible design
    // says whose bounds.
    let first = tripod_config::PAPER_ROBOT_TOML.lines().count() + 5;
    for (entries, code, want) in [
        (
            "\"gait.stroke=0.01,0.02,0.03,0.04,0.05,0.06,0.07,0.08,0.09\", \"link2.length=0.05,0.051,0.052,0.053,0.054,0.055,0.056,0.057\"",
            3,
            format!(":{first}:"),
        ),
        (
            "\"gait.stroke=0.3:0.4\"",
            4,
            "within the bounds of optimize.vary: ".into(),
        ),
    ] {
        let text = format!(
            "{}\n[optimize]\nobjective = \"peak-torque\"\nevaluations = 2\nvary = [{entries}]\n",
            tripod_config::PAPER_ROBOT_TOML
        );
        std::fs::write(d.join("vary-all.toml"), &text).unwrap();
        let args = strings(&["optimize", "vary-all.toml", "-o", "vary-out"]);
        let e = run(&args).unwrap().unwrap_err();
        assert_eq!(e.exit_code(), code, "{entries}: {e}");
        let m = e.message();
        assert!(m.contains(&want) && !m.contains("--vary"), "{entries}: {m}");
        if code == 3 {
            assert!(
                m.contains("optimize.vary: the choices make 72 combinations"),
                "{m}"
            );
        }
    }
}
