//! `hqp-ns`: a lexicographic HQP method — the levels solved one after the other in nested
//! null spaces, each by the Goldfarb–Idnani dual active-set method in the level's null-space
//! coordinates.
//!
//! The classical way to solve a hierarchy of least-squares tasks (Siciliano & Slotine 1991;
//! Kanoun, Lamiraux & Wieber 2011 with inequalities; Escande, Mansard & Wieber, IJRR 2014, whose
//! HQP shares one complete orthogonal decomposition across all levels): once the equality tasks
//! of levels 0…k−1 are optimised, the points that keep them optimal are x = x̄ + Z w, Z an
//! orthonormal basis of the null space of those tasks' rows. Level k is then the small dense QP
//!
//! ```text
//! minimise ½‖A_k(x̄ + Zw) − b_k‖² + ½‖v‖² + ε/2 ‖x̄ + Zw‖²
//! subject to G_k(x̄ + Zw) − v ≤ h_k,   G_j(x̄ + Zw) ≤ max(h_j, G_j x̄)  (j < k),
//!            G_hard(x̄ + Zw) ≤ h_hard,  lb ≤ x̄ + Zw ≤ ub
//! ```
//!
//! in (w, v): exactly the cascade's level QP (4.21) with the slacks u of the equality tasks
//! eliminated and the held equalities A_j x = A_j x̄ satisfied by construction rather than
//! carried as rows. After it, x̄ ← x̄ + Z w* and Z ← Z N with N an orthonormal basis of the null
//! space of A_k Z — a pivoted QR of (A_k Z)ᵀ, rank decided at [`NullspaceHqp::rank_tol`] of its
//! largest pivot — so a level's factorisation work is on its own rows only: the held equalities
//! of the levels above cost nothing at level k, and the null space shrinks level after level.
//!
//! Each level QP is solved by the dual active-set method ([`super::super::dual_active_set`]'s
//! factorisation, dense here): Cholesky of the reduced Hessian ZᵀA_kᵀA_kZ + εI (the Tikhonov
//! term ε, [`NullspaceHqp::with_regularization`], the same as the cascade's, keeps singular
//! levels strictly convex; when its Cholesky fails anyway ε is raised tenfold, and the level's
//! message says so), then the violated inequalities added one at a time. A sequence of HQPs of
//! one structure (a controller's ticks) starts each level hot from the constraints that were
//! active at that level the last time.
//!
//! A level with fewer task rows than null-space directions, no inequality task of its own and
//! nothing active at its last solve — the chapter 4 controller's levels after the contacts, 6
//! rows in 36 or 24 directions — is tried first without the r × r Hessian: its unconstrained
//! minimiser from the thin QR of (A_k Z)ᵀ and an mk × mk Cholesky factorisation
//! ([`NullspaceHqp::low_rank_level`]), the answer when it violates none of the level's rows;
//! the null-space update then reuses that QR ([`NullspaceHqp::shrink_low_rank`]), and does
//! so too when the minimiser violated a row and the dense method answered (with the QR's and
//! the update's dot products and axpys through the crate's AVX2 kernels: the 30 wbc-hqp
//! instances cold at mid 0.89× of 6daa72c, interleaved per instance; 1500 replayed ch4-1
//! ticks, median 42.3 → 40.0 µs). Measured on
//! 1500 ticks of ch4-1 replayed by problems/examples/hqp_replay.rs, in one session: median
//! solve 131–134 µs → 102–105 µs with the low-rank minimiser, → 98–99 µs with the QR reused;
//! the same points ([`NullspaceHqp::with_low_rank_levels`] turns both off).
//!
//! A level that starts hot (a controller's ticks: the rows active at its last solve) is first
//! solved as the equality-constrained QP on that hot set — one Cholesky factorisation of the
//! level's Hessian, one of C_A H⁻¹ C_Aᵀ and a refinement step (`DenseGi::solve_on_hot_set`) —
//! and kept when it is the dual method's answer (every multiplier ≥ 0, every other row held,
//! stationarity within the tolerance); otherwise the dual method adds the hot rows one by one
//! as before ([`NullspaceHqp::with_hot_set_solves`] turns it off). With an empty hot set the
//! same path is the unconstrained minimiser without J = L⁻ᵀ; it is skipped when the low-rank
//! attempt has just found that minimiser violating a row. On the 1500 replayed ticks of
//! ch4-1, whose contact level holds 8 friction rows active every tick: median 101–106 µs →
//! 84–86 µs, the contact level's solve 34.5 → 16 µs, the same points. Where a tick's 85 µs go
//! then (`hqp_replay --levels` and `perf`): the four levels' setup and solve 4 + 4, 9 + 16,
//! 6 + 3.5 and 6 + 6 µs; the three null-space updates (Z ← Z N, n × r × rank work, about 80
//! thousand flops) most of the remaining 25 µs.
//!
//! It is judged as the cascade is ([`super::judge_hqp`]): lexicographic optimality at its own
//! levels within the profile's tolerance, and per level the violation beside the reference
//! cascade's.

use std::time::{Duration, Instant};

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_right_in_place_scratch,
    apply_block_householder_sequence_on_the_right_in_place_with_conj,
};
use faer::linalg::matmul::matmul;
use faer::linalg::qr::col_pivoting::factor::{
    qr_in_place as col_piv_qr_in_place, qr_in_place_scratch as col_piv_qr_in_place_scratch,
    ColPivQrParams,
};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, Conj, MatMut, MatRef, Par, Spec};

use super::cascade::{HqpLevelResult, HqpSolution};
use super::Hqp;
use crate::dual_active_set::{
    qr_with_guessed_rank, qr_with_guessed_rank_scratch, small_cholesky, Factor,
};
use crate::kernels;
use crate::qp::dot;
use crate::{Metrics, Settings, Status};

/// The name of the method for [`super::HqpCascade::new`] and the command line.
pub const NULLSPACE_HQP: &str = "hqp-ns";

/// A row whose normal lies (numerically) in the span of the active rows, and that no active
/// multiplier can give way to, is set aside when its violation is at most this fraction of its
/// scale (1 + |d| + the largest term of its product) on a level that is feasible by construction.
const DEPENDENT_SLACK: f64 = 1e-6;

/// Householder block size of the null-space QR.
const BLOCK: usize = 8;

/// The nested null-space method (see the module doc).
pub struct NullspaceHqp {
    settings: Settings,
    regularization: f64,
    rank_tol: f64,
    /// Whether levels are tried first by [`NullspaceHqp::low_rank_level`].
    low_rank_levels: bool,
    /// Levels answered by the low-rank minimiser since the method was made.
    low_rank_solves: u64,
    /// Per level: the rows active at its last solve (hot start), and how many rows it had.
    hot: Vec<(Vec<usize>, usize)>,
    /// Per level: the column order of its last null-space QR and the rank it found (the
    /// next update tries that order without pivoting, see [`NullspaceHqp::shrink`]).
    shrink_guess: Vec<(Vec<usize>, usize)>,
    gi: DenseGi,
    /// Buffers of [`NullspaceHqp::low_rank_level`].
    low_rank: LowRank,
    // Buffers (resized as needed, reused).
    /// Z (n × r, column-major) and its transpose Zᵀ (r × n, column-major: row j of Z
    /// contiguous, for the sparse products).
    z: Vec<f64>,
    zt: Vec<f64>,
    /// Whether Z is still the identity (no level has taken a direction yet): products with it
    /// are then copies.
    z_identity: bool,
    z_next: Vec<f64>,
    xbar: Vec<f64>,
    m: Vec<f64>,
    t: Vec<f64>,
    h: Vec<f64>,
    c: Vec<f64>,
    rows: Vec<f64>,
    d: Vec<f64>,
    tmp: Vec<f64>,
    qr: Vec<f64>,
    hh: Vec<f64>,
    perm: Vec<usize>,
    /// Scratch of `build_rows`: a block's row map and its G x̄.
    map: Vec<usize>,
    gx: Vec<f64>,
    mem: MemBuffer,
    mem_size: usize,
}

