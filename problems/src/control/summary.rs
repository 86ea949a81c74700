//! The outcome of a closed-loop run ([`Summary`]) and what the loop accumulates tick by tick
//! to write it ([`Accumulator`]).

use serde::{Deserialize, Serialize};

use super::TickRecord;

/// Mean, 99th percentile and maximum of a series.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

impl Stats {
    /// Of `values` (zeros when empty).
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        let mut v = values.to_vec();
        v.sort_by(|a, b| a.total_cmp(b));
        let rank = ((0.99 * v.len() as f64).ceil() as usize).clamp(1, v.len());
        Self {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            p99: v[rank - 1],
            max: v[v.len() - 1],
        }
    }
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario.
    pub scenario: String,
    /// The robot (the model's name; summaries written before robots could be chosen are the
    /// thesis humanoid's).
    #[serde(default = "thesis_robot")]
    pub robot: String,
    /// Controller.
    pub controller: String,
    /// Solver.
    pub solver: String,
    /// Contact model.
    pub contact_model: String,
    /// Friction set of the unilateral model.
    pub friction: String,
    /// COM reference mode.
    pub com_reference: String,
    /// The solver's tolerance profile as named on the command line (`hqpbench sim --tol`;
    /// `None` when the loop was run from code, whose settings the loop does not see).
    #[serde(default)]
    pub tolerance: Option<String>,
    /// Time step (s).
    pub dt: f64,
    /// Steps asked for.
    pub steps_requested: usize,
    /// Steps simulated.
    pub steps_run: usize,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Whether the robot fell (or the simulation broke down).
    pub fell: bool,
    /// When it first fell (s).
    pub fell_at_s: Option<f64>,
    /// Why (`com-height`, `base-tilt`, `simulation-error`).
    pub fall_reason: Option<String>,
    /// A simulation or controller error that stopped the run.
    pub error: Option<String>,
    /// Largest ‖COM − target‖ (m).
    pub max_com_error: f64,
    /// RMS of ‖COM − target‖ (m).
    pub rms_com_error: f64,
    /// Largest ‖linear momentum error‖ (kg m/s).
    pub max_linear_momentum_error: f64,
    /// Largest ‖angular momentum‖ error (kg m²/s).
    pub max_angular_momentum_error: f64,
    /// Ticks whose solve failed.
    pub failed_solves: usize,
    /// Longest run of consecutive failed solves.
    pub longest_failure_streak: usize,
    /// Ticks whose status was not `solved` but whose point was used on its residuals.
    #[serde(default)]
    pub accepted_unsolved: usize,
    /// Which solves were used: `status` or `residuals <tol>`.
    #[serde(default = "status_acceptance")]
    pub acceptance: String,
    /// Solver setup + solve time per tick (µs).
    pub solve_time_us: Stats,
    /// The solver's setup (numeric update) part of `solve_time_us` per tick (µs).
    #[serde(default)]
    pub solver_update_time_us: Stats,
    /// The controller's dynamics time per tick (µs; [`super::TickResult::dynamics_time`]).
    #[serde(default)]
    pub dynamics_time_us: Stats,
    /// The controller's problem-update time per tick (µs; [`super::TickResult::update_time`]).
    #[serde(default)]
    pub update_time_us: Stats,
    /// Controller tick time per tick (µs).
    pub tick_time_us: Stats,
    /// Simulator step time (µs).
    pub sim_time_us: Stats,
    /// Solver iterations per tick.
    pub iterations: Stats,
    /// Deepest penetration / largest anchor offset over the run (m).
    pub max_penetration: f64,
    /// Largest slip speed of a loaded contact (m/s).
    pub max_slip_speed: f64,
    /// Statuses other than `solved` and how often.
    pub failure_statuses: Vec<(String, usize)>,
}

fn status_acceptance() -> String {
    "status".into()
}

fn thesis_robot() -> String {
    "thesis-humanoid".into()
}

