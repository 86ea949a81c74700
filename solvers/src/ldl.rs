//! LDLᵀ factorisation of quasi-definite KKT matrices, sparse (faer's supernodal/simplicial
//! Cholesky module) or dense, behind one interface.
//!
//! The matrix is given once as the upper triangle of its sparsity pattern, with the expected
//! sign of every pivot (+1 on the primal block, −1 on the dual block). The sparse backend
//! computes an AMD ordering once, permutes the pattern once, and then factors with the identity
//! ordering, so that a numeric refactorisation only scatters values and factors into buffers
//! owned here: nothing is allocated after [`Ldl::new`].

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, MatRef, Par, Side, Spec};

use crate::CscMatrix;

/// Which factorisation to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LdlBackend {
    /// faer's sparse LDLᵀ with an AMD ordering computed once.
    Sparse,
    /// faer's dense in-place LDLᵀ.
    Dense,
    /// Dense when the matrix dimension is at most the given size; above it, dense when the
    /// sparse factor would be dense anyway (fill above [`DENSE_FILL`] of the triangle, up to
    /// [`DENSE_MAX_DIM`]), sparse otherwise.
    Auto(usize),
}

/// Fill ratio nnz(L) / (n(n+1)/2) above which [`LdlBackend::Auto`] prefers the dense backend.
pub const DENSE_FILL: f64 = 0.5;

/// Largest dimension [`LdlBackend::Auto`] ever factors densely.
pub const DENSE_MAX_DIM: usize = 1500;

/// The factorisation failed: a pivot was zero even after dynamic regularisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LdlError {
    /// Pivot index (in the factorisation's own ordering).
    pub index: usize,
}

/// Dynamic regularisation of pivots: a pivot of the wrong sign, or of magnitude below
/// `epsilon`, is replaced by `sign · delta`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PivotRegularization {
    /// Threshold below which a pivot is replaced.
    pub epsilon: f64,
    /// Value of a replaced pivot.
    pub delta: f64,
}

enum Inner {
    Sparse(Box<SparseLdl>),
    Dense(DenseLdl),
}

/// An LDLᵀ factorisation of a symmetric quasi-definite matrix with a fixed sparsity pattern.
pub struct Ldl {
    inner: Inner,
}

impl Ldl {
    /// Analyses the pattern of `upper` (the upper triangle, diagonal included) with pivot signs
    /// `signs`, choosing the backend.
    pub fn new(upper: &CscMatrix, signs: &[i8], backend: LdlBackend) -> Result<Self, String> {
        let n = upper.ncols();
        if upper.nrows() != n || signs.len() != n {
            return Err(format!(
                "KKT pattern is {} × {n} with {} signs",
                upper.nrows(),
                signs.len()
            ));
        }
        let inner = match backend {
            LdlBackend::Dense => Inner::Dense(DenseLdl::new(upper, signs)?),
            LdlBackend::Auto(limit) if n <= limit => Inner::Dense(DenseLdl::new(upper, signs)?),
            LdlBackend::Sparse => Inner::Sparse(Box::new(SparseLdl::new(upper, signs)?)),
            LdlBackend::Auto(_) => {
                let sparse = SparseLdl::new(upper, signs)?;
                let triangle = n as f64 * (n as f64 + 1.0) / 2.0;
                if n <= DENSE_MAX_DIM && sparse.l_values.len() as f64 >= DENSE_FILL * triangle {
                    Inner::Dense(DenseLdl::new(upper, signs)?)
                } else {
                    Inner::Sparse(Box::new(sparse))
                }
            }
        };
        Ok(Self { inner })
    }

    /// Whether the dense backend was chosen.
    pub fn is_dense(&self) -> bool {
        matches!(self.inner, Inner::Dense(_))
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        match &self.inner {
            Inner::Sparse(s) => s.n,
            Inner::Dense(d) => d.n,
        }
    }

    /// Factors the matrix whose upper-triangle values are `values` (aligned with the pattern
    /// given to [`Ldl::new`]).
    pub fn factorize(&mut self, values: &[f64], reg: PivotRegularization) -> Result<(), LdlError> {
        match &mut self.inner {
            Inner::Sparse(s) => s.factorize(values, reg),
            Inner::Dense(d) => d.factorize(values, reg),
        }
    }

