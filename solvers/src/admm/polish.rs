//! Solution polishing (Stellato et al. 2020, §5.3): guess the active constraints from the
//! ADMM iterate, solve the equality-constrained QP on them exactly, and keep the result when
//! it is a better solution.
//!
//! Lower-active rows: zᵢ − lᵢ < −yᵢ; upper-active: uᵢ − zᵢ < yᵢ; equality rows always. The
//! reduced KKT system [P + δI, C_Aᵀ; C_A, −δI] [x; y_A] = [−q; r_A] is factorised once
//! (a new pattern each time, so a new [`Ldl`]) and refined against δ = 0.

use crate::ldl::{Ldl, LdlBackend, PivotRegularization};
use crate::CscMatrix;

use super::data::AdmmData;
use super::variables::Iterate;

/// A polished point of the scaled problem.
pub(crate) struct Polished {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Polishes `it`; `None` when the factorisation fails or a multiplier has the wrong sign
/// (the guessed active set is then not optimal).
pub(crate) fn polish(
    data: &AdmmData,
    it: &Iterate,
    delta: f64,
    refine: u32,
    backend: LdlBackend,
) -> Option<Polished> {
    let (n, m) = (data.n, data.m);
    // Active rows, with the side (+1 upper, −1 lower, 0 equality) and right-hand side.
    let mut active: Vec<(usize, f64, f64)> = Vec::new();
    for i in 0..m {
        if data.is_equality(i) {
            active.push((i, 0.0, data.l[i]));
        } else if it.z[i] - data.l[i] < -it.y[i] {
            active.push((i, -1.0, data.l[i]));
        } else if data.u[i] - it.z[i] < it.y[i] {
            active.push((i, 1.0, data.u[i]));
        }
    }
    let na = active.len();
    let dim = n + na;
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    for (i, j, v) in data.p.iter() {
        if i <= j {
            rows.push(i);
            cols.push(j);
            vals.push(v);
        }
    }
    for (k, &(i, _, _)) in active.iter().enumerate() {
        let ct = &data.ct;
        for p in ct.col_ptr()[i]..ct.col_ptr()[i + 1] {
            rows.push(ct.row_idx()[p]);
            cols.push(n + k);
            vals.push(ct.values()[p]);
        }
    }
    for d in 0..dim {
        rows.push(d);
        cols.push(d);
        vals.push(if d < n { delta } else { -delta });
    }
    let upper = CscMatrix::from_triplets(dim, dim, &rows, &cols, &vals).ok()?;
    let signs: Vec<i8> = (0..dim).map(|d| if d < n { 1 } else { -1 }).collect();
    let mut ldl = Ldl::new(&upper, &signs, backend).ok()?;
    ldl.factorize(
        upper.values(),
        PivotRegularization {
            epsilon: 1e-13,
            delta: 1e-9,
        },
    )
    .ok()?;
    let mut rhs = vec![0.0; dim];
    for j in 0..n {
        rhs[j] = -data.q[j];
    }
    for (k, &(_, _, r)) in active.iter().enumerate() {
        rhs[n + k] = r;
    }
    let mut sol = rhs.clone();
    ldl.solve_in_place(&mut sol);
    // Iterative refinement against K₀ = [P, C_Aᵀ; C_A, 0].
    let mut res = vec![0.0; dim];
    for _ in 0..refine {
        res.iter_mut().for_each(|v| *v = 0.0);
        let (rx, ry) = res.split_at_mut(n);
        data.p.mul_add(1.0, &sol[..n], rx);
        for (k, &(i, _, _)) in active.iter().enumerate() {
            let ct = &data.ct;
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
        ldl.solve_in_place(&mut res);
        for (s, c) in sol.iter_mut().zip(&res) {
            *s += c;
        }
    }
    if sol.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut y = vec![0.0; m];
    let scale = 1.0 + sol[n..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (k, &(i, side, _)) in active.iter().enumerate() {
        let v = sol[n + k];
        if side * v < -1e-9 * scale {
            return None;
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
    })
}
