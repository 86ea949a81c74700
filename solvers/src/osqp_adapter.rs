//! Adapter for OSQP 0.6 (crate `osqp`).
//!
//! OSQP solves min ½xᵀPx + qᵀx s.t. l ≤ Cx ≤ u. The rows are those of the shared two-sided
//! layout ([`crate::layout`]): A (l = u = b), the rows of G with finite h (l = −∞, u = h), and
//! one identity row per variable with a finite bound (l = lb, u = ub); OSQP's multiplier of a row is positive at its upper side and negative at
//! its lower side, which is exactly the sign convention of z and z_box.

use osqp::{CscMatrix as OsqpCsc, Problem, Settings as OsqpSettings, Status as OsqpStatus};
use std::borrow::Cow;

use crate::layout::{gather_duals, scatter_duals, two_sided_into, Row, RowLayout, Stacked};
use crate::{CscMatrix, Qp, Settings, Solver, SolverError, SolverOutput, Status, WarmStart};

/// OSQP's own infinity.
const OSQP_INFTY: f64 = 1e30;

/// OSQP behind the [`Solver`] interface.
#[derive(Default)]
pub struct OsqpSolver {
    state: Option<State>,
    has_warm: bool,
}

struct State {
    qp: Qp,
    rows: Vec<Row>,
    stacked: Stacked,
    p_upper: CscMatrix,
    l: Vec<f64>,
    u: Vec<f64>,
    warm_x: Vec<f64>,
    warm_y: Vec<f64>,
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

/// `v` when it has `len` entries.
fn fits(v: &Option<Vec<f64>>, len: usize) -> Option<&[f64]> {
    v.as_deref().filter(|v| v.len() == len)
}

/// The sides of the two-sided rows, infinities clamped to OSQP's.
fn sides(qp: &Qp, rows: &[Row], l: &mut [f64], u: &mut [f64]) {
    two_sided_into(qp, rows, l, u);
    for v in l.iter_mut().chain(u.iter_mut()) {
        *v = v.clamp(-OSQP_INFTY, OSQP_INFTY);
    }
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
        self.has_warm = false;
        let rows = RowLayout::new(qp).two_sided_rows();
        let stacked = Stacked::new(qp, &rows);
        let (mut l, mut u) = (vec![0.0; rows.len()], vec![0.0; rows.len()]);
        sides(qp, &rows, &mut l, &mut u);
        let p_upper = qp.p().upper_triangle();
        let problem = Problem::new(
            to_osqp(&p_upper),
            qp.q(),
            to_osqp(&stacked.matrix),
            &l,
            &u,
            &settings_for(settings),
        )
        .map_err(|e| SolverError::SetupFailed(format!("osqp: {e:?}")))?;
        self.state = Some(State {
            qp: qp.clone(),
            warm_x: vec![0.0; qp.n()],
            warm_y: vec![0.0; rows.len()],
            rows,
            stacked,
            p_upper,
            l,
            u,
            problem,
        });
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) {
            return Err(SolverError::PatternMismatch);
        }
        state.stacked.refill(qp);
        sides(qp, &state.rows, &mut state.l, &mut state.u);
        state.p_upper = qp.p().upper_triangle();
        state.problem.update_lin_cost(qp.q());
        state.problem.update_bounds(&state.l, &state.u);
        state
            .problem
            .update_P_A(to_osqp(&state.p_upper), to_osqp(&state.stacked.matrix));
        state
            .qp
            .copy_values_from(qp)
            .map_err(|_| SolverError::PatternMismatch)?;
        Ok(())
    }

    fn warm_start(&mut self, start: &WarmStart) -> bool {
        let Some(state) = self.state.as_mut() else {
            return false;
        };
        let qp = &state.qp;
        let Some(x) = start.x.as_ref().filter(|x| x.len() == qp.n()) else {
            return false;
        };
        let (y, z, zb) = (
            fits(&start.y, qp.n_eq()),
            fits(&start.z, qp.n_ineq()),
            fits(&start.z_box, qp.n()),
        );
        state.warm_x.copy_from_slice(x);
        // OSQP's multiplier of a bound row is z_box itself (its sign gives the side).
        gather_duals(&state.rows, y, z, zb, &mut state.warm_y);
        self.has_warm = true;
        true
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
        };
        if std::mem::take(&mut self.has_warm) {
            state.problem.warm_start(&state.warm_x, &state.warm_y);
        }
        let result = state.problem.solve();
        out.iterations = result.iter();
        out.factorizations = 0;
        out.message = None;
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
        let qp = &state.qp;
        out.y.resize(qp.n_eq(), 0.0);
        out.z.resize(qp.n_ineq(), 0.0);
        out.z_box.resize(qp.n(), 0.0);
        match sol {
            Some(s) => {
                out.x.clear();
                out.x.extend_from_slice(s.x());
                scatter_duals(
                    &state.rows,
                    s.y(),
                    |_, _| 1.0,
                    &mut out.y,
                    &mut out.z,
                    &mut out.z_box,
                );
            }
            None => {
                out.x.clear();
                out.x.resize(qp.n(), 0.0);
                scatter_duals(&[], &[], |_, _| 1.0, &mut out.y, &mut out.z, &mut out.z_box);
            }
        }
        out.status = Some(status);
    }
}
