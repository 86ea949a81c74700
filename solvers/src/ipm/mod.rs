//! `dr-ipm`: the thesis's primal-dual interior point method with dual regularisation
//! ((3.2)–(3.12), Fig. 3.2, annex D.1).
//!
//! Mehrotra predictor–corrector with σ = (μ_aff/μ)³, one step length α̂ for all variables with
//! Andrei's fraction to the boundary τ = max(0.995, 1 − μ), and annex D.1's starting point.
//! The Newton systems are solved in reduced quasi-definite form ([`kkt`]) by LDLᵀ with the
//! regularisation δ, and refined against the unregularised matrix by GMRES preconditioned by
//! those factors ([`IpmRefinement`]). The iteration stops on the suite's own optimality
//! metrics (DESIGN.md) of the unscaled iterate, and recognises primal and dual infeasibility
//! from certificates built from the iterates. A solve that ends without an answer is tried
//! again from the cold start — with GMRES from the first iteration
//! ([`IpmSettings::gmres_attempt`]), in the fallback equilibration, then with the centring held
//! up ([`IpmSettings::rescue_centring`]) — and crosses over onto the face its best iterate
//! identified ([`polish`]).

mod data;
mod kkt;
mod polish;
mod settings;
mod variables;

pub use settings::{IpmEquilibration, IpmRefinement, IpmSettings, IpmStart};

use std::time::Instant;

use crate::ldl::PivotRegularization;
use crate::{
    Metrics, MetricsWork, Qp, Settings, Solver, SolverError, SolverOutput, Status, WarmStart,
};

use data::IpmData;
use kkt::Kkt;
use variables::Iterate;

/// KKT dimension up to which the dense factorisation is always used. Measured with the
/// `dr-ipm/kkt_backend` Criterion group (benches/solvers.rs) on random problems with dense P:
/// dense was 1.0–1.9× faster at every size up to 225 (e.g. 27 µs vs 40 µs at 15, 4.3 ms vs
/// 8.0 ms at 225). Above this size [`crate::ldl::LdlBackend::Auto`] also goes dense when the
/// sparse factor would be more than half full, which keeps sparse KKTs (robots, large
/// test-set problems) on the sparse factorisation.
pub const DENSE_LIMIT: usize = 64;

/// The dual-regularised interior point solver.
pub struct DrIpm {
    settings: IpmSettings,
    common: Settings,
    state: Option<State>,
    /// The warm start handed over for the next solve (buffers reused), and whether there is one.
    warm: WarmStart,
    has_warm: bool,
    /// Whether the next solve refines by GMRES from its first iteration
    /// ([`IpmSettings::carry_gmres`]).
    gmres_next: bool,
}

struct State {
    qp: Qp,
    data: IpmData,
    kkt: Kkt,
    it: Iterate,
    metrics: MetricsWork,
    out: SolverOutput,
    best: BestPoint,
    /// The first attempt's output while the fallback equilibration runs.
    first: SolverOutput,
    /// Message buffers, reused so that a failed attempt allocates nothing (see [`Messages`]).
    messages: Messages,
}

/// Spare buffers for the outputs' messages: a solve whose first attempt fails and whose
/// fallback answers is then allocation-free, as a closed-loop tick must be.
struct Messages(Vec<String>);

impl Messages {
    fn new() -> Self {
        Self((0..3).map(|_| String::with_capacity(96)).collect())
    }

    /// `slot` ← no message (its buffer kept).
    fn clear(&mut self, slot: &mut Option<String>) {
        if let Some(m) = slot.take() {
            self.0.push(m);
        }
    }

    /// `slot` ← `text` (`None`: no message), in a spare buffer.
    fn set(&mut self, slot: &mut Option<String>, text: Option<&str>) {
        self.clear(slot);
        if let Some(t) = text {
            let mut m = self.0.pop().unwrap_or_default();
            m.clear();
            m.push_str(t);
            *slot = Some(m);
        }
    }
}

/// A copy of the best unscaled point met during a solve (buffers sized once).
struct BestPoint {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    z_box: Vec<f64>,
    iteration: u32,
    /// The internal (scaled) iterate it came from, to restart there.
    inner: variables::Snapshot,
}

