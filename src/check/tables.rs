//! The success rates a result folder holds, read from its CSV files as cells.
//!
//! Every `.csv` file under the folder (recursively, hidden files and folders skipped, at most
//! [`MAX_DEPTH`] levels) is read as one of two kinds, by its header; others are not compared:
//! - **Trial tables**: one row per roll-out, with a boolean `success` (and `lift`) column and a trial id
//!   column (`trial`, `position` or `index`): a `learn` session's `evaluation.csv` (`update,position,…`),
//!   `eval`'s `eval.csv`, `uncertainty/positions.csv`, `finger_swap/trials.csv`. The object's place
//!   (`object_x`, `object_y`, `object_yaw_deg`, `dx_m`, `dy_m`, `dx_cm`, `dy_cm`, `yaw_deg`) is kept per
//!   trial, so that two runs on the same positions are compared pair by pair.
//! - **Count tables**: one row per evaluated policy, with a `trials` column and rates whose names end in
//!   `success_rate` (`success_rate`, `lift_success_rate`): `fig3/fresh.csv`, `table1/table1_per_seed.csv`,
//!   `fig6/cells.csv`, `optimizers/fresh.csv`, `uncertainty/results.csv`, `objects/objects.csv`. Each rate
//!   times `trials` must be a whole number of successes.
//!
//! In both, the remaining columns (other than measurements such as `relative_error_mm`, `fault`, `faults`,
//! `failures` and other `_rate` columns) form the cell's key (`update=3`, `alpha_deg=45.0 seed=1
//! policy=learned`). A cell is named by its file's path relative to the folder, its key and its outcome.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::CheckError;
use crate::report::{read_text_limited, CSV_LIMIT};

/// Deepest folder level searched below a result folder (`results/fig3/sessions/<key>/` is 3).
pub const MAX_DEPTH: usize = 6;

/// Trial id columns of a trial table.
const TRIAL_COLUMNS: [&str; 3] = ["trial", "position", "index"];
/// Columns giving the object's place in a trial.
const PLACE_COLUMNS: [&str; 8] = [
    "object_x",
    "object_y",
    "object_yaw_deg",
    "dx_m",
    "dy_m",
    "dx_cm",
    "dy_cm",
    "yaw_deg",
];
/// Boolean outcome columns of a trial table.
const OUTCOME_COLUMNS: [&str; 2] = ["success", "lift"];
/// Measurements, never part of a key.
const MEASUREMENT_COLUMNS: [&str; 13] = [
    "relative_error_mm",
    "fault",
    "faults",
    "failures",
    "frame_times",
    "trials",
    "rollouts",
    "faulted_rollouts",
    "n_seeds",
    "ci95_low",
    "ci95_high",
    "paper",
    "mean_error_mm",
];

/// One roll-out of a trial table.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Its id within the cell (the value of the trial id column).
    pub id: String,
    /// The object's place (the place columns present, in `PLACE_COLUMNS` order).
    pub place: Vec<f64>,
    /// The outcome.
    pub success: bool,
}

/// What a cell holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcomes {
    /// Every roll-out, in file order.
    Trials(Vec<Trial>),
    /// Only the count of successes of n.
    Counts {
        /// Successes.
        successes: u64,
        /// Trials.
        n: u64,
    },
}

impl Outcomes {
    /// (successes, n).
    pub fn counts(&self) -> (u64, u64) {
        match self {
            Outcomes::Trials(t) => (
                t.iter().filter(|t| t.success).count() as u64,
                t.len() as u64,
            ),
            Outcomes::Counts { successes, n } => (*successes, *n),
        }
    }
}

/// One success rate of a result folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The file, relative to the folder, `/`-separated.
    pub file: String,
    /// The key, `column=value` pairs separated by spaces (empty for a file of one cell).
    pub key: String,
    /// The outcome column (`success`, `lift`, `success_rate`, `lift_success_rate`, …).
    pub outcome: String,
    /// Its data.
    pub data: Outcomes,
}

impl Cell {
    /// The cell's name: file, key and outcome.
    pub fn name(&self) -> String {
        if self.key.is_empty() {
            format!("{} {}", self.file, self.outcome)
        } else {
            format!("{} {} {}", self.file, self.key, self.outcome)
        }
    }
}

