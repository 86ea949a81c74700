//! Adapter for the Clarabel interior point solver (crate `clarabel`).
//!
//! Clarabel solves min ½xᵀPx + qᵀx s.t. Cx + s = d, s ∈ K. The rows are stacked as
//! [A; fixed variables] in the zero cone and [G (finite h); upper bounds; −lower bounds] in the
//! non-negative cone, so that Clarabel's multipliers are y, z and ±z_box directly.

use clarabel::algebra::CscMatrix as ClCsc;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::stacking::{scatter_duals, stack, Row};
use crate::{CscMatrix, Qp, Settings, Solver, SolverError, SolverOutput, Status};

/// Clarabel behind the [`Solver`] interface.
#[derive(Default)]
pub struct ClarabelSolver {
    state: Option<State>,
}

struct State {
    qp: Qp,
    rows: Vec<Row>,
    solver: DefaultSolver<f64>,
}

fn to_clarabel(m: &CscMatrix) -> ClCsc<f64> {
    ClCsc::new(
        m.nrows(),
        m.ncols(),
        m.col_ptr().to_vec(),
        m.row_idx().to_vec(),
        m.values().to_vec(),
    )
}

/// Rows and right-hand sides of the stacked problem, and the size of its zero cone.
fn layout(qp: &Qp) -> (Vec<Row>, Vec<f64>, usize) {
    let n = qp.n();
    let mut rows = Vec::new();
    let mut d = Vec::new();
    for i in 0..qp.n_eq() {
        rows.push(Row::Eq(i));
        d.push(qp.b()[i]);
    }
    for i in 0..n {
        if qp.lb()[i] == qp.ub()[i] {
            rows.push(Row::Bound { var: i, sign: 1.0 });
            d.push(qp.lb()[i]);
        }
    }
    let zero = rows.len();
    for i in 0..qp.n_ineq() {
        if qp.h()[i].is_finite() {
            rows.push(Row::Ineq(i));
            d.push(qp.h()[i]);
        }
    }
    for i in 0..n {
        if qp.ub()[i].is_finite() && qp.lb()[i] != qp.ub()[i] {
            rows.push(Row::Bound { var: i, sign: 1.0 });
            d.push(qp.ub()[i]);
        }
    }
    for i in 0..n {
        if qp.lb()[i].is_finite() && qp.lb()[i] != qp.ub()[i] {
            rows.push(Row::Bound { var: i, sign: -1.0 });
            d.push(-qp.lb()[i]);
        }
    }
    (rows, d, zero)
}

fn settings_for(common: &Settings) -> Result<DefaultSettings<f64>, SolverError> {
    let defaults = DefaultSettings::<f64>::default();
    let mut b = DefaultSettingsBuilder::<f64>::default();
    b.verbose(common.verbose);
    if let Some(eps) = common.eps_abs {
        b.tol_feas(eps)
            .tol_gap_abs(eps)
            .tol_gap_rel(common.eps_rel.unwrap_or(0.0));
        // Clarabel's infeasibility and KKT-ratio tests at the same scale.
        b.tol_ktratio(defaults.tol_ktratio.min(eps.max(1e-12)));
    }
    if let Some(it) = common.max_iterations {
        b.max_iter(it);
    }
    if let Some(t) = common.time_limit {
        b.time_limit(t.as_secs_f64());
    }
    b.build()
        .map_err(|e| SolverError::InvalidSettings(e.to_string()))
}

impl Solver for ClarabelSolver {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        settings.validate()?;
        self.state = None;
        let (rows, d, zero) = layout(qp);
        let c = stack(qp, &rows);
        let p = to_clarabel(&qp.p().upper_triangle());
        let mut cones = Vec::new();
        if zero > 0 {
            cones.push(SupportedConeT::ZeroConeT(zero));
        }
        if rows.len() > zero {
            cones.push(SupportedConeT::NonnegativeConeT(rows.len() - zero));
        }
        let solver = DefaultSolver::new(
            &p,
            qp.q(),
            &to_clarabel(&c),
            &d,
            &cones,
            settings_for(settings)?,
        )
        .map_err(|e| SolverError::SetupFailed(format!("clarabel: {e}")))?;
        self.state = Some(State {
            qp: qp.clone(),
            rows,
            solver,
        });
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) || !state.solver.is_data_update_allowed() {
            return Err(SolverError::PatternMismatch);
        }
        let (rows, d, _) = layout(qp);
        let c = stack(qp, &rows);
        let p = qp.p().upper_triangle();
        let s = &mut state.solver;
        s.update_P(&p.values().to_vec())
            .and_then(|_| s.update_q(&qp.q().to_vec()))
            .and_then(|_| s.update_A(&c.values().to_vec()))
            .and_then(|_| s.update_b(&d))
            .map_err(|_| SolverError::PatternMismatch)?;
        state.qp = qp.clone();
        state.rows = rows;
        Ok(())
    }

    fn solve(&mut self) -> SolverOutput {
        let Some(state) = self.state.as_mut() else {
            return SolverOutput {
                status: Some(Status::NumericalError),
                message: Some("solve called before setup".into()),
                ..SolverOutput::default()
            };
        };
        state.solver.solve();
        let sol = &state.solver.solution;
        let status = match sol.status {
            SolverStatus::Solved => Status::Solved,
            SolverStatus::PrimalInfeasible => Status::PrimalInfeasible,
            SolverStatus::DualInfeasible => Status::DualInfeasible,
            SolverStatus::MaxIterations => Status::MaxIterations,
            SolverStatus::MaxTime => Status::TimeLimit,
            // "Almost" results are not solved at the requested tolerance.
            _ => Status::NumericalError,
        };
        let mut out = SolverOutput {
            x: sol.x.clone(),
            status: Some(status),
            iterations: sol.iterations,
            message: (status == Status::NumericalError)
                .then(|| format!("clarabel: {:?}", sol.status)),
            ..SolverOutput::default()
        };
        scatter_duals(&state.qp, &state.rows, &sol.z, &mut out);
        out
    }
}
