//! # Optimiser configuration
//!
//! One plain, serde-deserialisable struct holds every tunable of an update rule, so an experiment file can
//! choose PI² or PI^BB, with or without covariance adaptation. Unknown fields are rejected, and
//! [`OptimizerConfig::check`] names the first bad field with its accepted range.
//!
//! ```
//! use pi2grasp::optim::{OptimizerConfig, UpdateRule};
//! let c: OptimizerConfig = serde_json::from_str(
//!     r#"{"rule": "pibb", "n_rollouts": 10, "covariance": {"kind": "decay", "factor": 0.99}}"#,
//! ).unwrap();
//! assert_eq!(c.rule, UpdateRule::PiBB);
//! assert_eq!(c.eliteness, 10.0); // the default
//! c.check().unwrap();
//! ```
//!
//! ## Ties
//!
//! When all roll-outs of an update (or of one PI² time step) have the same cost — common with a boolean cost,
//! when all `K` grasps succeed or all fail — `exp(−h (S − min S)/(max S − min S))` is undefined.
//! [`TiePolicy::Uniform`] gives every roll-out the weight `1/K`, as the USC-CLMC C++ reference implementation
//! does by clamping the denominator; the mean then moves to the mean of the samples (a random step of size
//! ≈ σ/√K). [`TiePolicy::Skip`] leaves the mean unchanged instead (for PI², that time step contributes no
//! update), and leaves the covariance to its decay only. Costs tie when `max − min ≤ 1e-12 · max(|min|, |max|)`.
//!
//! ## Mirrored sampling
//!
//! With `mirrored = true`, exploration roll-outs come in pairs: roll-out `2j + 1` explores `θ − ε` for the
//! `θ + ε` of roll-out `2j` (D. Brockhoff, A. Auger, N. Hansen, D. Arnold, T. Hohm, *Mirrored sampling and
//! sequential selection for evolution strategies*, PPSN XI, 2010). The expected update is unchanged, but for
//! an even `K` the noise has a sample mean of exactly zero. That matters with a boolean cost. The update is
//! the mean noise of the `n_s` successes (see above). With independent draws, that mean scatters with variance
//! `σ²/n_s` however few roll-outs fail, so a mean that already succeeds nearly everywhere takes a random walk.
//! With mirrored pairs, the successes' noise sum is minus the failures'. The step becomes `−(n_f/n_s)` times
//! the failures' mean noise, i.e. a step away from what failed. Its variance is about `n_f/K` of the
//! independent one: a tenth when 2 of 20 fail, and zero when none do. The covariance estimate uses the same
//! outer products `ε εᵀ` and stays unbiased. With an odd `K` the last roll-out is unpaired.
//!
//! ## The success rule on exploration
//!
//! With a boolean cost, the update is the mean noise of the roll-outs that succeeded. When few of them do
//! (an exploration that destroys most grasps), that mean follows a few lucky draws and the policy takes a
//! random walk of step ≈ σ/√n_s. [`SuccessRule`] scales all exploration by a factor `s ∈ [lower_bound, 1]`,
//! adapted after each update from the share `p_s` of the update's roll-outs that succeeded (total cost below
//! `success_cost`): `s ← s · exp((p_s − target) / (damping · (1 − target)))`, Rechenberg's 1/5 success rule in
//! the form of N. Hansen, D. Arnold, A. Auger, *Evolution strategies*, Springer Handbook of Computational
//! Intelligence, 2015, Sec. 3.1, with the target raised from 1/5 (an elitist (1+1)-ES) to the share at which
//! PI²'s weighted mean still averages over several successes. The factor never exceeds 1: exploration shrinks
//! where it destroys the grasps and returns to its configured size where they succeed again, so a task whose
//! exploration succeeds above the target is sampled exactly as without the rule. Covariance adaptation
//! estimates Σ from the noise divided by `s`, so the two do not compound.

use serde::{Deserialize, Serialize};

use super::error::ConfigError;

/// Which parameter update.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum UpdateRule {
    /// PI² (Theodorou, Buchli, Schaal 2010): per-time-step cost-to-go, projection, temporal averaging.
    #[default]
    #[serde(rename = "pi2")]
    Pi2,
    /// PI^BB (Stulp & Sigaud 2012): reward-weighted averaging of whole parameter vectors.
    #[serde(rename = "pibb")]
    PiBB,
    /// CMA-ES (Hansen), through the `cmaes` crate (`optim::cmaes`): rank-based recombination and its own
    /// step-size and covariance adaptation. `eliteness`, `ties` and `covariance` do not apply (covariance
    /// must be `constant`); no reuse, no control cost, no mirrored sampling; `K ≥ 4`.
    #[serde(rename = "cmaes")]
    CmaEs,
}

