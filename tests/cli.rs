//! End-to-end tests of the `hqpbench` program: solve, bench (with resume), corpus generate,
//! export and list, and clear errors on bad input.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/maros_meszaros")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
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

#[test]
fn solve_prints_one_json_object_with_the_documented_keys() {
    for solver in ["dr-ipm", "clarabel", "osqp"] {
        let out = run_ok(
            bin()
                .args(["solve", "--solver", solver, "--tol", "mid", "--json"])
                .arg(data("HS21.mat")),
        );
        let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        for key in [
            "status",
            "iterations",
            "solve_time_us",
            "primal_residual",
            "dual_residual",
            "duality_gap",
            "objective",
        ] {
            assert!(v.get(key).is_some(), "{solver}: missing {key}");
        }
        assert_eq!(v["status"], "solved");
        assert!((v["objective"].as_f64().unwrap() - 0.04).abs() < 1e-5);
    }
}

#[test]
fn bad_input_is_a_clear_error_with_exit_code_2() {
    let cases: Vec<Vec<String>> = vec![
        vec![
            "solve".into(),
            "--solver".into(),
            "nope".into(),
            data("HS21.mat").display().to_string(),
        ],
        vec![
            "solve".into(),
            "--tol".into(),
            "extreme".into(),
            data("HS21.mat").display().to_string(),
        ],
        vec!["solve".into(), "/no/such/file.mat".into()],
        vec!["solve".into(), "Cargo.toml".into()],
        vec![
            "bench".into(),
            "--set".into(),
            "nope".into(),
            "--out".into(),
            "/tmp/x".into(),
        ],
        vec![
            "corpus".into(),
            "generate".into(),
            "--family".into(),
            "nope".into(),
            "--out".into(),
            "/tmp/x".into(),
        ],
    ];
    for args in cases {
        let out = bin().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("error: "), "{args:?}: {err}");
    }
    // A damaged .mat file.
    let dir = tmp("badmat");
    let f = dir.join("broken.mat");
    std::fs::write(&f, &std::fs::read(data("HS35.mat")).unwrap()[..200]).unwrap();
    let out = bin().arg("solve").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("truncated"));
}

#[test]
fn bench_writes_rows_as_it_goes_and_resumes() {
    let dir = tmp("bench");
    let run = |problems: &str| {
        run_ok(
            bin()
                .args([
                    "bench",
                    "--set",
                    "maros-meszaros",
                    "--solvers",
                    "dr-ipm,clarabel",
                    "--tol",
                    "mid",
                    "--time-limit",
                    "5",
                    "--problems",
                    problems,
                    "--out",
                ])
                .arg(&dir),
        )
    };
    run("HS21,HS35");
    let first = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert_eq!(first.lines().count(), 1 + 4);
    // An interrupted run leaves a cut line: it is skipped and rerun.
    std::fs::write(
        dir.join("results.csv"),
        format!("{first}HS118,maros-meszaros,,dr-ipm,mi"),
    )
    .unwrap();
    run("HS21,HS35,HS118");
    let second = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let rows: Vec<&str> = second
        .lines()
        .filter(|l| l.starts_with("HS"))
        .filter(|l| l.split(',').count() > 10)
        .collect();
    assert_eq!(rows.len(), 6, "{second}");
    assert!(
        second.starts_with(&first),
        "earlier rows are kept as they were"
    );
    let report = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    assert!(report.contains("## mid profile") && report.contains("shift **sh = 10**"));
}

