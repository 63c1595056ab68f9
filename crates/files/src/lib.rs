//! Everything tripod writes goes through here: one atomic writer for
//! single files ([`write_output`], [`AtomicFile`]), the run folder as one
//! unit ([`RunFolder`]), SIGINT/SIGTERM handling ([`install_signal_handlers`]),
//! and the answer on stdout ([`emit`], [`json`]). Text that reaches a
//! terminal is escaped by `tripod_config::fmt::terminal`, not here. The
//! guarantees are in docs/cli.md, "Files and folders".
//!
//! A crate of its own (it knows nothing of the robot) so that the `tripod`
//! command and the Python package to come write the same way; its
//! dependencies: `signal-hook` (SIGINT and SIGTERM as an iterator on a
//! thread, telling which signal came), `rustix` (`access(2)`: an output
//! folder is writable, checked before a long run without creating a file),
//! `serde_json` (the answers' JSON).
//!
//! # Single files
//! A path the user gives (`-o`, `--out`, `tripod init FILE`) is looked at
//! once ([`Target::of`]):
//! - `-` is standard output;
//! - a FIFO, a device node (`/dev/null`), a socket, or a link into
//!   `/proc` or `/dev/fd` (`/dev/stdout`) is opened and written through,
//!   never replaced;
//! - a symbolic link is written through to its target (atomically, beside
//!   the target, which is created if it does not exist yet): the link stays
//!   a link; a link to a folder is refused;
//! - anything else (a regular file, or nothing yet) is replaced atomically:
//!   the bytes go to a temporary `.NAME.tmp-PID-N` in the same folder,
//!   created only when there is something to write, synced, then renamed
//!   over the target; every failure removes the temporary, and the error
//!   names the path the user gave.
//!
//! # Run folders
//! [`RunFolder`] makes a folder of files (`tripod simulate --out DIR`, the
//! pictures of `tripod plot DIR`) one unit: the run's files are built in a
//! staging folder `DIR/.tripod-staging-PID`, then installed by renames (the
//! staging folder is inside DIR, not beside it, so that the renames never
//! cross a file system or need write access to DIR's parent: `--out /tmp`
//! and a mount point work). While a run writes DIR it holds an advisory lock
//! (`flock`) on DIR itself: a second writer fails at once (exit 5); the
//! kernel drops the lock when the process ends, however it ends, so no stale
//! lock outlives a killed run. Files in DIR that are not the run's (a
//! `sweep.csv`, the user's notes, subfolders) are never touched.
//!
//! The install is journalled: the staging folder is renamed to
//! `DIR/.tripod-commit` (one atomic step) with the list of earlier run
//! files to remove, then its files are renamed into DIR. A process killed
//! (SIGKILL) before that step leaves DIR as it was and a staging folder; one
//! killed during the renames (milliseconds) leaves the commit folder. The
//! next run into DIR (under the lock) finishes such a commit and removes
//! staging folders and temporaries of run files left by killed runs, before
//! it starts.
//!
//! # Signals
//! [`install_signal_handlers`] (called by the binary, not by the library's
//! `tripod::run`) turns SIGINT and SIGTERM into a flag that every write
//! through this module checks: the command stops at its next write, its
//! temporaries and staging folder are removed as the error unwinds, and the
//! process exits with 130 (SIGINT) or 143 (SIGTERM). A command that writes
//! nothing exits at once; one busy elsewhere (drawing pictures) is given 2 s
//! before its registered temporaries are removed for it. A second signal
//! exits at once after the same cleanup.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicI32, AtomicUsize, Ordering};

/// What can go wrong writing an output.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An output could not be written.
    #[error("{}: cannot write: {cause}", path.display())]
    Output {
        /// The file or folder, as the user gave it.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// Another tripod holds the lock of this run folder.
    #[error("{}: another tripod command is writing this folder (its lock is held); try again when it has finished", path.display())]
    Busy {
        /// The run folder.
        path: PathBuf,
    },
    /// A signal stopped the command; what it had started is removed.
    #[error("interrupted by signal {signal}: stopped; nothing of this run was kept")]
    Interrupted {
        /// The signal's number (2: SIGINT, 15: SIGTERM).
        signal: i32,
    },
}