/// What [`read_cells`] found in a result folder.
#[derive(Debug, Default)]
pub struct FolderCells {
    /// The cells, by name.
    pub cells: BTreeMap<String, Cell>,
    /// The CSV files that were not compared (relative paths).
    pub skipped: Vec<String>,
    /// Of those, the tables of success with a header and no rows (nothing evaluated).
    pub empty: Vec<String>,
}

/// The cells of the result folder `root`, by name, and the CSV files that were not compared.
pub fn read_cells(root: &Path) -> Result<FolderCells, CheckError> {
    let mut cells = BTreeMap::new();
    let mut skipped = Vec::new();
    let mut empty = Vec::new();
    for (rel, path) in csv_files(root)? {
        let text = read_text_limited(&path, CSV_LIMIT).map_err(|e| CheckError::Folder {
            path: root.join(&rel).display().to_string(),
            reason: e.to_string(),
        })?;
        let found = cells_of(&rel, &text).map_err(|(line, reason)| CheckError::Format {
            file: root.join(&rel).display().to_string(),
            line,
            reason,
        })?;
        if found.is_empty() {
            if is_table_header(&text) && text.lines().skip(1).all(|l| l.trim().is_empty()) {
                empty.push(rel.clone());
            }
            skipped.push(rel);
        }
        for c in found {
            cells.insert(c.name(), c);
        }
    }
    Ok(FolderCells {
        cells,
        skipped,
        empty,
    })
}

/// Whether a CSV text's header is that of a trial table or a count table.
fn is_table_header(text: &str) -> bool {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    reader.headers().is_ok_and(|h| {
        let header: Vec<String> = h.iter().map(|s| s.trim().to_string()).collect();
        table_kind(&header).is_some()
    })
}

/// The two kinds of tables a check compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TableKind {
    /// One row per roll-out.
    Trials,
    /// One row per evaluated policy, with `trials` and rates.
    Counts,
}

/// A rate column of a count table (the exploration's rate is not an evaluation's).
fn is_rate_column(h: &str) -> bool {
    h.ends_with("success_rate") && h != "exploration_success_rate"
}

/// The kind of table a header makes, if any (see the module documentation).
fn table_kind(header: &[String]) -> Option<TableKind> {
    let has = |name: &str| header.iter().any(|h| h == name);
    if has("success") && TRIAL_COLUMNS.iter().any(|c| has(c)) {
        Some(TableKind::Trials)
    } else if has("trials") && header.iter().any(|h| is_rate_column(h)) {
        Some(TableKind::Counts)
    } else {
        None
    }
}

/// The files [`read_cells`] reads under `root`, as canonical paths (symbolic links resolved): what a
/// check's reports must never be written over.
pub fn input_files(root: &Path) -> Result<Vec<PathBuf>, CheckError> {
    Ok(csv_files(root)?.into_iter().map(|(_, p)| p).collect())
}

