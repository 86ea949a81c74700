//! One KKT pattern for every solver that factors a quasi-definite system
//!
//! ```text
//! [ P + diag(dₓ)    Cᵀ        ]
//! [ C            −diag(d_c)   ]
//! ```
//!
//! with `C` a vertical stack of row blocks (dr-ipm: the equality and inequality rows; admm:
//! the two-sided rows; admm's polish: the rows it guessed active). The upper triangle is
//! built once per structure together with the position of every entry of `P` and of every
//! block in the value array, so that a numeric update scatters the new numbers in place —
//! no triplets, no sorting — and the diagonal is written entry by entry each factorisation.

use crate::CscMatrix;

const NONE: usize = usize::MAX;

/// The upper triangle of a quasi-definite KKT matrix and its value scatter map.
#[derive(Clone, Debug)]
pub(crate) struct KktPattern {
    n: usize,
    /// Pattern and current values of the upper triangle (dimension n + m).
    upper: CscMatrix,
    /// For each stored entry of P (CSC order): its position in the values, or NONE for the
    /// lower triangle and the diagonal (kept in `p_diag`).
    p_pos: Vec<usize>,
    /// The diagonal of P.
    p_diag: Vec<f64>,
    /// For each block, the position of each of its stored entries (CSC order).
    block_pos: Vec<Vec<usize>>,
    /// Position of each diagonal entry.
    diag: Vec<usize>,
}

