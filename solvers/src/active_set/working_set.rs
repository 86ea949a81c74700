//! The primal active-set iteration (thesis Fig. 2.1 with a step length; Nocedal & Wright,
//! Algorithm 16.3) on a strictly convex problem: the working set W, the equality-constrained
//! step, the ratio test, and the choice of the constraint to add or drop.
//!
//! From a feasible point on W the step p of [`Factor::solve`] is taken as far as the first
//! blocking constraint, which joins W (it is independent of W: its normal is not orthogonal
//! to p, which is orthogonal to every row of W); a full step reaches the minimiser on W, where
//! a working inequality with a negative multiplier leaves W, or the point is optimal.
//! Zero-length steps happen on degenerate vertices (several constraints active, gradients
//! dependent); while they last the choices follow Bland's least-index rule, which cannot
//! cycle.

use std::time::Instant;

use super::data::{AsData, Kind, Row};
use super::kkt::Factor;
use super::settings::{ActiveSetSettings, AntiCycling};

/// Relative step length below which a step counts as stalled (Bland's rule takes over).
const STALL: f64 = 1e-14;

/// Which problem the iteration runs on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Phase {
    /// min ½xᵀPx + qᵀx + ε/2‖x − x_c‖².
    Two,
    /// min t + ε/2 ‖v − v_c‖², v = (x, t).
    One {
        /// ε of phase 1.
        weight: f64,
    },
}

/// How an inner solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Inner {
    /// The minimiser of the proximal problem: no blocking constraint, no negative multiplier.
    Optimal,
    /// Phase 1 only: t reached zero, the point is feasible.
    Feasible,
    /// The iteration limit.
    MaxIterations,
    /// The time limit.
    TimeLimit,
    /// Non-finite step.
    Failed,
}

/// Iteration and time budget shared by the phases.
pub(crate) struct Budget {
    pub iterations: u32,
    pub max_iterations: u32,
    pub deadline: Option<Instant>,
    /// Working-set changes made while the factorisation was updated (for the record).
    pub changes: u32,
}

impl Budget {
    fn exhausted(&self) -> Option<Inner> {
        if self.iterations >= self.max_iterations {
            Some(Inner::MaxIterations)
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            Some(Inner::TimeLimit)
        } else {
            None
        }
    }
}

/// The iterate, the working set and every buffer of the iteration (sized once).
pub(crate) struct Work {
    /// Iterate v (x, or (x, t) in phase 1).
    pub v: Vec<f64>,
    /// Proximal centre.
    pub center: Vec<f64>,
    pub g: Vec<f64>,
    pub p: Vec<f64>,
    /// Multipliers of the working rows, in working-set order.
    pub lambda: Vec<f64>,
    e: Vec<f64>,
    pub ax: Vec<f64>,
    pub gx: Vec<f64>,
    pub ap: Vec<f64>,
    pub gp: Vec<f64>,
    /// Refinement buffers: H p, correction of p, of λ, and the residual of the rows.
    hp: Vec<f64>,
    dp: Vec<f64>,
    dl: Vec<f64>,
    e2: Vec<f64>,
    /// Working rows (indices into the phase's row list), in factorisation order.
    pub w: Vec<usize>,
    /// Copies of the working rows (for a rebuild of the factorisation).
    pub w_rows: Vec<Row>,
    /// Per row of the phase's list: in the working set.
    pub in_w: Vec<bool>,
    /// Rows found dependent at the current point (kept out of the ratio test until W changes).
    skipped: Vec<usize>,
    skip: Vec<bool>,
    /// Bland's rule in force (the last step had zero length).
    bland: bool,
}

impl Work {
    /// Buffers for `n` variables, `me` rows of A, `mg` kept rows of G and `rows` rows in the
    /// longest row list (phase 1's).
    pub fn new(n: usize, me: usize, mg: usize, rows: usize) -> Self {
        let cap = n + 1;
        Self {
            v: vec![0.0; cap],
            center: vec![0.0; cap],
            g: vec![0.0; cap],
            p: vec![0.0; cap],
            lambda: vec![0.0; cap],
            e: vec![0.0; cap],
            ax: vec![0.0; me],
            gx: vec![0.0; mg],
            ap: vec![0.0; me],
            gp: vec![0.0; mg],
            hp: vec![0.0; cap],
            dp: vec![0.0; cap],
            dl: vec![0.0; cap],
            e2: vec![0.0; cap],
            w: Vec::with_capacity(cap),
            w_rows: Vec::with_capacity(cap),
            in_w: Vec::with_capacity(rows),
            skipped: Vec::with_capacity(rows),
            skip: Vec::with_capacity(rows),
            bland: false,
        }
    }

