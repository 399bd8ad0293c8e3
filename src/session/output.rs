//! A session folder's files: which they are, refusing a folder that holds others', removing them for
//! `--force`.

use std::path::{Path, PathBuf};

use super::rollouts;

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
pub fn remove_session_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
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
    paths.insert(rollouts_at, (dir.join(rollouts::ROLLOUTS_DIR), true));
    for (p, folder) in paths {
        let result = if folder {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        match result {
            Ok(()) => removed.push(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(format!(
                    "removing the old session's {} (--force): {e}",
                    p.display()
                ))
            }
        }
    }
    Ok(removed)
}

/// Whether `name`, an entry of a session folder, is one of a session's files (or its `rollouts/` folder).
pub fn is_session_entry(name: &str) -> bool {
    SESSION_FILES.contains(&name) || name == rollouts::ROLLOUTS_DIR
}

/// Refuses an output folder holding files that are not a session's, unless `force`.
pub fn check_output_dir(dir: &Path, force: bool) -> Result<(), String> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(format!(
            "output path {} exists and is not a folder",
            dir.display()
        ));
    }
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let foreign: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !is_session_entry(n) && !n.starts_with('.'))
        .collect();
    if !foreign.is_empty() && !force {
        return Err(format!(
            "output folder {} holds files that are not a pi2grasp session's ({}); choose another --out or pass --force",
            dir.display(),
            foreign.join(", ")
        ));
    }
    if dir.join("checkpoint.json").exists() && !force {
        return Err(format!(
            "output folder {} already holds a session; continue it with --resume {} or pass --force to start over",
            dir.display(),
            dir.display()
        ));
    }
    Ok(())
}
