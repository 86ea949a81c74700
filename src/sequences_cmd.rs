//! `hqpbench sequences`: warm, hot and cold starts over the QP sequences of closed-loop runs.
//!
//! The chapter 3 controller (wbc-qp, (3.31)) builds one QP per tick of a closed-loop run, all
//! with one sparsity pattern. Two ways of running solvers over such sequences:
//!
//! - **replay**: the sequence is recorded once, by the closed loop over a reference solver (every
//!   tick, as `corpus generate --from-sim --every 1` keeps it), and written as a peers export
//!   (`OUT/sequence/`, format `hqpbench-peers/1`); every solver then solves the same QPs, read
//!   back from that export, in three modes: **cold** (a fresh setup every tick, no starting
//!   point), **hot** (one [`Runner`] over the sequence: each tick a numeric update of the setup,
//!   the solver keeping its symbolic work and factorisation structure, no starting point) and
//!   **warm** (the same, plus a warm start from the previous tick's solution when that tick was
//!   solved). `peers/run_sequence.py` runs the peers over the same export in the same modes
//!   and `--peers FILE` judges its lines with the suite's metrics ([`crate::judge::judge`]).
//! - **rollout**: each solver drives its own closed loop from the scenario's initial state, in
//!   the same three modes (cold through a wrapper that sets the solver up afresh every tick),
//!   so its own failures shape its own sequence. The first QP of a rollout is the replay's
//!   first QP (the initial state does not depend on the solver): checked for every run.
//!
//! Everything is written as it goes (`replay.csv`, `rollout.csv`, `rollout_runs.jsonl`) and a
//! rerun resumes: a solver's replay or a (solver, mode) rollout that is complete is skipped, an
//! incomplete one is run again. `REPORT.md` and the SVGs are written from the files at the end
//! ([`crate::sequences_report`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use dynamics::sample_models::thesis_humanoid;
use dynamics::Model;
use indicatif::ProgressBar;
use problems::control::{
    run_closed_loop, scenario, ContactModelKind, RunOptions, Scenario, WbcQpController,
    SCENARIO_NAMES,
};
use problems::corpus::Problem;
use problems::npz::read_peers_qp;
use solvers::{
    solver_by_name, Qp, Runner, Settings, Solution, Solver, SolverError, SolverOutput, Status,
    ToleranceProfile, WarmStart,
};

use crate::options::{parse_profile, parse_solvers, parse_time_limit};
use crate::options::{qp_solver_name, ContactModelArg, ResumableOut, SolveRunArgs};
use crate::output::{read_csv, write_csv, Appender};
use crate::peers_export::{export, Manifest};
use crate::problem_run::same_qp;
use crate::problem_run::Item;
use crate::sequences_rows::{ReplayRow, RolloutRow, RolloutRun, RunSpec, MODES};

#[derive(clap::Args)]
pub struct SequencesArgs {
    /// Scenario (ch3-0 … ch3-4, ch4-1 … ch4-4), run with the wbc-qp controller.
    #[arg(long, default_value = "ch3-1")]
    scenario: String,
    /// Ticks (1 ms each). Default 1500: ch3-1's push comes at 1 s.
    #[arg(long, default_value_t = 1500)]
    steps: usize,
    #[command(flatten)]
    run: SolveRunArgs,
    /// `replay`, `rollout`, `both`, or `report` (write the report from the files, solve nothing).
    #[arg(long, default_value = "both")]
    mode: Mode,
    /// The solver whose closed loop records the replayed sequence.
    #[arg(long, default_value = "clarabel", value_parser = qp_solver_name())]
    reference: String,
    /// Contact model of the simulator: unilateral or bilateral.
    #[arg(long, default_value = "unilateral")]
    contact_model: ContactModelArg,
    /// Solutions written by `peers/run_sequence.py` on `OUT/sequence`: judged into
    /// `peers_replay.csv` and the report.
    #[arg(long)]
    peers: Option<PathBuf>,
    #[command(flatten)]
    dir: ResumableOut,
}

