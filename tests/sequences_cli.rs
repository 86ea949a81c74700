//! End-to-end tests of `hqpbench sequences` over a short closed-loop sequence: replay and
//! rollout give the same first QP, warm-started and hot solutions equal the cold ones within
//! the profile's tolerance, a rerun resumes, bad arguments are errors.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-seq-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn args(out: &Path, steps: &str) -> Vec<String> {
    [
        "sequences",
        "--scenario",
        "ch3-1",
        "--steps",
        steps,
        "--solvers",
        "dr-ipm,active-set",
        "--mode",
        "both",
        "--tol",
        "mid",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(["--out".to_string(), out.display().to_string()])
    .collect()
}

fn csv_rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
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

#[test]
fn replay_and_rollout_share_the_first_qp_and_warm_solutions_equal_cold_ones() {
    let out = tmp("both");
    let o = bin().args(args(&out, "12")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // Rollouts: two solvers × three modes, each starting from the replay's first QP.
    let runs: Vec<serde_json::Value> = std::fs::read_to_string(out.join("rollout_runs.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(runs.len(), 6);
    for r in &runs {
        assert_eq!(r["first_qp_matches_replay"], true, "{r}");
        assert_eq!(r["steps_run"], 12, "{r}");
    }

    // Replay: 12 ticks × 3 modes × 2 solvers; every solve a success at the mid profile, and the
    // hot and warm points within the profile's tolerance of the cold point (relative).
    let rows = csv_rows(&out.join("replay.csv"));
    assert_eq!(rows.len(), 72);
    let mut compared = 0;
    for r in &rows {
        assert_eq!(r["success"], "true", "{r:?}");
        if r["mode"] != "cold" {
            let d: f64 = r["x_rel_diff_cold"].parse().unwrap();
            assert!(
                d <= 1e-6,
                "{} {} tick {}: {d}",
                r["solver"],
                r["mode"],
                r["tick"]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 48);
    // Warm starts cut dr-ipm's iterations after the first tick.
    let iters = |mode: &str| -> u32 {
        rows.iter()
            .filter(|r| r["solver"] == "dr-ipm" && r["mode"] == mode && r["tick"] != "0")
            .map(|r| r["iterations"].parse::<u32>().unwrap())
            .sum()
    };
    assert!(
        iters("warm") < iters("cold"),
        "{} {}",
        iters("warm"),
        iters("cold")
    );

    // The report and the plots.
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(report.contains("| dr-ipm | warm | yes | 12 |"), "{report}");
    assert!(report.contains("| active-set-dual | hot |"));
    assert!(out.join("replay.svg").exists() && out.join("rollout.svg").exists());

    // A rerun resumes: nothing is solved again, no row is duplicated.
    let o = bin().args(args(&out, "12")).output().unwrap();
    assert!(o.status.success());
    assert_eq!(csv_rows(&out.join("replay.csv")).len(), 72);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("replayed"));
    // Other arguments in the same folder are refused without --fresh.
    let o = bin().args(args(&out, "13")).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--fresh"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_arguments_are_errors_not_panics() {
    let out = tmp("bad");
    for (flag, value, why) in [
        // clap's errors name the value and list the possible ones.
        (
            "--mode",
            "sideways",
            "invalid value 'sideways' for '--mode <MODE>'",
        ),
        (
            "--solvers",
            "gurobi",
            "invalid value 'gurobi' for '--solvers <SOLVERS>'",
        ),
        ("--scenario", "ch9-9", "unknown scenario"),
        (
            "--tol",
            "ultra",
            "[possible values: high, mid, low, default]",
        ),
        ("--steps", "0", "at least 1"),
    ] {
        let mut a = args(&out, "3");
        let k = a.iter().position(|s| s == flag).unwrap();
        a[k + 1] = value.into();
        let o = bin().args(&a).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(why), "{flag} {value}: {err}");
        assert!(!err.contains("panicked"));
    }
    let _ = std::fs::remove_dir_all(&out);
}
