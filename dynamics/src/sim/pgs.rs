//! Projected Gauss–Seidel for contact impulses with Coulomb friction (thesis Fig. 2.5).
//!
//! The problem: impulses p (three per contact, `[p_n, p_t1, p_t2]` in the contact frame) with
//! contact velocities `u = A p + c` (A the Delassus matrix J M⁻¹ Jᵀ plus CFM, c the free
//! velocities plus the stabilisation terms), such that for every contact
//!
//! - `0 ≤ p_n ⊥ u_n ≥ 0` (no pulling, no penetrating, no impulse while separating), and
//! - `p_t` lies in the friction set of radius `μ p_n`, and opposes `u_t` when `u_t ≠ 0`
//!   (Coulomb: stick inside, slide on the boundary).
//!
//! Fig. 2.5 sweeps the contacts, `p_i ← prox_K(p_i − r_i (A p + c)_i)`. Projecting the whole
//! impulse on the cone solves the convex relaxation (2.82), in which a sliding contact also
//! separates at the normal speed μ|u_t| — a foot would hop as it slips. Here the projection is
//! taken in two stages, as in the usual "sequential impulse" solvers: the normal impulse first,
//! with the exact scalar step `r = 1 / A_nn`, then the tangential impulse with a scalar step
//! `r = ω / λ_max(A_tt)` projected on the friction set of the new normal impulse. Its fixed points
//! satisfy Coulomb's law exactly (with a scalar step, `p_t = proj(p_t − r u_t)` on the boundary
//! means `p_t ∥ −u_t`). Impulses from the previous step make a good warm start.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The friction set of one contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionModel {
    /// Coulomb's cone: `‖p_t‖ ≤ μ p_n`.
    Cone,
    /// The 4-sided pyramid of (3.15) spanned by `n ± μ t₁`, `n ± μ t₂`:
    /// `|p_t1| + |p_t2| ≤ μ p_n` (inscribed in the cone; the controllers' friction model).
    Pyramid,
}

/// Settings of [`solve_pgs`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PgsSettings {
    /// Largest number of sweeps over the contacts.
    pub max_iterations: u32,
    /// Stop when the largest change of an impulse over a sweep is below
    /// `tolerance · max(1e-12, largest impulse)`.
    pub tolerance: f64,
    /// Relaxation ω of the tangential step (0 < ω < 2; 1 is plain Gauss–Seidel).
    pub relaxation: f64,
    /// Friction set.
    pub friction: FrictionModel,
}

impl Default for PgsSettings {
    fn default() -> Self {
        Self {
            max_iterations: 300,
            tolerance: 1e-9,
            relaxation: 1.0,
            friction: FrictionModel::Cone,
        }
    }
}

/// How a PGS solve ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PgsInfo {
    /// Sweeps done.
    pub iterations: u32,
    /// Whether the tolerance was met.
    pub converged: bool,
    /// Largest impulse change of the last sweep, relative to the largest impulse.
    pub last_change: f64,
}

/// Projects `(x, y)` on the friction set of radius `r`.
fn project(x: f64, y: f64, r: f64, model: FrictionModel) -> (f64, f64) {
    if r <= 0.0 {
        return (0.0, 0.0);
    }
    match model {
        FrictionModel::Cone => {
            let n = (x * x + y * y).sqrt();
            if n <= r {
                (x, y)
            } else {
                (x * r / n, y * r / n)
            }
        }
        FrictionModel::Pyramid => {
            let (ax, ay) = (x.abs(), y.abs());
            if ax + ay <= r {
                return (x, y);
            }
            // Euclidean projection on the L1 ball: soft-threshold both by θ, or onto a vertex.
            let (big, small) = if ax >= ay { (ax, ay) } else { (ay, ax) };
            let (pb, ps) = if big - small >= r {
                (r, 0.0)
            } else {
                let theta = 0.5 * (big + small - r);
                (big - theta, small - theta)
            };
            let (px, py) = if ax >= ay { (pb, ps) } else { (ps, pb) };
            (px.copysign(x), py.copysign(y))
        }
    }
}

/// Largest eigenvalue of the symmetric 2 × 2 matrix [a b; b d].
fn lambda_max_2x2(a: f64, b: f64, d: f64) -> f64 {
    let m = 0.5 * (a + d);
    let r = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    m + r
}

