//! The problem families of hqpbench, built from the dynamics stack, and the instance corpus.
//!
//! Families (DESIGN.md "The thesis's solvers and formulations"):
//! - [`wbc_qp`]: the chapter 3 whole-body balance QP in elastic mode;
//! - [`wbc_hqp`]: the chapter 4 hierarchical balance controller;
//! - [`plan_qp`]: the chapter 5 centroidal walking planner (P1);
//! - [`plan_hqp`]: the chapter 5 kinematic planner, one HQP per planning point.
//!
//! [`singular`] generates labelled singular and inconsistent task stacks over the thesis
//! humanoid's postures; [`corpus`] stores instances on disk and exports them for qpsolvers.
#![warn(missing_docs)]
// Assembly code indexes several arrays in step; index loops read clearer there than zips.
#![allow(clippy::needless_range_loop)]

mod analysis;
mod assembly;
pub mod contacts;
pub mod control;
pub mod corpus;
mod error;
pub mod npz;
pub mod plan_hqp;
pub mod plan_qp;
pub mod planner;
pub mod robot;
pub mod singular;
pub mod state;
pub mod wbc_hqp;
pub mod wbc_qp;

pub use analysis::{task_properties, TaskProperties};
pub use contacts::{Contact, ContactSet, Feet};
pub use error::ProblemError;
pub use state::{Posture, RobotState};
