//! Spatial force vectors (elements of F⁶ ≅ se(3)*), thesis (2.23): `[n; f]`.

use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector `[n; f]` (a wrench or a momentum), thesis (2.23): `angular` = the moment
/// n about the origin of the frame it is expressed in, `linear` = the force f.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Moment about the frame's origin (or angular momentum).
    pub angular: Vector3<f64>,
    /// Linear force (or linear momentum).
    pub linear: Vector3<f64>,
}

impl Force {
    /// `[angular; linear]`.
    #[inline]
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A pure force `f` applied at the point `p` (both in the same frame): `[p × f; f]`.
    #[inline]
    pub fn at_point(p: &Vector3<f64>, f: &Vector3<f64>) -> Self {
        Self::new(p.cross(f), *f)
    }

    /// From a 6-vector `[n; f]`.
    #[inline]
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Self::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        )
    }

    /// As a 6-vector `[n; f]`.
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

    /// The same force with its moment taken about the point `p` instead of the origin:
    /// `[n − p × f; f]`.
    #[inline]
    pub fn shifted_to(&self, p: &Vector3<f64>) -> Force {
        Force::new(self.angular - p.cross(&self.linear), self.linear)
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.angular
            .iter()
            .chain(self.linear.iter())
            .all(|x| x.is_finite())
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force::new(self.angular + o.angular, self.linear + o.linear)
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force::new(self.angular - o.angular, self.linear - o.linear)
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.angular += o.angular;
        self.linear += o.linear;
    }
}

impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, o: Force) {
        self.angular -= o.angular;
        self.linear -= o.linear;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force::new(-self.angular, -self.linear)
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force::new(self.angular * s, self.linear * s)
    }
}
