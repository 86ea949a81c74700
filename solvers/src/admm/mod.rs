//! `admm`: an operator-splitting solver written here, the algorithm of OSQP (Stellato et al.
//! 2020) — the thesis's ADMM (2.1.3, Fig. 2.4) with over-relaxation α = 1.6.
//!
//! - **Form**: l ≤ Cx ≤ u with C = [A; G (finite h); I (bounded variables)] ([`data`]).
//! - **Scaling**: Ruiz equilibration ([`Scaling`]); residuals and tests are unscaled.
//! - **Linear algebra**: the quasi-definite KKT matrix is factorised by the crate's
//!   [`crate::ldl::Ldl`] (faer's sparse LDLᵀ, ordering once) and refactorised only when ρ changes
//!   ([`kkt`]).
//! - **Adaptive ρ**: every `adaptive_rho_interval` iterations ρ ← ρ √(r̂_prim / r̂_dual)
//!   (normalised residuals), applied when it moves by more than `adaptive_rho_tolerance` —
//!   one ρ for the rows of G and one for the bound rows, each balancing its own primal and
//!   dual residuals ([`residuals::group_balance`]), the equality rows at `rho_eq_scale` times
//!   their own balance against the whole dual residual but never below the other two; or
//!   OSQP's single ρ (`adaptive_rho_groups = false`).
//! - **Active rows**: the inequality and bound rows of the guessed active set, once the guess
//!   has stopped changing, get `rho_active_scale` times their ρ — treated like equality rows,
//!   as they are at the solution.
//! - **Certificates**: primal infeasibility from δy, dual infeasibility from δx
//!   ([`infeasibility`]), each counted when it holds at two checks in a row with one ρ.
//! - **Stopping**: when OSQP's test on the unscaled residuals passes, or the residuals are
//!   within the suite's tolerance, the point is judged by the suite's metrics
//!   ([`MetricsWork::evaluate`], which also judges the duality gap).
//! - **Polishing** ([`polish`]): tried when the guessed active set has stopped changing (each
//!   failure doubles the stability asked of the next guess) and when the residuals first reach
//!   each decade; a failed polish is retried without the rows whose multiplier came out with
//!   the wrong sign (`polish_corrections` times).
//! - **Warm start**: x, y, z (and z = Cx), in the scaled problem's units; the ρ of each group
//!   and the active rows' ρ persist across a sequence of problems of one structure.

// Index loops over several parallel arrays read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod data;
mod infeasibility;
mod kkt;
mod polish;
mod residuals;
mod settings;
mod variables;

pub use settings::AdmmSettings;

use std::time::Instant;

use crate::metrics::StopTest;
use crate::{
    Metrics, MetricsWork, Qp, Settings, Solver, SolverError, SolverOutput, Status, WarmStart,
};

use crate::layout::{gather_duals, scatter_duals};
use data::AdmmData;
use kkt::AdmmKkt;
use residuals::{group_balance, residuals, ResidualWork};
use variables::{Iterate, GROUPS};

/// The operator-splitting (ADMM) solver.
pub struct AdmmSolver {
    settings: AdmmSettings,
    common: Settings,
    state: Option<State>,
    warm: WarmStart,
    has_warm: bool,
}

struct State {
    qp: Qp,
    data: AdmmData,
    kkt: AdmmKkt,
    it: Iterate,
    /// ρ of the equality rows (before `rho_eq_scale`), of the rows of G, of the bound rows.
    rho: [f64; GROUPS],
    res_work: ResidualWork,
    metrics: MetricsWork,
    out: SolverOutput,
    /// Scratch (n and m).
    /// The last polishing factorisation.
    polish: crate::polish::Polisher,
    /// The guessed active set at the last check, the one before, the last one polished.
    side: Vec<i8>,
    side_prev: Vec<i8>,
    side_polished: Vec<i8>,
    /// The guessed active set whose rows carry `rho_active_scale` in ρ (kept across solves,
    /// with ρ).
    rho_side: Vec<i8>,
    tmp_n: Vec<f64>,
    tmp_m: Vec<f64>,
}

impl Default for AdmmSolver {
    fn default() -> Self {
        Self::new(AdmmSettings::default())
    }
}

