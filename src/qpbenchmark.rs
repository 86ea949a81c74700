//! qpbenchmark's published results, read to be set beside the suite's in a report: its results
//! CSV (one row per problem × solver × settings) or, where only that was published, the tables
//! of its report (`.md`).
//!
//! The CSV's columns are `problem,solver,settings,runtime,found,primal_residual,dual_residual,
//! duality_gap`, settings one of `default`, `high_accuracy`, `mid_accuracy`, `low_accuracy`.
//! Its rows are judged here by the report's own rules (success: found and the three residuals
//! within the profile's tolerance, within the report's time limit; a failure counts as the time
//! limit), on the problems of the report's table. The report `.md` qpbenchmark writes beside a
//! CSV (same stem) gives the run's date, CPU, qpbenchmark and solver versions.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use solvers::ToleranceProfile;

use crate::report_stats::{summarise, SHIFT};
use crate::results::ResultRow;

/// What qpbenchmark's report says about its run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunInfo {
    /// The report's title (test set).
    pub title: String,
    /// `| Number of problems | … |`.
    pub problems: Option<usize>,
    /// qpbenchmark's version.
    pub benchmark_version: String,
    /// Date of the run.
    pub date: String,
    /// CPU of the run.
    pub cpu: String,
    /// Solver versions, in the report's order.
    pub versions: Vec<(String, String)>,
    /// "All solvers were called via qpsolvers vX".
    pub qpsolvers: String,
}

/// One published aggregate row (the report's "Results by settings" tables, normalised there).
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// Solver.
    pub solver: String,
    /// Success rate (%).
    pub success: f64,
    /// Runtime shm, normalised by the best.
    pub runtime: f64,
    /// Primal residual shm, normalised.
    pub primal: f64,
    /// Dual residual shm, normalised.
    pub dual: f64,
    /// Duality gap shm, normalised.
    pub gap: f64,
}

/// One row of qpbenchmark's results CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvRow {
    /// Problem name.
    pub problem: String,
    /// qpsolvers' solver name.
    pub solver: String,
    /// The profile of its settings.
    pub profile: ToleranceProfile,
    /// Seconds.
    pub runtime: f64,
    /// qpsolvers' `found`.
    pub found: bool,
    /// Primal residual (None when empty or NaN).
    pub primal_residual: Option<f64>,
    /// Dual residual.
    pub dual_residual: Option<f64>,
    /// Duality gap.
    pub duality_gap: Option<f64>,
}

/// What was published.
#[derive(Clone, Debug, PartialEq)]
pub enum Data {
    /// Per-problem rows (a results CSV).
    Rows(Vec<CsvRow>),
    /// Aggregates per profile (a report's tables).
    Tables(BTreeMap<&'static str, Vec<TableRow>>),
}

/// Published qpbenchmark results.
#[derive(Clone, Debug, PartialEq)]
pub struct Published {
    /// The file, as the report names it.
    pub source: String,
    /// The run.
    pub info: RunInfo,
    /// The results.
    pub data: Data,
}

/// qpbenchmark's settings name of a profile.
pub fn settings_name(p: ToleranceProfile) -> &'static str {
    match p {
        ToleranceProfile::High => "high_accuracy",
        ToleranceProfile::Mid => "mid_accuracy",
        ToleranceProfile::Low => "low_accuracy",
        ToleranceProfile::Default => "default",
    }
}

fn profile_of_settings(s: &str) -> Option<ToleranceProfile> {
    ToleranceProfile::ALL
        .into_iter()
        .find(|&p| settings_name(p) == s)
}

/// A relative path against the working directory, else against the repository.
fn resolve(path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() || p.exists() {
        return p.to_path_buf();
    }
    let in_repo = Path::new(env!("CARGO_MANIFEST_DIR")).join(p);
    if in_repo.exists() {
        in_repo
    } else {
        p.to_path_buf()
    }
}

