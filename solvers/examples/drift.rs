//! Warm starts along a drifting sequence: a seeded random QP whose q and h drift smoothly
//! (the same construction as `tests/warm_start.rs`), solved step after step by every solver
//! cold and warm-started from the previous solution; prints iterations and times.
//!
//! ```text
//! cargo run --release -p hqp-solvers --example drift [-- --n 100 --steps 200 --tol mid --seed 11]
//! ```
//!
//! dr-ipm is run warm with several margins (`IpmSettings::warm_margin`, the floor on s and z).
//!
//! With `--kkt` it prints instead the measurement behind the active-set solver's
//! `KktUpdate` choice: cold solves of seeded random problems (strictly convex and
//! semidefinite) of 50 to 400 variables with the factorisation updated or recomputed.

use std::time::Duration;

use solvers::random::{drifting_sequence, RandomQpSpec, Rng};
use solvers::{
    solve_once, solver_by_name, ActiveSetSettings, ActiveSetSolver, DrIpm, IpmSettings, IpmStart,
    KktUpdate, Qp, Runner, Settings, Solution, Solver, ToleranceProfile, WarmStart,
};

struct Row {
    label: String,
    solved: usize,
    iterations: f64,
    solve: Duration,
    total: Duration,
}

fn run(
    label: &str,
    solver: Box<dyn Solver>,
    settings: &Settings,
    profile: ToleranceProfile,
    seq: &[Qp],
    warm: bool,
) -> Row {
    let mut settings = settings.clone();
    settings.warm_start = warm;
    let mut runner = Runner::new(solver, settings);
    let mut previous: Option<WarmStart> = None;
    let (mut solved, mut its, mut solve, mut total) = (0, 0u64, Duration::ZERO, Duration::ZERO);
    for qp in seq {
        let s: Solution = runner.solve(qp, previous.as_ref()).unwrap();
        if profile.success(s.status, &s.metrics) {
            solved += 1;
        }
        its += u64::from(s.iterations);
        solve += s.solve_time;
        total += s.solve_time + s.setup_time;
        previous = Some(WarmStart::from_solution(&s));
    }
    let k = seq.len() as u32;
    Row {
        label: format!("{label} {}", if warm { "warm" } else { "cold" }),
        solved,
        iterations: its as f64 / seq.len() as f64,
        solve: solve / k,
        total: total / k,
    }
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Updated against recomputed factorisations on cold solves of random problems.
fn kkt_measurement(profile: ToleranceProfile) {
    println!(
        "active-set, factorisation updated vs recomputed (cold solves, profile {})\n",
        profile.name()
    );
    println!(
        "| n | P | updated: iterations | updated: time (ms) | recomputed: time (ms) | ratio |"
    );
    println!("|--:|:--|--:|--:|--:|--:|");
    let settings = Settings::for_profile(profile);
    for n in [50usize, 100, 200, 400] {
        for (label, spec) in [
            ("definite", RandomQpSpec::strictly_convex(n)),
            ("semidefinite", RandomQpSpec::semidefinite(n)),
        ] {
            let (qp, _) = spec.generate(&mut Rng::new(n as u64));
            let mut times = [0.0; 2];
            let mut iterations = 0;
            for (k, update) in [KktUpdate::Updated, KktUpdate::Recomputed]
                .into_iter()
                .enumerate()
            {
                let opts = ActiveSetSettings {
                    kkt_update: update,
                    ..ActiveSetSettings::default()
                };
                // Best of three, to damp the noise of a shared machine.
                let mut best = f64::INFINITY;
                for _ in 0..3 {
                    let s =
                        solve_once(Box::new(ActiveSetSolver::new(opts.clone())), &qp, &settings)
                            .unwrap();
                    assert!(
                        profile.success(s.status, &s.metrics),
                        "n = {n}: {:?}",
                        s.status
                    );
                    best = best.min((s.setup_time + s.solve_time).as_secs_f64());
                    iterations = s.iterations;
                }
                times[k] = best;
            }
            println!(
                "| {n} | {label} | {iterations} | {:.2} | {:.2} | {:.1} |",
                times[0] * 1e3,
                times[1] * 1e3,
                times[1] / times[0]
            );
        }
    }
}

fn main() {
    // The suite's allocator policy for timed runs (solvers::memory).
    solvers::memory::hold_freed_memory();
    let args: Vec<String> = std::env::args().collect();
    let n: usize = arg(&args, "--n", 100);
    let steps: usize = arg(&args, "--steps", 200);
    let seed: u64 = arg(&args, "--seed", 11);
    let tol: String = arg(&args, "--tol", "mid".to_string());
    let profile = ToleranceProfile::from_name(&tol).unwrap_or(ToleranceProfile::Mid);
    if args.iter().any(|a| a == "--kkt") {
        kkt_measurement(profile);
        return;
    }
    let seq = drifting_sequence(n, steps, seed);
    let settings = Settings::for_profile(profile);
    println!(
        "drifting sequence: n = {n}, {} equalities, {} inequalities, {steps} steps, profile {} (seed {seed})\n",
        seq.first().map_or(0, |q| q.n_eq()),
        seq.first().map_or(0, |q| q.n_ineq()),
        profile.name()
    );
    println!("| solver | solved | iterations (mean) | solve time (mean, µs) | setup + solve (mean, µs) |");
    println!("|:--|--:|--:|--:|--:|");
    let mut rows = Vec::new();
    for name in solvers::SOLVER_NAMES {
        rows.push(run(
            name,
            solver_by_name(name).expect("known"),
            &settings,
            profile,
            &seq,
            false,
        ));
        if *name == "dr-ipm" {
            for margin in [1e-1, 1e-2, 1e-3, 1e-4] {
                let ipm = DrIpm::new(IpmSettings {
                    start: IpmStart::Warm,
                    warm_margin: margin,
                    ..IpmSettings::default()
                });
                rows.push(run(
                    &format!("dr-ipm (margin {margin:.0e})"),
                    Box::new(ipm),
                    &settings,
                    profile,
                    &seq,
                    true,
                ));
            }
        } else {
            rows.push(run(
                name,
                solver_by_name(name).expect("known"),
                &settings,
                profile,
                &seq,
                true,
            ));
        }
    }
    for r in rows {
        println!(
            "| {} | {}/{steps} | {:.1} | {:.1} | {:.1} |",
            r.label,
            r.solved,
            r.iterations,
            r.solve.as_secs_f64() * 1e6,
            r.total.as_secs_f64() * 1e6
        );
    }
}
