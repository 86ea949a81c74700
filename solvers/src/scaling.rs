//! Ruiz equilibration of a QP (as in OSQP, Stellato et al. 2020, §5.1), shared by the own
//! solvers.
//!
//! The scaled problem has x = D x̃, cost c·(½ x̃ᵀ D P D x̃ + qᵀ D x̃), rows E A D x̃ = E b and
//! F G D x̃ ≤ F h, bounds lb / D ≤ x̃ ≤ ub / D. Its multipliers map back as y = E ỹ / c,
//! z = F z̃ / c, z_box = z̃_box / (c D).

use crate::{CscMatrix, Qp};

/// Smallest and largest norm taken into account when scaling (as OSQP's MIN/MAX_SCALING).
const MIN_NORM: f64 = 1e-4;
const MAX_NORM: f64 = 1e4;

/// The diagonal scalings D (variables), E (equality rows), F (inequality rows) and the cost
/// factor c.
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    /// Variable scaling D.
    pub d: Vec<f64>,
    /// Equality-row scaling E.
    pub e: Vec<f64>,
    /// Inequality-row scaling F.
    pub f: Vec<f64>,
    /// Cost scaling c.
    pub c: f64,
}

fn limit(norm: f64) -> f64 {
    if norm < MIN_NORM {
        1.0
    } else {
        norm.min(MAX_NORM)
    }
}

impl Scaling {
    /// No scaling.
    pub fn identity(n: usize, me: usize, mi: usize) -> Self {
        Self {
            d: vec![1.0; n],
            e: vec![1.0; me],
            f: vec![1.0; mi],
            c: 1.0,
        }
    }

    /// Runs `iterations` Ruiz passes on the KKT matrix [P Aᵀ Gᵀ; A 0 0; G 0 0], then scales
    /// the cost; `p`, `q`, `a` and `g` are scaled in place and the scaling is returned.
    /// Right-hand sides and bounds are scaled by [`Scaling::scale_rhs`].
    pub fn equilibrate(
        p: &mut CscMatrix,
        q: &mut [f64],
        a: &mut CscMatrix,
        g: &mut CscMatrix,
        iterations: usize,
    ) -> Self {
        let n = p.ncols();
        let mut s = Self::identity(n, a.nrows(), g.nrows());
        let mut col = vec![0.0; n];
        let mut row_a = vec![0.0; a.nrows()];
        let mut row_g = vec![0.0; g.nrows()];
        for _ in 0..iterations {
            col.iter_mut().for_each(|v| *v = 0.0);
            row_a.iter_mut().for_each(|v| *v = 0.0);
            row_g.iter_mut().for_each(|v| *v = 0.0);
            p.col_abs_max_into(&mut col);
            a.col_abs_max_into(&mut col);
            g.col_abs_max_into(&mut col);
            a.row_abs_max_into(&mut row_a);
            g.row_abs_max_into(&mut row_g);
            let dd: Vec<f64> = col.iter().map(|&v| 1.0 / limit(v).sqrt()).collect();
            let de: Vec<f64> = row_a.iter().map(|&v| 1.0 / limit(v).sqrt()).collect();
            let df: Vec<f64> = row_g.iter().map(|&v| 1.0 / limit(v).sqrt()).collect();
            p.scale(&dd, &dd);
            a.scale(&de, &dd);
            g.scale(&df, &dd);
            for (qi, di) in q.iter_mut().zip(&dd) {
                *qi *= di;
            }
            s.d.iter_mut().zip(&dd).for_each(|(v, x)| *v *= x);
            s.e.iter_mut().zip(&de).for_each(|(v, x)| *v *= x);
            s.f.iter_mut().zip(&df).for_each(|(v, x)| *v *= x);
        }
        // Cost scaling: bring the mean column norm of P and the norm of q near one.
        if iterations > 0 {
            col.iter_mut().for_each(|v| *v = 0.0);
            p.col_abs_max_into(&mut col);
            let mean = if n > 0 {
                col.iter().sum::<f64>() / n as f64
            } else {
                0.0
            };
            let qn = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let c = 1.0 / limit(mean.max(qn));
            p.values_mut().iter_mut().for_each(|v| *v *= c);
            q.iter_mut().for_each(|v| *v *= c);
            s.c = c;
        }
        s
    }

