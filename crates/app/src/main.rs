//! The `tripod` command. All the work is in the library (`tripod::run`);
//! here: the standard streams, the signals, the exit code.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether standard output was closed when the process started
/// (`tripod check >&-`). Rust's runtime quietly reopens a closed descriptor
/// 0, 1 or 2 on `/dev/null` before `main`, so that a closed stdout would
/// swallow the answer and exit 0; the probe below looks first.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
mod probe {
    /// Runs from `.init_array`, before Rust's runtime start-up, on the one
    /// thread there is.
    extern "C" fn probe_stdout() {
        // SAFETY: fcntl(F_GETFD) only reads the descriptor's flags; on a
        // closed descriptor it fails with EBADF and changes nothing.
        let r = unsafe { libc::fcntl(1, libc::F_GETFD) };
        if r == -1 {
            super::STDOUT_CLOSED.store(true, super::Ordering::SeqCst);
        }
    }

    // SAFETY: a plain function pointer in the ELF constructor list, which
    // the dynamic loader calls once before `main`.
    #[used]
    #[unsafe(link_section = ".init_array")]
    static PROBE: extern "C" fn() = probe_stdout;
}

fn main() -> ExitCode {
    if STDOUT_CLOSED.load(Ordering::SeqCst) {
        return tripod::AppError::Files(tripod_files::Error::Output {
            path: "<stdout>".into(),
            cause: std::io::Error::other("standard output is closed"),
        })
        .report();
    }
    if let Err(e) = tripod::output::install_signal_handlers() {
        let _ = std::io::Write::write_fmt(
            &mut std::io::stderr(),
            format_args!("warning: cannot handle SIGINT/SIGTERM: {e}\n"),
        );
    }
    let result = tripod::run(std::env::args_os());
    tripod::output::exit_if_signalled();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => e.report(),
    }
}
