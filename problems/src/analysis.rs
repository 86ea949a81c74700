//! Measured properties of task matrices: rank, rank deficiency and condition number.

use dynamics::nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use solvers::CscMatrix;

/// Rank and conditioning of one task matrix, from its singular values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskProperties {
    /// Task name.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Numerical rank: singular values above max(rows, cols) · ε · σ_max (NumPy's rule).
    pub rank: usize,
    /// rows − rank: how many rows are (numerically) linear combinations of the others.
    pub rank_deficiency: usize,
    /// σ_max / σ_min over min(rows, cols) values; `None` when σ_min is zero (infinite).
    pub condition: Option<f64>,
    /// σ_max / σ_rank: the conditioning of the part of the task that has rank.
    pub condition_on_range: Option<f64>,
    /// Largest singular value.
    pub sigma_max: f64,
    /// Smallest of the min(rows, cols) singular values.
    pub sigma_min: f64,
}

/// Measures `m`.
pub fn task_properties(name: &str, m: &CscMatrix) -> TaskProperties {
    let (r, c) = (m.nrows(), m.ncols());
    let mut sv: Vec<f64> = if r == 0 || c == 0 {
        Vec::new()
    } else {
        let d = DMatrix::from_row_slice(r, c, &m.to_dense());
        d.singular_values().iter().copied().collect()
    };
    sv.sort_by(|a, b| b.total_cmp(a));
    let smax = sv.first().copied().unwrap_or(0.0);
    let smin = sv.last().copied().unwrap_or(0.0);
    let tol = r.max(c) as f64 * f64::EPSILON * smax;
    let rank = sv.iter().filter(|&&s| s > tol).count();
    let ratio = |lo: f64| (lo > 0.0 && smax > 0.0).then(|| smax / lo);
    TaskProperties {
        name: name.to_string(),
        rows: r,
        cols: c,
        rank,
        rank_deficiency: r - rank.min(r),
        condition: ratio(smin),
        condition_on_range: if rank > 0 { ratio(sv[rank - 1]) } else { None },
        sigma_max: smax,
        sigma_min: smin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_and_condition_of_known_matrices() {
        let m = CscMatrix::from_dense(3, 2, &[1.0, 0.0, 0.0, 2.0, 2.0, 0.0]).unwrap();
        let p = task_properties("t", &m);
        assert_eq!((p.rank, p.rank_deficiency), (2, 1));
        // Singular values: √5 and 2.
        assert!((p.condition.unwrap() - 5f64.sqrt() / 2.0).abs() < 1e-12);
        let dup = CscMatrix::from_dense(2, 2, &[1.0, 1.0, 1.0, 1.0]).unwrap();
        let p = task_properties("dup", &dup);
        assert_eq!((p.rank, p.rank_deficiency), (1, 1));
        assert!(p.condition.is_none());
        assert!((p.condition_on_range.unwrap() - 1.0).abs() < 1e-12);
    }
}
