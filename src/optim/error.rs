//! # Optimiser errors
//!
//! [`ConfigError`] (the crate's, [`crate::config`]) names a bad configuration field and its accepted
//! range; [`OptimError`] wraps it with the errors of a running optimisation (mismatched sizes, non-finite
//! costs, a failing observer).

use thiserror::Error;

/// A configuration or construction parameter outside its accepted range: the crate's one
/// [`crate::config::ConfigError`], its key the field's name as the serialised configuration spells it.
pub use crate::config::ConfigError;

/// Anything that can stop an optimisation.
#[derive(Debug, Error)]
pub enum OptimError {
    /// Invalid parameters.
    #[error(transparent)]
    Config(#[from] ConfigError),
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
    /// A roll-out's cost is NaN or infinite.
    #[error("roll-out {index} ({kind}) of update {update} returned a non-finite cost")]
    NonFiniteCost {
        /// Update index.
        update: usize,
        /// Roll-out kind.
        kind: &'static str,
        /// Roll-out index.
        index: usize,
    },
    /// A roll-out's per-time-step costs do not match the policy structure's number of time steps.
    #[error("roll-out {index} has {found} per-time-step costs, the policy structure has {expected} time steps")]
    CostLength {
        /// Roll-out index within the update.
        index: usize,
        /// Time steps of the policy structure.
        expected: usize,
        /// Costs given.
        found: usize,
    },
    /// PI² was chosen but no policy structure was given.
    #[error("the PI² update needs a policy structure (the per-time-step basis vectors)")]
    MissingPolicyStructure,
    /// The covariance is not symmetric positive semi-definite, or not finite.
    #[error("invalid covariance: {0}")]
    Covariance(&'static str),
    /// An observer failed.
    #[error("observer failed: {0}")]
    Observer(Box<dyn std::error::Error + Send + Sync>),
    /// The checkpointer could not record or save the state.
    #[error("checkpoint failed: {0}")]
    Checkpoint(Box<dyn std::error::Error + Send + Sync>),
    /// JSON (de)serialisation failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
}

pub(crate) fn same_size(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), OptimError> {
    if expected == found {
        Ok(())
    } else {
        Err(OptimError::SizeMismatch {
            what,
            expected,
            found,
        })
    }
}
