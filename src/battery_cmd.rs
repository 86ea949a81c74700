//! `hqpbench battery`: a robustness battery of seeded random QPs ([`crate::battery_gen`]),
//! every built-in solver on each, judged against the peers' consensus.
//!
//! Steps: the built-in solvers solve every problem (rows appended to `OUT/battery.csv` as they
//! go; a rerun skips the (problem, solver) pairs already there); `--export DIR` writes the
//! problems for the peers harness (`peers/run_peers.py DIR --profiles <tol> …`), and
//! `--peers SOLUTIONS` judges its lines with the suite's metrics ([`crate::judge::judge`]) into
//! `OUT/peers.csv`. `OUT/REPORT.md` is written from the two files.
//!
//! **Consensus** of a problem, from the peers that solved it (their statuses and the suite's
//! judgement of their points at the profile):
//! - `solved` when at least two peers succeed (status solved, the three metrics within the
//!   tolerance) and all the succeeding peers' objectives agree:
//!   |f_i − f_j| ≤ 10⁻⁵ · max(1, |f_i|, |f_j|); the reference objective f* is their median;
//! - `primal_infeasible` (`dual_infeasible`) when no peer succeeds, at least two peers report
//!   that status and more report it than the other infeasibility;
//! - otherwise undecided, and the problem is left out of the comparison.
//!
//! A built-in solver **agrees** with a `solved` consensus when it succeeds and its objective is
//! within the same tolerance of f*, with an infeasible consensus when it reports that status.
//! A **wrong infeasibility claim** is a primal or dual infeasible status where the consensus is
//! `solved` or the other infeasibility; a **wrong "solved" claim** is status `solved` where the
//! suite's metrics are outside the tolerance (on any problem) or where the consensus is
//! infeasible. A **panic** is a solver panic the [`solvers::Runner`] caught.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

use problems::corpus::Problem;
use solvers::{solve_once, solver_by_name, Settings, Solution, Status, ToleranceProfile};

use crate::battery_gen::{battery_qp, BatteryQp};
use crate::battery_judge::BatteryRow;
use crate::options::{parse_solvers, parse_time_limit};
use crate::options::{ResumableOut, SolveRunArgs};
use crate::output::{read_csv, write_csv, Appender};
use crate::peers_export::export;
use crate::problem_run::Item;

#[derive(clap::Args)]
pub struct BatteryArgs {
    /// Problems.
    #[arg(long, default_value_t = 10_000)]
    count: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    run: SolveRunArgs,
    /// Write the problems for the peers harness into this folder.
    #[arg(long)]
    export: Option<PathBuf>,
    /// Solutions of `peers/run_peers.py` on the `--export` folder: judged into `OUT/peers.csv`.
    #[arg(long, requires = "export")]
    peers: Option<PathBuf>,
    #[command(flatten)]
    dir: ResumableOut,
}

fn status_name(s: Status) -> String {
    s.name().to_string()
}

fn row_of(b: &BatteryQp, solver: &str, sol: &Solution, profile: ToleranceProfile) -> BatteryRow {
    let message = sol.message.clone().unwrap_or_default();
    BatteryRow {
        problem: b.name.clone(),
        class: b.class.into(),
        expected: status_name(b.expected),
        solver: solver.into(),
        status: status_name(sol.status),
        success: profile.success(sol.status, &sol.metrics),
        objective: (!sol.x.is_empty())
            .then_some(sol.metrics.objective)
            .filter(|o| o.is_finite()),
        iterations: sol.iterations,
        total_us: (sol.setup_time + sol.solve_time).as_secs_f64() * 1e6,
        panicked: message.contains("panicked"),
        message,
    }
}

/// Solves problem `b` with `solver`; a setup error is a row with its message, a panic anywhere
/// (the runner catches the solver's) a `numerical_error` row marked as a panic.
pub fn solve_row(
    b: &BatteryQp,
    solver: &str,
    settings: &Settings,
    profile: ToleranceProfile,
) -> BatteryRow {
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let s = solver_by_name(solver).map_err(|e| e.to_string())?;
        solve_once(s, &b.qp, settings).map_err(|e| e.to_string())
    }));
    match run {
        Ok(Ok(sol)) => row_of(b, solver, &sol, profile),
        Ok(Err(e)) => BatteryRow {
            problem: b.name.clone(),
            class: b.class.into(),
            expected: status_name(b.expected),
            solver: solver.into(),
            status: status_name(Status::NumericalError),
            success: false,
            objective: None,
            iterations: 0,
            total_us: 0.0,
            panicked: e.contains("panicked"),
            message: e,
        },
        Err(_) => BatteryRow {
            problem: b.name.clone(),
            class: b.class.into(),
            expected: status_name(b.expected),
            solver: solver.into(),
            status: status_name(Status::NumericalError),
            success: false,
            objective: None,
            iterations: 0,
            total_us: 0.0,
            panicked: true,
            message: "panicked outside the solver's calls".into(),
        },
    }
}

