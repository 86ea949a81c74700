//! End-to-end test of `hqpbench battery` on a small battery with the built-in solvers only:
//! no panics, the construction's statuses met by dr-ipm and the dual active set on nearly every
//! problem, the report's table, resume, the export for the peers, bad arguments.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-battery-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_small_battery_has_no_panics_and_the_statuses_its_construction_implies() {
    let out = tmp("small");
    let export = out.join("export");
    let run = || {
        bin()
            .args(["battery", "--count", "48", "--seed", "5", "--tol", "mid"])
            .arg("--out")
            .arg(&out)
            .arg("--export")
            .arg(&export)
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("battery.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 48 * 6);
    assert!(rows.iter().all(|x| &x[col("panicked")] == "false"));
    // Every class appears; the three infeasible/unbounded shapes are labelled as such.
    for class in [
        "feasible",
        "primal-infeasible",
        "dual-infeasible",
        "huge-scale",
    ] {
        assert_eq!(
            rows.iter().filter(|x| &x[col("class")] == class).count(),
            36
        );
    }
    for solver in ["dr-ipm", "active-set-dual"] {
        let mine: Vec<&csv::StringRecord> = rows
            .iter()
            .filter(|x| &x[col("solver")] == solver)
            .collect();
        let agree = mine
            .iter()
            .filter(|x| {
                let expected = &x[col("expected")];
                if expected == "solved" {
                    &x[col("success")] == "true"
                } else {
                    &x[col("status")] == expected
                }
            })
            .count();
        // At least 45 of 48 (dr-ipm stalls on some unbounded problems instead of proving them).
        assert!(agree >= 45, "{solver}: {agree} of 48");
        // Never a wrong infeasibility claim on a solvable problem.
        assert!(
            !mine.iter().any(
                |x| &x[col("expected")] == "solved" && x[col("status")].ends_with("infeasible")
            ),
            "{solver}"
        );
    }
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.contains("| active-set-primal | 48 | 0 |"),
        "{report}"
    );
    assert!(report.contains("No peers' solutions"));
    // The export holds every problem in the peers' format.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(export.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["problems"].as_array().unwrap().len(), 48);
    // Resume: nothing solved again.
    let o = run();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("battery: 0 solves now"));
    // Bad arguments.
    for (flag, value) in [
        ("--count", "0"),
        ("--tol", "extreme"),
        ("--solvers", "cplex"),
    ] {
        let o = bin()
            .args(["battery", flag, value, "--out"])
            .arg(out.join("other"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    }
    let _ = std::fs::remove_dir_all(&out);
}