impl AdmmSolver {
    /// A solver with the given options.
    pub fn new(settings: AdmmSettings) -> Self {
        Self {
            settings,
            common: Settings::default(),
            state: None,
            warm: WarmStart::default(),
            has_warm: false,
        }
    }

    /// The options.
    pub fn settings(&self) -> &AdmmSettings {
        &self.settings
    }

    /// The step sizes ρ in use (after a solve: the adapted ones) of the equality rows (before
    /// `rho_eq_scale`), of the rows of G and of the bound rows.
    pub fn rho(&self) -> Option<[f64; 3]> {
        self.state.as_ref().map(|s| s.rho)
    }
}

impl State {
    fn new(qp: &Qp, opts: &AdmmSettings) -> Result<Self, SolverError> {
        let rho = [opts.rho; GROUPS];
        let data = AdmmData::new(qp, opts.scaling_iterations);
        let kkt =
            AdmmKkt::new(&data, opts.sigma, opts.backend).map_err(SolverError::SetupFailed)?;
        let mut it = Iterate::new(&data);
        let rho_side = vec![0; data.m];
        it.set_rho(
            &data,
            &rho,
            opts.rho_eq_scale,
            &rho_side,
            opts.rho_active_scale,
        );
        Ok(Self {
            res_work: ResidualWork::new(&data),
            metrics: MetricsWork::new(qp),
            out: SolverOutput {
                x: vec![0.0; qp.n()],
                y: vec![0.0; qp.n_eq()],
                z: vec![0.0; qp.n_ineq()],
                z_box: vec![0.0; qp.n()],
                ..SolverOutput::default()
            },
            polish: crate::polish::Polisher::default(),
            side: vec![0; data.m],
            side_prev: vec![0; data.m],
            side_polished: vec![0; data.m],
            rho_side,
            tmp_n: vec![0.0; data.n],
            tmp_m: vec![0.0; data.m],
            qp: qp.clone(),
            data,
            kkt,
            it,
            rho,
        })
    }
}

impl Solver for AdmmSolver {
    fn name(&self) -> &'static str {
        "admm"
    }

    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        settings.validate()?;
        self.settings.validate()?;
        self.common = settings.clone();
        self.has_warm = false;
        self.state = None;
        self.state = Some(State::new(qp, &self.settings)?);
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) {
            return Err(SolverError::PatternMismatch);
        }
        let same_matrices = state.qp.same_matrix_values(qp);
        if same_matrices {
            // Keep the scaling, the factorisation and ρ: only the vectors change.
            state.data.refresh(qp, false);
        } else {
            // Same pattern: new scaling and values, the symbolic analysis and ρ kept.
            state.data.refresh(qp, true);
            state.kkt.reload(&state.data, self.settings.sigma);
            state.polish.clear();
        }
        state
            .qp
            .copy_values_from(qp)
            .map_err(|_| SolverError::PatternMismatch)?;
        Ok(())
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        let Some(state) = self.state.as_ref() else {
            return false;
        };
        if start.x.as_ref().is_none_or(|x| x.len() != state.qp.n()) {
            return false;
        }
        self.warm.copy_from(start);
        self.has_warm = true;
        true
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
        };
        let warm = std::mem::take(&mut self.has_warm).then_some(&self.warm);
        run(state, &self.settings, &self.common, warm);
        out.copy_from(&state.out);
    }
}

