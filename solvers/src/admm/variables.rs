//! The ADMM iterate (x̃, z̃, ỹ) of the scaled problem and one iteration of the algorithm of
//! OSQP (Stellato et al. 2020, Algorithm 1), the thesis's Fig. 2.4 with over-relaxation:
//!
//! ```text
//! (x̂, ν) = KKT⁻¹ (σxₖ − q, zₖ − yₖ/ρ)           ẑ = zₖ + (ν − yₖ)/ρ
//! xₖ₊₁ = α x̂ + (1 − α) xₖ
//! zₖ₊₁ = Π[l, u](α ẑ + (1 − α) zₖ + yₖ/ρ)
//! yₖ₊₁ = yₖ + ρ (α ẑ + (1 − α) zₖ − zₖ₊₁)
//! ```

use super::data::AdmmData;
use super::kkt::AdmmKkt;

/// Iterate, previous iterate and scratch, sized once.
pub(crate) struct Iterate {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub y: Vec<f64>,
    /// xₖ₊₁ − xₖ and yₖ₊₁ − yₖ of the last iteration (infeasibility certificates).
    pub dx: Vec<f64>,
    pub dy: Vec<f64>,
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
            rho: vec![0.0; m],
            rhs: vec![0.0; n + m],
        }
    }

    /// Sets ρ of every row from the scalar ρ (equality rows get `eq_scale · ρ`).
    pub fn set_rho(&mut self, data: &AdmmData, rho: f64, eq_scale: f64) {
        for i in 0..data.m {
            self.rho[i] = if data.is_equality(i) {
                eq_scale * rho
            } else {
                rho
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
            self.y[i] = yn;
            self.z[i] = zn;
        }
    }
}
