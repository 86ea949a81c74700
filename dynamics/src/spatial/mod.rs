//! Spatial algebra (thesis 2.2–2.3, annex B) on nalgebra: motion and force vectors
//! `[angular; linear]` (Featherstone), their cross products × and ×*, rigid transforms with their
//! actions on motions, forces and inertias, Ad and Ad*, the exponential maps, and rotations.

mod force;
mod inertia;
mod motion;
mod rotation;
mod transform;

pub use force::Force;
pub use inertia::Inertia;
pub use motion::Motion;
pub use rotation::{
    axis_angle, quat_exp, quat_from_matrix, quat_log, quat_mul, quat_to_matrix, rot_x, rot_y,
    rot_z, rpy_to_matrix, skew, so3_exp, so3_log,
};
pub use transform::SE3;

#[cfg(test)]
mod tests;