impl Published {
    /// Reads a results CSV (with the report `.md` of the same stem beside it, if any) or a
    /// report `.md`.
    pub fn load(path: &str) -> Result<Self, String> {
        let file = resolve(path);
        let read = |f: &Path| std::fs::read_to_string(f).map_err(|e| format!("{path}: {e}"));
        let source = crate::report_stats::display_path(Path::new(path));
        if file.extension().is_some_and(|e| e == "csv") {
            let rows = parse_csv(&read(&file)?).map_err(|e| format!("{path}: {e}"))?;
            let md = file.with_extension("md");
            let info = if md.exists() {
                parse_report(&read(&md)?).0
            } else {
                RunInfo::default()
            };
            Ok(Self {
                source,
                info,
                data: Data::Rows(rows),
            })
        } else {
            let (info, tables) = parse_report(&read(&file)?);
            if tables.is_empty() {
                return Err(format!(
                    "{path}: no \"Results by settings\" tables (is it a qpbenchmark report?)"
                ));
            }
            Ok(Self {
                source,
                info,
                data: Data::Tables(tables),
            })
        }
    }

    /// The run, in one sentence; `solvers` restricts the versions listed.
    fn describe(&self, solvers: Option<&BTreeSet<&str>>) -> String {
        let i = &self.info;
        let mut parts = Vec::new();
        if !i.benchmark_version.is_empty() {
            parts.push(format!("qpbenchmark {}", i.benchmark_version));
        }
        if !i.date.is_empty() {
            parts.push(format!(
                "run {}",
                i.date.split(' ').next().unwrap_or(&i.date)
            ));
        }
        if !i.cpu.is_empty() {
            parts.push(format!("on an {}", i.cpu));
        }
        if !i.qpsolvers.is_empty() {
            parts.push(format!("solvers through qpsolvers {}", i.qpsolvers));
        }
        let mut s = format!("`{}`", self.source);
        if !i.title.is_empty() {
            let _ = write!(s, ", \"{}\"", i.title);
        }
        if let Some(n) = i.problems {
            let _ = write!(s, " ({n} problems)");
        }
        if !parts.is_empty() {
            let _ = write!(s, "; {}", parts.join(", "));
        }
        let versions: Vec<String> = i
            .versions
            .iter()
            .filter(|(a, _)| solvers.is_none_or(|set| set.contains(a.as_str())))
            .map(|(a, b)| format!("{a} {b}"))
            .collect();
        if !versions.is_empty() {
            let _ = write!(s, "; versions: {}", versions.join(", "));
        }
        s
    }

