//! Models of the state-estimation uncertainty in the object's position (Stulp et al. 2011, Sec. IV): the
//! robot plans for the mean, the object is really somewhere drawn from a distribution. The paper's is a 2-D
//! Gaussian with standard deviations σ_major along an axis rotated by α about z and σ_minor across it
//! ([`RotatedGaussian`]). The paper notes that "in principle, any (multi-modal) distribution can be used";
//! beyond it this module offers a mixture of Gaussians ([`GaussianMixture`]: several pose hypotheses),
//! position plus yaw ([`PoseGaussian`]: for objects that are not rotationally symmetric) and a uniform
//! rectangle ([`UniformRectangle`]: bounds without a preferred value). A learning configuration chooses one
//! with its `[uncertainty]` table ([`UncertaintySpec`]), and [`UncertaintySpec::matched_gaussian`] gives the
//! single Gaussian with the same position covariance, the model a learner that assumes one Gaussian would use.

use crate::config::{require, ConfigError};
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

impl PositionDistribution for Box<dyn PositionDistribution> {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        self.as_ref().sample(rng)
    }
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

/// Why a distribution has no matched Gaussian ([`UncertaintySpec::matched_gaussian`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MatchedError {
    /// Its own settings are refused.
    #[error(transparent)]
    Settings(#[from] ConfigError),
    /// Its covariance gives no Gaussian.
    #[error(transparent)]
    Gaussian(#[from] UncertaintyError),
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

/// One weighted component of a [`GaussianMixture`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixtureComponent {
    /// Mixing weight (normalised by the mixture).
    pub weight: f64,
    /// Mean offset (x, y) from the nominal position, m.
    pub mean: [f64; 2],
    /// The component's spread about its mean.
    pub spread: RotatedGaussian,
}

/// A mixture of 2-D Gaussians: several hypotheses of where the object is, as a tracker with an ambiguous
/// detection reports them (the paper, Sec. IV: "in principle, any (multi-modal) distribution can be used").
/// A draw picks a component with probability equal to its weight, then samples it.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianMixture {
    components: Vec<MixtureComponent>,
    cumulative: Vec<f64>,
}

impl GaussianMixture {
    /// Checks the components: at least one, at most 64, weights finite and > 0 (normalised here), means
    /// finite and within 1 m.
    pub fn new(components: Vec<MixtureComponent>) -> Result<Self, UncertaintyError> {
        if components.is_empty() || components.len() > 64 {
            return Err(UncertaintyError {
                field: "components",
                value: components.len() as f64,
                expected: "1 to 64 components",
            });
        }
        for c in &components {
            if !(c.weight.is_finite() && c.weight > 0.0) {
                return Err(UncertaintyError {
                    field: "weight",
                    value: c.weight,
                    expected: "a finite weight > 0",
                });
            }
            if let Some(&m) = c.mean.iter().find(|m| !(m.is_finite() && m.abs() <= 1.0)) {
                return Err(UncertaintyError {
                    field: "mean",
                    value: m,
                    expected: "a finite offset within 1 m",
                });
            }
        }
        let mut mixture = GaussianMixture {
            components,
            cumulative: Vec::new(),
        };
        let mut acc = 0.0;
        mixture.cumulative = mixture
            .weights()
            .iter()
            .map(|w| {
                acc += w;
                acc
            })
            .collect();
        Ok(mixture)
    }

    /// The components, weights as given.
    pub fn components(&self) -> &[MixtureComponent] {
        &self.components
    }

    /// Normalised weights. The weights are first scaled by a power of two that brings the largest into
    /// [1, 2), so that their sum (of at most 64 terms) cannot overflow, whatever finite weights are given
    /// (`1.7e308` beside `1e308`); a power-of-two scaling is exact, so weights whose plain sum is finite
    /// normalise to exactly the same numbers as without it.
    pub fn weights(&self) -> Vec<f64> {
        let largest = self.components.iter().map(|c| c.weight).fold(0.0, f64::max);
        let scale = power_of_two_scale(largest);
        let scaled: Vec<f64> = self
            .components
            .iter()
            .map(|c| c.weight * scale[0] * scale[1])
            .collect();
        let total: f64 = scaled.iter().sum();
        scaled.iter().map(|w| w / total).collect()
    }

