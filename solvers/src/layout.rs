//! One constraint layout for every solver.
//!
//! Each solver sees the constraints of a [`Qp`] as rows of its own form: one-sided
//! (`cᵀx = r` and `cᵀx ≤ r`: dr-ipm, the active-set methods, Clarabel) or two-sided
//! (`l ≤ cᵀx ≤ u`: admm, OSQP). [`RowLayout`] sorts the rows of `A`, `G` and the bounds into
//! either form once, at setup; [`Stacked`] builds the matrix of a list of rows together with a
//! value map, so that a numeric update refills it in place; [`scatter_duals`] maps the
//! multipliers of the rows back to `y`, `z` and `z_box`.
//!
//! Rules every form keeps: rows of `G` whose `h` is `+∞` never bind and are left out; a fixed
//! variable (lb = ub) is an equality row `xᵢ = lbᵢ` of the one-sided form (its multiplier is
//! that variable's `z_box`); a finite lower bound is the row `−xᵢ ≤ −lbᵢ`, a finite upper bound
//! `xᵢ ≤ ubᵢ`. The row's sign carries the multiplier's sign into `z_box` (negative at an active
//! lower bound, positive at an upper one).

use crate::{CscMatrix, Qp};

/// Where a row of a solver's form comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    /// Row `i` of `A x = b`.
    Eq(usize),
    /// Row `i` of `G x ≤ h` (original index).
    Ineq(usize),
    /// A bound of variable `i`: the row is `sign · eᵢᵀ`.
    Bound(usize),
}

/// One row of a solver's form: `sign · (source row)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Row {
    /// What it constrains.
    pub source: Source,
    /// ±1 (−1 for the one-sided lower-bound rows).
    pub sign: f64,
}

impl Row {
    fn plain(source: Source) -> Self {
        Self { source, sign: 1.0 }
    }
}

/// The rows of a problem, sorted once for every form.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RowLayout {
    /// Variables.
    pub n: usize,
    /// Rows of `A`.
    pub n_eq: usize,
    /// Rows of `G` (all of them, kept or not).
    pub n_ineq: usize,
    /// Rows of `G` with a finite `h`, in order.
    pub g_rows: Vec<usize>,
    /// Fixed variables (lb = ub).
    pub fixed: Vec<usize>,
    /// Variables with a finite lower bound that are not fixed.
    pub lower: Vec<usize>,
    /// Variables with a finite upper bound that are not fixed.
    pub upper: Vec<usize>,
    /// Variables with some finite bound (fixed ones included).
    pub bounded: Vec<usize>,
}

impl RowLayout {
    /// Sorts the rows of `qp`.
    pub fn new(qp: &Qp) -> Self {
        let n = qp.n();
        let (lb, ub) = (qp.lb(), qp.ub());
        let fixed = (0..n).filter(|&i| lb[i] == ub[i]).collect();
        let lower = (0..n)
            .filter(|&i| lb[i].is_finite() && lb[i] != ub[i])
            .collect();
        let upper = (0..n)
            .filter(|&i| ub[i].is_finite() && lb[i] != ub[i])
            .collect();
        let bounded = (0..n)
            .filter(|&i| lb[i].is_finite() || ub[i].is_finite())
            .collect();
        Self {
            n,
            n_eq: qp.n_eq(),
            n_ineq: qp.n_ineq(),
            g_rows: (0..qp.n_ineq())
                .filter(|&i| qp.h()[i].is_finite())
                .collect(),
            fixed,
            lower,
            upper,
            bounded,
        }
    }

    /// Equality rows of the one-sided form: the rows of `A`, then one per fixed variable.
    pub fn equality_rows(&self) -> Vec<Row> {
        let mut rows: Vec<Row> = (0..self.n_eq).map(|i| Row::plain(Source::Eq(i))).collect();
        rows.extend(self.fixed.iter().map(|&i| Row::plain(Source::Bound(i))));
        rows
    }

    /// The kept rows of `G`.
    pub fn g_rows(&self) -> Vec<Row> {
        self.g_rows
            .iter()
            .map(|&i| Row::plain(Source::Ineq(i)))
            .collect()
    }

