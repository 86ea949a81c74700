//! Closed-loop balance control: the chapter 3 and chapter 4 controllers over any solver, the
//! scenarios of DESIGN.md, and the loop that runs a controller against the contact simulator
//! of the dynamics crate ([`dynamics::sim`]).
//!
//! - [`Controller`]: one control tick — fill the instance's values at the simulated state into
//!   the structure built once for the contact set ([`crate::wbc_qp::WbcQpBuilder`],
//!   [`crate::wbc_hqp::WbcHqpBuilder`]), solve it, turn the solution into joint torques; a
//!   steady-state tick allocates nothing ([`TickResult`] borrows the controller's buffers). A
//!   failed solve keeps the last torques and is counted. Implementations: [`WbcQpController`]
//!   (chapter 3, (3.31) through one [`solvers::Runner`]) and [`WbcHqpController`] (chapter 4,
//!   table 4.2 through the [`solvers::hqp::HqpCascade`], torques by RNEA).
//! - [`Scenario`]: the world, pushes, references and initial state of `ch3-0` … `ch4-4`
//!   ([`scenario`], [`SCENARIO_NAMES`]).
//! - [`run_closed_loop`]: the loop, one controller tick per simulation step, a [`TickRecord`]
//!   per tick and a [`Summary`] at the end (fall, COM error, failed solves, timing).
//! - [`SeriesWriter`]: the CSV time series, written as the run goes.
//! - [`corpus_from_sim`]: the instances met along a run, as a corpus.

mod capture;
mod closed_loop;
mod corpus;
mod scenarios;
mod series;
mod summary;
mod wbc_hqp_controller;
mod wbc_qp_controller;

pub use capture::{CaptureReference, CaptureRequest, CaptureSettings};
pub use closed_loop::{
    run_closed_loop, ContactModelKind, KeptInstance, RunOptions, TickObserver, TickRecord,
};
pub use corpus::corpus_from_sim;
pub use scenarios::{
    scenario, scenario_for_robot, single_leg_posture, single_leg_posture_from, ComReference,
    Scenario, SCENARIO_NAMES,
};
pub use series::SeriesWriter;
pub use summary::{Stats, Summary};
pub use wbc_hqp_controller::WbcHqpController;
pub use wbc_qp_controller::WbcQpController;

use std::time::Duration;

use serde::{Deserialize, Serialize};
use solvers::{CscMatrix, Settings, SolverError, Status};

use crate::corpus::{Family, Problem};
use crate::wbc_qp::BalanceReferences;
use crate::{ContactSet, ProblemError, RobotState};

/// The two balance controllers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Chapter 3: the elastic whole-body QP (3.31), torques from its solution.
    WbcQp,
    /// Chapter 4: the hierarchy of table 4.2, torques by RNEA.
    WbcHqp,
}

impl ControllerKind {
    /// Both controllers.
    pub const ALL: [Self; 2] = [Self::WbcQp, Self::WbcHqp];

    /// Command-line name (`wbc-qp`, `wbc-hqp`).
    pub fn name(self) -> &'static str {
        match self {
            Self::WbcQp => "wbc-qp",
            Self::WbcHqp => "wbc-hqp",
        }
    }

    /// Parses a name of [`ControllerKind::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The corpus family of its instances.
    pub fn family(self) -> Family {
        match self {
            Self::WbcQp => Family::WbcQp,
            Self::WbcHqp => Family::WbcHqp,
        }
    }

    /// Makes the controller for `model`, solving with the solver called `solver` (the HQP cascade
    /// over it for [`ControllerKind::WbcHqp`]) with `settings`, and the thesis's parameters.
    pub fn make(
        self,
        model: &dynamics::Model,
        solver: &str,
        settings: Settings,
    ) -> Result<Box<dyn Controller>, SolverError> {
        Ok(match self {
            Self::WbcQp => Box::new(WbcQpController::new(
                model,
                solver,
                settings,
                Default::default(),
            )?),
            Self::WbcHqp => Box::new(WbcHqpController::new(
                model,
                solver,
                settings,
                Default::default(),
            )?),
        })
    }
}

