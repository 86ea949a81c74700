//! The lexicographic cascade (4.21): level by level, minimise ½(‖u‖² + ‖v‖²) subject to
//! A_k x − b_k = u, G_k x − h_k ≤ v, the hard bounds, and every earlier level held at the slack
//! it achieved.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::{
    solver_by_name, CscMatrix, Metrics, Qp, QpError, Runner, Settings, Solution, Solver,
    SolverError, Status, WarmStart,
};

use super::{Hqp, HqpLevel, NullspaceHqp, NULLSPACE_HQP};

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
    pub(crate) fn failed(name: &str, message: String) -> Self {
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

/// A cascade over one solver.
///
/// It keeps, per level, the level's QP (4.21), a map from its stored values to the HQP's, a
/// [`Runner`] and a [`Solution`]: a sequence of HQPs with the same structure (a controller's
/// ticks; [`Hqp::same_structure`], always true for HQPs with one pattern id) refills each
/// level QP in place through its value setters — the task values, the held earlier levels'
/// right-hand sides at the point reached, the bounds — and its runner takes it as a numeric
/// update of the same pattern. Nothing is allocated in [`HqpCascade::solve_into`] once the
/// structure is known (the solver's own update and solve aside). With compressed holds
/// ([`HqpCascade::with_compressed_holds`], whose number of held rows depends on the values)
/// and for fallbacks, the level QPs are built anew each time.
pub struct HqpCascade {
    name: String,
    factory: Box<dyn Fn() -> Box<dyn Solver>>,
    settings: Settings,
    levels: Vec<KeptLevel>,
    /// The HQP whose structure the kept level QPs have (its values are stale).
    structure: Option<Hqp>,
    regularization: f64,
    compress: bool,
    fallbacks: Vec<Fallback>,
    /// Scratch of the slack norms.
    work: Vec<f64>,
    /// Level results a shorter solve took out of a solution, kept with their strings for the
    /// next longer one (so that a solve after a failed level allocates nothing either).
    spare: Vec<HqpLevelResult>,
    /// Start each level from the previous level's solution (see
    /// [`HqpCascade::with_level_warm_starts`]), and its buffer.
    level_warm: bool,
    warm: WarmStart,
    /// The native hierarchical method, when the cascade was made for [`NULLSPACE_HQP`].
    native: Option<NullspaceHqp>,
}

/// What the cascade keeps of one level between solves.
struct KeptLevel {
    runner: Runner,
    sol: Solution,
    /// The level QP and its value map, for the structure of [`HqpCascade::structure`].
    qp: Option<LevelQp>,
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
        if solver == NULLSPACE_HQP {
            // Not a cascade of QPs: the levels are solved by the nested null-space method.
            let mut c = Self::with_factory(
                solver,
                Box::new(|| solver_by_name("active-set-dual").expect("registered")),
                settings.clone(),
            );
            c.native = Some(NullspaceHqp::new(settings));
            return Ok(c);
        }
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
            levels: Vec::new(),
            structure: None,
            regularization: DEFAULT_REGULARIZATION,
            compress: false,
            fallbacks: Vec::new(),
            work: Vec::new(),
            spare: Vec::new(),
            level_warm: false,
            warm: WarmStart::default(),
            native: None,
        }
    }

    /// Starts each level k ≥ 1 from level k − 1's solution: its x, the multipliers of the rows
    /// level k holds (level k − 1's own rows become level k's held rows of that level, the held
    /// and hard rows stay), zero for level k's own rows; its slacks from level k's residuals
    /// at that x. An active-set method then starts hot from the constraints that were active
    /// one level up (the "inside the HQP cascade, from the previous level's"); an
    /// interior point takes it as a warm start. Off by default (the benchmark's cascade).
    pub fn with_level_warm_starts(mut self, on: bool) -> Self {
        self.level_warm = on;
        self.levels.clear();
        self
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
        self.native = self.native.take().map(|m| m.with_regularization(epsilon));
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

    /// Solves `hqp` level by level (see [`HqpCascade::solve_into`]) into a new solution.
    pub fn solve(&mut self, hqp: &Hqp) -> HqpSolution {
        let mut out = HqpSolution::empty();
        self.solve_into(hqp, &mut out);
        out
    }

    /// The QP of level `k` as last solved by the cascade with the plain holds (4.21) (`None`
    /// before the first solve, with compressed holds, or when the level was not reached).
    pub fn level_qp(&self, k: usize) -> Option<&Qp> {
        self.levels.get(k)?.qp.as_ref().map(|l| &l.qp)
    }

    /// The solution of level `k`'s QP as last solved by the cascade's own runner (the point
    /// the next level holds is its first n entries when it was solved).
    pub fn level_solution(&self, k: usize) -> Option<&Solution> {
        self.levels.get(k).map(|l| &l.sol)
    }

    /// How many full setups the runner of level `k` has made (its updates not counted).
    pub fn level_setups(&self, k: usize) -> Option<u32> {
        self.levels.get(k).map(|l| l.runner.setups())
    }

    /// Level k of `hqp` alone, with every earlier level held at `previous` (any point, not
    /// only this cascade's own: [`level_problem_with`] with this cascade's holds and Tikhonov
    /// term), solved as [`HqpCascade::solve_into`] solves a level cold — this cascade's solver,
    /// then its fallbacks in turn. The solution of the level QP (x, then the slacks), or why
    /// no attempt solved it. The judge's conditional optima ([`super::judge_hqp`]) are these
    /// of the reference cascade at the candidate's point.
    pub fn solve_level_at(
        &self,
        hqp: &Hqp,
        k: usize,
        previous: &[f64],
    ) -> Result<Solution, String> {
        if self.native.is_some() {
            return Err(format!(
                "{} solves a hierarchy in one method, not one level QP at a time",
                self.name
            ));
        }
        let qp = level_problem_with(hqp, k, previous, self.regularization, self.compress)
            .map_err(|e| e.to_string())?;
        let first = Runner::new((self.factory)(), self.settings.clone())
            .solve(&qp, None)
            .unwrap_or_else(|e| Solution::setup_error(&e));
        if level_solved(&first, &qp) {
            return Ok(first);
        }
        let mut spent = (first.setup_time, first.solve_time, first.iterations);
        match retry_level(
            &self.fallbacks,
            &*self.factory,
            self.regularization,
            (hqp, k, previous),
            &mut spent,
        ) {
            Some((retry, _)) => Ok(retry),
            None => Err(format!(
                "{}{}",
                first.status,
                first
                    .message
                    .as_deref()
                    .map(|m| format!(": {m}"))
                    .unwrap_or_default()
            )),
        }
    }

    /// Solves `hqp` level by level into `out`, reusing its buffers and the kept level QPs
    /// (see [`HqpCascade`]).
    pub fn solve_into(&mut self, hqp: &Hqp, out: &mut HqpSolution) {
        if let Some(native) = self.native.as_mut() {
            native.solve_into(hqp, out);
            return;
        }
        let start = Instant::now();
        let n = hqp.n();
        out.x.clear();
        out.x.resize(n, 0.0);
        out.status = Status::Solved;
        out.solver_time = Duration::ZERO;
        while self.levels.len() < hqp.levels().len() {
            let mut settings = self.settings.clone();
            settings.warm_start |= self.level_warm;
            self.levels.push(KeptLevel {
                runner: Runner::new((self.factory)(), settings),
                sol: Solution::empty(),
                qp: None,
            });
        }
        if !self.compress {
            self.keep_structure(hqp);
        }
        let mut reached = 0;
        for (k, level) in hqp.levels().iter().enumerate() {
            let warm = self.level_warm
                && !self.compress
                && k > 0
                && reached == k
                && level_warm_start(hqp, k, &self.levels[k - 1].sol, &out.x, &mut self.warm);
            let kept = &mut self.levels[k];
            // The level QP: refilled in place, or built anew (compressed holds).
            let mut fresh = None;
            let loaded = if self.compress {
                level_problem_with(hqp, k, &out.x, self.regularization, true).map(|qp| {
                    fresh = Some(qp);
                })
            } else {
                match kept.qp.as_mut() {
                    Some(l) => l.refill(hqp, k, &out.x),
                    None => level_problem_with(hqp, k, &out.x, self.regularization, false)
                        .and_then(|qp| LevelQp::new(hqp, k, qp, self.regularization))
                        .map(|l| {
                            kept.qp = Some(l);
                        }),
                }
            };
            if let Err(e) = loaded {
                // A structure that could not be refilled is built afresh next time.
                kept.qp = None;
                self.structure = None;
                out.status = Status::NumericalError;
                let failed = HqpLevelResult::failed(&level.name, e.to_string());
                if reached == out.levels.len() {
                    out.levels.push(failed);
                } else {
                    out.levels[reached] = failed;
                }
                reached += 1;
                break;
            }
            let qp: &Qp = match (&fresh, &kept.qp) {
                (Some(qp), _) => qp,
                (None, Some(l)) => &l.qp,
                (None, None) => unreachable!("a level QP was loaded above"),
            };
            let warm = warm.then_some(&self.warm);
            if let Err(e) = kept.runner.solve_into(qp, warm, &mut kept.sol) {
                kept.sol = Solution::setup_error(&e);
            }
            let mut retried: Option<(Solution, Qp)> = None;
            if !level_solved(&kept.sol, qp) {
                let first = &mut kept.sol;
                let mut spent = (first.setup_time, first.solve_time, first.iterations);
                retried = retry_level(
                    &self.fallbacks,
                    &*self.factory,
                    self.regularization,
                    (hqp, k, &out.x),
                    &mut spent,
                );
                if retried.is_none() {
                    (first.setup_time, first.solve_time, first.iterations) = spent;
                }
            }
            let (sol, qp): (&Solution, &Qp) = match &retried {
                Some((s, q)) => (s, q),
                None => (&kept.sol, qp),
            };
            out.solver_time += sol.setup_time + sol.solve_time;
            let ok = level_solved(sol, qp);
            let xk: &[f64] = if ok { &sol.x[..n] } else { &out.x };
            let (eq, ineq) = level.slack_norms_with(xk, &mut self.work);
            let result = LevelRecord {
                name: &level.name,
                sol,
                qp,
                eq,
                ineq,
            };
            if reached == out.levels.len() {
                let entry = self
                    .spare
                    .pop()
                    .unwrap_or_else(|| HqpLevelResult::failed(&level.name, String::new()));
                out.levels.push(entry);
            }
            result.write(&mut out.levels[reached]);
            reached += 1;
            if !ok {
                out.status = sol.status;
                break;
            }
            out.x.copy_from_slice(&sol.x[..n]);
        }
        if out.levels.len() > reached {
            self.spare.reserve(out.levels.len() - reached);
            self.spare.extend(out.levels.drain(reached..));
        }
        out.wall_time = start.elapsed();
    }

    /// Drops the kept level QPs when `hqp` does not have their structure.
    fn keep_structure(&mut self, hqp: &Hqp) {
        let same = self
            .structure
            .as_ref()
            .is_some_and(|s| s.same_structure(hqp))
            && self
                .levels
                .iter()
                .take(hqp.levels().len())
                .all(|l| match &l.qp {
                    Some(q) => q.epsilon.to_bits() == self.regularization.to_bits(),
                    None => true,
                });
        if same {
            return;
        }
        for l in &mut self.levels {
            l.qp = None;
        }
        self.structure = Some(hqp.clone());
    }
}

