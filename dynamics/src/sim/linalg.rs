//! Small dense Cholesky factorisations into caller-owned buffers (no allocation), for the mass
//! matrix and the regularised Delassus matrix of the bilateral model.

use nalgebra::DMatrix;

/// Factors the leading `n × n` block of `a` (symmetric positive definite, lower triangle read)
/// in place as `L Lᵀ`, L in the lower triangle. Returns false when a pivot is not positive or
/// not finite.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>, n: usize) -> bool {
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            let l = a[(j, k)];
            d -= l * l;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky_in_place`] (`b` has length n).
pub(crate) fn cholesky_solve_in_place(l: &DMatrix<f64>, n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_spd_system() {
        let m = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let mut l = DMatrix::zeros(5, 5);
        l.view_mut((0, 0), (3, 3)).copy_from(&m);
        assert!(cholesky_in_place(&mut l, 3));
        let mut b = [1.0, -2.0, 0.5];
        cholesky_solve_in_place(&l, 3, &mut b);
        let x = nalgebra::DVector::from_column_slice(&b);
        let r = &m * x - nalgebra::DVector::from_column_slice(&[1.0, -2.0, 0.5]);
        assert!(r.norm() < 1e-12);
        let mut bad = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(!cholesky_in_place(&mut bad, 2));
    }
}