    /// The mixture's mean offset, m.
    pub fn mean(&self) -> [f64; 2] {
        let w = self.weights();
        let mut m = [0.0; 2];
        for (c, w) in self.components.iter().zip(&w) {
            m[0] += w * c.mean[0];
            m[1] += w * c.mean[1];
        }
        m
    }

    /// The mixture's covariance about its mean: `Σ_i w_i (Σ_i + μ_i μ_iᵀ) − μ μᵀ`, m².
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let w = self.weights();
        let mu = self.mean();
        let mut s = [[0.0; 2]; 2];
        for (c, w) in self.components.iter().zip(&w) {
            let ci = c.spread.covariance();
            for i in 0..2 {
                for j in 0..2 {
                    s[i][j] += w * (ci[i][j] + c.mean[i] * c.mean[j]);
                }
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                s[i][j] -= mu[i] * mu[j];
            }
        }
        s
    }
}

/// Two powers of two whose product brings `x` (finite, > 0) into [1, 2): `x · a · b` is exact. Two factors,
/// because the factor a subnormal `x` needs (up to 2^1074) is not itself a finite `f64`.
fn power_of_two_scale(x: f64) -> [f64; 2] {
    let pow2 = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    if !(x.is_finite() && x > 0.0) {
        return [1.0, 1.0];
    }
    // A subnormal x is first brought into the normal range (exactly: 2^600 is a power of two).
    let (x, first) = if x < f64::MIN_POSITIVE {
        (x * pow2(600), pow2(600))
    } else {
        (x, 1.0)
    };
    let exponent = ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    // 2^-exponent for exponent in [-1022, 1023]: 2^-1023 is subnormal, so split it in two halves.
    let (a, b) = (-exponent / 2, -exponent - (-exponent / 2));
    [first * pow2(a), pow2(b)]
}

impl PositionDistribution for GaussianMixture {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        let u: f64 = rng.random();
        let k = self
            .cumulative
            .iter()
            .position(|&c| u < c)
            .unwrap_or(self.components.len() - 1);
        let c = &self.components[k];
        let o = c.spread.sample(rng);
        ObjectOffset {
            dx: c.mean[0] + o.dx,
            dy: c.mean[1] + o.dy,
            yaw: 0.0,
        }
    }
}

/// Position and orientation uncertainty: the paper's rotated Gaussian on the table plus an independent
/// Gaussian yaw about the object's vertical axis (for an object that is not rotationally symmetric, such as
/// the T-shape, whose pose estimate is uncertain in both).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseGaussian {
    /// The position part.
    pub position: RotatedGaussian,
    /// Standard deviation of the yaw, rad.
    pub yaw_sigma: f64,
}

impl PoseGaussian {
    /// Checks the yaw σ: finite, in [0, π/2] rad.
    pub fn new(position: RotatedGaussian, yaw_sigma: f64) -> Result<Self, UncertaintyError> {
        if !(yaw_sigma.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(&yaw_sigma)) {
            return Err(UncertaintyError {
                field: "yaw_sigma",
                value: yaw_sigma,
                expected: "a finite standard deviation in [0, 90] degrees",
            });
        }
        Ok(PoseGaussian {
            position,
            yaw_sigma,
        })
    }
}

impl PositionDistribution for PoseGaussian {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        let mut o = self.position.sample(rng);
        let z: f64 = StandardNormal.sample(rng);
        o.yaw = self.yaw_sigma * z;
        o
    }
}

/// A uniform distribution over a rectangle centred on the nominal position, its long side rotated by `alpha`
/// about z: an estimate known only to lie within bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformRectangle {
    /// Half the side along the rotated major axis, m.
    pub half_major: f64,
    /// Half the side across it, m.
    pub half_minor: f64,
    /// Orientation of the major side about z, rad.
    pub alpha: f64,
}

