//! `active-set-dual`: the dual active-set method of Goldfarb and Idnani (1983), the method of
//! quadprog, eiquadprog (TSID) and, in a different factorisation, DAQP.
//!
//! Convex QP min ½xᵀHx + qᵀx with constraints written nᵀx ≥ b (equalities nᵀx = b). The
//! method starts from the unconstrained minimiser, which is dual feasible, and adds violated
//! constraints one at a time, each step keeping the iterate optimal for the constraints of
//! the working set (a *dual* feasible point): a full step makes the entering constraint
//! active; a partial step first drops the working constraint whose multiplier reaches zero.
//! It ends at the first primal feasible point — the optimum — or with a proof of
//! infeasibility (a violated constraint whose normal lies in the span of the working set and
//! nothing left to drop). Equalities enter first and never leave.
//!
//! - **Factorisation** ([`factor`]): H = L Lᵀ (dense Cholesky) and L⁻¹N = Q [R; 0] with
//!   J = L⁻ᵀQ, kept by Givens rotations on every change of the working set (O(n²) each).
//!   While H_FF is diagonal (the thesis form's) L is kept as its diagonal only. A reset
//!   reserves a quarter more than its free variables, and J and R are faulted in column by
//!   column. A cold solve's fresh allocation, zeroing and page faults of J, R and L were the
//!   largest cost after the iteration itself. With these changes, the rotations through an
//!   AVX2 kernel, and the products that are zero for an uncoupled freed variable skipped,
//!   the 30 wbc-qp instances cold at mid take 0.80–0.84× the time of 8fb1910, with the same
//!   iterations. That is the geometric mean of the per-instance ratios, interleaved per
//!   instance (`peers/side_by_side.py`).
//! - **Bounds natively**: a variable at an active bound is *fixed* — eliminated from the
//!   factorisation, which then lives on the free variables only — instead of carrying a row
//!   eᵢ. The multiplier of a fixed bound is read from the gradient; when a partial step drives
//!   it to zero, the variable is freed by an O(|F|²) update (a new row of L, a new column of
//!   J). At a cold start every bound violated by the unconstrained minimiser is fixed at
//!   once (dual feasible by construction when H is diagonal; otherwise bounds with a negative
//!   multiplier are freed first). Bounds that become active later enter the working set as
//!   rows. This is what makes the thesis-form wbc-qp cheap: its 256 slack variables sit at
//!   their bound and never enter the factorisation, which is 98-dimensional, not 354.
//! - **Pinned rows** ([`DualActiveSetSettings::pin_singleton_equalities`]): once a start has
//!   fixed its bounds, an equality row whose only variable off the bounds is v (a variable
//!   without bounds of its own) fixes v: v leaves the factorisation as a variable at a bound
//!   does, the row stays out of the working set, and its multiplier is the one that keeps v
//!   stationary (read from the gradient; along a step it moves as a working equality's would,
//!   and the bounds of the row's other variables see it). When one of those variables is
//!   freed, the row is unpinned first: v joins the free variables and the row the working
//!   set with its multiplier, which keeps the point optimal. The thesis form's posture rows,
//!   q̈ⱼ + u − v = b with the slacks at their bound, are 18 of its 96 rows: a cold start
//!   factorises 80 free variables and 78 equalities instead of 98 and 96. Measured side by
//!   side on 8000 recorded ch3-4 ticks (hot from tick to tick, as in the loop): median
//!   67.1 → 63.4 µs, mean 87.8 → 82.6 µs, p99 515 → 481 µs; cold on the 30 wbc-qp instances
//!   the mean is unchanged (more iterations: about 7 of the 18 rows are unpinned again).
//! - **Semidefinite P**: when the Cholesky factorisation of the scaled P fails, P + εI is
//!   factorised (ε = [`DualActiveSetSettings::regularization`] times the largest diagonal
//!   entry) and proximal outer iterations (q ← q − εx_k, the working set kept) remove the
//!   bias.
//! - **Hot start**: from a working set — the one read from a warm start's multipliers, or the
//!   last solve's — factorised directly; constraints with a negative multiplier are dropped
//!   before the iteration continues (as DAQP and qpOASES start hot). The start's block of
//!   equalities is factorised by one blocked QR: the equalities the last start found
//!   dependent (structural in a whole-body QP: 13 of the thesis form's 96 rows, every tick)
//!   are put last and the guess is checked (their residuals after the others), so the
//!   column-pivoted QR runs only when the guess fails.
//! - **Reuse of the last factors** ([`DualActiveSetSettings::reuse_factors`]): a hot start
//!   from the last solve's own working set (a controller's next tick) first solves the new
//!   data's KKT system on that set by iterative refinement against the last solve's factors,
//!   without factorising; the point is kept only when it is the method's answer (every
//!   working and fixed-bound multiplier non-negative, the skipped dependent equalities still
//!   holding, nothing else violated, the stopping test met), and the solve reports 0
//!   iterations. When the set is no longer optimal, the iteration continues on the old
//!   factors and its end is refined and judged the same way. Otherwise the hot start
//!   factorises afresh. On the thesis form's closed loop (ch3-1) the working set changes in
//!   fewer than one tick in ten, and the factorisation (a QR of L⁻¹N, 109 × 96) was 85 % of a
//!   hot solve. Factors that needed more than [`DualActiveSetSettings::refactor_after_steps`]
//!   refinement steps are replaced at the next hot start, and a continuation that must drop
//!   more than [`DualActiveSetSettings::max_continue_drops`] constraints goes fresh at once, as
//!   does one that needs more than [`DualActiveSetSettings::max_continue_iterations`].
//!   A reuse after reuses on the same set starts from the extrapolation of the last points
//!   ([`DualActiveSetSettings::reuse_extrapolation`], up to cubic): the refinement then
//!   corrects the path's fourth difference, not its first, and takes 3–4 steps instead of
//!   5–6 on the thesis form. The refinement's kernels (the fused pass over J, the triangular
//!   solves with R) are the crate's `kernels`, vectorised at run time where AVX2 is.
//! - **Degeneracy**: the entering constraint is the most violated one (violation over the norm
//!   of its normal); ties and degenerate steps (partial steps of length zero) switch to
//!   Bland's least-index rule for both the entering and the leaving constraint until a step
//!   moves. Redundant equalities (dependent and consistent) are skipped.
//! - **Accuracy**: the final working set's KKT system is refined ([`DualActiveSetSettings::
//!   refinement_steps`]) and the point judged by the suite's metrics with the shared relative
//!   stopping test. When the refined point misses it because a constraint outside the working
//!   set is now violated (the updated factors drift over hundreds of iterations), the iteration
//!   resumes from a fresh factorisation of the final working set, at most twice. A point that
//!   misses the test by rounding alone is refined once more with its residuals summed in
//!   double-double ([`DualActiveSetSettings::extended_refinement`]; the factors stay f64): late
//!   in ch3-4 the thesis form's objective is 2.7e8 and the mid profile's absolute gap of 1e-6
//!   is 8e-16 of the gap's terms, below what an f64 residual resolves.

mod factor;
mod settings;

pub(crate) use factor::{
    qr_with_guessed_rank, qr_with_guessed_rank_scratch, small_cholesky, Factor,
};

pub use settings::DualActiveSetSettings;

use std::time::Instant;

use crate::dd::DoubleDouble;
use crate::kernels;
use crate::layout::RowLayout;
use crate::metrics::StopTest;
use crate::scaling::{Equilibrate, ScaledQp};
use crate::solver::check_dense_size;
use crate::{
    ActiveConstraint, CscMatrix, MetricsWork, Qp, Settings, Solver, SolverError, SolverOutput,
    Status, WarmStart,
};

/// A constraint of the scaled problem, written nᵀx ≥ b (or = b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Con {
    /// Equality row r: n = σ aᵣ, b = σ bᵣ (σ the side it entered from).
    Eq(usize),
    /// Kept row k of G: n = −gₖ, b = −hₖ.
    Ineq(usize),
    /// xᵥ ≥ lbᵥ.
    Lower(usize),
    /// −xᵥ ≥ −ubᵥ.
    Upper(usize),
}

/// How a variable stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Var {
    Free,
    /// Fixed at its lower bound (eliminated).
    AtLower,
    /// Fixed at its upper bound (eliminated).
    AtUpper,
    /// lb = ub: always fixed.
    Fixed,
    /// Fixed by an equality row whose only free variable it is (see [`Pin`]).
    Pinned,
}

/// An equality row r whose only free variable is v (the row's other variables are at their
/// bounds): x_v = (b_r − Σ_{u≠v} a_{ru} x_u) / a_{rv}, and the row's multiplier y is the
/// one that makes v stationary, y = (∇f − N u)_v / a_{rv}. The row stays out of the
/// factorisation and the working set until one of its other variables is freed (then it is
/// unpinned: v freed, the row added with y).
#[derive(Clone, Copy, Debug)]
struct Pin {
    v: usize,
    r: usize,
    /// Position of a_{rv} among the stored entries of `at` (the row's column there).
    k: usize,
    /// The row's multiplier (as a working equality's, side +1), and its rate along the
    /// current step (as a working constraint's r).
    y: f64,
    ry: f64,
}

/// The dual active-set solver.
pub struct DualActiveSetSolver {
    settings: DualActiveSetSettings,
    common: Settings,
    state: Option<State>,
    /// Working set handed over for the next solve.
    warm_set: Vec<ActiveConstraint>,
    has_warm: bool,
}

/// Scaled data and every buffer, sized at setup.
struct State {
    qp: Qp,
    scaled: ScaledQp,
    layout: RowLayout,
    /// Rows of the scaled equalities and kept inequalities (columns of the transposes).
    at: CscMatrix,
    at_map: Vec<usize>,
    gt: CscMatrix,
    gt_map: Vec<usize>,
    /// The scaled Hessian, dense column-major (empty when it is diagonal), its diagonal, and
    /// whether it is diagonal.
    hd: Vec<f64>,
    hdiag: Vec<f64>,
    diagonal: bool,
    /// Regularisation in use (0 when P itself is positive definite).
    eps: f64,
    n: usize,
    me: usize,
    mg: usize,
    /// Position of each original G row among the kept ones (usize::MAX if dropped).
    g_kept: Vec<usize>,
    factor: Factor,
    x: Vec<f64>,
    /// The working set (aligned with R's columns), the sides of its equalities, multipliers.
    work: Vec<Con>,
    sign: Vec<f64>,
    u: Vec<f64>,
    var: Vec<Var>,
    /// Multiplier of each fixed variable's bound (GI sign: ≥ 0 at a bound).
    ub_mult: Vec<f64>,
    eq_state: Vec<EqState>,
    /// Scratch.
    d: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    grad: Vec<f64>,
    rate: Vec<f64>,
    zf: Vec<f64>,
    /// The gradient gathered on the free variables (see [`j_products`]).
    gf: Vec<f64>,
    g_val: Vec<f64>,
    /// A x of the scaled equalities (the refinement's residuals, all rows at once).
    e_val: Vec<f64>,
    /// A variable's column of A and of G's kept rows, scattered by row (zero between uses).
    col_eq: Vec<f64>,
    col_in: Vec<f64>,
    /// The stationarity residual in double-double (see [`refine_extended`]).
    dd: Vec<DoubleDouble>,
    center: Vec<f64>,
    q_eff: Vec<f64>,
    /// The start's block of constraints: candidates, L⁻¹N, and the ones kept.
    cands: Vec<Con>,
    mblock: Vec<f64>,
    kept: Vec<usize>,
    /// The equalities the last start found dependent on the others (with `eq_dep_known`):
    /// the next start puts them last and checks that guess instead of a pivoted QR (the
    /// dependent rows of a whole-body QP are structural: the same every tick).
    eq_dep: Vec<bool>,
    eq_dep_known: bool,
    /// The pinned equality rows ([`Pin`]) and each row's place among them (NONE if not).
    pins: Vec<Pin>,
    pin_of_row: Vec<usize>,
    /// [`DualActiveSetSettings::dependence_tol`] (see [`State::d_dependence`]).
    dependence_tol: f64,
    /// Rows pinned and unpinned since setup.
    pinned: u64,
    unpinned: u64,
    free_list: Vec<usize>,
    coef: Vec<f64>,
    metrics: MetricsWork,
    out: SolverOutput,
    /// The working set at the end of the last solve (for hot starts).
    last: Vec<ActiveConstraint>,
    last_valid: bool,
    /// Whether `factor` (with `work`, `var`, `u` and `eq_state`) is the final factorisation
    /// of the last solve, which was solved without regularisation: a hot start from the
    /// same working set can reuse it (see [`DualActiveSetSettings::reuse_factors`]).
    reusable: bool,
    /// Marks for comparing a hot set with `last` (bounds: 1 lower, 2 upper), all clear
    /// between uses.
    mark_bound: Vec<u8>,
    mark_ineq: Vec<bool>,
    /// Solves answered by the reuse of the last factors since setup, without and with
    /// changes of the working set.
    reuses: u64,
    continued: u64,
    /// The most refinement steps one refinement on held factors took in this solve.
    reuse_steps: u32,
    /// Refinement steps on held factors since setup (see [`DualActiveSetSolver::held_refinement_steps`]).
    held_steps: u64,
    /// The points of the last solves answered on the working set and factors held, newest
    /// first, each as the free variables by position (n entries) then the multipliers (n),
    /// and how many of them are known (see [`DualActiveSetSettings::reuse_extrapolation`]).
    past: Vec<f64>,
    history: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EqState {
    Pending,
    Active,
    Redundant,
}

impl Default for DualActiveSetSolver {
    fn default() -> Self {
        Self::new(DualActiveSetSettings::default())
    }
}

impl DualActiveSetSolver {
    /// A solver with the given options.
    pub fn new(settings: DualActiveSetSettings) -> Self {
        Self {
            settings,
            common: Settings::default(),
            state: None,
            warm_set: Vec::new(),
            has_warm: false,
        }
    }

