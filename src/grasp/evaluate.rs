//! # Evaluating a policy
//!
//! [`evaluate`]: a policy rolled out at object positions drawn from a distribution, the draws from one
//! named portable stream (ChaCha8 seeded with `seed`), in order, so that the same seed gives the same
//! positions and the same outcomes whatever the thread count. `pi2grasp eval` writes its `eval.csv` from
//! these trials; another program calls the function directly.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::{GraspOutcome, GraspPolicy, GraspTask, ObjectOffset, PositionDistribution};
use crate::scene::Scene;

/// One evaluation trial: where the object was put (relative to its nominal place) and what happened.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The object's offset drawn for this trial.
    pub offset: ObjectOffset,
    /// The roll-out's outcome (3 mm success, pick-up, error, fault).
    pub outcome: GraspOutcome,
}

/// Rolls `policy` out in `scene` at `trials` object positions drawn from `distribution` with seed `seed`
/// (in parallel on the caller's threads), calling `on_trial` after each. The trials come back in draw order.
pub fn evaluate(
    policy: &GraspPolicy,
    scene: Scene,
    distribution: Box<dyn PositionDistribution>,
    trials: usize,
    seed: u64,
    on_trial: impl Fn() + Sync,
) -> crate::mujoco::Result<Vec<Trial>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let offsets: Vec<ObjectOffset> = (0..trials).map(|_| distribution.sample(&mut rng)).collect();
    let task = GraspTask::with_eval_offsets(scene, policy.clone(), distribution, offsets.clone())?;
    let theta = policy.params();
    Ok(offsets
        .into_par_iter()
        .map(|offset| {
            let outcome = task.run(&theta, &offset);
            on_trial();
            Trial { offset, outcome }
        })
        .collect())
}
