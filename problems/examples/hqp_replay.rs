//! Replays a recorded sequence of HQP instances (`hqpbench corpus generate --from-sim SCENARIO
//! --family wbc-hqp --every 1`) through one HQP method in order, hot-started from tick to tick
//! as in the closed loop — or of QP instances (`--family wbc-qp`) through one solver, each
//! tick warm-started from the last solved one as the wbc-qp controller does (`Settings::warm_start` on, as
//! `hqpbench sim` sets it) — and prints the per-tick solve time of the fastest of several passes
//! (median, mean, p99 over the ticks, in µs) — for comparing two builds of a method on the same
//! ticks without the simulator's share of a closed-loop run, which a shared machine makes noisy.
//!
//! ```text
//! cargo run --release -p hqp-problems --example hqp_replay -- [--method hqp-ns] [--passes 5] [--levels] FILE.json…
//! ```
//!
//! `--levels` also prints, per level, the mean setup and solve time per tick that the method
//! reports for it, and its mean iterations (the rest of a tick is the method's own work between
//! levels, e.g. hqp-ns's null-space updates).
//!
//! `--method` names an HQP method (default hqp-ns) or, for QP instances, a solver (default
//! active-set-dual). The files are solved in the order given (sort them by tick). Every pass starts from a new
//! method, so that each pass sees the same hot starts.
//!
//! `--ab JSON JSON` (QP sequences) compares two configurations of active-set-dual
//! (`DualActiveSetSettings` as JSON, e.g. `'{}' '{"refactor_after_steps": 12}'`) or, with
//! `--method dr-ipm`, of dr-ipm (`IpmSettings`, e.g. `'{}' '{"carry_gmres": false}'`) tick by
//! tick.
//!
//! `--cold` solves every tick from a new solver (or HQP method), without a warm start: setup
//! and solve timed together, as the corpus benchmark times a cold solve.
//!
//! `--dump FILE` (QP sequences) writes the fastest pass's ticks as CSV: time, iterations,
//! whether solved.
//!
//! For QP sequences the ticks the first pass did not solve are listed with their status,
//! residuals and message, and with the duality gap of the returned point recomputed in
//! double-double (and the sum of its terms' magnitudes): a gap the f64 evaluation reports but
//! the point does not have would show there.

use std::time::Instant;

use problems::corpus::{Instance, Problem};
use solvers::hqp::{HqpCascade, HqpSolution};
use solvers::{
    duality_gap_extended, solver_by_name, DrIpm, DualActiveSetSettings, DualActiveSetSolver,
    IpmSettings, Qp, Runner, Settings, Solution, Status, ToleranceProfile, WarmStart,
};

fn main() {
    // The suite's allocator policy for timed runs (solvers::memory).
    solvers::memory::hold_freed_memory();
    let mut method = None;
    let mut passes = 5usize;
    let mut per_level = false;
    let mut cold = false;
    let mut dump = None;
    let mut ab: Option<(String, String)> = None;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--method" => method = Some(args.next().expect("--method needs a name")),
            "--levels" => per_level = true,
            "--cold" => cold = true,
            "--dump" => dump = Some(args.next().expect("--dump needs a file")),
            "--ab" => {
                let a = args.next().expect("--ab needs two settings");
                let b = args.next().expect("--ab needs two settings");
                ab = Some((a, b));
            }
            "--passes" => {
                passes = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .expect("--passes needs a number")
            }
            _ => files.push(a),
        }
    }
    let problems: Vec<_> = files
        .iter()
        .map(|f| {
            Instance::load(std::path::Path::new(f))
                .expect("a corpus instance")
                .problem
        })
        .collect();
    assert!(!problems.is_empty(), "no instances given");
    let mut settings = Settings::for_profile(ToleranceProfile::Mid);
    // As the closed loop sets it (`hqpbench sim` without --cold): the Runner hands the last solved
    // tick's point to the solver only then (active-set-dual also keeps its own last factors).
    settings.warm_start = !cold;
    if let Problem::Qp(_) = &problems[0] {
        let qps: Vec<Qp> = problems
            .into_iter()
            .map(|p| match p {
                Problem::Qp(q) => q,
                Problem::Hqp(_) => panic!("the files mix QP and HQP instances"),
            })
            .collect();
        if let Some((a, b)) = ab {
            let method = method.unwrap_or_else(|| "active-set-dual".to_string());
            return replay_ab(&method, &qps, &a, &b, passes, settings, cold);
        }
        let method = method.unwrap_or_else(|| "active-set-dual".to_string());
        return replay_qps(&method, &qps, passes, settings, dump.as_deref(), cold);
    }
    let hqps: Vec<_> = problems
        .into_iter()
        .map(|p| match p {
            Problem::Hqp(h) => h,
            Problem::Qp(_) => panic!("the files mix QP and HQP instances"),
        })
        .collect();
    let method = method.unwrap_or_else(|| "hqp-ns".to_string());
    let mut best: Option<Vec<f64>> = None;
    // Per level of the fastest pass: summed setup and solve time (µs) and iterations.
    let mut best_levels: Vec<(String, f64, f64, usize)> = Vec::new();
    let mut failed = 0;
    for _ in 0..passes {
        let mut cascade = HqpCascade::new(&method, settings.clone()).expect("an HQP method");
        let mut sol = HqpSolution::empty();
        let mut times = Vec::with_capacity(hqps.len());
        let mut levels: Vec<(String, f64, f64, usize)> = Vec::new();
        failed = 0;
        for h in &hqps {
            let start = Instant::now();
            if cold {
                cascade = HqpCascade::new(&method, settings.clone()).expect("an HQP method");
            }
            cascade.solve_into(h, &mut sol);
            times.push(start.elapsed().as_secs_f64() * 1e6);
            for (k, l) in sol.levels.iter().enumerate() {
                if levels.len() <= k {
                    levels.push((l.name.clone(), 0.0, 0.0, 0));
                }
                levels[k].1 += l.setup_time.as_secs_f64() * 1e6;
                levels[k].2 += l.solve_time.as_secs_f64() * 1e6;
                levels[k].3 += l.iterations as usize;
            }
            if sol.status != Status::Solved {
                failed += 1;
            }
        }
        let total: f64 = times.iter().sum();
        if best.as_ref().is_none_or(|b| total < b.iter().sum::<f64>()) {
            best = Some(times);
            best_levels = levels;
        }
    }
    print_times(&method, best.expect("at least one pass"), failed, passes);
    if per_level {
        let ticks = hqps.len() as f64;
        for (name, setup, solve, iterations) in &best_levels {
            println!(
                "  {name}: setup {:.1} µs, solve {:.1} µs, {:.2} iterations per tick",
                setup / ticks,
                solve / ticks,
                *iterations as f64 / ticks
            );
        }
    }
}

