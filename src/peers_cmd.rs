//! `hqpbench peers …`: export problems for the peers harness (`peers/run_peers.py`), and judge
//! the solutions it writes into a benchmark folder beside the built-in solvers.

use std::collections::BTreeSet;
use std::path::PathBuf;

use solvers::ToleranceProfile;

use crate::bench_plan::{corpus_items, default_maros_dir, test_set_items, TestSet};
use crate::environment::Environment;
use crate::judge::judge;
use crate::peers_export::{export, Manifest};
use crate::report::{display_path, write_report, PeerRun, ReportContext};
use crate::results::{read_rows, write_rows};

/// Arguments of `hqpbench peers`.
#[derive(clap::Args)]
pub struct PeersArgs {
    #[command(subcommand)]
    cmd: PeersCmd,
}

#[derive(clap::Subcommand)]
enum PeersCmd {
    /// Export a test set or a corpus for the peers harness (format hqpbench-peers/1): every QP as
    /// one problem, every HQP as one problem per level, the levels held at the reference
    /// cascade's points.
    #[command(group(clap::ArgGroup::new("source").required(true).args(["set", "corpus"])))]
    Export {
        /// Test set: maros-meszaros or maros-meszaros-dense.
        #[arg(long)]
        set: Option<TestSet>,
        /// A corpus folder (from `hqpbench corpus generate`).
        #[arg(long)]
        corpus: Option<PathBuf>,
        /// Folder of the Maros–Meszaros .mat files (default: the copy in this repository).
        #[arg(long)]
        data: Option<PathBuf>,
        /// Only these problems (comma-separated names or instance ids).
        #[arg(long)]
        problems: Option<String>,
        /// Output folder (manifest.json, problems/).
        out: PathBuf,
    },
    /// Judge the harness's solutions with the suite's metrics and append them to a benchmark
    /// folder's results.csv (replacing earlier rows of the same problem, solver and profile),
    /// then write its REPORT.md again.
    Judge {
        /// The harness's JSON-lines output (`run_peers.py --out`).
        solutions: PathBuf,
        /// The export folder the harness solved.
        #[arg(long)]
        export: PathBuf,
        /// Benchmark folder (results.csv, REPORT.md); usually the built-in solvers' bench output.
        #[arg(long)]
        out: PathBuf,
        /// Time limit (s) the report counts a failure as, when the folder has no report of a
        /// `hqpbench bench` run to take it from.
        #[arg(long, default_value_t = 10.0)]
        time_limit: f64,
    },
}

fn split_list(s: &str) -> Vec<String> {
    s.split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect()
}

/// Runs `hqpbench peers`.
pub fn run(args: PeersArgs) -> Result<(), String> {
    match args.cmd {
        PeersCmd::Export {
            set,
            corpus,
            data,
            problems,
            out,
        } => {
            let only = problems.as_deref().map(split_list);
            let (items, source) = match (&set, &corpus) {
                (_, Some(dir)) => {
                    let (items, _) = corpus_items(dir, only.as_ref())?;
                    (items, format!("corpus `{}`", display_path(dir)))
                }
                (Some(set), None) => {
                    let (subset, _) = set.subset();
                    let data = data.unwrap_or_else(default_maros_dir);
                    let (items, _) = test_set_items(&data, subset, only.as_ref())?;
                    (
                        items,
                        format!("{} of `{}`", set.name(), display_path(&data)),
                    )
                }
                (None, None) => return Err("give --set or --corpus".into()),
            };
            if items.is_empty() {
                return Err("no problem was selected".into());
            }
            let t0 = std::time::Instant::now();
            let s = export(&items, &out, &source)?;
            eprintln!(
                "wrote {} problems ({} HQPs{}) to {} in {:.1} s",
                s.problems,
                s.hqps,
                if s.incomplete > 0 {
                    format!(", {} with levels left out", s.incomplete)
                } else {
                    String::new()
                },
                out.display(),
                t0.elapsed().as_secs_f64()
            );
            Ok(())
        }
        PeersCmd::Judge {
            solutions,
            export,
            out,
            time_limit,
        } => judge_cmd(&solutions, &export, &out, time_limit),
    }
}

