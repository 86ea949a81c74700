//! Adapter for the Clarabel interior point solver (crate `clarabel`).
//!
//! Clarabel solves min ½xᵀPx + qᵀx s.t. Cx + s = d, s ∈ K. The rows are those of the shared
//! one-sided layout ([`crate::layout`]): [A; fixed variables] in the zero cone and
//! [G (finite h); −lower bounds; upper bounds] in the non-negative cone, so that Clarabel's
//! multipliers are y, z and ±z_box directly.

use clarabel::algebra::CscMatrix as ClCsc;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::layout::{one_sided_rhs_into, scatter_duals, Row, RowLayout, Stacked};
use crate::{CscMatrix, Qp, Settings, Solver, SolverError, SolverOutput, Status};

/// Clarabel behind the [`Solver`] interface.
#[derive(Default)]
pub struct ClarabelSolver {
    state: Option<State>,
}

struct State {
    qp: Qp,
    /// The zero-cone rows, then the non-negative ones.
    rows: Vec<Row>,
    stacked: Stacked,
    p_upper: CscMatrix,
    d: Vec<f64>,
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

/// The rows of the shared one-sided layout: equalities (A, fixed variables) in the zero cone,
/// inequalities (kept rows of G, then −lower and +upper bounds) in the non-negative cone, and
/// the size of the zero cone.
fn layout(qp: &Qp) -> (Vec<Row>, usize) {
    let l = RowLayout::new(qp);
    let mut rows = l.equality_rows();
    let zero = rows.len();
    rows.extend(l.inequality_rows());
    (rows, zero)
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
        let (rows, zero) = layout(qp);
        let stacked = Stacked::new(qp, &rows);
        let mut d = vec![0.0; rows.len()];
        one_sided_rhs_into(qp, &rows, &mut d);
        let p_upper = qp.p().upper_triangle();
        let mut cones = Vec::new();
        if zero > 0 {
            cones.push(SupportedConeT::ZeroConeT(zero));
        }
        if rows.len() > zero {
            cones.push(SupportedConeT::NonnegativeConeT(rows.len() - zero));
        }
        let solver = DefaultSolver::new(
            &to_clarabel(&p_upper),
            qp.q(),
            &to_clarabel(&stacked.matrix),
            &d,
            &cones,
            settings_for(settings)?,
        )
        .map_err(|e| SolverError::SetupFailed(format!("clarabel: {e}")))?;
        self.state = Some(State {
            qp: qp.clone(),
            rows,
            stacked,
            p_upper,
            d,
            solver,
        });
        Ok(())
    }

    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        let state = self.state.as_mut().ok_or(SolverError::NotSetUp)?;
        if !state.qp.same_structure(qp) || !state.solver.is_data_update_allowed() {
            return Err(SolverError::PatternMismatch);
        }
        state.stacked.refill(qp);
        one_sided_rhs_into(qp, &state.rows, &mut state.d);
        // P's upper triangle keeps its pattern: its values in column order.
        let mut k = 0;
        let p = qp.p();
        let vals = state.p_upper.values_mut();
        for j in 0..p.ncols() {
            for t in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                if p.row_idx()[t] <= j {
                    vals[k] = p.values()[t];
                    k += 1;
                }
            }
        }
        let s = &mut state.solver;
        s.update_P(&state.p_upper.values().to_vec())
            .and_then(|_| s.update_q(&qp.q().to_vec()))
            .and_then(|_| s.update_A(&state.stacked.matrix.values().to_vec()))
            .and_then(|_| s.update_b(&state.d))
            .map_err(|_| SolverError::PatternMismatch)?;
        state
            .qp
            .copy_values_from(qp)
            .map_err(|_| SolverError::PatternMismatch)?;
        Ok(())
    }

    fn solve(&mut self, out: &mut SolverOutput) {
        let Some(state) = self.state.as_mut() else {
            out.set_not_set_up();
            return;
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
        out.x.clone_from(&sol.x);
        out.status = Some(status);
        out.iterations = sol.iterations;
        out.factorizations = 0;
        out.message =
            (status == Status::NumericalError).then(|| format!("clarabel: {:?}", sol.status));
        let qp = &state.qp;
        out.y.resize(qp.n_eq(), 0.0);
        out.z.resize(qp.n_ineq(), 0.0);
        out.z_box.resize(qp.n(), 0.0);
        scatter_duals(
            &state.rows,
            &sol.z,
            |_, _| 1.0,
            &mut out.y,
            &mut out.z,
            &mut out.z_box,
        );
    }
}