    /// The options.
    pub fn settings(&self) -> &DualActiveSetSettings {
        &self.settings
    }

    /// The active inequalities and bounds at the end of the last solve.
    pub fn working_set(&self) -> &[ActiveConstraint] {
        self.state.as_ref().map_or(&[], |s| &s.last)
    }

    /// How many solves since the last setup were answered by reusing the last solve's
    /// factors (see [`DualActiveSetSettings::reuse_factors`]).
    pub fn reused_solves(&self) -> u64 {
        self.state.as_ref().map_or(0, |s| s.reuses)
    }

    /// How many solves since the last setup changed the working set on the last solve's
    /// factors and were answered so (see [`DualActiveSetSettings::reuse_factors`]).
    pub fn continued_solves(&self) -> u64 {
        self.state.as_ref().map_or(0, |s| s.continued)
    }

    /// Refinement steps taken on held factors since setup (the reuse of the last factors and
    /// the continuation on them; see [`DualActiveSetSettings::reuse_factors`]).
    pub fn held_refinement_steps(&self) -> u64 {
        self.state.as_ref().map_or(0, |s| s.held_steps)
    }

    /// Equality rows pinned, and unpinned again, by the starts since setup (see
    /// [`DualActiveSetSettings::pin_singleton_equalities`]).
    pub fn pin_counts(&self) -> (u64, u64) {
        self.state
            .as_ref()
            .map_or((0, 0), |s| (s.pinned, s.unpinned))
    }

    /// Starts the next solve hot from the working set `set` (after setup).
    pub fn warm_start_from_set(&mut self, set: &[ActiveConstraint]) -> bool {
        if self.state.is_none() {
            return false;
        }
        self.warm_set.clear();
        self.warm_set.extend_from_slice(set);
        self.has_warm = true;
        true
    }
}

impl Solver for DualActiveSetSolver {
    fn name(&self) -> &'static str {
        "active-set-dual"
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
        state
            .qp
            .copy_values_from(qp)
            .map_err(|_| SolverError::PatternMismatch)?;
        state.load(qp, &self.settings);
        Ok(())
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        let Some(state) = self.state.as_ref() else {
            return false;
        };
        if !self.settings.hot_start {
            return false;
        }
        // The working set of a previous solution: the constraints with a nonzero multiplier.
        self.warm_set.clear();
        let qp = &state.qp;
        if let Some(z) = start.z.as_ref().filter(|z| z.len() == qp.n_ineq()) {
            for (i, &v) in z.iter().enumerate() {
                if v > 0.0 && state.g_kept[i] != usize::MAX {
                    self.warm_set.push(ActiveConstraint::Inequality(i));
                }
            }
        }
        if let Some(zb) = start.z_box.as_ref().filter(|v| v.len() == qp.n()) {
            for (i, &v) in zb.iter().enumerate() {
                if state.var[i] == Var::Fixed {
                    continue;
                }
                if v < 0.0 && qp.lb()[i].is_finite() {
                    self.warm_set.push(ActiveConstraint::Lower(i));
                } else if v > 0.0 && qp.ub()[i].is_finite() {
                    self.warm_set.push(ActiveConstraint::Upper(i));
                }
            }
        }
        self.has_warm = true;
        true
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
        };
        let warm = std::mem::take(&mut self.has_warm);
        let from_last = !warm && self.settings.hot_start && state.last_valid;
        let hot = warm.then_some(self.warm_set.as_slice());
        run(state, &self.settings, &self.common, hot, from_last);
        out.copy_from(&state.out);
    }
}

const NONE: usize = usize::MAX;

impl State {
    fn new(qp: &Qp, opts: &DualActiveSetSettings) -> Result<Self, SolverError> {
        let n = qp.n();
        check_dense_size(n)?;
        let layout = RowLayout::new(qp);
        let scaled = ScaledQp::new(
            qp,
            &layout,
            false,
            Equilibrate::ruiz(opts.scaling_iterations),
        );
        let (at, at_map) = scaled.a.matrix.transpose_with_map();
        let (gt, gt_map) = scaled.g.matrix.transpose_with_map();
        let me = scaled.a.matrix.nrows();
        let mg = scaled.g.matrix.nrows();
        let mut g_kept = vec![NONE; qp.n_ineq()];
        for (k, &i) in layout.g_rows.iter().enumerate() {
            g_kept[i] = k;
        }
        let var = (0..n)
            .map(|i| {
                if layout.fixed.contains(&i) {
                    Var::Fixed
                } else {
                    Var::Free
                }
            })
            .collect();
        let diagonal = (0..n).all(|j| {
            let p = qp.p();
            (p.col_ptr()[j]..p.col_ptr()[j + 1]).all(|k| p.row_idx()[k] == j)
        });
        // A negative diagonal entry of P proves it is not semidefinite (the full test is the
        // Cholesky factorisation, at the first solve).
        if let Some(j) = (0..n).find(|&j| qp.p().get(j, j) < 0.0) {
            return Err(SolverError::SetupFailed(format!(
                "P is not positive semidefinite: P[{j},{j}] = {} < 0",
                qp.p().get(j, j)
            )));
        }
        let mut s = Self {
            qp: qp.clone(),
            layout,
            at,
            at_map,
            gt,
            gt_map,
            hd: if diagonal {
                Vec::new()
            } else {
                vec![0.0; n * n]
            },
            hdiag: vec![0.0; n],
            diagonal,
            eps: 0.0,
            n,
            me,
            mg,
            g_kept,
            factor: Factor::new(n, me + mg + 2 * n),
            x: vec![0.0; n],
            work: Vec::with_capacity(n),
            sign: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
            var,
            ub_mult: vec![0.0; n],
            eq_state: vec![EqState::Pending; me],
            d: vec![0.0; n + 1],
            z: vec![0.0; n + 1],
            r: vec![0.0; n + 1],
            grad: vec![0.0; n],
            rate: vec![0.0; n],
            zf: vec![0.0; n],
            gf: vec![0.0; n],
            g_val: vec![0.0; mg],
            e_val: vec![0.0; me],
            col_eq: vec![0.0; me],
            col_in: vec![0.0; mg],
            dd: vec![DoubleDouble::default(); n],
            center: vec![0.0; n],
            q_eff: vec![0.0; n],
            cands: Vec::with_capacity(me + mg),
            mblock: Vec::new(),
            kept: Vec::with_capacity(me + mg),
            eq_dep: vec![false; me],
            eq_dep_known: false,
            pins: Vec::with_capacity(me),
            pin_of_row: vec![NONE; me],
            dependence_tol: opts.dependence_tol,
            pinned: 0,
            unpinned: 0,
            free_list: Vec::with_capacity(n),
            coef: Vec::with_capacity(n),
            metrics: MetricsWork::new(qp),
            out: SolverOutput {
                x: vec![0.0; n],
                y: vec![0.0; qp.n_eq()],
                z: vec![0.0; qp.n_ineq()],
                z_box: vec![0.0; n],
                ..SolverOutput::default()
            },
            last: Vec::new(),
            last_valid: false,
            reusable: false,
            mark_bound: vec![0; n],
            mark_ineq: vec![false; qp.n_ineq()],
            reuses: 0,
            continued: 0,
            reuse_steps: 0,
            held_steps: 0,
            past: vec![0.0; 2 * n * MAX_EXTRAPOLATION],
            history: 0,
            scaled,
        };
        s.fill_dense();
        Ok(s)
    }

    /// Reloads the numbers of `qp` (same structure): scaled afresh, transposes and the dense
    /// Hessian refilled in place.
    fn load(&mut self, qp: &Qp, opts: &DualActiveSetSettings) {
        // A sequence keeps the scaling of its first problem (as OSQP's updates do): the
        // numbers drift, and the Ruiz passes would cost more than the hot solve.
        let rescale = (!opts.hot_start).then_some(Equilibrate::ruiz(opts.scaling_iterations));
        self.scaled.refresh(qp, rescale);
        self.scaled
            .a
            .matrix
            .transpose_values_into(&self.at_map, &mut self.at);
        self.scaled
            .g
            .matrix
            .transpose_values_into(&self.gt_map, &mut self.gt);
        self.fill_dense();
    }

