//! Solution polishing (Stellato et al. 2020, §5.3): guess the active constraints from the
//! ADMM iterate and solve the equality-constrained QP on them exactly
//! ([`crate::polish::solve_on_active`]); the caller keeps the result when it meets the tolerance.
//!
//! Lower-active rows: zᵢ − lᵢ < −yᵢ; upper-active: uᵢ − zᵢ < yᵢ; equality rows always
//! ([`guess`]). A multiplier of the wrong sign is clipped to zero and reported; the caller's
//! metrics judge the point.

use crate::ldl::LdlBackend;
use crate::polish::{clip, solve_on_active, wrong_signs, ActiveRow, PolishOptions, Polisher};

use super::data::AdmmData;
use super::variables::Iterate;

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
    cache: &mut Polisher,
) -> Option<Polished> {
    let active: Vec<ActiveRow> = (0..data.m)
        .filter_map(|i| {
            let (side, rhs) = match side[i] {
                2 => (0.0, data.l[i]),
                -1 => (-1.0, data.l[i]),
                1 => (1.0, data.u[i]),
                _ => return None,
            };
            Some(ActiveRow { row: i, side, rhs })
        })
        .collect();
    let opts = PolishOptions {
        delta,
        delta_dual,
        refine,
        backend,
    };
    let rows_of = |rows: &[usize]| data.c.select_rows(rows, &vec![1.0; rows.len()]);
    let (x, lambda) = solve_on_active(data.p(), data.q(), &active, None, rows_of, &opts, cache)?;
    let mut y = vec![0.0; data.m];
    for (a, &v) in active.iter().zip(&lambda) {
        y[a.row] = clip(a.side, v);
    }
    let wrong = wrong_signs(&active, &lambda)
        .into_iter()
        .map(|k| active[k].row)
        .collect();
    Some(Polished { x, y, wrong })
}