impl HqpSolution {
    /// A solution without levels, to be filled by [`HqpCascade::solve_into`].
    pub fn empty() -> Self {
        Self {
            x: Vec::new(),
            status: Status::NumericalError,
            levels: Vec::new(),
            solver_time: Duration::ZERO,
            wall_time: Duration::ZERO,
        }
    }
}

/// Whether a level QP's solution is an answer: solved, with a point of the QP's size.
fn level_solved(s: &Solution, qp: &Qp) -> bool {
    s.status == Status::Solved && s.x.len() == qp.n()
}

/// The fallbacks tried in turn on level k of `hqp` held at `previous`, after attempts that took
/// `spent` (setup, solve, iterations; every retry's are added to it): the first retry that
/// solves, with the level QP it solved and the times and iterations of every attempt summed.
fn retry_level(
    fallbacks: &[Fallback],
    factory: &dyn Fn() -> Box<dyn Solver>,
    epsilon: f64,
    (hqp, k, previous): (&Hqp, usize, &[f64]),
    spent: &mut (Duration, Duration, u32),
) -> Option<(Solution, Qp)> {
    for f in fallbacks {
        let Ok(retry_qp) = level_problem_with(hqp, k, previous, epsilon, f.compress) else {
            continue;
        };
        let mut retry = Runner::new(factory(), f.settings.clone())
            .solve(&retry_qp, None)
            .unwrap_or_else(|e| Solution::setup_error(&e));
        retry.setup_time += spent.0;
        retry.solve_time += spent.1;
        retry.iterations += spent.2;
        *spent = (retry.setup_time, retry.solve_time, retry.iterations);
        if level_solved(&retry, &retry_qp) {
            retry.message = Some(f.label.clone());
            return Some((retry, retry_qp));
        }
    }
    None
}