    /// Solves `K x = rhs` in place with the last factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        match &mut self.inner {
            Inner::Sparse(s) => s.solve(rhs),
            Inner::Dense(d) => d.solve(rhs),
        }
    }
}

/// The AMD ordering of a symmetric pattern (upper triangle): `(perm, perm_inv)` with
/// `perm[new] = old`.
fn amd_permutation(upper: &CscMatrix) -> Result<(Vec<usize>, Vec<usize>), String> {
    // faer's AMD itself, as its symbolic Cholesky with `SymmetricOrdering::Amd` calls it (the
    // same control, so the same ordering), without the symbolic factorisation that call also
    // makes and this one would throw away.
    let n = upper.ncols();
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    if n > 0 {
        let control = CholeskySymbolicParams::default().amd_params;
        let mut mem =
            MemBuffer::try_new(amd::order_maybe_unsorted_scratch::<usize>(n, upper.nnz()))
                .map_err(|_| "out of memory for the AMD ordering".to_string())?;
        amd::order_maybe_unsorted(
            &mut perm,
            &mut perm_inv,
            SymbolicSparseColMatRef::new_checked(n, n, upper.col_ptr(), None, upper.row_idx()),
            control,
            MemStack::new(&mut mem),
        )
        .map_err(|e| format!("AMD ordering failed: {e:?}"))?;
    }
    Ok((perm, perm_inv))
}

struct SparseLdl {
    n: usize,
    /// `perm[new] = old`.
    perm: Vec<usize>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    /// Input entry `k` goes to `values[scatter[k]]`.
    scatter: Vec<usize>,
    signs: Vec<i8>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    /// The elimination reach of every row when the factorisation is simplicial (see
    /// [`Reach`]); `None` for a supernodal one, which faer factors.
    reach: Option<Reach>,
    mem: MemBuffer,
    work: Vec<f64>,
    /// The numeric factorisation's cursor into each column of L (its dense row is `work`).
    next: Vec<usize>,
}

/// Most entries of L for which [`SparseLdl`] keeps the reach lists (4 bytes an entry); above
/// it faer's numeric factorisation recomputes them at every factorisation.
const REACH_MAX: usize = 1 << 24;

/// For every row k of L, the columns j < k with L_kj ≠ 0 in the order faer's up-looking
/// simplicial LDLᵀ visits them (its `ereach`: the paths up the elimination tree from the
/// entries of the matrix's column k, each path pushed in front of the last). The pattern does
/// not change between factorisations, so it is computed once: faer recomputes it at every
/// factorisation, which was a third of the numeric factorisation's time on the thesis-form
/// wbc-qp (`ereach` 9 % and the `copy_within` of its stack 4.7 % of a cold dr-ipm solve, against
/// 14 % for the arithmetic; perf over the seeded corpus). Visiting the same columns in the same
/// order, [`SparseLdl::factorize`] does the same floating-point operations as faer's and gives
/// the same factors, bit for bit (checked in the tests).
struct Reach {
    ptr: Vec<usize>,
    idx: Vec<u32>,
}

impl Reach {
    /// The reach lists of the upper pattern `(col_ptr, row_idx)` whose simplicial factor has
    /// the column pointers and row indices `(l_ptr, l_idx)` (each column's diagonal first, then
    /// its rows in increasing order, as faer stores them); `None` if the lists would be too
    /// long or do not match the factor's pattern.
    fn new(col_ptr: &[usize], row_idx: &[usize], l_ptr: &[usize], l_idx: &[usize]) -> Option<Self> {
        let n = col_ptr.len() - 1;
        let l_nnz = l_ptr[n];
        if l_nnz > REACH_MAX || n >= u32::MAX as usize {
            return None;
        }
        // The elimination tree: a column's parent is its first row below the diagonal.
        let parent: Vec<usize> = (0..n)
            .map(|j| {
                if l_ptr[j + 1] - l_ptr[j] > 1 {
                    l_idx[l_ptr[j] + 1]
                } else {
                    NO_PARENT
                }
            })
            .collect();
        let mut visited = vec![NO_PARENT; n];
        let mut stack = vec![0u32; n];
        let mut ptr = Vec::with_capacity(n + 1);
        let mut idx = Vec::with_capacity(l_nnz - n);
        ptr.push(0);
        for k in 0..n {
            let mut top = n;
            visited[k] = k;
            for &start in &row_idx[col_ptr[k]..col_ptr[k + 1]] {
                if start >= k {
                    continue;
                }
                let mut i = start;
                let mut len = 0;
                while visited[i] != k {
                    // Every path ends at k, which is visited; a root before it means the
                    // factor's pattern is not this matrix's.
                    if i == NO_PARENT || len >= top {
                        return None;
                    }
                    stack[len] = i as u32;
                    len += 1;
                    visited[i] = k;
                    i = parent[i];
                    if i == NO_PARENT {
                        return None;
                    }
                }
                stack.copy_within(..len, top - len);
                top -= len;
            }
            idx.extend_from_slice(&stack[top..]);
            ptr.push(idx.len());
        }
        (idx.len() == l_nnz - n).then_some(Self { ptr, idx })
    }
}

