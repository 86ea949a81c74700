//! Robot states and the named postures the singular-stack generator sweeps.

use dynamics::nalgebra::DVector;
use dynamics::{initial_posture, validate_configuration, validate_velocity, Model};
use serde::{Deserialize, Serialize};
use solvers::random::Rng;

use crate::contacts::Feet;
use crate::ProblemError;

/// A configuration and velocity, in the dynamics crate's conventions (q: base position,
/// quaternion w x y z, joint angles; v: base twist in base coordinates, joint rates).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Configuration (nq).
    pub q: Vec<f64>,
    /// Velocity (nv).
    pub v: Vec<f64>,
}

impl RobotState {
    /// A state, checked against the model (sizes, finite values, unit quaternion).
    pub fn new(model: &Model, q: Vec<f64>, v: Vec<f64>) -> Result<Self, ProblemError> {
        let s = Self { q, v };
        s.validate(model)?;
        Ok(s)
    }

    /// The thesis's initial posture at rest.
    pub fn initial(model: &Model) -> Self {
        Self {
            q: initial_posture(model).as_slice().to_vec(),
            v: vec![0.0; model.nv()],
        }
    }

    /// Checks the state against the model.
    pub fn validate(&self, model: &Model) -> Result<(), ProblemError> {
        validate_configuration(model, &DVector::from_column_slice(&self.q))?;
        validate_velocity(model, &DVector::from_column_slice(&self.v))?;
        Ok(())
    }

    /// Joint angles (q after the 7 base coordinates of a floating base).
    pub fn joint_angles(&self) -> &[f64] {
        &self.q[7..]
    }

    /// Joint rates (v after the 6 base coordinates).
    pub fn joint_rates(&self) -> &[f64] {
        &self.v[6..]
    }
}

/// Postures of the singular-stack sweep (DESIGN.md "Singular task stacks").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Posture {
    /// Annex C.2's initial posture on both feet.
    NominalDoubleSupport,
    /// The initial posture on foot 1, leg 2's knee bent further.
    SingleSupport,
    /// Hips, knees and ankles straight: the legs' kinematic singularity.
    StraightKnees,
    /// Hips and ankles −1.2, knees 2.4.
    DeepCrouch,
    /// Shoulders raised (x angle −2.5), elbows straight.
    ArmsRaised,
}

impl Posture {
    /// All postures, in sweep order.
    pub const ALL: [Posture; 5] = [
        Self::NominalDoubleSupport,
        Self::SingleSupport,
        Self::StraightKnees,
        Self::DeepCrouch,
        Self::ArmsRaised,
    ];

    /// Name used in corpus files.
    pub fn name(self) -> &'static str {
        match self {
            Self::NominalDoubleSupport => "nominal-double-support",
            Self::SingleSupport => "single-support",
            Self::StraightKnees => "straight-knees",
            Self::DeepCrouch => "deep-crouch",
            Self::ArmsRaised => "arms-raised",
        }
    }

    /// The feet in contact in this posture.
    pub fn feet(self) -> Feet {
        match self {
            Self::SingleSupport => Feet::Foot1,
            _ => Feet::Both,
        }
    }

    /// The configuration of this posture (base at the origin, upright; joints set by name on
    /// the thesis humanoid, unknown names left at the initial posture).
    pub fn configuration(self, model: &Model) -> DVector<f64> {
        let mut q = initial_posture(model);
        let mut set = |name: &str, value: f64| {
            if let Some(b) = model
                .bodies()
                .iter()
                .find(|b| b.joint_name == name && b.joint.nv() == 1)
            {
                q[b.idx_q] = value;
            }
        };
        match self {
            Self::NominalDoubleSupport => {}
            Self::SingleSupport => {
                set("hip2_x", -1.0);
                set("knee2", 1.8);
            }
            Self::StraightKnees => {
                for leg in ["1", "2"] {
                    set(&format!("hip{leg}_x"), 0.0);
                    set(&format!("knee{leg}"), 0.0);
                    set(&format!("ankle{leg}_x"), 0.0);
                }
            }
            Self::DeepCrouch => {
                for leg in ["1", "2"] {
                    set(&format!("hip{leg}_x"), -1.2);
                    set(&format!("knee{leg}"), 2.4);
                    set(&format!("ankle{leg}_x"), -1.2);
                }
            }
            Self::ArmsRaised => {
                for arm in ["1", "2"] {
                    set(&format!("shoulder{arm}_x"), -2.5);
                    set(&format!("elbow{arm}"), 0.0);
                }
            }
        }
        q
    }

    /// The posture at rest, or, with `sigma > 0`, with its joint angles and all velocities
    /// perturbed by seeded N(0, σ²) noise (σ rad, σ rad/s).
    pub fn state(self, model: &Model, sigma: f64, rng: &mut Rng) -> RobotState {
        let mut q = self.configuration(model);
        let mut v = vec![0.0; model.nv()];
        if sigma > 0.0 {
            for b in model.bodies().iter().filter(|b| b.joint.nv() == 1) {
                q[b.idx_q] += sigma * rng.normal();
            }
            v.iter_mut().for_each(|x| *x = sigma * rng.normal());
        }
        RobotState {
            q: q.as_slice().to_vec(),
            v,
        }
    }
}