impl UniformRectangle {
    /// Checks the half-sides (finite, in [0, 1] m) and α (finite).
    pub fn new(half_major: f64, half_minor: f64, alpha: f64) -> Result<Self, UncertaintyError> {
        for (field, value) in [("half_major", half_major), ("half_minor", half_minor)] {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(UncertaintyError {
                    field,
                    value,
                    expected: "a finite half-side in [0, 1] m",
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
        Ok(UniformRectangle {
            half_major,
            half_minor,
            alpha,
        })
    }

    /// The covariance, m²: a uniform side of half-width `a` has variance `a²/3`.
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        RotatedGaussian {
            sigma_major: self.half_major / 3f64.sqrt(),
            sigma_minor: self.half_minor / 3f64.sqrt(),
            alpha: self.alpha,
        }
        .covariance()
    }
}

impl PositionDistribution for UniformRectangle {
    fn sample(&self, rng: &mut dyn rand::RngCore) -> ObjectOffset {
        let u: f64 = rng.random_range(-1.0..=1.0);
        let v: f64 = rng.random_range(-1.0..=1.0);
        let (major, minor) = (u * self.half_major, v * self.half_minor);
        let (c, s) = (self.alpha.cos(), self.alpha.sin());
        ObjectOffset {
            dx: c * major - s * minor,
            dy: s * major + c * minor,
            yaw: 0.0,
        }
    }
}

/// The rotated Gaussian with a given 2×2 covariance (m²): the eigenvectors give α, the square roots of the
/// eigenvalues σ_major ≥ σ_minor. For a circular covariance α = 0.
pub fn gaussian_with_covariance(cov: [[f64; 2]; 2]) -> Result<RotatedGaussian, UncertaintyError> {
    let (a, b, d) = (cov[0][0], cov[0][1], cov[1][1]);
    let mean = 0.5 * (a + d);
    let half_gap = (0.25 * (a - d).powi(2) + b * b).sqrt();
    let (l1, l2) = (mean + half_gap, (mean - half_gap).max(0.0));
    let alpha = if half_gap <= 1e-15 * mean.abs().max(f64::MIN_POSITIVE) {
        0.0
    } else {
        0.5 * (2.0 * b).atan2(a - d)
    };
    RotatedGaussian::new(l1.max(0.0).sqrt(), l2.sqrt(), alpha)
}

/// Which distribution the object's position is drawn from (lengths in cm, angles in degrees, as the command
/// line takes them): a learning configuration's one uncertainty setting ([`crate::session::LearnConfig`]).
/// Its default is the paper's rotated Gaussian ([`UncertaintySpec::PAPER`]). A configuration file writes the
/// Gaussian as the flat keys `alpha_deg`, `sigma_major_cm`, `sigma_minor_cm` (as every session has recorded
/// it) and any other kind as an `[uncertainty]` table, which may also hold `kind = "gaussian"`.
///
/// ```
/// use pi2grasp::grasp::uncertainty::UncertaintySpec;
/// let u: UncertaintySpec = toml::from_str(
///     "kind = \"uniform\"\nhalf_major_cm = 8.66\nhalf_minor_cm = 0.87\nalpha_deg = 45.0",
/// ).unwrap();
/// u.check().unwrap();
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum UncertaintySpec {
    /// The paper's rotated Gaussian.
    Gaussian {
        /// Orientation of the major axis, degrees.
        alpha_deg: f64,
        /// σ along the major axis, cm.
        sigma_major_cm: f64,
        /// σ across it, cm.
        sigma_minor_cm: f64,
    },
    /// A mixture of rotated Gaussians. The robot plans for the mixture's mean, so the weighted mean of the
    /// components' `mean_cm` must be (0, 0).
    Mixture {
        /// The components.
        components: Vec<ComponentSpec>,
    },
    /// Position (rotated Gaussian) and yaw (Gaussian, `yaw_sigma_deg`).
    Pose {
        /// Orientation of the major axis, degrees.
        alpha_deg: f64,
        /// σ along the major axis, cm.
        sigma_major_cm: f64,
        /// σ across it, cm.
        sigma_minor_cm: f64,
        /// σ of the yaw about the vertical, degrees.
        yaw_sigma_deg: f64,
    },
    /// Uniform over a rectangle centred on the nominal position.
    Uniform {
        /// Orientation of the long side, degrees.
        alpha_deg: f64,
        /// Half the side along α, cm.
        half_major_cm: f64,
        /// Half the side across α, cm.
        half_minor_cm: f64,
    },
}

/// The paper's α: the major axis 45° from the approach (Stulp et al. 2011, Sec. V-A).
pub const PAPER_ALPHA_DEG: f64 = 45.0;
/// The paper's σ along the major axis, cm.
pub const PAPER_SIGMA_MAJOR_CM: f64 = 5.0;
/// The paper's σ across it, cm.
pub const PAPER_SIGMA_MINOR_CM: f64 = 0.5;

impl Default for UncertaintySpec {
    /// [`UncertaintySpec::PAPER`].
    fn default() -> Self {
        UncertaintySpec::PAPER
    }
}

/// One component of `kind = "mixture"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSpec {
    /// Mixing weight (> 0; the weights are normalised).
    pub weight: f64,
    /// Mean offset (x, y) from the nominal position, cm.
    pub mean_cm: [f64; 2],
    /// Orientation of the component's major axis, degrees.
    pub alpha_deg: f64,
    /// σ along its major axis, cm.
    pub sigma_major_cm: f64,
    /// σ across it, cm.
    pub sigma_minor_cm: f64,
}

/// A distribution built from an [`UncertaintySpec`], with the moments the comparison needs.
pub struct BuiltDistribution {
    /// The sampler.
    pub distribution: Box<dyn PositionDistribution>,
    /// Covariance of the position part, m².
    pub covariance: [[f64; 2]; 2],
    /// Standard deviation of the yaw, rad (0 for the position-only kinds).
    pub yaw_sigma: f64,
}

/// Whether `deg` is an orientation α the tool accepts: finite, in [−360, 360] degrees (every command, session
/// and experiment file checks α with this one rule).
pub fn is_alpha_deg(deg: f64) -> bool {
    deg.is_finite() && deg.abs() <= 360.0
}

/// Whether `cm` is a position standard deviation the tool accepts: finite, in [0, 50] cm (half a metre
/// covers the table; the paper's widest is 5 cm).
pub fn is_sigma_cm(cm: f64) -> bool {
    cm.is_finite() && (0.0..=50.0).contains(&cm)
}

/// What [`is_alpha_deg`] accepts, in the words of a refusal.
pub(crate) const ALPHA_DEG_EXPECTED: &str = "a finite angle in [-360, 360] degrees";
/// What [`is_sigma_cm`] accepts, in the words of a refusal.
pub(crate) const SIGMA_CM_EXPECTED: &str = "a finite standard deviation in [0, 50] cm";

/// Refuses an orientation [`is_alpha_deg`] does not accept, naming it `key` (every check of an α, in a
/// session's configuration, an experiment's file or on the command line, goes through here).
pub fn check_alpha_deg(key: &str, deg: f64) -> Result<(), ConfigError> {
    require(key, deg, is_alpha_deg(deg), ALPHA_DEG_EXPECTED)
}

/// Refuses a standard deviation [`is_sigma_cm`] does not accept, naming it `key` (every check of a σ).
pub fn check_sigma_cm(key: &str, cm: f64) -> Result<(), ConfigError> {
    require(key, cm, is_sigma_cm(cm), SIGMA_CM_EXPECTED)
}

/// Why an `[uncertainty]` table was refused: the key (`uncertainty.<key>`) and what it must be.
fn spec_error(key: &str, value: impl std::fmt::Display, expected: &str) -> ConfigError {
    ConfigError::range(format!("uncertainty.{key}"), value, expected)
}

/// A distribution's own refusal, as a rule of the `[uncertainty]` table.
fn spec_rule(e: impl std::fmt::Display) -> ConfigError {
    ConfigError::rule(format!("uncertainty: {e}"))
}

fn gaussian_cm(
    prefix: &str,
    alpha_deg: f64,
    sigma_major_cm: f64,
    sigma_minor_cm: f64,
) -> Result<RotatedGaussian, ConfigError> {
    let key = |k: &str| format!("uncertainty.{prefix}{k}");
    check_sigma_cm(&key("sigma_major_cm"), sigma_major_cm)?;
    check_sigma_cm(&key("sigma_minor_cm"), sigma_minor_cm)?;
    check_alpha_deg(&key("alpha_deg"), alpha_deg)?;
    RotatedGaussian::new(
        sigma_major_cm / 100.0,
        sigma_minor_cm / 100.0,
        alpha_deg.to_radians(),
    )
    .map_err(spec_rule)
}

impl UncertaintySpec {
    /// The paper's distribution: α = 45°, σ 5 × 0.5 cm (Stulp et al. 2011, Sec. V-A).
    pub const PAPER: UncertaintySpec = UncertaintySpec::Gaussian {
        alpha_deg: PAPER_ALPHA_DEG,
        sigma_major_cm: PAPER_SIGMA_MAJOR_CM,
        sigma_minor_cm: PAPER_SIGMA_MINOR_CM,
    };

