//! # Exploration covariance and its adaptation
//!
//! The exploration noise `ε ~ N(0, Σ)` is set per parameter: a [`Covariance`] is either diagonal (one variance
//! per parameter, e.g. one σ² per DMP dimension group) or a full symmetric positive semi-definite matrix.
//! After each update it stays constant, decays (`Σ ← c² Σ`, `c` a factor on the standard deviation, as dmpbbo's
//! `UpdaterCovarDecay`), or is adapted from the weighted samples (PI²-CMA / PI^BB-CMA):
//! `Σ ← (1 − λ) Σ + λ Σ_k P_k ε_k ε_kᵀ`, with a lower bound so exploration cannot collapse. The bound is
//! relative to the initial variances: with `D = diag(Σ₀)`, the eigenvalues of `D^{-1/2} Σ D^{-1/2}` are kept
//! `≥ lower_bound` (for a diagonal Σ: `Σ_pp ≥ lower_bound · Σ₀_pp`). Parameters with zero initial variance
//! never explore. The weights `P_k` are PI^BB's, or for PI² those of time step 0 (the whole-trajectory
//! cost-to-go); an update skipped on a tie leaves Σ unchanged.
//!
//! ## References
//! - F. Stulp, O. Sigaud. *Path integral policy improvement with covariance matrix adaptation.* ICML 2012.
//! - F. Stulp, O. Sigaud. *Robot skill learning: from reinforcement learning to evolution strategies.* Paladyn,
//!   Journal of Behavioral Robotics 4(1):49–61, 2013. doi:10.2478/pjbr-2013-0003

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::error::{ConfigError, OptimError};

/// The exploration covariance `Σ`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Covariance {
    /// Independent parameters: one variance each.
    Diagonal {
        /// `σ_p²`, finite and ≥ 0.
        variances: Vec<f64>,
    },
    /// A full symmetric positive semi-definite matrix.
    Full {
        /// `P × P`.
        matrix: DMatrix<f64>,
    },
}

impl Covariance {
    /// A diagonal covariance from per-parameter variances (finite, ≥ 0, at least one).
    pub fn diagonal(variances: Vec<f64>) -> Result<Self, OptimError> {
        let c = Covariance::Diagonal { variances };
        c.check()?;
        Ok(c)
    }

