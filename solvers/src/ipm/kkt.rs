//! The reduced Newton system of the interior point (thesis (3.5), (3.8), (3.9)) and its solve.
//!
//! Eliminating Δs, and the Δz of the bound rows, from (3.5) leaves the quasi-definite system
//!
//! ```text
//! [ P + B + δI    Aᵀ      Gᵀ       ] [Δx]   [r_x]
//! [ A            −δI      0        ] [Δy] = [r_y]
//! [ G             0    −(W + δI)   ] [Δz]   [r_z]
//! ```
//!
//! with W = S Z⁻¹ on the rows of G and B the diagonal Σ 1/w of the bound rows. δ makes it
//! quasi-definite, so it factors as LDLᵀ with fixed pivot signs (+ on x, − on y and z).
//! Refinement against the same matrix without δ removes the bias of the regularisation from
//! the Newton direction: by default GMRES preconditioned by the regularised factors
//! ([`IpmRefinement::Gmres`]), which also converges along the nearly dependent rows where plain
//! iterative refinement cannot (there the regularised matrix's eigenvalue is δ, the true one far
//! below it).

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};
use crate::CscMatrix;

use super::data::IpmData;
use super::IpmRefinement;

/// The plain refinement steps of [`IpmRefinement::Gmres`] go on while each leaves at most this
/// fraction of the residual; a slower step hands over to GMRES. Measured on the problems that
/// a handover at 0.5 lost at mid or high (QFORPLAN, QSCFXM1, QPCBOEI1 and QSCFXM3; plain
/// steps solve all four): with 0.9 QFORPLAN (49 iterations, 141 with plain steps alone) and
/// QSCFXM1 solve again.
const PLAIN_CONTRACTION: f64 = 0.9;

pub(crate) struct Kkt {
    pub dim: usize,
    n: usize,
    me: usize,
    mg: usize,
    /// The reduced KKT pattern (kept variables and every row) with the static values and
    /// the current diagonal.
    pattern: KktPattern,
    /// Eliminated variables (see [`Eliminated`]), the kept ones, and each variable's position
    /// among the kept ones.
    elim: Vec<Eliminated>,
    keep: Vec<usize>,
    /// Where the reduced P, A and G take their values from (indices into the data's).
    p_src: Vec<usize>,
    a_src: Vec<usize>,
    g_src: Vec<usize>,
    p_red: CscMatrix,
    a_red: CscMatrix,
    g_red: CscMatrix,
    /// The diagonal of the full scaled P.
    p_full_diag: Vec<f64>,
    /// Current bound diagonal B and row weights W of G.
    pub bdiag: Vec<f64>,
    pub wg: Vec<f64>,
    pub delta: f64,
    /// How [`Kkt::solve`] refines (the attempt sets it: see [`IpmRefinement::GmresOnStall`]).
    pub refinement: IpmRefinement,
    /// GMRES steps taken since the attempt began (the attempt resets it): whether its
    /// directions needed GMRES beyond the plain steps.
    pub krylov_steps: usize,
    ldl: Ldl,
    reg: PivotRegularization,
    // Refinement buffers.
    sol: Vec<f64>,
    res: Vec<f64>,
    best: Vec<f64>,
    /// Right-hand side and solution of the reduced system.
    red: Vec<f64>,
    /// GMRES's basis (`krylov + 1` vectors of `dim`), its preconditioned directions
    /// (`krylov` vectors), the rotated Hessenberg matrix (column-major, `krylov + 1` rows),
    /// the rotations and the rotated residual; sized at setup for `krylov` steps.
    krylov: usize,
    basis: Vec<f64>,
    directions: Vec<f64>,
    hessenberg: Vec<f64>,
    rot_c: Vec<f64>,
    rot_s: Vec<f64>,
    g: Vec<f64>,
    tmp: Vec<f64>,
}

/// A variable eliminated before factorising: its column of P is its diagonal d (positive:
/// P's entry, or a bound's weight, plus δ), and it appears in at most one row, with
/// coefficient c. Its Newton equation d Δxⱼ + c Δλᵣ = rⱼ gives Δxⱼ = (rⱼ − c Δλᵣ)/d, and row r
/// takes −c²/d on its diagonal and −c rⱼ/d on its right-hand side: the thesis form's 256
/// slack variables go, and its KKT system shrinks from 482 to 226 rows.
#[derive(Clone, Copy, Debug)]
struct Eliminated {
    var: usize,
    /// KKT dual index (A rows first, then kept rows of G) and the coefficient.
    row: Option<(usize, f64)>,
    /// Current d = P_jj + B_j + δ.
    d: f64,
}

