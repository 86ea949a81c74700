//! The matrix of a `hqpbench bench` run — its problems × solvers × profiles in run order — and
//! the one way its results are written out: `results.csv` in matrix order and `REPORT.md`. A
//! fresh unsharded bench appends its rows in matrix order as it runs them; `hqpbench bench
//! merge` writes the shards' rows in that order with the same serialiser; both end in
//! [`finish`], so that given the same row values they write the same bytes.

use std::collections::{HashMap, HashSet};
use std::fmt::Debug;
use std::path::Path;

use serde::{Deserialize, Serialize};
use solvers::ToleranceProfile;

use crate::environment::Environment;
use crate::report::{display_path, write_report, PeerRun, ReportContext};
use crate::results::{write_rows, ResultRow};

/// One cell of the matrix: problem, solver and profile names (a results row's key).
pub type CellKey = (String, String, String);

/// What a bench run covers, enough to write its results and report without its problems.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MatrixInfo {
    /// The problems, in matrix (load) order.
    pub problems: Vec<String>,
    /// The solvers, in matrix order.
    pub solvers: Vec<String>,
    /// The profiles, in matrix order.
    pub profiles: Vec<ToleranceProfile>,
    /// Time limit of each solve (s).
    pub time_limit_s: f64,
    /// The report's title.
    pub title: String,
    /// Where the problems come from, as the report's notes say it.
    pub source: String,
    /// How many problems the source has (before `--problems` and the subset).
    pub available: usize,
    /// The unsharded command that runs this matrix, without `--out`.
    pub command: String,
    /// qpbenchmark's published results to set beside the suite's (`--qpbenchmark`).
    pub qpbenchmark: Option<String>,
    /// Whether the report has the table of the problems only one solver solves.
    pub unique_solves: bool,
    /// `--cell-timeout`: seconds after which a cell still running ends its process.
    #[serde(default)]
    pub cell_timeout_s: Option<f64>,
}

impl MatrixInfo {
    /// Every cell, in matrix order: problem by problem, then solver, then profile.
    pub fn cells(&self) -> Vec<CellKey> {
        let mut out =
            Vec::with_capacity(self.problems.len() * self.solvers.len() * self.profiles.len());
        for p in &self.problems {
            for s in &self.solvers {
                for t in &self.profiles {
                    out.push((p.clone(), s.clone(), t.name().to_string()));
                }
            }
        }
        out
    }

