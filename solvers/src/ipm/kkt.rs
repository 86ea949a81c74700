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
//! Iterative refinement against the same matrix without δ removes the bias of the
//! regularisation from the Newton direction.

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};
use crate::CscMatrix;

use super::data::IpmData;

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
    ldl: Ldl,
    reg: PivotRegularization,
    // Refinement buffers.
    sol: Vec<f64>,
    res: Vec<f64>,
    best: Vec<f64>,
    /// Right-hand side and solution of the reduced system.
    red: Vec<f64>,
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
            ldl,
            reg,
            sol: vec![0.0; dim],
            res: vec![0.0; dim],
            best: vec![0.0; dim],
            red: vec![0.0; rdim],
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
    /// `max_refine` steps of iterative refinement, stopping once the residual is below
    /// max(`tol` (1 + ‖rhs‖), `abs_tol`); returns the final residual norm (NaN when no
    /// refinement was asked for: the residual is then not computed at all).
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
        let rhs_norm = rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let target = (tol * (1.0 + rhs_norm)).max(abs_tol);
        self.sol.copy_from_slice(rhs);
        let mut sol = std::mem::take(&mut self.sol);
        self.solve_regularised(&mut sol);
        self.sol = sol;
        // Whatever happens below, the answer is this solve or a refinement of it (never a
        // stale buffer): a non-finite solve is handed back as it is, for the caller to see.
        self.best.copy_from_slice(&self.sol);
        let mut best_norm = f64::INFINITY;
        for step in 0..=max_refine {
            let mut res = std::mem::take(&mut self.res);
            self.mul_unregularised(data, &self.sol, &mut res);
            let mut norm: f64 = 0.0;
            for (r, b) in res.iter_mut().zip(rhs.iter()) {
                *r = b - *r;
                norm = norm.max(r.abs());
            }
            if !norm.is_finite() {
                self.res = res;
                break;
            }
            if norm < best_norm {
                best_norm = norm;
                self.best.copy_from_slice(&self.sol);
            } else {
                // Refinement stopped helping.
                self.res = res;
                break;
            }
            if norm <= target || step == max_refine {
                self.res = res;
                break;
            }
            self.solve_regularised(&mut res);
            for (s, c) in self.sol.iter_mut().zip(&res) {
                *s += c;
            }
            self.res = res;
        }
        rhs.copy_from_slice(&self.best);
        best_norm
    }
}