const NONE: usize = usize::MAX;

/// The columns `keep` of `m` (rows renumbered by `row_pos` when given), and for each stored
/// entry of the result the index of its value in `m`.
fn select(m: &CscMatrix, keep: &[usize], row_pos: Option<&[usize]>) -> (CscMatrix, Vec<usize>) {
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    let mut src = Vec::new();
    for &j in keep {
        for k in m.col_ptr()[j]..m.col_ptr()[j + 1] {
            let i = m.row_idx()[k];
            let i = match row_pos {
                Some(pos) if pos[i] == NONE => continue,
                Some(pos) => pos[i],
                None => i,
            };
            row_idx.push(i);
            values.push(m.values()[k]);
            src.push(k);
        }
        col_ptr.push(row_idx.len());
    }
    let nrows = row_pos.map_or(m.nrows(), |_| keep.len());
    let out = CscMatrix::new(nrows, keep.len(), col_ptr, row_idx, values)
        .expect("a column selection keeps the CSC invariants");
    (out, src)
}

fn refill(dst: &mut CscMatrix, src_idx: &[usize], src: &CscMatrix) {
    for (v, &k) in dst.values_mut().iter_mut().zip(src_idx) {
        *v = src.values()[k];
    }
}

impl Kkt {
    pub fn new(
        data: &IpmData,
        backend: LdlBackend,
        delta: f64,
        reg: PivotRegularization,
        eliminate: bool,
        krylov: usize,
    ) -> Result<Self, String> {
        let (n, me, mg) = (data.n, data.me, data.mg);
        let (p, a, g) = (data.p(), data.a(), data.g());
        // Which variables go: P's column only its diagonal, at most one row, and a positive
        // diagonal whatever the iterate (P's entry, or a bound's weight).
        let mut bounded = vec![false; n];
        for &i in data.lower().iter().chain(data.upper()) {
            bounded[i] = true;
        }
        let mut elim = Vec::new();
        let mut keep = Vec::new();
        for j in 0..n {
            let p_col = p.col_ptr()[j]..p.col_ptr()[j + 1];
            let diagonal_only = p_col.clone().all(|k| p.row_idx()[k] == j);
            let pjj: f64 = p_col
                .filter(|&k| p.row_idx()[k] == j)
                .map(|k| p.values()[k])
                .sum();
            let entries =
                (a.col_ptr()[j + 1] - a.col_ptr()[j]) + (g.col_ptr()[j + 1] - g.col_ptr()[j]);
            if eliminate && diagonal_only && entries <= 1 && (pjj > 0.0 || bounded[j]) {
                let row = if a.col_ptr()[j + 1] > a.col_ptr()[j] {
                    let k = a.col_ptr()[j];
                    Some((a.row_idx()[k], a.values()[k]))
                } else if g.col_ptr()[j + 1] > g.col_ptr()[j] {
                    let k = g.col_ptr()[j];
                    Some((me + g.row_idx()[k], g.values()[k]))
                } else {
                    None
                };
                elim.push(Eliminated {
                    var: j,
                    row,
                    d: 1.0,
                });
            } else {
                keep.push(j);
            }
        }
        let mut pos = vec![NONE; n];
        for (k, &j) in keep.iter().enumerate() {
            pos[j] = k;
        }
        let (p_red, p_src) = select(p, &keep, Some(&pos));
        let (a_red, a_src) = select(a, &keep, None);
        let (g_red, g_src) = select(g, &keep, None);
        let nk = keep.len();
        let pattern = KktPattern::new(&p_red, &[&a_red, &g_red]);
        let rdim = nk + me + mg;
        let signs: Vec<i8> = (0..rdim).map(|d| if d < nk { 1 } else { -1 }).collect();
        let ldl = Ldl::new(pattern.upper(), &signs, backend)?;
        let dim = n + me + mg;
        let mut kkt = Self {
            dim,
            n,
            me,
            mg,
            pattern,
            elim,
            keep,
            p_src,
            a_src,
            g_src,
            p_red,
            a_red,
            g_red,
            p_full_diag: vec![0.0; n],
            bdiag: vec![0.0; n],
            wg: vec![1.0; mg],
            delta,
            refinement: IpmRefinement::Richardson,
            krylov_steps: 0,
            ldl,
            reg,
            sol: vec![0.0; dim],
            res: vec![0.0; dim],
            best: vec![0.0; dim],
            red: vec![0.0; rdim],
            krylov,
            basis: vec![0.0; (krylov + 1) * dim],
            directions: vec![0.0; krylov * dim],
            hessenberg: vec![0.0; (krylov + 1) * krylov],
            rot_c: vec![0.0; krylov],
            rot_s: vec![0.0; krylov],
            g: vec![0.0; krylov + 1],
            tmp: vec![0.0; dim],
        };
        kkt.reload(data);
        Ok(kkt)
    }

