//! The reduced Newton system of the interior point (thesis (3.5), (3.8), (3.9)) and its solve.
//!
//! Eliminating Δs, and the Δz of the bound rows, from (3.5) leaves the quasi-definite system
//!
//! ```text
//! [ P + B + δI    Aᵀ      Gᵀ       ] [Δx]   [r_x]
//! [ A            −δI      0        ] [Δy] = [r_y]
//! [ G             0    −(W + δI)   ] [Δz]   [r_z]
//! ```
//!
//! with W = S Z⁻¹ on the rows of G and B the diagonal Σ 1/w of the bound rows. δ makes it
//! quasi-definite, so it factors as LDLᵀ with fixed pivot signs (+ on x, − on y and z).
//! Iterative refinement against the same matrix without δ removes the bias of the
//! regularisation from the Newton direction.

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};

use super::data::IpmData;

pub(crate) struct Kkt {
    pub dim: usize,
    n: usize,
    me: usize,
    mg: usize,
    /// The KKT pattern with the static values (P, Aᵀ, Gᵀ) and the current diagonal.
    pattern: KktPattern,
    /// Current bound diagonal B and row weights W of G.
    pub bdiag: Vec<f64>,
    pub wg: Vec<f64>,
    pub delta: f64,
    ldl: Ldl,
    reg: PivotRegularization,
    // Refinement buffers.
    sol: Vec<f64>,
    res: Vec<f64>,
    best: Vec<f64>,
}

impl Kkt {
    pub fn new(
        data: &IpmData,
        backend: LdlBackend,
        delta: f64,
        reg: PivotRegularization,
    ) -> Result<Self, String> {
        let (n, me, mg) = (data.n, data.me, data.mg);
        let dim = n + me + mg;
        let pattern = KktPattern::new(data.p(), &[data.a(), data.g()]);
        let signs: Vec<i8> = (0..dim).map(|d| if d < n { 1 } else { -1 }).collect();
        let ldl = Ldl::new(pattern.upper(), &signs, backend)?;
        Ok(Self {
            dim,
            n,
            me,
            mg,
            pattern,
            bdiag: vec![0.0; n],
            wg: vec![1.0; mg],
            delta,
            ldl,
            reg,
            sol: vec![0.0; dim],
            res: vec![0.0; dim],
            best: vec![0.0; dim],
        })
    }

    /// Scatters the static values after a numeric update of `data` (same structure).
    pub fn reload(&mut self, data: &IpmData) {
        self.pattern.fill_p(data.p());
        self.pattern.fill_block(0, data.a());
        self.pattern.fill_block(1, data.g());
    }

    /// Whether the dense backend is in use.
    pub fn is_dense(&self) -> bool {
        self.ldl.is_dense()
    }

    /// Writes the diagonals from `bdiag`, `wg` and `delta` and factors.
    pub fn factorize(&mut self) -> bool {
        for j in 0..self.n {
            let v = self.pattern.p_diag()[j] + self.bdiag[j] + self.delta;
            self.pattern.set_diag(j, v);
        }
        for r in 0..self.me {
            self.pattern.set_diag(self.n + r, -self.delta);
        }
        for k in 0..self.mg {
            self.pattern
                .set_diag(self.n + self.me + k, -(self.wg[k] + self.delta));
        }
        self.ldl.factorize(self.pattern.values(), self.reg).is_ok()
    }

    /// `out ← K₀ v`, K₀ being the matrix without δ.
    fn mul_unregularised(&self, data: &IpmData, v: &[f64], out: &mut [f64]) {
        let (n, me) = (self.n, self.me);
        let (vx, rest) = v.split_at(n);
        let (vy, vz) = rest.split_at(me);
        out.iter_mut().for_each(|o| *o = 0.0);
        let (ox, rest) = out.split_at_mut(n);
        let (oy, oz) = rest.split_at_mut(me);
        data.p().mul_add(1.0, vx, ox);
        for j in 0..n {
            ox[j] += self.bdiag[j] * vx[j];
        }
        data.a().tmul_add(1.0, vy, ox);
        data.g().tmul_add(1.0, vz, ox);
        data.a().mul_add(1.0, vx, oy);
        data.g().mul_add(1.0, vx, oz);
        for k in 0..self.mg {
            oz[k] -= self.wg[k] * vz[k];
        }
    }

    /// Solves K₀ Δ = rhs (in place) with the regularised factorisation and at most
    /// `max_refine` steps of iterative refinement; returns the final residual norm.
    pub fn solve(&mut self, data: &IpmData, rhs: &mut [f64], max_refine: u32, tol: f64) -> f64 {
        let rhs_norm = rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        self.sol.copy_from_slice(rhs);
        self.ldl.solve_in_place(&mut self.sol);
        // Whatever happens below, the answer is this solve or a refinement of it (never a
        // stale buffer): a non-finite solve is handed back as it is, for the caller to see.
        self.best.copy_from_slice(&self.sol);
        let mut best_norm = f64::INFINITY;
        for step in 0..=max_refine {
            let mut res = std::mem::take(&mut self.res);
            self.mul_unregularised(data, &self.sol, &mut res);
            let mut norm: f64 = 0.0;
            for (r, b) in res.iter_mut().zip(rhs.iter()) {
                *r = b - *r;
                norm = norm.max(r.abs());
            }
            if !norm.is_finite() {
                self.res = res;
                break;
            }
            if norm < best_norm {
                best_norm = norm;
                self.best.copy_from_slice(&self.sol);
            } else {
                // Refinement stopped helping.
                self.res = res;
                break;
            }
            if norm <= tol * (1.0 + rhs_norm) || step == max_refine {
                self.res = res;
                break;
            }
            self.ldl.solve_in_place(&mut res);
            for (s, c) in self.sol.iter_mut().zip(&res) {
                *s += c;
            }
            self.res = res;
        }
        rhs.copy_from_slice(&self.best);
        best_norm
    }
}
