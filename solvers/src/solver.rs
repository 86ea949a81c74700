//! The interface every solver implements, and the clock that times them all the same way.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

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
        let some = |v: &Vec<f64>| (!v.is_empty()).then(|| v.clone());
        Self {
            x: some(&s.x),
            y: some(&s.y),
            z: some(&s.z),
            z_box: some(&s.z_box),
        }
    }
}

/// A QP solver: set up once for a problem structure, then solved many times.
///
/// `setup` does everything that depends only on the sparsity pattern and the data of the
/// first problem (conversion, scaling, symbolic factorisation). `update` loads the numbers of a
/// problem with the same structure ([`Qp::same_structure`]), reusing the symbolic work.
/// `solve` runs the method. The suite times these calls itself (see [`Runner`]): a solver
/// must not do its work outside them.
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

    /// Solves the problem set up (or updated) last.
    fn solve(&mut self) -> SolverOutput;
}

/// Runs a solver over one problem or a sequence, timing `setup`/`update` and `solve` with the
/// suite's clock and judging every result with the one metrics function.
///
/// Foreign code that panics is caught and reported as [`Status::NumericalError`].
pub struct Runner {
    solver: Box<dyn Solver>,
    settings: Settings,
    current: Option<Qp>,
    work: MetricsWork,
}

impl Runner {
    /// A runner for `solver` with `settings`.
    pub fn new(solver: Box<dyn Solver>, settings: Settings) -> Self {
        Self {
            solver,
            settings,
            current: None,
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

    /// Solves `qp`. When the previous problem had the same structure the solver's `update` is
    /// used (its time is reported as setup time), otherwise `setup`.
    pub fn solve(&mut self, qp: &Qp, warm: Option<&WarmStart>) -> Solution {
        let reuse = self.current.as_ref().is_some_and(|c| c.same_structure(qp));
        let t0 = Instant::now();
        let set = catch_unwind(AssertUnwindSafe(|| {
            if reuse {
                match self.solver.update(qp) {
                    Err(SolverError::PatternMismatch) => self.solver.setup(qp, &self.settings),
                    other => other,
                }
            } else {
                self.solver.setup(qp, &self.settings)
            }
        }));
        let setup_time = t0.elapsed();
        match set {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                self.current = None;
                return Solution::failed(Status::NumericalError, e.to_string(), setup_time);
            }
            Err(panic) => {
                self.current = None;
                return Solution::failed(
                    Status::NumericalError,
                    format!("solver panicked during setup: {}", panic_message(&panic)),
                    setup_time,
                );
            }
        }
        self.current = Some(qp.clone());
        let t1 = Instant::now();
        let out = catch_unwind(AssertUnwindSafe(|| {
            if let (true, Some(w)) = (self.settings.warm_start, warm) {
                self.solver.warm_start(w);
            }
            self.solver.solve()
        }));
        let solve_time = t1.elapsed();
        let out = match out {
            Ok(o) => o,
            Err(panic) => {
                // The solver's internal state is unknown after a panic: set it up afresh next time.
                self.current = None;
                let mut s = Solution::failed(
                    Status::NumericalError,
                    format!("solver panicked during solve: {}", panic_message(&panic)),
                    setup_time,
                );
                s.solve_time = solve_time;
                return s;
            }
        };
        self.judge(qp, out, setup_time, solve_time)
    }

    fn judge(
        &mut self,
        qp: &Qp,
        out: SolverOutput,
        setup_time: Duration,
        solve_time: Duration,
    ) -> Solution {
        let status = out.status.unwrap_or(Status::NumericalError);
        let metrics = self.work.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
        Solution {
            x: out.x,
            y: out.y,
            z: out.z,
            z_box: out.z_box,
            status,
            iterations: out.iterations,
            factorizations: out.factorizations,
            setup_time,
            solve_time,
            metrics,
            message: out.message,
        }
    }
}

/// Solves one problem with a fresh setup.
pub fn solve_once(solver: Box<dyn Solver>, qp: &Qp, settings: &Settings) -> Solution {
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
