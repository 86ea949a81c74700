//! Joint models: free flyer, revolute about a unit axis, prismatic along a unit axis, fixed. Each
//! gives the joint transform `e^{S q}` (2.51) and its motion subspace S in the child body's
//! coordinates.

use crate::spatial::{axis_angle, quat_to_matrix, rot_x, rot_y, rot_z, Motion, SE3};
use nalgebra::{Matrix3, Vector3};

/// The axis of a revolute or prismatic joint, in the joint (child body) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
    /// Any unit axis (the model builder normalises it).
    Unit(Vector3<f64>),
}

impl Axis {
    /// The unit axis vector.
    #[inline]
    pub fn vector(&self) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::Unit(a) => *a,
        }
    }

    /// The rotation by `q` radians about this axis (annex B.3 for x and z).
    #[inline]
    pub fn rotation(&self, q: f64) -> Matrix3<f64> {
        match self {
            Axis::X => rot_x(q),
            Axis::Y => rot_y(q),
            Axis::Z => rot_z(q),
            Axis::Unit(a) => axis_angle(a, q),
        }
    }

    /// The axis written as X, Y or Z when it is one of them (within 1e-12), else `Unit`.
    pub fn canonical(a: Vector3<f64>) -> Axis {
        let close = |b: Vector3<f64>| (a - b).norm() < 1e-12;
        if close(Vector3::x()) {
            Axis::X
        } else if close(Vector3::y()) {
            Axis::Y
        } else if close(Vector3::z()) {
            Axis::Z
        } else {
            Axis::Unit(a)
        }
    }
}

/// The joint that connects a body to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointType {
    /// Six-degree-of-freedom floating base (root only). Configuration `[p; w, x, y, z]`: position
    /// of the body origin in the parent (world) frame and a unit quaternion of its orientation.
    /// Velocity: the body's spatial velocity `[ω; v]` in body coordinates (DESIGN.md). Motion
    /// subspace: the identity.
    FreeFlyer,
    /// One rotational degree of freedom about a unit axis of the child frame, `S = [axis; 0]`.
    /// Configuration: the angle (rad); velocity: its rate. URDF `revolute` and `continuous`
    /// joints are both this joint (a continuous one has no limits).
    Revolute(Axis),
    /// One translational degree of freedom along a unit axis of the child frame,
    /// `S = [0; axis]`: the child frame is the joint frame translated by `q · axis`.
    /// Configuration: the displacement (m); velocity: its rate.
    Prismatic(Axis),
    /// A rigid attachment without degrees of freedom.
    Fixed,
}

impl JointType {
    /// Number of configuration coordinates.
    #[inline]
    pub fn nq(&self) -> usize {
        match self {
            JointType::FreeFlyer => 7,
            JointType::Revolute(_) | JointType::Prismatic(_) => 1,
            JointType::Fixed => 0,
        }
    }

    /// Number of velocity coordinates (degrees of freedom).
    #[inline]
    pub fn nv(&self) -> usize {
        match self {
            JointType::FreeFlyer => 6,
            JointType::Revolute(_) | JointType::Prismatic(_) => 1,
            JointType::Fixed => 0,
        }
    }

    /// The axis of a one-degree-of-freedom joint (revolute or prismatic), `None` otherwise.
    #[inline]
    pub fn axis(&self) -> Option<Axis> {
        match self {
            JointType::Revolute(a) | JointType::Prismatic(a) => Some(*a),
            JointType::FreeFlyer | JointType::Fixed => None,
        }
    }

    /// Column `k` of the motion subspace S, in child-body coordinates.
    #[inline]
    pub fn subspace_column(&self, k: usize) -> Motion {
        match self {
            JointType::FreeFlyer => {
                let mut m = Motion::zero();
                if k < 3 {
                    m.angular[k] = 1.0;
                } else {
                    m.linear[k - 3] = 1.0;
                }
                m
            }
            JointType::Revolute(a) => Motion::new(a.vector(), Vector3::zeros()),
            JointType::Prismatic(a) => Motion::new(Vector3::zeros(), a.vector()),
            JointType::Fixed => Motion::zero(),
        }
    }

    /// The joint's relative velocity `S q̇` from its velocity coordinates `qd` (length `nv`).
    #[inline]
    pub fn joint_velocity(&self, qd: &[f64]) -> Motion {
        match self {
            JointType::FreeFlyer => Motion::new(
                Vector3::new(qd[0], qd[1], qd[2]),
                Vector3::new(qd[3], qd[4], qd[5]),
            ),
            JointType::Revolute(a) => Motion::new(a.vector() * qd[0], Vector3::zeros()),
            JointType::Prismatic(a) => Motion::new(Vector3::zeros(), a.vector() * qd[0]),
            JointType::Fixed => Motion::zero(),
        }
    }

    /// The joint transform `e^{S q}` (2.51) from its configuration coordinates `qj` (length `nq`):
    /// the pose of the child frame in the joint frame.
    #[inline]
    pub fn transform(&self, qj: &[f64]) -> SE3 {
        match self {
            JointType::FreeFlyer => SE3::new(
                quat_to_matrix(&[qj[3], qj[4], qj[5], qj[6]]),
                Vector3::new(qj[0], qj[1], qj[2]),
            ),
            JointType::Revolute(a) => SE3::from_rotation(a.rotation(qj[0])),
            JointType::Prismatic(a) => SE3::from_translation(a.vector() * qj[0]),
            JointType::Fixed => SE3::identity(),
        }
    }

    /// `Sᵀ f` for column `k`: the generalised force of a spatial force f on that degree of freedom.
    #[inline]
    pub fn project_force(&self, k: usize, f: &crate::spatial::Force) -> f64 {
        match self {
            JointType::FreeFlyer => {
                if k < 3 {
                    f.angular[k]
                } else {
                    f.linear[k - 3]
                }
            }
            JointType::Revolute(a) => match a {
                Axis::X => f.angular.x,
                Axis::Y => f.angular.y,
                Axis::Z => f.angular.z,
                Axis::Unit(u) => u.dot(&f.angular),
            },
            JointType::Prismatic(a) => match a {
                Axis::X => f.linear.x,
                Axis::Y => f.linear.y,
                Axis::Z => f.linear.z,
                Axis::Unit(u) => u.dot(&f.linear),
            },
            JointType::Fixed => 0.0,
        }
    }
}