    /// Bound rows of the one-sided form: `−xᵢ ≤ −lbᵢ` for each lower bound, then `xᵢ ≤ ubᵢ`.
    pub fn bound_rows(&self) -> Vec<Row> {
        let mut rows: Vec<Row> = self
            .lower
            .iter()
            .map(|&i| Row {
                source: Source::Bound(i),
                sign: -1.0,
            })
            .collect();
        rows.extend(self.upper.iter().map(|&i| Row::plain(Source::Bound(i))));
        rows
    }

    /// Inequality rows of the one-sided form: the kept rows of `G`, then the bound rows.
    pub fn inequality_rows(&self) -> Vec<Row> {
        let mut rows = self.g_rows();
        rows.extend(self.bound_rows());
        rows
    }

    /// Rows of the two-sided form `l ≤ Cx ≤ u`: `A`, the kept rows of `G`, then one row per
    /// bounded variable.
    pub fn two_sided_rows(&self) -> Vec<Row> {
        let mut rows: Vec<Row> = (0..self.n_eq).map(|i| Row::plain(Source::Eq(i))).collect();
        rows.extend(self.g_rows());
        rows.extend(self.bounded.iter().map(|&i| Row::plain(Source::Bound(i))));
        rows
    }
}

/// Right-hand side of a one-sided row: `b`, `h`, the fixed value, `−lb` or `ub`, times the
/// row's sign where it applies.
pub(crate) fn one_sided_rhs(qp: &Qp, row: &Row) -> f64 {
    match row.source {
        Source::Eq(i) => qp.b()[i],
        Source::Ineq(i) => qp.h()[i],
        Source::Bound(i) if row.sign < 0.0 => -qp.lb()[i],
        Source::Bound(i) if qp.lb()[i] == qp.ub()[i] => qp.lb()[i],
        Source::Bound(i) => qp.ub()[i],
    }
}

/// Fills `out` with the one-sided right-hand sides of `rows`.
pub(crate) fn one_sided_rhs_into(qp: &Qp, rows: &[Row], out: &mut [f64]) {
    for (o, row) in out.iter_mut().zip(rows) {
        *o = one_sided_rhs(qp, row);
    }
}

/// Fills `l` and `u` with the sides of two-sided `rows` (infinite where there is none).
pub(crate) fn two_sided_into(qp: &Qp, rows: &[Row], l: &mut [f64], u: &mut [f64]) {
    for ((li, ui), row) in l.iter_mut().zip(u.iter_mut()).zip(rows) {
        (*li, *ui) = match row.source {
            Source::Eq(i) => (qp.b()[i], qp.b()[i]),
            Source::Ineq(i) => (f64::NEG_INFINITY, qp.h()[i]),
            Source::Bound(i) => (qp.lb()[i], qp.ub()[i]),
        };
    }
}

/// Writes the multipliers `duals` of `rows`, each times `scale(k, row)`, into `y`, `z` and
/// `z_box`, which are zeroed first (rows absent from the list get zero). A bound row adds
/// `sign · multiplier` to its variable's `z_box`.
pub(crate) fn scatter_duals(
    rows: &[Row],
    duals: &[f64],
    scale: impl Fn(usize, &Row) -> f64,
    y: &mut [f64],
    z: &mut [f64],
    z_box: &mut [f64],
) {
    y.iter_mut().for_each(|v| *v = 0.0);
    z.iter_mut().for_each(|v| *v = 0.0);
    z_box.iter_mut().for_each(|v| *v = 0.0);
    add_duals(rows, duals, scale, y, z, z_box);
}

/// [`scatter_duals`] without zeroing first: for a form whose rows come in several lists.
pub(crate) fn add_duals(
    rows: &[Row],
    duals: &[f64],
    scale: impl Fn(usize, &Row) -> f64,
    y: &mut [f64],
    z: &mut [f64],
    z_box: &mut [f64],
) {
    for (k, (row, &d)) in rows.iter().zip(duals).enumerate() {
        let d = d * scale(k, row);
        match row.source {
            Source::Eq(i) => y[i] += d,
            Source::Ineq(i) => z[i] += d,
            Source::Bound(i) => z_box[i] += row.sign * d,
        }
    }
}

