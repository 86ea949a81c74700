//! A closed-loop run set up from the command line's choices (scenario, controller, duration,
//! contact model, solver settings): what `hqpbench sim` and `corpus generate --from-sim` share.

use std::time::Duration;

use dynamics::sim::FrictionModel;
use indicatif::ProgressBar;
use problems::control::{
    scenario_for_robot, Acceptance, ComReference, ContactModelKind, ControllerKind, RunOptions,
    Scenario,
};
use solvers::{Settings, ToleranceProfile};

/// Everything a run needs, parsed from the command line.
pub(crate) struct Setup {
    pub(crate) scenario: Scenario,
    pub(crate) controller: ControllerKind,
    pub(crate) options: RunOptions,
    pub(crate) settings: Settings,
}

/// What the command line chose for a run ([`setup`] checks it).
pub(crate) struct Choice<'a> {
    pub(crate) scenario: &'a str,
    pub(crate) controller: Option<ControllerKind>,
    pub(crate) duration: Option<f64>,
    pub(crate) steps: Option<usize>,
    pub(crate) contact_model: ContactModelKind,
    pub(crate) friction: FrictionModel,
    pub(crate) com_reference: ComReference,
    pub(crate) tol: ToleranceProfile,
    pub(crate) cold: bool,
    pub(crate) time_limit_ms: Option<f64>,
    pub(crate) accept_residuals: Option<f64>,
}

impl<'a> Choice<'a> {
    /// The defaults of `hqpbench sim` for `scenario`.
    pub(crate) fn new(scenario: &'a str) -> Self {
        Self {
            scenario,
            controller: None,
            duration: None,
            steps: None,
            contact_model: ContactModelKind::Unilateral,
            friction: FrictionModel::Cone,
            com_reference: ComReference::World,
            tol: ToleranceProfile::Default,
            cold: false,
            time_limit_ms: None,
            accept_residuals: None,
        }
    }
}

/// The run `choice` asks for on `robot`, checked: its scenario, controller, options and
/// solver settings, and the robot's model.
pub(crate) fn setup(
    robot: problems::robot::Robot,
    choice: &Choice<'_>,
) -> Result<(Setup, dynamics::Model), String> {
    let &Choice {
        scenario: name,
        controller,
        duration,
        steps,
        contact_model,
        friction,
        com_reference,
        tol,
        cold,
        time_limit_ms,
        accept_residuals,
    } = choice;
    let mut sc = scenario_for_robot(name, &robot).map_err(|e| e.to_string())?;
    let model = robot.model;
    let kind = controller.unwrap_or(sc.controller);
    sc.com_reference = com_reference;
    let n = match (duration, steps) {
        (Some(d), _) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(format!("duration {d} must be positive"));
            }
            (d / sc.dt).round().max(1.0) as usize
        }
        (None, Some(0)) => return Err("--steps must be at least 1".into()),
        (None, Some(s)) => s,
        (None, None) => sc.steps,
    };
    let mut settings = Settings::for_profile(tol);
    settings.warm_start = !cold;
    if let Some(ms) = time_limit_ms {
        if !(ms.is_finite() && ms > 0.0) {
            return Err(format!("time limit {ms} ms must be positive"));
        }
        settings.time_limit = Some(Duration::from_secs_f64(ms * 1e-3));
    }
    let mut options = RunOptions::new(n, contact_model).with_friction(friction);
    if let Some(tol) = accept_residuals {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(format!("--accept-residuals {tol} must be positive"));
        }
        if kind != ControllerKind::WbcQp {
            return Err("--accept-residuals applies to the wbc-qp controller only (the cascade does not return the point of a failed level)".into());
        }
        options.acceptance = Acceptance::Residuals(tol);
    }
    Ok((
        Setup {
            scenario: sc,
            controller: kind,
            options,
            settings,
        },
        model,
    ))
}

/// The progress bar of a run of `steps` ticks.
pub(crate) fn progress(steps: usize, label: String) -> ProgressBar {
    crate::output::progress(steps, &label, "ticks")
}
