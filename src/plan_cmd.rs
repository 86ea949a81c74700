//! `hqpbench plan`: the chapter 5 walking planner with any solver.

use std::fmt::Write as _;
use std::path::PathBuf;

use problems::corpus::write_corpus;
use problems::planner::{plan, scenario_names, PlanResult, PlanScenario, PlannerSettings};
use serde_json::json;

use crate::options::Tol;
use crate::plots::{line_plot, Series};

/// Arguments of `hqpbench plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// Scenario: ch5-1, ch5-2, ch5-3 or ch5-4; a comma-separated list or `all` runs each and
    /// writes a REPORT.md table.
    #[arg(long)]
    scenario: String,
    /// Solver for (P1) and for the cascade of every plan-hqp; a list or `all` as for scenarios.
    /// `QP+HQP` (e.g. `active-set-dual+hqp-ns`) solves (P1) by QP and the kinematic HQPs by
    /// the HQP method HQP (hqp-ns, or the cascade over another solver).
    #[arg(long, default_value = "dr-ipm")]
    solver: String,
    /// Tolerance profile of the solves.
    #[arg(long, default_value = "high")]
    tol: Tol,
    /// Horizon N (the thesis: 80); a comma-separated list (e.g. 40,80,160) runs each.
    #[arg(long, default_value = "80")]
    horizon: String,
    /// Outer iterations at most.
    #[arg(long, default_value_t = 20)]
    max_outer: usize,
    /// Convergence tolerance of the exchange.
    #[arg(long, default_value_t = 1e-2)]
    tolerance: f64,
    /// Relaxation of the exchange (1: the undamped iteration of Fig. 5.2).
    #[arg(long, default_value_t = 0.5)]
    relaxation: f64,
    /// Time limit of every solve, in seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Output folder (trajectories.csv, summary.json, SVG plots).
    #[arg(long)]
    out: PathBuf,
    /// Also store every plan-qp and plan-hqp instance met, as a corpus in this folder.
    #[arg(long)]
    emit: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

/// The summary of a plan as JSON.
pub fn summary_json(r: &PlanResult) -> serde_json::Value {
    let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
    let times: Vec<f64> = r.outer.iter().map(|o| o.time.as_secs_f64()).collect();
    json!({
        "scenario": r.scenario,
        "solver": r.solver,
        "horizon": r.points.len(),
        "outer_iterations": r.outer.len(),
        "converged": r.converged,
        "convergence_residual": r.outer.last().map(|o| finite(o.residual)),
        "residuals": r.outer.iter().map(|o| finite(o.residual)).collect::<Vec<_>>(),
        "com_changes": r.outer.iter().map(|o| finite(o.com_change)).collect::<Vec<_>>(),
        "momentum_changes": r.outer.iter().map(|o| finite(o.momentum_change)).collect::<Vec<_>>(),
        "time_per_outer_iteration_s": if times.is_empty() { json!(null) } else { json!(times.iter().sum::<f64>() / times.len() as f64) },
        "total_time_s": r.total_time.as_secs_f64(),
        "final_com_position_error": finite(r.final_com_error),
        "final_com_velocity_error": finite(r.final_velocity_error),
        "max_com_tracking_error": finite(r.max_com_tracking_error),
        "max_contact_error": finite(r.max_contact_error),
        "level_residuals": {
            "contact-positions": finite(r.max_level_slacks[0]),
            "com": finite(r.max_level_slacks[1]),
            "angular-momentum": finite(r.max_level_slacks[2]),
            "posture": finite(r.max_level_slacks[3]),
        },
        "failed_ik": r.outer.iter().map(|o| o.failed_ik).sum::<usize>(),
        "plan_qp_status": r.outer.last().map(|o| o.plan_qp_status.name()),
    })
}