/// Reads the multiplier of each of `rows` from `(y, z, z_box)` (the inverse of
/// [`scatter_duals`] for a warm start): a bound row's multiplier is `sign · z_box`, floored
/// at zero on the one-sided bound rows so that it has the row's sign.
pub(crate) fn gather_duals(
    rows: &[Row],
    y: Option<&[f64]>,
    z: Option<&[f64]>,
    z_box: Option<&[f64]>,
    out: &mut [f64],
) {
    for (o, row) in out.iter_mut().zip(rows) {
        *o = match row.source {
            Source::Eq(i) => y.map_or(0.0, |v| v[i]),
            Source::Ineq(i) => z.map_or(0.0, |v| v[i]),
            Source::Bound(i) => z_box.map_or(0.0, |v| row.sign * v[i]),
        };
    }
}

/// Where a stored entry of a stacked matrix takes its value from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Origin {
    /// Entry `k` of `A`'s values, times the sign.
    A(usize, f64),
    /// Entry `k` of `G`'s values, times the sign.
    G(usize, f64),
    /// A bound row's constant.
    Const(f64),
}

/// The matrix of a list of rows (row k of the matrix is `rows[k]`), with the origin of every
/// stored entry so that [`Stacked::refill`] reloads new numbers without sorting anything.
#[derive(Clone, Debug)]
pub(crate) struct Stacked {
    /// The stacked matrix, `rows.len() × n`.
    pub matrix: CscMatrix,
    origin: Vec<Origin>,
}

impl Stacked {
    /// Stacks `rows` of `qp`.
    pub fn new(qp: &Qp, rows: &[Row]) -> Self {
        let n = qp.n();
        // Position of each original row in the stack (rows may appear once each).
        let mut a_pos = vec![usize::MAX; qp.n_eq()];
        let mut g_pos = vec![usize::MAX; qp.n_ineq()];
        let mut a_sign = vec![1.0; qp.n_eq()];
        let mut g_sign = vec![1.0; qp.n_ineq()];
        // The bound rows of each variable, flat: variable j's are bounds[bound_ptr[j]..bound_ptr[j + 1]]
        // (one allocation, not one per variable).
        let mut bound_ptr = vec![0usize; n + 1];
        for row in rows {
            if let Source::Bound(i) = row.source {
                bound_ptr[i + 1] += 1;
            }
        }
        for j in 0..n {
            bound_ptr[j + 1] += bound_ptr[j];
        }
        let mut bounds = vec![(0usize, 0.0f64); bound_ptr[n]];
        let mut filled = bound_ptr[..n].to_vec();
        for (k, row) in rows.iter().enumerate() {
            match row.source {
                Source::Eq(i) => {
                    a_pos[i] = k;
                    a_sign[i] = row.sign;
                }
                Source::Ineq(i) => {
                    g_pos[i] = k;
                    g_sign[i] = row.sign;
                }
                Source::Bound(i) => {
                    bounds[filled[i]] = (k, row.sign);
                    filled[i] += 1;
                }
            }
        }
        // At most every stored entry of A and G and one per bound row.
        let cap = qp.a().nnz() + qp.g().nnz() + bounds.len();
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(cap);
        let mut values = Vec::with_capacity(cap);
        let mut origin = Vec::with_capacity(cap);
        let mut column: Vec<(usize, Origin)> = Vec::new();
        col_ptr.push(0);
        for j in 0..n {
            column.clear();
            let (a, g) = (qp.a(), qp.g());
            for p in a.col_ptr()[j]..a.col_ptr()[j + 1] {
                let i = a.row_idx()[p];
                if a_pos[i] != usize::MAX {
                    column.push((a_pos[i], Origin::A(p, a_sign[i])));
                }
            }
            for p in g.col_ptr()[j]..g.col_ptr()[j + 1] {
                let i = g.row_idx()[p];
                if g_pos[i] != usize::MAX {
                    column.push((g_pos[i], Origin::G(p, g_sign[i])));
                }
            }
            for &(k, sign) in &bounds[bound_ptr[j]..bound_ptr[j + 1]] {
                column.push((k, Origin::Const(sign)));
            }
            if !column.is_sorted_by_key(|e| e.0) {
                column.sort_by_key(|e| e.0);
            }
            for &(k, o) in &column {
                row_idx.push(k);
                origin.push(o);
                values.push(0.0);
            }
            col_ptr.push(row_idx.len());
        }
        let matrix = CscMatrix::new(rows.len(), n, col_ptr, row_idx, values)
            .expect("stacked rows are sorted and in range");
        let mut s = Self { matrix, origin };
        s.refill(qp);
        s
    }

