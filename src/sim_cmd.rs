//! `hqpbench sim`: a closed-loop balance scenario — the chapter 3 or 4 controller over any
//! solver against the contact simulator — writing the time series, plots
//! ([`crate::sim_plots`]) and a summary. The corpus of the instances met along such a run
//! (`corpus generate --from-sim`) is [`crate::sim_corpus`]; both set a run up by
//! [`crate::sim_setup`].

use std::path::PathBuf;

use dynamics::sim::FrictionModel;
use problems::control::{
    run_closed_loop, ControllerKind, SeriesWriter, Summary, TickRecord, WbcHqpController,
};
use problems::wbc_hqp::{AngularMomentumTask, ContactTask, WbcHqpParams};
use solvers::hqp::HqpCascade;

use crate::models::robot_of;
use crate::options::{
    solver_name, value_name, ComReferenceArg, ContactModelArg, ControllerArg, Tol,
};
use crate::sim_plots::{plots, replot};
use crate::sim_setup::{progress, setup, Choice};

/// Arguments of `hqpbench sim`.
#[derive(clap::Args)]
pub struct SimArgs {
    /// Scenario: ch3-0 … ch3-4, ch4-1 … ch4-4.
    #[arg(long, required_unless_present = "replot")]
    scenario: Option<String>,
    /// Robot description (a JSON file, e.g. robots/talos.json: URDF, feet, push frame, nominal
    /// posture); default the thesis humanoid. URDF robots run ch3-0 … ch3-3 and ch4-1 … ch4-3
    #[arg(long, value_name = "FILE")]
    robot: Option<PathBuf>,
    /// Controller: wbc-qp or wbc-hqp (default: the scenario's chapter's, ch. 3 wbc-qp, ch. 4
    /// wbc-hqp).
    #[arg(long)]
    controller: Option<ControllerArg>,
    /// Solver (for wbc-hqp: the HQP cascade over it).
    #[arg(long, default_value = "dr-ipm", value_parser = solver_name())]
    solver: String,
    /// Output folder (created): timeseries.csv, summary.json, com.svg, errors.svg, forces.svg,
    /// timing.svg.
    #[arg(long, required_unless_present = "replot")]
    out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Simulated duration in seconds (default: the thesis's, 8 s in ch. 3, 16 s in ch. 4).
    #[arg(long, conflicts_with = "steps")]
    duration: Option<f64>,
    /// Simulated steps (instead of --duration).
    #[arg(long)]
    steps: Option<usize>,
    /// Contact model: unilateral (contacts with Coulomb friction, the robot can slip, tip and
    /// fall) or bilateral (the thesis's glued feet, (4.22)).
    #[arg(long, default_value = "unilateral")]
    contact_model: ContactModelArg,
    /// Friction set of the unilateral model: cone or pyramid.
    #[arg(long, default_value = "cone")]
    friction: Friction,
    /// COM reference: world (fixed, the thesis's), follow-support (moves with the platforms
    /// under the feet, its velocity fed forward) or capture (a capture-point/DCM reference that
    /// plans with the support's known motion, its CoP kept inside the support).
    #[arg(long, default_value = "world")]
    com_reference: ComReferenceArg,
    /// Tolerance profile of the solver: default (the solver's own), low, mid or high.
    #[arg(long, default_value = "default")]
    tol: Tol,
    /// Solve every tick from scratch (by default each solve of the wbc-qp controller is
    /// warm-started from the previous tick's solution; the cascade always starts cold).
    #[arg(long)]
    cold: bool,
    /// Time limit of one solve, in milliseconds.
    #[arg(long)]
    time_limit_ms: Option<f64>,
    /// Also use a wbc-qp solution whose status is not `solved` when its primal and dual
    /// residuals are ≤ TOL and its duality gap ≤ TOL·max(1, |objective|) (counted as
    /// accepted_unsolved). By default only `solved` is used.
    #[arg(long, value_name = "TOL")]
    accept_residuals: Option<f64>,
    /// wbc-hqp only: add a pelvis-orientation task of gain K (critically damped, towards
    /// upright) to the posture level; the thesis's posture (4.20) acts on the joints only.
    #[arg(long, value_name = "K")]
    pelvis_gain: Option<f64>,
    /// wbc-hqp only: weight of the pelvis-orientation rows against the joint rows of the
    /// posture level (with --pelvis-gain; default 1).
    #[arg(long, value_name = "W")]
    base_weight: Option<f64>,
    /// wbc-hqp only: how the centroidal angular momentum is regulated: momentum (the thesis's,
    /// k̇ = −K_G k beside the linear momentum) or damping (a level of its own after the linear
    /// momentum, before the posture).
    #[arg(long, value_name = "TASK")]
    angular_momentum: Option<AngularMomentum>,
    /// wbc-hqp only: centre-of-pressure constraints per foot, the CoP kept M metres inside the
    /// extent of the foot's contact points (default: none, as in the thesis).
    #[arg(long, value_name = "M")]
    cop_margin: Option<f64>,
    /// wbc-hqp only: the rows of the contact-acceleration level: points (the thesis's, three per
    /// contact point) or feet (six per foot: the same condition for a rigid foot at full rank).
    #[arg(long, value_name = "ROWS")]
    contact_task: Option<ContactRows>,
    /// wbc-hqp only: the Tikhonov term ε of the cascade's levels (default 1e-8,
    /// `solvers::hqp::DEFAULT_REGULARIZATION`).
    #[arg(long, value_name = "EPS")]
    regularization: Option<f64>,
    /// Factor on the scenario's push forces (after the robot description's own scale), to
    /// look for the largest push a controller recovers from
    #[arg(long, value_name = "F")]
    push_scale: Option<f64>,
    /// Keep simulating after a fall (the first fall is still reported).
    #[arg(long)]
    keep_going: bool,
    /// Do not draw the SVG plots.
    #[arg(long)]
    no_plots: bool,
    /// Instead of simulating, draw the plots of an earlier run from its folder's
    /// timeseries.csv and summary.json (an interrupted run has no summary: give one that
    /// names the scenario, or the plots are titled from the series alone).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scenario", "out"])]
    replot: Option<PathBuf>,
}

/// `--friction`: the friction set of the unilateral contact model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Friction {
    /// Coulomb's cone.
    Cone,
    /// The 4-sided pyramid of (3.15).
    Pyramid,
}