/// The `.csv` files under `root`, each real file once: as (its path relative to `root`, `/`-separated;
/// its canonical path), sorted by the relative path. Symbolic links are followed, but a link to a folder
/// that is being read already (`latest -> .`) is not, and a file reached by several paths is read under
/// the one with the fewest components (then the first in byte order), so that each success rate is one
/// cell, whatever links the folder holds.
fn csv_files(root: &Path) -> Result<Vec<(String, PathBuf)>, CheckError> {
    let meta = std::fs::metadata(root).map_err(|e| CheckError::Folder {
        path: root.display().to_string(),
        reason: e.to_string(),
    })?;
    if !meta.is_dir() {
        return Err(CheckError::Folder {
            path: root.display().to_string(),
            reason: "not a folder".into(),
        });
    }
    let canonical = std::fs::canonicalize(root).map_err(|e| CheckError::Folder {
        path: root.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut found = Vec::new();
    list_csv(root, &mut vec![canonical], "", 0, &mut found)?;
    // One relative path per real file: the shortest, then the first.
    let mut by_file: BTreeMap<PathBuf, String> = BTreeMap::new();
    let rank = |rel: &str| (rel.matches('/').count(), rel.to_string());
    for (rel, real) in found {
        match by_file.get(&real) {
            Some(kept) if rank(kept) <= rank(&rel) => {}
            _ => {
                by_file.insert(real, rel);
            }
        }
    }
    let mut files: Vec<(String, PathBuf)> = by_file.into_iter().map(|(p, r)| (r, p)).collect();
    files.sort();
    Ok(files)
}

/// Lists the `.csv` files of `dir` (the real folder at the top of `open`, the folders being read, and
/// `rel` below the root) into `out`, recursing down to [`MAX_DEPTH`].
fn list_csv(
    dir: &Path,
    open: &mut Vec<PathBuf>,
    rel: &str,
    depth: usize,
    out: &mut Vec<(String, PathBuf)>,
) -> Result<(), CheckError> {
    let entries = std::fs::read_dir(dir).map_err(|e| CheckError::Folder {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let path = entry.path();
        let sub = if rel.is_empty() {
            name.clone()
        } else {
            format!("{rel}/{name}")
        };
        if path.is_dir() {
            // A session's exploration roll-outs are noisy samples, not evaluations of a policy.
            if name == crate::session::rollouts::ROLLOUTS_DIR || depth >= MAX_DEPTH {
                continue;
            }
            let Ok(real) = std::fs::canonicalize(&path) else {
                continue;
            };
            // A link back to a folder being read would count its files again (and again).
            if open.contains(&real) {
                continue;
            }
            open.push(real);
            let listed = list_csv(&path, open, &sub, depth + 1, out);
            open.pop();
            listed?;
        } else if path.is_file() && name.ends_with(".csv") {
            let real = std::fs::canonicalize(&path).map_err(|e| CheckError::Folder {
                path: path.display().to_string(),
                reason: e.to_string(),
            })?;
            out.push((sub, real));
        }
    }
    Ok(())
}

fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// The cells of one CSV file `rel` with contents `text`; an error is (line, reason).
fn cells_of(rel: &str, text: &str) -> Result<Vec<Cell>, (usize, String)> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| (1, e.to_string()))?
        .iter()
        .map(|s| s.trim().to_string())
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let trial_col = TRIAL_COLUMNS.iter().find_map(|c| col(c));
    let Some(kind) = table_kind(&header) else {
        return Ok(Vec::new());
    };
    let is_trials = kind == TableKind::Trials;
    let rate_cols: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| is_rate_column(h))
        .map(|(i, _)| i)
        .collect();
    let place_cols: Vec<usize> = PLACE_COLUMNS.iter().filter_map(|c| col(c)).collect();
    let outcome_cols: Vec<usize> = OUTCOME_COLUMNS.iter().filter_map(|c| col(c)).collect();
    let key_cols: Vec<usize> = (0..header.len())
        .filter(|&i| {
            let h = header[i].as_str();
            !MEASUREMENT_COLUMNS.contains(&h)
                && !h.ends_with("_rate")
                && Some(i) != trial_col
                && (!is_trials || (!place_cols.contains(&i) && !outcome_cols.contains(&i)))
        })
        .collect();
    // Keyed by (key, outcome column), in first-seen order of keys.
    let mut groups: BTreeMap<(String, usize), Cell> = BTreeMap::new();
    let mut seen_ids: BTreeMap<(String, usize), std::collections::BTreeSet<String>> =
        BTreeMap::new();
    for (r, record) in reader.records().enumerate() {
        let line = r + 2;
        let record = record.map_err(|e| (line, e.to_string()))?;
        let field = |i: usize| record.get(i).unwrap_or("").trim();
        let key = key_cols
            .iter()
            .map(|&i| format!("{}={}", header[i], field(i)))
            .collect::<Vec<_>>()
            .join(" ");
        if is_trials {
            let tc = trial_col.unwrap_or(0);
            let id = field(tc).to_string();
            let place = place_cols
                .iter()
                .map(|&i| {
                    field(i).parse::<f64>().map_err(|_| {
                        (
                            line,
                            format!("column {}: {:?} is not a number", header[i], field(i)),
                        )
                    })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            for &oc in &outcome_cols {
                let success = parse_bool(field(oc)).ok_or_else(|| {
                    (
                        line,
                        format!(
                            "column {}: {:?} is not true or false",
                            header[oc],
                            field(oc)
                        ),
                    )
                })?;
                let g = (key.clone(), oc);
                if !seen_ids.entry(g.clone()).or_default().insert(id.clone()) {
                    return Err((
                        line,
                        format!("{} {id} appears twice for {key:?}", header[tc]),
                    ));
                }
                let cell = groups.entry(g).or_insert_with(|| Cell {
                    file: rel.to_string(),
                    key: key.clone(),
                    outcome: header[oc].clone(),
                    data: Outcomes::Trials(Vec::new()),
                });
                if let Outcomes::Trials(t) = &mut cell.data {
                    t.push(Trial {
                        id: id.clone(),
                        place: place.clone(),
                        success,
                    });
                }
            }
        } else {
            let tc = col("trials").unwrap_or(0);
            let n: u64 = field(tc).parse().map_err(|_| {
                (
                    line,
                    format!("column trials: {:?} is not a count", field(tc)),
                )
            })?;
            for &rc in &rate_cols {
                let text = field(rc);
                let rate: f64 = text.parse().map_err(|_| {
                    (
                        line,
                        format!("column {}: {text:?} is not a number", header[rc]),
                    )
                })?;
                if rate.is_nan() || text.is_empty() || n == 0 {
                    continue; // not measured (written as NaN on purpose)
                }
                if !(0.0..=1.0).contains(&rate) {
                    return Err((
                        line,
                        format!(
                            "column {}: {rate} is not a rate (a success rate lies in 0..1)",
                            header[rc]
                        ),
                    ));
                }
                let k = (rate * n as f64).round();
                if (k - rate * n as f64).abs() > 1e-6 * n as f64 {
                    return Err((
                        line,
                        format!(
                            "column {}: {rate} of {n} trials is not a whole number of successes",
                            header[rc]
                        ),
                    ));
                }
                let g = (key.clone(), rc);
                if groups.contains_key(&g) {
                    return Err((line, format!("the row {key:?} appears twice")));
                }
                groups.insert(
                    g,
                    Cell {
                        file: rel.to_string(),
                        key: key.clone(),
                        outcome: header[rc].clone(),
                        data: Outcomes::Counts {
                            successes: k as u64,
                            n,
                        },
                    },
                );
            }
        }
    }
    Ok(groups.into_values().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluation_csv_gives_a_trial_cell_per_update_and_outcome() {
        let text = "update,position,object_x,object_y,success,relative_error_mm,lift,fault\n\
                    0,0,0.5,0.1,true,1.0,true,\n0,1,0.5,0.2,false,9.0,false,\n\
                    1,0,0.5,0.1,true,1.0,false,\n1,1,0.5,0.2,true,2.0,true,\n";
        let cells = cells_of("s/evaluation.csv", text).unwrap();
        assert_eq!(cells.len(), 4);
        let names: Vec<String> = cells.iter().map(|c| c.name()).collect();
        assert!(names.contains(&"s/evaluation.csv update=1 success".to_string()));
        let c = cells
            .iter()
            .find(|c| c.name() == "s/evaluation.csv update=0 success");
        let c = c.unwrap();
        assert_eq!(c.data.counts(), (1, 2));
        let Outcomes::Trials(t) = &c.data else {
            panic!("a trial table")
        };
        assert_eq!(t[1].id, "1");
        assert_eq!(t[1].place, vec![0.5, 0.2]);
    }

    #[test]
    fn fresh_csv_gives_count_cells_and_refuses_fractions() {
        let text = "alpha_deg,seed,policy,trials,success_rate,lift_success_rate\n\
                    45.0,1,initial,100,0.76,0.97\n45.0,1,learned,100,1.0,NaN\n";
        let cells = cells_of("fig3/fresh.csv", text).unwrap();
        assert_eq!(cells.len(), 3, "the NaN rate is not a cell");
        let c = &cells
            .iter()
            .find(|c| c.key.contains("initial") && c.outcome == "success_rate");
        assert_eq!(c.unwrap().data.counts(), (76, 100));
        assert_eq!(c.unwrap().key, "alpha_deg=45.0 seed=1 policy=initial");
        let bad = "policy,trials,success_rate\nx,3,0.5\n";
        let e = cells_of("f.csv", bad).unwrap_err();
        assert_eq!(e.0, 2);
        assert!(e.1.contains("whole number"), "{}", e.1);
        // A rate outside 0..1 is named as such, not as a fraction of the trials.
        let e = cells_of("f.csv", "policy,trials,success_rate\nx,2,1.5\n").unwrap_err();
        assert!(e.1.contains("1.5 is not a rate"), "{}", e.1);
        // A table without trials or successes is not compared.
        assert!(cells_of("t.csv", "a,b\n1,2\n").unwrap().is_empty());
    }

    #[test]
    fn a_repeated_trial_is_an_error() {
        let text = "trial,object_x,object_y,success\n0,0.5,0.1,true\n0,0.5,0.1,false\n";
        let e = cells_of("eval.csv", text).unwrap_err();
        assert_eq!(e.0, 3);
    }
}