    fn fill_dense(&mut self) {
        let n = self.n;
        let p = &self.scaled.p;
        self.hdiag.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                let i = p.row_idx()[k];
                if i == j {
                    self.hdiag[j] = p.values()[k];
                }
                if !self.diagonal {
                    self.hd[j * n + i] = p.values()[k];
                }
            }
        }
    }

    /// Calls f(v, nᵥ) for the entries of the constraint's normal (sign σ for equalities).
    #[inline]
    fn for_normal(&self, c: Con, sigma: f64, f: impl FnMut(usize, f64)) {
        normal_entries(&self.at, &self.gt, c, sigma, f)
    }

    fn rhs(&self, c: Con, sigma: f64) -> f64 {
        match c {
            Con::Eq(r) => sigma * self.scaled.b[r],
            Con::Ineq(k) => -self.scaled.h[k],
            Con::Lower(v) => self.scaled.lb[v],
            Con::Upper(v) => -self.scaled.ub[v],
        }
    }

    /// nᵀx − b (negative: violated).
    fn slack(&self, c: Con, sigma: f64) -> f64 {
        let mut s = 0.0;
        self.for_normal(c, sigma, |v, a| s += a * self.x[v]);
        s - self.rhs(c, sigma)
    }

    fn norm2(&self, c: Con) -> f64 {
        let mut s = 0.0;
        self.for_normal(c, 1.0, |_, a| s += a * a);
        s
    }

    /// Scaled-space violation → unscaled units.
    fn unscaled(&self, c: Con, s: f64) -> f64 {
        let sc = &self.scaled.scaling;
        match c {
            Con::Eq(r) => s / sc.e[r],
            Con::Ineq(k) => s / sc.f[k],
            Con::Lower(v) | Con::Upper(v) => s * sc.d[v],
        }
    }

    /// d = Jᵀ n for constraint `c`.
    fn jt_normal(&mut self, c: Con, sigma: f64) {
        let (at, gt) = (&self.at, &self.gt);
        self.factor.jt_times(
            |f: &mut dyn FnMut(usize, f64)| normal_entries(at, gt, c, sigma, f),
            &mut self.d,
        );
    }

    /// The full gradient H x + q_eff into `grad`.
    fn gradient(&mut self) {
        let n = self.n;
        self.grad.copy_from_slice(&self.q_eff);
        let p = &self.scaled.p;
        for j in 0..n {
            let xj = self.x[j];
            if xj != 0.0 {
                for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                    self.grad[p.row_idx()[k]] += p.values()[k] * xj;
                }
                self.grad[j] += self.eps * xj;
            }
        }
    }

    /// The stationarity residual ∇f − N u of the working set into `grad`, each entry in
    /// f64 or (`extended`) summed in double-double and rounded once.
    fn stationarity(&mut self, extended: bool) {
        if !extended {
            self.gradient();
            let mut g = std::mem::take(&mut self.grad);
            for (k, &c) in self.work.iter().enumerate() {
                let uk = self.u[k];
                let sg = self.sign[k];
                self.for_normal(c, sg, |v, a| g[v] -= a * uk);
            }
            self.grad = g;
            return;
        }
        let dd = &mut self.dd;
        for (d, &q) in dd.iter_mut().zip(&self.q_eff) {
            *d = DoubleDouble::new(q);
        }
        let p = &self.scaled.p;
        for j in 0..self.n {
            let xj = self.x[j];
            if xj != 0.0 {
                for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                    dd[p.row_idx()[k]].add_prod(p.values()[k], xj);
                }
                dd[j].add_prod(self.eps, xj);
            }
        }
        for (k, &c) in self.work.iter().enumerate() {
            let uk = self.u[k];
            normal_entries(&self.at, &self.gt, c, self.sign[k], |v, a| {
                dd[v].add_prod(-a, uk)
            });
        }
        for (g, d) in self.grad.iter_mut().zip(dd.iter()) {
            *g = d.value();
        }
    }

    /// nᵀx − b of a working constraint, in double-double and rounded once.
    fn slack_extended(&self, c: Con, sigma: f64) -> f64 {
        let mut s = DoubleDouble::new(-self.rhs(c, sigma));
        self.for_normal(c, sigma, |v, a| s.add_prod(a, self.x[v]));
        s.value()
    }

    /// Multipliers of the fixed bounds from the gradient: u_v = σ_v (∇f − N u)_v.
    fn fixed_multipliers(&mut self) {
        self.fixed_multipliers_from(false);
    }

    /// [`State::fixed_multipliers`] with the residual in f64 or double-double.
    fn fixed_multipliers_from(&mut self, extended: bool) {
        self.stationarity(extended);
        self.pin_multipliers();
        let g = &self.grad;
        for v in 0..self.n {
            self.ub_mult[v] = match self.var[v] {
                Var::AtLower | Var::Fixed => g[v],
                Var::AtUpper => -g[v],
                Var::Free | Var::Pinned => 0.0,
            };
        }
    }

    /// The pinned rows' multipliers from their variables' stationarity, y = g_v / a_{rv}
    /// with g = ∇f − N u in `grad`, and `grad` made the residual with them (g ← g − y n_r), so
    /// that the bounds of the rows' other variables see them.
    fn pin_multipliers(&mut self) {
        let mut g = std::mem::take(&mut self.grad);
        for pin in self.pins.iter_mut() {
            let y = g[pin.v] / self.at.values()[pin.k];
            pin.y = y;
            col_entries(&self.at, pin.r, |u, a| g[u] -= y * a);
        }
        self.grad = g;
    }

    /// x_v of every pinned variable from its row, the row's other variables at their values
    /// in x. False when a pinned coefficient is no longer a usable pivot (new data).
    fn pin_values(&mut self) -> bool {
        for i in 0..self.pins.len() {
            let pin = self.pins[i];
            let a = self.at.values()[pin.k];
            let mut s = self.scaled.b[pin.r];
            let x = &self.x;
            col_entries(&self.at, pin.r, |u, c| {
                if u != pin.v {
                    s -= c * x[u];
                }
            });
            let value = s / a;
            if a == 0.0 || !value.is_finite() {
                return false;
            }
            self.x[pin.v] = value;
        }
        true
    }

    /// Removes every pin (the variables are set free by the caller).
    fn clear_pins(&mut self) {
        for pin in &self.pins {
            self.pin_of_row[pin.r] = NONE;
        }
        self.pins.clear();
    }

    /// Pins each equality row whose only variable off the bounds is v, a variable without
    /// bounds in no other such row (see [`Pin`]): the start calls this once the bounds are
    /// fixed and before it factorises.
    fn make_pins(&mut self) {
        for r in 0..self.me {
            let (mut count, mut at_k, mut big) = (0usize, NONE, 0.0f64);
            for k in self.at.col_ptr()[r]..self.at.col_ptr()[r + 1] {
                let a = self.at.values()[k];
                if a == 0.0 {
                    continue;
                }
                big = big.max(a.abs());
                if matches!(self.var[self.at.row_idx()[k]], Var::Free | Var::Pinned) {
                    count += 1;
                    at_k = k;
                    if count > 1 {
                        break;
                    }
                }
            }
            if count != 1 {
                continue;
            }
            let v = self.at.row_idx()[at_k];
            let a = self.at.values()[at_k];
            let unbounded =
                self.scaled.lb[v] == f64::NEG_INFINITY && self.scaled.ub[v] == f64::INFINITY;
            if self.var[v] != Var::Free || !unbounded || a.abs() <= 1e-10 * big || a.is_nan() {
                continue;
            }
            self.var[v] = Var::Pinned;
            self.pin_of_row[r] = self.pins.len();
            self.pins.push(Pin {
                v,
                r,
                k: at_k,
                y: 0.0,
                ry: 0.0,
            });
            self.eq_state[r] = EqState::Active;
            self.pinned += 1;
        }
    }

    /// Whether the normal whose Jᵀn is in `d` depends on the working set (its part outside the
    /// working set's span, ‖J₂ᵀn‖, within [`DualActiveSetSettings::dependence_tol`] of ‖Jᵀn‖, or
    /// no free direction left), with that part's norm; None when they are not finite.
    fn d_dependence(&self) -> Option<(bool, f64)> {
        let nf = self.factor.nf();
        let dn = self.factor.inactive_norm(&self.d);
        let full = self.d[..nf].iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(dn.is_finite() && full.is_finite()) {
            return None;
        }
        let dependent = self.factor.q >= nf || dn <= self.dependence_tol * full.max(1e-300);
        Some((dependent, dn))
    }

    /// Unpins the rows whose variables include u (before u is freed): each pinned variable
    /// joins the free ones, then its row the working set with its multiplier, which keeps the
    /// point optimal for the larger set. False when the factorisation refuses.
    fn unpin_rows_of(&mut self, u: usize) -> bool {
        let a = &self.scaled.a.matrix;
        let (lo, hi) = (a.col_ptr()[u], a.col_ptr()[u + 1]);
        for p in lo..hi {
            let r = self.scaled.a.matrix.row_idx()[p];
            let i = self.pin_of_row[r];
            if i == NONE {
                continue;
            }
            let pin = self.pins.swap_remove(i);
            self.pin_of_row[r] = NONE;
            self.unpinned += 1;
            if let Some(moved) = self.pins.get(i) {
                self.pin_of_row[moved.r] = i;
            }
            if !self.free_column(pin.v) {
                return false;
            }
            // Independent of the working set in exact arithmetic (its normal is a_{rv} e_v on
            // the free variables, and the working normals are independent without v); refused
            // when rounding says otherwise, as a broken factorisation.
            self.jt_normal(Con::Eq(r), 1.0);
            if self.d_dependence().is_none_or(|(dependent, _)| dependent) {
                return false;
            }
            self.push_active(Con::Eq(r), 1.0, pin.y);
        }
        true
    }

    /// The optimum on the working set as equalities: x_F = J₁R⁻ᵀb̃ − J₂J₂ᵀ g_F and
    /// u = R⁻¹(R⁻ᵀb̃ + J₁ᵀ g_F), with g = q + H x_B and b̃ = b − n_B x_B; then the fixed
    /// bounds' multipliers.
    fn eqp(&mut self) {
        let q = self.factor.q;
        // x_B at the bounds, x_F = 0 for the gradient of the fixed part.
        for v in 0..self.n {
            self.x[v] = match self.var[v] {
                Var::Free | Var::Pinned => 0.0,
                Var::AtLower | Var::Fixed => self.scaled.lb[v],
                Var::AtUpper => self.scaled.ub[v],
            };
        }
        self.pin_values();
        self.gradient();
        // b̃ into r[0..q] (then v1 = R⁻ᵀ b̃ in place).
        for k in 0..q {
            let c = self.work[k];
            let sg = self.sign[k];
            let mut s = self.rhs(c, sg);
            self.for_normal(c, sg, |v, a| {
                if self.var[v] != Var::Free {
                    s -= a * self.x[v];
                }
            });
            self.r[k] = s;
        }
        self.factor.solve_rt(&mut self.r);
        // d = Jᵀ g_F, x_F = J₁ v1 − J₂ d₂.
        j_products(
            &self.factor,
            &self.grad,
            &self.r,
            &mut self.d,
            &mut self.zf,
            &mut self.gf,
        );
        for (p, &v) in self.factor.free.iter().enumerate() {
            self.x[v] = self.zf[p];
        }
        // u = R⁻¹ (v1 + d₁).
        for i in 0..q {
            self.d[i] += self.r[i];
        }
        self.u.clear();
        self.u.extend_from_slice(&self.d[..q]);
        self.factor.solve_r(&mut self.u);
        self.fixed_multipliers();
    }

    /// Factors the Hessian on the free variables; regularises it when that fails.
    fn reset_factor(&mut self, opts: &DualActiveSetSettings) -> bool {
        let mut free = std::mem::take(&mut self.free_list);
        free.clear();
        free.extend((0..self.n).filter(|&v| self.var[v] == Var::Free));
        let scale = (0..self.n)
            .map(|i| self.hdiag[i].abs())
            .fold(1.0f64, f64::max);
        let mut eps = self.eps;
        for _ in 0..6 {
            self.eps = eps;
            let (e, diag, hdiag, hd, n) = (self.eps, self.diagonal, &self.hdiag, &self.hd, self.n);
            let ok = self
                .factor
                .reset(&free, diag, |i, j| {
                    let v = hess_entry(diag, hdiag, hd, n, i, j);
                    if i == j {
                        v + e
                    } else {
                        v
                    }
                })
                .is_ok();
            if ok {
                self.free_list = free;
                return true;
            }
            eps = if eps == 0.0 {
                opts.regularization * scale
            } else {
                eps * 100.0
            };
        }
        self.free_list = free;
        false
    }

    /// Adds the working-set constraint `c` (side σ) with multiplier `u` — d must hold Jᵀn.
    /// Whether the hot set `set` is the last solve's working set (`last`), in any order.
    fn is_last_set(&mut self, set: &[ActiveConstraint]) -> bool {
        if set.len() != self.last.len() {
            return false;
        }
        for &a in &self.last {
            match a {
                ActiveConstraint::Inequality(i) => self.mark_ineq[i] = true,
                ActiveConstraint::Lower(v) => self.mark_bound[v] = 1,
                ActiveConstraint::Upper(v) => self.mark_bound[v] = 2,
            }
        }
        // Each entry of `set` clears its mark, so that a repeated entry does not match twice.
        let mut same = true;
        for &a in set {
            let hit = match a {
                ActiveConstraint::Inequality(i) => {
                    i < self.mark_ineq.len() && std::mem::take(&mut self.mark_ineq[i])
                }
                ActiveConstraint::Lower(v) => {
                    v < self.n && self.mark_bound[v] == 1 && {
                        self.mark_bound[v] = 0;
                        true
                    }
                }
                ActiveConstraint::Upper(v) => {
                    v < self.n && self.mark_bound[v] == 2 && {
                        self.mark_bound[v] = 0;
                        true
                    }
                }
            };
            if !hit {
                same = false;
                break;
            }
        }
        for &a in &self.last {
            match a {
                ActiveConstraint::Inequality(i) => self.mark_ineq[i] = false,
                ActiveConstraint::Lower(v) | ActiveConstraint::Upper(v) => self.mark_bound[v] = 0,
            }
        }
        same
    }

    fn push_active(&mut self, c: Con, sigma: f64, u: f64) {
        let mut d = std::mem::take(&mut self.d);
        self.factor.add(&mut d);
        self.d = d;
        self.work.push(c);
        self.sign.push(sigma);
        self.u.push(u);
        if let Con::Eq(r) = c {
            self.eq_state[r] = EqState::Active;
        }
    }

    fn drop_active(&mut self, l: usize) {
        self.factor.drop(l);
        self.work.remove(l);
        self.sign.remove(l);
        self.u.remove(l);
    }

    /// Frees the fixed variable v (its bound leaves the working set), after unpinning the
    /// rows it is in.
    fn free_var(&mut self, v: usize) -> bool {
        if !self.pins.is_empty() && !self.unpin_rows_of(v) {
            return false;
        }
        self.free_column(v)
    }

    /// Adds the variable v, off the free set, to the factorisation.
    fn free_column(&mut self, v: usize) -> bool {
        let n = self.n;
        let eps = self.eps;
        let work = std::mem::take(&mut self.work);
        let sign = std::mem::take(&mut self.sign);
        let mut coef = std::mem::take(&mut self.coef);
        coef.clear();
        // v's coefficients in the working normals, from its columns of A and G (scattered by
        // row, and cleared after) rather than from every entry of the working rows.
        let (a, g) = (&self.scaled.a.matrix, &self.scaled.g.matrix);
        let (col_eq, col_in) = (&mut self.col_eq, &mut self.col_in);
        col_entries(a, v, |r, x| col_eq[r] = x);
        col_entries(g, v, |i, x| col_in[i] = x);
        coef.extend(work.iter().zip(&sign).map(|(&c, &sg)| match c {
            Con::Eq(r) => sg * col_eq[r],
            Con::Ineq(i) => -col_in[i],
            Con::Lower(u) if u == v => 1.0,
            Con::Upper(u) if u == v => -1.0,
            Con::Lower(_) | Con::Upper(_) => 0.0,
        }));
        col_entries(a, v, |r, _| col_eq[r] = 0.0);
        col_entries(g, v, |i, _| col_in[i] = 0.0);
        let (diag, hdiag, hd) = (self.diagonal, &self.hdiag, &self.hd);
        let ok = self.factor.free_variable(
            v,
            |u| hess_entry(diag, hdiag, hd, n, u, v),
            hess_entry(diag, hdiag, hd, n, v, v) + eps,
            |k| coef[k],
        );
        self.work = work;
        self.sign = sign;
        self.coef = coef;
        if ok {
            self.var[v] = Var::Free;
            self.ub_mult[v] = 0.0;
        }
        ok
    }
}

