//! Everything tripod writes goes through here: one atomic writer for
//! single files ([`write_output`], [`AtomicFile`]), the run folder as one
//! unit ([`RunFolder`]), SIGINT/SIGTERM handling ([`install_signal_handlers`]),
//! the answer on stdout ([`emit`]), and the one escaping function for text
//! that reaches a terminal ([`escape`]). The guarantees are in docs/cli.md,
//! "Files and folders".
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
//! [`tripod::run`]) turns SIGINT and SIGTERM into a flag that every write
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

// ---------------------------------------------------------------- signals

/// The signal that asked the process to stop (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Temporaries and staging folders to remove if a signal ends the process.
static CLEANUP: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// SIGINT's number (POSIX).
pub const SIGINT: i32 = 2;
/// SIGTERM's number (POSIX).
pub const SIGTERM: i32 = 15;

/// The signal received (SIGINT or SIGTERM), if any.
pub fn signalled() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// The exit code for signal `sig`: 128 + its number (130, 143).
pub fn signal_exit_code(sig: i32) -> u8 {
    u8::try_from(128 + sig).unwrap_or(255)
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

fn interrupted_io() -> std::io::Error {
    std::io::Error::other("interrupted by a signal")
}

fn cleanup_list() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    CLEANUP.lock().unwrap_or_else(|e| e.into_inner())
}

/// Runs `create` (which makes the file or folder `path`) and registers
/// `path` for removal on a signal, atomically with respect to the signal
/// handler; refuses once a signal has arrived.
fn create_registered<T>(
    path: &Path,
    create: impl FnOnce() -> std::io::Result<T>,
) -> std::io::Result<T> {
    let mut list = cleanup_list();
    if signalled().is_some() {
        return Err(interrupted_io());
    }
    let made = create()?;
    list.push(path.to_path_buf());
    Ok(made)
}

fn unregister(path: &Path) {
    cleanup_list().retain(|p| p != path);
}

fn remove_path(p: &Path) {
    for _ in 0..20 {
        let done = match std::fs::symlink_metadata(p) {
            Err(_) => true,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(p).is_ok(),
            Ok(_) => std::fs::remove_file(p).is_ok(),
        };
        if done {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// Prints why and exits with 128 + `sig`. Called once: a second caller
/// waits for the exit.
fn exit_on_signal(sig: i32) -> ! {
    static EXITING: Mutex<()> = Mutex::new(());
    let _only_one = EXITING.lock();
    let _ = writeln!(
        std::io::stderr(),
        "error: interrupted by {}: stopped; nothing of this run was kept",
        signal_name(sig)
    );
    std::process::exit(i32::from(signal_exit_code(sig)))
}

/// If a signal has arrived, exits as [`install_signal_handlers`] documents
/// (the binary calls this when a command returns); otherwise returns.
pub fn exit_if_signalled() {
    if let Some(sig) = signalled() {
        // Whatever the command left registered is removed first.
        let list = std::mem::take(&mut *cleanup_list());
        for p in &list {
            remove_path(p);
        }
        exit_on_signal(sig);
    }
}

/// Installs the SIGINT and SIGTERM handling described in the module docs.
///
/// `signal-hook` is used rather than `ctrlc`: its iterator reports which
/// signal arrived (130 vs 143), and its handler only writes to a pipe
/// (async-signal-safe); the cleanup runs on an ordinary thread.
pub fn install_signal_handlers() -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
    ])?;
    std::thread::Builder::new()
        .name("tripod-signals".into())
        .spawn(move || {
            for sig in signals.forever() {
                if SIGNAL
                    .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst)
                    .is_ok()
                {
                    // Give the command 2 s to stop at its next write and
                    // clean up after itself; then clean up for it.
                    std::thread::spawn(move || {
                        let deadline =
                            std::time::Instant::now() + std::time::Duration::from_secs(2);
                        while std::time::Instant::now() < deadline {
                            if cleanup_list().is_empty() {
                                exit_on_signal(sig);
                            }
                            std::thread::sleep(std::time::Duration::from_millis(10));
                        }
                        force_exit(sig);
                    });
                } else {
                    // A second signal: no more waiting.
                    force_exit(signalled().unwrap_or(sig));
                }
            }
        })?;
    Ok(())
}

