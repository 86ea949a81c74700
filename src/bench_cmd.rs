//! `hqpbench bench`: a test set × solvers × tolerance profiles, written to `results.csv` as it
//! goes (and resumed from it), summarised in `REPORT.md`.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use solvers::maros::{self, Subset};
use solvers::{solver_by_name, Qp, Runner, Settings, ToleranceProfile, SOLVER_NAMES};

use crate::report::{write_report, ReportContext};
use crate::results::{done_keys, read_rows, ResultRow, ResultsWriter};
use crate::solve_cmd::{parse_profile, parse_time_limit};

/// Arguments of `hqpbench bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Test set: maros-meszaros or maros-meszaros-dense.
    #[arg(long, default_value = "maros-meszaros-dense")]
    set: String,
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
}

/// The repository's copy of the test set.
pub fn default_maros_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join("maros_meszaros")
}

fn split_list(s: &str) -> Vec<String> {
    s.split(',').map(|x| x.trim().to_string()).filter(|x| !x.is_empty()).collect()
}

/// Runs `hqpbench bench`.
pub fn run(args: BenchArgs) -> Result<(), String> {
    let (subset, title) = match args.set.as_str() {
        "maros-meszaros" => (Subset::All, "Maros–Meszaros test set"),
        "maros-meszaros-dense" => (Subset::Dense, "Maros–Meszaros dense subset"),
        other => return Err(format!("unknown test set {other:?} (expected maros-meszaros or maros-meszaros-dense)")),
    };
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
    let data = args.data.clone().unwrap_or_else(default_maros_dir);
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let csv_path = args.out.join("results.csv");
    if args.fresh && csv_path.exists() {
        std::fs::remove_file(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    }
    let (previous, bad) = read_rows(&csv_path)?;
    if bad > 0 {
        eprintln!("warning: {bad} unreadable row(s) in {} were skipped and will be rerun", csv_path.display());
    }
    let done = done_keys(&previous);

    // Load the problems of the set.
    let files = maros::problem_files(&data).map_err(|e| e.to_string())?;
    if files.is_empty() {
        return Err(format!("no .mat files in {}", data.display()));
    }
    let loading = ProgressBar::new(files.len() as u64).with_style(
        ProgressStyle::with_template("loading  {bar:40} {pos}/{len} {msg}").expect("valid template"),
    );
    let mut problems: Vec<(String, Qp)> = Vec::new();
    for f in &files {
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        loading.set_message(stem.clone());
        loading.inc(1);
        if only.as_ref().is_some_and(|o| !o.contains(&stem)) {
            continue;
        }
        match maros::load(f) {
            Ok(p) if subset.contains(&p.qp) => problems.push((p.name, p.qp)),
            Ok(_) => {}
            Err(e) => loading.println(format!("warning: skipping {}: {e}", f.display())),
        }
    }
    loading.finish_and_clear();
    if problems.is_empty() {
        return Err("no problem of the set was selected".into());
    }

    let total = problems.len() * solvers.len() * profiles.len();
    let bar = ProgressBar::new(total as u64).with_style(
        ProgressStyle::with_template("{elapsed_precise} {bar:40} {pos}/{len} {msg}").expect("valid template"),
    );
    let mut writer = ResultsWriter::open(&csv_path)?;
    let mut rows = previous;
    for (name, qp) in &problems {
        for s in &solvers {
            for &profile in &profiles {
                bar.set_message(format!("{name} {s} {}", profile.name()));
                let key = (name.clone(), s.clone(), profile.name().to_string());
                if done.contains(&key) {
                    bar.inc(1);
                    continue;
                }
                let solver = solver_by_name(s).map_err(|e| e.to_string())?;
                let settings = Settings::for_profile(profile).with_time_limit(time_limit);
                let sol = Runner::new(solver, settings).solve(qp, None);
                let row = ResultRow::new(name, s, profile, (qp.n(), qp.n_eq(), qp.n_ineq()), &sol);
                writer.write(&row)?;
                rows.push(row);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let notes = vec![
        format!("Problems: {} ({} of {} files in `{}`)", problems.len(), args.set, files.len(), data.display()),
        format!("Solvers: {}; profiles: {}", solvers.join(", "), profiles.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")),
        format!(
            "Command: `hqpbench bench --set {} --solvers {} --tol {} --time-limit {} --out {}`",
            args.set, args.solvers, args.tol, args.time_limit, args.out.display()
        ),
        format!("Machine: {} logical CPUs; release build; solvers run one at a time.", std::thread::available_parallelism().map_or(0, |n| n.get())),
    ];
    // The report covers the problems of this run only (the CSV may hold more).
    let names: std::collections::HashSet<&str> = problems.iter().map(|(n, _)| n.as_str()).collect();
    let selected: Vec<ResultRow> = rows.into_iter().filter(|r| names.contains(r.problem.as_str())).collect();
    write_report(
        &args.out,
        &selected,
        &ReportContext {
            title,
            time_limit_s: args.time_limit,
            solvers: &solvers,
            profiles: &profiles,
            notes: &notes,
        },
    )?;
    eprintln!("wrote {} and {}", csv_path.display(), args.out.join("REPORT.md").display());
    Ok(())
}
