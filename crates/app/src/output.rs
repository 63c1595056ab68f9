//! Output files written atomically: to a temporary name in the same folder,
//! then renamed over the target, so that a failed run never leaves a
//! half-written file where a good one stood.

use crate::AppError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written; [`AtomicFile::commit`] puts it in place, dropping
/// it without committing removes the temporary.
pub struct AtomicFile {
    target: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `target` (creating its folder if needed).
    pub fn create(target: &Path) -> Result<Self, AppError> {
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(|cause| AppError::Output {
            path: dir.to_path_buf(),
            cause,
        })?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&tmp).map_err(|cause| AppError::Output {
            path: tmp.clone(),
            cause,
        })?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer
            .as_mut()
            .expect("writer is present until commit")
    }

    /// The error for a failed write to this file.
    pub fn error(&self, cause: std::io::Error) -> AppError {
        AppError::Output {
            path: self.target.clone(),
            cause,
        }
    }

    /// Flushes, syncs and renames the file into place; on any failure the
    /// temporary is removed and the target left as it was.
    pub fn commit(mut self) -> Result<(), AppError> {
        let w = self.writer.take().expect("writer is present until commit");
        let done = (|| {
            let file = w.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            std::fs::rename(&self.tmp, &self.target)
        })();
        done.map_err(|c| {
            let _ = std::fs::remove_file(&self.tmp);
            self.error(c)
        })
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `target` atomically.
pub fn write_atomic(target: &Path, bytes: &[u8]) -> Result<(), AppError> {
    let mut f = AtomicFile::create(target)?;
    f.writer()
        .write_all(bytes)
        .map_err(|c| AtomicFile::error(&f, c))?;
    f.commit()
}

/// Writes a command's answer to `out` (stdout for the binary); a closed or
/// failing stdout (`tripod ... | head`) is an [`AppError::Output`] naming
/// `<stdout>`, never a panic as `print!` would give.
pub fn emit(out: &mut dyn Write, text: &str) -> Result<(), AppError> {
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|cause| AppError::Output {
            path: PathBuf::from("<stdout>"),
            cause,
        })
}

/// `value` as pretty-printed JSON and a newline.
pub fn json<T: serde::Serialize>(value: &T) -> Result<String, AppError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| AppError::Output {
        path: PathBuf::from("<stdout>"),
        cause: std::io::Error::other(e),
    })?;
    text.push('\n');
    Ok(text)
}

/// A number as text that reads back to the same `f64`: the shortest
/// round-trip decimal, in exponent form below 1e-4 or from 1e15 on (so that
/// 1e-300 is not 300 zeros).
pub fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
