//! Compressed sparse column matrices.

use serde::{Deserialize, Serialize};

use crate::QpError;

/// A sparse matrix in compressed sparse column (CSC) form.
///
/// Invariants (checked by every constructor): `col_ptr` has `ncols + 1` non-decreasing entries
/// starting at 0 and ending at `nnz`; row indices inside each column are strictly increasing
/// and smaller than `nrows`; `row_idx` and `values` both have `nnz` entries. Explicit zeros
/// are allowed and kept, so that a sequence of instances can share one sparsity pattern.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CscRaw")]
pub struct CscMatrix {
    nrows: usize,
    ncols: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
}

/// The serialised form of a [`CscMatrix`], checked by [`CscMatrix::new`] when read back.
#[derive(Deserialize)]
struct CscRaw {
    nrows: usize,
    ncols: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
}

impl TryFrom<CscRaw> for CscMatrix {
    type Error = QpError;
    fn try_from(r: CscRaw) -> Result<Self, QpError> {
        CscMatrix::new(r.nrows, r.ncols, r.col_ptr, r.row_idx, r.values)
    }
}

/// max(m, |v|) for the equilibration's norms, as one comparison (`f64::max` also orders NaN,
/// which costs a second one; the entries here are finite and the running maxima start at 0, so
/// the result is the same).
#[inline(always)]
fn abs_max(m: f64, v: f64) -> f64 {
    let a = v.abs();
    if a > m {
        a
    } else {
        m
    }
}

impl CscMatrix {
    /// Builds a matrix from its raw CSC arrays, checking every invariant.
    pub fn new(
        nrows: usize,
        ncols: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        values: Vec<f64>,
    ) -> Result<Self, QpError> {
        let bad = |why: String| Err(QpError::InvalidSparse(why));
        if col_ptr.len() != ncols + 1 {
            return bad(format!(
                "col_ptr has {} entries, expected ncols + 1 = {}",
                col_ptr.len(),
                ncols + 1
            ));
        }
        if col_ptr[0] != 0 {
            return bad("col_ptr[0] must be 0".into());
        }
        let nnz = col_ptr[ncols];
        if row_idx.len() != nnz || values.len() != nnz {
            return bad(format!(
                "col_ptr ends at {nnz} but there are {} row indices and {} values",
                row_idx.len(),
                values.len()
            ));
        }
        for j in 0..ncols {
            if col_ptr[j] > col_ptr[j + 1] {
                return bad(format!("col_ptr decreases at column {j}"));
            }
            let rows = &row_idx[col_ptr[j]..col_ptr[j + 1]];
            for (k, &i) in rows.iter().enumerate() {
                if i >= nrows {
                    return bad(format!("row index {i} out of range in column {j}"));
                }
                if k > 0 && rows[k - 1] >= i {
                    return bad(format!(
                        "row indices of column {j} are not strictly increasing"
                    ));
                }
            }
        }
        Ok(Self {
            nrows,
            ncols,
            col_ptr,
            row_idx,
            values,
        })
    }

