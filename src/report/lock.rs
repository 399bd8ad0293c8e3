//! # The output-folder lock
//!
//! Every command that writes results (`learn`, `learn --resume`, `eval`, `render`, `export`, `plan`, `check`,
//! `reproduce`, `plot`) holds an exclusive lock on its output folder for the whole run, so that two writers can never mix their files
//! in one folder: the second is refused at once, with the holder's process id. The lock is an advisory
//! `flock(2)` (std's `File::try_lock`, Rust ≥ 1.89) on the hidden file `.pi2grasp.lock` in the folder, which holds the holder's pid; the kernel
//! releases it when the holder exits in any way (a `SIGKILL` included), so a stale lock never blocks a
//! folder. While the lock is held nobody else can be in the middle of a write, so acquiring it also sweeps
//! the temporary files a killed run left behind ([`crate::report::sweep_temporaries`]).
//!
//! The guard also removes what it created when the run leaves nothing: a folder that it had to create and
//! that holds nothing but the lock file when the guard is dropped is removed, with the parents it created,
//! so a failed run leaves no empty output folder behind.
//!
//! ## Sets of files, all or none
//!
//! A command whose files belong together (`plan`'s, `export`'s two) writes them into a hidden staging
//! folder beside its output folder DIR, `.DIR.KIND-staging-<pid>/` ([`staging_dir`]), and [`install_set`]
//! swaps the two folders in one step: the other files of DIR (the lock file among them) are hard-linked
//! into the staging folder, which then takes DIR's place by `renameat2(RENAME_EXCHANGE)`, and the old
//! folder is removed. A reader sees the old set or the new one, never a mix, and a run killed at any
//! moment leaves one of them in DIR; the next run that locks DIR removes the staging folders a killed run
//! left ([`recover_staged`]; under the lock no other run can be writing one).
//!
//! Where the swap cannot be made (DIR holds a subfolder, is a symbolic link, or its file system cannot
//! exchange), the staging folder is moved into DIR and [`commit_staged`] writes the commit file
//! [`COMMIT_FILE`] (the staging folder's name and the old files to remove) before it moves anything: from
//! then on the new set is decided. The moves rename each new file over its old one (a file of the set is
//! never missing), remove the old files the new set does not have, then the staging folder and the
//! commit file; a run killed after the commit file leaves the rest of the moves to the next run that
//! locks the folder, which completes them before anything else. A reader during the moves, or after such
//! a kill before the next run, can see files of both sets.
//!
//! ## References
//! - `flock(2)`, Linux man-pages: locks belong to the open file description and are released on close.