/// Runs `hqpbench battery`.
pub fn run(args: BatteryArgs) -> Result<(), String> {
    let t0 = Instant::now();
    if args.count == 0 {
        return Err("--count must be at least 1".into());
    }
    let solvers = parse_solvers(&args.run.solvers)?;
    let profile = args.run.tol.0;
    let settings =
        Settings::for_profile(profile).with_time_limit(parse_time_limit(args.run.time_limit)?);
    let out = &args.dir.out;
    if args.dir.fresh {
        for f in ["battery.csv", "peers.csv", "battery.json"] {
            let _ = std::fs::remove_file(out.join(f));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let spec = serde_json::json!({"count": args.count, "seed": args.seed, "tol": profile.name(),
                                  "time_limit_s": args.run.time_limit});
    let spec_path = out.join("battery.json");
    if let Ok(text) = std::fs::read_to_string(&spec_path) {
        let old: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        if old != spec {
            return Err(format!(
                "{} holds a battery with other arguments ({old}); give --fresh to start over",
                out.display()
            ));
        }
    } else {
        crate::output::write_text(&spec_path, &(spec.to_string() + "\n"))?;
    }
    let problems: Vec<BatteryQp> = (0..args.count)
        .map(|k| battery_qp(args.seed, k))
        .collect::<Result<_, _>>()?;

    // The built-in solvers, resuming.
    let path = out.join("battery.csv");
    let old: Vec<BatteryRow> = read_csv(&path)?;
    let done: HashSet<(String, String)> = old
        .iter()
        .map(|r| (r.problem.clone(), r.solver.clone()))
        .collect();
    write_csv(&path, &old)?;
    let mut app = Appender::open(&path)?;
    let todo = problems.len() * solvers.len() - done.len().min(problems.len() * solvers.len());
    let bar = crate::output::progress(todo, "battery", "solves");
    let mut solved_now = 0;
    for b in &problems {
        for s in &solvers {
            if done.contains(&(b.name.clone(), s.clone())) {
                continue;
            }
            bar.set_message(format!("{} {s}", b.name));
            app.push(&solve_row(b, s, &settings, profile))?;
            bar.inc(1);
            solved_now += 1;
        }
    }
    bar.finish_and_clear();
    eprintln!(
        "battery: {solved_now} solves now, {} already in {}, {:.1} s",
        done.len(),
        path.display(),
        t0.elapsed().as_secs_f64()
    );

    if let Some(dir) = &args.export {
        if !dir.join(crate::peers_export::MANIFEST).exists() {
            let items: Vec<Item> = problems
                .iter()
                .map(|b| Item {
                    name: b.name.clone(),
                    family: "battery".into(),
                    class: b.class.into(),
                    problem: Problem::Qp(b.qp.clone()),
                })
                .collect();
            export(
                &items,
                dir,
                &format!(
                    "robustness battery, seed {}, {} problems",
                    args.seed, args.count
                ),
            )?;
            eprintln!("exported {} problems to {}", items.len(), dir.display());
        }
        if let Some(sol) = &args.peers {
            judge_peers(sol, dir, &problems, out)?;
        }
    }
    crate::battery_report::write(
        out,
        &problems,
        profile.name(),
        args.seed,
        args.run.time_limit,
    )?;
    eprintln!(
        "wrote {} in {:.1} s",
        out.join("REPORT.md").display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

fn judge_peers(
    solutions: &Path,
    export_dir: &Path,
    problems: &[BatteryQp],
    out: &Path,
) -> Result<(), String> {
    let by_name: HashMap<&str, &BatteryQp> =
        problems.iter().map(|b| (b.name.as_str(), b)).collect();
    let j = crate::judge::judge(solutions, export_dir)?;
    let mut rows = Vec::new();
    let mut versions = BTreeMap::new();
    for r in j.rows {
        let Some(b) = by_name.get(r.problem.as_str()) else {
            return Err(format!(
                "{}: problem {} is not in this battery",
                solutions.display(),
                r.problem
            ));
        };
        versions.insert(r.solver.clone(), r.version.clone());
        rows.push(BatteryRow {
            problem: r.problem.clone(),
            class: b.class.into(),
            expected: status_name(b.expected),
            solver: r.solver,
            status: r.status,
            success: r.success,
            objective: r.objective,
            iterations: r.iterations,
            total_us: r.runtime_s * 1e6,
            panicked: false,
            message: r.message,
        });
    }
    eprintln!("judged {} peer solves", rows.len());
    crate::output::write_json(&out.join("peers_versions.json"), &versions)?;
    write_csv(&out.join("peers.csv"), &rows)
}
