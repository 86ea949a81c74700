//! `active-set`: a primal active-set method for convex QPs (thesis 2.1.1 and Fig. 2.1;
//! Nocedal & Wright 2006, ch. 16).
//!
//! - **Scaling**: Ruiz equilibration ([`Scaling`]), judged on the unscaled problem.
//! - **Semidefinite P**: a proximal term ε/2‖x − x_k‖² makes every subproblem strictly convex;
//!   outer proximal iterations (x_k ← x_{k+1}, the working set kept) remove its bias (Maes 2011;
//!   qpOASES's regularisation steps), each usually one equality-constrained step.
//! - **KKT solves**: the factors J = L⁻ᵀQ and R of Goldfarb & Idnani, updated by Givens
//!   rotations on every change of the working set ([`kkt`]), or rebuilt for comparison.
//! - **Dependent rows**: a row whose normal lies in the span of the working set (Hessian
//!   metric) never enters it: redundant equalities are skipped, and a blocking constraint is
//!   independent by construction.
//! - **Degeneracy**: Bland's least-index rule while steps have zero length ([`working_set`]).
//! - **Phase 1** ([`phase1`]): the largest violation is minimised from the start point, which
//!   yields a feasible point near it or a Farkas certificate of infeasibility
//!   ([`certificates`]).
//! - **Phase 2** ([`phase2`]): the objective minimised over the feasible set with outer
//!   proximal iterations, or a ray of unboundedness ([`certificates`]).
//! - **Warm start**: a point and a working set (given, or read from the multipliers of a
//!   previous solution); the point is projected on the working set and the phases continue.
//! - **Stopping**: on the suite's metrics ([`MetricsWork::evaluate`]) of the unscaled point.
//! - **Size**: dense, as the dual method; problems of more than
//!   [`MAX_DENSE_VARIABLES`](crate::MAX_DENSE_VARIABLES) variables are refused at setup. Before
//!   the limit the setup of the whole Maros–Meszaros set's largest problems ran past the 10 s
//!   time limit (LISWET1: 10 s in setup; AUG2D: more than 120 s and 6.5 GB) or died allocating
//!   (BOYD1: 70 GB), and `./run full` stopped and restarted its shard for each such cell.

// Index loops over several parallel arrays read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod certificates;
mod data;
mod kkt;
mod phase1;
mod phase2;
mod settings;
mod working_set;

pub use settings::{ActiveSetSettings, AntiCycling, KktUpdate};

use std::time::Instant;

use crate::metrics::StopTest;
use crate::qp::norm_inf;
use crate::solver::check_dense_size;
use crate::{MetricsWork, Qp, Settings, Solver, SolverError, SolverOutput, Status, WarmStart};

use data::{AsData, DataError, Kind};
use kkt::Factor;
use phase1::{phase_one, PhaseOne};
use phase2::phase_two;
use working_set::{Budget, Work};

/// A constraint of the original problem that can be in a working set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ActiveConstraint {
    /// Row `i` of `G x ≤ h` active.
    Inequality(usize),
    /// The lower bound of variable `i` active.
    Lower(usize),
    /// The upper bound of variable `i` active.
    Upper(usize),
}

/// The primal active-set solver.
pub struct ActiveSetSolver {
    settings: ActiveSetSettings,
    common: Settings,
    state: Option<State>,
    warm: Option<(Vec<f64>, Vec<ActiveConstraint>)>,
}

struct State {
    qp: Qp,
    data: AsData,
    factor: Factor,
    work: Work,
    phase1: PhaseOne,
    /// Phase-2 row of each constraint: rows of G (original index), lower and upper bounds.
    row_of_ineq: Vec<usize>,
    row_of_lower: Vec<usize>,
    row_of_upper: Vec<usize>,
    metrics: MetricsWork,
    out: SolverOutput,
    /// Working set at the end of the last solve.
    last_set: Vec<ActiveConstraint>,
    /// `factor` and `work.w` hold the phase-2 factorisation of the last solve's working set.
    factor_valid: bool,
    /// Scratch of length n.
    tmp: Vec<f64>,
    dlambda: Vec<f64>,
}

impl Default for ActiveSetSolver {
    fn default() -> Self {
        Self::new(ActiveSetSettings::default())
    }
}

impl ActiveSetSolver {
    /// A solver with the given options.
    pub fn new(settings: ActiveSetSettings) -> Self {
        Self {
            settings,
            common: Settings::default(),
            state: None,
            warm: None,
        }
    }

    /// The options.
    pub fn settings(&self) -> &ActiveSetSettings {
        &self.settings
    }

    /// The working set at the end of the last solve (active inequalities and bounds; the
    /// equalities are always in it).
    pub fn working_set(&self) -> &[ActiveConstraint] {
        self.state.as_ref().map_or(&[], |s| &s.last_set)
    }

    /// Starts the next solve from the point `x` with the working set `set` (after setup).
    /// Returns false when the sizes do not fit the problem set up.
    pub fn warm_start_from(&mut self, x: &[f64], set: &[ActiveConstraint]) -> bool {
        let Some(state) = self.state.as_ref() else {
            return false;
        };
        if x.len() != state.qp.n() {
            return false;
        }
        self.warm = Some((x.to_vec(), set.to_vec()));
        true
    }
}

