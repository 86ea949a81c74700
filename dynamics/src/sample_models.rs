//! Sample models shared by tests, benchmarks and the command-line program: the thesis humanoid
//! (annex C.2, table 3.1) and its chapter-5 variants, generated chains and trees for scaling, and
//! a robot with prismatic joints ([`prismatic_robot`]).
//!
//! # The thesis humanoid
//!
//! Twelve cylinder links (radius 0.1, `Ixx = Izz = m(3r² + h²)/12`, `Iyy = m r²/2` about the
//! COM), 80 kg, 18 actuated degrees of freedom, nv = 24 (DESIGN.md's table). World y up, walking
//! along +z, x lateral. Every "x then z" joint (hips, ankles, torso, shoulders) is
//! `R = Rx(q1)·Rz(q2)` (annex B.3) and is modelled exactly as two revolute joints in series through
//! a massless body (`…_x_link`), not with annex A.4's constant 6×2 motion subspace.
//!
//! Velocity order (after the base's six): hip1_x, hip1_z, knee1, ankle1_x, ankle1_z, hip2_x,
//! hip2_z, knee2, ankle2_x, ankle2_z, torso_x, torso_z, shoulder1_x, shoulder1_z, elbow1,
//! shoulder2_x, shoulder2_z, elbow2. Leg 1 and arm 1 are at x = −0.2.
//!
//! Contact points: four per foot at (±0.1, 0, ±0.1) in the foot frame, named
//! `foot{1,2}_p{0..3}` in the order (+,+), (+,−), (−,+), (−,−) of (x, z).
//!
//! Initial posture (annex C.2): hips (−0.6435, 0), knees 1.287, ankles (−0.6435, 0), torso (0, 0),
//! shoulders (0, 0), elbows −π/2 (annex C.2 writes −2·0.7853), base at the origin with the
//! identity orientation (annex C.2's `q1 = zeros(6,1)`). The feet then stand at
//! `y = −2·0.5·cos(0.6435) = −0.8000007`, i.e. −0.8 to the thesis's rounding of atan(3/4), flat.
//!
//! # The chapter-5 variants (a reading of the thesis)
//!
//! Chapter 5 plans with "the model of Fig. 5.1 (b) without arms, m = 67.5 kg" (scenarios 1–2) and
//! "the model of Fig. 5.1 (a) with arms, m = 77.5 kg" (scenarios 3–4); the figure is not in the
//! text and the masses are not explained. They are the 80 kg humanoid less its feet
//! (2 × 1.25 kg) — with arms 80 − 2.5 = 77.5 — and less also its arms (4 × 2.5 kg) — without arms
//! 80 − 2.5 − 10 = 67.5. Removing the feet agrees with (P1) of chapter 5, which plans with
//! one contact force λ_j ∈ ℝ³ per leg (λ ∈ ℝ⁶, β ∈ ℝ⁸, 29 variables per point): point feet.
//! So both variants end each leg at the shank's tip (the ankle point, (0, −0.5, 0) in the shank
//! frame), which carries the single contact point `foot{1,2}_p0`, and have no ankle joints:
//! [`thesis_humanoid_noarms`] has nv = 14, [`thesis_humanoid_arms_ch5`] nv = 20. Their initial
//! postures keep the hips and knees of annex C.2, so the point feet also stand at y ≈ −0.8.

use crate::joint::{Axis, JointType};
use crate::model::{Model, ModelBuilder};
use crate::spatial::{rot_x, rot_y, rot_z, Inertia, SE3};
use nalgebra::{DVector, Vector3};

/// Link radius of the thesis humanoid (annex C.2).
pub const THESIS_LINK_RADIUS: f64 = 0.1;
/// Hip and ankle "x" angle of the initial posture (annex C.2).
pub const THESIS_HIP_ANGLE: f64 = -0.6435;
/// Knee angle of the initial posture (annex C.2).
pub const THESIS_KNEE_ANGLE: f64 = 1.287;
/// Elbow angle of the initial posture (DESIGN.md: −π/2; annex C.2 writes −2·0.7853).
pub const THESIS_ELBOW_ANGLE: f64 = -std::f64::consts::FRAC_PI_2;

fn cyl(m: f64, h: f64, com: [f64; 3]) -> Inertia {
    Inertia::cylinder_y(m, THESIS_LINK_RADIUS, h, Vector3::from(com))
}

fn tr(x: f64, y: f64, z: f64) -> SE3 {
    SE3::from_translation(Vector3::new(x, y, z))
}