/// Two configurations of `method`, active-set-dual or dr-ipm (`DualActiveSetSettings` or
/// `IpmSettings` as JSON, the fields not given at their defaults) over the same ticks,
/// alternating tick by tick (and which goes first), each tick's fastest of the passes kept: on
/// a shared machine whose speed drifts over minutes, a comparison within each tick. `cold`:
/// every tick from a new solver.
fn replay_ab(
    method: &str,
    qps: &[Qp],
    a: &str,
    b: &str,
    passes: usize,
    settings: Settings,
    cold: bool,
) {
    let make = |j: &str| -> Box<dyn solvers::Solver> {
        match method {
            "dr-ipm" => Box::new(DrIpm::new(
                serde_json::from_str::<IpmSettings>(j).expect("IpmSettings as JSON"),
            )),
            "active-set-dual" | "active-set" => Box::new(DualActiveSetSolver::new(
                serde_json::from_str::<DualActiveSetSettings>(j)
                    .expect("DualActiveSetSettings as JSON"),
            )),
            other => {
                panic!("--ab compares configurations of active-set-dual or dr-ipm, not {other}")
            }
        }
    };
    let mut iterations = [0u64; 2];
    let mut best = [
        vec![f64::INFINITY; qps.len()],
        vec![f64::INFINITY; qps.len()],
    ];
    let mut failed = [0usize; 2];
    for _ in 0..passes {
        iterations = [0; 2];
        let mut runners = [a, b].map(|c| {
            (
                Runner::new(make(c), settings.clone()),
                Solution::empty(),
                WarmStart::default(),
                false,
            )
        });
        failed = [0; 2];
        for (tick, qp) in qps.iter().enumerate() {
            for i in [tick % 2, 1 - tick % 2] {
                let (runner, sol, warm, has_warm) = &mut runners[i];
                let start = Instant::now();
                if cold {
                    *runner = Runner::new(make([a, b][i]), settings.clone());
                    *has_warm = false;
                }
                let ok = runner
                    .solve_into(qp, has_warm.then_some(&*warm), sol)
                    .is_ok()
                    && sol.status == Status::Solved;
                best[i][tick] = best[i][tick].min(start.elapsed().as_secs_f64() * 1e6);
                iterations[i] += u64::from(sol.iterations);
                if ok {
                    warm.copy_from_solution(sol);
                } else {
                    failed[i] += 1;
                }
                *has_warm = ok;
            }
        }
    }
    let mut means = [0.0; 2];
    for (i, (t, j)) in best.iter().zip([a, b]).enumerate() {
        let mut sorted = t.clone();
        sorted.sort_by(f64::total_cmp);
        let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
        means[i] = sorted.iter().sum::<f64>() / sorted.len() as f64;
        println!(
            "{j}: {} ticks, {} not solved, {} iterations; each tick's fastest of {passes} passes: median {:.1} µs, mean {:.1} µs, p99 {:.1} µs, {} ticks > 500 µs",
            t.len(),
            failed[i],
            iterations[i],
            at(0.5),
            means[i],
            at(0.99),
            sorted.iter().filter(|&&v| v > 500.0).count()
        );
    }
    println!(
        "  mean of the second / the first: {:.3}",
        means[1] / means[0]
    );
}