use std::fs::File;
use std::io::{Read, Seek, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// The lock file's name inside a locked folder.
pub const LOCK_FILE: &str = ".pi2grasp.lock";

/// The commit file of a set of files being moved in from a staging folder (see the module documentation).
pub const COMMIT_FILE: &str = ".pi2grasp.commit";

/// The staging folder of a set `kind` (`plan`, `export`) for `dir`, for this process: beside it,
/// `.DIR.KIND-staging-<pid>` (or inside it, `.KIND-staging-<pid>`, when `dir` has no name of its own,
/// such as `.`).
pub fn staging_dir(dir: &Path, kind: &str) -> PathBuf {
    let pid = std::process::id();
    match (dir.file_name(), dir.parent()) {
        (Some(name), Some(parent)) if name != ".." => {
            parent.join(format!(".{}.{kind}-staging-{pid}", name.to_string_lossy()))
        }
        _ => dir.join(format!(".{kind}-staging-{pid}")),
    }
}

/// Whether `name` is a staging folder's name inside a folder (`.KIND-staging-<pid>`), or, with
/// `beside = Some(DIR's name)`, beside it (`.DIR.KIND-staging-<pid>`).
fn is_staging_of(name: &str, beside: Option<&str>) -> bool {
    let rest = match beside {
        None => name.strip_prefix('.'),
        Some(dir) => name
            .strip_prefix('.')
            .and_then(|n| n.strip_prefix(dir))
            .and_then(|n| n.strip_prefix('.')),
    };
    rest.and_then(|n| n.split_once("-staging-"))
        .is_some_and(|(kind, pid)| {
            !kind.is_empty()
                && kind.bytes().all(|b| b.is_ascii_lowercase())
                && !pid.is_empty()
                && pid.bytes().all(|b| b.is_ascii_digit())
        })
}

fn is_staging(name: &str) -> bool {
    is_staging_of(name, None)
}

/// Puts the complete set in `staging` (from [`staging_dir`]) in place of the set in `dir`, all or none
/// (the module documentation): `ours(name)` says which files of `dir` belong to the old set (they go);
/// every other file stays. Call it only while holding `dir`'s lock. An error names the file.
pub fn install_set(dir: &Path, staging: &Path, ours: &dyn Fn(&str) -> bool) -> std::io::Result<()> {
    let named = |path: &Path, what: &str, e: std::io::Error| {
        std::io::Error::new(e.kind(), format!("{what} {}: {e}", path.display()))
    };
    let list = |d: &Path| -> std::io::Result<Vec<(String, std::fs::FileType)>> {
        let mut v = Vec::new();
        for e in std::fs::read_dir(d).map_err(|e| named(d, "reading", e))? {
            let e = e.map_err(|e| named(d, "reading", e))?;
            v.push((e.file_name().to_string_lossy().into_owned(), e.file_type()?));
        }
        v.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(v)
    };
    let inside = staging.parent() == Some(dir);
    let entries = list(dir)?;
    let linkable = !inside
        && !dir.symlink_metadata()?.file_type().is_symlink()
        && entries.iter().all(|(_, t)| t.is_file() || t.is_symlink());
    if linkable {
        let kept = entries
            .iter()
            .filter(|(n, _)| !ours(n) && !crate::report::is_temporary(n) && n != COMMIT_FILE);
        let mut linked = Ok(());
        for (name, _) in kept {
            if let Err(e) = std::fs::hard_link(dir.join(name), staging.join(name)) {
                linked = Err(named(&dir.join(name), "linking", e));
                break;
            }
        }
        linked?;
        if exchange(staging, dir).is_ok() {
            if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
                if let Ok(d) = std::fs::File::open(parent) {
                    let _ = d.sync_all();
                }
            }
            // `staging` is the old folder now.
            let _ = std::fs::remove_dir_all(staging);
            return Ok(());
        }
        // No exchange here: the links go again, and the set moves in through a commit file.
        for (name, _) in list(staging)? {
            if !ours(&name) {
                let _ = std::fs::remove_file(staging.join(name));
            }
        }
    }
    let moved = if inside {
        staging.to_path_buf()
    } else {
        let to = dir.join(format!(
            ".{}",
            staging
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
                .rsplit_once('.')
                .map(|(_, k)| k.to_string())
                .unwrap_or_default()
        ));
        std::fs::rename(staging, &to).map_err(|e| named(&to, "moving", e))?;
        to
    };
    let stale: Vec<String> = entries
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| ours(n) && !moved.join(n).exists())
        .collect();
    commit_staged(dir, &moved, &stale)
}

/// Exchanges the folders `a` and `b` atomically (`renameat2(2)` with `RENAME_EXCHANGE`).
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes())
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))
    };
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: two NUL-terminated paths that live across the call; no memory is shared with the kernel
    // beyond it.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Moves the complete set in `staging` (a folder inside `dir`, see [`staging_dir`]) into `dir`: the
/// commit file first, then each file renamed over its old one, then the files of `stale` (old files of
/// the set the new one lacks; never one of the new set) removed, then the staging folder and the commit file. Call it only while
/// holding `dir`'s lock. An error names the file.
pub fn commit_staged(dir: &Path, staging: &Path, stale: &[String]) -> std::io::Result<()> {
    let name = staging
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut text = format!("{name}\n");
    for s in stale {
        text.push_str(s);
        text.push('\n');
    }
    crate::report::write_atomic(&dir.join(COMMIT_FILE), text.as_bytes())?;
    apply_commit(dir)
}

