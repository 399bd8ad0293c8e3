//! A session's `checkpoint.json`: the whole optimiser state and the curve so far, with a format tag, a
//! checksum of its payload, and the digests of the configuration and the initial policy it belongs to.
//! [`SessionCheckpoint`] is the session's [`Checkpointer`]: the runner saves through it, by default after
//! every update (`learn --checkpoint-every N` saves every N-th update and always the last).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{fnv1a, ConfigFileError, LearnConfig};
use super::rows::{CurveRow, EvaluationRow, SessionRows};
use crate::grasp::task::GraspOutcome;
use crate::optim::{Checkpointer, ObserverError, Optimizer, UpdateReport};
use crate::report::write_atomic;

/// The `format` tag of checkpoints.
pub const CHECKPOINT_FORMAT: &str = "pi2grasp-checkpoint-v3";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Checkpoint {
    format: String,
    /// FNV-1a 64 of `payload`, hex.
    checksum: String,
    /// The serialised [`CheckpointPayload`] (a JSON string).
    payload: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckpointPayload {
    /// [`LearnConfig::digest`] of the session's configuration.
    config_digest: String,
    /// The configuration's TOML text, `updates` left out (to name what differs when the digests disagree).
    config: String,
    /// FNV-1a 64 of `policy_initial.json` (as [`GraspPolicy::to_json`] writes it).
    policy_digest: String,
    optimizer: Optimizer,
    rows: Vec<CurveRow>,
    evaluations: Vec<EvaluationRow>,
}

/// Why a checkpoint could not be written, or is refused on a resume: the file, its format and checksum,
/// another session's configuration or initial policy, or an inconsistency within it. `--force` starts over.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// `checkpoint.json` could not be read or written (the message names it).
    #[error("checkpoint: {0}")]
    File(#[source] std::io::Error),
    /// The payload could not be serialised.
    #[error("serialising the checkpoint: {0}")]
    Serialise(#[source] serde_json::Error),
    /// The checkpoint could not be serialised.
    #[error("{0}")]
    Json(#[source] serde_json::Error),
    /// The file is not a checkpoint (not its JSON).
    #[error("{} is not a valid checkpoint: {source}", path.display())]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// A checkpoint of another format (another pi2grasp version).
    #[error(
        "{}: checkpoint format '{shown}', expected '{CHECKPOINT_FORMAT}' (a checkpoint of another \
         pi2grasp version cannot be resumed; start over with --force)",
        path.display()
    )]
    Format {
        /// The file.
        path: PathBuf,
        /// Its format tag (at most 40 characters shown).
        shown: String,
    },
    /// The payload's checksum does not match.
    #[error("{}: checksum mismatch, the checkpoint is corrupted", path.display())]
    Checksum {
        /// The file.
        path: PathBuf,
    },
    /// The payload is not a checkpoint's.
    #[error("{}: bad checkpoint payload: {source}", path.display())]
    Payload {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// The checkpoint is of another configuration than the folder's.
    #[error(
        "{} belongs to another configuration (digest {found}) than {} (digest {expected}): {differences}; \
         refusing to mix two sessions (start over with --force, or resume the session the checkpoint came from)",
        path.display(),
        config_file.display()
    )]
    OtherConfig {
        /// The checkpoint.
        path: PathBuf,
        /// Its configuration's digest.
        found: String,
        /// The folder's `config.resolved.toml`.
        config_file: PathBuf,
        /// That file's digest.
        expected: String,
        /// The settings that differ.
        differences: String,
    },
    /// The checkpoint is of another initial policy than the folder's.
    #[error(
        "{} belongs to another initial policy (digest {found}) than {} (digest {expected}); refusing to mix two sessions",
        path.display(),
        policy_file.display()
    )]
    OtherPolicy {
        /// The checkpoint.
        path: PathBuf,
        /// Its policy's digest.
        found: String,
        /// The folder's `policy_initial.json`.
        policy_file: PathBuf,
        /// That file's digest.
        expected: String,
    },
    /// The checkpoint contradicts itself or its configuration (its optimiser, rows, evaluations).
    #[error("{}: inconsistent checkpoint: {what}", path.display())]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What does not agree, in a sentence.
        what: String,
    },
}

