//! `hqpbench`: the command-line program of the benchmark suite.

mod battery_cmd;
mod battery_gen;
mod battery_judge;
mod battery_report;
mod bench_cmd;
mod bench_inflight;
mod bench_matrix;
mod bench_plan;
mod corpus_cmd;
mod environment;
mod judge;
mod model_cmd;
mod model_inspect;
mod model_scaling;
mod models;
mod options;
mod output;
mod peers_cmd;
mod peers_export;
mod plan_cmd;
mod plots;
mod problem_run;
mod qpbenchmark;
mod report;
mod report_stats;
mod report_unique;
mod results;
mod sequences_cmd;
mod sequences_report;
mod sequences_rows;
mod shard;
mod shard_jobs;
mod shard_merge;
mod sim_cmd;
mod sim_corpus;
mod sim_plots;
mod sim_setup;
mod solve_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Benchmark suite for the QP and HQP methods of humanoid whole-body control.
#[derive(Parser)]
#[command(name = "hqpbench", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one problem file with one solver and print the status, times and metrics.
    Solve(solve_cmd::SolveArgs),
    /// Benchmark solvers on a test set, writing results.csv and REPORT.md.
    Bench(bench_plan::BenchArgs),
    /// Corpora of labelled QP and HQP instances: generate, export, list.
    Corpus(corpus_cmd::CorpusArgs),
    /// The chapter 5 walking planner (centroidal plan-qp + kinematic plan-hqp) with any solver.
    Plan(plan_cmd::PlanArgs),
    /// List the available solvers (the QP solvers, then the HQP methods that are not a cascade).
    Solvers {
        /// Print the QP solvers' names comma-separated on one line (for scripts).
        #[arg(long)]
        list: bool,
        /// With --list: the HQP methods (hqp-ns) instead.
        #[arg(long)]
        hqp: bool,
    },
    /// Robot models: inspect kinematics and dynamics quantities.
    Model(model_cmd::ModelArgs),
    /// Closed-loop balance scenarios: a controller over a solver against the contact simulator.
    Sim(sim_cmd::SimArgs),
    /// The field's solvers (the Python harness in peers/): export problems for it, judge its
    /// solutions into a benchmark folder.
    Peers(peers_cmd::PeersArgs),
    /// Warm, hot and cold starts over closed-loop QP sequences: replay (every solver on one
    /// recorded sequence) and rollout (each solver drives its own loop).
    Sequences(sequences_cmd::SequencesArgs),
    /// A robustness battery of seeded random QPs, the built-in solvers judged against the
    /// peers' consensus.
    Battery(battery_cmd::BatteryArgs),
}

/// A closed pipe ends the program quietly, as it ends Unix tools (`hqpbench corpus list DIR |
/// head`), instead of a panic in `println!`: SIGPIPE back to its default action (Rust's runtime
/// ignores it, so that writes fail with EPIPE instead).
#[cfg(unix)]
fn default_sigpipe() {
    // SAFETY: changes a signal's disposition at the start of `main`, before any thread exists;
    // SIG_DFL is a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    #[cfg(unix)]
    default_sigpipe();
    // Every timed solve under one allocator policy (solvers::memory): freed memory stays with
    // the process instead of being faulted in again by the next solve.
    solvers::memory::hold_freed_memory();
    if let Some(w) = solvers::memory::environment_warning() {
        eprintln!("warning: {w}");
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Solve(args) => solve_cmd::run(args),
        Command::Bench(args) => bench_cmd::run(args),
        Command::Corpus(args) => corpus_cmd::run(args),
        Command::Plan(args) => plan_cmd::run(args),
        Command::Solvers { list, hqp } => {
            if list {
                let names = if hqp {
                    solvers::HQP_SOLVER_NAMES
                } else {
                    solvers::SOLVER_NAMES
                };
                println!("{}", names.join(","));
            } else {
                for name in solvers::SOLVER_NAMES {
                    println!("{name}");
                }
                for name in solvers::HQP_SOLVER_NAMES {
                    println!("{name} (HQPs only)");
                }
            }
            Ok(())
        }
        Command::Model(args) => model_cmd::run(args),
        Command::Sim(args) => sim_cmd::run(args),
        Command::Peers(args) => peers_cmd::run(args),
        Command::Sequences(args) => sequences_cmd::run(args),
        Command::Battery(args) => battery_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
