//! # The canonical (phase) system
//!
//! One phase variable `x` drives every dimension of a DMP: `τ ẋ = −α_x x`, `x(0) = 1`, so
//! `x(t) = exp(−α_x t / τ)`. The phase is evaluated in closed form (exact at any step size) rather than
//! integrated numerically; the transformation systems are integrated numerically against it.
//!
//! ## References
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives: learning
//!   attractor models for motor behaviors.* Neural Computation 25(2):328–373, 2013, eq. 2.2.
//!   doi:10.1162/NECO_a_00393

use serde::{Deserialize, Serialize};

/// The exponentially decaying phase `x(t) = exp(−α_x t / τ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CanonicalSystem {
    /// Decay rate `α_x` (> 0); `x(τ) = exp(−α_x)`.
    pub alpha_x: f64,
}

impl CanonicalSystem {
    /// Phase at time `t` for time constant `tau`.
    #[inline]
    pub fn phase(&self, t: f64, tau: f64) -> f64 {
        (-self.alpha_x * t / tau).exp()
    }

    /// Time at which the phase reaches `x` (`0 < x ≤ 1`) for time constant `tau`.
    pub fn time_of_phase(&self, x: f64, tau: f64) -> f64 {
        -x.ln() * tau / self.alpha_x
    }
}
