//! Rigid-body dynamics (to come).
#![warn(missing_docs)]
