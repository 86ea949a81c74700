//! Assembling sparse task matrices from the dense quantities of the dynamics stack, with the
//! structural sparsity of the kinematic tree, so that every instance of a family built for the
//! same robot and contact set has the same pattern (solvers then reuse their symbolic work).

use dynamics::nalgebra::{DMatrix, DVector};
use dynamics::Model;
use solvers::CscMatrix;

/// Which velocity coordinates move which bodies.
pub(crate) struct TreeStructure {
    /// `supports[b][k]`: velocity k moves body b (its joint is b's or an ancestor's).
    supports: Vec<Vec<bool>>,
    /// Body of each velocity coordinate.
    body_of: Vec<usize>,
}

impl TreeStructure {
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let nv = model.nv();
        let body_of: Vec<usize> = (0..nv)
            .map(|k| model.body_of_velocity(k).unwrap_or(0))
            .collect();
        let mut supports = vec![vec![false; nv]; nb];
        for (b, row) in supports.iter_mut().enumerate() {
            let mut cur = Some(b);
            while let Some(c) = cur {
                let body = &model.bodies()[c];
                for k in body.idx_v..body.idx_v + body.joint.nv() {
                    row[k] = true;
                }
                cur = body.parent;
            }
        }
        Self { supports, body_of }
    }

    /// Whether velocity `k` moves body `b` (the point Jacobian of a point of b may be non-zero
    /// in column k).
    pub fn moves(&self, b: usize, k: usize) -> bool {
        self.supports[b][k]
    }

    /// Whether the mass matrix entry (i, k) may be non-zero: one joint supports the other.
    pub fn mass_entry(&self, i: usize, k: usize) -> bool {
        self.supports[self.body_of[i]][k] || self.supports[self.body_of[k]][i]
    }
}

/// Triplets of a matrix being assembled block by block.
#[derive(Default)]
pub(crate) struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    pub fn push(&mut self, r: usize, c: usize, v: f64) {
        self.rows.push(r);
        self.cols.push(c);
        self.vals.push(v);
    }

    /// Adds `scale · m[(i, j)]` at `(row + i, col + j)` for the entries where `keep(i, j)`
    /// holds (structural entries are kept even when zero).
    pub fn dense(
        &mut self,
        row: usize,
        col: usize,
        m: &DMatrix<f64>,
        scale: f64,
        keep: impl Fn(usize, usize) -> bool,
    ) {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if keep(i, j) {
                    self.push(row + i, col + j, scale * m[(i, j)]);
                }
            }
        }
    }

    /// Adds `scale · I_n` at `(row, col)`.
    pub fn identity(&mut self, row: usize, col: usize, n: usize, scale: f64) {
        for i in 0..n {
            self.push(row + i, col + i, scale);
        }
    }

    /// Adds the entries of a CSC matrix at `(row, col)`, scaled.
    pub fn csc(&mut self, row: usize, col: usize, m: &CscMatrix, scale: f64) {
        for (i, j, v) in m.iter() {
            self.push(row + i, col + j, scale * v);
        }
    }

    pub fn build(&self, nrows: usize, ncols: usize) -> CscMatrix {
        CscMatrix::from_triplets(nrows, ncols, &self.rows, &self.cols, &self.vals)
            .expect("entries are in range")
    }
}

/// The first non-finite entry of a vector, for error messages.
pub(crate) fn check_finite(what: &str, v: &DVector<f64>) -> Result<(), crate::ProblemError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(crate::ProblemError::invalid(format!(
            "{what}[{i}] is not finite"
        ))),
        None => Ok(()),
    }
}
