//! End-to-end tests of `hqpbench sim` and `hqpbench corpus generate --from-sim` over short
//! horizons.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-sim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The manifest of the corpus folder `dir`.
fn read_manifest(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn sim_json_prints_the_summary_and_writes_the_series_and_plots() {
    let dir = tmp("json");
    let out = run_ok(
        bin()
            .args([
                "sim",
                "--scenario",
                "ch3-1",
                "--controller",
                "wbc-qp",
                "--solver",
                "clarabel",
                "--steps",
                "40",
                "--json",
                "--out",
            ])
            .arg(&dir),
    );
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    for key in [
        "fell",
        "max_com_error",
        "rms_com_error",
        "failed_solves",
        "solve_time_us",
        "tick_time_us",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["mean", "p99", "max"] {
        assert!(v["solve_time_us"][key].as_f64().unwrap() > 0.0);
        assert!(v["tick_time_us"][key].as_f64().unwrap() > 0.0);
    }
    assert_eq!(v["fell"], false);
    assert_eq!(v["steps_run"], 40);
    assert_eq!(v["scenario"], "ch3-1");
    assert_eq!(v["contact_model"], "unilateral");
    assert!(v["max_com_error"].as_f64().unwrap() < 0.01);
    // The series: a header and one row per tick, with the documented columns.
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 41);
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in [
        "time",
        "com_x",
        "com_ref_x",
        "hg_lin_x",
        "hg_err_ang_x",
        "fn_foot1_p0",
        "fn_foot2_p3",
        "status",
        "iterations",
        "solve_time_us",
        "tick_time_us",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let last: Vec<&str> = lines[40].split(',').collect();
    assert_eq!(last.len(), header.len());
    assert_eq!(
        last[header.iter().position(|c| *c == "status").unwrap()],
        "solved"
    );
    let file_summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(file_summary, v);
    for svg in ["com.svg", "errors.svg", "forces.svg", "timing.svg"] {
        let text = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
            "{svg}"
        );
        assert!(
            text.contains("ch3-1"),
            "{svg}: the title names the scenario"
        );
    }
}

#[test]
fn sim_runs_the_glued_model_and_the_hierarchical_controller() {
    let dir = tmp("bilateral");
    let out = run_ok(
        bin()
            .args([
                "sim",
                "--scenario",
                "ch4-1",
                "--solver",
                "osqp",
                "--duration",
                "0.03",
                "--contact-model",
                "bilateral",
                "--json",
                "--no-plots",
                "--out",
            ])
            .arg(&dir),
    );
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(
        v["controller"], "wbc-hqp",
        "ch. 4 defaults to the hierarchical controller"
    );
    assert_eq!(v["contact_model"], "bilateral");
    assert_eq!(v["steps_run"], 30);
    assert!(!dir.join("com.svg").exists());
    // --replot draws them afterwards from the run's files.
    run_ok(bin().args(["sim", "--replot"]).arg(&dir));
    for svg in ["com.svg", "errors.svg", "forces.svg", "timing.svg"] {
        let text = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(
            text.contains("ch4-1") && text.contains("bilateral"),
            "{svg}"
        );
    }
}

#[test]
fn sim_rejects_bad_arguments_with_exit_code_2() {
    let dir = tmp("bad");
    for args in [
        vec!["sim", "--scenario", "ch9-9", "--steps", "2"],
        vec![
            "sim",
            "--scenario",
            "ch3-0",
            "--controller",
            "pid",
            "--steps",
            "2",
        ],
        vec![
            "sim",
            "--scenario",
            "ch3-0",
            "--solver",
            "nope",
            "--steps",
            "2",
        ],
        vec![
            "sim",
            "--scenario",
            "ch3-0",
            "--contact-model",
            "sticky",
            "--steps",
            "2",
        ],
        vec!["sim", "--scenario", "ch3-0", "--duration", "-1"],
        // The pelvis task belongs to the chapter 4 controller, with a positive gain.
        vec![
            "sim",
            "--scenario",
            "ch3-0",
            "--pelvis-gain",
            "10",
            "--steps",
            "2",
        ],
        vec![
            "sim",
            "--scenario",
            "ch4-1",
            "--pelvis-gain",
            "-1",
            "--steps",
            "2",
        ],
        vec![
            "sim",
            "--scenario",
            "ch3-0",
            "--regularization",
            "1e-6",
            "--steps",
            "2",
        ],
        vec![
            "sim",
            "--scenario",
            "ch4-1",
            "--regularization",
            "nan",
            "--steps",
            "2",
        ],
        vec!["corpus", "generate", "--from-sim", "ch9-9", "--steps", "2"],
    ] {
        let out = bin().args(&args).arg("--out").arg(&dir).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("error"),
            "{args:?}"
        );
    }
    // --family stays required without --from-sim.
    let out = bin()
        .args(["corpus", "generate", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn corpus_generate_from_sim_stores_the_instances_of_a_run() {
    let dir = tmp("corpus");
    let out = bin()
        .args([
            "corpus",
            "generate",
            "--from-sim",
            "ch3-0",
            "--solver",
            "clarabel",
            "--every",
            "10",
            "--steps",
            "25",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let manifest = read_manifest(&dir);
    let entries = manifest["instances"].as_array().unwrap();
    assert_eq!(entries.len(), 3);
    assert!(manifest["generator"]
        .as_str()
        .unwrap()
        .contains("--from-sim ch3-0"));
    for e in entries {
        assert_eq!(e["family"], "wbc-qp");
        assert_eq!(e["class"], "trajectory");
        assert_eq!(e["scenario"], "ch3-0");
    }
    let file = dir.join(entries[2]["file"].as_str().unwrap());
    let inst: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert!((inst["instance"]["time"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    assert_eq!(inst["instance"]["state"]["q"].as_array().unwrap().len(), 25);
    // The stored instances are ordinary corpus instances: list and solve read them.
    let listed = run_ok(bin().args(["corpus", "list"]).arg(&dir));
    assert!(listed.contains("3 instances"));
    let solved = run_ok(
        bin()
            .args(["solve", "--solver", "clarabel", "--json"])
            .arg(&file),
    );
    let v: serde_json::Value = serde_json::from_str(solved.trim()).unwrap();
    assert_eq!(v["status"], "solved");
}

/// `--tol` simulates the controller at a tolerance profile (as `hqpbench sim --tol` and
/// reports/realtime run it) and is written into the generator command; it needs --from-sim.
#[test]
fn corpus_generate_from_sim_takes_the_controllers_tolerance_profile() {
    let dir = tmp("corpus-tol");
    let generate = |tol: &str, dir: &std::path::Path| {
        bin()
            .args(["corpus", "generate", "--from-sim", "ch3-0", "--solver"])
            .args([
                "active-set-dual",
                "--every",
                "1",
                "--steps",
                "2",
                "--tol",
                tol,
            ])
            .arg("--out")
            .arg(dir)
            .output()
            .unwrap()
    };
    let out = generate("mid", &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let manifest = read_manifest(&dir);
    assert_eq!(manifest["instances"].as_array().unwrap().len(), 2);
    let generator = manifest["generator"].as_str().unwrap();
    assert!(generator.ends_with("--tol mid"), "{generator}");
    // The solver's own profile is the default and is not written.
    let default_dir = tmp("corpus-tol-default");
    let out = generate("default", &default_dir);
    assert!(out.status.success());
    let manifest = read_manifest(&default_dir);
    assert!(!manifest["generator"].as_str().unwrap().contains("--tol"));
    let bad = generate("tight", &tmp("corpus-tol-bad"));
    assert!(!bad.status.success());
    let without = bin()
        .args([
            "corpus", "generate", "--family", "wbc-qp", "--tol", "mid", "--out",
        ])
        .arg(tmp("corpus-tol-without"))
        .output()
        .unwrap();
    assert!(!without.status.success());
    assert!(String::from_utf8_lossy(&without.stderr).contains("--from-sim"));
}

#[test]
fn sim_runs_a_urdf_robot_from_its_description_and_rejects_bad_ones() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tmp("robot");
    let out = run_ok(
        bin()
            .args(["sim", "--robot"])
            .arg(root.join("robots/talos.json"))
            .args([
                "--scenario",
                "ch3-1",
                "--solver",
                "active-set-dual",
                "--steps",
                "30",
                "--push-scale",
                "0.5",
                "--no-plots",
                "--json",
                "--out",
            ])
            .arg(&dir),
    );
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["robot"], "talos");
    assert_eq!(v["steps_run"], 30);
    assert_eq!(v["failed_solves"], 0);
    assert_eq!(v["fell"], false);
    // A corpus from the robot's run, and what cannot be: an inclined scenario (the thesis
    // humanoid's ankle joints), a description that does not exist or names a missing frame,
    // a negative push scale.
    let corpus = tmp("robot-corpus");
    run_ok(
        bin()
            .args(["corpus", "generate", "--from-sim", "ch3-0", "--robot"])
            .arg(root.join("robots/g1.json"))
            .args([
                "--solver",
                "active-set-dual",
                "--steps",
                "4",
                "--every",
                "2",
                "--out",
            ])
            .arg(&corpus),
    );
    assert!(corpus.join("manifest.json").exists());
    let bad = tmp("robot-bad.json");
    let text = std::fs::read_to_string(root.join("robots/talos.json"))
        .unwrap()
        .replace("left_sole_link", "no_such_link")
        .replace("\"../dynamics", &format!("\"{}/dynamics", root.display()));
    std::fs::write(&bad, text).unwrap();
    for (robot, scenario, extra, says) in [
        (root.join("robots/talos.json"), "ch3-4", vec![], "ankle"),
        (root.join("robots/none.json"), "ch3-1", vec![], "none.json"),
        (bad.clone(), "ch3-1", vec![], "no_such_link"),
        (
            root.join("robots/talos.json"),
            "ch3-1",
            vec!["--push-scale=-1"],
            "push-scale",
        ),
    ] {
        let out = bin()
            .args(["sim", "--robot"])
            .arg(&robot)
            .args([
                "--scenario",
                scenario,
                "--steps",
                "2",
                "--no-plots",
                "--out",
            ])
            .arg(&dir)
            .args(&extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{robot:?} {scenario}");
        assert!(err.contains(says), "{robot:?} {scenario}: {err}");
    }
    let _ = std::fs::remove_file(&bad);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&corpus);
}

/// ch3-0's resting state at t = 0.5 s (regenerated from the simulation, as `corpus generate
/// --from-sim` stores it): each foot's 12 contact-acceleration rows have rank 6 and are well
/// conditioned, but together the 24 are nearly dependent along a motion of both hips' z joints
/// with the base's rotation (their 12th singular value is 4e-7, with the knees bent at 1.31
/// rad), and the optimum needs multipliers of 1e5 along it. With plain
/// iterative refinement the regularised Newton steps (δ = 1e-8, far above that singular value
/// squared) leave the primal residual at 6.8e-9 and the gap at 1e-3 (γ = 1e6 times it), and
/// dr-ipm stalls; its default refinement hands the stalled directions to GMRES and solves it.
#[test]
fn dr_ipm_solves_a_resting_trajectory_state_that_plain_refinement_cannot() {
    use solvers::{solve_once, DrIpm, IpmRefinement, IpmSettings, Settings, ToleranceProfile};
    let inst = trajectory_state("ch3-0", "wbc-qp", "active-set-dual", 500);
    let problems::corpus::Problem::Qp(qp) = &inst.problem else {
        panic!("a wbc-qp instance holds a QP");
    };
    let mid = ToleranceProfile::Mid;
    let settings = Settings::for_profile(mid);
    let solve = |refinement| {
        let opts = IpmSettings {
            refinement,
            ..IpmSettings::default()
        };
        solve_once(Box::new(DrIpm::new(opts)), qp, &settings).unwrap()
    };
    let default = solve(IpmSettings::default().refinement);
    assert!(
        mid.success(default.status, &default.metrics),
        "{:?} {:?} {:?}",
        default.status,
        default.metrics,
        default.message
    );
    let plain = solve(IpmRefinement::Richardson);
    assert!(
        !mid.success(plain.status, &plain.metrics),
        "plain refinement succeeds: {:?}",
        plain.metrics
    );
}

/// ch4-1 at t = 5.13 s, just after the push (regenerated from the simulation with the cascade
/// over dr-ipm, as `corpus generate --from-sim` stores it): a foot is lifting, its unloaded
/// contact points' friction pyramids sit at their apex, and the posture level holds the earlier
/// levels' rows, which are rank-deficient (42 equality rows of rank 36). dr-ipm's first attempt
/// with plain refinement lets μ collapse (1e-19) before the primal residual stalls at 1e-9 and
/// the gap at 1.1e-6, and GMRES switched on from there does not recover; the GMRES attempt
/// (`IpmSettings::gmres_attempt`), from the first iteration, solves the level.
#[test]
fn dr_ipm_cascade_solves_the_posture_level_after_ch4_1s_push() {
    use solvers::hqp::HqpCascade;
    use solvers::{DrIpm, IpmSettings, Settings, Solver, Status, ToleranceProfile};
    let inst = trajectory_state("ch4-1", "wbc-hqp", "dr-ipm", 5130);
    let problems::corpus::Problem::Hqp(hqp) = &inst.problem else {
        panic!("a wbc-hqp instance holds an HQP");
    };
    let settings = Settings::for_profile(ToleranceProfile::Mid);
    let solve = |gmres_attempt: bool| {
        let opts = IpmSettings {
            gmres_attempt,
            ..IpmSettings::default()
        };
        let factory = move || -> Box<dyn Solver> { Box::new(DrIpm::new(opts.clone())) };
        HqpCascade::with_factory("dr-ipm", Box::new(factory), settings.clone()).solve(hqp)
    };
    let with = solve(true);
    let summary = |s: &solvers::hqp::HqpSolution| {
        s.levels
            .iter()
            .map(|l| format!("{} {:?} {}", l.name, l.status, l.iterations))
            .collect::<Vec<_>>()
    };
    assert_eq!(with.status, Status::Solved, "{:?}", summary(&with));
    let without = solve(false);
    assert_ne!(
        without.status,
        Status::Solved,
        "solved without the GMRES attempt: {:?}",
        summary(&without)
    );
    assert_eq!(
        without.levels.last().map(|l| l.name.as_str()),
        Some("posture"),
        "{:?}",
        summary(&without)
    );
    // The next tick (`IpmSettings::carry_gmres`): the same state solved again by the same
    // cascade, whose level solvers are kept and hot-started as in the closed loop. The
    // posture level was answered by the GMRES attempt, so its next solve refines by GMRES
    // from its first iteration (7 iterations, against 44 when it starts with plain steps and
    // loses that attempt again).
    let next_tick = |carry_gmres: bool| {
        let opts = IpmSettings {
            carry_gmres,
            ..IpmSettings::default()
        };
        let factory = move || -> Box<dyn Solver> { Box::new(DrIpm::new(opts.clone())) };
        let mut cascade = HqpCascade::with_factory("dr-ipm", Box::new(factory), settings.clone());
        cascade.solve(hqp);
        let second = cascade.solve(hqp);
        assert_eq!(second.status, Status::Solved, "{:?}", summary(&second));
        let posture = second.levels.last().expect("levels");
        assert_eq!(posture.name, "posture");
        posture.iterations
    };
    let (carried, not_carried) = (next_tick(true), next_tick(false));
    assert!(
        carried < not_carried,
        "posture level at the next tick: {carried} iterations carried, {not_carried} not"
    );
}

/// The state at tick `tick` of `scenario`'s closed loop with `solver` (unilateral contacts), as
/// `corpus generate --from-sim … --every tick --steps tick + 1` stores it.
fn trajectory_state(
    scenario: &str,
    family: &str,
    solver: &str,
    tick: usize,
) -> problems::corpus::Instance {
    let dir = tmp(&format!("state-{scenario}-{tick}"));
    let (every, steps) = (tick.to_string(), (tick + 1).to_string());
    run_ok(
        bin()
            .args(["corpus", "generate", "--from-sim", scenario])
            .args(["--family", family, "--solver", solver])
            .args(["--every", &every, "--steps", &steps])
            .args(["--contact-model", "unilateral", "--out"])
            .arg(&dir),
    );
    let manifest = read_manifest(&dir);
    let entry = &manifest["instances"][1];
    let id = entry["id"].as_str().unwrap();
    assert!(id.ends_with(&format!("t{tick:06}")), "{entry}");
    let inst =
        problems::corpus::Instance::load(&dir.join(entry["file"].as_str().unwrap())).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    inst
}