/// Prints the median, mean and p99 of one pass's per-tick times.
fn print_times(method: &str, mut t: Vec<f64>, failed: usize, passes: usize) {
    let mean = t.iter().sum::<f64>() / t.len() as f64;
    t.sort_by(f64::total_cmp);
    let at = |q: f64| t[((t.len() - 1) as f64 * q).round() as usize];
    println!(
        "{method}: {} ticks, {failed} not solved; fastest of {passes} passes: median {:.1} µs, mean {mean:.1} µs, p99 {:.1} µs",
        t.len(),
        at(0.5),
        at(0.99)
    );
}

/// The QP replay: one solver through a [`Runner`] (update + solve per tick, the time
/// measured), warm-started from the last solved tick as the wbc-qp controller does — or,
/// `cold`, every tick from a new solver (setup and solve timed together).
fn replay_qps(
    method: &str,
    qps: &[Qp],
    passes: usize,
    settings: Settings,
    dump: Option<&str>,
    cold: bool,
) {
    let mut best: Option<Vec<f64>> = None;
    let mut best_iterations = 0u64;
    let mut best_idle = 0usize;
    let mut best_per_tick = Vec::new();
    // Each tick's fastest time over the passes (the noise of a shared machine only adds).
    let mut tick_min = vec![f64::INFINITY; qps.len()];
    let mut failed = 0;
    // The failures of the first pass: tick, status, iterations, metrics, the gap recomputed
    // in double-double with the sum of its terms, message.
    let mut failures = Vec::new();
    for pass in 0..passes {
        let solver = solver_by_name(method).expect("a solver name");
        let mut runner = Runner::new(solver, settings.clone());
        let mut sol = Solution::empty();
        let mut warm = WarmStart::default();
        let mut has_warm = false;
        let mut times = Vec::with_capacity(qps.len());
        let mut iterations = 0u64;
        let mut idle = 0usize;
        let mut per_tick = Vec::with_capacity(qps.len());
        failed = 0;
        for (tick, qp) in qps.iter().enumerate() {
            let start = Instant::now();
            if cold {
                runner = Runner::new(
                    solver_by_name(method).expect("a solver name"),
                    settings.clone(),
                );
                has_warm = false;
            }
            let w = has_warm.then_some(&warm);
            let ok = runner.solve_into(qp, w, &mut sol).is_ok() && sol.status == Status::Solved;
            times.push(start.elapsed().as_secs_f64() * 1e6);
            iterations += sol.iterations as u64;
            idle += usize::from(sol.iterations == 0);
            per_tick.push((sol.iterations, ok));
            if ok {
                warm.copy_from_solution(&sol);
            } else {
                failed += 1;
                if pass == 0 {
                    failures.push((
                        tick,
                        sol.status,
                        sol.iterations,
                        sol.metrics,
                        duality_gap_extended(qp, &sol.x, &sol.y, &sol.z, &sol.z_box)
                            .unwrap_or((f64::NAN, f64::NAN)),
                        sol.message.clone(),
                    ));
                }
            }
            has_warm = ok;
        }
        for (m, t) in tick_min.iter_mut().zip(&times) {
            *m = m.min(*t);
        }
        let total: f64 = times.iter().sum();
        if best.as_ref().is_none_or(|b| total < b.iter().sum::<f64>()) {
            best = Some(times);
            best_iterations = iterations;
            best_idle = idle;
            best_per_tick = per_tick;
        }
    }
    let best = best.expect("at least one pass");
    if let Some(path) = dump {
        let mut text = String::from("tick,time_us,iterations,solved\n");
        for (k, (t, (it, ok))) in best.iter().zip(&best_per_tick).enumerate() {
            text.push_str(&format!("{k},{t:.2},{it},{}\n", u8::from(*ok)));
        }
        std::fs::write(path, text).expect("the dump file is writable");
    }
    print_times(method, best, failed, passes);
    let mut sorted = tick_min.clone();
    sorted.sort_by(f64::total_cmp);
    let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
    println!(
        "  each tick's fastest of the passes: median {:.1} µs, mean {:.1} µs, p99 {:.1} µs, {} ticks > 500 µs",
        at(0.5),
        sorted.iter().sum::<f64>() / sorted.len() as f64,
        at(0.99),
        sorted.iter().filter(|&&t| t > 500.0).count()
    );
    println!(
        "  {:.2} iterations per tick; {best_idle} ticks with none",
        best_iterations as f64 / qps.len() as f64
    );
    for (tick, status, iterations, m, (exact, size), message) in failures {
        println!(
            "  not solved: file {tick} in the order given, {status:?} after {iterations} iterations \
             (primal {:.1e}, dual {:.1e}, gap {:.1e} ({exact:.1e} in double-double, its terms' sum {size:.1e}), objective {:.6e}): {}",
            m.primal_residual,
            m.dual_residual,
            m.duality_gap,
            m.objective,
            message.as_deref().unwrap_or("(no message)")
        );
    }
}
