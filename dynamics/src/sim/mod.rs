//! A contact simulator for floating-base robots: velocity-level time stepping (thesis 2.6.1,
//! (2.76)–(2.79)) with unilateral contacts and Coulomb friction solved by projected
//! Gauss–Seidel (Fig. 2.5), or the thesis's bilateral Baumgarte/CFM model (4.22).
//!
//! The contact solver is independent of the QP solvers the suite benchmarks: it lives in this
//! crate, which knows nothing of them, so a controller is never judged by the method it is
//! judged against.
//!
//! # One step (symplectic Euler, [`Simulator::step`])
//!
//! 1. Kinematics at (q, v): contact-point positions and Jacobians, external forces mapped to the
//!    bodies ([`ExternalForce`]), `τ_rnea = h(q, v) − Σ J_extᵀ f_ext` (RNEA) and M(q) (CRBA).
//! 2. The free velocity `v⁻ = v + Δt M⁻¹(Sᵀτ − τ_rnea)` (2.76a without contact impulses).
//! 3. Contacts: every model contact point near a surface of the [`World`] ([`detect_contacts`]),
//!    with its frame (n, t₁, t₂) and the surface's velocity over the step.
//! 4. Impulses p on the Delassus operator `A = J M⁻¹ Jᵀ` (2.78): [`solve_pgs`] for unilateral
//!    contacts, a regularised linear solve for the bilateral model ([`bilateral_impulses`]).
//! 5. `v⁺ = v⁻ + M⁻¹ Jᵀ p`, then `q⁺ = q ⊕ v⁺ Δt` (2.79).
//!
//! After [`Simulator::new`] a step allocates nothing (every buffer is sized for all the
//! model's contact points at once). Bad input (wrong sizes, non-finite torques) and a state that
//! stops being finite are [`SimError`] values, never panics.
//!
//! # Contact models
//!
//! - [`ContactModel::Unilateral`]: a point touches when its gap to a surface is below a margin;
//!   the normal impulse is non-negative and the point may separate; the tangential impulse lies
//!   in the friction cone (or the 4-sided pyramid of (3.15)) of the surface's μ, so that a foot
//!   can slip, tip and lift and the robot can fall. Penetration is corrected at the velocity
//!   level (Baumgarte / ERP), gaps are handled speculatively (a point only stops at the surface),
//!   restitution is zero, and a CFM term ε makes the problem strictly convex as in the soft
//!   contact (2.83).
//! - [`ContactModel::Bilateral`]: the thesis's glued contacts (4.22): chosen points are held
//!   (in all three directions, pulling as well as pushing) to anchors that move with their
//!   surface, softened by Baumgarte α and CFM β.
#![allow(clippy::needless_range_loop)]

mod bilateral;
mod contact;
mod error;
mod forces;
mod linalg;
mod pgs;
mod settings;
mod step;
mod world;

pub use bilateral::{bilateral_impulses, BilateralSettings};
pub use contact::{detect_contacts, ActiveContact};
pub use error::SimError;
pub use forces::ExternalForce;
pub use pgs::{solve_pgs, FrictionModel, PgsInfo, PgsSettings};
pub use settings::{ContactModel, SimSettings, UnilateralSettings};
pub use step::{Simulator, StepInfo};
pub use world::{Surface, SurfaceExtent, SurfaceMotion, World};