impl BestPoint {
    fn new(out: &SolverOutput, it: &Iterate) -> Self {
        Self {
            x: out.x.clone(),
            y: out.y.clone(),
            z: out.z.clone(),
            z_box: out.z_box.clone(),
            iteration: 0,
            inner: it.snapshot(),
        }
    }

    fn copy_point(&mut self, out: &SolverOutput, it: &Iterate, iteration: u32) {
        self.x.copy_from_slice(&out.x);
        self.y.copy_from_slice(&out.y);
        self.z.copy_from_slice(&out.z);
        self.z_box.copy_from_slice(&out.z_box);
        self.iteration = iteration;
        it.save(&mut self.inner);
    }

    fn restore_into(&self, out: &mut SolverOutput) {
        out.x.copy_from_slice(&self.x);
        out.y.copy_from_slice(&self.y);
        out.z.copy_from_slice(&self.z);
        out.z_box.copy_from_slice(&self.z_box);
    }
}

impl Default for DrIpm {
    fn default() -> Self {
        Self::new(IpmSettings::default())
    }
}

impl DrIpm {
    /// A solver with the given options.
    pub fn new(settings: IpmSettings) -> Self {
        Self {
            settings,
            common: Settings::default(),
            state: None,
            warm: WarmStart::default(),
            has_warm: false,
            gmres_next: false,
        }
    }

    /// The options.
    pub fn settings(&self) -> &IpmSettings {
        &self.settings
    }

    /// How many variables the last setup eliminated before factorising (see
    /// [`IpmSettings::eliminate_singletons`]).
    pub fn eliminated_variables(&self) -> Option<usize> {
        self.state.as_ref().map(|s| s.kkt.eliminated())
    }

    /// Whether the last setup chose the dense factorisation.
    pub fn uses_dense(&self) -> Option<bool> {
        self.state.as_ref().map(|s| s.kkt.is_dense())
    }
}

