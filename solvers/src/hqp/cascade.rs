//! The lexicographic cascade (4.21): level by level, minimise ½(‖u‖² + ‖v‖²) subject to
//! A_k x − b_k = u, G_k x − h_k ≤ v, the hard bounds, and every earlier level held at the slack
//! it achieved.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::{
    solver_by_name, CscMatrix, Metrics, Qp, QpError, Runner, Settings, Solution, Solver,
    SolverError, Status,
};

use super::{Hqp, HqpLevel};

/// What happened at one level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HqpLevelResult {
    /// Level name.
    pub name: String,
    /// Status of the level's QP.
    pub status: Status,
    /// Iterations of the level's QP.
    pub iterations: u32,
    /// Setup (or update) time of the level's QP.
    pub setup_time: Duration,
    /// Solve time of the level's QP.
    pub solve_time: Duration,
    /// ‖A_k x − b_k‖₂ at the level's solution.
    pub eq_slack_norm: f64,
    /// ‖(G_k x − h_k)⁺‖₂ at the level's solution.
    pub ineq_slack_norm: f64,
    /// ½(‖u‖² + ‖v‖²): the level's optimal violation.
    pub violation: f64,
    /// Optimality metrics of the level's QP.
    pub metrics: Metrics,
    /// Variables of the level's QP (x, u, v).
    pub n_variables: usize,
    /// Equality rows of the level's QP (its tasks and the held earlier levels).
    pub n_eq: usize,
    /// Inequality rows of the level's QP.
    pub n_ineq: usize,
    /// Solver message.
    pub message: Option<String>,
}

impl HqpLevelResult {
    fn failed(name: &str, message: String) -> Self {
        Self {
            name: name.to_string(),
            status: Status::NumericalError,
            iterations: 0,
            setup_time: Duration::ZERO,
            solve_time: Duration::ZERO,
            eq_slack_norm: f64::NAN,
            ineq_slack_norm: f64::NAN,
            violation: f64::NAN,
            metrics: Metrics::NONE,
            n_variables: 0,
            n_eq: 0,
            n_ineq: 0,
            message: Some(message),
        }
    }
}

/// The cascade's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HqpSolution {
    /// The point after the last level solved.
    pub x: Vec<f64>,
    /// `Solved` when every level was solved, otherwise the status of the first level that was
    /// not (the later levels are then not attempted).
    pub status: Status,
    /// Per-level results, in priority order.
    pub levels: Vec<HqpLevelResult>,
    /// Sum of the levels' setup and solve times (the suite's clock around the solver calls).
    pub solver_time: Duration,
    /// Wall time of the whole cascade, building the level QPs included.
    pub wall_time: Duration,
}

impl HqpSolution {
    /// Total iterations over the levels.
    pub fn iterations(&self) -> u32 {
        self.levels.iter().map(|l| l.iterations).sum()
    }
}

/// Default Tikhonov term of the level QPs.
pub const DEFAULT_REGULARIZATION: f64 = 1e-8;

/// A cascade over one solver. It keeps one [`Runner`] per level, so a sequence of HQPs with
/// the same structure (a controller's ticks) reuses each level's setup.
pub struct HqpCascade {
    name: String,
    factory: Box<dyn Fn() -> Box<dyn Solver>>,
    settings: Settings,
    runners: Vec<Runner>,
    regularization: f64,
    compress: bool,
    fallbacks: Vec<Fallback>,
}

/// A second attempt at a level the cascade's solver did not solve: the same level, held the
/// same way or not, by a fresh solver from the cascade's factory with other settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Fallback {
    /// The settings of the retry.
    pub settings: Settings,
    /// Whether the retry compresses the held rows (see [`HqpCascade::with_compressed_holds`]).
    pub compress: bool,
    /// What the retry is, for the level's message.
    pub label: String,
}

impl HqpCascade {
    /// A cascade over the solver called `solver` (see [`crate::SOLVER_NAMES`]).
    pub fn new(solver: &str, settings: Settings) -> Result<Self, SolverError> {
        solver_by_name(solver)?;
        let owned = solver.to_string();
        Ok(Self::with_factory(
            solver,
            Box::new(move || solver_by_name(&owned).expect("checked above")),
            settings,
        ))
    }

