//! # The PI^BB update
//!
//! Policy Improvement with black-box optimisation: the noise is constant per roll-out and only the total cost
//! counts, so the update is reward-weighted averaging of whole parameter vectors,
//! `θ_new = Σ_k P_k (θ + ε_k)`, `P_k = exp(−h (S_k − min S)/(max S − min S))` normalised — a (μ_W, λ)
//! evolution strategy. `S_k` is the total cost plus, with a control cost `r > 0`, `½ r |θ + ε_k|²`.
//!
//! ## References
//! - F. Stulp, O. Sigaud. *Path integral policy improvement with covariance matrix adaptation.* ICML 2012.
//! - F. Stulp, O. Sigaud. *Robot skill learning: from reinforcement learning to evolution strategies.* Paladyn,
//!   Journal of Behavioral Robotics 4(1):49–61, 2013. doi:10.2478/pjbr-2013-0003

use super::config::OptimizerConfig;
use super::pi2::RuleOutput;
use super::weights::exp_weights;

/// One PI^BB update. `eps[k]` has one entry per parameter; `totals[k]` is roll-out `k`'s total cost.
pub(crate) fn pibb_update(
    mean: &[f64],
    eps: &[Vec<f64>],
    totals: &[f64],
    cfg: &OptimizerConfig,
) -> RuleOutput {
    let r = cfg.control_cost;
    let s: Vec<f64> = eps
        .iter()
        .zip(totals)
        .map(|(e, &total)| {
            let ctrl = if r > 0.0 {
                0.5 * r
                    * mean
                        .iter()
                        .zip(e)
                        .map(|(m, e)| (m + e) * (m + e))
                        .sum::<f64>()
            } else {
                0.0
            };
            total + ctrl
        })
        .collect();
    let mut w = vec![0.0; eps.len()];
    if !exp_weights(&s, cfg.eliteness, cfg.ties, &mut w) {
        return RuleOutput {
            delta: vec![0.0; mean.len()],
            weights: None,
        };
    }
    let mut delta = vec![0.0; mean.len()];
    for (e, &wk) in eps.iter().zip(&w) {
        for (d, &x) in delta.iter_mut().zip(e) {
            *d += wk * x;
        }
    }
    RuleOutput {
        delta,
        weights: Some(w),
    }
}