const NO_PARENT: usize = usize::MAX;

impl SparseLdl {
    fn new(upper: &CscMatrix, signs: &[i8]) -> Result<Self, String> {
        let n = upper.ncols();
        let (perm, perm_inv) = amd_permutation(upper)?;
        // Permute the pattern once: entry (i, j) moves to (inv[i], inv[j]), kept upper.
        let nnz = upper.nnz();
        let mut target = Vec::with_capacity(nnz);
        let mut count = vec![0usize; n + 1];
        for (i, j, _) in upper.iter() {
            let (a, b) = (perm_inv[i], perm_inv[j]);
            let (r, c) = (a.min(b), a.max(b));
            target.push((r, c));
            count[c + 1] += 1;
        }
        for c in 0..n {
            count[c + 1] += count[c];
        }
        // The entries ordered by (column, row), keys unique: two stable counting passes, by
        // row and then by column (the comparison sort this replaces was 4 % of a cold dr-ipm
        // solve on the thesis-form wbc-qp).
        let mut row_start = vec![0usize; n + 1];
        for &(r, _) in &target {
            row_start[r + 1] += 1;
        }
        for r in 0..n {
            row_start[r + 1] += row_start[r];
        }
        let mut by_row = vec![0usize; nnz];
        for (k, &(r, _)) in target.iter().enumerate() {
            by_row[row_start[r]] = k;
            row_start[r] += 1;
        }
        let mut col_next = count[..n].to_vec();
        let mut order = vec![0usize; nnz];
        for &k in &by_row {
            let c = target[k].1;
            order[col_next[c]] = k;
            col_next[c] += 1;
        }
        let mut row_idx = vec![0usize; nnz];
        let mut scatter = vec![0usize; nnz];
        for (pos, &k) in order.iter().enumerate() {
            row_idx[pos] = target[k].0;
            scatter[k] = pos;
        }
        let col_ptr = count;
        let symbolic = factorize_symbolic_cholesky(
            SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx),
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| format!("symbolic analysis failed: {e:?}"))?;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(
                Par::Seq,
                Spec::<LdltParams, f64>::default(),
            ),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let signs = perm.iter().map(|&old| signs[old]).collect();
        let reach = match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(l) => {
                Reach::new(&col_ptr, &row_idx, l.col_ptr(), l.row_idx())
            }
            SymbolicCholeskyRaw::Supernodal(_) => None,
        };
        Ok(Self {
            n,
            l_values: vec![0.0; symbolic.len_val()],
            reach,
            next: vec![0; n],
            perm,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
            scatter,
            signs,
            symbolic,
            mem: MemBuffer::new(req),
            work: vec![0.0; n],
        })
    }

    fn factorize(&mut self, values: &[f64], reg: PivotRegularization) -> Result<(), LdlError> {
        for (k, &v) in values.iter().enumerate() {
            self.values[self.scatter[k]] = v;
        }
        self.factorize_simplicial(reg)
    }

    /// faer's numeric factorisation of the values scattered by [`SparseLdl::factorize`].
    fn factorize_faer(&mut self, reg: PivotRegularization) -> Result<(), LdlError> {
        let a = SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(
                self.n,
                self.n,
                &self.col_ptr,
                None,
                &self.row_idx,
            ),
            &self.values,
        );
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                Side::Upper,
                LdltRegularization {
                    dynamic_regularization_signs: Some(&self.signs),
                    dynamic_regularization_delta: reg.delta,
                    dynamic_regularization_epsilon: reg.epsilon,
                },
                Par::Seq,
                MemStack::new(&mut self.mem),
                Spec::<LdltParams, f64>::default(),
            )
            .map(|_| ())
            .map_err(|e| match e {
                faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                    LdlError { index }
                }
            })
    }

    /// The up-looking simplicial LDLᵀ of faer (`factorize_simplicial_numeric_ldlt`, the same
    /// operations in the same order and the same dynamic regularisation of the pivots) with
    /// the reach lists computed at setup ([`Reach`]); faer's own factorisation where there are
    /// none (a supernodal factor, or lists too long to keep). The factors go where faer's
    /// would, so faer's triangular solves use them.
    fn factorize_simplicial(&mut self, reg: PivotRegularization) -> Result<(), LdlError> {
        let (Some(reach), SymbolicCholeskyRaw::Simplicial(l)) = (&self.reach, self.symbolic.raw())
        else {
            // Reach lists are kept only for a simplicial factor.
            return self.factorize_faer(reg);
        };
        let (l_ptr, l_idx) = (l.col_ptr(), l.row_idx());
        let lv = &mut self.l_values;
        // The solves' buffer serves as the dense row; a failed factorisation, or a solve, may
        // leave entries behind.
        let x = &mut self.work;
        x.iter_mut().for_each(|v| *v = 0.0);
        self.next.copy_from_slice(&l_ptr[..self.n]);
        let eps = reg.epsilon.abs();
        let delta = reg.delta.abs();
        for k in 0..self.n {
            for p in self.col_ptr[k]..self.col_ptr[k + 1] {
                x[self.row_idx[p]] += self.values[p];
            }
            let mut d = x[k];
            x[k] = 0.0;
            for &j in &reach.idx[reach.ptr[k]..reach.ptr[k + 1]] {
                let j = j as usize;
                let j_start = l_ptr[j];
                self.next[j] += 1;
                let row_pos = self.next[j];
                let xj = x[j];
                x[j] = 0.0;
                let lkj = xj * lv[j_start].recip();
                for (&i, &lij) in l_idx[j_start + 1..row_pos]
                    .iter()
                    .zip(&lv[j_start + 1..row_pos])
                {
                    x[i] -= lij * xj;
                }
                d -= lkj * xj;
                lv[row_pos] = lkj;
            }
            if delta > 0.0 {
                let sign = self.signs[k];
                if sign > 0 && d <= eps {
                    d = delta;
                } else if sign < 0 && d >= -eps {
                    d = -delta;
                }
            }
            if d == 0.0 || !d.is_finite() {
                // faer's index (one past the pivot), so that both paths report alike.
                return Err(LdlError { index: k + 1 });
            }
            lv[l_ptr[k]] = d;
        }
        Ok(())
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        for (w, &old) in self.work.iter_mut().zip(&self.perm) {
            *w = rhs[old];
        }
        LdltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.work, self.n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        for (w, &old) in self.work.iter().zip(&self.perm) {
            rhs[old] = *w;
        }
    }
}