/// Fills `warm` for level `k` (plain holds) from level k − 1's solution `prev` and the point
/// `x` the cascade reached (see [`HqpCascade::with_level_warm_starts`]); false when `prev` does
/// not have level k − 1's sizes.
fn level_warm_start(hqp: &Hqp, k: usize, prev: &Solution, x: &[f64], warm: &mut WarmStart) -> bool {
    let n = hqp.n();
    let levels = hqp.levels();
    let (pl, l) = (&levels[k - 1], &levels[k]);
    let held_eq: usize = levels[..k - 1].iter().map(|l| l.n_eq()).sum();
    let held_in: usize = levels[..k - 1].iter().map(|l| l.n_ineq()).sum();
    let hard = hqp.hard_h().len();
    let prev_n = n + pl.n_eq() + pl.n_ineq();
    if prev.x.len() != prev_n
        || prev.y.len() != pl.n_eq() + held_eq
        || prev.z.len() != pl.n_ineq() + held_in + hard
        || prev.z_box.len() != prev_n
    {
        return false;
    }
    fn buf(v: &mut Option<Vec<f64>>) -> &mut Vec<f64> {
        let b = v.get_or_insert_with(Vec::new);
        b.clear();
        b
    }
    // x, and the slacks u = A_k x − b_k, v = (G_k x − h_k)⁺ (zero on rows that never bind).
    let wx = buf(&mut warm.x);
    wx.extend_from_slice(x);
    let base = wx.len();
    wx.resize(base + l.n_eq() + l.n_ineq(), 0.0);
    l.a.mul_add(1.0, x, &mut wx[base..base + l.n_eq()]);
    for (u, b) in wx[base..base + l.n_eq()].iter_mut().zip(&l.b) {
        *u -= b;
    }
    let vs = base + l.n_eq();
    l.g.mul_add(1.0, x, &mut wx[vs..vs + l.n_ineq()]);
    for (v, h) in wx[vs..vs + l.n_ineq()].iter_mut().zip(&l.h) {
        *v = if h.is_finite() {
            (*v - h).max(0.0)
        } else {
            0.0
        };
    }
    // y: own rows 0; held rows of levels < k − 1 as before; level k − 1's own rows now held.
    let wy = buf(&mut warm.y);
    wy.resize(l.n_eq(), 0.0);
    wy.extend_from_slice(&prev.y[pl.n_eq()..]);
    wy.extend_from_slice(&prev.y[..pl.n_eq()]);
    // z: the same shift, the hard rows last.
    let wz = buf(&mut warm.z);
    wz.resize(l.n_ineq(), 0.0);
    wz.extend_from_slice(&prev.z[pl.n_ineq()..pl.n_ineq() + held_in]);
    wz.extend_from_slice(&prev.z[..pl.n_ineq()]);
    wz.extend_from_slice(&prev.z[pl.n_ineq() + held_in..]);
    // z_box: the bounds on x; the slacks have none.
    let wb = buf(&mut warm.z_box);
    wb.extend_from_slice(&prev.z_box[..n]);
    wb.resize(n + l.n_eq() + l.n_ineq(), 0.0);
    true
}

