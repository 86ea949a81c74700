//! `hqpbench bench … --jobs J`: the matrix run as J shards in J child processes of this program
//! at the same time (`OUT/shards/K-of-J`, each with its `log.txt`), one progress bar over all of
//! them, then merged into `OUT` by [`crate::shard_merge::merge`].
//!
//! Rerunning the same command resumes every shard. A child that dies of a signal that ends a
//! process which did something wrong (SIGABRT — Rust aborts on a failed allocation —, SIGKILL —
//! the kernel's out-of-memory killer —, SIGSEGV, SIGBUS, SIGILL, SIGFPE) while solving a cell
//! gets that cell recorded as a failure naming the signal (or, when the child's watchdog stopped
//! it, `--cell-timeout`, as a time_limit failure), and is started again; a child that fails
//! otherwise (an error, SIGINT, SIGTERM) stops the run with its log's last lines.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::Duration;

use crate::bench_inflight as inflight;
use crate::bench_plan::{prepare, shard_cells, BenchArgs};
use crate::shard::ShardSpec;
use crate::shard_merge::merge;

/// One child process and its shard.
struct Job {
    spec: ShardSpec,
    dir: PathBuf,
    child: Option<Child>,
    /// Length of the log when the child was started.
    log_start: u64,
    /// Restarts allowed (each one records a cell as a failure, so fewer than the cells).
    restart_limit: usize,
    restarts: usize,
    error: Option<String>,
}

/// The signal that ended a process, if one did.
#[cfg(unix)]
fn signal_of(status: &ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    status.signal()
}

#[cfg(not(unix))]
fn signal_of(_: &ExitStatus) -> Option<i32> {
    None
}

/// A signal's name and whether it means the process itself went wrong (rather than being
/// stopped), so that the cell it was solving is to blame.
fn signal_name(sig: i32) -> (&'static str, bool) {
    match sig {
        1 => ("SIGHUP", false),
        2 => ("SIGINT", false),
        3 => ("SIGQUIT", false),
        4 => ("SIGILL", true),
        6 => ("SIGABRT", true),
        7 => ("SIGBUS", true),
        8 => ("SIGFPE", true),
        9 => ("SIGKILL", true),
        11 => ("SIGSEGV", true),
        13 => ("SIGPIPE", false),
        15 => ("SIGTERM", false),
        _ => ("an unnamed signal", false),
    }
}

fn describe(status: &ExitStatus) -> String {
    match (status.code(), signal_of(status)) {
        (Some(c), _) => format!("exited with code {c}"),
        (None, Some(s)) => format!("was killed by signal {s} ({})", signal_name(s).0),
        (None, None) => "ended without an exit code".into(),
    }
}

/// The last `n` lines of a file, indented.
fn tail(path: &Path, n: usize) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..]
        .iter()
        .map(|l| format!("    {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn log_len(dir: &Path) -> u64 {
    std::fs::metadata(dir.join("log.txt")).map_or(0, |m| m.len())
}

/// The line Rust prints before aborting on a failed allocation ("memory allocation of N bytes
/// failed"), if the child's log has one since `from`.
fn allocation_failure(dir: &Path, from: u64) -> Option<String> {
    let bytes = std::fs::read(dir.join("log.txt")).ok()?;
    let from = (from as usize).min(bytes.len());
    String::from_utf8_lossy(&bytes[from..])
        .lines()
        .rev()
        .find(|l| l.starts_with("memory allocation of ") && l.ends_with(" failed"))
        .map(str::to_string)
}

/// Rows written so far to a shard's results.csv (lines after the header).
fn rows_written(dir: &Path) -> u64 {
    match std::fs::read(dir.join("results.csv")) {
        Ok(bytes) => {
            let lines = bytes.iter().filter(|&&b| b == b'\n').count() as u64;
            lines.saturating_sub(1)
        }
        Err(_) => 0,
    }
}

fn spawn(args: &BenchArgs, job: &Job, fresh: bool) -> Result<Child, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let log_path = job.dir.join("log.txt");
    let log = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)
        .map_err(|e| format!("{}: {e}", log_path.display()))?;
    let log2: File = log
        .try_clone()
        .map_err(|e| format!("{}: {e}", log_path.display()))?;
    Command::new(exe)
        .args(args.child_args(job.spec, &job.dir, fresh))
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(log2)
        .spawn()
        .map_err(|e| format!("cannot start shard {}: {e}", job.spec))
}