struct DenseLdl {
    n: usize,
    /// Column-major `n × n`; the lower triangle holds the permuted matrix, then L and D.
    mat: Vec<f64>,
    /// `perm[new] = old`: the AMD order of the sparse backend. Without pivoting, the order
    /// decides the stability of a quasi-definite LDLᵀ: the natural order (every primal pivot
    /// first) breaks down near the end of interior-point solves of semidefinite problems.
    perm: Vec<usize>,
    scatter: Vec<usize>,
    signs: Vec<i8>,
    work: Vec<f64>,
    mem: MemBuffer,
}

impl DenseLdl {
    fn new(upper: &CscMatrix, signs: &[i8]) -> Result<Self, String> {
        let n = upper.ncols();
        let (perm, perm_inv) = amd_permutation(upper)?;
        // Upper entry (i, j) moves to (inv[i], inv[j]), stored in the lower triangle.
        let scatter = upper
            .iter()
            .map(|(i, j, _)| {
                let (a, b) = (perm_inv[i], perm_inv[j]);
                let (r, c) = (a.max(b), a.min(b));
                c * n + r
            })
            .collect();
        let req = faer::linalg::cholesky::ldlt::factor::cholesky_in_place_scratch::<f64>(
            n,
            Par::Seq,
            Spec::<LdltParams, f64>::default(),
        );
        Ok(Self {
            n,
            mat: vec![0.0; n * n],
            signs: perm.iter().map(|&old| signs[old]).collect(),
            perm,
            scatter,
            work: vec![0.0; n],
            mem: MemBuffer::new(req),
        })
    }

