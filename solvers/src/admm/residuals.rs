//! OSQP's residuals and termination test (Stellato et al. 2020, §3.4 and §5.2), on the
//! unscaled problem, and the ρ that balances them (§5.2, adaptive ρ) — for all rows at once,
//! as OSQP, or for each row group on its own ([`group_balance`]).

use super::data::AdmmData;
use super::variables::{group, Iterate, GROUPS};

/// Residuals of an iterate, unscaled and scaled.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Residuals {
    /// ‖Cx − z‖∞ (unscaled).
    pub prim: f64,
    /// max(‖Cx‖∞, ‖z‖∞) (unscaled).
    pub prim_norm: f64,
    /// ‖Px + q + Cᵀy‖∞ (unscaled).
    pub dual: f64,
    /// max(‖Px‖∞, ‖Cᵀy‖∞, ‖q‖∞) (unscaled).
    pub dual_norm: f64,
    /// The same four quantities of the scaled problem.
    pub prim_s: f64,
    pub prim_norm_s: f64,
    pub dual_s: f64,
    pub dual_norm_s: f64,
}

/// Scratch of the residual computation.
pub(crate) struct ResidualWork {
    cx: Vec<f64>,
    px: Vec<f64>,
    cty: Vec<f64>,
    /// Per group: C_gᵀ (ρ_g δz_g) and C_gᵀ y_g (GROUPS × n).
    gdz: Vec<f64>,
    gy: Vec<f64>,
}

impl ResidualWork {
    pub fn new(data: &AdmmData) -> Self {
        Self {
            cx: vec![0.0; data.m],
            px: vec![0.0; data.n],
            cty: vec![0.0; data.n],
            gdz: vec![0.0; GROUPS * data.n],
            gy: vec![0.0; GROUPS * data.n],
        }
    }
}

/// The residual balance of one row group g of the scaled problem: the primal residual
/// ‖C_g x − z_g‖∞ against max(‖C_g x‖∞, ‖z_g‖∞) and the dual residual the group's rows
/// contributed in the last iteration, ‖C_gᵀ ρ_g (zₖ₊₁ − zₖ)_g‖∞ (Boyd et al. 2011, §3.3),
/// against ‖C_gᵀ y_g‖∞.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct GroupBalance {
    /// Rows in the group.
    pub rows: usize,
    pub prim: f64,
    pub prim_norm: f64,
    pub dual: f64,
    pub dual_norm: f64,
}

impl GroupBalance {
    /// The ρ that balances the group's relative residuals, ρ √(r̂_prim / r̂_dual) (unclamped);
    /// `None` for an empty group.
    pub fn balanced_rho(&self, rho: f64) -> Option<f64> {
        const TINY: f64 = 1e-30;
        if self.rows == 0 {
            return None;
        }
        let p = self.prim / (self.prim_norm + TINY);
        let d = self.dual / (self.dual_norm + TINY);
        if p == 0.0 && d == 0.0 {
            // Nothing to balance.
            return Some(rho);
        }
        Some(rho * (p / (d + TINY)).sqrt())
    }
}

