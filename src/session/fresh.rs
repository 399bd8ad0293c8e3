//! The session's own check on fresh positions: its initial and its final policy rolled out (reach, close,
//! lift and hold) at the same N positions drawn from the session's uncertainty on a stream of their own, so
//! that `learn` judges whether learning went backwards on more than its E evaluation positions (which it
//! learned while watching). Paired by position: McNemar's exact test on the positions where only one of
//! the two succeeds (McNemar 1947), by the session's success criterion.

use super::setup::SetupError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::config::LearnConfig;
use super::setup::load_scene;
use crate::grasp::policy::GraspPolicy;
use crate::grasp::task::{GraspOutcome, GraspTask, SuccessCriterion};
use crate::grasp::ObjectOffset;

/// The stream of the fresh positions (the evaluation positions use `u64::MAX`, roll-outs count up from 0).
pub const FRESH_STREAM: u64 = u64::MAX - 1;

/// The initial and the final policy on the same fresh positions.
#[derive(Debug, Clone, PartialEq)]
pub struct FreshCheck {
    /// The criterion the rates and the test are of (the session's).
    pub success: SuccessCriterion,
    /// How many positions.
    pub trials: usize,
    /// The initial policy's outcomes, one per position.
    pub initial: Vec<GraspOutcome>,
    /// The final policy's outcomes at the same positions.
    pub last: Vec<GraspOutcome>,
}

impl FreshCheck {
    fn rate(&self, outcomes: &[GraspOutcome], criterion: SuccessCriterion) -> f64 {
        outcomes.iter().filter(|o| o.succeeded(criterion)).count() as f64
            / outcomes.len().max(1) as f64
    }

    /// Success rates (initial, final) by `criterion`.
    pub fn rates(&self, criterion: SuccessCriterion) -> (f64, f64) {
        (
            self.rate(&self.initial, criterion),
            self.rate(&self.last, criterion),
        )
    }

    /// Positions where only the initial policy succeeds, and where only the final one does (by the session's
    /// criterion).
    pub fn discordant(&self) -> (u64, u64) {
        let c = self.success;
        self.initial
            .iter()
            .zip(&self.last)
            .fold((0, 0), |(a, b), (i, f)| {
                match (i.succeeded(c), f.succeeded(c)) {
                    (true, false) => (a + 1, b),
                    (false, true) => (a, b + 1),
                    _ => (a, b),
                }
            })
    }

    /// McNemar's exact two-sided p of the paired difference.
    pub fn p_value(&self) -> f64 {
        let (b, c) = self.discordant();
        crate::stats::mcnemar_exact(b, c)
    }

    /// Whether learning went backwards here: the final rate below the initial one, significantly at 5 %.
    pub fn went_backwards(&self) -> bool {
        let (i, f) = self.rates(self.success);
        f < i && self.p_value() < 0.05
    }

    /// One line for `learn`'s output: both criteria's rates, the test, and a warning when learning went
    /// backwards.
    pub fn line(&self) -> String {
        let (pi, pf) = self.rates(SuccessCriterion::Pickup);
        let (si, sf) = self.rates(SuccessCriterion::Planned);
        let (b, c) = self.discordant();
        let mut line = format!(
            "fresh positions ({} from the session's uncertainty, their own stream): pick-up {pi:.2} -> {pf:.2}, \
             3 mm {si:.2} -> {sf:.2}; by the session's criterion ({}) {b} only initial / {c} only final, \
             McNemar p {:.3}",
            self.trials,
            self.success,
            self.p_value()
        );
        if self.went_backwards() {
            line.push_str(
                "\nwarning: on fresh positions the final policy succeeds significantly less often than the \
                 initial one: learning went backwards; keep policy_initial.json",
            );
        }
        line
    }
}

/// Rolls out `initial` and `last` (policies of the session `config`) at `trials` fresh positions.
pub fn fresh_check(
    config: &LearnConfig,
    initial: &GraspPolicy,
    last: &GraspPolicy,
    trials: usize,
) -> Result<FreshCheck, SetupError> {
    let (_, initial, last) = paired_rollouts(config, initial, last, trials, FRESH_STREAM)?;
    Ok(FreshCheck {
        success: config.success,
        trials,
        initial,
        last,
    })
}

/// The positions, and the outcomes of two policies at them.
pub(super) type PairedRollouts = (Vec<ObjectOffset>, Vec<GraspOutcome>, Vec<GraspOutcome>);

/// `initial` and `last` rolled out in full (reach, close, lift, hold) at the same `trials` positions drawn
/// from the session's uncertainty on `stream` of its seed: the positions and both policies' outcomes.
pub(super) fn paired_rollouts(
    config: &LearnConfig,
    initial: &GraspPolicy,
    last: &GraspPolicy,
    trials: usize,
    stream: u64,
) -> Result<PairedRollouts, SetupError> {
    let distribution = config.position_distribution()?;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    rng.set_stream(stream);
    let offsets: Vec<_> = (0..trials).map(|_| distribution.sample(&mut rng)).collect();
    let scene = load_scene(config)?;
    let task = GraspTask::with_eval_offsets(scene, initial.clone(), distribution, offsets.clone())?;
    let run = |theta: &[f64]| -> Vec<GraspOutcome> {
        offsets.par_iter().map(|o| task.run(theta, o)).collect()
    };
    let (a, b) = (run(&initial.params()), run(&last.params()));
    Ok((offsets, a, b))
}
