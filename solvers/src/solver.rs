//! The interface every solver implements, and the clock that times them all the same way.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::{MetricsWork, Qp, Settings, Solution, SolverOutput, Status};

/// Why a solver could not be set up. (Failures during a solve are a [`Status`].)
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum SolverError {
    /// A setting is out of range.
    #[error("invalid settings: {0}")]
    InvalidSettings(String),
    /// `update` was given a problem whose structure differs from the one set up.
    #[error("the problem's structure differs from the one the solver was set up for")]
    PatternMismatch,
    /// `solve` or `update` before `setup`.
    #[error("the solver has not been set up")]
    NotSetUp,
    /// The solver rejected the problem (non-convex, too large, a failed symbolic analysis…).
    #[error("setup failed: {0}")]
    SetupFailed(String),
    /// No solver has this name.
    #[error("unknown solver {0:?}")]
    UnknownSolver(String),
}

/// Largest problem the dense active-set methods take. Each holds up to three matrices that grow
/// to n × n (216 MB at this size; the primal method's inverse Cholesky factor J₀ = L⁻ᵀ, the
/// dual method's L, J and R), and their cold factorisation is O(n³) work that cannot be stopped
/// at a time limit: at n = 10002 (LISWET1) the primal method's setup alone took 10 s.
pub const MAX_DENSE_VARIABLES: usize = 3000;

/// The setup error of a dense method given more than [`MAX_DENSE_VARIABLES`] variables.
pub(crate) fn check_dense_size(n: usize) -> Result<(), SolverError> {
    if n > MAX_DENSE_VARIABLES {
        return Err(SolverError::SetupFailed(format!(
            "{n} variables: the dense factorisation of this method holds up to three n × n \
             matrices, and it is limited to {MAX_DENSE_VARIABLES} variables"
        )));
    }
    Ok(())
}

/// A starting point handed to a solver; any part may be missing.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WarmStart {
    /// Primal point.
    pub x: Option<Vec<f64>>,
    /// Equality multipliers.
    pub y: Option<Vec<f64>>,
    /// Inequality multipliers.
    pub z: Option<Vec<f64>>,
    /// Bound multipliers.
    pub z_box: Option<Vec<f64>>,
}

impl WarmStart {
    /// The point and multipliers of a previous solution.
    pub fn from_solution(s: &Solution) -> Self {
        let mut w = Self::default();
        w.copy_from_solution(s);
        w
    }

    /// Loads the point and multipliers of `s` into this warm start's buffers (reusing them:
    /// nothing is allocated once the sizes are reached).
    pub fn copy_from_solution(&mut self, s: &Solution) {
        fn load(dst: &mut Option<Vec<f64>>, src: &[f64]) {
            if src.is_empty() {
                *dst = None;
                return;
            }
            match dst {
                Some(v) => v.clone_from_slice_resized(src),
                None => *dst = Some(src.to_vec()),
            }
        }
        load(&mut self.x, &s.x);
        load(&mut self.y, &s.y);
        load(&mut self.z, &s.z);
        load(&mut self.z_box, &s.z_box);
    }

    /// Copies `other` into this warm start's buffers (see [`WarmStart::copy_from_solution`]).
    pub fn copy_from(&mut self, other: &WarmStart) {
        self.x.clone_from(&other.x);
        self.y.clone_from(&other.y);
        self.z.clone_from(&other.z);
        self.z_box.clone_from(&other.z_box);
    }
}

/// `clone_from` for a vector from a slice: reuses the allocation.
trait ResizeFrom {
    fn clone_from_slice_resized(&mut self, src: &[f64]);
}

impl ResizeFrom for Vec<f64> {
    fn clone_from_slice_resized(&mut self, src: &[f64]) {
        self.clear();
        self.extend_from_slice(src);
    }
}

/// A QP solver: set up once for a problem structure, then solved many times.
///
/// `setup` does everything that depends only on the sparsity pattern and the data of the
/// first problem (conversion, scaling, symbolic factorisation). `update` loads the numbers of a
/// problem with the same structure ([`Qp::same_structure`]; problems with one pattern id
/// always have it) into the solver's buffers, reusing the symbolic work. `solve` runs the
/// method and writes into the caller's output, whose buffers it reuses. The suite times these
/// calls itself (see [`Runner`]): a solver must not do its work outside them.
///
/// Settings are checked when the solver is set up: a bad setting is a
/// [`SolverError::InvalidSettings`], never a status.
pub trait Solver {
    /// The solver's name as used on the command line (`dr-ipm`, `clarabel`, …).
    fn name(&self) -> &'static str;

    /// Sets the solver up for `qp`.
    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError>;

    /// Loads a problem with the structure of the one set up (numeric data only), or returns
    /// [`SolverError::PatternMismatch`], after which the [`Runner`] sets up afresh.
    fn update(&mut self, qp: &Qp) -> Result<(), SolverError>;

    /// Hands a starting point to the next `solve`; returns whether the solver will use it.
    fn warm_start(&mut self, _start: &WarmStart) -> bool {
        false
    }

