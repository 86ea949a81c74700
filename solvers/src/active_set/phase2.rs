//! Phase 2: from a feasible point and working set, the active-set iteration on the problem's
//! objective with outer proximal iterations; the multipliers refined against the unregularised
//! problem and written back unscaled.

use std::time::Instant;

use super::certificates::unbounded_ray;
use super::data::{scatter, AsData};
use super::kkt::Factor;
use super::working_set::{iterate, Budget, Inner, Phase, Work};
use super::{ActiveSetSettings, State};
use crate::metrics::StopTest;
use crate::qp::norm_inf;
use crate::{Settings, SolverOutput, Status};

/// Phase 2 with outer proximal iterations, from the feasible point and working set in `work`.
pub(super) fn phase_two(
    state: &mut State,
    opts: &ActiveSetSettings,
    common: &Settings,
    target: &StopTest,
    budget: &mut Budget,
) -> (Status, &'static str) {
    let State {
        data,
        factor,
        work,
        qp,
        metrics,
        out,
        tmp,
        dlambda,
        ..
    } = &mut *state;
    let n = data.n;
    work.center[..n].copy_from_slice(&work.v[..n]);
    for outer in 0..opts.max_proximal_iterations {
        let changes = budget.changes;
        let inner = iterate(data, factor, &data.rows, work, Phase::Two, opts, budget);
        // Multipliers of the point reached, refined against the unregularised problem.
        refine_multipliers(data, factor, work, tmp, dlambda);
        write_point(data, work, out);
        let m = metrics.evaluate(qp, &out.x, &out.y, &out.z, &out.z_box);
        if common.verbose {
            let moved = (0..n).fold(0.0f64, |a, i| a.max((work.v[i] - work.center[i]).abs()));
            eprintln!(
                "active-set outer {outer:3} it {:6} |W| {:4} primal {:9.3e} dual {:9.3e} gap {:9.3e} move {moved:9.3e}",
                budget.iterations,
                work.w.len(),
                m.primal_residual,
                m.dual_residual,
                m.duality_gap
            );
        }
        match inner {
            Inner::Optimal | Inner::Feasible => {}
            Inner::MaxIterations => return (Status::MaxIterations, ""),
            Inner::TimeLimit => return (Status::TimeLimit, ""),
            Inner::Failed => return (Status::NumericalError, "the step is not finite"),
        }
        if target.accept(&m, metrics, qp, &out.y, &out.z) {
            return (Status::Solved, "");
        }
        if unbounded_ray(data, work, tmp, opts.infeasibility_tol) {
            // x − x_c is the ray: report it, normalised, with zero multipliers.
            let nd = (0..n).fold(0.0f64, |m, i| m.max((work.v[i] - work.center[i]).abs()));
            for i in 0..n {
                out.x[i] = data.scaling.d[i] * (work.v[i] - work.center[i]) / nd;
            }
            out.y.iter_mut().for_each(|v| *v = 0.0);
            out.z.iter_mut().for_each(|v| *v = 0.0);
            out.z_box.iter_mut().for_each(|v| *v = 0.0);
            return (Status::DualInfeasible, "");
        }
        if budget.changes == changes {
            // The working set held: x_c → x is the proximal iteration on one face, slow
            // along directions of small curvature. Go on along it with an exact line search
            // on the true objective, as far as the first blocking constraint.
            extrapolate(data, factor, work, opts);
        }
        work.center[..n].copy_from_slice(&work.v[..n]);
        budget.iterations += 1;
        if budget.iterations >= budget.max_iterations {
            return (Status::MaxIterations, "");
        }
        if budget.deadline.is_some_and(|d| Instant::now() >= d) {
            return (Status::TimeLimit, "");
        }
    }
    (
        Status::NumericalError,
        "the proximal iterations did not converge",
    )
}