fn lookups(data: &AsData) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let mut ineq = vec![usize::MAX; data.mg_orig];
    let mut lower = vec![usize::MAX; data.n];
    let mut upper = vec![usize::MAX; data.n];
    for (k, row) in data.rows.iter().enumerate() {
        match row.kind {
            Kind::Ineq(i) => ineq[data.g_rows[i]] = k,
            Kind::Lower(i) => lower[i] = k,
            Kind::Upper(i) => upper[i] = k,
            _ => {}
        }
    }
    (ineq, lower, upper)
}

impl State {
    fn new(qp: &Qp, opts: &ActiveSetSettings) -> Result<Self, SolverError> {
        check_dense_size(qp.n())?;
        let data = AsData::new(qp, opts.scaling_iterations, opts.proximal_weight, None)
            .map_err(not_convex)?;
        Ok(Self::from_data(qp, data, opts))
    }

    fn from_data(qp: &Qp, data: AsData, opts: &ActiveSetSettings) -> Self {
        let (row_of_ineq, row_of_lower, row_of_upper) = lookups(&data);
        let rows = 2 * data.rows.len() + 1;
        Self {
            factor: Factor::new(data.n, opts.kkt_update),
            work: Work::new(data.n, data.a.nrows(), data.g.nrows(), rows),
            phase1: PhaseOne::new(&data),
            row_of_ineq,
            row_of_lower,
            row_of_upper,
            metrics: MetricsWork::new(qp),
            out: SolverOutput {
                x: vec![0.0; qp.n()],
                y: vec![0.0; qp.n_eq()],
                z: vec![0.0; qp.n_ineq()],
                z_box: vec![0.0; qp.n()],
                ..SolverOutput::default()
            },
            last_set: Vec::new(),
            factor_valid: false,
            tmp: vec![0.0; data.n],
            dlambda: vec![0.0; data.n + 1],
            qp: qp.clone(),
            data,
        }
    }
}

fn not_convex(_: DataError) -> SolverError {
    SolverError::SetupFailed(
        "P + εI is not positive definite: P is not positive semidefinite".into(),
    )
}

impl Solver for ActiveSetSolver {
    fn name(&self) -> &'static str {
        "active-set-primal"
    }

    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        settings.validate()?;
        self.settings.validate()?;
        self.common = settings.clone();
        self.warm = None;
        self.state = None;
        self.state = Some(State::new(qp, &self.settings)?);
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) {
            return Err(SolverError::PatternMismatch);
        }
        // Same matrices: keep the scaling and the factor of P + εI (a sequence in which only
        // q, b, h and the bounds move costs no refactorisation).
        let same_matrices = state.qp.same_matrix_values(qp);
        let keep = same_matrices.then(|| {
            (
                state.data.scaling.clone(),
                state.data.eps,
                std::mem::take(&mut state.data.j0),
            )
        });
        let data = AsData::new(
            qp,
            self.settings.scaling_iterations,
            self.settings.proximal_weight,
            keep,
        )
        .map_err(not_convex)?;
        if same_matrices {
            // Same rows (the structure is the same) and the same J₀: the buffers, and the
            // factorisation of the last working set, stay.
            state.data = data;
            state.qp = qp.clone();
        } else {
            let last_set = std::mem::take(&mut state.last_set);
            *state = State::from_data(qp, data, &self.settings);
            state.last_set = last_set;
        }
        Ok(())
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        let Some(state) = self.state.as_ref() else {
            return false;
        };
        let qp = &state.qp;
        let Some(x) = start.x.as_ref().filter(|x| x.len() == qp.n()) else {
            return false;
        };
        // The previous solution: its working set is known exactly.
        if state.factor_valid && x == &state.out.x {
            self.warm = Some((x.clone(), state.last_set.clone()));
            return true;
        }
        // Otherwise the working set is read from the multipliers: active where non-zero.
        let mut set = Vec::new();
        if let Some(z) = start.z.as_ref().filter(|z| z.len() == qp.n_ineq()) {
            let scale = norm_inf(z).max(1.0);
            for (i, &v) in z.iter().enumerate() {
                if v > 1e-10 * scale && qp.h()[i].is_finite() {
                    set.push(ActiveConstraint::Inequality(i));
                }
            }
        }
        if let Some(zb) = start.z_box.as_ref().filter(|z| z.len() == qp.n()) {
            let scale = norm_inf(zb).max(1.0);
            for (i, &v) in zb.iter().enumerate() {
                if qp.lb()[i] == qp.ub()[i] {
                    continue;
                }
                if v < -1e-10 * scale && qp.lb()[i].is_finite() {
                    set.push(ActiveConstraint::Lower(i));
                } else if v > 1e-10 * scale && qp.ub()[i].is_finite() {
                    set.push(ActiveConstraint::Upper(i));
                }
            }
        }
        self.warm = Some((x.clone(), set));
        true
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
        };
        let warm = self.warm.take();
        run(state, &self.settings, &self.common, warm);
        out.copy_from(&state.out);
    }
}