    /// Solves the problem set up (or updated) last into `out` (resized as needed; a solver
    /// that was not set up reports [`Status::NumericalError`]).
    fn solve(&mut self, out: &mut SolverOutput);
}

/// Runs a solver over one problem or a sequence, timing `setup`/`update` and `solve` with the
/// suite's clock and judging every result with the one metrics function.
///
/// It keeps no copy of the problem: after a setup it tries the solver's `update` for the next
/// problem (a problem with the pattern id of the last one is an update by construction; the
/// solver compares structures otherwise and asks for a setup when they differ). A setup that
/// fails is an error ([`SolverError`]); foreign code that panics during a setup is reported as
/// [`SolverError::SetupFailed`], during a solve as [`Status::NumericalError`] (and the solver
/// is set up afresh next time).
pub struct Runner {
    solver: Box<dyn Solver>,
    settings: Settings,
    set_up: bool,
    /// Pattern id of the last problem loaded.
    pattern: Option<u64>,
    setups: u32,
    out: SolverOutput,
    work: MetricsWork,
}

impl Runner {
    /// A runner for `solver` with `settings`.
    pub fn new(solver: Box<dyn Solver>, settings: Settings) -> Self {
        Self {
            solver,
            settings,
            set_up: false,
            pattern: None,
            setups: 0,
            out: SolverOutput::default(),
            work: MetricsWork::default(),
        }
    }

    /// The solver's name.
    pub fn name(&self) -> &'static str {
        self.solver.name()
    }

    /// The settings in use.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// How many full setups the runner has asked for (updates not counted).
    pub fn setups(&self) -> u32 {
        self.setups
    }

    /// Pattern id of the last problem loaded into the solver.
    pub fn pattern_id(&self) -> Option<u64> {
        self.pattern
    }

    /// Solves `qp` (see [`Runner::solve_into`]) into a new [`Solution`].
    pub fn solve(&mut self, qp: &Qp, warm: Option<&WarmStart>) -> Result<Solution, SolverError> {
        let mut sol = Solution::empty();
        self.solve_into(qp, warm, &mut sol)?;
        Ok(sol)
    }

    /// Solves `qp` into `sol`, reusing its buffers: when the solver was set up for a problem
    /// of the same structure its `update` is used (its time is reported as setup time),
    /// otherwise `setup`. Nothing is allocated once the buffers have their sizes.
    pub fn solve_into(
        &mut self,
        qp: &Qp,
        warm: Option<&WarmStart>,
        sol: &mut Solution,
    ) -> Result<(), SolverError> {
        let t0 = Instant::now();
        let set = catch_unwind(AssertUnwindSafe(|| {
            if self.set_up {
                match self.solver.update(qp) {
                    Err(SolverError::PatternMismatch) => {
                        self.setups += 1;
                        self.solver.setup(qp, &self.settings)
                    }
                    other => other,
                }
            } else {
                self.setups += 1;
                self.solver.setup(qp, &self.settings)
            }
        }));
        let setup_time = t0.elapsed();
        match set {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                self.reset();
                return Err(e);
            }
            Err(panic) => {
                self.reset();
                return Err(SolverError::SetupFailed(format!(
                    "solver panicked during setup: {}",
                    panic_message(&panic)
                )));
            }
        }
        self.set_up = true;
        self.pattern = Some(qp.pattern_id());
        let t1 = Instant::now();
        let out = &mut self.out;
        let solver = &mut self.solver;
        let use_warm = self.settings.warm_start;
        let solved = catch_unwind(AssertUnwindSafe(|| {
            if let (true, Some(w)) = (use_warm, warm) {
                solver.warm_start(w);
            }
            solver.solve(out);
        }));
        let solve_time = t1.elapsed();
        if let Err(panic) = solved {
            // The solver's internal state is unknown after a panic: set it up afresh next time.
            self.reset();
            sol.set_failed(
                Status::NumericalError,
                format!("solver panicked during solve: {}", panic_message(&panic)),
            );
            sol.setup_time = setup_time;
            sol.solve_time = solve_time;
            return Ok(());
        }
        let metrics = self.work.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
        std::mem::swap(&mut sol.x, &mut out.x);
        std::mem::swap(&mut sol.y, &mut out.y);
        std::mem::swap(&mut sol.z, &mut out.z);
        std::mem::swap(&mut sol.z_box, &mut out.z_box);
        std::mem::swap(&mut sol.message, &mut out.message);
        sol.status = out.status.unwrap_or(Status::NumericalError);
        sol.iterations = out.iterations;
        sol.factorizations = out.factorizations;
        sol.setup_time = setup_time;
        sol.solve_time = solve_time;
        sol.metrics = metrics;
        Ok(())
    }

    fn reset(&mut self) {
        self.set_up = false;
        self.pattern = None;
    }
}

/// Solves one problem with a fresh setup.
pub fn solve_once(
    solver: Box<dyn Solver>,
    qp: &Qp,
    settings: &Settings,
) -> Result<Solution, SolverError> {
    Runner::new(solver, settings.clone()).solve(qp, None)
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}
