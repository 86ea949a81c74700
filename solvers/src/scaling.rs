//! Ruiz equilibration of a QP (as in OSQP, Stellato et al. 2020, §5.1), shared by the own
//! solvers.
//!
//! The scaled problem has x = D x̃, cost c·(½ x̃ᵀ D P D x̃ + qᵀ D x̃), rows E A D x̃ = E b and
//! F G D x̃ ≤ F h, bounds lb / D ≤ x̃ ≤ ub / D. Its multipliers map back as y = E ỹ / c,
//! z = F z̃ / c, z_box = z̃_box / (c D).

use crate::layout::{one_sided_rhs_into, Row, RowLayout, Stacked};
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

/// What an equilibration does: `passes` Ruiz passes on the KKT matrix (none: the variables
/// and rows keep their units), then, with `cost`, the cost factor c.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Equilibrate {
    pub passes: usize,
    pub cost: bool,
}

impl Equilibrate {
    /// OSQP's scaling: `passes` Ruiz passes and the cost factor (nothing with no pass).
    pub fn ruiz(passes: usize) -> Self {
        Self {
            passes,
            cost: passes > 0,
        }
    }

    /// The cost factor alone (D = E = F = I).
    pub fn cost_only() -> Self {
        Self {
            passes: 0,
            cost: true,
        }
    }
}

