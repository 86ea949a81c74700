//! Robot descriptions (`robots/*.json`): the shipped TALOS and G1 descriptions load, their
//! standing wbc-qp at the nominal posture is solved and its contact forces carry the robot's
//! weight, their scenarios start with both feet (or foot 1) on the ground, upright; and a
//! description with a missing frame, joint or file is a clear error.

use std::path::{Path, PathBuf};

use dynamics::{centroidal_momentum, Data};
use problems::control::{scenario_for_robot, SCENARIO_NAMES};
use problems::robot::{Robot, RobotDescription};
use problems::wbc_qp::{build_wbc_qp, BalanceReferences, WbcQpParams};
use problems::RobotState;
use solvers::{solve_once, solver_by_name, Settings, Status, ToleranceProfile};

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn load(name: &str) -> Robot {
    Robot::load(&robots_dir().join(format!("{name}.json")))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_shipped_robots_stand_on_their_feet_in_a_standing_qp() {
    for (name, nv) in [("talos", 38), ("g1", 35)] {
        let robot = load(name);
        let model = &robot.model;
        assert_eq!(model.nv(), nv, "{name}");
        assert_eq!(model.contact_points().len(), 8, "{name}");
        let sc = scenario_for_robot("ch3-1", &robot).unwrap();
        let contacts = sc.contact_set(model).unwrap();
        assert_eq!(contacts.len(), 8, "{name}");
        let state = RobotState {
            q: sc.initial.q.clone(),
            v: sc.initial.v.clone(),
        };
        let mut data = Data::new(model);
        centroidal_momentum(model, &mut data, &state.q, &state.v).unwrap();
        let refs = BalanceReferences {
            com: data.com,
            posture: sc.posture.clone(),
            contact_accelerations: Vec::new(),
        };
        let inst = build_wbc_qp(
            model,
            &mut data,
            &state,
            &contacts,
            &refs,
            &WbcQpParams::default(),
        )
        .unwrap();
        let sol = solve_once(
            solver_by_name("clarabel").unwrap(),
            &inst.qp,
            &Settings::for_profile(ToleranceProfile::High),
        )
        .unwrap();
        assert_eq!(sol.status, Status::Solved, "{name}");
        // At rest with the COM on its target the momentum task asks for no change of momentum:
        // the contact forces carry the weight, m g upwards (y), nothing sideways.
        let weight = model.mass() * 9.81;
        let f = inst.layout.forces(&sol.x);
        let total: [f64; 3] = [0, 1, 2].map(|k| f.iter().skip(k).step_by(3).sum::<f64>());
        assert!(
            (total[1] - weight).abs() <= 1e-3 * weight,
            "{name}: vertical force {} N for a weight of {weight} N",
            total[1]
        );
        assert!(
            total[0].abs().max(total[2].abs()) <= 1e-3 * weight,
            "{name}: horizontal force {total:?}"
        );
        // Every contact carries part of it (both feet flat on the ground).
        for (c, fc) in f.chunks(3).enumerate() {
            assert!(fc[1] > 0.0, "{name}: contact {c} pulls ({fc:?})");
        }
    }
}

#[test]
fn the_robots_scenarios_start_upright_on_their_support() {
    let robot = load("talos");
    for name in SCENARIO_NAMES {
        match scenario_for_robot(name, &robot) {
            Ok(sc) => {
                // The single-leg start: foot 1's four points on the ground, foot 2 lifted.
                let contacts = sc.contact_set(&robot.model).unwrap();
                let want = if name.starts_with("ch4") { 4 } else { 8 };
                assert_eq!(contacts.len(), want, "{name}");
                assert_eq!(sc.base_up, robot.base_up);
            }
            Err(e) => {
                assert!(
                    matches!(name, "ch3-4" | "ch4-4"),
                    "{name} should be defined: {e}"
                );
                assert!(e.to_string().contains("ankle"), "{name}: {e}");
            }
        }
    }
}

fn description(name: &str) -> RobotDescription {
    let text = std::fs::read_to_string(robots_dir().join(format!("{name}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn a_description_with_a_missing_frame_joint_or_file_is_a_clear_error() {
    let dir = robots_dir();
    let mut d = description("talos");
    d.feet[1].frame = "no_such_sole".into();
    let e = Robot::from_description(&d, &dir).unwrap_err().to_string();
    assert!(
        e.contains("foot 2") && e.contains("no_such_sole"),
        "unclear: {e}"
    );
    let mut d = description("talos");
    d.push.frame = "no_such_torso".into();
    let e = Robot::from_description(&d, &dir).unwrap_err().to_string();
    assert!(
        e.contains("push") && e.contains("no_such_torso"),
        "unclear: {e}"
    );
    let mut d = description("talos");
    d.posture.insert("no_such_joint".into(), 0.1);
    let e = Robot::from_description(&d, &dir).unwrap_err().to_string();
    assert!(e.contains("no_such_joint"), "unclear: {e}");
    let mut d = description("talos");
    d.feet[0].points.truncate(2);
    let e = Robot::from_description(&d, &dir).unwrap_err().to_string();
    assert!(e.contains("at least 3"), "unclear: {e}");
    let mut d = description("talos");
    d.urdf = "missing.urdf".into();
    let e = Robot::from_description(&d, &dir).unwrap_err().to_string();
    assert!(e.contains("missing.urdf"), "unclear: {e}");
    // A file that is not a description, and one that does not exist.
    let tmp = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-robot-{}.json", std::process::id()));
    std::fs::write(&tmp, "{\"name\": \"x\"}").unwrap();
    let e = Robot::load(&tmp).unwrap_err().to_string();
    assert!(e.contains("not a robot description"), "unclear: {e}");
    std::fs::remove_file(&tmp).unwrap();
    assert!(Robot::load(Path::new("/no/such/robot.json")).is_err());
}
