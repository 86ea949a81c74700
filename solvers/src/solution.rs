//! Statuses, solutions and the per-solve record.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::Metrics;

/// How a solve ended. A status is not an error: bad input is a [`crate::QpError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Status {
    /// The solver reports an optimal point within its tolerances.
    Solved,
    /// The solver found a certificate that the constraints cannot be met.
    PrimalInfeasible,
    /// The solver found a certificate that the objective is unbounded below.
    DualInfeasible,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The time limit was reached first.
    TimeLimit,
    /// The solver failed (a factorisation broke down, a foreign solver crashed or rejected the
    /// problem, no progress was possible).
    NumericalError,
}

impl Status {
    /// Every status, in report order.
    pub const ALL: [Status; 6] = [
        Self::Solved,
        Self::PrimalInfeasible,
        Self::DualInfeasible,
        Self::MaxIterations,
        Self::TimeLimit,
        Self::NumericalError,
    ];

    /// The name used in JSON, CSV and reports (`"solved"`, `"primal_infeasible"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Solved => "solved",
            Self::PrimalInfeasible => "primal_infeasible",
            Self::DualInfeasible => "dual_infeasible",
            Self::MaxIterations => "max_iterations",
            Self::TimeLimit => "time_limit",
            Self::NumericalError => "numerical_error",
        }
    }

    /// Parses a name of [`Status::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == s)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a solver's `solve` hands back: the point, the multipliers and how it ended.
///
/// Multipliers follow the qpsolvers convention: `y` for `A x = b`, `z ≥ 0` for `G x ≤ h`,
/// `z_box` negative where a lower bound is active and positive at an upper bound, so that
/// `P x + q + Aᵀy + Gᵀz + z_box = 0` at the optimum.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SolverOutput {
    /// Primal point (`n`).
    pub x: Vec<f64>,
    /// Equality multipliers (`A` rows).
    pub y: Vec<f64>,
    /// Inequality multipliers (`G` rows).
    pub z: Vec<f64>,
    /// Bound multipliers (`n`).
    pub z_box: Vec<f64>,
    /// How it ended.
    pub status: Option<Status>,
    /// Iterations taken.
    pub iterations: u32,
    /// Numeric factorisations performed (0 where the solver does not say).
    pub factorizations: u32,
    /// A short explanation when the solver failed.
    pub message: Option<String>,
}

/// A solve as the suite records it: the solver's output, the times measured by the suite's
/// own clock around the solver's calls, and the metrics computed by the one metrics function.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Primal point.
    pub x: Vec<f64>,
    /// Equality multipliers.
    pub y: Vec<f64>,
    /// Inequality multipliers.
    pub z: Vec<f64>,
    /// Bound multipliers.
    pub z_box: Vec<f64>,
    /// How the solve ended.
    pub status: Status,
    /// Iterations.
    pub iterations: u32,
    /// Numeric factorisations (0 where unknown).
    pub factorizations: u32,
    /// Time of the setup call (or of the numeric update when the pattern was reused).
    pub setup_time: Duration,
    /// Time of the solve call.
    pub solve_time: Duration,
    /// Optimality metrics of `(x, y, z, z_box)`.
    pub metrics: Metrics,
    /// Why the solver failed, when it says.
    pub message: Option<String>,
}

impl SolverOutput {
    /// Copies `other` into this output's buffers (reused: nothing is allocated once the sizes
    /// are reached).
    pub fn copy_from(&mut self, other: &SolverOutput) {
        self.copy_all_but_message(other);
        self.message.clone_from(&other.message);
    }

    /// Copies everything of `other` but its message (for a caller that keeps message buffers
    /// of its own), reusing this output's buffers.
    pub fn copy_all_but_message(&mut self, other: &SolverOutput) {
        self.x.clone_from(&other.x);
        self.y.clone_from(&other.y);
        self.z.clone_from(&other.z);
        self.z_box.clone_from(&other.z_box);
        self.status = other.status;
        self.iterations = other.iterations;
        self.factorizations = other.factorizations;
    }

    /// The output of a solver asked to solve before it was set up.
    pub fn set_not_set_up(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.z_box.clear();
        self.status = Some(Status::NumericalError);
        self.iterations = 0;
        self.factorizations = 0;
        self.message = Some("solve called before setup".into());
    }
}

impl Solution {
    /// A solution without a point, to be filled by [`crate::Runner::solve_into`].
    pub fn empty() -> Self {
        let mut s = Self::failed(Status::NumericalError, String::new(), Duration::ZERO);
        s.message = None;
        s
    }

    /// Marks this solution as failed without a point (buffers kept).
    pub fn set_failed(&mut self, status: Status, message: String) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.z_box.clear();
        self.status = status;
        self.iterations = 0;
        self.factorizations = 0;
        self.metrics = Metrics::NONE;
        self.message = Some(message);
    }

    /// The record of a solve whose setup failed, for the places (benchmark rows, a controller's
    /// tick) that must count such a solve as a failure: status `numerical_error`, the error as
    /// the message (prefixed "setup error").
    pub fn setup_error(e: &crate::SolverError) -> Self {
        Self::failed(
            Status::NumericalError,
            format!("setup error: {e}"),
            Duration::ZERO,
        )
    }

    /// A failed solve without a point.
    pub fn failed(status: Status, message: impl Into<String>, setup_time: Duration) -> Self {
        Self {
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
            z_box: Vec::new(),
            status,
            iterations: 0,
            factorizations: 0,
            setup_time,
            solve_time: Duration::ZERO,
            metrics: Metrics::NONE,
            message: Some(message.into()),
        }
    }
}
