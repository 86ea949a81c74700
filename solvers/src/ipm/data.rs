//! The problem as the interior point sees it: scaled, with fixed variables as equalities,
//! rows of `G` with `h = +∞` dropped, and every inequality (rows of `G`, then finite lower
//! bounds, then finite upper bounds) in one vector Ĝ x ≤ ĥ of length m.

use crate::scaling::ScaledQp;
use crate::{CscMatrix, Qp, Scaling};

/// Scaled internal problem data.
pub(crate) struct IpmData {
    pub n: usize,
    /// Equality rows: the rows of `A`, then one row per fixed variable.
    pub me: usize,
    /// Rows of `G` kept (finite `h`).
    pub mg: usize,
    /// Total inequalities: `mg` + lower bounds + upper bounds.
    pub m: usize,
    /// Scaled cost matrix (both triangles).
    pub p: CscMatrix,
    pub q: Vec<f64>,
    pub a: CscMatrix,
    pub b: Vec<f64>,
    pub g: CscMatrix,
    /// ĥ: `h` of the kept rows, then −lb of the lower-bounded variables, then ub.
    pub h_hat: Vec<f64>,
    /// Variables with a finite lower bound (not fixed).
    pub lower: Vec<usize>,
    /// Variables with a finite upper bound (not fixed).
    pub upper: Vec<usize>,
    /// Fixed variables (lb = ub), in the order of their equality rows.
    pub fixed: Vec<usize>,
    /// Original row of `G` of each kept row.
    pub g_rows: Vec<usize>,
    /// Original number of `A` rows.
    pub me_orig: usize,
    /// Original number of `G` rows.
    pub mg_orig: usize,
    pub scaling: Scaling,
}

impl IpmData {
    /// Converts and scales `qp`.
    pub fn new(qp: &Qp, scaling_iterations: usize) -> Self {
        let n = qp.n();
        let fixed: Vec<usize> = (0..n).filter(|&i| qp.lb()[i] == qp.ub()[i]).collect();
        let lower: Vec<usize> = (0..n)
            .filter(|&i| qp.lb()[i].is_finite() && qp.lb()[i] != qp.ub()[i])
            .collect();
        let upper: Vec<usize> = (0..n)
            .filter(|&i| qp.ub()[i].is_finite() && qp.lb()[i] != qp.ub()[i])
            .collect();
        // A with the fixed-variable rows appended.
        let fixed_rows = CscMatrix::from_triplets(
            fixed.len(),
            n,
            &(0..fixed.len()).collect::<Vec<_>>(),
            &fixed,
            &vec![1.0; fixed.len()],
        )
        .expect("fixed-variable rows are in range");
        let fixed_rhs = fixed.iter().map(|&i| qp.lb()[i]).collect();
        let ScaledQp {
            p,
            q,
            a,
            b,
            g,
            h,
            lb,
            ub,
            g_rows,
            scaling,
        } = ScaledQp::new(qp, Some((fixed_rows, fixed_rhs)), scaling_iterations, None);
        let mut h_hat = h;
        h_hat.extend(lower.iter().map(|&i| -lb[i]));
        h_hat.extend(upper.iter().map(|&i| ub[i]));
        let mg = g.nrows();
        Self {
            n,
            me: a.nrows(),
            mg,
            m: mg + lower.len() + upper.len(),
            p,
            q,
            a,
            b,
            g,
            h_hat,
            lower,
            upper,
            fixed,
            g_rows,
            me_orig: qp.n_eq(),
            mg_orig: qp.n_ineq(),
            scaling,
        }
    }

    /// `out ← out + Ĝ x`.
    pub fn ghat_mul_add(&self, x: &[f64], out: &mut [f64]) {
        let (og, rest) = out.split_at_mut(self.mg);
        let (ol, ou) = rest.split_at_mut(self.lower.len());
        self.g.mul_add(1.0, x, og);
        for (o, &i) in ol.iter_mut().zip(&self.lower) {
            *o -= x[i];
        }
        for (o, &i) in ou.iter_mut().zip(&self.upper) {
            *o += x[i];
        }
    }

    /// `out ← out + Ĝᵀ z`.
    pub fn ghat_tmul_add(&self, z: &[f64], out: &mut [f64]) {
        let (zg, rest) = z.split_at(self.mg);
        let (zl, zu) = rest.split_at(self.lower.len());
        self.g.tmul_add(1.0, zg, out);
        for (&v, &i) in zl.iter().zip(&self.lower) {
            out[i] -= v;
        }
        for (&v, &i) in zu.iter().zip(&self.upper) {
            out[i] += v;
        }
    }

    /// Maps a scaled internal iterate to the original problem's `(x, y, z, z_box)` in `out`.
    pub fn unscale_into(&self, x: &[f64], y: &[f64], z: &[f64], out: &mut crate::SolverOutput) {
        let (out_x, out_y, out_z, out_zb) = (&mut out.x, &mut out.y, &mut out.z, &mut out.z_box);
        let s = &self.scaling;
        let ic = 1.0 / s.c;
        for i in 0..self.n {
            out_x[i] = s.d[i] * x[i];
            out_zb[i] = 0.0;
        }
        for i in 0..self.me_orig {
            out_y[i] = s.e[i] * y[i] * ic;
        }
        for (k, &i) in self.fixed.iter().enumerate() {
            let r = self.me_orig + k;
            // The fixed row eᵢᵀx = lbᵢ is an equality row like the others (y = E ỹ / c); in the
            // original problem its multiplier is the bound multiplier of variable i.
            out_zb[i] = s.e[r] * y[r] * ic;
        }
        out_z.iter_mut().for_each(|v| *v = 0.0);
        for (k, &row) in self.g_rows.iter().enumerate() {
            out_z[row] = s.f[k] * z[k] * ic;
        }
        let nl = self.lower.len();
        for (k, &i) in self.lower.iter().enumerate() {
            out_zb[i] -= z[self.mg + k] * ic / s.d[i];
        }
        for (k, &i) in self.upper.iter().enumerate() {
            out_zb[i] += z[self.mg + nl + k] * ic / s.d[i];
        }
    }
}
