//! The factorisation of Goldfarb and Idnani (1983) in the space of the free variables.
//!
//! The variables are split into the free ones F and the ones fixed at an active bound B
//! (eliminated: they are never part of the factorisation, see the module doc of
//! [`super`]). With H_FF = L Lᵀ the Cholesky factor of the Hessian on F and N the normals of
//! the q constraints of the working set restricted to F,
//!
//! ```text
//! L⁻¹ N = Q [R; 0],   J = L⁻ᵀ Q = [J₁ J₂]   (J₁: q columns)
//! ```
//!
//! so that H_FF⁻¹ = J Jᵀ, the primal step towards a new constraint n is z = J₂ J₂ᵀ n and the
//! change of the working set's multipliers r = R⁻¹ J₁ᵀ n. Every change is an O(|F|²) update:
//! adding a constraint (Givens rotations of the columns of J₂), dropping one (rotations that
//! restore R's triangle), and freeing an eliminated variable (a new row of L, a new column of
//! J, and the new row of L⁻¹N rotated into R). All matrices are dense and column-major, with
//! one leading dimension that grows with the free variables (up to n): a whole-body QP with
//! 354 variables factorises 98 free ones, and three 354 × 354 matrices allocated and zeroed
//! at setup would cost a tenth of a cold solve.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{
    cholesky_in_place, cholesky_in_place_scratch, LltParams, LltRegularization,
};
use faer::linalg::householder::{
    apply_block_householder_on_the_left_in_place_scratch,
    apply_block_householder_on_the_left_in_place_with_conj,
    apply_block_householder_sequence_on_the_right_in_place_scratch,
    apply_block_householder_sequence_on_the_right_in_place_with_conj,
    apply_block_householder_sequence_transpose_on_the_left_in_place_scratch,
    apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj,
    apply_block_householder_transpose_on_the_left_in_place_scratch,
    apply_block_householder_transpose_on_the_left_in_place_with_conj,
};
use faer::linalg::matmul::matmul;
use faer::linalg::qr::col_pivoting::factor::{
    qr_in_place as col_piv_qr_in_place, qr_in_place_scratch as col_piv_qr_in_place_scratch,
    ColPivQrParams,
};
use faer::linalg::qr::no_pivoting::factor::{qr_in_place, qr_in_place_scratch, QrParams};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, Conj, MatMut, MatRef, Par, Spec};

use crate::kernels::{axpy, dot, rotate};

/// Dense Goldfarb–Idnani factors over the free variables.
pub(crate) struct Factor {
    /// Leading dimension of L, J and R: at least the number of free variables, at most `n`.
    cap: usize,
    /// Number of variables of the problem (the most that can be free).
    n: usize,
    /// Free variables, by position.
    pub free: Vec<usize>,
    /// Position of each variable in `free` (`usize::MAX` when fixed).
    pub pos: Vec<usize>,
    /// Cholesky factor L of H_FF (lower, column-major, ld = cap) while it is not diagonal;
    /// empty until a Hessian that is not diagonal needs it (a diagonal L lives in `ldiag`: a
    /// cold start of the thesis form would otherwise allocate, zero and fault in a third
    /// more memory than it uses).
    l: Vec<f64>,
    /// L's diagonal while L is diagonal (`l_diag`), by position.
    ldiag: Vec<f64>,
    /// J = L⁻ᵀ Q (|F| × |F|, column-major, ld = cap).
    j: Vec<f64>,
    /// R (q × q upper triangular, column-major, ld = cap).
    r: Vec<f64>,
    /// Size of the working set.
    pub q: usize,
    /// Whether L is diagonal (a diagonal H_FF; kept while freed variables are uncoupled).
    l_diag: bool,
    /// Scratch.
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// faer's scratch (Cholesky, QR, Householder products).
    mem: MemBuffer,
    /// Householder factors of the block QR (block × cap) and its block size.
    hh: Vec<f64>,
    block: usize,
    /// Column permutation of the QR and its inverse.
    perm: Vec<usize>,
    /// A copy of the block for the pivoted retry.
    copy: Vec<f64>,
}

const NONE: usize = usize::MAX;

/// Relative size below which a Cholesky pivot is taken as zero (see [`Factor::reset`]).
const PIVOT_FLOOR: f64 = 1e-12;

/// Leading dimension of a new factorisation's matrices (grown on demand, see
/// [`Factor::reserve`]).
const INITIAL_LD: usize = 64;

/// Block size of the Householder factors.
const BLOCK: usize = 16;

/// Largest Hessian block factorised by [`small_cholesky`] instead of faer's.
const SMALL_CHOLESKY: usize = 64;

/// The parameters of faer's unpivoted QR here: no recursive blocking inside a block's panel
/// (faer's default splits a panel of `block` columns in halves down to single columns when the
/// matrix has more than 48 × 48 entries, and at these sizes the splits' bookkeeping costs more
/// than they save). The panel is factorised column by column and the block reflector applied
/// to the trailing columns by matrix products, as before. Measured on a 114 × 98 block (the
/// thesis form's hot start), block 16, release, fastest of 300: 100 µs → 61 µs (block 8:
/// 102 → 62; 32: 109 → 78). The same reflectors up to rounding (the trailing updates are
/// grouped differently).
fn qr_params() -> Spec<QrParams, f64> {
    let mut params = Spec::<QrParams, f64>::default();
    params.config.blocking_threshold = usize::MAX;
    params
}

/// Why the factorisation could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FactorError {
    /// A pivot of the Cholesky factorisation was not positive.
    NotPositiveDefinite,
}

impl Factor {
    /// Buffers for `n` variables and up to `max_rows` constraints added in one block.
    pub fn new(n: usize, max_rows: usize) -> Self {
        let kmax = max_rows.max(n) + 1;
        let cap = n.min(INITIAL_LD);
        Self {
            cap,
            n,
            free: Vec::with_capacity(n),
            pos: vec![NONE; n],
            l: Vec::new(),
            ldiag: vec![0.0; n],
            j: Vec::with_capacity(cap * cap),
            r: Vec::with_capacity(cap * cap),
            q: 0,
            l_diag: false,
            tmp: vec![0.0; kmax],
            tmp2: vec![0.0; n + 1],
            mem: MemBuffer::new(StackReq::any_of(&[
                cholesky_in_place_scratch::<f64>(n, Par::Seq, Spec::<LltParams, f64>::default()),
                qr_with_guessed_rank_scratch(n, kmax, BLOCK),
                col_piv_qr_in_place_scratch::<usize, f64>(
                    n,
                    kmax,
                    BLOCK,
                    Par::Seq,
                    Spec::<ColPivQrParams, f64>::default(),
                ),
                apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(n, BLOCK, n),
                apply_block_householder_on_the_left_in_place_scratch::<f64>(n, BLOCK, n),
                // The unpivoted panels' trailing updates (at most n columns).
                apply_block_householder_transpose_on_the_left_in_place_scratch::<f64>(n, BLOCK, n),
            ])),
            hh: vec![0.0; BLOCK * n.max(1)],
            block: BLOCK,
            perm: vec![0; 2 * kmax],
            copy: Vec::new(),
        }
    }

