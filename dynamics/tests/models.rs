//! The sample models and the URDF loader: masses, sizes, the initial posture, and errors on bad
//! input.

mod common;

use common::*;
use dynamics::sample_models::{
    self, thesis_humanoid, thesis_humanoid_arms_ch5, thesis_humanoid_noarms,
};
use dynamics::{
    aba, com, contact_kinematics, crba, forward_kinematics, initial_posture, integrate, rnea, urdf,
    validate_configuration, Data, ModelError,
};
use nalgebra::{DVector, Vector3};

#[test]
fn thesis_humanoid_matches_design_table() {
    let m = thesis_humanoid();
    assert!((m.mass() - 80.0).abs() < 1e-12);
    assert_eq!(m.nv(), 24);
    assert_eq!(m.nq(), 25);
    assert_eq!(m.nv() - 6, 18, "18 actuated degrees of freedom");
    assert_eq!(m.nbodies(), 19);
    assert_eq!(m.contact_points().len(), 8);
    let names = m.joint_names();
    assert_eq!(names.len(), 19);
    assert_eq!(
        &names[..6],
        &[
            "root_joint",
            "hip1_x",
            "hip1_z",
            "knee1",
            "ankle1_x",
            "ankle1_z"
        ]
    );
    assert_eq!(m.velocity_names().len(), 24);
    // Link masses and the cylinder inertia of the thigh (m = 8.5, h = 0.5, COM (0, −0.25, 0)).
    let thigh = &m.bodies()[m.body_index("thigh1").unwrap()];
    assert_eq!(thigh.inertia.mass, 8.5);
    let ic = thigh.inertia.inertia_about_com();
    assert!((ic[(0, 0)] - 8.5 * (3.0 * 0.01 + 0.25) / 12.0).abs() < 1e-12);
    assert!((ic[(1, 1)] - 0.5 * 8.5 * 0.01).abs() < 1e-12);
    assert!((thigh.inertia.com() - Vector3::new(0.0, -0.25, 0.0)).norm() < 1e-15);
    // Massless intermediate bodies of the 2-DoF joints.
    for b in [
        "hip1_x_link",
        "ankle2_x_link",
        "torso_x_link",
        "shoulder1_x_link",
    ] {
        assert_eq!(m.bodies()[m.body_index(b).unwrap()].inertia.mass, 0.0);
    }
    // Leg 1 and arm 1 at x = −0.2.
    let hip1 = &m.bodies()[m.body_index("hip1_x_link").unwrap()];
    assert_eq!(hip1.placement.translation, Vector3::new(-0.2, 0.0, 0.0));
    let sh2 = &m.bodies()[m.body_index("shoulder2_x_link").unwrap()];
    assert_eq!(sh2.placement.translation, Vector3::new(0.2, 0.6, 0.0));
}

