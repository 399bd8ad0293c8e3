//! # CMA-ES through the `cmaes` crate, as an ask/tell optimiser with a replayable state
//!
//! The covariance matrix adaptation evolution strategy (N. Hansen, *The CMA evolution strategy: a tutorial*,
//! arXiv:1604.00772; N. Hansen, A. Ostermeier, *Completely derandomized self-adaptation in evolution
//! strategies*, Evolutionary Computation 9(2), 2001) is the black-box optimiser that PI²-CMA is compared with
//! in Stulp & Sigaud (ICML 2012). We use the maintained `cmaes` crate (0.2, pure Rust, without its plotting
//! feature) rather than a re-implementation.
//!
//! That crate evaluates the objective inside `CMAES::next` and keeps its state private. Our runner instead
//! asks for `K` parameter vectors, rolls them out in parallel, and tells the costs, and a checkpoint must hold
//! the whole optimiser state. Both follow from one property: the crate is deterministic for a seed. The state
//! kept here is therefore the seed and the costs of every generation so far; the crate's state after `g`
//! generations is rebuilt by replaying them (`next` with an objective that returns the recorded costs in the
//! order the crate asks for them), and the next generation's points are read by one more `next` whose
//! objective records them (that instance is then dropped). Replaying costs O(g) generations of the crate's
//! linear algebra, milliseconds here against seconds of physics per generation.
//!
//! The search runs in normalised coordinates `z`, `θ = θ₀ + D z`, with `D` the initial (calibrated)
//! exploration standard deviations and an initial step size of 1, so that CMA-ES starts with exactly the
//! exploration of the other rules. Parameters whose initial variance is 0 are left out of the search. The
//! population size λ is the task's `K`; the crate's defaults (μ = λ/2, log-rank weights, cumulation and
//! learning rates from Hansen's tutorial) are kept. CMA-ES ranks costs: equal costs keep the crate's stable
//! sort order, so with a boolean cost an update on which every roll-out succeeds is a selection of the first
//! μ samples, a random step (the [`super::TiePolicy`] does not apply).

use serde::{Deserialize, Serialize};

use super::error::{ConfigError, OptimError};

/// What CMA-ES has to remember between generations (see the module documentation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CmaEsState {
    /// The crate's seed.
    seed: u64,
    /// `θ₀`.
    origin: Vec<f64>,
    /// `D`: the initial standard deviation of every parameter.
    scales: Vec<f64>,
    /// Population size λ.
    lambda: usize,
    /// The costs of every generation so far, in the order the crate asked for the points.
    history: Vec<Vec<f64>>,
}

/// The crate's objective while replaying: recorded costs first, then the points it asks for.
struct Replay {
    costs: std::collections::VecDeque<f64>,
    asked: Vec<Vec<f64>>,
}

impl cmaes::ObjectiveFunction for Replay {
    fn evaluate(&mut self, z: &cmaes::DVector<f64>) -> f64 {
        match self.costs.pop_front() {
            Some(c) => c,
            None => {
                self.asked.push(z.iter().copied().collect());
                0.0
            }
        }
    }
}

impl CmaEsState {
    /// A fresh search from `origin` with per-parameter initial standard deviations `scales`, population `lambda`.
    pub fn new(
        origin: Vec<f64>,
        scales: Vec<f64>,
        lambda: usize,
        seed: u64,
    ) -> Result<Self, OptimError> {
        if lambda < 4 {
            // The crate's default μ = λ/2 needs at least two parents.
            return Err(ConfigError::range("n_rollouts", lambda, "at least 4 for CMA-ES").into());
        }
        if !scales.iter().any(|s| *s > 0.0) {
            return Err(OptimError::Covariance(
                "CMA-ES needs one parameter with a positive variance",
            ));
        }
        Ok(Self {
            // A stream of its own: the crate seeds its ChaCha12 from this value.
            seed: seed ^ 0x636d_6165_735f_5049,
            origin,
            scales,
            lambda,
            history: Vec::new(),
        })
    }

