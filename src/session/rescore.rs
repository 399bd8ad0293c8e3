//! # Re-scoring a session from its persisted roll-outs, without simulating
//!
//! A PI² update depends only on the optimiser's state, the sampled parameters and their costs (Theodorou,
//! Buchli, Schaal, JMLR 2010, Table 1; the boolean cost of Stulp et al., ICRA 2011, Sec. IV). [`replay`]
//! rebuilds the session's optimiser from `config.resolved.toml` and `policy_initial.json`, and for every
//! update recorded in `rollouts/` draws the samples again (they must equal the recorded θ bit for bit),
//! applies the update with the recorded costs (its weights must equal the recorded ones, and after the last
//! update the mean must equal `policy_final.json`'s parameters), and applies the same update once more with
//! the costs re-scored by another success criterion: the distance in the palm below `criterion_mm` instead
//! of the paper's 3 mm. The re-scored update starts from the recorded state each time, so it says what
//! the criterion changes in each update (which roll-outs count, the weights, the step), not where a whole
//! session learned with it would have gone (its later samples would differ).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{
    initial_optimizer, policy_structure, rollouts, ConfigFileError, LearnConfig, SetupError,
};
use crate::grasp::{GraspPolicy, PolicyError};
use crate::optim::{Cost, OptimError};

/// Why a session could not be replayed: its files, or the first disagreement between them and the replay.
#[derive(Debug, thiserror::Error)]
pub enum RescoreError {
    /// The criterion is no positive distance.
    #[error("criterion {0} mm: expected a positive distance in millimetres")]
    Criterion(f64),
    /// `config.resolved.toml` could not be read.
    #[error(transparent)]
    Config(#[from] ConfigFileError),
    /// A policy file could not be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A policy file is not a policy.
    #[error("{}: {source}", path.display())]
    Policy {
        /// The file.
        path: PathBuf,
        /// Why.
        source: PolicyError,
    },
    /// The optimiser or the policy's structure could not be rebuilt.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// An update's roll-outs are missing though a later update's are recorded.
    #[error(
        "{} is missing, though update {later}'s roll-outs are recorded: the session's files are incomplete",
        file.display()
    )]
    Gap {
        /// The missing file.
        file: PathBuf,
        /// The later update recorded.
        later: usize,
    },
    /// An update's roll-outs are missing though the session finished.
    #[error(
        "{} is missing, though the session finished (policy_final.json, {updates} updates): the session's \
         files are incomplete",
        file.display()
    )]
    Unfinished {
        /// The missing file.
        file: PathBuf,
        /// The session's updates.
        updates: usize,
    },
    /// No roll-outs at all.
    #[error(
        "{} has no {}/ files: the session was run before roll-outs were recorded, or it has not made an \
         update yet",
        .0.display(),
        rollouts::ROLLOUTS_DIR
    )]
    NoRollouts(PathBuf),
    /// An update's roll-outs could not be read back.
    #[error(transparent)]
    Rollouts(#[from] rollouts::RolloutsError),
    /// The replayed optimiser could not draw its samples.
    #[error(transparent)]
    Sample(OptimError),
    /// Another number of roll-outs than the replay draws.
    #[error(
        "update {update}: {recorded} roll-outs recorded, the replayed optimiser draws {drawn}"
    )]
    Count {
        /// The update.
        update: usize,
        /// Roll-outs recorded.
        recorded: usize,
        /// Samples drawn.
        drawn: usize,
    },
    /// A recorded θ that is not the replayed sample.
    #[error(
        "update {update}, roll-out {rollout}: the recorded θ differs from the replayed sample (the files are \
         not this configuration's, or the code changed)"
    )]
    Theta {
        /// The update.
        update: usize,
        /// The roll-out (0-based).
        rollout: usize,
    },
    /// The update could not be applied (`rescored`: with the re-scored costs).
    #[error("update {update}{}: {source}", if *rescored { " (re-scored)" } else { "" })]
    Update {
        /// The update.
        update: usize,
        /// With the re-scored costs.
        rescored: bool,
        /// The optimiser's error.
        source: OptimError,
    },
    /// The replayed weights are not the recorded ones.
    #[error("update {0}: the replayed weights differ from the recorded ones")]
    Weights(usize),
}

/// One update, as recorded and as re-scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RescoreRow {
    /// The update (1-based).
    pub update: usize,
    /// Roll-outs in the update (K, with the re-executed ones).
    pub rollouts: usize,
    /// Successful roll-outs by the recorded cost.
    pub successes: usize,
    /// Successful roll-outs by the re-scored criterion.
    pub successes_rescored: usize,
    /// The recorded update was skipped (a tie: every roll-out cost the same; PI² and PI^BB only).
    pub skipped: bool,
    /// The re-scored update would have been skipped.
    pub skipped_rescored: bool,
    /// |δθ| of the recorded update, replayed.
    pub step_norm: f64,
    /// |δθ| of the re-scored update from the same state.
    pub step_norm_rescored: f64,
    /// Cosine between the two steps (NaN when either is zero).
    pub step_cosine: f64,
}

/// What [`replay`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Per update.
    pub rows: Vec<RescoreRow>,
    /// The replayed mean equals `policy_final.json`'s parameters (`None` when the session has no final
    /// policy: it was stopped).
    pub final_mean_agrees: Option<bool>,
}

