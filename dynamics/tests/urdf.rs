//! The URDF loader: prismatic and continuous joints, tolerance of what real URDFs hold beside the
//! dynamics (meshes without a file name, gazebo, transmission, ros2_control, sensors, unknown
//! elements), and errors that name the real fault, each on a tiny inline URDF.

use dynamics::nalgebra::Vector3;
use dynamics::{crba, forward_kinematics, urdf, Data, JointType, ModelError};

const INERTIAL: &str = r#"<inertial><origin xyz="0.01 0.02 0.03" rpy="0.1 0.2 0.3"/>
    <mass value="1.5"/><inertia ixx="0.1" ixy="0.01" ixz="0.0" iyy="0.2" iyz="0.0" izz="0.3"/></inertial>"#;

/// `<robot>` around `body`.
fn robot(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"t\">\n{body}\n</robot>")
}

fn link(name: &str) -> String {
    format!("<link name=\"{name}\">{INERTIAL}</link>")
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><origin xyz=\"0 0 0.1\" rpy=\"0 0.2 0\"/>\
         <axis xyz=\"0 1 0\"/><parent link=\"{parent}\"/><child link=\"{child}\"/></joint>"
    )
}

#[track_caller]
fn error_of(text: &str) -> String {
    match urdf::load_from_str(text) {
        Err(ModelError::Urdf(m)) => m,
        Err(e) => panic!("not a URDF error: {e}"),
        Ok(m) => panic!("loaded a model '{}' from a faulty URDF", m.name()),
    }
}

#[test]
fn prismatic_and_continuous_joints_load() {
    let text = robot(&format!(
        r#"{}{}{}
        <joint name="slide" type="prismatic"><origin xyz="0 0 0.2" rpy="0.3 0 0"/><axis xyz="0 0 2"/>
          <parent link="base"/><child link="carriage"/><limit lower="-0.1" upper="0.4" effort="300" velocity="0.5"/></joint>
        <joint name="spin" type="continuous"><parent link="carriage"/><child link="wheel"/>
          <limit effort="10" velocity="3"/></joint>"#,
        link("base"),
        link("carriage"),
        link("wheel")
    ));
    let m = urdf::load_from_str(&text).unwrap();
    assert_eq!((m.nq(), m.nv(), m.nbodies()), (9, 8, 3));
    let slide = &m.bodies()[m.body_index("carriage").unwrap()];
    assert_eq!(
        slide.joint,
        JointType::Prismatic(dynamics::Axis::Z),
        "axis normalised"
    );
    let l = slide.limits.unwrap();
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (-0.1, 0.4, 300.0, 0.5)
    );
    let spin = &m.bodies()[m.body_index("wheel").unwrap()];
    assert_eq!(
        spin.joint,
        JointType::Revolute(dynamics::Axis::X),
        "default axis x"
    );
    assert!(
        spin.limits.is_none(),
        "a continuous joint has no position limits"
    );
    // Moving the slide by d moves the carriage by d along its axis, turned by the origin's roll.
    let mut d = Data::new(&m);
    let mut q = dynamics::neutral(&m);
    forward_kinematics(&m, &mut d, &q).unwrap();
    let p0 = d.o_m_i[1].translation;
    q[slide.idx_q] = 0.25;
    forward_kinematics(&m, &mut d, &q).unwrap();
    let expect = dynamics::spatial::rot_x(0.3) * Vector3::new(0.0, 0.0, 0.25);
    assert!((d.o_m_i[1].translation - p0 - expect).norm() < 1e-15);
    // The slide's diagonal entry of M is the mass it carries.
    let mm = crba(&m, &mut d, &q).unwrap();
    assert!((mm[(slide.idx_v, slide.idx_v)] - 3.0).abs() < 1e-13);
}