/// Removes what is registered, holding the list so that nothing new is
/// created meanwhile, and exits.
fn force_exit(sig: i32) -> ! {
    let list = cleanup_list();
    for p in list.iter() {
        remove_path(p);
    }
    exit_on_signal(sig)
}

/// A writer that fails once a signal has arrived, so that a long write
/// (the CSV of a long run) stops at once and unwinds through its cleanup.
pub struct Guarded<W>(W);

impl<W: Write> Write for Guarded<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if signalled().is_some() {
            return Err(interrupted_io());
        }
        self.0.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush()
    }
}

// ----------------------------------------------------------- single files

fn out_err(path: &Path, cause: std::io::Error) -> Error {
    if let Some(signal) = signalled() {
        return Error::Interrupted { signal };
    }
    Error::Output {
        path: path.to_path_buf(),
        cause,
    }
}

fn other(kind: std::io::ErrorKind, what: &str) -> std::io::Error {
    std::io::Error::new(kind, what.to_string())
}

/// Where an output path leads (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `-`: standard output.
    Stdout,
    /// A FIFO, device, socket or `/proc` link: opened and written through.
    Through(PathBuf),
    /// A regular file or nothing yet: replaced atomically at this path (the
    /// path given, or a symbolic link's target).
    Replace(PathBuf),
}

/// Whether following `path`'s links passes through `/proc` or `/dev/fd`
/// (`/dev/stdout` -> `/proc/self/fd/1` -> the file the shell opened): such a
/// path is a handle on an open file, to write through, never to replace.
fn is_magic_link(path: &Path) -> bool {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        if p.starts_with("/proc") || p.starts_with("/dev/fd") {
            return true;
        }
        match std::fs::read_link(&p) {
            Ok(t) => {
                p = match p.parent() {
                    Some(dir) => dir.join(t),
                    None => t,
                }
            }
            Err(_) => return false,
        }
    }
    false
}

impl Target {
    /// Looks at `path` once and decides how to write it.
    pub fn of(path: &Path) -> Result<Target, Error> {
        use std::io::ErrorKind as K;
        if path.as_os_str() == "-" {
            return Ok(Target::Stdout);
        }
        let meta = match std::fs::symlink_metadata(path) {
            Err(e) if e.kind() == K::NotFound => return Ok(Target::Replace(path.to_path_buf())),
            Err(e) => return Err(out_err(path, e)),
            Ok(m) => m,
        };
        let ft = meta.file_type();
        if ft.is_dir() {
            return Err(out_err(path, other(K::IsADirectory, "is a folder")));
        }
        if ft.is_file() {
            return Ok(Target::Replace(path.to_path_buf()));
        }
        if !ft.is_symlink() {
            return Ok(Target::Through(path.to_path_buf()));
        }
        if is_magic_link(path) {
            return Ok(Target::Through(path.to_path_buf()));
        }
        match std::fs::metadata(path) {
            // A link to nothing yet: the file it names is created.
            Err(e) if e.kind() == K::NotFound => link_target(path)
                .map(Target::Replace)
                .ok_or_else(|| out_err(path, e)),
            Err(e) => Err(out_err(path, e)),
            Ok(m) if m.is_dir() => Err(out_err(
                path,
                other(K::IsADirectory, "is a symbolic link to a folder"),
            )),
            Ok(m) if m.is_file() => std::fs::canonicalize(path)
                .map(Target::Replace)
                .map_err(|e| out_err(path, e)),
            Ok(_) => Ok(Target::Through(path.to_path_buf())),
        }
    }
}

/// The path a chain of symbolic links ends at (which does not exist).
fn link_target(path: &Path) -> Option<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::read_link(&p) {
            Ok(t) => p = parent_of(&p).join(t),
            Err(_) => return Some(p),
        }
    }
    None
}

fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Checks, before any work, that `path` can be written: it is not a folder,
/// its folder exists (or is created now) and is writable. Creates no file.
pub fn check_output(path: &Path) -> Result<(), Error> {
    match Target::of(path)? {
        Target::Stdout => Ok(()),
        // Opening a FIFO with no reader yet would block until one comes:
        // a special file is only opened when there is something to write.
        Target::Through(_) => Ok(()),
        Target::Replace(real) => {
            let dir = parent_of(&real);
            std::fs::create_dir_all(dir).map_err(|e| out_err(path, e))?;
            rustix::fs::access(dir, rustix::fs::Access::WRITE_OK)
                .map_err(|e| out_err(path, std::io::Error::from(e)))
        }
    }
}

/// Counts temporaries so that two writers in one process never share a name.
static TMP_SEQ: AtomicUsize = AtomicUsize::new(0);

/// A file being written; [`AtomicFile::commit`] puts it in place, dropping
/// it without committing removes the temporary. Written through (no
/// temporary) when the path is a FIFO, device or `/proc` link.
pub struct AtomicFile {
    /// The path the user gave (named in errors).
    shown: PathBuf,
    /// The file replaced (the path, or a link's target).
    real: PathBuf,
    /// The temporary (`None` when written through).
    tmp: Option<PathBuf>,
    writer: Option<BufWriter<Guarded<File>>>,
}

impl AtomicFile {
    /// Starts writing `target` (creating its folder if needed). `-` is
    /// refused here (streams go to files; [`write_output`] takes `-`).
    pub fn create(target: &Path) -> Result<Self, Error> {
        match Target::of(target)? {
            Target::Stdout => Err(out_err(
                target,
                other(std::io::ErrorKind::InvalidInput, "`-` is not a file here"),
            )),
            Target::Through(p) => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&p)
                    .map_err(|e| out_err(target, e))?;
                Ok(Self {
                    shown: target.to_path_buf(),
                    real: p,
                    tmp: None,
                    writer: Some(BufWriter::new(Guarded(file))),
                })
            }
            Target::Replace(real) => {
                let dir = parent_of(&real);
                std::fs::create_dir_all(dir).map_err(|e| out_err(target, e))?;
                let name = real
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let seq = TMP_SEQ.fetch_add(1, Ordering::Relaxed);
                let tmp = dir.join(format!(".{name}.tmp-{}-{seq}", std::process::id()));
                let file = create_registered(&tmp, || {
                    std::fs::OpenOptions::new()
                        .write(true)
                        .create_new(true)
                        .open(&tmp)
                })
                .map_err(|e| out_err(target, e))?;
                // A replaced file keeps its permissions.
                if let Ok(m) = std::fs::metadata(&real) {
                    let _ = std::fs::set_permissions(&tmp, m.permissions());
                }
                Ok(Self {
                    shown: target.to_path_buf(),
                    real,
                    tmp: Some(tmp),
                    writer: Some(BufWriter::new(Guarded(file))),
                })
            }
        }
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<Guarded<File>> {
        self.writer
            .as_mut()
            .expect("writer is present until commit")
    }

    /// The error for a failed write to this file (names the path given).
    pub fn error(&self, cause: std::io::Error) -> Error {
        out_err(&self.shown, cause)
    }

    /// Flushes, syncs and renames the file into place; on any failure the
    /// temporary is removed and the target left as it was.
    pub fn commit(mut self) -> Result<(), Error> {
        let w = self.writer.take().expect("writer is present until commit");
        let done = (|| {
            let Guarded(file) = w.into_inner().map_err(|e| e.into_error())?;
            let Some(tmp) = &self.tmp else {
                return Ok(());
            };
            file.sync_all()?;
            drop(file);
            let _held = cleanup_list();
            if signalled().is_some() {
                return Err(interrupted_io());
            }
            std::fs::rename(tmp, &self.real)?;
            sync_dir(parent_of(&self.real));
            Ok(())
        })();
        if let Some(tmp) = self.tmp.take() {
            if done.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            unregister(&tmp);
        }
        done.map_err(|c| self.error(c))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            self.writer.take();
            let _ = std::fs::remove_file(&tmp);
            unregister(&tmp);
        }
    }
}