/// Carries out the commit file of `dir` (if any): the moves of [`commit_staged`].
fn apply_commit(dir: &Path) -> std::io::Result<()> {
    let commit = dir.join(COMMIT_FILE);
    let text = match std::fs::read_to_string(&commit) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(std::io::Error::new(
                e.kind(),
                format!("reading {}: {e}", commit.display()),
            ))
        }
    };
    let named = |path: &Path, e: std::io::Error| {
        std::io::Error::new(e.kind(), format!("moving {}: {e}", path.display()))
    };
    let mut lines = text.lines();
    let staged = lines.next().unwrap_or("");
    // Only a staging folder's name, inside `dir`: never a path elsewhere.
    if is_staging(staged) {
        let staging = dir.join(staged);
        if let Ok(entries) = std::fs::read_dir(&staging) {
            let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).collect();
            entries.sort_by_key(|e| e.file_name());
            for e in entries {
                let to = dir.join(e.file_name());
                std::fs::rename(e.path(), &to).map_err(|err| named(&to, err))?;
            }
        }
        for old in lines.filter(|l| !l.is_empty() && !l.contains('/') && !l.starts_with('.')) {
            let path = dir.join(old);
            match std::fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(named(&path, e)),
                _ => {}
            }
        }
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        let _ = std::fs::remove_dir_all(&staging);
    }
    std::fs::remove_file(&commit).map_err(|e| named(&commit, e))?;
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Completes a set a killed run had committed in `dir` and removes the staging folders left without a
/// commit; returns what it removed. Call it only while holding `dir`'s lock.
pub fn recover_staged(dir: &Path) -> Vec<PathBuf> {
    if let Err(e) = apply_commit(dir) {
        tracing::warn!("completing an interrupted set in {}: {e}", dir.display());
    }
    let mut removed = Vec::new();
    let mut sweep = |folder: &Path, beside: Option<&str>| {
        let Ok(entries) = std::fs::read_dir(folder) else {
            return;
        };
        for e in entries.filter_map(|e| e.ok()) {
            let name = e.file_name().to_string_lossy().into_owned();
            if is_staging_of(&name, beside)
                && e.file_type().is_ok_and(|t| t.is_dir())
                && std::fs::remove_dir_all(e.path()).is_ok()
            {
                removed.push(e.path());
            }
        }
    };
    sweep(dir, None);
    // Beside the folder: only those of this folder, which only a holder of its lock writes.
    if let (Some(name), Some(parent)) = (dir.file_name(), dir.parent()) {
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        sweep(parent, Some(&name.to_string_lossy()));
    }
    removed.sort();
    removed
}

/// Why an output folder could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the lock.
    #[error("output folder {} is in use by another pi2grasp run (pid {pid}); wait for it to finish or choose another output folder", dir.display())]
    Busy {
        /// The folder.
        dir: PathBuf,
        /// The holder's pid as written in the lock file (`unknown` if unreadable).
        pid: String,
    },
    /// The folder or its lock file could not be created or locked.
    #[error("cannot lock output folder {}: {message}", dir.display())]
    Io {
        /// The folder.
        dir: PathBuf,
        /// What happened.
        message: String,
    },
}

/// An exclusive lock on an output folder, held until dropped.
#[derive(Debug)]
pub struct OutputLock {
    dir: PathBuf,
    file: Option<File>,
    created: Vec<PathBuf>,
    swept: Vec<PathBuf>,
}

impl OutputLock {
    /// Locks `dir`, creating it (and its missing parents) if needed; refuses at once if another process
    /// holds the lock. Sweeps leftover temporary files in `dir` down to `sweep_depth` folder levels.
    pub fn acquire(dir: &Path, sweep_depth: usize) -> Result<OutputLock, LockError> {
        OutputLock::lock(dir, Some(sweep_depth))
    }

