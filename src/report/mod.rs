//! # Reports: the crate's files
//!
//! Atomic file writes (a hidden temporary file beside the target, synced, then renamed, so nothing
//! half-written is ever presented as a result; the temporary is removed on every error path, and
//! [`sweep_temporaries`] removes those a killed run left behind), bounded reads of input files
//! ([`read_text_limited`]), JSON that keeps NaN and infinity ([`json`]), the output-folder lock ([`lock`]),
//! and the checks `plot` applies to the CSVs it reads ([`validate`]). The figures are `charts`'
//! and the statistics [`crate::stats`]'; both write their PNGs through [`temp_path`] and
//! [`finish_temporary`].
//!
//! Every error of these functions names the file and what was being done with it.

pub mod json;
pub mod lock;
pub mod validate;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The size limit of a TOML or JSON input file (configurations, policies, grasps, checkpoints): 16 MiB.
pub const TEXT_LIMIT: u64 = 16 << 20;
/// The size limit of a CSV file read by `plot`: 64 MiB.
pub(crate) const CSV_LIMIT: u64 = 64 << 20;
/// The size limit of an MJCF model file: 64 MiB.
pub const MODEL_LIMIT: u64 = 64 << 20;

/// The hidden temporary file beside `path` that [`write_atomic`] and the figure writers use:
/// `.NAME.tmp`, or `.NAME.tmp.png` for a PNG (the image encoder goes by the extension).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = if name.ends_with(".png") {
        format!(".{name}.tmp.png")
    } else {
        format!(".{name}.tmp")
    };
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => dir.join(tmp),
        None => PathBuf::from(tmp),
    }
}

/// Whether a file name is one of the temporary files of [`temp_path`] (or the visible `NAME.tmp.png` that
/// earlier versions used for figures).
pub fn is_temporary(name: &str) -> bool {
    (name.starts_with('.') && name.ends_with(".tmp")) || name.ends_with(".tmp.png")
}

fn named(path: &Path, what: &str, e: std::io::Error) -> std::io::Error {
    std::io::Error::new(e.kind(), format!("{what} {}: {e}", path.display()))
}

/// Writes `contents` to `path` atomically: a hidden temporary file in the same directory, synced, then
/// renamed over `path`. On any error the temporary file is removed and the error names `path`.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    write_through(&temp_path(path), false, path, contents)
}

/// Writes `contents` to `tmp` (created anew when `create_new`), syncs it, renames it over `path` and syncs
/// the folder; on any error `tmp` is removed and the error names `path`.
fn write_through(
    tmp: &Path,
    create_new: bool,
    path: &Path,
    contents: &[u8],
) -> std::io::Result<()> {
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create(!create_new)
            .truncate(!create_new)
            .create_new(create_new)
            .open(tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(tmp);
        return Err(named(path, "writing", e));
    }
    // Make the rename itself durable (best effort: not every file system can sync a directory).
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        sync_dir(dir);
    }
    Ok(())
}

/// A temporary file beside `path` that no other process uses: `.NAME.<pid>-<n>.tmp`, with `n` counting
/// this process's calls, so that two runs writing the same file at once never share one (what
/// [`write_atomic_unique`] uses; [`is_temporary`] knows it, so [`sweep_temporaries`] removes it).
pub fn unique_temp_path(path: &Path) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = format!(".{name}.{}-{n}.tmp", std::process::id());
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => dir.join(tmp),
        None => PathBuf::from(tmp),
    }
}

/// [`write_atomic`] through a [`unique_temp_path`]: for files that two processes may write at once
/// (`check`'s reports), where a shared temporary name would let one rename the other's half-written file.
pub fn write_atomic_unique(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    write_through(&unique_temp_path(path), true, path, contents)
}

/// Writes several files as a set: each to its hidden temporary file, all synced, then all renamed; if any
/// write or rename fails, every temporary file and every file of the set already renamed is removed, so
/// the folder holds either the whole new set or none of it (the caller removes old files of the set
/// before, as `--force` does). Errors name the file.
pub fn write_set_atomic(files: &[(PathBuf, Vec<u8>)]) -> std::io::Result<()> {
    write_set_through(files, temp_path)
}

/// [`write_set_atomic`] through [`unique_temp_path`]s: a set of files that two processes may write at once
/// (`check`'s JSON and JUnit reports).
pub fn write_set_atomic_unique(files: &[(PathBuf, Vec<u8>)]) -> std::io::Result<()> {
    write_set_through(files, unique_temp_path)
}

