//! The closed loop: a controller against the contact simulator, one tick per step.
//!
//! At step k (t = k Δt) the loop reads the simulated state, measures the COM, the centroidal
//! momentum and the base tilt, checks the fall criterion, sets the references (the COM target
//! of the scenario, fed forward when it moves), runs one controller tick and steps the
//! simulator with its torques. Each step gives a [`TickRecord`]; the run ends after the
//! requested steps, at a fall (recorded, and by default the run stops there) or at a
//! simulation error (a state that is no longer finite: reported in [`Summary::error`] and
//! counted as a fall).
//!
//! **Fall criterion.** The robot has fallen when its COM is lower above the initial support
//! height than `fall_height_fraction` (0.5) of its initial height, or when the base (pelvis)
//! is tilted more than `fall_tilt_deg` (45°) from upright.
//!
//! **Contacts given to the controller.** The scenario's nominal set (both feet, or foot 1 in
//! single-leg stance) with the frames of the surfaces under them, every tick, whether the
//! points touch or not: the thesis's controller assumes its feet stay put, and a fixed
//! contact set keeps the instance's structure fixed so that the solver's symbolic work is
//! reused tick to tick. When a foot tips or slips the controller does not know it — which
//! is what the unilateral simulator exposes.

use std::time::{Duration, Instant};

use dynamics::nalgebra::{DVector, Vector3};
use dynamics::sim::{
    BilateralSettings, ContactModel, FrictionModel, SimError, SimSettings, Simulator,
    UnilateralSettings,
};
use dynamics::spatial::quat_to_matrix;
use dynamics::{centroidal_momentum, Data, Model};
use serde::{Deserialize, Serialize};
use solvers::Status;

use super::summary::{Accumulator, Stats, Summary};
use super::{
    BuiltInstance, CaptureReference, CaptureSettings, ComReference, Controller, Scenario, TickInput,
};
use crate::wbc_qp::BalanceReferences;
use crate::{ProblemError, RobotState};

/// Which contact model the simulator uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModelKind {
    /// Unilateral contacts with Coulomb friction (PGS).
    Unilateral,
    /// The thesis's glued feet (4.22) on the nominal contact points.
    Bilateral,
}

impl ContactModelKind {
    /// Every contact model.
    pub const ALL: [Self; 2] = [Self::Unilateral, Self::Bilateral];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Unilateral => "unilateral",
            Self::Bilateral => "bilateral",
        }
    }

    /// Parses a name of [`ContactModelKind::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// Options of a closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// Steps to simulate (the scenario's `steps` for the thesis's duration).
    pub steps: usize,
    /// Contact model.
    pub contact_model: ContactModelKind,
    /// Settings of the unilateral model (friction cone by default).
    pub unilateral: UnilateralSettings,
    /// Baumgarte α of the bilateral model (table 4.3: 25).
    pub alpha: f64,
    /// CFM β of the bilateral model (table 4.3: 1e-3).
    pub beta: f64,
    /// Keep the instance built at every `k`-th tick (ticks 0, k, 2k, …), for the corpus.
    pub keep_every: Option<usize>,
    /// Fall when the COM height above the initial support is below this fraction of its
    /// initial value.
    pub fall_height_fraction: f64,
    /// Fall when the base tilts more than this (degrees).
    pub fall_tilt_deg: f64,
    /// Stop at the first fall.
    pub stop_on_fall: bool,
    /// Which solves the controller uses (set on it at the start of the run).
    pub acceptance: super::Acceptance,
    /// Settings of the capture-point reference (used when the scenario's COM reference is
    /// [`ComReference::Capture`]).
    pub capture: CaptureSettings,
}

impl RunOptions {
    /// The defaults for `steps` steps with `contact_model`.
    pub fn new(steps: usize, contact_model: ContactModelKind) -> Self {
        Self {
            steps,
            contact_model,
            unilateral: UnilateralSettings::default(),
            alpha: 25.0,
            beta: 1e-3,
            keep_every: None,
            fall_height_fraction: 0.5,
            fall_tilt_deg: 45.0,
            stop_on_fall: true,
            acceptance: super::Acceptance::Status,
            capture: CaptureSettings::default(),
        }
    }