#[test]
fn corpus_generate_is_deterministic_and_exports_and_solves() {
    let a = tmp("corpus-a");
    let b = tmp("corpus-b");
    for d in [&a, &b] {
        run_ok(
            bin()
                .args([
                    "corpus",
                    "generate",
                    "--family",
                    "wbc-hqp",
                    "--classes",
                    "redundant-contacts,ill-conditioned",
                    "--count",
                    "2",
                    "--seed",
                    "5",
                    "--out",
                ])
                .arg(d),
        );
    }
    let files: Vec<PathBuf> = std::fs::read_dir(a.join("instances"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 4);
    for f in &files {
        let other = b.join("instances").join(f.file_name().unwrap());
        assert_eq!(
            std::fs::read(f).unwrap(),
            std::fs::read(other).unwrap(),
            "same arguments, same bytes"
        );
    }
    assert!(run_ok(bin().args(["corpus", "list"]).arg(&a)).contains("wbc-hqp-ill-conditioned-0001"));
    let out = tmp("corpus-npz");
    run_ok(
        bin()
            .args(["corpus", "export", "--format", "npz"])
            .arg(&a)
            .arg(&out),
    );
    let npz = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "npz")
        })
        .count();
    assert_eq!(npz, 4 * 4, "four levels per instance");
    let f = a.join("instances/wbc-hqp-redundant-contacts-0000.json");
    let v: serde_json::Value = serde_json::from_str(
        run_ok(
            bin()
                .args(["solve", "--solver", "dr-ipm", "--tol", "mid", "--json"])
                .arg(&f),
        )
        .trim(),
    )
    .unwrap();
    assert_eq!(v["levels"].as_array().unwrap().len(), 4);
    assert_eq!(v["lexicographically_optimal"], true);
}

#[test]
fn a_closed_pipe_ends_the_program_without_a_panic() {
    // `hqpbench solvers | head -0`: the reader is gone before the program writes.
    let mut child = bin()
        .arg("solvers")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(out.status.code(), Some(101), "{stderr}");
}

#[test]
fn an_unknown_allocator_policy_is_named_and_the_memory_held() {
    for (value, warns) in [("defualt", true), ("held", false), ("default", false)] {
        let out = bin()
            .args(["solvers", "--list"])
            .env("HQPBENCH_ALLOCATOR", value)
            .output()
            .unwrap();
        assert!(out.status.success(), "{value}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            stderr.contains(&format!("HQPBENCH_ALLOCATOR=\"{value}\" is neither")),
            warns,
            "{value}: {stderr}"
        );
    }
}

#[test]
fn corpus_rescale_writes_a_new_corpus_and_refuses_what_it_cannot_scale() {
    let d = tmp("rescale");
    let src = d.join("src");
    run_ok(
        bin()
            .args([
                "corpus",
                "generate",
                "--family",
                "wbc-qp",
                "--classes",
                "redundant-contacts",
                "--count",
                "1",
                "--out",
            ])
            .arg(&src),
    );
    let out = d.join("scaled");
    run_ok(
        bin()
            .args(["corpus", "rescale", "--cost", "1e-3"])
            .arg(&src)
            .arg("--out")
            .arg(&out),
    );
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(
        manifest.contains("then hqpbench corpus rescale --cost 1e-3"),
        "{manifest}"
    );
    let listed = run_ok(bin().args(["corpus", "list"]).arg(&out));
    assert!(
        listed.contains("wbc-qp-redundant-contacts-0000"),
        "{listed}"
    );
    // The scaled instance solves, its objective a thousandth of the original's.
    let objective = |dir: &Path| {
        let f = dir.join("instances/wbc-qp-redundant-contacts-0000.json");
        let o = run_ok(
            bin()
                .args(["solve", "--solver", "active-set-dual", "--json"])
                .arg(f),
        );
        let v: serde_json::Value = serde_json::from_str(&o).unwrap();
        v["objective"].as_f64().unwrap()
    };
    let (a, b) = (objective(&src), objective(&out));
    assert!((b - 1e-3 * a).abs() <= 1e-9 * a.abs(), "{a} {b}");
    // Refused, with exit code 2 and nothing written: an existing corpus as the output, a factor
    // that is not positive, an HQP corpus.
    let hqp = d.join("hqp");
    run_ok(
        bin()
            .args([
                "corpus",
                "generate",
                "--family",
                "wbc-hqp",
                "--classes",
                "redundant-contacts",
                "--count",
                "1",
                "--out",
            ])
            .arg(&hqp),
    );
    for (args, dir, why) in [
        (vec!["--cost", "1e-3"], &src, "already holds a corpus"),
        (vec!["--cost=0"], &src, "must be positive"),
        (vec!["--cost", "1e-3"], &hqp, "QP instances"),
    ] {
        let target = if why == "already holds a corpus" {
            out.clone()
        } else {
            d.join("refused")
        };
        let o = bin()
            .args(["corpus", "rescale"])
            .args(&args)
            .arg(dir)
            .arg("--out")
            .arg(&target)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{why}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(why),
            "{why}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!d.join("refused").exists());
    }
}
