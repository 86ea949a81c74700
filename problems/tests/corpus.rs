//! The corpus: deterministic generation, exact round trips, clear errors on damaged files,
//! npz export, and the measured properties of the singular classes.

use std::path::PathBuf;

use problems::corpus::{instance_paths, read_manifest, write_corpus, Family, Instance, Problem};
use problems::npz::{export_qp, read_npz};
use problems::singular::{generate, GenerateOptions, StackClass};

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-corpus-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn opts(family: Family, count: usize) -> GenerateOptions {
    GenerateOptions {
        family,
        classes: Vec::new(),
        count,
        seed: 7,
    }
}

#[test]
fn generation_is_deterministic_and_round_trips_bit_for_bit() {
    for family in Family::ALL {
        let a = generate(&opts(family, 2)).unwrap();
        let b = generate(&opts(family, 2)).unwrap();
        assert_eq!(a.len(), 2 * StackClass::for_family(family).len());
        let dir = tmp(family.name());
        write_corpus(&dir, &a, "test").unwrap();
        for (inst, path) in a.iter().zip(instance_paths(&dir).unwrap()) {
            let text = std::fs::read_to_string(&path).unwrap();
            assert_eq!(text, inst.to_json().unwrap(), "same arguments, same bytes");
            let back = Instance::load(&path).unwrap();
            assert_eq!(&back, inst, "{}", inst.id);
            assert_eq!(back.to_json().unwrap(), text);
        }
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.to_json().unwrap(), y.to_json().unwrap());
        }
        let m = read_manifest(&dir).unwrap();
        assert_eq!(m.instances.len(), a.len());
        std::fs::remove_dir_all(&dir).ok();
    }
}

