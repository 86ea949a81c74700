//! Why a simulation step could not be taken.

use thiserror::Error;

use crate::ModelError;

/// Why a simulation step could not be taken.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The dynamics algorithms rejected the state.
    #[error("model: {0}")]
    Model(#[from] ModelError),
    /// An argument or setting is invalid.
    #[error("invalid input: {0}")]
    Invalid(String),
    /// The state, a torque or a contact impulse stopped being finite.
    #[error("not finite: {0}")]
    NonFinite(String),
    /// A matrix that must be positive definite is not.
    #[error("singular matrix: {0}")]
    Singular(&'static str),
}