/// What binds a checkpoint to its session folder.
pub(super) struct Binding {
    config_digest: String,
    config: String,
    policy_digest: String,
}

impl Binding {
    pub(super) fn new(config: &LearnConfig, policy_json: &str) -> Result<Binding, ConfigFileError> {
        let text = config.identity_toml()?;
        Ok(Binding {
            config_digest: fnv1a(text.as_bytes()),
            config: text,
            policy_digest: fnv1a(policy_json.as_bytes()),
        })
    }
}

fn save_checkpoint(
    dir: &Path,
    binding: &Binding,
    optimizer: &Optimizer,
    rows: &[CurveRow],
    evaluations: &[EvaluationRow],
) -> Result<(), CheckpointError> {
    let payload = crate::report::json::to_string(&CheckpointPayload {
        config_digest: binding.config_digest.clone(),
        config: binding.config.clone(),
        policy_digest: binding.policy_digest.clone(),
        optimizer: optimizer.clone(),
        rows: rows.to_vec(),
        evaluations: evaluations.to_vec(),
    })
    .map_err(CheckpointError::Serialise)?;
    let ck = Checkpoint {
        format: CHECKPOINT_FORMAT.into(),
        checksum: fnv1a(payload.as_bytes()),
        payload,
    };
    let text = serde_json::to_string(&ck).map_err(CheckpointError::Json)?;
    write_atomic(&dir.join("checkpoint.json"), text.as_bytes()).map_err(CheckpointError::File)
}

