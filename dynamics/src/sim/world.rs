//! The world a robot stands in: rigid surfaces (the ground, platforms), their pose, extent,
//! motion over time and friction coefficient.

use nalgebra::{Matrix3, Vector3};

/// How far a surface reaches around its origin, in its own tangent coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceExtent {
    /// An infinite plane (the ground).
    Unbounded,
    /// A rectangle `|x| ≤ half_x`, `|z| ≤ half_z` in the surface's local axes (a platform top).
    Rectangle {
        /// Half size along the local x axis (m).
        half_x: f64,
        /// Half size along the local z axis (m).
        half_z: f64,
    },
}

/// How a surface moves: rigid translations only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceMotion {
    /// At rest.
    Fixed,
    /// Back and forth along a world direction at constant speed, as the thesis's platforms
    /// (annex C.3: 0.4 mm per 1 ms step, turning when the platform is 0.2 m from where it
    /// started): starting at its initial pose and moving towards `+direction`, it turns at
    /// `±amplitude`, so its displacement is a triangle wave of period `4 · amplitude / speed`
    /// and its velocity alternates between `±speed`.
    Alternating {
        /// Unit direction (world).
        direction: Vector3<f64>,
        /// Speed (m/s).
        speed: f64,
        /// Largest displacement from the initial pose (m).
        amplitude: f64,
    },
}

impl SurfaceMotion {
    /// The displacement from the initial pose at time `t` (world).
    pub fn displacement(&self, t: f64) -> Vector3<f64> {
        match *self {
            SurfaceMotion::Fixed => Vector3::zeros(),
            SurfaceMotion::Alternating {
                direction,
                speed,
                amplitude,
            } => {
                if !(speed > 0.0 && amplitude > 0.0) {
                    return Vector3::zeros();
                }
                let quarter = amplitude / speed;
                let s = t.max(0.0) % (4.0 * quarter);
                let d = if s <= quarter {
                    speed * s
                } else if s <= 3.0 * quarter {
                    amplitude - speed * (s - quarter)
                } else {
                    -amplitude + speed * (s - 3.0 * quarter)
                };
                direction * d
            }
        }
    }

    /// The mean velocity over `[t, t + dt]`, the velocity a time step of length `dt` sees.
    pub fn velocity(&self, t: f64, dt: f64) -> Vector3<f64> {
        if dt <= 0.0 {
            return Vector3::zeros();
        }
        (self.displacement(t + dt) - self.displacement(t)) / dt
    }
}

/// A rigid surface: a plane (or a rectangle of it) with a pose, a motion and a friction
/// coefficient. Its local y axis is the outward normal; local x and z are the tangents t₁, t₂ of
/// the contact frames (the same convention as `problems::ContactSet::feet`: the identity rotation
/// is flat ground with normal +y, tangents +x and +z).
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Name (for reports).
    pub name: String,
    /// Origin at t = 0 (world): a point of the plane, the centre of a rectangle.
    pub origin: Vector3<f64>,
    /// Rotation from the surface's local axes to the world (columns t₁, n, t₂).
    pub rotation: Matrix3<f64>,
    /// Extent.
    pub extent: SurfaceExtent,
    /// Motion.
    pub motion: SurfaceMotion,
    /// Coulomb friction coefficient μ.
    pub mu: f64,
}

impl Surface {
    /// Flat ground at height `y` (infinite, at rest).
    pub fn ground(y: f64, mu: f64) -> Self {
        Self {
            name: "ground".into(),
            origin: Vector3::new(0.0, y, 0.0),
            rotation: Matrix3::identity(),
            extent: SurfaceExtent::Unbounded,
            motion: SurfaceMotion::Fixed,
            mu,
        }
    }

    /// Unit normal (world).
    pub fn normal(&self) -> Vector3<f64> {
        self.rotation.column(1).into()
    }

