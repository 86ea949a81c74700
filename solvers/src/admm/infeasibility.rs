//! OSQP's infeasibility certificates (Stellato et al. 2020, §3.4; Banjac et al. 2019), tested
//! on the last differences δy = yₖ₊₁ − yₖ and δx = xₖ₊₁ − xₖ, which converge to certificates
//! when the problem is primal or dual infeasible. Tests run on the unscaled problem.

use crate::qp::norm_inf;

use super::data::AdmmData;

/// Whether δy certifies primal infeasibility: ‖Cᵀδy‖∞ ≤ ε‖δy‖∞ and
/// uᵀ(δy)₊ + lᵀ(δy)₋ < −ε‖δy‖∞ (a component towards an infinite side is not allowed).
pub(crate) fn primal_infeasible(data: &AdmmData, dy: &[f64], cty: &mut [f64], eps: f64) -> bool {
    let norm = (0..data.m).fold(0.0f64, |m, i| m.max((dy[i] * data.dual_scale[i]).abs()));
    if !(norm > 0.0 && norm.is_finite()) {
        return false;
    }
    let mut support = 0.0;
    for i in 0..data.m {
        let v = dy[i] * data.dual_scale[i];
        if v > 0.0 {
            if data.u_orig[i].is_finite() {
                support += data.u_orig[i] * v;
            } else if v > eps * norm {
                return false;
            }
        } else if v < 0.0 {
            if data.l_orig[i].is_finite() {
                support += data.l_orig[i] * v;
            } else if v < -eps * norm {
                return false;
            }
        }
    }
    if support >= -eps * norm {
        return false;
    }
    cty.iter_mut().for_each(|v| *v = 0.0);
    data.c.tmul_add(1.0, dy, cty);
    let ic = 1.0 / data.scaling().c;
    let r = (0..data.n).fold(0.0f64, |m, j| {
        m.max((cty[j] * ic / data.scaling().d[j]).abs())
    });
    r <= eps * norm
}

/// Whether δx certifies dual infeasibility (an unbounded direction): ‖Pδx‖∞ ≤ ε‖δx‖∞,
/// qᵀδx < −ε‖δx‖∞, and Cδx within the recession cone of [l, u] up to ε‖δx‖∞.
pub(crate) fn dual_infeasible(
    data: &AdmmData,
    dx: &[f64],
    pdx: &mut [f64],
    cdx: &mut [f64],
    eps: f64,
) -> bool {
    let s = data.scaling();
    let norm = (0..data.n).fold(0.0f64, |m, j| m.max((dx[j] * s.d[j]).abs()));
    if !(norm > 0.0 && norm.is_finite()) {
        return false;
    }
    let ic = 1.0 / s.c;
    let qdx = ic * crate::qp::dot(data.q(), dx);
    if qdx >= -eps * norm {
        return false;
    }
    pdx.iter_mut().for_each(|v| *v = 0.0);
    data.p().mul_add(1.0, dx, pdx);
    if (0..data.n).any(|j| (pdx[j] * ic / s.d[j]).abs() > eps * norm) {
        return false;
    }
    cdx.iter_mut().for_each(|v| *v = 0.0);
    data.c.mul_add(1.0, dx, cdx);
    (0..data.m).all(|i| {
        let v = cdx[i] * data.row_scale[i];
        (!data.u_orig[i].is_finite() || v <= eps * norm)
            && (!data.l_orig[i].is_finite() || v >= -eps * norm)
    }) && norm_inf(dx).is_finite()
}
