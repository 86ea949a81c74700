//! Robots with feet for the closed-loop scenarios: the thesis humanoid (built in) or a URDF robot
//! named by a small JSON description (`robots/talos.json`, `robots/g1.json`).
//!
//! A description names the URDF (a path relative to the description's folder), the two feet —
//! each a frame of the URDF (a link) and the contact points on its sole in that frame's
//! coordinates — the frame that the scenarios push, the nominal posture (joint angles by name;
//! joints not named stay at 0) and, optionally, a scale of the scenarios' pushes:
//!
//! ```json
//! {
//!   "name": "talos",
//!   "urdf": "../dynamics/data/urdf/example-robot-data/talos_data/robots/talos_reduced.urdf",
//!   "feet": [
//!     { "frame": "right_sole_link", "points": [[0.1, 0.069, 0.0], [0.1, -0.069, 0.0],
//!                                              [-0.11, 0.069, 0.0], [-0.11, -0.069, 0.0]] },
//!     { "frame": "left_sole_link", "points": [...] }
//!   ],
//!   "push": { "frame": "torso_2_link", "point": [0.0, 0.0, 0.2], "scale": 1.0 },
//!   "posture": { "leg_left_4_joint": 0.859, ... }
//! }
//! ```
//!
//! Conventions: foot 1 is the stance foot of the single-leg scenarios (the thesis's foot at
//! x = −0.2 m: for a URDF robot, whose left is the world's +x, the right foot); its points are
//! named `foot1_0`, `foot1_1`, … in the model, foot 2's `foot2_…`, which is what
//! [`crate::ContactSet::feet`] looks for. The URDF robot stands up in the thesis's y-up world by
//! the loader's upright base orientation ([`dynamics::urdf`]), so the base's upward axis is its
//! z axis ([`Robot::base_up`]), where the thesis humanoid's is y. Every frame, joint and number
//! is checked when the description is loaded, and an error names what is missing or wrong.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dynamics::nalgebra::{DVector, Vector3};
use dynamics::Model;
use serde::{Deserialize, Serialize};

use crate::ProblemError;

/// One foot of a description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootDescription {
    /// A frame (URDF link) of the foot.
    pub frame: String,
    /// The contact points on the sole, in the frame's coordinates (m).
    pub points: Vec<[f64; 3]>,
}

/// Where and how hard the scenarios push.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushDescription {
    /// The frame pushed (the thesis pushes its torso).
    pub frame: String,
    /// The point pushed, in the frame's coordinates (m).
    pub point: [f64; 3],
    /// Factor on the scenarios' push forces (default 1: the thesis's forces).
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

/// A robot description file (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// Name (reports).
    pub name: String,
    /// The URDF file, relative to the description's folder.
    pub urdf: PathBuf,
    /// Foot 1 (the single-leg stance foot) and foot 2.
    pub feet: [FootDescription; 2],
    /// The push of the scenarios.
    pub push: PushDescription,
    /// Nominal joint angles by joint name (rad); the others are 0.
    #[serde(default)]
    pub posture: BTreeMap<String, f64>,
    /// Where the description came from, and its licence (free text, for the reports).
    #[serde(default)]
    pub source: String,
}

/// A robot ready for the scenarios.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Name.
    pub name: String,
    /// The model, with the feet's contact points.
    pub model: Model,
    /// The bodies of foot 1 and foot 2.
    pub feet: [usize; 2],
    /// The body pushed.
    pub push_body: usize,
    /// The point pushed (body coordinates).
    pub push_point: Vector3<f64>,
    /// Factor on the scenarios' push forces.
    pub push_scale: f64,
    /// The nominal configuration (base upright, the nominal joint angles).
    pub nominal: DVector<f64>,
    /// The base's axis (base coordinates) that points up when the robot stands upright.
    pub base_up: Vector3<f64>,
    /// Whether this is the thesis humanoid (its scenarios use its joint names).
    pub thesis: bool,
}

impl Robot {
    /// The thesis humanoid ([`dynamics::sample_models::thesis_humanoid`]).
    pub fn thesis() -> Self {
        Self::thesis_from(dynamics::sample_models::thesis_humanoid())
            .expect("the thesis humanoid has its feet and torso")
    }

    /// A model with the thesis humanoid's bodies (`foot1`, `foot2`, `torso`) and contact
    /// points, as the thesis's scenarios use it: pushed at (0, 0.3, 0) on the torso, its
    /// initial posture the nominal one, y its base's upward axis.
    pub fn thesis_from(model: Model) -> Result<Self, ProblemError> {
        Ok(Self {
            name: model.name().to_string(),
            feet: [model.body_index("foot1")?, model.body_index("foot2")?],
            push_body: model.body_index("torso")?,
            push_point: Vector3::new(0.0, 0.3, 0.0),
            push_scale: 1.0,
            nominal: dynamics::initial_posture(&model),
            base_up: Vector3::y(),
            thesis: true,
            model,
        })
    }