/// `--angular-momentum`: how wbc-hqp regulates the centroidal angular momentum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum AngularMomentum {
    /// The thesis's, beside the linear momentum.
    Momentum,
    /// A level of its own after the linear momentum.
    Damping,
}

/// `--contact-task`: the rows of wbc-hqp's contact-acceleration level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ContactRows {
    /// Three per contact point (the thesis's).
    Points,
    /// Six per foot.
    Feet,
}

/// Runs `hqpbench sim`.
pub fn run(args: SimArgs) -> Result<(), String> {
    if let Some(dir) = &args.replot {
        return replot(dir, args.robot.as_deref());
    }
    let (Some(scenario_name), Some(out)) = (args.scenario.clone(), args.out.clone()) else {
        return Err("--scenario and --out are required".into());
    };
    let (s, model) = setup(
        robot_of(args.robot.as_deref())?,
        &Choice {
            scenario: &scenario_name,
            controller: args.controller.map(|c| c.0),
            duration: args.duration,
            steps: args.steps,
            contact_model: args.contact_model.0,
            friction: match args.friction {
                Friction::Cone => FrictionModel::Cone,
                Friction::Pyramid => FrictionModel::Pyramid,
            },
            com_reference: args.com_reference.0,
            tol: args.tol.0,
            cold: args.cold,
            time_limit_ms: args.time_limit_ms,
            accept_residuals: args.accept_residuals,
        },
    )?;
    let mut s = s;
    if let Some(f) = args.push_scale {
        if !(f.is_finite() && f >= 0.0) {
            return Err(format!("--push-scale {f} must be finite and non-negative"));
        }
        for p in &mut s.scenario.pushes {
            p.force *= f;
        }
    }
    let mut options = s.options.clone();
    options.stop_on_fall = !args.keep_going;
    let custom_hqp = args.pelvis_gain.is_some()
        || args.regularization.is_some()
        || args.base_weight.is_some()
        || args.angular_momentum.is_some()
        || args.cop_margin.is_some()
        || args.contact_task.is_some();
    let mut controller = if !custom_hqp {
        s.controller
            .make(&model, &args.solver, s.settings.clone())
            .map_err(|e| e.to_string())?
    } else {
        if s.controller != ControllerKind::WbcHqp {
            return Err(
                "--pelvis-gain, --base-weight, --angular-momentum, --cop-margin, \
                 --contact-task and --regularization apply to the wbc-hqp controller only"
                    .into(),
            );
        }
        let mut params = WbcHqpParams::default();
        if let Some(k) = args.pelvis_gain {
            if !(k.is_finite() && k > 0.0) {
                return Err(format!("--pelvis-gain {k} must be positive"));
            }
            params.kp_base = k;
        }
        if let Some(w) = args.base_weight {
            if !(w.is_finite() && w > 0.0) {
                return Err(format!("--base-weight {w} must be positive"));
            }
            params.base_weight = Some(w);
        }
        if let Some(m) = args.cop_margin {
            if !(m.is_finite() && m >= 0.0) {
                return Err(format!("--cop-margin {m} must be finite and non-negative"));
            }
            params.cop_margin = Some(m);
        }
        if let Some(t) = args.angular_momentum {
            params.angular_momentum = match t {
                AngularMomentum::Momentum => AngularMomentumTask::Momentum,
                AngularMomentum::Damping => AngularMomentumTask::Damping,
            };
        }
        if let Some(t) = args.contact_task {
            params.contact_task = match t {
                ContactRows::Points => ContactTask::Points,
                ContactRows::Feet => ContactTask::Feet,
            };
        }
        let mut cascade =
            HqpCascade::new(&args.solver, s.settings.clone()).map_err(|e| e.to_string())?;
        if let Some(eps) = args.regularization {
            if !(eps.is_finite() && eps >= 0.0) {
                return Err(format!(
                    "--regularization {eps} must be finite and non-negative"
                ));
            }
            cascade = cascade.with_regularization(eps);
        }
        Box::new(WbcHqpController::with_cascade(&model, cascade, params))
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let names: Vec<String> = model
        .contact_points()
        .iter()
        .map(|c| c.name.clone())
        .collect();
    let mut writer =
        SeriesWriter::create(&out.join("timeseries.csv"), &names).map_err(|e| e.to_string())?;
    let bar = progress(
        options.steps,
        format!(
            "{} {} {}",
            s.scenario.name,
            s.controller.name(),
            args.solver
        ),
    );
    let mut records: Vec<TickRecord> = Vec::with_capacity(options.steps);
    let summary = run_closed_loop(
        &model,
        &s.scenario,
        controller.as_mut(),
        &options,
        &mut |rec, _| {
            writer.write(rec)?;
            if rec.step % 50 == 0 {
                bar.set_position(rec.step as u64);
            }
            records.push(rec.clone());
            Ok(())
        },
    )
    .map_err(|e| e.to_string())?;
    let mut summary = summary;
    summary.tolerance = Some(args.tol.0.name().to_string());
    if let Some(k) = args.pelvis_gain {
        summary.controller = format!("{} + pelvis task (k = {k})", summary.controller);
    }
    if let Some(w) = args.base_weight {
        summary.controller = format!("{}, pelvis weight {w}", summary.controller);
    }
    if let Some(t) = &args.angular_momentum {
        summary.controller = format!(
            "{}, angular momentum: {}",
            summary.controller,
            value_name(t)
        );
    }
    if let Some(m) = args.cop_margin {
        summary.controller = format!("{}, CoP margin {m} m", summary.controller);
    }
    if let Some(t) = &args.contact_task {
        summary.controller = format!("{}, contact rows: {}", summary.controller, value_name(t));
    }
    if let Some(eps) = args.regularization {
        summary.controller = format!("{}, cascade ε = {eps:e}", summary.controller);
    }
    bar.finish_and_clear();
    writer.finish().map_err(|e| e.to_string())?;
    // The summary, with where it ran and what the solver is (reports/sim/table.py puts them in
    // its report's header).
    let mut record = serde_json::to_value(&summary).map_err(|e| e.to_string())?;
    if let Some(obj) = record.as_object_mut() {
        obj.insert(
            "environment".into(),
            serde_json::to_value(crate::environment::Environment::current())
                .map_err(|e| e.to_string())?,
        );
        obj.insert(
            "solver_version".into(),
            crate::environment::builtin_version(&args.solver).into(),
        );
    }
    crate::output::write_json(&out.join("summary.json"), &record)?;
    if !args.no_plots {
        plots(&out, &s.scenario, &summary, &records, &names).map_err(|e| format!("plots: {e}"))?;
    }
    if args.json {
        crate::output::print(&crate::output::json_line(&record)?)?;
    } else {
        print_summary(&summary);
    }
    Ok(())
}

fn print_summary(s: &Summary) {
    println!(
        "{} / {} / {} / {} ({} steps of {} requested, {:.3} s)",
        s.scenario,
        s.controller,
        s.solver,
        s.contact_model,
        s.steps_run,
        s.steps_requested,
        s.duration_s
    );
    match (s.fell, s.fell_at_s) {
        (true, Some(t)) => println!(
            "  FELL at {t:.3} s ({})",
            s.fall_reason.as_deref().unwrap_or("?")
        ),
        _ => println!("  upright"),
    }
    if let Some(e) = &s.error {
        println!("  error: {e}");
    }
    println!(
        "  COM error: max {:.4} m, rms {:.4} m",
        s.max_com_error, s.rms_com_error
    );
    println!(
        "  failed solves: {} (longest streak {})",
        s.failed_solves, s.longest_failure_streak
    );
    println!(
        "  solve time (µs): mean {:.0}, p99 {:.0}, max {:.0}",
        s.solve_time_us.mean, s.solve_time_us.p99, s.solve_time_us.max
    );
    println!(
        "  tick time (µs):  mean {:.0}, p99 {:.0}, max {:.0}",
        s.tick_time_us.mean, s.tick_time_us.p99, s.tick_time_us.max
    );
}
