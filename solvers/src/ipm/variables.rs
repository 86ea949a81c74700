//! The iterate (x, y, s, z) of the interior point, its residuals (3.4) and its steps
//! (3.6)–(3.11).

use crate::qp::{dot, norm_inf};
use crate::{MetricsWork, Qp, SolverOutput, WarmStart};

use super::data::IpmData;
use super::kkt::Kkt;
use super::IpmSettings;

/// Smallest fraction-to-the-boundary margin 1 − τ (see [`Iterate::mehrotra_step`]).
const MIN_MARGIN: f64 = 1e-14;

/// Iterate, directions, residuals and scratch; every buffer sized once.
pub(crate) struct Iterate {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub s: Vec<f64>,
    pub z: Vec<f64>,
    dx: Vec<f64>,
    dy: Vec<f64>,
    ds: Vec<f64>,
    dz: Vec<f64>,
    ds_aff: Vec<f64>,
    dz_aff: Vec<f64>,
    /// Dual residual Px + q + Aᵀy + Ĝᵀz.
    rd: Vec<f64>,
    /// Equality residual Ax − b.
    re: Vec<f64>,
    /// Inequality residual Ĝx + s − ĥ.
    ri: Vec<f64>,
    /// Complementarity right-hand side.
    rc: Vec<f64>,
    /// Reduced right-hand side t of the inequality rows.
    t: Vec<f64>,
    /// Weights w = s / z.
    w: Vec<f64>,
    rhs: Vec<f64>,
    tmp_n: Vec<f64>,
    tmp_m: Vec<f64>,
    tmp_e: Vec<f64>,
}

/// A copy of (x, y, s, z).
pub(crate) struct Snapshot {
    x: Vec<f64>,
    y: Vec<f64>,
    s: Vec<f64>,
    z: Vec<f64>,
}

