//! URDF import (urdf-rs): a floating-base model from a URDF file.
//!
//! - The root link (the one link that is no joint's child) becomes the floating base, on a free
//!   flyer called `root_joint`.
//! - `revolute` and `continuous` joints become revolute joints about their (normalised) axis;
//!   their `<limit>` is kept in `Body::limits` (revolute only).
//! - `fixed` joints are merged: the child link's inertia is added to the body it is welded to
//!   and the link stays reachable as a named frame (`Model::frame`).
//! - Geometry (visual, collision, meshes) is ignored; `mimic`, `dynamics`, `calibration` and
//!   `safety_controller` are ignored too (mimic joints become independent joints).
//! - `prismatic`, `floating`, `planar` and `spherical` joints are errors.
//! - Body order: pre-order depth first from the root, children in file order; velocity order
//!   follows it.
//! - The model keeps the world's y-up gravity (0, −9.81, 0); its initial configuration stands
//!   the robot up with [`crate::sample_models::urdf_upright_quaternion`] (URDF z up → world y,
//!   URDF x forward → world z), zero joint angles, base at the origin.
//! - No contact points (URDF has no standard for them); add some with
//!   `Model::with_contact_point`.

use crate::error::ModelError;
use crate::joint::{Axis, JointType};
use crate::model::{JointLimits, Model, ModelBuilder};
use crate::sample_models::urdf_upright_quaternion;
use crate::spatial::{rpy_to_matrix, Inertia, SE3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Loads a floating-base model from the URDF file at `path` (see the module documentation).
pub fn load(path: impl AsRef<Path>) -> Result<Model, ModelError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ModelError::Urdf(format!("cannot read {}: {e}", path.display())))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "urdf".to_string());
    load_from_str_named(&text, &name)
}

/// Builds a floating-base model from URDF text (see the module documentation).
pub fn load_from_str(xml: &str) -> Result<Model, ModelError> {
    load_from_str_named(xml, "urdf")
}

fn pose(p: &urdf_rs::Pose) -> Result<SE3, ModelError> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    if ![x, y, z, r, pi, ya].iter().all(|v| v.is_finite()) {
        return Err(ModelError::Urdf("non-finite origin".into()));
    }
    Ok(SE3::new(rpy_to_matrix(r, pi, ya), Vector3::new(x, y, z)))
}

fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, ModelError> {
    let i = &link.inertial;
    let m = i.mass.value;
    let t = &i.inertia;
    let vals = [m, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    if !vals.iter().all(|v| v.is_finite()) || m < 0.0 {
        return Err(ModelError::Urdf(format!(
            "link '{}' has a negative or non-finite mass or inertia",
            link.name
        )));
    }
    let frame = pose(&i.origin)?;
    let ic = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let r = frame.rotation;
    Ok(Inertia::from_mass_com_inertia(
        m,
        frame.translation,
        r * ic * r.transpose(),
    ))
}

fn load_from_str_named(xml: &str, name: &str) -> Result<Model, ModelError> {
    let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::Urdf(e.to_string()))?;
    let model_name = if robot.name.is_empty() {
        name.to_string()
    } else {
        robot.name.clone()
    };
    let links: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    if links.len() != robot.links.len() {
        return Err(ModelError::Urdf("two links share a name".into()));
    }
    let mut child_joints: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut has_parent: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains_key(l.as_str()) {
                return Err(ModelError::Urdf(format!(
                    "joint '{}' refers to an unknown link '{l}'",
                    j.name
                )));
            }
        }
        if let Some(other) = has_parent.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(ModelError::Urdf(format!(
                "link '{}' is the child of two joints ('{other}' and '{}')",
                j.child.link, j.name
            )));
        }
        child_joints
            .entry(j.parent.link.as_str())
            .or_default()
            .push(j);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|l| !has_parent.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(ModelError::Urdf(
                "no root link (the joints form a cycle)".into(),
            ))
        }
        _ => {
            return Err(ModelError::Urdf(format!(
                "several root links: {}",
                roots.join(", ")
            )))
        }
    };

    let mut b = ModelBuilder::new(&model_name);
    let root_body = b.add_body(
        None,
        JointType::FreeFlyer,
        SE3::identity(),
        link_inertia(links[root])?,
        root,
        "root_joint",
    )?;
    // Pre-order depth-first traversal, children in file order. Each stack entry: the link, the
    // body it belongs to, the pose of the link frame in that body, the next child joint to visit.
    let mut stack: Vec<(&str, usize, SE3, usize)> = vec![(root, root_body, SE3::identity(), 0)];
    let mut visited = 1usize;
    while let Some(top) = stack.last_mut() {
        let (link, body, x_body_link, next) = *top;
        let joints = child_joints.get(link).map(|v| v.as_slice()).unwrap_or(&[]);
        let Some(j) = joints.get(next) else {
            stack.pop();
            continue;
        };
        top.3 += 1;
        let child = j.child.link.as_str();
        let x_joint = x_body_link * pose(&j.origin)?;
        let inertia = link_inertia(links[child])?;
        visited += 1;
        match j.joint_type {
            urdf_rs::JointType::Fixed => {
                b.add_inertia(body, x_joint.act_inertia(&inertia))?;
                b.add_frame(child, body, x_joint)?;
                stack.push((child, body, x_joint, 0));
            }
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                let a = Vector3::from(j.axis.xyz.0);
                if !a.iter().all(|v| v.is_finite()) || a.norm() < 1e-12 {
                    return Err(ModelError::Urdf(format!(
                        "joint '{}' has a zero or non-finite axis",
                        j.name
                    )));
                }
                let nb = b.add_body(
                    Some(body),
                    JointType::Revolute(Axis::Unit(a)),
                    x_joint,
                    inertia,
                    child,
                    &j.name,
                )?;
                if j.joint_type == urdf_rs::JointType::Revolute {
                    let l = &j.limit;
                    b.set_limits(
                        nb,
                        JointLimits {
                            lower: l.lower,
                            upper: l.upper,
                            effort: l.effort,
                            velocity: l.velocity,
                        },
                    )?;
                }
                stack.push((child, nb, SE3::identity(), 0));
            }
            ref other => {
                return Err(ModelError::Urdf(format!(
                    "joint '{}' has type {other:?}, which this crate does not model",
                    j.name
                )))
            }
        }
    }
    if visited != robot.links.len() {
        return Err(ModelError::Urdf(format!(
            "{} links are not connected to the root '{root}'",
            robot.links.len() - visited
        )));
    }
    let mut q0 = crate::configuration::neutral(&b.build()?);
    let quat = urdf_upright_quaternion();
    for k in 0..4 {
        q0[3 + k] = quat[k];
    }
    b.initial_configuration(q0);
    b.build()
}
