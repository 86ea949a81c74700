//! The QP in standard form and its validation.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::CscMatrix;

/// Why a problem or a matrix was rejected. Bad input is always this error, never a panic.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum QpError {
    /// The raw arrays of a sparse matrix break the CSC invariants.
    #[error("invalid sparse matrix: {0}")]
    InvalidSparse(String),
    /// Two pieces of the problem have incompatible sizes.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// A NaN or an infinity where only finite numbers are allowed.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which piece of the problem (`P`, `q`, `G`, …).
        what: &'static str,
        /// Position (linear index, or row for a matrix).
        index: usize,
    },
    /// A lower bound above its upper bound.
    #[error("lower bound {lb} exceeds upper bound {ub} for variable {index}")]
    BoundsInverted {
        /// Variable index.
        index: usize,
        /// Its lower bound.
        lb: f64,
        /// Its upper bound.
        ub: f64,
    },
    /// A value setter was asked for a change of structure (a row of G that starts or stops
    /// binding, a bound that becomes finite or fixed, another sparsity pattern).
    #[error("structure change: {0}")]
    StructureChange(String),
    /// The cost matrix is not symmetric.
    #[error("P is not symmetric: P[{row},{col}] = {a} but P[{col},{row}] = {b}")]
    NotSymmetric {
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// `P[row, col]`.
        a: f64,
        /// `P[col, row]`.
        b: f64,
    },
}

/// A convex QP in the qpsolvers standard form:
///
/// minimise ½ xᵀPx + qᵀx subject to G x ≤ h, A x = b, lb ≤ x ≤ ub.
///
/// `P` is stored whole (both triangles) and must be symmetric; `h` may hold `+∞` (a row that
/// never binds), `lb` may hold `−∞` and `ub` `+∞`. Every other number must be finite. A `Qp`
/// can only be built through [`QpBuilder::build`], which checks all of this.
///
/// Every problem carries a *pattern id*: problems built separately get different ids, a clone
/// and a problem changed through the value setters ([`Qp::set_q`], [`Qp::set_a_values`], …)
/// keep theirs. A solver set up for one problem takes another with the same id as a numeric
/// update without comparing their structures (see [`crate::Runner`]). The id is not part of
/// the problem's value: equality compares the data only.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "QpRaw", into = "QpRaw")]
pub struct Qp {
    id: u64,
    p: CscMatrix,
    q: Vec<f64>,
    g: CscMatrix,
    h: Vec<f64>,
    a: CscMatrix,
    b: Vec<f64>,
    lb: Vec<f64>,
    ub: Vec<f64>,
}

/// The serialised form of a [`Qp`]: infinite entries of h, lb and ub (which JSON cannot hold) are
/// written as `null`; reading validates the problem again.
#[derive(Clone, Serialize, Deserialize)]
struct QpRaw {
    p: CscMatrix,
    q: Vec<f64>,
    g: CscMatrix,
    h: Vec<Option<f64>>,
    a: CscMatrix,
    b: Vec<f64>,
    lb: Vec<Option<f64>>,
    ub: Vec<Option<f64>>,
}

/// `None` for an infinite value.
pub(crate) fn finite_or_none(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|x| x.is_finite().then_some(*x)).collect()
}

/// `None` becomes `inf`.
pub(crate) fn none_to(v: &[Option<f64>], inf: f64) -> Vec<f64> {
    v.iter().map(|x| x.unwrap_or(inf)).collect()
}

/// A fresh pattern id.
fn next_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl PartialEq for Qp {
    fn eq(&self, o: &Self) -> bool {
        self.p == o.p
            && self.q == o.q
            && self.g == o.g
            && self.h == o.h
            && self.a == o.a
            && self.b == o.b
            && self.lb == o.lb
            && self.ub == o.ub
    }
}

