//! End-to-end tests of `hqpbench model inspect`: JSON output on the thesis humanoid and the URDF
//! humanoid, checked against the library, and clean errors (exit code 2, no panic) on bad state
//! files.

use dynamics::nalgebra::DVector;
use dynamics::{centroidal_dynamics, crba, nonlinear_effects, Data};
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

const URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/dynamics/data/urdf/simple_humanoid.urdf"
);

fn hqpbench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
        .args(args)
        .output()
        .expect("the hqpbench binary runs")
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-model-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn inspect_json(args: &[&str]) -> Value {
    let out = hqpbench(args);
    assert!(
        out.status.success(),
        "{:?} failed: {}",
        args,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn check_shapes(j: &Value, nq: usize, nv: usize, ncontacts: usize) {
    assert_eq!(j["nq"], nq);
    assert_eq!(j["nv"], nv);
    let m = matrix(&j["M"]);
    assert_eq!((m.len(), m[0].len()), (nv, nv));
    for (r, row) in m.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            assert!((x - m[c][r]).abs() < 1e-12, "M symmetric");
        }
    }
    assert_eq!(vector(&j["h"]).len(), nv);
    let ag = matrix(&j["A_G"]);
    assert_eq!((ag.len(), ag[0].len()), (6, nv));
    assert_eq!(vector(&j["b_G"]).len(), 6);
    assert_eq!(vector(&j["com"]).len(), 3);
    let contacts = j["contacts"].as_array().unwrap();
    assert_eq!(contacts.len(), ncontacts);
    for c in contacts {
        assert!(c["name"].is_string());
        assert_eq!(vector(&c["position"]).len(), 3);
        let jac = matrix(&c["jacobian"]);
        assert_eq!((jac.len(), jac[0].len()), (3, nv));
        assert_eq!(vector(&c["bias"]).len(), 3);
    }
}

#[test]
fn inspect_thesis_humanoid_at_the_initial_posture() {
    let j = inspect_json(&["model", "inspect", "--model", "thesis-humanoid", "--json"]);
    check_shapes(&j, 25, 24, 8);
    assert!((j["mass"].as_f64().unwrap() - 80.0).abs() < 1e-12);
    let names = j["joint_names"].as_array().unwrap();
    assert_eq!(names.len(), 19);
    assert_eq!(names[1], "hip1_x");
    for c in j["contacts"].as_array().unwrap() {
        let p = vector(&c["position"]);
        assert!((p[1] + 0.8).abs() < 1e-6, "feet at y = −0.8");
        // At rest J̇q̇ vanishes.
        assert!(vector(&c["bias"]).iter().all(|b| *b == 0.0));
    }
    // At rest h is gravity only: its base force is the weight, upwards in base axes.
    let h = vector(&j["h"]);
    assert!((h[4] - 80.0 * 9.81).abs() < 1e-9);
    assert!(vector(&j["b_G"]).iter().all(|b| *b == 0.0));
}

#[test]
fn inspect_with_a_state_file_matches_the_library() {
    let model = dynamics::sample_models::thesis_humanoid();
    let mut q = dynamics::initial_posture(&model);
    q[0] = 0.3;
    q[3] = 0.8;
    q[4] = 0.6; // quaternion (0.8, 0.6, 0, 0): unit norm
    q[9] = 0.4;
    let v = DVector::from_fn(model.nv(), |i, _| ((i * 7 % 5) as f64 - 2.0) * 0.3);
    let state = serde_json::json!({"q": q.as_slice(), "v": v.as_slice()});
    let path = temp_file("state.json", &state.to_string());
    let j = inspect_json(&[
        "model",
        "inspect",
        "--model",
        "thesis-humanoid",
        "--state",
        path.to_str().unwrap(),
        "--json",
    ]);
    check_shapes(&j, 25, 24, 8);
    let mut d = Data::new(&model);
    let m = crba(&model, &mut d, &q).unwrap().clone();
    let h = nonlinear_effects(&model, &mut d, &q, &v).unwrap().clone();
    let (ag, bg) = centroidal_dynamics(&model, &mut d, &q, &v).unwrap();
    let jm = matrix(&j["M"]);
    let jag = matrix(&j["A_G"]);
    for r in 0..24 {
        for c in 0..24 {
            assert!((jm[r][c] - m[(r, c)]).abs() < 1e-12);
        }
        assert!((vector(&j["h"])[r] - h[r]).abs() < 1e-9);
    }
    for r in 0..6 {
        for c in 0..24 {
            assert!((jag[r][c] - ag[(r, c)]).abs() < 1e-12);
        }
        assert!((vector(&j["b_G"])[r] - bg[r]).abs() < 1e-9);
    }
    assert!(
        vector(&j["b_G"]).iter().any(|b| b.abs() > 1e-3),
        "a moving state has b_G ≠ 0"
    );
}

#[test]
fn inspect_urdf_humanoid() {
    let j = inspect_json(&["model", "inspect", "--model", URDF, "--json"]);
    check_shapes(&j, 36, 35, 0);
    assert!((j["mass"].as_f64().unwrap() - 130.8).abs() < 1e-9);
    assert_eq!(j["joint_names"].as_array().unwrap().len(), 30);
    // The readable summary works too.
    let out = hqpbench(&["model", "inspect", "--model", URDF]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("nv = 35") && text.contains("RLEG_KNEE"));
}

#[test]
fn bad_input_is_a_clean_error() {
    let model = dynamics::sample_models::thesis_humanoid();
    let good_q: Vec<f64> = dynamics::initial_posture(&model).iter().copied().collect();
    let mut quat = good_q.clone();
    quat[3] = 2.0;
    let cases: Vec<(&str, String, &str)> = vec![
        ("malformed.json", "{\"q\": [0, 1".to_string(), "JSON"),
        (
            "short.json",
            "{\"q\": [0, 0, 0, 1]}".to_string(),
            "expected length 25",
        ),
        (
            "nan.json",
            format!("{{\"q\": [{}, NaN]}}", vec!["0"; 24].join(",")),
            "JSON",
        ),
        (
            "quaternion.json",
            serde_json::json!({ "q": quat }).to_string(),
            "quaternion",
        ),
        (
            "velocity.json",
            serde_json::json!({ "q": good_q, "v": [1.0, 2.0] }).to_string(),
            "expected length 24",
        ),
        (
            "typo.json",
            serde_json::json!({ "q": good_q, "qd": [0.0] }).to_string(),
            "unknown field",
        ),
    ];
    for (name, contents, expect) in cases {
        let path = temp_file(name, &contents);
        let out = hqpbench(&[
            "model",
            "inspect",
            "--model",
            "thesis-humanoid",
            "--state",
            path.to_str().unwrap(),
            "--json",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(expect),
            "{name}: message '{err}' lacks '{expect}'"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(out.stdout.is_empty());
    }
    for args in [
        vec![
            "model",
            "inspect",
            "--model",
            "thesis-humanoid",
            "--state",
            "/nonexistent/state.json",
        ],
        vec!["model", "inspect", "--model", "no-such-model"],
        vec!["model", "inspect", "--model", "Cargo.toml"],
    ] {
        let out = hqpbench(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error:") && !err.contains("panicked"),
            "{err}"
        );
    }
    // A quaternion within 1e-6 of unit norm is accepted (and normalised).
    let mut near = good_q.clone();
    near[3] = 1.0 + 5e-7;
    let path = temp_file("near.json", &serde_json::json!({ "q": near }).to_string());
    let out = hqpbench(&[
        "model",
        "inspect",
        "--model",
        "thesis-humanoid",
        "--state",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success());
}
