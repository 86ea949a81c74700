//! The records of `hqpbench sequences`: what a run was asked for, one replayed tick, one rollout
//! tick, one finished rollout — written by the command, read by its report.

use serde::{Deserialize, Serialize};

/// The three ways a solver meets the next QP of a sequence.
pub const MODES: [&str; 3] = ["cold", "hot", "warm"];

/// What a run was asked for (`OUT/sequences.json`): a resumed run must ask for the same.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Scenario.
    pub scenario: String,
    /// Ticks asked for.
    pub steps: usize,
    /// Profile name.
    pub tol: String,
    /// Reference solver of the replay.
    pub reference: String,
    /// Contact model.
    pub contact_model: String,
    /// Time limit (s).
    pub time_limit_s: f64,
}

/// One replayed tick of one solver in one mode (`replay.csv`, `peers_replay.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReplayRow {
    /// Solver.
    pub solver: String,
    /// `cold`, `hot` or `warm`.
    pub mode: String,
    /// Tick.
    pub tick: usize,
    /// Status.
    pub status: String,
    /// Success at the profile (status solved and the metrics within tolerance).
    pub success: bool,
    /// Iterations.
    pub iterations: u32,
    /// Setup (or update) time, µs.
    pub setup_us: f64,
    /// Solve time, µs.
    pub solve_us: f64,
    /// Setup plus solve, µs.
    pub total_us: f64,
    /// `suite`, `solver` or `wall`.
    pub clock: String,
    /// Metrics.
    pub primal_residual: Option<f64>,
    /// Metrics.
    pub dual_residual: Option<f64>,
    /// Metrics.
    pub duality_gap: Option<f64>,
    /// Objective.
    pub objective: Option<f64>,
    /// max |x − x_cold| / max(1, ‖x_cold‖∞) against the same solver's cold solve of the tick
    /// (hot and warm rows of built-in solvers whose cold and own solve both gave a point).
    pub x_rel_diff_cold: Option<f64>,
}

/// One rollout tick (`rollout.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RolloutRow {
    /// Solver.
    pub solver: String,
    /// Mode.
    pub mode: String,
    /// Tick.
    pub tick: usize,
    /// Status.
    pub status: String,
    /// Whether the controller could not use the solve (it kept the last torques).
    pub failed: bool,
    /// Iterations.
    pub iterations: u32,
    /// Setup (update) plus solve, µs.
    pub total_us: f64,
    /// ‖COM − target‖ (m).
    pub com_error: f64,
}

/// One finished rollout (`rollout_runs.jsonl`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RolloutRun {
    /// Solver.
    pub solver: String,
    /// Mode.
    pub mode: String,
    /// Steps simulated.
    pub steps_run: usize,
    /// Whether the robot fell.
    pub fell: bool,
    /// When.
    pub fell_at_s: Option<f64>,
    /// Ticks whose solve the controller could not use.
    pub failed_solves: usize,
    /// Longest run of them.
    pub longest_failure_streak: usize,
    /// RMS COM error (m).
    pub rms_com_error: f64,
    /// Whether the rollout's first QP is bit for bit the replay's first QP.
    pub first_qp_matches_replay: bool,
}