/// What to do when all costs are equal (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TiePolicy {
    /// Uniform weights `1/K` (the C++ reference implementation).
    #[default]
    Uniform,
    /// No mean update.
    Skip,
}

/// How the exploration covariance changes after each update.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CovarianceUpdate {
    /// Σ stays as it is.
    #[default]
    Constant,
    /// `Σ ← factor² Σ`: `factor` multiplies the standard deviation (e.g. 0.99), in `(0, 1]`.
    Decay {
        /// Factor on σ per update.
        factor: f64,
    },
    /// Covariance matrix adaptation from the weighted samples (PI²-CMA, PI^BB-CMA).
    Adaptation {
        /// Low-pass rate `λ ∈ (0, 1]` (1 = replace Σ by the estimate).
        learning_rate: f64,
        /// Lower bound on the variances relative to the initial ones (finite, ≥ 0).
        lower_bound: f64,
        /// Estimate only the diagonal.
        #[serde(default)]
        diagonal_only: bool,
    },
}

/// Every tunable of an update rule. Defaults: PI², `K = 20` roll-outs (the paper), `h = 10`, uniform weights on
/// ties, no reuse, no control cost, constant covariance, independent (not mirrored) draws.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizerConfig {
    /// The update rule.
    pub rule: UpdateRule,
    /// `K`, new exploration roll-outs per update (≥ 2).
    pub n_rollouts: usize,
    /// `h` in `exp(−h (S − min S)/(max S − min S))` (finite, > 0).
    pub eliteness: f64,
    /// Weights when all costs are equal.
    pub ties: TiePolicy,
    /// Number of the previous update's best roll-outs re-executed (with a fresh random stream) and included in
    /// the next update (`0..=n_rollouts`). They are re-executed, never reused with their old costs, so that a
    /// lucky draw of the uncertainty is not kept.
    pub n_reuse: usize,
    /// `r` of the control cost `½ (θ + M ε)ᵀ R (θ + M ε)`, `R = r I` (finite, ≥ 0). PI² adds it at every time
    /// step as in Theodorou et al. 2010; PI^BB adds `½ r |θ + ε|²` once per roll-out.
    pub control_cost: f64,
    /// Covariance after each update.
    pub covariance: CovarianceUpdate,
    /// Mirrored sampling: exploration roll-out `2j + 1` uses `−ε` of roll-out `2j` (see the module
    /// documentation). Off by default (independent draws, as in the paper).
    #[serde(default)]
    pub mirrored: bool,
    /// Exploration scaled by the share of roll-outs that succeed (see the module documentation); `None`
    /// (the default) leaves exploration to `covariance` alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub success_rule: Option<SuccessRule>,
}

/// Exploration scaled by the success share of each update (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuccessRule {
    /// The share of successful roll-outs at which the scale stays put, in `(0, 1)`.
    pub target: f64,
    /// `d` in `exp((p_s − target) / (d (1 − target)))` (finite, > 0): larger is slower.
    pub damping: f64,
    /// The smallest scale, relative to the configured exploration, in `(0, 1]`.
    pub lower_bound: f64,
    /// A roll-out succeeds when its total cost is below this (finite): 0.5 for the boolean cost.
    pub success_cost: f64,
}

impl Default for SuccessRule {
    /// Target 0.5, damping 1 (the scale falls by e^−1 per update when nothing succeeds, by e^−0.4 at a share
    /// of 0.3), lower bound 0.25, success below cost 0.5.
    fn default() -> Self {
        Self {
            target: 0.5,
            damping: 1.0,
            lower_bound: 0.25,
            success_cost: 0.5,
        }
    }
}

impl SuccessRule {
    /// The scale after an update in which `share` of the roll-outs succeeded, from `scale`.
    pub fn next_scale(&self, scale: f64, share: f64) -> f64 {
        let step = (share - self.target) / (self.damping * (1.0 - self.target));
        (scale * step.exp()).clamp(self.lower_bound, 1.0)
    }

