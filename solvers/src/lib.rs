//! Solvers (to come).
#![warn(missing_docs)]
