//! hqp-dynamics against Pinocchio, without Python: reference data written by
//! `dynamics/fixtures/pinocchio/generate.py` (eight robots, three random states each) and
//! `all_urdfs.py` (every URDF of example-robot-data, one state each), loaded here from the
//! committed copies of the URDFs in `dynamics/data/urdf/example-robot-data/`.
//!
//! The fixtures are already in this crate's conventions (their `conventions` field and
//! `reference.py` say how Pinocchio's were mapped); joints are matched by name, the free flyer
//! being `root_joint` in both. Every quantity must agree to `TOL` relative to its own size:
//! `max|ours − Pinocchio| ≤ TOL · max(1, max|Pinocchio|)` over the entries of the matrix or
//! vector.
//!
//! Run with `-- --nocapture` to see the largest error per robot.

use dynamics::nalgebra::{DMatrix, DVector};
use dynamics::{
    aba, centroidal_bias_reference, centroidal_dynamics, com, crba, nonlinear_effects, rnea, urdf,
    Data, JointType, Model, ModelError,
};
use serde_json::Value;
use std::io::Read;
use std::path::{Path, PathBuf};

const TOL: f64 = 1e-10;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn numbers(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("fixture field '{key}' missing"))
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// The map from a fixture's joint layout (Pinocchio's joint order, this crate's per-joint
/// conventions) to the model's: for each fixture velocity coordinate its index in the model's v,
/// and for each fixture configuration coordinate its index in the model's q.
struct Layout {
    v: Vec<usize>,
    q: Vec<usize>,
}

fn layout(model: &Model, joints: &[Value]) -> Layout {
    let (mut v, mut q) = (Vec::new(), Vec::new());
    for j in joints {
        let name = j["name"].as_str().unwrap();
        let kind = j["kind"].as_str().unwrap();
        let body = model
            .bodies()
            .iter()
            .find(|b| b.joint_name == name)
            .unwrap_or_else(|| panic!("{}: no joint '{name}'", model.name()));
        let ok = matches!(
            (kind, &body.joint),
            ("free_flyer", JointType::FreeFlyer)
                | ("revolute" | "continuous", JointType::Revolute(_))
                | ("prismatic", JointType::Prismatic(_))
        );
        assert!(
            ok,
            "{}: joint '{name}' is {kind} in Pinocchio, {:?} here",
            model.name(),
            body.joint
        );
        let nv = j["nv"].as_u64().unwrap() as usize;
        assert_eq!(nv, body.joint.nv(), "joint '{name}'");
        v.extend(body.idx_v..body.idx_v + nv);
        q.extend(body.idx_q..body.idx_q + body.joint.nq());
    }
    assert_eq!(
        v.len(),
        model.nv(),
        "{}: the fixture covers every degree of freedom",
        model.name()
    );
    assert_eq!(q.len(), model.nq());
    Layout { v, q }
}

fn scatter(idx: &[usize], x: &[f64]) -> DVector<f64> {
    let mut out = DVector::zeros(idx.len());
    for (k, &i) in idx.iter().enumerate() {
        out[i] = x[k];
    }
    out
}

/// A fixture's row-major `rows × nv` matrix with its columns (and, for M, rows) mapped.
fn matrix(x: &[f64], rows: usize, row_map: Option<&[usize]>, cols: &[usize]) -> DMatrix<f64> {
    let nv = cols.len();
    assert_eq!(x.len(), rows * nv);
    let mut out = DMatrix::zeros(rows, nv);
    for r in 0..rows {
        let rr = row_map.map_or(r, |m| m[r]);
        for c in 0..nv {
            out[(rr, cols[c])] = x[r * nv + c];
        }
    }
    out
}

/// `max|a − b| / max(1, max|b|)`.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let scale = b.iter().fold(1.0f64, |m, y| m.max(y.abs()));
    err / scale
}

