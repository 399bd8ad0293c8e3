//! # The PI² update
//!
//! One update of Policy Improvement with Path Integrals, as in Table 1 of Theodorou, Buchli and Schaal (2010),
//! with the exploration noise constant over each roll-out (as in the reference implementations). For roll-outs
//! `k` with noise `ε_k` and time steps `i < N`:
//!
//! 1. projection `M_i ε_k = g_i g_iᵀ ε_k / (g_iᵀ g_i)` per parameter block (`R = r I`, so `R⁻¹` cancels);
//! 2. cost-to-go `S_{i,k} = φ_k + Σ_{j≥i} q_{j,k} + ½ Σ_{j>i} (θ + M_j ε_k)ᵀ R (θ + M_j ε_k)`;
//! 3. `P_{i,k} = exp(−h (S_{i,k} − min_k S_{i,k}) / (max_k − min_k))`, normalised over `k` (ties: see
//!    [`super::config`]);
//! 4. `δθ_i = Σ_k P_{i,k} M_i ε_k`;
//! 5. `[δθ]_j = Σ_i (N − i) ψ_{j,i} [δθ_i]_j / Σ_i (N − i) ψ_{j,i}`.
//!
//! With a terminal cost only (e.g. a boolean grasp success) and no control cost, `S_{i,k}` does not depend on
//! `i`: every time step gets the same weights and the update is a reward-weighted average of the projected
//! noise. Parameters in no block of the policy structure are updated with the weights of time step 0 (the
//! whole-trajectory cost), like PI^BB. A degenerate basis vector (`g_i = 0`, a parameter without effect at that
//! time) projects to zero.
//!
//! ## References
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010.

use super::config::OptimizerConfig;
use super::error::OptimError;
use super::structure::PolicyStructure;
use super::task::Cost;
use super::weights::exp_weights;

/// The mean step and the weights used for covariance estimation.
pub(crate) struct RuleOutput {
    /// `δθ`.
    pub delta: Vec<f64>,
    /// Whole-trajectory weights `P_k` (time step 0 for PI²), or `None` when the update was skipped on a tie.
    pub weights: Option<Vec<f64>>,
}

/// One PI² update (see the module documentation). `eps[k]` has one entry per parameter.
pub(crate) fn pi2_update(
    mean: &[f64],
    eps: &[Vec<f64>],
    costs: &[Cost],
    structure: &PolicyStructure,
    cfg: &OptimizerConfig,
) -> Result<RuleOutput, OptimError> {
    let n = structure.n_steps();
    let kk = eps.len();
    let np = mean.len();
    for (k, c) in costs.iter().enumerate() {
        if !c.per_step.is_empty() && c.per_step.len() != n {
            return Err(OptimError::CostLength {
                index: k,
                expected: n,
                found: c.per_step.len(),
            });
        }
    }
    // Time-step-major copies: gt[b][i * w..(i + 1) * w] = g_i, pt[b][…] = ψ(t_i), for contiguous access.
    let blocks = structure.blocks();
    let gt: Vec<Vec<f64>> = blocks
        .iter()
        .map(|b| b.basis_vectors.transpose().as_slice().to_vec())
        .collect();
    let pt: Vec<Vec<f64>> = blocks
        .iter()
        .map(|b| b.activations.transpose().as_slice().to_vec())
        .collect();
    // coef[b][i * kk + k] = g_iᵀ ε_k / g_iᵀ g_i for block b (M_i ε_k = coef · g_i).
    let mut coef: Vec<Vec<f64>> = Vec::with_capacity(blocks.len());
    let mut gg: Vec<Vec<f64>> = Vec::with_capacity(blocks.len());
    for (bi, b) in blocks.iter().enumerate() {
        let w = b.basis_vectors.ncols();
        let mut c = vec![0.0; n * kk];
        let mut norms = vec![0.0; n];
        for i in 0..n {
            let g = &gt[bi][i * w..(i + 1) * w];
            let g2: f64 = g.iter().map(|x| x * x).sum();
            norms[i] = g2;
            if g2 <= f64::MIN_POSITIVE {
                continue;
            }
            for (k, e) in eps.iter().enumerate() {
                let e = &e[b.offset..b.offset + w];
                let dot: f64 = g.iter().zip(e).map(|(a, b)| a * b).sum();
                c[i * kk + k] = dot / g2;
            }
        }
        coef.push(c);
        gg.push(norms);
    }
    // Control cost per (i, k): ½ r |θ + M_i ε_k|² over the blocks.
    let r = cfg.control_cost;
    let control = |i: usize, k: usize| -> f64 {
        if r == 0.0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for (bi, b) in blocks.iter().enumerate() {
            let c = coef[bi][i * kk + k];
            let w = b.basis_vectors.ncols();
            for (j, &g) in gt[bi][i * w..(i + 1) * w].iter().enumerate() {
                let v = mean[b.offset + j] + c * g;
                sum += v * v;
            }
        }
        0.5 * r * sum
    };
    // Cost-to-go S[i * kk + k], by a backward sum.
    let mut s = vec![0.0; n * kk];
    for k in 0..kk {
        let q = &costs[k].per_step;
        let mut acc = costs[k].terminal;
        for i in (0..n).rev() {
            if !q.is_empty() {
                acc += q[i];
            }
            if i + 1 < n {
                acc += control(i + 1, k);
            }
            s[i * kk + k] = acc;
        }
    }
    // Probabilities per time step.
    let mut p = vec![0.0; n * kk];
    let mut active = vec![false; n];
    for i in 0..n {
        active[i] = exp_weights(
            &s[i * kk..(i + 1) * kk],
            cfg.eliteness,
            cfg.ties,
            &mut p[i * kk..(i + 1) * kk],
        );
    }
    // Per-time-step projected updates, averaged over time per parameter.
    let mut delta = vec![0.0; np];
    for (bi, b) in blocks.iter().enumerate() {
        let w = b.basis_vectors.ncols();
        let mut num = vec![0.0; w];
        let mut den = vec![0.0; w];
        for i in 0..n {
            let time_weight = (n - i) as f64;
            let psi = &pt[bi][i * w..(i + 1) * w];
            for (d, &a) in den.iter_mut().zip(psi) {
                *d += time_weight * a;
            }
            if !active[i] || gg[bi][i] <= f64::MIN_POSITIVE {
                continue;
            }
            // δθ_i = g_i Σ_k P_{i,k} coef_{i,k}.
            let a: f64 = (0..kk).map(|k| p[i * kk + k] * coef[bi][i * kk + k]).sum();
            let g = &gt[bi][i * w..(i + 1) * w];
            for ((nj, &gj), &pj) in num.iter_mut().zip(g).zip(psi) {
                *nj += time_weight * pj * a * gj;
            }
        }
        for j in 0..w {
            if den[j] > 0.0 {
                delta[b.offset + j] = num[j] / den[j];
            }
        }
    }
    let weights = if active[0] {
        Some(p[..kk].to_vec())
    } else {
        None
    };
    if let Some(w0) = &weights {
        for q in structure.uncovered() {
            delta[q] = eps.iter().zip(w0).map(|(e, w)| w * e[q]).sum();
        }
    }
    Ok(RuleOutput { delta, weights })
}