    /// The Markdown section of one profile: the published rows, labelled as such.
    pub fn section(
        &self,
        profile: ToleranceProfile,
        problems: &BTreeSet<String>,
        time_limit: f64,
    ) -> String {
        let mut md = String::new();
        match &self.data {
            Data::Rows(rows) => {
                let tol = profile.tolerance();
                let mine: Vec<&CsvRow> = rows
                    .iter()
                    .filter(|r| r.profile == profile && problems.contains(&r.problem))
                    .collect();
                let solvers: BTreeSet<&str> = mine.iter().map(|r| r.solver.as_str()).collect();
                let mut sums = Vec::new();
                let mut covered = BTreeSet::new();
                for s in &solvers {
                    let rs: Vec<ResultRow> = mine
                        .iter()
                        .filter(|r| r.solver == *s)
                        .map(|r| as_result_row(r, tol, time_limit))
                        .collect();
                    covered.extend(rs.iter().map(|r| r.problem.clone()));
                    let refs: Vec<&ResultRow> = rs.iter().collect();
                    sums.push((*s, rs.len(), summarise(&refs, tol, time_limit)));
                }
                if sums.is_empty() {
                    return md;
                }
                let _ = writeln!(
                    md,
                    "qpbenchmark results at this profile (`{}`), **from a separate qpbenchmark run — \
                     its machine, its solver versions, its clock — not this run**: {}. Judged here by this \
                     report's rules on the {} of the table's {} problems it has (a run longer than \
                     {time_limit} s counts as a failure); runtime shm normalised among these rows, \
                     and in seconds of that machine.\n",
                    settings_name(profile),
                    self.describe(Some(&solvers)),
                    covered.len(),
                    problems.len()
                );
                let _ = writeln!(md, "| qpbenchmark solver | problems | success rate (%) | solved | runtime (shm) | runtime (shm, s) | primal residual (shm) | dual residual (shm) | duality gap (shm) |");
                let _ = writeln!(md, "|:--|--:|--:|--:|--:|--:|--:|--:|--:|");
                let best = |f: &dyn Fn(&crate::report_stats::Summary) -> f64| {
                    sums.iter()
                        .map(|(_, _, x)| f(x))
                        .fold(f64::INFINITY, f64::min)
                };
                let (br, bp, bd, bg) = (
                    best(&|x| x.runtime),
                    best(&|x| x.primal),
                    best(&|x| x.dual),
                    best(&|x| x.gap),
                );
                let ratio = |v: f64, b: f64| if b > 0.0 { v / b } else { f64::NAN };
                for (s, n, x) in &sums {
                    let _ = writeln!(
                        md,
                        "| {s} | {n} | {:.1} | {} | {:.1} | {:.3e} | {:.1} | {:.1} | {:.1} |",
                        x.success,
                        x.solved,
                        ratio(x.runtime, br),
                        x.runtime,
                        ratio(x.primal, bp),
                        ratio(x.dual, bd),
                        ratio(x.gap, bg)
                    );
                }
                let _ = writeln!(md, "\nShift sh = {SHIFT}.\n");
            }
            Data::Tables(tables) => {
                let Some(rows) = tables.get(settings_name(profile)) else {
                    return md;
                };
                let _ = writeln!(
                    md,
                    "qpbenchmark results at this profile (`{}`), **from a separate qpbenchmark run — \
                     its machine, its solver versions, its problems — not this run's table**: {}. \
                     As published (shm normalised by the best solver of that run, qpbenchmark's \
                     time limit and rules).\n",
                    settings_name(profile),
                    self.describe(None)
                );
                let _ = writeln!(md, "| qpbenchmark solver | success rate (%) | runtime (shm) | primal residual (shm) | dual residual (shm) | duality gap (shm) |");
                let _ = writeln!(md, "|:--|--:|--:|--:|--:|--:|");
                for r in rows {
                    let _ = writeln!(
                        md,
                        "| {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
                        r.solver, r.success, r.runtime, r.primal, r.dual, r.gap
                    );
                }
                md.push('\n');
            }
        }
        md
    }
}

/// A published row judged by the report's rules, as a results row.
fn as_result_row(r: &CsvRow, tol: f64, time_limit: f64) -> ResultRow {
    let within = |v: Option<f64>| v.is_some_and(|v| v <= tol);
    let success = r.found
        && r.runtime <= time_limit
        && within(r.primal_residual)
        && within(r.dual_residual)
        && within(r.duality_gap);
    ResultRow {
        problem: r.problem.clone(),
        family: "maros-meszaros".into(),
        class: String::new(),
        solver: r.solver.clone(),
        profile: r.profile.name().into(),
        status: if r.found { "solved" } else { "not_found" }.into(),
        success,
        iterations: 0,
        setup_time_s: 0.0,
        solve_time_s: r.runtime,
        runtime_s: r.runtime,
        primal_residual: r.primal_residual,
        dual_residual: r.dual_residual,
        duality_gap: r.duality_gap,
        objective: None,
        n: 0,
        n_eq: 0,
        n_ineq: 0,
        message: String::new(),
        clock: "wall".into(),
        version: String::new(),
    }
}

