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
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky,
    SymmetricOrdering,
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
    let n = upper.ncols();
    let first = factorize_symbolic_cholesky(
        SymbolicSparseColMatRef::new_checked(n, n, upper.col_ptr(), None, upper.row_idx()),
        Side::Upper,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams::default(),
    )
    .map_err(|e| format!("symbolic analysis failed: {e:?}"))?;
    Ok(match first.perm() {
        Some(p) => {
            let (fwd, inv) = p.arrays();
            (fwd.to_vec(), inv.to_vec())
        }
        None => ((0..n).collect(), (0..n).collect()),
    })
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
    mem: MemBuffer,
    work: Vec<f64>,
}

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
        let mut order: Vec<usize> = (0..nnz).collect();
        order.sort_by_key(|&k| (target[k].1, target[k].0));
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
        Ok(Self {
            n,
            l_values: vec![0.0; symbolic.len_val()],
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
}
