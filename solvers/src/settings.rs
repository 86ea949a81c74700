//! Settings common to every solver.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::{SolverError, ToleranceProfile};

/// What every solver is told. Solver-specific options live in each solver's own settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Absolute tolerance on the primal residual, dual residual and duality gap; `None` keeps
    /// the solver's own default.
    pub eps_abs: Option<f64>,
    /// Relative tolerance; `None` keeps the solver's own default (the profiles set 0, as
    /// qpbenchmark does).
    pub eps_rel: Option<f64>,
    /// Iteration limit; `None` keeps the solver's own default.
    pub max_iterations: Option<u32>,
    /// Wall-clock limit of one solve.
    pub time_limit: Option<Duration>,
    /// Use the warm start handed to the solver (solvers may ignore it).
    pub warm_start: bool,
    /// Print progress.
    pub verbose: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self::for_profile(ToleranceProfile::Default)
    }
}

impl Settings {
    /// qpbenchmark's configuration of a profile: eps_abs = tolerance and eps_rel = 0, or the
    /// solver's own defaults for [`ToleranceProfile::Default`].
    pub fn for_profile(profile: ToleranceProfile) -> Self {
        let tol = profile.solver_tolerance();
        Self {
            eps_abs: tol,
            eps_rel: tol.map(|_| 0.0),
            max_iterations: None,
            time_limit: None,
            warm_start: false,
            verbose: false,
        }
    }

    /// Sets the time limit.
    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Checks the values (called by every solver's setup).
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |why: &str| Err(SolverError::InvalidSettings(why.to_string()));
        if let Some(e) = self.eps_abs {
            if !(e.is_finite() && e >= 0.0) {
                return bad("eps_abs must be finite and non-negative");
            }
        }
        if let Some(e) = self.eps_rel {
            if !(e.is_finite() && e >= 0.0) {
                return bad("eps_rel must be finite and non-negative");
            }
        }
        if self.eps_abs == Some(0.0) && self.eps_rel.unwrap_or(0.0) == 0.0 {
            return bad("eps_abs and eps_rel cannot both be zero");
        }
        if self.max_iterations == Some(0) {
            return bad("max_iterations must be positive");
        }
        Ok(())
    }
}
