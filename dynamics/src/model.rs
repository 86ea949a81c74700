//! The immutable kinematic-tree model and its builder.

use crate::error::ModelError;
use crate::joint::{Axis, JointType};
use crate::spatial::{Inertia, SE3};
use nalgebra::{DVector, Matrix3, Vector3};

/// Standard gravity of the thesis's world (y up): `(0, −9.81, 0)` m/s².
pub const THESIS_GRAVITY: Vector3<f64> = Vector3::new(0.0, -9.81, 0.0);

/// One body of the tree and the joint that attaches it to its parent.
#[derive(Clone, Debug)]
pub struct Body {
    /// Body (link) name.
    pub name: String,
    /// Name of the joint that attaches this body to its parent.
    pub joint_name: String,
    /// Parent body index; `None` for the root, whose parent is the world.
    pub parent: Option<usize>,
    /// The joint model.
    pub joint: JointType,
    /// Pose of the joint frame in the parent body's frame (the world for the root). The body frame
    /// equals the joint frame at zero joint angle: `ᵖᵃʳᵉⁿᵗM_body(q) = placement · e^{S q}` (2.51).
    pub placement: SE3,
    /// Spatial inertia of the body in its own frame.
    pub inertia: Inertia,
    /// First configuration index of the joint in q.
    pub idx_q: usize,
    /// First velocity index of the joint in v (the degrees of freedom of the joint are
    /// `idx_v .. idx_v + joint.nv()`).
    pub idx_v: usize,
    /// Limits of a one-degree-of-freedom joint, when the model source gives them (URDF).
    pub limits: Option<JointLimits>,
}

/// Limits of a one-degree-of-freedom joint (URDF `<limit>`); lengths in metres and forces in
/// newtons for a prismatic joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m); −∞ when unbounded.
    pub lower: f64,
    /// Highest position (rad or m); +∞ when unbounded.
    pub upper: f64,
    /// Largest effort magnitude (N·m or N).
    pub effort: f64,
    /// Largest speed (rad/s or m/s).
    pub velocity: f64,
}

/// A point fixed on a body, for example a foot contact point.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPoint {
    /// Name (e.g. `foot1_p0`).
    pub name: String,
    /// The body it is fixed to.
    pub body: usize,
    /// Its coordinates in the body frame.
    pub position: Vector3<f64>,
}

/// A named frame fixed on a body (every body is one; URDF links merged through fixed joints are
/// others).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Name.
    pub name: String,
    /// The body it is fixed to.
    pub body: usize,
    /// Its pose in the body frame.
    pub placement: SE3,
}

/// An immutable kinematic tree: bodies in topological order (every parent before its children,
/// the root first), their joints and inertias, gravity, named frames and contact points, and an
/// initial configuration. Build one with [`ModelBuilder`], the sample models or the URDF loader.
#[derive(Clone, Debug)]
pub struct Model {
    name: String,
    bodies: Vec<Body>,
    children: Vec<Vec<usize>>,
    nq: usize,
    nv: usize,
    mass: f64,
    gravity: Vector3<f64>,
    frames: Vec<Frame>,
    contact_points: Vec<ContactPoint>,
    initial_configuration: DVector<f64>,
    /// Per body: the placement's rotation is the identity (lets kinematics skip a product).
    pub(crate) placement_rot_identity: Vec<bool>,
    /// Per body: the body has zero inertia (lets the recursions skip work).
    pub(crate) massless: Vec<bool>,
}

impl Model {
    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The bodies, root first, parents before children.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Number of bodies (including massless intermediate bodies).
    pub fn nbodies(&self) -> usize {
        self.bodies.len()
    }

    /// The children of body `i`.
    pub fn children(&self, i: usize) -> &[usize] {
        &self.children[i]
    }

    /// Size of the configuration vector q.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Size of the velocity vector v (degrees of freedom).
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Total mass.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Gravity acceleration in world coordinates.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// True when the root joint is a free flyer.
    pub fn is_floating_base(&self) -> bool {
        matches!(self.bodies[0].joint, JointType::FreeFlyer)
    }

    /// Named frames (every body, then extra frames).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The contact points, in the order the contact buffers of `Data` use.
    pub fn contact_points(&self) -> &[ContactPoint] {
        &self.contact_points
    }