/// A norm kept within [MIN_NORM, MAX_NORM] for a scaling factor: 1 below MIN_NORM (an empty or
/// zero row or column is left unscaled), MAX_NORM above it. Written as a select, without a
/// branch, so that the loops over a pass's factors (1/√limit(v) for every row and column)
/// vectorise: scalar, they were 7 % of a wbc-hqp level 0's setup and solve (perf).
#[inline(always)]
fn limit(norm: f64) -> f64 {
    let capped = norm.min(MAX_NORM);
    if norm < MIN_NORM {
        1.0
    } else {
        capped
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
        let mut s = Self::identity(p.ncols(), a.nrows(), g.nrows());
        let mut work = RuizWork::new(p.ncols(), a.nrows(), g.nrows());
        s.equilibrate_in_place(p, q, a, g, Equilibrate::ruiz(iterations), &mut work);
        s
    }

    /// [`Scaling::equilibrate`] into this scaling's buffers, with scratch held by the caller:
    /// nothing is allocated.
    pub(crate) fn equilibrate_in_place(
        &mut self,
        p: &mut CscMatrix,
        q: &mut [f64],
        a: &mut CscMatrix,
        g: &mut CscMatrix,
        how: Equilibrate,
        w: &mut RuizWork,
    ) {
        let n = p.ncols();
        self.d.iter_mut().for_each(|v| *v = 1.0);
        self.e.iter_mut().for_each(|v| *v = 1.0);
        self.f.iter_mut().for_each(|v| *v = 1.0);
        self.c = 1.0;
        // The maxima of the unscaled matrices; then each pass scales and, in the same sweep
        // over the entries, takes the maxima the next pass needs (after the last one, only
        // P's column maxima, for the cost factor): the numbers of separate sweeps.
        let zero = |w: &mut RuizWork| {
            w.col.iter_mut().for_each(|v| *v = 0.0);
            w.row_a.iter_mut().for_each(|v| *v = 0.0);
            w.row_g.iter_mut().for_each(|v| *v = 0.0);
        };
        if how.passes > 0 {
            zero(w);
            p.abs_max_into(&mut w.col, None);
            a.abs_max_into(&mut w.col, Some(&mut w.row_a));
            g.abs_max_into(&mut w.col, Some(&mut w.row_g));
        }
        for pass in 0..how.passes {
            for (o, &v) in w.dd.iter_mut().zip(&w.col) {
                *o = 1.0 / limit(v).sqrt();
            }
            for (o, &v) in w.de.iter_mut().zip(&w.row_a) {
                *o = 1.0 / limit(v).sqrt();
            }
            for (o, &v) in w.df.iter_mut().zip(&w.row_g) {
                *o = 1.0 / limit(v).sqrt();
            }
            zero(w);
            p.scale_abs_max_into(&w.dd, &w.dd, &mut w.col, None);
            if pass + 1 < how.passes {
                a.scale_abs_max_into(&w.de, &w.dd, &mut w.col, Some(&mut w.row_a));
                g.scale_abs_max_into(&w.df, &w.dd, &mut w.col, Some(&mut w.row_g));
            } else {
                a.scale(&w.de, &w.dd);
                g.scale(&w.df, &w.dd);
            }
            for (qi, di) in q.iter_mut().zip(&w.dd) {
                *qi *= di;
            }
            self.d.iter_mut().zip(&w.dd).for_each(|(v, x)| *v *= x);
            self.e.iter_mut().zip(&w.de).for_each(|(v, x)| *v *= x);
            self.f.iter_mut().zip(&w.df).for_each(|(v, x)| *v *= x);
        }
        // Cost scaling: bring the mean column norm of P and the norm of q near one.
        if how.cost {
            if how.passes == 0 {
                w.col.iter_mut().for_each(|v| *v = 0.0);
                p.col_abs_max_into(&mut w.col);
            }
            let mean = if n > 0 {
                w.col.iter().sum::<f64>() / n as f64
            } else {
                0.0
            };
            let qn = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let c = 1.0 / limit(mean.max(qn));
            p.values_mut().iter_mut().for_each(|v| *v *= c);
            q.iter_mut().for_each(|v| *v *= c);
            self.c = c;
        }
    }

    /// Scales right-hand sides and bounds: b ← E b, h ← F h, lb ← lb / D, ub ← ub / D
    /// (infinite entries stay infinite).
    pub fn scale_rhs(&self, b: &mut [f64], h: &mut [f64], lb: &mut [f64], ub: &mut [f64]) {
        b.iter_mut().zip(&self.e).for_each(|(v, s)| *v *= s);
        h.iter_mut().zip(&self.f).for_each(|(v, s)| *v *= s);
        lb.iter_mut().zip(&self.d).for_each(|(v, s)| *v /= s);
        ub.iter_mut().zip(&self.d).for_each(|(v, s)| *v /= s);
    }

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

/// Scratch of the Ruiz passes, sized once.
#[derive(Clone, Debug)]
pub(crate) struct RuizWork {
    col: Vec<f64>,
    row_a: Vec<f64>,
    row_g: Vec<f64>,
    dd: Vec<f64>,
    de: Vec<f64>,
    df: Vec<f64>,
}

impl RuizWork {
    pub fn new(n: usize, me: usize, mi: usize) -> Self {
        Self {
            col: vec![0.0; n],
            row_a: vec![0.0; me],
            row_g: vec![0.0; mi],
            dd: vec![0.0; n],
            de: vec![0.0; me],
            df: vec![0.0; mi],
        }
    }
}

/// A QP prepared for the own solvers, from the shared [`RowLayout`]: the equality rows (the
/// rows of `A`, and the fixed variables when asked), the rows of G with a finite h (the
/// others never bind), and everything scaled — by Ruiz equilibration, or by the scaling kept
/// from the last one. [`ScaledQp::refresh`] reloads a problem of the same structure in place.
pub(crate) struct ScaledQp {
    pub p: CscMatrix,
    pub q: Vec<f64>,
    /// Scaled equality rows.
    pub a: Stacked,
    pub b: Vec<f64>,
    /// Scaled kept rows of G.
    pub g: Stacked,
    pub h: Vec<f64>,
    pub lb: Vec<f64>,
    pub ub: Vec<f64>,
    /// The equality rows and the kept rows of G, as stacked in `a` and `g`.
    pub eq_rows: Vec<Row>,
    pub g_rows: Vec<Row>,
    pub scaling: Scaling,
    work: RuizWork,
}

impl ScaledQp {
    /// Stacks and scales `qp` as `how` says; with `fixed_as_equalities` the fixed variables are
    /// equality rows after those of `A`.
    pub fn new(qp: &Qp, layout: &RowLayout, fixed_as_equalities: bool, how: Equilibrate) -> Self {
        let eq_rows = if fixed_as_equalities {
            layout.equality_rows()
        } else {
            layout.equality_rows()[..layout.n_eq].to_vec()
        };
        let g_rows = layout.g_rows();
        let (me, mg) = (eq_rows.len(), g_rows.len());
        let mut s = Self {
            p: qp.p().clone(),
            q: qp.q().to_vec(),
            a: Stacked::new(qp, &eq_rows),
            b: vec![0.0; me],
            g: Stacked::new(qp, &g_rows),
            h: vec![0.0; mg],
            lb: qp.lb().to_vec(),
            ub: qp.ub().to_vec(),
            eq_rows,
            g_rows,
            scaling: Scaling::identity(qp.n(), me, mg),
            work: RuizWork::new(qp.n(), me, mg),
        };
        s.refresh(qp, Some(how));
        s
    }

    /// Reloads the numbers of `qp` (the structure stacked): `Some(how)` equilibrates afresh,
    /// `None` keeps the current scaling. Nothing is allocated.
    pub fn refresh(&mut self, qp: &Qp, rescale: Option<Equilibrate>) {
        self.p.values_mut().copy_from_slice(qp.p().values());
        self.q.copy_from_slice(qp.q());
        self.a.refill(qp);
        self.g.refill(qp);
        one_sided_rhs_into(qp, &self.eq_rows, &mut self.b);
        one_sided_rhs_into(qp, &self.g_rows, &mut self.h);
        self.lb.copy_from_slice(qp.lb());
        self.ub.copy_from_slice(qp.ub());
        match rescale {
            Some(how) => self.scaling.equilibrate_in_place(
                &mut self.p,
                &mut self.q,
                &mut self.a.matrix,
                &mut self.g.matrix,
                how,
                &mut self.work,
            ),
            None => self.scaling.apply(
                &mut self.p,
                &mut self.q,
                &mut self.a.matrix,
                &mut self.g.matrix,
            ),
        }
        self.scaling
            .scale_rhs(&mut self.b, &mut self.h, &mut self.lb, &mut self.ub);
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

    /// The passes as separate sweeps (maxima, then scaling), as written before they were
    /// fused: the fused passes must give the same numbers, bit for bit.
    fn separate_sweeps(
        p: &mut CscMatrix,
        q: &mut [f64],
        a: &mut CscMatrix,
        g: &mut CscMatrix,
        how: Equilibrate,
    ) -> Scaling {
        let (n, me, mi) = (p.ncols(), a.nrows(), g.nrows());
        let mut s = Scaling::identity(n, me, mi);
        for _ in 0..how.passes {
            let (mut col, mut ra, mut rg) = (vec![0.0; n], vec![0.0; me], vec![0.0; mi]);
            p.col_abs_max_into(&mut col);
            a.col_abs_max_into(&mut col);
            g.col_abs_max_into(&mut col);
            a.row_abs_max_into(&mut ra);
            g.row_abs_max_into(&mut rg);
            let inv =
                |v: &Vec<f64>| -> Vec<f64> { v.iter().map(|&x| 1.0 / limit(x).sqrt()).collect() };
            let (dd, de, df) = (inv(&col), inv(&ra), inv(&rg));
            p.scale(&dd, &dd);
            a.scale(&de, &dd);
            g.scale(&df, &dd);
            q.iter_mut().zip(&dd).for_each(|(v, x)| *v *= x);
            s.d.iter_mut().zip(&dd).for_each(|(v, x)| *v *= x);
            s.e.iter_mut().zip(&de).for_each(|(v, x)| *v *= x);
            s.f.iter_mut().zip(&df).for_each(|(v, x)| *v *= x);
        }
        if !how.cost {
            return s;
        }
        let mut col = vec![0.0; n];
        p.col_abs_max_into(&mut col);
        let qn = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let c = 1.0 / limit((col.iter().sum::<f64>() / n as f64).max(qn));
        p.values_mut().iter_mut().for_each(|v| *v *= c);
        q.iter_mut().for_each(|v| *v *= c);
        s.c = c;
        s
    }

    #[test]
    fn fused_passes_give_the_numbers_of_separate_sweeps() {
        let mut rng = crate::random::Rng::new(7);
        let sparse = |rng: &mut crate::random::Rng, m: usize, n: usize| {
            let mut dense = vec![0.0; m * n];
            for v in dense.iter_mut() {
                if rng.uniform() < 0.3 {
                    // Entries over twelve orders of magnitude, either sign.
                    *v = rng.normal() * 10f64.powf(rng.range(-6.0, 6.0));
                }
            }
            CscMatrix::from_dense(m, n, &dense).unwrap()
        };
        for (passes, cost) in [0, 1, 2, 10]
            .into_iter()
            .flat_map(|k| [(k, false), (k, true)])
        {
            let how = Equilibrate { passes, cost };
            let (n, me, mi) = (9, 4, 6);
            let p0 = sparse(&mut rng, n, n);
            let a0 = sparse(&mut rng, me, n);
            let g0 = sparse(&mut rng, mi, n);
            let q0: Vec<f64> = (0..n).map(|_| rng.normal() * 1e3).collect();
            let (mut p1, mut a1, mut g1, mut q1) = (p0.clone(), a0.clone(), g0.clone(), q0.clone());
            let mut s1 = Scaling::identity(n, me, mi);
            let mut work = RuizWork::new(n, me, mi);
            s1.equilibrate_in_place(&mut p1, &mut q1, &mut a1, &mut g1, how, &mut work);
            let (mut p2, mut a2, mut g2, mut q2) = (p0, a0, g0, q0);
            let s2 = separate_sweeps(&mut p2, &mut q2, &mut a2, &mut g2, how);
            assert_eq!(s1, s2, "{how:?}");
            assert_eq!(p1.values(), p2.values());
            assert_eq!(a1.values(), a2.values());
            assert_eq!(g1.values(), g2.values());
            assert_eq!(q1, q2);
        }
    }
}
