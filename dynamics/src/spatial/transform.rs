//! Rigid transforms SE(3) (2.39) and their actions on points, motions (2.20–2.22), forces
//! (2.24–2.26) and inertias; the adjoint maps Ad and Ad* (2.42–2.45); the exponential (2.51).

use super::rotation::{axis_angle, skew, so3_exp, so3_log};
use super::{Force, Inertia, Motion};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3};
use std::ops::Mul;

/// A rigid transform `T = [R p; 0 1]` ∈ SE(3) (2.39), read as the pose of a frame B in a frame A
/// (Pinocchio's `aMb`): a point with coordinates `x_B` in B has coordinates `x_A = R x_B + p` in A.
///
/// Relation to the thesis's notation: the motion transform from B to A is
/// `ᴬX_B = [R 0; p×R R]` = [`SE3::action_matrix`] = `Ad_T` (2.43); the thesis's `ᴮX_A` of (2.21)
/// is its inverse `[Rᵀ 0; −(Rᵀp)×Rᵀ Rᵀ]` (its "p" is B's origin in B coordinates, `Rᵀp` here).
/// The force transform from B to A is `ᴬX_B* = [R p×R; 0 R]` = [`SE3::dual_action_matrix`] and
/// `Ad*_T` of (2.45) is `Ad_Tᵀ`, which maps forces from A to B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SE3 {
    /// Rotation R: columns are B's axes in A coordinates.
    pub rotation: Matrix3<f64>,
    /// Translation p: B's origin in A coordinates.
    pub translation: Vector3<f64>,
}

impl Default for SE3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl SE3 {
    /// `[R p; 0 1]`.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self::new(Matrix3::identity(), Vector3::zeros())
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(p: Vector3<f64>) -> Self {
        Self::new(Matrix3::identity(), p)
    }

    /// A pure rotation.
    #[inline]
    pub fn from_rotation(r: Matrix3<f64>) -> Self {
        Self::new(r, Vector3::zeros())
    }

    /// The 4×4 homogeneous matrix (2.39).
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// The inverse transform `[Rᵀ −Rᵀp; 0 1]` (the pose of A in B).
    #[inline]
    pub fn inverse(&self) -> SE3 {
        let rt = self.rotation.transpose();
        SE3::new(rt, -(rt * self.translation))
    }

