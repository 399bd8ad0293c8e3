//! # DMP errors
//!
//! Every fallible operation of [`crate::dmp`] returns [`DmpError`]: bad parameters, mismatched sizes and
//! non-finite inputs are reported, never panicked on.

use thiserror::Error;

use crate::config::ConfigError;

/// What went wrong while building, training, integrating or (de)serialising a DMP or a trajectory.
#[derive(Debug, Error)]
pub enum DmpError {
    /// A parameter is outside its accepted range (the crate's [`ConfigError`], keyed by the parameter's
    /// name).
    #[error("invalid parameter {0}")]
    InvalidParameter(#[from] ConfigError),
    /// Two sizes that must agree do not.
    #[error("size mismatch for {what}: expected {expected}, found {found}")]
    SizeMismatch {
        /// What was measured.
        what: &'static str,
        /// The size required.
        expected: usize,
        /// The size given.
        found: usize,
    },
    /// An input contains NaN or an infinity.
    #[error("{what} contains a non-finite value")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A demonstration is too short to train on.
    #[error("a demonstration needs at least {required} samples, found {found}")]
    TooFewSamples {
        /// Minimum number of samples.
        required: usize,
        /// Samples given.
        found: usize,
    },
    /// The regression's normal equations could not be solved.
    #[error("the regression for dimension {dim} is singular")]
    SingularRegression {
        /// The dimension whose fit failed.
        dim: usize,
    },
    /// JSON (de)serialisation failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, DmpError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DmpError::InvalidParameter(ConfigError::range(
            field,
            value.to_string(),
            "a finite number > 0",
        )))
    }
}

/// Checks that every entry of `values` is finite.
pub(crate) fn all_finite(what: &'static str, values: &[f64]) -> Result<(), DmpError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DmpError::NonFinite { what })
    }
}

/// Checks that a size is as required.
pub(crate) fn same_size(what: &'static str, expected: usize, found: usize) -> Result<(), DmpError> {
    if expected == found {
        Ok(())
    } else {
        Err(DmpError::SizeMismatch {
            what,
            expected,
            found,
        })
    }
}
