//! # The canonical (phase) system
//!
//! One phase variable `x` drives every dimension of a DMP: `τ ẋ = −α_x x`, `x(0) = 1`, so
//! `x(t) = exp(−α_x t / τ)`. The phase is evaluated in closed form (exact at any step size) rather than
//! integrated numerically; the transformation systems are integrated numerically against it.
//!
//! The forcing term is multiplied by a *gate* `v(t)` that takes it to zero at the end of the movement. The
//! classic choice uses the phase itself (`v = x`, [`Gating::Phase`]); it decays fast early (x(τ/2) = 0.1 for
//! the default α_x), so the forcing term — and noise on its weights — has little authority over the second
//! half of a movement. [`Gating::Sigmoid`] keeps `v ≈ 1` until a chosen fraction of τ and then drops
//! (Kulvicius et al. 2012; DmpBbo's `KULVICIUS_2012_JOINING` DMP uses such a gate), so every basis function
//! shapes the movement about equally.
//!
//! ## References
//! - T. Kulvicius, K. Ning, M. Tamosiunaite, F. Wörgötter. *Joining movement sequences: modified dynamic
//!   movement primitives for robotics applications exemplified on handwriting.* IEEE Trans. Robotics
//!   28(1):145–157, 2012. doi:10.1109/TRO.2011.2163863
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives: learning
//!   attractor models for motor behaviors.* Neural Computation 25(2):328–373, 2013, eq. 2.2.
//!   doi:10.1162/NECO_a_00393

use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};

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

/// What multiplies the forcing term over time (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum Gating {
    /// `v(t) = x(t)`: the phase gates the forcing term (Ijspeert et al. 2013).
    #[default]
    Phase,
    /// `v(t) = 1 / (1 + exp(steepness · (t/τ − centre)))`: about 1 until `centre · τ`, then falling to 0 at a
    /// rate set by `steepness` (Kulvicius et al. 2012).
    Sigmoid {
        /// Where the gate is 1/2, as a fraction of τ (finite, in (0, 10]).
        centre: f64,
        /// How fast it falls there, per unit of t/τ (finite, > 0).
        steepness: f64,
    },
}

impl Gating {
    /// The gate at time `t` for time constant `tau`, where the phase is `x`.
    #[inline]
    pub fn value(&self, t: f64, tau: f64, x: f64) -> f64 {
        match *self {
            Gating::Phase => x,
            Gating::Sigmoid { centre, steepness } => {
                1.0 / (1.0 + (steepness * (t / tau - centre)).exp())
            }
        }
    }

    /// Checks the parameters, naming the first bad one.
    pub fn check(&self) -> Result<(), ConfigError> {
        if let Gating::Sigmoid { centre, steepness } = *self {
            require(
                "gating.centre",
                centre,
                centre.is_finite() && centre > 0.0 && centre <= 10.0,
                "a number in (0, 10]",
            )?;
            require(
                "gating.steepness",
                steepness,
                steepness.is_finite() && steepness > 0.0 && steepness <= 1e3,
                "a number in (0, 1000]",
            )?;
        }
        Ok(())
    }
}