    /// Origin at time `t`.
    pub fn origin_at(&self, t: f64) -> Vector3<f64> {
        self.origin + self.motion.displacement(t)
    }

    /// Coordinates of the world point `p` in the surface's local frame at time `t` (local y is
    /// the signed distance to the plane).
    pub fn local(&self, p: &Vector3<f64>, t: f64) -> Vector3<f64> {
        self.rotation.transpose() * (p - self.origin_at(t))
    }

    /// Whether the local point `l` lies over the surface's extent.
    pub fn covers(&self, l: &Vector3<f64>) -> bool {
        match self.extent {
            SurfaceExtent::Unbounded => true,
            SurfaceExtent::Rectangle { half_x, half_z } => {
                l.x.abs() <= half_x && l.z.abs() <= half_z
            }
        }
    }

    /// Checks the surface's numbers.
    pub fn validate(&self) -> Result<(), String> {
        let finite = self.origin.iter().all(|x| x.is_finite())
            && self.rotation.iter().all(|x| x.is_finite());
        if !finite {
            return Err(format!("surface '{}' has a non-finite pose", self.name));
        }
        let orth = (self.rotation.transpose() * self.rotation - Matrix3::identity())
            .abs()
            .max();
        if orth > 1e-9 || self.rotation.determinant() < 0.0 {
            return Err(format!(
                "surface '{}': the rotation is not a rotation matrix",
                self.name
            ));
        }
        if !(self.mu.is_finite() && self.mu >= 0.0) {
            return Err(format!(
                "surface '{}': friction coefficient {} must be finite and ≥ 0",
                self.name, self.mu
            ));
        }
        if let SurfaceMotion::Alternating {
            direction,
            speed,
            amplitude,
        } = self.motion
        {
            if !(direction.iter().all(|x| x.is_finite()) && (direction.norm() - 1.0).abs() < 1e-9) {
                return Err(format!(
                    "surface '{}': the motion direction must be a unit vector",
                    self.name
                ));
            }
            if !(speed.is_finite() && speed > 0.0 && amplitude.is_finite() && amplitude > 0.0) {
                return Err(format!(
                    "surface '{}': speed and amplitude must be positive",
                    self.name
                ));
            }
        }
        if let SurfaceExtent::Rectangle { half_x, half_z } = self.extent {
            if !(half_x > 0.0 && half_z > 0.0 && half_x.is_finite() && half_z.is_finite()) {
                return Err(format!(
                    "surface '{}': the rectangle's half sizes must be positive",
                    self.name
                ));
            }
        }
        Ok(())
    }
}

/// The surfaces of a simulation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct World {
    /// The surfaces; a contact point touches the highest surface under it.
    pub surfaces: Vec<Surface>,
}

impl World {
    /// A world of flat ground at height `y`.
    pub fn flat_ground(y: f64, mu: f64) -> Self {
        Self {
            surfaces: vec![Surface::ground(y, mu)],
        }
    }

    /// An empty world (free flight).
    pub fn empty() -> Self {
        Self::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_alternating_profile_is_the_thesis_triangle_wave() {
        let m = SurfaceMotion::Alternating {
            direction: Vector3::z(),
            speed: 0.4,
            amplitude: 0.2,
        };
        let at = |t: f64| m.displacement(t).z;
        assert!((at(0.25) - 0.1).abs() < 1e-12);
        assert!((at(0.5) - 0.2).abs() < 1e-12);
        assert!((at(1.0) - 0.0).abs() < 1e-12);
        assert!((at(1.5) + 0.2).abs() < 1e-12);
        assert!((at(2.25) - 0.1).abs() < 1e-12);
        assert!((m.velocity(0.1, 1e-3).z - 0.4).abs() < 1e-9);
        assert!((m.velocity(0.7, 1e-3).z + 0.4).abs() < 1e-9);
        // Over the step that contains the turn the mean velocity is in between.
        assert!(m.velocity(0.4995, 1e-3).z.abs() < 1e-9);
    }
}