/// Compares every quantity of one state; returns the largest relative error and its name.
fn compare_state(
    model: &Model,
    data: &mut Data,
    lay: &Layout,
    s: &Value,
    full: bool,
) -> (f64, String) {
    let q = scatter(&lay.q, &numbers(s, "q"));
    let v = scatter(&lay.v, &numbers(s, "v"));
    let a = scatter(&lay.v, &numbers(s, "a"));
    let nv = model.nv();
    let m_ref = matrix(&numbers(s, "M"), nv, Some(&lay.v), &lay.v);
    let ag_ref = matrix(&numbers(s, "A_G"), 6, None, &lay.v);
    let h_ref = scatter(&lay.v, &numbers(s, "h"));
    let tau_ref = scatter(&lay.v, &numbers(s, "tau"));
    let bg_ref = numbers(s, "b_G");
    let com_ref = numbers(s, "com");

    let mut errs: Vec<(f64, &str)> = Vec::new();
    let m = crba(model, data, &q).unwrap().clone();
    errs.push((rel_err(m.as_slice(), m_ref.as_slice()), "M (CRBA)"));
    let h = nonlinear_effects(model, data, &q, &v).unwrap().clone();
    errs.push((
        rel_err(h.as_slice(), h_ref.as_slice()),
        "h (nonlinear effects)",
    ));
    let tau = rnea(model, data, &q, &v, &a, None).unwrap().clone();
    errs.push((rel_err(tau.as_slice(), tau_ref.as_slice()), "tau (RNEA)"));
    let (ag, bg) = centroidal_dynamics(model, data, &q, &v).unwrap();
    let (ag, bg) = (ag.clone(), *bg);
    errs.push((rel_err(ag.as_slice(), ag_ref.as_slice()), "A_G (O(N))"));
    errs.push((rel_err(bg.as_slice(), &bg_ref), "b_G (O(N))"));
    let c = *com(model, data, &q).unwrap();
    errs.push((rel_err(c.as_slice(), &com_ref), "COM"));
    if full {
        let (ag2, bg2) = centroidal_bias_reference(model, data, &q, &v).unwrap();
        errs.push((rel_err(ag2.as_slice(), ag_ref.as_slice()), "A_G (CRBA)"));
        errs.push((rel_err(bg2.as_slice(), &bg_ref), "b_G (RNEA)"));
        // ABA solves Pinocchio's equations of motion: M q̈ + h = τ with Pinocchio's M, h, τ
        // (a backward error, independent of the conditioning of M). Where M is singular (massless
        // links on moving joints, as in romeo.urdf) ABA must say so.
        let eig = m_ref.clone().symmetric_eigen().eigenvalues;
        match aba(model, data, &q, &v, &tau_ref, None) {
            Ok(ddq) => {
                assert!(
                    eig.min() > 1e-12 * eig.max(),
                    "{}: ABA on a singular M",
                    model.name()
                );
                let residual = &m_ref * ddq + &h_ref;
                errs.push((
                    rel_err(residual.as_slice(), tau_ref.as_slice()),
                    "ABA: M q̈ + h = τ",
                ));
            }
            Err(ModelError::Singular(_)) => assert!(
                eig.min() <= 1e-12 * eig.max(),
                "{}: ABA fails on a regular M (eigenvalues {:.2e} … {:.2e})",
                model.name(),
                eig.min(),
                eig.max()
            ),
            Err(e) => panic!("{}: ABA: {e}", model.name()),
        }
    }
    let (e, what) = errs
        .iter()
        .cloned()
        .fold((0.0, ""), |acc, x| if x.0 > acc.0 { x } else { acc });
    for (err, name) in &errs {
        assert!(
            *err <= TOL,
            "{}: {name} differs from Pinocchio by {err:.2e} (relative) > {TOL:.0e}",
            model.name()
        );
    }
    (e, what.to_string())
}