impl From<Qp> for QpRaw {
    fn from(qp: Qp) -> Self {
        Self {
            h: finite_or_none(&qp.h),
            lb: finite_or_none(&qp.lb),
            ub: finite_or_none(&qp.ub),
            p: qp.p,
            q: qp.q,
            g: qp.g,
            a: qp.a,
            b: qp.b,
        }
    }
}

impl TryFrom<QpRaw> for Qp {
    type Error = QpError;
    fn try_from(r: QpRaw) -> Result<Self, QpError> {
        let qp = Qp {
            id: next_id(),
            h: none_to(&r.h, f64::INFINITY),
            lb: none_to(&r.lb, f64::NEG_INFINITY),
            ub: none_to(&r.ub, f64::INFINITY),
            p: r.p,
            q: r.q,
            g: r.g,
            a: r.a,
            b: r.b,
        };
        qp.validate()?;
        Ok(qp)
    }
}

/// Builds a [`Qp`] piece by piece; [`QpBuilder::build`] validates.
#[derive(Clone, Debug)]
pub struct QpBuilder {
    p: CscMatrix,
    q: Vec<f64>,
    g: Option<(CscMatrix, Vec<f64>)>,
    a: Option<(CscMatrix, Vec<f64>)>,
    lb: Option<Vec<f64>>,
    ub: Option<Vec<f64>>,
}

impl QpBuilder {
    /// Inequalities `G x ≤ h`.
    pub fn inequalities(mut self, g: CscMatrix, h: Vec<f64>) -> Self {
        self.g = Some((g, h));
        self
    }

    /// Equalities `A x = b`.
    pub fn equalities(mut self, a: CscMatrix, b: Vec<f64>) -> Self {
        self.a = Some((a, b));
        self
    }

    /// Lower bounds (`−∞` for none).
    pub fn lower_bounds(mut self, lb: Vec<f64>) -> Self {
        self.lb = Some(lb);
        self
    }

    /// Upper bounds (`+∞` for none).
    pub fn upper_bounds(mut self, ub: Vec<f64>) -> Self {
        self.ub = Some(ub);
        self
    }

    /// Both bounds.
    pub fn bounds(self, lb: Vec<f64>, ub: Vec<f64>) -> Self {
        self.lower_bounds(lb).upper_bounds(ub)
    }

    /// Checks every rule of [`Qp`] and returns the problem, or the first violation.
    pub fn build(self) -> Result<Qp, QpError> {
        let n = self.p.ncols();
        let (g, h) = self
            .g
            .unwrap_or_else(|| (CscMatrix::zeros(0, n), Vec::new()));
        let (a, b) = self
            .a
            .unwrap_or_else(|| (CscMatrix::zeros(0, n), Vec::new()));
        let qp = Qp {
            id: next_id(),
            lb: self.lb.unwrap_or_else(|| vec![f64::NEG_INFINITY; n]),
            ub: self.ub.unwrap_or_else(|| vec![f64::INFINITY; n]),
            p: self.p,
            q: self.q,
            g,
            h,
            a,
            b,
        };
        qp.validate()?;
        Ok(qp)
    }
}

impl Qp {
    /// Starts a problem with cost ½ xᵀPx + qᵀx.
    pub fn builder(p: CscMatrix, q: Vec<f64>) -> QpBuilder {
        QpBuilder {
            p,
            q,
            g: None,
            a: None,
            lb: None,
            ub: None,
        }
    }

