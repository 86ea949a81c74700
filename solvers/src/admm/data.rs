//! The problem in OSQP's form, scaled: minimise ½x̃ᵀP̃x̃ + q̃ᵀx̃ subject to l ≤ C̃x̃ ≤ u, with
//! the rows of C̃ those of the shared two-sided layout ([`crate::layout`]): the equalities
//! (l = u = b), the rows of G with finite h (l = −∞, u = h) and one identity row per variable
//! with a finite bound (l = lb, u = ub). [`AdmmData::refresh`] reloads a problem of the same
//! structure in place.

use crate::layout::{two_sided_into, Row, RowLayout, Source, Stacked};
use crate::scaling::{Equilibrate, ScaledQp};
use crate::{CscMatrix, Qp, Scaling};

/// Scaled problem data.
pub(crate) struct AdmmData {
    pub n: usize,
    pub m: usize,
    /// Scaled P, q (and the rows of A and G, whose scaling they carry).
    pub scaled: ScaledQp,
    /// Unscaled C (the two-sided rows, stacked from the problem).
    stacked: Stacked,
    /// Scaled C = diag(r) C D (m × n) and its transpose (columns = rows of C).
    pub c: CscMatrix,
    pub ct: CscMatrix,
    ct_map: Vec<usize>,
    pub l: Vec<f64>,
    pub u: Vec<f64>,
    pub rows: Vec<Row>,
    /// Row i of the original problem equals `row_scale[i]` times row i of the scaled one
    /// (1/E, 1/F, or D for a bound row): unscaled row residual = scaled · `row_scale`.
    pub row_scale: Vec<f64>,
    /// Unscaled multiplier of row i = scaled · `dual_scale[i]` (E/c, F/c, 1/(c D)).
    pub dual_scale: Vec<f64>,
    /// Unscaled l and u (for the infeasibility certificate).
    pub l_orig: Vec<f64>,
    pub u_orig: Vec<f64>,
    pub n_eq: usize,
    pub n_ineq: usize,
    scaling_iterations: usize,
}

impl AdmmData {
    /// Scales `qp` and stacks its rows.
    pub fn new(qp: &Qp, scaling_iterations: usize) -> Self {
        let layout = RowLayout::new(qp);
        let scaled = ScaledQp::new(qp, &layout, false, Equilibrate::ruiz(scaling_iterations));
        let rows = layout.two_sided_rows();
        let stacked = Stacked::new(qp, &rows);
        let c = stacked.matrix.clone();
        let (ct, ct_map) = c.transpose_with_map();
        let m = rows.len();
        let mut d = Self {
            n: qp.n(),
            m,
            scaled,
            stacked,
            c,
            ct,
            ct_map,
            l: vec![0.0; m],
            u: vec![0.0; m],
            rows,
            row_scale: vec![1.0; m],
            dual_scale: vec![1.0; m],
            l_orig: vec![0.0; m],
            u_orig: vec![0.0; m],
            n_eq: qp.n_eq(),
            n_ineq: qp.n_ineq(),
            scaling_iterations,
        };
        d.fill(qp);
        d
    }

    /// Reloads the numbers of `qp` (same structure); `rescale` equilibrates afresh, otherwise
    /// the scaling of the last setup is kept (a sequence whose matrices stay fixed keeps its
    /// factorisation).
    pub fn refresh(&mut self, qp: &Qp, rescale: bool) {
        self.scaled.refresh(
            qp,
            rescale.then_some(Equilibrate::ruiz(self.scaling_iterations)),
        );
        self.stacked.refill(qp);
        self.fill(qp);
    }

    /// Scales the stacked rows and their sides with the current scaling.
    fn fill(&mut self, qp: &Qp) {
        let s = &self.scaled.scaling;
        let mut k_ineq = 0;
        for (i, row) in self.rows.iter().enumerate() {
            let (rs, ds) = match row.source {
                Source::Eq(r) => (1.0 / s.e[r], s.e[r] / s.c),
                Source::Ineq(_) => {
                    let f = s.f[k_ineq];
                    k_ineq += 1;
                    (1.0 / f, f / s.c)
                }
                Source::Bound(j) => (s.d[j], 1.0 / (s.c * s.d[j])),
            };
            self.row_scale[i] = rs;
            self.dual_scale[i] = ds;
        }
        // C̃ = diag(1 / row_scale) C D.
        self.c
            .values_mut()
            .copy_from_slice(self.stacked.matrix.values());
        let inv: &mut Vec<f64> = &mut self.l;
        for (v, r) in inv.iter_mut().zip(&self.row_scale) {
            *v = 1.0 / r;
        }
        self.c.scale(inv, &s.d);
        self.c.transpose_values_into(&self.ct_map, &mut self.ct);
        two_sided_into(qp, &self.rows, &mut self.l_orig, &mut self.u_orig);
        for i in 0..self.m {
            // Scaled sides: a row scaled by 1/row_scale moves its sides the same way.
            self.l[i] = self.l_orig[i] / self.row_scale[i];
            self.u[i] = self.u_orig[i] / self.row_scale[i];
        }
    }

    /// Scaled P (both triangles).
    pub fn p(&self) -> &CscMatrix {
        &self.scaled.p
    }

    /// Scaled q.
    pub fn q(&self) -> &[f64] {
        &self.scaled.q
    }

    /// The scaling.
    pub fn scaling(&self) -> &Scaling {
        &self.scaled.scaling
    }

    /// Whether row i is an equality (l = u).
    pub fn is_equality(&self, i: usize) -> bool {
        self.l[i] == self.u[i]
    }
}
