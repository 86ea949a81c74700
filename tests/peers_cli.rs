//! `hqpbench peers export` and `hqpbench peers judge`: tiny QPs with known solutions, judged
//! from hand-written solutions (always), and solved by the peers harness when
//! `HQPBENCH_PEERS_PYTHON` names the harness's Python (`./run test` sets it).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use problems::corpus::{write_corpus, Family, Instance, Problem};
use solvers::hqp::{Hqp, HqpLevel};
use solvers::{CscMatrix, Qp};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-peers-{name}-{}", std::process::id()));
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
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn dense(rows: usize, cols: usize, v: &[f64]) -> CscMatrix {
    CscMatrix::from_dense(rows, cols, v).unwrap()
}

const INF: f64 = f64::INFINITY;

/// `kkt`: min ½‖x‖² − x0 − x1 s.t. x0 + x1 = 1, x0 ≤ 0.2 (active), x1 ≤ +∞ (a row that never
/// binds), x1 ≥ −5 (inactive). x* = (0.2, 0.8), y* = 0.2, z* = (0.6, 0), z_box* = 0.
fn kkt() -> Qp {
    Qp::builder(CscMatrix::identity(2), vec![-1.0, -1.0])
        .equalities(dense(1, 2, &[1.0, 1.0]), vec![1.0])
        .inequalities(dense(2, 2, &[1.0, 0.0, 0.0, 1.0]), vec![0.2, INF])
        .bounds(vec![-INF, -5.0], vec![INF, INF])
        .build()
        .unwrap()
}

/// `infeas`: x0 + x1 ≤ −1 with x ≥ 0.
fn infeas() -> Qp {
    Qp::builder(CscMatrix::identity(2), vec![0.0, 0.0])
        .inequalities(dense(1, 2, &[1.0, 1.0]), vec![-1.0])
        .bounds(vec![0.0, 0.0], vec![INF, INF])
        .build()
        .unwrap()
}

/// `bounds`: min ½‖x‖² + x0 − x1 with x0 ≥ 0, x1 ≤ 0.5, both active: x* = (0, 0.5),
/// z_box* = (−1, 0.5).
fn bounds() -> Qp {
    Qp::builder(CscMatrix::identity(2), vec![1.0, -1.0])
        .bounds(vec![0.0, -INF], vec![INF, 0.5])
        .build()
        .unwrap()
}

/// A two-level HQP: x0 + x1 = 2, then x0 = 0.5.
fn hqp() -> Hqp {
    Hqp::new(
        2,
        vec![
            HqpLevel::equalities("sum", dense(1, 2, &[1.0, 1.0]), vec![2.0]),
            HqpLevel::equalities("x0", dense(1, 2, &[1.0, 0.0]), vec![0.5]),
        ],
    )
    .unwrap()
}

fn instance(id: &str, problem: Problem) -> Instance {
    Instance {
        id: id.into(),
        family: match problem {
            Problem::Qp(_) => Family::WbcQp,
            Problem::Hqp(_) => Family::WbcHqp,
        },
        class: "tiny".into(),
        scenario: "test".into(),
        time: 0.0,
        robot: "none".into(),
        state: None,
        seed: 0,
        parameters: BTreeMap::new(),
        properties: Vec::new(),
        problem,
    }
}

/// A corpus of the three QPs (and the HQP), exported for the peers.
fn corpus_and_export(dir: &Path, with_hqp: bool) -> (PathBuf, PathBuf) {
    let corpus = dir.join("corpus");
    let mut insts = vec![
        instance("kkt", Problem::Qp(kkt())),
        instance("infeas", Problem::Qp(infeas())),
        instance("bounds", Problem::Qp(bounds())),
    ];
    if with_hqp {
        insts.push(instance("hqp", Problem::Hqp(hqp())));
    }
    write_corpus(&corpus, &insts, "tests/peers_cli.rs").unwrap();
    let export = dir.join("export");
    run_ok(
        bin()
            .args(["peers", "export", "--corpus"])
            .arg(&corpus)
            .arg(&export),
    );
    (corpus, export)
}

fn rows(dir: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn find<'a>(
    rows: &'a [BTreeMap<String, String>],
    problem: &str,
    solver: &str,
    profile: &str,
) -> &'a BTreeMap<String, String> {
    rows.iter()
        .find(|r| r["problem"] == problem && r["solver"] == solver && r["profile"] == profile)
        .unwrap_or_else(|| panic!("no row {problem} {solver} {profile}"))
}