/// Runs `hqpbench bench … --jobs J`.
pub fn run(args: &BenchArgs, jobs: usize) -> Result<(), String> {
    let out = args.out()?.to_path_buf();
    // The arguments and problems are checked here once, before any child starts.
    let plan = prepare(args)?;
    let total: usize = (1..=jobs)
        .map(|k| {
            shard_cells(
                &plan,
                ShardSpec {
                    index: k,
                    count: jobs,
                },
            )
            .0
            .len()
        })
        .sum();
    drop(plan);
    let shards_dir = out.join("shards");
    if args.fresh() && shards_dir.exists() {
        std::fs::remove_dir_all(&shards_dir)
            .map_err(|e| format!("{}: {e}", shards_dir.display()))?;
    }
    let mut all: Vec<Job> = Vec::new();
    for k in 1..=jobs {
        let spec = ShardSpec {
            index: k,
            count: jobs,
        };
        let dir = shards_dir.join(spec.folder_name());
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut job = Job {
            spec,
            dir,
            child: None,
            log_start: 0,
            restart_limit: total,
            restarts: 0,
            error: None,
        };
        job.log_start = log_len(&job.dir);
        job.child = Some(spawn(args, &job, args.fresh())?);
        all.push(job);
    }
    eprintln!(
        "{jobs} shard(s) running in {} (logs: log.txt in each)",
        shards_dir.display()
    );
    let bar = crate::output::progress(total, "shards", "cells");
    loop {
        let mut running = 0;
        for job in all.iter_mut() {
            let Some(child) = job.child.as_mut() else {
                continue;
            };
            let status = match child.try_wait() {
                Ok(None) => {
                    running += 1;
                    continue;
                }
                Ok(Some(s)) => s,
                Err(e) => {
                    job.error = Some(format!("shard {}: {e}", job.spec));
                    job.child = None;
                    continue;
                }
            };
            job.child = None;
            if status.success() {
                continue;
            }
            let marker = inflight::read(&job.dir);
            let blame = signal_of(&status).filter(|&s| signal_name(s).1);
            match (blame, marker) {
                (Some(sig), Some(mut m)) if job.restarts < job.restart_limit => {
                    // The watchdog (--cell-timeout) writes its own cause before it aborts.
                    let mut cause = format!("killed by signal {sig} ({})", signal_name(sig).0);
                    if let Some(line) = allocation_failure(&job.dir, job.log_start) {
                        cause += &format!(" after \"{line}\"");
                    }
                    let cause = m.cause.clone().unwrap_or(cause);
                    bar.suspend(|| {
                        eprintln!(
                            "shard {} was {cause} while solving {} with {} at {}: that cell is \
                             recorded as a failure; restarting the shard",
                            job.spec, m.problem, m.solver, m.profile
                        )
                    });
                    if m.cause.is_none() {
                        m.cause = Some(cause.clone());
                        inflight::write(&job.dir, &m)?;
                    }
                    job.restarts += 1;
                    job.log_start = log_len(&job.dir);
                    job.child = Some(spawn(args, job, false)?);
                    running += 1;
                }
                _ => {
                    let log = job.dir.join("log.txt");
                    job.error = Some(format!(
                        "shard {} {} (log {}):\n{}",
                        job.spec,
                        describe(&status),
                        log.display(),
                        tail(&log, 5)
                    ));
                }
            }
        }
        let done: u64 = all.iter().map(|j| rows_written(&j.dir)).sum();
        bar.set_position(done.min(total as u64));
        bar.set_message(format!("{running} shard(s) running"));
        if running == 0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(300));
    }
    bar.finish_and_clear();
    let errors: Vec<String> = all.iter().filter_map(|j| j.error.clone()).collect();
    if !errors.is_empty() {
        return Err(format!(
            "{}\nthe other shards' rows are kept: rerun the same command to resume",
            errors.join("\n")
        ));
    }
    let dirs: Vec<PathBuf> = all.into_iter().map(|j| j.dir).collect();
    merge(&dirs, &out, args.fresh())
}
