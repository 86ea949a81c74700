//! `results.csv`: one row per problem × solver × profile, appended as a benchmark runs so that
//! an interrupted run keeps its rows and resumes where it stopped.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};
use solvers::ToleranceProfile;

use crate::problem_run::{Item, Outcome};

/// One result row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    /// Problem name.
    pub problem: String,
    /// Problem family (`maros-meszaros`, `wbc-qp`, …).
    pub family: String,
    /// Singular-stack class (empty for the test set).
    pub class: String,
    /// Solver name.
    pub solver: String,
    /// Tolerance profile name.
    pub profile: String,
    /// Status name.
    pub status: String,
    /// qpbenchmark success at the profile.
    pub success: bool,
    /// Iterations.
    pub iterations: u32,
    /// Setup time (s).
    pub setup_time_s: f64,
    /// Solve time (s).
    pub solve_time_s: f64,
    /// Setup plus solve (s): the runtime the report aggregates.
    pub runtime_s: f64,
    /// Primal residual (empty when there is no point).
    pub primal_residual: Option<f64>,
    /// Dual residual.
    pub dual_residual: Option<f64>,
    /// Duality gap.
    pub duality_gap: Option<f64>,
    /// Objective.
    pub objective: Option<f64>,
    /// Variables.
    pub n: usize,
    /// Equality rows.
    pub n_eq: usize,
    /// Inequality rows.
    pub n_ineq: usize,
    /// Solver message.
    pub message: String,
}

impl ResultRow {
    /// The row of a run.
    pub fn new(item: &Item, solver: &str, profile: ToleranceProfile, o: &Outcome) -> Self {
        let finite = |v: f64| v.is_finite().then_some(v);
        let (n, n_eq, n_ineq) = item.problem.dimensions();
        Self {
            problem: item.name.clone(),
            family: item.family.clone(),
            class: item.class.clone(),
            solver: solver.to_string(),
            profile: profile.name().to_string(),
            status: o.status.name().to_string(),
            success: o.success,
            iterations: o.iterations,
            setup_time_s: o.setup_time.as_secs_f64(),
            solve_time_s: o.solve_time.as_secs_f64(),
            runtime_s: (o.setup_time + o.solve_time).as_secs_f64(),
            primal_residual: finite(o.metrics.primal_residual),
            dual_residual: finite(o.metrics.dual_residual),
            duality_gap: finite(o.metrics.duality_gap),
            objective: finite(o.metrics.objective),
            n,
            n_eq,
            n_ineq,
            message: o.message.clone().unwrap_or_default(),
        }
    }

    /// The key that identifies a row for resuming.
    pub fn key(&self) -> (String, String, String) {
        (
            self.problem.clone(),
            self.solver.clone(),
            self.profile.clone(),
        )
    }
}

/// Reads every row of a results file (a missing file has none). Rows that do not parse — a
/// line cut by an interrupted write — are skipped and counted.
pub fn read_rows(path: &Path) -> Result<(Vec<ResultRow>, usize), String> {
    if !path.exists() {
        return Ok((Vec::new(), 0));
    }
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut rows = Vec::new();
    let mut bad = 0;
    for r in reader.deserialize::<ResultRow>() {
        match r {
            Ok(row) => rows.push(row),
            Err(_) => bad += 1,
        }
    }
    Ok((rows, bad))
}

/// Appends rows to a results file, writing the header when the file is new, flushing after
/// every row.
pub struct ResultsWriter {
    writer: csv::Writer<File>,
}

impl ResultsWriter {
    /// Opens `path` for appending.
    pub fn open(path: &Path) -> Result<Self, String> {
        let fresh = !path.exists()
            || std::fs::metadata(path)
                .map(|m| m.len() == 0)
                .unwrap_or(true);
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        // A previous run killed mid-line leaves no trailing newline: end that line first.
        if !fresh {
            let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
            if bytes.last() != Some(&b'\n') {
                file.write_all(b"\n").map_err(|e| e.to_string())?;
            }
        }
        let writer = csv::WriterBuilder::new()
            .has_headers(fresh)
            .from_writer(file);
        Ok(Self { writer })
    }

    /// Writes one row and flushes it to disk.
    pub fn write(&mut self, row: &ResultRow) -> Result<(), String> {
        self.writer.serialize(row).map_err(|e| e.to_string())?;
        self.writer.flush().map_err(|e| e.to_string())
    }
}

/// Keys of the rows already present.
pub fn done_keys(rows: &[ResultRow]) -> HashSet<(String, String, String)> {
    rows.iter().map(ResultRow::key).collect()
}
