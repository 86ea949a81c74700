//! The problem in OSQP's form, scaled: minimise ½x̃ᵀP̃x̃ + q̃ᵀx̃ subject to l ≤ C̃x̃ ≤ u, with
//! the rows of C̃ the equalities (l = u = b), the rows of G with finite h (l = −∞, u = h) and
//! one identity row per variable with a finite bound (l = lb, u = ub).

use crate::scaling::ScaledQp;
use crate::{CscMatrix, Qp, Scaling};

/// Where a row of C comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RowKind {
    /// Row `r` of `A`.
    Eq(usize),
    /// Original row `i` of `G`.
    Ineq(usize),
    /// Bound row of variable `i`.
    Bound(usize),
}

/// Scaled problem data.
pub(crate) struct AdmmData {
    pub n: usize,
    pub m: usize,
    /// Scaled P (both triangles).
    pub p: CscMatrix,
    pub q: Vec<f64>,
    /// Scaled C (m × n) and its transpose (columns = rows of C).
    pub c: CscMatrix,
    pub ct: CscMatrix,
    pub l: Vec<f64>,
    pub u: Vec<f64>,
    pub rows: Vec<RowKind>,
    /// Row i of the original problem equals `row_scale[i]` times row i of the scaled one
    /// (1/E, 1/F, or D for a bound row): unscaled row residual = scaled · `row_scale`.
    pub row_scale: Vec<f64>,
    /// Unscaled multiplier of row i = scaled · `dual_scale[i]` (E/c, F/c, 1/(c D)).
    pub dual_scale: Vec<f64>,
    /// Unscaled l and u (for the infeasibility certificate).
    pub l_orig: Vec<f64>,
    pub u_orig: Vec<f64>,
    pub scaling: Scaling,
    pub n_eq: usize,
    pub n_ineq: usize,
}

impl AdmmData {
    /// Scales `qp` (reusing `keep` when given) and stacks its rows.
    pub fn new(qp: &Qp, scaling_iterations: usize, keep: Option<Scaling>) -> Self {
        let n = qp.n();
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
        } = ScaledQp::new(qp, None, scaling_iterations, keep);
        let bounded: Vec<usize> = (0..n)
            .filter(|&i| lb[i].is_finite() || ub[i].is_finite())
            .collect();
        let sel = CscMatrix::from_triplets(
            bounded.len(),
            n,
            &(0..bounded.len()).collect::<Vec<_>>(),
            &bounded,
            &vec![1.0; bounded.len()],
        )
        .expect("bound rows are in range");
        let c = CscMatrix::vstack(&[&a, &g, &sel]).expect("same column count");
        let mut rows = Vec::with_capacity(c.nrows());
        let mut l = Vec::with_capacity(c.nrows());
        let mut u = Vec::with_capacity(c.nrows());
        let mut l_orig = Vec::with_capacity(c.nrows());
        let mut u_orig = Vec::with_capacity(c.nrows());
        let mut row_scale = Vec::with_capacity(c.nrows());
        let mut dual_scale = Vec::with_capacity(c.nrows());
        let s = &scaling;
        for r in 0..a.nrows() {
            rows.push(RowKind::Eq(r));
            l.push(b[r]);
            u.push(b[r]);
            l_orig.push(qp.b()[r]);
            u_orig.push(qp.b()[r]);
            row_scale.push(1.0 / s.e[r]);
            dual_scale.push(s.e[r] / s.c);
        }
        for (k, &i) in g_rows.iter().enumerate() {
            rows.push(RowKind::Ineq(i));
            l.push(f64::NEG_INFINITY);
            u.push(h[k]);
            l_orig.push(f64::NEG_INFINITY);
            u_orig.push(qp.h()[i]);
            row_scale.push(1.0 / s.f[k]);
            dual_scale.push(s.f[k] / s.c);
        }
        for &i in &bounded {
            rows.push(RowKind::Bound(i));
            l.push(lb[i]);
            u.push(ub[i]);
            l_orig.push(qp.lb()[i]);
            u_orig.push(qp.ub()[i]);
            row_scale.push(s.d[i]);
            dual_scale.push(1.0 / (s.c * s.d[i]));
        }
        Self {
            n,
            m: c.nrows(),
            ct: c.transpose(),
            p,
            q,
            c,
            l,
            u,
            rows,
            row_scale,
            dual_scale,
            l_orig,
            u_orig,
            scaling,
            n_eq: qp.n_eq(),
            n_ineq: qp.n_ineq(),
        }
    }

    /// Whether row i is an equality (l = u).
    pub fn is_equality(&self, i: usize) -> bool {
        self.l[i] == self.u[i]
    }
}
