//! # A session's exploration roll-outs, persisted per update
//!
//! Every PI² update is a pure function of the optimiser's state, the K sampled parameter vectors and their
//! costs (Theodorou, Buchli, Schaal, JMLR 2010; for this task Stulp et al., ICRA 2011, Sec. III). So that a
//! session can be re-scored, replayed and checked without simulating (as dmpbbo's learning sessions can:
//! Stulp & Raiola, *DmpBbo*, JOSS 2019), the session writes, after update u, the file
//! `rollouts/update_<u>.csv` with one row per roll-out of that update: its kind and index, the parameters θ
//! it ran, what the simulation returned (the 3 mm verdict, the error behind it, the lift, a fault) and its
//! cost, and the weight the update gave it. θ is written as `;`-separated shortest round-trip decimals, so it
//! reads back bit for bit.
//!
//! Size: 20 roll-outs × 102 parameters are about 45 kB per update (1.3 MB for a 30-update session); the
//! committed `results/` leave them out (`.gitignore`, as checkpoints), a session folder one runs has them.
//!
//! A file is written whole and atomically, once per update; a resumed session writes the updates after its
//! checkpoint again, byte for byte the same (the roll-outs are a function of the seed).

use super::error::FileError;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::grasp::task::GraspOutcome;
use crate::optim::{RolloutKind, UpdateReport};

pub use super::output::ROLLOUTS_DIR;

/// The file of update `update` (1-based) in `dir`, a session folder.
pub fn update_file(dir: &Path, update: usize) -> PathBuf {
    dir.join(ROLLOUTS_DIR)
        .join(format!("update_{update:03}.csv"))
}

/// One exploration (or re-executed) roll-out of an update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RolloutRow {
    /// The update these roll-outs made (1-based; its mean is the one `evaluation.csv` has at this update).
    pub update: usize,
    /// `exploration` (new noise) or `reuse` (one of the previous update's best, re-executed).
    pub kind: RolloutKind,
    /// Index within its kind.
    pub index: usize,
    /// Object offset from its nominal position along x, m.
    pub object_dx: f64,
    /// Object offset along y, m.
    pub object_dy: f64,
    /// The paper's 3 mm criterion.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN if the roll-out faulted).
    pub relative_error_mm: f64,
    /// Why the roll-out could not be completed, if it could not (empty otherwise).
    pub fault: String,
    /// Its total cost (the boolean cost: 1 for a failed grasp).
    pub cost: f64,
    /// The weight P_k the update gave it (empty when the update was skipped on a tie or was not recorded).
    pub weight: Option<f64>,
    /// The parameters θ + ε it ran, `;`-separated.
    pub theta: String,
}

impl RolloutRow {
    /// θ, parsed.
    pub fn theta(&self) -> Result<Vec<f64>, RolloutsError> {
        self.theta
            .split(';')
            .map(|x| {
                x.parse::<f64>().map_err(|source| RolloutsError::Theta {
                    entry: x.to_owned(),
                    source,
                })
            })
            .collect()
    }
}

/// The rows of a report's exploration roll-outs (empty for update 0).
pub(crate) fn rows_of(report: &UpdateReport<GraspOutcome>) -> Vec<RolloutRow> {
    let weights = report.update_info.as_ref().and_then(|i| i.weights.as_ref());
    report
        .exploration
        .iter()
        .enumerate()
        .map(|(k, r)| RolloutRow {
            update: report.update,
            kind: r.kind,
            index: r.index,
            object_dx: r.outcome.object_dx,
            object_dy: r.outcome.object_dy,
            success: r.outcome.success,
            relative_error_mm: r.outcome.relative_error_mm,
            fault: crate::grasp::Fault::text_of(&r.outcome.fault),
            cost: r.cost.total(),
            weight: weights.and_then(|w| w.get(k).copied()),
            theta: r
                .theta
                .iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(";"),
        })
        .collect()
}

/// Writes the report's roll-outs to their update file in the session folder `dir` (nothing for update 0).
pub fn write(dir: &Path, report: &UpdateReport<GraspOutcome>) -> Result<(), FileError> {
    let rows = rows_of(report);
    if rows.is_empty() {
        return Ok(());
    }
    let path = update_file(dir, report.update);
    let folder = dir.join(ROLLOUTS_DIR);
    std::fs::create_dir_all(&folder).map_err(|source| FileError::Create {
        path: folder,
        source,
    })?;
    super::output::write_rows(&path, &rows)
}

/// Reads the roll-outs of update `update` of the session folder `dir`.
pub fn read(dir: &Path, update: usize) -> Result<Vec<RolloutRow>, RolloutsError> {
    let path = update_file(dir, update);
    let text = match crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT) {
        Ok(text) => text,
        Err(source) => return Err(RolloutsError::Read { path, source }),
    };
    let mut rows = Vec::new();
    for (i, r) in csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .enumerate()
    {
        let row: RolloutRow = match r {
            Ok(row) => row,
            Err(source) => {
                return Err(RolloutsError::Row {
                    path,
                    row: i + 1,
                    source,
                })
            }
        };
        if row.update != update {
            return Err(RolloutsError::OtherUpdate {
                path,
                row: i + 1,
                found: row.update,
                update,
            });
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(RolloutsError::Empty(path));
    }
    Ok(rows)
}

/// Why an update's roll-outs file could not be read back.
#[derive(Debug, thiserror::Error)]
pub enum RolloutsError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A row is not a roll-out.
    #[error("{}: row {row}: {source}", path.display())]
    Row {
        /// The file.
        path: PathBuf,
        /// The row (1-based, after the header).
        row: usize,
        /// The CSV reader's error.
        source: csv::Error,
    },
    /// A row of another update.
    #[error("{}: row {row} is of update {found}, not {update}", path.display())]
    OtherUpdate {
        /// The file.
        path: PathBuf,
        /// The row (1-based).
        row: usize,
        /// The update it names.
        found: usize,
        /// The update the file is of.
        update: usize,
    },
    /// No rows.
    #[error("{}: no roll-outs", .0.display())]
    Empty(PathBuf),
    /// A θ entry that is no number.
    #[error("θ entry {entry:?}: {source}")]
    Theta {
        /// The entry.
        entry: String,
        /// The parser's error.
        source: std::num::ParseFloatError,
    },
}
