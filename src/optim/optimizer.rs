//! # The optimiser state and its one-step update
//!
//! An [`Optimizer`] is everything a learning session has to remember between updates — configuration, master
//! seed, update counter, mean θ, exploration covariance, the noise RNG, the parameters of roll-outs to
//! re-execute — and nothing else, so that it serialises (serde, JSON) as a checkpoint and a run resumed from it
//! continues bit for bit. It does one step at a time ([`Optimizer::sample`], then [`Optimizer::update`]); the
//! loop belongs to [`super::Runner`].
//!
//! ## References
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010.
//! - F. Stulp, O. Sigaud. *Path integral policy improvement with covariance matrix adaptation.* ICML 2012.

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::cmaes::CmaEsState;
use super::config::{CovarianceUpdate, OptimizerConfig, UpdateRule};
use super::covariance::Covariance;
use super::error::{same_size, ConfigError, OptimError};
use super::pi2::pi2_update;
use super::pibb::pibb_update;
use super::rng::noise_rng;
use super::structure::PolicyStructure;
use super::task::{Cost, RolloutKind};

/// One parameter vector to roll out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Exploration (new noise) or a re-executed reuse.
    pub kind: RolloutKind,
    /// Index within its kind.
    pub index: usize,
    /// `θ + ε`.
    pub theta: Vec<f64>,
}

/// What an update did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UpdateInfo {
    /// Whole-trajectory weights `P_k` of the samples, or `None` if the update was skipped on a tie.
    pub weights: Option<Vec<f64>>,
    /// `|δθ|`.
    pub step_norm: f64,
}

/// The complete, serialisable state of an optimisation (a checkpoint).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "OptimizerData")]
pub struct Optimizer {
    config: OptimizerConfig,
    seed: u64,
    update: usize,
    evaluated: bool,
    n_rollouts: usize,
    mean: Vec<f64>,
    covariance: Covariance,
    initial_variances: Vec<f64>,
    rng: ChaCha8Rng,
    reused: Vec<Vec<f64>>,
    /// CMA-ES's replayable state (only for [`UpdateRule::CmaEs`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cmaes: Option<CmaEsState>,
    /// The success rule's scale on exploration (1 without the rule; see [`super::SuccessRule`]).
    #[serde(default = "unit_scale", skip_serializing_if = "is_unit_scale")]
    scale: f64,
}

fn unit_scale() -> f64 {
    1.0
}