    /// Empties the working set for a list of `rows` rows.
    pub fn clear(&mut self, rows: usize) {
        self.w.clear();
        self.w_rows.clear();
        self.in_w.clear();
        self.in_w.resize(rows, false);
        self.skip.clear();
        self.skip.resize(rows, false);
        self.skipped.clear();
        self.bland = false;
    }

    /// Keeps the working set and clears the per-solve flags.
    pub fn reset_flags(&mut self) {
        self.clear_skips();
        self.bland = false;
    }

    /// Tries to add row `i` of `rows` to the working set; false when it is dependent.
    pub fn add(&mut self, data: &AsData, f: &mut Factor, rows: &[Row], i: usize, tol: f64) -> bool {
        self.w_rows.push(rows[i]);
        if f.add(data, &rows[i], tol, &self.w_rows) {
            self.w.push(i);
            self.in_w[i] = true;
            true
        } else {
            self.w_rows.pop();
            false
        }
    }

    fn remove(&mut self, data: &AsData, f: &mut Factor, pos: usize) {
        let i = self.w.remove(pos);
        self.w_rows.remove(pos);
        self.in_w[i] = false;
        f.remove(data, pos, &self.w_rows);
    }

    fn clear_skips(&mut self) {
        for &i in &self.skipped {
            self.skip[i] = false;
        }
        self.skipped.clear();
    }

    /// `ax ← A x`, `gx ← G x` for the x part of v.
    pub fn products(&mut self, data: &AsData) {
        let x = &self.v[..data.n];
        self.ax.iter_mut().for_each(|v| *v = 0.0);
        data.a.mul_add(1.0, x, &mut self.ax);
        self.gx.iter_mut().for_each(|v| *v = 0.0);
        data.g.mul_add(1.0, x, &mut self.gx);
    }

    /// The gradient of the phase's objective at v.
    pub fn gradient(&mut self, data: &AsData, phase: Phase) {
        let n = data.n;
        let eps = data.eps;
        let (v, c, g) = (&self.v, &self.center, &mut self.g);
        match phase {
            Phase::Two => {
                g[..n].copy_from_slice(&data.q);
                data.p.mul_add(1.0, &v[..n], &mut g[..n]);
                for i in 0..n {
                    g[i] += eps * (v[i] - c[i]);
                }
            }
            Phase::One { weight } => {
                for i in 0..=n {
                    g[i] = weight * (v[i] - c[i]);
                }
                g[n] += 1.0;
            }
        }
    }

    /// Computes the step and the multipliers of W at v (after [`Work::products`]).
    pub fn step(&mut self, data: &AsData, f: &mut Factor, rows: &[Row], phase: Phase) {
        self.gradient(data, phase);
        for (k, &i) in self.w.iter().enumerate() {
            let row = &rows[i];
            self.e[k] = data.rhs(row) - data.value(row, &self.v, &self.ax, &self.gx);
        }
        f.solve(&self.g, &self.e, &mut self.p, &mut self.lambda);
    }

    /// One step of iterative refinement of (p, λ) against [H C_Wᵀ; C_W 0] [p; λ] = [−g; e],
    /// the residual computed from the sparse data: the solve through J squares the
    /// condition number of L, the refined step does not.
    pub fn refine(&mut self, data: &AsData, f: &mut Factor, rows: &[Row], phase: Phase) {
        let n = data.n;
        let dim = f.dim;
        // hp = H p.
        match phase {
            Phase::Two => {
                self.hp[..n].iter_mut().for_each(|v| *v = 0.0);
                data.p.mul_add(1.0, &self.p[..n], &mut self.hp[..n]);
                for i in 0..n {
                    self.hp[i] += data.eps * self.p[i];
                }
            }
            Phase::One { weight } => {
                for i in 0..dim {
                    self.hp[i] = weight * self.p[i];
                }
            }
        }
        // r1 = −g − H p − C_Wᵀλ (stored negated in hp, as the "gradient" of the correction).
        for i in 0..dim {
            self.hp[i] += self.g[i];
        }
        for (k, &i) in self.w.iter().enumerate() {
            let l = self.lambda[k];
            let hp = &mut self.hp;
            data.for_each_entry(&rows[i], |j, c| hp[j] += l * c);
            // r2 = e − C_W p.
            let mut cp = 0.0;
            data.for_each_entry(&rows[i], |j, c| cp += c * self.p[j]);
            self.e2[k] = self.e[k] - cp;
        }
        f.solve(&self.hp, &self.e2, &mut self.dp, &mut self.dl);
        for i in 0..dim {
            self.p[i] += self.dp[i];
        }
        for k in 0..self.w.len() {
            self.lambda[k] += self.dl[k];
        }
    }

