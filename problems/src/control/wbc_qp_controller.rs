//! The chapter 3 controller: the elastic whole-body QP (3.31) built every tick, solved by one
//! [`Runner`] (so that the symbolic work of the solver is reused from tick to tick, the
//! structure being the same), the torques read from its solution.

use std::time::Instant;

use dynamics::{Data, Model};
use solvers::{solver_by_name, Runner, Settings, Solver, SolverError, Status, WarmStart};

use super::{usable, Acceptance, BuiltInstance, Controller, ControllerKind, TickInput, TickResult};
use crate::corpus::Problem;
use crate::wbc_qp::{build_wbc_qp, WbcQpParams};
use crate::ProblemError;

/// The chapter 3 balance controller over any solver.
pub struct WbcQpController {
    model: Model,
    data: Data,
    runner: Runner,
    params: WbcQpParams,
    solver: String,
    torques: Vec<f64>,
    warm: Option<WarmStart>,
    acceptance: Acceptance,
}

impl WbcQpController {
    /// A controller for `model` solving with `solver` (see [`solvers::SOLVER_NAMES`]) and
    /// `settings`; with `settings.warm_start` each solve starts from the previous tick's
    /// solution.
    pub fn new(
        model: &Model,
        solver: &str,
        settings: Settings,
        params: WbcQpParams,
    ) -> Result<Self, SolverError> {
        Ok(Self::with_solver(
            model,
            solver_by_name(solver)?,
            settings,
            params,
        ))
    }

    /// A controller over a solver made elsewhere (a solver with its own settings, a wrapper).
    pub fn with_solver(
        model: &Model,
        solver: Box<dyn Solver>,
        settings: Settings,
        params: WbcQpParams,
    ) -> Self {
        let name = solver.name().to_string();
        Self {
            model: model.clone(),
            data: Data::new(model),
            runner: Runner::new(solver, settings),
            params,
            solver: name,
            torques: vec![0.0; model.nv().saturating_sub(6)],
            warm: None,
            acceptance: Acceptance::Status,
        }
    }
}

impl Controller for WbcQpController {
    fn kind(&self) -> ControllerKind {
        ControllerKind::WbcQp
    }

    fn solver(&self) -> &str {
        &self.solver
    }

    fn com_gains(&self) -> (f64, f64) {
        (self.params.kp_com, self.params.kv_com)
    }

    fn set_acceptance(&mut self, acceptance: Acceptance) -> bool {
        self.acceptance = acceptance;
        true
    }

    fn tick(&mut self, input: &TickInput) -> Result<TickResult, ProblemError> {
        let t0 = Instant::now();
        let w = build_wbc_qp(
            &self.model,
            &mut self.data,
            input.state,
            input.contacts,
            input.refs,
            &self.params,
        )?;
        let sol = self
            .runner
            .solve(&w.qp, self.warm.as_ref())
            .unwrap_or_else(|e| solvers::Solution::setup_error(&e));
        let solved = sol.status == Status::Solved;
        let close = match self.acceptance {
            Acceptance::Status => false,
            Acceptance::Residuals(tol) => {
                let m = &sol.metrics;
                m.primal_residual <= tol
                    && m.dual_residual <= tol
                    && m.duality_gap <= tol * m.objective.abs().max(1.0)
            }
        };
        let ok = (solved || close) && usable(&sol.x, w.qp.n());
        let mut planned = Vec::new();
        if ok {
            self.torques.copy_from_slice(w.layout.torques(&sol.x));
            planned = w.layout.forces(&sol.x).to_vec();
            self.warm = Some(WarmStart::from_solution(&sol));
        } else {
            self.warm = None;
        }
        let instance = input.keep_instance.then(|| BuiltInstance {
            problem: Problem::Qp(w.qp.clone()),
            tasks: w.tasks.clone(),
        });
        Ok(TickResult {
            torques: self.torques.clone(),
            status: sol.status,
            failed: !ok,
            accepted_unsolved: ok && !solved,
            iterations: sol.iterations,
            solve_time: sol.setup_time + sol.solve_time,
            tick_time: t0.elapsed(),
            planned_forces: planned,
            instance,
            message: if ok { None } else { sol.message },
        })
    }
}