#[test]
fn what_the_dynamics_does_not_read_is_skipped() {
    let plain = robot(&format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j", "revolute", "a", "b")
    ));
    let noisy = robot(&format!(
        r#"<material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
        <link name="a">{INERTIAL}
          <visual><geometry><mesh/></geometry></visual>
          <collision name="c"><geometry><mesh scale="1 1 1"/></geometry></collision>
          <sensor name="imu" type="imu"><parent link="a"/></sensor>
          <something_new value="?"/></link>
        <link name="b">{INERTIAL}<visual><geometry><mesh filename=""/></geometry></visual></link>
        <!-- <joint name="commented" type="floating"><parent link="world"/><child link="a"/></joint> -->
        <joint name="j" type="revolute"><origin xyz="0 0 0.1" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
          <parent link="a"/><child link="b"/><limit effort="1" velocity="1"/>
          <dynamics damping="0.1"/><safety_controller k_velocity="1"/><calibration rising="0"/>
          <mimic joint="x"/></joint>
        <transmission name="t"><type>transmission_interface/SimpleTransmission</type>
          <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint></transmission>
        <gazebo reference="a"><sensor type="camera" name="cam"/></gazebo>
        <ros2_control name="sys" type="system"><hardware><plugin>x</plugin></hardware>
          <joint name="j"><command_interface name="position"/></joint></ros2_control>"#
    ));
    let a = urdf::load_from_str(&plain).unwrap();
    let b = urdf::load_from_str(&noisy).unwrap();
    assert_eq!((a.nv(), a.nbodies()), (b.nv(), b.nbodies()));
    assert_eq!(a.mass(), b.mass());
    let q = dynamics::neutral(&a);
    let ma = crba(&a, &mut Data::new(&a), &q).unwrap().clone();
    let mb = crba(&b, &mut Data::new(&b), &q).unwrap().clone();
    assert_eq!(ma, mb);
    // A link without <inertial> is massless; a joint without <origin> sits at the parent origin.
    let bare = robot(
        r#"<link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#,
    );
    let m = urdf::load_from_str(&bare).unwrap();
    assert_eq!((m.mass(), m.nv()), (0.0, 6));
}

#[test]
fn a_file_without_links_says_so() {
    // ur3.urdf of example-robot-data: a comment and nothing else inside <robot>.
    let ur3 = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!-- generated -->\n\
               <robot xmlns:xacro=\"http://wiki.ros.org/xacro\">\n  <!-- Author -->\n</robot>";
    assert_eq!(error_of(ur3), "the URDF holds no <link>");
    assert_eq!(error_of("<robot name='x'/>"), "the URDF holds no <link>");
}

#[test]
fn a_cycle_is_named_with_its_links() {
    let text = robot(&format!(
        "{}{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("ab", "revolute", "a", "b"),
        joint("bc", "revolute", "b", "c"),
        joint("ca", "revolute", "c", "a")
    ));
    let e = error_of(&text);
    assert!(e.contains("cycle") && e.contains("no root link"), "{e}");
    assert!(
        ["a → b → c → a", "b → c → a → b", "c → a → b → c"]
            .iter()
            .any(|c| e.contains(c)),
        "{e}"
    );
    // A cycle beside a proper tree: the root exists, the cycle's links are not reached.
    let text = robot(&format!(
        "{}{}{}{}{}{}{}",
        link("r"),
        link("a"),
        link("b"),
        link("x"),
        joint("ra", "fixed", "r", "a"),
        joint("bx", "revolute", "b", "x"),
        joint("xb", "revolute", "x", "b")
    ));
    let e = error_of(&text);
    assert!(
        e.contains("not connected to the root 'r'") && e.contains("cycle"),
        "{e}"
    );
    assert!(e.contains("b → x → b") || e.contains("x → b → x"), "{e}");
    // A joint from a link to itself.
    let text = robot(&format!(
        "{}{}",
        link("a"),
        joint("self", "revolute", "a", "a")
    ));
    assert!(error_of(&text).contains("both parent and child"));
}