/// Adds a two-revolute "x then z" joint: a massless body on an x revolute at `placement`, then
/// `name` on a z revolute. Returns the index of `name`'s body.
fn add_xz(
    b: &mut ModelBuilder,
    parent: usize,
    placement: SE3,
    joint: &str,
    name: &str,
    inertia: Inertia,
) -> usize {
    let x = b
        .add_body(
            Some(parent),
            JointType::Revolute(Axis::X),
            placement,
            Inertia::zero(),
            &format!("{joint}_x_link"),
            &format!("{joint}_x"),
        )
        .expect("the sample model is well formed");
    b.add_body(
        Some(x),
        JointType::Revolute(Axis::Z),
        SE3::identity(),
        inertia,
        name,
        &format!("{joint}_z"),
    )
    .expect("the sample model is well formed")
}

fn build_thesis(name: &str, arms: bool, feet: bool) -> Model {
    let mut b = ModelBuilder::new(name);
    let mut q0 = Vec::new();
    let pelvis = b
        .add_body(
            None,
            JointType::FreeFlyer,
            SE3::identity(),
            cyl(13.375, 0.4, [0.0, 0.0, 0.0]),
            "pelvis",
            "root_joint",
        )
        .expect("the sample model is well formed");
    q0.extend_from_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    for (leg, x) in [(1, -0.2), (2, 0.2)] {
        let thigh = add_xz(
            &mut b,
            pelvis,
            tr(x, 0.0, 0.0),
            &format!("hip{leg}"),
            &format!("thigh{leg}"),
            cyl(8.5, 0.5, [0.0, -0.25, 0.0]),
        );
        q0.extend_from_slice(&[THESIS_HIP_ANGLE, 0.0]);
        let shank = b
            .add_body(
                Some(thigh),
                JointType::Revolute(Axis::X),
                tr(0.0, -0.5, 0.0),
                cyl(3.5, 0.5, [0.0, -0.25, 0.0]),
                &format!("shank{leg}"),
                &format!("knee{leg}"),
            )
            .expect("the sample model is well formed");
        q0.push(THESIS_KNEE_ANGLE);
        if feet {
            let foot = add_xz(
                &mut b,
                shank,
                tr(0.0, -0.5, 0.0),
                &format!("ankle{leg}"),
                &format!("foot{leg}"),
                cyl(1.25, 0.2, [0.0, 0.0, 0.0]),
            );
            q0.extend_from_slice(&[THESIS_HIP_ANGLE, 0.0]);
            let corners = [(0.1, 0.1), (0.1, -0.1), (-0.1, 0.1), (-0.1, -0.1)];
            for (k, (cx, cz)) in corners.iter().enumerate() {
                b.add_contact_point(
                    &format!("foot{leg}_p{k}"),
                    foot,
                    Vector3::new(*cx, 0.0, *cz),
                )
                .expect("the sample model is well formed");
            }
        } else {
            b.add_contact_point(
                &format!("foot{leg}_p0"),
                shank,
                Vector3::new(0.0, -0.5, 0.0),
            )
            .expect("the sample model is well formed");
        }
    }
    let torso = add_xz(
        &mut b,
        pelvis,
        tr(0.0, 0.2, 0.0),
        "torso",
        "torso",
        cyl(30.125, 0.6, [0.0, 0.3, 0.0]),
    );
    q0.extend_from_slice(&[0.0, 0.0]);
    if arms {
        for (arm, x) in [(1, -0.2), (2, 0.2)] {
            let upper = add_xz(
                &mut b,
                torso,
                tr(x, 0.6, 0.0),
                &format!("shoulder{arm}"),
                &format!("upperarm{arm}"),
                cyl(2.5, 0.4, [0.0, -0.2, 0.0]),
            );
            q0.extend_from_slice(&[0.0, 0.0]);
            b.add_body(
                Some(upper),
                JointType::Revolute(Axis::X),
                tr(0.0, -0.4, 0.0),
                cyl(2.5, 0.4, [0.0, -0.2, 0.0]),
                &format!("forearm{arm}"),
                &format!("elbow{arm}"),
            )
            .expect("the sample model is well formed");
            q0.push(THESIS_ELBOW_ANGLE);
        }
    }
    b.initial_configuration(DVector::from_vec(q0));
    b.build().expect("the sample model is well formed")
}

/// The thesis humanoid (annex C.2, DESIGN.md's table): 80 kg, 19 bodies (12 links and 7 massless
/// intermediate bodies), nq = 25, nv = 24, eight foot contact points. See the module
/// documentation for names, order and the initial posture.
pub fn thesis_humanoid() -> Model {
    build_thesis("thesis-humanoid", true, true)
}

