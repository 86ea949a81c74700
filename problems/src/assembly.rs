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

    /// Adds the entries of a CSC matrix at `(row, col)`, scaled (the triplet assembly of
    /// wbc-qp, kept as the tests' yardstick).
    #[cfg(test)]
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

/// Where the value of one stored entry of an assembled matrix comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Source {
    /// A number fixed with the structure (an identity, a weight, a friction basis).
    Const(f64),
    /// `outer · (inner · slots[slot][index])`, read at every [`ValueMap::fill`] from the value
    /// slots it is handed (dense column-major buffers of the dynamics quantities). The two
    /// factors are kept apart so that the value is the one a block-by-block assembly computes:
    /// the block's sign, then the task's weight.
    Slot {
        /// Which slot.
        slot: usize,
        /// Index in the slot.
        index: usize,
        /// The block's factor (±1).
        inner: f64,
        /// The weight the block is stacked with.
        outer: f64,
    },
}

/// The entries of a matrix being assembled, each with its [`Source`]: the structure of a
/// family instance, written once, from which [`ValueMap::new`] makes the pattern and the map.
#[derive(Default)]
pub(crate) struct SourcedTriplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    sources: Vec<Source>,
}

impl SourcedTriplets {
    pub fn push(&mut self, r: usize, c: usize, s: Source) {
        self.rows.push(r);
        self.cols.push(c);
        self.sources.push(s);
    }

    /// Adds `value · I_n` at `(row, col)`.
    pub fn identity(&mut self, row: usize, col: usize, n: usize, value: f64) {
        for i in 0..n {
            self.push(row + i, col + i, Source::Const(value));
        }
    }

    /// Adds `inner · m[(i, j)]` at `(row + i, col + j)` for the entries where `keep(i, j)`
    /// holds, `m` being slot `slot`, an `nrows × ncols` column-major matrix (structural
    /// entries are kept whatever their values; the same entries, in the same order, as
    /// [`Triplets::dense`]).
    #[allow(clippy::too_many_arguments)]
    pub fn dense(
        &mut self,
        row: usize,
        col: usize,
        slot: usize,
        (nrows, ncols): (usize, usize),
        inner: f64,
        keep: impl Fn(usize, usize) -> bool,
    ) {
        for j in 0..ncols {
            for i in 0..nrows {
                if keep(i, j) {
                    let index = i + j * nrows;
                    self.push(row + i, col + j, Source::slot(slot, index, inner));
                }
            }
        }
    }

    /// Adds `inner · m[(j, i)]` at `(row + i, col + j)` for the entries where `keep(i, j)`
    /// holds: the transpose of slot `slot`, an `nrows × ncols` column-major matrix (so the
    /// block is `ncols × nrows`).
    #[allow(clippy::too_many_arguments)]
    pub fn dense_transposed(
        &mut self,
        row: usize,
        col: usize,
        slot: usize,
        (nrows, ncols): (usize, usize),
        inner: f64,
        keep: impl Fn(usize, usize) -> bool,
    ) {
        for j in 0..nrows {
            for i in 0..ncols {
                if keep(i, j) {
                    let index = j + i * nrows;
                    self.push(row + i, col + j, Source::slot(slot, index, inner));
                }
            }
        }
    }

    /// Adds the entries of `block` at `(row, col)` stacked with `weight`: a constant c
    /// becomes `weight · c`, a slot entry takes `weight` as its outer factor.
    pub fn stack(&mut self, row: usize, col: usize, block: &SourcedTriplets, weight: f64) {
        for k in 0..block.sources.len() {
            let s = match block.sources[k] {
                Source::Const(c) => Source::Const(weight * c),
                Source::Slot {
                    slot, index, inner, ..
                } => Source::Slot {
                    slot,
                    index,
                    inner,
                    outer: weight,
                },
            };
            self.push(row + block.rows[k], col + block.cols[k], s);
        }
    }
}

impl Source {
    fn slot(slot: usize, index: usize, inner: f64) -> Self {
        Source::Slot {
            slot,
            index,
            inner,
            outer: 1.0,
        }
    }
}

/// One stored entry whose value is read from a slot.
#[derive(Clone, Copy, Debug)]
struct SlotEntry {
    dst: usize,
    slot: usize,
    index: usize,
    inner: f64,
    outer: f64,
}

/// The value map of an assembled matrix: for every stored entry whose value changes, where it
/// is read from. Made once with the pattern; [`ValueMap::fill`] then writes the numbers of a
/// new state into the stored values, without triplets, sorting or allocation.
#[derive(Clone, Debug)]
pub(crate) struct ValueMap {
    entries: Vec<SlotEntry>,
}

