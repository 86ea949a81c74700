//! URDF import: a floating-base model from a URDF file.
//!
//! - The root link (the one link that is no joint's child) becomes the floating base, on a free
//!   flyer called `root_joint`; every robot, arms included, gets a floating base (fix it with
//!   constraints or by holding the base's six coordinates if a fixed base is wanted).
//! - `revolute` and `continuous` joints become [`JointType::Revolute`], `prismatic` joints
//!   [`JointType::Prismatic`], about / along their normalised `<axis>` (default x, as the URDF
//!   specification says); a `<limit>` is kept in `Body::limits` (revolute and prismatic only; a
//!   continuous joint has none). The joint coordinate is the angle or the displacement itself
//!   (Pinocchio writes a continuous joint as (cos θ, sin θ); here it is θ).
//! - `fixed` joints are merged: the child link's inertia is added to the body it is welded to
//!   and the link stays reachable as a named frame (`Model::frame`).
//! - `floating` and `planar` joints below the root are errors that say so (the crate models a
//!   single free flyer, at the root).
//! - Only what the dynamics needs is read, and must be valid: each `<link>`'s name and
//!   `<inertial>` (`<origin>`, `<mass value>`, the six `<inertia>` entries; a link without
//!   `<inertial>` is massless), each `<joint>`'s name, type, `<origin>`, `<axis>`, `<parent
//!   link>`, `<child link>` and `<limit>`. Everything else — `<visual>`, `<collision>` (meshes with
//!   or without a file name), `<material>`, `<transmission>`, `<gazebo>`, `<ros2_control>`,
//!   `<sensor>`, `<mimic>`, `<dynamics>`, `<calibration>`, `<safety_controller>` and unknown
//!   elements — is skipped (mimic joints become independent joints).
//! - Errors name the fault: malformed XML (with its line), a document without `<robot>` or
//!   without any `<link>`, a link or joint without a name, two links or joints of one name, a
//!   joint without `<parent>` or `<child>`, or naming a link the file does not define, a link
//!   that is the child of two joints, several root links, a cycle of joints (listed), an unknown
//!   joint type, a zero axis, bad numbers or a negative mass.
//! - Body order: pre-order depth first from the root, children in file order; velocity order
//!   follows it.
//! - The model keeps the world's y-up gravity (0, −9.81, 0); its initial configuration stands
//!   the robot up with [`urdf_upright_quaternion`] (URDF z up → world y,
//!   URDF x forward → world z), zero joint coordinates, base at the origin. The base's pose is
//!   otherwise free: the model itself adds no rotation, so a configuration's base pose is the
//!   pose of the root link in the world.
//! - No contact points (URDF has no standard for them); add some with
//!   `Model::with_contact_point`.
//!
//! The XML is read with quick-xml into a small element tree (the private `xml` module).
//!
//! Checked against Pinocchio 4.1 (`dynamics/tests/pinocchio.rs`, reference data from
//! `dynamics/fixtures/pinocchio/`): on all 68 valid URDFs of example-robot-data 6.0 the mass
//! matrix, nonlinear effects, RNEA, A_G, b_G and COM agree to 1e-10 relative (about 1e-15 in
//! practice); `ur3.urdf`, which holds no link, is rejected by both.

mod xml;

use crate::error::ModelError;
use crate::joint::{Axis, JointType};
use crate::model::{JointLimits, Model, ModelBuilder};
use crate::spatial::{rpy_to_matrix, Inertia, SE3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::Path;
use xml::Element;

/// The base orientation that stands a URDF robot (z up, x forward) in the thesis's world (y up,
/// walking along +z): URDF x → world z, y → world x, z → world y. As a quaternion (w, x, y, z)
/// this is (0.5, −0.5, −0.5, −0.5).
pub fn urdf_upright_quaternion() -> [f64; 4] {
    let r = nalgebra::Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0);
    crate::spatial::quat_from_matrix(&r)
}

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
        .map_err(|e| ModelError::Urdf(format!("{}: {}", path.display(), urdf_message(e))))
}

/// Builds a floating-base model from URDF text (see the module documentation).
pub fn load_from_str(xml: &str) -> Result<Model, ModelError> {
    load_from_str_named(xml, "urdf")
}