fn judge_cmd(
    solutions: &std::path::Path,
    export_dir: &std::path::Path,
    out: &std::path::Path,
    time_limit: f64,
) -> Result<(), String> {
    let time_limit = crate::options::parse_time_limit(time_limit)?.as_secs_f64();
    let manifest = Manifest::load(export_dir)?;
    let j = judge(solutions, export_dir)?;
    for w in &j.warnings {
        eprintln!("warning: {w}");
    }
    if j.rows.is_empty() {
        return Err(format!("{}: no solution to judge", solutions.display()));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let csv_path = out.join("results.csv");
    let (old, bad) = read_rows(&csv_path)?;
    if bad > 0 {
        eprintln!(
            "warning: {bad} unreadable row(s) in {} were dropped",
            csv_path.display()
        );
    }
    let new_keys: BTreeSet<_> = j.rows.iter().map(|r| r.key()).collect();
    let mut rows: Vec<_> = old
        .into_iter()
        .filter(|r| !new_keys.contains(&r.key()))
        .collect();
    rows.extend(j.rows.iter().cloned());
    write_rows(&csv_path, &rows)?;

    // The report: the bench run's context, with the peers added.
    let mut ctx = match ReportContext::load(out)? {
        Some(c) => c,
        None => {
            let mut names: Vec<String> = j.rows.iter().map(|r| r.problem.clone()).collect();
            names.sort();
            names.dedup();
            ReportContext {
                title: format!("Peers on {}", manifest.source),
                time_limit_s: time_limit,
                solvers: Vec::new(),
                profiles: Vec::new(),
                notes: vec![format!(
                    "Problems: {} (export `{}` of {})",
                    names.len(),
                    display_path(export_dir),
                    manifest.source
                )],
                problems: names,
                environment: Environment::current(),
                peers: Vec::new(),
                qpbenchmark: None,
                unique_solves: false,
            }
        }
    };
    let mut peers: Vec<String> = Vec::new();
    for r in &j.rows {
        if !peers.contains(&r.solver) {
            peers.push(r.solver.clone());
        }
        if !ctx.solvers.contains(&r.solver) {
            ctx.solvers.push(r.solver.clone());
        }
    }
    let profiles: BTreeSet<&str> = j.rows.iter().map(|r| r.profile.as_str()).collect();
    ctx.profiles = ToleranceProfile::ALL
        .into_iter()
        .filter(|p| ctx.profiles.contains(p) || profiles.contains(p.name()))
        .collect();
    let shown = display_path(solutions);
    ctx.peers.retain(|p| p.solutions != shown);
    ctx.peers.push(PeerRun {
        solutions: shown,
        solvers: peers.clone(),
        environment: Environment::current(),
    });
    let covered: BTreeSet<&str> = ctx.problems.iter().map(String::as_str).collect();
    let outside = j
        .rows
        .iter()
        .filter(|r| !covered.contains(r.problem.as_str()))
        .count();
    if outside > 0 {
        eprintln!(
            "warning: {outside} judged row(s) are of problems the report of {} does not cover; \
             they are in results.csv only",
            out.display()
        );
    }
    let selected: Vec<_> = rows
        .into_iter()
        .filter(|r| covered.contains(r.problem.as_str()))
        .collect();
    write_report(out, &selected, &ctx)?;
    let ok = j.rows.iter().filter(|r| r.success).count();
    eprintln!(
        "judged {} rows ({} successes) of {} into {} and {}",
        j.rows.len(),
        ok,
        peers.join(", "),
        csv_path.display(),
        out.join("REPORT.md").display()
    );
    Ok(())
}