/// Syncs a folder's entries (after a rename); a file system that cannot is
/// not an error.
fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Writes `bytes` to the output `path` as the module docs say: `-` to
/// `stdout`, write-through for special files, atomic replacement otherwise.
pub fn write_output(path: &Path, bytes: &[u8], stdout: &mut dyn Write) -> Result<(), Error> {
    if Target::of(path)? == Target::Stdout {
        return emit_bytes(stdout, bytes);
    }
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|c| f.error(c))?;
    f.commit()
}

/// [`write_output`] with the process's stdout for `-` (for callers that
/// have no other writer).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_output(path, bytes, &mut std::io::stdout().lock())
}

/// Writes `bytes` to a new file `path`, refusing to replace one that exists
/// (`tripod init` without `--force`): the temporary is linked to the name,
/// which fails if the name is taken, whatever another process does meanwhile.
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    use std::io::ErrorKind as K;
    if std::fs::symlink_metadata(path).is_ok() {
        return Err(out_err(
            path,
            other(K::AlreadyExists, "exists (use --force to replace it)"),
        ));
    }
    let dir = parent_of(path);
    std::fs::create_dir_all(dir).map_err(|e| out_err(path, e))?;
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|c| f.error(c))?;
    let w = f.writer.take().expect("writer is present until commit");
    let tmp = f.tmp.clone().expect("a new file has a temporary");
    let done = (|| {
        let Guarded(file) = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        match std::fs::hard_link(&tmp, path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == K::AlreadyExists => Err(other(
                K::AlreadyExists,
                "exists (use --force to replace it)",
            )),
            // No hard links on this file system: rename (the check above
            // stands for the race).
            Err(_) => std::fs::rename(&tmp, path),
        }
    })();
    drop(f); // removes the temporary (or its second name)
    done.map_err(|c| out_err(path, c))
}

// ------------------------------------------------------------ run folders

/// The name of the staging folder of process `pid` in a run folder.
fn staging_name(pid: u32) -> String {
    format!("{STAGING_PREFIX}{pid}")
}

const STAGING_PREFIX: &str = ".tripod-staging-";
const COMMIT_NAME: &str = ".tripod-commit";
const REMOVE_LIST: &str = ".remove";

/// A folder written as one unit (module docs): open it, write the run's
/// files into [`RunFolder::staging`], then [`RunFolder::commit`]. Dropped
/// without a commit, it removes the staging folder and leaves the folder
/// as it was.
pub struct RunFolder {
    dir: PathBuf,
    staging: PathBuf,
    managed: Vec<String>,
    /// Holds the lock on `dir` until dropped.
    _lock: File,
    committed: bool,
    /// Whether `open` created `dir` (removed again, if empty, without a commit).
    created: bool,
}

impl std::fmt::Debug for RunFolder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunFolder")
            .field("dir", &self.dir)
            .field("staging", &self.staging)
            .finish()
    }
}

/// What [`RunFolder::commit`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Installed {
    /// The run's files, now in the folder, as paths in it.
    pub files: Vec<PathBuf>,
    /// Files of an earlier run that this run does not make, removed.
    pub removed: Vec<String>,
}

fn is_plain_name(n: &str) -> bool {
    !n.is_empty() && n != "." && n != ".." && !n.contains('/') && !n.contains('\\')
}

