//! End-to-end tests of the sharded bench: `bench --shard K/N`, `bench merge`, `bench --jobs J`,
//! the Slurm job scripts run by hand (no Slurm needed), resuming, a cell that kills its process,
//! and clear errors on bad input.
//!
//! "The same rows as the unsharded run, bit for bit" is checked in two parts, since times differ
//! from run to run: (1) a sharded run's merged results.csv has the unsharded run's rows in the
//! same order, equal in every column but `setup_time_s`, `solve_time_s` and `runtime_s`; (2)
//! given the unsharded run's values in those three columns too, the merge writes the unsharded
//! results.csv byte for byte, and the same REPORT.md but for the lines that name the output
//! folder and the sharding.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const TIMES: [&str; 3] = ["setup_time_s", "solve_time_s", "runtime_s"];

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hqpbench"))
}

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hqpbench-shard-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(out: Output) -> String {
    assert!(
        out.status.success(),
        "status {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn fails(out: Output, with: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(with), "expected {with:?} in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The small matrix: 5 problems × 2 solvers × 2 profiles.
const MATRIX: [&str; 10] = [
    "--set",
    "maros-meszaros",
    "--problems",
    "HS21,HS35,QAFIRO,HS118,DUALC1",
    "--solvers",
    "dr-ipm,clarabel",
    "--tol",
    "high,mid",
    "--time-limit",
    "10",
];

fn bench(extra: &[&str], out: &Path) -> Output {
    bin()
        .arg("bench")
        .args(MATRIX)
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn records(path: &Path) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().clone();
    (header, r.records().map(|x| x.unwrap()).collect())
}

/// Every column but the times, row by row.
fn without_times(path: &Path) -> Vec<Vec<String>> {
    let (header, rows) = records(path);
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !TIMES.contains(&&header[i]))
        .collect();
    assert_eq!(keep.len(), header.len() - 3);
    rows.iter()
        .map(|r| keep.iter().map(|&i| r[i].to_string()).collect())
        .collect()
}

/// Rewrites a shard's results.csv with the time columns of `reference` for the same keys.
fn copy_times(shard_csv: &Path, reference: &Path) {
    let (header, refs) = records(reference);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let key = |r: &csv::StringRecord| {
        (
            r[col("problem")].to_string(),
            r[col("solver")].to_string(),
            r[col("profile")].to_string(),
        )
    };
    let by_key: HashMap<_, _> = refs.iter().map(|r| (key(r), r.clone())).collect();
    let (h2, rows) = records(shard_csv);
    assert_eq!(h2, header);
    let mut w = csv::Writer::from_path(shard_csv).unwrap();
    w.write_record(&header).unwrap();
    for r in rows {
        let src = &by_key[&key(&r)];
        let fields: Vec<String> = (0..header.len())
            .map(|i| {
                if TIMES.contains(&&header[i]) {
                    src[i].to_string()
                } else {
                    r[i].to_string()
                }
            })
            .collect();
        w.write_record(&fields).unwrap();
    }
    w.flush().unwrap();
}

fn report_without_run_lines(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("REPORT.md"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("Command: ") && !l.starts_with("Run as "))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn sharded_runs_merge_to_the_unsharded_rows() {
    let dir = tmp("merge");
    let full = dir.join("full");
    ok(bench(&[], &full));
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let log = ok(bench(&["--shard", &format!("{}/3", k + 1)], s));
        assert!(log.contains(&format!("shard {}/3", k + 1)), "{log}");
    }
    // The slices partition the matrix: 5 × 2 × 2 = 20 cells.
    let sizes: Vec<usize> = shards
        .iter()
        .map(|s| records(&s.join("results.csv")).1.len())
        .collect();
    assert_eq!(sizes.iter().sum::<usize>(), 20, "{sizes:?}");
    // Cut by estimated cost (DUALC1's four cells outweigh the rest), none empty.
    assert!(sizes.iter().all(|&n| n >= 1), "{sizes:?}");
    let merged = dir.join("merged");
    // In any order of the folders.
    ok(bin()
        .args(["bench", "merge"])
        .args([&shards[2], &shards[0], &shards[1]])
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap());
    let a = without_times(&full.join("results.csv"));
    assert_eq!(a.len(), 20);
    assert_eq!(a, without_times(&merged.join("results.csv")));
    let report = std::fs::read_to_string(merged.join("REPORT.md")).unwrap();
    assert!(report.contains("Run as 3 shards"), "{report}");

    // Given the unsharded run's times as well, the merge writes its file byte for byte.
    for s in &shards {
        copy_times(&s.join("results.csv"), &full.join("results.csv"));
    }
    let again = dir.join("again");
    ok(bin()
        .args(["bench", "merge"])
        .args(&shards)
        .arg("--out")
        .arg(&again)
        .output()
        .unwrap());
    assert_eq!(
        std::fs::read(full.join("results.csv")).unwrap(),
        std::fs::read(again.join("results.csv")).unwrap()
    );
    assert_eq!(
        report_without_run_lines(&full),
        report_without_run_lines(&again)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn merge_and_shard_errors_name_the_fault() {
    let dir = tmp("errors");
    let s1 = dir.join("s1");
    let s2 = dir.join("s2");
    ok(bench(&["--shard", "1/2"], &s1));
    ok(bench(&["--shard", "2/2"], &s2));
    let merge = |dirs: &[&Path], out: &Path| {
        bin()
            .args(["bench", "merge"])
            .args(dirs)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let out = dir.join("out");
    fails(merge(&[&s1], &out), "shard(s) 2/2 missing");
    fails(merge(&[&s1, &s1], &out), "are both shard 1/2");
    fails(merge(&[&s1, &s2], &s1), "is one of the shard folders");
    fails(merge(&[&s1, &dir], &out), "no shard.json");
    // A shard of another matrix.
    let other = dir.join("other");
    ok(bin()
        .arg("bench")
        .args(&MATRIX[..7])
        .args(["mid", "--time-limit", "10", "--shard", "2/2", "--out"])
        .arg(&other)
        .output()
        .unwrap());
    fails(
        merge(&[&s1, &other], &out),
        "different runs: profiles differ",
    );
    // An incomplete shard: its last row cut off.
    let csv = s2.join("results.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&csv, cut[..cut.len() - 1].join("\n") + "\n").unwrap();
    fails(merge(&[&s1, &s2], &out), "shard 2/2");
    // Resuming it runs only the missing cell.
    let log = ok(bench(&["--shard", "2/2"], &s2));
    assert!(log.contains("shard 2/2"), "{log}");
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        cut.len()
    );
    ok(merge(&[&s1, &s2], &out));
    // A shard folder is not reused for another matrix or slice.
    fails(bench(&["--shard", "1/2"], &s2), "holds shard 2/2");
    fails(
        bin()
            .arg("bench")
            .args(&MATRIX[..7])
            .args(["mid", "--shard", "2/2", "--out"])
            .arg(&s2)
            .output()
            .unwrap(),
        "another matrix (profiles differ",
    );
    for bad in ["0/2", "3/2", "2", "x/y"] {
        fails(bench(&["--shard", bad], &dir.join("bad")), "expected K/N");
    }
    let both = bench(&["--shard", "1/2", "--jobs", "2"], &dir.join("bad"));
    assert_eq!(both.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&both.stderr).contains("cannot be used with"));
    fails(
        bin()
            .arg("bench")
            .args(&MATRIX[..5])
            .args(["dr-ipm,dr-ipm", "--out"])
            .arg(dir.join("bad"))
            .output()
            .unwrap(),
        "given twice",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn jobs_run_local_processes_merge_and_resume() {
    let dir = tmp("jobs");
    let full = dir.join("full");
    ok(bench(&[], &full));
    let out = dir.join("jobs");
    ok(bench(&["--jobs", "3"], &out));
    assert_eq!(
        without_times(&full.join("results.csv")),
        without_times(&out.join("results.csv"))
    );
    for k in 1..=3 {
        let s = out.join(format!("shards/{k}-of-3"));
        assert!(s.join("shard.json").exists() && s.join("log.txt").exists());
    }
    // Rerunning resumes: nothing is solved again, the shards' files stay as they are.
    let shard_csv = out.join("shards/2-of-3/results.csv");
    let before = std::fs::read(&shard_csv).unwrap();
    let merged_before = std::fs::read(out.join("results.csv")).unwrap();
    ok(bench(&["--jobs", "3"], &out));
    assert_eq!(before, std::fs::read(&shard_csv).unwrap());
    assert_eq!(
        merged_before,
        std::fs::read(out.join("results.csv")).unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_cell_that_killed_its_process_twice_is_recorded_as_a_failure() {
    let dir = tmp("crash");
    let s = dir.join("s");
    // As a process killed twice in HS35 dr-ipm mid would have left it.
    std::fs::create_dir_all(&s).unwrap();
    std::fs::write(
        s.join("running.json"),
        r#"{"problem":"HS35","solver":"dr-ipm","profile":"mid","attempt":2}"#,
    )
    .unwrap();
    let log = ok(bench(&["--shard", "1/1"], &s));
    assert!(log.contains("died 2 times"), "{log}");
    assert!(!s.join("running.json").exists());
    let (header, rows) = records(&s.join("results.csv"));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let row = rows
        .iter()
        .find(|r| {
            &r[col("problem")] == "HS35"
                && &r[col("solver")] == "dr-ipm"
                && &r[col("profile")] == "mid"
        })
        .unwrap();
    assert_eq!(&row[col("status")], "numerical_error");
    assert_eq!(&row[col("success")], "false");
    assert!(row[col("message")].contains("recorded as a failure"));
    // The other cells ran as usual.
    assert_eq!(rows.len(), 20);
    let high = rows
        .iter()
        .find(|r| {
            &r[col("problem")] == "HS35"
                && &r[col("solver")] == "dr-ipm"
                && &r[col("profile")] == "high"
        })
        .unwrap();
    assert_eq!(&high[col("success")], "true");
    std::fs::remove_dir_all(&dir).ok();
}

/// The child processes of `pid` (Linux's /proc).
fn children(pid: u32) -> Vec<u32> {
    std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children"))
        .unwrap_or_default()
        .split_whitespace()
        .filter_map(|p| p.parse().ok())
        .collect()
}

#[test]
fn jobs_record_a_cell_whose_process_was_killed_and_go_on() {
    if !Path::new("/proc/self/task").exists() {
        eprintln!("skipped: no /proc");
        return;
    }
    let dir = tmp("kill");
    let out = dir.join("out");
    // CONT-100 takes a few seconds to load and solve in a debug build: time to kill it.
    let parent = bin()
        .args([
            "bench",
            "--set",
            "maros-meszaros",
            "--problems",
            "HS21,CONT-100",
            "--solvers",
            "dr-ipm",
            "--tol",
            "mid",
            "--time-limit",
            "30",
            "--jobs",
            "1",
            "--out",
        ])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let marker = out.join("shards/1-of-1/running.json");
    let start = Instant::now();
    let mut killed = false;
    while start.elapsed() < Duration::from_secs(120) {
        let text = std::fs::read_to_string(&marker).unwrap_or_default();
        if text.contains("CONT-100") {
            for c in children(parent.id()) {
                let st = Command::new("kill").args(["-9", &c.to_string()]).status();
                killed |= st.is_ok_and(|s| s.success());
            }
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(killed, "the child never started CONT-100");
    let output = parent.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{err}");
    assert!(err.contains("killed by signal 9 (SIGKILL)"), "{err}");
    let (header, rows) = records(&out.join("results.csv"));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    assert_eq!(rows.len(), 2);
    let cont = rows
        .iter()
        .find(|r| &r[col("problem")] == "CONT-100")
        .unwrap();
    assert_eq!(&cont[col("status")], "numerical_error");
    assert!(
        cont[col("message")].contains("killed by signal 9 (SIGKILL)"),
        "{:?}",
        &cont[col("message")]
    );
    let hs21 = rows.iter().find(|r| &r[col("problem")] == "HS21").unwrap();
    assert_eq!(&hs21[col("success")], "true");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_slurm_scripts_run_a_shard_per_array_task_and_merge() {
    // The job scripts run by hand with the variables Slurm sets: no Slurm needed.
    let dir = tmp("sbatch");
    let full = dir.join("full");
    ok(bench(&[], &full));
    let out = dir.join("slurm");
    let script = |name: &str| repo().join("cluster/slurm").join(name);
    for k in 1..=2 {
        let o = Command::new("bash")
            .arg(script("bench.sbatch"))
            .arg(&out)
            .args(MATRIX)
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .env("SLURM_SUBMIT_DIR", repo())
            .env("HQPBENCH_BIN", env!("CARGO_BIN_EXE_hqpbench"))
            .output()
            .unwrap();
        let log = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{log}");
        assert!(log.contains(&format!("shard {k}/2 done")), "{log}");
    }
    let o = Command::new("bash")
        .arg(script("merge.sbatch"))
        .arg(&out)
        .arg("2")
        .env("SLURM_SUBMIT_DIR", repo())
        .env("HQPBENCH_BIN", env!("CARGO_BIN_EXE_hqpbench"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        without_times(&full.join("results.csv")),
        without_times(&out.join("results.csv"))
    );
    // Outside an array, or with an array that does not start at 1, it says so.
    let o = Command::new("bash")
        .arg(script("bench.sbatch"))
        .arg(&out)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not an array task"));
    let o = Command::new("bash")
        .arg(script("bench.sbatch"))
        .arg(&out)
        .env("SLURM_ARRAY_TASK_ID", "0")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the array must be 1-N"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_cell_past_its_cell_timeout_is_stopped_and_recorded_as_a_time_limit_failure() {
    let dir = tmp("timeout");
    // CONT-300 (90 000 variables) takes far longer than 0.2 s to set up and solve with dr-ipm
    // (more than 10 s in a release build; CONT-100 took 0.6 s once, under 0.2 s on a faster
    // machine); HS21 a millisecond.
    let run = |extra: &[&str], out: &Path| {
        bin()
            .args([
                "bench",
                "--set",
                "maros-meszaros",
                "--problems",
                "HS21,CONT-300",
                "--solvers",
                "dr-ipm",
                "--tol",
                "mid",
                "--time-limit",
                "30",
                "--cell-timeout",
                "0.2",
            ])
            .args(extra)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let check = |out: &Path| {
        let (header, rows) = records(&out.join("results.csv"));
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        assert_eq!(rows.len(), 2);
        let cont = rows
            .iter()
            .find(|r| &r[col("problem")] == "CONT-300")
            .unwrap();
        assert_eq!(&cont[col("status")], "time_limit");
        assert_eq!(&cont[col("success")], "false");
        assert!(
            cont[col("message")].contains("by --cell-timeout 0.2"),
            "{cont:?}"
        );
        let t: f64 = cont[col("runtime_s")].parse().unwrap();
        assert!(t >= 0.2, "{t}");
        let hs21 = rows.iter().find(|r| &r[col("problem")] == "HS21").unwrap();
        assert_eq!(&hs21[col("success")], "true");
    };
    // Unsharded: the process stops at the cell; run again, it records the cell and goes on.
    let plain = dir.join("plain");
    let first = run(&[], &plain);
    assert!(!first.status.success());
    let err = String::from_utf8_lossy(&first.stderr);
    assert!(err.contains("still running after"), "{err}");
    ok(run(&[], &plain));
    check(&plain);
    // With --jobs the parent restarts the shard at once.
    let jobs = dir.join("jobs");
    let log = ok(run(&["--jobs", "1"], &jobs));
    assert!(log.contains("by --cell-timeout 0.2"), "{log}");
    check(&jobs);
    // The timeout is part of the matrix: its shard folder is not resumed without it.
    fails(
        bin()
            .args([
                "bench",
                "--set",
                "maros-meszaros",
                "--problems",
                "HS21,CONT-300",
                "--solvers",
                "dr-ipm",
                "--tol",
                "mid",
                "--time-limit",
                "30",
                "--shard",
                "1/1",
                "--out",
            ])
            .arg(jobs.join("shards/1-of-1"))
            .output()
            .unwrap(),
        "--cell-timeout differs",
    );
    std::fs::remove_dir_all(&dir).ok();
}