/// What a solved (or failed) level reports, before it is written into the solution.
struct LevelRecord<'a> {
    name: &'a str,
    sol: &'a Solution,
    qp: &'a Qp,
    eq: f64,
    ineq: f64,
}

impl LevelRecord<'_> {
    /// Writes into `l`, reusing its strings.
    fn write(&self, l: &mut HqpLevelResult) {
        l.name.clear();
        l.name.push_str(self.name);
        l.status = self.sol.status;
        l.iterations = self.sol.iterations;
        l.setup_time = self.sol.setup_time;
        l.solve_time = self.sol.solve_time;
        l.eq_slack_norm = self.eq;
        l.ineq_slack_norm = self.ineq;
        l.violation = 0.5 * (self.eq * self.eq + self.ineq * self.ineq);
        l.metrics = self.sol.metrics;
        l.n_variables = self.qp.n();
        l.n_eq = self.qp.n_eq();
        l.n_ineq = self.qp.n_ineq();
        l.message.clone_from(&self.sol.message);
    }
}

/// Where a stored value of a level QP's A or G comes from: entry `index` of the stored values
/// of level `level`'s A (for A) or G (for G), or of the hard inequalities ([`HARD`]).
#[derive(Clone, Copy, Debug)]
struct Link {
    dst: usize,
    level: usize,
    index: usize,
}