/// The balance of every row group of `it`; `r` and `w` are those of the last [`residuals`]
/// call (C x̃ in `w`). The equality rows' z never moves, so they contribute no dual residual of
/// their own: their group is balanced against the whole dual residual ‖P̃x̃ + q̃ + C̃ᵀỹ‖ (OSQP's
/// measure) instead.
pub(crate) fn group_balance(
    data: &AdmmData,
    it: &Iterate,
    r: &Residuals,
    w: &mut ResidualWork,
) -> [GroupBalance; GROUPS] {
    let n = data.n;
    let mut b = [GroupBalance::default(); GROUPS];
    w.gdz.iter_mut().for_each(|v| *v = 0.0);
    w.gy.iter_mut().for_each(|v| *v = 0.0);
    let ct = &data.ct;
    for i in 0..data.m {
        let g = group(data, i);
        let gb = &mut b[g];
        gb.rows += 1;
        gb.prim = gb.prim.max((w.cx[i] - it.z[i]).abs());
        gb.prim_norm = gb.prim_norm.max(w.cx[i].abs()).max(it.z[i].abs());
        if g == 0 {
            continue;
        }
        let (dz, y) = (it.rho[i] * it.dz[i], it.y[i]);
        let (gdz, gy) = (
            &mut w.gdz[g * n..(g + 1) * n],
            &mut w.gy[g * n..(g + 1) * n],
        );
        for p in ct.col_ptr()[i]..ct.col_ptr()[i + 1] {
            let j = ct.row_idx()[p];
            gdz[j] += ct.values()[p] * dz;
            gy[j] += ct.values()[p] * y;
        }
    }
    for (g, gb) in b.iter_mut().enumerate() {
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if g == 0 {
            gb.dual = r.dual_s;
            gb.dual_norm = r.dual_norm_s;
        } else {
            gb.dual = inf(&w.gdz[g * n..(g + 1) * n]);
            gb.dual_norm = inf(&w.gy[g * n..(g + 1) * n]);
        }
    }
    b
}

/// Computes the residuals of `it`.
pub(crate) fn residuals(data: &AdmmData, it: &Iterate, w: &mut ResidualWork) -> Residuals {
    let mut r = Residuals::default();
    w.cx.iter_mut().for_each(|v| *v = 0.0);
    data.c.mul_add(1.0, &it.x, &mut w.cx);
    for i in 0..data.m {
        let s = data.row_scale[i];
        let d = w.cx[i] - it.z[i];
        r.prim = r.prim.max((d * s).abs());
        r.prim_norm = r
            .prim_norm
            .max((w.cx[i] * s).abs())
            .max((it.z[i] * s).abs());
        r.prim_s = r.prim_s.max(d.abs());
        r.prim_norm_s = r.prim_norm_s.max(w.cx[i].abs()).max(it.z[i].abs());
    }
    w.px.iter_mut().for_each(|v| *v = 0.0);
    data.p().mul_add(1.0, &it.x, &mut w.px);
    w.cty.iter_mut().for_each(|v| *v = 0.0);
    data.c.tmul_add(1.0, &it.y, &mut w.cty);
    let ic = 1.0 / data.scaling().c;
    for j in 0..data.n {
        let s = ic / data.scaling().d[j];
        let d = w.px[j] + data.q()[j] + w.cty[j];
        r.dual = r.dual.max((d * s).abs());
        r.dual_norm = r
            .dual_norm
            .max((w.px[j] * s).abs())
            .max((w.cty[j] * s).abs())
            .max((data.q()[j] * s).abs());
        r.dual_s = r.dual_s.max(d.abs());
        r.dual_norm_s = r
            .dual_norm_s
            .max(w.px[j].abs())
            .max(w.cty[j].abs())
            .max(data.q()[j].abs());
    }
    r
}

impl Residuals {
    /// OSQP's termination test at (eps_abs, eps_rel).
    pub fn converged(&self, eps_abs: f64, eps_rel: f64) -> bool {
        self.prim <= eps_abs + eps_rel * self.prim_norm
            && self.dual <= eps_abs + eps_rel * self.dual_norm
    }

    /// The larger of the two relative residuals (the measure that triggers polishing).
    pub fn relative(&self) -> f64 {
        (self.prim / (1.0 + self.prim_norm)).max(self.dual / (1.0 + self.dual_norm))
    }

    /// OSQP's balanced step size: ρ √((r_prim / ‖·‖) / (r_dual / ‖·‖)) on the scaled problem.
    pub fn balanced_rho(&self, rho: f64) -> f64 {
        const TINY: f64 = 1e-30;
        let p = self.prim_s / (self.prim_norm_s + TINY);
        let d = self.dual_s / (self.dual_norm_s + TINY);
        rho * (p / (d + TINY)).sqrt()
    }
}