/// Chapter 5's model of Fig. 5.1 (b), 67.5 kg: the thesis humanoid without arms and with point
/// feet (no foot links or ankle joints), nv = 14, contacts `foot1_p0`, `foot2_p0` at the shank
/// tips. See the module documentation for how this reading was reached.
pub fn thesis_humanoid_noarms() -> Model {
    build_thesis("thesis-humanoid-noarms", false, false)
}

/// Chapter 5's model of Fig. 5.1 (a), 77.5 kg: the thesis humanoid with arms and point feet,
/// nv = 20, contacts `foot1_p0`, `foot2_p0` at the shank tips.
pub fn thesis_humanoid_arms_ch5() -> Model {
    build_thesis("thesis-humanoid-arms-ch5", true, false)
}

fn link(mass: f64) -> Inertia {
    Inertia::cylinder_y(mass, 0.05, 0.3, Vector3::new(0.0, -0.15, 0.0))
}

/// A floating-base serial chain of `n ≥ 1` bodies (the base and n − 1 links of 1 kg and 0.3 m on
/// revolute joints cycling through the x, y and z axes, each placement turned 0.3 rad about y),
/// for scaling studies: depth n, so CRBA costs O(n²).
pub fn chain(n: usize) -> Model {
    let n = n.max(1);
    let mut b = ModelBuilder::new(&format!("chain-{n}"));
    b.add_body(
        None,
        JointType::FreeFlyer,
        SE3::identity(),
        link(2.0),
        "body0",
        "root_joint",
    )
    .expect("the sample model is well formed");
    let axes = [Axis::X, Axis::Y, Axis::Z];
    for i in 1..n {
        b.add_body(
            Some(i - 1),
            JointType::Revolute(axes[i % 3]),
            SE3::new(rot_y(0.3), Vector3::new(0.0, -0.3, 0.0)),
            link(1.0),
            &format!("body{i}"),
            &format!("joint{i}"),
        )
        .expect("the sample model is well formed");
    }
    b.build().expect("the sample model is well formed")
}

/// A floating-base binary tree of `n ≥ 1` bodies (body i's parent is (i − 1)/2), links of 1 kg on
/// revolute joints about x, y, z and an oblique unit axis in turn, placements spread ±0.1 m
/// sideways and turned ±0.2 rad about z: depth ⌈log₂(n + 1)⌉, so CRBA costs O(n log n).
pub fn branching_tree(n: usize) -> Model {
    let n = n.max(1);
    let mut b = ModelBuilder::new(&format!("tree-{n}"));
    b.add_body(
        None,
        JointType::FreeFlyer,
        SE3::identity(),
        link(2.0),
        "body0",
        "root_joint",
    )
    .expect("the sample model is well formed");
    let oblique = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let axes = [Axis::X, Axis::Y, Axis::Z, Axis::Unit(oblique)];
    for i in 1..n {
        let side = if i % 2 == 1 { -1.0 } else { 1.0 };
        b.add_body(
            Some((i - 1) / 2),
            JointType::Revolute(axes[i % 4]),
            SE3::new(rot_z(0.2 * side), Vector3::new(0.1 * side, -0.3, 0.0)),
            link(1.0),
            &format!("body{i}"),
            &format!("joint{i}"),
        )
        .expect("the sample model is well formed");
    }
    b.build().expect("the sample model is well formed")
}