/// [`Link::level`] of the hard inequalities.
const HARD: usize = usize::MAX;

/// A level QP (4.21) built once for a structure, with the maps that refill it.
struct LevelQp {
    qp: Qp,
    /// The Tikhonov term it was built with (its P).
    epsilon: f64,
    a_links: Vec<Link>,
    g_links: Vec<Link>,
    /// Scratch of the refills (sized at construction).
    a_values: Vec<f64>,
    g_values: Vec<f64>,
    b: Vec<f64>,
    h: Vec<f64>,
    lb: Vec<f64>,
    ub: Vec<f64>,
}

impl LevelQp {
    /// The maps of `qp`, level `k`'s QP of `hqp` as [`level_problem`] builds it.
    fn new(hqp: &Hqp, k: usize, qp: Qp, epsilon: f64) -> Result<Self, QpError> {
        let n = hqp.n();
        let level = &hqp.levels()[k];
        let (me, mg) = (level.n_eq(), level.n_ineq());
        let find = |m: &CscMatrix, i: usize, j: usize| -> Result<usize, QpError> {
            let (lo, hi) = (m.col_ptr()[j], m.col_ptr()[j + 1]);
            m.row_idx()[lo..hi]
                .binary_search(&i)
                .map(|p| lo + p)
                .map_err(|_| QpError::StructureChange(format!("no entry ({i}, {j}) in a level QP")))
        };
        let mut a_links = Vec::new();
        let mut row = 0;
        for (l, src) in std::iter::once((k, level)).chain(hqp.levels()[..k].iter().enumerate()) {
            for (index, (i, j, _)) in src.a.iter().enumerate() {
                a_links.push(Link {
                    dst: find(qp.a(), row + i, j)?,
                    level: l,
                    index,
                });
            }
            row += src.n_eq();
        }
        let mut g_links = Vec::new();
        let mut row = 0;
        for (l, src) in std::iter::once((k, level)).chain(hqp.levels()[..k].iter().enumerate()) {
            for (index, (i, j, _)) in src.g.iter().enumerate() {
                g_links.push(Link {
                    dst: find(qp.g(), row + i, j)?,
                    level: l,
                    index,
                });
            }
            row += src.n_ineq();
        }
        for (index, (i, j, _)) in hqp.hard_g().iter().enumerate() {
            g_links.push(Link {
                dst: find(qp.g(), row + i, j)?,
                level: HARD,
                index,
            });
        }
        debug_assert_eq!(
            me + hqp.levels()[..k].iter().map(|l| l.n_eq()).sum::<usize>(),
            qp.n_eq()
        );
        debug_assert_eq!(qp.n(), n + me + mg);
        Ok(Self {
            epsilon,
            a_values: qp.a().values().to_vec(),
            g_values: qp.g().values().to_vec(),
            b: qp.b().to_vec(),
            h: qp.h().to_vec(),
            lb: qp.lb().to_vec(),
            ub: qp.ub().to_vec(),
            a_links,
            g_links,
            qp,
        })
    }