/// What `hqpbench sequences` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Mode {
    /// Every solver on the recorded sequence.
    Replay,
    /// Each solver drives its own loop.
    Rollout,
    /// Replay, then rollout.
    Both,
    /// The report of what the files hold (and --peers judged), nothing solved.
    Report,
}

/// A solver that is set up afresh for every problem: its `update` always asks for a setup.
/// It makes the cold mode of a rollout out of the controller's one [`Runner`].
pub struct Fresh(pub Box<dyn Solver>);

impl Solver for Fresh {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        self.0.setup(qp, settings)
    }
    fn update(&mut self, _qp: &Qp) -> Result<(), SolverError> {
        Err(SolverError::PatternMismatch)
    }
    fn solve(&mut self, out: &mut SolverOutput) {
        self.0.solve(out)
    }
}

fn progress(len: usize, label: String) -> ProgressBar {
    crate::output::progress(len, &label, "steps")
}

/// The scenario, model and closed-loop options of a spec.
fn world(spec: &RunSpec) -> Result<(Model, Scenario, RunOptions), String> {
    if !SCENARIO_NAMES.contains(&spec.scenario.as_str()) {
        return Err(format!(
            "unknown scenario {:?} (expected one of {})",
            spec.scenario,
            SCENARIO_NAMES.join(", ")
        ));
    }
    let cm = ContactModelKind::from_name(&spec.contact_model).ok_or_else(|| {
        format!(
            "unknown contact model {:?} (expected unilateral or bilateral)",
            spec.contact_model
        )
    })?;
    let model = thesis_humanoid();
    let sc = scenario(&spec.scenario, &model).map_err(|e| e.to_string())?;
    Ok((model, sc, RunOptions::new(spec.steps, cm)))
}

/// The settings of every solve of a spec.
fn settings_of(spec: &RunSpec, warm: bool) -> Result<Settings, String> {
    let mut s = Settings::for_profile(parse_profile(&spec.tol)?)
        .with_time_limit(parse_time_limit(spec.time_limit_s)?);
    s.warm_start = warm;
    Ok(s)
}

/// Name of the exported QP of a tick.
pub fn tick_name(scenario: &str, tick: usize) -> String {
    format!("{scenario}-wbc-qp-t{tick:06}")
}

