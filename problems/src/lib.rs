//! Task formulations built on the dynamics stack (to come).
#![warn(missing_docs)]