    /// The configuration the model is meant to start from (the thesis's initial posture for the
    /// thesis humanoids); see [`crate::initial_posture`].
    pub fn initial_configuration(&self) -> &DVector<f64> {
        &self.initial_configuration
    }

    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Result<usize, ModelError> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| ModelError::UnknownName(name.to_string()))
    }

    /// The frame called `name` (a body name or an extra frame).
    pub fn frame(&self, name: &str) -> Result<&Frame, ModelError> {
        self.frames
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| ModelError::UnknownName(name.to_string()))
    }

    /// Names of the joints that have degrees of freedom, in velocity order (the root's free
    /// flyer, if any, first; each joint once).
    pub fn joint_names(&self) -> Vec<&str> {
        self.bodies
            .iter()
            .filter(|b| b.joint.nv() > 0)
            .map(|b| b.joint_name.as_str())
            .collect()
    }

    /// One name per velocity coordinate (length nv): a free flyer `j` gives `j.wx, j.wy, j.wz,
    /// j.vx, j.vy, j.vz` (body-frame angular then linear velocity), a revolute or prismatic joint
    /// its name.
    pub fn velocity_names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.nv);
        for b in &self.bodies {
            match b.joint {
                JointType::FreeFlyer => {
                    for s in ["wx", "wy", "wz", "vx", "vy", "vz"] {
                        out.push(format!("{}.{}", b.joint_name, s));
                    }
                }
                JointType::Revolute(_) | JointType::Prismatic(_) => out.push(b.joint_name.clone()),
                JointType::Fixed => {}
            }
        }
        out
    }

    /// Index of the body that owns velocity coordinate `k`.
    pub fn body_of_velocity(&self, k: usize) -> Option<usize> {
        self.bodies
            .iter()
            .position(|b| k >= b.idx_v && k < b.idx_v + b.joint.nv())
    }

    /// A copy of this model with another gravity vector (for example zero, to test or to
    /// simulate free floating).
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Model {
        let mut m = self.clone();
        m.gravity = gravity;
        m
    }

    /// A copy of this model with one more contact point on the frame `frame` (a body or URDF link
    /// name) at `position` in that frame's coordinates.
    pub fn with_contact_point(
        &self,
        name: &str,
        frame: &str,
        position: Vector3<f64>,
    ) -> Result<Model, ModelError> {
        let f = self.frame(frame)?.clone();
        if !position.iter().all(|x| x.is_finite()) {
            return Err(ModelError::InvalidModel(format!(
                "contact point '{name}' has a non-finite position"
            )));
        }
        let mut m = self.clone();
        m.contact_points.push(ContactPoint {
            name: name.to_string(),
            body: f.body,
            position: f.placement.act_point(&position),
        });
        Ok(m)
    }
}

/// Builds a [`Model`] body by body; `build` checks it and fixes the index maps.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    name: String,
    bodies: Vec<Body>,
    frames: Vec<Frame>,
    contact_points: Vec<ContactPoint>,
    gravity: Vector3<f64>,
    initial_configuration: Option<DVector<f64>>,
}

impl ModelBuilder {
    /// An empty model with the thesis's gravity.
    pub fn new(name: &str) -> Self {
        Self {
            name: name.to_string(),
            bodies: Vec::new(),
            frames: Vec::new(),
            contact_points: Vec::new(),
            gravity: THESIS_GRAVITY,
            initial_configuration: None,
        }
    }

    /// Sets the gravity vector (world coordinates).
    pub fn gravity(&mut self, g: Vector3<f64>) -> &mut Self {
        self.gravity = g;
        self
    }

    /// Number of bodies added so far.
    pub fn nbodies(&self) -> usize {
        self.bodies.len()
    }

