//! The constraint rows of a [`Qp`] stacked into one matrix, as the foreign solvers want them,
//! and the map of their multipliers back to y, z and z_box.

use crate::{CscMatrix, Qp, SolverOutput};

/// Where a stacked row comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Row {
    /// Row `i` of `A x = b`.
    Eq(usize),
    /// Row `i` of `G x ≤ h`.
    Ineq(usize),
    /// A bound of variable `var`; its multiplier adds `sign · multiplier` to `z_box[var]`.
    Bound { var: usize, sign: f64 },
}

/// Builds the stacked matrix of `rows` (bound rows are `sign · eᵢᵀ`).
pub(crate) fn stack(qp: &Qp, rows: &[Row]) -> CscMatrix {
    let mut ri = Vec::new();
    let mut ci = Vec::new();
    let mut vals = Vec::new();
    // Row-major access to A and G through their transposes.
    let at = qp.a().transpose();
    let gt = qp.g().transpose();
    for (k, row) in rows.iter().enumerate() {
        match *row {
            Row::Eq(i) | Row::Ineq(i) => {
                let m = if matches!(row, Row::Eq(_)) { &at } else { &gt };
                for p in m.col_ptr()[i]..m.col_ptr()[i + 1] {
                    ri.push(k);
                    ci.push(m.row_idx()[p]);
                    vals.push(m.values()[p]);
                }
            }
            Row::Bound { var, sign } => {
                ri.push(k);
                ci.push(var);
                vals.push(sign);
            }
        }
    }
    CscMatrix::from_triplets(rows.len(), qp.n(), &ri, &ci, &vals)
        .expect("stacked rows are in range")
}

/// Writes the multipliers `duals` of the stacked rows into `out.y`, `out.z` and `out.z_box`
/// (sized for `qp`; rows absent from the stack get zero).
pub(crate) fn scatter_duals(qp: &Qp, rows: &[Row], duals: &[f64], out: &mut SolverOutput) {
    out.y = vec![0.0; qp.n_eq()];
    out.z = vec![0.0; qp.n_ineq()];
    out.z_box = vec![0.0; qp.n()];
    for (row, &d) in rows.iter().zip(duals) {
        match *row {
            Row::Eq(i) => out.y[i] = d,
            Row::Ineq(i) => out.z[i] = d,
            Row::Bound { var, sign } => out.z_box[var] += sign * d,
        }
    }
}