/// One solve: start point, phase 1, phase 2 with proximal outer iterations.
fn run(
    state: &mut State,
    opts: &ActiveSetSettings,
    common: &Settings,
    warm: Option<(Vec<f64>, Vec<ActiveConstraint>)>,
) {
    let start = Instant::now();
    let mut budget = Budget {
        iterations: 0,
        max_iterations: common.max_iterations.unwrap_or(opts.default_max_iterations),
        deadline: common.time_limit.map(|t| start + t),
        changes: 0,
    };
    let target = StopTest::new(
        common.eps_abs.unwrap_or(opts.default_eps_abs),
        common.eps_rel.unwrap_or(opts.default_eps_rel),
        &state.qp,
    );
    state.out.message = None;
    state.out.factorizations = 1;
    let n = state.data.n;

    // Start point (scaled) and working set.
    let warm_set = {
        let State {
            data,
            work,
            row_of_ineq,
            row_of_lower,
            row_of_upper,
            ..
        } = &mut *state;
        work.v.iter_mut().for_each(|v| *v = 0.0);
        let mut set = Vec::new();
        match &warm {
            Some((x, s)) => {
                for i in 0..n {
                    work.v[i] = x[i] / data.scaling.d[i];
                }
                for c in s {
                    let k = match *c {
                        ActiveConstraint::Inequality(i) => row_of_ineq.get(i),
                        ActiveConstraint::Lower(i) => row_of_lower.get(i),
                        ActiveConstraint::Upper(i) => row_of_upper.get(i),
                    };
                    if let Some(&k) = k.filter(|&&k| k != usize::MAX) {
                        set.push(k);
                    }
                }
            }
            None => {
                for i in 0..n {
                    work.v[i] = 0.0f64.max(data.lb[i]).min(data.ub[i]);
                }
            }
        }
        set.sort_unstable();
        set.dedup();
        set
    };
    {
        let State {
            data,
            factor,
            work,
            factor_valid,
            ..
        } = &mut *state;
        // The factors of the last solve's working set are still those of this one when the
        // Hessian is the same and the warm working set is the last one: keep them.
        let reuse = *factor_valid && warm.is_some() && {
            let mut current: Vec<usize> = work
                .w
                .iter()
                .copied()
                .filter(|&i| !data.rows[i].equality)
                .collect();
            current.sort_unstable();
            current == warm_set
        };
        *factor_valid = false;
        if reuse {
            work.reset_flags();
        } else {
            work.clear(data.rows.len());
            factor.reset(data, None);
            for k in 0..data.n_equalities {
                work.add(data, factor, &data.rows, k, opts.dependence_tol);
            }
            for &k in &warm_set {
                work.add(data, factor, &data.rows, k, opts.dependence_tol);
            }
        }
        // Project the start point on the working set (in the metric of P + εI).
        project(data, factor, work);
    }

    // Phase 1 when the projected point is infeasible.
    let t0 = {
        let State {
            data, work, phase1, ..
        } = &mut *state;
        work.products(data);
        phase1.build(data, work, opts.feasibility_tol)
    };
    if state.phase1.any_relaxed() {
        match phase_one(state, opts, &mut budget, t0) {
            Ok(()) => {}
            Err((status, message)) => {
                finish(state, status, budget.iterations, message);
                return;
            }
        }
    }

    // Phase 2: proximal outer iterations.
    let (status, message) = phase_two(state, opts, common, &target, &mut budget);
    state.factor_valid = status == Status::Solved;
    finish(state, status, budget.iterations, message);
    if opts.kkt_update == KktUpdate::Updated {
        state.out.factorizations = 1;
    } else {
        state.out.factorizations = 1 + budget.changes;
    }
}

/// Moves `work.v` onto the working rows: v ← v + J₁R⁻ᵀe, the step with zero gradient (the
/// nearest point of the working set's affine set in the metric of P + εI).
fn project(data: &AsData, factor: &mut Factor, work: &mut Work) {
    if work.w.is_empty() {
        return;
    }
    work.products(data);
    work.step_with_zero_gradient(data, factor, &data.rows);
    for k in 0..factor.dim {
        work.v[k] += work.p[k];
    }
}

fn finish(state: &mut State, status: Status, iterations: u32, message: &str) {
    let out = &mut state.out;
    out.status = Some(status);
    out.iterations = iterations;
    if !message.is_empty() {
        out.message = Some(message.to_string());
    }
    state.last_set.clear();
    if status == Status::Solved {
        for &i in &state.work.w {
            match state.data.rows[i].kind {
                Kind::Ineq(k) => state
                    .last_set
                    .push(ActiveConstraint::Inequality(state.data.g_rows[k])),
                Kind::Lower(j) => state.last_set.push(ActiveConstraint::Lower(j)),
                Kind::Upper(j) => state.last_set.push(ActiveConstraint::Upper(j)),
                _ => {}
            }
        }
    }
}