    /// A cascade over solvers made by `factory`.
    pub fn with_factory(
        name: &str,
        factory: Box<dyn Fn() -> Box<dyn Solver>>,
        settings: Settings,
    ) -> Self {
        Self {
            name: name.to_string(),
            factory,
            settings,
            runners: Vec::new(),
            regularization: DEFAULT_REGULARIZATION,
            compress: false,
            fallbacks: Vec::new(),
        }
    }

    /// Retries, in order, of a level the solver did not solve (none by default: the benchmark
    /// measures a solver's first answer). The first retry that solves the level replaces the
    /// failed attempt; its time is added to the level's, and its label is the level's message.
    pub fn with_fallbacks(mut self, fallbacks: Vec<Fallback>) -> Self {
        self.fallbacks = fallbacks;
        self
    }

    /// Holds the earlier levels' equality rows through an orthonormal basis of their row space
    /// (from an SVD) instead of the rows themselves: the same feasible set, without the
    /// redundant rows that make a level's equalities rank-deficient. The plain cascade (4.21)
    /// keeps them — it is what the benchmark measures solvers on; the reference cascade
    /// compresses, so that it is a well-posed yardstick.
    pub fn with_compressed_holds(mut self, compress: bool) -> Self {
        self.compress = compress;
        self
    }

    /// Sets the Tikhonov term ε/2 ‖x‖² added to every level's cost (thesis (5.14)); 0 solves
    /// (4.21) exactly as written. Without it a level whose optimal x is not unique (a held
    /// rank-deficient level and no cost on most of x) has an unbounded optimal face, on which
    /// interior points diverge; with it each level's violation is biased by O(ε).
    pub fn with_regularization(mut self, epsilon: f64) -> Self {
        self.regularization = epsilon.max(0.0);
        self
    }

    /// The Tikhonov term in use.
    pub fn regularization(&self) -> f64 {
        self.regularization
    }

    /// The reference cascade: Clarabel at the high profile (1e-9 absolute, no relative term)
    /// with compressed holds. A level it does not solve so is retried with the plain holds of
    /// (4.21) at the same tolerance, then with compressed holds at 1e-9 absolute plus 1e-9
    /// relative (Clarabel's own scaling of the residuals and gap): on near-singular task stacks
    /// (the kinematic-singularity class) Clarabel can stall at 1e-9 absolute on one of the two
    /// formulations of a level and not on the other.
    pub fn reference() -> Self {
        let mut settings = Settings::for_profile(crate::ToleranceProfile::High);
        settings.max_iterations = Some(500);
        let mut relative = settings.clone();
        relative.eps_rel = Some(1e-9);
        Self::new("clarabel", settings.clone())
            .expect("clarabel is registered")
            .with_compressed_holds(true)
            .with_fallbacks(vec![
                Fallback {
                    settings,
                    compress: false,
                    label: "reference retry: plain holds, 1e-9 absolute".into(),
                },
                Fallback {
                    settings: relative,
                    compress: true,
                    label: "reference retry: compressed holds, 1e-9 absolute + 1e-9 relative"
                        .into(),
                },
            ])
    }

    /// The solver's name.
    pub fn solver_name(&self) -> &str {
        &self.name
    }