/// Parses qpbenchmark's results CSV; an error names the line.
pub fn parse_csv(text: &str) -> Result<Vec<CsvRow>, String> {
    const HEADER: [&str; 8] = [
        "problem",
        "solver",
        "settings",
        "runtime",
        "found",
        "primal_residual",
        "dual_residual",
        "duality_gap",
    ];
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| e.to_string())?.clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("no column {name} (expected {})", HEADER.join(",")))
    };
    let cols: Vec<usize> = HEADER.iter().map(|h| col(h)).collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for (k, rec) in reader.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| format!("line {line}: {e}"))?;
        let get = |i: usize| rec.get(cols[i]).unwrap_or("").trim();
        let num = |i: usize| -> Result<Option<f64>, String> {
            let s = get(i);
            if s.is_empty() {
                return Ok(None);
            }
            let v: f64 = s
                .parse()
                .map_err(|_| format!("line {line}: {} = {s:?} is not a number", HEADER[i]))?;
            Ok((!v.is_nan()).then_some(v))
        };
        let profile = profile_of_settings(get(2)).ok_or_else(|| {
            format!(
                "line {line}: settings {:?} (expected default, high_accuracy, mid_accuracy or low_accuracy)",
                get(2)
            )
        })?;
        let found = match get(4) {
            "True" | "true" | "1" => true,
            "False" | "false" | "0" => false,
            other => return Err(format!("line {line}: found = {other:?} is not True/False")),
        };
        rows.push(CsvRow {
            problem: get(0).to_string(),
            solver: get(1).to_string(),
            profile,
            runtime: num(3)?.ok_or_else(|| format!("line {line}: no runtime"))?,
            found,
            primal_residual: num(5)?,
            dual_residual: num(6)?,
            duality_gap: num(7)?,
        });
    }
    Ok(rows)
}

/// The cells of a Markdown table row (None for a separator or a non-table line).
fn cells(line: &str) -> Option<Vec<String>> {
    let t = line.trim();
    if !t.starts_with('|') {
        return None;
    }
    let inner = t.trim_start_matches('|').trim_end_matches('|');
    let cs: Vec<String> = inner.split('|').map(|c| c.trim().to_string()).collect();
    if cs
        .iter()
        .all(|c| c.chars().all(|ch| matches!(ch, ':' | '-')))
    {
        return None;
    }
    Some(cs)
}

/// `[text](link)` → text.
fn link_text(s: &str) -> String {
    match (s.find('['), s.find("](")) {
        (Some(a), Some(b)) if a < b => s[a + 1..b].to_string(),
        _ => s.to_string(),
    }
}

