//! A session folder's files: which they are, refusing a folder that holds others', removing them for
//! `--force`.

use super::error::FileError;
use std::path::{Path, PathBuf};

/// The folder of a session that holds the roll-out files (`super::rollouts` writes and reads them).
pub const ROLLOUTS_DIR: &str = "rollouts";

/// The files a session writes (anything else in its folder is someone else's).
pub const SESSION_FILES: [&str; 9] = [
    "config.resolved.toml",
    "policy_initial.json",
    "policy_final.json",
    "learning_curve.csv",
    "learning_curve.png",
    "evaluation.csv",
    "checkpoint.json",
    "validation.csv",
    "policy_selected.json",
];

/// Removes the files of a session in `dir` (for `--force`), the finished results first, so that a run
/// killed while removing leaves either the old session (unfinished, resumable) or nothing of it, never a
/// mix with the new run's files. Returns the files removed.
pub fn remove_session_files(dir: &Path) -> Result<Vec<PathBuf>, FileError> {
    let order = [
        "policy_selected.json",
        "validation.csv",
        "policy_final.json",
        "learning_curve.png",
        "checkpoint.json",
        "evaluation.csv",
        "learning_curve.csv",
        "policy_initial.json",
        "config.resolved.toml",
    ];
    debug_assert!(SESSION_FILES.iter().all(|f| order.contains(f)));
    let mut removed = Vec::new();
    // The roll-outs go with the curve they made (after the checkpoint, before the curve).
    let rollouts_at = order
        .iter()
        .position(|f| *f == "evaluation.csv")
        .unwrap_or(0);
    let mut paths: Vec<(PathBuf, bool)> = order.iter().map(|f| (dir.join(f), false)).collect();
    paths.insert(rollouts_at, (dir.join(ROLLOUTS_DIR), true));
    for (p, folder) in paths {
        let result = if folder {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        match result {
            Ok(()) => removed.push(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(FileError::Remove { path: p, source }),
        }
    }
    Ok(removed)
}

/// Whether `name`, an entry of a session folder, is one of a session's files (or its `rollouts/` folder).
pub fn is_session_entry(name: &str) -> bool {
    SESSION_FILES.contains(&name) || name == ROLLOUTS_DIR
}

/// Refuses an output folder holding files that are not a session's, unless `force`.
pub fn check_output_dir(dir: &Path, force: bool) -> Result<(), FileError> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(FileError::NotAFolder(dir.to_path_buf()));
    }
    let entries = std::fs::read_dir(dir).map_err(|source| FileError::Read {
        path: dir.to_path_buf(),
        source,
    })?;
    let foreign: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !is_session_entry(n) && !n.starts_with('.'))
        .collect();
    if !foreign.is_empty() && !force {
        return Err(FileError::Foreign {
            dir: dir.to_path_buf(),
            files: foreign,
        });
    }
    if dir.join("checkpoint.json").exists() && !force {
        return Err(FileError::HoldsSession(dir.to_path_buf()));
    }
    Ok(())
}

/// Writes a file of the session atomically; the error names it.
pub(super) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    crate::report::write_atomic(path, bytes).map_err(|source| FileError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes rows as a CSV file of the session (header from the row type), atomically; the error names it.
pub(super) fn write_rows<R: serde::Serialize>(path: &Path, rows: &[R]) -> Result<(), FileError> {
    let csv_error = |source: csv::Error| FileError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(csv_error)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv_error(csv::Error::from(e.into_error())))?;
    write_file(path, &bytes)
}
