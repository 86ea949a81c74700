//! Spatial motion vectors (elements of M⁶ ≅ se(3)), thesis (2.19): `[ω; v]`.

use super::rotation::skew;
use super::Force;
use nalgebra::{Matrix6, Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial motion vector `[ω; v]` (velocity, acceleration or a motion-subspace column), thesis
/// (2.19): `angular` = ω, `linear` = v, the velocity of the point at the frame's origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Angular part ω.
    pub angular: Vector3<f64>,
    /// Linear part v (at the origin of the frame the vector is expressed in).
    pub linear: Vector3<f64>,
}

impl Motion {
    /// `[angular; linear]`.
    #[inline]
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// From a 6-vector `[ω; v]`.
    #[inline]
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Self::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        )
    }

    /// From a slice of six numbers `[ω; v]`; `None` unless `x.len() == 6`.
    #[inline]
    pub fn from_slice(x: &[f64]) -> Option<Self> {
        if x.len() != 6 {
            return None;
        }
        Some(Self::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        ))
    }

    /// As a 6-vector `[ω; v]`.
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }

    /// The spatial cross product `self × m` (2.27a, 2.28a): `[ω × ω_m; v × ω_m + ω × v_m]`.
    /// It is also the Lie bracket `ad_self(m)` of (2.47).
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.angular),
            self.linear.cross(&m.angular) + self.angular.cross(&m.linear),
        )
    }

    /// The dual cross product `self ×* f` (2.27b, 2.28b): `[ω × n + v × f; ω × f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            self.angular.cross(&f.linear),
        )
    }

    /// The 6×6 matrix of `self ×` (2.28a), equal to `ad_self` of (2.47).
    pub fn cross_matrix(&self) -> Matrix6<f64> {
        let w = skew(&self.angular);
        let v = skew(&self.linear);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&v);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m
    }

    /// The 6×6 matrix of `self ×*` (2.28b); it equals `−(self ×)ᵀ`.
    pub fn cross_force_matrix(&self) -> Matrix6<f64> {
        let w = skew(&self.angular);
        let v = skew(&self.linear);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m
    }

    /// The pairing `⟨self, f⟩ = ω·n + v·f` (power of the force f at the velocity self).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    /// Velocity of the point at `p` (coordinates of the frame this motion is expressed in):
    /// `v + ω × p`.
    #[inline]
    pub fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(p)
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.angular
            .iter()
            .chain(self.linear.iter())
            .all(|x| x.is_finite())
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.angular + o.angular, self.linear + o.linear)
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion::new(self.angular - o.angular, self.linear - o.linear)
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, o: Motion) {
        self.angular += o.angular;
        self.linear += o.linear;
    }
}

impl SubAssign for Motion {
    #[inline]
    fn sub_assign(&mut self, o: Motion) {
        self.angular -= o.angular;
        self.linear -= o.linear;
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion::new(-self.angular, -self.linear)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.angular * s, self.linear * s)
    }
}
