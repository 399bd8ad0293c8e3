//! The capture check of a grasp ([`super::RankBy::Capture`]): the grasp's initial policy — the two-phase
//! minimum-jerk DMP learning starts from (Stulp et al. 2011, Sec. IV) — rolled out, reach to hold, with the
//! object drawn from the uncertainty the session will learn under, while the robot assumes its mean. The
//! share of these roll-outs that pick the object up (lifted and held,
//! [`crate::grasp::SuccessCriterion::Pickup`]) is the grasp's `capture_rate`: what learning starts from, which
//! the robustness check's ±1 cm offsets do not predict at σ = 5 cm (issue 36: first grasps of robustness
//! 0.75 started at 0.18–0.32 on fresh positions).
//!
//! Every grasp meets the same positions (a fixed number of draws, [`CaptureConfig::trials`], from a stream
//! of their own, [`CAPTURE_STREAM`], of [`CaptureConfig::seed`]), so the rates are paired across grasps and
//! the ranking is deterministic whatever the thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::PlanError;
use crate::config::ConfigError;
use crate::dmp::DmpParams;
use crate::grasp::policy::{GraspPolicy, Timing};
use crate::grasp::{GraspDefinition, GraspTask, SuccessCriterion, UncertaintySpec};
use crate::scene::Scene;

/// The stream the capture positions are drawn on (sessions use 0.., `u64::MAX` and `u64::MAX - 1`).
pub const CAPTURE_STREAM: u64 = u64::MAX - 2;

/// The capture check's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureConfig {
    /// The distribution of the object's position (the session's; default the paper's Gaussian, α = 45°,
    /// σ 5 × 0.5 cm).
    pub uncertainty: UncertaintySpec,
    /// Draws per grasp.
    pub trials: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// DMP constants of the initial policy (the session's).
    pub dmp: DmpParams,
}

impl Default for CaptureConfig {
    /// The paper's Gaussian, 20 draws of seed 1, the default DMP.
    fn default() -> Self {
        CaptureConfig {
            uncertainty: UncertaintySpec::PAPER,
            trials: DEFAULT_CAPTURE_TRIALS,
            seed: 1,
            dmp: DmpParams::default(),
        }
    }
}

/// [`CaptureConfig::trials`] by default.
pub const DEFAULT_CAPTURE_TRIALS: usize = 20;

impl CaptureConfig {
    /// Checks the settings.
    pub fn check(&self) -> Result<(), PlanError> {
        if !(1..=10_000).contains(&self.trials) {
            return Err(PlanError::InvalidConfig(ConfigError::range(
                "capture_trials",
                self.trials,
                "an integer in 1..=10000",
            )));
        }
        self.uncertainty.check().map_err(PlanError::InvalidConfig)?;
        Ok(())
    }
}

/// How often a grasp's initial policy picks the object up under the uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Capture {
    /// Pick-ups over trials.
    pub rate: f64,
    /// Roll-outs.
    pub trials: usize,
}

/// The capture check of `grasp` (its reference `object_in_palm` measured) on `scene`.
pub fn capture(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    config: &CaptureConfig,
) -> Result<Capture, PlanError> {
    let bad = |e: String| PlanError::InvalidConfig(ConfigError::rule(e));
    let policy = GraspPolicy::initial_with(grasp, &scene.object_nominal, timing, config.dmp)
        .map_err(|e| bad(e.to_string()))?;
    let distribution = config
        .uncertainty
        .build()
        .map_err(PlanError::InvalidConfig)?
        .distribution;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    rng.set_stream(CAPTURE_STREAM);
    let offsets: Vec<_> = (0..config.trials)
        .map(|_| distribution.sample(&mut rng))
        .collect();
    let theta = policy.params();
    let task = GraspTask::with_eval_offsets(scene.clone(), policy, distribution, vec![])?
        .with_success(SuccessCriterion::Pickup);
    let picked = offsets
        .par_iter()
        .filter(|o| task.run(&theta, o).succeeded(SuccessCriterion::Pickup))
        .count();
    Ok(Capture {
        rate: picked as f64 / config.trials as f64,
        trials: config.trials,
    })
}