    /// The paper's rotated Gaussian with these values.
    pub fn gaussian(alpha_deg: f64, sigma_major_cm: f64, sigma_minor_cm: f64) -> Self {
        UncertaintySpec::Gaussian {
            alpha_deg,
            sigma_major_cm,
            sigma_minor_cm,
        }
    }

    /// The distribution, checking every value and naming the first bad key.
    pub fn build(&self) -> Result<BuiltDistribution, ConfigError> {
        match self {
            UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            } => {
                let g = gaussian_cm("", *alpha_deg, *sigma_major_cm, *sigma_minor_cm)?;
                Ok(BuiltDistribution {
                    covariance: g.covariance(),
                    distribution: Box::new(g),
                    yaw_sigma: 0.0,
                })
            }
            UncertaintySpec::Pose {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
                yaw_sigma_deg,
            } => {
                let g = gaussian_cm("", *alpha_deg, *sigma_major_cm, *sigma_minor_cm)?;
                if !(yaw_sigma_deg.is_finite() && (0.0..=90.0).contains(yaw_sigma_deg)) {
                    return Err(spec_error(
                        "yaw_sigma_deg",
                        yaw_sigma_deg,
                        "a finite standard deviation in [0, 90] degrees",
                    ));
                }
                let p = PoseGaussian::new(g, yaw_sigma_deg.to_radians()).map_err(spec_rule)?;
                Ok(BuiltDistribution {
                    covariance: g.covariance(),
                    yaw_sigma: p.yaw_sigma,
                    distribution: Box::new(p),
                })
            }
            UncertaintySpec::Uniform {
                alpha_deg,
                half_major_cm,
                half_minor_cm,
            } => {
                for (k, v) in [
                    ("half_major_cm", half_major_cm),
                    ("half_minor_cm", half_minor_cm),
                ] {
                    if !(v.is_finite() && (0.0..=100.0).contains(v)) {
                        return Err(spec_error(k, v, "a finite half-side in [0, 100] cm"));
                    }
                }
                check_alpha_deg("uncertainty.alpha_deg", *alpha_deg)?;
                let u = UniformRectangle::new(
                    half_major_cm / 100.0,
                    half_minor_cm / 100.0,
                    alpha_deg.to_radians(),
                )
                .map_err(spec_rule)?;
                Ok(BuiltDistribution {
                    covariance: u.covariance(),
                    distribution: Box::new(u),
                    yaw_sigma: 0.0,
                })
            }
            UncertaintySpec::Mixture { components } => {
                if components.is_empty() || components.len() > 64 {
                    return Err(spec_error(
                        "components",
                        format!("{} entries", components.len()),
                        "1 to 64 components",
                    ));
                }
                let mut parts = Vec::with_capacity(components.len());
                for (i, c) in components.iter().enumerate() {
                    let prefix = format!("components[{i}].");
                    if !(c.weight.is_finite() && c.weight > 0.0) {
                        return Err(spec_error(
                            &format!("{prefix}weight"),
                            c.weight,
                            "a finite weight > 0",
                        ));
                    }
                    if let Some(m) = c
                        .mean_cm
                        .iter()
                        .find(|m| !(m.is_finite() && m.abs() <= 100.0))
                    {
                        return Err(spec_error(
                            &format!("{prefix}mean_cm"),
                            m,
                            "finite offsets within 100 cm",
                        ));
                    }
                    parts.push(MixtureComponent {
                        weight: c.weight,
                        mean: [c.mean_cm[0] / 100.0, c.mean_cm[1] / 100.0],
                        spread: gaussian_cm(
                            &prefix,
                            c.alpha_deg,
                            c.sigma_major_cm,
                            c.sigma_minor_cm,
                        )?,
                    });
                }
                let m = GaussianMixture::new(parts).map_err(spec_rule)?;
                let mu = m.mean();
                if mu.iter().any(|x| x.abs() > 1e-6) {
                    return Err(spec_error(
                        "components",
                        format!(
                            "a weighted mean of ({:.3}, {:.3}) cm",
                            mu[0] * 100.0,
                            mu[1] * 100.0
                        ),
                        "a weighted mean of mean_cm at (0, 0): the robot plans for the distribution's mean",
                    ));
                }
                Ok(BuiltDistribution {
                    covariance: m.covariance(),
                    distribution: Box::new(m),
                    yaw_sigma: 0.0,
                })
            }
        }
    }