impl NullspaceHqp {
    /// The method at `settings` (its eps_abs, default 1e-9, is the feasibility tolerance of the
    /// level QPs), with the cascade's default Tikhonov term.
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            regularization: super::DEFAULT_REGULARIZATION,
            rank_tol: 1e-10,
            low_rank_levels: true,
            low_rank_solves: 0,
            hot: Vec::new(),
            shrink_guess: Vec::new(),
            gi: DenseGi::new(),
            low_rank: LowRank::default(),
            z: Vec::new(),
            zt: Vec::new(),
            z_identity: true,
            z_next: Vec::new(),
            xbar: Vec::new(),
            m: Vec::new(),
            t: Vec::new(),
            h: Vec::new(),
            c: Vec::new(),
            rows: Vec::new(),
            d: Vec::new(),
            tmp: Vec::new(),
            qr: Vec::new(),
            hh: Vec::new(),
            perm: Vec::new(),
            map: Vec::new(),
            gx: Vec::new(),
            mem: MemBuffer::new(StackReq::EMPTY),
            mem_size: 0,
        }
    }

    /// The Tikhonov term ε/2 ‖x‖² of every level (as the cascade's).
    pub fn with_regularization(mut self, epsilon: f64) -> Self {
        self.regularization = epsilon.max(0.0);
        self
    }

    /// Whether a level with fewer task rows than null-space directions, no inequality task
    /// and nothing active at its last solve is tried first by its low-rank unconstrained
    /// minimiser, an mk × mk system instead of the r × r Hessian (default: on; off runs every
    /// level through the dense dual active-set method, for comparison).
    pub fn with_low_rank_levels(mut self, on: bool) -> Self {
        self.low_rank_levels = on;
        self
    }

    /// How many levels the low-rank minimiser has answered since the method was made (see
    /// [`NullspaceHqp::with_low_rank_levels`]).
    pub fn low_rank_solves(&self) -> u64 {
        self.low_rank_solves
    }

    /// Whether a level that starts hot is first solved as the equality-constrained QP on its
    /// hot set, kept when that is the dual method's answer (see `DenseGi::solve_on_hot_set`;
    /// default: on; off adds the hot rows one by one, for comparison). A level it answers
    /// reports 0 iterations: the iterations count the dual method's working-set changes.
    pub fn with_hot_set_solves(mut self, on: bool) -> Self {
        self.gi.hot_set_enabled = on;
        self
    }

    /// How many level solves the hot-set solve has answered since the method was made (see
    /// [`NullspaceHqp::with_hot_set_solves`]).
    pub fn hot_set_solves(&self) -> u64 {
        self.gi.hot_set_solves
    }

    /// The relative pivot below which a task row counts as dependent on those before it
    /// when the null space is updated.
    pub fn rank_tol(&self) -> f64 {
        self.rank_tol
    }

    /// Solves `hqp` into `out`.
    pub fn solve_into(&mut self, hqp: &Hqp, out: &mut HqpSolution) {
        let start = Instant::now();
        let n = hqp.n();
        let levels = hqp.levels();
        out.x.clear();
        out.x.resize(n, 0.0);
        out.status = Status::Solved;
        out.solver_time = Duration::ZERO;
        // The level results are overwritten in place (their names kept: no allocation per tick).
        let mut reached = 0;
        if self.hot.len() < levels.len() {
            self.hot.resize_with(levels.len(), || (Vec::new(), 0));
            self.shrink_guess
                .resize_with(levels.len(), || (Vec::new(), 0));
        }
        let tol = self.settings.eps_abs.unwrap_or(1e-9).max(1e-14);
        // Z = I, x̄ = 0.
        let mut r = n;
        self.z.clear();
        self.z.resize(n * n, 0.0);
        for i in 0..n {
            self.z[i * n + i] = 1.0;
        }
        self.xbar.clear();
        self.xbar.resize(n, 0.0);
        self.refresh_zt(n, r);
        self.z_identity = true;
        for (k, level) in levels.iter().enumerate() {
            let t0 = Instant::now();
            let mk = level.n_eq();
            // Mᵀ = (A_k Z)ᵀ (r × mk, column-major, in `m`): row i of M gathers A_ij · (row j
            // of Z) over the stored entries, contiguous in Zᵀ.
            self.m.clear();
            self.m.resize(mk * r, 0.0);
            {
                let a = &level.a;
                for j in 0..a.ncols() {
                    let zj = &self.zt[j * r..(j + 1) * r];
                    for p in a.col_ptr()[j]..a.col_ptr()[j + 1] {
                        let i = a.row_idx()[p];
                        let v = a.values()[p];
                        if self.z_identity {
                            self.m[i * r + j] += v;
                            continue;
                        }
                        for (mi, zc) in self.m[i * r..(i + 1) * r].iter_mut().zip(zj) {
                            *mi += v * zc;
                        }
                    }
                }
            }
            self.t.clear();
            self.t.extend_from_slice(&level.b);
            level.a.mul_add(-1.0, &self.xbar, &mut self.t);
            // Rows: hard, bounds, held inequality levels, own inequality tasks (with slacks).
            let nv = level.h.iter().filter(|h| h.is_finite()).count();
            let dim = r + nv;
            self.build_rows(hqp, k, r, n, nv);
            let nrows = self.d.len();
            let nothing_hot = self.hot[k].1 != nrows || self.hot[k].0.is_empty();
            // A level whose tasks have fewer rows than the null space has directions, with no
            // inequality task of its own and nothing active at its last solve, is tried first
            // by its low-rank unconstrained minimiser (see `low_rank_level`); it is the answer
            // when it violates no row, and otherwise the dense method below runs.
            let t1 = Instant::now();
            let low_rank = self.low_rank_levels
                && nv == 0
                && mk < r
                && nothing_hot
                && self.regularization > 0.0;
            let attempt = if low_rank {
                self.low_rank_level(r, mk, nrows, tol)
            } else {
                LowRankOutcome::NotFactorised
            };
            // The attempt's QR of Mᵀ serves the null-space update below whether or not its
            // minimiser was the answer; a minimiser that violates a row is the unconstrained
            // minimiser that the dense method's hot-set attempt would find again with nothing
            // hot, so that attempt is skipped.
            let violated = matches!(attempt, LowRankOutcome::Violated);
            let (res, setup, solve) = if let LowRankOutcome::Solved(res) = attempt {
                self.low_rank_solves += 1;
                (res, t1.duration_since(t0), t1.elapsed())
            } else {
                // H = MᵀM + εI on w, I on v; c = (−Mᵀt + ε Zᵀx̄, 0).
                self.h.clear();
                self.h.resize(dim * dim, 0.0);
                self.c.clear();
                self.c.resize(dim, 0.0);
                if r > 0 {
                    let mt = MatRef::from_column_major_slice(&self.m, r, mk);
                    matmul(
                        MatMut::from_column_major_slice_with_stride_mut(&mut self.h, r, r, dim),
                        Accum::Replace,
                        mt,
                        mt.transpose(),
                        1.0,
                        Par::Seq,
                    );
                    matmul(
                        MatMut::from_column_major_slice_mut(&mut self.c[..r], r, 1),
                        Accum::Replace,
                        MatRef::from_column_major_slice(&self.zt, r, n),
                        MatRef::from_column_major_slice(&self.xbar, n, 1),
                        self.regularization,
                        Par::Seq,
                    );
                    matmul(
                        MatMut::from_column_major_slice_mut(&mut self.c[..r], r, 1),
                        Accum::Add,
                        mt,
                        MatRef::from_column_major_slice(&self.t, mk, 1),
                        -1.0,
                        Par::Seq,
                    );
                }
                for a in 0..r {
                    self.h[a * dim + a] += self.regularization;
                }
                for i in r..dim {
                    self.h[i * dim + i] = 1.0;
                }
                let setup = t0.elapsed();
                let t1 = Instant::now();
                let hot_set: &[usize] = if self.hot[k].1 == nrows {
                    &self.hot[k].0
                } else {
                    &[]
                };
                // Every level after the first is feasible at w = 0 (see `DenseGi::solve`).
                let (h, c, rows, d) = (&self.h, &self.c, &self.rows, &self.d);
                let solve = |gi: &mut DenseGi, hot: &[usize], try_hot: bool| {
                    gi.solve(
                        LevelQp {
                            dim,
                            h,
                            c,
                            m: nrows,
                            rows,
                            d,
                        },
                        hot,
                        tol,
                        k > 0,
                        try_hot,
                    )
                };
                let mut res = solve(&mut self.gi, hot_set, !(violated && hot_set.is_empty()));
                if res.status == Status::PrimalInfeasible && k > 0 && !hot_set.is_empty() {
                    // A level after the first cannot be infeasible (w = 0 holds every row): the
                    // hot path met a numerically dependent row; once more from the unconstrained
                    // minimiser.
                    res = solve(&mut self.gi, &[], true);
                    res.message = res.message.or(Some(
                        "solved again cold after the hot start met a dependent row",
                    ));
                }
                (res, setup, t1.elapsed())
            };
            let (hot, hot_rows) = &mut self.hot[k];
            let status = res.status;
            let mut message = res.message.map(str::to_string);
            if res.regularized > 0.0 {
                message.get_or_insert_with(|| {
                    format!(
                        "the level's Hessian was regularised by {:.1e}",
                        res.regularized
                    )
                });
            }
            if status == Status::Solved {
                hot.clear();
                hot.extend_from_slice(&self.gi.active);
                *hot_rows = nrows;
                // x̄ ← x̄ + Z w.
                if r > 0 {
                    matmul(
                        MatMut::from_column_major_slice_mut(&mut self.xbar, n, 1),
                        Accum::Add,
                        MatRef::from_column_major_slice(&self.z[..n * r], n, r),
                        MatRef::from_column_major_slice(&self.gi.y[..r], r, 1),
                        1.0,
                        Par::Seq,
                    );
                }
            }
            let (eq, ineq) = level.slack_norms_with(&self.xbar, &mut self.tmp);
            if reached == out.levels.len() {
                out.levels
                    .push(HqpLevelResult::failed(&level.name, String::new()));
            }
            let entry = &mut out.levels[reached];
            reached += 1;
            entry.name.clone_from(&level.name);
            *entry = HqpLevelResult {
                name: std::mem::take(&mut entry.name),
                status,
                iterations: res.iterations,
                setup_time: setup,
                solve_time: solve,
                eq_slack_norm: eq,
                ineq_slack_norm: ineq,
                violation: 0.5 * (eq * eq + ineq * ineq),
                metrics: res.metrics,
                n_variables: dim,
                n_eq: 0,
                n_ineq: nrows,
                message,
            };
            if status != Status::Solved {
                out.status = status;
                break;
            }
            out.x.copy_from_slice(&self.xbar);
            // The null space of the levels so far: Z ← Z N, N spanning null(A_k Z) (not after
            // the last level: nothing uses it).
            if mk > 0 && r > 0 && k + 1 < levels.len() {
                r = match low_rank.then(|| self.shrink_low_rank(n, r, mk)).flatten() {
                    Some(left) => left,
                    None => self.shrink(n, r, mk, k),
                };
            }
        }
        // Everything here is the method's work (the null-space updates included): its solver
        // time is its wall time, so that a controller's tick split does not count the QRs as
        // problem building.
        out.levels.truncate(reached);
        out.wall_time = start.elapsed();
        out.solver_time = out.wall_time;
    }

    /// Level k's unconstrained minimiser when its tasks have fewer rows mk than the null space
    /// has directions r, from the thin QR of Mᵀ = Q₁R (r × mk, Householder) instead of the
    /// Cholesky factorisation of the level's r × r Hessian H = εI + MᵀM: with Q = [Q₁ Q₂],
    /// H = Q diag(εI + RRᵀ, εI) Qᵀ, so the minimiser of ½‖Mw − t‖² + ε/2 ‖x̄ + Zw‖² is
    /// w = Q [(εI + RRᵀ)⁻¹(Rt − εu₁); −u₂] with u = Qᵀv, v = Zᵀx̄ — an mk × mk Cholesky (the
    /// levels after the contacts: 6 rows in 36 or 24 directions). The inconsistent part of t
    /// never enters the small system (R t is its projection on the range of M), so a
    /// rank-deficient M loses nothing to the ε of the regularisation. It is the level's answer
    /// when it violates none of the level's rows (the dual active-set method would then add
    /// none and stop at the same point, `Solved`); `Violated` when it violates a row and
    /// `NotFactorised` when the small system does not factorise — the dense method runs
    /// instead, and in every case the QR of Mᵀ is left for the null-space update. The metrics
    /// are the dense method's: the largest violation, ‖Hw + c‖ (Hw + c = Mᵀ(Mw − t) +
    /// ε(w + v)), gap 0.
    fn low_rank_level(&mut self, r: usize, mk: usize, nrows: usize, tol: f64) -> LowRankOutcome {
        let n = self.xbar.len();
        let eps = self.regularization;
        let lr = &mut self.low_rank;
        // v = Zᵀx̄ (r).
        lr.v.clear();
        lr.v.resize(r, 0.0);
        if self.z_identity {
            lr.v.copy_from_slice(&self.xbar[..r]);
        } else {
            matmul(
                MatMut::from_column_major_slice_mut(&mut lr.v, r, 1),
                Accum::Replace,
                MatRef::from_column_major_slice(&self.zt[..r * n], r, n),
                MatRef::from_column_major_slice(&self.xbar, n, 1),
                1.0,
                Par::Seq,
            );
        }
        // Householder QR of Mᵀ in place (reflector j below the diagonal of column j, its
        // leading 1 implicit, and τⱼ).
        lr.qr.clear();
        lr.qr.extend_from_slice(&self.m[..r * mk]);
        lr.tau.clear();
        lr.tau.resize(mk, 0.0);
        let a = &mut lr.qr;
        for j in 0..mk {
            let col = &mut a[j * r + j..(j + 1) * r];
            let alpha = col[0];
            let tail = kernels::dot(&col[1..], &col[1..]);
            if tail == 0.0 {
                continue;
            }
            let norm = (alpha * alpha + tail).sqrt();
            let beta = if alpha > 0.0 { -norm } else { norm };
            let scale = 1.0 / (alpha - beta);
            col[1..].iter_mut().for_each(|v| *v *= scale);
            col[0] = beta;
            let tau = (beta - alpha) / beta;
            lr.tau[j] = tau;
            let (left, right) = a.split_at_mut((j + 1) * r);
            let refl = &left[j * r + j + 1..(j + 1) * r];
            for c in j + 1..mk {
                let other = &mut right[(c - j - 1) * r + j..(c - j) * r];
                let f = tau * (other[0] + kernels::dot(refl, &other[1..]));
                other[0] -= f;
                kernels::axpy(-f, refl, &mut other[1..]);
            }
        }
        // Applies the reflectors to a vector of length r: Qᵀx (`transpose`) or Qx.
        let reflect = |a: &[f64], tau: &[f64], x: &mut [f64], transpose: bool| {
            let mut apply = |j: usize| {
                let refl = &a[j * r + j + 1..(j + 1) * r];
                let f = tau[j] * (x[j] + kernels::dot(refl, &x[j + 1..]));
                x[j] -= f;
                kernels::axpy(-f, refl, &mut x[j + 1..]);
            };
            if transpose {
                (0..mk).for_each(&mut apply);
            } else {
                (0..mk).rev().for_each(&mut apply);
            }
        };
        // u = Qᵀv; the small system's right-hand side Rt − εu₁ and matrix εI + RRᵀ.
        lr.u.clear();
        lr.u.extend_from_slice(&lr.v);
        reflect(&lr.qr, &lr.tau, &mut lr.u, true);
        // Row i of R (R_il, l ≥ i) contiguous: column i of Rᵀ in `rt` (mk × mk).
        lr.rt.clear();
        lr.rt.resize(mk * mk, 0.0);
        for j in 0..mk {
            for i in 0..=j {
                lr.rt[i * mk + j] = lr.qr[j * r + i];
            }
        }
        let row = |i: usize, from: usize| &lr.rt[i * mk + from..(i + 1) * mk];
        lr.a.clear();
        lr.a.extend((0..mk).map(|i| kernels::dot(row(i, i), &self.t[i..mk]) - eps * lr.u[i]));
        lr.c.clear();
        lr.c.resize(mk * mk, 0.0);
        for j in 0..mk {
            for i in j..mk {
                // (RRᵀ)_ij = Σ_{l ≥ i} R_il R_jl (i ≥ j).
                lr.c[j * mk + i] =
                    kernels::dot(row(i, i), row(j, i)) + if i == j { eps } else { 0.0 };
            }
        }
        if !small_cholesky(&mut lr.c, mk, mk) {
            return LowRankOutcome::NotFactorised;
        }
        // a ← (εI + RRᵀ)⁻¹ a: L then Lᵀ.
        let l = MatRef::from_column_major_slice(&lr.c, mk, mk);
        solve_lower_triangular_in_place(
            l,
            MatMut::from_column_major_slice_mut(&mut lr.a, mk, 1),
            Par::Seq,
        );
        solve_upper_triangular_in_place(
            l.transpose(),
            MatMut::from_column_major_slice_mut(&mut lr.a, mk, 1),
            Par::Seq,
        );
        if !lr.a.iter().all(|v| v.is_finite()) {
            return LowRankOutcome::NotFactorised;
        }
        // w = Q [a; −u₂], into the dense method's solution vector.
        let gi = &mut self.gi;
        gi.y.clear();
        gi.y.extend_from_slice(&lr.a);
        gi.y.extend(lr.u[mk..].iter().map(|u| -u));
        reflect(&lr.qr, &lr.tau, &mut gi.y, false);
        let mt = MatRef::from_column_major_slice(&self.m[..r * mk], r, mk);
        // Every row held: s = d − C w ≥ −tol.
        gi.s.clear();
        gi.s.extend_from_slice(&self.d[..nrows]);
        if nrows > 0 && r > 0 {
            matmul(
                MatMut::from_column_major_slice_mut(&mut gi.s, nrows, 1),
                Accum::Add,
                MatRef::from_column_major_slice(&self.rows[..nrows * r], r, nrows).transpose(),
                MatRef::from_column_major_slice(&gi.y, r, 1),
                -1.0,
                Par::Seq,
            );
        }
        if gi.s.iter().any(|&s| s.is_nan()) {
            return LowRankOutcome::NotFactorised;
        }
        if gi.s.iter().any(|&s| s < -tol) {
            return LowRankOutcome::Violated;
        }
        // Hw + c = Mᵀ(Mw − t) + ε(w + v); objective wᵀ(½Hw + c) = ½‖Mw − t‖² + ε/2‖w + v‖²
        // − ½‖t‖² − ε/2‖v‖² (the level's cost without its constants).
        lr.e.clear();
        lr.e.extend(self.t[..mk].iter().map(|t| -t));
        if mk > 0 {
            matmul(
                MatMut::from_column_major_slice_mut(&mut lr.e, mk, 1),
                Accum::Add,
                mt.transpose(),
                MatRef::from_column_major_slice(&gi.y, r, 1),
                1.0,
                Par::Seq,
            );
        }
        lr.g.clear();
        lr.g.extend(gi.y.iter().zip(&lr.v).map(|(w, v)| eps * (w + v)));
        if mk > 0 {
            matmul(
                MatMut::from_column_major_slice_mut(&mut lr.g, r, 1),
                Accum::Add,
                mt,
                MatRef::from_column_major_slice(&lr.e, mk, 1),
                1.0,
                Par::Seq,
            );
        }
        let sq = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
        let wv: f64 = gi.y.iter().zip(&lr.v).map(|(w, v)| (w + v) * (w + v)).sum();
        let objective =
            0.5 * sq(&lr.e) + 0.5 * eps * wv - 0.5 * sq(&self.t[..mk]) - 0.5 * eps * sq(&lr.v);
        let primal = gi.s.iter().fold(0.0f64, |a, s| a.max(-s));
        gi.active.clear();
        gi.u.clear();
        LowRankOutcome::Solved(GiResult {
            status: Status::Solved,
            iterations: 0,
            metrics: Metrics {
                primal_residual: primal.max(0.0),
                dual_residual: lr.g.iter().fold(0.0f64, |a, v| a.max(v.abs())),
                duality_gap: 0.0,
                objective,
            },
            message: None,
            regularized: 0.0,
        })
    }

    /// The rows of level k's QP in (w, v), as nᵀy ≤ d stored row-major in `rows` (dim each)
    /// with `d`: the hard rows, the bounds, the held inequality levels, then the level's own
    /// inequality tasks with their slacks. Each sparse block is projected column by column
    /// (row i of G gets G_ij Z_j for every stored entry), so the cost is nnz × r.
    fn build_rows(&mut self, hqp: &Hqp, k: usize, r: usize, n: usize, nv: usize) {
        let dim = r + nv;
        self.rows.clear();
        self.d.clear();
        let mut map = std::mem::take(&mut self.map);
        let mut gx = std::mem::take(&mut self.gx);
        let zt = &self.zt;
        let identity = self.z_identity;
        let xbar = &self.xbar;
        let rows = &mut self.rows;
        let d = &mut self.d;
        // The rows of `m` whose right-hand side `rhs(i)` is finite, appended (slack s for the
        // own tasks).
        let block = |m: &crate::CscMatrix,
                     rhs: &dyn Fn(usize, f64) -> f64,
                     slacked: bool,
                     map: &mut Vec<usize>,
                     gx: &mut Vec<f64>,
                     rows: &mut Vec<f64>,
                     d: &mut Vec<f64>| {
            let base_row = d.len();
            map.clear();
            map.resize(m.nrows(), usize::MAX);
            gx.clear();
            gx.resize(m.nrows(), 0.0);
            m.mul_add(1.0, xbar, gx);
            let mut count = 0;
            for i in 0..m.nrows() {
                let h = rhs(i, gx[i]);
                if h.is_finite() {
                    map[i] = base_row + count;
                    d.push(h - gx[i]);
                    count += 1;
                }
            }
            rows.resize((base_row + count) * dim, 0.0);
            for j in 0..m.ncols() {
                let zj = &zt[j * r..(j + 1) * r];
                for p in m.col_ptr()[j]..m.col_ptr()[j + 1] {
                    let out = map[m.row_idx()[p]];
                    if out == usize::MAX {
                        continue;
                    }
                    let v = m.values()[p];
                    if identity {
                        rows[out * dim + j] += v;
                        continue;
                    }
                    for (x, zc) in rows[out * dim..out * dim + r].iter_mut().zip(zj) {
                        *x += v * zc;
                    }
                }
            }
            if slacked {
                for s in 0..count {
                    rows[(base_row + s) * dim + r + s] = -1.0;
                }
            }
        };
        let hard_h = hqp.hard_h();
        block(
            hqp.hard_g(),
            &|i, _| hard_h[i],
            false,
            &mut map,
            &mut gx,
            rows,
            d,
        );
        // Bounds: x_j ≤ ub_j and −x_j ≤ −lb_j.
        for j in 0..n {
            for (sign, bound) in [(1.0, hqp.ub()[j]), (-1.0, -hqp.lb()[j])] {
                if bound.is_finite() {
                    let base = rows.len();
                    rows.resize(base + dim, 0.0);
                    for c in 0..r {
                        rows[base + c] = sign * zt[j * r + c];
                    }
                    d.push(bound - sign * xbar[j]);
                }
            }
        }
        // Held inequality levels: G_j x ≤ max(h_j, G_j x̄).
        for l in &hqp.levels()[..k] {
            let held = |i: usize, gx: f64| {
                if l.h[i].is_finite() {
                    l.h[i].max(gx)
                } else {
                    f64::INFINITY
                }
            };
            block(&l.g, &held, false, &mut map, &mut gx, rows, d);
        }
        // The level's own tasks, G_k x − v ≤ h_k (the nv rows with a finite h).
        let level = &hqp.levels()[k];
        block(
            &level.g,
            &|i, _| level.h[i],
            true,
            &mut map,
            &mut gx,
            rows,
            d,
        );
        self.map = map;
        self.gx = gx;
    }

    /// Z ← Z N with N an orthonormal basis of null(M), M = A_k Z (mk × r; Mᵀ in `self.m`); returns
    /// the new r. The QR of Mᵀ is tried first in the column order and rank this level's last
    /// update found, without pivoting, and checked (see `qr_with_guessed_rank`); the
    /// column-pivoted QR runs when the check fails (and the first time).
    fn shrink(&mut self, n: usize, r: usize, mk: usize, level: usize) -> usize {
        let size = r.min(mk);
        self.hh.clear();
        self.hh.resize(BLOCK * size.max(1), 0.0);
        self.perm.clear();
        self.perm.resize(2 * mk, 0);
        let req = StackReq::any_of(&[
            col_piv_qr_in_place_scratch::<usize, f64>(
                r,
                mk,
                BLOCK,
                Par::Seq,
                Spec::<ColPivQrParams, f64>::default(),
            ),
            qr_with_guessed_rank_scratch(r, mk, BLOCK),
            apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(r, BLOCK, n),
        ]);
        if self.mem_size < req.size_bytes() {
            self.mem = MemBuffer::new(req);
            self.mem_size = req.size_bytes();
        }
        // The pivoted QR's rank test is |R_ii| ≤ rank_tol · |R_00|, and its first pivot R_00
        // is the largest column norm.
        let threshold = self.rank_threshold(r, mk);
        // First the last update's column order and rank, unpivoted (rows of a level keep their
        // dependencies from tick to tick); the pivoted QR when that guess does not hold.
        let (order, guess) = &mut self.shrink_guess[level];
        let mut found = None;
        if *guess > 0 && *guess <= size && order.len() == mk {
            self.qr.clear();
            for &c in order.iter() {
                self.qr.extend_from_slice(&self.m[c * r..(c + 1) * r]);
            }
            if qr_with_guessed_rank(
                &mut self.qr[..r * mk],
                r,
                *guess,
                &mut self.hh,
                BLOCK,
                &mut self.mem,
                |_| threshold,
            ) {
                found = Some((*guess, BLOCK.min(*guess)));
            }
        }
        let (rank, hb) = match found {
            Some(found) => found,
            None => {
                self.qr.clear();
                self.qr.extend_from_slice(&self.m[..r * mk]);
                let (perm, perm_inv) = self.perm.split_at_mut(mk);
                col_piv_qr_in_place(
                    MatMut::from_column_major_slice_mut(&mut self.qr, r, mk),
                    MatMut::from_column_major_slice_with_stride_mut(
                        &mut self.hh,
                        BLOCK.min(size),
                        size,
                        BLOCK,
                    ),
                    perm,
                    perm_inv,
                    Par::Seq,
                    MemStack::new(&mut self.mem),
                    Spec::<ColPivQrParams, f64>::default(),
                );
                let r00 = self.qr[0].abs();
                let mut rank = 0;
                while rank < size {
                    let rii = self.qr[rank * r + rank].abs();
                    if rii.is_nan() || rii <= self.rank_tol * r00.max(1e-300) {
                        break;
                    }
                    rank += 1;
                }
                order.clear();
                order.extend_from_slice(&self.perm[..mk]);
                *guess = rank;
                (rank, BLOCK.min(size))
            }
        };
        if rank == 0 {
            return r;
        }
        // Z Q (n × r), then its last r − rank columns.
        apply_block_householder_sequence_on_the_right_in_place_with_conj(
            MatRef::from_column_major_slice(&self.qr, r, mk).subcols(0, rank),
            MatRef::from_column_major_slice_with_stride(&self.hh, hb, rank, BLOCK),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.z[..n * r], n, r),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        self.keep_last_columns(n, r, rank)
    }

    /// Z ← its last r − rank columns (the null space left once Z Q is formed), Zᵀ with it;
    /// returns r − rank.
    fn keep_last_columns(&mut self, n: usize, r: usize, rank: usize) -> usize {
        let left = r - rank;
        self.z_next.clear();
        self.z_next.extend_from_slice(&self.z[rank * n..r * n]);
        std::mem::swap(&mut self.z, &mut self.z_next);
        self.refresh_zt(n, left);
        self.z_identity = false;
        left
    }

    /// The rank test's absolute threshold for Mᵀ (r × mk, in `m`): `rank_tol` times its largest
    /// column norm (the pivoted QR's first pivot).
    fn rank_threshold(&self, r: usize, mk: usize) -> f64 {
        let largest = (0..mk).fold(0.0f64, |m, c| {
            let col = &self.m[c * r..(c + 1) * r];
            m.max(col.iter().map(|v| v * v).sum::<f64>().sqrt())
        });
        self.rank_tol * largest.max(1e-300)
    }

    /// The null-space update of a level the low-rank minimiser was tried on (whether or not
    /// it was the answer), from that attempt's QR of Mᵀ = Q₁R when it shows full row rank
    /// (every |R_ii| above the rank test of [`NullspaceHqp::shrink`]'s unpivoted path):
    /// Z ← Z H₀⋯H_{mk−1}, its last r − mk columns — the QR is not done twice. `None` (and [`NullspaceHqp::shrink`] runs) when a
    /// row may be dependent.
    fn shrink_low_rank(&mut self, n: usize, r: usize, mk: usize) -> Option<usize> {
        if mk >= r {
            return None;
        }
        let threshold = self.rank_threshold(r, mk);
        let lr = &mut self.low_rank;
        if (0..mk).any(|i| {
            let rii = lr.qr[i * r + i].abs();
            rii.is_nan() || rii <= threshold
        }) {
            return None;
        }
        lr.e.clear();
        lr.e.resize(n, 0.0);
        let z = &mut self.z[..n * r];
        for j in 0..mk {
            let tau = lr.tau[j];
            if tau == 0.0 {
                continue;
            }
            let refl = &lr.qr[j * r + j + 1..(j + 1) * r];
            // w = Z[:, j..] v, then Z[:, j..] −= τ w vᵀ (v = [1; refl]).
            let w = &mut lr.e;
            w.copy_from_slice(&z[j * n..(j + 1) * n]);
            for (c, &vc) in refl.iter().enumerate() {
                kernels::axpy(vc, &z[(j + 1 + c) * n..(j + 2 + c) * n], w);
            }
            kernels::axpy(-tau, w, &mut z[j * n..(j + 1) * n]);
            for (c, &vc) in refl.iter().enumerate() {
                kernels::axpy(-tau * vc, w, &mut z[(j + 1 + c) * n..(j + 2 + c) * n]);
            }
        }
        Some(self.keep_last_columns(n, r, mk))
    }

    /// Zᵀ from Z (n × r).
    fn refresh_zt(&mut self, n: usize, r: usize) {
        self.zt.clear();
        self.zt.resize(r * n, 0.0);
        for c in 0..r {
            for (j, &v) in self.z[c * n..(c + 1) * n].iter().enumerate() {
                self.zt[j * r + c] = v;
            }
        }
    }
}

