//! Single files: the target of a path the user gives, and the atomic writer (temporary, sync, rename).

use super::*;

pub(crate) fn out_err(path: &Path, cause: std::io::Error) -> Error {
    if let Some(signal) = signalled() {
        return Error::Interrupted { signal };
    }
    Error::Output {
        path: path.to_path_buf(),
        cause,
    }
}

pub(crate) fn other(kind: std::io::ErrorKind, what: &str) -> std::io::Error {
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
pub(crate) fn is_magic_link(path: &Path) -> bool {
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
pub(crate) fn link_target(path: &Path) -> Option<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::read_link(&p) {
            Ok(t) => p = parent_of(&p).join(t),
            Err(_) => return Some(p),
        }
    }
    None
}

pub(crate) fn parent_of(path: &Path) -> &Path {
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
pub(crate) static TMP_SEQ: AtomicUsize = AtomicUsize::new(0);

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
pub(crate) fn sync_dir(dir: &Path) {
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