    /// A diagonal covariance from per-parameter standard deviations (finite, ≥ 0).
    pub fn from_std_devs(sigmas: &[f64]) -> Result<Self, OptimError> {
        if let Some(s) = sigmas.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Err(ConfigError::range("sigma", s, "finite standard deviations >= 0").into());
        }
        Self::diagonal(sigmas.iter().map(|s| s * s).collect())
    }

    /// `σ² I` for `n` parameters.
    pub fn isotropic(n: usize, sigma: f64) -> Result<Self, OptimError> {
        Self::from_std_devs(&vec![sigma; n])
    }

    /// A full covariance; must be square, finite, symmetric and positive semi-definite (up to rounding).
    pub fn full(matrix: DMatrix<f64>) -> Result<Self, OptimError> {
        let c = Covariance::Full { matrix };
        c.check()?;
        Ok(c)
    }

    /// Validates the invariants (used on construction and after deserialisation).
    pub fn check(&self) -> Result<(), OptimError> {
        match self {
            Covariance::Diagonal { variances } => {
                if variances.is_empty() {
                    return Err(OptimError::Covariance("no parameters"));
                }
                if let Some(v) = variances.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                    return Err(ConfigError::range("variances", v, "finite variances >= 0").into());
                }
            }
            Covariance::Full { matrix } => {
                let n = matrix.nrows();
                if n == 0 || matrix.ncols() != n {
                    return Err(OptimError::Covariance(
                        "the matrix must be square and non-empty",
                    ));
                }
                if !matrix.iter().all(|v| v.is_finite()) {
                    return Err(OptimError::Covariance("non-finite entries"));
                }
                let scale = matrix.amax().max(f64::MIN_POSITIVE);
                if (matrix - matrix.transpose()).amax() > 1e-9 * scale {
                    return Err(OptimError::Covariance("the matrix is not symmetric"));
                }
                let eig = SymmetricEigen::new(matrix.clone());
                if eig.eigenvalues.min() < -1e-9 * scale {
                    return Err(OptimError::Covariance(
                        "the matrix is not positive semi-definite",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Number of parameters.
    pub fn dim(&self) -> usize {
        match self {
            Covariance::Diagonal { variances } => variances.len(),
            Covariance::Full { matrix } => matrix.nrows(),
        }
    }

    /// The variances `Σ_pp`.
    pub fn diagonal_entries(&self) -> Vec<f64> {
        match self {
            Covariance::Diagonal { variances } => variances.clone(),
            Covariance::Full { matrix } => matrix.diagonal().iter().copied().collect(),
        }
    }

    /// As a dense matrix.
    pub fn to_matrix(&self) -> DMatrix<f64> {
        match self {
            Covariance::Diagonal { variances } => {
                DMatrix::from_diagonal(&DVector::from_column_slice(variances))
            }
            Covariance::Full { matrix } => matrix.clone(),
        }
    }

    /// A sampler for `N(0, Σ)`: `ε = L z`, `z ~ N(0, I)`.
    pub(crate) fn sampler(&self) -> Sampler {
        match self {
            Covariance::Diagonal { variances } => {
                Sampler::Diagonal(variances.iter().map(|v| v.sqrt()).collect())
            }
            Covariance::Full { matrix } => {
                let eig = SymmetricEigen::new(matrix.clone());
                let sq = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
                Sampler::Full(eig.eigenvectors * DMatrix::from_diagonal(&sq))
            }
        }
    }

    /// `Σ ← factor² Σ`.
    pub(crate) fn scale_std(&mut self, factor: f64) {
        let f2 = factor * factor;
        match self {
            Covariance::Diagonal { variances } => variances.iter_mut().for_each(|v| *v *= f2),
            Covariance::Full { matrix } => *matrix *= f2,
        }
    }

    /// `Σ ← (1 − λ) Σ + λ Σ_k w_k ε_k ε_kᵀ`, then the lower bound relative to `initial` (the initial variances).
    pub(crate) fn adapt(
        &mut self,
        eps: &[Vec<f64>],
        weights: &[f64],
        learning_rate: f64,
        lower_bound: f64,
        diagonal_only: bool,
        initial: &[f64],
    ) {
        let n = self.dim();
        if diagonal_only {
            let mut est = vec![0.0; n];
            for (e, &w) in eps.iter().zip(weights) {
                for (s, &x) in est.iter_mut().zip(e) {
                    *s += w * x * x;
                }
            }
            let mut v = self.diagonal_entries();
            for p in 0..n {
                v[p] = (1.0 - learning_rate) * v[p] + learning_rate * est[p];
                v[p] = if initial[p] > 0.0 {
                    v[p].max(lower_bound * initial[p])
                } else {
                    0.0
                };
            }
            *self = Covariance::Diagonal { variances: v };
        } else {
            let mut est = DMatrix::zeros(n, n);
            for (e, &w) in eps.iter().zip(weights) {
                let e = DVector::from_column_slice(e);
                est.ger(w, &e, &e, 1.0);
            }
            let mut m = self.to_matrix() * (1.0 - learning_rate) + est * learning_rate;
            // Normalise by the initial scales, clamp the eigenvalues, map back.
            let d: Vec<f64> = initial.iter().map(|v| v.sqrt()).collect();
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] = if d[i] > 0.0 && d[j] > 0.0 {
                        m[(i, j)] / (d[i] * d[j])
                    } else {
                        0.0
                    };
                }
            }
            m = (&m + m.transpose()) * 0.5;
            let mut eig = SymmetricEigen::new(m);
            eig.eigenvalues
                .iter_mut()
                .for_each(|l| *l = l.max(lower_bound));
            let mut m = eig.recompose();
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] *= d[i] * d[j];
                }
            }
            m = (&m + m.transpose()) * 0.5;
            *self = Covariance::Full { matrix: m };
        }
    }
}

/// Draws `ε ~ N(0, Σ)`.
pub(crate) enum Sampler {
    Diagonal(Vec<f64>),
    Full(DMatrix<f64>),
}

impl Sampler {
    pub(crate) fn sample<R: Rng>(&self, rng: &mut R) -> Vec<f64> {
        match self {
            Sampler::Diagonal(s) => s
                .iter()
                .map(|&s| {
                    let z: f64 = rng.sample(StandardNormal);
                    s * z
                })
                .collect(),
            Sampler::Full(l) => {
                let z = DVector::from_fn(l.ncols(), |_, _| rng.sample::<f64, _>(StandardNormal));
                (l * z).iter().copied().collect()
            }
        }
    }
}
