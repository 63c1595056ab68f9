//! The command's outputs: files, run folders, signals and stdout through
//! [`tripod_files`] (the guarantees are there and in docs/cli.md, "Files
//! and folders"), terminal text through [`tripod_config::fmt`]. What this
//! module adds is the [`AppError`] side: a write's error as the command's.

use crate::AppError;
use std::io::Write;
use std::path::{Path, PathBuf};
pub use tripod_files::{
    AtomicFile, Installed, SIGINT, SIGTERM, Target, check_output, exit_if_signalled,
    install_signal_handlers, round12, signal_exit_code, signalled, tidy_json,
};

/// A number as text that reads back to the same `f64`
/// ([`tripod_config::fmt::exact`]).
pub fn num(x: f64) -> String {
    tripod_config::fmt::exact(x)
}

/// Terminal-safe text ([`tripod_config::fmt::terminal`]).
pub fn escape(s: &str) -> std::borrow::Cow<'_, str> {
    tripod_config::fmt::terminal(s)
}

/// Terminal-safe text of several lines ([`tripod_config::fmt::terminal_lines`]).
pub fn escape_lines(s: &str) -> String {
    tripod_config::fmt::terminal_lines(s)
}

/// Writes `bytes` to `path` (`-`: `stdout`) atomically
/// ([`tripod_files::write_output`]).
pub fn write_output(path: &Path, bytes: &[u8], stdout: &mut dyn Write) -> Result<(), AppError> {
    Ok(tripod_files::write_output(path, bytes, stdout)?)
}

/// Replaces `path` atomically ([`tripod_files::write_atomic`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AppError> {
    Ok(tripod_files::write_atomic(path, bytes)?)
}

/// Writes `bytes` to a new file `path` ([`tripod_files::write_new`]).
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<(), AppError> {
    Ok(tripod_files::write_new(path, bytes)?)
}

/// Writes a command's answer to `out` ([`tripod_files::emit`]).
pub fn emit(out: &mut dyn Write, text: &str) -> Result<(), AppError> {
    Ok(tripod_files::emit(out, text)?)
}

/// `value` as pretty-printed JSON ([`tripod_files::json`]).
pub fn json<T: serde::Serialize>(value: &T) -> Result<String, AppError> {
    Ok(tripod_files::json(value)?)
}

/// A run folder ([`tripod_files::RunFolder`]) whose errors are the app's,
/// with the staging folder's paths replaced by the run folder's.
#[derive(Debug)]
pub struct RunFolder(tripod_files::RunFolder);

impl RunFolder {
    /// Opens `dir` for a run that manages the files `managed`.
    pub fn open(dir: &Path, managed: &[&str]) -> Result<Self, AppError> {
        Ok(Self(tripod_files::RunFolder::open(dir, managed)?))
    }

    /// The staging folder the run writes into.
    pub fn staging(&self) -> &Path {
        self.0.staging()
    }

    /// The run folder.
    pub fn dir(&self) -> &Path {
        self.0.dir()
    }

    /// `p` (in the staging folder) as it will be named in the run folder.
    pub fn shown(&self, p: &Path) -> PathBuf {
        self.0.shown(p)
    }

    /// `e` with every path into the staging folder replaced by the path in
    /// the run folder (errors name what the user gave, not the staging).
    pub fn unstage(&self, e: AppError) -> AppError {
        match e {
            AppError::Files(e) => AppError::Files(self.0.unstage(e)),
            AppError::Study(tripod_study::Error::Output { path, cause }) => {
                AppError::Files(self.0.unstage(tripod_files::Error::Output { path, cause }))
            }
            AppError::Plot { mut cause } => {
                use tripod_plot::Error as P;
                use tripod_record::Error as R;
                match &mut cause {
                    P::Record(
                        R::Read { file, .. }
                        | R::NoManifest { file, .. }
                        | R::Csv { file, .. }
                        | R::Header { file, .. }
                        | R::Value { file, .. }
                        | R::Time { file, .. }
                        | R::TooShort { file, .. }
                        | R::Manifest { file, .. }
                        | R::Samples { file, .. },
                    ) => self.0.unstage_text(file),
                    P::Draw { file, .. } => *file = self.0.shown(file),
                    _ => {}
                }
                AppError::Plot { cause }
            }
            e => e,
        }
    }

    /// Installs the staged files ([`tripod_files::RunFolder::commit`]).
    pub fn commit(self) -> Result<Installed, AppError> {
        Ok(self.0.commit()?)
    }
}