    /// The notes under the report's title for results written to `out`.
    pub fn notes(&self, out: &Path) -> Vec<String> {
        vec![
            format!(
                "Problems: {} ({}, {} available)",
                self.problems.len(),
                self.source,
                self.available
            ),
            format!(
                "Solvers: {}; profiles: {}",
                self.solvers.join(", "),
                self.profiles
                    .iter()
                    .map(|p| p.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            format!("Command: `{} --out {}`", self.command, display_path(out)),
        ]
    }

    /// The first difference from `other`, named, if any.
    pub fn difference(&self, other: &Self) -> Option<String> {
        fn differ<T: PartialEq + Debug>(what: &str, a: &T, b: &T) -> Option<String> {
            (a != b).then(|| format!("{what} differ ({a:?} vs {b:?})"))
        }
        if self.problems != other.problems {
            let first = self
                .problems
                .iter()
                .zip(&other.problems)
                .position(|(a, b)| a != b)
                .unwrap_or(self.problems.len().min(other.problems.len()));
            return Some(format!(
                "problem lists differ ({} vs {} problems, first difference at position {})",
                self.problems.len(),
                other.problems.len(),
                first + 1
            ));
        }
        differ("solvers", &self.solvers, &other.solvers)
            .or_else(|| differ("profiles", &self.profiles, &other.profiles))
            .or_else(|| {
                differ(
                    "time limits",
                    &self.time_limit_s.to_bits(),
                    &other.time_limit_s.to_bits(),
                )
                .map(|_| {
                    format!(
                        "time limits differ ({} vs {} s)",
                        self.time_limit_s, other.time_limit_s
                    )
                })
            })
            .or_else(|| differ("sources", &self.source, &other.source))
            .or_else(|| differ("--qpbenchmark files", &self.qpbenchmark, &other.qpbenchmark))
            .or_else(|| differ("--unique-solves", &self.unique_solves, &other.unique_solves))
            .or_else(|| {
                differ(
                    "--cell-timeout",
                    &self.cell_timeout_s.map(f64::to_bits),
                    &other.cell_timeout_s.map(f64::to_bits),
                )
                .map(|_| "--cell-timeout differs".to_string())
            })
            .or_else(|| differ("commands", &self.command, &other.command))
    }
}

/// The rows of `rows` in the order `results.csv` keeps them: the matrix's cells in matrix order
/// (the last row of each key, when a key repeats), then every other row (peers' rows, problems
/// of earlier runs) in its order.
pub fn in_matrix_order(info: &MatrixInfo, rows: Vec<ResultRow>) -> Vec<ResultRow> {
    let keys = info.cells();
    let wanted: HashSet<&CellKey> = keys.iter().collect();
    let mut of_matrix: HashMap<CellKey, ResultRow> = HashMap::new();
    let mut others = Vec::new();
    for r in rows {
        let k = r.key();
        if wanted.contains(&k) {
            of_matrix.insert(k, r);
        } else {
            others.push(r);
        }
    }
    let mut out: Vec<ResultRow> = keys.iter().filter_map(|k| of_matrix.remove(k)).collect();
    out.extend(others);
    out
}

/// How [`finish`] treats `results.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Csv {
    /// The rows are those of the file as it is, appended as the run went (the unsharded bench:
    /// in matrix order for a fresh run, since it runs the cells in that order).
    AsWritten,
    /// Write the file from the rows, in [`in_matrix_order`] (the merge).
    Rewrite,
}

/// Writes `out/REPORT.md` for the matrix `info`, its built-in rows run on `environment`, and
/// `out/results.csv` as `csv` says; `extra_notes` go under the usual notes. Peers judged into
/// `out` earlier stay in the report while their rows are there.
pub fn finish(
    out: &Path,
    info: &MatrixInfo,
    rows: Vec<ResultRow>,
    environment: Environment,
    extra_notes: Vec<String>,
    csv: Csv,
) -> Result<(), String> {
    let csv_path = out.join("results.csv");
    let rows = match csv {
        Csv::AsWritten => rows,
        Csv::Rewrite => {
            let rows = in_matrix_order(info, rows);
            write_rows(&csv_path, &rows)?;
            rows
        }
    };
    // The report covers the problems of this matrix only (the CSV may hold more).
    let names: HashSet<&str> = info.problems.iter().map(String::as_str).collect();
    let selected: Vec<ResultRow> = rows
        .into_iter()
        .filter(|r| names.contains(r.problem.as_str()))
        .collect();
    let mut problems = info.problems.clone();
    problems.sort();
    let mut solvers = info.solvers.clone();
    let mut peers = Vec::new();
    if let Ok(Some(previous)) = ReportContext::load(out) {
        for run in previous.peers {
            let kept: Vec<String> = run
                .solvers
                .iter()
                .filter(|s| selected.iter().any(|r| &&r.solver == s))
                .cloned()
                .collect();
            if kept.is_empty() {
                continue;
            }
            for s in &kept {
                if !solvers.contains(s) {
                    solvers.push(s.clone());
                }
            }
            peers.push(PeerRun {
                solvers: kept,
                ..run
            });
        }
    }
    let mut notes = info.notes(out);
    notes.extend(extra_notes);
    write_report(
        out,
        &selected,
        &ReportContext {
            title: info.title.clone(),
            time_limit_s: info.time_limit_s,
            solvers,
            profiles: info.profiles.clone(),
            notes,
            problems,
            environment,
            peers,
            qpbenchmark: info.qpbenchmark.clone(),
            unique_solves: info.unique_solves,
        },
    )?;
    eprintln!(
        "wrote {} and {}",
        csv_path.display(),
        out.join("REPORT.md").display()
    );
    Ok(())
}