    /// Makes room for `needed` free variables: a larger leading dimension, the factors'
    /// columns moved to it when `keep` (a freed variable: a quarter more than needed, and at
    /// least a quarter more than the last), else exactly `needed` and empty (a reset). At most
    /// n. [`Factor::reset`] asks for a quarter more than its free variables, so a reset to 98
    /// gives 122: a cold solve of the thesis form frees a few tens of its 256 slacks after
    /// factorising 80–98 variables. Measured on the 30 wbc-qp instances cold, interleaved per
    /// instance: a quarter more and half again take the same time (geometric mean of the
    /// per-instance ratios 0.99), and both about 0.96× the time of the 1.875× this asked for
    /// before. J and R are only written, and faulted in, as their columns come into use
    /// ([`use_columns`]); the larger allocation costs what it touches.
    fn reserve(&mut self, needed: usize, keep: bool) {
        if needed <= self.cap {
            return;
        }
        let old = self.cap;
        let cap = if keep {
            (needed + needed / 4).max(old + old / 4)
        } else {
            needed
        }
        .min(self.n);
        // J and R: only the columns in use (moved to the new leading dimension when `keep`).
        for m in [&mut self.j, &mut self.r] {
            let mut grown = Vec::with_capacity(cap * cap);
            if keep && old > 0 {
                for col in m.chunks_exact(old) {
                    grown.extend_from_slice(col);
                    grown.resize(grown.len() + cap - old, 0.0);
                }
            }
            *m = grown;
        }
        // L, when kept, whole.
        if !self.l.is_empty() {
            let mut grown = vec![0.0; cap * cap];
            if keep {
                for c in 0..old {
                    grown[c * cap..c * cap + old].copy_from_slice(&self.l[c * old..(c + 1) * old]);
                }
            }
            self.l = grown;
        }
        self.cap = cap;
    }

    /// Allocates L (cap × cap) if it is not kept yet.
    fn dense_l(&mut self) {
        if self.l.len() < self.cap * self.cap {
            self.l = vec![0.0; self.cap * self.cap];
        }
    }

    /// Most constraints [`Factor::add_block`] takes at once.
    pub fn capacity_rows(&self) -> usize {
        self.perm.len() / 2 - 1
    }

    /// Number of free variables.
    pub fn nf(&self) -> usize {
        self.free.len()
    }

    #[inline]
    fn jc(&self, col: usize) -> &[f64] {
        &self.j[col * self.cap..col * self.cap + self.free.len()]
    }

    /// J[row, col].
    #[cfg(test)]
    #[inline]
    pub fn j_at(&self, row: usize, col: usize) -> f64 {
        self.j[col * self.cap + row]
    }

    /// R[row, col].
    #[inline]
    pub fn r_at(&self, row: usize, col: usize) -> f64 {
        self.r[col * self.cap + row]
    }