fn write_set_through(
    files: &[(PathBuf, Vec<u8>)],
    temp: fn(&Path) -> PathBuf,
) -> std::io::Result<()> {
    let temps: Vec<PathBuf> = files.iter().map(|(p, _)| temp(p)).collect();
    let remove_temps = || {
        for t in &temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for ((path, contents), tmp) in files.iter().zip(&temps) {
        let written = (|| {
            let mut f = std::fs::File::create(tmp)?;
            f.write_all(contents)?;
            f.sync_all()
        })();
        if let Err(e) = written {
            remove_temps();
            return Err(named(path, "writing", e));
        }
    }
    for (k, ((path, _), tmp)) in files.iter().zip(&temps).enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            for (done, _) in &files[..k] {
                let _ = std::fs::remove_file(done);
            }
            remove_temps();
            return Err(named(path, "writing", e));
        }
    }
    for dir in files
        .iter()
        .filter_map(|(p, _)| p.parent().filter(|d| !d.as_os_str().is_empty()))
    {
        sync_dir(dir);
    }
    Ok(())
}

/// Makes a rename in `dir` durable (best effort: not every file system can sync a directory).
fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Why a file drawn into a temporary could not be put in place ([`finish_temporary`]): the drawing
/// failed, with the drawer's own error, or the drawn file could not be written into place.
#[derive(Debug, thiserror::Error)]
pub enum DrawnFileError<E: std::fmt::Display + std::fmt::Debug> {
    /// The drawing failed.
    #[error("drawing {}: {cause}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// What the drawer reported.
        cause: E,
    },
    /// The drawn file could not be synced or renamed into place.
    #[error("writing {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// Finishes a file that a writer (an image encoder) produced at `tmp`, the [`temp_path`] of `path`: syncs
/// it and renames it over `path` if `result` is `Ok` (then syncs the folder, as [`write_atomic`] does), and
/// removes it otherwise (or when the sync or the rename fails). Errors name `path`.
pub fn finish_temporary<E: std::fmt::Display + std::fmt::Debug>(
    tmp: &Path,
    path: &Path,
    result: Result<(), E>,
) -> Result<(), DrawnFileError<E>> {
    let result = result
        .map_err(|cause| DrawnFileError::Draw {
            path: path.to_path_buf(),
            cause,
        })
        .and_then(|_| {
            std::fs::File::open(tmp)
                .and_then(|f| f.sync_all())
                .and_then(|_| std::fs::rename(tmp, path))
                .map_err(|source| DrawnFileError::Write {
                    path: path.to_path_buf(),
                    source,
                })
        });
    match &result {
        Err(_) => {
            let _ = std::fs::remove_file(tmp);
        }
        Ok(()) => {
            if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                sync_dir(dir);
            }
        }
    }
    result
}

/// Reads a text file of at most `limit` bytes, refusing (naming the file and the limit) a larger one, one
/// that never ends (`/dev/zero`), or one that is not UTF-8.
pub fn read_text_limited(path: &Path, limit: u64) -> std::io::Result<String> {
    refuse_pipe(path)?;
    let f = std::fs::File::open(path).map_err(|e| named(path, "cannot read", e))?;
    let mut bytes = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| named(path, "cannot read", e))?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "{} is larger than the {} MiB limit for this kind of input",
                path.display(),
                limit >> 20
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "{} is not UTF-8 text (byte {})",
                path.display(),
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Refuses a named pipe (FIFO) or a socket before it is opened: opening one for reading waits for a writer
/// that may never come.
fn refuse_pipe(path: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::FileTypeExt;
    if let Ok(m) = std::fs::metadata(path) {
        let kind = m.file_type();
        if kind.is_fifo() || kind.is_socket() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "{} is a {}, not a regular file (refused: reading it could wait forever)",
                    path.display(),
                    if kind.is_fifo() {
                        "named pipe (FIFO)"
                    } else {
                        "socket"
                    }
                ),
            ));
        }
    }
    Ok(())
}

/// Checks that `path` is a regular file of at most `limit` bytes (for files handed to a C parser, such as
/// MuJoCo's, which would read a device or a huge file without end).
pub fn check_file_size(path: &Path, limit: u64) -> std::io::Result<()> {
    let m = std::fs::metadata(path).map_err(|e| named(path, "cannot read", e))?;
    if !m.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{} is not a regular file", path.display()),
        ));
    }
    if m.len() > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "{} is {} MiB, larger than the {} MiB limit",
                path.display(),
                m.len() >> 20,
                limit >> 20
            ),
        ));
    }
    Ok(())
}

/// Removes the temporary files ([`is_temporary`]) in `dir` and its subfolders down to `depth` levels: the
/// leftovers of a run that was killed while writing. Call it only while holding the folder's
/// [`lock`](lock::OutputLock), when no other writer can be in the middle of a write. Returns what it
/// removed.
pub fn sweep_temporaries(dir: &Path, depth: usize) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return removed;
    };
    let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let path = e.path();
        let Ok(kind) = e.file_type() else { continue };
        if kind.is_dir() {
            if depth > 0 {
                removed.extend(sweep_temporaries(&path, depth - 1));
            }
        } else if is_temporary(&e.file_name().to_string_lossy())
            && std::fs::remove_file(&path).is_ok()
        {
            removed.push(path);
        }
    }
    removed
}
