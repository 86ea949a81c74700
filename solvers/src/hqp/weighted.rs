//! The chapter 3 alternative to the cascade: one QP whose cost weighs every level's violation
//! (thesis (3.30)–(3.32): weighted tasks with slack variables).

use crate::{CscMatrix, Qp, QpError};

use super::Hqp;

/// One QP over (x, u₀, v₀, u₁, v₁, …): minimise Σ_k w_k · ½(‖u_k‖² + ‖v_k‖²) subject to
/// A_k x − u_k = b_k, G_k x − v_k ≤ h_k and the hard constraints. Its first n variables are x.
pub fn weighted_qp(hqp: &Hqp, weights: &[f64]) -> Result<Qp, QpError> {
    let levels = hqp.levels();
    if weights.len() != levels.len() {
        return Err(QpError::DimensionMismatch(format!(
            "{} weights for {} levels",
            weights.len(),
            levels.len()
        )));
    }
    if let Some(i) = weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(QpError::NonFinite {
            what: "weights",
            index: i,
        });
    }
    let n = hqp.n();
    let slack: usize = levels.iter().map(|l| l.n_eq() + l.n_ineq()).sum();
    let nv = n + slack;
    let (mut pr, mut pv) = (Vec::new(), Vec::new());
    let (mut ar, mut ac, mut av, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut gr, mut gc, mut gv, mut h) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut col = n;
    for (l, &w) in levels.iter().zip(weights) {
        let row0 = b.len();
        for (i, j, v) in l.a.iter() {
            ar.push(row0 + i);
            ac.push(j);
            av.push(v);
        }
        for i in 0..l.n_eq() {
            ar.push(row0 + i);
            ac.push(col);
            av.push(-1.0);
            pr.push(col);
            pv.push(w);
            col += 1;
        }
        b.extend_from_slice(&l.b);
        let row0 = h.len();
        for (i, j, v) in l.g.iter() {
            gr.push(row0 + i);
            gc.push(j);
            gv.push(v);
        }
        for i in 0..l.n_ineq() {
            gr.push(row0 + i);
            gc.push(col);
            gv.push(-1.0);
            pr.push(col);
            pv.push(w);
            col += 1;
        }
        h.extend_from_slice(&l.h);
    }
    let row0 = h.len();
    for (i, j, v) in hqp.hard_g().iter() {
        gr.push(row0 + i);
        gc.push(j);
        gv.push(v);
    }
    h.extend_from_slice(hqp.hard_h());
    let p = CscMatrix::from_triplets(nv, nv, &pr, &pr, &pv)?;
    let a = CscMatrix::from_triplets(b.len(), nv, &ar, &ac, &av)?;
    let g = CscMatrix::from_triplets(h.len(), nv, &gr, &gc, &gv)?;
    let mut lb = hqp.lb().to_vec();
    let mut ub = hqp.ub().to_vec();
    lb.resize(nv, f64::NEG_INFINITY);
    ub.resize(nv, f64::INFINITY);
    Qp::builder(p, vec![0.0; nv])
        .equalities(a, b)
        .inequalities(g, h)
        .bounds(lb, ub)
        .build()
}
