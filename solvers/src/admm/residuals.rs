//! OSQP's residuals and termination test (Stellato et al. 2020, §3.4 and §5.2), on the
//! unscaled problem, and the ρ that balances them (§5.2, adaptive ρ).

use super::data::AdmmData;
use super::variables::Iterate;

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
}

impl ResidualWork {
    pub fn new(data: &AdmmData) -> Self {
        Self {
            cx: vec![0.0; data.m],
            px: vec![0.0; data.n],
            cty: vec![0.0; data.n],
        }
    }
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