    /// Number of variables eliminated before factorising.
    pub fn eliminated(&self) -> usize {
        self.elim.len()
    }

    /// Scatters the static values after a numeric update of `data` (same structure).
    pub fn reload(&mut self, data: &IpmData) {
        let (p, a, g) = (data.p(), data.a(), data.g());
        refill(&mut self.p_red, &self.p_src, p);
        refill(&mut self.a_red, &self.a_src, a);
        refill(&mut self.g_red, &self.g_src, g);
        self.pattern.fill_p(&self.p_red);
        self.pattern.fill_block(0, &self.a_red);
        self.pattern.fill_block(1, &self.g_red);
        self.p_full_diag.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.n {
            for k in p.col_ptr()[j]..p.col_ptr()[j + 1] {
                if p.row_idx()[k] == j {
                    self.p_full_diag[j] += p.values()[k];
                }
            }
        }
        let me = self.me;
        for e in &mut self.elim {
            let j = e.var;
            e.row = if a.col_ptr()[j + 1] > a.col_ptr()[j] {
                let k = a.col_ptr()[j];
                Some((a.row_idx()[k], a.values()[k]))
            } else if g.col_ptr()[j + 1] > g.col_ptr()[j] {
                let k = g.col_ptr()[j];
                Some((me + g.row_idx()[k], g.values()[k]))
            } else {
                None
            };
        }
    }

    /// Whether the dense backend is in use.
    pub fn is_dense(&self) -> bool {
        self.ldl.is_dense()
    }

    /// Writes the diagonals from `bdiag`, `wg` and `delta` (the eliminated variables' terms
    /// included) and factors.
    pub fn factorize(&mut self) -> bool {
        let nk = self.keep.len();
        for (k, &j) in self.keep.iter().enumerate() {
            let v = self.pattern.p_diag()[k] + self.bdiag[j] + self.delta;
            self.pattern.set_diag(k, v);
        }
        for r in 0..self.me {
            self.pattern.set_diag(nk + r, -self.delta);
        }
        for k in 0..self.mg {
            self.pattern
                .set_diag(nk + self.me + k, -(self.wg[k] + self.delta));
        }
        for e in &mut self.elim {
            e.d = self.p_full_diag[e.var] + self.bdiag[e.var] + self.delta;
        }
        // Row diagonals less c²/d (written after the plain values above).
        for i in 0..self.elim.len() {
            let e = self.elim[i];
            if let Some((r, c)) = e.row {
                let cur = self.pattern.diag_value(nk + r);
                self.pattern.set_diag(nk + r, cur - c * c / e.d);
            }
        }
        self.ldl.factorize(self.pattern.values(), self.reg).is_ok()
    }

    /// Solves the regularised system in place through the reduced one: the eliminated
    /// variables' equations folded into their rows, the reduced system solved by the LDLᵀ
    /// factors, the eliminated Δx recovered.
    fn solve_regularised(&mut self, v: &mut [f64]) {
        let n = self.n;
        let nk = self.keep.len();
        let m = self.me + self.mg;
        for (k, &j) in self.keep.iter().enumerate() {
            self.red[k] = v[j];
        }
        self.red[nk..nk + m].copy_from_slice(&v[n..n + m]);
        for e in &self.elim {
            if let Some((r, c)) = e.row {
                self.red[nk + r] -= c * v[e.var] / e.d;
            }
        }
        self.ldl.solve_in_place(&mut self.red);
        for e in &self.elim {
            let lam = e.row.map_or(0.0, |(r, c)| c * self.red[nk + r]);
            v[e.var] = (v[e.var] - lam) / e.d;
        }
        for (k, &j) in self.keep.iter().enumerate() {
            v[j] = self.red[k];
        }
        v[n..n + m].copy_from_slice(&self.red[nk..nk + m]);
    }

