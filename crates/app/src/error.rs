//! The app's errors and their exit codes.

use std::path::PathBuf;
use std::process::ExitCode;

/// Exit codes (documented in docs/cli.md).
pub mod exit {
    /// Bad command-line arguments (clap's own code), or a run larger than
    /// tripod's limits (samples per run, sweep combinations).
    pub const USAGE: u8 = 2;
    /// The config file is unreadable, malformed, misspelt or out of range.
    pub const CONFIG: u8 = 3;
    /// The robot cannot do what was asked (a foot out of reach, a joint past
    /// its limit, legs overlapping, a singular pose) at some leg and time.
    pub const INFEASIBLE: u8 = 4;
    /// An output could not be written (or a picture drawn), stdout is
    /// closed, or another tripod is writing the same run folder.
    pub const OUTPUT: u8 = 5;
    /// Stopped by SIGINT (128 + 2); what the run had started is removed.
    pub const SIGINT: u8 = 130;
    /// Stopped by SIGTERM (128 + 15); what the run had started is removed.
    pub const SIGTERM: u8 = 143;
}

/// Everything that ends a `tripod` command with an error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AppError {
    /// Bad arguments (with clap's message, which includes the usage).
    #[error("{0}")]
    Usage(String),
    /// A bad command-line value that clap cannot check.
    #[error("{arg}: {message}")]
    Argument {
        /// The argument.
        arg: &'static str,
        /// What is wrong and the allowed range.
        message: String,
    },
    /// A config error (names its file, line, key and range).
    #[error(transparent)]
    Config(#[from] tripod_config::Error),
    /// The planned gait is infeasible.
    #[error("{config}: gait: {cause}")]
    Gait {
        /// The config's source.
        config: String,
        /// What failed, where and when.
        cause: tripod_gait::Error,
    },
    /// The control tick failed (gait or dynamics, with the time).
    #[error("{config}: {cause}")]
    Sim {
        /// The config's source.
        config: String,
        /// What failed.
        cause: tripod_sim::Error,
    },
    /// The robot falls off the surface (issue 11), or the contact solver
    /// failed: one line with the time, stage, feet, mode and values.
    #[error("{config}: stability: {line}")]
    Stability {
        /// The config's source.
        config: String,
        /// What happened, when.
        line: String,
    },
    /// A motor cannot follow the motion (one line: leg, joint, time and
    /// numbers).
    #[error("{config}: motor: {cause}")]
    Motor {
        /// The config's source.
        config: String,
        /// The first violation.
        cause: tripod_motor::Violation,
    },
    /// A motor check got a value it cannot judge.
    #[error("{config}: motor check: {cause}")]
    MotorInput {
        /// The config's source.
        config: String,
        /// What was wrong.
        cause: tripod_motor::Error,
    },
    /// `tripod optimize` found no design that passes every check (exit 4).
    #[error("{config}: optimize: {message}")]
    NoFeasibleDesign {
        /// The config's source.
        config: String,
        /// How many designs were tried, and why the least infeasible failed.
        message: String,
    },
    /// A kinematic query failed.
    #[error("{config}: {cause}")]
    Kinematics {
        /// The config's source.
        config: String,
        /// What failed.
        cause: tripod_kinematics::Error,
    },
    /// The pictures could not be drawn or written (names the file).
    #[error("pictures: {cause}")]
    Plot {
        /// What failed (its own cause, such as the OS error, follows in
        /// [`AppError::message`]).
        #[source]
        cause: tripod_plot::Error,
    },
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

impl AppError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            AppError::Usage(_) | AppError::Argument { .. } => exit::USAGE,
            AppError::Config(_) => exit::CONFIG,
            AppError::Gait { .. }
            | AppError::Sim { .. }
            | AppError::Stability { .. }
            | AppError::Kinematics { .. }
            | AppError::Motor { .. }
            | AppError::NoFeasibleDesign { .. }
            | AppError::MotorInput { .. } => exit::INFEASIBLE,
            AppError::Output { .. } | AppError::Plot { .. } | AppError::Busy { .. } => exit::OUTPUT,
            AppError::Interrupted { signal } => crate::output::signal_exit_code(*signal),
        }
    }

    /// The message with its causes, on one line (what `report` prints after
    /// `error: `).
    pub fn message(&self) -> String {
        let mut msg = self.to_string();
        let mut src = std::error::Error::source(self);
        while let Some(s) = src {
            // A cause the message already ends with (`pictures: {cause}`)
            // is not repeated; its own causes still are.
            let text = s.to_string();
            if !msg.ends_with(&text) {
                msg.push_str(&format!(": {text}"));
            }
            src = s.source();
        }
        msg
    }

    /// Prints the error on stderr (one line, `error: ...`, then its causes;
    /// clap's usage message for [`AppError::Usage`]) and returns the exit
    /// code. Whatever the message echoes (a file name, a config string, an
    /// argument) is escaped ([`crate::output::escape`]): a newline or an ANSI
    /// sequence in it shows as `\n` or `\u{1b}`, never raw. A failure to
    /// write stderr is ignored: there is nowhere left to report it.
    pub fn report(&self) -> ExitCode {
        use std::io::Write as _;
        let mut err = std::io::stderr().lock();
        let _ = match self {
            AppError::Usage(msg) => write!(err, "{}", crate::output::escape_lines(msg)),
            _ => writeln!(err, "error: {}", crate::output::escape(&self.message())),
        };
        ExitCode::from(self.exit_code())
    }
}
