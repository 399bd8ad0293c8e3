//! # Policy structure: what PI² knows about the policy
//!
//! PI² projects each roll-out's exploration `ε` onto the basis vector that was active at each time step
//! (`M_t = R⁻¹ g_t g_tᵀ / (g_tᵀ R⁻¹ g_t)`), and averages the per-time-step updates weighted by `(N − i) ψ_j(t_i)`.
//! A [`PolicyStructure`] carries exactly that: for each block of parameters (one DMP dimension), the basis vector
//! `g_t` and the kernel activations `ψ(t)` at each of the `N` time steps. Parameters in no block (e.g. a DMP's
//! goal) are updated from the whole-trajectory cost. [`crate::dmp::Dmp::policy_structure`] builds one.
//!
//! ## References
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010, Table 1.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::error::{ConfigError, OptimError};

/// One block of consecutive parameters sharing a per-time-step basis (one DMP dimension).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamBlock {
    /// Index of the block's first parameter in θ.
    pub offset: usize,
    /// `N × B`: row `i` is the basis vector `g_{t_i}` of the block's `B` parameters.
    pub basis_vectors: DMatrix<f64>,
    /// `N × B`: row `i` holds the kernel activations `ψ_j(t_i)` used for temporal averaging.
    pub activations: DMatrix<f64>,
}

/// Parameter blocks with their per-time-step basis vectors, for `n_params` parameters and `n_steps` steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyStructure {
    n_params: usize,
    n_steps: usize,
    blocks: Vec<ParamBlock>,
}

impl PolicyStructure {
    /// Checks that the blocks lie inside `0..n_params`, do not overlap, have `n_steps ≥ 1` rows and matching
    /// shapes, and hold finite, non-negative activations.
    pub fn new(
        n_params: usize,
        n_steps: usize,
        blocks: Vec<ParamBlock>,
    ) -> Result<Self, OptimError> {
        if n_steps == 0 {
            return Err(ConfigError::range("n_steps", 0, "at least one time step").into());
        }
        let mut covered = vec![false; n_params];
        for b in &blocks {
            let width = b.basis_vectors.ncols();
            super::error::same_size(
                "basis vector rows (time steps)",
                n_steps,
                b.basis_vectors.nrows(),
            )?;
            super::error::same_size(
                "activation rows (time steps)",
                n_steps,
                b.activations.nrows(),
            )?;
            super::error::same_size("activation columns", width, b.activations.ncols())?;
            if b.offset + width > n_params {
                return Err(ConfigError::range(
                    "block offset",
                    b.offset,
                    "a block inside 0..n_params",
                )
                .into());
            }
            for c in &mut covered[b.offset..b.offset + width] {
                if *c {
                    return Err(ConfigError::range(
                        "block offset",
                        b.offset,
                        "non-overlapping blocks",
                    )
                    .into());
                }
                *c = true;
            }
            if !b.basis_vectors.iter().all(|v| v.is_finite())
                || !b.activations.iter().all(|v| v.is_finite() && *v >= 0.0)
            {
                return Err(ConfigError::range(
                    "policy structure",
                    "non-finite values",
                    "finite basis vectors and non-negative activations",
                )
                .into());
            }
        }
        Ok(Self {
            n_params,
            n_steps,
            blocks,
        })
    }

    /// Number of parameters the structure describes.
    pub fn n_params(&self) -> usize {
        self.n_params
    }

    /// Number of time steps `N`.
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// The parameter blocks.
    pub fn blocks(&self) -> &[ParamBlock] {
        &self.blocks
    }

    /// Indices of parameters in no block.
    pub fn uncovered(&self) -> Vec<usize> {
        let mut covered = vec![false; self.n_params];
        for b in &self.blocks {
            covered[b.offset..b.offset + b.basis_vectors.ncols()].fill(true);
        }
        (0..self.n_params).filter(|&p| !covered[p]).collect()
    }
}