    /// `out ← K₀ v`, K₀ being the matrix without δ.
    fn mul_unregularised(&self, data: &IpmData, v: &[f64], out: &mut [f64]) {
        let (n, me) = (self.n, self.me);
        let (vx, rest) = v.split_at(n);
        let (vy, vz) = rest.split_at(me);
        out.iter_mut().for_each(|o| *o = 0.0);
        let (ox, rest) = out.split_at_mut(n);
        let (oy, oz) = rest.split_at_mut(me);
        data.p().mul_add(1.0, vx, ox);
        for j in 0..n {
            ox[j] += self.bdiag[j] * vx[j];
        }
        data.a().tmul_add(1.0, vy, ox);
        data.g().tmul_add(1.0, vz, ox);
        data.a().mul_add(1.0, vx, oy);
        data.g().mul_add(1.0, vx, oz);
        for k in 0..self.mg {
            oz[k] -= self.wg[k] * vz[k];
        }
    }

    /// Solves K₀ Δ = rhs (in place) with the regularised factorisation and at most
    /// `max_refine` refinement steps of [`Kkt::refinement`] (each one regularised solve and one product
    /// with K₀), stopping once the residual is below max(`tol` (1 + ‖rhs‖), `abs_tol`);
    /// returns the final residual norm (NaN when no refinement was asked for: the residual is
    /// then not computed at all). GMRES takes at most the steps it was sized for at setup.
    pub fn solve(
        &mut self,
        data: &IpmData,
        rhs: &mut [f64],
        max_refine: u32,
        tol: f64,
        abs_tol: f64,
    ) -> f64 {
        if max_refine == 0 {
            self.solve_regularised(rhs);
            return f64::NAN;
        }
        let gmres = match self.refinement {
            IpmRefinement::Richardson => false,
            IpmRefinement::Gmres | IpmRefinement::GmresOnStall => true,
        };
        self.solve_refined(data, rhs, (max_refine, tol, abs_tol), gmres)
    }

    /// `res ← rhs − K₀ sol`; returns ‖res‖∞.
    fn residual(&self, data: &IpmData, rhs: &[f64], sol: &[f64], res: &mut [f64]) -> f64 {
        self.mul_unregularised(data, sol, res);
        let mut norm: f64 = 0.0;
        for (r, b) in res.iter_mut().zip(rhs) {
            *r = b - *r;
            norm = norm.max(r.abs());
        }
        norm
    }

    /// Takes the candidate in `self.best` for `sol` when its true residual is below `norm`
    /// (`res` and `norm` then become its residual and its norm); returns whether it shrank the
    /// residual to `ratio` × `norm` or less, i.e. whether to go on.
    fn take_if_better(
        &mut self,
        data: &IpmData,
        rhs: &[f64],
        sol: &mut [f64],
        res: &mut Vec<f64>,
        norm: &mut f64,
        ratio: f64,
    ) -> bool {
        let mut trial = std::mem::take(&mut self.tmp);
        let corrected = self.residual(data, rhs, &self.best, &mut trial);
        let better = corrected.is_finite() && corrected < *norm;
        if better {
            sol.copy_from_slice(&self.best);
            std::mem::swap(res, &mut trial);
        }
        self.tmp = trial;
        let going_on = better && corrected <= ratio * *norm;
        if better {
            *norm = corrected;
        }
        going_on
    }