    /// Locks `dir` as [`OutputLock::acquire`] does, but sweeps nothing: for a folder that is not the
    /// tool's own (`check`'s reports go to the current folder or beside a file the user names, where a
    /// hidden `*.tmp` file may be another program's).
    pub fn acquire_without_sweep(dir: &Path) -> Result<OutputLock, LockError> {
        OutputLock::lock(dir, None)
    }

    fn lock(dir: &Path, sweep_depth: Option<usize>) -> Result<OutputLock, LockError> {
        let io = |message: String| LockError::Io {
            dir: dir.to_path_buf(),
            message,
        };
        if dir.exists() && !dir.is_dir() {
            return Err(io("it exists and is not a folder".into()));
        }
        if !dir.exists() && dir.symlink_metadata().is_ok() {
            let target = std::fs::read_link(dir)
                .map(|t| t.display().to_string())
                .unwrap_or_else(|_| "?".into());
            return Err(io(format!(
                "it is a symbolic link to {target}, which does not exist (a dangling link)"
            )));
        }
        let mut created = Vec::new();
        let mut p = dir.to_path_buf();
        while !p.as_os_str().is_empty() && !p.exists() {
            created.push(p.clone());
            match p.parent() {
                Some(q) => p = q.to_path_buf(),
                None => break,
            }
        }
        std::fs::create_dir_all(dir).map_err(|e| io(format!("cannot create it: {e}")))?;
        let mut guard = OutputLock {
            dir: dir.to_path_buf(),
            file: None,
            created,
            swept: Vec::new(),
        };
        let path = dir.join(LOCK_FILE);
        // The holder removes the lock file when it is done; retry if the file we locked was removed (or
        // replaced) in between, so that two processes can never hold locks on two different files.
        for _ in 0..100 {
            let mut f = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|e| io(format!("cannot open {}: {e}", path.display())))?;
            match f.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let mut pid = String::new();
                    let _ = f.read_to_string(&mut pid);
                    let pid = pid.trim();
                    let pid = if pid.is_empty() || pid.len() > 20 {
                        "unknown".to_string()
                    } else {
                        pid.to_string()
                    };
                    // Nothing was created by us if the folder is locked by someone else.
                    guard.created.clear();
                    return Err(LockError::Busy {
                        dir: dir.to_path_buf(),
                        pid,
                    });
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(io(format!("cannot lock {}: {e}", path.display())));
                }
            }
            let same = match (f.metadata(), std::fs::metadata(&path)) {
                (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
                _ => false,
            };
            if !same {
                continue;
            }
            f.set_len(0)
                .and_then(|_| f.rewind())
                .and_then(|_| write!(f, "{}", std::process::id()))
                .and_then(|_| f.flush())
                .map_err(|e| io(format!("cannot write {}: {e}", path.display())))?;
            guard.file = Some(f);
            if let Some(depth) = sweep_depth {
                guard.swept = recover_staged(dir);
                guard
                    .swept
                    .extend(crate::report::sweep_temporaries(dir, depth));
            }
            return Ok(guard);
        }
        Err(io(format!(
            "{} keeps being replaced by another process",
            path.display()
        )))
    }

    /// The locked folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The leftover temporary files removed when the lock was taken.
    pub fn swept(&self) -> &[PathBuf] {
        &self.swept
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            // Remove the lock file while still holding the lock (a waiter that opened it re-checks the
            // inode, so it never locks a removed file).
            let _ = std::fs::remove_file(self.dir.join(LOCK_FILE));
            drop(file);
        }
        for d in &self.created {
            let empty = std::fs::read_dir(d)
                .map(|mut e| e.next().is_none())
                .unwrap_or(false);
            if !empty || std::fs::remove_dir(d).is_err() {
                break;
            }
        }
    }
}