/// Loads the starting iterate: the warm start in scaled units, or zero (with
/// `multiplier_start`: z = Π(0) and, on each bound row at a side, the multiplier that cancels
/// its variable's cost gradient q̃ⱼ there when its sign allows).
fn start_point(state: &mut State, warm: Option<&WarmStart>, multiplier_start: bool) {
    let State { data, it, .. } = state;
    let s = data.scaling();
    it.x.iter_mut().for_each(|v| *v = 0.0);
    it.y.iter_mut().for_each(|v| *v = 0.0);
    it.z.iter_mut().for_each(|v| *v = 0.0);
    let Some(w) = warm else {
        if multiplier_start {
            // z = Π(C·0); bound rows at a side: the multiplier that cancels the gradient.
            for i in 0..data.m {
                it.z[i] = 0.0f64.max(data.l[i]).min(data.u[i]);
            }
            for i in 0..data.m {
                if let crate::layout::Source::Bound(j) = data.rows[i].source {
                    let g = data.q()[j];
                    let at_lower = it.z[i] <= data.l[i] && g > 0.0;
                    let at_upper = it.z[i] >= data.u[i] && g < 0.0;
                    if at_lower || at_upper {
                        it.y[i] = -g;
                    }
                }
            }
        }
        return;
    };
    if let Some(x) = w.x.as_ref().filter(|x| x.len() == data.n) {
        for j in 0..data.n {
            it.x[j] = x[j] / s.d[j];
        }
    }
    gather_duals(
        &data.rows,
        fits(&w.y, data.n_eq),
        fits(&w.z, data.n_ineq),
        fits(&w.z_box, data.n),
        &mut it.y,
    );
    for (yi, ds) in it.y.iter_mut().zip(&data.dual_scale) {
        *yi /= ds;
    }
    // z = Cx, projected on [l, u].
    data.c.mul_add(1.0, &it.x, &mut it.z);
    for i in 0..data.m {
        it.z[i] = it.z[i].max(data.l[i]).min(data.u[i]);
    }
}

/// `v` when it has `len` entries.
fn fits(v: &Option<Vec<f64>>, len: usize) -> Option<&[f64]> {
    v.as_deref().filter(|v| v.len() == len)
}

/// Writes the unscaled point of the scaled (x, y) into `out`.
fn write_point(data: &AdmmData, x: &[f64], y: &[f64], out: &mut SolverOutput) {
    for j in 0..data.n {
        out.x[j] = data.scaling().d[j] * x[j];
    }
    scatter_duals(
        &data.rows,
        y,
        |i, _| data.dual_scale[i],
        &mut out.y,
        &mut out.z,
        &mut out.z_box,
    );
}