impl Iterate {
    /// A copy of the iterate (allocated: at setup).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            x: self.x.clone(),
            y: self.y.clone(),
            s: self.s.clone(),
            z: self.z.clone(),
        }
    }

    /// Copies the iterate into `snap` (no allocation).
    pub fn save(&self, snap: &mut Snapshot) {
        snap.x.copy_from_slice(&self.x);
        snap.y.copy_from_slice(&self.y);
        snap.s.copy_from_slice(&self.s);
        snap.z.copy_from_slice(&self.z);
    }

    /// Goes back to `snap`.
    pub fn restore(&mut self, snap: &Snapshot) {
        self.x.copy_from_slice(&snap.x);
        self.y.copy_from_slice(&snap.y);
        self.s.copy_from_slice(&snap.s);
        self.z.copy_from_slice(&snap.z);
    }

    pub fn new(data: &IpmData, dim: usize) -> Self {
        let (n, me, m) = (data.n, data.me, data.m);
        Self {
            x: vec![0.0; n],
            y: vec![0.0; me],
            s: vec![1.0; m],
            z: vec![1.0; m],
            dx: vec![0.0; n],
            dy: vec![0.0; me],
            ds: vec![0.0; m],
            dz: vec![0.0; m],
            ds_aff: vec![0.0; m],
            dz_aff: vec![0.0; m],
            rd: vec![0.0; n],
            re: vec![0.0; me],
            ri: vec![0.0; m],
            rc: vec![0.0; m],
            t: vec![0.0; m],
            w: vec![1.0; m],
            rhs: vec![0.0; dim],
            tmp_n: vec![0.0; n],
            tmp_m: vec![0.0; m],
            tmp_e: vec![0.0; me],
        }
    }

    /// Annex D.1: x = 0, y = 0, s = z = 1.
    pub fn thesis_start(&mut self) {
        self.x.iter_mut().for_each(|v| *v = 0.0);
        self.y.iter_mut().for_each(|v| *v = 0.0);
        self.s.iter_mut().for_each(|v| *v = 1.0);
        self.z.iter_mut().for_each(|v| *v = 1.0);
    }

    /// Annex D.1, after the affine step: s ← max(1, |s + Δs|), z ← max(1, |z + Δz|).
    pub fn thesis_finish_start(&mut self) {
        for j in 0..self.s.len() {
            self.s[j] = (self.s[j] + self.ds[j]).abs().max(1.0);
            self.z[j] = (self.z[j] + self.dz[j]).abs().max(1.0);
        }
    }

    /// Starts from a previous solution: x and y scaled into the internal problem, s the slack
    /// of x, z from the previous multipliers, both kept at least `margin` away from zero (the
    /// thesis's open problem 6.3: an interior point that benefits from the last solution).
    /// Returns false when the warm start lacks x or has the wrong sizes.
    pub fn warm_start(&mut self, data: &IpmData, w: &WarmStart, margin: f64) -> bool {
        let Some(x) = w.x.as_ref().filter(|x| x.len() == data.n) else {
            return false;
        };
        let sc = data.scaling();
        for ((xi, &wi), &di) in self.x.iter_mut().zip(x).zip(&sc.d) {
            *xi = wi / di;
        }
        self.y.iter_mut().for_each(|v| *v = 0.0);
        if let Some(y) = w.y.as_ref().filter(|y| y.len() == data.me_orig) {
            for ((yi, &wi), &ei) in self.y.iter_mut().zip(y).zip(&sc.e) {
                *yi = wi * sc.c / ei;
            }
        }
        let zb = w.z_box.as_ref().filter(|v| v.len() == data.n);
        for (k, &i) in data.fixed().iter().enumerate() {
            let r = data.me_orig + k;
            self.y[r] = zb.map_or(0.0, |v| v[i]) * sc.c / sc.e[r];
        }
        // Slacks of the warm x, pushed into the interior.
        self.tmp_m.iter_mut().for_each(|v| *v = 0.0);
        data.ghat_mul_add(&self.x, &mut self.tmp_m);
        for j in 0..data.m {
            self.s[j] = (data.h_hat[j] - self.tmp_m[j]).max(margin);
        }
        self.z.iter_mut().for_each(|v| *v = margin);
        if let Some(z) = w.z.as_ref().filter(|z| z.len() == data.mg_orig) {
            for (k, &row) in data.g_rows().iter().enumerate() {
                self.z[k] = (z[row] * sc.c / sc.f[k]).max(margin);
            }
        }
        if let Some(zb) = zb {
            let nl = data.lower().len();
            for (k, &i) in data.lower().iter().enumerate() {
                self.z[data.mg + k] = (-zb[i] * sc.c * sc.d[i]).max(margin);
            }
            for (k, &i) in data.upper().iter().enumerate() {
                self.z[data.mg + nl + k] = (zb[i] * sc.c * sc.d[i]).max(margin);
            }
        }
        true
    }

    /// Residuals of (3.4), without the regularisation terms, from the residual vectors that
    /// the metrics function computed on the unscaled iterate `out`: evaluating them on the
    /// original data and scaling them afterwards lets the Newton step correct the residuals
    /// that are judged, not those of the rounded scaled copy.
    pub fn residuals(&mut self, data: &IpmData, qp: &Qp, work: &MetricsWork, out: &SolverOutput) {
        let sc = data.scaling();
        for (i, r) in self.rd.iter_mut().enumerate() {
            *r = sc.c * sc.d[i] * work.dual_vector()[i];
        }
        for r in 0..data.me_orig {
            self.re[r] = sc.e[r] * work.eq_vector()[r];
        }
        for (k, &i) in data.fixed().iter().enumerate() {
            let r = data.me_orig + k;
            self.re[r] = sc.e[r] * (out.x[i] - qp.lb()[i]);
        }
        for (k, &row) in data.g_rows().iter().enumerate() {
            self.ri[k] = sc.f[k] * work.ineq_vector()[row] + self.s[k];
        }
        let nl = data.lower().len();
        for (k, &i) in data.lower().iter().enumerate() {
            let j = data.mg + k;
            self.ri[j] = (qp.lb()[i] - out.x[i]) / sc.d[i] + self.s[j];
        }
        for (k, &i) in data.upper().iter().enumerate() {
            let j = data.mg + nl + k;
            self.ri[j] = (out.x[i] - qp.ub()[i]) / sc.d[i] + self.s[j];
        }
    }

    /// The iterate in the original problem's terms.
    pub fn unscale(&self, data: &IpmData, out: &mut SolverOutput) {
        data.unscale_into(&self.x, &self.y, &self.z, out);
    }

    /// The complementarity measure μ = sᵀz / m (0 without inequalities).
    pub fn mu(&self) -> f64 {
        if self.s.is_empty() {
            0.0
        } else {
            dot(&self.s, &self.z) / self.s.len() as f64
        }
    }

    /// Refreshes the weights and the bound diagonal of the KKT matrix.
    pub fn prepare(&mut self, data: &IpmData, kkt: &mut Kkt) {
        for j in 0..data.m {
            self.w[j] = self.s[j] / self.z[j];
        }
        kkt.wg.copy_from_slice(&self.w[..data.mg]);

        kkt.bdiag.iter_mut().for_each(|v| *v = 0.0);
        let nl = data.lower().len();
        for (k, &i) in data.lower().iter().enumerate() {
            kkt.bdiag[i] += 1.0 / self.w[data.mg + k];
        }
        for (k, &i) in data.upper().iter().enumerate() {
            kkt.bdiag[i] += 1.0 / self.w[data.mg + nl + k];
        }
    }

    /// Solves the Newton system (3.8) (affine, `corrector = false`) or (3.9) (with σμ and the
    /// second-order term) into (dx, dy, ds, dz).
    pub fn newton(
        &mut self,
        data: &IpmData,
        kkt: &mut Kkt,
        opts: &IpmSettings,
        corrector: bool,
        sigma_mu: f64,
    ) {
        let (n, me, mg, m) = (data.n, data.me, data.mg, data.m);
        for j in 0..m {
            let mut rc = self.s[j] * self.z[j];
            if corrector {
                rc += self.ds_aff[j] * self.dz_aff[j] - sigma_mu;
            }
            self.rc[j] = rc;
            self.t[j] = -self.ri[j] + rc / self.z[j];
        }
        let (rx, rest) = self.rhs.split_at_mut(n);
        let (ry, rz) = rest.split_at_mut(me);
        for i in 0..n {
            rx[i] = -self.rd[i];
        }
        let nl = data.lower().len();
        for (k, &i) in data.lower().iter().enumerate() {
            let j = mg + k;
            rx[i] -= self.t[j] / self.w[j];
        }
        for (k, &i) in data.upper().iter().enumerate() {
            let j = mg + nl + k;
            rx[i] += self.t[j] / self.w[j];
        }
        for r in 0..me {
            ry[r] = -self.re[r];
        }
        rz.copy_from_slice(&self.t[..mg]);
        // The predictor only steers σ: one solve, no refinement. The corrector is refined until
        // its residual is a small fraction of the iterate's own residuals (or of μ).
        let (max_refine, abs_tol) = if corrector {
            let scale = norm_inf(&self.rd)
                .max(norm_inf(&self.re))
                .max(norm_inf(&self.ri))
                .max(self.mu());
            (opts.refinement_max, opts.refinement_fraction * scale)
        } else {
            (opts.predictor_refinement_max, 0.0)
        };
        kkt.solve(
            data,
            &mut self.rhs,
            max_refine,
            opts.refinement_tol,
            abs_tol,
        );
        self.dx.copy_from_slice(&self.rhs[..n]);
        self.dy.copy_from_slice(&self.rhs[n..n + me]);
        self.dz[..mg].copy_from_slice(&self.rhs[n + me..]);
        for (k, &i) in data.lower().iter().enumerate() {
            let j = mg + k;
            self.dz[j] = (-self.dx[i] - self.t[j]) / self.w[j];
        }
        for (k, &i) in data.upper().iter().enumerate() {
            let j = mg + nl + k;
            self.dz[j] = (self.dx[i] - self.t[j]) / self.w[j];
        }
        for j in 0..m {
            self.ds[j] = -(self.rc[j] + self.s[j] * self.dz[j]) / self.z[j];
        }
    }

    /// One predictor–corrector iteration of Fig. 3.2; returns the step length α̂.
    /// `sigma_min`: the least centring parameter σ (0: Mehrotra's own choice; see
    /// [`IpmSettings::rescue_centring`]).
    pub fn mehrotra_step(
        &mut self,
        data: &IpmData,
        kkt: &mut Kkt,
        opts: &IpmSettings,
        sigma_min: f64,
    ) -> f64 {
        let m = data.m;
        // Predictor (3.8).
        self.newton(data, kkt, opts, false, 0.0);
        if m == 0 {
            self.take_step(1.0);
            return 1.0;
        }
        self.ds_aff.copy_from_slice(&self.ds);
        self.dz_aff.copy_from_slice(&self.dz);
        let mu = dot(&self.s, &self.z) / m as f64;
        let alpha_aff =
            step_to_boundary(&self.s, &self.ds, 1.0).min(step_to_boundary(&self.z, &self.dz, 1.0));
        let mut mu_aff = 0.0;
        for j in 0..m {
            mu_aff += (self.s[j] + alpha_aff * self.ds[j]) * (self.z[j] + alpha_aff * self.dz[j]);
        }
        mu_aff /= m as f64;
        // (3.10): Mehrotra's centring.
        let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3).max(sigma_min);
        // Corrector (3.9).
        self.newton(data, kkt, opts, true, sigma * mu);
        // Andrei's fraction to the boundary and (3.7): τ = max(0.995, 1 − μ), i.e. a margin
        // 1 − τ = min(0.005, μ). Below 1e-14 the margin is held there: 1 − μ rounds to 1 in
        // floating point, which would let s or z land exactly on zero.
        let margin = 0.005f64.min(mu).max(MIN_MARGIN);
        let tau = 1.0 - margin;
        let alpha =
            step_to_boundary(&self.s, &self.ds, tau).min(step_to_boundary(&self.z, &self.dz, tau));
        self.take_step(alpha);
        alpha
    }

    fn take_step(&mut self, alpha: f64) {
        axpy(alpha, &self.dx, &mut self.x);
        axpy(alpha, &self.dy, &mut self.y);
        axpy(alpha, &self.ds, &mut self.s);
        axpy(alpha, &self.dz, &mut self.z);
    }

    /// Whether the iterate (y, z), or the last dual step (Δy, Δz), certifies primal
    /// infeasibility: Aᵀy + Ĝᵀz ≈ 0 with bᵀy + ĥᵀz < 0 and z ≥ 0, relative to ‖(y, z)‖∞
    /// (Farkas: a feasible problem has no such vector).
    pub fn primal_infeasible(&mut self, data: &IpmData, eps: f64) -> bool {
        let (y, z) = (std::mem::take(&mut self.y), std::mem::take(&mut self.z));
        let on_iterate = self.farkas(data, &y, &z, eps);
        self.y = y;
        self.z = z;
        let (dy, dz) = (std::mem::take(&mut self.dy), std::mem::take(&mut self.dz));
        let on_step = !on_iterate && self.farkas(data, &dy, &dz, eps);
        if on_step {
            // The step is the certificate: it replaces the (abandoned) iterate.
            self.y.copy_from_slice(&dy);
            self.z.copy_from_slice(&dz);
        }
        self.dy = dy;
        self.dz = dz;
        on_iterate || on_step
    }

    fn farkas(&mut self, data: &IpmData, y: &[f64], z: &[f64], eps: f64) -> bool {
        let ny = norm_inf(y).max(norm_inf(z));
        if ny == 0.0 || !ny.is_finite() || z.iter().any(|&v| v < -eps * ny) {
            return false;
        }
        let v = dot(data.b(), y) + dot(&data.h_hat, z);
        if v >= -eps.sqrt() * ny {
            return false;
        }
        self.tmp_n.iter_mut().for_each(|v| *v = 0.0);
        data.a().tmul_add(1.0, y, &mut self.tmp_n);
        data.ghat_tmul_add(z, &mut self.tmp_n);
        norm_inf(&self.tmp_n) <= eps * ny
    }

    /// Whether the iterate x, or the last primal step Δx, is an unbounded ray: Px ≈ 0, Ax ≈ 0,
    /// Ĝx ≤ ≈ 0 and qᵀx < 0, relative to ‖x‖∞.
    pub fn dual_infeasible(&mut self, data: &IpmData, eps: f64) -> bool {
        let x = std::mem::take(&mut self.x);
        let on_iterate = self.ray(data, &x, eps);
        self.x = x;
        let dx = std::mem::take(&mut self.dx);
        let on_step = !on_iterate && self.ray(data, &dx, eps);
        if on_step {
            self.x.copy_from_slice(&dx);
        }
        self.dx = dx;
        on_iterate || on_step
    }

    fn ray(&mut self, data: &IpmData, x: &[f64], eps: f64) -> bool {
        let nx = norm_inf(x);
        if nx == 0.0 || !nx.is_finite() {
            return false;
        }
        if dot(data.q(), x) >= -eps.sqrt() * nx {
            return false;
        }
        self.tmp_n.iter_mut().for_each(|v| *v = 0.0);
        data.p().mul_add(1.0, x, &mut self.tmp_n);
        if norm_inf(&self.tmp_n) > eps * nx {
            return false;
        }
        self.tmp_e.iter_mut().for_each(|v| *v = 0.0);
        data.a().mul_add(1.0, x, &mut self.tmp_e);
        if norm_inf(&self.tmp_e) > eps * nx {
            return false;
        }
        self.tmp_m.iter_mut().for_each(|v| *v = 0.0);
        data.ghat_mul_add(x, &mut self.tmp_m);
        self.tmp_m.iter().all(|&v| v <= eps * nx)
    }

    /// Writes the normalised primal-infeasibility certificate (y, z) into `out` (after
    /// [`Iterate::primal_infeasible`] returned true).
    pub fn certificate_primal(&mut self, data: &IpmData, out: &mut SolverOutput) {
        let ny = norm_inf(&self.y).max(norm_inf(&self.z));
        self.y.iter_mut().for_each(|v| *v /= ny);
        self.z.iter_mut().for_each(|v| *v /= ny);
        self.unscale(data, out);
    }

    /// Writes the normalised unbounded direction into `out.x` (multipliers zero).
    pub fn certificate_dual(&mut self, data: &IpmData, out: &mut SolverOutput) {
        let nx = norm_inf(&self.x);
        self.x.iter_mut().for_each(|v| *v /= nx);
        self.y.iter_mut().for_each(|v| *v = 0.0);
        self.z.iter_mut().for_each(|v| *v = 0.0);
        self.unscale(data, out);
    }
}

/// (3.7): the largest α ∈ (0, 1] with v + α dv ≥ (1 − τ) v.
fn step_to_boundary(v: &[f64], dv: &[f64], tau: f64) -> f64 {
    let mut alpha: f64 = 1.0;
    for (&vi, &di) in v.iter().zip(dv) {
        if di < 0.0 {
            alpha = alpha.min(-tau * vi / di);
        }
    }
    alpha
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}
