//! Adapter for OSQP 1.x (crate `osqp` 1.0, OSQP 1.0.0; its QDLDL built from the sources in
//! `vendor/osqp-sys`, see the workspace's `[patch.crates-io]`).
//!
//! OSQP solves min ½xᵀPx + qᵀx s.t. l ≤ Cx ≤ u. The rows are those of the shared two-sided
//! layout ([`crate::layout`]): A (l = u = b), the rows of G with finite h (l = −∞, u = h), and
//! one identity row per variable with a finite bound (l = lb, u = ub); OSQP's multiplier of a row is positive at its upper side and negative at
//! its lower side, which is exactly the sign convention of z and z_box.
//!
//! Settings as OSQP 1.x names them: `eps_abs`/`eps_rel` from the common settings, `max_iter`,
//! `time_limit`, `warm_starting` (on by default in OSQP 1.x, which then starts each solve from
//! the last one's iterates; here it follows [`Settings::warm_start`], so a solve without a warm
//! start is a cold start, and a hot one — after an `update` — keeps the factorisation only),
//! `polishing` (off, OSQP's default; [`OsqpSolver::with_polishing`] turns it on, and the
//! message then says how it went). Statuses: `OSQP_SOLVED` → solved; `OSQP_SOLVED_INACCURATE`
//! (the relaxed tolerances met at the iteration limit) → max iterations, as the peers harness
//! maps it; the two infeasibilities, inaccurate or not → primal/dual infeasible; time limit;
//! `OSQP_NON_CVX` → numerical error. The crate asserts on OSQP's return codes; the [`crate::Runner`]
//! turns such a panic into a setup error or a numerical error.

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
    polishing: bool,
}

impl OsqpSolver {
    /// OSQP with its solution polishing on or off (off by default, as OSQP 1.x sets it).
    pub fn with_polishing(polishing: bool) -> Self {
        Self {
            polishing,
            ..Self::default()
        }
    }
}