    /// Indices of the parameters in the search.
    fn active(&self) -> Vec<usize> {
        (0..self.scales.len())
            .filter(|&i| self.scales[i] > 0.0)
            .collect()
    }

    /// The crate after replaying every recorded generation, and its objective.
    fn replayed(&self) -> Result<cmaes::CMAES<Replay>, OptimError> {
        let n = self.active().len();
        let costs = self.history.iter().flatten().copied().collect();
        let mut c = cmaes::CMAESOptions::new(vec![0.0; n], 1.0)
            .population_size(self.lambda)
            .seed(self.seed)
            .build(Replay {
                costs,
                asked: Vec::new(),
            })
            .map_err(|_| OptimError::Covariance("CMA-ES refused its options"))?;
        for _ in 0..self.history.len() {
            // Termination criteria (flat fitness, tolerances) only report; the search goes on as asked.
            let _ = c.next();
        }
        Ok(c)
    }

    fn to_theta(&self, active: &[usize], z: &[f64]) -> Vec<f64> {
        let mut theta = self.origin.clone();
        for (&i, &zi) in active.iter().zip(z) {
            theta[i] += self.scales[i] * zi;
        }
        theta
    }

    /// The current mean and the exploration variances `σ² D² diag(C)` of the next generation, in θ (one
    /// replay for both).
    pub fn mean_and_variances(&self) -> Result<(Vec<f64>, Vec<f64>), OptimError> {
        let c = self.replayed()?;
        let active = self.active();
        let m: Vec<f64> = c.mean().iter().copied().collect();
        let s2 = c.sigma() * c.sigma();
        let diag: Vec<f64> = c.covariance_matrix().diagonal().iter().copied().collect();
        let mut v = vec![0.0; self.scales.len()];
        for (&i, d) in active.iter().zip(diag) {
            v[i] = s2 * d * self.scales[i] * self.scales[i];
        }
        Ok((self.to_theta(&active, &m), v))
    }

    /// The next generation's λ parameter vectors (the same on every call until [`CmaEsState::tell`]).
    pub fn ask(&self) -> Result<Vec<Vec<f64>>, OptimError> {
        let mut c = self.replayed()?;
        let _ = c.next();
        let active = self.active();
        let asked = c.into_objective_function().asked;
        if asked.len() != self.lambda {
            return Err(OptimError::Covariance("CMA-ES did not ask for λ points"));
        }
        Ok(asked.iter().map(|z| self.to_theta(&active, z)).collect())
    }

    /// Records the costs of the points of [`CmaEsState::ask`], in order.
    pub fn tell(&mut self, costs: Vec<f64>) -> Result<(), OptimError> {
        if costs.len() != self.lambda {
            return Err(
                ConfigError::range("costs", costs.len(), "one cost per CMA-ES sample").into(),
            );
        }
        self.history.push(costs);
        Ok(())
    }

    /// Generations told so far.
    pub fn generations(&self) -> usize {
        self.history.len()
    }

    /// Checks a deserialised state against the optimiser it belongs to.
    pub(crate) fn check(&self, n_params: usize, lambda: usize) -> Result<(), OptimError> {
        if self.origin.len() != n_params || self.scales.len() != n_params {
            return Err(ConfigError::range(
                "cmaes",
                "dimension",
                "one origin and scale per parameter",
            )
            .into());
        }
        if self.lambda != lambda || self.history.iter().any(|h| h.len() != lambda) {
            return Err(ConfigError::range(
                "cmaes.history",
                "row length",
                "n_rollouts costs per generation",
            )
            .into());
        }
        if self.history.iter().flatten().any(|c| !c.is_finite())
            || self
                .origin
                .iter()
                .chain(&self.scales)
                .any(|v| !v.is_finite())
        {
            return Err(ConfigError::range("cmaes", "non-finite", "finite values").into());
        }
        Ok(())
    }
}
