//! Settings of the operator-splitting solver.

use serde::{Deserialize, Serialize};

use crate::ldl::LdlBackend;
use crate::SolverError;

/// Options of [`crate::AdmmSolver`] beyond the common [`crate::Settings`]. The defaults are
/// OSQP's (Stellato et al. 2020) except where stated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdmmSettings {
    /// Absolute tolerance when the common settings leave it to the solver.
    pub default_eps_abs: f64,
    /// Relative tolerance when the common settings leave it to the solver.
    pub default_eps_rel: f64,
    /// Iteration limit when the common settings leave it to the solver.
    pub default_max_iterations: u32,
    /// Initial step size ρ of the inequality rows (equality rows use `rho_eq_scale · ρ`).
    pub rho: f64,
    /// Factor of ρ on equality rows (l = u).
    pub rho_eq_scale: f64,
    /// Smallest ρ.
    pub rho_min: f64,
    /// Largest ρ.
    pub rho_max: f64,
    /// Proximal weight σ on x, which makes the KKT matrix quasi-definite.
    pub sigma: f64,
    /// Over-relaxation α ∈ (0, 2) (thesis 2.1.3; OSQP's 1.6).
    pub alpha: f64,
    /// Adapt ρ to balance the primal and dual residuals.
    pub adaptive_rho: bool,
    /// Adapt one ρ for the rows of G and one for the bound rows, each by the balance of its
    /// own primal residual ‖C_g x − z_g‖ and dual residual ‖ρ_g C_gᵀ δz_g‖ (the equality rows
    /// take `rho_eq_scale` times the larger of the two), instead of OSQP's one ρ from the
    /// global residuals (equality rows at `rho_eq_scale · ρ`).
    pub adaptive_rho_groups: bool,
    /// Factor of ρ on the inequality and bound rows of the guessed active set (the polishing
    /// guess, once it has not changed for `polish_stable_checks` checks, at least one): rows
    /// that hold at a side are treated like the equality rows, which get `rho_eq_scale`.
    /// 1 turns it off.
    pub rho_active_scale: f64,
    /// Cold start with z = Π(0) and bound multipliers that cancel the cost gradient at the
    /// bounds (instead of zero): on the thesis form the slack bounds' multipliers start at
    /// −γ instead of growing to it (wbc-qp median iterations 150 → 110), but plan-qp loses an
    /// instance at mid and low, so it is off by default.
    pub multiplier_start: bool,
    /// Iterations between two ρ adaptations.
    pub adaptive_rho_interval: u32,
    /// ρ is changed (and the KKT matrix refactorised) only when the new value differs by more
    /// than this factor.
    pub adaptive_rho_tolerance: f64,
    /// Iterations between two termination and infeasibility checks.
    pub check_interval: u32,
    /// Ruiz equilibration passes (0: no scaling).
    pub scaling_iterations: usize,
    /// Relative tolerance of the primal infeasibility certificate.
    pub eps_prim_inf: f64,
    /// Relative tolerance of the dual infeasibility certificate.
    pub eps_dual_inf: f64,
    /// Polish: guess the active set from the iterate and solve its equality-constrained
    /// KKT system — each time the guess has stayed the same for `polish_stable_checks`
    /// checks and each time the ADMM residuals first reach a new decade (not only at the end,
    /// as OSQP does) — accepting the polished point when it meets the tolerance.
    pub polish: bool,
    /// Checks (every `check_interval` iterations) over which the guessed active set must not
    /// change before it is polished (0: only the decade trigger).
    pub polish_stable_checks: u32,
    /// Polishing rounds after a failed one, each without the rows whose multiplier had the
    /// wrong sign.
    pub polish_corrections: u32,
    /// Regularisation δ of the polishing KKT system on P's diagonal, and on the active rows
    /// when a polish is retried.
    pub polish_delta: f64,
    /// Regularisation of the active rows in the first polishing attempt of a guess.
    pub polish_delta_dual: f64,
    /// Largest number of iterative-refinement steps of the polishing solve (refinement stops
    /// earlier when the residual stops decreasing).
    pub polish_refine_iterations: u32,
    /// Factorisation backend of the KKT matrices.
    pub backend: LdlBackend,
}

impl Default for AdmmSettings {
    fn default() -> Self {
        Self {
            default_eps_abs: 1e-4,
            default_eps_rel: 1e-4,
            default_max_iterations: 4000,
            rho: 0.1,
            rho_eq_scale: 1e3,
            rho_min: 1e-6,
            rho_max: 1e6,
            sigma: 1e-6,
            alpha: 1.6,
            adaptive_rho: true,
            adaptive_rho_groups: true,
            rho_active_scale: 1e3,
            multiplier_start: false,
            adaptive_rho_interval: 25,
            adaptive_rho_tolerance: 5.0,
            check_interval: 5,
            scaling_iterations: 10,
            eps_prim_inf: 1e-4,
            eps_dual_inf: 1e-4,
            polish: true,
            polish_stable_checks: 2,
            polish_corrections: 2,
            polish_delta: 1e-9,
            polish_delta_dual: 1e-6,
            polish_refine_iterations: 25,
            backend: LdlBackend::Sparse,
        }
    }
}

impl AdmmSettings {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |why: &str| Err(SolverError::InvalidSettings(why.to_string()));
        let pos = |v: f64| v > 0.0 && v.is_finite();
        if !(pos(self.default_eps_abs) || self.default_eps_abs == 0.0)
            || self.default_eps_rel.is_nan()
            || self.default_eps_rel < 0.0
        {
            return bad("default tolerances must be non-negative");
        }
        if self.default_max_iterations == 0 {
            return bad("default_max_iterations must be positive");
        }
        if !(pos(self.rho)
            && pos(self.rho_min)
            && pos(self.rho_max)
            && self.rho_min <= self.rho_max)
        {
            return bad("rho, rho_min, rho_max must be positive with rho_min <= rho_max");
        }
        if !pos(self.rho_eq_scale) || !pos(self.rho_active_scale) || !pos(self.sigma) {
            return bad("rho_eq_scale, rho_active_scale and sigma must be positive");
        }
        if !(self.alpha > 0.0 && self.alpha < 2.0) {
            return bad("alpha must lie in (0, 2)");
        }
        if self.adaptive_rho_interval == 0 || self.check_interval == 0 {
            return bad("intervals must be positive");
        }
        if self.adaptive_rho_tolerance.is_nan() || self.adaptive_rho_tolerance < 1.0 {
            return bad("adaptive_rho_tolerance must be at least 1");
        }
        if !pos(self.eps_prim_inf)
            || !pos(self.eps_dual_inf)
            || !pos(self.polish_delta)
            || !pos(self.polish_delta_dual)
        {
            return bad("infeasibility tolerances and polish deltas must be positive");
        }
        Ok(())
    }
}