/// The ADMM loop.
fn run(state: &mut State, opts: &AdmmSettings, common: &Settings, warm: Option<&WarmStart>) {
    let start = Instant::now();
    let eps_abs = common.eps_abs.unwrap_or(opts.default_eps_abs);
    let eps_rel = common.eps_rel.unwrap_or(opts.default_eps_rel);
    // OSQP's own test (relative to its residual norms) picks the candidates; the suite's
    // metrics then decide by the stopping test every solver written here shares (`StopTest`:
    // eps_abs + eps_rel · each metric's own scale).
    let test = StopTest::new(eps_abs, eps_rel, &state.qp);
    let max_iter = common.max_iterations.unwrap_or(opts.default_max_iterations);
    state.out.message = None;
    state.kkt.factorizations = 0;
    start_point(state, warm, opts.multiplier_start);
    let State {
        qp,
        data,
        kkt,
        it,
        rho,
        res_work,
        metrics,
        out,
        polish,
        side,
        side_prev,
        side_polished,
        rho_side,
        tmp_n,
        tmp_m,
    } = state;
    if !kkt.valid && !kkt.factorize(&it.rho) {
        return finish(
            out,
            kkt,
            Status::NumericalError,
            0,
            "the KKT factorisation failed",
        );
    }
    let mut polish_level = 1e-3;
    let mut stable: u32 = 0;
    let mut polish_wait = opts.polish_stable_checks.max(1);
    let mut refactor = false;
    let (mut prim_inf, mut dual_inf) = (0u32, 0u32);
    side_polished.iter_mut().for_each(|v| *v = i8::MIN);
    let mut k: u32 = 0;
    let (status, message) = loop {
        if k >= max_iter {
            write_point(data, &it.x, &it.y, out);
            // A last polish: the active set is often right long before the residuals are.
            polish::guess(data, it, side);
            if opts.polish && try_polish(data, side, opts, qp, metrics, out, &test, polish) {
                break (Status::Solved, "");
            }
            break (Status::MaxIterations, "");
        }
        if common
            .time_limit
            .is_some_and(|limit| start.elapsed() >= limit)
        {
            write_point(data, &it.x, &it.y, out);
            break (Status::TimeLimit, "");
        }
        it.step(data, kkt, opts.sigma, opts.alpha);
        k += 1;
        let check = k.is_multiple_of(opts.check_interval) || k == max_iter;
        let adapt = opts.adaptive_rho && k.is_multiple_of(opts.adaptive_rho_interval);
        if !(check || adapt) {
            continue;
        }
        let r = residuals(data, it, res_work);
        if !(r.prim.is_finite() && r.dual.is_finite()) {
            write_point(data, &it.x, &it.y, out);
            break (Status::NumericalError, "the iterate is not finite");
        }
        if check {
            if common.verbose {
                eprintln!(
                    "admm {k:6} prim {:9.3e} dual {:9.3e} rho {:8.2e} {:8.2e} {:8.2e}",
                    r.prim, r.dual, rho[0], rho[1], rho[2]
                );
            }
            // A candidate: OSQP's test passes, or the residuals are within the suite's
            // tolerance; the suite's metrics (the gap too) decide.
            let converged =
                r.converged(eps_abs, eps_rel) || (r.prim <= eps_abs && r.dual <= eps_abs);
            if converged {
                write_point(data, &it.x, &it.y, out);
                let m = metrics.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
                if test.accept(&m, metrics, qp, &out.y, &out.z) {
                    break (Status::Solved, "");
                }
            }
            // The guessed active set: polished, and given `rho_active_scale` in ρ, once it
            // has stopped changing.
            polish::guess(data, it, side);
            if side == side_prev {
                stable += 1;
            } else {
                stable = 0;
                side_prev.copy_from_slice(side);
            }
            let settled = stable >= opts.polish_stable_checks.max(1);
            if settled && opts.rho_active_scale != 1.0 && side != rho_side {
                rho_side.copy_from_slice(side);
                refactor = true;
            }
            if opts.polish {
                let decade = r.relative() <= polish_level;
                if decade {
                    polish_level = polish_level.min(r.relative()) / 10.0;
                }
                let new_guess = side != side_polished;
                // A guess that failed asks for twice the stability from the next one, so that
                // a guess that keeps moving is polished a logarithmic number of times.
                let settled_long = opts.polish_stable_checks > 0 && stable >= polish_wait;
                if (settled_long && new_guess) || decade {
                    side_polished.copy_from_slice(side);
                    if try_polish(data, side, opts, qp, metrics, out, &test, polish) {
                        break (Status::Solved, "");
                    }
                    if settled_long {
                        polish_wait = polish_wait.saturating_mul(2);
                    }
                }
            }
            // A certificate counts when it holds at two checks in a row with one ρ: right
            // after a change of ρ, δx and δy are jumps, not the iteration's limit directions.
            prim_inf = if infeasibility::primal_infeasible(data, &it.dy, tmp_n, opts.eps_prim_inf) {
                prim_inf + 1
            } else {
                0
            };
            if prim_inf >= 2 {
                certificate_primal(data, it, out);
                break (Status::PrimalInfeasible, "");
            }
            dual_inf =
                if infeasibility::dual_infeasible(data, &it.dx, tmp_n, tmp_m, opts.eps_dual_inf) {
                    dual_inf + 1
                } else {
                    0
                };
            if dual_inf >= 2 {
                certificate_dual(data, it, out);
                break (Status::DualInfeasible, "");
            }
        }
        if adapt {
            let moves = |new: f64, old: f64| {
                new.is_finite()
                    && (new > old * opts.adaptive_rho_tolerance
                        || new < old / opts.adaptive_rho_tolerance)
            };
            if opts.adaptive_rho_groups {
                let balance = group_balance(data, it, &r, res_work);
                for g in 1..GROUPS {
                    if let Some(new) = balance[g].balanced_rho(rho[g]) {
                        let new = new.clamp(opts.rho_min, opts.rho_max);
                        if moves(new, rho[g]) {
                            rho[g] = new;
                            refactor = true;
                        }
                    }
                }
                // Equality rows: their own balance, but never below the larger inequality ρ;
                // with no inequality rows, ρ_max (the x-update is then the equality-constrained
                // QP itself).
                let inequalities = balance[1].rows + balance[2].rows > 0;
                let floor = if inequalities {
                    let r1 = if balance[1].rows > 0 { rho[1] } else { 0.0 };
                    let r2 = if balance[2].rows > 0 { rho[2] } else { 0.0 };
                    r1.max(r2)
                } else {
                    opts.rho_max
                };
                let own = balance[0].balanced_rho(rho[0]).unwrap_or(rho[0]);
                let eq = own.clamp(opts.rho_min, opts.rho_max).max(floor);
                if moves(eq, rho[0]) {
                    rho[0] = eq;
                    refactor = true;
                }
            } else {
                let new = r.balanced_rho(rho[1]).clamp(opts.rho_min, opts.rho_max);
                if moves(new, rho[1]) {
                    *rho = [new; GROUPS];
                    refactor = true;
                }
            }
        }
        if refactor {
            refactor = false;
            (prim_inf, dual_inf) = (0, 0);
            it.set_rho(
                data,
                rho,
                opts.rho_eq_scale,
                rho_side,
                opts.rho_active_scale,
            );
            if !kkt.factorize(&it.rho) {
                write_point(data, &it.x, &it.y, out);
                break (Status::NumericalError, "the KKT factorisation failed");
            }
        }
    };
    finish(out, kkt, status, k, message);
}