/// Scratch of the low-rank level solve: the QR of Mᵀ (reflectors and τ), u = Qᵀv, the small
/// matrix εI + RRᵀ and its factor, the small system's solution a, v = Zᵀx̄, the task residual
/// Mw − t and the gradient Hw + c.
#[derive(Default)]
struct LowRank {
    qr: Vec<f64>,
    rt: Vec<f64>,
    tau: Vec<f64>,
    u: Vec<f64>,
    c: Vec<f64>,
    a: Vec<f64>,
    v: Vec<f64>,
    e: Vec<f64>,
    g: Vec<f64>,
}

/// What [`NullspaceHqp::low_rank_level`] found. Its QR of Mᵀ is complete in every case.
enum LowRankOutcome {
    /// The minimiser violates no row: the level's answer.
    Solved(GiResult),
    /// The minimiser (the level's unconstrained one) violates a row.
    Violated,
    /// The small system did not factorise, or the minimiser is not finite (or the attempt
    /// was not made).
    NotFactorised,
}

/// What a dense GI solve gives.
struct GiResult {
    status: Status,
    iterations: u32,
    metrics: Metrics,
    message: Option<&'static str>,
    /// The regularisation added to the Hessian (0 when it factorised as given).
    regularized: f64,
}

/// A level's dense QP min ½yᵀHy + cᵀy s.t. C y ≤ d: H (dim × dim, column-major), c, and
/// the m rows of C stored row after row (dim each) with d.
#[derive(Clone, Copy)]
struct LevelQp<'a> {
    dim: usize,
    h: &'a [f64],
    c: &'a [f64],
    m: usize,
    rows: &'a [f64],
    d: &'a [f64],
}