    /// Factors the Hessian on the free variables `free` (the working set empty): H_FF = L Lᵀ
    /// with `h(i, j)` the Hessian's entry for variables i and j, J = L⁻ᵀ. With `diagonal`
    /// (H_FF known to be diagonal) L and J are written directly; otherwise faer's blocked
    /// Cholesky factorisation and triangular inverse do the work.
    pub fn reset(
        &mut self,
        free: &[usize],
        diagonal: bool,
        h: impl Fn(usize, usize) -> f64,
    ) -> Result<(), FactorError> {
        self.reserve(free.len() + free.len() / 4, false);
        let cap = self.cap;
        for &v in &self.free {
            self.pos[v] = NONE;
        }
        self.free.clear();
        self.free.extend_from_slice(free);
        for (k, &v) in free.iter().enumerate() {
            self.pos[v] = k;
        }
        let nf = free.len();
        self.q = 0;
        self.j.clear();
        use_columns(&mut self.j, nf, cap);
        self.r.clear();
        // A pivot below this fraction of the largest diagonal entry counts as zero: P is then
        // singular to working precision, and the caller regularises it.
        let hmax = free.iter().fold(0.0f64, |m, &v| m.max(h(v, v).abs()));
        let floor = PIVOT_FLOOR * hmax;
        self.l_diag = diagonal;
        if diagonal {
            for c in 0..nf {
                let d = h(free[c], free[c]);
                if !positive(d) || d <= floor {
                    return Err(FactorError::NotPositiveDefinite);
                }
                let s = d.sqrt();
                self.ldiag[c] = s;
                self.j[c * cap + c] = 1.0 / s;
            }
            return Ok(());
        }
        self.dense_l();
        for c in 0..nf {
            self.l[c * cap..c * cap + c]
                .iter_mut()
                .for_each(|v| *v = 0.0);
            for rr in c..nf {
                self.l[c * cap + rr] = h(free[rr], free[c]);
            }
        }
        if nf == 0 {
            return Ok(());
        }
        // Small blocks (the levels of a whole-body HQP) by a right-looking Cholesky whose
        // updates are column axpys (vectorised, no call overhead); large ones by faer's blocked
        // factorisation.
        let ok = if nf <= SMALL_CHOLESKY {
            small_cholesky(&mut self.l, nf, cap)
        } else {
            cholesky_in_place(
                MatMut::from_column_major_slice_with_stride_mut(&mut self.l, nf, nf, cap),
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut self.mem),
                Spec::<LltParams, f64>::default(),
            )
            .is_ok()
        };
        if !ok
            || (0..nf).any(|c| {
                let l = self.l[c * cap + c];
                !positive(l) || l * l <= floor
            })
        {
            return Err(FactorError::NotPositiveDefinite);
        }
        // J = L⁻ᵀ: Lᵀ J = I by a blocked triangular solve into J's block (faster at these
        // sizes than a triangular inverse followed by a transpose).
        for c in 0..nf {
            self.j[c * cap + c] = 1.0;
        }
        solve_upper_triangular_in_place(
            MatRef::from_column_major_slice_with_stride(&self.l, nf, nf, cap).transpose(),
            MatMut::from_column_major_slice_with_stride_mut(&mut self.j, nf, nf, cap),
            Par::Seq,
        );
        Ok(())
    }

    /// L⁻¹ applied to the nf × k block `m` (column-major, leading dimension nf) in place.
    pub fn solve_l_block(&self, m: &mut [f64], k: usize) {
        let nf = self.nf();
        if nf == 0 || k == 0 {
            return;
        }
        if self.l_diag {
            for col in m[..nf * k].chunks_exact_mut(nf) {
                for (v, d) in col.iter_mut().zip(&self.ldiag) {
                    *v /= d;
                }
            }
            return;
        }
        solve_lower_triangular_in_place(
            MatRef::from_column_major_slice_with_stride(&self.l, nf, nf, self.cap),
            MatMut::from_column_major_slice_mut(&mut m[..nf * k], nf, k),
            Par::Seq,
        );
    }

    /// Adds k constraints at once to an empty working set, by a Householder QR with column
    /// pivoting of `m` = L⁻¹N_F (nf × k, column-major with leading dimension nf, destroyed).
    /// Columns whose residual after the ones before is below `dep_tol` times their norm are
    /// dependent and left out. Writes into `kept` the indices (into the k columns) of the
    /// constraints now in the working set, in their order, and returns how many.
    ///
    /// `lead` is what the caller expects (from the last factorisation of the same kind of
    /// block): the first `lead` columns independent and the others dependent on them. That
    /// guess is checked, not trusted: a blocked QR without pivoting of the first `lead`
    /// columns, then the others' residuals after them (Qᵀ applied, the rows below `lead`);
    /// when every leading diagonal of R is above `dep_tol` times its column's norm and every
    /// trailing residual at or below it, the first `lead` columns are the answer — the
    /// pivoted QR's answer up to which of a dependent group is kept. Otherwise (and with
    /// `lead = k`, all expected independent) the unpivoted QR of all k columns is tried (a
    /// panel at a time, to the first panel with a dependent column), and the pivoted one when
    /// that finds a dependency.
    pub fn add_block(
        &mut self,
        m: &mut [f64],
        k: usize,
        dep_tol: f64,
        kept: &mut [usize],
        lead: usize,
    ) -> usize {
        let nf = self.nf();
        debug_assert_eq!(self.q, 0);
        if k == 0 || nf == 0 {
            return 0;
        }
        let size = nf.min(k);
        // Column norms before the factorisation (for the dependency test).
        for c in 0..k {
            self.tmp[c] = m[c * nf..(c + 1) * nf]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt();
        }
        let bs = self.block;
        let half = self.perm.len() / 2;
        // First without pivoting (blocked, faster), which is the answer when every column is
        // independent of those before it — the usual case of a hot start; otherwise again
        // with column pivoting from a copy.
        // A copy for the retries (the guessed split, then the unpivoted QR, can fail); the
        // pivoted QR alone needs none.
        let guessed = lead > 0 && lead < k && lead <= nf;
        if guessed || k <= nf {
            self.copy.clear();
            self.copy.extend_from_slice(&m[..nf * k]);
        }
        if guessed {
            if self.lead_block(m, k, dep_tol, lead) {
                for (c, p) in self.perm[..k].iter_mut().enumerate() {
                    *p = c;
                }
                return self.finish_block(m, k, lead, self.block.min(lead), kept);
            }
            m[..nf * k].copy_from_slice(&self.copy);
        }
        let mut pivoted = k > nf;
        if !pivoted {
            if self.unpivoted_panels(m, k, dep_tol) {
                for (c, p) in self.perm[..k].iter_mut().enumerate() {
                    *p = c;
                }
            } else {
                m[..nf * k].copy_from_slice(&self.copy);
                pivoted = true;
            }
        }
        let (perm, perm_inv) = self.perm.split_at_mut(half);
        if pivoted {
            let a = MatMut::from_column_major_slice_mut(&mut m[..nf * k], nf, k);
            let h = MatMut::from_column_major_slice_with_stride_mut(
                &mut self.hh,
                bs.min(size),
                size,
                bs,
            );
            col_piv_qr_in_place(
                a,
                h,
                &mut perm[..k],
                &mut perm_inv[..k],
                Par::Seq,
                MemStack::new(&mut self.mem),
                Spec::<ColPivQrParams, f64>::default(),
            );
        }
        // Rank: the pivoted columns with a residual above dep_tol · their norm.
        let mut rank = 0;
        while rank < size {
            let rii = m[rank * nf + rank].abs();
            let norm = self.tmp[perm[rank]];
            if rii.is_nan() || rii <= dep_tol * norm.max(1e-300) {
                break;
            }
            rank += 1;
        }
        self.finish_block(m, k, rank, bs.min(size), kept)
    }

    /// The unpivoted QR of [`Factor::add_block`] (k ≤ nf columns), one panel of
    /// `block.min(k)` columns at a time — faer's QR of the panel, then its block reflector
    /// applied to the columns after it, as one blocked QR does — and true when every column
    /// is independent of those before it (|R_ii| above `dep_tol` times its norm). It stops
    /// at the first panel with a dependent column: the pivoted QR that follows starts again
    /// from the block's copy, so the panels after that one would be work thrown away (on a
    /// wbc-hqp posture level, 54 columns with the first dependency in the second panel of 16,
    /// half of the unpivoted QR's flops).
    fn unpivoted_panels(&mut self, m: &mut [f64], k: usize, dep_tol: f64) -> bool {
        let nf = self.nf();
        let bs = self.block;
        let hb = bs.min(k);
        let mut done = 0;
        while done < k {
            let w = hb.min(k - done);
            let rows = nf - done;
            let at = done * nf + done;
            qr_in_place(
                MatMut::from_column_major_slice_with_stride_mut(&mut m[at..], rows, w, nf),
                MatMut::from_column_major_slice_with_stride_mut(
                    &mut self.hh[done * bs..],
                    w,
                    w,
                    bs,
                ),
                Par::Seq,
                MemStack::new(&mut self.mem),
                qr_params(),
            );
            let norms = &self.tmp;
            let independent = (done..done + w).all(|i| {
                let rii = m[i * nf + i].abs();
                !rii.is_nan() && rii > dep_tol * norms[i].max(1e-300)
            });
            if !independent {
                return false;
            }
            if done + w < k {
                let (head, tail) = m.split_at_mut((done + w) * nf);
                apply_block_householder_transpose_on_the_left_in_place_with_conj(
                    MatRef::from_column_major_slice_with_stride(&head[at..], rows, w, nf),
                    MatRef::from_column_major_slice_with_stride(&self.hh[done * bs..], w, w, bs),
                    Conj::No,
                    MatMut::from_column_major_slice_with_stride_mut(
                        &mut tail[done..],
                        rows,
                        k - done - w,
                        nf,
                    ),
                    Par::Seq,
                    MemStack::new(&mut self.mem),
                );
            }
            done += w;
        }
        true
    }

    /// The guessed split of [`Factor::add_block`] (see [`qr_with_guessed_rank`]), each
    /// column judged against `dep_tol` times its own norm.
    fn lead_block(&mut self, m: &mut [f64], k: usize, dep_tol: f64, lead: usize) -> bool {
        let nf = self.nf();
        let norms = &self.tmp;
        qr_with_guessed_rank(
            &mut m[..nf * k],
            nf,
            lead,
            &mut self.hh,
            self.block,
            &mut self.mem,
            |c| dep_tol * norms[c].max(1e-300),
        )
    }

    /// The end of [`Factor::add_block`] once the QR of `m` (its Householder factors in `hh`,
    /// the column order in `perm`, `hb` the rows of the factors' blocks) has `rank` kept
    /// columns: J ← J Q, R, `kept`.
    fn finish_block(
        &mut self,
        m: &mut [f64],
        k: usize,
        rank: usize,
        hb: usize,
        kept: &mut [usize],
    ) -> usize {
        let nf = self.nf();
        let cap = self.cap;
        let bs = self.block;
        let half = self.perm.len() / 2;
        let perm = &self.perm[..half];
        // J ← J Q (J = L⁻ᵀ before), applying the first `rank` Householder reflectors from the
        // right: they make an orthogonal Q whose first columns span the kept normals. The
        // reflectors of the dependent columns are left out — those of columns that are zero
        // on the free variables are not even defined (NaN).
        if rank > 0 && self.l_diag {
            // J = D is diagonal (H was): J Q = D Q, with Q formed from the identity by the
            // blocks in reverse order, each applied only to the rows and columns from its first
            // reflector on (before it the partial product is the identity there) — LAPACK's
            // dorgqr order: (4/3)(nf³ − (nf − rank)³) flops instead of 4 nf² rank (on the
            // thesis form's hot start, nf = 109 and rank = 83: 1.7 instead of 3.9 Mflop).
            // (The block is only added right after `reset`, so J is still L⁻ᵀ.)
            debug_assert!((0..nf).all(|c| (0..nf).all(|i| i == c || self.j[c * cap + i] == 0.0)));
            let basis = MatRef::from_column_major_slice(&m[..nf * k], nf, k);
            let h = MatRef::from_column_major_slice_with_stride(&self.hh, hb, rank, bs);
            for i in 0..nf {
                self.tmp2[i] = self.j[i * cap + i];
                self.j[i * cap + i] = 1.0;
            }
            let mut jm = MatMut::from_column_major_slice_with_stride_mut(&mut self.j, nf, nf, cap);
            let mut end = rank;
            let mut size = match rank % hb {
                0 => hb,
                r => r,
            };
            while end > 0 {
                let begin = end - size;
                size = hb;
                apply_block_householder_on_the_left_in_place_with_conj(
                    basis.get(begin.., begin..end),
                    h.get(.., begin..end).subrows(0, end - begin),
                    Conj::No,
                    jm.as_mut().get_mut(begin.., begin..),
                    Par::Seq,
                    MemStack::new(&mut self.mem),
                );
                end = begin;
            }
            for c in 0..nf {
                for (v, d) in self.j[c * cap..c * cap + nf]
                    .iter_mut()
                    .zip(&self.tmp2[..nf])
                {
                    *v *= d;
                }
            }
        } else if rank > 0 {
            let basis = MatRef::from_column_major_slice(&m[..nf * k], nf, k);
            let h = MatRef::from_column_major_slice_with_stride(&self.hh, hb, rank, bs);
            let j = MatMut::from_column_major_slice_with_stride_mut(&mut self.j, nf, nf, cap);
            apply_block_householder_sequence_on_the_right_in_place_with_conj(
                basis.subcols(0, rank),
                h,
                Conj::No,
                j,
                Par::Seq,
                MemStack::new(&mut self.mem),
            );
        }
        // R: the leading rank × rank block, with a positive diagonal (J's columns flipped
        // where a row of R is).
        use_columns(&mut self.r, rank, cap);
        for c in 0..rank {
            for i in 0..=c {
                self.r[c * cap + i] = m[c * nf + i];
            }
        }
        for i in 0..rank {
            if self.r[i * cap + i] < 0.0 {
                for c in i..rank {
                    self.r[c * cap + i] = -self.r[c * cap + i];
                }
                for v in &mut self.j[i * cap..i * cap + nf] {
                    *v = -*v;
                }
            }
        }
        for (o, &p) in kept.iter_mut().zip(&perm[..rank]) {
            *o = p;
        }
        self.q = rank;
        rank
    }

    /// d = Jᵀ n for a normal given by its entries on the variables (`entries(f)` calls f(v, nᵥ)
    /// for each nonzero); entries on fixed variables are skipped.
    pub fn jt_times(&mut self, entries: impl Fn(&mut dyn FnMut(usize, f64)), d: &mut [f64]) {
        let nf = self.nf();
        d[..nf].iter_mut().for_each(|v| *v = 0.0);
        // The normal on the free variables, dense (positions), and its number of entries.
        let mut count = 0;
        let dense = &mut self.tmp;
        dense[..nf].iter_mut().for_each(|v| *v = 0.0);
        let pos = &self.pos;
        entries(&mut |v, val| {
            let p = pos[v];
            if p != NONE {
                dense[p] += val;
                count += 1;
            }
        });
        if count * 8 >= nf {
            // Column dot products (contiguous).
            for c in 0..nf {
                let col = &self.j[c * self.cap..c * self.cap + nf];
                d[c] = col.iter().zip(&dense[..nf]).map(|(a, b)| a * b).sum();
            }
        } else {
            // Few entries: rows of J (strided).
            for p in 0..nf {
                let val = dense[p];
                if val != 0.0 {
                    for c in 0..nf {
                        d[c] += val * self.j[c * self.cap + p];
                    }
                }
            }
        }
    }

    /// d = α Jᵀ n for a normal `n` given densely on the free variables (by position); the
    /// dense solvers' path (one matrix–vector product).
    pub fn jt_times_dense(&self, n: &[f64], alpha: f64, d: &mut [f64]) {
        let nf = self.nf();
        if nf == 0 {
            return;
        }
        matmul(
            MatMut::from_column_major_slice_mut(&mut d[..nf], nf, 1),
            Accum::Replace,
            self.j_mat().transpose(),
            MatRef::from_column_major_slice(&n[..nf], nf, 1),
            alpha,
            Par::Seq,
        );
    }

    /// J's storage and leading dimension (J is |F| × |F|, column-major).
    pub fn j_raw(&self) -> (&[f64], usize) {
        (&self.j, self.cap)
    }

    /// J (|F| × |F|) as a matrix view.
    pub fn j_mat(&self) -> MatRef<'_, f64> {
        let nf = self.nf();
        MatRef::from_column_major_slice_with_stride(&self.j, nf, nf, self.cap)
    }

    /// z = J₂ d₂ (the primal step direction on the free variables).
    pub fn step_direction(&self, d: &[f64], z: &mut [f64]) {
        let nf = self.nf();
        z[..nf].iter_mut().for_each(|v| *v = 0.0);
        for c in self.q..nf {
            let dc = d[c];
            if dc != 0.0 {
                for (zi, ji) in z[..nf].iter_mut().zip(self.jc(c)) {
                    *zi += dc * ji;
                }
            }
        }
    }

    /// r = R⁻¹ d₁ (the change of the working set's multipliers).
    pub fn dual_direction(&self, d: &[f64], r: &mut [f64]) {
        r[..self.q].copy_from_slice(&d[..self.q]);
        self.solve_r(r);
    }

    /// b[..q] ← R⁻¹ b[..q] in place (back substitution by columns of R, which are contiguous).
    pub fn solve_r(&self, b: &mut [f64]) {
        let cap = self.cap;
        for i in (0..self.q).rev() {
            let bi = b[i] / self.r[i * cap + i];
            b[i] = bi;
            if bi != 0.0 {
                axpy(-bi, &self.r[i * cap..i * cap + i], &mut b[..i]);
            }
        }
    }

    /// b[..q] ← R⁻ᵀ b[..q] in place (forward substitution, dot products with R's columns).
    pub fn solve_rt(&self, b: &mut [f64]) {
        let cap = self.cap;
        for i in 0..self.q {
            let s = dot(&self.r[i * cap..i * cap + i], &b[..i]);
            b[i] = (b[i] - s) / self.r[i * cap + i];
        }
    }

    /// ‖d₂‖: zero when the normal lies in the span of the working set (in H's metric).
    pub fn inactive_norm(&self, d: &[f64]) -> f64 {
        d[self.q..self.nf()]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// Adds the constraint whose d = Jᵀn is `d` to the working set: rotates d₂ into its first
    /// entry (and J₂'s columns with it) and appends [d₁; ‖d₂‖] as R's new column. `d` is
    /// destroyed.
    pub fn add(&mut self, d: &mut [f64]) {
        let nf = self.nf();
        let q = self.q;
        let cap = self.cap;
        for k in (q + 1..nf).rev() {
            let (a, b) = (d[k - 1], d[k]);
            if b == 0.0 {
                continue;
            }
            let (c, s, rho) = givens(a, b);
            d[k - 1] = rho;
            d[k] = 0.0;
            rotate_columns(&mut self.j, cap, nf, k - 1, k, c, s);
        }
        use_columns(&mut self.r, q + 1, cap);
        if q < nf && d[q] < 0.0 {
            d[q] = -d[q];
            for v in &mut self.j[q * cap..q * cap + nf] {
                *v = -*v;
            }
        }
        for i in 0..=q.min(nf.saturating_sub(1)) {
            self.r[q * cap + i] = d[i];
        }
        self.q += 1;
    }

    /// Removes the working-set constraint at position `l` (R's column l), restoring R's
    /// triangle by rotations applied to J's columns too.
    pub fn drop(&mut self, l: usize) {
        let q = self.q;
        let cap = self.cap;
        let nf = self.nf();
        // Shift R's columns l+1.. left by one.
        for c in l..q - 1 {
            for i in 0..=c + 1 {
                self.r[c * cap + i] = self.r[(c + 1) * cap + i];
            }
        }
        // R is now upper Hessenberg in columns l..q−1: rotate rows (k, k+1).
        for k in l..q - 1 {
            let (a, b) = (self.r[k * cap + k], self.r[k * cap + k + 1]);
            if b != 0.0 {
                let (c, s, rho) = givens(a, b);
                self.r[k * cap + k] = rho;
                self.r[k * cap + k + 1] = 0.0;
                for cc in k + 1..q - 1 {
                    let (x, y) = (self.r[cc * cap + k], self.r[cc * cap + k + 1]);
                    self.r[cc * cap + k] = c * x + s * y;
                    self.r[cc * cap + k + 1] = -s * x + c * y;
                }
                rotate_columns(&mut self.j, cap, nf, k, k + 1, c, s);
            }
            if self.r[k * cap + k] < 0.0 {
                for cc in k..q - 1 {
                    self.r[cc * cap + k] = -self.r[cc * cap + k];
                }
                for v in &mut self.j[k * cap..k * cap + nf] {
                    *v = -*v;
                }
            }
        }
        for i in 0..q {
            self.r[(q - 1) * cap + i] = 0.0;
        }
        self.q -= 1;
    }

    /// Frees the fixed variable `v`: appends it to F. `h_col(u)` is the Hessian entry (u, v),
    /// `h_vv` its diagonal, and `row(k)` the coefficient of v in the working set's k-th
    /// normal. Returns false (and changes nothing) when the enlarged H_FF is not positive
    /// definite.
    pub fn free_variable(
        &mut self,
        v: usize,
        h_col: impl Fn(usize) -> f64,
        h_vv: f64,
        row: impl Fn(usize) -> f64,
    ) -> bool {
        let nf = self.nf();
        self.reserve(nf + 1, true);
        let cap = self.cap;
        use_columns(&mut self.j, nf + 1, cap);
        let q = self.q;
        // hv = H_F,v into tmp2; w = L⁻¹ hv (forward substitution, column-oriented) into tmp.
        let mut coupled = false;
        for (k, &u) in self.free.iter().enumerate() {
            let hv = h_col(u);
            coupled |= hv != 0.0;
            self.tmp2[k] = hv;
        }
        if coupled && self.l_diag {
            self.dense_l();
            let cap = self.cap;
            for c in 0..nf {
                self.l[c * cap..c * cap + nf]
                    .iter_mut()
                    .for_each(|v| *v = 0.0);
                self.l[c * cap + c] = self.ldiag[c];
            }
            self.l_diag = false;
        }
        self.tmp[..nf].copy_from_slice(&self.tmp2[..nf]);
        if coupled {
            for k in 0..nf {
                let wk = self.tmp[k] / self.l[k * cap + k];
                self.tmp[k] = wk;
                if wk != 0.0 {
                    let col = &self.l[k * cap + k + 1..k * cap + nf];
                    for (o, &lv) in self.tmp[k + 1..nf].iter_mut().zip(col) {
                        *o -= lv * wk;
                    }
                }
            }
        }
        let ww: f64 = self.tmp[..nf].iter().map(|x| x * x).sum();
        let d = h_vv - ww;
        if !positive(d) {
            return false;
        }
        let lam = d.sqrt();
        // New row of L: (wᵀ, λ) (w = 0 while L is diagonal).
        if self.l_diag {
            self.ldiag[nf] = lam;
        } else {
            for k in 0..nf {
                self.l[k * cap + nf] = self.tmp[k];
            }
            self.l[nf * cap + nf] = lam;
        }
        // ρ = (c − (J₁ᵀ H_F,v)ᵀ R) / λ, with c the normals' coefficients of v.
        // t = J₁ᵀ H_F,v.
        // t = J₁ᵀ H_F,v into tmp (w is kept in L's new row); zero when v is uncoupled.
        for k in 0..q {
            self.tmp[k] = if coupled {
                let col = &self.j[k * cap..k * cap + nf];
                col.iter().zip(&self.tmp2[..nf]).map(|(a, b)| a * b).sum()
            } else {
                0.0
            };
        }
        // ρ_k = (row(k) − Σ_i t_i R[i,k]) / λ, stored in tmp2[0..q].
        // (t is zero when v is uncoupled: ρ is the coefficients alone.)
        for k in 0..q {
            let mut s = row(k);
            if coupled {
                for (t, r) in self.tmp[..=k].iter().zip(&self.r[k * cap..=k * cap + k]) {
                    s -= t * r;
                }
            }
            self.tmp2[k] = s / lam;
        }
        // New column of J: [−L⁻ᵀ w / λ; 1/λ] — L⁻ᵀ w by back substitution with the old L.
        // w is L's new row.
        {
            let col = nf * cap;
            for i in 0..nf {
                self.j[col + i] = if self.l_diag {
                    0.0
                } else {
                    self.l[i * cap + nf]
                };
            }
            if coupled {
                for i in (0..nf).rev() {
                    let mut s = self.j[col + i];
                    for k in i + 1..nf {
                        s -= self.l[i * cap + k] * self.j[col + k];
                    }
                    self.j[col + i] = s / self.l[i * cap + i];
                }
                for i in 0..nf {
                    self.j[col + i] = -self.j[col + i] / lam;
                }
            }
            self.j[col + nf] = 1.0 / lam;
            // The new variable's row is zero in the other columns.
            for c in 0..nf {
                self.j[c * cap + nf] = 0.0;
            }
        }
        self.pos[v] = nf;
        self.free.push(v);
        let nf1 = nf + 1;
        // Rotate the new row ρ (at the bottom, below R's zero block) into R: rotations of
        // (row k of R, ρ) zeroing ρ_k, applied to J's columns k and nf.
        for k in 0..q {
            let (a, b) = (self.r_at(k, k), self.tmp2[k]);
            if b == 0.0 {
                continue;
            }
            let (c, s, h) = givens(a, b);
            self.r[k * cap + k] = h;
            self.tmp2[k] = 0.0;
            for cc in k + 1..q {
                let (x, y) = (self.r[cc * cap + k], self.tmp2[cc]);
                self.r[cc * cap + k] = c * x + s * y;
                self.tmp2[cc] = -s * x + c * y;
            }
            rotate_columns(&mut self.j, cap, nf1, k, nf, c, s);
        }
        // Keep J's column order [J₁ | J₂]: the new column (index nf) is inactive already.
        true
    }
}