fn urdf_message(e: ModelError) -> String {
    match e {
        ModelError::Urdf(m) => m,
        other => other.to_string(),
    }
}

fn err(msg: impl Into<String>) -> ModelError {
    ModelError::Urdf(msg.into())
}

/// What a `<joint>` element says, checked.
struct UrdfJoint<'a> {
    name: &'a str,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    origin: SE3,
    axis: Vector3<f64>,
    limit: Option<JointLimits>,
    line: usize,
}

/// Parses `n` whitespace-separated numbers of attribute `key` of `e`; `what` names the owner.
fn numbers<const N: usize>(
    e: &Element,
    key: &str,
    what: &str,
) -> Result<Option<[f64; N]>, ModelError> {
    let Some(text) = e.attribute(key) else {
        return Ok(None);
    };
    let mut out = [0.0; N];
    let mut count = 0;
    for (k, word) in text.split_whitespace().enumerate() {
        if k >= N {
            count = k + 1;
            break;
        }
        out[k] = word.parse::<f64>().map_err(|_| {
            err(format!(
                "{what}: <{} {key}=\"{text}\"> (line {}) holds '{word}', not a number",
                e.name, e.line
            ))
        })?;
        count = k + 1;
    }
    if count != N {
        return Err(err(format!(
            "{what}: <{} {key}=\"{text}\"> (line {}) needs {N} numbers",
            e.name, e.line
        )));
    }
    if !out.iter().all(|v| v.is_finite()) {
        return Err(err(format!(
            "{what}: <{} {key}=\"{text}\"> (line {}) is not finite",
            e.name, e.line
        )));
    }
    Ok(Some(out))
}

fn number(e: &Element, key: &str, what: &str) -> Result<Option<f64>, ModelError> {
    Ok(numbers::<1>(e, key, what)?.map(|[v]| v))
}

fn required_number(e: &Element, key: &str, what: &str) -> Result<f64, ModelError> {
    number(e, key, what)?.ok_or_else(|| {
        err(format!(
            "{what}: <{}> (line {}) has no {key} attribute",
            e.name, e.line
        ))
    })
}

/// The pose of an `<origin xyz rpy>` child of `e` (identity when absent, zero for a missing
/// attribute, as the URDF specification says).
fn origin(e: &Element, what: &str) -> Result<SE3, ModelError> {
    let Some(o) = e.child("origin") else {
        return Ok(SE3::identity());
    };
    let [x, y, z] = numbers::<3>(o, "xyz", what)?.unwrap_or([0.0; 3]);
    let [r, p, ya] = numbers::<3>(o, "rpy", what)?.unwrap_or([0.0; 3]);
    Ok(SE3::new(rpy_to_matrix(r, p, ya), Vector3::new(x, y, z)))
}

/// The spatial inertia of a `<link>` in the link frame (zero without `<inertial>`).
fn link_inertia(link: &Element, name: &str) -> Result<Inertia, ModelError> {
    let Some(inertial) = link.child("inertial") else {
        return Ok(Inertia::zero());
    };
    let what = format!("link '{name}'");
    let frame = origin(inertial, &what)?;
    let mass = inertial.child("mass").ok_or_else(|| {
        err(format!(
            "{what}: <inertial> (line {}) has no <mass>",
            inertial.line
        ))
    })?;
    let m = required_number(mass, "value", &what)?;
    if m < 0.0 {
        return Err(err(format!("{what} has a negative mass {m}")));
    }
    let t = inertial.child("inertia").ok_or_else(|| {
        err(format!(
            "{what}: <inertial> (line {}) has no <inertia>",
            inertial.line
        ))
    })?;
    let mut v = [0.0; 6];
    for (k, key) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .iter()
        .enumerate()
    {
        v[k] = required_number(t, key, &what)?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = v;
    let ic = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let r = frame.rotation;
    Ok(Inertia::from_mass_com_inertia(
        m,
        frame.translation,
        r * ic * r.transpose(),
    ))
}

fn name_of<'a>(e: &'a Element, what: &str) -> Result<&'a str, ModelError> {
    match e.attribute("name") {
        Some(n) if !n.is_empty() => Ok(n),
        _ => Err(err(format!("a <{what}> (line {}) has no name", e.line))),
    }
}