impl RunFolder {
    /// Opens `dir` (creating it) for a run that writes the files named in
    /// `managed` (and removes those of them it does not write): takes the
    /// lock (failing at once if another tripod holds it), finishes or
    /// removes what a killed run left, and creates the staging folder.
    pub fn open(dir: &Path, managed: &[&str]) -> Result<Self, Error> {
        use std::io::ErrorKind as K;
        if let Ok(m) = std::fs::metadata(dir)
            && !m.is_dir()
        {
            return Err(out_err(dir, other(K::NotADirectory, "is not a folder")));
        }
        let created = std::fs::symlink_metadata(dir).is_err();
        std::fs::create_dir_all(dir).map_err(|e| out_err(dir, e))?;
        let lock = File::open(dir).map_err(|e| out_err(dir, e))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(Error::Busy {
                    path: dir.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(out_err(dir, e)),
        }
        let managed: Vec<String> = managed.iter().map(|s| s.to_string()).collect();
        recover(dir, &managed).map_err(|e| out_err(dir, e))?;
        let staging = dir.join(staging_name(std::process::id()));
        create_registered(&staging, || std::fs::create_dir(&staging))
            .map_err(|e| out_err(dir, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            managed,
            _lock: lock,
            committed: false,
            created,
        })
    }

    /// The folder the run's files are written into before the commit.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The run folder, as given.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// `p` (a path in the staging folder) as it will be after the commit.
    pub fn shown(&self, p: &Path) -> PathBuf {
        match p.strip_prefix(&self.staging) {
            Ok(rest) => self.dir.join(rest),
            Err(_) => p.to_path_buf(),
        }
    }

    /// `e` with every path into the staging folder replaced by the path in
    /// the run folder (errors name what the user gave, not the staging).
    pub fn unstage(&self, e: Error) -> Error {
        match e {
            Error::Output { path, cause } => out_err(&self.shown(&path), cause),
            e => e,
        }
    }

    /// `s` with a path into the staging folder replaced by the path in the
    /// run folder (for other errors' messages that name a file).
    pub fn unstage_text(&self, s: &mut String) {
        let from = self.staging.display().to_string();
        if s.starts_with(&from) {
            *s = s.replacen(&from, &self.dir.display().to_string(), 1);
        }
    }

    /// Installs the staged files that the run manages into the folder and
    /// removes the managed files it did not make; fails, leaving the folder
    /// as it was, when one of the names is taken by something that is not a
    /// regular file, or a signal has arrived.
    pub fn commit(mut self) -> Result<Installed, Error> {
        let dir = self.dir.clone();
        let mut staged: Vec<String> = Vec::new();
        for entry in std::fs::read_dir(&self.staging).map_err(|e| out_err(&dir, e))? {
            let entry = entry.map_err(|e| out_err(&dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if self.managed.contains(&name) {
                staged.push(name);
            }
        }
        staged.sort_by_key(|n| self.managed.iter().position(|m| m == n));
        // Every name the run installs must be free or a regular file: a
        // folder named report.html would stop the renames half-way.
        for name in &staged {
            let target = dir.join(name);
            if let Ok(m) = std::fs::symlink_metadata(&target)
                && !m.is_file()
            {
                return Err(out_err(
                    &target,
                    other(
                        std::io::ErrorKind::AlreadyExists,
                        "is not a regular file (a folder, link or device is in the way); nothing of the run was installed",
                    ),
                ));
            }
        }
        let removed: Vec<String> = self
            .managed
            .iter()
            .filter(|m| !staged.contains(m))
            .filter(|m| {
                std::fs::symlink_metadata(dir.join(m.as_str())).is_ok_and(|md| md.is_file())
            })
            .cloned()
            .collect();
        let held = cleanup_list();
        if let Some(signal) = signalled() {
            return Err(Error::Interrupted { signal });
        }
        let commit = dir.join(COMMIT_NAME);
        let journal = (|| {
            let mut list = File::create(self.staging.join(REMOVE_LIST))?;
            for r in &removed {
                writeln!(list, "{r}")?;
            }
            list.sync_all()?;
            for name in &staged {
                File::open(self.staging.join(name))?.sync_all()?;
            }
            sync_dir(&self.staging);
            std::fs::rename(&self.staging, &commit)?;
            sync_dir(&dir);
            Ok(())
        })();
        drop(held);
        journal.map_err(|e| out_err(&dir, e))?;
        // From here on the run is committed: what is left undone, the next
        // run into the folder finishes.
        self.committed = true;
        unregister(&self.staging);
        finish_commit(&dir).map_err(|e| {
            out_err(
                &dir,
                std::io::Error::new(
                    e.kind(),
                    format!(
                        "{e} (the run is committed in {COMMIT_NAME}; the next run into this folder finishes installing it)"
                    ),
                ),
            )
        })?;
        Ok(Installed {
            files: staged.iter().map(|n| dir.join(n)).collect(),
            removed,
        })
    }
}

impl Drop for RunFolder {
    fn drop(&mut self) {
        if !self.committed {
            remove_path(&self.staging);
            unregister(&self.staging);
            if self.created {
                let _ = std::fs::remove_dir(&self.dir);
            }
        }
    }
}

/// Finishes a journalled commit in `dir`, if there is one: renames its
/// files into `dir`, removes the listed ones, removes the commit folder.
fn finish_commit(dir: &Path) -> std::io::Result<()> {
    let commit = dir.join(COMMIT_NAME);
    if std::fs::symlink_metadata(&commit).is_err() {
        return Ok(());
    }
    let remove = std::fs::read_to_string(commit.join(REMOVE_LIST)).unwrap_or_default();
    for entry in std::fs::read_dir(&commit)? {
        let entry = entry?;
        let name = entry.file_name();
        if name == REMOVE_LIST {
            continue;
        }
        std::fs::rename(entry.path(), dir.join(&name))?;
    }
    for name in remove.lines().filter(|n| is_plain_name(n)) {
        let p = dir.join(name);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
            std::fs::remove_file(&p)?;
        }
    }
    sync_dir(dir);
    std::fs::remove_dir_all(&commit)
}

/// Under the lock: finishes a killed run's commit, removes its staging
/// folders and the temporaries of managed files (`.NAME.tmp-*`, also those
/// of older tripod versions that wrote in place).
fn recover(dir: &Path, managed: &[String]) -> std::io::Result<()> {
    finish_commit(dir)?;
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let stale_tmp = managed
            .iter()
            .any(|m| name.starts_with(&format!(".{m}.tmp-")));
        if name.starts_with(STAGING_PREFIX) || stale_tmp {
            remove_path(&entry.path());
        }
    }
    Ok(())
}

// ----------------------------------------------------------------- stdout

fn emit_bytes(out: &mut dyn Write, bytes: &[u8]) -> Result<(), Error> {
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|cause| out_err(Path::new("<stdout>"), cause))
}