    /// Solves `hqp` level by level.
    pub fn solve(&mut self, hqp: &Hqp) -> HqpSolution {
        let start = Instant::now();
        let n = hqp.n();
        let mut x = vec![0.0; n];
        let mut levels = Vec::new();
        let mut status = Status::Solved;
        let mut solver_time = Duration::ZERO;
        while self.runners.len() < hqp.levels().len() {
            self.runners
                .push(Runner::new((self.factory)(), self.settings.clone()));
        }
        for (k, level) in hqp.levels().iter().enumerate() {
            let qp = match level_problem_with(hqp, k, &x, self.regularization, self.compress) {
                Ok(qp) => qp,
                Err(e) => {
                    status = Status::NumericalError;
                    levels.push(HqpLevelResult::failed(&level.name, e.to_string()));
                    break;
                }
            };
            let mut sol = match self.runners[k].solve(&qp, None) {
                Ok(sol) => sol,
                Err(e) => Solution::setup_error(&e),
            };
            let mut qp = qp;
            let solved =
                |s: &crate::Solution, qp: &Qp| s.status == Status::Solved && s.x.len() == qp.n();
            if !solved(&sol, &qp) {
                for f in &self.fallbacks {
                    let Ok(retry_qp) =
                        level_problem_with(hqp, k, &x, self.regularization, f.compress)
                    else {
                        continue;
                    };
                    let mut retry = Runner::new((self.factory)(), f.settings.clone())
                        .solve(&retry_qp, None)
                        .unwrap_or_else(|e| Solution::setup_error(&e));
                    retry.setup_time += sol.setup_time;
                    retry.solve_time += sol.solve_time;
                    retry.iterations += sol.iterations;
                    if solved(&retry, &retry_qp) {
                        retry.message = Some(f.label.clone());
                        sol = retry;
                        qp = retry_qp;
                        break;
                    }
                    sol.setup_time = retry.setup_time;
                    sol.solve_time = retry.solve_time;
                    sol.iterations = retry.iterations;
                }
            }
            solver_time += sol.setup_time + sol.solve_time;
            let ok = solved(&sol, &qp);
            let xk: &[f64] = if ok { &sol.x[..n] } else { &x };
            let (eq, ineq) = level.slack_norms(xk);
            levels.push(HqpLevelResult {
                name: level.name.clone(),
                status: sol.status,
                iterations: sol.iterations,
                setup_time: sol.setup_time,
                solve_time: sol.solve_time,
                eq_slack_norm: eq,
                ineq_slack_norm: ineq,
                violation: 0.5 * (eq * eq + ineq * ineq),
                metrics: sol.metrics,
                n_variables: qp.n(),
                n_eq: qp.n_eq(),
                n_ineq: qp.n_ineq(),
                message: sol.message.clone(),
            });
            if !ok {
                status = sol.status;
                break;
            }
            x.copy_from_slice(&sol.x[..n]);
        }
        HqpSolution {
            x,
            status,
            levels,
            solver_time,
            wall_time: start.elapsed(),
        }
    }
}

/// The QP (4.21) of level k over (x, u, v), with every earlier level j < k held at the slack it
/// has at `previous` (the point the cascade reached after level k − 1): A_j x = A_j x̄ and
/// G_j x ≤ h_j + (G_j x̄ − h_j)⁺. `previous` is therefore feasible for it, extended by its own
/// slacks. The hard constraints come last among the inequalities. `epsilon` adds ε/2 ‖x‖² to the
/// cost (see [`HqpCascade::with_regularization`]).
///
/// An error when `k` is not a level, `previous` has the wrong length or is not finite.
pub fn level_problem(hqp: &Hqp, k: usize, previous: &[f64], epsilon: f64) -> Result<Qp, QpError> {
    level_problem_with(hqp, k, previous, epsilon, false)
}