fn parse_joint(e: &Element) -> Result<UrdfJoint<'_>, ModelError> {
    let name = name_of(e, "joint")?;
    let what = format!("joint '{name}'");
    let kind = e
        .attribute("type")
        .ok_or_else(|| err(format!("{what} (line {}) has no type attribute", e.line)))?;
    let link_of = |tag: &str| -> Result<&str, ModelError> {
        match e.child(tag).and_then(|p| p.attribute("link")) {
            Some(l) if !l.is_empty() => Ok(l),
            _ => Err(err(format!(
                "{what} (line {}) has no <{tag} link=\"…\"/>",
                e.line
            ))),
        }
    };
    let parent = link_of("parent")?;
    let child = link_of("child")?;
    let origin = origin(e, &what)?;
    let axis = match e.child("axis") {
        Some(a) => numbers::<3>(a, "xyz", &what)?.unwrap_or([1.0, 0.0, 0.0]),
        None => [1.0, 0.0, 0.0],
    };
    let limit = match e.child("limit") {
        Some(l) => Some(JointLimits {
            lower: number(l, "lower", &what)?.unwrap_or(0.0),
            upper: number(l, "upper", &what)?.unwrap_or(0.0),
            effort: number(l, "effort", &what)?.unwrap_or(0.0),
            velocity: number(l, "velocity", &what)?.unwrap_or(0.0),
        }),
        None => None,
    };
    Ok(UrdfJoint {
        name,
        kind,
        parent,
        child,
        origin,
        axis: Vector3::from(axis),
        limit,
        line: e.line,
    })
}

/// The cycle of links reached by following parents up from `start` (which has no path to a
/// root), written `a → b → … → a` with the joints' parents.
fn describe_cycle(start: &str, parent_of: &HashMap<&str, &UrdfJoint<'_>>) -> String {
    let mut seen: Vec<&str> = Vec::new();
    let mut link = start;
    while !seen.contains(&link) {
        seen.push(link);
        match parent_of.get(link) {
            Some(j) => link = j.parent,
            None => return format!("{start} (no cycle found)"),
        }
    }
    // `link` is the first repeated one: the cycle is from its first occurrence on.
    let first = seen.iter().position(|l| *l == link).unwrap_or(0);
    let mut cycle: Vec<&str> = seen[first..].to_vec();
    cycle.reverse();
    cycle.push(cycle[0]);
    cycle.join(" → ")
}