fn is_unit_scale(s: &f64) -> bool {
    *s == 1.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizerData {
    config: OptimizerConfig,
    seed: u64,
    update: usize,
    evaluated: bool,
    n_rollouts: usize,
    mean: Vec<f64>,
    covariance: Covariance,
    initial_variances: Vec<f64>,
    rng: ChaCha8Rng,
    reused: Vec<Vec<f64>>,
    #[serde(default)]
    cmaes: Option<CmaEsState>,
    #[serde(default = "unit_scale")]
    scale: f64,
}

impl TryFrom<OptimizerData> for Optimizer {
    type Error = OptimError;
    fn try_from(d: OptimizerData) -> Result<Self, OptimError> {
        let mut o = Optimizer::new(d.config, d.mean, d.covariance, d.seed)?;
        same_size("initial variances", o.mean.len(), d.initial_variances.len())?;
        if d.initial_variances
            .iter()
            .any(|v| !(v.is_finite() && *v >= 0.0))
        {
            return Err(ConfigError::range(
                "initial_variances",
                "invalid",
                "finite variances >= 0",
            )
            .into());
        }
        if d.reused.len() > o.config.n_reuse {
            return Err(
                ConfigError::range("reused", d.reused.len(), "at most n_reuse vectors").into(),
            );
        }
        for r in &d.reused {
            same_size("reused parameter vector", o.mean.len(), r.len())?;
            if r.iter().any(|v| !v.is_finite()) {
                return Err(ConfigError::range("reused", "non-finite", "finite parameters").into());
            }
        }
        o.update = d.update;
        o.evaluated = d.evaluated;
        o.n_rollouts = d.n_rollouts;
        o.initial_variances = d.initial_variances;
        o.rng = d.rng;
        o.reused = d.reused;
        let bounds = o
            .config
            .success_rule
            .map_or((1.0, 1.0), |r| (r.lower_bound, 1.0));
        if !(d.scale >= bounds.0 && d.scale <= bounds.1) {
            return Err(ConfigError::range(
                "scale",
                d.scale,
                format!("a number in [{}, {}]", bounds.0, bounds.1),
            )
            .into());
        }
        o.scale = d.scale;
        match (o.config.rule, d.cmaes) {
            (UpdateRule::CmaEs, Some(c)) => {
                c.check(o.mean.len(), o.config.n_rollouts)?;
                if c.generations() != o.update {
                    return Err(ConfigError::range(
                        "cmaes.history",
                        c.generations(),
                        "one generation per update",
                    )
                    .into());
                }
                o.cmaes = Some(c);
            }
            (UpdateRule::CmaEs, None) => {
                return Err(ConfigError::range("cmaes", "missing", "the CMA-ES state").into())
            }
            (_, Some(_)) => {
                return Err(
                    ConfigError::range("cmaes", "present", "no CMA-ES state for this rule").into(),
                )
            }
            (_, None) => {}
        }
        Ok(o)
    }
}

impl Optimizer {
    /// A fresh optimisation from `mean` (finite) with exploration `covariance` (same dimension) and master
    /// `seed`. Fails on an invalid configuration, naming the field.
    pub fn new(
        config: OptimizerConfig,
        mean: Vec<f64>,
        covariance: Covariance,
        seed: u64,
    ) -> Result<Self, OptimError> {
        config.check()?;
        covariance.check()?;
        if mean.is_empty() {
            return Err(ConfigError::range("mean", "[]", "at least one parameter").into());
        }
        if mean.iter().any(|v| !v.is_finite()) {
            return Err(ConfigError::range("mean", "non-finite", "finite parameters").into());
        }
        same_size("covariance dimension", mean.len(), covariance.dim())?;
        let cmaes = match config.rule {
            UpdateRule::CmaEs => Some(CmaEsState::new(
                mean.clone(),
                covariance
                    .diagonal_entries()
                    .iter()
                    .map(|v| v.sqrt())
                    .collect(),
                config.n_rollouts,
                seed,
            )?),
            _ => None,
        };
        Ok(Self {
            config,
            seed,
            update: 0,
            evaluated: false,
            n_rollouts: 0,
            initial_variances: covariance.diagonal_entries(),
            mean,
            covariance,
            rng: noise_rng(seed),
            reused: Vec::new(),
            cmaes,
            scale: 1.0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &OptimizerConfig {
        &self.config
    }

    /// The master seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Number of updates applied to the mean.
    pub fn update_index(&self) -> usize {
        self.update
    }

    /// Whether the current mean has been evaluated and reported (the runner's bookkeeping).
    pub fn is_evaluated(&self) -> bool {
        self.evaluated
    }

    pub(crate) fn set_evaluated(&mut self) {
        self.evaluated = true;
    }

    /// Cumulative exploration roll-outs (new and re-executed) used by the updates so far.
    pub fn n_rollouts(&self) -> usize {
        self.n_rollouts
    }

    /// Number of parameters.
    pub fn n_params(&self) -> usize {
        self.mean.len()
    }

    /// The current mean θ.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The current exploration covariance.
    pub fn covariance(&self) -> &Covariance {
        &self.covariance
    }

    /// The success rule's current scale on exploration (1 without the rule).
    pub fn exploration_scale(&self) -> f64 {
        self.scale
    }

    /// Parameter vectors that the next update re-executes.
    pub fn reused(&self) -> &[Vec<f64>] {
        &self.reused
    }

    /// Draws the next update's samples: `K` new `θ + ε_k` from the noise stream (with `mirrored`, `ε_{2j+1} =
    /// −ε_{2j}`), then the re-executed reuses. For CMA-ES, the crate's next generation.
    pub fn sample(&mut self) -> Result<Vec<Sample>, OptimError> {
        if let Some(c) = &self.cmaes {
            return Ok(c
                .ask()?
                .into_iter()
                .enumerate()
                .map(|(index, theta)| Sample {
                    kind: RolloutKind::Exploration,
                    index,
                    theta,
                })
                .collect());
        }
        let sampler = self.covariance.sampler();
        let mirrored = self.config.mirrored;
        let mut previous: Vec<f64> = Vec::new();
        let mut out: Vec<Sample> = (0..self.config.n_rollouts)
            .map(|k| {
                let e = if mirrored && k % 2 == 1 {
                    previous.iter().map(|e| -e).collect()
                } else {
                    let mut e = sampler.sample(&mut self.rng);
                    if self.scale != 1.0 {
                        e.iter_mut().for_each(|e| *e *= self.scale);
                    }
                    if mirrored {
                        previous.clone_from(&e);
                    }
                    e
                };
                Sample {
                    kind: RolloutKind::Exploration,
                    index: k,
                    theta: self.mean.iter().zip(&e).map(|(m, e)| m + e).collect(),
                }
            })
            .collect();
        out.extend(self.reused.iter().enumerate().map(|(k, t)| Sample {
            kind: RolloutKind::Reused,
            index: k,
            theta: t.clone(),
        }));
        Ok(out)
    }

    /// Applies one update from the rolled-out `thetas` and their `costs` (same length, ≥ 2). PI² needs the
    /// policy `structure`; PI^BB ignores it. Updates mean, covariance, reuse set and counters.
    pub fn update(
        &mut self,
        thetas: &[Vec<f64>],
        costs: &[Cost],
        structure: Option<&PolicyStructure>,
    ) -> Result<UpdateInfo, OptimError> {
        same_size("costs (one per sample)", thetas.len(), costs.len())?;
        if thetas.len() < 2 {
            return Err(ConfigError::range("samples", thetas.len(), "at least 2 samples").into());
        }
        for (k, (t, c)) in thetas.iter().zip(costs).enumerate() {
            same_size("sample parameter vector", self.mean.len(), t.len())?;
            if !c.is_finite() || t.iter().any(|v| !v.is_finite()) {
                return Err(OptimError::NonFiniteCost {
                    update: self.update + 1,
                    kind: "sample",
                    index: k,
                });
            }
        }
        let totals: Vec<f64> = costs.iter().map(Cost::total).collect();
        if let Some(c) = &mut self.cmaes {
            if c.ask()? != thetas {
                return Err(ConfigError::range(
                    "samples",
                    "other parameters",
                    "the CMA-ES generation that sample() returned",
                )
                .into());
            }
            c.tell(totals)?;
            let (mean, variances) = c.mean_and_variances()?;
            let step_norm = mean
                .iter()
                .zip(&self.mean)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            self.mean = mean;
            self.covariance = Covariance::diagonal(variances)?;
            self.update += 1;
            self.n_rollouts += thetas.len();
            self.evaluated = false;
            return Ok(UpdateInfo {
                weights: None,
                step_norm,
            });
        }
        let eps: Vec<Vec<f64>> = thetas
            .iter()
            .map(|t| t.iter().zip(&self.mean).map(|(t, m)| t - m).collect())
            .collect();
        let out = match self.config.rule {
            UpdateRule::Pi2 => {
                let s = structure.ok_or(OptimError::MissingPolicyStructure)?;
                same_size("policy structure parameters", self.mean.len(), s.n_params())?;
                pi2_update(&self.mean, &eps, costs, s, &self.config)?
            }
            UpdateRule::PiBB => pibb_update(&self.mean, &eps, &totals, &self.config),
            UpdateRule::CmaEs => return Err(OptimError::Covariance("the CMA-ES state is missing")),
        };
        for (m, d) in self.mean.iter_mut().zip(&out.delta) {
            *m += d;
        }
        match self.config.covariance {
            CovarianceUpdate::Constant => {}
            CovarianceUpdate::Decay { factor } => self.covariance.scale_std(factor),
            CovarianceUpdate::Adaptation {
                learning_rate,
                lower_bound,
                diagonal_only,
            } => {
                if let Some(w) = &out.weights {
                    // The estimate sees the noise as the covariance drew it, before the success scale.
                    let unscaled: Vec<Vec<f64>>;
                    let drawn = if self.scale == 1.0 {
                        &eps
                    } else {
                        unscaled = eps
                            .iter()
                            .map(|e| e.iter().map(|e| e / self.scale).collect())
                            .collect();
                        &unscaled
                    };
                    self.covariance.adapt(
                        drawn,
                        w,
                        learning_rate,
                        lower_bound,
                        diagonal_only,
                        &self.initial_variances,
                    );
                }
            }
        }
        if let Some(rule) = &self.config.success_rule {
            let successes = totals.iter().filter(|&&c| c < rule.success_cost).count();
            self.scale = rule.next_scale(self.scale, successes as f64 / totals.len() as f64);
        }
        // The best roll-outs, by total cost (ties by index), are re-executed next time.
        let mut order: Vec<usize> = (0..thetas.len()).collect();
        order.sort_by(|&a, &b| {
            costs[a]
                .total()
                .total_cmp(&costs[b].total())
                .then(a.cmp(&b))
        });
        self.reused = order
            .iter()
            .take(self.config.n_reuse)
            .map(|&k| thetas[k].clone())
            .collect();
        self.update += 1;
        self.n_rollouts += thetas.len();
        self.evaluated = false;
        Ok(UpdateInfo {
            step_norm: out.delta.iter().map(|d| d * d).sum::<f64>().sqrt(),
            weights: out.weights,
        })
    }

    /// The checkpoint as JSON.
    pub fn to_json(&self) -> Result<String, OptimError> {
        Ok(serde_json::to_string(self)?)
    }

    /// Restores a checkpoint from JSON, validating it.
    pub fn from_json(s: &str) -> Result<Self, OptimError> {
        Ok(serde_json::from_str(s)?)
    }
}