/// Parses a qpbenchmark report: its run information and its "Results by settings" tables.
pub fn parse_report(text: &str) -> (RunInfo, BTreeMap<&'static str, Vec<TableRow>>) {
    let mut info = RunInfo::default();
    let mut tables: BTreeMap<&'static str, Vec<TableRow>> = BTreeMap::new();
    let mut section = "";
    let mut settings: Option<&'static str> = None;
    for line in text.lines() {
        if let Some(t) = line.strip_prefix("# ") {
            if info.title.is_empty() {
                info.title = t.trim().to_string();
            }
            continue;
        }
        if let Some(t) = line.strip_prefix("## ") {
            section = match t.trim() {
                "Solvers" => "solvers",
                "Results by settings" => "results",
                _ => "",
            };
            settings = None;
            continue;
        }
        if let Some(t) = line.strip_prefix("### ") {
            settings = match (section, t.trim()) {
                ("results", "Default") => Some("default"),
                ("results", "High accuracy") => Some("high_accuracy"),
                ("results", "Mid accuracy") => Some("mid_accuracy"),
                ("results", "Low accuracy") => Some("low_accuracy"),
                _ => None,
            };
            continue;
        }
        if section == "solvers" {
            if let Some(v) = line
                .split("qpsolvers](https://github.com/qpsolvers/qpsolvers) v")
                .nth(1)
            {
                info.qpsolvers = v.trim_end_matches('.').trim().to_string();
            }
        }
        let Some(cs) = cells(line) else { continue };
        match (section, settings) {
            ("", None) if cs.len() == 2 => match cs[0].as_str() {
                "Number of problems" => info.problems = cs[1].parse().ok(),
                "Benchmark version" => info.benchmark_version = cs[1].clone(),
                "Date" => info.date = cs[1].clone(),
                "CPU" => info.cpu = link_text(&cs[1]),
                _ => {}
            },
            ("solvers", _) if cs.len() == 2 && cs[0] != "solver" => {
                info.versions.push((cs[0].clone(), cs[1].clone()));
            }
            ("results", Some(s)) if cs.len() == 6 && !cs[0].is_empty() => {
                let v: Vec<f64> = cs[1..].iter().filter_map(|c| c.parse().ok()).collect();
                if let [success, runtime, primal, dual, gap] = v[..] {
                    tables.entry(s).or_default().push(TableRow {
                        solver: cs[0].clone(),
                        success,
                        runtime,
                        primal,
                        dual,
                        gap,
                    });
                }
            }
            _ => {}
        }
    }
    (info, tables)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_parse_and_bad_lines_are_named() {
        let text =
            "problem,solver,settings,runtime,found,primal_residual,dual_residual,duality_gap\n\
                    HS21,piqp,high_accuracy,0.001,True,1e-12,2e-12,3e-10\n\
                    HS21,daqp,default,0.0002,False,inf,inf,inf\n\
                    HS35,osqp,mid_accuracy,0.5,True,,1e-7,\n";
        let rows = parse_csv(text).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0].profile, ToleranceProfile::High);
        assert!(rows[0].found && !rows[1].found);
        assert_eq!(rows[1].primal_residual, Some(f64::INFINITY));
        assert_eq!(rows[2].primal_residual, None);
        let bad = text.replace("mid_accuracy", "medium");
        let e = parse_csv(&bad).unwrap_err();
        assert!(e.contains("line 4") && e.contains("medium"), "{e}");
        let e = parse_csv("problem,solver\nHS21,piqp\n").unwrap_err();
        assert!(e.contains("no column settings"), "{e}");
    }

    #[test]
    fn published_rows_are_judged_by_the_reports_rules() {
        let text =
            "problem,solver,settings,runtime,found,primal_residual,dual_residual,duality_gap\n\
                    A,s1,high_accuracy,0.001,True,1e-12,2e-12,3e-10\n\
                    B,s1,high_accuracy,0.002,True,1e-12,2e-12,3e-8\n\
                    C,s1,high_accuracy,20,True,1e-12,2e-12,3e-10\n\
                    Z,s1,high_accuracy,0.001,True,1e-12,2e-12,3e-10\n";
        let p = Published {
            source: "x.csv".into(),
            info: RunInfo::default(),
            data: Data::Rows(parse_csv(text).unwrap()),
        };
        let problems: BTreeSet<String> = ["A", "B", "C", "D"].map(String::from).into();
        let md = p.section(ToleranceProfile::High, &problems, 10.0);
        // A succeeds; B's gap is above 1e-9; C ran past the 10 s limit; Z is not in the table.
        assert!(md.contains("on the 3 of the table's 4 problems"), "{md}");
        assert!(md.contains("| s1 | 3 | 33.3 | 1 |"), "{md}");
        assert!(md.contains("not this run"));
        assert!(md.contains("separate qpbenchmark run"));
        assert!(p.section(ToleranceProfile::Mid, &problems, 10.0).is_empty());
    }

    #[test]
    fn the_published_report_in_data_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/maros_meszaros/qpbenchmark_results.md");
        let (info, tables) = parse_report(&std::fs::read_to_string(path).unwrap());
        assert_eq!(info.problems, Some(138));
        assert_eq!(info.benchmark_version, "2.3.0");
        assert_eq!(info.cpu, "Intel(R) Core(TM) i7-6500U CPU @ 2.50GHz");
        assert_eq!(info.qpsolvers, "4.3.3");
        assert!(info.versions.contains(&("piqp".into(), "0.4.1".into())));
        assert_eq!(tables.len(), 4);
        let high = &tables["high_accuracy"];
        let piqp = high.iter().find(|r| r.solver == "piqp").unwrap();
        assert_eq!((piqp.success, piqp.runtime), (73.2, 1.0));
        assert_eq!(high.len(), 9);
    }
}
