//! The chapter 3 controller: the elastic whole-body QP (3.31), its structure built once per
//! contact set ([`WbcQpBuilder`]) and refilled in place every tick, solved by one [`Runner`]
//! (which takes each tick's problem as a numeric update of the same pattern), the torques read
//! from its solution. A steady-state tick allocates nothing of its own.

use std::time::{Duration, Instant};

use dynamics::{Data, Model};
use solvers::{solver_by_name, Runner, Settings, Solution, Solver, SolverError, Status, WarmStart};

use super::{usable, Acceptance, BuiltInstance, Controller, ControllerKind, TickInput, TickResult};
use crate::corpus::Problem;
use crate::wbc_qp::{WbcQpBuilder, WbcQpParams};
use crate::ProblemError;

/// The chapter 3 balance controller over any solver.
pub struct WbcQpController {
    model: Model,
    data: Data,
    runner: Runner,
    params: WbcQpParams,
    solver: String,
    /// The structure of the contact set of the last tick.
    builder: Option<WbcQpBuilder>,
    sol: Solution,
    warm: WarmStart,
    /// Whether `warm` holds the last tick's (good) solution.
    has_warm: bool,
    torques: Vec<f64>,
    planned: Vec<f64>,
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
            builder: None,
            sol: Solution::empty(),
            warm: WarmStart::default(),
            has_warm: false,
            torques: vec![0.0; model.nv().saturating_sub(6)],
            planned: Vec::new(),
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

    fn tick(&mut self, input: &TickInput) -> Result<TickResult<'_>, ProblemError> {
        let t0 = Instant::now();
        let mut update_time = Duration::ZERO;
        let current = matches!(&self.builder, Some(b) if b.contacts() == input.contacts);
        if !current {
            self.builder = Some(WbcQpBuilder::new(
                &self.model,
                input.contacts,
                self.params.clone(),
            )?);
            self.has_warm = false;
            update_time += t0.elapsed();
        }
        let builder = self.builder.as_mut().expect("made above");
        let t1 = Instant::now();
        builder.compute_terms(&self.model, &mut self.data, input.state, input.refs)?;
        let t2 = Instant::now();
        let dynamics_time = t2 - t1;
        builder.write_values(input.state, input.refs)?;
        update_time += t2.elapsed();
        let builder = &*builder;
        let qp = builder.qp();
        let warm = self.has_warm.then_some(&self.warm);
        if let Err(e) = self.runner.solve_into(qp, warm, &mut self.sol) {
            self.sol = Solution::setup_error(&e);
        }
        let sol = &self.sol;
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
        let ok = (solved || close) && usable(&sol.x, qp.n());
        let layout = builder.layout();
        self.planned.clear();
        if ok {
            self.torques.copy_from_slice(layout.torques(&sol.x));
            self.planned.extend_from_slice(layout.forces(&sol.x));
            self.warm.copy_from_solution(sol);
        }
        self.has_warm = ok;
        let instance = input.keep_instance.then(|| BuiltInstance {
            problem: Problem::Qp(qp.clone()),
            tasks: builder.tasks(),
        });
        Ok(TickResult {
            torques: &self.torques,
            status: sol.status,
            failed: !ok,
            accepted_unsolved: ok && !solved,
            iterations: sol.iterations,
            solve_time: sol.setup_time + sol.solve_time,
            solver_update_time: sol.setup_time,
            dynamics_time,
            update_time,
            tick_time: t0.elapsed(),
            planned_forces: &self.planned,
            instance,
            message: if ok { None } else { sol.message.clone() },
        })
    }
}
