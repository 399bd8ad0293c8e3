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
    pub learning: Option<protocol::Config>,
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
    pub fn learning(&self, dir: &Path) -> Result<&protocol::Config> {
        self.learning
            .as_ref()
            .ok_or_else(|| ExperimentError::BadResult {
                path: dir.join("config.resolved.toml"),
                message: "no [learning] table (Fig. 3's protocol)".into(),
            })
    }
}

#[derive(Serialize)]
struct ResolvedOut<'a, T: Serialize> {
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
        experiment: name,
        quick: ctx.opts.quick,
        seeds: &ctx.opts.seeds,
        config,
        learning,
    };
    let text = toml::to_string_pretty(&r).map_err(|e| ExperimentError::Setup(e.to_string()))?;
    write_file(&ctx.dir.join("config.resolved.toml"), text.as_bytes())
}