/// The dotted keys whose values differ between two TOML texts (at most 6, for a message).
fn toml_differences(a: &str, b: &str) -> String {
    fn flat(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flat(&key, x, out);
                }
            }
            // Arrays by element (`uncertainty.components[0].weight`), so a nested setting is named.
            toml::Value::Array(xs) if !xs.is_empty() => {
                for (i, x) in xs.iter().enumerate() {
                    flat(&format!("{prefix}[{i}]"), x, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    // Long values are clipped for the message only (they are compared whole).
    let clip = |text: String| {
        if text.chars().count() > 40 {
            text.chars().take(40).collect::<String>() + "…"
        } else {
            text
        }
    };
    let parse = |t: &str| {
        let mut out = Vec::new();
        if let Ok(v) = t.parse::<toml::Table>() {
            flat("", &toml::Value::Table(v), &mut out);
        }
        out
    };
    let (fa, fb) = (parse(a), parse(b));
    let get = |f: &[(String, String)], k: &str| {
        f.iter()
            .find(|(x, _)| x == k)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| "(absent)".into())
    };
    let mut keys: Vec<&String> = fa.iter().chain(&fb).map(|(k, _)| k).collect();
    keys.sort();
    keys.dedup();
    let diffs: Vec<String> = keys
        .into_iter()
        .filter(|k| get(&fa, k) != get(&fb, k))
        .map(|k| {
            format!(
                "{k} = {} in the checkpoint, {} in the folder",
                clip(get(&fa, k)),
                clip(get(&fb, k))
            )
        })
        .collect();
    let n = diffs.len();
    let mut shown: Vec<String> = diffs.into_iter().take(6).collect();
    if n > 6 {
        shown.push(format!("and {} more", n - 6));
    }
    shown.join("; ")
}

/// Checks that a loaded checkpoint belongs to `config` and `policy` and is consistent in itself.
fn check_checkpoint(
    path: &Path,
    p: &CheckpointPayload,
    config: &LearnConfig,
    binding: &Binding,
    n_params: usize,
) -> Result<(), CheckpointError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    // A checkpoint of an earlier version may spell the same configuration otherwise (it recorded
    // `optimizer.n_rollouts`, or a Gaussian as an `[uncertainty]` table): its text as this version writes it.
    let respelled = LearnConfig::from_toml_str(&p.config).and_then(|c| c.identity_toml());
    let legacy = respelled
        .as_ref()
        .is_ok_and(|text| fnv1a(text.as_bytes()) == binding.config_digest);
    if p.config_digest != binding.config_digest && !legacy {
        // The settings that differ, each as this version spells it.
        let recorded = respelled.as_deref().unwrap_or(&p.config);
        return Err(CheckpointError::OtherConfig {
            path: path.to_path_buf(),
            found: p.config_digest.clone(),
            config_file: dir.join("config.resolved.toml"),
            expected: binding.config_digest.clone(),
            differences: toml_differences(recorded, &binding.config),
        });
    }
    if p.policy_digest != binding.policy_digest {
        return Err(CheckpointError::OtherPolicy {
            path: path.to_path_buf(),
            found: p.policy_digest.clone(),
            policy_file: dir.join("policy_initial.json"),
            expected: binding.policy_digest.clone(),
        });
    }
    let bad = |what: String| {
        Err(CheckpointError::Inconsistent {
            path: path.to_path_buf(),
            what,
        })
    };
    let (k, e) = (config.rollouts, config.eval_positions);
    let o = &p.optimizer;
    if o.config().n_rollouts != k {
        return bad(format!(
            "its optimiser draws {} roll-outs per update, the configuration {k}",
            o.config().n_rollouts
        ));
    }
    if o.seed() != config.seed {
        return bad(format!(
            "its optimiser's seed is {}, the configuration's {}",
            o.seed(),
            config.seed
        ));
    }
    if o.n_params() != n_params || o.mean().len() != n_params {
        return bad(format!(
            "{} parameters, the initial policy has {n_params}",
            o.mean().len()
        ));
    }
    if p.rows.is_empty() {
        return bad("no learning-curve rows".into());
    }
    if p.rows.len() > config.updates + 1 {
        return bad(format!(
            "{} learning-curve rows, more than the {} updates + 1 of the configuration",
            p.rows.len(),
            config.updates
        ));
    }
    let last = p.rows.len() - 1;
    if o.update_index() != last {
        return bad(format!(
            "its optimiser has applied {} updates, its learning curve has {} rows",
            o.update_index(),
            p.rows.len()
        ));
    }
    let rate_ok = |x: f64| (0.0..=1.0).contains(&x);
    for (i, r) in p.rows.iter().enumerate() {
        if r.update != i {
            return bad(format!(
                "learning-curve row {i} is numbered update {}",
                r.update
            ));
        }
        if r.rollouts != i * k {
            return bad(format!(
                "update {i} counts {} roll-outs, expected {i} × {k}",
                r.rollouts
            ));
        }
        let expl_ok = match r.exploration_success_rate {
            None => i == 0,
            Some(x) => i > 0 && rate_ok(x),
        } && r.exploration_lift_rate().is_none_or(rate_ok);
        if !(rate_ok(r.success_rate) && rate_ok(r.lift_success_rate) && expl_ok) {
            return bad(format!(
                "update {i} has a success rate outside [0, 1] or misplaced"
            ));
        }
        if r.faulted_rollouts > e + k {
            return bad(format!(
                "update {i} has {} faulted roll-outs, more than E + K = {}",
                r.faulted_rollouts,
                e + k
            ));
        }
    }
    if o.n_rollouts() != p.rows[last].rollouts {
        return bad(format!(
            "its optimiser used {} roll-outs, its learning curve {}",
            o.n_rollouts(),
            p.rows[last].rollouts
        ));
    }
    if p.evaluations.len() != p.rows.len() * e {
        return bad(format!(
            "{} evaluation rows, expected {} updates × E = {e}",
            p.evaluations.len(),
            p.rows.len()
        ));
    }
    for (j, ev) in p.evaluations.iter().enumerate() {
        if ev.update != j / e || ev.position != j % e {
            return bad(format!(
                "evaluation row {j} is (update {}, position {}), expected ({}, {})",
                ev.update,
                ev.position,
                j / e,
                j % e
            ));
        }
    }
    Ok(())
}

type Restored = (Optimizer, Vec<CurveRow>, Vec<EvaluationRow>);

