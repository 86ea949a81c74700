//! Shared helpers of the integration tests: the models under test, seeded random states and
//! scaled comparisons.
#![allow(dead_code)]

use dynamics::sample_models;
use dynamics::{
    random_configuration, random_velocity, Axis, Inertia, JointType, Model, ModelBuilder, SE3,
};
use nalgebra::{DMatrix, DVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator of numbers uniform in [−1, 1].
pub struct Uniform(ChaCha8Rng);

impl Uniform {
    pub fn new(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }
    pub fn next(&mut self) -> f64 {
        self.0.random_range(-1.0..1.0)
    }
    pub fn vector3(&mut self) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next())
    }
}

/// A fixed-base arm with a fixed joint in the middle, rotated placements and oblique axes: it
/// exercises the code paths the floating-base humanoids do not.
pub fn fixed_base_arm() -> Model {
    let mut b = ModelBuilder::new("fixed-base-arm");
    let l = |m: f64| Inertia::cylinder_y(m, 0.05, 0.4, Vector3::new(0.01, -0.2, 0.02));
    let r = dynamics::spatial::rot_x(0.4) * dynamics::spatial::rot_z(-0.3);
    let b0 = b
        .add_body(
            None,
            JointType::Revolute(Axis::Y),
            SE3::new(r, Vector3::new(0.1, 1.0, 0.0)),
            l(2.0),
            "link0",
            "j0",
        )
        .unwrap();
    let b1 = b
        .add_body(
            Some(b0),
            JointType::Revolute(Axis::Unit(Vector3::new(1.0, 1.0, 0.0))),
            SE3::new(r.transpose(), Vector3::new(0.0, -0.4, 0.05)),
            l(1.5),
            "link1",
            "j1",
        )
        .unwrap();
    let b2 = b
        .add_body(
            Some(b1),
            JointType::Fixed,
            SE3::new(r, Vector3::new(0.0, -0.4, 0.0)),
            l(0.7),
            "link2",
            "weld",
        )
        .unwrap();
    let b3 = b
        .add_body(
            Some(b2),
            JointType::Revolute(Axis::X),
            SE3::from_translation(Vector3::new(0.0, -0.3, 0.0)),
            l(1.0),
            "link3",
            "j3",
        )
        .unwrap();
    b.add_body(
        Some(b1),
        JointType::Revolute(Axis::Z),
        SE3::from_translation(Vector3::new(0.05, -0.1, 0.0)),
        l(0.5),
        "branch",
        "j4",
    )
    .unwrap();
    b.add_contact_point("tip", b3, Vector3::new(0.0, -0.4, 0.0))
        .unwrap();
    b.build().unwrap()
}

/// A fixed-base robot on a linear rail: the root joint is prismatic along an oblique axis under a
/// turned placement, then a revolute joint, a second prismatic joint (axis-aligned, placement
/// not turned) and a revolute leaf — the fixed-root paths of the prismatic code.
pub fn rail_arm() -> Model {
    let mut b = ModelBuilder::new("rail-arm");
    let l = |m: f64| Inertia::cylinder_y(m, 0.05, 0.4, Vector3::new(0.02, -0.2, 0.01));
    let carriage = b
        .add_body(
            None,
            JointType::Prismatic(Axis::Unit(Vector3::new(1.0, 0.2, -0.3))),
            SE3::new(dynamics::spatial::rot_z(0.3), Vector3::new(0.0, 1.0, 0.0)),
            l(3.0),
            "carriage",
            "rail",
        )
        .unwrap();
    let link1 = b
        .add_body(
            Some(carriage),
            JointType::Revolute(Axis::Z),
            SE3::from_translation(Vector3::new(0.0, -0.4, 0.0)),
            l(1.5),
            "link1",
            "j1",
        )
        .unwrap();
    let slider = b
        .add_body(
            Some(link1),
            JointType::Prismatic(Axis::Y),
            SE3::from_translation(Vector3::new(0.0, -0.4, 0.05)),
            l(1.0),
            "slider",
            "slide",
        )
        .unwrap();
    let tip = b
        .add_body(
            Some(slider),
            JointType::Revolute(Axis::X),
            SE3::new(dynamics::spatial::rot_y(-0.4), Vector3::new(0.0, -0.4, 0.0)),
            l(0.6),
            "tip",
            "j3",
        )
        .unwrap();
    b.add_contact_point("tip_point", tip, Vector3::new(0.0, -0.4, 0.0))
        .unwrap();
    b.build().unwrap()
}

/// The floating-base models every identity is checked on: the two humanoids of the issue, the
/// chapter-5 variant, a generated tree with oblique axes and rotated placements, and the robot
/// with prismatic joints.
pub fn floating_models() -> Vec<Model> {
    vec![
        sample_models::thesis_humanoid(),
        sample_models::simple_humanoid(),
        sample_models::thesis_humanoid_noarms(),
        sample_models::branching_tree(12),
        sample_models::prismatic_robot(),
    ]
}

/// `floating_models()`, the fixed-base arm and the rail arm.
pub fn all_models() -> Vec<Model> {
    let mut m = floating_models();
    m.push(fixed_base_arm());
    m.push(rail_arm());
    m
}

/// A random state (q, v, a) of `model`.
pub fn random_state(model: &Model, u: &mut Uniform) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let q = random_configuration(model, &mut || u.next());
    let v = random_velocity(model, 2.0, &mut || u.next());
    let a = random_velocity(model, 3.0, &mut || u.next());
    (q, v, a)
}

/// Largest absolute entry.
pub fn max_abs(x: &DMatrix<f64>) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Asserts `|a − b|∞ ≤ tol · max(1, |b|∞)`.
#[track_caller]
pub fn assert_close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    assert_eq!(a.shape(), b.shape(), "{what}: shapes differ");
    let err = max_abs(&(a - b));
    let scale = max_abs(b).max(1.0);
    assert!(
        err <= tol * scale,
        "{what}: error {err:.3e} > {tol:.1e} × {scale:.3e}"
    );
}

/// [`assert_close`] for vectors (any nalgebra vector converted to a column matrix).
#[track_caller]
pub fn assert_close_v(a: &[f64], b: &[f64], tol: f64, what: &str) {
    let a = DMatrix::from_column_slice(a.len(), 1, a);
    let b = DMatrix::from_column_slice(b.len(), 1, b);
    assert_close(&a, &b, tol, what);
}