#[test]
fn initial_feet_stand_at_minus_point_eight() {
    let m = thesis_humanoid();
    let mut d = Data::new(&m);
    let q = initial_posture(&m);
    assert_eq!(q.len(), 25);
    assert_eq!(&q.as_slice()[..7], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    contact_kinematics(&m, &mut d, &q, &DVector::zeros(m.nv())).unwrap();
    let expect = -2.0 * 0.5 * 0.6435f64.cos();
    for (c, p) in d.contact_positions.iter().enumerate() {
        assert!((p.y - expect).abs() < 1e-12, "contact {c} at y = {}", p.y);
        assert!(
            (p.y + 0.8).abs() < 1e-6,
            "the thesis's −0.8 to its rounding"
        );
    }
    // The feet are flat and the contact rectangle is 0.2 × 0.2 around each ankle, under the hips.
    let p = &d.contact_positions;
    assert!((p[0].x - (-0.2 + 0.1)).abs() < 1e-12 && (p[3].x - (-0.2 - 0.1)).abs() < 1e-12);
    assert!((p[0].z - 0.1).abs() < 1e-12 && (p[1].z + 0.1).abs() < 1e-12);
    assert!((p[4].x - 0.3).abs() < 1e-12);
    let foot = m.body_index("foot1").unwrap();
    let r = d.o_m_i[foot].rotation;
    assert!((r - nalgebra::Matrix3::identity()).norm() < 1e-12);
    // Elbows at −π/2: the forearms point forward (+z) or backward horizontally.
    let fa = m.body_index("forearm1").unwrap();
    let dir = d.o_m_i[fa].rotation * Vector3::new(0.0, -1.0, 0.0);
    assert!(dir.y.abs() < 1e-12 && (dir.z.abs() - 1.0).abs() < 1e-12);
}

#[test]
fn chapter5_variants() {
    let na = thesis_humanoid_noarms();
    assert!((na.mass() - 67.5).abs() < 1e-12);
    assert_eq!((na.nq(), na.nv()), (15, 14));
    assert_eq!(na.contact_points().len(), 2);
    let wa = thesis_humanoid_arms_ch5();
    assert!((wa.mass() - 77.5).abs() < 1e-12);
    assert_eq!((wa.nq(), wa.nv()), (21, 20));
    for m in [&na, &wa] {
        let mut d = Data::new(m);
        contact_kinematics(m, &mut d, &initial_posture(m), &DVector::zeros(m.nv())).unwrap();
        for p in &d.contact_positions {
            assert!((p.y + 0.8).abs() < 1e-6);
        }
        assert!(m.body_index("foot1").is_err() && m.body_index("shank2").is_ok());
    }
}

/// Sums the masses and counts the joint types of a URDF text with plain string scanning
/// (independent of urdf-rs).
fn scan_urdf(text: &str) -> (f64, usize, usize) {
    let mut mass = 0.0;
    for piece in text.split("<mass value=\"").skip(1) {
        let end = piece.find('"').unwrap();
        mass += piece[..end].trim().parse::<f64>().unwrap();
    }
    let revolute = text.matches("type=\"revolute\"").count();
    let fixed = text.matches("type=\"fixed\"").count();
    (mass, revolute, fixed)
}

#[test]
fn urdf_model_matches_the_file() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/urdf/simple_humanoid.urdf"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let (mass, revolute, fixed) = scan_urdf(&text);
    assert_eq!((revolute, fixed), (29, 1));
    let m = urdf::load(path).unwrap();
    assert!((m.mass() - mass).abs() < 1e-9, "{} vs {mass}", m.mass());
    assert!((m.mass() - 130.8).abs() < 1e-9);
    assert_eq!(m.nv(), 6 + revolute);
    assert_eq!(m.nq(), 7 + revolute);
    assert_eq!(m.nbodies(), 1 + revolute, "the fixed joint is merged");
    assert_eq!(m.joint_names().len(), 1 + revolute);
    assert_eq!(m.name(), "simple_humanoid");
    // The merged link BODY is a frame of the root body, and carries the root's 27 kg.
    let body = m.frame("BODY").unwrap();
    assert_eq!(body.body, 0);
    assert_eq!(m.bodies()[0].name, "base_link");
    assert!((m.bodies()[0].inertia.mass - 27.0).abs() < 1e-12);
    // Pre-order: the first revolute joint in the file comes first, followed by its subtree.
    let names = m.joint_names();
    assert_eq!(&names[1..4], &["RLEG_HIP_R", "RLEG_HIP_P", "RLEG_HIP_Y"]);
    // The embedded copy is the same model.
    let e = sample_models::simple_humanoid();
    assert_eq!(e.nv(), m.nv());
    assert!((e.mass() - m.mass()).abs() < 1e-12);
    // Limits are kept.
    let knee = m.body_index("RLEG_LINK4").unwrap();
    let lim = m.bodies()[knee].limits.unwrap();
    assert_eq!((lim.lower, lim.upper, lim.effort), (0.0, 2.618, 300.0));
}

#[test]
fn urdf_initial_posture_stands_the_robot_up() {
    let m = sample_models::simple_humanoid();
    let mut d = Data::new(&m);
    let q = initial_posture(&m);
    validate_configuration(&m, &q).unwrap();
    forward_kinematics(&m, &mut d, &q).unwrap();
    let r = d.o_m_i[0].rotation;
    assert!(
        (r * Vector3::z() - Vector3::y()).norm() < 1e-12,
        "URDF up is world up"
    );
    assert!(
        (r * Vector3::x() - Vector3::z()).norm() < 1e-12,
        "URDF forward is world +z"
    );
    // Standing: the ankles are below the waist.
    let ankle = m.body_index("l_ankle").unwrap();
    assert!(d.o_m_i[ankle].translation.y < -0.5);
    let c = *com(&m, &mut d, &q).unwrap();
    assert!(c.y > d.o_m_i[ankle].translation.y);
}

