//! The factorisation of the working set's KKT system, kept by Givens updates.
//!
//! With H = L Lᵀ (the Hessian P + εI, or its phase-1 extension) and the working rows C_W, the
//! method keeps an orthogonal-times-inverse factor J = L⁻ᵀ Q and an upper triangular R with
//!
//! ```text
//! Jᵀ C_Wᵀ = [R; 0],        J Jᵀ = H⁻¹,
//! ```
//!
//! the factorisation of Goldfarb & Idnani (1983). Splitting J = [J₁ J₂] after |W| columns, the
//! equality-constrained step of (2.5) (thesis, Fig. 2.1) from a point with gradient g and
//! working-row residual e = r_W − C_W v is
//!
//! ```text
//! p = −J₂ J₂ᵀ g + J₁ R⁻ᵀ e,        λ = −R⁻¹ (J₁ᵀ g + R⁻ᵀ e),
//! ```
//!
//! which solves [H C_Wᵀ; C_W 0] [p; λ] = [−g; e]. Adding a row c rotates the tail of Jᵀc into
//! one entry (its size measures how far c lies from the span of C_W in the H⁻¹ metric, the
//! test of linear dependence); deleting a row restores R's triangle by rotations.
//! Both cost O(N²) (N = dimension). [`KktUpdate::Recomputed`] instead rebuilds J and R from
//! J₀ = L⁻ᵀ after every change, for comparison.

use super::data::{AsData, Row};
use super::settings::KktUpdate;

/// The factors J (dim × dim) and R (|W| × |W|), with buffers sized once for n + 1.
pub(crate) struct Factor {
    cap: usize,
    /// Current dimension (n, or n + 1 in phase 1).
    pub dim: usize,
    /// Column-major dim × dim, leading dimension `cap`.
    j: Vec<f64>,
    /// Column-major, leading dimension `cap`; upper triangle of the first `nact` columns.
    r: Vec<f64>,
    /// Number of working rows.
    pub nact: usize,
    mode: KktUpdate,
    /// Scratch.
    d: Vec<f64>,
    wg: Vec<f64>,
    v: Vec<f64>,
    /// Nonzeros of the row being added.
    entries: Vec<(usize, f64)>,
    /// Phase 1: 1/√ε, the diagonal of J₀.
    t_entry: f64,
}

impl Factor {
    /// Buffers for problems of `n` variables (phase 1 uses n + 1).
    pub fn new(n: usize, mode: KktUpdate) -> Self {
        let cap = n + 1;
        Self {
            cap,
            dim: n,
            j: vec![0.0; cap * cap],
            r: vec![0.0; cap * cap],
            nact: 0,
            mode,
            d: vec![0.0; cap],
            wg: vec![0.0; cap],
            v: vec![0.0; cap],
            entries: Vec::with_capacity(cap),
            t_entry: 0.0,
        }
    }

    /// Empties the working set: J = J₀ for phase 2 (`phase_one_weight = None`), or
    /// J = I/√ε of dimension n + 1 for phase 1, whose Hessian is εI.
    pub fn reset(&mut self, data: &AsData, phase_one_weight: Option<f64>) {
        let n = data.n;
        self.dim = if phase_one_weight.is_some() { n + 1 } else { n };
        self.t_entry = phase_one_weight.map_or(0.0, |w| 1.0 / w.sqrt());
        self.load_j0(data);
        self.nact = 0;
    }

    fn load_j0(&mut self, data: &AsData) {
        let (n, cap, dim) = (data.n, self.cap, self.dim);
        for c in 0..dim {
            let col = &mut self.j[c * cap..c * cap + dim];
            if dim == n {
                col.copy_from_slice(&data.j0[c * n..(c + 1) * n]);
            } else {
                col.iter_mut().for_each(|v| *v = 0.0);
                col[c] = self.t_entry;
            }
        }
    }

    /// `d ← Jᵀ c` for the row's normal; returns ‖d‖².
    fn project(&mut self, data: &AsData, row: &Row) -> f64 {
        let (cap, dim) = (self.cap, self.dim);
        self.d[..dim].iter_mut().for_each(|v| *v = 0.0);
        // The row's entries, then one gather per column of J (contiguous in memory).
        self.entries.clear();
        let entries = &mut self.entries;
        data.for_each_entry(row, |i, c| {
            if i < dim {
                entries.push((i, c));
            }
        });
        for (k, dk) in self.d[..dim].iter_mut().enumerate() {
            let col = &self.j[k * cap..k * cap + dim];
            *dk = self.entries.iter().map(|&(i, c)| col[i] * c).sum();
        }
        self.d[..dim].iter().map(|v| v * v).sum()
    }

    /// Adds `row` at the end of the working set unless it is linearly dependent on it (then
    /// returns false and changes nothing). `rebuild` lists the rows of the new working set
    /// (used by [`KktUpdate::Recomputed`]).
    pub fn add(&mut self, data: &AsData, row: &Row, tol: f64, rebuild: &[Row]) -> bool {
        let total = self.project(data, row);
        let tail: f64 = self.d[self.nact..self.dim].iter().map(|v| v * v).sum();
        if self.nact >= self.dim
            || tail.partial_cmp(&(tol * tol * total)) != Some(std::cmp::Ordering::Greater)
            || total == 0.0
        {
            return false;
        }
        if self.mode == KktUpdate::Recomputed {
            self.rebuild(data, rebuild);
            return true;
        }
        self.append_projected();
        true
    }

