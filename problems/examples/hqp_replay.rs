//! Replays a recorded sequence of HQP instances (`hqpbench corpus generate --from-sim SCENARIO
//! --family wbc-hqp --every 1`) through one HQP method in order, hot-started from tick to tick
//! as in the closed loop, and prints the per-tick solve time of the fastest of several passes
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
//! The files are solved in the order given (sort them by tick). Every pass starts from a new
//! method, so that each pass sees the same hot starts.

use std::time::Instant;

use problems::corpus::{Instance, Problem};
use solvers::hqp::{HqpCascade, HqpSolution};
use solvers::{Settings, Status, ToleranceProfile};

fn main() {
    let mut method = "hqp-ns".to_string();
    let mut passes = 5usize;
    let mut per_level = false;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--method" => method = args.next().expect("--method needs a name"),
            "--levels" => per_level = true,
            "--passes" => {
                passes = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .expect("--passes needs a number")
            }
            _ => files.push(a),
        }
    }
    let hqps: Vec<_> = files
        .iter()
        .map(|f| {
            let inst = Instance::load(std::path::Path::new(f)).expect("a corpus instance");
            match inst.problem {
                Problem::Hqp(h) => h,
                Problem::Qp(_) => panic!("{f} is a QP, not an HQP"),
            }
        })
        .collect();
    assert!(!hqps.is_empty(), "no instances given");
    let settings = Settings::for_profile(ToleranceProfile::Mid);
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
    let mut t = best.expect("at least one pass");
    let mean = t.iter().sum::<f64>() / t.len() as f64;
    t.sort_by(f64::total_cmp);
    let at = |q: f64| t[((t.len() - 1) as f64 * q).round() as usize];
    println!(
        "{method}: {} ticks, {failed} not solved; fastest of {passes} passes: median {:.1} µs, mean {mean:.1} µs, p99 {:.1} µs",
        t.len(),
        at(0.5),
        at(0.99)
    );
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
