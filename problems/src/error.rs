//! Errors of the problem builders and the corpus.

use thiserror::Error;

/// Why an instance could not be built, saved or loaded.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// The robot model rejected the state or a query.
    #[error("model: {0}")]
    Model(#[from] dynamics::ModelError),
    /// The assembled QP is invalid (a NaN in the state shows up here).
    #[error("qp: {0}")]
    Qp(#[from] solvers::QpError),
    /// The assembled HQP is invalid.
    #[error("hqp: {0}")]
    Hqp(#[from] solvers::hqp::HqpError),
    /// An argument is out of range or inconsistent.
    #[error("invalid input: {0}")]
    Invalid(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A corpus file is malformed, truncated or corrupted.
    #[error("{path}: {reason}")]
    Corrupt {
        /// File path.
        path: String,
        /// What is wrong.
        reason: String,
    },
}

impl ProblemError {
    pub(crate) fn invalid(why: impl Into<String>) -> Self {
        Self::Invalid(why.into())
    }
}