    /// Checks dimensions, finiteness, bounds and the symmetry of `P`.
    pub fn validate(&self) -> Result<(), QpError> {
        let n = self.p.ncols();
        let dim = |why: String| Err(QpError::DimensionMismatch(why));
        if self.p.nrows() != n {
            return dim(format!("P is {} × {n}, not square", self.p.nrows()));
        }
        if self.q.len() != n {
            return dim(format!("q has {} entries, P has {n} columns", self.q.len()));
        }
        if self.g.ncols() != n {
            return dim(format!("G has {} columns, expected {n}", self.g.ncols()));
        }
        if self.h.len() != self.g.nrows() {
            return dim(format!(
                "h has {} entries, G has {} rows",
                self.h.len(),
                self.g.nrows()
            ));
        }
        if self.a.ncols() != n {
            return dim(format!("A has {} columns, expected {n}", self.a.ncols()));
        }
        if self.b.len() != self.a.nrows() {
            return dim(format!(
                "b has {} entries, A has {} rows",
                self.b.len(),
                self.a.nrows()
            ));
        }
        if self.lb.len() != n || self.ub.len() != n {
            return dim(format!(
                "bounds have {} and {} entries, expected {n}",
                self.lb.len(),
                self.ub.len()
            ));
        }
        for (what, m) in [("P", &self.p), ("G", &self.g), ("A", &self.a)] {
            if let Some((i, _)) = m.first_non_finite() {
                return Err(QpError::NonFinite { what, index: i });
            }
        }
        let finite = |what: &'static str, v: &[f64]| match v.iter().position(|x| !x.is_finite()) {
            Some(index) => Err(QpError::NonFinite { what, index }),
            None => Ok(()),
        };
        finite("q", &self.q)?;
        finite("b", &self.b)?;
        if let Some(index) = self
            .h
            .iter()
            .position(|&x| x.is_nan() || x == f64::NEG_INFINITY)
        {
            return Err(QpError::NonFinite { what: "h", index });
        }
        if let Some(index) = self
            .lb
            .iter()
            .position(|&x| x.is_nan() || x == f64::INFINITY)
        {
            return Err(QpError::NonFinite { what: "lb", index });
        }
        if let Some(index) = self
            .ub
            .iter()
            .position(|&x| x.is_nan() || x == f64::NEG_INFINITY)
        {
            return Err(QpError::NonFinite { what: "ub", index });
        }
        for i in 0..n {
            if self.lb[i] > self.ub[i] {
                return Err(QpError::BoundsInverted {
                    index: i,
                    lb: self.lb[i],
                    ub: self.ub[i],
                });
            }
        }
        check_symmetric(&self.p)
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.p.ncols()
    }

    /// Number of equality rows.
    pub fn n_eq(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inequality rows.
    pub fn n_ineq(&self) -> usize {
        self.g.nrows()
    }

    /// Cost matrix (whole, symmetric).
    pub fn p(&self) -> &CscMatrix {
        &self.p
    }

    /// Linear cost.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Inequality matrix.
    pub fn g(&self) -> &CscMatrix {
        &self.g
    }

    /// Inequality right-hand side.
    pub fn h(&self) -> &[f64] {
        &self.h
    }

    /// Equality matrix.
    pub fn a(&self) -> &CscMatrix {
        &self.a
    }

    /// Equality right-hand side.
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// Lower bounds.
    pub fn lb(&self) -> &[f64] {
        &self.lb
    }

    /// Upper bounds.
    pub fn ub(&self) -> &[f64] {
        &self.ub
    }

    /// Whether some bound is finite.
    pub fn has_bounds(&self) -> bool {
        self.lb.iter().any(|v| v.is_finite()) || self.ub.iter().any(|v| v.is_finite())
    }

    /// Whether `other` has the same dimensions and sparsity patterns (so that a solver set up
    /// for `self` may take `other` as a numeric update), and the same set of finite bounds.
    pub fn same_structure(&self, other: &Qp) -> bool {
        if self.id == other.id {
            return true;
        }
        self.p.same_pattern(&other.p)
            && self.g.same_pattern(&other.g)
            && self.a.same_pattern(&other.a)
            && self.h.len() == other.h.len()
            && self
                .h
                .iter()
                .zip(&other.h)
                .all(|(x, y)| x.is_finite() == y.is_finite())
            && self
                .lb
                .iter()
                .zip(&other.lb)
                .all(|(x, y)| x.is_finite() == y.is_finite())
            && self
                .ub
                .iter()
                .zip(&other.ub)
                .all(|(x, y)| x.is_finite() == y.is_finite())
            && self
                .lb
                .iter()
                .zip(&self.ub)
                .zip(other.lb.iter().zip(&other.ub))
                .all(|((l1, u1), (l2, u2))| (l1 == u1) == (l2 == u2))
    }

    /// Whether `other` has the same values in P, A and G (what a solver's factorisation and
    /// scaling depend on): an update that passes this moves only q, b, h and the bounds.
    pub fn same_matrix_values(&self, other: &Qp) -> bool {
        self.p.values() == other.p.values()
            && self.a.values() == other.a.values()
            && self.g.values() == other.g.values()
    }

    /// The objective ½ xᵀPx + qᵀx.
    pub fn objective(&self, x: &[f64]) -> f64 {
        let mut px = vec![0.0; self.n()];
        self.p.mul_add(1.0, x, &mut px);
        0.5 * dot(x, &px) + dot(&self.q, x)
    }

    /// The pattern id (see [`Qp`]).
    pub fn pattern_id(&self) -> u64 {
        self.id
    }

    /// Replaces the linear cost (same length, finite).
    pub fn set_q(&mut self, q: &[f64]) -> Result<(), QpError> {
        check_vector("q", q, self.n(), |x| x.is_finite())?;
        self.q.copy_from_slice(q);
        Ok(())
    }

    /// Replaces the equality right-hand side (same length, finite).
    pub fn set_b(&mut self, b: &[f64]) -> Result<(), QpError> {
        check_vector("b", b, self.n_eq(), |x| x.is_finite())?;
        self.b.copy_from_slice(b);
        Ok(())
    }

    /// Replaces the inequality right-hand side: same length, and finite exactly where it was
    /// (a row that starts or stops binding changes the structure: build a new problem).
    pub fn set_h(&mut self, h: &[f64]) -> Result<(), QpError> {
        check_vector("h", h, self.n_ineq(), |x| {
            !x.is_nan() && x != f64::NEG_INFINITY
        })?;
        if let Some(i) = (0..h.len()).find(|&i| h[i].is_finite() != self.h[i].is_finite()) {
            return Err(QpError::StructureChange(format!(
                "h[{i}] changes between finite and infinite"
            )));
        }
        self.h.copy_from_slice(h);
        Ok(())
    }

    /// Replaces the bounds: same lengths, lb ≤ ub, and the same finite, infinite and fixed
    /// (lb = ub) entries as before.
    pub fn set_bounds(&mut self, lb: &[f64], ub: &[f64]) -> Result<(), QpError> {
        let n = self.n();
        check_vector("lb", lb, n, |x| !x.is_nan() && x != f64::INFINITY)?;
        check_vector("ub", ub, n, |x| !x.is_nan() && x != f64::NEG_INFINITY)?;
        for i in 0..n {
            if lb[i] > ub[i] {
                return Err(QpError::BoundsInverted {
                    index: i,
                    lb: lb[i],
                    ub: ub[i],
                });
            }
            if lb[i].is_finite() != self.lb[i].is_finite()
                || ub[i].is_finite() != self.ub[i].is_finite()
                || (lb[i] == ub[i]) != (self.lb[i] == self.ub[i])
            {
                return Err(QpError::StructureChange(format!(
                    "the bounds of variable {i} change kind (finite, infinite or fixed)"
                )));
            }
        }
        self.lb.copy_from_slice(lb);
        self.ub.copy_from_slice(ub);
        Ok(())
    }

    /// Replaces the stored values of `A` (its pattern, CSC order), all finite.
    pub fn set_a_values(&mut self, values: &[f64]) -> Result<(), QpError> {
        check_vector("A", values, self.a.nnz(), |x| x.is_finite())?;
        self.a.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Replaces the stored values of `G` (its pattern, CSC order), all finite.
    pub fn set_g_values(&mut self, values: &[f64]) -> Result<(), QpError> {
        check_vector("G", values, self.g.nnz(), |x| x.is_finite())?;
        self.g.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Replaces the stored values of `P` (its pattern, CSC order): finite, and symmetric.
    pub fn set_p_values(&mut self, values: &[f64]) -> Result<(), QpError> {
        check_vector("P", values, self.p.nnz(), |x| x.is_finite())?;
        let mut p = self.p.clone();
        p.values_mut().copy_from_slice(values);
        check_symmetric(&p)?;
        self.p.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Copies every number of `other`, a problem of the same structure, into this one's
    /// buffers (nothing is allocated), and takes its pattern id. Errors when the structures
    /// differ.
    pub fn copy_values_from(&mut self, other: &Qp) -> Result<(), QpError> {
        if self.id != other.id && !self.same_structure(other) {
            return Err(QpError::StructureChange(
                "the problems have different structures".into(),
            ));
        }
        self.p.values_mut().copy_from_slice(other.p.values());
        self.a.values_mut().copy_from_slice(other.a.values());
        self.g.values_mut().copy_from_slice(other.g.values());
        self.q.copy_from_slice(&other.q);
        self.b.copy_from_slice(&other.b);
        self.h.copy_from_slice(&other.h);
        self.lb.copy_from_slice(&other.lb);
        self.ub.copy_from_slice(&other.ub);
        self.id = other.id;
        Ok(())
    }

    /// Decomposes the problem into `(P, q, G, h, A, b, lb, ub)`.
    #[allow(clippy::type_complexity)]
    pub fn into_parts(
        self,
    ) -> (
        CscMatrix,
        Vec<f64>,
        CscMatrix,
        Vec<f64>,
        CscMatrix,
        Vec<f64>,
        Vec<f64>,
        Vec<f64>,
    ) {
        (
            self.p, self.q, self.g, self.h, self.a, self.b, self.lb, self.ub,
        )
    }
}

/// Symmetry: every stored entry must be matched by its mirror (a missing mirror is a zero),
/// to a relative tolerance that forgives the rounding of a file format.
fn check_symmetric(p: &CscMatrix) -> Result<(), QpError> {
    for (i, j, v) in p.iter() {
        if i < j {
            continue;
        }
        let w = p.get(j, i);
        if (v - w).abs() > 1e-12 * v.abs().max(w.abs()).max(1.0) {
            return Err(QpError::NotSymmetric {
                row: i,
                col: j,
                a: v,
                b: w,
            });
        }
    }
    for (i, j, w) in p.iter() {
        if i < j && p.get(j, i) == 0.0 && w != 0.0 {
            return Err(QpError::NotSymmetric {
                row: i,
                col: j,
                a: w,
                b: 0.0,
            });
        }
    }
    Ok(())
}

/// Checks the length of a replacement vector and that every entry passes `ok`.
fn check_vector(
    what: &'static str,
    v: &[f64],
    len: usize,
    ok: impl Fn(f64) -> bool,
) -> Result<(), QpError> {
    if v.len() != len {
        return Err(QpError::DimensionMismatch(format!(
            "{what} has {} entries, expected {len}",
            v.len()
        )));
    }
    match v.iter().position(|&x| !ok(x)) {
        Some(index) => Err(QpError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Dot product, summed in order. (The dual active-set method's factorisation uses
/// [`crate::kernels::dot`]; the metrics and the other solvers keep this sum: with it in its
/// place dr-ipm's closed-loop failures moved with the rounding, 3682 → 5022 of 8000 on
/// ch3-4, and nothing there got faster.)
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Infinity norm.
pub(crate) fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, x| m.max(x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p2() -> CscMatrix {
        CscMatrix::from_dense(2, 2, &[2.0, 1.0, 1.0, 2.0]).unwrap()
    }

    #[test]
    fn valid_problem_builds() {
        let qp = Qp::builder(p2(), vec![1.0, 1.0])
            .inequalities(
                CscMatrix::from_dense(1, 2, &[1.0, 1.0]).unwrap(),
                vec![f64::INFINITY],
            )
            .bounds(vec![0.0, f64::NEG_INFINITY], vec![1.0, f64::INFINITY])
            .build()
            .unwrap();
        assert_eq!(qp.n(), 2);
        assert_eq!(qp.n_ineq(), 1);
        assert!(qp.has_bounds());
    }

    #[test]
    fn json_round_trip_is_exact_and_validated() {
        let qp = Qp::builder(p2(), vec![0.1, 1.0 / 3.0])
            .inequalities(
                CscMatrix::from_dense(2, 2, &[1.0, 1.0, 0.0, 1.0]).unwrap(),
                vec![f64::INFINITY, 2.5],
            )
            .bounds(vec![0.0, f64::NEG_INFINITY], vec![1.0, f64::INFINITY])
            .build()
            .unwrap();
        let text = serde_json::to_string(&qp).unwrap();
        let back: Qp = serde_json::from_str(&text).unwrap();
        assert_eq!(back, qp);
        assert_eq!(serde_json::to_string(&back).unwrap(), text);
        // An asymmetric P, or a broken sparse matrix, is refused on reading.
        let bad = text.replacen(
            "\"values\":[2.0,1.0,1.0,2.0]",
            "\"values\":[2.0,1.0,0.5,2.0]",
            1,
        );
        assert_ne!(bad, text);
        assert!(serde_json::from_str::<Qp>(&bad).is_err());
        let broken = text.replacen("\"row_idx\":[0,1,0,1]", "\"row_idx\":[1,0,0,1]", 1);
        assert_ne!(broken, text);
        assert!(serde_json::from_str::<Qp>(&broken).is_err());
    }

    #[test]
    fn invalid_problems_are_errors() {
        let nan = Qp::builder(p2(), vec![f64::NAN, 1.0]).build();
        assert!(matches!(
            nan,
            Err(QpError::NonFinite {
                what: "q",
                index: 0
            })
        ));
        let dims = Qp::builder(p2(), vec![1.0]).build();
        assert!(matches!(dims, Err(QpError::DimensionMismatch(_))));
        let inverted = Qp::builder(p2(), vec![0.0, 0.0])
            .bounds(vec![1.0, 0.0], vec![0.0, 1.0])
            .build();
        assert!(matches!(
            inverted,
            Err(QpError::BoundsInverted { index: 0, .. })
        ));
        let asym = CscMatrix::from_dense(2, 2, &[2.0, 1.0, 0.5, 2.0]).unwrap();
        assert!(matches!(
            Qp::builder(asym, vec![0.0, 0.0]).build(),
            Err(QpError::NotSymmetric { .. })
        ));
        let upper_only = CscMatrix::from_dense(2, 2, &[2.0, 1.0, 0.0, 2.0]).unwrap();
        assert!(Qp::builder(upper_only, vec![0.0, 0.0]).build().is_err());
        let g_inf = Qp::builder(p2(), vec![0.0, 0.0])
            .inequalities(
                CscMatrix::from_dense(1, 2, &[1.0, f64::INFINITY]).unwrap(),
                vec![1.0],
            )
            .build();
        assert!(matches!(g_inf, Err(QpError::NonFinite { what: "G", .. })));
        let h_minus_inf = Qp::builder(p2(), vec![0.0, 0.0])
            .inequalities(
                CscMatrix::from_dense(1, 2, &[1.0, 1.0]).unwrap(),
                vec![f64::NEG_INFINITY],
            )
            .build();
        assert!(matches!(
            h_minus_inf,
            Err(QpError::NonFinite { what: "h", .. })
        ));
        let a_cols = Qp::builder(p2(), vec![0.0, 0.0])
            .equalities(
                CscMatrix::from_dense(1, 3, &[1.0, 1.0, 1.0]).unwrap(),
                vec![1.0],
            )
            .build();
        assert!(matches!(a_cols, Err(QpError::DimensionMismatch(_))));
    }
}
