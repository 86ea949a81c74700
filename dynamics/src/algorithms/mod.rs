//! The algorithms, one per file; each is a free function `f(&Model, &mut Data, …)` that fills
//! documented fields of `Data` and never allocates.

pub(crate) mod aba;
pub(crate) mod centroidal;
pub(crate) mod com;
pub(crate) mod crba;
pub(crate) mod jacobians;
pub(crate) mod kinematics;
pub(crate) mod rnea;

pub use aba::aba;
pub use centroidal::{
    centroidal_bias_reference, centroidal_dynamics, centroidal_momentum, centroidal_momentum_matrix,
};
pub use com::{com, com_jacobian, com_velocity};
pub use crba::crba;
pub use jacobians::{
    contact_kinematics, frame_bias_acceleration, frame_jacobian, frame_velocity,
    point_bias_acceleration, point_jacobian, point_position, point_velocity, ReferenceFrame,
};
pub use kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
};
pub use rnea::{nonlinear_effects, rnea, rnea_with_gravity};
