//! Phase 1: a feasible starting point, or a certificate that there is none.
//!
//! From a point x₀, the rows it violates are relaxed by one variable t ≥ 0 (the largest
//! violation) and the rows it satisfies are kept:
//!
//! ```text
//! minimise t   s.t.   cᵢᵀx − t ≤ rᵢ (violated at x₀),   cᵢᵀx ≤ rᵢ (satisfied),   −t ≤ 0,
//! ```
//!
//! a violated equality being split into its violated side (relaxed) and the other (kept).
//! (x₀, t₀ = largest violation) is feasible, so the active-set iteration applies (with the
//! proximal term ε/2‖(x, t) − (x_k, t_k)‖² and outer proximal iterations); it stops as
//! soon as t reaches zero. If instead the minimum t* is positive, the multipliers μ of the
//! optimum satisfy Σ μᵢ cᵢ = 0 and Σ μᵢ rᵢ = −t* < 0 with μ ≥ 0 on the inequalities: Farkas's
//! certificate that the original constraints are inconsistent. Kept rows preserve a warm
//! start's working set, so the feasible point found stays near it.

use super::certificates::farkas;
use super::data::{AsData, Kind, Row};
use super::working_set::{iterate, Budget, Inner, Phase, Work};
use super::{ActiveSetSettings, State};
use crate::Status;

/// Phase 1's rows and the maps between them and the phase-2 rows.
pub(crate) struct PhaseOne {
    /// Rows of the phase-1 problem (the last is −t ≤ 0).
    pub rows: Vec<Row>,
    /// Phase-2 row of each phase-1 row (`usize::MAX` for −t ≤ 0).
    pub source: Vec<usize>,
    /// Phase-1 row of the kept (unrelaxed) copy of each phase-2 row, when there is one.
    pub kept: Vec<usize>,
}

impl PhaseOne {
    /// Buffers for the phase-2 rows of `data`.
    pub fn new(data: &AsData) -> Self {
        let cap = 2 * data.rows.len() + 1;
        Self {
            rows: Vec::with_capacity(cap),
            source: Vec::with_capacity(cap),
            kept: vec![usize::MAX; data.rows.len()],
        }
    }

    /// Builds the rows at the point `work.v` (with `work.ax`, `work.gx` current); returns
    /// t₀, the largest violation (zero when the point is feasible within `tol`).
    pub fn build(&mut self, data: &AsData, work: &Work, tol: f64) -> f64 {
        self.rows.clear();
        self.source.clear();
        let mut t0: f64 = 0.0;
        for (k, row) in data.rows.iter().enumerate() {
            let r = data.rhs(row);
            let viol = data.value(row, &work.v, &work.ax, &work.gx) - r;
            let tol_k = tol * (1.0 + r.abs());
            self.kept[k] = usize::MAX;
            if row.equality && viol.abs() > tol_k {
                let s = viol.signum();
                self.push(
                    Row {
                        sign: s,
                        relaxed: true,
                        equality: false,
                        ..*row
                    },
                    k,
                );
                self.kept[k] = self.rows.len();
                self.push(
                    Row {
                        sign: -s,
                        relaxed: false,
                        equality: false,
                        ..*row
                    },
                    k,
                );
                t0 = t0.max(viol.abs());
            } else if !row.equality && viol > tol_k {
                self.push(
                    Row {
                        relaxed: true,
                        ..*row
                    },
                    k,
                );
                t0 = t0.max(viol);
            } else {
                self.kept[k] = self.rows.len();
                self.push(*row, k);
            }
        }
        self.push(
            Row {
                kind: Kind::TBound,
                sign: 1.0,
                relaxed: false,
                equality: false,
            },
            usize::MAX,
        );
        t0
    }

    fn push(&mut self, row: Row, source: usize) {
        self.rows.push(row);
        self.source.push(source);
    }

    /// Whether any row is relaxed (the start is infeasible).
    pub fn any_relaxed(&self) -> bool {
        self.rows.iter().any(|r| r.relaxed)
    }
}

/// Phase 1 from the point in `work` (phase-1 rows already built): on success `work` holds a
/// feasible point and the phase-2 working set.
pub(super) fn phase_one(
    state: &mut State,
    opts: &ActiveSetSettings,
    budget: &mut Budget,
    t0: f64,
) -> Result<(), (Status, &'static str)> {
    let State {
        data,
        factor,
        work,
        phase1,
        qp,
        out,
        tmp,
        ..
    } = &mut *state;
    let n = data.n;
    // Phase 1's Hessian is εI (ε the scaled proximal weight): long steps, few outer
    // iterations, and a displacement proportional to the violation.
    let weight = opts.proximal_weight;
    let phase = Phase::One { weight };
    // Working set: the kept copies of the current working rows.
    let current: Vec<usize> = work.w.clone();
    work.clear(phase1.rows.len());
    factor.reset(data, Some(weight));
    work.v[n] = t0;
    for &k in &current {
        let i = phase1.kept[k];
        if i != usize::MAX {
            work.add(data, factor, &phase1.rows, i, opts.dependence_tol);
        }
    }
    work.center.copy_from_slice(&work.v);
    let mut outcome = Err((Status::NumericalError, "phase 1 did not converge"));
    for _ in 0..opts.max_proximal_iterations {
        match iterate(data, factor, &phase1.rows, work, phase, opts, budget) {
            Inner::Feasible => {
                outcome = Ok(());
                break;
            }
            Inner::Optimal => {
                if work.v[n] <= opts.feasibility_tol {
                    outcome = Ok(());
                    break;
                }
                if farkas(
                    data,
                    qp,
                    &phase1.rows,
                    work,
                    out,
                    tmp,
                    opts.infeasibility_tol,
                ) {
                    return Err((Status::PrimalInfeasible, ""));
                }
                work.center.copy_from_slice(&work.v);
                budget.iterations += 1;
            }
            Inner::MaxIterations => return Err((Status::MaxIterations, "")),
            Inner::TimeLimit => return Err((Status::TimeLimit, "")),
            Inner::Failed => return Err((Status::NumericalError, "phase 1 step is not finite")),
        }
    }
    outcome?;
    // Phase 2's working set: the equalities, then the phase-1 working inequalities.
    let current: Vec<usize> = work.w.iter().map(|&i| phase1.source[i]).collect();
    work.clear(data.rows.len());
    factor.reset(data, None);
    for k in 0..data.n_equalities {
        work.add(data, factor, &data.rows, k, opts.dependence_tol);
    }
    for k in current {
        if k != usize::MAX && !data.rows[k].equality && !work.in_w[k] {
            work.add(data, factor, &data.rows, k, opts.dependence_tol);
        }
    }
    Ok(())
}