impl KktPattern {
    /// The pattern of `P` and the row blocks `blocks` (each with P's number of columns), with
    /// their current values and a zero diagonal beyond P's.
    pub fn new(p: &CscMatrix, blocks: &[&CscMatrix]) -> Self {
        let n = p.ncols();
        let m: usize = blocks.iter().map(|b| b.nrows()).sum();
        let dim = n + m;
        // Column counts: strictly upper entries of P, constraint rows' entries, and the diagonal.
        let mut count = vec![1usize; dim];
        for j in 0..n {
            for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                if p.row_idx()[k] < j {
                    count[j] += 1;
                }
            }
        }
        let mut block_offset = Vec::with_capacity(blocks.len());
        let mut off = n;
        for b in blocks {
            debug_assert_eq!(b.ncols(), n);
            block_offset.push(off);
            for &i in b.row_idx() {
                count[off + i] += 1;
            }
            off += b.nrows();
        }
        let mut col_ptr = vec![0usize; dim + 1];
        for d in 0..dim {
            col_ptr[d + 1] = col_ptr[d] + count[d];
        }
        let nnz = col_ptr[dim];
        let mut row_idx = vec![0usize; nnz];
        let mut p_pos = vec![NONE; p.nnz()];
        let mut diag = vec![0usize; dim];
        // P: column j holds its strictly upper entries (in row order), then the diagonal.
        for j in 0..n {
            let mut next = col_ptr[j];
            for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                let i = p.row_idx()[k];
                if i < j {
                    row_idx[next] = i;
                    p_pos[k] = next;
                    next += 1;
                }
            }
            row_idx[next] = j;
            diag[j] = next;
        }
        // Blocks: KKT column n + off + i holds row i's entries in variable order (the block's
        // columns are visited in order), then the diagonal.
        let mut block_pos = Vec::with_capacity(blocks.len());
        for (b, &off) in blocks.iter().zip(&block_offset) {
            let mut next: Vec<usize> = (0..b.nrows()).map(|i| col_ptr[off + i]).collect();
            let mut pos = vec![0usize; b.nnz()];
            for j in 0..n {
                for k in b.col_ptr()[j]..b.col_ptr()[j + 1] {
                    let i = b.row_idx()[k];
                    row_idx[next[i]] = j;
                    pos[k] = next[i];
                    next[i] += 1;
                }
            }
            for i in 0..b.nrows() {
                row_idx[next[i]] = off + i;
                diag[off + i] = next[i];
            }
            block_pos.push(pos);
        }
        let upper = CscMatrix::new(dim, dim, col_ptr, row_idx, vec![0.0; nnz])
            .expect("the KKT pattern is sorted by construction");
        let mut kkt = Self {
            n,
            upper,
            p_pos,
            p_diag: vec![0.0; n],
            block_pos,
            diag,
        };
        kkt.fill_p(p);
        for (k, b) in blocks.iter().enumerate() {
            kkt.fill_block(k, b);
        }
        kkt
    }

    /// The upper triangle with its current values (for the symbolic analysis).
    pub fn upper(&self) -> &CscMatrix {
        &self.upper
    }

    /// The current values, aligned with [`KktPattern::upper`]'s pattern.
    pub fn values(&self) -> &[f64] {
        self.upper.values()
    }

    /// The diagonal of P as last filled.
    pub fn p_diag(&self) -> &[f64] {
        &self.p_diag
    }

    /// Scatters the values of `p` (the structure given to [`KktPattern::new`]); its diagonal
    /// goes to [`KktPattern::p_diag`], to be added by [`KktPattern::set_diag`].
    pub fn fill_p(&mut self, p: &CscMatrix) {
        self.p_diag.iter_mut().for_each(|v| *v = 0.0);
        let values = self.upper.values_mut();
        for j in 0..self.n {
            for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                let i = p.row_idx()[k];
                if i == j {
                    self.p_diag[j] = p.values()[k];
                } else if self.p_pos[k] != NONE {
                    values[self.p_pos[k]] = p.values()[k];
                }
            }
        }
    }

    /// Scatters the values of block `k` (its structure as given to [`KktPattern::new`]).
    pub fn fill_block(&mut self, k: usize, b: &CscMatrix) {
        let values = self.upper.values_mut();
        for (&pos, &v) in self.block_pos[k].iter().zip(b.values()) {
            values[pos] = v;
        }
    }

    /// The current value of diagonal entry `d`.
    pub fn diag_value(&self, d: usize) -> f64 {
        self.upper.values()[self.diag[d]]
    }

    /// Writes diagonal entry `d` (for d < n the caller adds P's diagonal itself).
    pub fn set_diag(&mut self, d: usize, v: f64) {
        let pos = self.diag[d];
        self.upper.values_mut()[pos] = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pattern_matches_a_dense_assembly_and_refills_in_place() {
        let p =
            CscMatrix::from_dense(3, 3, &[4.0, 1.0, 0.0, 1.0, 3.0, 2.0, 0.0, 2.0, 5.0]).unwrap();
        let b1 = CscMatrix::from_dense(1, 3, &[1.0, 0.0, -1.0]).unwrap();
        let b2 = CscMatrix::from_dense(2, 3, &[0.0, 2.0, 0.0, 3.0, 0.0, 1.0]).unwrap();
        let mut k = KktPattern::new(&p, &[&b1, &b2]);
        for d in 0..3 {
            let v = k.p_diag()[d] + 0.5;
            k.set_diag(d, v);
        }
        for d in 3..6 {
            k.set_diag(d, -0.25);
        }
        let dense = k.upper().to_dense();
        let want = [
            [4.5, 1.0, 0.0, 1.0, 0.0, 3.0],
            [0.0, 3.5, 2.0, 0.0, 2.0, 0.0],
            [0.0, 0.0, 5.5, -1.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, -0.25, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, -0.25, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, -0.25],
        ];
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(dense[i * 6 + j], want[i][j], "entry ({i}, {j})");
            }
        }
        let mut b2x = b2.clone();
        b2x.values_mut().iter_mut().for_each(|v| *v *= 10.0);
        k.fill_block(1, &b2x);
        assert_eq!(k.upper().get(1, 4), 20.0);
        assert_eq!(k.upper().get(2, 5), 10.0);
        assert_eq!(k.upper().get(0, 3), 1.0);
    }
}