/// Makes columns 0..`cols` of the column-major `m` (leading dimension `cap`) addressable,
/// zero-filling the new ones: J's and R's memory (reserved at the leading dimension squared)
/// is written, and faulted in, only as their columns come into use.
#[inline]
fn use_columns(m: &mut Vec<f64>, cols: usize, cap: usize) {
    if m.len() < cols * cap {
        m.resize(cols * cap, 0.0);
    }
}

/// Whether `v` is a positive finite number (false for NaN).
#[inline]
/// Scratch of [`qr_with_guessed_rank`] for `rows` × `k` blocks (Householder blocks of
/// `block`).
pub(crate) fn qr_with_guessed_rank_scratch(rows: usize, k: usize, block: usize) -> StackReq {
    StackReq::any_of(&[
        qr_in_place_scratch::<f64>(rows, k, block, Par::Seq, qr_params()),
        apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<f64>(
            rows, block, k,
        ),
    ])
}

/// A rank-revealing QR without pivoting, when the rank and an order are known from a
/// previous factorisation of a block like this one: the first `lead` of the k columns of
/// `a` (`rows` × k, column-major, ld = rows) are expected independent and the others
/// dependent on them. Factorises the first `lead` columns in place (blocked Householder
/// QR, factors in `hh` with stride `block`, `block.min(lead)` rows per block), then applies
/// Qᵀ to the others. The guess holds — and the result is true — when every |R_ii| of the
/// leading columns is above `threshold(i)` and every trailing column's residual (its rows
/// below `lead` after Qᵀ) at or below `threshold(c)`: the rank a column-pivoted QR would
/// find at that threshold, at the cost of an unpivoted one. When false, `a` is spoilt.
pub(crate) fn qr_with_guessed_rank(
    a: &mut [f64],
    rows: usize,
    lead: usize,
    hh: &mut [f64],
    block: usize,
    mem: &mut MemBuffer,
    threshold: impl Fn(usize) -> f64,
) -> bool {
    let k = a.len() / rows.max(1);
    if lead == 0 || lead > rows || lead > k {
        return false;
    }
    let (head, tail) = a.split_at_mut(rows * lead);
    let hb = block.min(lead);
    qr_in_place(
        MatMut::from_column_major_slice_mut(head, rows, lead),
        MatMut::from_column_major_slice_with_stride_mut(hh, hb, lead, block),
        Par::Seq,
        MemStack::new(mem),
        qr_params(),
    );
    let independent = (0..lead).all(|i| {
        let rii = head[i * rows + i].abs();
        !rii.is_nan() && rii > threshold(i)
    });
    if !independent {
        return false;
    }
    if k == lead {
        return true;
    }
    apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
        MatRef::from_column_major_slice(head, rows, lead),
        MatRef::from_column_major_slice_with_stride(hh, hb, lead, block),
        Conj::No,
        MatMut::from_column_major_slice_mut(tail, rows, k - lead),
        Par::Seq,
        MemStack::new(mem),
    );
    (lead..k).all(|c| {
        let col = &tail[(c - lead) * rows..(c - lead + 1) * rows];
        let res = col[lead..].iter().map(|v| v * v).sum::<f64>().sqrt();
        !res.is_nan() && res <= threshold(c)
    })
}