    fn check(&self) -> Result<(), ConfigError> {
        let fields = [
            (
                "success_rule.target",
                self.target,
                self.target > 0.0 && self.target < 1.0,
                "a number in (0, 1)",
            ),
            (
                "success_rule.damping",
                self.damping,
                self.damping.is_finite() && self.damping > 0.0,
                "a finite number > 0",
            ),
            (
                "success_rule.lower_bound",
                self.lower_bound,
                self.lower_bound > 0.0 && self.lower_bound <= 1.0,
                "a number in (0, 1]",
            ),
            (
                "success_rule.success_cost",
                self.success_cost,
                self.success_cost.is_finite(),
                "a finite number",
            ),
        ];
        match fields.iter().find(|f| !f.2) {
            Some(&(field, value, _, expected)) => Err(ConfigError::range(field, value, expected)),
            None => Ok(()),
        }
    }
}

impl Default for OptimizerConfig {
    fn default() -> Self {
        Self {
            rule: UpdateRule::Pi2,
            n_rollouts: 20,
            eliteness: 10.0,
            ties: TiePolicy::Uniform,
            n_reuse: 0,
            control_cost: 0.0,
            covariance: CovarianceUpdate::Constant,
            mirrored: false,
            success_rule: None,
        }
    }
}

/// Upper limit on the roll-outs of one update (keeps the per-roll-out random streams distinct).
pub const MAX_ROLLOUTS: usize = 1 << 20;

impl OptimizerConfig {
    /// Checks every field, naming the first bad one and its accepted range.
    pub fn check(&self) -> Result<(), ConfigError> {
        if !(2..=MAX_ROLLOUTS / 2).contains(&self.n_rollouts) {
            return Err(ConfigError::range(
                "n_rollouts",
                self.n_rollouts,
                "an integer in 2..=524288",
            ));
        }
        if !(self.eliteness.is_finite() && self.eliteness > 0.0) {
            return Err(ConfigError::range(
                "eliteness",
                self.eliteness,
                "a finite number > 0",
            ));
        }
        if self.n_reuse > self.n_rollouts {
            return Err(ConfigError::range(
                "n_reuse",
                self.n_reuse,
                "an integer in 0..=n_rollouts",
            ));
        }
        if !(self.control_cost.is_finite() && self.control_cost >= 0.0) {
            return Err(ConfigError::range(
                "control_cost",
                self.control_cost,
                "a finite number >= 0",
            ));
        }
        if self.rule == UpdateRule::CmaEs {
            let conflicts = [
                ("n_reuse", self.n_reuse != 0, "0 for CMA-ES"),
                ("control_cost", self.control_cost != 0.0, "0 for CMA-ES"),
                ("mirrored", self.mirrored, "false for CMA-ES"),
                (
                    "success_rule",
                    self.success_rule.is_some(),
                    "absent for CMA-ES (it adapts its own step size)",
                ),
                (
                    "covariance",
                    self.covariance != CovarianceUpdate::Constant,
                    "constant for CMA-ES (it adapts its own)",
                ),
                ("n_rollouts", self.n_rollouts < 4, "at least 4 for CMA-ES"),
            ];
            if let Some((field, _, expected)) = conflicts.iter().find(|c| c.1) {
                let value = match *field {
                    "n_reuse" => self.n_reuse.to_string(),
                    "control_cost" => self.control_cost.to_string(),
                    "mirrored" => self.mirrored.to_string(),
                    "success_rule" => format!("{:?}", self.success_rule),
                    "n_rollouts" => self.n_rollouts.to_string(),
                    _ => format!("{:?}", self.covariance),
                };
                return Err(ConfigError::range(*field, value, *expected));
            }
        }
        match self.covariance {
            CovarianceUpdate::Constant => {}
            CovarianceUpdate::Decay { factor } => {
                if !(factor > 0.0 && factor <= 1.0) {
                    return Err(ConfigError::range(
                        "covariance.factor",
                        factor,
                        "a number in (0, 1]",
                    ));
                }
            }
            CovarianceUpdate::Adaptation {
                learning_rate,
                lower_bound,
                ..
            } => {
                if !(learning_rate > 0.0 && learning_rate <= 1.0) {
                    return Err(ConfigError::range(
                        "covariance.learning_rate",
                        learning_rate,
                        "a number in (0, 1]",
                    ));
                }
                if !(lower_bound.is_finite() && lower_bound >= 0.0) {
                    return Err(ConfigError::range(
                        "covariance.lower_bound",
                        lower_bound,
                        "a finite number >= 0",
                    ));
                }
            }
        }
        if let Some(rule) = &self.success_rule {
            rule.check()?;
        }
        Ok(())
    }
}