fn line(problem: &str, profile: &str, status: &str, vectors: &str) -> String {
    format!(
        "{{\"problem\":\"{problem}\",\"solver\":\"py-fake\",\"profile\":\"{profile}\",\
         \"status\":\"{status}\",{vectors},\"iterations\":3,\"setup_time_s\":1e-5,\
         \"solve_time_s\":2e-5,\"clock\":\"wall\",\"version\":\"fake 1.0\",\"message\":\"m\"}}"
    )
}

#[test]
fn export_writes_the_documented_layout() {
    let dir = tmp("layout");
    let (_, export) = corpus_and_export(&dir, true);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(export.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(m["format"], "hqpbench-peers/1");
    let names: Vec<&str> = m["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["kkt", "infeas", "bounds", "hqp.level0", "hqp.level1"]
    );
    let kkt = &m["problems"][0];
    assert_eq!(kkt["file"], "problems/kkt.npz");
    assert!(kkt["hqp"].is_null());
    // The h = +∞ row is kept (the harness writes z for every row).
    assert_eq!(
        (
            kkt["n"].as_u64(),
            kkt["n_eq"].as_u64(),
            kkt["n_ineq"].as_u64()
        ),
        (Some(2), Some(1), Some(2))
    );
    let l1 = &m["problems"][4];
    assert_eq!(l1["hqp"]["id"], "hqp");
    assert_eq!(l1["hqp"]["level"], 1);
    assert_eq!(l1["hqp"]["levels"], 2);
    // Level 1 over (x, u): one task row and the held level-0 row.
    assert_eq!((l1["n"].as_u64(), l1["n_eq"].as_u64()), (Some(3), Some(2)));
    assert_eq!(m["hqps"][0]["exported_levels"], 2);
    for p in m["problems"].as_array().unwrap() {
        assert!(export.join(p["file"].as_str().unwrap()).is_file());
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn judge_uses_the_suites_metrics_and_reports_bad_lines() {
    let dir = tmp("judge");
    let (corpus, export) = corpus_and_export(&dir, false);
    let bench = dir.join("bench");
    // The built-in rows first, as in the main job.
    run_ok(
        bin()
            .args(["bench", "--corpus"])
            .arg(&corpus)
            .args(["--solvers", "clarabel", "--tol", "high,mid", "--out"])
            .arg(&bench),
    );
    let exact = "\"x\":[0.2,0.8],\"y\":[0.2],\"z\":[0.6,0.0],\"z_box\":[0.0,0.0]";
    let off = "\"x\":[0.2,0.801],\"y\":[0.2],\"z\":[0.6,0.0],\"z_box\":[0.0,0.0]";
    let solutions = [
        line("kkt", "high", "solved", exact),
        line("kkt", "mid", "solved", off),
        line(
            "infeas",
            "high",
            "primal_infeasible",
            "\"x\":null,\"y\":null,\"z\":null,\"z_box\":null",
        ),
        line(
            "bounds",
            "high",
            "solved",
            "\"x\":[0.0,0.5],\"y\":[],\"z\":[],\"z_box\":[-1.0,0.5]",
        ),
        line(
            "bounds",
            "mid",
            "solved",
            "\"x\":[0.0,0.5],\"y\":[],\"z\":[],\"z_box\":null",
        ),
    ];
    let sol = dir.join("solutions.jsonl");
    std::fs::write(&sol, solutions.join("\n") + "\n").unwrap();
    let judge = |sol: &Path| {
        bin()
            .args(["peers", "judge"])
            .arg(sol)
            .arg("--export")
            .arg(&export)
            .arg("--out")
            .arg(&bench)
            .output()
            .unwrap()
    };
    let out = judge(&sol);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = rows(&bench);
    let get = |p: &str, prof: &str| find(&r, p, "py-fake", prof);
    assert_eq!(get("kkt", "high")["success"], "true");
    assert!(get("kkt", "high")["dual_residual"].parse::<f64>().unwrap() < 1e-12);
    // 1e-3 off in x1: the equality and the dual residual are 1e-3 off.
    assert_eq!(get("kkt", "mid")["status"], "solved");
    assert_eq!(get("kkt", "mid")["success"], "false");
    let p: f64 = get("kkt", "mid")["primal_residual"].parse().unwrap();
    assert!((p - 1e-3).abs() < 1e-9, "{p}");
    assert_eq!(get("infeas", "high")["status"], "primal_infeasible");
    assert_eq!(get("infeas", "high")["success"], "false");
    assert!(get("infeas", "high")["message"].contains("no point"));
    assert_eq!(get("bounds", "high")["success"], "true");
    assert_eq!(get("bounds", "mid")["success"], "false");
    assert!(get("bounds", "mid")["message"].contains("no multipliers"));
    assert_eq!(get("kkt", "high")["clock"], "wall");
    assert_eq!(get("kkt", "high")["version"], "fake 1.0");
    let t: f64 = get("kkt", "high")["runtime_s"].parse().unwrap();
    assert!((t - 3e-5).abs() < 1e-15, "setup + solve: {t}");
    // The built-in rows are kept, with their clock.
    assert_eq!(find(&r, "kkt", "clarabel", "high")["clock"], "suite");
    assert_eq!(find(&r, "kkt", "clarabel", "high")["success"], "true");
    let report = std::fs::read_to_string(bench.join("REPORT.md")).unwrap();
    assert!(report.contains("| py-fake |"), "{report}");
    assert!(report.contains("py-fake: fake 1.0"), "{report}");
    assert!(report.contains("Machine: ") && report.contains("commit "));
    assert!(report.contains("| wall |") && report.contains("| suite |"));
    assert!(
        !report.contains(&*dir.to_string_lossy()),
        "an absolute path in the report"
    );
    let n_rows = r.len();
    // Judging again replaces the rows rather than adding them.
    assert!(judge(&sol).status.success());
    assert_eq!(rows(&bench).len(), n_rows);

    // Bad files: an error that names the line, exit code 2, nothing written.
    let cases = [
        ("{not json", "line 2"),
        (
            &line("nope", "high", "solved", exact)[..],
            "not in the export",
        ),
        (
            &line(
                "kkt",
                "high",
                "solved",
                "\"x\":[1,2,3],\"y\":null,\"z\":null,\"z_box\":null",
            )[..],
            "x has 3 entries",
        ),
        (
            &line("kkt", "ultra", "solved", exact)[..],
            "unknown profile",
        ),
        (&line("kkt", "high", "great", exact)[..], "unknown status"),
    ];
    for (bad, expected) in cases {
        let f = dir.join("bad.jsonl");
        std::fs::write(&f, format!("{}\n{bad}\n", solutions[0])).unwrap();
        let out = judge(&f);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(expected) && err.contains("line 2"), "{err}");
    }
    assert_eq!(rows(&bench).len(), n_rows);
    std::fs::remove_dir_all(&dir).ok();
}

/// The harness's Python, when the environment says where it is.
fn peers_python() -> Option<PathBuf> {
    let p = std::env::var_os("HQPBENCH_PEERS_PYTHON")?;
    Some(PathBuf::from(p))
}

#[test]
fn the_harness_solutions_are_judged_as_expected() {
    let Some(python) = peers_python() else {
        eprintln!(
            "not run: HQPBENCH_PEERS_PYTHON is not set (./run test sets it to peers/.venv/bin/python)"
        );
        return;
    };
    let dir = tmp("harness");
    let (_, export) = corpus_and_export(&dir, true);
    let sol = dir.join("solutions.jsonl");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("peers/run_peers.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(&export)
        .args([
            "--solvers",
            "piqp,clarabel,quadprog",
            "--profiles",
            "high,mid",
        ])
        .args(["--time-limit", "10", "--out"])
        .arg(&sol)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bench = dir.join("bench");
    run_ok(
        bin()
            .args(["peers", "judge"])
            .arg(&sol)
            .arg("--export")
            .arg(&export)
            .arg("--out")
            .arg(&bench),
    );
    let r = rows(&bench);
    for solver in ["py-piqp", "py-clarabel", "py-quadprog"] {
        for profile in ["high", "mid"] {
            for p in ["kkt", "bounds"] {
                let row = find(&r, p, solver, profile);
                assert_eq!(row["status"], "solved", "{p} {solver} {profile}: {row:?}");
                assert_eq!(row["success"], "true", "{p} {solver} {profile}: {row:?}");
            }
            let row = find(&r, "infeas", solver, profile);
            assert_eq!(row["status"], "primal_infeasible", "{solver}: {row:?}");
            assert_eq!(row["success"], "false");
        }
        // The HQP: one row from its two levels.
        let row = find(&r, "hqp", solver, "mid");
        assert_eq!(row["status"], "solved", "{solver}: {row:?}");
        assert_eq!(row["success"], "true", "{solver}: {row:?}");
        assert_eq!(row["family"], "wbc-hqp");
        assert!(!r.iter().any(|x| x["problem"].starts_with("hqp.level")));
    }
    assert_eq!(find(&r, "kkt", "py-quadprog", "high")["clock"], "wall");
    assert_eq!(find(&r, "kkt", "py-piqp", "high")["clock"], "solver");
    assert!(find(&r, "kkt", "py-piqp", "high")["version"].starts_with("piqp "));
    let report = std::fs::read_to_string(bench.join("REPORT.md")).unwrap();
    assert!(report.contains("judged per level") || report.contains("held at the reference"));
    std::fs::remove_dir_all(&dir).ok();
}