    /// Plain refinement steps from the regularised solve x₀ = M⁻¹ rhs while each shrinks the
    /// residual — by [`PLAIN_CONTRACTION`] or more when `gmres` follows, at all for
    /// [`IpmRefinement::Richardson`] (`gmres` false: the answer is then the best of those
    /// steps) — then, with `gmres`, right-preconditioned GMRES with the steps left: corrections Σ yⱼ M⁻¹vⱼ
    /// over the Arnoldi basis vⱼ of K₀M⁻¹ from the true residual r = rhs − K₀x (modified
    /// Gram–Schmidt with a second pass, Givens rotations on the Hessenberg matrix), stopped by
    /// the rotated residual's 2-norm. Where the directions are large (a solution with big
    /// multipliers along nearly dependent rows) the true residual lags that estimate: GMRES
    /// then restarts from the corrected point with the steps left, while a cycle at least
    /// halves the true residual. The answer is the point with the smallest true residual met.
    fn solve_refined(
        &mut self,
        data: &IpmData,
        rhs: &mut [f64],
        (max_refine, tol, abs_tol): (u32, f64, f64),
        gmres: bool,
    ) -> f64 {
        let dim = self.dim;
        let rhs_norm = rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let target = (tol * (1.0 + rhs_norm)).max(abs_tol);
        let mut sol = std::mem::take(&mut self.sol);
        sol.copy_from_slice(rhs);
        self.solve_regularised(&mut sol);
        let mut res = std::mem::take(&mut self.res);
        let mut norm = self.residual(data, rhs, &sol, &mut res);
        let mut left = max_refine as usize;
        // Plain steps while they converge: GMRES minimises the residual's unweighted 2-norm,
        // which on the endgame's badly scaled blocks (w = s/z from 1e-20 to 1e20) neglects the
        // small rows that the plain step, led by the factors, gets right (QSCFXM1 at high: the
        // dual residual stayed at 2e-9 with GMRES from the first step, 1e-10 with plain steps).
        while norm.is_finite() && norm > target && left > 0 {
            left -= 1;
            let mut correction = std::mem::take(&mut self.tmp);
            correction.copy_from_slice(&res);
            self.solve_regularised(&mut correction);
            for ((b, &s), &c) in self.best.iter_mut().zip(&sol).zip(&correction) {
                *b = s + c;
            }
            self.tmp = correction;
            let ratio = if gmres { PLAIN_CONTRACTION } else { 1.0 };
            if !self.take_if_better(data, rhs, &mut sol, &mut res, &mut norm, ratio) {
                break;
            }
        }
        let mut left = if gmres { left.min(self.krylov) } else { 0 };
        let mut basis = std::mem::take(&mut self.basis);
        let mut dirs = std::mem::take(&mut self.directions);
        let mut h = std::mem::take(&mut self.hessenberg);
        // A non-finite solve is handed back as it is, for the caller to see.
        while norm.is_finite() && norm > target && left > 0 {
            let steps = left;
            let ld = steps + 1;
            let beta = norm2(&res);
            for (v, &r) in basis[..dim].iter_mut().zip(res.iter()) {
                *v = r / beta;
            }
            self.g[..=steps].iter_mut().for_each(|v| *v = 0.0);
            self.g[0] = beta;
            let mut k = 0;
            for j in 0..steps {
                let (done, rest) = basis.split_at_mut((j + 1) * dim);
                let w = &mut rest[..dim];
                let zj = &mut dirs[j * dim..(j + 1) * dim];
                zj.copy_from_slice(&done[j * dim..]);
                // The regularised solve works on a buffer of the system's size.
                let mut z = std::mem::take(&mut self.best);
                z.copy_from_slice(zj);
                self.solve_regularised(&mut z);
                zj.copy_from_slice(&z);
                self.best = z;
                self.mul_unregularised(data, zj, w);
                let col = &mut h[j * ld..(j + 1) * ld];
                col.iter_mut().for_each(|v| *v = 0.0);
                for _pass in 0..2 {
                    for i in 0..=j {
                        let vi = &done[i * dim..(i + 1) * dim];
                        let c = dot(vi, w);
                        col[i] += c;
                        crate::kernels::axpy(-c, vi, w);
                    }
                }
                let hn = norm2(w);
                col[j + 1] = hn;
                if hn > 0.0 {
                    w.iter_mut().for_each(|v| *v /= hn);
                }
                for i in 0..j {
                    let (c, s) = (self.rot_c[i], self.rot_s[i]);
                    let (a, b) = (col[i], col[i + 1]);
                    col[i] = c * a + s * b;
                    col[i + 1] = -s * a + c * b;
                }
                let (a, b) = (col[j], col[j + 1]);
                let r = a.hypot(b);
                let (c, s) = if r > 0.0 { (a / r, b / r) } else { (1.0, 0.0) };
                self.rot_c[j] = c;
                self.rot_s[j] = s;
                col[j] = r;
                col[j + 1] = 0.0;
                self.g[j + 1] = -s * self.g[j];
                self.g[j] *= c;
                k = j + 1;
                let estimate = self.g[j + 1].abs();
                if !estimate.is_finite() || estimate <= target || hn == 0.0 {
                    break;
                }
            }
            left -= k;
            self.krylov_steps += k;
            // Back substitution R y = g (y in g), then the corrected point.
            for i in (0..k).rev() {
                let mut v = self.g[i];
                for l in i + 1..k {
                    v -= h[l * ld + i] * self.g[l];
                }
                let d = h[i * ld + i];
                self.g[i] = if d != 0.0 { v / d } else { 0.0 };
            }
            self.best.copy_from_slice(&sol);
            for i in 0..k {
                crate::kernels::axpy(self.g[i], &dirs[i * dim..(i + 1) * dim], &mut self.best);
            }
            if !self.take_if_better(data, rhs, &mut sol, &mut res, &mut norm, 0.5) {
                break;
            }
        }
        rhs.copy_from_slice(&sol);
        self.basis = basis;
        self.directions = dirs;
        self.hessenberg = h;
        self.sol = sol;
        self.res = res;
        norm
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    crate::kernels::dot(a, b)
}

fn norm2(v: &[f64]) -> f64 {
    dot(v, v).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ipm::IpmEquilibration;
    use crate::{CscMatrix, Qp};

    /// min ½‖x‖² s.t. two equality rows that are nearly dependent (the smallest singular value
    /// of A is about 7e-6, so its Schur complement's small eigenvalue, 5e-11, is far below δ),
    /// the Newton system solved for a right-hand side that is a primal residual along that
    /// direction: what the elastic wbc-qp's contact rows ask of the direction in ch3-0's resting
    /// states. Returns the ∞-norm of K₀Δ − rhs, computed here from the dense K₀.
    fn residual_after(method: IpmRefinement, eps: f64) -> f64 {
        let p =
            CscMatrix::from_dense(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
        let a_rows = [1.0, 1.0, 0.0, 1.0, 1.0 + eps, 0.0];
        let a = CscMatrix::from_dense(2, 3, &a_rows).unwrap();
        let qp = Qp::builder(p, vec![0.0; 3])
            .equalities(a, vec![0.0, 0.0])
            .build()
            .unwrap();
        let data = IpmData::new(&qp, 0, IpmEquilibration::CostOnly);
        let reg = PivotRegularization {
            epsilon: 1e-13,
            delta: 2e-7,
        };
        let mut kkt = Kkt::new(&data, LdlBackend::Dense, 1e-8, reg, false, 10).unwrap();
        kkt.refinement = method;
        assert!(kkt.factorize());
        // A primal residual of 1e-6 along A's weak direction (the rows' difference).
        let rhs = [0.0, 0.0, 0.0, 1e-6, -1e-6];
        let mut sol = rhs;
        kkt.solve(&data, &mut sol, 10, 1e-14, 0.0);
        let k0 = [
            [1.0, 0.0, 0.0, a_rows[0], a_rows[3]],
            [0.0, 1.0, 0.0, a_rows[1], a_rows[4]],
            [0.0, 0.0, 1.0, a_rows[2], a_rows[5]],
            [a_rows[0], a_rows[1], a_rows[2], 0.0, 0.0],
            [a_rows[3], a_rows[4], a_rows[5], 0.0, 0.0],
        ];
        (0..5)
            .map(|i| {
                let v: f64 = (0..5).map(|j| k0[i][j] * sol[j]).sum();
                (v - rhs[i]).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn gmres_converges_along_nearly_dependent_rows_where_plain_refinement_stalls() {
        let plain = residual_after(IpmRefinement::Richardson, 1e-5);
        let gmres = residual_after(IpmRefinement::Gmres, 1e-5);
        // Richardson shrinks the error by δ/(δ + 5e-11) ≈ 0.995 a step: ten steps leave most
        // of the 1e-6. GMRES goes down to the rounding of Δy ≈ 1e-6 / 5e-11 = 2e4 (ε‖Δy‖ ≈ 4e-12).
        assert!(plain > 5e-7, "plain refinement's residual {plain:e}");
        assert!(gmres < 1e-10, "GMRES's residual {gmres:e}");
        // Rows far from dependent: both converge.
        let plain = residual_after(IpmRefinement::Richardson, 1.0);
        let gmres = residual_after(IpmRefinement::Gmres, 1.0);
        assert!(plain < 1e-14 && gmres < 1e-14, "{plain:e} {gmres:e}");
    }
}