#[test]
fn eight_robots_agree_with_pinocchio() {
    let dir = crate_dir().join("fixtures/pinocchio");
    let repo = crate_dir().join("..");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 8, "one fixture per robot of generate.py");
    println!("robot            nv   states  max rel. error  (largest for)");
    let mut prismatic = 0;
    for path in names {
        let fx: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let urdf_path = repo.join(fx["urdf"].as_str().unwrap());
        let model = urdf::load(&urdf_path).unwrap();
        if fx["robot"] == "simple_humanoid" {
            // The embedded humanoid of sample_models is the same file.
            let text = std::fs::read_to_string(&urdf_path).unwrap();
            assert_eq!(text, dynamics::sample_models::SIMPLE_HUMANOID_URDF);
        }
        assert_eq!(model.nv() as u64, fx["nv"].as_u64().unwrap());
        let mass = fx["mass"].as_f64().unwrap();
        assert!(
            (model.mass() - mass).abs() <= TOL * mass,
            "{}: mass",
            model.name()
        );
        let g = numbers(&fx, "gravity");
        assert_eq!(model.gravity().as_slice(), g.as_slice(), "same gravity");
        let lay = layout(&model, fx["joints"].as_array().unwrap());
        prismatic += fx["joints"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|j| j["kind"] == "prismatic")
            .count();
        let mut data = Data::new(&model);
        let states = fx["states"].as_array().unwrap();
        assert!(states.len() >= 3);
        let mut worst = (0.0, String::new());
        for s in states {
            let e = compare_state(&model, &mut data, &lay, s, true);
            if e.0 >= worst.0 {
                worst = e;
            }
        }
        println!(
            "{:16} {:3}   {}       {:.2e}        ({})",
            fx["robot"].as_str().unwrap(),
            model.nv(),
            states.len(),
            worst.0,
            worst.1
        );
    }
    assert!(
        prismatic >= 8,
        "the fixtures exercise prismatic joints ({prismatic})"
    );
}

fn read_gz(path: &Path) -> String {
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    text
}

#[test]
fn every_example_robot_data_urdf_agrees_with_pinocchio() {
    let fx: Value = serde_json::from_str(&read_gz(
        &crate_dir().join("fixtures/pinocchio/all_urdfs.json.gz"),
    ))
    .unwrap();
    let copies = crate_dir().join("data/urdf/example-robot-data");
    let outside = std::env::var_os("EXAMPLE_ROBOT_DATA_DIR").map(PathBuf::from);
    let robots = fx["robots"].as_array().unwrap();
    let (mut loaded, mut refused, mut skipped) = (0, 0, Vec::new());
    println!("URDF                                                     nv  loads  max rel. error");
    for r in robots {
        let rel = r["urdf"].as_str().unwrap();
        let path = if r["committed"].as_bool().unwrap() {
            copies.join(rel)
        } else if let Some(dir) = &outside {
            dir.join(rel)
        } else {
            skipped.push(rel);
            continue;
        };
        let result = urdf::load(&path);
        if let Some(pin_err) = r.get("pinocchio_error") {
            // Pinocchio refuses it; so must we, with a message that names the fault.
            let e = result.expect_err(rel).to_string();
            println!("{rel:56} –   no     (Pinocchio: {pin_err}; here: {e})");
            assert!(e.contains("holds no <link>"), "{rel}: {e}");
            refused += 1;
            continue;
        }
        let model = result.unwrap_or_else(|e| panic!("{rel} does not load: {e}"));
        let lay = layout(&model, r["joints"].as_array().unwrap());
        let mass = r["mass"].as_f64().unwrap();
        assert!(
            (model.mass() - mass).abs() <= TOL * mass.max(1.0),
            "{rel}: mass"
        );
        let mut data = Data::new(&model);
        let (e, what) = compare_state(&model, &mut data, &lay, r, false);
        println!("{rel:56} {:3} yes    {e:.2e} ({what})", model.nv());
        loaded += 1;
    }
    println!(
        "{loaded} loaded and agree, {refused} refused as Pinocchio refuses them, {} not checked \
         (not committed; set EXAMPLE_ROBOT_DATA_DIR): {}",
        skipped.len(),
        skipped.join(", ")
    );
    assert_eq!(refused, 1, "ur3.urdf holds no link");
    assert_eq!(loaded + refused + skipped.len(), robots.len());
    assert!(loaded >= 65, "{loaded}");
}