#[test]
fn urdf_errors_are_values() {
    assert!(matches!(
        urdf::load("/nonexistent/robot.urdf"),
        Err(ModelError::Urdf(_))
    ));
    assert!(matches!(
        urdf::load_from_str("<robot name='x'><link"),
        Err(ModelError::Urdf(_))
    ));
    let planar = r#"<robot name="p"><link name="a"/><link name="b"/>
        <joint name="j" type="planar"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = urdf::load_from_str(planar).unwrap_err();
    assert!(e.to_string().contains("type planar"), "{e}");
    let two_roots = r#"<robot name="p"><link name="a"/><link name="b"/></robot>"#;
    assert!(urdf::load_from_str(two_roots)
        .unwrap_err()
        .to_string()
        .contains("several root"));
    let bad_link = r#"<robot name="p"><link name="a"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#;
    assert!(urdf::load_from_str(bad_link).is_err());
    let negative = r#"<robot name="p"><link name="a"><inertial><mass value="-1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
    assert!(urdf::load_from_str(negative).is_err());
    // A continuous joint with an oblique axis and rotated origins loads and is consistent.
    let ok = r#"<robot name="c"><link name="a"><inertial><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/>
        <mass value="2"/><inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
        <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
        <link name="c"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
        <joint name="j1" type="continuous"><origin xyz="0 0.1 0.2" rpy="0.3 0 0"/><axis xyz="1 1 0"/>
        <parent link="a"/><child link="b"/></joint>
        <joint name="w" type="fixed"><origin xyz="0 0 0.3" rpy="0 0.5 0"/><parent link="b"/><child link="c"/></joint>
        </robot>"#;
    let m = urdf::load_from_str(ok).unwrap();
    assert_eq!((m.nv(), m.nbodies()), (7, 2));
    assert!((m.mass() - 3.5).abs() < 1e-12);
    assert_eq!(m.frame("c").unwrap().body, 1);
    let m = m
        .with_contact_point("tip", "c", Vector3::new(0.0, 0.0, 0.1))
        .unwrap();
    assert_eq!(m.contact_points()[0].body, 1);
    assert!(
        (m.contact_points()[0].position
            - Vector3::new(0.5f64.sin() * 0.1, 0.0, 0.3 + 0.5f64.cos() * 0.1))
        .norm()
            < 1e-12
    );
}

#[test]
fn algorithms_reject_bad_sizes_and_mismatched_data() {
    let m = thesis_humanoid();
    let other = thesis_humanoid_noarms();
    let mut d = Data::new(&m);
    let mut wrong = Data::new(&other);
    let q = initial_posture(&m);
    let v = DVector::zeros(m.nv());
    assert!(matches!(
        crba(&m, &mut wrong, &q),
        Err(ModelError::DataMismatch(_))
    ));
    assert!(matches!(
        rnea(&m, &mut d, &q, &v, &DVector::zeros(3), None),
        Err(ModelError::Dimension { what: "a", .. })
    ));
    assert!(matches!(
        aba(&m, &mut d, &DVector::zeros(4), &v, &v, None),
        Err(ModelError::Dimension { what: "q", .. })
    ));
    let fext = vec![dynamics::Force::zero(); 2];
    assert!(rnea(&m, &mut d, &q, &v, &v, Some(&fext)).is_err());
    // A zero quaternion is an error, not NaN.
    let mut q0 = q.clone();
    q0.rows_mut(3, 4).fill(0.0);
    assert!(matches!(
        crba(&m, &mut d, &q0),
        Err(ModelError::InvalidState(_))
    ));
    // validate_configuration: non-unit quaternion and NaN.
    let mut q1 = q.clone();
    q1[3] = 1.1;
    assert!(validate_configuration(&m, &q1).is_err());
    q1[3] = 1.0 + 1e-8;
    assert!(validate_configuration(&m, &q1).is_ok());
    dynamics::normalize_configuration(&m, &mut q1).unwrap();
    assert_eq!(q1[3], 1.0);
    q1[10] = f64::NAN;
    assert!(validate_configuration(&m, &q1).is_err());
    let mut qo = DVector::zeros(5);
    assert!(integrate(&m, &q, &v, 0.1, &mut qo).is_err());
    // Jacobian output of the wrong size, body index out of range.
    let mut j = nalgebra::DMatrix::zeros(3, 3);
    forward_kinematics(&m, &mut d, &q).unwrap();
    assert!(dynamics::point_jacobian(&m, &d, 0, &Vector3::zeros(), &mut j).is_err());
    let mut j = nalgebra::DMatrix::zeros(3, m.nv());
    assert!(matches!(
        dynamics::point_jacobian(&m, &d, 99, &Vector3::zeros(), &mut j),
        Err(ModelError::BodyIndex { .. })
    ));
    // The model builder refuses inconsistent trees.
    let mut b = dynamics::ModelBuilder::new("bad");
    let i = dynamics::Inertia::zero();
    let se3 = dynamics::SE3::identity();
    assert!(b
        .add_body(Some(0), dynamics::JointType::Fixed, se3, i, "a", "j")
        .is_err());
    b.add_body(None, dynamics::JointType::FreeFlyer, se3, i, "a", "j")
        .unwrap();
    assert!(b
        .add_body(Some(0), dynamics::JointType::FreeFlyer, se3, i, "b", "k")
        .is_err());
    assert!(b
        .add_body(
            Some(0),
            dynamics::JointType::Revolute(dynamics::Axis::Unit(Vector3::zeros())),
            se3,
            i,
            "b",
            "k"
        )
        .is_err());
    let e = b
        .add_body(
            Some(0),
            dynamics::JointType::Prismatic(dynamics::Axis::Unit(Vector3::new(0.0, f64::NAN, 0.0))),
            se3,
            i,
            "b",
            "slide",
        )
        .unwrap_err();
    assert!(e.to_string().contains("prismatic joint 'slide'"), "{e}");
    assert!(
        b.add_body(Some(0), dynamics::JointType::Fixed, se3, i, "a", "k")
            .is_err(),
        "duplicate name"
    );
}