/// Writes trajectories.csv and the plots.
fn write_outputs(
    dir: &std::path::Path,
    scenario: &PlanScenario,
    r: &PlanResult,
) -> Result<(), String> {
    let joints: Vec<(usize, String)> = scenario
        .model
        .bodies()
        .iter()
        .filter(|b| b.joint.nv() == 1)
        .map(|b| (b.idx_q, b.joint_name.clone()))
        .collect();
    let mut csv = String::from(
        "t,com_x,com_y,com_z,com_vx,com_vy,com_vz,momentum_x,momentum_y,momentum_z,kin_com_x,kin_com_y,kin_com_z,kin_momentum_x,kin_momentum_y,kin_momentum_z,f1_x,f1_y,f1_z,f2_x,f2_y,f2_z,stance1,stance2,contact_error,slack_contacts,slack_com,slack_momentum,slack_posture",
    );
    for (_, j) in &joints {
        let _ = write!(csv, ",{j}");
    }
    csv.push('\n');
    for p in &r.points {
        let mut row: Vec<String> = vec![p.t.to_string()];
        for vec in [
            p.com,
            p.com_velocity,
            p.momentum,
            p.kinematic_com,
            p.kinematic_momentum,
            p.forces[0],
            p.forces[1],
        ] {
            row.extend(vec.iter().map(|x| x.to_string()));
        }
        row.push(u8::from(p.stance[0]).to_string());
        row.push(u8::from(p.stance[1]).to_string());
        row.push(p.contact_error.to_string());
        row.extend(p.level_slacks.iter().map(|x| x.to_string()));
        row.extend(joints.iter().map(|(iq, _)| p.q[*iq].to_string()));
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    crate::output::write_text(&dir.join("trajectories.csv"), &csv)?;
    let t = |f: &dyn Fn(&problems::planner::PlanPoint) -> f64| {
        r.points.iter().map(|p| (p.t, f(p))).collect::<Vec<_>>()
    };
    line_plot(
        &dir.join("normal_forces.svg"),
        &format!("{}: normal forces (normalised by the weight)", r.scenario),
        "t (s)",
        "normal force / weight",
        &[
            Series::new("foot 1", t(&|p| p.forces[0].y)),
            Series::new("foot 2", t(&|p| p.forces[1].y)),
        ],
    )?;
    line_plot(
        &dir.join("com.svg"),
        &format!("{}: COM (plan frame)", r.scenario),
        "t (s)",
        "m",
        &[
            Series::new("x (centroidal)", t(&|p| p.com.x)),
            Series::new("y (centroidal)", t(&|p| p.com.y)),
            Series::new("z (centroidal)", t(&|p| p.com.z)),
            Series::new("z (kinematic)", t(&|p| p.kinematic_com.z)),
        ],
    )?;
    line_plot(
        &dir.join("angular_momentum.svg"),
        &format!("{}: angular momentum", r.scenario),
        "t (s)",
        "kg m²/s",
        &[
            Series::new("x (centroidal)", t(&|p| p.momentum.x)),
            Series::new("x (kinematic)", t(&|p| p.kinematic_momentum.x)),
            Series::new("z (centroidal)", t(&|p| p.momentum.z)),
            Series::new("z (kinematic)", t(&|p| p.kinematic_momentum.z)),
        ],
    )?;
    // Limit cycles of hip and knee (figs 5.9, 5.10, 5.13, 5.14).
    let angle = |name: &str| joints.iter().find(|(_, j)| j == name).map(|(iq, _)| *iq);
    let mut cycles = Vec::new();
    for leg in ["1", "2"] {
        if let (Some(h), Some(k)) = (angle(&format!("hip{leg}_x")), angle(&format!("knee{leg}"))) {
            cycles.push(Series::new(
                format!("leg {leg}"),
                r.points.iter().map(|p| (p.q[h], p.q[k])).collect(),
            ));
        }
    }
    if !cycles.is_empty() {
        line_plot(
            &dir.join("limit_cycles.svg"),
            &format!("{}: hip and knee limit cycles", r.scenario),
            "hip x angle (rad)",
            "knee angle (rad)",
            &cycles,
        )?;
    }
    line_plot(
        &dir.join("convergence.svg"),
        &format!("{}: exchange residual", r.scenario),
        "outer iteration",
        "residual",
        &[Series::new(
            "residual",
            r.outer
                .iter()
                .enumerate()
                .map(|(i, o)| (i as f64 + 1.0, o.residual))
                .collect(),
        )],
    )?;
    Ok(())
}

fn list(s: &str, all: &[&str]) -> Vec<String> {
    if s == "all" {
        return all.iter().map(|x| x.to_string()).collect();
    }
    s.split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect()
}

/// `QP` or `QP+HQP` of `--solver`: (P1)'s solver and the kinematic stage's HQP method, both
/// checked.
fn split_solver(name: &str) -> Result<(&str, Option<&str>), String> {
    let (qp, hqp) = match name.split_once('+') {
        Some((qp, hqp)) => (qp.trim(), Some(hqp.trim())),
        None => (name, None),
    };
    if solvers::HQP_SOLVER_NAMES.contains(&qp) {
        return Err(format!(
            "{qp} solves hierarchies only: give (P1) a QP solver, e.g. --solver active-set-dual+{qp}"
        ));
    }
    solvers::solver_by_name(qp).map_err(|e| e.to_string())?;
    if let Some(h) = hqp {
        solvers::check_solver_name(h).map_err(|e| e.to_string())?;
    }
    Ok((qp, hqp))
}

/// Runs one plan and writes its folder; returns the result.
fn run_one(
    args: &PlanArgs,
    scenario: &str,
    solver: &str,
    horizon: usize,
    dir: &std::path::Path,
    emit: Option<&std::path::Path>,
) -> Result<PlanResult, String> {
    let profile = args.tol.0;
    let sc = PlanScenario::by_name(scenario, horizon).map_err(|e| e.to_string())?;
    let (qp_solver, hqp_solver) = split_solver(solver)?;
    let settings = PlannerSettings {
        solver: qp_solver.to_string(),
        hqp_solver: hqp_solver.map(str::to_string),
        profile,
        max_outer: args.max_outer.max(1),
        tolerance: args.tolerance,
        relaxation: args.relaxation,
        time_limit: Some(crate::options::parse_time_limit(args.time_limit)?),
        ..PlannerSettings::default()
    };
    let mut emitted = Vec::new();
    let result = plan(&sc, &settings, emit.map(|_| &mut emitted)).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    write_outputs(dir, &sc, &result)?;
    let summary = summary_json(&result);
    crate::output::write_json(&dir.join("summary.json"), &summary)?;
    if let Some(e) = emit {
        let cmd = format!(
            "hqpbench plan --scenario {scenario} --solver {solver} --horizon {horizon} --emit"
        );
        write_corpus(e, &emitted, &cmd).map_err(|e| e.to_string())?;
        eprintln!("stored {} instances in {}", emitted.len(), e.display());
    }
    Ok(result)
}

/// The table of a run matrix.
fn matrix_report(
    rows: &[(String, usize, String, Result<PlanResult, String>)],
    args: &PlanArgs,
) -> String {
    let mut md = String::from("# Walking planner (chapter 5)\n\n");
    let _ = writeln!(
        md,
        "Command: `hqpbench plan --scenario {} --solver {} --horizon {} --tol {} --max-outer {} --tolerance {} --relaxation {} --out …`  \n\
         Fig. 5.2's alternation: (P1) by the solver, then plan-hqp at every point by the cascade over the solver (a row `QP+HQP`: P1 by QP, plan-hqp by the HQP method HQP). \
         *Outer*: outer iterations run (stopping when the exchange residual falls below the tolerance); \
         *residual*: the last exchange residual (COM change over the COM height, momentum change over m·v·h); \
         *COM err / vel err*: the centroidal plan's final COM position and velocity against r_f, ṙ_f; \
         *tracking*: largest distance between the kinematic and the centroidal COM; *feet*: largest foot-point error; \
         *posture slack*: the largest slack of the lowest level. Times are wall times in a release build.\n",
        args.scenario, args.solver, args.horizon, args.tol.0.name(), args.max_outer, args.tolerance, args.relaxation
    );
    let mut solvers: Vec<&str> = Vec::new();
    for (_, _, s, _) in rows {
        if !solvers.contains(&s.as_str()) {
            solvers.push(s);
        }
    }
    let _ = writeln!(
        md,
        "Machine: {}; release build.  \nSolver versions: {}.\n",
        crate::environment::Environment::current().describe(),
        solvers
            .iter()
            .map(|s| format!("{s}: {}", crate::environment::builtin_version(s)))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(md, "| scenario | N | solver | outer | converged | last plan-qp | failed IK | residual | total time (ms) | per outer (ms) | COM err (m) | vel err (m/s) | tracking (m) | feet (m) | posture slack |");
    let _ = writeln!(
        md,
        "|:--|--:|:--|--:|:--|:--|--:|--:|--:|--:|--:|--:|--:|--:|--:|"
    );
    for (sc, n, solver, r) in rows {
        match r {
            Ok(r) => {
                let per = r.outer.iter().map(|o| o.time.as_secs_f64()).sum::<f64>()
                    / r.outer.len().max(1) as f64;
                // Unknown values (no plan or no kinematic pass) print as "–".
                let e = |v: f64, digits: usize| {
                    if v.is_finite() {
                        format!("{v:.digits$e}")
                    } else {
                        "–".to_string()
                    }
                };
                let slack = r.max_level_slacks[3];
                let _ = writeln!(
                    md,
                    "| {sc} | {n} | {solver} | {} | {} | {} | {} | {} | {:.0} | {:.1} | {} | {} | {} | {} | {} |",
                    r.outer.len(),
                    if r.converged { "yes" } else { "no" },
                    r.outer.last().map_or("–", |o| o.plan_qp_status.name()),
                    r.outer.iter().map(|o| o.failed_ik).sum::<usize>(),
                    e(r.outer.last().map_or(f64::NAN, |o| o.residual), 2),
                    r.total_time.as_secs_f64() * 1e3,
                    per * 1e3,
                    e(r.final_com_error, 1),
                    e(r.final_velocity_error, 1),
                    e(r.max_com_tracking_error, 1),
                    e(r.max_contact_error, 1),
                    if slack.is_finite() { format!("{slack:.1}") } else { "–".into() }
                );
            }
            Err(e) => {
                let _ = writeln!(
                    md,
                    "| {sc} | {n} | {solver} | failed: {e} | | | | | | | | | | | |"
                );
            }
        }
    }
    md
}

/// Runs `hqpbench plan`.
pub fn run(args: PlanArgs) -> Result<(), String> {
    let scenarios = list(&args.scenario, &scenario_names());
    let solvers = list(&args.solver, solvers::SOLVER_NAMES);
    let horizons: Vec<usize> = args
        .horizon
        .split(',')
        .map(|h| {
            h.trim()
                .parse()
                .map_err(|_| format!("horizon {h:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    for s in &scenarios {
        if !scenario_names().contains(&s.as_str()) {
            return Err(format!(
                "unknown scenario {s:?} (expected {})",
                scenario_names().join(", ")
            ));
        }
    }
    for s in &solvers {
        split_solver(s)?;
    }
    if !(args.tolerance > 0.0 && args.relaxation > 0.0 && args.relaxation <= 1.0) {
        return Err("tolerance must be positive and relaxation in (0, 1]".into());
    }
    if scenarios.len() == 1 && solvers.len() == 1 && horizons.len() == 1 {
        let spinner =
            crate::output::spinner(format!("planning {} with {}", scenarios[0], solvers[0]));
        let result = run_one(
            &args,
            &scenarios[0],
            &solvers[0],
            horizons[0],
            &args.out,
            args.emit.as_deref(),
        )?;
        spinner.finish_and_clear();
        let summary = summary_json(&result);
        if args.json {
            println!("{summary}");
        } else {
            println!(
                "scenario          {} (N = {}, solver {})",
                result.scenario,
                result.points.len(),
                result.solver
            );
            println!(
                "outer iterations  {} ({})",
                result.outer.len(),
                if result.converged {
                    "converged"
                } else {
                    "not converged"
                }
            );
            println!(
                "residual          {:.3e}",
                result.outer.last().map_or(f64::NAN, |o| o.residual)
            );
            println!(
                "total time        {:.1} ms",
                result.total_time.as_secs_f64() * 1e3
            );
            println!(
                "final COM error   {:.3e} m, velocity {:.3e} m/s",
                result.final_com_error, result.final_velocity_error
            );
            println!(
                "COM tracking      {:.3e} m (kinematic vs centroidal)",
                result.max_com_tracking_error
            );
            println!("contact error     {:.3e} m", result.max_contact_error);
            println!("level slacks      {:?}", result.max_level_slacks);
            println!("wrote {}", args.out.display());
        }
        return Ok(());
    }
    let total = scenarios.len() * solvers.len() * horizons.len();
    let bar = crate::output::progress(total, "plan", "plans");
    let mut rows = Vec::new();
    let mut summaries = Vec::new();
    for sc in &scenarios {
        for &n in &horizons {
            for solver in &solvers {
                bar.set_message(format!("{sc} N={n} {solver}"));
                let dir = args.out.join(sc).join(format!("N{n}")).join(solver);
                let emit = args
                    .emit
                    .as_ref()
                    .map(|e| e.join(sc).join(format!("N{n}")).join(solver));
                let r = run_one(&args, sc, solver, n, &dir, emit.as_deref());
                if let Ok(r) = &r {
                    summaries.push(summary_json(r));
                }
                rows.push((sc.clone(), n, solver.clone(), r));
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    std::fs::create_dir_all(&args.out).map_err(|e| e.to_string())?;
    crate::output::write_text(&args.out.join("REPORT.md"), &matrix_report(&rows, &args))?;
    if args.json {
        crate::output::print(&crate::output::json_line(&serde_json::Value::Array(
            summaries,
        ))?)?;
    }
    eprintln!("wrote {}", args.out.join("REPORT.md").display());
    Ok(())
}
