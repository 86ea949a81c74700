//! `hqpbench bench`: a test set × solvers × tolerance profiles, written to `results.csv` as it
//! goes (and resumed from it), summarised in `REPORT.md`.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use problems::corpus::{self, Instance, Problem};
use solvers::hqp::HqpCascade;
use solvers::maros::{self, Subset};
use solvers::{solver_by_name, ToleranceProfile, SOLVER_NAMES};

use crate::problem_run::{item_of, run_item, settings as run_settings, Item};

use crate::environment::Environment;
use crate::report::{display_path, write_report, ReportContext};
use crate::results::{done_keys, read_rows, ResultRow, ResultsWriter};
use crate::solve_cmd::{parse_profile, parse_time_limit};

/// Arguments of `hqpbench bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Test set: maros-meszaros or maros-meszaros-dense.
    #[arg(
        long,
        default_value = "maros-meszaros-dense",
        conflicts_with = "corpus"
    )]
    set: String,
    /// A corpus folder (from `hqpbench corpus generate`) instead of a test set; HQP instances run
    /// through the cascade over each solver.
    #[arg(long)]
    corpus: Option<PathBuf>,
    /// Comma-separated solver names.
    #[arg(long, default_value = "dr-ipm,clarabel,osqp")]
    solvers: String,
    /// Comma-separated tolerance profiles.
    #[arg(long, default_value = "high,mid,low,default")]
    tol: String,
    /// Output folder (results.csv, REPORT.md, SVG plots).
    #[arg(long)]
    out: PathBuf,
    /// Folder of the Maros–Meszaros .mat files (default: the copy in this repository).
    #[arg(long)]
    data: Option<PathBuf>,
    /// Time limit of each solve, in seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Only these problems (comma-separated names).
    #[arg(long)]
    problems: Option<String>,
    /// Ignore and replace an existing results.csv instead of resuming it.
    #[arg(long)]
    fresh: bool,
    /// Published qpbenchmark results to show beside the suite's, per profile: a qpbenchmark
    /// results CSV (its report `.md` of the same stem beside it gives the run's machine and
    /// versions) or a qpbenchmark report `.md`.
    #[arg(long)]
    qpbenchmark: Option<PathBuf>,
}

/// The repository's copy of the test set.
pub fn default_maros_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join("maros_meszaros")
}

fn split_list(s: &str) -> Vec<String> {
    s.split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect()
}

/// The subset and title of a test-set name.
pub fn parse_set(set: &str) -> Result<(Subset, &'static str), String> {
    match set {
        "maros-meszaros" => Ok((Subset::All, "Maros–Meszaros test set")),
        "maros-meszaros-dense" => Ok((Subset::Dense, "Maros–Meszaros dense subset")),
        other => Err(format!(
            "unknown test set {other:?} (expected maros-meszaros or maros-meszaros-dense)"
        )),
    }
}

/// Loads the items of a Maros–Meszaros subset.
pub fn test_set_items(
    data: &Path,
    subset: Subset,
    only: Option<&Vec<String>>,
) -> Result<(Vec<Item>, usize), String> {
    let files = maros::problem_files(data).map_err(|e| e.to_string())?;
    if files.is_empty() {
        return Err(format!("no .mat files in {}", data.display()));
    }
    let loading = ProgressBar::new(files.len() as u64).with_style(
        ProgressStyle::with_template("loading  {bar:40} {pos}/{len} {msg}")
            .expect("valid template"),
    );
    let mut items = Vec::new();
    for f in &files {
        let stem = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        loading.set_message(stem.clone());
        loading.inc(1);
        if only.is_some_and(|o| !o.contains(&stem)) {
            continue;
        }
        match maros::load(f) {
            Ok(p) if subset.contains(&p.qp) => items.push(Item {
                name: p.name,
                family: "maros-meszaros".into(),
                class: String::new(),
                problem: Problem::Qp(p.qp),
            }),
            Ok(_) => {}
            Err(e) => loading.println(format!("warning: skipping {}: {e}", f.display())),
        }
    }
    loading.finish_and_clear();
    Ok((items, files.len()))
}

/// Loads the items of a corpus folder (a damaged instance is reported and skipped).
pub fn corpus_items(dir: &Path, only: Option<&Vec<String>>) -> Result<(Vec<Item>, usize), String> {
    let paths = corpus::instance_paths(dir).map_err(|e| e.to_string())?;
    let mut items = Vec::new();
    for p in &paths {
        match Instance::load(p) {
            Ok(inst) if only.is_none_or(|o| o.contains(&inst.id)) => items.push(item_of(inst)),
            Ok(_) => {}
            Err(e) => eprintln!("warning: skipping {e}"),
        }
    }
    Ok((items, paths.len()))
}

