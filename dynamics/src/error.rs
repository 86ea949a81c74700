//! The error type of the crate: bad input is a value, never a panic.

use thiserror::Error;

/// Everything that can go wrong when building a model or calling an algorithm on bad data.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A vector or matrix argument has the wrong size.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// The size the model requires.
        expected: usize,
        /// The size given.
        got: usize,
    },
    /// A `Data` was used with a model it was not made from.
    #[error("data does not match the model: {0}")]
    DataMismatch(String),
    /// A configuration or velocity is unusable (non-finite entries, a zero or non-unit quaternion).
    #[error("invalid state: {0}")]
    InvalidState(String),
    /// A body index beyond the model's bodies.
    #[error("body index {index} out of range (the model has {count} bodies)")]
    BodyIndex {
        /// The index given.
        index: usize,
        /// The number of bodies.
        count: usize,
    },
    /// No body or frame has this name.
    #[error("no body or frame named '{0}'")]
    UnknownName(String),
    /// The model being built is inconsistent.
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// The algorithm needs a floating-base (free-flyer root) model.
    #[error("the model has no floating base")]
    NotFloatingBase,
    /// A matrix that must be positive definite is not (for example a zero articulated inertia).
    #[error("singular matrix in {0}")]
    Singular(&'static str),
    /// A URDF file cannot be read or uses a feature this crate does not model.
    #[error("URDF: {0}")]
    Urdf(String),
}