    /// Adds a body attached to `parent` (`None` only for the first body, the root) by `joint`,
    /// with the joint frame at `placement` in the parent frame and `inertia` in the body frame.
    /// Returns the new body's index. A free flyer must be the root; a revolute or prismatic axis
    /// is normalised (a zero axis is an error).
    pub fn add_body(
        &mut self,
        parent: Option<usize>,
        joint: JointType,
        placement: SE3,
        inertia: Inertia,
        body_name: &str,
        joint_name: &str,
    ) -> Result<usize, ModelError> {
        let index = self.bodies.len();
        match (parent, index) {
            (None, 0) => {}
            (None, _) => {
                return Err(ModelError::InvalidModel(format!(
                    "body '{body_name}' has no parent but the root is already '{}'",
                    self.bodies[0].name
                )))
            }
            (Some(_), 0) => {
                return Err(ModelError::InvalidModel(
                    "the first body is the root and takes no parent".into(),
                ))
            }
            (Some(p), _) if p >= index => {
                return Err(ModelError::InvalidModel(format!(
                    "parent {p} of body '{body_name}' does not exist yet"
                )))
            }
            _ => {}
        }
        if matches!(joint, JointType::FreeFlyer) && parent.is_some() {
            return Err(ModelError::InvalidModel(format!(
                "free-flyer joint '{joint_name}' must be the root joint"
            )));
        }
        let unit = |a: Vector3<f64>, kind: &str| {
            let n = a.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(ModelError::InvalidModel(format!(
                    "{kind} joint '{joint_name}' has a zero or non-finite axis"
                )));
            }
            Ok(Axis::canonical(a / n))
        };
        let joint = match joint {
            JointType::Revolute(Axis::Unit(a)) => JointType::Revolute(unit(a, "revolute")?),
            JointType::Prismatic(Axis::Unit(a)) => JointType::Prismatic(unit(a, "prismatic")?),
            j => j,
        };
        let finite = inertia.mass.is_finite()
            && inertia.h.iter().all(|x| x.is_finite())
            && inertia.rotational.iter().all(|x| x.is_finite())
            && placement.rotation.iter().all(|x| x.is_finite())
            && placement.translation.iter().all(|x| x.is_finite());
        if !finite || inertia.mass < 0.0 {
            return Err(ModelError::InvalidModel(format!(
                "body '{body_name}' has a non-finite placement or inertia, or a negative mass"
            )));
        }
        if self.bodies.iter().any(|b| b.name == body_name) {
            return Err(ModelError::InvalidModel(format!(
                "two bodies are called '{body_name}'"
            )));
        }
        self.bodies.push(Body {
            name: body_name.to_string(),
            joint_name: joint_name.to_string(),
            parent,
            joint,
            placement,
            inertia,
            idx_q: 0,
            idx_v: 0,
            limits: None,
        });
        Ok(index)
    }

    /// Sets the limits of the joint of body `body`.
    pub fn set_limits(&mut self, body: usize, limits: JointLimits) -> Result<(), ModelError> {
        let count = self.bodies.len();
        let b = self
            .bodies
            .get_mut(body)
            .ok_or(ModelError::BodyIndex { index: body, count })?;
        b.limits = Some(limits);
        Ok(())
    }

    /// Adds the inertia `extra` (expressed in the body's frame) to body `body` — used to merge
    /// links rigidly attached by fixed joints.
    pub fn add_inertia(&mut self, body: usize, extra: Inertia) -> Result<(), ModelError> {
        let count = self.bodies.len();
        let b = self
            .bodies
            .get_mut(body)
            .ok_or(ModelError::BodyIndex { index: body, count })?;
        b.inertia += extra;
        Ok(())
    }

    /// Adds a named frame on `body` at `placement` in the body frame.
    pub fn add_frame(&mut self, name: &str, body: usize, placement: SE3) -> Result<(), ModelError> {
        if body >= self.bodies.len() {
            return Err(ModelError::BodyIndex {
                index: body,
                count: self.bodies.len(),
            });
        }
        self.frames.push(Frame {
            name: name.to_string(),
            body,
            placement,
        });
        Ok(())
    }

    /// Adds a contact point on `body` at `position` in the body frame.
    pub fn add_contact_point(
        &mut self,
        name: &str,
        body: usize,
        position: Vector3<f64>,
    ) -> Result<(), ModelError> {
        if body >= self.bodies.len() {
            return Err(ModelError::BodyIndex {
                index: body,
                count: self.bodies.len(),
            });
        }
        self.contact_points.push(ContactPoint {
            name: name.to_string(),
            body,
            position,
        });
        Ok(())
    }

    /// Sets the initial configuration (checked against nq at `build`).
    pub fn initial_configuration(&mut self, q: DVector<f64>) -> &mut Self {
        self.initial_configuration = Some(q);
        self
    }

    /// The configuration size of the bodies added so far.
    pub fn nq(&self) -> usize {
        self.bodies.iter().map(|b| b.joint.nq()).sum()
    }

    /// Checks the tree and returns the immutable model. Without an explicit initial
    /// configuration the neutral one is used (zero angles, identity quaternion, origin).
    pub fn build(&self) -> Result<Model, ModelError> {
        if self.bodies.is_empty() {
            return Err(ModelError::InvalidModel(
                "a model needs at least one body".into(),
            ));
        }
        let mut bodies = self.bodies.clone();
        let (mut nq, mut nv) = (0, 0);
        for b in bodies.iter_mut() {
            b.idx_q = nq;
            b.idx_v = nv;
            nq += b.joint.nq();
            nv += b.joint.nv();
        }
        let mut children = vec![Vec::new(); bodies.len()];
        for (i, b) in bodies.iter().enumerate() {
            if let Some(p) = b.parent {
                children[p].push(i);
            }
        }
        let mass = bodies.iter().map(|b| b.inertia.mass).sum::<f64>();
        let mut frames: Vec<Frame> = bodies
            .iter()
            .enumerate()
            .map(|(i, b)| Frame {
                name: b.name.clone(),
                body: i,
                placement: SE3::identity(),
            })
            .collect();
        for f in &self.frames {
            if frames.iter().any(|g| g.name == f.name) {
                return Err(ModelError::InvalidModel(format!(
                    "two frames are called '{}'",
                    f.name
                )));
            }
            frames.push(f.clone());
        }
        let placement_rot_identity = bodies
            .iter()
            .map(|b| b.placement.rotation == Matrix3::identity())
            .collect();
        let massless = bodies
            .iter()
            .map(|b| {
                b.inertia.mass == 0.0
                    && b.inertia.h == Vector3::zeros()
                    && b.inertia.rotational == Matrix3::zeros()
            })
            .collect();
        let mut model = Model {
            name: self.name.clone(),
            bodies,
            children,
            nq,
            nv,
            mass,
            gravity: self.gravity,
            frames,
            contact_points: self.contact_points.clone(),
            initial_configuration: DVector::zeros(nq),
            placement_rot_identity,
            massless,
        };
        let q0 = match &self.initial_configuration {
            Some(q) => {
                if q.len() != nq {
                    return Err(ModelError::Dimension {
                        what: "initial configuration",
                        expected: nq,
                        got: q.len(),
                    });
                }
                q.clone()
            }
            None => neutral(&model),
        };
        validate_configuration(&model, &q0)?;
        model.initial_configuration = q0;
        Ok(model)
    }
}

