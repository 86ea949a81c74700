//! qpbenchmark-style reports: per profile, success rate and shifted geometric means of runtime
//! and of the three optimality metrics, normalised by the best solver; and a performance
//! profile plot.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};
use solvers::ToleranceProfile;

use crate::environment::{builtin_version, Environment};
use crate::plots::{chart, Chart, Legend, Scale, Series};
use crate::qpbenchmark::Published;
pub(crate) use crate::report_stats::{common_problems, display_path, summarise, Summary, SHIFT};
use crate::results::{ResultRow, SUITE_CLOCK};

/// The file beside `REPORT.md` that keeps its [`ReportContext`], so that the report can be
/// written again with more rows (`hqpbench peers judge`).
pub const CONTEXT_FILE: &str = "report.json";

/// How the report was produced, stated in it; kept in [`CONTEXT_FILE`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ReportContext {
    /// Title (test set name).
    pub title: String,
    /// Time limit per solve (s).
    pub time_limit_s: f64,
    /// Solvers in column order.
    pub solvers: Vec<String>,
    /// Profiles reported.
    pub profiles: Vec<ToleranceProfile>,
    /// Free text lines added under the title (problems, command…).
    pub notes: Vec<String>,
    /// The problems the report covers (the results file may hold more).
    pub problems: Vec<String>,
    /// Where the built-in solvers ran.
    pub environment: Environment,
    /// The peers' solutions judged into the results, one record per solutions file.
    #[serde(default)]
    pub peers: Vec<PeerRun>,
    /// Published qpbenchmark results shown beside the suite's (a results CSV or report `.md`
    /// of qpbenchmark), as a path relative to the working directory or the repository.
    #[serde(default)]
    pub qpbenchmark: Option<String>,
    /// Whether the report lists the problems each solver is the only one to solve
    /// (`bench --unique-solves`, [`crate::report_unique`]).
    #[serde(default)]
    pub unique_solves: bool,
}

/// Peers' solutions judged into a report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeerRun {
    /// The solutions file, as given to `hqpbench peers judge`.
    pub solutions: String,
    /// The peers it holds.
    pub solvers: Vec<String>,
    /// Where the judge ran (the peers ran there too in `./run main`).
    pub environment: Environment,
}