/// Records the reference solver's closed loop (every tick's QP) and writes it as a peers
/// export in `dir`. Returns the ticks recorded and a note (a fall, failed solves).
pub fn record_sequence(spec: &RunSpec, dir: &Path) -> Result<(usize, String), String> {
    let (model, sc, mut options) = world(spec)?;
    options.keep_every = Some(1);
    let mut controller = WbcQpController::new(
        &model,
        &spec.reference,
        settings_of(spec, true)?,
        Default::default(),
    )
    .map_err(|e| e.to_string())?;
    let bar = progress(
        spec.steps,
        format!("record {} wbc-qp {}", spec.scenario, spec.reference),
    );
    let mut items = Vec::new();
    let summary = run_closed_loop(&model, &sc, &mut controller, &options, &mut |rec, kept| {
        bar.set_position(rec.step as u64 + 1);
        if let Some(k) = kept {
            items.push(Item {
                name: tick_name(&spec.scenario, k.step),
                family: "wbc-qp".into(),
                class: "trajectory".into(),
                problem: k.instance.problem,
            });
        }
        Ok(())
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    if items.is_empty() {
        return Err("the reference run produced no QP".into());
    }
    let source = format!(
        "closed-loop sequence: {} with the wbc-qp controller over {} ({} profile, {} contacts), every tick",
        spec.scenario, spec.reference, spec.tol, spec.contact_model
    );
    export(&items, dir, &source)?;
    let mut note = format!(
        "{} of {} ticks recorded, {} failed solves of the reference",
        items.len(),
        spec.steps,
        summary.failed_solves
    );
    if summary.fell {
        note.push_str(&format!(
            "; the reference run fell at {:.3} s",
            summary.fell_at_s.unwrap_or(0.0)
        ));
    }
    Ok((items.len(), note))
}

/// Reads the recorded sequence back from its export, in tick order.
pub fn load_sequence(dir: &Path) -> Result<Vec<Qp>, String> {
    let m = Manifest::load(dir)?;
    m.problems
        .iter()
        .map(|e| read_peers_qp(&dir.join(&e.file)).map_err(|e| e.to_string()))
        .collect()
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn rel_diff(x: &[f64], cold: &[f64]) -> Option<f64> {
    if x.len() != cold.len() || x.is_empty() {
        return None;
    }
    let scale = cold.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let d = x
        .iter()
        .zip(cold)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    finite(d / scale)
}

fn replay_row(
    solver: &str,
    mode: &str,
    tick: usize,
    sol: &Solution,
    profile: ToleranceProfile,
    x_rel: Option<f64>,
) -> ReplayRow {
    ReplayRow {
        solver: solver.into(),
        mode: mode.into(),
        tick,
        status: sol.status.name().into(),
        success: profile.success(sol.status, &sol.metrics),
        iterations: sol.iterations,
        setup_us: us(sol.setup_time),
        solve_us: us(sol.solve_time),
        total_us: us(sol.setup_time + sol.solve_time),
        clock: crate::results::SUITE_CLOCK.into(),
        primal_residual: finite(sol.metrics.primal_residual),
        dual_residual: finite(sol.metrics.dual_residual),
        duality_gap: finite(sol.metrics.duality_gap),
        objective: finite(sol.metrics.objective),
        x_rel_diff_cold: x_rel,
    }
}

fn solve_or_error(runner: &mut Runner, qp: &Qp, warm: Option<&WarmStart>) -> Solution {
    runner
        .solve(qp, warm)
        .unwrap_or_else(|e| Solution::setup_error(&e))
}

/// Replays `seq` with one built-in solver in the three modes; `emit` gets every row as it is
/// made (cold, hot, warm for each tick in turn).
pub fn replay_solver(
    name: &str,
    seq: &[Qp],
    spec: &RunSpec,
    emit: &mut dyn FnMut(ReplayRow) -> Result<(), String>,
) -> Result<(), String> {
    let profile = parse_profile(&spec.tol)?;
    let cold_settings = settings_of(spec, false)?;
    let make = || solver_by_name(name).map_err(|e| e.to_string());
    let mut hot = Runner::new(make()?, cold_settings.clone());
    let mut warm = Runner::new(make()?, settings_of(spec, true)?);
    let mut start = WarmStart::default();
    let mut have_start = false;
    for (tick, qp) in seq.iter().enumerate() {
        let cold = solve_or_error(&mut Runner::new(make()?, cold_settings.clone()), qp, None);
        let h = solve_or_error(&mut hot, qp, None);
        let w = solve_or_error(&mut warm, qp, have_start.then_some(&start));
        let has_point = |s: &Solution| s.x.len() == qp.n() && s.status != Status::NumericalError;
        let diff = |s: &Solution| {
            (has_point(s) && has_point(&cold))
                .then(|| rel_diff(&s.x, &cold.x))
                .flatten()
        };
        emit(replay_row(name, "cold", tick, &cold, profile, None))?;
        emit(replay_row(name, "hot", tick, &h, profile, diff(&h)))?;
        emit(replay_row(name, "warm", tick, &w, profile, diff(&w)))?;
        have_start = w.status == Status::Solved && w.x.iter().all(|v| v.is_finite());
        if have_start {
            start.copy_from_solution(&w);
        }
    }
    Ok(())
}

/// Whether the solver uses a warm start handed to it (set up on `qp`, offered its own
/// solution of it).
pub fn uses_warm_start(name: &str, qp: &Qp, spec: &RunSpec) -> Result<bool, String> {
    let settings = settings_of(spec, true)?;
    let sol = solvers::solve_once(
        solver_by_name(name).map_err(|e| e.to_string())?,
        qp,
        &settings,
    )
    .map_err(|e| e.to_string())?;
    let mut s = solver_by_name(name).map_err(|e| e.to_string())?;
    s.setup(qp, &settings).map_err(|e| e.to_string())?;
    Ok(s.warm_start(&WarmStart::from_solution(&sol)))
}

/// One rollout: `solver` drives its own closed loop in `mode`; `emit` gets every tick's row.
/// `first` is the replay's first QP, against which the rollout's first is compared.
pub fn rollout(
    solver: &str,
    mode: &str,
    spec: &RunSpec,
    first: &Qp,
    emit: &mut dyn FnMut(RolloutRow) -> Result<(), String>,
    bar: &ProgressBar,
) -> Result<RolloutRun, String> {
    let (model, sc, mut options) = world(spec)?;
    // Keep the instance of tick 0 only.
    options.keep_every = Some(spec.steps + 1);
    let inner = solver_by_name(solver).map_err(|e| e.to_string())?;
    let (boxed, warm): (Box<dyn Solver>, bool) = match mode {
        "cold" => (Box::new(Fresh(inner)), false),
        "hot" => (inner, false),
        "warm" => (inner, true),
        other => return Err(format!("unknown mode {other:?}")),
    };
    let mut controller =
        WbcQpController::with_solver(&model, boxed, settings_of(spec, warm)?, Default::default());
    let mut matches = false;
    let summary = run_closed_loop(&model, &sc, &mut controller, &options, &mut |rec, kept| {
        bar.set_position(rec.step as u64 + 1);
        if let Some(k) = kept {
            matches = matches!(&k.instance.problem, Problem::Qp(qp) if same_qp(qp, first));
        }
        emit(RolloutRow {
            solver: solver.into(),
            mode: mode.into(),
            tick: rec.step,
            status: rec.status.name().into(),
            failed: rec.failed,
            iterations: rec.iterations,
            total_us: rec.solve_time_us,
            com_error: rec.com_error,
        })
        .map_err(problems::ProblemError::Invalid)
    })
    .map_err(|e| e.to_string())?;
    Ok(RolloutRun {
        solver: solver.into(),
        mode: mode.into(),
        steps_run: summary.steps_run,
        fell: summary.fell,
        fell_at_s: summary.fell_at_s,
        failed_solves: summary.failed_solves,
        longest_failure_streak: summary.longest_failure_streak,
        rms_com_error: summary.rms_com_error,
        first_qp_matches_replay: matches,
    })
}

fn load_spec(out: &Path) -> Result<Option<RunSpec>, String> {
    let path = out.join("sequences.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Runs `hqpbench sequences`.
pub fn run(args: SequencesArgs) -> Result<(), String> {
    let t0 = Instant::now();
    let (do_replay, do_rollout) = match args.mode {
        Mode::Replay => (true, false),
        Mode::Rollout => (false, true),
        Mode::Both => (true, true),
        // The report of what the files hold (and --peers judged), nothing solved.
        Mode::Report => (false, false),
    };
    if args.steps == 0 {
        return Err("--steps must be at least 1".into());
    }
    let solvers = parse_solvers(&args.run.solvers)?;
    parse_solvers(std::slice::from_ref(&args.reference))
        .map_err(|e| format!("--reference: {e}"))
        .and_then(|r| {
            if r.len() == 1 {
                Ok(())
            } else {
                Err("--reference takes one solver".into())
            }
        })?;
    let spec = RunSpec {
        scenario: args.scenario.clone(),
        steps: args.steps,
        tol: args.run.tol.0.name().to_string(),
        reference: args.reference.clone(),
        contact_model: args.contact_model.0.name().to_string(),
        time_limit_s: args.run.time_limit,
    };
    world(&spec)?;
    settings_of(&spec, false)?;
    let out = &args.dir.out;
    if args.dir.fresh && out.exists() {
        for f in [
            "sequences.json",
            "replay.csv",
            "rollout.csv",
            "rollout_runs.jsonl",
            "peers_replay.csv",
        ] {
            let _ = std::fs::remove_file(out.join(f));
        }
        let _ = std::fs::remove_dir_all(out.join("sequence"));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    match load_spec(out)? {
        Some(old) if old != spec => {
            return Err(format!(
                "{} holds a run with other arguments ({old:?}); give --fresh to start over",
                out.display()
            ))
        }
        Some(_) => {}
        None => {
            crate::output::write_json(&out.join("sequences.json"), &spec)?;
        }
    }
    let seq_dir = out.join("sequence");
    let note_path = out.join("sequence_note.txt");
    if !seq_dir.join(crate::peers_export::MANIFEST).exists() {
        let (ticks, note) = record_sequence(&spec, &seq_dir)?;
        crate::output::write_text(&note_path, &format!("{note}\n"))?;
        eprintln!("recorded {ticks} ticks into {}", seq_dir.display());
    }
    let seq = load_sequence(&seq_dir)?;
    if do_replay {
        replay_all(&solvers, &seq, &spec, out)?;
    }
    if do_rollout {
        rollout_all(&solvers, &seq[0], &spec, out)?;
    }
    if let Some(peers) = &args.peers {
        judge_peers(peers, &seq_dir, out)?;
    }
    crate::sequences_report::write(out, &spec, &seq, &uses_warm_start)?;
    eprintln!(
        "wrote {} in {:.1} s",
        out.join("REPORT.md").display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

fn replay_all(solvers: &[String], seq: &[Qp], spec: &RunSpec, out: &Path) -> Result<(), String> {
    let path = out.join("replay.csv");
    let rows: Vec<ReplayRow> = read_csv(&path)?;
    let complete =
        |s: &str| rows.iter().filter(|r| r.solver == s).count() == MODES.len() * seq.len();
    let done: Vec<String> = solvers.iter().filter(|s| complete(s)).cloned().collect();
    // Keep only the complete solvers' rows (an interrupted solver is replayed again).
    let kept: Vec<ReplayRow> = rows
        .into_iter()
        .filter(|r| done.contains(&r.solver) || !solvers.contains(&r.solver))
        .collect();
    write_csv(&path, &kept)?;
    let mut app = Appender::open(&path)?;
    for s in solvers.iter().filter(|s| !done.contains(s)) {
        let bar = progress(seq.len(), format!("replay {s}"));
        replay_solver(s, seq, spec, &mut |row| {
            if row.mode == "warm" {
                bar.inc(1);
            }
            app.push(&row)
        })?;
        bar.finish_and_clear();
        eprintln!("replayed {} ticks with {s}", seq.len());
    }
    Ok(())
}

fn rollout_all(solvers: &[String], first: &Qp, spec: &RunSpec, out: &Path) -> Result<(), String> {
    let runs_path = out.join("rollout_runs.jsonl");
    let rows_path = out.join("rollout.csv");
    let text = std::fs::read_to_string(&runs_path).unwrap_or_default();
    let runs: Vec<RolloutRun> = text
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    let finished = |s: &str, m: &str| runs.iter().any(|r| r.solver == s && r.mode == m);
    let rows: Vec<RolloutRow> = read_csv(&rows_path)?;
    let kept: Vec<RolloutRow> = rows
        .into_iter()
        .filter(|r| finished(&r.solver, &r.mode))
        .collect();
    write_csv(&rows_path, &kept)?;
    let runs_text: String = runs
        .iter()
        .map(crate::output::json_line)
        .collect::<Result<_, _>>()?;
    crate::output::write_text(&runs_path, &runs_text)?;
    let mut app = Appender::open(&rows_path)?;
    for s in solvers {
        for m in MODES {
            if finished(s, m) {
                continue;
            }
            let bar = progress(spec.steps, format!("rollout {s} {m}"));
            let run = rollout(s, m, spec, first, &mut |row| app.push(&row), &bar)?;
            bar.finish_and_clear();
            eprintln!(
                "rollout {s} {m}: {} steps{}, {} failed solves, first QP {}",
                run.steps_run,
                if run.fell { ", fell" } else { "" },
                run.failed_solves,
                if run.first_qp_matches_replay {
                    "= replay's"
                } else {
                    "DIFFERS from the replay's"
                }
            );
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&runs_path)
                .map_err(|e| format!("{}: {e}", runs_path.display()))?;
            f.write_all(crate::output::json_line(&run)?.as_bytes())
                .map_err(|e| format!("{}: {e}", runs_path.display()))?;
        }
    }
    Ok(())
}

/// Judges the peers' sequence solutions (`peers/run_sequence.py`; solver names `py-x/mode`)
/// with the suite's metrics into `peers_replay.csv`.
fn judge_peers(solutions: &Path, seq_dir: &Path, out: &Path) -> Result<(), String> {
    let manifest = Manifest::load(seq_dir)?;
    let tick_of: std::collections::HashMap<&str, usize> = manifest
        .problems
        .iter()
        .enumerate()
        .map(|(k, e)| (e.name.as_str(), k))
        .collect();
    let j = crate::judge::judge(solutions, seq_dir)?;
    let mut rows = Vec::new();
    for r in j.rows {
        let Some((solver, mode)) = r.solver.rsplit_once('/') else {
            return Err(format!(
                "{}: solver {:?} has no mode (expected py-name/cold, /hot or /warm)",
                solutions.display(),
                r.solver
            ));
        };
        if !MODES.contains(&mode) {
            return Err(format!(
                "{}: solver {:?}: unknown mode {mode:?}",
                solutions.display(),
                r.solver
            ));
        }
        let tick = tick_of[r.problem.as_str()];
        rows.push(ReplayRow {
            solver: solver.into(),
            mode: mode.into(),
            tick,
            status: r.status,
            success: r.success,
            iterations: r.iterations,
            setup_us: r.setup_time_s * 1e6,
            solve_us: r.solve_time_s * 1e6,
            total_us: r.runtime_s * 1e6,
            clock: r.clock,
            primal_residual: r.primal_residual,
            dual_residual: r.dual_residual,
            duality_gap: r.duality_gap,
            objective: r.objective,
            x_rel_diff_cold: None,
        });
    }
    rows.sort_by(|a, b| (&a.solver, &a.mode, a.tick).cmp(&(&b.solver, &b.mode, b.tick)));
    // Only (peer, mode) groups that cover the whole sequence (a run still going is left out).
    let mut counts: std::collections::HashMap<(String, String), usize> = Default::default();
    for r in &rows {
        *counts
            .entry((r.solver.clone(), r.mode.clone()))
            .or_default() += 1;
    }
    for ((s, m), c) in &counts {
        if *c != manifest.problems.len() {
            eprintln!(
                "warning: {s}/{m}: {c} of {} ticks in {}; left out",
                manifest.problems.len(),
                solutions.display()
            );
        }
    }
    rows.retain(|r| counts[&(r.solver.clone(), r.mode.clone())] == manifest.problems.len());
    // Each peer's version, as its lines give it.
    let mut versions = std::collections::BTreeMap::new();
    let text =
        std::fs::read_to_string(solutions).map_err(|e| format!("{}: {e}", solutions.display()))?;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
        if let (Some(s), Some(ver)) = (v["solver"].as_str(), v["version"].as_str()) {
            let name = s.rsplit_once('/').map_or(s, |p| p.0);
            versions.insert(name.to_string(), ver.to_string());
        }
    }
    crate::output::write_json(&out.join("peers_versions.json"), &versions)?;
    eprintln!("judged {} peer solves", rows.len());
    write_csv(&out.join("peers_replay.csv"), &rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use solvers::random::drifting_sequence;

    #[test]
    fn fresh_sets_up_for_every_problem() {
        let seq = drifting_sequence(6, 3, 1);
        let mut r = Runner::new(
            Box::new(Fresh(solver_by_name("dr-ipm").unwrap())),
            Settings::default(),
        );
        for qp in &seq {
            assert_eq!(r.solve(qp, None).unwrap().status, Status::Solved);
        }
        assert_eq!(r.setups(), 3);
    }

    #[test]
    fn same_qp_sees_one_changed_bit() {
        let seq = drifting_sequence(5, 2, 4);
        assert!(same_qp(&seq[0], &seq[0].clone()));
        assert!(!same_qp(&seq[0], &seq[1]));
    }

    #[test]
    fn relative_difference_is_scaled_by_the_cold_point() {
        assert_eq!(rel_diff(&[1.0, 102.0], &[1.0, 100.0]), Some(0.02));
        assert_eq!(rel_diff(&[0.5], &[0.25]), Some(0.25));
        assert_eq!(rel_diff(&[1.0], &[1.0, 2.0]), None);
    }
}
