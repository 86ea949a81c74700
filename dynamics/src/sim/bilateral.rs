//! The thesis's bilateral contact model (4.22): contact points glued to anchors with Baumgarte
//! stabilisation α and constraint force mixing β,
//!
//! ```text
//! [ M   −Jᵀ ] [ v⁺ ]   [ M v + (Sᵀτ − h) Δt ]
//! [ J    βI ] [ λ  ] = [ −α c(q) + v_anchor ]
//! ```
//!
//! with `c(q)` the offset of each glued point from its anchor and λ the impulses. (The thesis
//! writes the right-hand side without `v_anchor`; its anchors move with the platforms, and the
//! anchor velocity is what keeps a glued point on a moving platform without lag.) It is solved
//! through the Schur complement: `v⁺ = v⁻ + M⁻¹ Jᵀ λ` with
//! `(J M⁻¹ Jᵀ + β I) λ = −α c + v_anchor − J v⁻`, which is the same system eliminated.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::linalg::{cholesky_in_place, cholesky_solve_in_place};

/// Parameters of the bilateral model; table 4.3's values by default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BilateralSettings {
    /// Baumgarte gain α (1/s): 25.
    pub alpha: f64,
    /// Constraint force mixing β: 1e-3.
    pub beta: f64,
    /// The glued contact points (indices in `model.contact_points()`); each is anchored where it
    /// is at the start, on the surface it touches then.
    pub points: Vec<usize>,
}

impl BilateralSettings {
    /// Table 4.3's α, β for the given points.
    pub fn thesis(points: Vec<usize>) -> Self {
        Self {
            alpha: 25.0,
            beta: 1e-3,
            points,
        }
    }
}

/// Solves `(A + β I) λ = rhs` in place for the leading `m × m` block of the Delassus matrix `a`
/// (overwritten by its Cholesky factor) and `rhs[0..m]` (overwritten by λ). Returns false when
/// the matrix is not positive definite (β ≤ 0 with redundant points, or non-finite entries).
pub fn bilateral_impulses(a: &mut DMatrix<f64>, m: usize, beta: f64, rhs: &mut [f64]) -> bool {
    for i in 0..m {
        a[(i, i)] += beta;
    }
    if !cholesky_in_place(a, m) {
        return false;
    }
    cholesky_solve_in_place(a, m, &mut rhs[..m]);
    true
}
