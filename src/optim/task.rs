//! # The task interface: roll-outs and costs
//!
//! A task turns a parameter vector into an outcome ([`Task::rollout`], possibly a physics simulation) and an
//! outcome into a [`Cost`] ([`Task::cost`], pure), so saved outcomes can be re-scored without re-simulating
//! (as in dmpbbo). The runner tells each roll-out what it is through a [`RolloutCtx`], including a random stream
//! of its own (see [`super::rng`]).

use rand_chacha::ChaCha8Rng;
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Why a roll-out is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RolloutKind {
    /// A new exploration sample `θ + ε_k`, `k < K`.
    Exploration,
    /// A re-execution of one of the previous update's best samples.
    Reused,
    /// A noise-free evaluation of the mean, on the task's `e`-th fixed evaluation condition.
    Evaluation,
}

impl RolloutKind {
    /// A short name.
    pub fn as_str(&self) -> &'static str {
        match self {
            RolloutKind::Exploration => "exploration",
            RolloutKind::Reused => "reused",
            RolloutKind::Evaluation => "evaluation",
        }
    }
}

/// What a roll-out is told about itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RolloutCtx {
    /// For exploration and reuse, the update these roll-outs produce (1 for the first update); for evaluation,
    /// the number of updates applied to the evaluated mean (0 = before learning).
    pub update: usize,
    /// Exploration, reuse, or evaluation.
    pub kind: RolloutKind,
    /// Index within its kind: `k` for exploration and reuse, `e < E` for evaluation.
    pub index: usize,
    seed: u64,
}

impl RolloutCtx {
    /// A context (normally built by the runner).
    pub fn new(seed: u64, update: usize, kind: RolloutKind, index: usize) -> Self {
        Self {
            update,
            kind,
            index,
            seed,
        }
    }

    /// This roll-out's own random stream, the same on every call, thread and resume.
    pub fn rng(&self) -> ChaCha8Rng {
        super::rng::rollout_rng(self.seed, self.update, self.kind, self.index)
    }

    /// Whether the parameters carry exploration noise (exploration or re-executed reuse).
    pub fn is_exploration(&self) -> bool {
        self.kind != RolloutKind::Evaluation
    }
}

/// A roll-out's cost: a terminal cost plus optional per-time-step costs (empty for a purely terminal cost such
/// as a boolean success). For PI², a non-empty `per_step` must have one entry per time step of the policy
/// structure.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// `φ_N`.
    pub terminal: f64,
    /// `q_i`, `i < N`, or empty.
    pub per_step: Vec<f64>,
}

impl Cost {
    /// A terminal cost only.
    pub fn terminal(terminal: f64) -> Self {
        Self {
            terminal,
            per_step: Vec::new(),
        }
    }

    /// A terminal cost plus per-time-step costs.
    pub fn with_steps(terminal: f64, per_step: Vec<f64>) -> Self {
        Self { terminal, per_step }
    }

    /// `φ_N + Σ_i q_i`.
    pub fn total(&self) -> f64 {
        self.terminal + self.per_step.iter().sum::<f64>()
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.terminal.is_finite() && self.per_step.iter().all(|c| c.is_finite())
    }
}

/// A problem the optimiser can learn: roll-outs (possibly costly, run in parallel) and a pure cost.
pub trait Task: Sync {
    /// Everything a roll-out produces that the cost (or a later analysis) needs.
    type Outcome: Clone + Send + Sync + Serialize + DeserializeOwned;

    /// Executes the policy with parameters `theta`. Randomness must come from `ctx.rng()` (or from data fixed
    /// at construction, such as evaluation conditions indexed by `ctx.index`).
    fn rollout(&self, theta: &[f64], ctx: &RolloutCtx) -> Self::Outcome;

    /// The cost of an outcome; pure, so saved outcomes can be re-scored.
    fn cost(&self, outcome: &Self::Outcome) -> Cost;

    /// `E`, noise-free evaluation roll-outs of the mean after each update.
    fn n_evaluations(&self) -> usize;
}