impl ValueMap {
    /// The pattern of the `nrows × ncols` matrix of `t` (its constant entries set, the others
    /// zero until filled) and its map. Each position may appear once (a structure with
    /// repeated positions is an error: their values would be summed).
    pub fn new(
        nrows: usize,
        ncols: usize,
        t: &SourcedTriplets,
    ) -> Result<(CscMatrix, Self), crate::ProblemError> {
        let nnz = t.sources.len();
        if let Some(k) = (0..nnz).find(|&k| t.rows[k] >= nrows || t.cols[k] >= ncols) {
            return Err(crate::ProblemError::invalid(format!(
                "entry ({}, {}) outside a {nrows} × {ncols} structure",
                t.rows[k], t.cols[k]
            )));
        }
        let mut order: Vec<usize> = (0..nnz).collect();
        order.sort_unstable_by_key(|&k| (t.cols[k], t.rows[k]));
        let mut col_ptr = vec![0usize; ncols + 1];
        let mut row_idx = Vec::with_capacity(nnz);
        let mut values = Vec::with_capacity(nnz);
        let mut entries = Vec::new();
        for (p, &k) in order.iter().enumerate() {
            if p > 0 {
                let prev = order[p - 1];
                if (t.cols[prev], t.rows[prev]) == (t.cols[k], t.rows[k]) {
                    return Err(crate::ProblemError::invalid(format!(
                        "entry ({}, {}) appears twice in the structure",
                        t.rows[k], t.cols[k]
                    )));
                }
            }
            col_ptr[t.cols[k] + 1] += 1;
            row_idx.push(t.rows[k]);
            match t.sources[k] {
                Source::Const(c) => values.push(c),
                Source::Slot {
                    slot,
                    index,
                    inner,
                    outer,
                } => {
                    values.push(0.0);
                    entries.push(SlotEntry {
                        dst: p,
                        slot,
                        index,
                        inner,
                        outer,
                    });
                }
            }
        }
        for j in 0..ncols {
            col_ptr[j + 1] += col_ptr[j];
        }
        let m = CscMatrix::new(nrows, ncols, col_ptr, row_idx, values)
            .map_err(|e| crate::ProblemError::invalid(format!("assembled structure: {e}")))?;
        Ok((m, Self { entries }))
    }

    /// Writes the slot entries into `values` (the stored values of the matrix made with this
    /// map), reading `slots`.
    pub fn fill(&self, slots: &[&[f64]], values: &mut [f64]) {
        for e in &self.entries {
            values[e.dst] = e.outer * (e.inner * slots[e.slot][e.index]);
        }
    }
}

/// Bit-for-bit comparisons and sample states for the tests of the in-place builders.
#[cfg(test)]
pub(crate) mod test_support {
    use dynamics::nalgebra::Matrix3;
    use dynamics::Model;
    use solvers::random::Rng;
    use solvers::CscMatrix;

    use crate::{ContactSet, Feet, Posture, RobotState};

    /// Panics unless `a` and `b` have the same bits (so −0 differs from +0).
    pub fn assert_same_vec(what: &str, a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len(), "{what}: lengths");
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "{what}[{i}]: {x} vs {y}");
        }
    }

    /// Panics unless `a` and `b` have the same shape, pattern and value bits.
    pub fn assert_same_csc(what: &str, a: &CscMatrix, b: &CscMatrix) {
        assert_eq!(
            (a.nrows(), a.ncols()),
            (b.nrows(), b.ncols()),
            "{what}: shape"
        );
        assert_eq!(a.col_ptr(), b.col_ptr(), "{what}: column pointers");
        assert_eq!(a.row_idx(), b.row_idx(), "{what}: row indices");
        assert_same_vec(what, a.values(), b.values());
    }

    /// States of several postures, perturbed (seeded), with moving joints.
    pub fn states(model: &Model) -> Vec<RobotState> {
        let mut rng = Rng::new(7);
        let mut out = Vec::new();
        for p in [
            Posture::NominalDoubleSupport,
            Posture::DeepCrouch,
            Posture::ArmsRaised,
        ] {
            out.push(p.state(model, 0.0, &mut rng));
            out.push(p.state(model, 0.05, &mut rng));
        }
        out
    }

    /// Both feet on flat ground, foot 1 alone, and both feet on a surface tilted 20° (so
    /// that the friction bases have no zero entries).
    pub fn contact_sets(model: &Model) -> Vec<ContactSet> {
        let t = 20f64.to_radians();
        let tilt = Matrix3::new(1.0, 0.0, 0.0, 0.0, t.cos(), -t.sin(), 0.0, t.sin(), t.cos());
        vec![
            ContactSet::flat(model, Feet::Both, 0.8).unwrap(),
            ContactSet::flat(model, Feet::Foot1, 0.6).unwrap(),
            ContactSet::feet(model, Feet::Both, 0.7, &tilt).unwrap(),
        ]
    }
}