    /// Writes the values of level `k` of `hqp` (an HQP of the structure this was built for),
    /// with the earlier levels held at `previous`, into the level QP: what
    /// [`level_problem`] builds, in place.
    fn refill(&mut self, hqp: &Hqp, k: usize, previous: &[f64]) -> Result<(), QpError> {
        let levels = hqp.levels();
        let level = &levels[k];
        for l in &self.a_links {
            self.a_values[l.dst] = levels[l.level].a.values()[l.index];
        }
        for l in &self.g_links {
            let src = if l.level == HARD {
                hqp.hard_g()
            } else {
                &levels[l.level].g
            };
            self.g_values[l.dst] = src.values()[l.index];
        }
        // Equalities: b_k, then A_j x̄ (j < k).
        let me = level.n_eq();
        self.b[..me].copy_from_slice(&level.b);
        let mut row = me;
        for l in &levels[..k] {
            let ax = &mut self.b[row..row + l.n_eq()];
            ax.iter_mut().for_each(|v| *v = 0.0);
            l.a.mul_add(1.0, previous, ax);
            row += l.n_eq();
        }
        // Inequalities: h_k, then h_j + (G_j x̄ − h_j)⁺ (j < k), then the hard ones.
        let mg = level.n_ineq();
        self.h[..mg].copy_from_slice(&level.h);
        let mut row = mg;
        for l in &levels[..k] {
            let gx = &mut self.h[row..row + l.n_ineq()];
            gx.iter_mut().for_each(|v| *v = 0.0);
            l.g.mul_add(1.0, previous, gx);
            for (g, &hi) in gx.iter_mut().zip(&l.h) {
                *g = if hi.is_finite() { hi.max(*g) } else { hi };
            }
            row += l.n_ineq();
        }
        self.h[row..].copy_from_slice(hqp.hard_h());
        let n = hqp.n();
        self.lb[..n].copy_from_slice(hqp.lb());
        self.ub[..n].copy_from_slice(hqp.ub());
        self.qp.set_a_values(&self.a_values)?;
        self.qp.set_g_values(&self.g_values)?;
        self.qp.set_b(&self.b)?;
        self.qp.set_h(&self.h)?;
        self.qp.set_bounds(&self.lb, &self.ub)?;
        Ok(())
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
    // Equalities: [A_k −I 0] = b_k, then A_j x = b_j + u_j (j < k). Each matrix is its
    // blocks stacked (rows of a column in order, so no sort) with the slacks' columns beside.
    let mut b = level.b.clone();
    let basis;
    let mut a_blocks = vec![&level.a];
    if compress {
        let held: Vec<&CscMatrix> = hqp.levels()[..k].iter().map(|l| &l.a).collect();
        let rows = row_space_basis(&held, n)?;
        b.extend(
            rows.iter()
                .map(|v| v.iter().zip(previous).map(|(a, x)| a * x).sum::<f64>()),
        );
        basis = CscMatrix::from_rows(n, &rows)?;
        a_blocks.push(&basis);
    } else {
        for l in &hqp.levels()[..k] {
            a_blocks.push(&l.a);
            let mut ax = vec![0.0; l.n_eq()];
            l.a.mul_add(1.0, previous, &mut ax);
            b.extend_from_slice(&ax);
        }
    }
    let a = CscMatrix::vstack(&a_blocks)?.with_unit_columns(nv, n, me, -1.0)?;
    // Inequalities: [G_k 0 −I] ≤ h_k, then G_j x ≤ h_j + v_j (j < k), then the hard ones.
    let mut h = level.h.clone();
    let mut g_blocks = vec![&level.g];
    for l in &hqp.levels()[..k] {
        g_blocks.push(&l.g);
        let mut gx = vec![0.0; l.n_ineq()];
        l.g.mul_add(1.0, previous, &mut gx);
        h.extend(
            l.h.iter()
                .zip(&gx)
                .map(|(&hi, &gi)| if hi.is_finite() { hi.max(gi) } else { hi }),
        );
    }
    g_blocks.push(hqp.hard_g());
    h.extend_from_slice(hqp.hard_h());
    let g = CscMatrix::vstack(&g_blocks)?.with_unit_columns(nv, n + me, mg, -1.0)?;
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
