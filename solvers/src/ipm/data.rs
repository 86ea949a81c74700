//! The problem as the interior point sees it, in the shared one-sided layout
//! ([`crate::layout`]): scaled, with fixed variables as equalities, rows of `G` with `h = +∞`
//! dropped, and every inequality (rows of `G`, then finite lower bounds, then finite upper
//! bounds) in one vector Ĝ x ≤ ĥ of length m. [`IpmData::refresh`] reloads the numbers of a
//! problem of the same structure in place.

use crate::ipm::IpmEquilibration;
use crate::layout::{add_duals, scatter_duals, Row, RowLayout, Source};
use crate::scaling::{Equilibrate, ScaledQp};
use crate::{CscMatrix, Qp, Scaling};

/// The scaling that `equilibration` means with `passes` Ruiz passes (none at all with 0).
fn equilibrate(passes: usize, equilibration: IpmEquilibration) -> Equilibrate {
    match equilibration {
        _ if passes == 0 => Equilibrate::ruiz(0),
        IpmEquilibration::Ruiz => Equilibrate::ruiz(passes),
        IpmEquilibration::CostOnly => Equilibrate::cost_only(),
    }
}

/// Scaled internal problem data.
pub(crate) struct IpmData {
    pub n: usize,
    /// Equality rows: the rows of `A`, then one row per fixed variable.
    pub me: usize,
    /// Rows of `G` kept (finite `h`).
    pub mg: usize,
    /// Total inequalities: `mg` + lower bounds + upper bounds.
    pub m: usize,
    /// The rows, scaled.
    pub scaled: ScaledQp,
    /// ĥ: `h` of the kept rows, then −lb of the lower-bounded variables, then ub.
    pub h_hat: Vec<f64>,
    pub layout: RowLayout,
    /// The inequality rows in order (kept rows of G, lower bounds, upper bounds).
    pub ineq_rows: Vec<Row>,
    /// Original number of `A` rows.
    pub me_orig: usize,
    /// Original number of `G` rows.
    pub mg_orig: usize,
    scaling_iterations: usize,
    /// The equilibration of the last refresh.
    equilibration: IpmEquilibration,
}

impl IpmData {
    /// Converts and scales `qp` (`scaling_iterations` Ruiz passes when `equilibration` asks
    /// for them; 0: no scaling at all).
    pub fn new(qp: &Qp, scaling_iterations: usize, equilibration: IpmEquilibration) -> Self {
        let layout = RowLayout::new(qp);
        let how = equilibrate(scaling_iterations, equilibration);
        let scaled = ScaledQp::new(qp, &layout, true, how);
        let me = scaled.eq_rows.len();
        let mg = scaled.g_rows.len();
        let m = mg + layout.lower.len() + layout.upper.len();
        let mut d = Self {
            n: qp.n(),
            me,
            mg,
            m,
            scaled,
            h_hat: vec![0.0; m],
            ineq_rows: layout.inequality_rows(),
            me_orig: qp.n_eq(),
            mg_orig: qp.n_ineq(),
            layout,
            scaling_iterations,
            equilibration,
        };
        d.fill_h_hat();
        d
    }

    /// Reloads the numbers of `qp` (same structure), equilibrating afresh as `rescale` says,
    /// or keeping the scaling of the last refresh (`None`).
    pub fn refresh(&mut self, qp: &Qp, rescale: Option<IpmEquilibration>) {
        if let Some(e) = rescale {
            self.equilibration = e;
        }
        let how = rescale.map(|e| equilibrate(self.scaling_iterations, e));
        self.scaled.refresh(qp, how);
        self.fill_h_hat();
    }

    /// The equilibration of the last refresh.
    pub fn equilibration(&self) -> IpmEquilibration {
        self.equilibration
    }

    fn fill_h_hat(&mut self) {
        let s = &self.scaled;
        let (hg, rest) = self.h_hat.split_at_mut(self.mg);
        let (hl, hu) = rest.split_at_mut(self.layout.lower.len());
        hg.copy_from_slice(&s.h);
        for (o, &i) in hl.iter_mut().zip(&self.layout.lower) {
            *o = -s.lb[i];
        }
        for (o, &i) in hu.iter_mut().zip(&self.layout.upper) {
            *o = s.ub[i];
        }
    }

    /// Scaled cost matrix (both triangles).
    pub fn p(&self) -> &CscMatrix {
        &self.scaled.p
    }

    /// Scaled linear cost.
    pub fn q(&self) -> &[f64] {
        &self.scaled.q
    }

    /// Scaled equality rows.
    pub fn a(&self) -> &CscMatrix {
        &self.scaled.a.matrix
    }

    /// Scaled equality right-hand side.
    pub fn b(&self) -> &[f64] {
        &self.scaled.b
    }

    /// Scaled kept rows of G.
    pub fn g(&self) -> &CscMatrix {
        &self.scaled.g.matrix
    }

    /// The scaling.
    pub fn scaling(&self) -> &Scaling {
        &self.scaled.scaling
    }

    /// Variables with a finite lower bound (not fixed).
    pub fn lower(&self) -> &[usize] {
        &self.layout.lower
    }

    /// Variables with a finite upper bound (not fixed).
    pub fn upper(&self) -> &[usize] {
        &self.layout.upper
    }

    /// Fixed variables, in the order of their equality rows.
    pub fn fixed(&self) -> &[usize] {
        &self.layout.fixed
    }

    /// Original row of `G` of each kept row.
    pub fn g_rows(&self) -> &[usize] {
        &self.layout.g_rows
    }

    /// `out ← out + Ĝ x`.
    pub fn ghat_mul_add(&self, x: &[f64], out: &mut [f64]) {
        let (og, rest) = out.split_at_mut(self.mg);
        let (ol, ou) = rest.split_at_mut(self.layout.lower.len());
        self.g().mul_add(1.0, x, og);
        for (o, &i) in ol.iter_mut().zip(&self.layout.lower) {
            *o -= x[i];
        }
        for (o, &i) in ou.iter_mut().zip(&self.layout.upper) {
            *o += x[i];
        }
    }

    /// `out ← out + Ĝᵀ z`.
    pub fn ghat_tmul_add(&self, z: &[f64], out: &mut [f64]) {
        let (zg, rest) = z.split_at(self.mg);
        let (zl, zu) = rest.split_at(self.layout.lower.len());
        self.g().tmul_add(1.0, zg, out);
        for (&v, &i) in zl.iter().zip(&self.layout.lower) {
            out[i] -= v;
        }
        for (&v, &i) in zu.iter().zip(&self.layout.upper) {
            out[i] += v;
        }
    }

    /// Maps a scaled internal iterate to the original problem's `(x, y, z, z_box)` in `out`:
    /// x = D x̃; an equality row's multiplier is E ỹ / c (a fixed variable's row gives its
    /// z_box), a row of G's F z̃ / c, a bound row's z̃ / (c D).
    pub fn unscale_into(&self, x: &[f64], y: &[f64], z: &[f64], out: &mut crate::SolverOutput) {
        let s = self.scaling();
        let ic = 1.0 / s.c;
        for i in 0..self.n {
            out.x[i] = s.d[i] * x[i];
        }
        let (oy, oz, ozb) = (&mut out.y, &mut out.z, &mut out.z_box);
        scatter_duals(&self.scaled.eq_rows, y, |k, _| s.e[k] * ic, oy, oz, ozb);
        add_duals(
            &self.ineq_rows,
            z,
            |k, row| match row.source {
                Source::Bound(i) => ic / s.d[i],
                _ => s.f[k] * ic,
            },
            oy,
            oz,
            ozb,
        );
    }
}