impl Solver for DrIpm {
    fn name(&self) -> &'static str {
        "dr-ipm"
    }

    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        settings.validate()?;
        self.settings.validate()?;
        self.common = settings.clone();
        self.has_warm = false;
        self.gmres_next = false;
        let data = IpmData::new(
            qp,
            self.settings.scaling_iterations,
            self.settings.equilibration,
        );
        let kkt = Kkt::new(
            &data,
            self.settings.backend,
            self.settings.delta,
            PivotRegularization {
                epsilon: self.settings.dynamic_eps,
                delta: self.settings.dynamic_delta,
            },
            self.settings.eliminate_singletons,
            self.settings.refinement_max as usize,
        )
        .map_err(SolverError::SetupFailed)?;
        let it = Iterate::new(&data, kkt.dim);
        let out = SolverOutput {
            x: vec![0.0; qp.n()],
            y: vec![0.0; qp.n_eq()],
            z: vec![0.0; qp.n_ineq()],
            z_box: vec![0.0; qp.n()],
            ..SolverOutput::default()
        };
        self.state = Some(State {
            qp: qp.clone(),
            metrics: MetricsWork::new(qp),
            data,
            kkt,
            best: BestPoint::new(&out, &it),
            it,
            first: out.clone(),
            out,
            messages: Messages::new(),
        });
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) {
            return Err(SolverError::PatternMismatch);
        }
        state.data.refresh(
            qp,
            self.settings
                .rescale_on_update
                .then_some(self.settings.equilibration),
        );
        state.kkt.reload(&state.data);
        state
            .qp
            .copy_values_from(qp)
            .map_err(|_| SolverError::PatternMismatch)?;
        Ok(())
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        if self.settings.start == IpmStart::Warm {
            self.warm.copy_from(start);
            self.has_warm = true;
            true
        } else {
            false
        }
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
        };
        let warm = std::mem::take(&mut self.has_warm).then_some(&self.warm);
        let opts = &self.settings;
        let start = Instant::now();
        // A fallback of the last solve left its scaling: back to the primary one.
        if state.data.equilibration() != opts.equilibration {
            state.data.refresh(&state.qp, Some(opts.equilibration));
            state.kkt.reload(&state.data);
        }
        let on_stall = opts.refinement == IpmRefinement::GmresOnStall;
        let first = if on_stall && opts.carry_gmres && self.gmres_next {
            IpmRefinement::Gmres
        } else {
            opts.refinement
        };
        run(
            state,
            opts,
            &self.common,
            warm,
            start,
            opts.centring_floor,
            first,
        );
        let unanswered = |s: &State| {
            matches!(
                s.out.status,
                Some(Status::NumericalError | Status::MaxIterations)
            )
        };
        let solved = |s: &State| s.out.status == Some(Status::Solved);
        // Whether this solve's answer shows that its directions need GMRES from the start
        // (`IpmSettings::carry_gmres`): a carried first attempt that solved with GMRES steps,
        // or the GMRES attempt answering after the first attempt failed.
        let mut needs_gmres =
            first == IpmRefinement::Gmres && solved(state) && state.kkt.krylov_steps > 0;
        // The GMRES attempt (see `IpmSettings::gmres_attempt`): the first attempt again, its
        // directions refined by GMRES from the first iteration.
        if opts.gmres_attempt && opts.refinement == IpmRefinement::GmresOnStall && unanswered(state)
        {
            another_attempt(
                state,
                opts,
                &self.common,
                opts.equilibration,
                opts.centring_floor,
                start,
                IpmRefinement::Gmres,
            );
            needs_gmres = solved(state);
        }
        let fallback = opts
            .fallback_equilibration
            .filter(|&f| f != opts.equilibration);
        if let Some(f) = fallback {
            if unanswered(state) {
                another_attempt(
                    state,
                    opts,
                    &self.common,
                    f,
                    opts.centring_floor,
                    start,
                    opts.refinement,
                );
            }
        }
        // The crossover from the last attempt's best iterate: after the fallback, which
        // allocates nothing (the crossover builds a new pattern), so that a tick the fallback
        // answers stays allocation-free.
        if opts.polish && unanswered(state) {
            crossover(state, opts, &self.common);
        }
        // The rescue: the centring held up, in the fallback equilibration first (then the
        // primary one), each attempt followed by its own crossover (the crossover starts from
        // the last attempt's best iterate, and on STADAT1 it is the fallback's that it solves).
        if let Some(sigma) = opts.rescue_centring {
            for e in fallback.into_iter().chain([opts.equilibration]) {
                if !unanswered(state) {
                    break;
                }
                another_attempt(state, opts, &self.common, e, sigma, start, opts.refinement);
                if opts.polish && unanswered(state) {
                    crossover(state, opts, &self.common);
                }
            }
        }
        self.gmres_next = on_stall && opts.carry_gmres && needs_gmres;
        out.copy_from(&state.out);
    }
}

/// One more attempt after a failed solve, in `equilibration` (see
/// [`IpmSettings::fallback_equilibration`] and [`IpmSettings::rescue_centring`]): from the
/// thesis's cold start, within what is left of the time limit; the better point of the last
/// answer and this one is kept (this one when it is solved, else the one with the smaller
/// largest residual), with the iterations and factorisations of all attempts.
fn another_attempt(
    state: &mut State,
    opts: &IpmSettings,
    common: &Settings,
    equilibration: IpmEquilibration,
    sigma_min: f64,
    start: Instant,
    refinement: IpmRefinement,
) {
    copy_output(&mut state.first, &state.out, &mut state.messages);
    if state.data.equilibration() != equilibration {
        state.data.refresh(&state.qp, Some(equilibration));
        state.kkt.reload(&state.data);
    }
    run(state, opts, common, None, start, sigma_min, refinement);
    let iterations = state.first.iterations + state.out.iterations;
    let factorizations = state.first.factorizations + state.out.factorizations;
    if state.out.status != Some(Status::Solved) {
        let score = |metrics: &mut MetricsWork, qp: &Qp, o: &SolverOutput| {
            let m = metrics.evaluate(qp, &o.x, &o.y, &o.z, &o.z_box);
            let s = m.primal_residual.max(m.dual_residual).max(m.duality_gap);
            if s.is_nan() {
                f64::INFINITY
            } else {
                s
            }
        };
        let first = score(&mut state.metrics, &state.qp, &state.first);
        let second = score(&mut state.metrics, &state.qp, &state.out);
        if first <= second {
            copy_output(&mut state.out, &state.first, &mut state.messages);
        }
    }
    state.out.iterations = iterations;
    state.out.factorizations = factorizations;
}