/// The Goldfarb–Idnani dual active-set method for a dense QP min ½yᵀHy + cᵀy s.t. C y ≤ d,
/// on the factorisation of [`Factor`].
struct DenseGi {
    factor: Factor,
    cap: usize,
    y: Vec<f64>,
    u: Vec<f64>,
    /// Active rows, aligned with R's columns.
    active: Vec<usize>,
    in_active: Vec<bool>,
    /// Rows set aside as numerically dependent on the active ones (see the solve).
    set_aside: Vec<bool>,
    dvec: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    s: Vec<f64>,
    hreg: Vec<f64>,
    /// 0..dim, the free variables handed to the factorisation.
    free: Vec<usize>,
    /// Buffers of [`DenseGi::solve_on_hot_set`]: L (H = LLᵀ), [W g] = L⁻¹[C_Aᵀ c] and
    /// S = WᵀW (then its factor).
    hot_l: Vec<f64>,
    hot_w: Vec<f64>,
    hot_s: Vec<f64>,
    /// Whether [`DenseGi::solve_on_hot_set`] is tried, and the level solves it answered.
    hot_set_enabled: bool,
    hot_set_solves: u64,
}

impl DenseGi {
    fn new() -> Self {
        Self {
            factor: Factor::new(0, 0),
            cap: 0,
            y: Vec::new(),
            u: Vec::new(),
            active: Vec::new(),
            in_active: Vec::new(),
            set_aside: Vec::new(),
            dvec: Vec::new(),
            z: Vec::new(),
            r: Vec::new(),
            s: Vec::new(),
            hreg: Vec::new(),
            free: Vec::new(),
            hot_l: Vec::new(),
            hot_w: Vec::new(),
            hot_s: Vec::new(),
            hot_set_enabled: true,
            hot_set_solves: 0,
        }
    }

