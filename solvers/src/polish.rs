//! A QP solved on a guessed active set ("polishing", Stellato et al. 2020, §5.3): the rows
//! guessed active become equalities and the reduced KKT system
//!
//! ```text
//! [P + δI   C_Aᵀ ] [x]   [−q ]
//! [C_A    −δ_y I ] [λ] = [r_A]
//! ```
//!
//! is factorised (a new pattern, so a new [`Ldl`]; kept while the rows and δ_y stay the
//! same) and refined against δ = δ_y = 0 while each step halves the residual. Both methods
//! that end near a vertex use it: admm polishes as OSQP does, and dr-ipm crosses over from
//! its last interior iterate onto the face it identified (`ipm/polish.rs`). The caller judges
//! the point with the suite's metrics; a multiplier of the wrong sign is reported here.

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};
use crate::CscMatrix;

/// One row taken as active: its index in the caller's row space, the side it is held at (0:
/// an equality, its multiplier free; +1: an upper side, multiplier ≥ 0; −1: a lower side,
/// multiplier ≤ 0) and its right-hand side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ActiveRow {
    pub row: usize,
    pub side: f64,
    pub rhs: f64,
}

/// The regularisation and refinement of a polishing solve.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PolishOptions {
    /// δ on P's diagonal.
    pub delta: f64,
    /// δ_y on the active rows.
    pub delta_dual: f64,
    /// Largest number of refinement steps.
    pub refine: u32,
    pub backend: LdlBackend,
}

/// The factorisation of the last reduced system, reused while the active rows (and sides) and
/// δ_y stay the same: a warm-started sequence polishes the same face again and again, and the
/// right-hand sides may move.
struct ReducedKkt {
    key: Vec<(usize, f64)>,
    delta_dual: f64,
    /// The active rows (k × n).
    c: CscMatrix,
    ldl: Ldl,
}

/// What polishing solves keep between calls: the last factorisation, and how many were made.
#[derive(Default)]
pub(crate) struct Polisher {
    kkt: Option<ReducedKkt>,
    /// Factorisations made so far.
    pub factorizations: u32,
}

impl Polisher {
    /// Forgets the factorisation (the data changed).
    pub fn clear(&mut self) {
        self.kkt = None;
    }
}

/// Solves on `active` (rows in the order given; `rows_of` builds their matrix, k × n, when the
/// cached factorisation does not fit), from `start` (x and the active rows' multipliers) or
/// from zero. Returns x and the active rows' multipliers (in the order of `active`,
/// unclipped), or `None` when the factorisation fails or the solution is not finite.
pub(crate) fn solve_on_active(
    p: &CscMatrix,
    q: &[f64],
    active: &[ActiveRow],
    start: Option<(&[f64], &[f64])>,
    rows_of: impl FnOnce(&[usize]) -> CscMatrix,
    opts: &PolishOptions,
    polisher: &mut Polisher,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = p.ncols();
    let same = |c: &ReducedKkt| {
        c.delta_dual == opts.delta_dual
            && c.key.len() == active.len()
            && c.key
                .iter()
                .zip(active)
                .all(|(&(i, s), a)| i == a.row && s == a.side)
    };
    let cache = &mut polisher.kkt;
    if !cache.as_ref().is_some_and(same) {
        let rows: Vec<usize> = active.iter().map(|a| a.row).collect();
        let c = rows_of(&rows);
        polisher.factorizations += 1;
        *cache = factor(p, &c, opts).map(|ldl| ReducedKkt {
            key: active.iter().map(|a| (a.row, a.side)).collect(),
            delta_dual: opts.delta_dual,
            c,
            ldl,
        });
    }
    let ReducedKkt { c, ldl, .. } = cache.as_mut()?;
    let dim = n + active.len();
    let mut rhs = vec![0.0; dim];
    rhs[..n].iter_mut().zip(q).for_each(|(r, q)| *r = -q);
    for (r, a) in rhs[n..].iter_mut().zip(active) {
        *r = a.rhs;
    }
    // Refinement against K₀ = [P, C_Aᵀ; C_A, 0] from the start (zero: the first step is the
    // plain solve), repeated while each step halves the residual; the step that fails to is
    // kept, as admm's polish always did (reverting it cost admm QSCAGR25 at mid on the dense
    // set). From a start, where K₀ is singular (free
    // directions of P on the face, dependent rows), the steps are proximal-point steps that
    // stay near the start.
    let residual = |sol: &[f64], res: &mut [f64]| {
        res.copy_from_slice(&rhs);
        let (rx, ry) = res.split_at_mut(n);
        p.mul_add(-1.0, &sol[..n], rx);
        c.tmul_add(-1.0, &sol[n..], rx);
        c.mul_add(-1.0, &sol[..n], ry);
        res.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    };
    let mut sol = vec![0.0; dim];
    let mut res = vec![0.0; dim];
    let mut last = f64::INFINITY;
    match start {
        Some((x0, l0)) => {
            sol[..n].copy_from_slice(x0);
            sol[n..].copy_from_slice(l0);
        }
        None => {
            sol.copy_from_slice(&rhs);
            ldl.solve_in_place(&mut sol);
        }
    }
    for _ in 0..opts.refine {
        let norm = residual(&sol, &mut res);
        // Stop once it no longer halves (a NaN stops it too).
        if norm.is_nan() || norm >= 0.5 * last {
            break;
        }
        last = norm;
        ldl.solve_in_place(&mut res);
        for (s, c) in sol.iter_mut().zip(&res) {
            *s += c;
        }
    }
    if sol.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let lambda = sol.split_off(n);
    Some((sol, lambda))
}

/// The positions (in `active`) of the multipliers of the wrong sign, beyond rounding relative
/// to the largest one (a degenerate active row has a multiplier of either sign near zero).
pub(crate) fn wrong_signs(active: &[ActiveRow], lambda: &[f64]) -> Vec<usize> {
    let scale = 1.0 + lambda.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    active
        .iter()
        .zip(lambda)
        .enumerate()
        .filter(|(_, (a, &v))| a.side * v < -1e-9 * scale)
        .map(|(k, _)| k)
        .collect()
}

/// The multiplier `v` of a row held at `side`, with a wrong sign clipped to zero.
pub(crate) fn clip(side: f64, v: f64) -> f64 {
    if side == 0.0 {
        v
    } else {
        side * (side * v).max(0.0)
    }
}

/// Assembles and factorises [P + δI, Cᵀ; C, −δ_y I].
fn factor(p: &CscMatrix, c: &CscMatrix, opts: &PolishOptions) -> Option<Ldl> {
    let n = p.ncols();
    let mut kkt = KktPattern::new(p, &[c]);
    let dim = n + c.nrows();
    for d in 0..dim {
        let v = if d < n {
            kkt.p_diag()[d] + opts.delta
        } else {
            -opts.delta_dual
        };
        kkt.set_diag(d, v);
    }
    let signs: Vec<i8> = (0..dim).map(|d| if d < n { 1 } else { -1 }).collect();
    let mut ldl = Ldl::new(kkt.upper(), &signs, opts.backend).ok()?;
    ldl.factorize(
        kkt.values(),
        PivotRegularization {
            epsilon: 1e-13,
            delta: 1e-9,
        },
    )
    .ok()?;
    Some(ldl)
}
