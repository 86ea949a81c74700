//! The problem as the active-set method sees it: scaled (Ruiz), with every constraint a row
//! `cᵀv ≤ r` or `cᵀv = r` of one list, and the dense inverse Cholesky factor of P + εI.
//!
//! Rows of `G` with `h = +∞` are dropped; a fixed variable (lb = ub) is an equality row; each
//! finite bound is a row `−xᵢ ≤ −lbᵢ` or `xᵢ ≤ ubᵢ`. In phase 1 the vector v = (x, t) has one
//! more entry, the largest violation t, and a relaxed row reads `cᵀx − t ≤ r`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{
    cholesky_in_place, cholesky_in_place_scratch, LltParams, LltRegularization,
};
use faer::{MatMut, MatRef, Par, Spec};

use crate::layout::RowLayout;
use crate::scaling::{Equilibrate, ScaledQp};
use crate::{CscMatrix, Qp, Scaling, SolverOutput};

/// What a row constrains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// Row `r` of `A x = b`.
    Eq(usize),
    /// Fixed variable `i`: xᵢ = lbᵢ.
    Fixed(usize),
    /// Kept row `k` of `G x ≤ h`.
    Ineq(usize),
    /// −xᵢ ≤ −lbᵢ.
    Lower(usize),
    /// xᵢ ≤ ubᵢ.
    Upper(usize),
    /// Phase 1's −t ≤ 0.
    TBound,
}

/// One row `sign · (base row)ᵀ x − [relaxed] t ≤ sign · (base rhs)` (or `=` when `equality`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Row {
    pub kind: Kind,
    /// ±1: phase 1 splits a violated equality into its two sides.
    pub sign: f64,
    /// Phase 1: the row is relaxed by t.
    pub relaxed: bool,
    /// The row is an equality (always in the working set, multiplier of free sign).
    pub equality: bool,
}

impl Row {
    /// A phase-2 row of `kind`.
    pub fn plain(kind: Kind) -> Self {
        Self {
            kind,
            sign: 1.0,
            relaxed: false,
            equality: matches!(kind, Kind::Eq(_) | Kind::Fixed(_)),
        }
    }

    /// Coefficient of t.
    pub fn t_coef(&self) -> f64 {
        if self.relaxed || self.kind == Kind::TBound {
            -1.0
        } else {
            0.0
        }
    }
}

/// Scaled problem data and the factor J₀ = L⁻ᵀ of P + εI = L Lᵀ.
pub(crate) struct AsData {
    pub n: usize,
    /// Scaled P (both triangles).
    pub p: CscMatrix,
    pub q: Vec<f64>,
    pub a: CscMatrix,
    /// Aᵀ: its columns are the rows of A.
    pub at: CscMatrix,
    pub b: Vec<f64>,
    /// Kept rows of G (finite h).
    pub g: CscMatrix,
    pub gt: CscMatrix,
    pub h: Vec<f64>,
    /// Original row of each kept row of G.
    pub g_rows: Vec<usize>,
    pub lb: Vec<f64>,
    pub ub: Vec<f64>,
    pub scaling: Scaling,
    /// Phase-2 rows: equalities, fixed variables, rows of G, lower bounds, upper bounds.
    pub rows: Vec<Row>,
    /// Number of equality rows at the head of `rows`.
    pub n_equalities: usize,
    /// Proximal weight ε actually used (raised when the Cholesky factorisation failed).
    pub eps: f64,
    /// J₀ = L⁻ᵀ, column-major n × n (upper triangular).
    pub j0: Vec<f64>,
    pub mg_orig: usize,
}

/// Why the data could not be prepared.
pub(crate) enum DataError {
    /// P + εI is not positive definite even for a large ε: P is not semidefinite.
    NotConvex,
}

impl AsData {
    /// Scales `qp` (reusing `scaling` when given: a sequence with fixed matrices keeps the
    /// scaling, and with it the factor J₀ when `reuse_j0` holds it) and builds the rows.
    pub fn new(
        qp: &Qp,
        scaling_iterations: usize,
        eps: f64,
        keep: Option<(Scaling, f64, Vec<f64>)>,
    ) -> Result<Self, DataError> {
        let n = qp.n();
        let (kept_scaling, kept) = match keep {
            Some((s, e, j0)) => (Some(s), Some((e, j0))),
            None => (None, None),
        };
        let layout = RowLayout::new(qp);
        let scaled = match kept_scaling {
            Some(s) => {
                let mut scaled = ScaledQp::new(qp, &layout, false, Equilibrate::ruiz(0));
                scaled.scaling = s;
                scaled.refresh(qp, None);
                scaled
            }
            None => ScaledQp::new(qp, &layout, false, Equilibrate::ruiz(scaling_iterations)),
        };
        let ScaledQp {
            p,
            q,
            a,
            b,
            g,
            h,
            lb,
            ub,
            scaling,
            ..
        } = scaled;
        let (a, g) = (a.matrix, g.matrix);
        let g_rows = layout.g_rows.clone();
        let mut rows = Vec::new();
        for r in 0..a.nrows() {
            rows.push(Row::plain(Kind::Eq(r)));
        }
        rows.extend(layout.fixed.iter().map(|&i| Row::plain(Kind::Fixed(i))));
        let n_equalities = rows.len();
        rows.extend((0..g.nrows()).map(|k| Row::plain(Kind::Ineq(k))));
        rows.extend(layout.lower.iter().map(|&i| Row::plain(Kind::Lower(i))));
        rows.extend(layout.upper.iter().map(|&i| Row::plain(Kind::Upper(i))));
        let (eps, j0) = match kept {
            Some(k) => k,
            None => inverse_cholesky(&p, eps)?,
        };
        Ok(Self {
            n,
            at: a.transpose(),
            gt: g.transpose(),
            p,
            q,
            a,
            b,
            g,
            h,
            g_rows,
            lb,
            ub,
            scaling,
            rows,
            n_equalities,
            eps,
            j0,
            mg_orig: qp.n_ineq(),
        })
    }