    fn solve(
        &mut self,
        qp: LevelQp,
        hot: &[usize],
        tol: f64,
        feasible_by_construction: bool,
        try_hot_set: bool,
    ) -> GiResult {
        let LevelQp {
            dim,
            h,
            c,
            m,
            rows,
            d,
        } = qp;
        if dim > self.cap || self.factor.capacity_rows() < m {
            self.cap = self.cap.max(dim).max(1);
            self.factor = Factor::new(self.cap, m.max(self.cap));
        }
        self.reset_work(dim, m);
        if self.hot_set_enabled && try_hot_set {
            if let Some(res) = self.solve_on_hot_set(qp, hot, tol) {
                self.hot_set_solves += 1;
                return res;
            }
            // The hot-set attempt used the buffers as scratch (with other lengths).
            self.reset_work(dim, m);
        }
        let mut set_aside = 0usize;
        // Cholesky of H (regularised tenfold from 1e-12 of its scale when it fails).
        self.hreg.clear();
        self.hreg.extend_from_slice(&h[..dim * dim]);
        let scale = (0..dim).fold(1.0f64, |a, i| a.max(h[i * dim + i].abs()));
        self.free.clear();
        self.free.extend(0..dim);
        let free = &self.free;
        let mut reg = 0.0;
        let mut ok = false;
        for _ in 0..6 {
            let hr = &self.hreg;
            let e = reg;
            if self
                .factor
                .reset(free, false, |i, j| {
                    hr[j * dim + i] + if i == j { e } else { 0.0 }
                })
                .is_ok()
            {
                ok = true;
                break;
            }
            reg = if reg == 0.0 {
                1e-12 * scale
            } else {
                reg * 10.0
            };
        }
        let fail = |status, message| GiResult {
            status,
            iterations: 0,
            metrics: Metrics::NONE,
            message: Some(message),
            regularized: reg,
        };
        if !ok {
            return fail(
                Status::NumericalError,
                "the level's Hessian did not factorise",
            );
        }
        // y = −H⁻¹c = −J Jᵀ c.
        self.unconstrained(dim, c);
        let mut iterations = 0u32;
        let max_iter = 50 * (dim + m) as u32 + 100;
        let mut hot_next = 0;
        loop {
            // Entering row: the next hot one if still violated, else the most violated.
            self.s.copy_from_slice(&d[..m]);
            if m > 0 {
                matmul(
                    MatMut::from_column_major_slice_mut(&mut self.s, m, 1),
                    Accum::Add,
                    MatRef::from_column_major_slice(&rows[..m * dim], dim, m).transpose(),
                    MatRef::from_column_major_slice(&self.y, dim, 1),
                    -1.0,
                    Par::Seq,
                );
            }
            let mut enter = None;
            while hot_next < hot.len() && enter.is_none() {
                let i = hot[hot_next];
                hot_next += 1;
                if i < m && !self.in_active[i] && !self.set_aside[i] && self.s[i] < -tol {
                    enter = Some(i);
                }
            }
            if enter.is_none() {
                let mut best = 0.0;
                for i in 0..m {
                    if self.in_active[i] || self.set_aside[i] || self.s[i] >= -tol {
                        continue;
                    }
                    let norm = rows[i * dim..(i + 1) * dim]
                        .iter()
                        .map(|v| v * v)
                        .sum::<f64>()
                        .sqrt()
                        .max(1e-300);
                    let key = -self.s[i] / norm;
                    if key > best {
                        best = key;
                        enter = Some(i);
                    }
                }
            }
            let Some(p) = enter else {
                break;
            };
            iterations += 1;
            if iterations > max_iter {
                return fail(Status::MaxIterations, "the level's iteration limit");
            }
            // GI normal n = −C_p (C_p y ≤ d_p as nᵀy ≥ −d_p), slack nᵀy − b = s_p.
            let mut up = 0.0;
            loop {
                self.factor
                    .jt_times_dense(&rows[p * dim..(p + 1) * dim], -1.0, &mut self.dvec);
                let nf = self.factor.nf();
                let q = self.factor.q;
                let dn = self.factor.inactive_norm(&self.dvec);
                let full = self.dvec[..nf].iter().map(|v| v * v).sum::<f64>().sqrt();
                if !(dn.is_finite() && full.is_finite()) {
                    return fail(Status::NumericalError, "the factorisation is not finite");
                }
                let dependent = q >= nf || dn <= 1e-11 * full.max(1e-300);
                if dependent {
                    self.z[..nf].iter_mut().for_each(|v| *v = 0.0);
                } else {
                    self.factor.step_direction(&self.dvec, &mut self.z);
                }
                self.factor.dual_direction(&self.dvec, &mut self.r);
                let rscale = self.r[..q]
                    .iter()
                    .fold(0.0f64, |a, v| a.max(v.abs()))
                    .max(1e-300);
                let mut t1 = f64::INFINITY;
                let mut block = None;
                for k in 0..q {
                    if self.r[k] > 1e-12 * rscale {
                        let t = self.u[k].max(0.0) / self.r[k];
                        if t < t1 {
                            t1 = t;
                            block = Some(k);
                        }
                    }
                }
                let sp = self.slack(p, rows, d, dim);
                let t2 = if dependent {
                    f64::INFINITY
                } else {
                    -sp / (dn * dn)
                };
                if !t1.is_finite() && !t2.is_finite() {
                    // The row is (numerically) a combination of the active ones and no active
                    // multiplier can give way. A level after the first is feasible by
                    // construction (w = 0 with its slacks holds every row at x̄), so there a
                    // violation within rounding of the row's scale is the active rows' rounding
                    // showing: the row is set aside (its violation stays in the metrics) and
                    // the method goes on. Anything larger is a real infeasibility.
                    let row = &rows[p * dim..(p + 1) * dim];
                    let scale = 1.0
                        + d[p].abs()
                        + row
                            .iter()
                            .zip(&self.y)
                            .fold(0.0f64, |a, (r, y)| a.max((r * y).abs()));
                    if feasible_by_construction && -sp <= DEPENDENT_SLACK * scale && up == 0.0 {
                        self.set_aside[p] = true;
                        set_aside += 1;
                        break;
                    }
                    return GiResult {
                        status: Status::PrimalInfeasible,
                        iterations,
                        metrics: Metrics::NONE,
                        message: Some("the level's constraints cannot all hold"),
                        regularized: reg,
                    };
                }
                let t = t1.min(t2);
                for j in 0..nf {
                    self.y[j] += t * self.z[j];
                }
                for k in 0..q {
                    self.u[k] -= t * self.r[k];
                }
                up += t;
                if t2 <= t1 {
                    self.factor.add(&mut self.dvec);
                    self.active.push(p);
                    self.u.push(up);
                    self.in_active[p] = true;
                    break;
                }
                let Some(k) = block else {
                    return fail(
                        Status::NumericalError,
                        "the level's step length is not a number",
                    );
                };
                self.factor.drop(k);
                let gone = self.active.remove(k);
                self.in_active[gone] = false;
                self.u.remove(k);
                iterations += 1;
                if iterations > max_iter {
                    return fail(Status::MaxIterations, "the level's iteration limit");
                }
            }
        }
        let metrics = self.metrics(qp);
        GiResult {
            status: Status::Solved,
            iterations,
            metrics,
            message: (set_aside > 0).then_some(
                "rows numerically dependent on the active ones were set aside (their violation is in the metrics)",
            ),
            regularized: reg,
        }
    }

