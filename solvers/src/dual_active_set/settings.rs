//! Settings of the dual active-set method.

use serde::{Deserialize, Serialize};

use crate::SolverError;

/// Options of [`crate::DualActiveSetSolver`] beyond the common [`crate::Settings`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DualActiveSetSettings {
    /// Absolute tolerance when the common settings leave it to the solver.
    pub default_eps_abs: f64,
    /// Relative tolerance when the common settings leave it to the solver (the same relative
    /// test as dr-ipm's: the `StopTest` of the crate's metrics module).
    pub default_eps_rel: f64,
    /// Iteration limit (working-set changes) when the common settings leave it to the solver.
    pub default_max_iterations: u32,
    /// Ruiz equilibration passes (0: no scaling).
    pub scaling_iterations: usize,
    /// Start with every bound that the unconstrained minimiser violates fixed (eliminated from
    /// the factorisation). With a diagonal Hessian this start is dual feasible by
    /// construction; otherwise the bounds with a negative multiplier are freed first.
    pub eliminate_violated_bounds: bool,
    /// Relative regularisation ε (of the largest diagonal entry of the scaled Hessian) added
    /// when the Hessian is not positive definite; its bias is removed by proximal outer
    /// iterations (the cost ½xᵀ(P + εI)x + (q − εx_k)ᵀx, x_k the last solution).
    pub regularization: f64,
    /// Most proximal outer iterations when the Hessian was regularised.
    pub max_proximal_iterations: u32,
    /// A normal whose component outside the span of the working set (in the Hessian's
    /// metric) is below this fraction of its norm is linearly dependent.
    pub dependence_tol: f64,
    /// Iterative-refinement passes on the final working set's KKT system.
    pub refinement_steps: u32,
    /// Use the warm start handed over (its working set, read from the multipliers), or the
    /// working set of the last solve of the same structure when none is handed over.
    pub hot_start: bool,
    /// A hot start from the last solve's own working set first tries that solve's factors:
    /// the new data's optimum on the same working set by iterative refinement against the
    /// old factorisation (the new KKT residual, corrected with the old factors, at most
    /// `max_reuse_steps` times, each correction required to contract). The point is kept
    /// only when it is the method's answer on the new data — every working multiplier and
    /// fixed bound's multiplier non-negative, the skipped dependent equalities still
    /// holding, nothing outside the working set violated, the stopping test met — and the
    /// solve then reports 0 iterations. When the set is no longer optimal, the iteration
    /// continues on the old factors (at most 16 working-set changes), and its end is refined
    /// and judged the same way. Otherwise the hot start factorises afresh as before. In
    /// closed loop the data move little per tick and the working set rarely changes, and this
    /// skips the factorisation that dominates the hot start.
    pub reuse_factors: bool,
    /// Most refinement steps against the old factors (see `reuse_factors`).
    pub max_reuse_steps: u32,
    /// A reuse whose refinement took more than this many steps is kept (it passed every
    /// check), but its factors count as aged: the next hot start factorises afresh. Each step
    /// contracts by about the data's change since the factorisation, which grows with the
    /// factors' age (on ch3-0, 1e-3 fifteen ticks after a factorisation, 0.06 after 135, 0.13
    /// after 700, when every tick takes the 12 steps allowed); one fresh factorisation then
    /// costs less than the steps it saves over the ticks that follow. At 10 against 12 (never),
    /// ch3-0 and ch3-2 replayed tick by tick (`hqp_replay --ab`): mean 0.92× and 0.94×, ticks
    /// over 0.5 ms 10 → 19 and 930 → 855 of 8000. At 7 against 10, once the fresh
    /// factorisation's QR had become cheaper (`qr_params` in `factor.rs`), ch3-2 (8000 ticks)
    /// and ch3-4 (4000, every 2nd tick) replayed the same way, 3 passes: mean 0.94–0.95× and
    /// 0.97×, p99 457–471 → 439–451 µs and 640 → 622 µs (6: ch3-4's mean 1.04×; 5: 1.05× and
    /// 1.30×).
    pub refactor_after_steps: u32,
    /// Most constraints a continuation on the old factors (see `reuse_factors`) drops, or
    /// bounds it frees, to restore dual feasibility before it leaves the change to a fresh
    /// factorisation. On 4000 recorded ch3-4 ticks the continuation succeeded 241 times in 272
    /// after at most one drop, 12 in 20 after two or three, and once in 32 after four or
    /// more, each failure spending about 0.7 ms on the old factors before the fresh start.
    pub max_continue_drops: usize,
    /// Most iterations a continuation on the old factors (see `reuse_factors`) takes before it
    /// leaves the rest to a fresh factorisation, which then redoes them. A continuation that
    /// needs many is the slowest kind of tick: it pays for both. Replayed side by side on 8000
    /// recorded ticks each (`hqp_replay --ab`), 4 against 16: ch3-4 mean 0.983×, p99 477 → 394
    /// µs; ch3-2 mean 0.978×, ticks over 0.5 ms 25 → 12; ch3-1 mean 0.981×, p99 110 → 96 µs (0
    /// and 2 do as well on ch3-4, 0 worse on ch3-1's p99: 246 µs; 6 is 1.03× 4 on ch3-4).
    pub max_continue_iterations: u32,
    /// When a refined point misses the stopping test, refine it again with its residuals
    /// summed in double-double before giving up (mixed-precision iterative refinement; the
    /// factors stay f64). It costs nothing on the points f64 refinement settles. On the
    /// thesis form late in ch3-4 the objective reaches 2.7e8 and an absolute gap of 1e-6 is
    /// 8e-16 of the gap's terms: with f64 residuals 12 of 7700 ticks missed it, with these
    /// none.
    pub extended_refinement: bool,
    /// A reuse of the last factors (see `reuse_factors`) that follows others on the same
    /// working set starts its refinement from the extrapolation of the last points instead
    /// of the last point: linear (2x_k − x_{k−1}, multipliers alike) after one such solve,
    /// quadratic after two, cubic after three, up to this order (0: the last point; at most
    /// 3). In closed loop the solution moves smoothly from tick to tick and the refinement
    /// then corrects the path's fourth difference instead of its first: on ch3-2 the first
    /// correction falls from 1.7e-3 to about 1e-9 and a reuse takes 3–4 steps instead of
    /// 5–6. A jump of the data costs steps, not accuracy (the refinement converges from any
    /// start and the point is judged the same way).
    pub reuse_extrapolation: usize,
    /// Pin the variable of each equality row that has exactly one free variable once the
    /// bounds of the start are fixed (a variable without bounds, in no other such row): the
    /// row fixes it, so it leaves the factorisation like a variable at a bound, and the row's
    /// multiplier is read from that variable's stationarity (see the module doc). The thesis
    /// form's posture rows, q̈ⱼ + u − v = b with the slacks at their bound, are 18 of its 96
    /// equality rows.
    pub pin_singleton_equalities: bool,
}

