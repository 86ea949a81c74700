//! External forces on a body over a time interval (the scenarios' pushes).

use nalgebra::{Matrix3, Vector3};

use crate::spatial::Force;

/// A constant force on a point of a body during `[start, start + duration)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce {
    /// Body index in the model.
    pub body: usize,
    /// Point of application, body-frame coordinates.
    pub point: Vector3<f64>,
    /// Force, world coordinates (N).
    pub force: Vector3<f64>,
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
}

impl ExternalForce {
    /// Whether the force acts during the step that starts at `t` (of length `dt`): the steps
    /// whose start lies in `[start, start + duration)`, up to half a step of rounding, so that
    /// a push of 80 ms at 1 ms steps acts on exactly 80 steps.
    pub fn active(&self, t: f64, dt: f64) -> bool {
        let s = t + 0.5 * dt;
        s >= self.start && s < self.start + self.duration
    }

    /// The force as a spatial force in the body frame (moment about the body origin), given the
    /// body's rotation in the world.
    pub fn body_force(&self, rotation: &Matrix3<f64>) -> Force {
        let f = rotation.transpose() * self.force;
        Force::at_point(&self.point, &f)
    }

    /// Impulse over the whole interval (N·s).
    pub fn impulse(&self) -> Vector3<f64> {
        self.force * self.duration
    }
}
