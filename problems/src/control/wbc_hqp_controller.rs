//! The chapter 4 controller: the hierarchy of table 4.2 built every tick over [q̈, λ], solved
//! by the lexicographic cascade (4.21) over any solver (one runner per level, kept across
//! ticks), the torques afterwards by RNEA with the contact forces as external forces.

use std::time::Instant;

use dynamics::{Data, Model};
use solvers::hqp::HqpCascade;
use solvers::{Settings, SolverError, Status};

use super::{usable, Acceptance, BuiltInstance, Controller, ControllerKind, TickInput, TickResult};
use crate::corpus::Problem;
use crate::wbc_hqp::{build_wbc_hqp, torques_from_solution, WbcHqpParams};
use crate::ProblemError;

/// The chapter 4 balance controller over the cascade of any solver.
pub struct WbcHqpController {
    model: Model,
    data: Data,
    cascade: HqpCascade,
    params: WbcHqpParams,
    solver: String,
    torques: Vec<f64>,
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
        Self {
            model: model.clone(),
            data: Data::new(model),
            solver: cascade.solver_name().to_string(),
            cascade,
            params,
            torques: vec![0.0; model.nv().saturating_sub(6)],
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

    fn tick(&mut self, input: &TickInput) -> Result<TickResult, ProblemError> {
        let t0 = Instant::now();
        let w = build_wbc_hqp(
            &self.model,
            &mut self.data,
            input.state,
            input.contacts,
            input.refs,
            &self.params,
        )?;
        let sol = self.cascade.solve(&w.hqp);
        let mut ok = sol.status == Status::Solved && usable(&sol.x, w.hqp.n());
        let mut planned = Vec::new();
        let mut message = sol.levels.iter().find_map(|l| l.message.clone());
        if ok {
            let (tau, _) = torques_from_solution(
                &self.model,
                &mut self.data,
                input.state,
                input.contacts,
                &sol.x,
            )?;
            if tau.iter().all(|v| v.is_finite()) {
                self.torques.copy_from_slice(&tau);
                planned = sol.x[w.layout.nv..].to_vec();
            } else {
                ok = false;
                message = Some("the RNEA torques are not finite".into());
            }
        }
        let instance = input.keep_instance.then(|| {
            let tasks = w.task_matrices();
            BuiltInstance {
                problem: Problem::Hqp(w.hqp.clone()),
                tasks,
            }
        });
        Ok(TickResult {
            torques: self.torques.clone(),
            status: sol.status,
            failed: !ok,
            accepted_unsolved: false,
            iterations: sol.iterations(),
            solve_time: sol.solver_time,
            tick_time: t0.elapsed(),
            planned_forces: planned,
            instance,
            message: if ok { None } else { message },
        })
    }
}