/// A floating-base robot that mixes prismatic and revolute joints, for the tests: a base
/// (10 kg) with a torso lift (prismatic along y), a head (revolute z), one arm with an oblique
/// shoulder (revolute about (1, 1, 0)/√2 under a turned placement), a telescopic forearm
/// (prismatic along an oblique axis under a turned placement), a wrist welded by a fixed joint
/// and two fingers (prismatic along +x and −x, 0.1 kg each), and two legs with a hip (revolute
/// x), a telescopic shank (prismatic along y, placement turned 0.2 rad about x) and an ankle
/// (revolute x). 27 kg, 14 bodies, nv = 18 (7 prismatic and 5 revolute joints after the
/// base). Initial configuration: the neutral one. No contact points.
pub fn prismatic_robot() -> Model {
    let mut b = ModelBuilder::new("prismatic-robot");
    let ok = "the sample model is well formed";
    let base = b
        .add_body(
            None,
            JointType::FreeFlyer,
            SE3::identity(),
            Inertia::cylinder_y(10.0, 0.15, 0.3, Vector3::new(0.0, 0.0, 0.02)),
            "base",
            "root_joint",
        )
        .expect(ok);
    let torso = b
        .add_body(
            Some(base),
            JointType::Prismatic(Axis::Y),
            tr(0.0, 0.2, 0.0),
            Inertia::cylinder_y(6.0, 0.12, 0.4, Vector3::new(0.01, 0.2, 0.0)),
            "torso",
            "lift",
        )
        .expect(ok);
    b.add_body(
        Some(torso),
        JointType::Revolute(Axis::Z),
        tr(0.0, 0.45, 0.0),
        Inertia::cylinder_y(1.5, 0.08, 0.15, Vector3::new(0.0, 0.08, 0.03)),
        "head",
        "neck",
    )
    .expect(ok);
    let upper = b
        .add_body(
            Some(torso),
            JointType::Revolute(Axis::Unit(Vector3::new(1.0, 1.0, 0.0))),
            SE3::new(rot_x(0.3), Vector3::new(-0.2, 0.35, 0.0)),
            Inertia::cylinder_y(1.2, 0.04, 0.3, Vector3::new(0.0, -0.15, 0.01)),
            "upper_arm",
            "shoulder",
        )
        .expect(ok);
    let fore = b
        .add_body(
            Some(upper),
            JointType::Prismatic(Axis::Unit(Vector3::new(0.2, -1.0, 0.1))),
            SE3::new(rot_z(0.4), Vector3::new(0.0, -0.3, 0.0)),
            Inertia::cylinder_y(0.8, 0.03, 0.25, Vector3::new(0.0, -0.12, 0.0)),
            "forearm",
            "telescope",
        )
        .expect(ok);
    let wrist = b
        .add_body(
            Some(fore),
            JointType::Fixed,
            SE3::new(rot_y(0.5), Vector3::new(0.0, -0.25, 0.0)),
            Inertia::cylinder_y(0.3, 0.03, 0.05, Vector3::zeros()),
            "wrist",
            "wrist_weld",
        )
        .expect(ok);
    for (name, axis, x) in [
        ("finger_left", Axis::X, 0.02),
        (
            "finger_right",
            Axis::Unit(Vector3::new(-1.0, 0.0, 0.0)),
            -0.02,
        ),
    ] {
        b.add_body(
            Some(wrist),
            JointType::Prismatic(axis),
            tr(x, -0.04, 0.0),
            Inertia::cylinder_y(0.1, 0.01, 0.05, Vector3::new(0.0, -0.025, 0.0)),
            name,
            &format!("{name}_joint"),
        )
        .expect(ok);
    }
    for (leg, x) in [("left", 0.1), ("right", -0.1)] {
        let thigh = b
            .add_body(
                Some(base),
                JointType::Revolute(Axis::X),
                tr(x, -0.15, 0.0),
                Inertia::cylinder_y(1.5, 0.05, 0.35, Vector3::new(0.0, -0.17, 0.0)),
                &format!("{leg}_thigh"),
                &format!("{leg}_hip"),
            )
            .expect(ok);
        let shank = b
            .add_body(
                Some(thigh),
                JointType::Prismatic(Axis::Y),
                SE3::new(rot_x(0.2), Vector3::new(0.0, -0.35, 0.0)),
                Inertia::cylinder_y(0.9, 0.04, 0.3, Vector3::new(0.0, -0.15, 0.0)),
                &format!("{leg}_shank"),
                &format!("{leg}_telescope"),
            )
            .expect(ok);
        b.add_body(
            Some(shank),
            JointType::Revolute(Axis::X),
            tr(0.0, -0.3, 0.0),
            Inertia::cylinder_y(0.45, 0.05, 0.05, Vector3::new(0.0, -0.02, 0.03)),
            &format!("{leg}_foot"),
            &format!("{leg}_ankle"),
        )
        .expect(ok);
    }
    b.build().expect(ok)
}

/// The `simple_humanoid.urdf` of example-robot-data (BSD-2-Clause, LAAS-CNRS et al.; copy in
/// `dynamics/data/urdf/` with its licence; the suite's test file), embedded in the crate.
pub const SIMPLE_HUMANOID_URDF: &str = include_str!("../data/urdf/simple_humanoid.urdf");

/// The URDF humanoid: [`SIMPLE_HUMANOID_URDF`] through [`crate::urdf::load_from_str`]
/// (130.8 kg, 29 revolute joints, one fixed joint merged, 30 bodies, nv = 35, no contact points).
pub fn simple_humanoid() -> Model {
    crate::urdf::load_from_str(SIMPLE_HUMANOID_URDF).expect("the embedded URDF is well formed")
}

pub use crate::urdf::urdf_upright_quaternion;