/// Runs `hqpbench bench`.
pub fn run(args: BenchArgs) -> Result<(), String> {
    let (subset, title) = parse_set(&args.set)?;
    if let Some(q) = &args.qpbenchmark {
        // Read it now, so a wrong file fails before the run rather than in the report.
        crate::qpbenchmark::Published::load(&q.to_string_lossy())?;
    }
    let solvers = split_list(&args.solvers);
    if solvers.is_empty() {
        return Err("no solver given".into());
    }
    for s in &solvers {
        solver_by_name(s).map_err(|e| format!("{e} (known: {})", SOLVER_NAMES.join(", ")))?;
    }
    let profiles: Vec<ToleranceProfile> = split_list(&args.tol)
        .iter()
        .map(|p| parse_profile(p))
        .collect::<Result<_, _>>()?;
    let time_limit = parse_time_limit(args.time_limit)?;
    let only: Option<Vec<String>> = args.problems.as_deref().map(split_list);
    let (items, available, source) = match &args.corpus {
        Some(dir) => {
            let (items, n) = corpus_items(dir, only.as_ref())?;
            (items, n, format!("corpus `{}`", display_path(dir)))
        }
        None => {
            let data = args.data.clone().unwrap_or_else(default_maros_dir);
            let (items, n) = test_set_items(&data, subset, only.as_ref())?;
            (
                items,
                n,
                format!("{} of `{}`", args.set, display_path(&data)),
            )
        }
    };
    if items.is_empty() {
        return Err("no problem was selected".into());
    }
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let csv_path = args.out.join("results.csv");
    if args.fresh && csv_path.exists() {
        std::fs::remove_file(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    }
    let (previous, bad) = read_rows(&csv_path)?;
    if bad > 0 {
        eprintln!(
            "warning: {bad} unreadable row(s) in {} were skipped and will be rerun",
            csv_path.display()
        );
    }
    let done = done_keys(&previous);

    let total = items.len() * solvers.len() * profiles.len();
    let bar = ProgressBar::new(total as u64).with_style(
        ProgressStyle::with_template("{elapsed_precise} {bar:40} {pos}/{len} {msg}")
            .expect("valid template"),
    );
    let mut writer = ResultsWriter::open(&csv_path)?;
    let mut rows = previous;
    for item in &items {
        // The reference cascade of an HQP, once per instance and outside every solver's timing.
        let mut reference = None;
        for s in &solvers {
            for &profile in &profiles {
                bar.set_message(format!("{} {s} {}", item.name, profile.name()));
                let key = (item.name.clone(), s.clone(), profile.name().to_string());
                if done.contains(&key) {
                    bar.inc(1);
                    continue;
                }
                if let (Problem::Hqp(h), None) = (&item.problem, &reference) {
                    reference = Some(HqpCascade::reference().solve(h));
                }
                let outcome = run_item(
                    item,
                    s,
                    profile,
                    run_settings(profile, Some(time_limit)),
                    reference.as_ref(),
                )?;
                let row = ResultRow::new(item, s, profile, &outcome);
                writer.write(&row)?;
                rows.push(row);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let notes = vec![
        format!(
            "Problems: {} ({source}, {available} available)",
            items.len()
        ),
        format!(
            "Solvers: {}; profiles: {}",
            solvers.join(", "),
            profiles
                .iter()
                .map(|p| p.name())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        format!(
            "Command: `hqpbench bench {} --solvers {} --tol {} --time-limit {} --out {}`",
            match &args.corpus {
                Some(d) => format!("--corpus {}", display_path(d)),
                None => format!("--set {}", args.set),
            },
            args.solvers,
            args.tol,
            args.time_limit,
            display_path(&args.out)
        ),
    ];
    // The report covers the problems of this run only (the CSV may hold more).
    let names: std::collections::HashSet<&str> = items.iter().map(|i| i.name.as_str()).collect();
    let selected: Vec<ResultRow> = rows
        .into_iter()
        .filter(|r| names.contains(r.problem.as_str()))
        .collect();
    let mut problem_names: Vec<String> = items.iter().map(|i| i.name.clone()).collect();
    problem_names.sort();
    // Peers judged into a resumed folder stay in its report while their rows are there.
    let mut solvers = solvers;
    let mut peers = Vec::new();
    if let Ok(Some(previous)) = ReportContext::load(&args.out) {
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
            peers.push(crate::report::PeerRun {
                solvers: kept,
                ..run
            });
        }
    }
    write_report(
        &args.out,
        &selected,
        &ReportContext {
            title: if args.corpus.is_some() {
                "hqpbench corpus".into()
            } else {
                title.into()
            },
            time_limit_s: args.time_limit,
            solvers,
            profiles,
            notes,
            problems: problem_names,
            environment: Environment::current(),
            peers,
            qpbenchmark: args
                .qpbenchmark
                .as_ref()
                .map(|q| q.to_string_lossy().into_owned()),
        },
    )?;
    eprintln!(
        "wrote {} and {}",
        csv_path.display(),
        args.out.join("REPORT.md").display()
    );
    Ok(())
}