    /// Appends the row whose projection is in `d` (independent).
    fn append_projected(&mut self) {
        let (cap, dim, nact) = (self.cap, self.dim, self.nact);
        // Rotate d[nact..dim] into d[nact], from the bottom, applying each rotation to J.
        for k in (nact + 1..dim).rev() {
            let (a, b) = (self.d[k - 1], self.d[k]);
            if b == 0.0 {
                continue;
            }
            let rr = a.hypot(b);
            let (c, s) = (a / rr, b / rr);
            self.d[k - 1] = rr;
            self.d[k] = 0.0;
            let (left, right) = self.j.split_at_mut(k * cap);
            let ja = &mut left[(k - 1) * cap..(k - 1) * cap + dim];
            let jb = &mut right[..dim];
            for (x, y) in ja.iter_mut().zip(jb.iter_mut()) {
                let (u, w) = (*x, *y);
                *x = c * u + s * w;
                *y = -s * u + c * w;
            }
        }
        let col = &mut self.r[nact * cap..nact * cap + nact + 1];
        col.copy_from_slice(&self.d[..=nact]);
        self.nact += 1;
    }

    /// Removes the working row at position `pos`. `rebuild` lists the remaining rows.
    pub fn remove(&mut self, data: &AsData, pos: usize, rebuild: &[Row]) {
        if self.mode == KktUpdate::Recomputed {
            self.rebuild(data, rebuild);
            return;
        }
        let (cap, dim) = (self.cap, self.dim);
        let nact = self.nact;
        // Shift the columns of R after `pos` one to the left.
        for c in pos..nact - 1 {
            let (dst, src) = self.r.split_at_mut((c + 1) * cap);
            dst[c * cap..c * cap + c + 2].copy_from_slice(&src[..c + 2]);
        }
        // R is now upper Hessenberg from column pos: rotate rows (k, k+1) to restore it.
        for k in pos..nact - 1 {
            let (a, b) = (self.r[k * cap + k], self.r[k * cap + k + 1]);
            if b != 0.0 {
                let rr = a.hypot(b);
                let (c, s) = (a / rr, b / rr);
                for col in k..nact - 1 {
                    let (u, w) = (self.r[col * cap + k], self.r[col * cap + k + 1]);
                    self.r[col * cap + k] = c * u + s * w;
                    self.r[col * cap + k + 1] = -s * u + c * w;
                }
                let (left, right) = self.j.split_at_mut((k + 1) * cap);
                let ja = &mut left[k * cap..k * cap + dim];
                let jb = &mut right[..dim];
                for (x, y) in ja.iter_mut().zip(jb.iter_mut()) {
                    let (u, w) = (*x, *y);
                    *x = c * u + s * w;
                    *y = -s * u + c * w;
                }
            }
            self.r[k * cap + k + 1] = 0.0;
        }
        self.nact -= 1;
    }

    /// Rebuilds J and R from J₀ for the working rows `rows` (all independent).
    fn rebuild(&mut self, data: &AsData, rows: &[Row]) {
        self.load_j0(data);
        self.nact = 0;
        for row in rows {
            self.project(data, row);
            self.append_projected();
        }
    }

    /// The step p and the multipliers λ of the working rows from a point with gradient `g`
    /// and working-row residuals `e` (in working-set order).
    pub fn solve(&mut self, g: &[f64], e: &[f64], p: &mut [f64], lambda: &mut [f64]) {
        let (cap, dim, nact) = (self.cap, self.dim, self.nact);
        // wg = Jᵀ g.
        for k in 0..dim {
            let col = &self.j[k * cap..k * cap + dim];
            self.wg[k] = col.iter().zip(g).map(|(a, b)| a * b).sum();
        }
        // v = R⁻ᵀ e (forward substitution with Rᵀ).
        for i in 0..nact {
            let mut s = e[i];
            for k in 0..i {
                s -= self.r[i * cap + k] * self.v[k];
            }
            self.v[i] = s / self.r[i * cap + i];
        }
        // p = −J₂ wg₂ + J₁ v.
        p[..dim].iter_mut().for_each(|x| *x = 0.0);
        for k in 0..dim {
            let coef = if k < nact { self.v[k] } else { -self.wg[k] };
            if coef != 0.0 {
                let col = &self.j[k * cap..k * cap + dim];
                for (x, c) in p.iter_mut().zip(col) {
                    *x += coef * c;
                }
            }
        }
        // λ = −R⁻¹ (wg₁ + v) (back substitution).
        for i in (0..nact).rev() {
            let mut s = -(self.wg[i] + self.v[i]);
            for k in i + 1..nact {
                s -= self.r[k * cap + i] * lambda[k];
            }
            lambda[i] = s / self.r[i * cap + i];
        }
    }

    /// Least-squares multipliers of a dual residual: δλ = −R⁻¹ J₁ᵀ rd, the correction that
    /// removes the part of `rd` in the span of the working rows (iterative refinement).
    pub fn multiplier_correction(&mut self, rd: &[f64], dlambda: &mut [f64]) {
        let (cap, dim, nact) = (self.cap, self.dim, self.nact);
        for k in 0..nact {
            let col = &self.j[k * cap..k * cap + dim];
            self.wg[k] = col.iter().zip(rd).map(|(a, b)| a * b).sum();
        }
        for i in (0..nact).rev() {
            let mut s = -self.wg[i];
            for k in i + 1..nact {
                s -= self.r[k * cap + i] * dlambda[k];
            }
            dlambda[i] = s / self.r[i * cap + i];
        }
    }
}
