//! `hqpbench`: the command-line program of the benchmark suite.

mod model_cmd;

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
    /// Robot models: inspect kinematics and dynamics quantities.
    Model(model_cmd::ModelArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model(args) => model_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
