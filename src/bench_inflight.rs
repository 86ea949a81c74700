//! The cell a bench process is running, kept in `running.json` of its output folder while the
//! solve runs, so that a cell that kills the process — an allocation larger than the memory
//! aborts it, the kernel's out-of-memory killer ends it, a foreign solver crashes — is recorded
//! as a failure instead of killing every resumed run at the same place.
//!
//! A resumed bench that finds the marker of a cell without a row runs that cell again (the
//! process may have been stopped by hand); when it finds that the cell was already started
//! [`MAX_ATTEMPTS`] times, or when the marker carries a cause (a `--jobs` parent writes the
//! signal its child died of), it writes the cell's row as a failure with that cause and goes on.
//!
//! The [`Watchdog`] (`bench --cell-timeout S`) ends the process when a cell is still running S
//! seconds after it started — a solver that does not stop at its time limit (a dense
//! factorisation of a large problem in its setup, say) — after writing the cause and the elapsed
//! time in the marker: the cell is then recorded with status `time_limit`.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use solvers::{Metrics, Status};

use crate::bench_matrix::CellKey;
use crate::problem_run::Outcome;

/// The marker's file name.
pub const FILE: &str = "running.json";

/// Starts of one cell after which it is recorded as a failure rather than run again.
pub const MAX_ATTEMPTS: u32 = 2;

/// The marker: the cell being run, how many times it has been started, and why the last run
/// ended, when someone knows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InFlight {
    /// Problem name.
    pub problem: String,
    /// Solver name.
    pub solver: String,
    /// Profile name.
    pub profile: String,
    /// Starts of this cell so far, this one included.
    pub attempt: u32,
    /// How the process running it ended (e.g. "killed by signal 9 (SIGKILL)"), written by the
    /// parent of a `--jobs` run.
    #[serde(default)]
    pub cause: Option<String>,
    /// Set by the [`Watchdog`]: the cell ran out of its `--cell-timeout`.
    #[serde(default)]
    pub timed_out: bool,
    /// Seconds the cell had run when its process was stopped, when known.
    #[serde(default)]
    pub elapsed_s: Option<f64>,
}

impl InFlight {
    /// The cell.
    pub fn key(&self) -> CellKey {
        (
            self.problem.clone(),
            self.solver.clone(),
            self.profile.clone(),
        )
    }
}