/// The crossover ([`polish`]) from the best iterate of the last run, in that run's scaling;
/// the point and the status change only when it meets the tolerance.
fn crossover(state: &mut State, opts: &IpmSettings, common: &Settings) {
    let tol = crate::metrics::StopTest::new(
        common.eps_abs.unwrap_or(opts.default_eps_abs),
        common.eps_rel.unwrap_or(opts.default_eps_rel),
        &state.qp,
    );
    state.it.restore(&state.best.inner);
    let c = polish::crossover(
        &state.data,
        &state.qp,
        &state.it,
        &mut state.metrics,
        &tol,
        opts,
        &mut state.out,
    );
    state.out.factorizations += c.factorizations;
    if c.solved {
        state.out.status = Some(Status::Solved);
        state.messages.clear(&mut state.out.message);
    }
}

/// `dst` ← `src`, the message through the spare buffers.
fn copy_output(dst: &mut SolverOutput, src: &SolverOutput, messages: &mut Messages) {
    dst.copy_all_but_message(src);
    messages.set(&mut dst.message, src.message.as_deref());
}

/// Unscales the iterate into `out`, evaluates the metrics on the original problem and builds
/// the scaled residuals from the same vectors.
fn evaluate(
    qp: &Qp,
    data: &IpmData,
    it: &mut Iterate,
    metrics: &mut MetricsWork,
    out: &mut SolverOutput,
) -> Metrics {
    it.unscale(data, out);
    let m = metrics.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
    it.residuals(data, qp, metrics, out);
    m
}

/// Restarts from the best iterate after a divergence, per solve.
const MAX_RESTARTS: u32 = 3;

/// Iterations without progress (a 1 % better score or residuals, or growing multipliers: see
/// the loop) after which the solve stops.
const STALL_ITERATIONS: u32 = 10;