/// What a run accumulates tick by tick for its [`Summary`]: the per-tick series whose
/// [`Stats`] it reports, the sum of squared COM errors and the current failure streak.
#[derive(Default)]
pub(super) struct Accumulator {
    solve: Vec<f64>,
    tick: Vec<f64>,
    simt: Vec<f64>,
    iters: Vec<f64>,
    solver_update: Vec<f64>,
    dynamics_time: Vec<f64>,
    update: Vec<f64>,
    sq_err: f64,
    streak: usize,
}

impl Accumulator {
    /// Adds the simulated tick `rec` (momentum error `herr`, time step `dt`; the controller's
    /// solver-update, dynamics and problem-update times in µs) to `summary` and the series.
    pub(super) fn add(
        &mut self,
        summary: &mut Summary,
        rec: &TickRecord,
        herr: &[f64; 6],
        dt: f64,
        [solver_update_us, dynamics_us, update_us]: [f64; 3],
    ) {
        summary.steps_run = rec.step + 1;
        summary.duration_s = (rec.step + 1) as f64 * dt;
        summary.max_com_error = summary.max_com_error.max(rec.com_error);
        self.sq_err += rec.com_error * rec.com_error;
        let lin = (herr[3] * herr[3] + herr[4] * herr[4] + herr[5] * herr[5]).sqrt();
        let ang = (herr[0] * herr[0] + herr[1] * herr[1] + herr[2] * herr[2]).sqrt();
        summary.max_linear_momentum_error = summary.max_linear_momentum_error.max(lin);
        summary.max_angular_momentum_error = summary.max_angular_momentum_error.max(ang);
        if rec.failed {
            summary.failed_solves += 1;
            self.streak += 1;
            summary.longest_failure_streak = summary.longest_failure_streak.max(self.streak);
            let name = rec.status.name().to_string();
            match summary
                .failure_statuses
                .iter_mut()
                .find(|(n, _)| *n == name)
            {
                Some((_, c)) => *c += 1,
                None => summary.failure_statuses.push((name, 1)),
            }
        } else {
            self.streak = 0;
        }
        if rec.accepted_unsolved {
            summary.accepted_unsolved += 1;
        }
        summary.max_penetration = summary.max_penetration.max(rec.max_penetration);
        summary.max_slip_speed = summary.max_slip_speed.max(rec.max_slip_speed);
        self.solve.push(rec.solve_time_us);
        self.solver_update.push(solver_update_us);
        self.dynamics_time.push(dynamics_us);
        self.update.push(update_us);
        self.tick.push(rec.tick_time_us);
        self.simt.push(rec.sim_time_us);
        self.iters.push(f64::from(rec.iterations));
    }

    /// Writes the RMS COM error and the series' [`Stats`] into `summary`.
    pub(super) fn finish(self, summary: &mut Summary) {
        if summary.steps_run > 0 {
            summary.rms_com_error = (self.sq_err / summary.steps_run as f64).sqrt();
        }
        summary.solve_time_us = Stats::of(&self.solve);
        summary.solver_update_time_us = Stats::of(&self.solver_update);
        summary.dynamics_time_us = Stats::of(&self.dynamics_time);
        summary.update_time_us = Stats::of(&self.update);
        summary.tick_time_us = Stats::of(&self.tick);
        summary.sim_time_us = Stats::of(&self.simt);
        summary.iterations = Stats::of(&self.iters);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_use_the_nearest_rank_percentile() {
        let v: Vec<f64> = (1..=200).map(f64::from).collect();
        let s = Stats::of(&v);
        assert_eq!((s.mean, s.p99, s.max), (100.5, 198.0, 200.0));
        let s = Stats::of(&[3.0, 1.0, 2.0]);
        assert_eq!((s.mean, s.p99, s.max), (2.0, 3.0, 3.0));
        assert_eq!(Stats::of(&[]), Stats::default());
    }
}