/// An [`Error::Output`] for `path` (an [`Error::Interrupted`] once a signal
/// has arrived: the write failed because the command is stopping).
pub fn output_error(path: &Path, cause: std::io::Error) -> Error {
    out_err(path, cause)
}

mod folder;
mod signals;
mod single;
mod stdout;

pub use folder::*;
pub use signals::*;
pub use single::*;
pub use stdout::*;

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("tripod-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_commit_cut_short_by_sigkill_is_finished_by_the_next_open() {
        let d = tmp("rollforward");
        std::fs::create_dir_all(d.join(COMMIT_NAME)).unwrap();
        std::fs::write(d.join("a.csv"), "old").unwrap();
        std::fs::write(d.join("b.png"), "old picture").unwrap();
        std::fs::write(d.join("notes.txt"), "mine").unwrap();
        // Killed after the commit folder was made, before its renames.
        std::fs::write(d.join(COMMIT_NAME).join("a.csv"), "new").unwrap();
        std::fs::write(
            d.join(COMMIT_NAME).join(REMOVE_LIST),
            "b.png\n../notes.txt\n",
        )
        .unwrap();
        // And a staging folder of another killed run.
        std::fs::create_dir_all(d.join(staging_name(1)).join("x")).unwrap();
        let f = RunFolder::open(&d, &["a.csv", "b.png"]).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("a.csv")).unwrap(), "new");
        assert!(!d.join("b.png").exists());
        assert_eq!(
            std::fs::read_to_string(d.join("notes.txt")).unwrap(),
            "mine"
        );
        assert!(!d.join(COMMIT_NAME).exists() && !d.join(staging_name(1)).exists());
        // A commit installs what was staged and removes the rest of the run's.
        std::fs::write(f.staging().join("b.png"), "newer picture").unwrap();
        let done = f.commit().unwrap();
        assert_eq!(done.files, vec![d.join("b.png")]);
        assert_eq!(done.removed, vec!["a.csv".to_string()]);
        let mut left: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, vec!["b.png", "notes.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_held_folder_is_busy_and_a_dropped_run_changes_nothing() {
        let d = tmp("busy");
        let first = RunFolder::open(&d, &["a"]).unwrap();
        std::fs::write(first.staging().join("a"), "x").unwrap();
        assert!(matches!(
            RunFolder::open(&d, &["a"]),
            Err(Error::Busy { .. })
        ));
        drop(first);
        // Created by the run, empty again: removed.
        assert!(!d.exists());
        let second = RunFolder::open(&d, &["a"]).unwrap();
        assert!(second.staging().exists());
        drop(second);
    }

    #[test]
    fn write_new_never_replaces_and_errors_name_the_path_given() {
        let d = tmp("new");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("f.toml");
        write_new(&p, b"one").unwrap();
        let e = write_new(&p, b"two").unwrap_err();
        assert!(
            e.to_string()
                .starts_with(&format!("{}: cannot write: exists", p.display())),
            "{e}"
        );
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        let mut sink = Vec::new();
        write_output(Path::new("-"), b"to stdout", &mut sink).unwrap();
        assert_eq!(sink, b"to stdout");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn targets_are_classified_without_touching_them() {
        assert_eq!(Target::of(Path::new("-")).unwrap(), Target::Stdout);
        assert_eq!(
            Target::of(Path::new("/dev/null")).unwrap(),
            Target::Through("/dev/null".into())
        );
        assert!(Target::of(Path::new("/")).is_err());
        assert_eq!(
            Target::of(Path::new("/nonexistent/x")).unwrap(),
            Target::Replace("/nonexistent/x".into())
        );
    }
}