#[test]
fn faults_of_joints_and_links_are_named() {
    let ab = format!("{}{}", link("a"), link("b"));
    // A joint naming a link the file does not define.
    let e = error_of(&robot(&format!("{ab}{}", joint("j", "fixed", "a", "zz"))));
    assert!(
        e.contains("joint 'j'") && e.contains("child link 'zz'"),
        "{e}"
    );
    let e = error_of(&robot(&format!("{ab}{}", joint("j", "fixed", "yy", "b"))));
    assert!(e.contains("parent link 'yy'"), "{e}");
    // Missing <parent>, <child>.
    let e = error_of(&robot(&format!(
        r#"{ab}<joint name="j" type="fixed"><child link="b"/></joint>"#
    )));
    assert!(e.contains("joint 'j'") && e.contains("no <parent"), "{e}");
    let e = error_of(&robot(&format!(
        r#"{ab}<joint name="j" type="fixed"><parent link="a"/><child/></joint>"#
    )));
    assert!(e.contains("no <child"), "{e}");
    // Several roots.
    let e = error_of(&robot(&format!("{ab}{}", link("c"))));
    assert!(
        e.contains("several root links") && e.contains("a, b, c"),
        "{e}"
    );
    // A link that is the child of two joints.
    let e = error_of(&robot(&format!(
        "{ab}{}{}{}",
        link("c"),
        joint("j1", "fixed", "a", "b"),
        joint("j2", "fixed", "c", "b")
    )));
    assert!(
        e.contains("link 'b' is the child of two joints ('j1' and 'j2')"),
        "{e}"
    );
    // Duplicate names.
    let e = error_of(&robot(&format!("{ab}{}", link("a"))));
    assert_eq!(e, "two links are called 'a'");
    let e = error_of(&robot(&format!(
        "{ab}{}{}{}",
        link("c"),
        joint("j", "fixed", "a", "b"),
        joint("j", "fixed", "a", "c")
    )));
    assert_eq!(e, "two joints are called 'j'");
    // Names and types.
    let e = error_of(&robot(&format!("{ab}<link>{INERTIAL}</link>")));
    assert!(e.contains("a <link>") && e.contains("has no name"), "{e}");
    let e = error_of(&robot(&format!(
        r#"{ab}<joint name="j"><parent link="a"/><child link="b"/></joint>"#
    )));
    assert!(e.contains("joint 'j'") && e.contains("no type"), "{e}");
    let e = error_of(&robot(&format!("{ab}{}", joint("j", "hinge", "a", "b"))));
    assert!(e.contains("unknown type 'hinge'"), "{e}");
    for kind in ["floating", "planar"] {
        let e = error_of(&robot(&format!("{ab}{}", joint("j", kind, "a", "b"))));
        assert!(
            e.contains(&format!("joint 'j' is of type {kind}")) && e.contains("does not model"),
            "{e}"
        );
    }
    // A zero axis on a moving joint (fine on a fixed one).
    let zero = robot(&format!(
        r#"{ab}<joint name="j" type="prismatic"><axis xyz="0 0 0"/><parent link="a"/><child link="b"/></joint>"#
    ));
    assert!(error_of(&zero).contains("joint 'j'") && error_of(&zero).contains("zero axis"));
    assert!(urdf::load_from_str(&zero.replace("prismatic", "fixed")).is_ok());
}

#[test]
fn bad_numbers_and_inertias_are_named() {
    let with = |inertial: &str| robot(&format!("<link name=\"a\">{inertial}</link>"));
    let e = error_of(&with(
        r#"<inertial><mass value="-2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("link 'a' has a negative mass"), "{e}");
    let e = error_of(&with(
        r#"<inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("link 'a'") && e.contains("no iyz"), "{e}");
    let e = error_of(&with(r#"<inertial><mass value="2"/></inertial>"#));
    assert!(e.contains("no <inertia>"), "{e}");
    let e = error_of(&with(
        r#"<inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("no <mass>"), "{e}");
    let e = error_of(&with(
        r#"<inertial><origin xyz="0 x 0"/><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("'x', not a number"), "{e}");
    let e = error_of(&with(
        r#"<inertial><origin rpy="0 0"/><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("needs 3 numbers"), "{e}");
    let e = error_of(&with(
        r#"<inertial><mass value="inf"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(e.contains("not finite"), "{e}");
}

#[test]
fn documents_that_are_not_urdf_are_named() {
    let e = error_of("<robot name='x'>\n<link name='a'>\n</robot>");
    assert!(e.contains("malformed XML") && e.contains("line"), "{e}");
    assert_eq!(
        error_of("<sdf><model/></sdf>"),
        "the document's root element is <sdf>, not <robot>"
    );
    assert!(error_of("").contains("no XML element"));
    // A file path that does not exist, and a file error that names the file.
    let e = urdf::load("/nonexistent/robot.urdf")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot read /nonexistent/robot.urdf"), "{e}");
    let dir = std::env::temp_dir().join(format!("hqp-urdf-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("empty.urdf");
    std::fs::write(&path, "<robot name='e'></robot>").unwrap();
    let e = urdf::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("empty.urdf") && e.contains("holds no <link>"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
