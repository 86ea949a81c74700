//! `hqpbench solve`: one problem, one solver, one tolerance profile.

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde_json::json;
use solvers::{maros, solver_by_name, Qp, Runner, Settings, Solution, ToleranceProfile};

/// Arguments of `hqpbench solve`.
#[derive(clap::Args)]
pub struct SolveArgs {
    /// Solver name (dr-ipm, clarabel, osqp).
    #[arg(long, default_value = "dr-ipm")]
    solver: String,
    /// Tolerance profile: high (1e-9), mid (1e-6), low (1e-3) or default.
    #[arg(long, default_value = "default")]
    tol: String,
    /// Time limit of the solve, in seconds.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Let the solver print its iterations (to stderr).
    #[arg(long)]
    verbose: bool,
    /// Problem file: a Maros–Meszaros `.mat` file.
    file: PathBuf,
}

/// Parses a tolerance profile name.
pub fn parse_profile(s: &str) -> Result<ToleranceProfile, String> {
    ToleranceProfile::from_name(s).ok_or_else(|| {
        format!("unknown tolerance profile {s:?} (expected high, mid, low or default)")
    })
}

/// Parses a time limit in seconds.
pub fn parse_time_limit(t: f64) -> Result<Duration, String> {
    if t.is_finite() && t > 0.0 {
        Ok(Duration::from_secs_f64(t))
    } else {
        Err(format!("time limit must be a positive number of seconds, got {t}"))
    }
}

/// Loads a problem file by its extension.
pub fn load_problem(path: &Path) -> Result<(String, Qp), String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("mat") => maros::load(path)
            .map(|p| (p.name, p.qp))
            .map_err(|e| e.to_string()),
        _ => Err(format!(
            "{}: unknown problem format (expected a .mat file)",
            path.display()
        )),
    }
}

/// The JSON record of a solve.
pub fn solution_json(name: &str, solver: &str, profile: ToleranceProfile, qp: &Qp, s: &Solution) -> serde_json::Value {
    let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
    json!({
        "problem": name,
        "solver": solver,
        "profile": profile.name(),
        "n": qp.n(),
        "n_eq": qp.n_eq(),
        "n_ineq": qp.n_ineq(),
        "status": s.status.name(),
        "success": profile.success(s.status, &s.metrics),
        "iterations": s.iterations,
        "setup_time_us": s.setup_time.as_secs_f64() * 1e6,
        "solve_time_us": s.solve_time.as_secs_f64() * 1e6,
        "primal_residual": finite(s.metrics.primal_residual),
        "dual_residual": finite(s.metrics.dual_residual),
        "duality_gap": finite(s.metrics.duality_gap),
        "objective": finite(s.metrics.objective),
        "message": s.message,
    })
}

/// Runs `hqpbench solve`.
pub fn run(args: SolveArgs) -> Result<(), String> {
    let profile = parse_profile(&args.tol)?;
    let solver = solver_by_name(&args.solver).map_err(|e| e.to_string())?;
    let mut settings = Settings::for_profile(profile);
    settings.verbose = args.verbose;
    if let Some(t) = args.time_limit {
        settings.time_limit = Some(parse_time_limit(t)?);
    }
    let (name, qp) = load_problem(&args.file)?;
    let solution = Runner::new(solver, settings).solve(&qp, None);
    let record = solution_json(&name, &args.solver, profile, &qp, &solution);
    if args.json {
        println!("{record}");
    } else {
        println!("problem          {name} (n = {}, {} equalities, {} inequalities)", qp.n(), qp.n_eq(), qp.n_ineq());
        println!("solver           {} at the {} profile", args.solver, profile.name());
        println!("status           {}", solution.status);
        println!("success          {}", record["success"]);
        println!("iterations       {}", solution.iterations);
        println!("setup time       {:.1} µs", solution.setup_time.as_secs_f64() * 1e6);
        println!("solve time       {:.1} µs", solution.solve_time.as_secs_f64() * 1e6);
        println!("primal residual  {:.3e}", solution.metrics.primal_residual);
        println!("dual residual    {:.3e}", solution.metrics.dual_residual);
        println!("duality gap      {:.3e}", solution.metrics.duality_gap);
        println!("objective        {:.12e}", solution.metrics.objective);
        if let Some(m) = &solution.message {
            println!("message          {m}");
        }
    }
    Ok(())
}
