//! The lexicographic cascade (4.21): level by level, minimise ½(‖u‖² + ‖v‖²) subject to
//! A_k x − b_k = u, G_k x − h_k ≤ v, the hard bounds, and every earlier level held at the slack
//! it achieved.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::{solver_by_name, CscMatrix, Metrics, Qp, Runner, Settings, Solver, SolverError, Status};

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

/// A cascade over one solver. It keeps one [`Runner`] per level, so a sequence of HQPs with
/// the same structure (a controller's ticks) reuses each level's setup.
pub struct HqpCascade {
    name: String,
    factory: Box<dyn Fn() -> Box<dyn Solver>>,
    settings: Settings,
    runners: Vec<Runner>,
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
    pub fn with_factory(name: &str, factory: Box<dyn Fn() -> Box<dyn Solver>>, settings: Settings) -> Self {
        Self {
            name: name.to_string(),
            factory,
            settings,
            runners: Vec::new(),
        }
    }

    /// The reference cascade: Clarabel asked for 1e-10 (absolute, no relative term).
    pub fn reference() -> Self {
        let mut settings = Settings::for_profile(crate::ToleranceProfile::High);
        settings.eps_abs = Some(1e-10);
        settings.max_iterations = Some(500);
        Self::new("clarabel", settings).expect("clarabel is registered")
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
        let mut held = Held::new(hqp);
        let mut levels = Vec::new();
        let mut status = Status::Solved;
        let mut solver_time = Duration::ZERO;
        while self.runners.len() < hqp.levels().len() {
            self.runners.push(Runner::new((self.factory)(), self.settings.clone()));
        }
        for (k, level) in hqp.levels().iter().enumerate() {
            let qp = level_qp(hqp, k, &held);
            let sol = self.runners[k].solve(&qp, None);
            solver_time += sol.setup_time + sol.solve_time;
            let ok = sol.status == Status::Solved && sol.x.len() == qp.n();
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
            held.absorb(hqp, k, &x);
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

/// The targets at which earlier levels are held: A_j x = b_j + u_j, G_j x ≤ h_j + v_j.
struct Held {
    u: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
}

impl Held {
    fn new(hqp: &Hqp) -> Self {
        Self {
            u: hqp.levels().iter().map(|l| vec![0.0; l.n_eq()]).collect(),
            v: hqp.levels().iter().map(|l| vec![0.0; l.n_ineq()]).collect(),
        }
    }

    /// After level k is solved at x: its achieved slacks become held targets, and the targets
    /// of earlier levels are refreshed at x (equalities take the value at x; inequality slacks
    /// only grow, by the solver's tolerance at most), so that x is feasible for every later
    /// level's QP.
    fn absorb(&mut self, hqp: &Hqp, k: usize, x: &[f64]) {
        for j in 0..=k {
            let l = &hqp.levels()[j];
            let u = &mut self.u[j];
            u.iter_mut().zip(&l.b).for_each(|(ui, bi)| *ui = -bi);
            l.a.mul_add(1.0, x, u);
            let mut gx = vec![0.0; l.n_ineq()];
            l.g.mul_add(1.0, x, &mut gx);
            for (i, vi) in self.v[j].iter_mut().enumerate() {
                let viol = gx[i] - l.h[i];
                if viol.is_finite() {
                    *vi = if j == k { viol.max(0.0) } else { vi.max(viol) };
                }
            }
        }
    }
}

/// The QP of level k over (x, u, v); the hard constraints come last among the inequalities.
fn level_qp(hqp: &Hqp, k: usize, held: &Held) -> Qp {
    let n = hqp.n();
    let level: &HqpLevel = &hqp.levels()[k];
    let (me, mg) = (level.n_eq(), level.n_ineq());
    let nv = n + me + mg;
    // Cost ½(‖u‖² + ‖v‖²).
    let diag: Vec<usize> = (n..nv).collect();
    let p = CscMatrix::from_triplets(nv, nv, &diag, &diag, &vec![1.0; me + mg]).expect("in range");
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
    for j in 0..k {
        let l = &hqp.levels()[j];
        tri.block(&l.a, row, 0);
        b.extend(l.b.iter().zip(&held.u[j]).map(|(bi, ui)| bi + ui));
        row += l.n_eq();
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
    for j in 0..k {
        let l = &hqp.levels()[j];
        tri.block(&l.g, row, 0);
        h.extend(l.h.iter().zip(&held.v[j]).map(|(hi, vi)| hi + vi));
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
        .expect("a level QP of a valid HQP is valid")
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
        CscMatrix::from_triplets(nrows, ncols, &self.rows, &self.cols, &self.vals).expect("in range")
    }
}
