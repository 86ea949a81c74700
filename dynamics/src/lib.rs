//! Rigid-body dynamics for hqpbench: spatial algebra, robot models and the kinematics,
//! dynamics and centroidal-momentum algorithms that generate every problem of the suite.
//!
//! The conventions are those of DESIGN.md and of the thesis ("Caminata bípeda mediante planeación
//! y control de cuerpo completo", Rojas Rodríguez 2020), whose equation numbers the documentation
//! cites:
//!
//! - world y up, gravity (0, −9.81, 0), walking along +z, x lateral;
//! - spatial vectors `[angular; linear]` (Featherstone), motions [`Motion`] and forces [`Force`];
//! - `q = [base position (3); quaternion w, x, y, z (4); joint coordinates]` (angles of revolute,
//!   displacements of prismatic joints), nq = nv + 1;
//!   `v = [base spatial velocity [ω; v] in base coordinates (6); joint rates]`, in model order;
//! - rows of the centroidal momentum matrix A_G are `[angular; linear]` momentum about the centre
//!   of mass, in world axes: `h_G = A_G v`, `ḣ_G = A_G v̇ + b_G`, `b_G = Ȧ_G v` (4.9–4.10);
//! - point positions, Jacobians and J̇q̇ are in world coordinates (3 rows per point).
//!
//! The design follows Pinocchio's Model / Data split: an immutable [`Model`], a [`Data`] made once
//! from it by [`Data::new`] that holds every buffer, and algorithms as free functions that fill
//! documented fields of `Data` and never allocate:
//!
//! ```
//! use dynamics::{sample_models, Data, rnea, crba, centroidal_dynamics, initial_posture};
//! let model = sample_models::thesis_humanoid();
//! let mut data = Data::new(&model);
//! let q = initial_posture(&model);
//! let v = nalgebra::DVector::zeros(model.nv());
//! let a = nalgebra::DVector::zeros(model.nv());
//! let tau = rnea(&model, &mut data, &q, &v, &a, None)?.clone();
//! let m = crba(&model, &mut data, &q)?;
//! assert_eq!(m.nrows(), 24);
//! let (ag, bg) = centroidal_dynamics(&model, &mut data, &q, &v)?;
//! assert_eq!(ag.shape(), (6, 24));
//! assert!(bg.norm() == 0.0 && tau.len() == 24);
//! # Ok::<(), dynamics::ModelError>(())
//! ```
//!
//! # The API at a glance
//!
//! | need | call | fills / returns |
//! | --- | --- | --- |
//! | poses | [`forward_kinematics`] | `data.o_m_i`, `data.li_m_i` |
//! | + velocities, drift accelerations | [`forward_kinematics_velocity`] | `data.v`, `data.a` |
//! | point on a body (contact) | [`point_position`], [`point_velocity`], [`point_jacobian`], [`point_bias_acceleration`] | world, 3 rows |
//! | all contact points stacked | [`contact_kinematics`] | `data.contact_positions`, `data.contact_jacobian`, `data.contact_bias` |
//! | body frame task (6 rows) | [`frame_jacobian`], [`frame_velocity`], [`frame_bias_acceleration`] | in a [`ReferenceFrame`] |
//! | centre of mass | [`com`], [`com_velocity`], [`com_jacobian`] | `data.com`, `data.vcom`, `data.j_com` |
//! | mass matrix M(q) | [`crba`] | `data.m` |
//! | inverse dynamics τ | [`rnea`], [`rnea_with_gravity`], [`nonlinear_effects`] | `data.tau` |
//! | forward dynamics q̈ | [`aba`] | `data.ddq` |
//! | A_G (Orin et al. 2013) | [`centroidal_momentum_matrix`], [`centroidal_momentum`] | `data.ag`, `data.hg` |
//! | A_G and b_G = Ȧ_G q̇ (thesis, O(N)) | [`centroidal_dynamics`] | `data.ag`, `data.hg`, `data.bg` |
//! | reference A_G, b_G (CRBA + RNEA) | [`centroidal_bias_reference`] | `data.ag_ref`, `data.bg_ref` |
//! | configurations | [`integrate`], [`difference`], [`initial_posture`], [`validate_configuration`] | |
//! | models | [`sample_models`], [`urdf::load`], [`ModelBuilder`] | [`Model`] |
//!
//! Vectors are passed as anything that derefs to `[f64]` (`&DVector<f64>`, `&Vec<f64>`,
//! `&[f64]`). Algorithms check sizes and return [`ModelError`] on mismatch; they do not scan
//! values (NaN in, NaN out); [`validate_configuration`] and [`validate_velocity`] do.
#![warn(missing_docs)]

mod algorithms;
mod configuration;
mod data;
mod error;
mod joint;
mod joint_transform;
mod model;
pub mod sample_models;
pub mod sim;
pub mod spatial;
pub mod urdf;

/// The linear-algebra crate of the public API (`DVector`, `DMatrix`, `Vector3`, …), re-exported so
/// that dependants use the same version.
pub use nalgebra;

pub use algorithms::*;
pub use configuration::{
    difference, initial_posture, integrate, integrate_in_place, neutral, normalize_configuration,
    random_configuration, random_velocity, validate_configuration, validate_velocity,
    QUATERNION_TOLERANCE,
};
pub use data::Data;
pub use error::ModelError;
pub use joint::{Axis, JointType};
pub use model::{Body, ContactPoint, Frame, JointLimits, Model, ModelBuilder, THESIS_GRAVITY};
pub use spatial::{Force, Inertia, Motion, SE3};
