//! Solution polishing (Stellato et al. 2020, §5.3): guess the active constraints from the
//! ADMM iterate, solve the equality-constrained QP on them exactly, and keep the result when
//! it is a better solution.
//!
//! Lower-active rows: zᵢ − lᵢ < −yᵢ; upper-active: uᵢ − zᵢ < yᵢ; equality rows always
//! ([`guess`]). The reduced KKT system [P + δI, C_Aᵀ; C_A, −δ_y I] [x; y_A] = [−q; r_A] is
//! factorised (a new pattern, so a new [`Ldl`]; kept while the guess, δ_y and the data stay
//! the same) and refined against δ = δ_y = 0 while each step halves the residual. A multiplier
//! of the wrong sign is clipped to zero and reported; the caller's metrics judge the point.

use crate::kkt_pattern::KktPattern;
use crate::ldl::{Ldl, LdlBackend, PivotRegularization};

use super::data::AdmmData;
use super::variables::Iterate;

/// Active row: (row, side: +1 upper, −1 lower, 0 equality, right-hand side).
type Active = (usize, f64, f64);

/// The factorisation of the last polishing system, reused while the guessed active set and
/// the data stay the same (a warm-started sequence polishes the same face again and again).
pub(crate) struct PolishCache {
    active: Vec<Active>,
    ldl: Ldl,
    delta_dual: f64,
}

/// A polished point of the scaled problem.
pub(crate) struct Polished {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Rows of the guess whose multiplier had the wrong sign (clipped to zero in `y`).
    pub wrong: Vec<usize>,
}

/// Guesses the active set of `it` into `side`: per row 0 (inactive), −1 (lower side
/// active), +1 (upper) or 2 (equality). Since every ADMM step leaves y = ρ(w − Π(w)) with
/// z = Π(w), OSQP's rule is the same as "z at a side, with a multiplier of that side's sign".
pub(crate) fn guess(data: &AdmmData, it: &Iterate, side: &mut [i8]) {
    for i in 0..data.m {
        side[i] = if data.is_equality(i) {
            2
        } else if it.z[i] - data.l[i] < -it.y[i] {
            -1
        } else if data.u[i] - it.z[i] < it.y[i] {
            1
        } else {
            0
        };
    }
}

/// Polishes on the active set `side` (see [`guess`]); `None` when the factorisation fails.
pub(crate) fn polish(
    data: &AdmmData,
    side: &[i8],
    delta: f64,
    delta_dual: f64,
    refine: u32,
    backend: LdlBackend,
    cache: &mut Option<PolishCache>,
) -> Option<Polished> {
    let (n, m) = (data.n, data.m);
    let mut active: Vec<Active> = Vec::new();
    for i in 0..m {
        match side[i] {
            2 => active.push((i, 0.0, data.l[i])),
            -1 => active.push((i, -1.0, data.l[i])),
            1 => active.push((i, 1.0, data.u[i])),
            _ => {}
        }
    }
    // The matrix depends on the rows and sides only (the right-hand sides may move).
    let same = |c: &PolishCache| {
        c.delta_dual == delta_dual
            && c.active.len() == active.len()
            && c.active
                .iter()
                .zip(&active)
                .all(|(a, b)| a.0 == b.0 && a.1 == b.1)
    };
    if cache.as_ref().is_some_and(same) {
        if let Some(c) = cache.as_mut() {
            c.active.copy_from_slice(&active);
        }
    } else {
        *cache = factor(data, &active, delta, delta_dual, backend).map(|ldl| PolishCache {
            active,
            ldl,
            delta_dual,
        });
    }
    let cache = cache.as_mut()?;
    let (active, ldl) = (&cache.active, &mut cache.ldl);
    let dim = n + active.len();
    let mut rhs = vec![0.0; dim];
    rhs[..n].iter_mut().zip(data.q()).for_each(|(r, q)| *r = -q);
    for (k, &(_, _, r)) in active.iter().enumerate() {
        rhs[n + k] = r;
    }
    let mut sol = rhs.clone();
    ldl.solve_in_place(&mut sol);
    // Iterative refinement against K₀ = [P, C_Aᵀ; C_A, 0], while it gains.
    let mut res = vec![0.0; dim];
    let ct = &data.ct;
    let mut last = f64::INFINITY;
    for _ in 0..refine {
        res.iter_mut().for_each(|v| *v = 0.0);
        let (rx, ry) = res.split_at_mut(n);
        data.p().mul_add(1.0, &sol[..n], rx);
        for (k, &(i, _, _)) in active.iter().enumerate() {
            let yk = sol[n + k];
            let mut acc = 0.0;
            for p in ct.col_ptr()[i]..ct.col_ptr()[i + 1] {
                let j = ct.row_idx()[p];
                rx[j] += ct.values()[p] * yk;
                acc += ct.values()[p] * sol[j];
            }
            ry[k] = acc;
        }
        for (r, b) in res.iter_mut().zip(&rhs) {
            *r = b - *r;
        }
        let norm = res.iter().fold(0.0f64, |a, v| a.max(v.abs()));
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
    // A multiplier of the wrong sign is clipped to zero: the caller's metrics judge the
    // point (a degenerate active row has a multiplier of either sign near zero).
    let mut y = vec![0.0; m];
    let mut wrong = Vec::new();
    let scale = 1.0 + sol[n..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (k, &(i, side, _)) in active.iter().enumerate() {
        let v = sol[n + k];
        if side * v < -1e-9 * scale {
            wrong.push(i);
        }
        y[i] = if side == 0.0 {
            v
        } else {
            side * (side * v).max(0.0)
        };
    }
    Some(Polished {
        x: sol[..n].to_vec(),
        y,
        wrong,
    })
}

/// Assembles and factorises [P + δI, C_Aᵀ; C_A, −δI] for the active rows.
fn factor(
    data: &AdmmData,
    active: &[Active],
    delta: f64,
    delta_dual: f64,
    backend: LdlBackend,
) -> Option<Ldl> {
    let n = data.n;
    let rows: Vec<usize> = active.iter().map(|a| a.0).collect();
    let c_active = data.c.select_rows(&rows, &vec![1.0; rows.len()]);
    let mut kkt = KktPattern::new(data.p(), &[&c_active]);
    let dim = n + active.len();
    for d in 0..dim {
        let v = if d < n {
            kkt.p_diag()[d] + delta
        } else {
            -delta_dual
        };
        kkt.set_diag(d, v);
    }
    let signs: Vec<i8> = (0..dim).map(|d| if d < n { 1 } else { -1 }).collect();
    let mut ldl = Ldl::new(kkt.upper(), &signs, backend).ok()?;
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