struct State {
    qp: Qp,
    rows: Vec<Row>,
    stacked: Stacked,
    p_upper: CscMatrix,
    /// The constraint matrix OSQP holds (to skip unchanged updates).
    a_sent: CscMatrix,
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

fn settings_for(common: &Settings, polishing: bool) -> OsqpSettings {
    let mut s = OsqpSettings::default()
        .verbose(common.verbose)
        .polishing(polishing);
    if let Some(eps) = common.eps_abs {
        s = s.eps_abs(eps).eps_rel(common.eps_rel.unwrap_or(0.0));
    }
    if let Some(it) = common.max_iterations {
        s = s.max_iter(it);
    }
    if let Some(t) = common.time_limit {
        s = s.time_limit(Some(t));
    }
    s.warm_starting(common.warm_start)
}

/// Whether `new` holds other values than `old` (same pattern).
fn changed(old: &CscMatrix, new: &CscMatrix) -> bool {
    old.values() != new.values()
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
            &settings_for(settings, self.polishing),
        )
        .map_err(|e| SolverError::SetupFailed(format!("osqp: {e:?}")))?;
        self.state = Some(State {
            qp: qp.clone(),
            warm_x: vec![0.0; qp.n()],
            warm_y: vec![0.0; rows.len()],
            rows,
            a_sent: stacked.matrix.clone(),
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
        let p_upper = qp.p().upper_triangle();
        state.problem.update_lin_cost(qp.q());
        state.problem.update_bounds(&state.l, &state.u);
        // OSQP 1.x refactorises on every matrix update: only the matrices that changed are sent.
        if changed(&state.p_upper, &p_upper) {
            state.problem.update_P(to_osqp(&p_upper));
            state.p_upper = p_upper;
        }
        if changed(&state.a_sent, &state.stacked.matrix) {
            state.problem.update_A(to_osqp(&state.stacked.matrix));
            state.a_sent.clone_from(&state.stacked.matrix);
        }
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
        let (status, sol) = match &result {
            OsqpStatus::Solved(s) => (Status::Solved, Some(s)),
            OsqpStatus::SolvedInaccurate(s) => (Status::MaxIterations, Some(s)),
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
        out.message = match &result {
            OsqpStatus::SolvedInaccurate(_) => Some("osqp: OSQP_SOLVED_INACCURATE".into()),
            OsqpStatus::PrimalInfeasibleInaccurate(_) => {
                Some("osqp: OSQP_PRIMAL_INFEASIBLE_INACCURATE".into())
            }
            OsqpStatus::DualInfeasibleInaccurate(_) => {
                Some("osqp: OSQP_DUAL_INFEASIBLE_INACCURATE".into())
            }
            OsqpStatus::NonConvex(_) => Some("osqp: OSQP_NON_CVX".into()),
            OsqpStatus::Solved(s) if self.polishing => {
                Some(format!("osqp: polishing {:?}", s.polish_status()))
            }
            _ => None,
        };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::drifting_sequence;
    use crate::{Runner, ToleranceProfile};

    fn runner(warm: bool) -> Runner {
        let mut settings = Settings::for_profile(ToleranceProfile::Mid);
        settings.warm_start = warm;
        Runner::new(Box::new(OsqpSolver::default()), settings)
    }

    /// OSQP 1.x warm-starts every solve from the last one's iterates unless told not to. With
    /// `warm_start` off, a second solve of the same problem (an update: the factorisation and
    /// the adapted ρ kept) starts from zero again; from the solution it stops at once.
    #[test]
    fn cold_solves_after_an_update_start_cold_and_warm_ones_do_not() {
        let seq = drifting_sequence(12, 2, 3);
        let mut cold = runner(false);
        let first = cold.solve(&seq[0], None).unwrap();
        let again = cold.solve(&seq[0], None).unwrap();
        assert_eq!(first.status, Status::Solved);
        assert_eq!(again.status, Status::Solved);
        assert_eq!(cold.setups(), 1);
        let mut warm = runner(true);
        let sol = warm.solve(&seq[0], None).unwrap();
        assert_eq!(sol.iterations, first.iterations);
        let start = WarmStart::from_solution(&sol);
        let warmed = warm.solve(&seq[0], Some(&start)).unwrap();
        assert_eq!(warmed.status, Status::Solved);
        assert!(ToleranceProfile::Mid.success(warmed.status, &warmed.metrics));
        // OSQP checks termination every 25 iterations: a start at the solution ends at the
        // first check, a cold start cannot.
        assert_eq!(warmed.iterations, 25);
        assert!(
            again.iterations > 25,
            "cold re-solve took {}",
            again.iterations
        );
    }

    /// Updates with a changed q and h (matrices unchanged, so no refactorisation is sent)
    /// solve to the point of fresh setups within the profile's tolerance.
    #[test]
    fn updated_problems_solve_as_fresh_ones() {
        let seq = drifting_sequence(10, 4, 11);
        let mut hot = runner(false);
        for qp in &seq {
            let a = hot.solve(qp, None).unwrap();
            let b = runner(false).solve(qp, None).unwrap();
            assert!(ToleranceProfile::Mid.success(a.status, &a.metrics));
            assert!(ToleranceProfile::Mid.success(b.status, &b.metrics));
            let d =
                a.x.iter()
                    .zip(&b.x)
                    .map(|(u, v)| (u - v).abs())
                    .fold(0.0, f64::max);
            assert!(d < 1e-4, "hot and fresh differ by {d}");
        }
        assert_eq!(hot.setups(), 1);
    }

    #[test]
    fn infeasible_bounds_against_an_equality_are_primal_infeasible() {
        let p = CscMatrix::identity(2);
        let a = CscMatrix::from_rows(2, &[vec![1.0, 1.0]]).unwrap();
        let qp = Qp::builder(p, vec![0.0, 0.0])
            .equalities(a, vec![5.0])
            .bounds(vec![-1.0, -1.0], vec![1.0, 1.0])
            .build()
            .unwrap();
        let sol = runner(false).solve(&qp, None).unwrap();
        assert_eq!(sol.status, Status::PrimalInfeasible);
    }

    #[test]
    fn polishing_reports_its_outcome() {
        let seq = drifting_sequence(8, 1, 5);
        let settings = Settings::for_profile(ToleranceProfile::Mid);
        let mut r = Runner::new(Box::new(OsqpSolver::with_polishing(true)), settings);
        let sol = r.solve(&seq[0], None).unwrap();
        assert_eq!(sol.status, Status::Solved);
        let msg = sol.message.unwrap_or_default();
        assert!(msg.starts_with("osqp: polishing "), "{msg}");
    }
}