fn load_checkpoint(
    dir: &Path,
    config: &LearnConfig,
    binding: &Binding,
    n_params: usize,
) -> Result<Restored, CheckpointError> {
    let path = dir.join("checkpoint.json");
    let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
        .map_err(CheckpointError::File)?;
    let ck: Checkpoint =
        serde_json::from_str(&text).map_err(|source| CheckpointError::NotACheckpoint {
            path: path.clone(),
            source,
        })?;
    if ck.format != CHECKPOINT_FORMAT {
        let mut shown: String = ck.format.chars().take(40).collect();
        if shown.len() < ck.format.len() {
            shown.push('…');
        }
        return Err(CheckpointError::Format { path, shown });
    }
    if fnv1a(ck.payload.as_bytes()) != ck.checksum {
        return Err(CheckpointError::Checksum { path });
    }
    let p: CheckpointPayload =
        crate::report::json::from_str(&ck.payload).map_err(|source| CheckpointError::Payload {
            path: path.clone(),
            source,
        })?;
    check_checkpoint(&path, &p, config, binding, n_params)?;
    Ok((p.optimizer, p.rows, p.evaluations))
}

/// The session's checkpointer: `checkpoint.json` in the session folder, holding the optimiser and the rows it
/// has recorded (the same rows the folder's CSV files hold, up to the saved update).
pub(super) struct SessionCheckpoint<'a> {
    dir: &'a Path,
    config: &'a LearnConfig,
    binding: &'a Binding,
    /// The initial policy's number of parameters (a loaded optimiser must have as many).
    n_params: usize,
    /// The rows recorded so far (after [`Checkpointer::load`], those of the checkpoint).
    pub(super) rows: SessionRows,
}

impl<'a> SessionCheckpoint<'a> {
    /// The checkpoint of the session in `dir`, whose recorded rows start as `rows`.
    pub(super) fn new(
        dir: &'a Path,
        config: &'a LearnConfig,
        binding: &'a Binding,
        n_params: usize,
        rows: SessionRows,
    ) -> Self {
        SessionCheckpoint {
            dir,
            config,
            binding,
            n_params,
            rows,
        }
    }
}

impl Checkpointer<GraspOutcome> for SessionCheckpoint<'_> {
    fn record(&mut self, report: &UpdateReport<GraspOutcome>) -> Result<(), ObserverError> {
        self.rows.push(report);
        Ok(())
    }

    fn save(&mut self, optimizer: &Optimizer) -> Result<(), ObserverError> {
        save_checkpoint(
            self.dir,
            self.binding,
            optimizer,
            &self.rows.curve,
            &self.rows.evaluations,
        )
        .map_err(|e| Box::new(e) as ObserverError)
    }

    /// The folder's checkpoint, checked against the session ([`load_checkpoint`]); its rows replace the
    /// recorded ones. `None` when the folder has none.
    fn load(&mut self) -> Result<Option<Optimizer>, ObserverError> {
        if !self.dir.join("checkpoint.json").exists() {
            return Ok(None);
        }
        let (optimizer, curve, evaluations) =
            load_checkpoint(self.dir, self.config, self.binding, self.n_params)
                .map_err(|e| Box::new(e) as ObserverError)?;
        self.rows.curve = curve;
        self.rows.evaluations = evaluations;
        Ok(Some(optimizer))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The refusals read as the text errors they replaced did, word for word.
    #[test]
    fn a_refused_checkpoint_says_why_as_before() {
        let path = PathBuf::from("s/checkpoint.json");
        let other = CheckpointError::OtherConfig {
            path: path.clone(),
            found: "aa".into(),
            config_file: PathBuf::from("s/config.resolved.toml"),
            expected: "bb".into(),
            differences: "seed (1 here, 2 there)".into(),
        };
        assert_eq!(
            other.to_string(),
            "s/checkpoint.json belongs to another configuration (digest aa) than s/config.resolved.toml \
             (digest bb): seed (1 here, 2 there); refusing to mix two sessions (start over with --force, or \
             resume the session the checkpoint came from)"
        );
        let format = CheckpointError::Format {
            path: path.clone(),
            shown: "v0".into(),
        };
        assert_eq!(
            format.to_string(),
            format!(
                "s/checkpoint.json: checkpoint format 'v0', expected '{CHECKPOINT_FORMAT}' (a checkpoint of \
                 another pi2grasp version cannot be resumed; start over with --force)"
            )
        );
        let bad = CheckpointError::Inconsistent {
            path,
            what: "no learning-curve rows".into(),
        };
        assert_eq!(
            bad.to_string(),
            "s/checkpoint.json: inconsistent checkpoint: no learning-curve rows"
        );
    }
}