    /// Right-hand side of `row`.
    pub fn rhs(&self, row: &Row) -> f64 {
        let base = match row.kind {
            Kind::Eq(r) => self.b[r],
            Kind::Fixed(i) => self.lb[i],
            Kind::Ineq(k) => self.h[k],
            Kind::Lower(i) => -self.lb[i],
            Kind::Upper(i) => self.ub[i],
            Kind::TBound => 0.0,
        };
        row.sign * base
    }

    /// `rowᵀ v` given the products `ax = A x` and `gx = G x` of the x part of `v`.
    pub fn value(&self, row: &Row, v: &[f64], ax: &[f64], gx: &[f64]) -> f64 {
        let base = match row.kind {
            Kind::Eq(r) => ax[r],
            Kind::Fixed(i) | Kind::Upper(i) => v[i],
            Kind::Ineq(k) => gx[k],
            Kind::Lower(i) => -v[i],
            Kind::TBound => 0.0,
        };
        let t = if v.len() > self.n { v[self.n] } else { 0.0 };
        row.sign * base + row.t_coef() * t
    }

    /// Calls `f(j, c_j)` for every nonzero of the row's normal (j = n is t).
    pub fn for_each_entry(&self, row: &Row, mut f: impl FnMut(usize, f64)) {
        let s = row.sign;
        match row.kind {
            Kind::Eq(r) => col_entries(&self.at, r, |j, v| f(j, s * v)),
            Kind::Ineq(k) => col_entries(&self.gt, k, |j, v| f(j, s * v)),
            Kind::Fixed(i) | Kind::Upper(i) => f(i, s),
            Kind::Lower(i) => f(i, -s),
            Kind::TBound => {}
        }
        let t = row.t_coef();
        if t != 0.0 {
            f(self.n, t);
        }
    }

    /// Squared norm of the row's normal.
    pub fn norm2(&self, row: &Row) -> f64 {
        let mut s = 0.0;
        self.for_each_entry(row, |_, v| s += v * v);
        s
    }
}

fn col_entries(m: &CscMatrix, j: usize, mut f: impl FnMut(usize, f64)) {
    for p in m.col_ptr()[j]..m.col_ptr()[j + 1] {
        f(m.row_idx()[p], m.values()[p]);
    }
}

/// Factors P + εI = L Lᵀ (dense) and returns ε and J₀ = L⁻ᵀ; ε is raised tenfold up to four
/// times when the factorisation breaks down (a P with rounding-level negative eigenvalues).
fn inverse_cholesky(p: &CscMatrix, eps0: f64) -> Result<(f64, Vec<f64>), DataError> {
    let n = p.ncols();
    let scale = p.values().iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let mut mem = MemBuffer::new(cholesky_in_place_scratch::<f64>(
        n,
        Par::Seq,
        Spec::<LltParams, f64>::default(),
    ));
    let mut l = vec![0.0; n * n];
    let mut eps = eps0 * scale;
    for _ in 0..5 {
        l.iter_mut().for_each(|v| *v = 0.0);
        for (i, j, v) in p.iter() {
            if i >= j {
                l[j * n + i] = v;
            }
        }
        for i in 0..n {
            l[i * n + i] += eps;
        }
        let ok = cholesky_in_place(
            MatMut::from_column_major_slice_mut(&mut l, n, n),
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Spec::<LltParams, f64>::default(),
        )
        .is_ok();
        if ok {
            let mut inv = vec![0.0; n * n];
            faer::linalg::triangular_inverse::invert_lower_triangular(
                MatMut::from_column_major_slice_mut(&mut inv, n, n),
                MatRef::from_column_major_slice(&l, n, n),
                Par::Seq,
            );
            // J₀ = (L⁻¹)ᵀ: J₀[i, k] = L⁻¹[k, i], upper triangular.
            let mut j0 = vec![0.0; n * n];
            for c in 0..n {
                for r in c..n {
                    j0[r * n + c] = inv[c * n + r];
                }
            }
            return Ok((eps, j0));
        }
        eps *= 10.0;
    }
    Err(DataError::NotConvex)
}

/// Adds the multiplier `mult` of the row `row` (scaled) to the unscaled y, z, z_box.
pub(super) fn scatter(data: &AsData, row: &Row, mult: f64, out: &mut SolverOutput) {
    let s = &data.scaling;
    let ic = 1.0 / s.c;
    match row.kind {
        Kind::Eq(r) => out.y[r] += s.e[r] * mult * ic,
        Kind::Fixed(i) | Kind::Upper(i) => out.z_box[i] += mult * ic / s.d[i],
        Kind::Lower(i) => out.z_box[i] -= mult * ic / s.d[i],
        Kind::Ineq(k) => out.z[data.g_rows[k]] += s.f[k] * mult * ic,
        Kind::TBound => {}
    }
}
