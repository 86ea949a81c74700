//! `results.csv`: one row per problem × solver × profile, appended as a benchmark runs so that
//! an interrupted run keeps its rows and resumes where it stopped.

use std::collections::HashSet;
use std::path::Path;

use serde::{Deserialize, Serialize};
use solvers::ToleranceProfile;

use crate::problem_run::{Item, Outcome};

/// The clock of the built-in solvers' rows.
pub const SUITE_CLOCK: &str = "suite";

/// The header of a results file, in [`ResultRow`]'s field order.
pub fn header() -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // A row of defaults serialises with its header line first.
    let _ = w.serialize(ResultRow {
        problem: String::new(),
        family: String::new(),
        class: String::new(),
        solver: String::new(),
        profile: String::new(),
        status: String::new(),
        success: false,
        iterations: 0,
        setup_time_s: 0.0,
        solve_time_s: 0.0,
        runtime_s: 0.0,
        primal_residual: None,
        dual_residual: None,
        duality_gap: None,
        objective: None,
        n: 0,
        n_eq: 0,
        n_ineq: 0,
        message: String::new(),
        clock: String::new(),
        version: String::new(),
    });
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string()
}

/// Writes `rows` as the whole of a results file (through a temporary file and a rename, so a
/// kill leaves the old file or the new one); an empty one gets the header alone.
pub fn write_rows(path: &Path, rows: &[ResultRow]) -> Result<(), String> {
    if rows.is_empty() {
        crate::output::write_text(path, &(header() + "\n"))
    } else {
        crate::output::write_csv(path, rows)
    }
}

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
    /// Whose clock the times are: `suite` (the suite's clock around a built-in solver's setup
    /// and solve), `solver` (a peer's own clock) or `wall` (a peer timed by the harness's
    /// perf_counter). Empty in results files written before the column existed (`suite`).
    #[serde(default)]
    pub clock: String,
    /// The solver's version (see [`crate::environment::builtin_version`]; a peer's is the
    /// harness's `version` field). Empty in results files written before the column existed.
    #[serde(default)]
    pub version: String,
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
            clock: SUITE_CLOCK.into(),
            version: crate::environment::builtin_version(solver),
        }
    }

    /// The clock of the row's times, `suite` for rows from before the column existed.
    pub fn clock(&self) -> &str {
        if self.clock.is_empty() {
            SUITE_CLOCK
        } else {
            &self.clock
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
/// every row ([`crate::output::Appender`]).
pub struct ResultsWriter {
    app: crate::output::Appender,
}

impl ResultsWriter {
    /// Opens `path` for appending. A file written before the current columns existed is first
    /// rewritten with them (its rows kept, the new columns empty); a line cut by a kill is ended.
    pub fn open(path: &Path) -> Result<Self, String> {
        if path.exists() {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let first = text.lines().next().unwrap_or_default();
            if !first.is_empty() && first != header() {
                let (rows, _) = read_rows(path)?;
                write_rows(path, &rows)?;
            }
        }
        Ok(Self {
            app: crate::output::Appender::open(path)?,
        })
    }

    /// Writes one row and flushes it to disk.
    pub fn write(&mut self, row: &ResultRow) -> Result<(), String> {
        self.app.push(row)
    }
}

/// Keys of the rows already present.
pub fn done_keys(rows: &[ResultRow]) -> HashSet<(String, String, String)> {
    rows.iter().map(ResultRow::key).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn old_results_files_are_read_and_upgraded_before_appending() {
        let dir = std::env::temp_dir().join(format!("hqpbench-results-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.csv");
        // A file from before the clock and version columns.
        let old = "problem,family,class,solver,profile,status,success,iterations,setup_time_s,\
                   solve_time_s,runtime_s,primal_residual,dual_residual,duality_gap,objective,n,\
                   n_eq,n_ineq,message\n\
                   HS21,maros-meszaros,,dr-ipm,high,solved,true,9,0.001,0.002,0.003,1e-12,,\
                   1e-10,-99.96,2,0,1,\n";
        std::fs::write(&path, old).unwrap();
        let (rows, bad) = read_rows(&path).unwrap();
        assert_eq!((rows.len(), bad), (1, 0));
        assert_eq!(rows[0].clock(), "suite");
        assert_eq!(rows[0].dual_residual, None);
        let mut w = ResultsWriter::open(&path).unwrap();
        let mut peer = rows[0].clone();
        peer.solver = "py-piqp".into();
        peer.clock = "solver".into();
        peer.version = "piqp 0.7.0".into();
        w.write(&peer).unwrap();
        drop(w);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().next().unwrap(), header());
        assert!(header().ends_with("message,clock,version"));
        let (rows, bad) = read_rows(&path).unwrap();
        assert_eq!((rows.len(), bad), (2, 0));
        assert_eq!(rows[1], peer);
        assert_eq!(rows[0].version, "");
        std::fs::remove_dir_all(&dir).ok();
    }
}