    /// Checks every value (see [`UncertaintySpec::build`]).
    pub fn check(&self) -> Result<(), ConfigError> {
        self.build().map(|_| ())
    }

    /// The paper's single rotated Gaussian with the same position covariance, and no yaw: the distribution a
    /// learner that models the uncertainty as one Gaussian would train on.
    pub fn matched_gaussian(&self) -> Result<RotatedGaussian, MatchedError> {
        Ok(gaussian_with_covariance(self.build()?.covariance)?)
    }

    /// One line describing the distribution with its values, as the start-up line of `learn` shows it.
    pub fn summary(&self) -> String {
        match self {
            UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            } => format!("gaussian alpha {alpha_deg} deg, sigma {sigma_major_cm} x {sigma_minor_cm} cm"),
            UncertaintySpec::Mixture { components } => {
                let parts: Vec<String> = components
                    .iter()
                    .map(|c| {
                        format!(
                            "{} at ({}, {}) cm, alpha {} deg, sigma {} x {} cm",
                            c.weight,
                            c.mean_cm[0],
                            c.mean_cm[1],
                            c.alpha_deg,
                            c.sigma_major_cm,
                            c.sigma_minor_cm
                        )
                    })
                    .collect();
                format!(
                    "mixture of {} Gaussians (weight, mean, spread: {})",
                    components.len(),
                    parts.join("; ")
                )
            }
            UncertaintySpec::Pose {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
                yaw_sigma_deg,
            } => format!(
                "pose: alpha {alpha_deg} deg, sigma {sigma_major_cm} x {sigma_minor_cm} cm, yaw sigma {yaw_sigma_deg} deg"
            ),
            UncertaintySpec::Uniform {
                alpha_deg,
                half_major_cm,
                half_minor_cm,
            } => format!(
                "uniform rectangle alpha {alpha_deg} deg, half-sides {half_major_cm} x {half_minor_cm} cm"
            ),
        }
    }

    /// A short name of the kind (`gaussian`, `mixture`, `pose`, `uniform`).
    pub fn kind(&self) -> &'static str {
        match self {
            UncertaintySpec::Gaussian { .. } => "gaussian",
            UncertaintySpec::Mixture { .. } => "mixture",
            UncertaintySpec::Pose { .. } => "pose",
            UncertaintySpec::Uniform { .. } => "uniform",
        }
    }
}
