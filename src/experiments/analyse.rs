//! # Analysis from files
//!
//! Every number an experiment publishes is computed here from the files in its folder: the CSVs the run
//! wrote, its `config.resolved.toml`, the committed session files (`sessions/<key>/evaluation.csv`,
//! `config.resolved.toml`, policies) and `run.toml`, which holds what only the run knew (its wall time, how
//! many sessions it reused, and notes such as whether `panels.png` could be drawn). `reproduce` calls
//! [`write_summary`] after its run; `pi2grasp analyse DIR` calls the same code on folders already written,
//! and rewrites the generated tables of a `README.md` in DIR: only the text between a line
//! `<!-- analyse:KEY begin -->` and the next `<!-- analyse:KEY end -->`, everything else as it was.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::{fig3, io, registry, write_file, ExperimentError, Result};

/// The file in an experiment folder holding what only the run knew.
pub const RUN_FILE: &str = "run.toml";

/// `run.toml`: what only the run knew.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// The experiment's wall time, s.
    pub wall_time_s: f64,
    /// Learning sessions that were already complete and reused rather than run.
    pub reused_sessions: usize,
    /// Lines the run adds to the summary before its scale line (e.g. whether `panels.png` was drawn).
    #[serde(default)]
    pub notes: Vec<String>,
}

impl RunRecord {
    /// Reads `dir/run.toml`.
    pub fn read(dir: &Path) -> Result<RunRecord> {
        let path = dir.join(RUN_FILE);
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| io(&path, e))?;
        toml::from_str(&text).map_err(|e| ExperimentError::BadResult {
            path,
            message: e.to_string(),
        })
    }

    /// Writes `dir/run.toml`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let text =
            toml::to_string_pretty(self).map_err(|e| ExperimentError::Setup(e.to_string()))?;
        write_file(&dir.join(RUN_FILE), text.as_bytes())
    }
}

/// An experiment's `config.resolved.toml`, read back.
#[derive(Debug, Clone, Deserialize)]
#[serde(bound = "T: DeserializeOwned")]
pub struct Resolved<T> {
    /// The experiment's name.
    pub experiment: String,
    /// Run at the `--quick` scale.
    pub quick: bool,
    /// The run's `--seeds`.
    pub seeds: Vec<u64>,
    /// The experiment file, as resolved (with `--quick` applied).
    pub config: T,
    /// Fig. 3's protocol, for the experiments that analyse its sessions.
    pub learning: Option<fig3::Config>,
}

impl<T: DeserializeOwned> Resolved<T> {
    /// Reads `dir/config.resolved.toml`.
    pub fn read(dir: &Path) -> Result<Resolved<T>> {
        let path = dir.join("config.resolved.toml");
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| io(&path, e))?;
        toml::from_str(&text).map_err(|e| ExperimentError::BadResult {
            path,
            message: e.to_string(),
        })
    }

    /// Fig. 3's protocol, which this experiment's file must carry.
    pub fn learning(&self, dir: &Path) -> Result<&fig3::Config> {
        self.learning
            .as_ref()
            .ok_or_else(|| ExperimentError::BadResult {
                path: dir.join("config.resolved.toml"),
                message: "no [learning] table (Fig. 3's protocol)".into(),
            })
    }
}

/// McNemar's test on paired binary outcomes `(first, second)` (same position, same seed): the discordant
/// counts (first succeeds and second fails, the reverse) and the exact p.
pub(crate) fn mcnemar(pairs: impl IntoIterator<Item = (bool, bool)>) -> (u64, u64, f64) {
    let (mut b, mut c) = (0, 0);
    for (x, y) in pairs {
        match (x, y) {
            (true, false) => b += 1,
            (false, true) => c += 1,
            _ => {}
        }
    }
    (b, c, crate::stats::mcnemar_exact(b, c))
}

/// The summary lines of experiment `name` from the files in `dir` (without the run's notes and scale line).
fn body(name: &str, dir: &Path) -> Result<Vec<String>> {
    registry::find(name)
        .ok_or_else(|| ExperimentError::UnknownName {
            name: name.to_string(),
        })?
        .summary(dir)
}

/// The text of `dir/summary.md` for experiment `name`, from the files in `dir`.
pub fn summary_text(name: &str, dir: &Path) -> Result<String> {
    let mut lines = body(name, dir)?;
    let resolved: Resolved<toml::Value> = Resolved::read(dir)?;
    let run = RunRecord::read(dir)?;
    for note in &run.notes {
        lines.push(String::new());
        lines.push(note.clone());
    }
    lines.push(String::new());
    lines.push(format!(
        "Scale: {}; --seeds {:?}; wall time of this run {:.1} s{}.",
        if resolved.quick {
            "`--quick` (smoke test, not the paper's scale)"
        } else {
            "the experiment file's `[scale]`"
        },
        resolved.seeds,
        run.wall_time_s,
        match run.reused_sessions {
            0 => String::new(),
            n => format!(" ({n} learning sessions were already complete and reused)"),
        }
    ));
    Ok(lines.join("\n") + "\n")
}