/// Tolerance on `|‖quaternion‖ − 1|` accepted by [`validate_configuration`] and
/// [`crate::configuration::normalize_configuration`] (the algorithms themselves normalise on
/// the fly).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// The neutral configuration: base at the origin with the identity orientation, zero angles.
pub fn neutral(model: &Model) -> DVector<f64> {
    let mut q = DVector::zeros(model.nq());
    for b in model.bodies() {
        if let JointType::FreeFlyer = b.joint {
            q[b.idx_q + 3] = 1.0;
        }
    }
    q
}

/// Errors unless `q` has length nq, is finite and every quaternion has unit norm within
/// [`QUATERNION_TOLERANCE`].
pub fn validate_configuration(model: &Model, q: &DVector<f64>) -> Result<(), ModelError> {
    check_len("q", q.len(), model.nq())?;
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(ModelError::InvalidState(format!("q[{i}] is not finite")));
    }
    for b in model.bodies() {
        if let JointType::FreeFlyer = b.joint {
            let n = quaternion_norm(&q.as_slice()[b.idx_q + 3..b.idx_q + 7]);
            if (n - 1.0).abs() > QUATERNION_TOLERANCE {
                return Err(ModelError::InvalidState(format!(
                    "the quaternion of joint '{}' has norm {n}, not 1 (tolerance {})",
                    b.joint_name, QUATERNION_TOLERANCE
                )));
            }
        }
    }
    Ok(())
}

pub(crate) fn quaternion_norm(q: &[f64]) -> f64 {
    q.iter().map(|x| x * x).sum::<f64>().sqrt()
}

pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), ModelError> {
    if got != expected {
        return Err(ModelError::Dimension {
            what,
            expected,
            got,
        });
    }
    Ok(())
}
