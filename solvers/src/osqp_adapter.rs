//! Adapter for OSQP 0.6 (crate `osqp`).
//!
//! OSQP solves min ½xᵀPx + qᵀx s.t. l ≤ Cx ≤ u. The rows are stacked as A (l = u = b), the rows
//! of G with finite h (l = −∞, u = h), and one identity row per variable with a finite bound
//! (l = lb, u = ub); OSQP's multiplier of a row is positive at its upper side and negative at
//! its lower side, which is exactly the sign convention of z and z_box.

use osqp::{CscMatrix as OsqpCsc, Problem, Settings as OsqpSettings, Status as OsqpStatus};
use std::borrow::Cow;

use crate::stacking::{scatter_duals, stack, Row};
use crate::{CscMatrix, Qp, Settings, Solver, SolverError, SolverOutput, Status, WarmStart};

/// OSQP's own infinity.
const OSQP_INFTY: f64 = 1e30;

/// OSQP behind the [`Solver`] interface.
#[derive(Default)]
pub struct OsqpSolver {
    state: Option<State>,
    warm: Option<(Vec<f64>, Vec<f64>)>,
}

struct State {
    qp: Qp,
    rows: Vec<Row>,
    problem: Problem,
}

fn to_osqp(m: &CscMatrix) -> OsqpCsc<'static> {
    OsqpCsc {
        nrows: m.nrows(),
        ncols: m.ncols(),
        indptr: Cow::Owned(m.col_ptr().to_vec()),
        indices: Cow::Owned(m.row_idx().to_vec()),
        data: Cow::Owned(m.values().to_vec()),
    }
}

fn clamp(v: f64) -> f64 {
    v.clamp(-OSQP_INFTY, OSQP_INFTY)
}

/// Rows and their lower and upper sides.
fn layout(qp: &Qp) -> (Vec<Row>, Vec<f64>, Vec<f64>) {
    let mut rows = Vec::new();
    let mut l = Vec::new();
    let mut u = Vec::new();
    for i in 0..qp.n_eq() {
        rows.push(Row::Eq(i));
        l.push(qp.b()[i]);
        u.push(qp.b()[i]);
    }
    for i in 0..qp.n_ineq() {
        if qp.h()[i].is_finite() {
            rows.push(Row::Ineq(i));
            l.push(-OSQP_INFTY);
            u.push(qp.h()[i]);
        }
    }
    for i in 0..qp.n() {
        if qp.lb()[i].is_finite() || qp.ub()[i].is_finite() {
            rows.push(Row::Bound { var: i, sign: 1.0 });
            l.push(clamp(qp.lb()[i]));
            u.push(clamp(qp.ub()[i]));
        }
    }
    (rows, l, u)
}

fn settings_for(common: &Settings) -> OsqpSettings {
    let mut s = OsqpSettings::default().verbose(common.verbose);
    if let Some(eps) = common.eps_abs {
        s = s.eps_abs(eps).eps_rel(common.eps_rel.unwrap_or(0.0));
    }
    if let Some(it) = common.max_iterations {
        s = s.max_iter(it);
    }
    if let Some(t) = common.time_limit {
        s = s.time_limit(Some(t));
    }
    s.warm_start(common.warm_start)
}

impl Solver for OsqpSolver {
    fn name(&self) -> &'static str {
        "osqp"
    }

    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        settings.validate()?;
        self.state = None;
        self.warm = None;
        let (rows, l, u) = layout(qp);
        let c = stack(qp, &rows);
        let problem = Problem::new(
            to_osqp(&qp.p().upper_triangle()),
            qp.q(),
            to_osqp(&c),
            &l,
            &u,
            &settings_for(settings),
        )
        .map_err(|e| SolverError::SetupFailed(format!("osqp: {e:?}")))?;
        self.state = Some(State {
            qp: qp.clone(),
            rows,
            problem,
        });
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) {
            return Err(SolverError::PatternMismatch);
        }
        let (rows, l, u) = layout(qp);
        let c = stack(qp, &rows);
        let p = state.problem_update(qp, &c, &l, &u);
        state.qp = qp.clone();
        state.rows = rows;
        p
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        let Some(state) = self.state.as_ref() else {
            return false;
        };
        let qp = &state.qp;
        let Some(x) = start.x.as_ref().filter(|x| x.len() == qp.n()) else {
            return false;
        };
        let pick = |v: &Option<Vec<f64>>, i: usize| {
            v.as_ref().and_then(|v| v.get(i).copied()).unwrap_or(0.0)
        };
        let y = state
            .rows
            .iter()
            .map(|r| match *r {
                Row::Eq(i) => pick(&start.y, i),
                Row::Ineq(i) => pick(&start.z, i),
                Row::Bound { var, .. } => pick(&start.z_box, var),
            })
            .collect();
        self.warm = Some((x.clone(), y));
        true
    }

    fn solve(&mut self) -> SolverOutput {
        let Some(state) = self.state.as_mut() else {
            return SolverOutput {
                status: Some(Status::NumericalError),
                message: Some("solve called before setup".into()),
                ..SolverOutput::default()
            };
        };
        if let Some((x, y)) = self.warm.take() {
            state.problem.warm_start(&x, &y);
        }
        let qp = &state.qp;
        let rows = &state.rows;
        let result = state.problem.solve();
        let iterations = result.iter();
        let mut out = SolverOutput {
            iterations,
            ..SolverOutput::default()
        };
        let (status, sol) = match &result {
            OsqpStatus::Solved(s) => (Status::Solved, Some(s)),
            OsqpStatus::SolvedInaccurate(s) => (Status::NumericalError, Some(s)),
            OsqpStatus::MaxIterationsReached(s) => (Status::MaxIterations, Some(s)),
            OsqpStatus::TimeLimitReached(s) => (Status::TimeLimit, Some(s)),
            OsqpStatus::PrimalInfeasible(_) | OsqpStatus::PrimalInfeasibleInaccurate(_) => {
                (Status::PrimalInfeasible, None)
            }
            OsqpStatus::DualInfeasible(_) | OsqpStatus::DualInfeasibleInaccurate(_) => {
                (Status::DualInfeasible, None)
            }
            _ => (Status::NumericalError, None),
        };
        if let OsqpStatus::SolvedInaccurate(_) = result {
            out.message = Some("osqp: solved inaccurate".into());
        }
        match sol {
            Some(s) => {
                out.x = s.x().to_vec();
                scatter_duals(qp, rows, s.y(), &mut out);
            }
            None => {
                out.x = vec![0.0; qp.n()];
                scatter_duals(qp, rows, &[], &mut out);
            }
        }
        out.status = Some(status);
        out
    }
}

impl State {
    fn problem_update(
        &mut self,
        qp: &Qp,
        c: &CscMatrix,
        l: &[f64],
        u: &[f64],
    ) -> Result<(), SolverError> {
        self.problem.update_lin_cost(qp.q());
        self.problem.update_bounds(l, u);
        self.problem
            .update_P_A(to_osqp(&qp.p().upper_triangle()), to_osqp(c));
        Ok(())
    }
}
