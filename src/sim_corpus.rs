//! `corpus generate --from-sim`: the corpus of the instances met along a simulated run.

use std::path::Path;

use problems::control::{corpus_from_sim, ContactModelKind, ControllerKind, SCENARIO_NAMES};
use problems::corpus::write_corpus;
use solvers::ToleranceProfile;

use crate::models::robot_of;
use crate::sim_setup::{progress, setup, Choice};

/// `corpus generate --from-sim`: the instances of every `every`-th tick of a simulated run of
/// `scenario`, written as a corpus in `out`.
#[allow(clippy::too_many_arguments)]
pub fn corpus_from_sim_cmd(
    robot: Option<&Path>,
    name: &str,
    family: Option<&str>,
    solver: &str,
    every: usize,
    steps: Option<usize>,
    duration: Option<f64>,
    contact_model: ContactModelKind,
    tol: ToleranceProfile,
    out: &Path,
) -> Result<(), String> {
    if !SCENARIO_NAMES.contains(&name) {
        return Err(format!(
            "unknown scenario {name:?} (expected one of {})",
            SCENARIO_NAMES.join(", ")
        ));
    }
    let robot_arg = robot
        .map(|p| format!(" --robot {}", p.display()))
        .unwrap_or_default();
    let robot = robot_of(robot)?;
    let controller = match family {
        None => None,
        Some(c) => Some(
            ControllerKind::from_name(c)
                .ok_or_else(|| format!("unknown controller {c:?} (expected wbc-qp or wbc-hqp)"))?,
        ),
    };
    let (s, model) = setup(
        robot,
        &Choice {
            controller,
            duration,
            steps,
            contact_model,
            tol,
            ..Choice::new(name)
        },
    )?;
    let mut controller = s
        .controller
        .make(&model, solver, s.settings.clone())
        .map_err(|e| e.to_string())?;
    let bar = progress(
        s.options.steps,
        format!("{name} {} {solver}", s.controller.name()),
    );
    bar.set_position(0);
    let (insts, summary) =
        corpus_from_sim(&model, &s.scenario, controller.as_mut(), every, &s.options)
            .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let tol_arg = match tol {
        ToleranceProfile::Default => String::new(),
        t => format!(" --tol {}", t.name()),
    };
    let cmd = format!(
        "hqpbench corpus generate --from-sim {name}{robot_arg} --family {} --solver {solver} --every {every} --steps {} --contact-model {}{tol_arg}",
        s.controller.name(),
        s.options.steps,
        contact_model.name()
    );
    write_corpus(out, &insts, &cmd).map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {} instances to {} ({} of {} steps simulated{}, {} failed solves)",
        insts.len(),
        out.display(),
        summary.steps_run,
        summary.steps_requested,
        if summary.fell {
            format!(", fell at {:.3} s", summary.fell_at_s.unwrap_or(0.0))
        } else {
            String::new()
        },
        summary.failed_solves
    );
    Ok(())
}