    fn factorize(&mut self, values: &[f64], reg: PivotRegularization) -> Result<(), LdlError> {
        self.mat.iter_mut().for_each(|v| *v = 0.0);
        for (k, &v) in values.iter().enumerate() {
            self.mat[self.scatter[k]] = v;
        }
        faer::linalg::cholesky::ldlt::factor::cholesky_in_place(
            MatMut::from_column_major_slice_mut(&mut self.mat, self.n, self.n),
            LdltRegularization {
                dynamic_regularization_signs: Some(&self.signs),
                dynamic_regularization_delta: reg.delta,
                dynamic_regularization_epsilon: reg.epsilon,
            },
            Par::Seq,
            MemStack::new(&mut self.mem),
            Spec::<LdltParams, f64>::default(),
        )
        .map(|_| ())
        .map_err(|e| match e {
            faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                LdlError { index }
            }
        })
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        for (w, &old) in self.work.iter_mut().zip(&self.perm) {
            *w = rhs[old];
        }
        let l = MatRef::from_column_major_slice(&self.mat, self.n, self.n);
        faer::linalg::cholesky::ldlt::solve::solve_in_place_with_conj(
            l,
            l.diagonal(),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.work, self.n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        for (w, &old) in self.work.iter().zip(&self.perm) {
            rhs[old] = *w;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5 × 5 quasi-definite matrix [H Aᵀ; A −D] and its solve, in both backends.
    #[test]
    fn both_backends_solve_a_quasi_definite_system() {
        let dense = [
            4.0, 1.0, 0.0, 1.0, 2.0, //
            1.0, 3.0, 0.5, 0.0, 1.0, //
            0.0, 0.5, 2.0, 1.0, 0.0, //
            1.0, 0.0, 1.0, -1.0, 0.0, //
            2.0, 1.0, 0.0, 0.0, -0.5,
        ];
        let full = CscMatrix::from_dense(5, 5, &dense).unwrap();
        let upper = full.upper_triangle();
        let signs = [1, 1, 1, -1, -1];
        let x_true = [1.0, -2.0, 0.5, 3.0, -1.0];
        let mut b = vec![0.0; 5];
        full.mul_add(1.0, &x_true, &mut b);
        for backend in [LdlBackend::Sparse, LdlBackend::Dense] {
            let mut ldl = Ldl::new(&upper, &signs, backend).unwrap();
            ldl.factorize(
                upper.values(),
                PivotRegularization {
                    epsilon: 1e-13,
                    delta: 1e-7,
                },
            )
            .unwrap();
            let mut x = b.clone();
            ldl.solve_in_place(&mut x);
            for (a, e) in x.iter().zip(&x_true) {
                assert!((a - e).abs() < 1e-12, "{backend:?}: {a} vs {e}");
            }
            // Refactor with new values on the same pattern.
            let doubled: Vec<f64> = upper.values().iter().map(|v| 2.0 * v).collect();
            ldl.factorize(
                &doubled,
                PivotRegularization {
                    epsilon: 1e-13,
                    delta: 1e-7,
                },
            )
            .unwrap();
            let mut x = b.clone();
            ldl.solve_in_place(&mut x);
            for (a, e) in x.iter().zip(&x_true) {
                assert!((2.0 * a - e).abs() < 1e-12);
            }
        }
    }

    /// A seeded sparse quasi-definite pattern: `np` positive pivots then `nd` negative ones,
    /// off-diagonal entries with probability `density`, the diagonal dominant with its sign.
    fn random_quasi_definite(
        np: usize,
        nd: usize,
        density: f64,
        seed: u64,
    ) -> (CscMatrix, Vec<i8>) {
        let n = np + nd;
        let mut rng = crate::random::Rng::new(seed);
        let mut dense = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..j {
                if rng.uniform() < density {
                    let v = rng.range(-1.0, 1.0);
                    dense[i * n + j] = v;
                    dense[j * n + i] = v;
                }
            }
        }
        let mut signs = vec![1i8; n];
        for i in 0..n {
            let row: f64 = (0..n).map(|j| dense[i * n + j].abs()).sum();
            let s = if i < np { 1.0 } else { -1.0 };
            signs[i] = s as i8;
            dense[i * n + i] = s * (row + rng.range(0.1, 1.0));
        }
        let full = CscMatrix::from_dense(n, n, &dense).unwrap();
        (full.upper_triangle(), signs)
    }

    /// The reach lists' factorisation does faer's operations: the same factors bit for bit,
    /// the same pivots regularised and the same failure, on patterns whose elimination trees
    /// branch (a random one, and one with an empty row that has no parent).
    #[test]
    fn the_precomputed_reach_gives_faers_factors_bit_for_bit() {
        let reg = PivotRegularization {
            epsilon: 1e-13,
            delta: 1e-7,
        };
        for (np, nd, density, seed) in [(40, 25, 0.08, 1), (30, 30, 0.2, 2), (12, 0, 0.0, 3)] {
            let (upper, signs) = random_quasi_definite(np, nd, density, seed);
            let mut own = SparseLdl::new(&upper, &signs).unwrap();
            let mut theirs = SparseLdl::new(&upper, &signs).unwrap();
            assert!(
                own.reach.is_some(),
                "a simplicial factor keeps its reach lists"
            );
            let mut values = upper.values().to_vec();
            for round in 0..3 {
                // Round 1: a primal pivot zeroed (regularised to δ); round 2: a dual one made
                // positive (regularised to −δ). δ = 1 there keeps the factors bounded.
                let reg = if round == 0 {
                    reg
                } else {
                    PivotRegularization {
                        epsilon: 1e-13,
                        delta: 1.0,
                    }
                };
                if round == 1 {
                    let j = 3;
                    let k = (upper.col_ptr()[j]..upper.col_ptr()[j + 1])
                        .find(|&k| upper.row_idx()[k] == j)
                        .unwrap();
                    values[k] = 0.0;
                }
                if round == 2 && nd > 0 {
                    let j = np + 1;
                    let k = (upper.col_ptr()[j]..upper.col_ptr()[j + 1])
                        .find(|&k| upper.row_idx()[k] == j)
                        .unwrap();
                    values[k] = 1e-20;
                }
                let a = own.factorize(&values, reg);
                for (k, &v) in values.iter().enumerate() {
                    theirs.values[theirs.scatter[k]] = v;
                }
                let b = theirs.factorize_faer(reg);
                assert_eq!(a, b, "seed {seed} round {round}");
                assert!(a.is_ok(), "seed {seed} round {round}: {a:?}");
                assert_eq!(own.l_values.len(), theirs.l_values.len());
                for (x, y) in own.l_values.iter().zip(&theirs.l_values) {
                    assert_eq!(x.to_bits(), y.to_bits(), "seed {seed} round {round}");
                }
            }
            // A NaN fails both alike, and the next factorisation starts clean.
            let mut bad = values.clone();
            bad[0] = f64::NAN;
            let a = own.factorize(&bad, reg);
            for (k, &v) in bad.iter().enumerate() {
                theirs.values[theirs.scatter[k]] = v;
            }
            assert!(a.is_err());
            assert_eq!(a, theirs.factorize_faer(reg));
            let benign = PivotRegularization {
                epsilon: 1e-13,
                delta: 1.0,
            };
            own.factorize(&values, benign).unwrap();
            for (k, &v) in values.iter().enumerate() {
                theirs.values[theirs.scatter[k]] = v;
            }
            theirs.factorize_faer(benign).unwrap();
            for (x, y) in own.l_values.iter().zip(&theirs.l_values) {
                assert_eq!(x.to_bits(), y.to_bits(), "seed {seed} after a failure");
            }
        }
    }
}