/// Calls f(v, nᵥ) for the entries of the normal of `c` (side σ for equalities), the rows
/// being the columns of `at` (equalities) and `gt` (kept rows of G).
#[inline]
fn normal_entries(
    at: &CscMatrix,
    gt: &CscMatrix,
    c: Con,
    sigma: f64,
    mut f: impl FnMut(usize, f64),
) {
    match c {
        Con::Eq(r) => col_entries(at, r, |v, a| f(v, sigma * a)),
        Con::Ineq(k) => col_entries(gt, k, |v, a| f(v, -a)),
        Con::Lower(v) => f(v, 1.0),
        Con::Upper(v) => f(v, -1.0),
    }
}

/// The Hessian's entry (i, j) from its diagonal or its dense copy.
#[inline]
fn hess_entry(diagonal: bool, hdiag: &[f64], hd: &[f64], n: usize, i: usize, j: usize) -> f64 {
    if diagonal {
        if i == j {
            hdiag[i]
        } else {
            0.0
        }
    } else {
        hd[j * n + i]
    }
}

fn col_entries(m: &CscMatrix, j: usize, mut f: impl FnMut(usize, f64)) {
    for p in m.col_ptr()[j]..m.col_ptr()[j + 1] {
        f(m.row_idx()[p], m.values()[p]);
    }
}