/// Success under a criterion of `criterion_mm`: no fault before the verdict, and the object closer to its
/// planned place in the palm than the criterion (a lift fault, marked `lift:`, leaves the verdict).
pub(crate) fn success_at(row: &rollouts::RolloutRow, criterion_mm: f64) -> bool {
    let faulted = crate::grasp::Fault::from_text(&row.fault).is_some_and(|f| !f.in_lift());
    !faulted && row.relative_error_mm < criterion_mm
}

/// Replays the session in `dir` from its persisted roll-outs and re-scores every update with
/// `criterion_mm` (see the module documentation). An error names the first disagreement.
pub fn replay(dir: &Path, criterion_mm: f64) -> Result<Replay, RescoreError> {
    if !(criterion_mm.is_finite() && criterion_mm > 0.0) {
        return Err(RescoreError::Criterion(criterion_mm));
    }
    let config = LearnConfig::from_toml_file(&dir.join("config.resolved.toml"))?;
    let read_policy = |name: &str| -> Result<GraspPolicy, RescoreError> {
        let path = dir.join(name);
        let text = match crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT) {
            Ok(text) => text,
            Err(source) => return Err(RescoreError::Read { path, source }),
        };
        GraspPolicy::from_json(&text).map_err(|source| RescoreError::Policy { path, source })
    };
    let policy = read_policy("policy_initial.json")?;
    let structure = policy_structure(&policy)?;
    let mut optimizer = initial_optimizer(&config, &policy)?;
    let mut rows = Vec::new();
    for update in 1..=config.updates {
        let file = rollouts::update_file(dir, update);
        if !file.is_file() {
            // A gap (a later update recorded) or a finished session without this update is a missing
            // file, named; only an unfinished session ends here.
            let later =
                (update + 1..=config.updates).find(|&u| rollouts::update_file(dir, u).is_file());
            if let Some(later) = later {
                return Err(RescoreError::Gap { file, later });
            }
            if dir.join("policy_final.json").is_file() {
                return Err(RescoreError::Unfinished {
                    file,
                    updates: config.updates,
                });
            }
            if update == 1 {
                return Err(RescoreError::NoRollouts(dir.to_path_buf()));
            }
            break;
        }
        let recorded = rollouts::read(dir, update)?;
        let mut next = optimizer.clone();
        let samples = next.sample().map_err(RescoreError::Sample)?;
        if samples.len() != recorded.len() {
            return Err(RescoreError::Count {
                update,
                recorded: recorded.len(),
                drawn: samples.len(),
            });
        }
        let mut thetas = Vec::with_capacity(samples.len());
        for (k, (s, r)) in samples.iter().zip(&recorded).enumerate() {
            let theta = r.theta()?;
            if s.kind != r.kind || s.index != r.index || s.theta != theta {
                return Err(RescoreError::Theta { update, rollout: k });
            }
            thetas.push(theta);
        }
        let costs: Vec<Cost> = recorded.iter().map(|r| Cost::terminal(r.cost)).collect();
        let rescored: Vec<Cost> = recorded
            .iter()
            .map(|r| {
                Cost::terminal(if success_at(r, criterion_mm) {
                    0.0
                } else {
                    1.0
                })
            })
            .collect();
        let mut alternative = next.clone();
        let mean_before = next.mean().to_vec();
        let info = next
            .update(&thetas, &costs, Some(&structure))
            .map_err(|source| RescoreError::Update {
                update,
                rescored: false,
                source,
            })?;
        let recorded_weights: Option<Vec<f64>> = recorded.iter().map(|r| r.weight).collect();
        if info.weights != recorded_weights {
            return Err(RescoreError::Weights(update));
        }
        let step_of = |o: &crate::optim::Optimizer| -> Vec<f64> {
            o.mean()
                .iter()
                .zip(&mean_before)
                .map(|(a, b)| a - b)
                .collect()
        };
        let step = step_of(&next);
        let info_alt = alternative
            .update(&thetas, &rescored, Some(&structure))
            .map_err(|source| RescoreError::Update {
                update,
                rescored: true,
                source,
            })?;
        let step_alt = step_of(&alternative);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (n1, n2) = (norm(&step), norm(&step_alt));
        let dot: f64 = step.iter().zip(&step_alt).map(|(a, b)| a * b).sum();
        rows.push(RescoreRow {
            update,
            rollouts: recorded.len(),
            successes: recorded.iter().filter(|r| r.cost == 0.0).count(),
            successes_rescored: rescored.iter().filter(|c| c.total() == 0.0).count(),
            skipped: info.weights.is_none(),
            skipped_rescored: info_alt.weights.is_none(),
            step_norm: n1,
            step_norm_rescored: n2,
            step_cosine: if n1 > 0.0 && n2 > 0.0 {
                dot / (n1 * n2)
            } else {
                f64::NAN
            },
        });
        optimizer = next;
    }
    let final_mean_agrees =
        if dir.join("policy_final.json").is_file() && rows.len() == config.updates {
            Some(read_policy("policy_final.json")?.params() == optimizer.mean())
        } else {
            None
        };
    Ok(Replay {
        rows,
        final_mean_agrees,
    })
}
