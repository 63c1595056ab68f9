//! Run folders: a folder of files installed as one unit under a lock, with a journalled commit.

use super::*;

/// The name of the staging folder of process `pid` in a run folder.
pub(crate) fn staging_name(pid: u32) -> String {
    format!("{STAGING_PREFIX}{pid}")
}

pub(crate) const STAGING_PREFIX: &str = ".tripod-staging-";
pub(crate) const COMMIT_NAME: &str = ".tripod-commit";
pub(crate) const REMOVE_LIST: &str = ".remove";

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

pub(crate) fn is_plain_name(n: &str) -> bool {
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
pub(crate) fn finish_commit(dir: &Path) -> std::io::Result<()> {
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
pub(crate) fn recover(dir: &Path, managed: &[String]) -> std::io::Result<()> {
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