    /// Reloads the values from `qp` (same structure as the one stacked).
    pub fn refill(&mut self, qp: &Qp) {
        let (a, g) = (qp.a().values(), qp.g().values());
        for (v, o) in self.matrix.values_mut().iter_mut().zip(&self.origin) {
            *v = match *o {
                Origin::A(p, s) => s * a[p],
                Origin::G(p, s) => s * g[p],
                Origin::Const(s) => s,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Qp {
        let p = CscMatrix::identity(3);
        let a = CscMatrix::from_dense(1, 3, &[1.0, 1.0, 0.0]).unwrap();
        let g = CscMatrix::from_dense(2, 3, &[0.0, 1.0, 2.0, 1.0, 0.0, 0.0]).unwrap();
        Qp::builder(p, vec![1.0, 2.0, 3.0])
            .equalities(a, vec![1.0])
            .inequalities(g, vec![f64::INFINITY, 4.0])
            .bounds(
                vec![0.0, f64::NEG_INFINITY, 2.0],
                vec![1.0, f64::INFINITY, 2.0],
            )
            .build()
            .unwrap()
    }

    #[test]
    fn one_sided_rows_follow_the_rules() {
        let qp = sample();
        let l = RowLayout::new(&qp);
        assert_eq!(l.g_rows, vec![1]);
        assert_eq!(l.fixed, vec![2]);
        assert_eq!(l.lower, vec![0]);
        assert_eq!(l.upper, vec![0]);
        let eq = l.equality_rows();
        let ineq = l.inequality_rows();
        let s = Stacked::new(&qp, &ineq);
        // Row 0: G row 1 = [1 0 0]; row 1: −x₀; row 2: x₀.
        assert_eq!(
            s.matrix.to_dense(),
            vec![1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
        );
        let mut r = vec![0.0; 3];
        one_sided_rhs_into(&qp, &ineq, &mut r);
        assert_eq!(r, vec![4.0, 0.0, 1.0]);
        let e = Stacked::new(&qp, &eq);
        assert_eq!(e.matrix.to_dense(), vec![1.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let mut r = vec![0.0; 2];
        one_sided_rhs_into(&qp, &eq, &mut r);
        assert_eq!(r, vec![1.0, 2.0]);
        // Multipliers: the lower-bound row's 3 is −3 on z_box, the upper's 5 is +5.
        let (mut y, mut z, mut zb) = (vec![9.0; 1], vec![9.0; 2], vec![9.0; 3]);
        scatter_duals(&ineq, &[1.0, 3.0, 5.0], |_, _| 1.0, &mut y, &mut z, &mut zb);
        assert_eq!((y, z, zb), (vec![0.0], vec![0.0, 1.0], vec![2.0, 0.0, 0.0]));
        let mut back = vec![0.0; 3];
        gather_duals(
            &ineq,
            None,
            Some(&[0.0, 1.0]),
            Some(&[-3.0, 0.0, 0.0]),
            &mut back,
        );
        assert_eq!(back, vec![1.0, 3.0, -3.0]);
    }

    #[test]
    fn two_sided_rows_and_refill() {
        let qp = sample();
        let l = RowLayout::new(&qp);
        let rows = l.two_sided_rows();
        assert_eq!(rows.len(), 1 + 1 + 2);
        let mut s = Stacked::new(&qp, &rows);
        let (mut lo, mut up) = (vec![0.0; 4], vec![0.0; 4]);
        two_sided_into(&qp, &rows, &mut lo, &mut up);
        assert_eq!(lo, vec![1.0, f64::NEG_INFINITY, 0.0, 2.0]);
        assert_eq!(up, vec![1.0, 4.0, 1.0, 2.0]);
        // New values with the same pattern are picked up in place.
        let (p, q, g, h, a, b, lb, ub) = qp.clone().into_parts();
        let mut a2 = a.clone();
        a2.values_mut().iter_mut().for_each(|v| *v *= 3.0);
        let qp2 = Qp::builder(p, q)
            .equalities(a2, b)
            .inequalities(g, h)
            .bounds(lb, ub)
            .build()
            .unwrap();
        s.refill(&qp2);
        assert_eq!(s.matrix.get(0, 0), 3.0);
        assert_eq!(s.matrix.get(1, 0), 1.0);
        assert_eq!(s.matrix.get(3, 2), 1.0);
    }
}