/// Polishes the iterate; when the polished point passes `test` on the suite's metrics it is
/// written into `out` and true is returned (`out` is left as it was otherwise).
#[allow(clippy::too_many_arguments)]
fn try_polish(
    data: &AdmmData,
    side: &[i8],
    opts: &AdmmSettings,
    qp: &Qp,
    metrics: &mut MetricsWork,
    out: &mut SolverOutput,
    test: &StopTest,
    cache: &mut crate::polish::Polisher,
) -> bool {
    let saved = out.clone();
    let mut guess = side.to_vec();
    // The first attempt regularises the active rows by `polish_delta_dual` (dependent active
    // rows want it large); a failure is retried at `polish_delta` (nearly free directions of P
    // want it small), and then without the rows whose multiplier had the wrong sign.
    let mut delta_dual = opts.polish_delta_dual;
    let mut round = 0;
    while round <= opts.polish_corrections {
        let Some(p) = polish::polish(
            data,
            &guess,
            opts.polish_delta,
            delta_dual,
            opts.polish_refine_iterations,
            opts.backend,
            cache,
        ) else {
            break;
        };
        write_point(data, &p.x, &p.y, out);
        let m: Metrics = metrics.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
        if test.accept(&m, metrics, qp, &out.y, &out.z) {
            return true;
        }
        if delta_dual != opts.polish_delta {
            delta_dual = opts.polish_delta;
            continue;
        }
        round += 1;
        if p.wrong.is_empty() {
            break;
        }
        for &i in &p.wrong {
            guess[i] = 0;
        }
    }
    *out = saved;
    false
}

/// The normalised δy as the primal infeasibility certificate (unscaled), x the last iterate.
fn certificate_primal(data: &AdmmData, it: &Iterate, out: &mut SolverOutput) {
    write_point(data, &it.x, &it.dy, out);
    let norm = crate::qp::norm_inf(&out.y)
        .max(crate::qp::norm_inf(&out.z))
        .max(crate::qp::norm_inf(&out.z_box));
    if norm > 0.0 {
        for v in out
            .y
            .iter_mut()
            .chain(out.z.iter_mut())
            .chain(out.z_box.iter_mut())
        {
            *v /= norm;
        }
    }
}

/// The normalised δx as the unbounded direction (unscaled), multipliers zero.
fn certificate_dual(data: &AdmmData, it: &Iterate, out: &mut SolverOutput) {
    let zeros = vec![0.0; data.m];
    write_point(data, &it.dx, &zeros, out);
    let norm = crate::qp::norm_inf(&out.x);
    if norm > 0.0 {
        out.x.iter_mut().for_each(|v| *v /= norm);
    }
}

fn finish(out: &mut SolverOutput, kkt: &AdmmKkt, status: Status, iterations: u32, message: &str) {
    out.status = Some(status);
    out.iterations = iterations;
    out.factorizations = kkt.factorizations;
    if !message.is_empty() {
        out.message = Some(message.to_string());
    }
}
