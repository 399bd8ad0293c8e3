//! # The session's result, chosen on held-out draws
//!
//! With a boolean cost and few successful exploration roll-outs, a PI² update follows the mean noise of a
//! handful of lucky draws: over a session the mean can take a random walk away from a grasp that worked
//! (issue 36: the object benchmark's cone frustum, grasped from 45° above, 0.56 → 0.16 on fresh positions
//! for one seed). A session with `select_draws = N` therefore hands over the better of its two ends: after
//! the last update it rolls its initial and its final policy out at the same `N` positions drawn from its
//! uncertainty on a stream of their own ([`SELECTION_STREAM`], neither the roll-outs', the evaluation's nor
//! the fresh check's), writes them to `validation.csv`, and writes `policy_selected.json`: the final policy,
//! unless it succeeds (by the session's criterion) at fewer of those positions than the initial one. This
//! is model selection on a held-out set, as early stopping on a validation set does (L. Prechelt,
//! *Early stopping — but when?*, Neural Networks: Tricks of the Trade, 1998); the positions the session
//! reports on afterwards (`learn --fresh`, the benchmark's fresh positions) are other draws again, so the
//! reported rate of the selected policy is not biased by the choice.

use super::error::{FileError, SelectionError};
use super::output::{write_file, write_rows};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::config::LearnConfig;
use super::fresh::paired_rollouts;
use crate::grasp::policy::GraspPolicy;
use crate::grasp::task::{GraspOutcome, SuccessCriterion};
use crate::grasp::{Fault, ObjectOffset};

/// The stream of the selection's positions (the fresh check uses `u64::MAX − 1`, the evaluation positions
/// `u64::MAX`, roll-outs count up from 0).
pub const SELECTION_STREAM: u64 = u64::MAX - 2;

/// The file of the selection's roll-outs, in the session folder.
pub(crate) const VALIDATION_FILE: &str = "validation.csv";

/// The policy the selection hands over, in the session folder.
pub(crate) const SELECTED_POLICY_FILE: &str = "policy_selected.json";

/// One roll-out of `validation.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationRow {
    /// `initial` or `final`.
    pub policy: String,
    /// The position's index (the same positions for both policies).
    pub index: usize,
    /// The object's offset from its nominal position, cm.
    pub dx_cm: f64,
    /// The object's offset from its nominal position, cm.
    pub dy_cm: f64,
    /// The 3 mm verdict.
    pub success: bool,
    /// Picked up: lifted and held.
    pub lift: bool,
    /// Why the roll-out faulted (empty if it did not).
    pub fault: String,
}

/// Which end of the session [`select`] handed over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// The final policy (it succeeds at least as often as the initial one).
    Final,
    /// The initial policy (the final one succeeds less often).
    Initial,
}

impl Choice {
    /// `final` or `initial`.
    pub fn name(&self) -> &'static str {
        match self {
            Choice::Final => "final",
            Choice::Initial => "initial",
        }
    }
}

/// The successes of the initial and of the final policy in `rows`, by `criterion`.
pub fn successes(rows: &[ValidationRow], criterion: SuccessCriterion) -> (usize, usize) {
    let count = |p: &str| {
        rows.iter()
            .filter(|r| r.policy == p)
            .filter(|r| match criterion {
                SuccessCriterion::Planned => r.success,
                SuccessCriterion::Pickup => r.lift,
            })
            .count()
    };
    (count("initial"), count("final"))
}

/// The choice `rows` (a `validation.csv`) make: the final policy unless it has fewer successes.
pub fn choose(rows: &[ValidationRow], criterion: SuccessCriterion) -> Choice {
    let (i, f) = successes(rows, criterion);
    if f < i {
        Choice::Initial
    } else {
        Choice::Final
    }
}

/// The rows of the `validation.csv` in the session folder `dir` (the error names the file).
pub fn read_validation(dir: &Path) -> Result<Vec<ValidationRow>, FileError> {
    let path = dir.join(VALIDATION_FILE);
    csv::Reader::from_path(&path)
        .and_then(|mut r| r.deserialize().collect())
        .map_err(|source| FileError::Csv { path, source })
}

/// The choice the `validation.csv` in `dir` makes ([`choose`]).
pub(crate) fn read_choice(dir: &Path, criterion: SuccessCriterion) -> Result<Choice, FileError> {
    Ok(choose(&read_validation(dir)?, criterion))
}

fn rows_of(
    policy: &str,
    offsets: &[ObjectOffset],
    outcomes: &[GraspOutcome],
) -> Vec<ValidationRow> {
    offsets
        .iter()
        .zip(outcomes)
        .enumerate()
        .map(|(index, (o, r))| ValidationRow {
            policy: policy.into(),
            index,
            dx_cm: o.dx * 100.0,
            dy_cm: o.dy * 100.0,
            success: r.success,
            lift: r.lift,
            fault: Fault::text_of(&r.fault),
        })
        .collect()
}

/// Rolls `initial` and `last` out at the session's `select_draws` held-out positions, writes
/// `validation.csv` and then `policy_selected.json` into `dir` (each whole or not at all), and returns the
/// choice. Nothing is written when `select_draws` is 0.
pub fn select(
    config: &LearnConfig,
    dir: &Path,
    initial: &GraspPolicy,
    last: &GraspPolicy,
) -> Result<Option<Choice>, SelectionError> {
    let n = config.select_draws;
    if n == 0 {
        return Ok(None);
    }
    let (offsets, a, b) = paired_rollouts(config, initial, last, n, SELECTION_STREAM)?;
    let mut rows = rows_of("initial", &offsets, &a);
    rows.extend(rows_of("final", &offsets, &b));
    write_rows(&dir.join(VALIDATION_FILE), &rows)?;
    let choice = choose(&rows, config.success);
    let chosen = match choice {
        Choice::Final => last,
        Choice::Initial => initial,
    };
    let json = chosen.to_json()?;
    write_file(&dir.join(SELECTED_POLICY_FILE), json.as_bytes())?;
    Ok(Some(choice))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(policy: &str, index: usize, success: bool, lift: bool) -> ValidationRow {
        ValidationRow {
            policy: policy.into(),
            index,
            dx_cm: 0.0,
            dy_cm: 0.0,
            success,
            lift,
            fault: String::new(),
        }
    }

    #[test]
    fn the_final_policy_is_kept_unless_it_succeeds_less_often() {
        let pickup = SuccessCriterion::Pickup;
        let planned = SuccessCriterion::Planned;
        // Initial: 2 pick-ups, 0 at 3 mm; final: 1 pick-up, 2 at 3 mm.
        let rows = [
            row("initial", 0, false, true),
            row("initial", 1, false, true),
            row("initial", 2, false, false),
            row("final", 0, true, true),
            row("final", 1, true, false),
            row("final", 2, false, false),
        ];
        assert_eq!(successes(&rows, pickup), (2, 1));
        assert_eq!(choose(&rows, pickup), Choice::Initial);
        assert_eq!(choose(&rows, planned), Choice::Final);
        // A tie keeps what learning made.
        assert_eq!(choose(&rows[..2], planned), Choice::Final);
        assert_eq!(choose(&[], pickup), Choice::Final);
    }
}