/// Exact line search on the unregularised objective along d = x − x_c from x, limited by
/// the ratio test over the rows outside W (d lies on the working rows' face); a blocking row
/// joins the working set.
pub(super) fn extrapolate(
    data: &AsData,
    factor: &mut Factor,
    work: &mut Work,
    opts: &ActiveSetSettings,
) {
    let n = data.n;
    for i in 0..n {
        work.p[i] = work.v[i] - work.center[i];
    }
    let dnorm = norm_inf(&work.p[..n]);
    if !(dnorm > 0.0 && dnorm.is_finite()) {
        return;
    }
    // slope = (P x + q)ᵀd, curvature = dᵀP d.
    work.g[..n].iter_mut().for_each(|v| *v = 0.0);
    data.p.mul_add(1.0, &work.p[..n], &mut work.g[..n]);
    let curvature = crate::qp::dot(&work.g[..n], &work.p[..n]);
    let mut slope = crate::qp::dot(&data.q, &work.p[..n]);
    let mut px = 0.0;
    for i in 0..n {
        // (P x)ᵀd = xᵀ(P d).
        px += work.v[i] * work.g[i];
    }
    slope += px;
    if slope >= 0.0 {
        return;
    }
    let mut beta = if curvature > 0.0 {
        -slope / curvature
    } else {
        f64::INFINITY
    };
    work.products(data);
    work.ap.iter_mut().for_each(|v| *v = 0.0);
    data.a.mul_add(1.0, &work.p[..n], &mut work.ap);
    work.gp.iter_mut().for_each(|v| *v = 0.0);
    data.g.mul_add(1.0, &work.p[..n], &mut work.gp);
    let rows = &data.rows;
    let mut block = None;
    for (i, row) in rows.iter().enumerate() {
        if work.in_w[i] || row.equality {
            continue;
        }
        let rate = data.value(row, &work.p, &work.ap, &work.gp);
        if rate <= 1e-12 * dnorm {
            continue;
        }
        let slack = (data.rhs(row) - data.value(row, &work.v, &work.ax, &work.gx)).max(0.0);
        if slack / rate < beta {
            beta = slack / rate;
            block = Some(i);
        }
    }
    if !beta.is_finite() || beta <= 0.0 {
        return;
    }
    for i in 0..n {
        work.v[i] += beta * work.p[i];
    }
    if let Some(i) = block {
        work.add(data, factor, rows, i, opts.dependence_tol);
    }
}

/// One step of iterative refinement of the working multipliers against the unregularised
/// stationarity P x + q + C_Wᵀλ = 0 (scaled).
pub(super) fn refine_multipliers(
    data: &AsData,
    factor: &mut Factor,
    work: &mut Work,
    rd: &mut [f64],
    dlambda: &mut [f64],
) {
    let n = data.n;
    if work.w.is_empty() {
        return;
    }
    let residual = |work: &Work, rd: &mut [f64]| {
        rd.copy_from_slice(&data.q);
        data.p.mul_add(1.0, &work.v[..n], rd);
        for (pos, &i) in work.w.iter().enumerate() {
            let l = work.lambda[pos];
            data.for_each_entry(&data.rows[i], |j, c| {
                if j < n {
                    rd[j] += l * c;
                }
            });
        }
        norm_inf(rd)
    };
    // Up to three steps, each kept only when it lowers the residual.
    let mut norm = residual(work, rd);
    for _ in 0..3 {
        factor.multiplier_correction(rd, dlambda);
        for pos in 0..work.w.len() {
            work.lambda[pos] += dlambda[pos];
        }
        let new = residual(work, rd);
        if new.is_nan() || new >= 0.5 * norm {
            if new.is_nan() || new > norm {
                for pos in 0..work.w.len() {
                    work.lambda[pos] -= dlambda[pos];
                }
            }
            break;
        }
        norm = new;
    }
}

/// Writes the unscaled x and multipliers of the working set into `out`.
pub(super) fn write_point(data: &AsData, work: &Work, out: &mut SolverOutput) {
    for i in 0..data.n {
        out.x[i] = data.scaling.d[i] * work.v[i];
    }
    out.y.iter_mut().for_each(|v| *v = 0.0);
    out.z.iter_mut().for_each(|v| *v = 0.0);
    out.z_box.iter_mut().for_each(|v| *v = 0.0);
    for (pos, &i) in work.w.iter().enumerate() {
        let row = &data.rows[i];
        let mut l = work.lambda[pos];
        if !row.equality {
            l = l.max(0.0);
        }
        scatter(data, row, l, out);
    }
}
