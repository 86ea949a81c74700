//! The ADMM iterate (x̃, z̃, ỹ) of the scaled problem and one iteration of the algorithm of
//! OSQP (Stellato et al. 2020, Algorithm 1), the thesis's Fig. 2.4 with over-relaxation:
//!
//! ```text
//! (x̂, ν) = KKT⁻¹ (σxₖ − q, zₖ − yₖ/ρ)           ẑ = zₖ + (ν − yₖ)/ρ
//! xₖ₊₁ = α x̂ + (1 − α) xₖ
//! zₖ₊₁ = Π[l, u](α ẑ + (1 − α) zₖ + yₖ/ρ)
//! yₖ₊₁ = yₖ + ρ (α ẑ + (1 − α) zₖ − zₖ₊₁)
//! ```

use crate::layout::Source;

use super::data::AdmmData;
use super::kkt::AdmmKkt;

/// The row groups that get their own ρ: equality rows (l = u), rows of G, bound rows.
pub(crate) const GROUPS: usize = 3;

/// The ρ group of row i of `data`.
pub(crate) fn group(data: &AdmmData, i: usize) -> usize {
    if data.is_equality(i) {
        0
    } else if matches!(data.rows[i].source, Source::Bound(_)) {
        2
    } else {
        1
    }
}

/// Iterate, previous iterate and scratch, sized once.
pub(crate) struct Iterate {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub y: Vec<f64>,
    /// xₖ₊₁ − xₖ and yₖ₊₁ − yₖ of the last iteration (infeasibility certificates).
    pub dx: Vec<f64>,
    pub dy: Vec<f64>,
    /// zₖ₊₁ − zₖ of the last iteration (the dual residual of the ρ balance).
    pub dz: Vec<f64>,
    /// ρ of every row.
    pub rho: Vec<f64>,
    rhs: Vec<f64>,
}

impl Iterate {
    pub fn new(data: &AdmmData) -> Self {
        let (n, m) = (data.n, data.m);
        Self {
            x: vec![0.0; n],
            z: vec![0.0; m],
            y: vec![0.0; m],
            dx: vec![0.0; n],
            dy: vec![0.0; m],
            dz: vec![0.0; m],
            rho: vec![0.0; m],
            rhs: vec![0.0; n + m],
        }
    }

    /// Sets ρ of every row: the ρ of its group — `eq_scale` times the equality group's on
    /// equality rows — times `active_scale` on the rows that `side` (a guessed active set,
    /// see [`super::polish::guess`]) holds at a side.
    pub fn set_rho(
        &mut self,
        data: &AdmmData,
        rho: &[f64; GROUPS],
        eq_scale: f64,
        side: &[i8],
        active_scale: f64,
    ) {
        for i in 0..data.m {
            let g = group(data, i);
            let r = if g == 0 { eq_scale * rho[0] } else { rho[g] };
            self.rho[i] = if side[i] == 1 || side[i] == -1 {
                active_scale * r
            } else {
                r
            };
        }
    }

    /// One ADMM iteration.
    pub fn step(&mut self, data: &AdmmData, kkt: &mut AdmmKkt, sigma: f64, alpha: f64) {
        let (n, m) = (data.n, data.m);
        for j in 0..n {
            self.rhs[j] = sigma * self.x[j] - data.q()[j];
        }
        for i in 0..m {
            self.rhs[n + i] = self.z[i] - self.y[i] / self.rho[i];
        }
        kkt.solve(&mut self.rhs);
        for j in 0..n {
            let xn = alpha * self.rhs[j] + (1.0 - alpha) * self.x[j];
            self.dx[j] = xn - self.x[j];
            self.x[j] = xn;
        }
        for i in 0..m {
            let rho = self.rho[i];
            let z_hat = self.z[i] + (self.rhs[n + i] - self.y[i]) / rho;
            let relaxed = alpha * z_hat + (1.0 - alpha) * self.z[i];
            let zn = (relaxed + self.y[i] / rho).max(data.l[i]).min(data.u[i]);
            let yn = self.y[i] + rho * (relaxed - zn);
            self.dy[i] = yn - self.y[i];
            self.dz[i] = zn - self.z[i];
            self.y[i] = yn;
            self.z[i] = zn;
        }
    }
}