    /// The solve's working buffers at their lengths for a QP of `dim` variables and `m` rows,
    /// with an empty working set.
    fn reset_work(&mut self, dim: usize, m: usize) {
        self.y.clear();
        self.y.resize(dim, 0.0);
        self.dvec.clear();
        self.dvec.resize(self.cap + 1, 0.0);
        self.z.clear();
        self.z.resize(self.cap + 1, 0.0);
        self.r.clear();
        self.r.resize(self.cap + 1, 0.0);
        self.s.clear();
        self.s.resize(m, 0.0);
        self.in_active.clear();
        self.in_active.resize(m, false);
        self.set_aside.clear();
        self.set_aside.resize(m, false);
        self.active.clear();
        self.u.clear();
    }

    /// Metrics of the level QP at y with the active rows' multipliers u: the largest
    /// violation, the stationarity residual ‖H y + c + Σ u_i C_iᵀ‖ (H without any fallback
    /// regularisation), |uᵀs|, the objective; s holds the slacks d − C y after it.
    fn metrics(&mut self, qp: LevelQp) -> Metrics {
        let LevelQp {
            dim,
            h,
            c,
            m,
            rows,
            d,
        } = qp;
        self.s.copy_from_slice(&d[..m]);
        let hy = &mut self.r;
        hy.clear();
        hy.resize(dim, 0.0);
        if dim > 0 {
            let y = MatRef::from_column_major_slice(&self.y, dim, 1);
            if m > 0 {
                matmul(
                    MatMut::from_column_major_slice_mut(&mut self.s, m, 1),
                    Accum::Add,
                    MatRef::from_column_major_slice(&rows[..m * dim], dim, m).transpose(),
                    y,
                    -1.0,
                    Par::Seq,
                );
            }
            matmul(
                MatMut::from_column_major_slice_mut(hy, dim, 1),
                Accum::Replace,
                MatRef::from_column_major_slice(&h[..dim * dim], dim, dim),
                y,
                1.0,
                Par::Seq,
            );
        }
        let primal = self.s.iter().fold(0.0f64, |a, s| a.max(-s));
        let objective: f64 = (0..dim).map(|a| self.y[a] * (0.5 * hy[a] + c[a])).sum();
        let g = &mut self.z;
        g.clear();
        g.extend((0..dim).map(|a| hy[a] + c[a]));
        let mut gap = 0.0;
        for (k, &i) in self.active.iter().enumerate() {
            for (ga, &v) in g.iter_mut().zip(&rows[i * dim..(i + 1) * dim]) {
                *ga += self.u[k] * v;
            }
            gap += self.u[k] * self.s[i];
        }
        let dual = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        Metrics {
            primal_residual: primal.max(0.0),
            dual_residual: dual,
            duality_gap: gap.abs(),
            objective,
        }
    }

