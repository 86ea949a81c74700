//! What a report computes from result rows: each solver's summary at a profile (success rate,
//! shifted geometric means, median iterations), the problems every solver ran, and how a report
//! names a path. Shared by the benchmark report, its unique-solves table and the qpbenchmark
//! comparison.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use crate::results::ResultRow;

/// qpbenchmark's shift.
pub const SHIFT: f64 = 10.0;

/// Shifted geometric mean sh·(exp(mean(ln(1 + v/sh))) − 1), the same value as
/// exp(mean(ln(v + sh))) − sh but exact for values much smaller than the shift.
pub fn shifted_geometric_mean(values: &[f64], shift: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mean = values.iter().map(|v| (v / shift).ln_1p()).sum::<f64>() / values.len() as f64;
    shift * mean.exp_m1()
}

/// A path as a report may show it: relative to the working directory or to the repository
/// when it is inside one of them, else its last two components (a report names no absolute
/// path of the machine that wrote it).
pub fn display_path(path: &Path) -> String {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cwd = std::env::current_dir().ok();
    let candidates = [cwd.as_deref(), Some(repo)];
    if path.is_relative() {
        return path.display().to_string();
    }
    for base in candidates.into_iter().flatten() {
        let base = base.canonicalize().unwrap_or_else(|_| base.to_path_buf());
        let p = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        if let Ok(rel) = p.strip_prefix(&base) {
            let rel = rel.display().to_string();
            return if rel.is_empty() { ".".into() } else { rel };
        }
    }
    let tail: Vec<String> = path
        .components()
        .rev()
        .take(2)
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    format!("…/{}", tail.into_iter().rev().collect::<Vec<_>>().join("/"))
}

/// A solver's aggregates over a set of rows.
pub(crate) struct Summary {
    /// Success rate (%).
    pub success: f64,
    /// Shifted geometric mean of the runtime (s), failures at the time limit.
    pub runtime: f64,
    /// shm of the primal residual, failures at the tolerance.
    pub primal: f64,
    /// shm of the dual residual.
    pub dual: f64,
    /// shm of the duality gap.
    pub gap: f64,
    /// Median iterations of the successes.
    pub median_iterations: Option<f64>,
    /// Successes.
    pub solved: usize,
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let k = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[k]
    } else {
        0.5 * (v[k - 1] + v[k])
    })
}

/// Problems that every solver has a row for, at `profile`.
pub(crate) fn common_problems(
    rows: &[ResultRow],
    solvers: &[String],
    profile: &str,
) -> BTreeSet<String> {
    let mut by_solver: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.profile == profile) {
        by_solver
            .entry(r.solver.as_str())
            .or_default()
            .insert(r.problem.as_str());
    }
    let mut common: Option<BTreeSet<String>> = None;
    for s in solvers {
        let set: BTreeSet<String> = by_solver
            .get(s.as_str())
            .map(|p| p.iter().map(|x| x.to_string()).collect())
            .unwrap_or_default();
        common = Some(match common {
            None => set,
            Some(c) => c.intersection(&set).cloned().collect(),
        });
    }
    common.unwrap_or_default()
}

pub(crate) fn summarise(rows: &[&ResultRow], tol: f64, time_limit: f64) -> Summary {
    let n = rows.len().max(1) as f64;
    let pick = |r: &&ResultRow, v: Option<f64>, fail: f64| {
        if r.success {
            v.unwrap_or(fail)
        } else {
            fail
        }
    };
    let runtime: Vec<f64> = rows
        .iter()
        .map(|r| pick(r, Some(r.runtime_s), time_limit))
        .collect();
    let primal: Vec<f64> = rows
        .iter()
        .map(|r| pick(r, r.primal_residual, tol))
        .collect();
    let dual: Vec<f64> = rows.iter().map(|r| pick(r, r.dual_residual, tol)).collect();
    let gap: Vec<f64> = rows.iter().map(|r| pick(r, r.duality_gap, tol)).collect();
    let mut its: Vec<f64> = rows
        .iter()
        .filter(|r| r.success)
        .map(|r| r.iterations as f64)
        .collect();
    let solved = rows.iter().filter(|r| r.success).count();
    Summary {
        success: 100.0 * solved as f64 / n,
        runtime: shifted_geometric_mean(&runtime, SHIFT),
        primal: shifted_geometric_mean(&primal, SHIFT),
        dual: shifted_geometric_mean(&dual, SHIFT),
        gap: shifted_geometric_mean(&gap, SHIFT),
        median_iterations: median(&mut its),
        solved,
    }
}