    /// Scales right-hand sides and bounds: b ← E b, h ← F h, lb ← lb / D, ub ← ub / D
    /// (infinite entries stay infinite).
    pub fn scale_rhs(&self, b: &mut [f64], h: &mut [f64], lb: &mut [f64], ub: &mut [f64]) {
        b.iter_mut().zip(&self.e).for_each(|(v, s)| *v *= s);
        h.iter_mut().zip(&self.f).for_each(|(v, s)| *v *= s);
        lb.iter_mut().zip(&self.d).for_each(|(v, s)| *v /= s);
        ub.iter_mut().zip(&self.d).for_each(|(v, s)| *v /= s);
    }
}

impl Scaling {
    /// Scales `p`, `q`, `a` and `g` by this (already computed) scaling, as
    /// [`Scaling::equilibrate`] leaves them.
    pub fn apply(&self, p: &mut CscMatrix, q: &mut [f64], a: &mut CscMatrix, g: &mut CscMatrix) {
        p.scale(&self.d, &self.d);
        p.values_mut().iter_mut().for_each(|v| *v *= self.c);
        a.scale(&self.e, &self.d);
        g.scale(&self.f, &self.d);
        for (qi, di) in q.iter_mut().zip(&self.d) {
            *qi *= di * self.c;
        }
    }
}

/// A QP prepared for the own solvers: the rows of G with a finite h (the others never bind),
/// extra equality rows appended to A when asked, and everything scaled — by Ruiz
/// equilibration, or by a scaling kept from an earlier setup with the same matrices.
pub(crate) struct ScaledQp {
    pub p: CscMatrix,
    pub q: Vec<f64>,
    pub a: CscMatrix,
    pub b: Vec<f64>,
    pub g: CscMatrix,
    pub h: Vec<f64>,
    pub lb: Vec<f64>,
    pub ub: Vec<f64>,
    /// Original row of G of each kept row.
    pub g_rows: Vec<usize>,
    pub scaling: Scaling,
}

impl ScaledQp {
    pub fn new(
        qp: &Qp,
        extra_eq: Option<(CscMatrix, Vec<f64>)>,
        iterations: usize,
        keep: Option<Scaling>,
    ) -> Self {
        let g_rows: Vec<usize> = (0..qp.n_ineq())
            .filter(|&i| qp.h()[i].is_finite())
            .collect();
        let mut g = if g_rows.len() == qp.n_ineq() {
            qp.g().clone()
        } else {
            qp.g().select_rows(&g_rows, &vec![1.0; g_rows.len()])
        };
        let mut h: Vec<f64> = g_rows.iter().map(|&i| qp.h()[i]).collect();
        let (mut a, mut b) = match extra_eq {
            Some((rows, rhs)) => {
                let mut b = qp.b().to_vec();
                b.extend(rhs);
                (
                    CscMatrix::vstack(&[qp.a(), &rows])
                        .expect("extra rows have the problem's columns"),
                    b,
                )
            }
            None => (qp.a().clone(), qp.b().to_vec()),
        };
        let mut p = qp.p().clone();
        let mut q = qp.q().to_vec();
        let mut lb = qp.lb().to_vec();
        let mut ub = qp.ub().to_vec();
        let scaling = match keep {
            Some(s) => {
                s.apply(&mut p, &mut q, &mut a, &mut g);
                s
            }
            None => Scaling::equilibrate(&mut p, &mut q, &mut a, &mut g, iterations),
        };
        scaling.scale_rhs(&mut b, &mut h, &mut lb, &mut ub);
        Self {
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilibration_balances_a_badly_scaled_kkt() {
        let mut p = CscMatrix::from_dense(2, 2, &[1e4, 0.0, 0.0, 1e-2]).unwrap();
        let mut q = vec![1.0, 1.0];
        let mut a = CscMatrix::from_dense(1, 2, &[100.0, 0.01]).unwrap();
        let mut g = CscMatrix::zeros(0, 2);
        let p0 = p.clone();
        let a0 = a.clone();
        let s = Scaling::equilibrate(&mut p, &mut q, &mut a, &mut g, 25);
        // Scaled entries equal the original ones times the scalings.
        assert!(
            (p.get(0, 0) - s.c * s.d[0] * p0.get(0, 0) * s.d[0]).abs() < 1e-9 * p.get(0, 0).abs()
        );
        assert!((a.get(0, 1) - s.e[0] * a0.get(0, 1) * s.d[1]).abs() < 1e-12);
        // Column norms of the scaled KKT (before the cost factor) are near one.
        for j in 0..2 {
            let colmax = (p.get(j, j) / s.c).abs().max(a.get(0, j).abs());
            assert!(colmax > 0.3 && colmax < 3.0, "column {j}: {colmax}");
        }
    }
}