/// Writes `dir/summary.md` for experiment `name` from the files in `dir`.
pub fn write_summary(name: &str, dir: &Path) -> Result<()> {
    let text = summary_text(name, dir)?;
    write_file(&dir.join("summary.md"), text.as_bytes())
}

/// The experiment folders under `root` (those of the [registry](registry::REGISTRY) that hold a
/// `config.resolved.toml`).
pub fn experiment_folders(root: &Path) -> Vec<(&'static str, std::path::PathBuf)> {
    registry::names()
        .into_iter()
        .map(|n| (n, root.join(n)))
        .filter(|(_, d)| d.join("config.resolved.toml").is_file())
        .collect()
}

/// The generated tables of `root/README.md`, by key, from the experiment folders under `root`. A key whose
/// experiment folder is missing is left out (its block in the README is then left as it is).
pub fn readme_tables(root: &Path) -> Result<Vec<(String, String)>> {
    super::claims::tables(root)
}

/// `text` with the block between `<!-- analyse:KEY begin -->` and `<!-- analyse:KEY end -->` replaced by
/// `tables`' text of KEY, for every KEY in `tables` that `text` marks. A begin marker without its end
/// marker, or a key marked twice, is an error naming it.
pub fn rewrite_marked(
    text: &str,
    tables: &[(String, String)],
) -> std::result::Result<String, String> {
    let mut out = String::with_capacity(text.len());
    let mut lines = text.split_inclusive('\n');
    let mut seen: Vec<String> = Vec::new();
    while let Some(line) = lines.next() {
        out.push_str(line);
        let Some(key) = marker(line, "begin") else {
            continue;
        };
        if seen.contains(&key) {
            return Err(format!("analyse:{key} is marked twice"));
        }
        seen.push(key.clone());
        let mut old = String::new();
        let mut closed = None;
        for inner in lines.by_ref() {
            if marker(inner, "end").as_deref() == Some(key.as_str()) {
                closed = Some(inner);
                break;
            }
            old.push_str(inner);
        }
        let Some(end) = closed else {
            return Err(format!(
                "<!-- analyse:{key} begin --> has no <!-- analyse:{key} end -->"
            ));
        };
        match tables.iter().find(|(k, _)| *k == key) {
            Some((_, t)) => {
                out.push_str(t);
                if !t.ends_with('\n') {
                    out.push('\n');
                }
            }
            None => out.push_str(&old),
        }
        out.push_str(end);
    }
    Ok(out)
}

/// The key of a line `<!-- analyse:KEY begin -->` (or `end`).
fn marker(line: &str, which: &str) -> Option<String> {
    let t = line.trim();
    let inner = t.strip_prefix("<!-- analyse:")?.strip_suffix("-->")?.trim();
    let key = inner.strip_suffix(which)?.trim();
    (!key.is_empty() && !key.contains(' ')).then(|| key.to_string())
}

/// The text `root/README.md` should hold: its generated tables rewritten from the files under `root`.
pub fn readme_text(root: &Path) -> Result<String> {
    let path = root.join("README.md");
    let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
        .map_err(|e| io(&path, e))?;
    let tables = readme_tables(root)?;
    rewrite_marked(&text, &tables).map_err(|message| ExperimentError::BadResult { path, message })
}

#[cfg(test)]
mod tests {
    use super::rewrite_marked;

    #[test]
    fn only_marked_blocks_change() {
        let text = "prose 1\n<!-- analyse:a begin -->\nold a\n<!-- analyse:a end -->\nprose 2\n\
                    <!-- analyse:b begin -->\nold b\n<!-- analyse:b end -->\n";
        let new = rewrite_marked(text, &[("a".into(), "new a\nline 2\n".into())]).unwrap();
        assert_eq!(
            new,
            "prose 1\n<!-- analyse:a begin -->\nnew a\nline 2\n<!-- analyse:a end -->\nprose 2\n\
             <!-- analyse:b begin -->\nold b\n<!-- analyse:b end -->\n"
        );
        assert!(rewrite_marked("<!-- analyse:a begin -->\nx\n", &[]).is_err());
        assert!(rewrite_marked(
            "<!-- analyse:a begin -->\n<!-- analyse:a end -->\n<!-- analyse:a begin -->\n<!-- analyse:a end -->\n",
            &[]
        )
        .is_err());
    }
}
