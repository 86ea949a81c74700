//! The cell a bench process is running, kept in `running.json` of its output folder while the
//! solve runs, so that a cell that kills the process — an allocation larger than the memory
//! aborts it, the kernel's out-of-memory killer ends it, a foreign solver crashes — is recorded
//! as a failure instead of killing every resumed run at the same place.
//!
//! A resumed bench that finds the marker of a cell without a row runs that cell again (the
//! process may have been stopped by hand); when it finds that the cell was already started
//! [`MAX_ATTEMPTS`] times, or when the marker carries a cause (a `--jobs` parent writes the
//! signal its child died of), it writes the cell's row as a failure with that cause and goes on.

use std::path::Path;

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
    let path = dir.join(FILE);
    let tmp = dir.join(format!("{FILE}.tmp"));
    let text = serde_json::to_string(marker).map_err(|e| e.to_string())?;
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Removes the marker (a missing one is fine).
pub fn clear(dir: &Path) -> Result<(), String> {
    match std::fs::remove_file(dir.join(FILE)) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(format!("{}: {e}", dir.join(FILE).display())),
    }
}

/// What to do with `key` given the marker a previous run left: `Ok(attempt)` to run it as that
/// attempt, `Err(message)` to record it as a failure with that message.
pub fn decide(previous: Option<&InFlight>, key: &CellKey) -> Result<u32, String> {
    let Some(m) = previous.filter(|m| &m.key() == key) else {
        return Ok(1);
    };
    if let Some(cause) = &m.cause {
        return Err(format!(
            "the bench process running this cell was {cause}; recorded as a failure, not run again"
        ));
    }
    if m.attempt >= MAX_ATTEMPTS {
        return Err(format!(
            "the bench process died {} times while running this cell (killed, or aborted: an \
             allocation larger than the memory, say); recorded as a failure, not run again",
            m.attempt
        ));
    }
    Ok(m.attempt + 1)
}

/// The outcome recorded for a cell that killed its process.
pub fn crashed(message: String) -> Outcome {
    Outcome {
        status: Status::NumericalError,
        success: false,
        iterations: 0,
        setup_time: Default::default(),
        solve_time: Default::default(),
        metrics: Metrics::NONE,
        levels: None,
        lexicographic: None,
        message: Some(message),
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
        }
    }

    #[test]
    fn a_cell_is_retried_once_then_recorded_as_a_failure() {
        assert_eq!(decide(None, &key("A")), Ok(1));
        // Another cell's marker says nothing about this one.
        assert_eq!(decide(Some(&marker("B", 2, None)), &key("A")), Ok(1));
        assert_eq!(decide(Some(&marker("A", 1, None)), &key("A")), Ok(2));
        let e = decide(Some(&marker("A", 2, None)), &key("A")).unwrap_err();
        assert!(e.contains("died 2 times"), "{e}");
        // A known cause is recorded at once.
        let e = decide(
            Some(&marker("A", 1, Some("killed by signal 6 (SIGABRT)"))),
            &key("A"),
        )
        .unwrap_err();
        assert!(e.contains("was killed by signal 6 (SIGABRT)"), "{e}");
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
