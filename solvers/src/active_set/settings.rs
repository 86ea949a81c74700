//! Settings of the primal active-set method.

use serde::{Deserialize, Serialize};

use crate::SolverError;

/// How the factorisation of the working set is kept when the working set changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum KktUpdate {
    /// Givens updates of the factors (J, R) on every addition and deletion: O(n²) work per
    /// change (Goldfarb & Idnani 1983's factorisation, used here in a primal method).
    Updated,
    /// The factors rebuilt from the Cholesky factor of the Hessian on every change:
    /// O(n² |W|) work per change. Kept for the measurement that chose [`KktUpdate::Updated`].
    Recomputed,
}

/// Rule that picks the constraint to drop and breaks ties in the ratio test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AntiCycling {
    /// Most negative multiplier and the best-conditioned blocking constraint, switching to
    /// Bland's least-index rule for both choices while steps have zero length (degenerate
    /// vertices), and back after the first step that moves.
    Bland,
    /// Most negative multiplier and the first blocking constraint always (Dantzig's rule
    /// with least-index ties): the textbook loop, which can cycle on degenerate vertices.
    None,
}

/// Options of [`crate::ActiveSetSolver`] beyond the common [`crate::Settings`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActiveSetSettings {
    /// Absolute tolerance when the common settings leave it to the solver.
    pub default_eps_abs: f64,
    /// Relative tolerance when the common settings leave it to the solver (as dr-ipm's: the
    /// elastic wbc-qp's objective is ~1e7, out of reach of an absolute 1e-8 on the gap).
    pub default_eps_rel: f64,
    /// Iteration limit (working-set changes plus proximal steps) when the common settings
    /// leave it to the solver.
    pub default_max_iterations: u32,
    /// Weight ε of the proximal term ε/2 ‖x − x_k‖² added to the (scaled) cost: it makes the
    /// Hessian P + εI positive definite when P is only semidefinite; the outer proximal
    /// iterations x_k → x_{k+1} remove its bias (Maes 2011; qpOASES's regularisation steps).
    pub proximal_weight: f64,
    /// Most outer proximal iterations per solve.
    pub max_proximal_iterations: u32,
    /// A constraint whose normal has a component outside the span of the working set smaller
    /// than this (relative, in the Hessian's metric) is linearly dependent and is not added.
    pub dependence_tol: f64,
    /// Constraint violation (scaled problem) accepted as feasible.
    pub feasibility_tol: f64,
    /// A working inequality with a multiplier below −`dual_tol` (scaled) is dropped.
    pub dual_tol: f64,
    /// Ruiz equilibration passes (0: no scaling).
    pub scaling_iterations: usize,
    /// Factorisation kept by updates or recomputed.
    pub kkt_update: KktUpdate,
    /// Anti-cycling rule.
    pub anti_cycling: AntiCycling,
    /// Relative tolerance of the infeasibility certificates.
    pub infeasibility_tol: f64,
}

impl Default for ActiveSetSettings {
    fn default() -> Self {
        Self {
            default_eps_abs: 1e-8,
            default_eps_rel: 1e-8,
            default_max_iterations: 100_000,
            proximal_weight: 1e-9,
            max_proximal_iterations: 200,
            dependence_tol: 1e-10,
            feasibility_tol: 1e-12,
            dual_tol: 1e-12,
            scaling_iterations: 10,
            kkt_update: KktUpdate::Updated,
            anti_cycling: AntiCycling::Bland,
            infeasibility_tol: 1e-8,
        }
    }
}

impl ActiveSetSettings {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |why: &str| Err(SolverError::InvalidSettings(why.to_string()));
        if !(self.default_eps_abs > 0.0 && self.default_eps_abs.is_finite()) {
            return bad("default_eps_abs must be positive");
        }
        if !(self.default_eps_rel.is_finite() && self.default_eps_rel >= 0.0) {
            return bad("default_eps_rel must be finite and non-negative");
        }
        if self.default_max_iterations == 0 || self.max_proximal_iterations == 0 {
            return bad("iteration limits must be positive");
        }
        if !(self.proximal_weight > 0.0 && self.proximal_weight < 1.0) {
            return bad("proximal_weight must lie in (0, 1)");
        }
        if !(self.dependence_tol > 0.0 && self.dependence_tol < 1.0) {
            return bad("dependence_tol must lie in (0, 1)");
        }
        for (name, v) in [
            ("feasibility_tol", self.feasibility_tol),
            ("dual_tol", self.dual_tol),
            ("infeasibility_tol", self.infeasibility_tol),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(SolverError::InvalidSettings(format!(
                    "{name} must be positive"
                )));
            }
        }
        Ok(())
    }
}