impl ReportContext {
    /// Reads the context kept beside a report.
    pub fn load(dir: &Path) -> Result<Option<Self>, String> {
        let path = dir.join(CONTEXT_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// The clocks of a solver's rows, as the report's *times* column shows them.
fn clock_label(rows: &[&ResultRow]) -> String {
    let clocks: BTreeSet<&str> = rows.iter().map(|r| r.clock()).collect();
    clocks
        .iter()
        .map(|c| match *c {
            SUITE_CLOCK => "suite",
            "solver" => "own",
            other => other,
        })
        .collect::<Vec<_>>()
        .join("/")
}

/// Whether a row is a peer's (judged from the peers harness's solutions).
fn is_peer(r: &ResultRow) -> bool {
    r.clock() != SUITE_CLOCK
}

/// The header lines: where it ran, and every solver's version.
fn header_lines(rows: &[ResultRow], ctx: &ReportContext) -> Vec<String> {
    let mut out = vec![format!(
        "Machine: {}; release build; solvers run one at a time.",
        ctx.environment.describe()
    )];
    for run in &ctx.peers {
        let mut line = format!(
            "Peers: {} — their solutions `{}` judged by `hqpbench peers judge`",
            run.solvers.join(", "),
            run.solutions
        );
        if run.environment != ctx.environment {
            let _ = write!(line, ", on {}", run.environment.describe());
        }
        out.push(line + ".");
    }
    let mut versions: Vec<String> = Vec::new();
    for s in &ctx.solvers {
        let vs: BTreeSet<&str> = rows
            .iter()
            .filter(|r| &r.solver == s && !r.version.is_empty())
            .map(|r| r.version.as_str())
            .collect();
        let v = if !vs.is_empty() {
            vs.into_iter().collect::<Vec<_>>().join(" and ")
        } else if rows.iter().any(|r| &r.solver == s && !is_peer(r)) {
            format!(
                "{} (this binary's; the rows record none)",
                builtin_version(s)
            )
        } else {
            "not recorded".into()
        };
        versions.push(format!("{s}: {v}"));
    }
    out.push(format!("Solver versions: {}.", versions.join("; ")));
    out
}

/// Writes `REPORT.md` (and `performance_<profile>.svg`) into `dir` from `rows`, and keeps
/// `ctx` in [`CONTEXT_FILE`].
pub fn write_report(dir: &Path, rows: &[ResultRow], ctx: &ReportContext) -> Result<(), String> {
    let mut md = String::new();
    let _ = writeln!(md, "# {}\n", ctx.title);
    for line in ctx.notes.iter().chain(&header_lines(rows, ctx)) {
        let _ = writeln!(md, "{line}  ");
    }
    let _ = writeln!(
        md,
        "\nSolvers are compared by qpbenchmark's rules. *Success*: the solver reports `solved` and the \
         primal residual, dual residual and duality gap (DESIGN.md's definitions, computed by one \
         function for every solver) are all within the profile's tolerance. *Runtime*: setup plus \
         solve time, in **seconds**; a failure counts as the time limit \
         of **{} s**. Every column is a shifted geometric mean (shm) with shift **sh = {}** (in the \
         unit of the column), normalised by the best solver (1.0 is the best); a failure counts as \
         the profile's tolerance in the residual columns. With shift 10 and values far below it, the \
         shm behaves like an arithmetic mean. Only problems that every solver ran at a profile enter \
         that profile's table.\n",
        ctx.time_limit_s, SHIFT
    );
    if rows.iter().any(is_peer) {
        let _ = writeln!(
            md,
            "Solvers named `py-…` are the field's solvers run by the peers harness (`peers/`, through \
             their Python packages) on the problems exported by `hqpbench peers export`; the harness \
             writes their solutions and this suite judges them with the same metrics function and \
             tolerances as the built-in solvers. *Times*: whose clock the runtime is — `suite`: the \
             suite's clock around a built-in solver's setup and solve; `own`: the peer's own setup and \
             solve clocks; `wall`: wall time (perf_counter) around the peer's call, where the solver \
             has no clock of its own (see `peers/README.md` for each).\n"
        );
        let peer_hqp = rows.iter().any(|r| {
            is_peer(r)
                && problems::corpus::Family::from_name(&r.family)
                    .is_some_and(|f| f.is_hierarchical())
        });
        if peer_hqp {
            let _ = writeln!(
                md,
                "**HQPs are judged differently for the two kinds of solver.** A built-in solver runs \
                 the cascade (4.21) itself and succeeds when every level is solved and its result is \
                 lexicographically optimal at its own levels: no level's violation exceeds that \
                 level's optimum with the levels above held at the result's point (solved by the \
                 reference cascade; README \"The corpus\"). A peer solves each level's \
                 QP with the earlier levels *held at the reference cascade's point* (the exported \
                 levels), so its row for an HQP is a success when it succeeds on every level by the \
                 QP rule above; its status is `solved` only when every level is, its times and \
                 iterations are summed over the levels. Where the reference cascade fails on a level, \
                 the later levels are not exported and the peer's row is not a success (optimality \
                 cannot be judged).\n"
            );
        }
    }
    let published = match &ctx.qpbenchmark {
        None => None,
        Some(p) => match Published::load(p) {
            Ok(x) => Some(x),
            Err(e) => {
                let _ = writeln!(md, "Published qpbenchmark results could not be read: {e}\n");
                None
            }
        },
    };
    for &profile in &ctx.profiles {
        let pname = profile.name();
        let problems = common_problems(rows, &ctx.solvers, pname);
        if problems.is_empty() {
            continue;
        }
        let tol = profile.tolerance();
        let mut sums = Vec::new();
        for s in &ctx.solvers {
            let rs: Vec<&ResultRow> = rows
                .iter()
                .filter(|r| r.profile == pname && &r.solver == s && problems.contains(&r.problem))
                .collect();
            sums.push((s, summarise(&rs, tol, ctx.time_limit_s), clock_label(&rs)));
        }
        let best = |f: &dyn Fn(&Summary) -> f64| {
            sums.iter()
                .map(|(_, x, _)| f(x))
                .fold(f64::INFINITY, f64::min)
        };
        let (br, bp, bd, bg) = (
            best(&|x| x.runtime),
            best(&|x| x.primal),
            best(&|x| x.dual),
            best(&|x| x.gap),
        );
        let _ = writeln!(
            md,
            "## {} profile (tolerance {:e}, {} problems)\n",
            pname,
            tol,
            problems.len()
        );
        let _ = writeln!(
            md,
            "| solver | success rate (%) | solved | runtime (shm) | primal residual (shm) | dual residual (shm) | duality gap (shm) | median iterations (solved) | times |"
        );
        let _ = writeln!(md, "|:--|--:|--:|--:|--:|--:|--:|--:|:--|");
        for (s, x, clock) in &sums {
            let ratio = |v: f64, b: f64| if b > 0.0 { v / b } else { f64::NAN };
            let _ = writeln!(
                md,
                "| {} | {:.1} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {clock} |",
                s,
                x.success,
                x.solved,
                ratio(x.runtime, br),
                ratio(x.primal, bp),
                ratio(x.dual, bd),
                ratio(x.gap, bg),
                x.median_iterations
                    .map_or("–".into(), |m| format!("{m:.0}"))
            );
        }
        let _ = writeln!(
            md,
            "\nAbsolute shm runtime (s, shift {SHIFT}): {}\n",
            sums.iter()
                .map(|(s, x, _)| format!("{s} {:.3e}", x.runtime))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let Some(p) = &published {
            md.push_str(&p.section(profile, &problems, ctx.time_limit_s));
        }
        // Per family and class (corpus runs).
        let groups: BTreeSet<(String, String)> = rows
            .iter()
            .filter(|r| r.profile == pname && problems.contains(&r.problem) && !r.class.is_empty())
            .map(|r| (r.family.clone(), r.class.clone()))
            .collect();
        if !groups.is_empty() {
            let _ = writeln!(md, "By family and class ({pname} profile):\n");
            let _ = writeln!(md, "| family | class | solver | instances | success rate (%) | runtime (shm, s) | median iterations (solved) |");
            let _ = writeln!(md, "|:--|:--|:--|--:|--:|--:|--:|");
            for (family, class) in &groups {
                for s in &ctx.solvers {
                    let rs: Vec<&ResultRow> = rows
                        .iter()
                        .filter(|r| {
                            r.profile == pname
                                && &r.solver == s
                                && &r.family == family
                                && &r.class == class
                                && problems.contains(&r.problem)
                        })
                        .collect();
                    if rs.is_empty() {
                        continue;
                    }
                    let x = summarise(&rs, tol, ctx.time_limit_s);
                    let _ = writeln!(
                        md,
                        "| {family} | {class} | {s} | {} | {:.1} | {:.3e} | {} |",
                        rs.len(),
                        x.success,
                        x.runtime,
                        x.median_iterations
                            .map_or("–".into(), |m| format!("{m:.0}"))
                    );
                }
            }
            let _ = writeln!(md);
        }
        let svg = format!("performance_{pname}.svg");
        if performance_profile(&dir.join(&svg), rows, &ctx.solvers, pname, &problems).is_ok() {
            let _ = writeln!(md, "![performance profile, {pname}]({svg})\n");
            let _ = writeln!(
                md,
                "Performance profile: for each solver, the fraction of problems solved within a factor \
                 τ of the fastest successful solver on that problem.\n"
            );
        }
    }
    if ctx.unique_solves {
        md.push_str(&crate::report_unique::section(
            rows,
            &ctx.solvers,
            &ctx.profiles,
        ));
    }
    // Failures by status.
    let _ = writeln!(md, "## Statuses\n");
    let _ = writeln!(md, "| solver | profile | solved & within tolerance | solved, outside tolerance | other statuses |");
    let _ = writeln!(md, "|:--|:--|--:|--:|:--|");
    for s in &ctx.solvers {
        for &profile in &ctx.profiles {
            let rs: Vec<&ResultRow> = rows
                .iter()
                .filter(|r| &r.solver == s && r.profile == profile.name())
                .collect();
            if rs.is_empty() {
                continue;
            }
            let ok = rs.iter().filter(|r| r.success).count();
            let loose = rs
                .iter()
                .filter(|r| !r.success && r.status == "solved")
                .count();
            let mut other: BTreeMap<&str, usize> = BTreeMap::new();
            for r in rs.iter().filter(|r| r.status != "solved") {
                *other.entry(r.status.as_str()).or_default() += 1;
            }
            let other = other
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                md,
                "| {s} | {} | {ok} | {loose} | {other} |",
                profile.name()
            );
        }
    }
    crate::output::write_text(&dir.join("REPORT.md"), &md)?;
    crate::output::write_json(&dir.join(CONTEXT_FILE), ctx)
}

/// Dolan–Moré performance profile of successful runtimes, as an SVG.
fn performance_profile(
    path: &Path,
    rows: &[ResultRow],
    solvers: &[String],
    profile: &str,
    problems: &BTreeSet<String>,
) -> Result<(), String> {
    let mut best: BTreeMap<&str, f64> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.profile == profile && r.success && problems.contains(&r.problem))
    {
        let e = best.entry(r.problem.as_str()).or_insert(f64::INFINITY);
        *e = e.min(r.runtime_s.max(1e-9));
    }
    let total = problems.len().max(1) as f64;
    let mut curves = Vec::new();
    let mut max_ratio: f64 = 10.0;
    for s in solvers {
        let mut ratios: Vec<f64> = rows
            .iter()
            .filter(|r| {
                r.profile == profile && &r.solver == s && r.success && problems.contains(&r.problem)
            })
            .filter_map(|r| {
                best.get(r.problem.as_str())
                    .map(|b| r.runtime_s.max(1e-9) / b)
            })
            .collect();
        ratios.sort_by(|a, b| a.total_cmp(b));
        if let Some(&m) = ratios.last() {
            max_ratio = max_ratio.max(m * 1.2);
        }
        curves.push((s.clone(), ratios));
    }
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, ratios)| {
            // A step function: the fraction solved within τ rises at each solve's ratio.
            let mut pts = vec![(1.0, 0.0)];
            for (i, &r) in ratios.iter().enumerate() {
                pts.push((r, i as f64 / total));
                pts.push((r, (i + 1) as f64 / total));
            }
            pts.push((max_ratio, ratios.len() as f64 / total));
            Series::new(name.clone(), pts)
        })
        .collect();
    let title = format!("Performance profile ({profile} profile)");
    let frame = Chart {
        x_scale: Scale::Log,
        x_range: Some((1.0, max_ratio)),
        y_range: Some((0.0, 1.0)),
        legend: Legend::LowerRight,
        size: (720, 440),
        ..Chart::new(
            &title,
            "τ (runtime / best runtime)",
            "fraction of problems solved",
        )
    };
    chart(path, &frame, &series)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report_stats::shifted_geometric_mean;

    #[test]
    fn displayed_paths_are_never_absolute() {
        let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert_eq!(
            display_path(&repo.join("data/maros_meszaros")),
            "data/maros_meszaros"
        );
        assert_eq!(display_path(Path::new("out/mm")), "out/mm");
        let elsewhere = Path::new("/nonexistent-root-xyz/some/where/results");
        assert_eq!(display_path(elsewhere), "…/where/results");
    }

    #[test]
    fn shifted_geometric_mean_matches_its_definition() {
        let v = [1.0, 4.0, 16.0];
        let direct = ((1.0f64 + 10.0) * (4.0 + 10.0) * (16.0 + 10.0)).powf(1.0 / 3.0) - 10.0;
        assert!((shifted_geometric_mean(&v, 10.0) - direct).abs() < 1e-12);
        // Tiny values: close to the arithmetic mean, and still accurate.
        let tiny = [1e-12, 3e-12];
        assert!((shifted_geometric_mean(&tiny, 10.0) - 2e-12).abs() < 1e-24);
    }
}
