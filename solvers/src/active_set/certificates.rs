//! Certificates that a problem has no solution: Farkas's multipliers of phase 1 (the
//! constraints are inconsistent) and a ray of unboundedness of phase 2 (the objective is
//! unbounded below).

use super::data::{scatter, AsData, Kind, Row};
use super::working_set::Work;
use crate::qp::norm_inf;
use crate::{Qp, SolverOutput};

/// Checks the phase-1 multipliers as a Farkas certificate on the original problem (`rows`:
/// phase 1's rows); when it holds, writes it (normalised) into `out.y`, `out.z`, `out.z_box`
/// and returns true.
pub(super) fn farkas(
    data: &AsData,
    qp: &Qp,
    rows: &[Row],
    work: &Work,
    out: &mut SolverOutput,
    r: &mut [f64],
    tol: f64,
) -> bool {
    out.y.iter_mut().for_each(|v| *v = 0.0);
    out.z.iter_mut().for_each(|v| *v = 0.0);
    out.z_box.iter_mut().for_each(|v| *v = 0.0);
    for (pos, &i) in work.w.iter().enumerate() {
        let row = &rows[i];
        if row.kind == Kind::TBound {
            continue;
        }
        scatter(data, row, row.sign * work.lambda[pos], out);
    }
    let norm = norm_inf(&out.y)
        .max(norm_inf(&out.z))
        .max(norm_inf(&out.z_box));
    if !(norm > 0.0 && norm.is_finite()) {
        return false;
    }
    for v in out
        .y
        .iter_mut()
        .chain(out.z.iter_mut())
        .chain(out.z_box.iter_mut())
    {
        *v /= norm;
    }
    r.iter_mut().for_each(|v| *v = 0.0);
    qp.a().tmul_add(1.0, &out.y, r);
    qp.g().tmul_add(1.0, &out.z, r);
    let mut value = crate::qp::dot(qp.b(), &out.y);
    for (k, &zk) in out.z.iter().enumerate() {
        if zk != 0.0 {
            value += qp.h()[k] * zk;
        }
    }
    for i in 0..qp.n() {
        let zb = out.z_box[i];
        r[i] += zb;
        if zb < 0.0 {
            value += qp.lb()[i] * zb;
        } else if zb > 0.0 {
            value += qp.ub()[i] * zb;
        }
    }
    let data_scale = 1.0f64
        .max(norm_inf(qp.a().values()))
        .max(norm_inf(qp.g().values()));
    norm_inf(r) <= tol * data_scale && value < -tol.sqrt() * data_scale && value.is_finite()
}

/// Whether the last proximal move d = x − x_c is a ray of unboundedness of the scaled
/// problem: P d ≈ 0, A d ≈ 0, G d ≤ 0, d within the bounds' recession cone, qᵀd < 0.
pub(super) fn unbounded_ray(data: &AsData, work: &mut Work, tmp: &mut [f64], tol: f64) -> bool {
    let n = data.n;
    for i in 0..n {
        tmp[i] = work.v[i] - work.center[i];
    }
    let d = &*tmp;
    let nd = norm_inf(d);
    if !(nd > 0.0 && nd.is_finite()) {
        return false;
    }
    if crate::qp::dot(&data.q, d) >= -tol.sqrt() * nd {
        return false;
    }
    let pd = &mut work.g[..n];
    pd.iter_mut().for_each(|v| *v = 0.0);
    data.p.mul_add(1.0, d, pd);
    if norm_inf(pd) > tol * nd {
        return false;
    }
    work.ap.iter_mut().for_each(|v| *v = 0.0);
    data.a.mul_add(1.0, d, &mut work.ap);
    if norm_inf(&work.ap) > tol * nd {
        return false;
    }
    work.gp.iter_mut().for_each(|v| *v = 0.0);
    data.g.mul_add(1.0, d, &mut work.gp);
    if work.gp.iter().any(|&v| v > tol * nd) {
        return false;
    }
    (0..n).all(|i| {
        (!data.lb[i].is_finite() || d[i] >= -tol * nd)
            && (!data.ub[i].is_finite() || d[i] <= tol * nd)
    })
}