    /// Loads the description at `path` and its URDF.
    pub fn load(path: &Path) -> Result<Self, ProblemError> {
        let text = std::fs::read_to_string(path).map_err(|source| ProblemError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let desc: RobotDescription =
            serde_json::from_str(&text).map_err(|e| ProblemError::Corrupt {
                path: path.display().to_string(),
                reason: format!("not a robot description: {e}"),
            })?;
        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        Self::from_description(&desc, dir).map_err(|e| match e {
            ProblemError::Invalid(why) => ProblemError::Corrupt {
                path: path.display().to_string(),
                reason: why,
            },
            other => other,
        })
    }

    /// The robot of `desc`, its URDF path taken relative to `dir`.
    pub fn from_description(desc: &RobotDescription, dir: &Path) -> Result<Self, ProblemError> {
        let urdf = dir.join(&desc.urdf);
        let mut model = dynamics::urdf::load(&urdf).map_err(|e| {
            ProblemError::invalid(format!("robot {}: URDF {}: {e}", desc.name, urdf.display()))
        })?;
        let frame_body = |model: &Model, frame: &str, what: &str| -> Result<usize, ProblemError> {
            model.frame(frame).map(|f| f.body).map_err(|_| {
                ProblemError::invalid(format!(
                    "robot {}: {what} names the frame {frame:?}, which {} does not have",
                    desc.name,
                    urdf.display()
                ))
            })
        };
        let mut feet = [0usize; 2];
        for (k, foot) in desc.feet.iter().enumerate() {
            feet[k] = frame_body(&model, &foot.frame, &format!("foot {}", k + 1))?;
            if foot.points.len() < 3 {
                return Err(ProblemError::invalid(format!(
                    "robot {}: foot {} needs at least 3 contact points, not {}",
                    desc.name,
                    k + 1,
                    foot.points.len()
                )));
            }
            for (i, p) in foot.points.iter().enumerate() {
                let name = format!("foot{}_{i}", k + 1);
                model = model
                    .with_contact_point(&name, &foot.frame, Vector3::from(*p))
                    .map_err(|e| {
                        ProblemError::invalid(format!("robot {}: {name}: {e}", desc.name))
                    })?;
            }
        }
        if feet[0] == feet[1] {
            return Err(ProblemError::invalid(format!(
                "robot {}: both feet are on the body {}",
                desc.name,
                model.bodies()[feet[0]].name
            )));
        }
        let push = model.frame(&desc.push.frame).cloned().map_err(|_| {
            ProblemError::invalid(format!(
                "robot {}: the push names the frame {:?}, which {} does not have",
                desc.name,
                desc.push.frame,
                urdf.display()
            ))
        })?;
        let point = Vector3::from(desc.push.point);
        let finite = point.iter().all(|v| v.is_finite());
        if !(finite && desc.push.scale.is_finite() && desc.push.scale >= 0.0) {
            return Err(ProblemError::invalid(format!(
                "robot {}: the push point must be finite and its scale non-negative",
                desc.name
            )));
        }
        let mut nominal = dynamics::initial_posture(&model);
        for (joint, &angle) in &desc.posture {
            let b = model
                .bodies()
                .iter()
                .find(|b| &b.joint_name == joint && b.joint.nv() == 1)
                .ok_or_else(|| {
                    ProblemError::invalid(format!(
                        "robot {}: the posture names the joint {joint:?}, which {} does not have \
                         (or not as a one-degree-of-freedom joint)",
                        desc.name,
                        urdf.display()
                    ))
                })?;
            if !angle.is_finite() {
                return Err(ProblemError::invalid(format!(
                    "robot {}: the posture's {joint} is not finite",
                    desc.name
                )));
            }
            nominal[b.idx_q] = angle;
        }
        crate::wbc_qp::check_floating(&model)?;
        Ok(Self {
            name: desc.name.clone(),
            feet,
            push_body: push.body,
            push_point: push.placement.act_point(&point),
            push_scale: desc.push.scale,
            nominal,
            base_up: Vector3::z(),
            thesis: false,
            model,
        })
    }

    /// The velocity indices of the joints between the base and `body` (root first), the base's
    /// six not included.
    pub fn chain_velocities(&self, body: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut b = Some(body);
        while let Some(i) = b {
            let bd = &self.model.bodies()[i];
            if bd.parent.is_some() && bd.joint.nv() == 1 {
                out.push(bd.idx_v);
            }
            b = bd.parent;
        }
        out.reverse();
        out
    }
}