    /// The level QP answered on its hot set without an active-set iteration: when the rows
    /// active at the level's last solve are active again (a controller's next tick, as a
    /// rule; with an empty hot set, when the unconstrained minimiser holds every row), its
    /// solution is the equality-constrained minimiser on them,
    ///
    /// ```text
    /// H = LLᵀ, W = L⁻¹C_Aᵀ, g = L⁻¹c:   (WᵀW) u = −(d_A + Wᵀg),   y = −L⁻ᵀ(g + W u),
    /// ```
    ///
    /// one Cholesky factorisation of H (no J = L⁻ᵀ, no rotations) and one of the q × q matrix
    /// WᵀW = C_A H⁻¹ C_Aᵀ. It is the answer when it is one of the dual method's: every
    /// multiplier u ≥ 0, every other row held within `tol`, and the stationarity residual
    /// within `tol` of the problem's scale; otherwise (or when either factorisation fails: a
    /// dependent hot row, a singular H) `None`, and the dual method runs from the hot set.
    fn solve_on_hot_set(&mut self, qp: LevelQp, hot: &[usize], tol: f64) -> Option<GiResult> {
        let LevelQp {
            dim,
            h,
            c,
            m,
            rows,
            d,
        } = qp;
        let q = hot.len();
        if dim == 0 || q > dim || hot.iter().any(|&i| i >= m) {
            return None;
        }
        for &i in hot {
            if self.in_active[i] {
                return None;
            }
            self.in_active[i] = true;
        }
        // L: the lower triangle of H, factorised in place.
        self.hot_l.clear();
        self.hot_l.extend_from_slice(&h[..dim * dim]);
        let hmax = (0..dim).fold(0.0f64, |a, i| a.max(h[i * dim + i].abs()));
        if !small_cholesky(&mut self.hot_l, dim, dim)
            || (0..dim).any(|i| {
                let l = self.hot_l[i * dim + i];
                l.is_nan() || l * l <= 1e-14 * hmax
            })
        {
            return None;
        }
        let l = MatRef::from_column_major_slice(&self.hot_l, dim, dim);
        // W = L⁻¹C_Aᵀ (dim × q) and g = L⁻¹c, in one triangular solve.
        self.hot_w.clear();
        for &i in hot {
            self.hot_w.extend_from_slice(&rows[i * dim..(i + 1) * dim]);
        }
        self.hot_w.extend_from_slice(&c[..dim]);
        solve_lower_triangular_in_place(
            l,
            MatMut::from_column_major_slice_mut(&mut self.hot_w, dim, q + 1),
            Par::Seq,
        );
        let (w, g) = self.hot_w.split_at(dim * q);
        // S = WᵀW (lower triangle used) and the right-hand side −(d_A + Wᵀg).
        self.hot_s.clear();
        self.hot_s.resize(q * q, 0.0);
        let mut smax = 0.0f64;
        for j in 0..q {
            for i in j..q {
                let v = dot(&w[i * dim..(i + 1) * dim], &w[j * dim..(j + 1) * dim]);
                self.hot_s[j * q + i] = v;
            }
            smax = smax.max(self.hot_s[j * q + j]);
        }
        if !small_cholesky(&mut self.hot_s, q, q)
            || (0..q).any(|i| {
                let l = self.hot_s[i * q + i];
                l.is_nan() || l * l <= 1e-12 * smax
            })
        {
            return None;
        }
        self.u.clear();
        self.u.extend(
            hot.iter()
                .enumerate()
                .map(|(k, &i)| -(d[i] + dot(&w[k * dim..(k + 1) * dim], g))),
        );
        let ls = MatRef::from_column_major_slice(&self.hot_s, q, q);
        let u = MatMut::from_column_major_slice_mut(&mut self.u, q, 1);
        solve_lower_triangular_in_place(ls, u, Par::Seq);
        solve_upper_triangular_in_place(
            ls.transpose(),
            MatMut::from_column_major_slice_mut(&mut self.u, q, 1),
            Par::Seq,
        );
        if self.u.iter().any(|&u| u.is_nan() || u < 0.0) {
            return None;
        }
        // y = −L⁻ᵀ(g + W u).
        self.y.clear();
        self.y.extend_from_slice(g);
        matmul(
            MatMut::from_column_major_slice_mut(&mut self.y, dim, 1),
            Accum::Add,
            MatRef::from_column_major_slice(w, dim, q),
            MatRef::from_column_major_slice(&self.u, q, 1),
            1.0,
            Par::Seq,
        );
        self.y.iter_mut().for_each(|v| *v = -*v);
        solve_upper_triangular_in_place(
            l.transpose(),
            MatMut::from_column_major_slice_mut(&mut self.y, dim, 1),
            Par::Seq,
        );
        // One step of iterative refinement on the KKT system [H C_Aᵀ; C_A 0]: WᵀW squares
        // the conditioning of W, and the levels' H = MᵀM + εI is ill-conditioned in the flat
        // directions. With r₁ = Hy + c + C_Aᵀu, r₂ = C_A y − d_A: p = L⁻¹r₁,
        // (WᵀW) δu = r₂ − Wᵀp, δy = −L⁻ᵀ(p + W δu).
        let p_buf = &mut self.dvec;
        p_buf.clear();
        p_buf.extend_from_slice(&c[..dim]);
        matmul(
            MatMut::from_column_major_slice_mut(p_buf, dim, 1),
            Accum::Add,
            MatRef::from_column_major_slice(&h[..dim * dim], dim, dim),
            MatRef::from_column_major_slice(&self.y, dim, 1),
            1.0,
            Par::Seq,
        );
        for (k, &i) in hot.iter().enumerate() {
            let uk = self.u[k];
            for (o, &v) in p_buf.iter_mut().zip(&rows[i * dim..(i + 1) * dim]) {
                *o += uk * v;
            }
        }
        solve_lower_triangular_in_place(
            l,
            MatMut::from_column_major_slice_mut(p_buf, dim, 1),
            Par::Seq,
        );
        let du = &mut self.r;
        du.clear();
        du.extend(hot.iter().enumerate().map(|(k, &i)| {
            dot(&rows[i * dim..(i + 1) * dim], &self.y)
                - d[i]
                - dot(&w[k * dim..(k + 1) * dim], p_buf)
        }));
        solve_lower_triangular_in_place(
            ls,
            MatMut::from_column_major_slice_mut(du, q, 1),
            Par::Seq,
        );
        solve_upper_triangular_in_place(
            ls.transpose(),
            MatMut::from_column_major_slice_mut(du, q, 1),
            Par::Seq,
        );
        matmul(
            MatMut::from_column_major_slice_mut(p_buf, dim, 1),
            Accum::Add,
            MatRef::from_column_major_slice(w, dim, q),
            MatRef::from_column_major_slice(du, q, 1),
            1.0,
            Par::Seq,
        );
        solve_upper_triangular_in_place(
            l.transpose(),
            MatMut::from_column_major_slice_mut(p_buf, dim, 1),
            Par::Seq,
        );
        for (y, p) in self.y.iter_mut().zip(p_buf.iter()) {
            *y -= p;
        }
        for (u, du) in self.u.iter_mut().zip(du.iter()) {
            *u += du;
        }
        if self.u.iter().any(|&u| u.is_nan() || u < 0.0) {
            return None;
        }
        self.active.clear();
        self.active.extend_from_slice(hot);
        let metrics = self.metrics(qp);
        let ymax = self.y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let cmax = c[..dim].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let scale = 1.0 + cmax + hmax * ymax;
        let (primal, dual) = (metrics.primal_residual, metrics.dual_residual);
        if primal.is_nan() || dual.is_nan() || primal > tol || dual > tol * scale {
            return None;
        }
        Some(GiResult {
            status: Status::Solved,
            iterations: 0,
            metrics,
            message: None,
            regularized: 0.0,
        })
    }

