//! QP solvers behind one interface, judged by one metrics function.
//!
//! Problems are convex QPs in the qpsolvers standard form
//!
//! ```text
//! minimise ½ xᵀPx + qᵀx   subject to   G x ≤ h,   A x = b,   lb ≤ x ≤ ub
//! ```
//!
//! with `P` symmetric positive semidefinite and every matrix sparse ([`CscMatrix`]). A solver
//! implements [`Solver`] (set up once for a structure, solve many times); the [`Runner`] times
//! its calls with the suite's clock and judges the result with [`MetricsWork::evaluate`], the
//! qpbenchmark metrics, against the [`ToleranceProfile`]s.
//!
//! Solvers: [`DrIpm`] (the thesis's dual-regularised interior point), and adapters to
//! Clarabel ([`ClarabelSolver`]) and OSQP ([`OsqpSolver`]).
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read clearer there than zips.
#![allow(clippy::needless_range_loop)]

mod active_set;
mod admm;
mod clarabel_adapter;
mod csc;
pub mod dd;
mod dual_active_set;
pub mod hqp;
mod ipm;
mod kernels;
mod kkt_pattern;
mod layout;
pub mod ldl;
pub mod maros;
mod matfile;
pub mod memory;
mod metrics;
mod osqp_adapter;
mod polish;
mod qp;
pub mod random;
mod scaling;
mod settings;
mod solution;
mod solver;

pub use active_set::{
    ActiveConstraint, ActiveSetSettings, ActiveSetSolver, AntiCycling, KktUpdate,
};
pub use admm::{AdmmSettings, AdmmSolver};
pub use clarabel_adapter::ClarabelSolver;
pub use csc::CscMatrix;
pub use dual_active_set::{DualActiveSetSettings, DualActiveSetSolver};
pub use ipm::{DrIpm, IpmEquilibration, IpmRefinement, IpmSettings, IpmStart};
pub use matfile::{MatArray, MatError, MatFile};
pub use metrics::{compute_metrics, duality_gap_extended, Metrics, MetricsWork, ToleranceProfile};
pub use osqp_adapter::OsqpSolver;
pub use qp::{Qp, QpBuilder, QpError};
pub use scaling::Scaling;
pub use settings::Settings;
pub use solution::{Solution, SolverOutput, Status};
pub use solver::{solve_once, Runner, Solver, SolverError, WarmStart, MAX_DENSE_VARIABLES};

/// Names of the solvers [`solver_by_name`] knows, in report order.
pub const SOLVER_NAMES: &[&str] = &[
    "dr-ipm",
    "active-set-dual",
    "active-set-primal",
    "admm",
    "clarabel",
    "osqp",
];

/// Names [`solver_by_name`] also takes for a solver of [`SOLVER_NAMES`]: `active-set` is the
/// better of the two active-set methods on the suite's problems, the dual one.
pub const SOLVER_ALIASES: &[(&str, &str)] = &[("active-set", "active-set-dual")];

/// Names of the HQP methods that are not a cascade of QPs ([`hqp::HqpCascade::new`] takes them
/// beside the QP solvers of [`SOLVER_NAMES`]).
pub const HQP_SOLVER_NAMES: &[&str] = &[hqp::NULLSPACE_HQP];

/// Checks that `name` is a QP solver, an alias of one, or an HQP method.
pub fn check_solver_name(name: &str) -> Result<(), SolverError> {
    if HQP_SOLVER_NAMES.contains(&name) {
        return Ok(());
    }
    solver_by_name(name).map(|_| ())
}

/// A solver with its default settings, by name.
pub fn solver_by_name(name: &str) -> Result<Box<dyn Solver>, SolverError> {
    match name {
        "dr-ipm" => Ok(Box::new(DrIpm::default())),
        "active-set-primal" => Ok(Box::new(ActiveSetSolver::default())),
        "active-set-dual" | "active-set" => Ok(Box::new(DualActiveSetSolver::default())),
        "admm" => Ok(Box::new(AdmmSolver::default())),
        "clarabel" => Ok(Box::new(ClarabelSolver::default())),
        "osqp" => Ok(Box::new(OsqpSolver::default())),
        other => Err(SolverError::UnknownSolver(other.to_string())),
    }
}