/// In-place Cholesky factorisation of the lower triangle of the n × n block of `l`
/// (column-major, leading dimension `ld`), right-looking: each column is scaled and then
/// subtracted from the later ones. False when a pivot is not positive.
pub(crate) fn small_cholesky(l: &mut [f64], n: usize, ld: usize) -> bool {
    for k in 0..n {
        let d = l[k * ld + k];
        if !positive(d) {
            return false;
        }
        let s = d.sqrt();
        let (done, rest) = l.split_at_mut((k + 1) * ld);
        let col = &mut done[k * ld + k..k * ld + n];
        col[0] = s;
        let inv = 1.0 / s;
        for v in &mut col[1..] {
            *v *= inv;
        }
        for j in k + 1..n {
            let ljk = col[j - k];
            if ljk != 0.0 {
                let target = &mut rest[(j - k - 1) * ld + j..(j - k - 1) * ld + n];
                for (o, &v) in target.iter_mut().zip(&col[j - k..]) {
                    *o -= ljk * v;
                }
            }
        }
    }
    true
}

fn positive(v: f64) -> bool {
    v > 0.0 && v.is_finite()
}

/// A Givens rotation (c, s) with [c s; −s c] [a; b] = [ρ; 0], ρ = hypot(a, b) ≥ 0.
#[inline]
fn givens(a: f64, b: f64) -> (f64, f64, f64) {
    // sqrt(a² + b²) without hypot's care for overflow: the scaled problems stay far from it.
    let rho = (a * a + b * b).sqrt();
    if rho == 0.0 {
        (1.0, 0.0, 0.0)
    } else {
        (a / rho, b / rho, rho)
    }
}