    /// d_i − C_i y (negative: violated).
    fn slack(&self, i: usize, rows: &[f64], d: &[f64], dim: usize) -> f64 {
        d[i] - dot(&rows[i * dim..(i + 1) * dim], &self.y)
    }

    /// y = −J Jᵀ c (the unconstrained minimiser; J = L⁻ᵀ with an empty working set).
    fn unconstrained(&mut self, dim: usize, c: &[f64]) {
        let nf = self.factor.nf();
        debug_assert_eq!(nf, dim);
        if nf == 0 {
            return;
        }
        self.factor.jt_times_dense(c, 1.0, &mut self.dvec);
        matmul(
            MatMut::from_column_major_slice_mut(&mut self.y[..nf], nf, 1),
            Accum::Replace,
            self.factor.j_mat(),
            MatRef::from_column_major_slice(&self.dvec[..nf], nf, 1),
            -1.0,
            Par::Seq,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;

    /// Random dense QPs min ½yᵀHy + cᵀy s.t. Cy ≤ d, each solved cold by the dual method, then
    /// hot from a random subset of rows (often not the optimal set: the hot-set solve refuses,
    /// sometimes only after its refinement step, and the dual method goes on from the rows it
    /// can use, adding more than the hot set held) and hot from the cold solve's own active set
    /// (the hot-set solve answers): always the cold point.
    #[test]
    fn hot_starts_from_any_set_give_the_cold_point() {
        let mut rng = Rng::new(7);
        let mut gi = DenseGi::new();
        let (mut answered, mut refused) = (0, 0);
        for trial in 0..400 {
            let dim = 2 + rng.below(7);
            let m = 1 + rng.below(3 * dim);
            // H = BᵀB + 0.1 I, some rows of B near-dependent so that H is ill-conditioned.
            let b: Vec<f64> = (0..dim * dim).map(|_| rng.normal()).collect();
            let mut h = vec![0.0; dim * dim];
            for i in 0..dim {
                for j in 0..dim {
                    let v: f64 = (0..dim).map(|k| b[i * dim + k] * b[j * dim + k]).sum();
                    h[j * dim + i] = v + if i == j { 0.1 } else { 0.0 };
                }
            }
            let c: Vec<f64> = (0..dim).map(|_| 3.0 * rng.normal()).collect();
            let rows: Vec<f64> = (0..m * dim).map(|_| rng.normal()).collect();
            // Feasible: y0 = 0 holds every row with a random margin (0 for some: degenerate).
            let d: Vec<f64> = (0..m)
                .map(|_| {
                    if rng.below(4) == 0 {
                        0.0
                    } else {
                        rng.uniform()
                    }
                })
                .collect();
            let solve = |gi: &mut DenseGi, hot: &[usize], on: bool| {
                gi.hot_set_enabled = on;
                let qp = LevelQp {
                    dim,
                    h: &h,
                    c: &c,
                    m,
                    rows: &rows,
                    d: &d,
                };
                let res = gi.solve(qp, hot, 1e-9, true, true);
                (res.status, gi.y.clone(), gi.active.clone())
            };
            let (status, y_cold, active) = solve(&mut gi, &[], false);
            assert_eq!(status, Status::Solved, "trial {trial}");
            let size = y_cold.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            let random_set: Vec<usize> = (0..m).filter(|_| rng.below(2) == 0).collect();
            for (label, hot) in [("random set", random_set), ("own set", active)] {
                let before = gi.hot_set_solves;
                let (status, y, _) = solve(&mut gi, &hot, true);
                if gi.hot_set_solves > before {
                    answered += 1;
                } else {
                    refused += 1;
                }
                assert_eq!(status, Status::Solved, "trial {trial}, {label}");
                let moved = y
                    .iter()
                    .zip(&y_cold)
                    .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
                assert!(
                    moved <= 1e-7 * size,
                    "trial {trial}, {label} {hot:?}: y moved by {moved:e} (|y| {size:e})"
                );
            }
        }
        assert!(
            answered > 100 && refused > 100,
            "answered {answered}, refused {refused}"
        );
    }
}