#[test]
fn generated_models_have_the_requested_size() {
    for n in [1, 10, 37] {
        let c = sample_models::chain(n);
        assert_eq!((c.nbodies(), c.nv()), (n, n + 5));
        let t = sample_models::branching_tree(n);
        assert_eq!((t.nbodies(), t.nv()), (n, n + 5));
        if n > 2 {
            assert_eq!(t.bodies()[n - 1].parent, Some((n - 2) / 2));
        }
    }
    let fixed = fixed_base_arm();
    assert!(!fixed.is_floating_base());
    assert_eq!(fixed.nq(), fixed.nv());
}

#[test]
fn prismatic_robot_matches_its_description() {
    let m = sample_models::prismatic_robot();
    assert!((m.mass() - 25.7).abs() < 1e-12);
    assert_eq!((m.nbodies(), m.nq(), m.nv()), (14, 19, 18));
    let prismatic = m
        .bodies()
        .iter()
        .filter(|b| matches!(b.joint, dynamics::JointType::Prismatic(_)))
        .count();
    assert_eq!(prismatic, 6);
    // The lift translates the torso along the base's y axis by exactly q, without turning it.
    let mut d = Data::new(&m);
    let lift = m.body_index("torso").unwrap();
    let mut q = initial_posture(&m);
    forward_kinematics(&m, &mut d, &q).unwrap();
    let p0 = d.o_m_i[lift].translation;
    q[m.bodies()[lift].idx_q] = 0.37;
    forward_kinematics(&m, &mut d, &q).unwrap();
    assert!((d.o_m_i[lift].translation - p0 - Vector3::new(0.0, 0.37, 0.0)).norm() < 1e-15);
    assert!((d.o_m_i[lift].rotation - nalgebra::Matrix3::identity()).norm() < 1e-15);
    // A finger's diagonal entry of M is its mass (a pure translation of a point mass body).
    let mm = crba(&m, &mut d, &q).unwrap();
    let finger = &m.bodies()[m.body_index("finger_left").unwrap()];
    assert!((mm[(finger.idx_v, finger.idx_v)] - 0.1).abs() < 1e-14);
    // Gravity on the lift: the generalised force holding the upper body up is its weight.
    let v = DVector::zeros(m.nv());
    let tau = rnea(&m, &mut d, &q, &v, &v, None).unwrap();
    let upper: f64 = ["torso", "head", "upper_arm", "forearm", "wrist"]
        .iter()
        .map(|n| m.bodies()[m.body_index(n).unwrap()].inertia.mass)
        .sum::<f64>()
        + 0.2;
    assert!((tau[m.bodies()[lift].idx_v] - upper * 9.81).abs() < 1e-10);
    assert_eq!(m.velocity_names()[m.bodies()[lift].idx_v], "lift");
}