/// Solves the contact problem of the module doc for `k = m / 3` contacts with the leading
/// `m × m` block of `a` (symmetric, positive diagonal), the first `m` entries of `c`, the
/// friction coefficients `mu[0..k]` and the impulses `p[0..m]`, which hold the warm start on
/// entry and the result on exit. Allocates nothing.
pub fn solve_pgs(
    a: &DMatrix<f64>,
    m: usize,
    c: &[f64],
    mu: &[f64],
    p: &mut [f64],
    settings: &PgsSettings,
) -> PgsInfo {
    let k = m / 3;
    let mut info = PgsInfo::default();
    if k == 0 {
        info.converged = true;
        return info;
    }
    let omega = settings.relaxation.clamp(1e-3, 1.999);
    // Warm starts outside the friction set are projected first.
    for i in 0..k {
        let b = 3 * i;
        p[b] = p[b].max(0.0);
        let (t1, t2) = project(p[b + 1], p[b + 2], mu[i] * p[b], settings.friction);
        p[b + 1] = t1;
        p[b + 2] = t2;
    }
    for it in 0..settings.max_iterations.max(1) {
        let mut change: f64 = 0.0;
        let mut largest: f64 = 0.0;
        for i in 0..k {
            let b = 3 * i;
            let mut u = [c[b], c[b + 1], c[b + 2]];
            for j in 0..m {
                let pj = p[j];
                if pj != 0.0 {
                    u[0] += a[(b, j)] * pj;
                    u[1] += a[(b + 1, j)] * pj;
                    u[2] += a[(b + 2, j)] * pj;
                }
            }
            // Normal: exact scalar step, then clamp at zero.
            let ann = a[(b, b)];
            let pn = (p[b] - u[0] / ann).max(0.0);
            let dn = pn - p[b];
            u[1] += a[(b + 1, b)] * dn;
            u[2] += a[(b + 2, b)] * dn;
            p[b] = pn;
            // Tangential: scalar step, projection on the friction set of radius μ p_n.
            let r = omega / lambda_max_2x2(a[(b + 1, b + 1)], a[(b + 1, b + 2)], a[(b + 2, b + 2)]);
            let (t1, t2) = project(
                p[b + 1] - r * u[1],
                p[b + 2] - r * u[2],
                mu[i] * pn,
                settings.friction,
            );
            change = change
                .max(dn.abs())
                .max((t1 - p[b + 1]).abs())
                .max((t2 - p[b + 2]).abs());
            p[b + 1] = t1;
            p[b + 2] = t2;
            largest = largest.max(pn).max(t1.abs()).max(t2.abs());
        }
        info.iterations = it + 1;
        info.last_change = change / largest.max(1e-12);
        if change <= settings.tolerance * largest.max(1e-12) {
            info.converged = true;
            break;
        }
    }
    info
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pyramid_projection_is_the_closest_point_of_the_diamond() {
        let (x, y) = project(3.0, 1.0, 2.0, FrictionModel::Pyramid);
        assert!((x - 2.0).abs() < 1e-12 && (y - 0.0).abs() < 1e-12);
        let (x, y) = project(1.5, -1.0, 2.0, FrictionModel::Pyramid);
        assert!((x - 1.25).abs() < 1e-12 && (y + 0.75).abs() < 1e-12);
        let (x, y) = project(0.5, 0.5, 2.0, FrictionModel::Pyramid);
        assert_eq!((x, y), (0.5, 0.5));
        let (x, y) = project(3.0, 4.0, 1.0, FrictionModel::Cone);
        assert!((x - 0.6).abs() < 1e-12 && (y - 0.8).abs() < 1e-12);
    }

    #[test]
    fn a_single_point_mass_sticks_or_slides() {
        // A unit point mass: A = I. It approaches the ground at 1 m/s with 2 m/s sideways.
        let a = DMatrix::identity(3, 3);
        let c = [-1.0, 2.0, 0.0];
        for (mu, slide) in [(3.0, 0.0), (0.5, 1.5)] {
            let mut p = [0.0; 3];
            let info = solve_pgs(&a, 3, &c, &[mu], &mut p, &PgsSettings::default());
            assert!(info.converged);
            // The normal impulse stops the approach; friction takes min(2, μ·1) off the slip.
            assert!((p[0] - 1.0).abs() < 1e-9);
            assert!(
                (c[1] + p[1] - slide).abs() < 1e-9,
                "mu {mu}: slip {}",
                c[1] + p[1]
            );
        }
        // Separating: no impulse.
        let mut p = [0.3, 0.1, 0.0];
        solve_pgs(
            &a,
            3,
            &[1.0, 2.0, 0.0],
            &[1.0],
            &mut p,
            &PgsSettings::default(),
        );
        assert_eq!(p, [0.0, 0.0, 0.0]);
    }
}
