//! # An experiment's record: `config.resolved.toml` and `run.toml`
//!
//! What a run leaves beside its CSVs so that [`super::analyse`] can redo every number from the folder
//! alone: the resolved experiment file (with `--quick` applied, the seeds, and for the experiments that
//! analyse Fig. 3's sessions its protocol), and what only the run knew (wall time, reused sessions, notes).

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::common::{io, write_file, Ctx, ExperimentError, Result};
use super::protocol;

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
        let text = toml::to_string_pretty(self)?;
        write_file(&dir.join(RUN_FILE), text.as_bytes())
    }
}

/// The version of `config.resolved.toml` this build writes: 2 since the experiment files' `[quick]`
/// values became an overlay of the file's own keys (no `quick` or `quick_*` keys in `config`). A file
/// without `record` is version 1 and is read by dropping those keys ([`Resolved::read`]).
pub const RECORD_VERSION: i64 = 2;

/// An experiment's `config.resolved.toml`, read back.
#[derive(Debug, Clone, Deserialize)]
#[serde(bound = "T: DeserializeOwned")]
pub struct Resolved<T> {
    /// The version of the record ([`RECORD_VERSION`]; absent in version 1).
    #[serde(default = "first_version")]
    pub record: i64,
    /// The experiment's name.
    pub experiment: String,
    /// Run at the `--quick` scale.
    pub quick: bool,
    /// The run's `--seeds`.
    pub seeds: Vec<u64>,
    /// The experiment file, as resolved (with `--quick` applied).
    pub config: T,
    /// Fig. 3's protocol, for the experiments that analyse its sessions.
    pub learning: Option<protocol::Config>,
}

impl<T: DeserializeOwned> Resolved<T> {
    /// Reads `dir/config.resolved.toml`, of any version up to [`RECORD_VERSION`].
    pub fn read(dir: &Path) -> Result<Resolved<T>> {
        let path = dir.join("config.resolved.toml");
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| io(&path, e))?;
        let bad = |message: String| ExperimentError::BadResult {
            path: path.clone(),
            message,
        };
        let mut table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| bad(e.to_string()))?;
        let version = table
            .get("record")
            .map_or(Some(1), |v| v.as_integer())
            .ok_or_else(|| bad("record: expected an integer version".into()))?;
        match version {
            1 => {
                for key in ["config", "learning"] {
                    if let Some(toml::Value::Table(t)) = table.get_mut(key) {
                        t.retain(|k, _| k != "quick" && !k.starts_with("quick_"));
                    }
                }
            }
            RECORD_VERSION => {}
            v => {
                return Err(bad(format!(
                    "record = {v}: this build reads versions 1 to {RECORD_VERSION} (written by a newer pi2grasp?)"
                )))
            }
        }
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| bad(e.message().to_string()))
    }

    /// Fig. 3's protocol, which this experiment's file must carry.
    pub fn learning(&self, dir: &Path) -> Result<&protocol::Config> {
        self.learning
            .as_ref()
            .ok_or_else(|| ExperimentError::BadResult {
                path: dir.join("config.resolved.toml"),
                message: "no [learning] table (Fig. 3's protocol)".into(),
            })
    }
}

fn first_version() -> i64 {
    1
}

#[derive(Serialize)]
struct ResolvedOut<'a, T: Serialize> {
    record: i64,
    experiment: &'a str,
    quick: bool,
    seeds: &'a [u64],
    config: &'a T,
    #[serde(skip_serializing_if = "Option::is_none")]
    learning: Option<&'a protocol::Config>,
}

pub(crate) fn write_resolved<T: Serialize>(
    ctx: &Ctx,
    name: &str,
    config: &T,
    learning: Option<&protocol::Config>,
) -> Result<()> {
    let r = ResolvedOut {
        record: RECORD_VERSION,
        experiment: name,
        quick: ctx.opts.quick,
        seeds: &ctx.opts.seeds,
        config,
        learning,
    };
    let text = toml::to_string_pretty(&r)?;
    write_file(&ctx.dir.join("config.resolved.toml"), text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::Resolved;
    use crate::experiments::protocol;

    #[test]
    fn a_record_of_version_1_reads_and_an_unknown_version_is_refused() {
        // The committed Fig. 3 record is version 1 (its config has `quick` and `quick_fresh_positions`).
        let committed = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results/fig3");
        let text = std::fs::read_to_string(committed.join("config.resolved.toml")).unwrap();
        assert!(!text.contains("record =") && text.contains("quick_fresh_positions"));
        let r = Resolved::<protocol::Config>::read(&committed).unwrap();
        assert_eq!((r.record, r.config.fresh_positions), (1, 100));
        let dir = tempfile::tempdir().unwrap();
        let write = |t: &str| std::fs::write(dir.path().join("config.resolved.toml"), t).unwrap();
        // The same file as version 2 is refused: its `quick` keys are no longer settings.
        write(&format!("record = 2\n{text}"));
        let e = Resolved::<protocol::Config>::read(dir.path())
            .unwrap_err()
            .to_string();
        assert!(e.contains("quick"), "{e}");
        write(&format!("record = 3\n{text}"));
        let e = Resolved::<protocol::Config>::read(dir.path())
            .unwrap_err()
            .to_string();
        assert!(e.contains("record = 3"), "{e}");
    }
}