    /// An `nrows × ncols` matrix without entries.
    pub fn zeros(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            col_ptr: vec![0; ncols + 1],
            row_idx: Vec::new(),
            values: Vec::new(),
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Self {
        Self {
            nrows: n,
            ncols: n,
            col_ptr: (0..=n).collect(),
            row_idx: (0..n).collect(),
            values: vec![1.0; n],
        }
    }

    /// Builds a matrix from a dense row-major array, dropping exact zeros.
    pub fn from_dense(nrows: usize, ncols: usize, row_major: &[f64]) -> Result<Self, QpError> {
        if row_major.len() != nrows * ncols {
            return Err(QpError::InvalidSparse(format!(
                "dense data has {} entries, expected {nrows} × {ncols}",
                row_major.len()
            )));
        }
        let mut col_ptr = Vec::with_capacity(ncols + 1);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        col_ptr.push(0);
        for j in 0..ncols {
            for i in 0..nrows {
                let v = row_major[i * ncols + j];
                if v != 0.0 {
                    row_idx.push(i);
                    values.push(v);
                }
            }
            col_ptr.push(row_idx.len());
        }
        Ok(Self {
            nrows,
            ncols,
            col_ptr,
            row_idx,
            values,
        })
    }

    /// Builds a matrix from dense rows (each of length `ncols`), dropping exact zeros.
    pub fn from_rows(ncols: usize, rows: &[Vec<f64>]) -> Result<Self, QpError> {
        let mut flat = Vec::with_capacity(rows.len() * ncols);
        for (i, r) in rows.iter().enumerate() {
            if r.len() != ncols {
                return Err(QpError::InvalidSparse(format!(
                    "row {i} has {} entries, expected {ncols}",
                    r.len()
                )));
            }
            flat.extend_from_slice(r);
        }
        Self::from_dense(rows.len(), ncols, &flat)
    }

    /// Builds a matrix from triplets `(rows[k], cols[k], vals[k])`; duplicates are summed and
    /// explicit zeros are kept as structural entries.
    pub fn from_triplets(
        nrows: usize,
        ncols: usize,
        rows: &[usize],
        cols: &[usize],
        vals: &[f64],
    ) -> Result<Self, QpError> {
        if rows.len() != cols.len() || rows.len() != vals.len() {
            return Err(QpError::InvalidSparse(format!(
                "triplet arrays have different lengths ({}, {}, {})",
                rows.len(),
                cols.len(),
                vals.len()
            )));
        }
        let mut count = vec![0usize; ncols + 1];
        for (k, (&i, &j)) in rows.iter().zip(cols).enumerate() {
            if i >= nrows || j >= ncols {
                return Err(QpError::InvalidSparse(format!(
                    "triplet {k} at ({i}, {j}) is outside a {nrows} × {ncols} matrix"
                )));
            }
            count[j + 1] += 1;
        }
        for j in 0..ncols {
            count[j + 1] += count[j];
        }
        let mut next = count.clone();
        let mut ri = vec![0usize; rows.len()];
        let mut rv = vec![0.0; rows.len()];
        for ((&i, &j), &v) in rows.iter().zip(cols).zip(vals) {
            let p = next[j];
            ri[p] = i;
            rv[p] = v;
            next[j] += 1;
        }
        // Sort each column by row and merge duplicates.
        let mut col_ptr = Vec::with_capacity(ncols + 1);
        let mut row_idx = Vec::with_capacity(rows.len());
        let mut values = Vec::with_capacity(rows.len());
        col_ptr.push(0);
        let mut order: Vec<usize> = Vec::new();
        for j in 0..ncols {
            order.clear();
            order.extend(count[j]..count[j + 1]);
            order.sort_by_key(|&p| ri[p]);
            for &p in &order {
                if row_idx.len() > col_ptr[j] && *row_idx.last().unwrap() == ri[p] {
                    *values.last_mut().unwrap() += rv[p];
                } else {
                    row_idx.push(ri[p]);
                    values.push(rv[p]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        Ok(Self {
            nrows,
            ncols,
            col_ptr,
            row_idx,
            values,
        })
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Column pointers (`ncols + 1` entries).
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// Row index of every stored entry.
    pub fn row_idx(&self) -> &[usize] {
        &self.row_idx
    }

    /// Value of every stored entry.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Mutable values (the pattern stays fixed).
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Whether `other` has the same shape and sparsity pattern.
    pub fn same_pattern(&self, other: &CscMatrix) -> bool {
        self.nrows == other.nrows
            && self.ncols == other.ncols
            && self.col_ptr == other.col_ptr
            && self.row_idx == other.row_idx
    }

    /// Iterates over `(row, col, value)` of the stored entries, column by column.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.ncols).flat_map(move |j| {
            (self.col_ptr[j]..self.col_ptr[j + 1])
                .map(move |p| (self.row_idx[p], j, self.values[p]))
        })
    }

    /// The entry at `(i, j)` (zero when not stored).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if j >= self.ncols {
            return 0.0;
        }
        let rows = &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]];
        match rows.binary_search(&i) {
            Ok(k) => self.values[self.col_ptr[j] + k],
            Err(_) => 0.0,
        }
    }

    /// `y ← y + alpha · A x`.
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        debug_assert_eq!(x.len(), self.ncols);
        debug_assert_eq!(y.len(), self.nrows);
        for j in 0..self.ncols {
            let xj = alpha * x[j];
            if xj == 0.0 {
                continue;
            }
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                y[self.row_idx[p]] += self.values[p] * xj;
            }
        }
    }

    /// `y ← y + alpha · Aᵀ x`.
    pub fn tmul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        debug_assert_eq!(x.len(), self.nrows);
        debug_assert_eq!(y.len(), self.ncols);
        for j in 0..self.ncols {
            let mut acc = 0.0;
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                acc += self.values[p] * x[self.row_idx[p]];
            }
            y[j] += alpha * acc;
        }
    }

    /// The transpose, as a new CSC matrix.
    pub fn transpose(&self) -> CscMatrix {
        let mut count = vec![0usize; self.nrows + 1];
        for &i in &self.row_idx {
            count[i + 1] += 1;
        }
        for i in 0..self.nrows {
            count[i + 1] += count[i];
        }
        let mut next = count.clone();
        let mut row_idx = vec![0usize; self.nnz()];
        let mut values = vec![0.0; self.nnz()];
        for j in 0..self.ncols {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[p];
                let q = next[i];
                row_idx[q] = j;
                values[q] = self.values[p];
                next[i] += 1;
            }
        }
        CscMatrix {
            nrows: self.ncols,
            ncols: self.nrows,
            col_ptr: count,
            row_idx,
            values,
        }
    }

    /// The transpose and, for each stored entry of `self`, its position in the transpose's
    /// values: a numeric update of `self` is then copied into the transpose in place
    /// ([`CscMatrix::transpose_values_into`]).
    pub fn transpose_with_map(&self) -> (CscMatrix, Vec<usize>) {
        let t = self.transpose();
        let mut next = t.col_ptr[..self.nrows].to_vec();
        let mut map = vec![0usize; self.nnz()];
        for j in 0..self.ncols {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[p];
                map[p] = next[i];
                next[i] += 1;
            }
        }
        (t, map)
    }

    /// Copies the values of `self` into its transpose `t` through the map of
    /// [`CscMatrix::transpose_with_map`].
    pub fn transpose_values_into(&self, map: &[usize], t: &mut CscMatrix) {
        for (&p, &v) in map.iter().zip(&self.values) {
            t.values[p] = v;
        }
    }

    /// The upper triangle (entries with `row ≤ col`).
    pub fn upper_triangle(&self) -> CscMatrix {
        let mut col_ptr = Vec::with_capacity(self.ncols + 1);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        col_ptr.push(0);
        for j in 0..self.ncols {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                if self.row_idx[p] <= j {
                    row_idx.push(self.row_idx[p]);
                    values.push(self.values[p]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        CscMatrix {
            nrows: self.nrows,
            ncols: self.ncols,
            col_ptr,
            row_idx,
            values,
        }
    }

    /// The rows `rows` (in that order, repetitions allowed), each scaled by `scale[k]`.
    pub fn select_rows(&self, rows: &[usize], scale: &[f64]) -> CscMatrix {
        let t = self.transpose();
        let mut col_ptr = Vec::with_capacity(rows.len() + 1);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        col_ptr.push(0);
        for (k, &i) in rows.iter().enumerate() {
            for p in t.col_ptr[i]..t.col_ptr[i + 1] {
                row_idx.push(t.row_idx[p]);
                values.push(t.values[p] * scale[k]);
            }
            col_ptr.push(row_idx.len());
        }
        CscMatrix {
            nrows: self.ncols,
            ncols: rows.len(),
            col_ptr,
            row_idx,
            values,
        }
        .transpose()
    }

    /// Stacks `blocks` vertically (all with the same number of columns).
    pub fn vstack(blocks: &[&CscMatrix]) -> Result<CscMatrix, QpError> {
        let ncols = blocks.first().map_or(0, |b| b.ncols);
        if let Some(b) = blocks.iter().find(|b| b.ncols != ncols) {
            return Err(QpError::DimensionMismatch(format!(
                "cannot stack a matrix with {} columns on one with {ncols}",
                b.ncols
            )));
        }
        let nrows = blocks.iter().map(|b| b.nrows).sum();
        let nnz = blocks.iter().map(|b| b.nnz()).sum();
        let mut col_ptr = Vec::with_capacity(ncols + 1);
        let mut row_idx = Vec::with_capacity(nnz);
        let mut values = Vec::with_capacity(nnz);
        col_ptr.push(0);
        for j in 0..ncols {
            let mut offset = 0;
            for b in blocks {
                for p in b.col_ptr[j]..b.col_ptr[j + 1] {
                    row_idx.push(b.row_idx[p] + offset);
                    values.push(b.values[p]);
                }
                offset += b.nrows;
            }
            col_ptr.push(row_idx.len());
        }
        Ok(CscMatrix {
            nrows,
            ncols,
            col_ptr,
            row_idx,
            values,
        })
    }

    /// The matrix widened to `ncols` columns: after its own, empty columns but for
    /// `count` from column `first` on, which hold `value` at rows 0, 1, …, count − 1 — the
    /// block [M 0 value·I 0] with I of order `count`. An error when the new columns do not fit
    /// (`first` before the matrix's own end, `first + count` beyond `ncols`, or `count` beyond
    /// its rows).
    pub fn with_unit_columns(
        mut self,
        ncols: usize,
        first: usize,
        count: usize,
        value: f64,
    ) -> Result<CscMatrix, QpError> {
        if first < self.ncols || first + count > ncols || count > self.nrows {
            return Err(QpError::DimensionMismatch(format!(
                "columns {first}..{} of a {} × {ncols} matrix with its first {} columns taken",
                first + count,
                self.nrows,
                self.ncols
            )));
        }
        let nnz = self.nnz();
        self.col_ptr.reserve(ncols - self.ncols);
        self.row_idx.reserve(count);
        self.values.reserve(count);
        for c in self.ncols..ncols {
            if (first..first + count).contains(&c) {
                self.row_idx.push(c - first);
                self.values.push(value);
            }
            self.col_ptr.push(self.row_idx.len());
        }
        debug_assert_eq!(self.row_idx.len(), nnz + count);
        self.ncols = ncols;
        Ok(self)
    }

    /// Dense row-major copy.
    pub fn to_dense(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.nrows * self.ncols];
        for (i, j, v) in self.iter() {
            d[i * self.ncols + j] += v;
        }
        d
    }

    /// Dense rows (for JSON and tests).
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        let d = self.to_dense();
        (0..self.nrows)
            .map(|i| d[i * self.ncols..(i + 1) * self.ncols].to_vec())
            .collect()
    }

    /// Scales row `i` by `row[i]` and column `j` by `col[j]`: `A ← diag(row) A diag(col)`.
    pub fn scale(&mut self, row: &[f64], col: &[f64]) {
        for j in 0..self.ncols {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                self.values[p] *= row[self.row_idx[p]] * col[j];
            }
        }
    }

    /// `col_out[j] ← max(col_out[j], max_i |A_ij|)` for every column and, when given,
    /// `row_out[i] ← max(row_out[i], max_j |A_ij|)` for every row, in one pass over the
    /// entries.
    pub fn abs_max_into(&self, col_out: &mut [f64], row_out: Option<&mut [f64]>) {
        match row_out {
            None => self.col_abs_max_into(col_out),
            Some(row_out) => {
                for j in 0..self.ncols {
                    let mut m = col_out[j];
                    for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                        let v = self.values[p];
                        m = abs_max(m, v);
                        let i = self.row_idx[p];
                        row_out[i] = abs_max(row_out[i], v);
                    }
                    col_out[j] = m;
                }
            }
        }
    }

    /// [`CscMatrix::scale`] (A ← diag(row) A diag(col)), then [`CscMatrix::abs_max_into`] of
    /// the scaled matrix, in one pass over the entries: the same numbers as the two calls.
    pub fn scale_abs_max_into(
        &mut self,
        row: &[f64],
        col: &[f64],
        col_out: &mut [f64],
        row_out: Option<&mut [f64]>,
    ) {
        match row_out {
            None => {
                for j in 0..self.ncols {
                    let mut m = col_out[j];
                    for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                        let v = self.values[p] * (row[self.row_idx[p]] * col[j]);
                        self.values[p] = v;
                        m = abs_max(m, v);
                    }
                    col_out[j] = m;
                }
            }
            Some(row_out) => {
                for j in 0..self.ncols {
                    let mut m = col_out[j];
                    for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                        let i = self.row_idx[p];
                        let v = self.values[p] * (row[i] * col[j]);
                        self.values[p] = v;
                        m = abs_max(m, v);
                        row_out[i] = abs_max(row_out[i], v);
                    }
                    col_out[j] = m;
                }
            }
        }
    }

    /// `out[j] ← max(out[j], max_i |A_ij|)` for every column.
    pub fn col_abs_max_into(&self, out: &mut [f64]) {
        for j in 0..self.ncols {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                out[j] = abs_max(out[j], self.values[p]);
            }
        }
    }

    /// `out[i] ← max(out[i], max_j |A_ij|)` for every row.
    pub fn row_abs_max_into(&self, out: &mut [f64]) {
        for (p, &i) in self.row_idx.iter().enumerate() {
            out[i] = abs_max(out[i], self.values[p]);
        }
    }

    /// First stored entry that is not finite, as `(row, col)`.
    pub fn first_non_finite(&self) -> Option<(usize, usize)> {
        self.iter().find(|e| !e.2.is_finite()).map(|e| (e.0, e.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triplets_merge_duplicates_and_sort() {
        let m = CscMatrix::from_triplets(3, 2, &[2, 0, 2, 1], &[0, 0, 0, 1], &[1.0, 2.0, 3.0, 0.0])
            .unwrap();
        assert_eq!(m.col_ptr(), &[0, 2, 3]);
        assert_eq!(m.row_idx(), &[0, 2, 1]);
        assert_eq!(m.values(), &[2.0, 4.0, 0.0]);
        assert_eq!(m.get(2, 0), 4.0);
        assert_eq!(m.get(1, 0), 0.0);
    }

    #[test]
    fn transpose_and_products_agree_with_dense() {
        let d = [1.0, 0.0, 2.0, 0.0, 3.0, -1.0];
        let m = CscMatrix::from_dense(2, 3, &d).unwrap();
        let t = m.transpose();
        assert_eq!(t.to_dense(), vec![1.0, 0.0, 0.0, 3.0, 2.0, -1.0]);
        let mut y = vec![1.0, 1.0];
        m.mul_add(2.0, &[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![1.0 + 2.0 * 7.0, 1.0 + 2.0 * 3.0]);
        let mut z = vec![0.0; 3];
        m.tmul_add(1.0, &[1.0, 2.0], &mut z);
        assert_eq!(z, vec![1.0, 6.0, 0.0]);
    }

    #[test]
    fn invalid_raw_arrays_are_errors() {
        assert!(CscMatrix::new(2, 1, vec![0, 2], vec![1, 0], vec![1.0, 1.0]).is_err());
        assert!(CscMatrix::new(2, 1, vec![0, 1], vec![2], vec![1.0]).is_err());
        assert!(CscMatrix::new(2, 1, vec![0, 2], vec![0], vec![1.0]).is_err());
        assert!(CscMatrix::from_triplets(2, 2, &[2], &[0], &[1.0]).is_err());
    }

    #[test]
    fn unit_columns_beside_a_matrix() {
        // [M 0 −I 0] with M 3 × 2, two empty columns, then −I of order 2 and one empty column.
        let m = CscMatrix::from_dense(3, 2, &[1.0, 0.0, 0.0, 2.0, 3.0, 4.0]).unwrap();
        let w = m.clone().with_unit_columns(7, 4, 2, -1.0).unwrap();
        assert_eq!((w.nrows(), w.ncols()), (3, 7));
        #[rustfmt::skip]
        let want = [
            1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0,
            0.0, 2.0, 0.0, 0.0, 0.0, -1.0, 0.0,
            3.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        assert_eq!(w.to_dense(), want);
        // The same matrix as the triplets give (rows in order, the same arrays).
        let (r, c, v): (Vec<_>, Vec<_>, Vec<_>) =
            m.iter().chain([(0, 4, -1.0), (1, 5, -1.0)]).fold(
                (vec![], vec![], vec![]),
                |(mut r, mut c, mut v), (i, j, x)| {
                    r.push(i);
                    c.push(j);
                    v.push(x);
                    (r, c, v)
                },
            );
        assert_eq!(w, CscMatrix::from_triplets(3, 7, &r, &c, &v).unwrap());
        // Columns that do not fit: before M's end, past the width, more than the rows.
        assert!(m.clone().with_unit_columns(7, 1, 2, -1.0).is_err());
        assert!(m.clone().with_unit_columns(5, 4, 2, -1.0).is_err());
        assert!(m.clone().with_unit_columns(9, 2, 4, -1.0).is_err());
        assert_eq!(m.clone().with_unit_columns(2, 2, 0, 1.0).unwrap(), m);
    }

    #[test]
    fn select_rows_and_vstack() {
        let m = CscMatrix::from_dense(3, 2, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        let s = m.select_rows(&[2, 0], &[1.0, -1.0]);
        assert_eq!(s.to_dense(), vec![5.0, 6.0, -1.0, -2.0]);
        let v = CscMatrix::vstack(&[&s, &CscMatrix::identity(2)]).unwrap();
        assert_eq!(v.nrows(), 4);
        assert_eq!(v.get(3, 1), 1.0);
    }
}