impl Default for DualActiveSetSettings {
    fn default() -> Self {
        Self {
            default_eps_abs: 1e-8,
            default_eps_rel: 1e-8,
            default_max_iterations: 100_000,
            scaling_iterations: 10,
            eliminate_violated_bounds: true,
            regularization: 1e-9,
            max_proximal_iterations: 100,
            dependence_tol: 1e-11,
            refinement_steps: 4,
            hot_start: true,
            reuse_factors: true,
            max_reuse_steps: 12,
            refactor_after_steps: 7,
            max_continue_drops: 3,
            max_continue_iterations: 4,
            extended_refinement: true,
            reuse_extrapolation: 3,
            pin_singleton_equalities: true,
        }
    }
}

impl DualActiveSetSettings {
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
        if !(self.regularization > 0.0 && self.regularization < 1.0) {
            return bad("regularization must lie in (0, 1)");
        }
        if !(self.dependence_tol > 0.0 && self.dependence_tol < 1.0) {
            return bad("dependence_tol must lie in (0, 1)");
        }
        if self.reuse_extrapolation > 3 {
            return bad("reuse_extrapolation must be at most 3");
        }
        if self.reuse_factors && self.max_reuse_steps == 0 {
            return bad("max_reuse_steps must be positive when reuse_factors is on");
        }
        Ok(())
    }
}