/// [`level_problem`], optionally with the held equality rows compressed to an orthonormal
/// basis of their row space (see [`HqpCascade::with_compressed_holds`]).
pub fn level_problem_with(
    hqp: &Hqp,
    k: usize,
    previous: &[f64],
    epsilon: f64,
    compress: bool,
) -> Result<Qp, QpError> {
    if k >= hqp.levels().len() || previous.len() != hqp.n() {
        return Err(QpError::DimensionMismatch(format!(
            "level {k} of {} with a point of {} entries (expected {})",
            hqp.levels().len(),
            previous.len(),
            hqp.n()
        )));
    }
    let n = hqp.n();
    let level: &HqpLevel = &hqp.levels()[k];
    let (me, mg) = (level.n_eq(), level.n_ineq());
    let nv = n + me + mg;
    // Cost ½(‖u‖² + ‖v‖²) + ε/2 ‖x‖².
    let first = if epsilon > 0.0 { 0 } else { n };
    let diag: Vec<usize> = (first..nv).collect();
    let vals: Vec<f64> = diag
        .iter()
        .map(|&i| if i < n { epsilon } else { 1.0 })
        .collect();
    let p = CscMatrix::from_triplets(nv, nv, &diag, &diag, &vals).expect("in range");
    let q = vec![0.0; nv];
    // Equalities: [A_k −I 0] = b_k, then A_j x = b_j + u_j (j < k).
    let mut tri = Triplets::default();
    let mut b = Vec::new();
    let mut row = 0;
    tri.block(&level.a, row, 0);
    for i in 0..me {
        tri.push(row + i, n + i, -1.0);
    }
    b.extend_from_slice(&level.b);
    row += me;
    if compress {
        let held: Vec<&CscMatrix> = hqp.levels()[..k].iter().map(|l| &l.a).collect();
        let basis = row_space_basis(&held, n)?;
        for (r, v) in basis.iter().enumerate() {
            for (j, &val) in v.iter().enumerate() {
                if val != 0.0 {
                    tri.push(row + r, j, val);
                }
            }
            b.push(v.iter().zip(previous).map(|(a, x)| a * x).sum());
        }
        row += basis.len();
    } else {
        for l in &hqp.levels()[..k] {
            tri.block(&l.a, row, 0);
            let mut ax = vec![0.0; l.n_eq()];
            l.a.mul_add(1.0, previous, &mut ax);
            b.extend_from_slice(&ax);
            row += l.n_eq();
        }
    }
    let a = tri.matrix(row, nv);
    // Inequalities: [G_k 0 −I] ≤ h_k, then G_j x ≤ h_j + v_j (j < k).
    let mut tri = Triplets::default();
    let mut h = Vec::new();
    let mut row = 0;
    tri.block(&level.g, row, 0);
    for i in 0..mg {
        tri.push(row + i, n + me + i, -1.0);
    }
    h.extend_from_slice(&level.h);
    row += mg;
    for l in &hqp.levels()[..k] {
        tri.block(&l.g, row, 0);
        let mut gx = vec![0.0; l.n_ineq()];
        l.g.mul_add(1.0, previous, &mut gx);
        h.extend(
            l.h.iter()
                .zip(&gx)
                .map(|(&hi, &gi)| if hi.is_finite() { hi.max(gi) } else { hi }),
        );
        row += l.n_ineq();
    }
    tri.block(hqp.hard_g(), row, 0);
    h.extend_from_slice(hqp.hard_h());
    row += hqp.hard_h().len();
    let g = tri.matrix(row, nv);
    let mut lb = hqp.lb().to_vec();
    let mut ub = hqp.ub().to_vec();
    lb.resize(nv, f64::NEG_INFINITY);
    ub.resize(nv, f64::INFINITY);
    Qp::builder(p, q)
        .equalities(a, b)
        .inequalities(g, h)
        .bounds(lb, ub)
        .build()
}

#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    fn push(&mut self, r: usize, c: usize, v: f64) {
        self.rows.push(r);
        self.cols.push(c);
        self.vals.push(v);
    }

    fn block(&mut self, m: &CscMatrix, row: usize, col: usize) {
        for (i, j, v) in m.iter() {
            self.push(row + i, col + j, v);
        }
    }

    fn matrix(&self, nrows: usize, ncols: usize) -> CscMatrix {
        CscMatrix::from_triplets(nrows, ncols, &self.rows, &self.cols, &self.vals)
            .expect("in range")
    }
}

/// An orthonormal basis (as rows) of the row space of the stacked matrices: the right singular
/// vectors of the singular values above max(m, n) · ε · σ_max.
fn row_space_basis(blocks: &[&CscMatrix], n: usize) -> Result<Vec<Vec<f64>>, QpError> {
    let m: usize = blocks.iter().map(|b| b.nrows()).sum();
    if m == 0 {
        return Ok(Vec::new());
    }
    let mut dense = faer::Mat::<f64>::zeros(m, n);
    let mut row = 0;
    for b in blocks {
        for (i, j, v) in b.iter() {
            dense[(row + i, j)] += v;
        }
        row += b.nrows();
    }
    let svd = dense
        .thin_svd()
        .map_err(|e| QpError::InvalidSparse(format!("SVD of the held rows failed: {e:?}")))?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0, f64::max);
    let tol = m.max(n) as f64 * f64::EPSILON * smax;
    let v = svd.V();
    Ok((0..s.nrows())
        .filter(|&i| s[i] > tol)
        .map(|i| (0..n).map(|j| v[(j, i)]).collect())
        .collect())
}
