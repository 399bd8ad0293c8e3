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

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{initial_optimizer, policy_structure, rollouts, LearnConfig};
use crate::grasp::GraspPolicy;
use crate::optim::Cost;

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
pub fn success_at(row: &rollouts::RolloutRow, criterion_mm: f64) -> bool {
    let faulted = crate::grasp::Fault::from_text(&row.fault).is_some_and(|f| !f.in_lift());
    !faulted && row.relative_error_mm < criterion_mm
}

/// Replays the session in `dir` from its persisted roll-outs and re-scores every update with
/// `criterion_mm` (see the module documentation). An error names the first disagreement.
pub fn replay(dir: &Path, criterion_mm: f64) -> Result<Replay, String> {
    if !(criterion_mm.is_finite() && criterion_mm > 0.0) {
        return Err(format!(
            "criterion {criterion_mm} mm: expected a positive distance in millimetres"
        ));
    }
    let config = LearnConfig::from_toml_file(&dir.join("config.resolved.toml"))?;
    let read_policy = |name: &str| -> Result<GraspPolicy, String> {
        let path = dir.join(name);
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        GraspPolicy::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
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
            if let Some(u) = later {
                return Err(format!(
                    "{} is missing, though update {u}'s roll-outs are recorded: the session's files are \
                     incomplete",
                    file.display()
                ));
            }
            if dir.join("policy_final.json").is_file() {
                return Err(format!(
                    "{} is missing, though the session finished (policy_final.json, {} updates): the \
                     session's files are incomplete",
                    file.display(),
                    config.updates
                ));
            }
            if update == 1 {
                return Err(format!(
                    "{} has no {}/ files: the session was run before roll-outs were recorded, or it has \
                     not made an update yet",
                    dir.display(),
                    rollouts::ROLLOUTS_DIR
                ));
            }
            break;
        }
        let recorded = rollouts::read(dir, update)?;
        let mut next = optimizer.clone();
        let samples = next.sample().map_err(|e| e.to_string())?;
        if samples.len() != recorded.len() {
            return Err(format!(
                "update {update}: {} roll-outs recorded, the replayed optimiser draws {}",
                recorded.len(),
                samples.len()
            ));
        }
        let mut thetas = Vec::with_capacity(samples.len());
        for (k, (s, r)) in samples.iter().zip(&recorded).enumerate() {
            let theta = r.theta()?;
            if s.kind != r.kind || s.index != r.index || s.theta != theta {
                return Err(format!(
                    "update {update}, roll-out {k}: the recorded θ differs from the replayed sample (the \
                     files are not this configuration's, or the code changed)"
                ));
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
            .map_err(|e| format!("update {update}: {e}"))?;
        let recorded_weights: Option<Vec<f64>> = recorded.iter().map(|r| r.weight).collect();
        if info.weights != recorded_weights {
            return Err(format!(
                "update {update}: the replayed weights differ from the recorded ones"
            ));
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
            .map_err(|e| format!("update {update} (re-scored): {e}"))?;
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