#[test]
fn damaged_and_truncated_files_give_clear_errors() {
    let insts = generate(&GenerateOptions {
        family: Family::WbcQp,
        classes: vec![StackClass::RedundantContacts],
        count: 1,
        seed: 1,
    })
    .unwrap();
    let dir = tmp("damaged");
    write_corpus(&dir, &insts, "test").unwrap();
    let path = instance_paths(&dir).unwrap().remove(0);
    let text = std::fs::read_to_string(&path).unwrap();
    // Truncated.
    std::fs::write(&path, &text[..text.len() / 2]).unwrap();
    let e = Instance::load(&path).unwrap_err().to_string();
    assert!(e.contains("truncated or damaged"), "{e}");
    // A changed number that still parses: the checksum catches it.
    let i = text.find("\"time\":0.0").expect("time field");
    let damaged = format!(
        "{}\"time\":0.5{}",
        &text[..i],
        &text[i + "\"time\":0.0".len()..]
    );
    std::fs::write(&path, damaged).unwrap();
    let e = Instance::load(&path).unwrap_err().to_string();
    assert!(e.contains("checksum mismatch"), "{e}");
    // Not JSON at all, and a missing file.
    std::fs::write(&path, b"\x00\x01garbage").unwrap();
    assert!(Instance::load(&path).is_err());
    assert!(Instance::load(&dir.join("nope.json")).is_err());
    std::fs::write(dir.join("manifest.json"), "{").unwrap();
    assert!(read_manifest(&dir).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exported_npz_files_read_back() {
    let insts = generate(&GenerateOptions {
        family: Family::WbcQp,
        classes: vec![StackClass::ConflictingTasks],
        count: 1,
        seed: 3,
    })
    .unwrap();
    let Problem::Qp(qp) = &insts[0].problem else {
        panic!("wbc-qp is a QP")
    };
    let dir = tmp("npz");
    let path = dir.join("x.npz");
    export_qp(qp, &path).unwrap();
    let arrays = read_npz(&path).unwrap();
    let names: Vec<&str> = arrays.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["P", "q", "G", "h", "A", "b", "lb", "ub"]);
    assert_eq!(arrays[0].shape, vec![qp.n(), qp.n()]);
    assert_eq!(arrays[0].data, qp.p().to_dense());
    assert_eq!(arrays[4].data, qp.a().to_dense());
    assert_eq!(arrays[6].data, qp.lb());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn singular_classes_have_the_properties_they_are_named_for() {
    let insts = generate(&opts(Family::WbcHqp, 6)).unwrap();
    let get = |class: &str, k: usize| insts.iter().filter(|i| i.class == class).nth(k).unwrap();
    let prop = |i: &Instance, task: &str| {
        i.properties
            .iter()
            .find(|p| p.name == task)
            .unwrap()
            .clone()
    };
    // Four points per rigid foot, both feet: 24 rows of rank 11.
    let rc = prop(get("redundant-contacts", 0), "contact-acceleration");
    assert_eq!((rc.rows, rc.rank, rc.rank_deficiency), (24, 11, 13));
    // Near-duplicate rows double the rows, not the rank: a twin point's velocity differs from
    // its point's by ω × δ, a rigid-body motion the foot's other rows already span.
    let nd = prop(get("near-duplicate-rows", 0), "contact-acceleration");
    assert_eq!((nd.rows, nd.rank, nd.rank_deficiency), (48, 11, 37));
    // Shrinking the feet sweeps the conditioning upward.
    let c0 = prop(get("ill-conditioned", 0), "contact-acceleration")
        .condition_on_range
        .unwrap();
    let c5 = prop(get("ill-conditioned", 5), "contact-acceleration")
        .condition_on_range
        .unwrap_or(f64::INFINITY);
    assert!(c5 > 1e3 * c0, "{c0} → {c5}");
    // Straight knees: each 5-joint leg maps onto its foot's motion with rank 5 at the nominal
    // posture, 4 with the knee straight (no first-order change of leg length).
    let nominal = prop(get("redundant-contacts", 0), "contact-joint-jacobian");
    let ks = prop(get("kinematic-singularity", 0), "contact-joint-jacobian");
    assert_eq!((nominal.rank, ks.rank), (10, 8), "{nominal:?} {ks:?}");
    assert!(generate(&GenerateOptions {
        family: Family::PlanQp,
        classes: vec![StackClass::NearDuplicateRows],
        count: 1,
        seed: 0
    })
    .is_err());
}

#[test]
fn a_cost_scale_keeps_the_minimiser_and_scales_the_dual_metrics() {
    use solvers::{compute_metrics, solve_once, Settings, Status};
    let inst = generate(&GenerateOptions {
        family: Family::WbcQp,
        classes: vec![StackClass::RedundantContacts],
        count: 1,
        seed: 3,
    })
    .unwrap()
    .remove(0);
    let f = 1e-3;
    let scaled = inst.with_cost_scale(f).unwrap();
    assert_eq!(scaled.parameters["cost_scale"], f);
    assert_eq!(
        scaled.with_cost_scale(10.0).unwrap().parameters["cost_scale"],
        f * 10.0
    );
    let (Problem::Qp(qp), Problem::Qp(sq)) = (&inst.problem, &scaled.problem) else {
        panic!("wbc-qp instances are QPs")
    };
    // The metrics of a point and of its multipliers scaled by f: the primal residual is the
    // same, the dual residual, the gap and the objective scale by f.
    let settings = Settings::default();
    let sol = solve_once(
        solvers::solver_by_name("active-set-dual").unwrap(),
        qp,
        &settings,
    )
    .unwrap();
    assert_eq!(sol.status, Status::Solved);
    let m = compute_metrics(qp, &sol.x, &sol.y, &sol.z, &sol.z_box);
    let by = |v: &[f64]| v.iter().map(|x| x * f).collect::<Vec<_>>();
    let ms = compute_metrics(sq, &sol.x, &by(&sol.y), &by(&sol.z), &by(&sol.z_box));
    assert_eq!(ms.primal_residual, m.primal_residual);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-300);
    assert!(close(ms.objective, f * m.objective), "{ms:?} {m:?}");
    assert!(
        (ms.dual_residual - f * m.dual_residual).abs()
            <= 1e-12 * f * qp.q().iter().fold(0.0f64, |a, v| a.max(v.abs()))
    );
    // The same minimiser, solved afresh.
    let s2 = solve_once(
        solvers::solver_by_name("active-set-dual").unwrap(),
        sq,
        &settings,
    )
    .unwrap();
    assert_eq!(s2.status, Status::Solved);
    let norm = sol.x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = sol
        .x
        .iter()
        .zip(&s2.x)
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(diff <= 1e-8 * norm, "x moved by {diff} (‖x‖ {norm})");
    // Refused: a factor that is not positive and finite, and HQP instances.
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(inst.with_cost_scale(bad).is_err());
    }
    let hqp = generate(&opts(Family::WbcHqp, 1)).unwrap().remove(0);
    let e = hqp.with_cost_scale(f).unwrap_err().to_string();
    assert!(e.contains("QP instances"), "{e}");
}
