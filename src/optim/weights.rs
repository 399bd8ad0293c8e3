//! # Exponentiated, normalised costs
//!
//! `P_k = exp(−h (S_k − min S) / (max S − min S)) / Σ_l exp(…)`: the probability weighting shared by PI² (per
//! time step) and PI^BB (per roll-out), with the explicit tie policy of [`super::config`].
//!
//! ## References
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010, Table 1.

use super::config::TiePolicy;

/// Whether the costs count as all equal.
pub(crate) fn tied(min: f64, max: f64) -> bool {
    max - min <= 1e-12 * min.abs().max(max.abs())
}

/// Writes the weights of `costs` into `out` and returns `true`, or returns `false` (leaving `out` untouched)
/// when the costs tie and the policy is [`TiePolicy::Skip`].
pub(crate) fn exp_weights(costs: &[f64], h: f64, ties: TiePolicy, out: &mut [f64]) -> bool {
    let (min, max) = costs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &c| {
            (lo.min(c), hi.max(c))
        });
    if tied(min, max) {
        return match ties {
            TiePolicy::Uniform => {
                out.fill(1.0 / costs.len() as f64);
                true
            }
            TiePolicy::Skip => false,
        };
    }
    let range = max - min;
    let mut sum = 0.0;
    for (o, &c) in out.iter_mut().zip(costs) {
        *o = (-h * (c - min) / range).exp();
        sum += *o;
    }
    out.iter_mut().for_each(|o| *o /= sum);
    true
}