    /// Sets the friction set of the unilateral model.
    pub fn with_friction(mut self, friction: FrictionModel) -> Self {
        self.unilateral.pgs.friction = friction;
        self
    }
}

/// One tick of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TickRecord {
    /// Step index.
    pub step: usize,
    /// Time at the start of the step (s).
    pub time: f64,
    /// COM (world).
    pub com: [f64; 3],
    /// COM target (world).
    pub com_ref: [f64; 3],
    /// ‖COM − target‖.
    pub com_error: f64,
    /// Centroidal momentum h_G, [angular; linear].
    pub momentum: [f64; 6],
    /// h_G − h_ref, with h_ref = [0; m ṙ_target].
    pub momentum_error: [f64; 6],
    /// Normal contact force of every model contact point over the step (N; 0 when not in
    /// contact), along its surface normal.
    pub normal_forces: Vec<f64>,
    /// External force acting in the step (world, N).
    pub push: [f64; 3],
    /// Solver status.
    pub status: Status,
    /// Whether the solve failed (the last torques were applied).
    pub failed: bool,
    /// Whether an unsolved status was accepted on its residuals ([`super::Acceptance`]).
    pub accepted_unsolved: bool,
    /// Solver iterations (summed over levels).
    pub iterations: u32,
    /// Solver setup + solve time (µs).
    pub solve_time_us: f64,
    /// Controller tick time, building included (µs).
    pub tick_time_us: f64,
    /// Simulator step time (µs).
    pub sim_time_us: f64,
    /// Contact candidates in the simulator (bilateral: glued points).
    pub contacts: usize,
    /// Contacts carrying load.
    pub loaded_contacts: usize,
    /// PGS sweeps.
    pub pgs_iterations: u32,
    /// Largest slip speed of a loaded contact after the step (m/s).
    pub max_slip_speed: f64,
    /// Deepest penetration (unilateral) or largest anchor offset (bilateral), m.
    pub max_penetration: f64,
    /// Base tilt from upright (degrees).
    pub base_tilt_deg: f64,
}

/// An instance kept along the run, with the state that produced it.
pub struct KeptInstance {
    /// Step index.
    pub step: usize,
    /// Time (s).
    pub time: f64,
    /// The state.
    pub state: RobotState,
    /// The instance.
    pub instance: BuiltInstance,
}

/// What [`run_closed_loop`] calls after every tick: the record, and the instance when kept.
pub type TickObserver<'a> =
    dyn FnMut(&TickRecord, Option<KeptInstance>) -> Result<(), ProblemError> + 'a;

/// The angle of the base's upward axis `up` (base coordinates) from the world's y.
fn base_tilt_deg(q: &[f64], up: &Vector3<f64>) -> f64 {
    let r = quat_to_matrix(&[q[3], q[4], q[5], q[6]]);
    (r.row(1) * up)[0].clamp(-1.0, 1.0).acos().to_degrees()
}