/// What ended the GI loop.
enum End {
    Optimal,
    Infeasible(Con, f64),
    Limit(Status),
    Numerical(&'static str),
    /// The last proximal step is an unbounded ray (in `state.rate`).
    Unbounded,
}

/// One solve.
fn run(
    state: &mut State,
    opts: &DualActiveSetSettings,
    common: &Settings,
    hot: Option<&[ActiveConstraint]>,
    from_last: bool,
) {
    let start = Instant::now();
    let test = StopTest::new(
        common.eps_abs.unwrap_or(opts.default_eps_abs),
        common.eps_rel.unwrap_or(opts.default_eps_rel),
        &state.qp,
    );
    let max_iter = common.max_iterations.unwrap_or(opts.default_max_iterations);
    state.out.message = None;
    state.eps = 0.0;
    state.q_eff.copy_from_slice(&state.scaled.q);
    state.center.iter_mut().for_each(|v| *v = 0.0);
    let reuse = std::mem::take(&mut state.reusable)
        && opts.reuse_factors
        && match hot {
            Some(s) => state.is_last_set(s),
            None => from_last,
        };
    // Iterations spent on the old factors before a fresh start (reported with its own).
    let mut spent = 0;
    state.reuse_steps = 0;
    if reuse {
        // Factors that needed many refinement steps have aged: the answer stands, the next
        // hot start factorises afresh.
        match reuse_last_factors(state, opts, &test) {
            Verdict::Optimal => {
                state.reusable = state.reuse_steps <= opts.refactor_after_steps;
                state.reuses += 1;
                return finish(state, Status::Solved, 0, None);
            }
            Verdict::SetChanged => {
                state.history = 0;
                match continue_on_last_factors(state, opts, common, &test, max_iter, start) {
                    Ok(iterations) => {
                        state.reusable = state.reuse_steps <= opts.refactor_after_steps;
                        state.continued += 1;
                        return finish(state, Status::Solved, iterations, None);
                    }
                    Err(iterations) => spent = iterations,
                }
            }
            Verdict::Rejected => {}
        }
    }
    state.history = 0;
    let last = std::mem::take(&mut state.last);
    let set: Option<&[ActiveConstraint]> = match hot {
        Some(s) => Some(s),
        None if from_last => Some(&last),
        None => None,
    };
    let started = start_point(state, opts, set);
    state.last = last;
    if !started {
        return finish(
            state,
            Status::NumericalError,
            0,
            Some("the Hessian is not positive definite even after regularisation"),
        );
    }
    let mut progress = Progress {
        iterations: spent,
        ..Progress::default()
    };
    let mut rounds = 0u32;
    let mut accepted = false;
    let end = loop {
        let end = proximal_loop(state, opts, common, &test, max_iter, &mut progress, start);
        if !matches!(end, End::Optimal) {
            break end;
        }
        // The refinement moves the point by rounding, which can push a constraint outside the
        // working set past the tolerance (seen on QSCSD1 at 1e-9: two free variables 2e-9 and
        // 2.4e-8 below their bounds after 897 iterations): the iteration resumes from the
        // refined point, which lets such a constraint enter, a bounded number of times.
        refine(state, opts);
        accepted = write_point(state, &test);
        if !accepted && opts.extended_refinement {
            refine_extended(state, opts.refinement_steps);
            accepted = write_point(state, &test);
        }
        if accepted
            || rounds >= MAX_POLISH_ROUNDS
            || most_violated(state, 0.5 * test.floor(), false).is_none()
        {
            break end;
        }
        rounds += 1;
        // Resume from a fresh factorisation of the final working set (the hot start's path):
        // the updated factors have drifted over the iterations.
        let last = std::mem::take(&mut state.last);
        let started = start_point(state, opts, Some(&last));
        state.last = last;
        if !started {
            break end;
        }
    };
    let iterations = progress.iterations;
    match end {
        End::Optimal if accepted => {
            state.reusable = state.eps == 0.0;
            finish(state, Status::Solved, iterations, None)
        }
        End::Optimal => finish(
            state,
            Status::NumericalError,
            iterations,
            Some("the working set is optimal but the point misses the tolerance (rounding)"),
        ),
        End::Infeasible(c, sigma) => {
            certificate(state, c, sigma);
            if certified(state) {
                finish(state, Status::PrimalInfeasible, iterations, None)
            } else {
                // A violated constraint dependent on the working set with nothing left to
                // drop, whose Farkas vector does not hold up on the original problem: rounding,
                // not infeasibility (seen at 1e-9 on Maros–Meszaros problems).
                finish(
                    state,
                    Status::NumericalError,
                    iterations,
                    Some("a violated constraint could not enter, but no certificate of infeasibility holds"),
                )
            }
        }
        End::Limit(status) => {
            write_point(state, &test);
            finish(state, status, iterations, None)
        }
        End::Unbounded => {
            let sc = &state.scaled.scaling;
            let out = &mut state.out;
            for i in 0..state.n {
                out.x[i] = sc.d[i] * state.rate[i];
            }
            let norm = out.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if norm > 0.0 {
                out.x.iter_mut().for_each(|v| *v /= norm);
            }
            out.y.iter_mut().for_each(|v| *v = 0.0);
            out.z.iter_mut().for_each(|v| *v = 0.0);
            out.z_box.iter_mut().for_each(|v| *v = 0.0);
            state.last_valid = false;
            finish(state, Status::DualInfeasible, iterations, None)
        }
        End::Numerical(why) => {
            write_point(state, &test);
            finish(state, Status::NumericalError, iterations, Some(why))
        }
    }
}

/// The starting working set: fixed variables always; then a hot set, or (cold) the bounds the
/// unconstrained minimiser violates. Factorises and brings the start to dual feasibility.
fn start_point(
    state: &mut State,
    opts: &DualActiveSetSettings,
    hot: Option<&[ActiveConstraint]>,
) -> bool {
    let n = state.n;
    state.clear_pins();
    for v in 0..n {
        if state.var[v] != Var::Fixed {
            state.var[v] = Var::Free;
        }
    }
    state.work.clear();
    state.sign.clear();
    state.u.clear();
    state
        .eq_state
        .iter_mut()
        .for_each(|e| *e = EqState::Pending);
    // The hot start's general constraints go to the end of `cands` (after the equalities,
    // but before those the last start found dependent).
    state.cands.clear();
    let guess = state.eq_dep_known;
    state.cands.extend(
        (0..state.me)
            .filter(|&r| !(guess && state.eq_dep[r]))
            .map(Con::Eq),
    );
    match hot {
        Some(set) => {
            for &a in set {
                match a {
                    ActiveConstraint::Lower(v)
                        if v < n && state.var[v] == Var::Free && state.scaled.lb[v].is_finite() =>
                    {
                        state.var[v] = Var::AtLower
                    }
                    ActiveConstraint::Upper(v)
                        if v < n && state.var[v] == Var::Free && state.scaled.ub[v].is_finite() =>
                    {
                        state.var[v] = Var::AtUpper
                    }
                    ActiveConstraint::Inequality(i)
                        if i < state.g_kept.len() && state.g_kept[i] != NONE =>
                    {
                        state.cands.push(Con::Ineq(state.g_kept[i]))
                    }
                    _ => {}
                }
            }
        }
        None if opts.eliminate_violated_bounds => {
            // The unconstrained minimiser (on the variables not fixed), then fix the bounds it
            // violates. With a diagonal Hessian it is −qᵥ/hᵥᵥ and needs no factorisation.
            if state.diagonal && (0..n).all(|v| state.hdiag[v] > 0.0) {
                for v in 0..n {
                    state.x[v] = match state.var[v] {
                        Var::Free => -state.q_eff[v] / state.hdiag[v],
                        _ => state.scaled.lb[v],
                    };
                }
            } else {
                if !state.reset_factor(opts) {
                    return false;
                }
                state.eqp();
            }
            for v in 0..n {
                if state.var[v] != Var::Free {
                    continue;
                }
                if state.x[v] < state.scaled.lb[v] {
                    state.var[v] = Var::AtLower;
                } else if state.x[v] > state.scaled.ub[v] {
                    state.var[v] = Var::AtUpper;
                }
            }
        }
        None => {}
    }
    if opts.pin_singleton_equalities {
        state.make_pins();
        if !state.pins.is_empty() {
            let pinned = &state.pin_of_row;
            state
                .cands
                .retain(|c| !matches!(*c, Con::Eq(r) if pinned[r] != NONE));
        }
    }
    if !state.reset_factor(opts) {
        return false;
    }
    // Equalities first (a hot start's general constraints after them), all at once by a
    // pivoted QR of L⁻¹N; a dependent equality stays pending for the iteration, which skips
    // it when it is consistent or frees a bound that makes it independent; a dependent hot
    // constraint is left out.
    let lead = state.cands.len();
    if guess {
        let (dep, pinned) = (&state.eq_dep, &state.pin_of_row);
        state.cands.extend(
            (0..state.me)
                .filter(|&r| dep[r] && pinned[r] == NONE)
                .map(Con::Eq),
        );
    }
    let nf = state.factor.nf();
    let k = state.cands.len();
    state.mblock.clear();
    state.mblock.resize(nf * k, 0.0);
    for c in 0..k {
        let con = state.cands[c];
        let (at, gt, pos) = (&state.at, &state.gt, &state.factor.pos);
        let col = &mut state.mblock[c * nf..(c + 1) * nf];
        normal_entries(at, gt, con, 1.0, |v, a| {
            if pos[v] != NONE {
                col[pos[v]] += a;
            }
        });
    }
    state.factor.solve_l_block(&mut state.mblock, k);
    state.kept.resize(k, 0);
    let rank = state.factor.add_block(
        &mut state.mblock,
        k,
        opts.dependence_tol,
        &mut state.kept,
        lead,
    );
    for i in 0..rank {
        let con = state.cands[state.kept[i]];
        state.work.push(con);
        state.sign.push(1.0);
        state.u.push(0.0);
        if let Con::Eq(r) = con {
            state.eq_state[r] = EqState::Active;
        }
    }
    for (d, e) in state.eq_dep.iter_mut().zip(&state.eq_state) {
        *d = *e != EqState::Active;
    }
    state.eq_dep_known = true;
    state.eqp();
    restore_dual_feasibility(state)
}

/// Drops working inequalities and frees fixed bounds with a negative multiplier, the most
/// negative first, until the point is dual feasible (recomputing the optimum on the working
/// set after each change).
fn restore_dual_feasibility(state: &mut State) -> bool {
    restore_dual_feasibility_within(state, usize::MAX)
}

/// [`restore_dual_feasibility`] with at most `max_changes` drops and frees: false when more
/// are needed (or a freed variable broke the factorisation).
fn restore_dual_feasibility_within(state: &mut State, max_changes: usize) -> bool {
    let mut changes = 0;
    loop {
        let mut worst = 0.0;
        let mut which: Option<(bool, usize)> = None;
        for (k, &c) in state.work.iter().enumerate() {
            if !matches!(c, Con::Eq(_)) && state.u[k] < worst {
                worst = state.u[k];
                which = Some((true, k));
            }
        }
        for v in 0..state.n {
            if matches!(state.var[v], Var::AtLower | Var::AtUpper) && state.ub_mult[v] < worst {
                worst = state.ub_mult[v];
                which = Some((false, v));
            }
        }
        // Multipliers at rounding level are zero.
        let scale = state
            .u
            .iter()
            .chain(&state.ub_mult)
            .fold(1.0f64, |m, v| m.max(v.abs()));
        if worst >= -1e-13 * scale {
            return true;
        }
        if changes == max_changes {
            return false;
        }
        changes += 1;
        match which {
            Some((true, k)) => state.drop_active(k),
            Some((false, v)) => {
                if !state.free_var(v) {
                    return false;
                }
            }
            None => return true,
        }
        state.eqp();
    }
}

/// Iterations counted across the proximal outer loop and the polishing rounds of one solve.
#[derive(Default)]
struct Progress {
    /// Goldfarb–Idnani iterations.
    iterations: u32,
    /// Proximal outer iterations.
    outer: u32,
}

/// The last polishing rounds after the refinement (see [`run`]).
const MAX_POLISH_ROUNDS: u32 = 2;

/// The GI loop inside the proximal outer iteration (when the Hessian was regularised, ε > 0).
fn proximal_loop(
    state: &mut State,
    opts: &DualActiveSetSettings,
    common: &Settings,
    test: &StopTest,
    max_iter: u32,
    progress: &mut Progress,
    start: Instant,
) -> End {
    loop {
        let end = gi_loop(
            state,
            common,
            test,
            max_iter,
            &mut progress.iterations,
            start,
        );
        if !matches!(end, End::Optimal) || state.eps == 0.0 {
            return end;
        }
        // Proximal outer iteration: the bias ε(x − x_k) of the regularised gradient.
        let moved = state
            .x
            .iter()
            .zip(&state.center)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        progress.outer += 1;
        // A step x − x_k along which the cost falls without bound (P d = 0, A d = 0,
        // G d ≤ 0, the bounds open, qᵀd < 0) proves dual infeasibility: each proximal
        // iteration then moves by O(1/ε) along it.
        if progress.outer > 1 && unbounded_step(state) {
            return End::Unbounded;
        }
        if state.eps * moved <= 1e-3 * test.floor()
            || progress.outer >= opts.max_proximal_iterations
        {
            return end;
        }
        state.center.copy_from_slice(&state.x);
        for i in 0..state.n {
            state.q_eff[i] = state.scaled.q[i] - state.eps * state.center[i];
        }
        state.eqp();
        if !restore_dual_feasibility(state) {
            return End::Numerical("a freed variable broke the factorisation");
        }
    }
}

/// The entering inequality of the GI iteration: the most violated row of G or bound of a free
/// variable outside the working set (violation over the normal's norm), past `primal_tol` in
/// unscaled units; with `degenerate`, the first violated one (Bland's rule).
fn most_violated(state: &mut State, primal_tol: f64, degenerate: bool) -> Option<Con> {
    let n = state.n;
    // Rows of G (values for all kept rows at once).
    state.g_val.iter_mut().for_each(|v| *v = 0.0);
    state
        .scaled
        .g
        .matrix
        .mul_add(1.0, &state.x, &mut state.g_val);
    let state = &*state;
    let mut enter = None;
    let mut best = 0.0;
    let mut consider = |c: Con, s: f64| {
        if s >= 0.0 || state.work.contains(&c) || -state.unscaled(c, s) <= primal_tol {
            return;
        }
        let key = if degenerate {
            // Bland: the first violated constraint.
            if enter.is_some() {
                return;
            }
            f64::INFINITY
        } else {
            -s / state.norm2(c).sqrt().max(1e-300)
        };
        if key > best {
            best = key;
            enter = Some(c);
        }
    };
    for k in 0..state.mg {
        consider(Con::Ineq(k), state.scaled.h[k] - state.g_val[k]);
    }
    for v in 0..n {
        if state.var[v] == Var::Free {
            consider(Con::Lower(v), state.x[v] - state.scaled.lb[v]);
            consider(Con::Upper(v), state.scaled.ub[v] - state.x[v]);
        }
    }
    enter
}

/// The Goldfarb–Idnani iteration from a dual feasible point.
fn gi_loop(
    state: &mut State,
    common: &Settings,
    test: &StopTest,
    max_iter: u32,
    iterations: &mut u32,
    start: Instant,
) -> End {
    let n = state.n;
    let primal_tol = 0.5 * test.floor();
    let mut degenerate = false;
    loop {
        if *iterations >= max_iter {
            return End::Limit(Status::MaxIterations);
        }
        if common.time_limit.is_some_and(|l| start.elapsed() >= l) {
            return End::Limit(Status::TimeLimit);
        }
        // The entering constraint: a pending equality, else the most violated inequality.
        let enter = if let Some(r) = state.eq_state.iter().position(|e| *e == EqState::Pending) {
            let s = state.slack(Con::Eq(r), 1.0);
            Some((Con::Eq(r), if s > 0.0 { -1.0 } else { 1.0 }))
        } else {
            most_violated(state, primal_tol, degenerate).map(|c| (c, 1.0))
        };
        let Some((p, sigma)) = enter else {
            // A skipped (redundant) equality was implied by the working set when it was met;
            // later changes may have broken it: it is pending again if it no longer holds.
            let mut reopened = false;
            for r in 0..state.me {
                if state.eq_state[r] == EqState::Redundant {
                    let s = state.slack(Con::Eq(r), 1.0);
                    if state.unscaled(Con::Eq(r), s).abs() > primal_tol {
                        state.eq_state[r] = EqState::Pending;
                        reopened = true;
                    }
                }
            }
            if reopened {
                continue;
            }
            return End::Optimal;
        };
        *iterations += 1;
        // Steps towards p until it is active.
        let mut up = 0.0;
        loop {
            let s = state.slack(p, sigma);
            state.jt_normal(p, sigma);
            let nf = state.factor.nf();
            let q = state.factor.q;
            let Some((dependent, dn)) = state.d_dependence() else {
                return End::Numerical("the factorisation is not finite");
            };
            if dependent && up == 0.0 {
                if let Con::Eq(r) = p {
                    // A dependent equality that holds is redundant: skipped before any step
                    // moves the multipliers on its behalf.
                    if -state.unscaled(p, s) <= primal_tol {
                        state.eq_state[r] = EqState::Redundant;
                        break;
                    }
                }
            }
            {
                let (d, z, r) = (&state.d, &mut state.z, &mut state.r);
                if dependent {
                    z[..nf].iter_mut().for_each(|v| *v = 0.0);
                } else {
                    state.factor.step_direction(d, z);
                }
                state.factor.dual_direction(d, r);
            }
            // Rates of the fixed bounds' multipliers along the step:
            // σ_v (H_vF z + Σ_j r_j n_{j,v} − n_{p,v}).
            state.rate.iter_mut().for_each(|v| *v = 0.0);
            {
                let p_m = &state.scaled.p;
                for (pp, &v) in state.factor.free.iter().enumerate() {
                    let zv = state.z[pp];
                    if zv != 0.0 {
                        for k in p_m.col_ptr()[v]..p_m.col_ptr()[v + 1] {
                            state.rate[p_m.row_idx()[k]] += p_m.values()[k] * zv;
                        }
                    }
                }
            }
            let mut rate = std::mem::take(&mut state.rate);
            for k in 0..q {
                let rk = state.r[k];
                let c = state.work[k];
                let sg = state.sign[k];
                state.for_normal(c, sg, |v, a| rate[v] += a * rk);
            }
            state.for_normal(p, sigma, |v, a| rate[v] -= a);
            // A pinned row moves as a working equality whose r keeps its variable stationary
            // (rate 0 there); its other variables' bounds see it.
            for pin in state.pins.iter_mut() {
                let ry = -rate[pin.v] / state.at.values()[pin.k];
                pin.ry = ry;
                col_entries(&state.at, pin.r, |u, a| rate[u] += a * ry);
            }
            // The ratio test: working inequalities with r_j > 0, fixed bounds whose
            // multiplier falls.
            let mut t1 = f64::INFINITY;
            let mut block: Option<(bool, usize)> = None;
            let rscale = state.r[..q]
                .iter()
                .fold(1e-300f64, |m, v| if v.abs() > m { v.abs() } else { m });
            for k in 0..q {
                if matches!(state.work[k], Con::Eq(_)) {
                    continue;
                }
                let rk = state.r[k];
                if rk > 1e-12 * rscale {
                    let t = state.u[k].max(0.0) / rk;
                    if t < t1 || (degenerate && t == t1 && block.is_none()) {
                        t1 = t;
                        block = Some((true, k));
                    }
                }
            }
            // (Plain comparisons: `f64::max`'s NaN rule costs a blend per entry here.)
            let mut bscale = 0.0f64;
            for (var, r) in state.var.iter().zip(&rate) {
                if matches!(var, Var::AtLower | Var::AtUpper) && r.abs() > bscale {
                    bscale = r.abs();
                }
            }
            for v in 0..n {
                let sv = match state.var[v] {
                    Var::AtLower => 1.0,
                    Var::AtUpper => -1.0,
                    _ => continue,
                };
                let dr = sv * rate[v];
                if dr < -1e-12 * bscale.max(1e-300) {
                    let t = state.ub_mult[v].max(0.0) / -dr;
                    if t < t1 {
                        t1 = t;
                        block = Some((false, v));
                    }
                }
            }
            let t2 = if dependent {
                f64::INFINITY
            } else {
                -s / (dn * dn)
            };
            if !t1.is_finite() && !t2.is_finite() {
                state.rate = rate;
                if let Con::Eq(r) = p {
                    if -state.unscaled(p, s) <= primal_tol {
                        state.eq_state[r] = EqState::Redundant;
                        break;
                    }
                }
                return End::Infeasible(p, sigma);
            }
            let t = t1.min(t2);
            // The step.
            for (pp, &v) in state.factor.free.iter().enumerate() {
                state.x[v] += t * state.z[pp];
            }
            for k in 0..q {
                state.u[k] -= t * state.r[k];
            }
            for pin in state.pins.iter_mut() {
                pin.y -= t * pin.ry;
            }
            up += t;
            for v in 0..n {
                match state.var[v] {
                    Var::AtLower | Var::Fixed => state.ub_mult[v] += t * rate[v],
                    Var::AtUpper => state.ub_mult[v] -= t * rate[v],
                    Var::Free | Var::Pinned => {}
                }
            }
            state.rate = rate;
            if t2 <= t1 {
                // Full step: p enters.
                state.push_active(p, sigma, up);
                degenerate = false;
                break;
            }
            degenerate = t1 == 0.0;
            match block {
                Some((true, k)) => state.drop_active(k),
                Some((false, v)) => {
                    if !state.free_var(v) {
                        return End::Numerical("freeing a bound broke the factorisation");
                    }
                }
                None => unreachable!("a finite partial step has a blocking constraint"),
            }
            *iterations += 1;
            if *iterations >= max_iter {
                return End::Limit(Status::MaxIterations);
            }
        }
    }
}

/// Whether d = x − x_k (left in `state.rate`) is a ray of unbounded descent of the scaled
/// problem, relative to ‖d‖∞.
fn unbounded_step(state: &mut State) -> bool {
    let n = state.n;
    let tol = 1e-8;
    for i in 0..n {
        state.rate[i] = state.x[i] - state.center[i];
    }
    let d = &state.rate;
    let nd = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if nd.is_nan() || nd <= 0.0 || !nd.is_finite() {
        return false;
    }
    let qd: f64 = state.scaled.q.iter().zip(d).map(|(a, b)| a * b).sum();
    if qd >= -tol * nd {
        return false;
    }
    state.zf.iter_mut().for_each(|v| *v = 0.0);
    state.scaled.p.mul_add(1.0, d, &mut state.zf);
    if state.zf.iter().any(|v| v.abs() > tol * nd) {
        return false;
    }
    let a = &state.scaled.a.matrix;
    let mut ad = vec![0.0; a.nrows()];
    a.mul_add(1.0, d, &mut ad);
    if ad.iter().any(|v| v.abs() > tol * nd) {
        return false;
    }
    let mut gd = vec![0.0; state.mg];
    state.scaled.g.matrix.mul_add(1.0, d, &mut gd);
    if gd.iter().any(|&v| v > tol * nd) {
        return false;
    }
    (0..n).all(|i| {
        (!state.scaled.lb[i].is_finite() || d[i] >= -tol * nd)
            && (!state.scaled.ub[i].is_finite() || d[i] <= tol * nd)
    })
}

/// Iterative refinement of the final working set's KKT system in the scaled space:
/// (Δx, Δu) of the EQP with gradient r_d = (∇f − N u)_F and right-hand side −r_p.
///
/// Up to [`DualActiveSetSettings::refinement_steps`] steps, ending early once a step moves
/// the point and the multipliers by no more than rounding (1e-15 of their size): a further
/// step could not improve them. The products with J are dense matrix–vector products on
/// its columns.
/// The two products with J of an EQP solve on the working set: d = Jᵀ g_F (g over all
/// variables, gathered on the free ones into `gf`) and z_F = J₁ r − J₂ d₂ (r: the q entries
/// R⁻ᵀ b̃), in one pass over J's columns ([`kernels::jt_then_j`]; into `d[..nf]` and
/// `zf[..nf]`).
fn j_products(
    factor: &Factor,
    g: &[f64],
    r: &[f64],
    d: &mut [f64],
    zf: &mut [f64],
    gf: &mut [f64],
) {
    let nf = factor.nf();
    if nf == 0 {
        return;
    }
    for (p, &v) in factor.free.iter().enumerate() {
        gf[p] = g[v];
    }
    let (j, ld) = factor.j_raw();
    kernels::jt_then_j(j, ld, nf, factor.q, gf, r, d, zf);
}

fn refine(state: &mut State, opts: &DualActiveSetSettings) {
    for _ in 0..opts.refinement_steps {
        // Converged to rounding: the step moved nothing that a further one could improve.
        if refine_step(state) <= 1e-15 {
            break;
        }
    }
    state.fixed_multipliers();
}

/// Refinement with its residuals summed in double-double (mixed-precision iterative
/// refinement: the correction from the f64 factors, the residual exact to about 2⁻¹⁰⁴ of its
/// terms), then the fixed bounds' multipliers from the same exact residual. For a point
/// the f64 refinement left short of the stopping test by rounding alone: on the thesis form
/// late in ch3-4 the objective is 2.7e8 and the gap's terms sum to 1.3e9, so a gap of 1e-6
/// (the mid profile's absolute test) is 8e-16 of them — at f64's floor for a residual that
/// cancels them, not for the point, which extended residuals bring to within an ulp or two.
/// At most `steps` steps, fewer when a correction is below 1e-16 or stops contracting (held
/// factors of older data contract by the data's change, fresh ones at once).
fn refine_extended(state: &mut State, steps: u32) {
    let mut last = f64::INFINITY;
    for _ in 0..steps {
        let c = refine_step_from(state, true);
        if c.is_nan() || c <= 1e-16 || c > 0.5 * last {
            break;
        }
        last = c;
    }
    state.fixed_multipliers_from(true);
}

/// One step of iterative refinement on the working set's KKT system with the factors held
/// (the residual from the current data, the correction from the factors); returns the
/// largest change of a free variable or a multiplier relative to the largest of each (at
/// least 1).
fn refine_step(state: &mut State) -> f64 {
    refine_step_from(state, false)
}

/// [`refine_step`] with its residuals in f64 or (`extended`) in double-double (see
/// [`refine_extended`]).
fn refine_step_from(state: &mut State, extended: bool) -> f64 {
    let nf = state.factor.nf();
    let q = state.factor.q;
    state.stationarity(extended);
    let g = std::mem::take(&mut state.grad);
    // −r_p into r (then R⁻ᵀ in place); in f64 the rows' values by two sparse products.
    if extended {
        for k in 0..q {
            state.r[k] = -state.slack_extended(state.work[k], state.sign[k]);
        }
    } else {
        state.e_val.iter_mut().for_each(|v| *v = 0.0);
        state.g_val.iter_mut().for_each(|v| *v = 0.0);
        state
            .scaled
            .a
            .matrix
            .mul_add(1.0, &state.x, &mut state.e_val);
        state
            .scaled
            .g
            .matrix
            .mul_add(1.0, &state.x, &mut state.g_val);
        for k in 0..q {
            let sg = state.sign[k];
            let slack = match state.work[k] {
                Con::Eq(r) => sg * (state.e_val[r] - state.scaled.b[r]),
                Con::Ineq(i) => state.scaled.h[i] - state.g_val[i],
                Con::Lower(v) => state.x[v] - state.scaled.lb[v],
                Con::Upper(v) => state.scaled.ub[v] - state.x[v],
            };
            state.r[k] = -slack;
        }
    }
    state.factor.solve_rt(&mut state.r);
    // d = Jᵀ g_F, then zf = J₁ r − J₂ d₂.
    j_products(
        &state.factor,
        &g,
        &state.r,
        &mut state.d,
        &mut state.zf,
        &mut state.gf,
    );
    for (p, &v) in state.factor.free.iter().enumerate() {
        state.x[v] += state.zf[p];
    }
    for i in 0..q {
        state.d[i] += state.r[i];
    }
    state.z[..q].copy_from_slice(&state.d[..q]);
    state.factor.solve_r(&mut state.z);
    for i in 0..q {
        state.u[i] += state.z[i];
    }
    state.grad = g;
    let xmag = state
        .factor
        .free
        .iter()
        .fold(1.0f64, |m, &v| m.max(state.x[v].abs()));
    let umag = state.u.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let dx = state.zf[..nf].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let du = state.z[..q].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (dx / xmag).max(du / umag)
}

/// What the refinement against the last factors found (see [`reuse_last_factors`]).
#[derive(Debug, PartialEq)]
enum Verdict {
    /// The point is the method's answer on the new data (written, the test met).
    Optimal,
    /// The point is the optimum on the working set, but the set is no longer optimal: a
    /// multiplier is negative, a skipped dependent equality broken, or a constraint outside
    /// the set violated.
    SetChanged,
    /// The refinement did not converge, or the point misses the stopping test.
    Rejected,
}

/// The last solve's working set and factors on the new data (see
/// [`DualActiveSetSettings::reuse_factors`]): the fixed variables at their new bounds, the
/// free ones and the multipliers refined from the last point against the old factors, then
/// judged. Whatever the verdict, a fresh start recomputes everything this touched.
fn reuse_last_factors(state: &mut State, opts: &DualActiveSetSettings, test: &StopTest) -> Verdict {
    if state.work.len() != state.factor.q || state.u.len() != state.factor.q {
        return Verdict::Rejected;
    }
    for v in 0..state.n {
        match state.var[v] {
            Var::AtLower | Var::Fixed => state.x[v] = state.scaled.lb[v],
            Var::AtUpper => state.x[v] = state.scaled.ub[v],
            Var::Free | Var::Pinned => {}
        }
    }
    if !state.pin_values() {
        return Verdict::Rejected;
    }
    extrapolate(state, opts.reuse_extrapolation);
    if !refine_on_held_factors(state, opts) {
        return Verdict::Rejected;
    }
    judge_refined(state, opts, test)
}

/// The start of a reuse: the last point, or its extrapolation from the points of the solves
/// before it that were answered on the same working set and factors too — linear
/// (2x_k − x_{k−1}) after one, quadratic (3x_k − 3x_{k−1} + x_{k−2}) after two, cubic after
/// three, up to `order`; the multipliers alike. The last points are kept for the next reuse.
/// The refinement then corrects the path's higher difference instead of its first (see
/// [`DualActiveSetSettings::reuse_extrapolation`]).
fn extrapolate(state: &mut State, order: usize) {
    let order = order.min(MAX_EXTRAPOLATION);
    let known = state.history.min(order);
    state.history = (known + 1).min(order);
    if order == 0 {
        return;
    }
    let n = state.n;
    let q = state.factor.q;
    // Newton's backward differences: x_{k+1} ≈ Σ_{i=0}^{known} (−1)^i C(known + 1, i + 1) x_{k−i}.
    let coef: &[f64] = match known {
        0 => &[1.0],
        1 => &[2.0, -1.0],
        2 => &[3.0, -3.0, 1.0],
        _ => &[4.0, -6.0, 4.0, -1.0],
    };
    let past = &mut state.past;
    let mut next = |now: f64, slot: usize| -> f64 {
        let mut value = coef[0] * now;
        for (i, c) in coef.iter().enumerate().skip(1) {
            value += c * past[(i - 1) * 2 * n + slot];
        }
        for i in (1..order).rev() {
            past[i * 2 * n + slot] = past[(i - 1) * 2 * n + slot];
        }
        past[slot] = now;
        value
    };
    for (p, &v) in state.factor.free.iter().enumerate() {
        state.x[v] = next(state.x[v], p);
    }
    for (k, u) in state.u[..q].iter_mut().enumerate() {
        *u = next(*u, n + k);
    }
}

/// Highest order of [`extrapolate`].
const MAX_EXTRAPOLATION: usize = 3;

/// When the last working set is no longer optimal on the new data: the Goldfarb–Idnani
/// iteration continued from the point [`reuse_last_factors`] reached, with the old factors
/// (updated by each change of the working set as usual). Their directions are those of the
/// old data, so the iteration's end is refined against the new data and judged as the reuse
/// is; Ok(iterations) when that is the method's answer, otherwise Err(the iterations spent)
/// (the caller then factorises afresh).
fn continue_on_last_factors(
    state: &mut State,
    opts: &DualActiveSetSettings,
    common: &Settings,
    test: &StopTest,
    max_iter: u32,
    start: Instant,
) -> Result<u32, u32> {
    if !restore_dual_feasibility_within(state, opts.max_continue_drops)
        || !refine_on_held_factors(state, opts)
    {
        return Err(0);
    }
    let mut iterations = 0;
    let limit = max_iter.min(opts.max_continue_iterations);
    let end = gi_loop(state, common, test, limit, &mut iterations, start);
    if !matches!(end, End::Optimal) || !refine_on_held_factors(state, opts) {
        return Err(iterations);
    }
    match judge_refined(state, opts, test) {
        Verdict::Optimal => Ok(iterations),
        _ => Err(iterations),
    }
}

/// Iterative refinement of the working set's optimum with factors that may belong to older
/// data. Such factors invert the old KKT matrix: each correction contracts by about the
/// data's relative change. Converged when a correction is below REUSE_TOL, or when the
/// corrections stop contracting below REUSE_FLOOR (the refinement's floor with inexact
/// factors); the stopping test has the last word ([`judge`]). Ends with the fixed bounds'
/// multipliers.
fn refine_on_held_factors(state: &mut State, opts: &DualActiveSetSettings) -> bool {
    let mut last = f64::INFINITY;
    let mut converged = false;
    for step in 1..=opts.max_reuse_steps {
        let c = refine_step(state);
        state.held_steps += 1;
        state.reuse_steps = state.reuse_steps.max(step);
        if c.is_nan() {
            return false;
        }
        if c <= REUSE_TOL {
            converged = true;
            break;
        }
        if c > 0.5 * last {
            converged = last <= REUSE_FLOOR;
            break;
        }
        last = c;
    }
    state.fixed_multipliers();
    converged
}

/// [`judge`], and when only the stopping test refused the point, again after a refinement
/// with extended residuals on the held factors (see [`refine_extended`]).
fn judge_refined(state: &mut State, opts: &DualActiveSetSettings, test: &StopTest) -> Verdict {
    match judge(state, test) {
        Verdict::Rejected if opts.extended_refinement => {
            refine_extended(state, opts.max_reuse_steps);
            judge(state, test)
        }
        v => v,
    }
}

/// Whether the point, the optimum on the working set, is the method's answer: every working
/// inequality's and fixed bound's multiplier non-negative (judged as a hot start's are, in
/// [`restore_dual_feasibility`]), the dependent equalities skipped still holding, nothing
/// outside the working set violated, and the stopping test met (the point then written).
fn judge(state: &mut State, test: &StopTest) -> Verdict {
    let n = state.n;
    let scale = state
        .u
        .iter()
        .chain(&state.ub_mult)
        .fold(1.0f64, |m, v| m.max(v.abs()));
    let floor = -1e-13 * scale;
    let negative_working = state
        .work
        .iter()
        .zip(&state.u)
        .any(|(c, &u)| !matches!(c, Con::Eq(_)) && (u.is_nan() || u < floor));
    let negative_bound = (0..n).any(|v| {
        matches!(state.var[v], Var::AtLower | Var::AtUpper)
            && (state.ub_mult[v].is_nan() || state.ub_mult[v] < floor)
    });
    if negative_working || negative_bound {
        return Verdict::SetChanged;
    }
    let primal_tol = 0.5 * test.floor();
    for r in 0..state.me {
        match state.eq_state[r] {
            EqState::Active => {}
            EqState::Pending => return Verdict::SetChanged,
            EqState::Redundant => {
                let s = state.slack(Con::Eq(r), 1.0);
                let e = state.unscaled(Con::Eq(r), s).abs();
                if e.is_nan() || e > primal_tol {
                    return Verdict::SetChanged;
                }
            }
        }
    }
    if most_violated(state, primal_tol, false).is_some() {
        return Verdict::SetChanged;
    }
    if write_point(state, test) {
        Verdict::Optimal
    } else {
        Verdict::Rejected
    }
}

/// The relative correction at which refinement against old factors has converged, and the
/// one below which it counts as converged once its corrections stop contracting (see
/// [`reuse_last_factors`]). A fresh factorisation's refinement goes to 1e-15 (see
/// [`refine`]); a correction of 1e-13 of the largest entry is far inside every profile.
const REUSE_TOL: f64 = 1e-13;
const REUSE_FLOOR: f64 = 1e-12;

/// Writes the unscaled point and multipliers into `out`, remembers the working set, and
/// returns whether the suite's stopping test accepts them.
fn write_point(state: &mut State, test: &StopTest) -> bool {
    let sc = &state.scaled.scaling;
    let ic = 1.0 / sc.c;
    let out = &mut state.out;
    for i in 0..state.n {
        out.x[i] = sc.d[i] * state.x[i];
    }
    out.y.iter_mut().for_each(|v| *v = 0.0);
    out.z.iter_mut().for_each(|v| *v = 0.0);
    out.z_box.iter_mut().for_each(|v| *v = 0.0);
    state.last.clear();
    for (k, &c) in state.work.iter().enumerate() {
        let u = state.u[k];
        match c {
            Con::Eq(r) => out.y[r] = -state.sign[k] * u * sc.e[r] * ic,
            Con::Ineq(kk) => {
                let row = state.layout.g_rows[kk];
                out.z[row] = u * sc.f[kk] * ic;
                state.last.push(ActiveConstraint::Inequality(row));
            }
            Con::Lower(v) => {
                out.z_box[v] = -u * ic / sc.d[v];
                state.last.push(ActiveConstraint::Lower(v));
            }
            Con::Upper(v) => {
                out.z_box[v] = u * ic / sc.d[v];
                state.last.push(ActiveConstraint::Upper(v));
            }
        }
    }
    for v in 0..state.n {
        let u = state.ub_mult[v];
        match state.var[v] {
            Var::AtLower => {
                out.z_box[v] = -u * ic / sc.d[v];
                state.last.push(ActiveConstraint::Lower(v));
            }
            Var::AtUpper => {
                out.z_box[v] = u * ic / sc.d[v];
                state.last.push(ActiveConstraint::Upper(v));
            }
            Var::Fixed => out.z_box[v] = -u * ic / sc.d[v],
            Var::Free | Var::Pinned => {}
        }
    }
    for pin in &state.pins {
        out.y[pin.r] = -pin.y * sc.e[pin.r] * ic;
    }
    state.last_valid = true;
    let m = state
        .metrics
        .evaluate(&state.qp, &out.x, &out.y, &out.z, &out.z_box);
    test.accept(&m, &state.metrics, &state.qp, &out.y, &out.z)
}

/// A Farkas certificate: the dual ray (the working set's multipliers move by −r, the violated
/// constraint's by +1, the fixed bounds' by their rates), normalised.
fn certificate(state: &mut State, p: Con, sigma: f64) {
    let q = state.factor.q;
    for k in 0..q {
        state.u[k] = -state.r[k];
    }
    for pin in state.pins.iter_mut() {
        pin.y = -pin.ry;
    }
    let rate = std::mem::take(&mut state.rate);
    for v in 0..state.n {
        state.ub_mult[v] = match state.var[v] {
            Var::AtLower | Var::Fixed => rate[v],
            Var::AtUpper => -rate[v],
            Var::Free | Var::Pinned => 0.0,
        };
    }
    state.rate = rate;
    // The violated constraint joins with multiplier 1 (its row is not in the factorisation).
    state.work.push(p);
    state.sign.push(sigma);
    state.u.push(1.0);
    let test = StopTest::new(1.0, 0.0, &state.qp);
    write_point(state, &test);
    state.work.pop();
    state.sign.pop();
    state.u.pop();
    state.last_valid = false;
    let out = &mut state.out;
    let norm = out
        .y
        .iter()
        .chain(&out.z)
        .chain(&out.z_box)
        .fold(0.0f64, |m, v| m.max(v.abs()));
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

/// Whether the (normalised) multipliers in `state.out` certify primal infeasibility on the
/// original problem: Aᵀy + Gᵀz + z_box ≈ 0 with bᵀy + hᵀz + lbᵀz_box⁻ + ubᵀz_box⁺ < 0, both
/// at 1e-6 (the certificate's largest entry is 1).
fn certified(state: &State) -> bool {
    let qp = &state.qp;
    let out = &state.out;
    let n = qp.n();
    let mut r = out.z_box.clone();
    qp.a().tmul_add(1.0, &out.y, &mut r);
    qp.g().tmul_add(1.0, &out.z, &mut r);
    let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut v: f64 = qp.b().iter().zip(&out.y).map(|(b, y)| b * y).sum();
    for (&h, &z) in qp.h().iter().zip(&out.z) {
        if z != 0.0 {
            if !h.is_finite() {
                return false;
            }
            v += h * z;
        }
    }
    for i in 0..n {
        let zb = out.z_box[i];
        if zb < 0.0 {
            if !qp.lb()[i].is_finite() {
                return false;
            }
            v += qp.lb()[i] * zb;
        } else if zb > 0.0 {
            if !qp.ub()[i].is_finite() {
                return false;
            }
            v += qp.ub()[i] * zb;
        }
    }
    let negative_z = out.z.iter().any(|&z| z < -1e-12);
    res <= 1e-6 && v < -1e-6 && !negative_z
}

fn finish(state: &mut State, status: Status, iterations: u32, message: Option<&str>) {
    state.out.status = Some(status);
    state.out.iterations = iterations;
    state.out.factorizations = 0;
    state.out.message = message.map(str::to_string);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{RandomQpSpec, Rng};
    use crate::ToleranceProfile;

    /// A strictly convex random QP every number of which drifts smoothly along `steps`
    /// steps, as a controller's QP does from tick to tick: P (a common scale and its
    /// diagonal), A and G by about 0.1 % per step, q and h enough to change the working set
    /// now and then.
    fn drifting(n: usize, steps: usize, seed: u64) -> Vec<Qp> {
        let mut rng = Rng::new(seed);
        let spec = RandomQpSpec {
            n_dependent: 0,
            ..RandomQpSpec::strictly_convex(n)
        };
        let (base, _) = spec.generate(&mut rng);
        let mut phase = |len: usize| -> Vec<f64> {
            (0..len)
                .map(|_| rng.range(0.0, std::f64::consts::TAU))
                .collect()
        };
        let (pp, ap, gp) = (
            phase(base.p().values().len()),
            phase(base.a().values().len()),
            phase(base.g().values().len()),
        );
        let (qph, hph) = (phase(base.n()), phase(base.n_ineq()));
        let wave = |v: &[f64], ph: &[f64], t: f64, a: f64| -> Vec<f64> {
            v.iter()
                .zip(ph)
                .map(|(v, p)| v * (1.0 + a * (t + p).sin()))
                .collect()
        };
        (0..steps)
            .map(|k| {
                let t = k as f64 * 0.05;
                let mut qp = base.clone();
                // P: scaled as a whole, its diagonal raised (it stays positive definite).
                let p = base.p();
                let mut pv: Vec<f64> = p
                    .values()
                    .iter()
                    .map(|v| v * (1.0 + 0.02 * t.sin()))
                    .collect();
                for j in 0..base.n() {
                    for i in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                        if p.row_idx()[i] == j {
                            pv[i] += 0.005 * (1.0 + (t + pp[i]).sin());
                        }
                    }
                }
                qp.set_p_values(&pv).unwrap();
                qp.set_a_values(&wave(base.a().values(), &ap, t, 0.02))
                    .unwrap();
                qp.set_g_values(&wave(base.g().values(), &gp, t, 0.02))
                    .unwrap();
                let q: Vec<f64> = base
                    .q()
                    .iter()
                    .zip(&qph)
                    .map(|(v, p)| v + 0.3 * (t + p).sin())
                    .collect();
                qp.set_q(&q).unwrap();
                let h: Vec<f64> = base
                    .h()
                    .iter()
                    .zip(&hph)
                    .map(|(v, p)| v + 0.05 * (1.0 + (0.7 * t + p).sin()))
                    .collect();
                qp.set_h(&h).unwrap();
                qp
            })
            .collect()
    }

    /// The sequence solved by one solver hot-started from each step's solution; the outputs
    /// and how many solves reused the last factors.
    fn replay(seq: &[Qp], reuse: bool) -> (Vec<SolverOutput>, u64, u64) {
        replay_with(
            seq,
            DualActiveSetSettings {
                reuse_factors: reuse,
                ..DualActiveSetSettings::default()
            },
        )
    }

    fn replay_with(seq: &[Qp], opts: DualActiveSetSettings) -> (Vec<SolverOutput>, u64, u64) {
        let (outs, solver) = replay_solver(seq, opts);
        (outs, solver.reused_solves(), solver.continued_solves())
    }

    /// The sequence solved in order, each step warm-started from the last; the points and the
    /// solver as it ends.
    fn replay_solver(
        seq: &[Qp],
        opts: DualActiveSetSettings,
    ) -> (Vec<SolverOutput>, DualActiveSetSolver) {
        let mut solver = DualActiveSetSolver::new(opts);
        let settings = Settings::for_profile(ToleranceProfile::High);
        let mut out = SolverOutput::default();
        let mut outs = Vec::with_capacity(seq.len());
        for (k, qp) in seq.iter().enumerate() {
            if k == 0 {
                solver.setup(qp, &settings).unwrap();
            } else {
                solver.update(qp).unwrap();
                let last: &SolverOutput = &outs[k - 1];
                assert!(solver.warm_start(&WarmStart {
                    x: Some(last.x.clone()),
                    y: Some(last.y.clone()),
                    z: Some(last.z.clone()),
                    z_box: Some(last.z_box.clone()),
                }));
            }
            solver.solve(&mut out);
            outs.push(out.clone());
        }
        (outs, solver)
    }

    #[test]
    fn reusing_the_last_factors_gives_the_points_of_a_fresh_factorisation() {
        let mut total_continued = 0;
        for seed in 0..4 {
            let seq = drifting(30, 150, seed);
            let (on, reused, continued) = replay(&seq, true);
            let (off, none, none_continued) = replay(&seq, false);
            assert_eq!((none, none_continued), (0, 0));
            total_continued += continued;
            // Taken on most steps (126–144 of the 149 hot ones for these seeds), and refused
            // where the working set changes (a multiplier turns negative, or a constraint
            // outside the set is violated: the fresh start then drops or adds it).
            let changed = on.iter().filter(|o| o.iterations > 0).count() as u64;
            assert!(reused >= 100, "seed {seed}: {reused} of 149 reused");
            assert!(changed > 0, "seed {seed}: the working set never changed");
            assert!(
                reused + changed <= 149,
                "seed {seed}: a reused solve iterated"
            );
            for (k, (a, b)) in on.iter().zip(&off).enumerate() {
                assert_eq!(a.status, Some(Status::Solved), "seed {seed} step {k}");
                assert_eq!(b.status, Some(Status::Solved), "seed {seed} step {k}");
                let scale = 1.0 + b.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let dx =
                    a.x.iter()
                        .zip(&b.x)
                        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(dx <= 1e-9 * scale, "seed {seed} step {k}: x moved {dx:e}");
                let zscale = 1.0 + b.z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let dz =
                    a.z.iter()
                        .zip(&b.z)
                        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(dz <= 1e-7 * zscale, "seed {seed} step {k}: z moved {dz:e}");
            }
        }
        // Some of the changed working sets were found on the old factors.
        assert!(total_continued > 0);
    }

    /// Factors that needed more than `refactor_after_steps` refinement steps are replaced by
    /// a fresh factorisation at the next hot start: with a limit of 1 most reuses are
    /// followed by one, so fewer solves reuse. With `max_continue_drops` 0 a changed set that
    /// needs a drop is factorised afresh instead of continued. Every point is still the fresh
    /// one.
    #[test]
    fn aged_factors_and_large_changes_go_fresh_and_the_points_stay_the_same() {
        let seq = drifting(30, 150, 1);
        let (fresh, _, _) = replay(&seq, false);
        let (default, reused, continued) = replay(&seq, true);
        // Continuations that would drop a constraint are left to a fresh factorisation.
        let (strict, _, strict_continued) = replay_with(
            &seq,
            DualActiveSetSettings {
                max_continue_drops: 0,
                ..DualActiveSetSettings::default()
            },
        );
        assert!(
            strict_continued < continued,
            "{strict_continued} continuations without drops against {continued}"
        );
        let (eager, eager_reused, _) = replay_with(
            &seq,
            DualActiveSetSettings {
                refactor_after_steps: 1,
                ..DualActiveSetSettings::default()
            },
        );
        assert!(
            eager_reused < reused,
            "{eager_reused} reuses with refreshed factors against {reused}"
        );
        for (k, (((a, b), d), c)) in eager
            .iter()
            .zip(&default)
            .zip(&strict)
            .zip(&fresh)
            .enumerate()
        {
            assert_eq!(a.status, Some(Status::Solved), "step {k}");
            assert_eq!(d.status, Some(Status::Solved), "step {k}");
            let scale = 1.0 + c.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for o in [a, b, d] {
                let dx =
                    o.x.iter()
                        .zip(&c.x)
                        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(dx <= 1e-9 * scale, "step {k}: x moved {dx:e}");
            }
        }
    }

    /// The reuse's start extrapolated from the last points (linear, quadratic, cubic): on a
    /// smoothly drifting sequence each order takes fewer refinement steps on held factors
    /// than the one below, and every point is still the fresh factorisation's.
    #[test]
    fn extrapolated_reuse_starts_take_fewer_steps_to_the_same_points() {
        let seq = drifting(30, 150, 2);
        let (fresh, _, _) = replay(&seq, false);
        let mut steps = Vec::new();
        for order in 0..=3 {
            let (outs, solver) = replay_solver(
                &seq,
                DualActiveSetSettings {
                    reuse_extrapolation: order,
                    ..DualActiveSetSettings::default()
                },
            );
            assert!(solver.reused_solves() >= 100, "order {order}");
            steps.push((solver.held_refinement_steps(), solver.reused_solves()));
            for (k, (o, c)) in outs.iter().zip(&fresh).enumerate() {
                assert_eq!(o.status, Some(Status::Solved), "order {order}, step {k}");
                let scale = 1.0 + c.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let dx =
                    o.x.iter()
                        .zip(&c.x)
                        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(
                    dx <= 1e-9 * scale,
                    "order {order}, step {k}: x moved {dx:e}"
                );
            }
        }
        // Steps per reuse, each order against the one below.
        let per = |(s, r): (u64, u64)| s as f64 / r as f64;
        for order in 1..=3 {
            assert!(
                per(steps[order]) < per(steps[order - 1]),
                "steps (held, reuses) by order: {steps:?}"
            );
        }
        assert!(DualActiveSetSettings {
            reuse_extrapolation: 4,
            ..DualActiveSetSettings::default()
        }
        .validate()
        .is_err());
    }

    /// An elastic QP of the thesis form's kind: x (12 variables without bounds) and, per
    /// equality row, slacks u, v ≥ 0 with A x + u − v = b penalised by γ; 6 rows ask x_j = b_j
    /// alone (pinned once the slacks are at their bound), 9 more couple the x — 15 rows on
    /// 12 variables, so some slacks must move, and with them some pinned rows are unpinned —
    /// and 4 rows of G x ≤ h hold.
    fn elastic(seed: u64, drift: f64) -> Qp {
        let mut rng = Rng::new(seed);
        let (nx, single, coupled, mg) = (12, 6, 9, 4);
        let me = single + coupled;
        let n = nx + 2 * me;
        let mut a = vec![0.0; me * n];
        let mut b = vec![0.0; me];
        for r in 0..me {
            if r < single {
                a[r * n + r] = 1.0 + 0.1 * drift;
            } else {
                for j in 0..nx {
                    if rng.range(0.0, 1.0) < 0.5 {
                        a[r * n + j] = rng.range(-1.0, 1.0) * (1.0 + 0.05 * drift);
                    }
                }
            }
            a[r * n + nx + r] = 1.0;
            a[r * n + nx + me + r] = -1.0;
            b[r] = rng.range(-2.0, 2.0) + 0.3 * drift;
        }
        let mut g = vec![0.0; mg * n];
        for i in 0..mg {
            for j in 0..nx {
                g[i * n + j] = rng.range(-1.0, 1.0);
            }
        }
        let h: Vec<f64> = (0..mg).map(|_| rng.range(0.5, 1.5)).collect();
        let mut p = vec![0.0; n * n];
        let mut q = vec![0.0; n];
        for j in 0..n {
            p[j * n + j] = if j < nx { 1.0 } else { 1e-6 };
            q[j] = if j < nx { rng.range(-1.0, 1.0) } else { 1e3 };
        }
        let lb: Vec<f64> = (0..n)
            .map(|j| if j < nx { f64::NEG_INFINITY } else { 0.0 })
            .collect();
        Qp::builder(CscMatrix::from_dense(n, n, &p).unwrap(), q)
            .equalities(CscMatrix::from_dense(me, n, &a).unwrap(), b)
            .inequalities(CscMatrix::from_dense(mg, n, &g).unwrap(), h)
            .bounds(lb, vec![f64::INFINITY; n])
            .build()
            .unwrap()
    }

    #[test]
    fn pinned_singleton_rows_give_the_points_of_the_full_factorisation() {
        let settings = Settings::for_profile(ToleranceProfile::High);
        let solve = |opts: DualActiveSetSettings, seq: &[Qp]| {
            let mut solver = DualActiveSetSolver::new(opts);
            let mut outs = Vec::new();
            for (k, qp) in seq.iter().enumerate() {
                if k == 0 {
                    solver.setup(qp, &settings).unwrap();
                } else {
                    solver.update(qp).unwrap();
                }
                let mut out = SolverOutput::default();
                solver.solve(&mut out);
                outs.push(out);
            }
            (outs, solver.pin_counts())
        };
        let (mut pinned, mut unpinned) = (0, 0);
        for seed in 0..12 {
            // Cold, then a drifting sequence hot from tick to tick (with the reuse of factors).
            let seq: Vec<Qp> = (0..20).map(|k| elastic(seed, k as f64 * 0.05)).collect();
            let off = DualActiveSetSettings {
                pin_singleton_equalities: false,
                ..DualActiveSetSettings::default()
            };
            let (with, counts) = solve(DualActiveSetSettings::default(), &seq);
            let (without, none) = solve(off, &seq);
            assert_eq!(none, (0, 0));
            pinned += counts.0;
            unpinned += counts.1;
            for (k, (a, b)) in with.iter().zip(&without).enumerate() {
                assert_eq!(
                    a.status,
                    Some(Status::Solved),
                    "seed {seed} tick {k}: {:?}",
                    a.message
                );
                assert_eq!(b.status, Some(Status::Solved), "seed {seed} tick {k}");
                let scale = b.x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (i, (p, q)) in a.x.iter().zip(&b.x).enumerate() {
                    assert!(
                        (p - q).abs() <= 1e-7 * scale,
                        "seed {seed} tick {k} x[{i}]: {p} pinned, {q} not"
                    );
                }
                let yscale = b.y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (r, (p, q)) in a.y.iter().zip(&b.y).enumerate() {
                    assert!(
                        (p - q).abs() <= 1e-6 * yscale,
                        "seed {seed} tick {k} y[{r}]: {p} pinned, {q} not"
                    );
                }
            }
        }
        // Both paths taken: rows pinned at the starts, and unpinned when a slack of theirs
        // leaves its bound.
        assert!(
            pinned >= 50 && unpinned >= 5,
            "pinned {pinned}, unpinned {unpinned}"
        );
    }
}