    /// The step onto the working rows with a zero gradient (after [`Work::products`]).
    pub fn step_with_zero_gradient(&mut self, data: &AsData, f: &mut Factor, rows: &[Row]) {
        self.g.iter_mut().for_each(|v| *v = 0.0);
        for (k, &i) in self.w.iter().enumerate() {
            let row = &rows[i];
            self.e[k] = data.rhs(row) - data.value(row, &self.v, &self.ax, &self.gx);
        }
        f.solve(&self.g, &self.e, &mut self.p, &mut self.lambda);
    }
}

/// Runs the active-set iteration of `phase` on `rows` from the feasible point `work.v` on
/// the working set `work.w` until the proximal problem's minimiser is found.
pub(crate) fn iterate(
    data: &AsData,
    f: &mut Factor,
    rows: &[Row],
    work: &mut Work,
    phase: Phase,
    opts: &ActiveSetSettings,
    budget: &mut Budget,
) -> Inner {
    let dim = f.dim;
    loop {
        if let Some(stop) = budget.exhausted() {
            return stop;
        }
        work.products(data);
        work.step(data, f, rows, phase);
        let pnorm = work.p[..dim].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !pnorm.is_finite() {
            return Inner::Failed;
        }
        // Ratio test over the rows outside W.
        work.ap.iter_mut().for_each(|v| *v = 0.0);
        data.a.mul_add(1.0, &work.p[..data.n], &mut work.ap);
        work.gp.iter_mut().for_each(|v| *v = 0.0);
        data.g.mul_add(1.0, &work.p[..data.n], &mut work.gp);
        let rate_tol = 1e-12 * pnorm;
        let mut alpha = 1.0f64;
        let mut block: Option<(usize, f64)> = None;
        let bland = work.bland && opts.anti_cycling == AntiCycling::Bland;
        for (i, row) in rows.iter().enumerate() {
            if work.in_w[i] || row.equality || work.skip[i] {
                continue;
            }
            let rate = data.value(row, &work.p, &work.ap, &work.gp);
            if rate <= rate_tol {
                continue;
            }
            let slack = (data.rhs(row) - data.value(row, &work.v, &work.ax, &work.gx)).max(0.0);
            let a_i = slack / rate;
            if a_i > alpha * (1.0 + 1e-12) {
                continue;
            }
            let take = match block {
                None => true,
                Some(_) if a_i < alpha * (1.0 - 1e-12) => true,
                Some((j, best_rate)) => {
                    if bland || opts.anti_cycling == AntiCycling::None {
                        i < j
                    } else {
                        // Among ties, the best-conditioned pivot: the largest normalised rate.
                        rate / data.norm2(row).sqrt() > best_rate / data.norm2(&rows[j]).sqrt()
                    }
                }
            };
            if take {
                alpha = alpha.min(a_i);
                block = Some((i, rate));
            }
        }
        budget.iterations += 1;
        if let Some((i, _)) = block.filter(|_| alpha < 1.0) {
            for k in 0..dim {
                work.v[k] += alpha * work.p[k];
            }
            let vnorm = work.v[..dim].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let moved = alpha * pnorm > 1e-14 * (1.0 + vnorm);
            // Bland's rule while steps are degenerate.
            work.bland = alpha * pnorm <= STALL * (1.0 + vnorm);
            if moved {
                work.clear_skips();
            }
            if work.add(data, f, rows, i, opts.dependence_tol) {
                budget.changes += 1;
                work.clear_skips();
                if rows[i].kind == Kind::TBound {
                    return Inner::Feasible;
                }
            } else {
                work.skip[i] = true;
                work.skipped.push(i);
            }
            continue;
        }
        // Full step: v + p minimises the proximal problem on W, and λ are its multipliers.
        work.refine(data, f, rows, phase);
        for k in 0..dim {
            work.v[k] += work.p[k];
        }
        if pnorm > STALL * (1.0 + work.v[..dim].iter().fold(0.0f64, |m, v| m.max(v.abs()))) {
            work.bland = false;
        }
        if let Phase::One { .. } = phase {
            if work.v[data.n] <= 0.0 {
                return Inner::Feasible;
            }
        }
        let mut drop: Option<usize> = None;
        for (k, &i) in work.w.iter().enumerate() {
            if rows[i].equality || work.lambda[k] >= -opts.dual_tol {
                continue;
            }
            drop = match drop {
                None => Some(k),
                Some(d) if bland => Some(if i < work.w[d] { k } else { d }),
                Some(d) => Some(if work.lambda[k] < work.lambda[d] {
                    k
                } else {
                    d
                }),
            };
        }
        match drop {
            None => return Inner::Optimal,
            Some(k) => {
                work.remove(data, f, k);
                budget.changes += 1;
                work.clear_skips();
            }
        }
    }
}
