//! The chapter 4 controller: the hierarchy of table 4.2 over [q̈, λ], its structure built once
//! per contact set ([`WbcHqpBuilder`]) and refilled in place every tick, solved by the
//! lexicographic cascade (4.21) over any solver (which keeps each level's QP and runner across
//! ticks), the torques afterwards by RNEA with the contact forces as external forces. A
//! steady-state tick allocates nothing of its own.

use std::time::{Duration, Instant};

use dynamics::spatial::Force;
use dynamics::{Data, Model};
use solvers::hqp::{HqpCascade, HqpSolution};
use solvers::{Settings, SolverError, Status};

use super::{usable, Acceptance, BuiltInstance, Controller, ControllerKind, TickInput, TickResult};
use crate::corpus::Problem;
use crate::wbc_hqp::{torques_from_solution_into, WbcHqpBuilder, WbcHqpParams};
use crate::ProblemError;

/// The chapter 4 balance controller over the cascade of any solver.
pub struct WbcHqpController {
    model: Model,
    data: Data,
    cascade: HqpCascade,
    params: WbcHqpParams,
    solver: String,
    /// The structure of the contact set of the last tick.
    builder: Option<WbcHqpBuilder>,
    sol: HqpSolution,
    torques: Vec<f64>,
    /// The RNEA torques of the last solution, before they are checked.
    tau: Vec<f64>,
    fext: Vec<Force>,
    planned: Vec<f64>,
}

impl WbcHqpController {
    /// A controller for `model` with the cascade over `solver` and `settings` (the cascade's
    /// default Tikhonov term, [`solvers::hqp::DEFAULT_REGULARIZATION`]).
    pub fn new(
        model: &Model,
        solver: &str,
        settings: Settings,
        params: WbcHqpParams,
    ) -> Result<Self, SolverError> {
        Ok(Self::with_cascade(
            model,
            HqpCascade::new(solver, settings)?,
            params,
        ))
    }

    /// A controller over a cascade made elsewhere (another Tikhonov term, a solver factory).
    pub fn with_cascade(model: &Model, cascade: HqpCascade, params: WbcHqpParams) -> Self {
        let na = model.nv().saturating_sub(6);
        Self {
            model: model.clone(),
            data: Data::new(model),
            solver: cascade.solver_name().to_string(),
            cascade,
            params,
            builder: None,
            sol: HqpSolution::empty(),
            torques: vec![0.0; na],
            tau: vec![0.0; na],
            fext: vec![Force::zero(); model.nbodies()],
            planned: Vec::new(),
        }
    }
}

impl Controller for WbcHqpController {
    fn kind(&self) -> ControllerKind {
        ControllerKind::WbcHqp
    }

    fn solver(&self) -> &str {
        &self.solver
    }

    fn com_gains(&self) -> (f64, f64) {
        (self.params.kp_com, self.params.kv_com)
    }

    fn set_acceptance(&mut self, acceptance: Acceptance) -> bool {
        acceptance == Acceptance::Status
    }

    fn tick(&mut self, input: &TickInput) -> Result<TickResult<'_>, ProblemError> {
        let t0 = Instant::now();
        let mut update_time = Duration::ZERO;
        let current = matches!(&self.builder, Some(b) if b.contacts() == input.contacts);
        if !current {
            self.builder = Some(WbcHqpBuilder::new(
                &self.model,
                input.contacts,
                self.params.clone(),
            )?);
            update_time += t0.elapsed();
        }
        let builder = self.builder.as_mut().expect("made above");
        let t1 = Instant::now();
        builder.compute_terms(&self.model, &mut self.data, input.state)?;
        let t2 = Instant::now();
        let mut dynamics_time = t2 - t1;
        builder.write_values(input.state, input.refs)?;
        update_time += t2.elapsed();
        let builder = &*builder;
        let hqp = builder.hqp();
        self.cascade.solve_into(hqp, &mut self.sol);
        let sol = &self.sol;
        // The cascade's time outside the solver calls is its refill of the level QPs.
        update_time += sol.wall_time.saturating_sub(sol.solver_time);
        let mut ok = sol.status == Status::Solved && usable(&sol.x, hqp.n());
        let mut message = None;
        self.planned.clear();
        if ok {
            let t3 = Instant::now();
            torques_from_solution_into(
                &self.model,
                &mut self.data,
                input.state,
                input.contacts,
                &sol.x,
                &mut self.fext,
                &mut self.tau,
            )?;
            dynamics_time += t3.elapsed();
            if self.tau.iter().all(|v| v.is_finite()) {
                self.torques.copy_from_slice(&self.tau);
                self.planned
                    .extend_from_slice(&sol.x[builder.layout().nv..]);
            } else {
                ok = false;
                message = Some("the RNEA torques are not finite".to_string());
            }
        }
        if !ok && message.is_none() {
            message = sol.levels.iter().find_map(|l| l.message.clone());
        }
        let instance = input.keep_instance.then(|| {
            let w = builder.instance();
            BuiltInstance {
                tasks: w.task_matrices(),
                problem: Problem::Hqp(w.hqp),
            }
        });
        Ok(TickResult {
            torques: &self.torques,
            status: sol.status,
            failed: !ok,
            accepted_unsolved: false,
            iterations: sol.iterations(),
            solve_time: sol.solver_time,
            solver_update_time: sol.levels.iter().map(|l| l.setup_time).sum(),
            dynamics_time,
            update_time,
            tick_time: t0.elapsed(),
            planned_forces: &self.planned,
            instance,
            message,
        })
    }
}