/// Writes a command's answer to `out` (stdout for the binary); a closed or
/// failing stdout (`tripod ... | head`) is an [`Error::Output`] naming
/// `<stdout>`, never a panic as `print!` would give.
pub fn emit(out: &mut dyn Write, text: &str) -> Result<(), Error> {
    emit_bytes(out, text.as_bytes())
}

/// `value` as pretty-printed JSON and a newline, its numbers made for a
/// reader ([`tidy_json`]).
pub fn json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    let err = |e: serde_json::Error| Error::Output {
        path: PathBuf::from("<stdout>"),
        cause: std::io::Error::other(e),
    };
    let mut v = serde_json::to_value(value).map_err(err)?;
    tidy_json(&mut v, false);
    let mut text = serde_json::to_string_pretty(&v).map_err(err)?;
    text.push('\n');
    Ok(text)
}

/// `x` rounded to 12 significant digits: an angle converted from radians
/// (`29.999999999999996`) reads as the degrees the config gave (`30`).
/// Twelve digits keep 1e-10 deg, far below any angle tripod computes to.
pub fn round12(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// The numbers of a JSON answer as a reader should see them (docs/cli.md,
/// "Numbers"): a negative zero is written `0`, and a field whose name ends
/// in `_deg` (or an array under one) is rounded by [`round12`].
pub fn tidy_json(v: &mut serde_json::Value, deg: bool) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64().filter(|_| n.is_f64()) {
                let y = if deg { round12(x) } else { x };
                let y = if y == 0.0 { 0.0 } else { y };
                if let Some(m) = serde_json::Number::from_f64(y) {
                    *n = m;
                }
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| tidy_json(x, deg)),
        serde_json::Value::Object(o) => {
            for (k, x) in o.iter_mut() {
                tidy_json(x, deg || k.ends_with("_deg"));
            }
        }
        _ => {}
    }
}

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
