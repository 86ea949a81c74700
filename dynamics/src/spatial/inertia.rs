//! Spatial inertia (2.29–2.31) in its ten-parameter form, and its rate of change.

use super::rotation::skew;
use super::{Force, Motion};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::{Add, AddAssign};

/// A spatial inertia about the origin O of the frame it is expressed in (2.30):
///
/// `I_O = [Ī_O  h×; h×ᵀ  m 1]` with `h = m c` (c the centre of mass) and
/// `Ī_O = Ī_C + m c× c×ᵀ` the rotational inertia about O.
///
/// The same type also holds inertia *rates* `İ = v×* I − I v×` (see [`Inertia::variation`]), which
/// have zero mass; every operation here is linear in (m, h, Ī_O) so it applies to both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass m (kg).
    pub mass: f64,
    /// First moment of mass `h = m c` about O (kg·m).
    pub h: Vector3<f64>,
    /// Rotational inertia `Ī_O` about O (kg·m²), symmetric.
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// The zero inertia (a massless body).
    #[inline]
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            h: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// From the mass, the centre of mass `com` and the rotational inertia `inertia_com` about the
    /// centre of mass in the frame's axes, by (2.30).
    pub fn from_mass_com_inertia(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        let cx = skew(&com);
        Self {
            mass,
            h: com * mass,
            rotational: inertia_com - cx * cx * mass,
        }
    }

    /// The thesis's link model (annex C.2): a solid cylinder of mass `mass`, radius `radius` and
    /// height `height` along the y axis, centred at `com`:
    /// `Ixx = Izz = m (3r² + h²)/12`, `Iyy = m r²/2` about the centre of mass.
    pub fn cylinder_y(mass: f64, radius: f64, height: f64, com: Vector3<f64>) -> Self {
        let ixx = mass * (3.0 * radius * radius + height * height) / 12.0;
        let iyy = 0.5 * mass * radius * radius;
        Self::from_mass_com_inertia(
            mass,
            com,
            Matrix3::from_diagonal(&Vector3::new(ixx, iyy, ixx)),
        )
    }

    /// The centre of mass `h/m`, or the origin for a massless body.
    #[inline]
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass, `Ī_O + m c×c×` (zero mass: `Ī_O`).
    pub fn inertia_about_com(&self) -> Matrix3<f64> {
        if self.mass > 0.0 {
            let cx = skew(&(self.h / self.mass));
            self.rotational + cx * cx * self.mass
        } else {
            self.rotational
        }
    }

    /// Momentum `I v` (2.29): `[Ī_O ω + h × v; m v − h × ω]`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force::new(
            self.rotational * v.angular + self.h.cross(&v.linear),
            v.linear * self.mass - self.h.cross(&v.angular),
        )
    }

    /// Momentum of a pure rotation `[ω; 0]`: `[Ī_O ω; −h × ω]` (cheaper than
    /// [`Inertia::mul_motion`]).
    #[inline]
    pub fn mul_angular(&self, w: &Vector3<f64>) -> Force {
        Force::new(self.rotational * w, w.cross(&self.h))
    }

    /// The rate of change `v×* I − I v×` (4.15b) of this inertia's coordinates in a frame relative
    /// to which the body moves with spatial velocity `v` (expressed in that same frame). Zero mass;
    /// first moment `ω × h + m v_lin`; rotational part `ω×Ī − Īω× − v_lin×h× − h×v_lin×`.
    #[inline]
    pub fn variation(&self, v: &Motion) -> Inertia {
        let w = &v.angular;
        let u = &v.linear;
        let wx = skew(w);
        let wi = wx * self.rotational;
        // ω×Ī − Īω× = wi + wiᵀ (Ī symmetric, ω× skew).
        let mut rot = wi + wi.transpose();
        let mut h = w.cross(&self.h);
        // The linear terms vanish for a pure rotation (every revolute joint velocity).
        if *u != Vector3::zeros() {
            // −(u×h× + h×u×) = 2 (u·h) I − h uᵀ − u hᵀ.
            let uh = u.dot(&self.h);
            for i in 0..3 {
                for j in 0..3 {
                    rot[(i, j)] -= self.h[i] * u[j] + u[i] * self.h[j];
                }
                rot[(i, i)] += 2.0 * uh;
            }
            h += u * self.mass;
        }
        Inertia {
            mass: 0.0,
            h,
            rotational: rot,
        }
    }

    /// The 6×6 matrix (2.30).
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let hx = skew(&self.h);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        m
    }

    /// Kinetic energy `½ vᵀ I v` of a body with this inertia moving at `v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

impl Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            rotational: self.rotational + o.rotational,
        }
    }
}

impl AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.rotational += o.rotational;
    }
}
