//! SIGINT/SIGTERM: a flag every write checks, cleanup of what a stopped command started, and the exit codes.

use super::*;

/// The signal that asked the process to stop (0: none).
pub(crate) static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Temporaries and staging folders to remove if a signal ends the process.
pub(crate) static CLEANUP: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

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

pub(crate) fn signal_name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

pub(crate) fn interrupted_io() -> std::io::Error {
    std::io::Error::other("interrupted by a signal")
}

pub(crate) fn cleanup_list() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    CLEANUP.lock().unwrap_or_else(|e| e.into_inner())
}

/// Runs `create` (which makes the file or folder `path`) and registers
/// `path` for removal on a signal, atomically with respect to the signal
/// handler; refuses once a signal has arrived.
pub(crate) fn create_registered<T>(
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

pub(crate) fn unregister(path: &Path) {
    cleanup_list().retain(|p| p != path);
}

pub(crate) fn remove_path(p: &Path) {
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
pub(crate) fn exit_on_signal(sig: i32) -> ! {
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
pub(crate) fn force_exit(sig: i32) -> ! {
    let list = cleanup_list();
    for p in list.iter() {
        remove_path(p);
    }
    exit_on_signal(sig)
}

/// A writer that fails once a signal has arrived, so that a long write
/// (the CSV of a long run) stops at once and unwinds through its cleanup.
pub struct Guarded<W>(pub(crate) W);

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