/// The interior point loop (Fig. 3.2), with Mehrotra's centring held at `sigma_min` or above
/// and the Newton directions refined as `refinement` says.
fn run(
    state: &mut State,
    opts: &IpmSettings,
    common: &Settings,
    warm: Option<&WarmStart>,
    start: Instant,
    sigma_min: f64,
    refinement: IpmRefinement,
) {
    let tol = crate::metrics::StopTest::new(
        common.eps_abs.unwrap_or(opts.default_eps_abs),
        common.eps_rel.unwrap_or(opts.default_eps_rel),
        &state.qp,
    );
    let max_iter = common.max_iterations.unwrap_or(opts.default_max_iterations);
    let State {
        qp,
        data,
        kkt,
        it,
        metrics,
        out,
        best,
        messages,
        ..
    } = state;
    let target = tol.floor();
    messages.clear(&mut out.message);
    out.factorizations = 0;
    kkt.delta = opts.delta;
    kkt.krylov_steps = 0;
    kkt.refinement = match refinement {
        IpmRefinement::GmresOnStall => IpmRefinement::Richardson,
        r => r,
    };

    let started = match (opts.start, warm) {
        (IpmStart::Warm, Some(w)) => it.warm_start(data, w, opts.warm_margin),
        _ => false,
    };
    if !started {
        it.thesis_start();
        if data.m > 0 {
            // Annex D.1: one affine step from x = 0, y = 0, s = z = 1, then s, z ← max(1, |·|).
            evaluate(qp, data, it, metrics, out);
            if !factorize(data, kkt, it, out) {
                return finish(
                    out,
                    messages,
                    Status::NumericalError,
                    0,
                    "factorisation failed at the start",
                );
            }
            it.newton(data, kkt, opts, false, 0.0);
            it.thesis_finish_start();
        }
    }

    // The best iterate so far (largest of the three residuals), returned when the method stops
    // without meeting the tolerance.
    let mut best_score = f64::INFINITY;
    let mut best_residual = f64::INFINITY;
    let mut last_z_norm = f64::INFINITY;
    let mut since_best = 0;
    let mut stalled_steps = 0;
    let mut k = 0;
    let mut last_alpha = f64::NAN;
    // The primal residual's floor set by δ (a full step leaves A Δx − b = δ Δy): when it
    // stops falling while μ has gone below it (and it is not the dual residual that lags), δ is
    // lowered tenfold (down to `IpmSettings::delta_min`). Seen on trajectory instances of the elastic wbc-qp whose
    // redundant contact rows are consistent only to rounding: δ = 1e-8 left the primal residual
    // at 6e-9 and the gap at 3e-3 (γ = 1e6 times it), and the solve stalled. The same stall
    // switches the refinement to GMRES ([`IpmRefinement::GmresOnStall`]): the floor is the
    // plain refinement's, which cannot converge along rows nearly dependent to below δ (ch3-0's
    // resting states: the two feet's contact rows, each of rank 6, have together a 12th
    // singular value of 4e-7, along both hips' z joints and the base's rotation).
    let mut best_primal = f64::INFINITY;
    let mut primal_stall = 0;
    let mut restarts = 0;
    // Whether an iterate has been primal (dual) feasible to the tolerance, or to the
    // infeasibility test's own (`IpmSettings::infeasibility_tol`) when that is looser: a problem with such
    // a point is not primal (dual) infeasible to it — an iterate with z ≥ 0 and a small dual
    // residual bounds the objective below — so a certificate met after it comes from the
    // endgame's nearly singular steps, not from the problem (seen on STADAT1 at mid: primal
    // 2.8e-9 and dual 6.3e-9 at iteration 11, then a Newton direction of μ = 1e-30 that
    // passed the ray test at iteration 19, reported dual_infeasible where Clarabel solves).
    let mut seen_primal_feasible = false;
    let mut seen_dual_feasible = false;
    let (status, message) = loop {
        let m = evaluate(qp, data, it, metrics, out);
        if common.verbose {
            eprintln!(
                "dr-ipm {k:4} primal {:9.3e} dual {:9.3e} gap {:9.3e} mu {:9.3e} delta {:8.1e} step {:8.2e} |y| {:.2e} |z| {:.2e}",
                m.primal_residual,
                m.dual_residual,
                m.duality_gap,
                it.mu(),
                kkt.delta,
                last_alpha,
                crate::qp::norm_inf(&out.y),
                crate::qp::norm_inf(&out.z)
            );
        }
        let score = m.primal_residual.max(m.dual_residual).max(m.duality_gap);
        if !score.is_finite() {
            break (Status::NumericalError, "the iterate is not finite");
        }
        if tol.accept(&m, metrics, qp, &out.y, &out.z) {
            best.copy_point(out, it, k);
            break (Status::Solved, "");
        }
        if m.primal_residual < 0.5 * best_primal {
            best_primal = m.primal_residual;
            primal_stall = 0;
        } else if it.mu() < m.primal_residual && m.primal_residual >= 0.1 * m.dual_residual {
            primal_stall += 1;
            if refinement == IpmRefinement::GmresOnStall {
                kkt.refinement = IpmRefinement::Gmres;
            }
            if primal_stall >= 2 && kkt.delta > opts.delta_min {
                kkt.delta = (kkt.delta / 10.0).max(opts.delta_min);
                primal_stall = 0;
                best_primal = m.primal_residual;
            }
        }
        // Progress is a 1 % better score, 1 % smaller primal and dual residuals, or multipliers
        // still growing by 1 % an iteration: while they grow towards large optimal values the gap
        // grows with them (it holds zᵀ(Ĝx − ĥ) of a point not yet feasible), and the iteration
        // is not stalled. LISWET1: optimal z up to 2.9e5 from z = 1; the gap rose from 1e-2 to 4
        // over 60 iterations while the primal residual fell from 1e-6 to 9e-9 and ‖z‖∞ grew
        // (at times with steps of 1e-5 and residuals flat), then the gap met 1e-6. Judged on the
        // score alone, LISWET1, 7, 10, 11 and 12 stalled at mid with gaps of 1e-3 to 1e-2.
        let residual = m.primal_residual.max(m.dual_residual);
        let z_norm = crate::qp::norm_inf(&it.z);
        let growing = z_norm > 1.01 * last_z_norm;
        if score < 0.99 * best_score {
            best_score = score;
            since_best = 0;
            best.copy_point(out, it, k);
        } else if residual < 0.99 * best_residual || growing {
            since_best = 0;
        } else {
            since_best += 1;
        }
        last_z_norm = z_norm;
        // Endgame divergence (seen on the flat levels of the wbc-hqp cascade: the residuals grow
        // fivefold per iteration once μ has collapsed, δ being of the order of the level's
        // curvature ε): back to the best iterate with δ ten times larger, at most
        // `MAX_RESTARTS` times. Only when the residuals grow too (twice their best): a gap that
        // grows with the multipliers (above) is not a divergence, and restarting from the best
        // point there undid LISWET1's progress three times.
        let diverging = score > 100.0 * best_score && residual > 2.0 * best_residual;
        best_residual = best_residual.min(residual);
        if diverging && it.mu() < target && restarts < MAX_RESTARTS && kkt.delta < 1e-6 {
            restarts += 1;
            kkt.delta *= 10.0;
            it.restore(&best.inner);
            since_best = 0;
            primal_stall = 0;
            k += 1;
            continue;
        }
        let feasible = target.max(opts.infeasibility_tol);
        seen_primal_feasible |= m.primal_residual <= feasible;
        seen_dual_feasible |= m.dual_residual <= feasible;
        if !seen_primal_feasible
            && m.primal_residual > target
            && it.primal_infeasible(data, opts.infeasibility_tol)
        {
            it.certificate_primal(data, out);
            best.copy_point(out, it, k);
            break (Status::PrimalInfeasible, "");
        }
        if !seen_dual_feasible && it.dual_infeasible(data, opts.infeasibility_tol) {
            it.certificate_dual(data, out);
            best.copy_point(out, it, k);
            break (Status::DualInfeasible, "");
        }
        if k == max_iter {
            break (Status::MaxIterations, "");
        }
        if common
            .time_limit
            .is_some_and(|limit| start.elapsed() >= limit)
        {
            break (Status::TimeLimit, "");
        }
        if since_best >= STALL_ITERATIONS && it.mu() < target {
            break (
                Status::NumericalError,
                "stalled: the residuals stopped decreasing",
            );
        }
        if !factorize(data, kkt, it, out) {
            break (Status::NumericalError, "the KKT factorisation failed");
        }
        let alpha = it.mehrotra_step(data, kkt, opts, sigma_min);
        last_alpha = alpha;
        if !alpha.is_finite() {
            break (Status::NumericalError, "the Newton direction is not finite");
        }
        stalled_steps = if alpha < 1e-10 { stalled_steps + 1 } else { 0 };
        k += 1;
        if stalled_steps >= 5 {
            break (Status::NumericalError, "no progress: step lengths vanish");
        }
    };
    if common.verbose {
        eprintln!("dr-ipm stops after {k} iterations: {status:?} {message}");
    }
    // Hand back the best point met (the last one when the method succeeded).
    best.restore_into(out);
    let its = k;
    finish(out, messages, status, its, message);
}

/// Factors the KKT matrix for the current iterate, raising δ if a pivot breaks down.
fn factorize(data: &IpmData, kkt: &mut Kkt, it: &mut Iterate, out: &mut SolverOutput) -> bool {
    it.prepare(data, kkt);
    for _ in 0..4 {
        out.factorizations += 1;
        if kkt.factorize() {
            return true;
        }
        kkt.delta *= 100.0;
    }
    false
}

fn finish(
    out: &mut SolverOutput,
    messages: &mut Messages,
    status: Status,
    iterations: u32,
    message: &str,
) {
    out.status = Some(status);
    out.iterations = iterations;
    if !message.is_empty() {
        messages.set(&mut out.message, Some(message));
    }
}
