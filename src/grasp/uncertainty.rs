//! Models of the state-estimation uncertainty in the object's position (Stulp et al. 2011, Sec. IV): the
//! robot plans for the mean, the object is really somewhere drawn from a distribution. The paper's is a 2-D
//! Gaussian with standard deviations σ_major along an axis rotated by α about z and σ_minor across it.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// An offset of the object from its nominal pose: on the table (x, y in m) and about z (yaw, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectOffset {
    /// Along world x, m.
    pub dx: f64,
    /// Along world y, m.
    pub dy: f64,
    /// About world z, rad.
    pub yaw: f64,
}

/// Where the object may really be, relative to where the robot thinks it is.
pub trait PositionDistribution: Send + Sync {
    /// Draws one offset.
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset;
}

/// The paper's distribution: a 2-D Gaussian whose major axis is rotated by `alpha` about z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotatedGaussian {
    /// Standard deviation along the major axis, m.
    pub sigma_major: f64,
    /// Standard deviation along the minor axis, m.
    pub sigma_minor: f64,
    /// Orientation of the major axis about z, rad (0 = along world x).
    pub alpha: f64,
}

/// Why a distribution's parameters were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid uncertainty parameter {field} = {value}: expected {expected}")]
pub struct UncertaintyError {
    /// The parameter.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The accepted range.
    pub expected: &'static str,
}

impl RotatedGaussian {
    /// Checks the parameters: σ finite and in [0, 1 m], α finite.
    pub fn new(sigma_major: f64, sigma_minor: f64, alpha: f64) -> Result<Self, UncertaintyError> {
        for (field, value) in [("sigma_major", sigma_major), ("sigma_minor", sigma_minor)] {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(UncertaintyError {
                    field,
                    value,
                    expected: "a finite standard deviation in [0, 1] m",
                });
            }
        }
        if !alpha.is_finite() {
            return Err(UncertaintyError {
                field: "alpha",
                value: alpha,
                expected: "a finite angle",
            });
        }
        Ok(RotatedGaussian {
            sigma_major,
            sigma_minor,
            alpha,
        })
    }

    /// The 2×2 covariance matrix `[[xx, xy], [xy, yy]]`, m².
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let (c, s) = (self.alpha.cos(), self.alpha.sin());
        let (a, b) = (self.sigma_major.powi(2), self.sigma_minor.powi(2));
        [
            [a * c * c + b * s * s, (a - b) * c * s],
            [(a - b) * c * s, a * s * s + b * c * c],
        ]
    }
}

impl PositionDistribution for RotatedGaussian {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        let u: f64 = StandardNormal.sample(rng);
        let v: f64 = StandardNormal.sample(rng);
        let (major, minor) = (u * self.sigma_major, v * self.sigma_minor);
        let (c, s) = (self.alpha.cos(), self.alpha.sin());
        ObjectOffset {
            dx: c * major - s * minor,
            dy: s * major + c * minor,
            yaw: 0.0,
        }
    }
}

/// A Gaussian position distribution plus a uniform yaw in `[-max_yaw, max_yaw]` (for objects that are not
/// rotationally symmetric).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WithYaw {
    /// The position part.
    pub position: RotatedGaussian,
    /// Largest yaw offset, rad.
    pub max_yaw: f64,
}

impl PositionDistribution for WithYaw {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        let mut o = self.position.sample(rng);
        if self.max_yaw > 0.0 {
            o.yaw = rng.random_range(-self.max_yaw..=self.max_yaw);
        }
        o
    }
}
