//! `hqpbench bench`: a test set × solvers × tolerance profiles, written to `results.csv` as it
//! goes (and resumed from it), summarised in `REPORT.md`; or one deterministic slice of that
//! matrix (`--shard K/N`), several slices at once in local processes (`--jobs J`), and the merge
//! of slices (`bench merge`).

use std::panic::AssertUnwindSafe;
use std::path::Path;

use problems::corpus::Problem;
use solvers::hqp::HqpCascade;

use crate::bench_inflight::{self as inflight, InFlight};
use crate::bench_matrix::{finish, Csv};
use crate::bench_plan::{prepare, shard_cells, BenchAction, BenchArgs, Plan};
use crate::environment::Environment;
use crate::options::parse_time_limit;
use crate::problem_run::{run_item, settings as run_settings};
use crate::results::{done_keys, read_rows, ResultRow, ResultsWriter};
use crate::shard::{self, Manifest, ShardSpec};

/// Runs `hqpbench bench`.
pub fn run(args: BenchArgs) -> Result<(), String> {
    if let Some(BenchAction::Merge(m)) = &args.action {
        return crate::shard_merge::run(m);
    }
    if let Some(jobs) = args.jobs {
        return crate::shard_jobs::run(&args, jobs as usize);
    }
    let shard = args.shard.as_deref().map(ShardSpec::parse).transpose()?;
    let out = args.out()?.to_path_buf();
    let plan = prepare(&args)?;
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    match shard {
        None => {
            let cells: Vec<usize> = (0..plan.len()).collect();
            let rows = run_cells(&plan, &cells, &out, args.fresh)?;
            finish(
                &out,
                &plan.info,
                rows,
                Environment::current(),
                Vec::new(),
                Csv::AsWritten,
            )
        }
        Some(spec) => run_shard(&plan, spec, &out, args.fresh),
    }
}

/// Runs shard `spec` of the plan into `out` (its rows and shard.json), resuming a folder of the
/// same shard.
fn run_shard(plan: &Plan, spec: ShardSpec, out: &Path, fresh: bool) -> Result<(), String> {
    let (mine, mut manifest) = shard_cells(plan, spec);
    if !fresh && out.join(shard::MANIFEST_FILE).exists() {
        let old = Manifest::load(out)?;
        if old.shard != spec {
            return Err(format!(
                "{} holds shard {} of a run, not {spec}: use another --out, or --fresh to start it over",
                out.display(),
                old.shard
            ));
        }
        if let Some(d) = old.difference(&manifest) {
            return Err(format!(
                "{} holds shard {spec} of another matrix ({d}): use another --out, or --fresh to \
                 start it over",
                out.display()
            ));
        }
        manifest.environment = old.environment;
    }
    manifest.save(out)?;
    let rows = run_cells(plan, &mine, out, fresh)?;
    let done = done_keys(&rows);
    let missing = manifest.cells.iter().filter(|k| !done.contains(*k)).count();
    if missing > 0 {
        return Err(format!("shard {spec}: {missing} cell(s) have no row"));
    }
    eprintln!(
        "shard {spec}: {} of the matrix's {} cells (estimated {:.1} s of {:.1} s) in {}; \
         merge the {} shards' folders with `hqpbench bench merge DIR… --out DIR`",
        mine.len(),
        plan.len(),
        manifest.estimated_s,
        manifest.matrix_estimated_s,
        out.join("results.csv").display(),
        spec.count
    );
    Ok(())
}

/// Runs the cells `cells` (matrix indices, ascending) of the plan that `out/results.csv` does not
/// hold yet, appending each row as it is made; returns every row of the file. A cell whose
/// solver panics is recorded as a failure; a cell that killed the process before is retried
/// once, then recorded as a failure ([`inflight`]).
fn run_cells(
    plan: &Plan,
    cells: &[usize],
    out: &Path,
    fresh: bool,
) -> Result<Vec<ResultRow>, String> {
    let csv_path = out.join("results.csv");
    if fresh {
        if csv_path.exists() {
            std::fs::remove_file(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
        }
        inflight::clear(out)?;
    }
    let (previous, bad) = read_rows(&csv_path)?;
    if bad > 0 {
        eprintln!(
            "warning: {bad} unreadable row(s) in {} were skipped and will be rerun",
            csv_path.display()
        );
    }
    let done = done_keys(&previous);
    let left_by_crash = inflight::read(out);
    let time_limit = parse_time_limit(plan.info.time_limit_s)?;

    let bar = crate::output::progress(cells.len(), "bench", "solves");
    let mut writer = ResultsWriter::open(&csv_path)?;
    let mut rows = previous;
    let watchdog = plan
        .info
        .cell_timeout_s
        .map(|t| inflight::Watchdog::start(out, t, plan.info.time_limit_s));
    // The reference cascade of an HQP, once per instance and outside every solver's timing.
    let mut reference = None;
    for &c in cells {
        let (i, solver, profile) = plan.cell(c);
        let item = &plan.items[i];
        let key = plan.key(c);
        if done.contains(&key) {
            bar.inc(1);
            continue;
        }
        bar.set_message(format!("{} {solver} {}", item.name, profile.name()));
        let outcome = match inflight::decide(left_by_crash.as_ref(), &key) {
            inflight::Decision::Record(recorded) => {
                // (suspend, not println: a hidden bar, as in a log file, prints nothing)
                bar.suspend(|| {
                    eprintln!(
                        "warning: {} {solver} {}: {}",
                        item.name,
                        profile.name(),
                        recorded.message.as_deref().unwrap_or_default()
                    )
                });
                *recorded
            }
            inflight::Decision::Run(attempt) => {
                let marker = InFlight {
                    problem: key.0.clone(),
                    solver: key.1.clone(),
                    profile: key.2.clone(),
                    attempt,
                    cause: None,
                    timed_out: false,
                    elapsed_s: None,
                };
                inflight::write(out, &marker)?;
                if let Some(w) = &watchdog {
                    w.begin(&marker);
                }
                // A panic in a solver is that cell's failure, not the run's end.
                let ran = std::panic::catch_unwind(AssertUnwindSafe(|| {
                    if let Problem::Hqp(h) = &item.problem {
                        if !matches!(&reference, Some((j, _)) if *j == i) {
                            reference = Some((i, HqpCascade::reference().solve(h)));
                        }
                    }
                    run_item(
                        item,
                        solver,
                        profile,
                        run_settings(profile, Some(time_limit)),
                        reference.as_ref().map(|(_, r)| r),
                    )
                }));
                if let Some(w) = &watchdog {
                    w.end();
                }
                match ran {
                    Ok(outcome) => outcome?,
                    Err(payload) => {
                        reference = None;
                        let what = payload
                            .downcast_ref::<&str>()
                            .map(|s| s.to_string())
                            .or_else(|| payload.downcast_ref::<String>().cloned())
                            .unwrap_or_else(|| "no message".into());
                        inflight::failed(
                            solvers::Status::NumericalError,
                            format!("the solver panicked ({what}); recorded as a failure"),
                            Default::default(),
                        )
                    }
                }
            }
        };
        let row = ResultRow::new(item, solver, profile, &outcome);
        writer.write(&row)?;
        rows.push(row);
        inflight::clear(out)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(rows)
}