fn to3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Runs `controller` in `scenario` for `options.steps` steps. `on_tick` sees every record, and
/// the instance of every `options.keep_every`-th tick; an error it returns stops the run and is
/// returned. A simulation error does not: it ends the run with [`Summary::error`] set.
pub fn run_closed_loop(
    model: &Model,
    scenario: &Scenario,
    controller: &mut dyn Controller,
    options: &RunOptions,
    on_tick: &mut TickObserver,
) -> Result<Summary, ProblemError> {
    if !controller.set_acceptance(options.acceptance) {
        return Err(ProblemError::invalid(format!(
            "the {} controller only uses solves with status solved",
            controller.kind().name()
        )));
    }
    let contacts = scenario.contact_set(model)?;
    let support = scenario.support_surfaces(model)?;
    let points: Vec<usize> = contacts.contacts.iter().map(|c| c.point).collect();
    let contact = match options.contact_model {
        ContactModelKind::Unilateral => ContactModel::Unilateral(options.unilateral.clone()),
        ContactModelKind::Bilateral => ContactModel::Bilateral(BilateralSettings {
            alpha: options.alpha,
            beta: options.beta,
            points: points.clone(),
        }),
    };
    let settings = SimSettings {
        dt: scenario.dt,
        contact,
    };
    let q0 = DVector::from_column_slice(&scenario.initial.q);
    let v0 = DVector::from_column_slice(&scenario.initial.v);
    let sim_err = |e: SimError| ProblemError::invalid(format!("simulator: {e}"));
    let mut sim = Simulator::new(
        model,
        scenario.world.clone(),
        settings,
        scenario.pushes.clone(),
        &q0,
        &v0,
    )
    .map_err(sim_err)?;
    let mut data = Data::new(model);
    let com0 = *dynamics::com(model, &mut data, &q0)?;
    let h0 = com0.y - scenario.support_height;
    let mass = model.mass();
    let (kp, kv) = controller.com_gains();
    let mut capture = match scenario.com_reference {
        ComReference::Capture => Some(CaptureReference::new(model, scenario, options.capture)?),
        _ => None,
    };
    let mut refs = BalanceReferences {
        com: com0,
        posture: scenario.posture.clone(),
        contact_accelerations: Vec::new(),
    };
    let ncp = model.contact_points().len();

    let mut summary = Summary {
        scenario: scenario.name.clone(),
        robot: model.name().to_string(),
        controller: controller.kind().name().into(),
        solver: controller.solver().into(),
        contact_model: options.contact_model.name().into(),
        friction: match options.contact_model {
            ContactModelKind::Unilateral => {
                format!("{:?}", options.unilateral.pgs.friction).to_lowercase()
            }
            ContactModelKind::Bilateral => "glued".into(),
        },
        com_reference: scenario.com_reference.name().into(),
        dt: scenario.dt,
        tolerance: None,
        steps_requested: options.steps,
        steps_run: 0,
        duration_s: 0.0,
        fell: false,
        fell_at_s: None,
        fall_reason: None,
        error: None,
        max_com_error: 0.0,
        rms_com_error: 0.0,
        max_linear_momentum_error: 0.0,
        max_angular_momentum_error: 0.0,
        failed_solves: 0,
        longest_failure_streak: 0,
        accepted_unsolved: 0,
        acceptance: match options.acceptance {
            super::Acceptance::Status => "status".into(),
            super::Acceptance::Residuals(t) => format!("residuals {t:e}"),
        },
        solve_time_us: Stats::default(),
        solver_update_time_us: Stats::default(),
        dynamics_time_us: Stats::default(),
        update_time_us: Stats::default(),
        tick_time_us: Stats::default(),
        sim_time_us: Stats::default(),
        iterations: Stats::default(),
        max_penetration: 0.0,
        max_slip_speed: 0.0,
        failure_statuses: Vec::new(),
    };
    let mut acc = Accumulator::default();
    let mut state = RobotState {
        q: scenario.initial.q.clone(),
        v: scenario.initial.v.clone(),
    };
    for step in 0..options.steps {
        let t = step as f64 * scenario.dt;
        state.q.copy_from_slice(sim.q().as_slice());
        state.v.copy_from_slice(sim.v().as_slice());
        centroidal_momentum(model, &mut data, &state.q, &state.v)?;
        let com = data.com;
        let h = data.hg;
        let tilt = base_tilt_deg(&state.q, &scenario.base_up);
        if summary.fell_at_s.is_none() {
            let reason = if com.y - scenario.support_height < options.fall_height_fraction * h0 {
                Some("com-height")
            } else if tilt > options.fall_tilt_deg {
                Some("base-tilt")
            } else {
                None
            };
            if let Some(r) = reason {
                summary.fell = true;
                summary.fell_at_s = Some(t);
                summary.fall_reason = Some(r.into());
                if options.stop_on_fall {
                    break;
                }
            }
        }
        let (target, target_velocity) = match &mut capture {
            None => {
                let (target, velocity) = scenario.com_target(&com0, &support, t);
                refs.com = target + velocity * (kv / kp);
                (target, velocity)
            }
            Some(c) => {
                let lin = Vector3::new(h[3], h[4], h[5]);
                let r = c.request(scenario, &com, &(lin / mass), (kp, kv), t);
                refs.com =
                    CaptureReference::com_target(&com, &lin, mass, &r.acceleration, (kp, kv));
                (r.target, r.target_velocity)
            }
        };
        let keep = options.keep_every.is_some_and(|k| k > 0 && step % k == 0);
        let input = TickInput {
            state: &state,
            contacts: &contacts,
            refs: &refs,
            time: t,
            keep_instance: keep,
        };
        let result = match controller.tick(&input) {
            Ok(r) => r,
            Err(e) => {
                summary.error = Some(format!("controller at t = {t:.3} s: {e}"));
                break;
            }
        };
        let push = sim.active_external_force();
        let s0 = Instant::now();
        let stepped = sim.step(result.torques);
        let sim_time = s0.elapsed();
        let info = match stepped {
            Ok(info) => info,
            Err(e) => {
                summary.error = Some(format!("simulator at t = {t:.3} s: {e}"));
                summary.fell = true;
                summary.fell_at_s.get_or_insert(t);
                summary
                    .fall_reason
                    .get_or_insert_with(|| "simulation-error".into());
                break;
            }
        };
        let mut normal = vec![0.0; ncp];
        for c in sim.contacts() {
            normal[c.point] = sim.contact_forces()[c.point].dot(&c.frame.column(0).into_owned());
        }
        let err = com - target;
        let mut herr = [0.0; 6];
        for k in 0..3 {
            herr[k] = h[k];
            herr[3 + k] = h[3 + k] - mass * target_velocity[k];
        }
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        let rec = TickRecord {
            step,
            time: t,
            com: to3(&com),
            com_ref: to3(&target),
            com_error: err.norm(),
            momentum: [h[0], h[1], h[2], h[3], h[4], h[5]],
            momentum_error: herr,
            normal_forces: normal,
            push: to3(&push),
            status: result.status,
            failed: result.failed,
            accepted_unsolved: result.accepted_unsolved,
            iterations: result.iterations,
            solve_time_us: us(result.solve_time),
            tick_time_us: us(result.tick_time),
            sim_time_us: us(sim_time),
            contacts: info.contacts,
            loaded_contacts: info.loaded_contacts,
            pgs_iterations: info.iterations,
            max_slip_speed: info.max_slip_speed,
            max_penetration: info.max_penetration,
            base_tilt_deg: tilt,
        };
        acc.add(
            &mut summary,
            &rec,
            &herr,
            scenario.dt,
            [
                us(result.solver_update_time),
                us(result.dynamics_time),
                us(result.update_time),
            ],
        );
        let kept = result.instance.map(|instance| KeptInstance {
            step,
            time: t,
            state: state.clone(),
            instance,
        });
        on_tick(&rec, kept)?;
    }
    acc.finish(&mut summary);
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_tilt_is_the_angle_of_the_pelvis_from_upright() {
        let half = 30f64.to_radians() / 2.0;
        let q = [0.0, 0.0, 0.0, half.cos(), 0.0, 0.0, half.sin()];
        assert!((base_tilt_deg(&q, &Vector3::y()) - 30.0).abs() < 1e-9);
        // A turn about the vertical is no tilt.
        let q = [0.0, 0.0, 0.0, half.cos(), 0.0, half.sin(), 0.0];
        assert!(base_tilt_deg(&q, &Vector3::y()).abs() < 1e-6);
        // A URDF robot stands up with its base's z along the world's y: upright, no tilt; its
        // base's y (the thesis's up) lies flat.
        let [w, x, y, z] = dynamics::sample_models::urdf_upright_quaternion();
        let q = [0.0, 0.0, 0.0, w, x, y, z];
        assert!(base_tilt_deg(&q, &Vector3::z()).abs() < 1e-6);
        assert!((base_tilt_deg(&q, &Vector3::y()) - 90.0).abs() < 1e-6);
    }
}