/// Which solves a controller uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acceptance {
    /// Only solves whose status is `solved` (the brief's rule: anything else is a failed solve
    /// and keeps the last torques).
    #[default]
    Status,
    /// Also a point whose status is not `solved` when the suite's own metrics of it are within
    /// `tol`: primal and dual residuals ≤ tol and duality gap ≤ tol · max(1, |objective|). For
    /// the wbc-qp controller only; the cascade does not hand back the point of a failed level,
    /// so the wbc-hqp controller always uses [`Acceptance::Status`].
    Residuals(f64),
}

/// What a controller is given at a tick.
pub struct TickInput<'a> {
    /// The simulated state.
    pub state: &'a RobotState,
    /// The contacts the controller assumes.
    pub contacts: &'a ContactSet,
    /// The references (COM, posture, contact accelerations).
    pub refs: &'a BalanceReferences,
    /// Simulated time (s).
    pub time: f64,
    /// Hand back the instance built at this tick ([`TickResult::instance`]).
    pub keep_instance: bool,
}

/// An instance a controller built, with its named task matrices (for the corpus's measured
/// properties).
#[derive(Clone, Debug)]
pub struct BuiltInstance {
    /// The QP or HQP.
    pub problem: Problem,
    /// Its task matrices, named.
    pub tasks: Vec<(String, CscMatrix)>,
}

/// What a controller tick gives. The torques and the planned forces are the controller's own
/// buffers, borrowed until the next tick: a steady-state tick allocates nothing (an instance
/// is only copied when asked for, a message only made on failure).
#[derive(Clone, Debug)]
pub struct TickResult<'a> {
    /// The torques to apply (actuated joints): the new ones, or the last good ones when the
    /// solve failed (zero before the first success).
    pub torques: &'a [f64],
    /// Status of the solve (for the cascade: `solved` when every level was, else the first
    /// failure's).
    pub status: Status,
    /// Whether this tick's solve failed (status not `solved`, or a point that is missing or not
    /// finite), so that the last torques were kept.
    pub failed: bool,
    /// Whether the solve's status was not `solved` but its point was used under
    /// [`Acceptance::Residuals`] (then `failed` is false).
    pub accepted_unsolved: bool,
    /// Iterations (summed over the cascade's levels).
    pub iterations: u32,
    /// Setup (or update) plus solve time of the solver calls, the suite's clock.
    pub solve_time: Duration,
    /// The solver's setup (or numeric update) part of `solve_time` (summed over the levels).
    pub solver_update_time: Duration,
    /// Computing the robot quantities at the state (M, h, J, J̇q̇, A_G, b_G; for the wbc-hqp
    /// controller also the RNEA torques of the solution).
    pub dynamics_time: Duration,
    /// Writing the instance's values into the held problem (for the wbc-hqp controller also the
    /// cascade's refill of its level QPs; building a structure, at the first tick or for a new
    /// contact set, counts here too).
    pub update_time: Duration,
    /// The whole tick: dynamics, problem update, solving, the torques.
    pub tick_time: Duration,
    /// The contact forces of the solution (3 per contact, world), empty when it failed.
    pub planned_forces: &'a [f64],
    /// The instance, when asked for.
    pub instance: Option<BuiltInstance>,
    /// The solver's message on failure.
    pub message: Option<String>,
}

/// A balance controller: one tick turns the simulated state into joint torques.
pub trait Controller {
    /// Which controller.
    fn kind(&self) -> ControllerKind;
    /// The solver's name.
    fn solver(&self) -> &str;
    /// The COM gains (k_p, k_v) of its momentum task (3.26), so that a moving COM reference can
    /// be fed forward (see [`ComReference::FollowSupport`]).
    fn com_gains(&self) -> (f64, f64);
    /// One tick. Errors only when the instance cannot be built (a state the model rejects);
    /// a failed solve is a [`TickResult`] with `failed` set.
    fn tick(&mut self, input: &TickInput) -> Result<TickResult<'_>, ProblemError>;
    /// Sets which solves are used; returns false when the controller only supports
    /// [`Acceptance::Status`] (the wbc-hqp controller).
    fn set_acceptance(&mut self, acceptance: Acceptance) -> bool;
}

/// Whether a solution point can be used: the right length and finite.
pub(crate) fn usable(x: &[f64], n: usize) -> bool {
    x.len() == n && x.iter().all(|v| v.is_finite())
}
