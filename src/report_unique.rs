//! The report's table of the problems that each solver is the only one to solve, per profile
//! (`bench --unique-solves`): where a solver is indispensable, which the aggregate success rates
//! do not show.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use solvers::ToleranceProfile;

use crate::report_stats::common_problems;
use crate::results::ResultRow;

/// The problems only one solver solves, by that solver (`None`: the problems none solves).
pub type OnlySolver = BTreeMap<Option<String>, Vec<String>>;

/// Per profile: for each solver, the problems it alone solves among the problems every solver
/// of `solvers` ran at that profile, and the problems none solves (key `None`).
pub fn unique_solves(
    rows: &[ResultRow],
    solvers: &[String],
    profile: ToleranceProfile,
) -> (usize, OnlySolver) {
    let problems = common_problems(rows, solvers, profile.name());
    let mut solved_by: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for r in rows.iter().filter(|r| {
        r.profile == profile.name()
            && r.success
            && solvers.contains(&r.solver)
            && problems.contains(&r.problem)
    }) {
        solved_by
            .entry(r.problem.as_str())
            .or_default()
            .insert(r.solver.as_str());
    }
    let mut out = OnlySolver::new();
    for p in &problems {
        match solved_by.get(p.as_str()) {
            None => out.entry(None).or_default().push(p.clone()),
            Some(s) if s.len() == 1 => {
                let only = s.iter().next().map(|x| x.to_string());
                out.entry(only).or_default().push(p.clone());
            }
            Some(_) => {}
        }
    }
    (problems.len(), out)
}

/// The Markdown section.
pub fn section(rows: &[ResultRow], solvers: &[String], profiles: &[ToleranceProfile]) -> String {
    let tables: Vec<(ToleranceProfile, usize, OnlySolver)> = profiles
        .iter()
        .map(|&p| {
            let (n, t) = unique_solves(rows, solvers, p);
            (p, n, t)
        })
        .filter(|(_, n, _)| *n > 0)
        .collect();
    if tables.is_empty() {
        return String::new();
    }
    let mut md = String::new();
    let _ = writeln!(md, "## Problems only one solver solves\n");
    let _ = writeln!(
        md,
        "At each profile, the problems that exactly one solver solves (the success rule above), \
         among the problems every solver ran at that profile ({}); the last row lists the \
         problems that no solver solves.\n",
        tables
            .iter()
            .map(|(p, n, _)| format!("{n} at {}", p.name()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = write!(md, "| solver |");
    for (p, _, _) in &tables {
        let _ = write!(md, " {} |", p.name());
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|:--|{}", ":--|".repeat(tables.len()));
    let cell = |list: Option<&Vec<String>>| match list {
        None => "0".to_string(),
        Some(l) => format!("{}: {}", l.len(), l.join(", ")),
    };
    for s in solvers {
        let _ = write!(md, "| {s} |");
        for (_, _, t) in &tables {
            let _ = write!(md, " {} |", cell(t.get(&Some(s.clone()))));
        }
        let _ = writeln!(md);
    }
    let _ = write!(md, "| *no solver* |");
    for (_, _, t) in &tables {
        let _ = write!(md, " {} |", cell(t.get(&None)));
    }
    let _ = writeln!(md, "\n");
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(problem: &str, solver: &str, profile: &str, success: bool) -> ResultRow {
        ResultRow {
            problem: problem.into(),
            family: "maros-meszaros".into(),
            class: String::new(),
            solver: solver.into(),
            profile: profile.into(),
            status: if success { "solved" } else { "time_limit" }.into(),
            success,
            iterations: 1,
            setup_time_s: 0.0,
            solve_time_s: 0.0,
            runtime_s: 0.0,
            primal_residual: None,
            dual_residual: None,
            duality_gap: None,
            objective: None,
            n: 1,
            n_eq: 0,
            n_ineq: 0,
            message: String::new(),
            clock: "suite".into(),
            version: String::new(),
        }
    }

    #[test]
    fn only_solvers_and_unsolved_problems_are_found() {
        let rows = vec![
            row("A", "s1", "high", true),
            row("A", "s2", "high", false),
            row("B", "s1", "high", true),
            row("B", "s2", "high", true),
            row("C", "s1", "high", false),
            row("C", "s2", "high", true),
            row("D", "s1", "high", false),
            row("D", "s2", "high", false),
            // s2 did not run E: E is not among the common problems.
            row("E", "s1", "high", true),
            row("A", "s1", "mid", true),
            row("A", "s2", "mid", true),
        ];
        let solvers = vec!["s1".to_string(), "s2".to_string()];
        let (n, t) = unique_solves(&rows, &solvers, ToleranceProfile::High);
        assert_eq!(n, 4);
        assert_eq!(t[&Some("s1".into())], vec!["A"]);
        assert_eq!(t[&Some("s2".into())], vec!["C"]);
        assert_eq!(t[&None], vec!["D"]);
        let md = section(
            &rows,
            &solvers,
            &[ToleranceProfile::High, ToleranceProfile::Mid],
        );
        assert!(md.contains("| solver | high | mid |"), "{md}");
        assert!(md.contains("| s1 | 1: A | 0 |"), "{md}");
        assert!(md.contains("| s2 | 1: C | 0 |"), "{md}");
        assert!(md.contains("| *no solver* | 1: D | 0 |"), "{md}");
        assert!(md.contains("4 at high, 1 at mid"), "{md}");
        // A profile nobody ran has no column.
        assert!(!section(&rows, &solvers, &[ToleranceProfile::Low]).contains("low"));
    }
}
