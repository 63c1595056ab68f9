//! The guarantees of docs/cli.md, "Files and folders": a run folder holds
//! one run's files or the earlier run's, never a mix (failure, SIGINT,
//! SIGTERM, SIGKILL, concurrent runs); special outputs are written through,
//! never replaced; a closed stdout is exit 5; messages escape what they echo.

use super::*;
use std::collections::BTreeMap;
use std::process::{Child, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Every file of `dir` (not the hidden ones) with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if e.file_type().unwrap().is_file() {
            m.insert(name, std::fs::read(e.path()).unwrap());
        }
    }
    m
}

fn spawn(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_tripod"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run tripod")
}

/// Waits until the run in `dir` has a staging folder that is `ready`, and
/// returns that folder.
fn wait_for_staging(dir: &Path, ready: impl Fn(&Path) -> bool) -> PathBuf {
    let start = Instant::now();
    loop {
        if let Ok(rd) = std::fs::read_dir(dir) {
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with(".tripod-staging-") && ready(&e.path()) {
                    return e.path();
                }
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no staging folder in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Waits until the run in `dir` has started writing its CSV (a temporary
/// of some size inside the staging folder).
fn wait_for_writing(dir: &Path) -> PathBuf {
    wait_for_staging(dir, |staging| {
        let written: u64 = std::fs::read_dir(staging)
            .map(|r| {
                r.flatten()
                    .filter_map(|f| f.metadata().ok())
                    .map(|m| m.len())
                    .sum()
            })
            .unwrap_or(0);
        written > 100_000
    })
}

fn kill(child: &Child, signal: &str) {
    let st = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
}

/// A first run into `dir/R`, and what it wrote there.
fn earlier_run(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    ok(dir, &["simulate", "--rate", "50", "--out", "R"]);
    snapshot(&dir.join("R"))
}

/// Stops `child` with `signal`: it must exit with `code`, leaving `dir/R`
/// as `before` and no hidden entry in it. Returns what it said.
#[track_caller]
fn stop(
    child: Child,
    signal: &str,
    code: i32,
    dir: &Path,
    before: &BTreeMap<String, Vec<u8>>,
) -> String {
    kill(&child, signal);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(code), "{signal}: {}", stderr(&o));
    assert_eq!(
        snapshot(&dir.join("R")),
        *before,
        "{signal}: the earlier run is as it was"
    );
    let left = hidden(&dir.join("R"));
    assert!(left.is_empty(), "{signal}: temporaries left: {left:?}");
    stderr(&o)
}

#[test]
fn sigint_and_sigterm_stop_a_run_remove_what_it_started_and_exit_130_or_143() {
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let dir = tempdir(&format!("signal{signal}"));
        ok(&dir, &["simulate", "--rate", "50", "--out", "R"]);
        std::fs::write(dir.join("R/notes.txt"), "mine").unwrap();
        let before = snapshot(&dir.join("R"));
        let child = spawn(&dir, &["simulate", "--cycles", "200", "--out", "R"]);
        wait_for_writing(&dir.join("R"));
        has(
            &stop(child, signal, code, &dir, &before),
            "interrupted by SIG",
        );
    }
}

#[test]
fn a_sigkilled_run_leaves_the_folder_as_it_was_and_the_next_run_cleans_up() {
    let dir = tempdir("sigkill");
    let before = earlier_run(&dir);
    let mut child = spawn(&dir, &["simulate", "--cycles", "200", "--out", "R"]);
    let staging = wait_for_writing(&dir.join("R"));
    kill(&child, "-KILL");
    child.wait().unwrap();
    assert_eq!(snapshot(&dir.join("R")), before);
    assert!(staging.exists(), "SIGKILL leaves the staging folder");
    // An older tripod's temporary, as killed runs left them in place.
    std::fs::write(dir.join("R/.simulation.csv.tmp-1"), "x").unwrap();
    ok(
        &dir,
        &["simulate", "--rate", "20", "--out", "R", "--no-plots"],
    );
    assert_eq!(
        names(&dir.join("R")),
        vec!["run.toml", "simulation.csv"],
        "leftovers and stale pictures removed"
    );
}

#[test]
fn a_run_that_fails_half_way_leaves_the_earlier_folder_byte_identical() {
    let dir = tempdir("halfway");
    earlier_run(&dir);
    // The case: a folder where the last picture goes, so that the
    // run fails after its CSV and most pictures are made.
    std::fs::remove_file(dir.join("R/report.html")).unwrap();
    std::fs::create_dir(dir.join("R/report.html")).unwrap();
    let before = snapshot(&dir.join("R"));
    let e = stderr(&exits(&dir, 5, &["simulate", "--rate", "60", "--out", "R"]));
    has(&e, "R/report.html");
    assert!(!e.contains("staging"), "{e}");
    assert_eq!(snapshot(&dir.join("R")), before);
    assert_eq!(hidden(&dir.join("R")).len(), 0);
    // An infeasible run (exit 4) too.
    std::fs::remove_dir(dir.join("R/report.html")).unwrap();
    let before = snapshot(&dir.join("R"));
    exits(&dir, 2, &["simulate", "--out", "R", "--rate", "0"]);
    assert_eq!(snapshot(&dir.join("R")), before);
}

#[test]
fn a_second_writer_fails_at_once_while_the_first_holds_the_folder() {
    let dir = tempdir("lock");
    let child = spawn(&dir, &["simulate", "--cycles", "200", "--out", "R"]);
    wait_for_writing(&dir.join("R"));
    let started = Instant::now();
    let o = exits(&dir, 5, &["simulate", "--rate", "10", "--out", "R"]);
    has(
        &stderr(&o),
        "R: another tripod command is writing this folder",
    );
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "fails at once, does not wait"
    );
    exits(&dir, 5, &["plot", "R"]);
    kill(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(143));
}

#[test]
fn concurrent_runs_into_one_folder_never_mix() {
    let dir = tempdir("concurrent");
    // Reference runs, each in a folder named R (report.html names it).
    let args = |rate: &'static str| vec!["simulate", "--rate", rate, "--cycles", "2", "--out", "R"];
    let mut refs = Vec::new();
    for rate in ["200", "300"] {
        let d = dir.join(format!("ref{rate}"));
        std::fs::create_dir(&d).unwrap();
        ok(&d, &args(rate));
        refs.push(snapshot(&d.join("R")));
    }
    assert_ne!(refs[0]["simulation.csv"], refs[1]["simulation.csv"]);
    for trial in 0..3 {
        let d = dir.join(format!("trial{trial}"));
        std::fs::create_dir(&d).unwrap();
        let (one, two) = (spawn(&d, &args("200")), spawn(&d, &args("300")));
        let (o1, o2) = (
            one.wait_with_output().unwrap(),
            two.wait_with_output().unwrap(),
        );
        for o in [&o1, &o2] {
            let c = o.status.code();
            assert!(c == Some(0) || c == Some(5), "{}", stderr(o));
            if c == Some(5) {
                has(&stderr(o), "another tripod command");
            }
        }
        assert!(o1.status.success() || o2.status.success());
        // Every file is one run's: the folder equals one reference folder.
        let got = snapshot(&d.join("R"));
        assert!(
            got == refs[0] || got == refs[1],
            "trial {trial}: the folder mixes two runs"
        );
        assert!(hidden(&d.join("R")).is_empty());
    }
}

/// Reads the FIFO `fifo` on a thread of its own, until its writer closes it.
fn read_fifo(fifo: &Path) -> JoinHandle<Vec<u8>> {
    let fifo = fifo.to_path_buf();
    std::thread::spawn(move || std::fs::read(&fifo).unwrap())
}

#[test]
fn outputs_onto_special_files_write_through_and_links_stay_links() {
    use std::os::unix::fs::FileTypeExt as _;
    let dir = tempdir("special");
    let sweep = |out: &str| {
        ok(
            &dir,
            &argv(&["sweep", "-o", out], "--set trunk.mass=0.1,0.2 --rate 10"),
        )
    };
    let kind = |p: &Path| std::fs::symlink_metadata(p).unwrap().file_type();
    // /dev/null stays the device.
    ok(&dir, &["export", "urdf", "-o", "/dev/null"]);
    sweep("/dev/null");
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // A FIFO is written through to its reader.
    let fifo = dir.join("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = read_fifo(&fifo);
    ok(&dir, &["export", "urdf", "-o", "pipe"]);
    let got = reader.join().unwrap();
    assert!(
        String::from_utf8_lossy(&got).contains("<robot"),
        "{}",
        got.len()
    );
    assert!(kind(&fifo).is_fifo());
    // The sweep checks its output before the work without opening the FIFO
    // (which would wait for a reader), then writes its table through it.
    let reader = read_fifo(&fifo);
    sweep("pipe");
    let got = reader.join().unwrap();
    assert!(got.starts_with(b"trunk.mass,feasible"), "{}", got.len());
    // `-` and /dev/stdout are standard output.
    let o = tripod(&dir, &["export", "urdf", "-o", "-"]);
    assert!(o.status.success() && stdout(&o).contains("<robot"));
    let o = ok(&dir, &["export", "urdf", "-o", "/dev/stdout"]);
    has(&stdout(&o), "<robot");
    let o = sweep("-");
    let table = stdout(&o);
    assert!(table.starts_with("trunk.mass,feasible"), "{table}");
    assert!(
        stderr(&o).contains("sweep of trunk.mass"),
        "the summary goes to stderr"
    );
    // A symbolic link: its target is written, the link stays.
    std::os::unix::fs::symlink("real.urdf", dir.join("link.urdf")).unwrap();
    for _ in 0..2 {
        ok(&dir, &["export", "urdf", "-o", "link.urdf"]);
        assert!(kind(&dir.join("link.urdf")).is_symlink());
        has(&read(dir.join("real.urdf")), "<robot");
    }
    // A link to a folder is refused, exit 5.
    std::fs::create_dir(dir.join("folder")).unwrap();
    std::os::unix::fs::symlink("folder", dir.join("dirlink")).unwrap();
    exits(&dir, 5, &["export", "urdf", "-o", "dirlink"]);
    let all = names(&dir);
    assert!(all.iter().all(|n| !n.contains(".tmp-")), "{all:?}");
}

/// `tripod` run by `sh -c 'script'` in `dir`, with the binary as `$0`.
fn sh(dir: &Path, script: &str) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_tripod"))
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn a_closed_stdout_exits_5() {
    let dir = tempdir("closed");
    for args in [&["check"][..], &["ik"], &["export", "urdf"]] {
        // `sh -c 'tripod ... >&-'`: descriptor 1 closed, not a broken pipe.
        let o = sh(&dir, &format!("\"$0\" {} >&-", args.join(" ")));
        assert_eq!(o.status.code(), Some(5), "{args:?}: {}", stderr(&o));
        has(
            &stderr(&o),
            "<stdout>: cannot write: standard output is closed",
        );
    }
    // Redirected to /dev/null is not closed.
    let o = sh(&dir, "\"$0\" check >/dev/null");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn messages_escape_newlines_and_ansi_sequences_they_echo() {
    let dir = tempdir("escape");
    let bad = "evil\n\u{1b}[31mred.toml";
    let err = stderr(&exits(&dir, 3, &["check", bad]));
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        !err.contains('\u{1b}') && err.contains("evil\\n\\u{1b}[31mred.toml"),
        "{err}"
    );
    for args in [
        &["sweep", "--set", "a\u{1b}[2J=1", "--rate", "10"][..],
        &["frob\u{1b}[31m"],
    ] {
        let err = stderr(&exits(&dir, 2, args));
        assert!(!err.contains('\u{1b}'), "{args:?}: {err}");
    }
}

#[test]
fn write_errors_name_the_path_given_and_read_errors_keep_the_os_cause() {
    let dir = tempdir("names");
    let e = stderr(&exits(&dir, 5, &["export", "urdf", "-o", "/proc/x"]));
    has(&e, "/proc/x: cannot write");
    assert!(!e.contains(".tmp-"), "{e}");
    let e = stderr(&exits(&dir, 5, &["plot", "nowhere"]));
    has(&e, "nowhere/run.toml: cannot read the file");
    has(&e, "No such file or directory (os error 2)");
    assert!(
        !dir.join("nowhere").exists(),
        "a failed plot creates no folder"
    );
}

#[test]
fn sweep_makes_no_temporary_before_its_results_exist() {
    let dir = tempdir("sweeptmp");
    let mut child = spawn(
        &dir,
        &argv(
            &["sweep"],
            "--set link2.length=0.05:0.08:2000 --rate 100 -o s.csv",
        ),
    );
    std::thread::sleep(Duration::from_millis(1500));
    let during = names(&dir);
    kill(&child, "-INT");
    let st = child.wait().unwrap();
    assert!(during.is_empty(), "{during:?}");
    assert_eq!(st.code(), Some(130));
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
}

#[test]
fn sigint_while_the_pictures_are_drawn_keeps_the_earlier_run() {
    let dir = tempdir("sigdraw");
    let before = earlier_run(&dir);
    let child = spawn(&dir, &["simulate", "--out", "R"]);
    // The CSV is complete in the staging folder: the pictures are being drawn.
    wait_for_staging(&dir.join("R"), |staging| {
        staging.join("simulation.csv").exists()
    });
    stop(child, "-INT", 130, &dir, &before);
}