/// Columns (x, y) ← (c x + s y, −s x + c y) of a column-major matrix.
#[inline]
fn rotate_columns(m: &mut [f64], ld: usize, rows: usize, i: usize, k: usize, c: f64, s: f64) {
    debug_assert!(i != k);
    let (lo, hi) = if i < k { (i, k) } else { (k, i) };
    let (a, b) = m.split_at_mut(hi * ld);
    let (ci, ck) = if i < k {
        (&mut a[lo * ld..lo * ld + rows], &mut b[..rows])
    } else {
        (&mut b[..rows], &mut a[lo * ld..lo * ld + rows])
    };
    rotate(c, s, ci, ck);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd(n: usize) -> Vec<f64> {
        // H = BᵀB + I with a fixed B.
        let b: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7 + 3) % 11) as f64 / 5.0 - 1.0)
            .collect();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in 0..n {
                    s += b[k * n + i] * b[k * n + j];
                }
                h[j * n + i] = s;
            }
        }
        h
    }

    /// Adds the constraint with the dense normal `nk` (by variable; jt_times skips the entries
    /// on fixed variables) to the working set of `f`.
    fn add_dense(f: &mut Factor, nk: &[f64]) {
        let mut d = vec![0.0; nk.len() + 1];
        f.jt_times(
            |g: &mut dyn FnMut(usize, f64)| {
                for (v, &a) in nk.iter().enumerate() {
                    if a != 0.0 {
                        g(v, a);
                    }
                }
            },
            &mut d,
        );
        f.add(&mut d);
    }

    /// Checks H_FF⁻¹ = J Jᵀ (as Jᵀ H_FF J = I, J square) and J₁ᵀ N_F = R for the normals
    /// `normals` (dense, by variable).
    fn check(f: &Factor, h: &[f64], n: usize, normals: &[Vec<f64>]) {
        let nf = f.nf();
        // H_FF J, column by column, then Jᵀ (H_FF J).
        let mut hj = vec![0.0; nf * nf];
        for k in 0..nf {
            for a in 0..nf {
                hj[k * nf + a] = (0..nf)
                    .map(|c| h[f.free[c] * n + f.free[a]] * f.j_at(c, k))
                    .sum();
            }
        }
        for a in 0..nf {
            for b in 0..nf {
                let s: f64 = (0..nf).map(|c| f.j_at(c, a) * hj[b * nf + c]).sum();
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-9, "JᵀHJ at ({a}, {b}) = {s}");
            }
        }
        for (k, nk) in normals.iter().enumerate() {
            for row in 0..nf {
                let s: f64 = (0..nf).map(|p| f.j_at(p, row) * nk[f.free[p]]).sum();
                let want = if row <= k { f.r_at(row, k) } else { 0.0 };
                assert!(
                    (s - want).abs() < 1e-9,
                    "J₁ᵀN at ({row}, {k}) = {s}, want {want}"
                );
            }
        }
    }

    #[test]
    fn adding_dropping_and_freeing_keep_the_factorisation_exact() {
        let n = 6;
        let h = spd(n);
        let mut f = Factor::new(n, 3);
        f.reset(&[0, 1, 2, 3], false, |i, j| h[j * n + i]).unwrap();
        let normals = vec![
            vec![1.0, 2.0, 0.0, -1.0, 0.5, 0.0],
            vec![0.0, 1.0, 1.0, 1.0, 0.0, -2.0],
            vec![3.0, 0.0, -1.0, 0.0, 1.0, 1.0],
        ];
        for nk in &normals {
            add_dense(&mut f, nk);
        }
        check(&f, &h, n, &normals);
        let hcopy = h.clone();
        let ok = f.free_variable(4, |u| hcopy[4 * n + u], hcopy[4 * n + 4], |k| normals[k][4]);
        assert!(ok);
        check(&f, &h, n, &normals);
        // The same three constraints in one block (after freeing 4): the same span.
        let mut g = Factor::new(n, 3);
        g.reset(&[0, 1, 2, 3, 4], false, |i, j| h[j * n + i])
            .unwrap();
        let nfg = g.nf();
        let mut m = vec![0.0; nfg * 4];
        for (c, nk) in normals.iter().chain([&normals[0]]).enumerate() {
            for (p, &v) in g.free.clone().iter().enumerate() {
                m[c * nfg + p] = nk[v];
            }
        }
        g.solve_l_block(&mut m, 4);
        let mut kept = vec![0; 4];
        // Four columns, the last a copy of the first: rank 3.
        let block = m.clone();
        let rank = g.add_block(&mut m, 4, 1e-10, &mut kept, 4);
        assert_eq!(rank, 3);
        // The same block with the right guess (the last column dependent): the first three
        // kept in order, the same factorisation; with a wrong guess (the last two dependent,
        // but the third is not): the pivoted answer, rank 3 still.
        for (lead, want) in [(3, Some(vec![0, 1, 2])), (2, None)] {
            let mut h2 = Factor::new(n, 3);
            h2.reset(&[0, 1, 2, 3, 4], false, |i, j| h[j * n + i])
                .unwrap();
            let mut m2 = block.clone();
            let mut kept2 = vec![0; 4];
            assert_eq!(h2.add_block(&mut m2, 4, 1e-10, &mut kept2, lead), 3);
            if let Some(want) = want {
                assert_eq!(kept2[..3], want[..]);
            }
            let sets: Vec<Vec<f64>> = kept2[..3]
                .iter()
                .map(|&c| [&normals[0], &normals[1], &normals[2], &normals[0]][c].clone())
                .collect();
            check(&h2, &h, n, &sets);
        }
        let mut in_order: Vec<Vec<f64>> = kept[..3]
            .iter()
            .map(|&c| [&normals[0], &normals[1], &normals[2], &normals[0]][c].clone())
            .collect();
        check(&g, &h, n, &in_order);
        in_order.truncate(3);
        f.drop(1);
        let rest = vec![normals[0].clone(), normals[2].clone()];
        check(&f, &h, n, &rest);
        let ok = f.free_variable(5, |u| hcopy[5 * n + u], hcopy[5 * n + 5], |k| rest[k][5]);
        assert!(ok);
        check(&f, &h, n, &rest);
    }

    #[test]
    fn a_block_of_many_panels_keeps_its_independent_columns() {
        // 40 free variables and blocks of 30 normals (unpivoted panels of 16 and 14
        // columns): every column independent (both panels kept); dependent ones in the
        // second panel, a combination and a zero column (the unpivoted QR stops there, the
        // pivoted one starts again from the copy of the block); a dependent one in the first
        // panel. Each time the rank is the number of independent normals and J, R are exact
        // for the kept ones.
        let n = 40;
        let h = spd(n);
        let base: Vec<Vec<f64>> = (0..30)
            .map(|k| {
                (0..n)
                    .map(|v| {
                        ((v * 7 + k * 13 + v * k) % 17) as f64 / 4.0 - 2.0
                            + (v == k) as u8 as f64 * 3.0
                    })
                    .collect()
            })
            .collect();
        let combo = |a: usize, b: usize| -> Vec<f64> {
            base[a]
                .iter()
                .zip(&base[b])
                .map(|(x, y)| 2.0 * x - 0.5 * y)
                .collect()
        };
        let cases: Vec<(Vec<Vec<f64>>, usize)> = vec![
            (base.clone(), 30),
            (
                {
                    let mut b = base.clone();
                    b[20] = combo(3, 17);
                    b[25] = vec![0.0; n];
                    b
                },
                28,
            ),
            (
                {
                    let mut b = base.clone();
                    b[5] = combo(1, 2);
                    b[29] = combo(1, 20);
                    b
                },
                28,
            ),
        ];
        for (case, (normals, want)) in cases.into_iter().enumerate() {
            let mut f = Factor::new(n, 30);
            let all: Vec<usize> = (0..n).collect();
            f.reset(&all, false, |i, j| h[j * n + i]).unwrap();
            let mut m = vec![0.0; n * 30];
            for (c, nk) in normals.iter().enumerate() {
                m[c * n..(c + 1) * n].copy_from_slice(nk);
            }
            f.solve_l_block(&mut m, 30);
            let mut kept = vec![0; 30];
            let rank = f.add_block(&mut m, 30, 1e-10, &mut kept, 30);
            assert_eq!(rank, want, "case {case}: kept {:?}", &kept[..rank]);
            let sets: Vec<Vec<f64>> = kept[..rank].iter().map(|&c| normals[c].clone()).collect();
            check(&f, &h, n, &sets);
        }
    }

    #[test]
    fn the_leading_dimension_grows_with_the_free_variables() {
        // 150 variables: the factors start at a leading dimension of 64 and grow by a quarter,
        // with their columns kept, as variables are freed one by one (64 → 81 → 102 → 128 →
        // 150; the reset to 40 free variables keeps 64, which holds half again as many).
        let n = 150;
        let h = spd(n);
        let mut f = Factor::new(n, 4);
        assert_eq!(f.cap, INITIAL_LD);
        let first: Vec<usize> = (0..40).collect();
        f.reset(&first, false, |i, j| h[j * n + i]).unwrap();
        let normals: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                (0..n)
                    .map(|v| (((v * 5 + k * 3) % 7) as f64) - 3.0)
                    .collect()
            })
            .collect();
        for nk in &normals {
            add_dense(&mut f, nk);
        }
        check(&f, &h, n, &normals);
        let mut caps = Vec::new();
        for v in 40..n {
            let before = f.cap;
            let ok = f.free_variable(v, |u| h[v * n + u], h[v * n + v], |k| normals[k][v]);
            assert!(ok, "freeing {v}");
            if f.cap != before {
                caps.push(f.cap);
            }
            // Just before and just after each growth, and at the end.
            if [63, 64, 80, 81, 101, 102, 127, 128, n - 1].contains(&v) {
                assert!(f.cap >= f.nf() && f.cap <= n);
                check(&f, &h, n, &normals);
            }
        }
        assert_eq!(caps, [81, 102, 128, 150]);
        assert_eq!(f.cap, n);
        // A reset to more free variables than the leading dimension holds (no columns kept).
        let mut g = Factor::new(n, 4);
        let all: Vec<usize> = (0..n).collect();
        g.reset(&all, false, |i, j| h[j * n + i]).unwrap();
        assert_eq!(g.cap, n);
        check(&g, &h, n, &[]);
    }
}