/// The marker left in `dir`, if any (an unreadable one counts as none).
pub fn read(dir: &Path) -> Option<InFlight> {
    let text = std::fs::read_to_string(dir.join(FILE)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Writes the marker (through a rename, so that it is whole or absent).
pub fn write(dir: &Path, marker: &InFlight) -> Result<(), String> {
    crate::output::write_text(&dir.join(FILE), &crate::output::json_line(marker)?)
}

/// Removes the marker (a missing one is fine).
pub fn clear(dir: &Path) -> Result<(), String> {
    match std::fs::remove_file(dir.join(FILE)) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(format!("{}: {e}", dir.join(FILE).display())),
    }
}

/// What to do with a cell.
pub enum Decision {
    /// Run it; this is its attempt number.
    Run(u32),
    /// Record it with this outcome, a failure saying why, without running it.
    Record(Box<Outcome>),
}

/// What to do with `key` given the marker a previous run left.
pub fn decide(previous: Option<&InFlight>, key: &CellKey) -> Decision {
    let Some(m) = previous.filter(|m| &m.key() == key) else {
        return Decision::Run(1);
    };
    if let Some(cause) = &m.cause {
        let message = format!(
            "the bench process running this cell was {cause}; recorded as a failure, not run again"
        );
        let elapsed = Duration::from_secs_f64(m.elapsed_s.unwrap_or(0.0).max(0.0));
        let status = if m.timed_out {
            Status::TimeLimit
        } else {
            Status::NumericalError
        };
        return Decision::Record(Box::new(failed(status, message, elapsed)));
    }
    if m.attempt >= MAX_ATTEMPTS {
        return Decision::Record(Box::new(failed(
            Status::NumericalError,
            format!(
                "the bench process died {} times while running this cell (killed, or aborted: \
                 an allocation larger than the memory, say); recorded as a failure, not run again",
                m.attempt
            ),
            Duration::ZERO,
        )));
    }
    Decision::Run(m.attempt + 1)
}

/// A failed outcome with `solve_time` as its time and no point.
pub fn failed(status: Status, message: String, solve_time: Duration) -> Outcome {
    Outcome {
        status,
        success: false,
        iterations: 0,
        setup_time: Duration::ZERO,
        solve_time,
        metrics: Metrics::NONE,
        levels: None,
        lexicographic: None,
        message: Some(message),
    }
}

/// Ends the process when the cell being run has run longer than its limit, after writing the
/// cause in the folder's marker (see the module doc).
pub struct Watchdog {
    current: Arc<Mutex<Option<(InFlight, Instant)>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Watchdog {
    /// Watches the cells run with `dir`'s marker, `timeout_s` seconds each (`time_limit_s` is
    /// the solves' own limit, for the message).
    pub fn start(dir: &Path, timeout_s: f64, time_limit_s: f64) -> Self {
        let current: Arc<Mutex<Option<(InFlight, Instant)>>> = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let (c, st, dir): (_, _, PathBuf) = (current.clone(), stop.clone(), dir.to_path_buf());
        let thread = std::thread::spawn(move || {
            let limit = Duration::from_secs_f64(timeout_s);
            while !st.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(50));
                let guard = c.lock().unwrap_or_else(|e| e.into_inner());
                let Some((marker, started)) = guard.as_ref() else {
                    continue;
                };
                let elapsed = started.elapsed();
                if elapsed < limit {
                    continue;
                }
                let mut m = marker.clone();
                m.cause = Some(format!(
                    "stopped after {:.1} s by --cell-timeout {timeout_s}: the solver was still \
                     running past its {time_limit_s} s time limit",
                    elapsed.as_secs_f64()
                ));
                m.timed_out = true;
                m.elapsed_s = Some(elapsed.as_secs_f64());
                let written = write(&dir, &m);
                eprintln!(
                    "\n{} {} {}: still running after {:.1} s (--cell-timeout {timeout_s}): the \
                     process stops here{}; run it again to go on (--jobs and the Slurm script do), \
                     and this cell is recorded as a time_limit failure",
                    m.problem,
                    m.solver,
                    m.profile,
                    elapsed.as_secs_f64(),
                    written
                        .err()
                        .map(|e| format!(" (the marker could not be written: {e})"))
                        .unwrap_or_default()
                );
                std::process::abort();
            }
        });
        Self {
            current,
            stop,
            thread: Some(thread),
        }
    }

    /// The cell of `marker` starts now.
    pub fn begin(&self, marker: &InFlight) {
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) =
            Some((marker.clone(), Instant::now()));
    }

    /// No cell is running.
    pub fn end(&self) {
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(p: &str) -> CellKey {
        (p.into(), "dr-ipm".into(), "high".into())
    }

    fn marker(p: &str, attempt: u32, cause: Option<&str>) -> InFlight {
        InFlight {
            problem: p.into(),
            solver: "dr-ipm".into(),
            profile: "high".into(),
            attempt,
            cause: cause.map(String::from),
            timed_out: false,
            elapsed_s: None,
        }
    }

    fn message(o: &Outcome) -> &str {
        o.message.as_deref().unwrap_or_default()
    }

    fn run(d: Decision) -> Option<u32> {
        match d {
            Decision::Run(a) => Some(a),
            Decision::Record(_) => None,
        }
    }

    fn record(d: Decision) -> Outcome {
        match d {
            Decision::Run(a) => panic!("runs (attempt {a}) instead of recording"),
            Decision::Record(o) => *o,
        }
    }

    #[test]
    fn a_cell_is_retried_once_then_recorded_as_a_failure() {
        assert_eq!(run(decide(None, &key("A"))), Some(1));
        // Another cell's marker says nothing about this one.
        assert_eq!(run(decide(Some(&marker("B", 2, None)), &key("A"))), Some(1));
        assert_eq!(run(decide(Some(&marker("A", 1, None)), &key("A"))), Some(2));
        let e = record(decide(Some(&marker("A", 2, None)), &key("A")));
        assert!(message(&e).contains("died 2 times"), "{:?}", e.message);
        assert_eq!((e.status, e.success), (Status::NumericalError, false));
        // A known cause is recorded at once.
        let e = record(decide(
            Some(&marker("A", 1, Some("killed by signal 6 (SIGABRT)"))),
            &key("A"),
        ));
        assert!(message(&e).contains("was killed by signal 6 (SIGABRT)"));
        assert_eq!(e.status, Status::NumericalError);
        // A cell the watchdog stopped is a time-limit failure of the time it ran.
        let mut m = marker("A", 1, Some("stopped after 61.0 s by --cell-timeout 60"));
        m.timed_out = true;
        m.elapsed_s = Some(61.0);
        let e = record(decide(Some(&m), &key("A")));
        assert_eq!((e.status, e.success), (Status::TimeLimit, false));
        assert_eq!(e.solve_time, Duration::from_secs(61));
        assert!(message(&e).contains("--cell-timeout 60"));
    }

    #[test]
    fn the_marker_round_trips_and_clears() {
        let dir = std::env::temp_dir().join(format!("hqpbench-inflight-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(read(&dir), None);
        let m = marker("A", 1, None);
        write(&dir, &m).unwrap();
        assert_eq!(read(&dir), Some(m));
        clear(&dir).unwrap();
        clear(&dir).unwrap();
        assert_eq!(read(&dir), None);
        std::fs::write(dir.join(FILE), "{\"problem\":").unwrap();
        assert_eq!(read(&dir), None, "a cut marker counts as none");
        std::fs::remove_dir_all(&dir).ok();
    }
}