    /// Point coordinates from B to A: `R x + p`.
    #[inline]
    pub fn act_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * x + self.translation
    }

    /// Point coordinates from A to B: `Rᵀ (x − p)`.
    #[inline]
    pub fn inv_act_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(x - self.translation))
    }

    /// Motion from B to A coordinates, `ᴬX_B m = Ad_T m` (2.43): `[R ω; R v + p × R ω]`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion::new(w, self.rotation * m.linear + self.translation.cross(&w))
    }

    /// Motion from A to B coordinates, `ᴮX_A m` (2.20–2.22): `[Rᵀ ω; Rᵀ (v − p × ω)]`.
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            self.rotation.tr_mul(&m.angular),
            self.rotation
                .tr_mul(&(m.linear - self.translation.cross(&m.angular))),
        )
    }

    /// Force from B to A coordinates, `ᴬX_B* f`: `[R n + p × R f; R f]`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force::new(
            self.rotation * f.angular + self.translation.cross(&lin),
            lin,
        )
    }

    /// Force from A to B coordinates, `ᴮX_A* f = Ad*_T f` (2.24–2.26, 2.45): `[Rᵀ (n − p × f); Rᵀ f]`.
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        Force::new(
            self.rotation
                .tr_mul(&(f.angular - self.translation.cross(&f.linear))),
            self.rotation.tr_mul(&f.linear),
        )
    }

    /// Inertia from B to A coordinates, `ᴬX_B* I ᴮX_A`: mass unchanged, first moment `R h + m p`,
    /// rotational inertia about A's origin `R Ī Rᵀ − h'×p× − p×h'× − m p×p×` with `h' = R h`.
    /// Linear in the inertia, so it also transports inertia rates (zero mass) exactly.
    #[inline]
    pub fn act_inertia(&self, inertia: &Inertia) -> Inertia {
        let r = &self.rotation;
        let hr = r * inertia.h;
        let rot = r * inertia.rotational * r.transpose();
        Inertia {
            mass: inertia.mass,
            h: hr + self.translation * inertia.mass,
            rotational: shift_rotational(&rot, &hr, inertia.mass, &self.translation),
        }
    }

    /// Inertia from A to B coordinates, `ᴮX_A* I ᴬX_B` (the inverse of [`SE3::act_inertia`]).
    #[inline]
    pub fn inv_act_inertia(&self, inertia: &Inertia) -> Inertia {
        // Shift to B's origin in A axes (translation −p), then rotate by Rᵀ.
        let m = inertia.mass;
        let minus_p = -self.translation;
        let rot_a = shift_rotational(&inertia.rotational, &inertia.h, m, &minus_p);
        let h_a = inertia.h + minus_p * m;
        let r = &self.rotation;
        Inertia {
            mass: m,
            h: r.tr_mul(&h_a),
            rotational: r.transpose() * rot_a * r,
        }
    }

    /// The 6×6 motion transform `ᴬX_B = [R 0; p×R R] = Ad_T` (2.43).
    pub fn action_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let pr = skew(&self.translation) * self.rotation;
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&pr);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        m
    }

    /// The 6×6 force transform `ᴬX_B* = [R p×R; 0 R]`, equal to `(ᴮX_A)ᵀ` (2.25).
    pub fn dual_action_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let pr = skew(&self.translation) * self.rotation;
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&pr);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        m
    }

    /// The adjoint `Ad_T` (2.42–2.43) as a 6×6 matrix: `Ad_T(h) = T h T⁻¹` for h ∈ se(3).
    pub fn adjoint(&self) -> Matrix6<f64> {
        self.action_matrix()
    }

    /// The dual adjoint `Ad*_T = Ad_Tᵀ` (2.44–2.45) as a 6×6 matrix; it maps forces from A to B
    /// coordinates, like [`SE3::inv_act_force`].
    pub fn coadjoint(&self) -> Matrix6<f64> {
        self.action_matrix().transpose()
    }

    /// The exponential of se(3): the transform reached after unit time under the constant body
    /// twist `xi = [ω; v]`: `[exp(ω×)  V v; 0 1]`, `V = I + (1−cos θ)/θ² ω× + (θ−sin θ)/θ³ ω×²`.
    pub fn exp(xi: &Motion) -> SE3 {
        let w = &xi.angular;
        let theta2 = w.norm_squared();
        let k = skew(w);
        let (b, c) = if theta2 < 1e-12 {
            (0.5 - theta2 / 24.0, 1.0 / 6.0 - theta2 / 120.0)
        } else {
            let theta = theta2.sqrt();
            (
                (1.0 - theta.cos()) / theta2,
                (theta - theta.sin()) / (theta2 * theta),
            )
        };
        let v = Matrix3::identity() + k * b + k * k * c;
        SE3::new(so3_exp(w), v * xi.linear)
    }

    /// The logarithm of SE(3), the inverse of [`SE3::exp`] for rotations below π.
    pub fn log(&self) -> Motion {
        let w = so3_log(&self.rotation);
        let theta2 = w.norm_squared();
        let k = skew(&w);
        let d = if theta2 < 1e-12 {
            1.0 / 12.0 + theta2 / 720.0
        } else {
            let theta = theta2.sqrt();
            (1.0 - theta * theta.sin() / (2.0 * (1.0 - theta.cos()))) / theta2
        };
        let vinv = Matrix3::identity() - k * 0.5 + k * k * d;
        Motion::new(w, vinv * self.translation)
    }

    /// The exponential `e^{S q}` (2.51) of a revolute joint of unit `axis` through the origin,
    /// `S = [axis; 0]`: a pure rotation by `q` about `axis`.
    #[inline]
    pub fn revolute_exp(axis: &Vector3<f64>, q: f64) -> SE3 {
        SE3::from_rotation(axis_angle(axis, q))
    }
}

/// Parallel-axis shift of a rotational inertia to a new origin, valid also for zero mass.
///
/// `rot`, `h` and `m` describe a body about an origin O (rotational inertia about O, first moment
/// `h = m c` from O); the result is the rotational inertia about the point O − p, in the same
/// axes: `rot − h×p× − p×h× − m p×p×` (from `x' = x + p` for every mass element).
#[inline]
fn shift_rotational(
    rot: &Matrix3<f64>,
    h: &Vector3<f64>,
    m: f64,
    p: &Vector3<f64>,
) -> Matrix3<f64> {
    // −h×p× − p×h× − m p×p× = 2 (p·g) I − p gᵀ − g pᵀ with g = h + m p / 2
    // (from a×b× = b aᵀ − (a·b) I).
    let g = h + p * (0.5 * m);
    let pg = p * g.transpose();
    let mut out = rot - pg - pg.transpose();
    let d = 2.0 * p.dot(&g);
    out[(0, 0)] += d;
    out[(1, 1)] += d;
    out[(2, 2)] += d;
    out
}

impl Mul for SE3 {
    type Output = SE3;
    /// Composition `aMb * bMc = aMc`.
    #[inline]
    fn mul(self, o: SE3) -> SE3 {
        SE3::new(
            self.rotation * o.rotation,
            self.rotation * o.translation + self.translation,
        )
    }
}