fn load_from_str_named(text: &str, name: &str) -> Result<Model, ModelError> {
    let root_el = xml::parse(text).map_err(ModelError::Urdf)?;
    if root_el.name != "robot" {
        return Err(err(format!(
            "the document's root element is <{}>, not <robot>",
            root_el.name
        )));
    }
    let model_name = match root_el.attribute("name") {
        Some(n) if !n.is_empty() => n.to_string(),
        _ => name.to_string(),
    };
    // Links, in file order, with their elements.
    let mut links: Vec<(&str, &Element)> = Vec::new();
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for l in root_el.children_named("link") {
        let n = name_of(l, "link")?;
        if link_index.insert(n, links.len()).is_some() {
            return Err(err(format!("two links are called '{n}'")));
        }
        links.push((n, l));
    }
    if links.is_empty() {
        return Err(err("the URDF holds no <link>"));
    }
    let mut joints: Vec<UrdfJoint<'_>> = Vec::new();
    for j in root_el.children_named("joint") {
        let joint = parse_joint(j)?;
        if joints.iter().any(|o| o.name == joint.name) {
            return Err(err(format!("two joints are called '{}'", joint.name)));
        }
        for (role, l) in [("parent", joint.parent), ("child", joint.child)] {
            if !link_index.contains_key(l) {
                return Err(err(format!(
                    "joint '{}' (line {}) names {role} link '{l}', which the file does not define",
                    joint.name, joint.line
                )));
            }
        }
        if joint.parent == joint.child {
            return Err(err(format!(
                "joint '{}' has link '{}' as both parent and child (a cycle)",
                joint.name, joint.parent
            )));
        }
        joints.push(joint);
    }
    let mut parent_of: HashMap<&str, &UrdfJoint<'_>> = HashMap::new();
    let mut child_joints: HashMap<&str, Vec<&UrdfJoint<'_>>> = HashMap::new();
    for j in &joints {
        if let Some(other) = parent_of.insert(j.child, j) {
            return Err(err(format!(
                "link '{}' is the child of two joints ('{}' and '{}')",
                j.child, other.name, j.name
            )));
        }
        child_joints.entry(j.parent).or_default().push(j);
    }
    let roots: Vec<&str> = links
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(err(format!(
                "no root link: every link is some joint's child, the joints form a cycle: {}",
                describe_cycle(links[0].0, &parent_of)
            )))
        }
        _ => {
            return Err(err(format!(
                "several root links (links that are no joint's child): {}; a URDF is one tree",
                roots.join(", ")
            )))
        }
    };

    let inertia_of = |link: &str| link_inertia(links[link_index[link]].1, link);
    let mut b = ModelBuilder::new(&model_name);
    let root_body = b.add_body(
        None,
        JointType::FreeFlyer,
        SE3::identity(),
        inertia_of(root)?,
        root,
        "root_joint",
    )?;
    // Pre-order depth-first traversal, children in file order. Each stack entry: the link, the
    // body it belongs to, the pose of the link frame in that body, the next child joint to visit.
    let mut stack: Vec<(&str, usize, SE3, usize)> = vec![(root, root_body, SE3::identity(), 0)];
    let mut visited = vec![false; links.len()];
    visited[link_index[root]] = true;
    while let Some(top) = stack.last_mut() {
        let (link, body, x_body_link, next) = *top;
        let children = child_joints.get(link).map(|v| v.as_slice()).unwrap_or(&[]);
        let Some(j) = children.get(next) else {
            stack.pop();
            continue;
        };
        top.3 += 1;
        let child = j.child;
        let x_joint = x_body_link * j.origin;
        let inertia = inertia_of(child)?;
        visited[link_index[child]] = true;
        let one_dof = |axis: Vector3<f64>| -> Result<Axis, ModelError> {
            let n = axis.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(err(format!(
                    "joint '{}' (line {}) has a zero axis",
                    j.name, j.line
                )));
            }
            Ok(Axis::Unit(axis / n))
        };
        let joint = match j.kind {
            "fixed" => {
                b.add_inertia(body, x_joint.act_inertia(&inertia))?;
                b.add_frame(child, body, x_joint)?;
                stack.push((child, body, x_joint, 0));
                continue;
            }
            "revolute" | "continuous" => JointType::Revolute(one_dof(j.axis)?),
            "prismatic" => JointType::Prismatic(one_dof(j.axis)?),
            "floating" | "planar" => {
                return Err(err(format!(
                    "joint '{}' is of type {}, which this crate does not model (it models \
                     revolute, continuous, prismatic and fixed joints, and a free flyer at the \
                     root link '{root}' only)",
                    j.name, j.kind
                )))
            }
            other => {
                return Err(err(format!(
                    "joint '{}' (line {}) has the unknown type '{other}' (URDF types: revolute, \
                     continuous, prismatic, fixed, floating, planar)",
                    j.name, j.line
                )))
            }
        };
        let nb = b.add_body(Some(body), joint, x_joint, inertia, child, j.name)?;
        if j.kind != "continuous" {
            if let Some(l) = j.limit {
                b.set_limits(nb, l)?;
            }
        }
        stack.push((child, nb, SE3::identity(), 0));
    }
    if let Some(k) = visited.iter().position(|v| !v) {
        let unreached: Vec<&str> = links
            .iter()
            .zip(&visited)
            .filter(|(_, v)| !**v)
            .map(|((n, _), _)| *n)
            .collect();
        return Err(err(format!(
            "{} links are not connected to the root '{root}' ({}): the joints form a cycle: {}",
            unreached.len(),
            unreached.join(", "),
            describe_cycle(links[k].0, &parent_of)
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
