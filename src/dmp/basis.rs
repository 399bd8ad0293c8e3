//! # Gaussian basis functions over the phase
//!
//! `ψ_j(x) = exp(−h_j (x − c_j)²)`. The centres `c_j` are the phases of `n` equally spaced times in `[0, τ]`
//! (so they are dense near `x = 0`, where the phase moves slowly), and each width `h_j` makes neighbouring
//! functions cross at half their height: `h_j = 4 ln 2 / (c_{j+1} − c_j)²` (the last reuses its left
//! neighbour's spacing). The forcing term uses the normalised activations `ψ_j / Σ_k ψ_k`.
//!
//! ## References
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives: learning
//!   attractor models for motor behaviors.* Neural Computation 25(2):328–373, 2013, eqs. 2.3–2.4.
//!   doi:10.1162/NECO_a_00393

use serde::{Deserialize, Serialize};

use super::canonical::CanonicalSystem;

/// Centres and widths of `n` Gaussian kernels over the phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaussianBasis {
    centres: Vec<f64>,
    widths: Vec<f64>,
}

impl GaussianBasis {
    /// `n ≥ 1` kernels for the phase system `cs` (the caller validates `n` and `α_x`).
    pub fn new(n: usize, cs: &CanonicalSystem) -> Self {
        let centres: Vec<f64> = (0..n)
            .map(|j| {
                let s = if n > 1 {
                    j as f64 / (n - 1) as f64
                } else {
                    0.5
                };
                cs.phase(s, 1.0)
            })
            .collect();
        let widths = (0..n)
            .map(|j| {
                if n == 1 {
                    return 1.0;
                }
                let d = if j + 1 < n {
                    centres[j] - centres[j + 1]
                } else {
                    centres[j - 1] - centres[j]
                };
                4.0 * std::f64::consts::LN_2 / (d * d)
            })
            .collect();
        Self { centres, widths }
    }

    /// Number of kernels.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Whether there are no kernels (never, for a validated DMP).
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// Kernel centres `c_j` (phase units).
    pub fn centres(&self) -> &[f64] {
        &self.centres
    }

    /// Kernel widths `h_j`.
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }

    /// Writes the raw activations `ψ_j(x)` into `out` (length [`len`](Self::len)) and returns their sum.
    #[inline]
    pub fn activations(&self, x: f64, out: &mut [f64]) -> f64 {
        let mut sum = 0.0;
        for ((o, &c), &h) in out.iter_mut().zip(&self.centres).zip(&self.widths) {
            let d = x - c;
            *o = (-h * d * d).exp();
            sum += *o;
        }
        sum
    }

    /// Writes the normalised activations `ψ_j(x) / Σ_k ψ_k(x)` into `out`. Far outside the centres, where
    /// every kernel underflows, the nearest kernel takes the whole weight.
    #[inline]
    pub fn normalised(&self, x: f64, out: &mut [f64]) {
        let sum = self.activations(x, out);
        if sum > f64::MIN_POSITIVE {
            out.iter_mut().for_each(|o| *o /= sum);
        } else {
            let nearest = self
                .centres
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
                .map_or(0, |(j, _)| j);
            out.iter_mut()
                .enumerate()
                .for_each(|(j, o)| *o = f64::from(u8::from(j == nearest)));
        }
    }
}
