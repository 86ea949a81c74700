//! `hqpbench solve`: one problem, one solver, one tolerance profile.

use std::path::PathBuf;

use serde_json::json;
use solvers::{Settings, ToleranceProfile};

use crate::options::{parse_time_limit, solver_name, Tol};
use crate::problem_run::{load_item, run_item, Item, Outcome};

/// Arguments of `hqpbench solve`.
#[derive(clap::Args)]
pub struct SolveArgs {
    /// Solver name (dr-ipm, clarabel, osqp).
    #[arg(long, default_value = "dr-ipm", value_parser = solver_name())]
    solver: String,
    /// Tolerance profile: high (1e-9), mid (1e-6), low (1e-3) or default.
    #[arg(long, default_value = "default")]
    tol: Tol,
    /// Time limit of the solve, in seconds.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Let the solver print its iterations (to stderr).
    #[arg(long)]
    verbose: bool,
    /// Solve this many times, each from a fresh setup, and report the fastest run (setup +
    /// solve); the reference cascade of an HQP is computed once.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    repeat: u32,
    /// Problem file: a Maros–Meszaros `.mat` file or a corpus instance `.json` (HQPs run
    /// through the cascade over the solver and are judged by the reference cascade).
    file: PathBuf,
}

/// The JSON record of a run.
pub fn outcome_json(
    item: &Item,
    solver: &str,
    profile: ToleranceProfile,
    o: &Outcome,
) -> serde_json::Value {
    let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
    let (n, n_eq, n_ineq) = item.problem.dimensions();
    let mut record = json!({
        "problem": item.name,
        "family": item.family,
        "class": item.class,
        "solver": solver,
        "profile": profile.name(),
        "n": n,
        "n_eq": n_eq,
        "n_ineq": n_ineq,
        "status": o.status.name(),
        "success": o.success,
        "iterations": o.iterations,
        "setup_time_us": o.setup_time.as_secs_f64() * 1e6,
        "solve_time_us": o.solve_time.as_secs_f64() * 1e6,
        "primal_residual": finite(o.metrics.primal_residual),
        "dual_residual": finite(o.metrics.dual_residual),
        "duality_gap": finite(o.metrics.duality_gap),
        "objective": finite(o.metrics.objective),
        "message": o.message,
    });
    if let Some(levels) = &o.levels {
        record["levels"] = json!(levels
            .iter()
            .map(|l| json!({
                "name": l.name,
                "status": l.status.name(),
                "iterations": l.iterations,
                "setup_time_us": l.setup_time.as_secs_f64() * 1e6,
                "solve_time_us": l.solve_time.as_secs_f64() * 1e6,
                "eq_slack_norm": finite(l.eq_slack_norm),
                "ineq_slack_norm": finite(l.ineq_slack_norm),
                "violation": finite(l.violation),
                "primal_residual": finite(l.metrics.primal_residual),
                "dual_residual": finite(l.metrics.dual_residual),
                "duality_gap": finite(l.metrics.duality_gap),
            }))
            .collect::<Vec<_>>());
    }
    if let Some(lex) = &o.lexicographic {
        // The verdict: optimal at its own levels; beside it, the comparison with the reference
        // point (see solvers::hqp::check_conditional).
        record["lexicographically_optimal"] =
            json!(lex.conditional.as_ref().is_some_and(|c| c.is_optimal()));
        record["agrees_with_reference_point"] = json!(lex.is_optimal());
        record["lexicographic"] = json!({
            "candidate": lex.candidate.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
            "reference": lex.reference.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
            "worse_at": lex.worse_at,
            "better_at": lex.better_at,
            "conditional": lex.conditional.as_ref().map(|c| json!({
                "optimum": c.optimum.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
                "worse_at": c.worse_at,
                "unsolved": c.unsolved.as_ref().map(|(k, why)| json!({"level": k, "why": why})),
                "optimal": c.is_optimal(),
            })),
        });
    }
    record
}

/// Runs `hqpbench solve`.
pub fn run(args: SolveArgs) -> Result<(), String> {
    let profile = args.tol.0;
    solvers::check_solver_name(&args.solver).map_err(|e| e.to_string())?;
    let mut settings = Settings::for_profile(profile);
    settings.verbose = args.verbose;
    if let Some(t) = args.time_limit {
        settings.time_limit = Some(parse_time_limit(t)?);
    }
    let item = load_item(&args.file)?;
    let reference = match &item.problem {
        problems::corpus::Problem::Hqp(hqp) if args.repeat > 1 => {
            Some(solvers::hqp::HqpCascade::reference().solve(hqp))
        }
        _ => None,
    };
    let mut outcome = run_item(
        &item,
        &args.solver,
        profile,
        settings.clone(),
        reference.as_ref(),
    )?;
    for _ in 1..args.repeat {
        let o = run_item(
            &item,
            &args.solver,
            profile,
            settings.clone(),
            reference.as_ref(),
        )?;
        if o.setup_time + o.solve_time < outcome.setup_time + outcome.solve_time {
            outcome = o;
        }
    }
    let record = outcome_json(&item, &args.solver, profile, &outcome);
    if args.json {
        println!("{record}");
    } else {
        let (n, n_eq, n_ineq) = item.problem.dimensions();
        println!(
            "problem          {} ({}, n = {n}, {n_eq} equalities, {n_ineq} inequalities)",
            item.name, item.family
        );
        println!(
            "solver           {} at the {} profile",
            args.solver,
            profile.name()
        );
        println!("status           {}", outcome.status);
        println!("success          {}", outcome.success);
        println!("iterations       {}", outcome.iterations);
        println!(
            "setup time       {:.1} µs",
            outcome.setup_time.as_secs_f64() * 1e6
        );
        println!(
            "solve time       {:.1} µs",
            outcome.solve_time.as_secs_f64() * 1e6
        );
        println!("primal residual  {:.3e}", outcome.metrics.primal_residual);
        println!("dual residual    {:.3e}", outcome.metrics.dual_residual);
        println!("duality gap      {:.3e}", outcome.metrics.duality_gap);
        println!("objective        {:.12e}", outcome.metrics.objective);
        if let Some(levels) = &outcome.levels {
            println!("levels:");
            for l in levels {
                println!(
                    "  {:24} {:16} {:4} it  {:9.1} µs  violation {:.3e}",
                    l.name,
                    l.status.name(),
                    l.iterations,
                    (l.setup_time + l.solve_time).as_secs_f64() * 1e6,
                    l.violation
                );
            }
        }
        if let Some(lex) = &outcome.lexicographic {
            match &lex.conditional {
                Some(c) => println!(
                    "lexicographically optimal at its own levels (the verdict): {}",
                    c.is_optimal()
                ),
                None => println!("lexicographically optimal at its own levels: not judged"),
            }
            println!(
                "agrees with the reference cascade's point level by level: {}",
                lex.is_optimal()
            );
        }
        if let Some(m) = &outcome.message {
            println!("message          {m}");
        }
    }
    Ok(())
}
