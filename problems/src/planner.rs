//! The hierarchical whole-body walking planner of chapter 5 (Fig. 5.2): the centroidal planner
//! solves plan-qp (P1) with the chosen solver; the kinematic planner runs plan-hqp (table 5.1)
//! at every planning point with the HQP cascade over the same solver and integrates q; the two
//! exchange angular momentum, COM and footholds until the plan stops changing.
//!
//! Frames: (P1) plans the COM relative to its initial position (r_i = 0 in the thesis's
//! scenarios); the kinematic planner works in the world frame of the robot model, whose initial
//! COM is c₀, so r_world = c₀ + r_plan. The footholds lie `com_height` below the COM, the height
//! of the initial COM above the feet.

use std::time::{Duration, Instant};

use dynamics::nalgebra::{DVector, Vector3};
use dynamics::{
    centroidal_momentum_matrix, com, difference, forward_kinematics, initial_posture, integrate,
    sample_models, Data, Model,
};
use serde::{Deserialize, Serialize};
use solvers::hqp::HqpCascade;
use solvers::{solver_by_name, Runner, Settings, Status, ToleranceProfile};

use crate::corpus::{Family, Instance, Problem};
use crate::plan_hqp::{build_plan_hqp, PlanHqpParams, PlanHqpTargets};
use crate::plan_qp::{
    build_plan_qp, offsets, Gait, PlanQp, PlanQpParams, PlanTargets, DEFAULT_FORCE_REGULARIZATION,
};
use crate::{task_properties, ProblemError, RobotState};

/// A chapter 5 planning scenario.
#[derive(Clone, Debug)]
pub struct PlanScenario {
    /// Name (`ch5-1` …).
    pub name: String,
    /// The robot (a chapter 5 variant with point feet).
    pub model: Model,
    /// (P1)'s parameters.
    pub params: PlanQpParams,
    /// Horizon N.
    pub horizon: usize,
    /// Points per single-support phase (the thesis: 10).
    pub period: usize,
    /// Swing-foot lift height (m).
    pub lift: f64,
}

/// The four scenarios of DESIGN.md: (name, arms, Δt, distance, speed).
const SCENARIOS: [(&str, bool, f64, f64, f64); 4] = [
    ("ch5-1", false, 1.0 / 80.0, 2.0, 2.0),
    ("ch5-2", false, 1.0 / 80.0, 3.0, 3.0),
    ("ch5-3", true, 1.0 / 100.0, 1.2, 1.5),
    ("ch5-4", true, 1.0 / 100.0, 2.0, 2.5),
];

/// Names of the scenarios.
pub fn scenario_names() -> Vec<&'static str> {
    SCENARIOS.iter().map(|s| s.0).collect()
}

impl PlanScenario {
    /// A scenario by name, with horizon `horizon` (the thesis: 80). The COM goes from 0 to the
    /// scenario's distance at its speed; with another horizon the distance scales so that the
    /// speed is kept: distance · (N − 1)/79 (at N = 80, the scenario's own distance).
    pub fn by_name(name: &str, horizon: usize) -> Result<Self, ProblemError> {
        let &(_, arms, dt, dist, speed) =
            SCENARIOS.iter().find(|s| s.0 == name).ok_or_else(|| {
                ProblemError::invalid(format!(
                    "unknown planning scenario {name:?} (expected {})",
                    scenario_names().join(", ")
                ))
            })?;
        if horizon < 12 {
            return Err(ProblemError::invalid(
                "the horizon needs at least 12 points (one step and a touchdown)",
            ));
        }
        let model = if arms {
            sample_models::thesis_humanoid_arms_ch5()
        } else {
            sample_models::thesis_humanoid_noarms()
        };
        let q0 = initial_posture(&model);
        let mut data = Data::new(&model);
        let c0 = *com(&model, &mut data, &q0)?;
        forward_kinematics(&model, &mut data, &q0)?;
        let foot = model
            .contact_points()
            .first()
            .ok_or_else(|| ProblemError::invalid("the planning model has no contact point"))?;
        let foot_y = data.o_m_i[foot.body].act_point(&foot.position).y;
        let distance = dist * (horizon - 1) as f64 / 79.0;
        let params = PlanQpParams {
            dt,
            mass: model.mass(),
            gravity: model.gravity(),
            mu: 0.8,
            com_initial: (Vector3::zeros(), Vector3::new(0.0, 0.0, speed)),
            com_final: (
                Vector3::new(0.0, 0.0, distance),
                Vector3::new(0.0, 0.0, speed),
            ),
            com_height: c0.y - foot_y,
            foot_offsets: [-0.2, 0.2],
            force_regularization: DEFAULT_FORCE_REGULARIZATION,
        };
        Ok(Self {
            name: name.to_string(),
            model,
            params,
            horizon,
            period: 10,
            lift: 0.05,
        })
    }
}

/// How the planner runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerSettings {
    /// Solver name for (P1) and for the cascade of every plan-hqp.
    pub solver: String,
    /// The HQP method of the kinematic stage when it is not the cascade over `solver`: a name
    /// of [`solvers::HQP_SOLVER_NAMES`] (`hqp-ns`) or of another QP solver for the cascade.
    #[serde(default)]
    pub hqp_solver: Option<String>,
    /// Tolerance profile of the solves.
    pub profile: ToleranceProfile,
    /// Outer iterations at most (k_max of Fig. 5.2).
    pub max_outer: usize,
    /// Stop when the residual (see [`OuterIteration::residual`]) falls below this.
    pub tolerance: f64,
    /// Extra contact-only IK steps per point to remove the second-order drift of the feet.
    pub contact_corrections: usize,
    /// Tikhonov term ε of the kinematic HQPs ((5.14): ε/2 q̇ᵀq̇). The kinematic hierarchy is
    /// ill-conditioned (angular momentum nearly dependent on the feet and COM levels); with
    /// ε = 1e-8 the plans of different solvers part by tenths of a weight in force after the
    /// exchange amplifies their tolerance-level differences, with 1e-6 they agree to 1e-7 m in
    /// COM (measured on ch5-2, N = 20).
    pub ik_regularization: f64,
    /// Time limit of every solve (a plan-qp or a plan-hqp level).
    pub time_limit: Option<Duration>,
    /// Relaxation ω of the exchange: targets ← (1 − ω) targets + ω (kinematic plan). The
    /// undamped exchange (ω = 1, Fig. 5.2 as printed) can oscillate and diverge.
    pub relaxation: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            solver: "dr-ipm".into(),
            hqp_solver: None,
            profile: ToleranceProfile::High,
            max_outer: 20,
            tolerance: 1e-2,
            contact_corrections: 3,
            relaxation: 0.5,
            ik_regularization: 1e-6,
            time_limit: Some(Duration::from_secs(10)),
        }
    }
}

/// One planning point of the final plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanPoint {
    /// Time (s).
    pub t: f64,
    /// COM of the centroidal plan (plan frame).
    pub com: Vector3<f64>,
    /// COM velocity of the centroidal plan.
    pub com_velocity: Vector3<f64>,
    /// Angular momentum of the centroidal plan.
    pub momentum: Vector3<f64>,
    /// COM of the kinematic plan (plan frame).
    pub kinematic_com: Vector3<f64>,
    /// Angular momentum of the kinematic plan (A_G,ang q̇).
    pub kinematic_momentum: Vector3<f64>,
    /// Contact forces of both feet, normalised by the weight.
    pub forces: [Vector3<f64>; 2],
    /// Which feet are on the ground.
    pub stance: [bool; 2],
    /// Configuration of the kinematic plan.
    pub q: Vec<f64>,
    /// Largest distance of a foot point from its target after the point's IK.
    pub contact_error: f64,
    /// Achieved slack norm of each plan-hqp level at this point (first IK step).
    pub level_slacks: [f64; 4],
}

/// Statistics of one outer iteration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OuterIteration {
    /// The convergence residual: the larger of the COM change over the COM height and the
    /// angular-momentum change over m·v·h (dimensionless).
    pub residual: f64,
    /// Largest change of the COM target over the points (m).
    pub com_change: f64,
    /// Largest change of the angular-momentum target over the points (kg·m²/s).
    pub momentum_change: f64,
    /// Wall time of the iteration.
    pub time: Duration,
    /// Status of (P1).
    pub plan_qp_status: Status,
    /// Iterations of (P1).
    pub plan_qp_iterations: u32,
    /// plan-hqp solves that failed.
    pub failed_ik: usize,
}

/// The planner's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanResult {
    /// Scenario name.
    pub scenario: String,
    /// Solver name.
    pub solver: String,
    /// The final plan.
    pub points: Vec<PlanPoint>,
    /// Per outer iteration.
    pub outer: Vec<OuterIteration>,
    /// Whether the targets converged within the tolerance.
    pub converged: bool,
    /// ‖r[N] − r_f‖ of the final centroidal plan.
    pub final_com_error: f64,
    /// ‖ṙ[N] − ṙ_f‖.
    pub final_velocity_error: f64,
    /// Largest distance between the kinematic and the centroidal COM over the plan (NaN when
    /// no kinematic pass ran).
    pub max_com_tracking_error: f64,
    /// Largest foot-point error over the plan (NaN when no kinematic pass ran).
    pub max_contact_error: f64,
    /// Largest slack of each plan-hqp level over the plan (NaN when no kinematic pass ran).
    pub max_level_slacks: [f64; 4],
    /// Total wall time.
    pub total_time: Duration,
}

/// Where foot j's point should be at point k: on its foothold in stance; in swing, moving from
/// the previous foothold to the next one along z with a sine lift.
fn foot_target(
    targets: &PlanTargets,
    gait: &Gait,
    k: usize,
    j: usize,
    lift: f64,
    start: Vector3<f64>,
) -> Vector3<f64> {
    if gait.stance[k][j] {
        return targets.footholds[k][j];
    }
    // The swing phase around k.
    let mut a = k;
    while a > 0 && !gait.stance[a - 1][j] {
        a -= 1;
    }
    let mut b = k;
    while b + 1 < gait.len() && !gait.stance[b + 1][j] {
        b += 1;
    }
    let from = if a == 0 {
        start
    } else {
        targets.footholds[a - 1][j]
    };
    let to = targets.footholds[k][j];
    let s = (k - a + 1) as f64 / (b - a + 2) as f64;
    from + s * (to - from) + Vector3::new(0.0, lift * (std::f64::consts::PI * s).sin(), 0.0)
}

/// Runs the planner. With `emit`, every plan-qp and plan-hqp instance met is appended to it.
pub fn plan(
    scenario: &PlanScenario,
    settings: &PlannerSettings,
    mut emit: Option<&mut Vec<Instance>>,
) -> Result<PlanResult, ProblemError> {
    solver_by_name(&settings.solver).map_err(|e| ProblemError::invalid(e.to_string()))?;
    let hqp_solver = settings.hqp_solver.as_deref().unwrap_or(&settings.solver);
    solvers::check_solver_name(hqp_solver).map_err(|e| ProblemError::invalid(e.to_string()))?;
    let start = Instant::now();
    let model = &scenario.model;
    let n = scenario.horizon;
    let dt = scenario.params.dt;
    let gait = Gait::alternating(n, scenario.period);
    let mut targets = PlanTargets::initial(&scenario.params, &gait);
    let mut data = Data::new(model);
    let q0 = initial_posture(model);
    let c0 = *com(model, &mut data, &q0)?;
    forward_kinematics(model, &mut data, &q0)?;
    let (feet, feet_start) = feet_of(model, &data, c0);
    let mut qp_settings = Settings::for_profile(settings.profile);
    qp_settings.max_iterations = Some(2000);
    qp_settings.time_limit = settings.time_limit;
    let mut qp_runner = Runner::new(
        solver_by_name(&settings.solver).map_err(|e| ProblemError::invalid(e.to_string()))?,
        qp_settings.clone(),
    );
    let eps = settings.ik_regularization;
    let cascade = HqpCascade::new(hqp_solver, qp_settings.clone())
        .map_err(|e| ProblemError::invalid(e.to_string()))?
        .with_regularization(eps);
    let correction = HqpCascade::new(hqp_solver, qp_settings)
        .map_err(|e| ProblemError::invalid(e.to_string()))?
        .with_regularization(eps);
    let mut kinematic = Kinematic {
        scenario,
        settings,
        gait: &gait,
        feet: &feet,
        feet_start: &feet_start,
        c0,
        q0: &q0,
        gain: PlanHqpParams { gain: 1.0 / dt },
        data,
        cascade,
        correction,
    };
    let mut outer = Vec::new();
    let mut points = Vec::new();
    let mut converged = false;
    let (mut final_com_error, mut final_velocity_error) = (f64::NAN, f64::NAN);
    for it in 0..settings.max_outer {
        let t_iter = Instant::now();
        // Centroidal planner.
        let plan = build_plan_qp(&scenario.params, &gait, &targets)?;
        if let Some(out) = emit.as_deref_mut() {
            out.push(plan_qp_instance(scenario, &plan, it, &targets));
        }
        let sol = qp_runner
            .solve(&plan.qp, None)
            .unwrap_or_else(|e| solvers::Solution::setup_error(&e));
        if sol.status != Status::Solved {
            outer.push(OuterIteration {
                residual: f64::NAN,
                com_change: f64::NAN,
                momentum_change: f64::NAN,
                time: t_iter.elapsed(),
                plan_qp_status: sol.status,
                plan_qp_iterations: sol.iterations,
                failed_ik: 0,
            });
            break;
        }
        let x = &sol.x;
        final_com_error =
            (PlanQp::block(x, n - 1, offsets::COM) - scenario.params.com_final.0).norm();
        final_velocity_error =
            (PlanQp::block(x, n - 1, offsets::COM_VELOCITY) - scenario.params.com_final.1).norm();
        // Kinematic planner.
        let pass = kinematic.pass(&targets, x, it, emit.as_deref_mut())?;
        let (residual, com_change, momentum_change) =
            exchange(scenario, settings, &mut targets, &pass);
        points = pass.points;
        outer.push(OuterIteration {
            residual,
            com_change,
            momentum_change,
            time: t_iter.elapsed(),
            plan_qp_status: sol.status,
            plan_qp_iterations: sol.iterations,
            failed_ik: pass.failed_ik,
        });
        if residual < settings.tolerance {
            converged = true;
            break;
        }
    }
    Ok(PlanResult {
        scenario: scenario.name.clone(),
        solver: match &settings.hqp_solver {
            Some(h) if h != &settings.solver => format!("{}+{h}", settings.solver),
            _ => settings.solver.clone(),
        },
        max_com_tracking_error: f64::NAN,
        max_contact_error: f64::NAN,
        max_level_slacks: [f64::NAN; 4],
        points,
        outer,
        converged,
        final_com_error,
        final_velocity_error,
        total_time: start.elapsed(),
    }
    .with_kinematic_maxima())
}

/// The foot points (one per leg on the chapter 5 models: the contact point index and the leg)
/// and where they start, relative to the COM `c0` (plan frame); `data` holds the forward
/// kinematics of the initial posture.
fn feet_of(
    model: &Model,
    data: &Data,
    c0: Vector3<f64>,
) -> (Vec<(usize, usize)>, Vec<Vector3<f64>>) {
    let feet: Vec<(usize, usize)> = model
        .contact_points()
        .iter()
        .enumerate()
        .filter_map(|(i, cp)| {
            let leg = if cp.name.starts_with("foot1") {
                0
            } else if cp.name.starts_with("foot2") {
                1
            } else {
                return None;
            };
            Some((i, leg))
        })
        .collect();
    let feet_start: Vec<Vector3<f64>> = feet
        .iter()
        .map(|&(i, _)| {
            let cp = &model.contact_points()[i];
            data.o_m_i[cp.body].act_point(&cp.position) - c0
        })
        .collect();
    (feet, feet_start)
}

/// The kinematic planner of one outer iteration: what stays the same from one iteration to
/// the next, with its buffers and cascades.
struct Kinematic<'a> {
    scenario: &'a PlanScenario,
    settings: &'a PlannerSettings,
    gait: &'a Gait,
    /// Foot points and their legs ([`feet_of`]).
    feet: &'a [(usize, usize)],
    /// Where the feet start, relative to `c0`.
    feet_start: &'a [Vector3<f64>],
    /// Initial COM.
    c0: Vector3<f64>,
    /// Initial posture.
    q0: &'a DVector<f64>,
    gain: PlanHqpParams,
    data: Data,
    /// The cascade of the plan-hqp of every point.
    cascade: HqpCascade,
    /// The cascade of the contact-only corrections.
    correction: HqpCascade,
}

/// What a kinematic pass over the horizon gives.
struct KinematicPass {
    points: Vec<PlanPoint>,
    /// Achieved COM of each point (relative to `c0`).
    com: Vec<Vector3<f64>>,
    /// Achieved angular momentum of each point (zero at the first).
    momentum: Vec<Vector3<f64>>,
    /// Points whose plan-hqp failed.
    failed_ik: usize,
}

impl Kinematic<'_> {
    /// The kinematic plan along (P1)'s solution `x`: at every point the plan-hqp towards its COM,
    /// momentum, feet and posture, integrated, then the contact corrections.
    fn pass(
        &mut self,
        targets: &PlanTargets,
        x: &[f64],
        it: usize,
        mut emit: Option<&mut Vec<Instance>>,
    ) -> Result<KinematicPass, ProblemError> {
        let (scenario, settings, gait) = (self.scenario, self.settings, self.gait);
        let (c0, q0) = (self.c0, self.q0);
        let model = &scenario.model;
        let n = scenario.horizon;
        let dt = scenario.params.dt;
        let data = &mut self.data;
        let mut q = q0.clone();
        let mut q_prev = q0.clone();
        let mut failed_ik = 0;
        let mut new_points = Vec::with_capacity(n);
        let mut new_com = Vec::with_capacity(n);
        let mut new_momentum = Vec::with_capacity(n);
        for k in 0..n {
            let r = PlanQp::block(x, k, offsets::COM);
            let kmom = PlanQp::block(x, k, offsets::MOMENTUM);
            let foot_targets: Vec<(usize, Vector3<f64>)> = self
                .feet
                .iter()
                .zip(self.feet_start)
                .map(|(&(i, leg), s)| {
                    (
                        i,
                        c0 + foot_target(targets, gait, k, leg, scenario.lift, *s),
                    )
                })
                .collect();
            let mut posture = q0.clone();
            // The posture target moves the base with the planned COM.
            for a in 0..3 {
                posture[a] = q0[a] + r[a];
            }
            let t = PlanHqpTargets {
                feet: foot_targets.clone(),
                com: c0 + r,
                momentum: kmom,
                posture: posture.as_slice().to_vec(),
            };
            let hqp = build_plan_hqp(model, data, q.as_slice(), &t, &self.gain)?;
            if let Some(out) = emit.as_deref_mut() {
                out.push(plan_hqp_instance(scenario, &hqp, it, k, &q));
            }
            let s = self.cascade.solve(&hqp);
            let mut slacks = [f64::NAN; 4];
            for (l, r) in s.levels.iter().zip(slacks.iter_mut()) {
                *r = l.eq_slack_norm;
            }
            if s.status != Status::Solved {
                failed_ik += 1;
            } else {
                let mut next = q.clone();
                integrate(model, &q, &s.x, dt, &mut next)?;
                q = next;
            }
            correct_contacts(
                model,
                data,
                &mut self.correction,
                settings.contact_corrections,
                &mut q,
                &foot_targets,
                c0 + r,
            )?;
            let err = contact_error(model, data, &q, &foot_targets)?;
            // Achieved COM and angular momentum of the kinematic plan.
            let c = *com(model, data, &q)? - c0;
            let mut v = DVector::zeros(model.nv());
            difference(model, &q_prev, &q, &mut v)?;
            v /= dt;
            let ag = centroidal_momentum_matrix(model, data, &q)?;
            let h = ag.rows(0, 3) * &v;
            let kin_momentum = Vector3::new(h[0], h[1], h[2]);
            q_prev = q.clone();
            new_com.push(c);
            new_momentum.push(if k == 0 {
                Vector3::zeros()
            } else {
                kin_momentum
            });
            new_points.push(PlanPoint {
                t: k as f64 * dt,
                com: r,
                com_velocity: PlanQp::block(x, k, offsets::COM_VELOCITY),
                momentum: kmom,
                kinematic_com: c,
                kinematic_momentum: kin_momentum,
                forces: [
                    PlanQp::block(x, k, offsets::FORCES),
                    PlanQp::block(x, k, offsets::FORCES + 3),
                ],
                stance: gait.stance[k],
                q: q.as_slice().to_vec(),
                contact_error: err,
                level_slacks: slacks,
            });
        }
        Ok(KinematicPass {
            points: new_points,
            com: new_com,
            momentum: new_momentum,
            failed_ik,
        })
    }
}

/// At most `corrections` contact-only corrections of the feet's second-order drift at `q`
/// (the first two levels of the plan-hqp towards `foot_targets`, COM target `com_target`),
/// stopping once the feet are within 1e-9 or a correction fails.
fn correct_contacts(
    model: &Model,
    data: &mut Data,
    correction: &mut HqpCascade,
    corrections: usize,
    q: &mut DVector<f64>,
    foot_targets: &[(usize, Vector3<f64>)],
    com_target: Vector3<f64>,
) -> Result<(), ProblemError> {
    for _ in 0..corrections {
        if contact_error(model, data, q, foot_targets)? < 1e-9 {
            break;
        }
        let t = PlanHqpTargets {
            feet: foot_targets.to_vec(),
            com: com_target,
            momentum: Vector3::zeros(),
            posture: q.as_slice().to_vec(),
        };
        let h = build_plan_hqp(model, data, q.as_slice(), &t, &PlanHqpParams { gain: 1.0 })?;
        let one =
            solvers::hqp::Hqp::new(h.n(), vec![h.levels()[0].clone(), h.levels()[1].clone()])?;
        let c = correction.solve(&one);
        if c.status != Status::Solved {
            break;
        }
        let mut next = q.clone();
        integrate(model, q, &c.x, 1.0, &mut next)?;
        *q = next;
    }
    Ok(())
}

/// The exchange: the kinematic plan's COM and momentum become (P1)'s targets (relaxed by
/// `settings.relaxation`). Returns the residual, the COM change and the momentum change.
fn exchange(
    scenario: &PlanScenario,
    settings: &PlannerSettings,
    targets: &mut PlanTargets,
    pass: &KinematicPass,
) -> (f64, f64, f64) {
    let n = scenario.horizon;
    let (new_com, new_momentum) = (&pass.com, &pass.momentum);
    let com_change = (0..n)
        .map(|k| (new_com[k] - targets.com[k]).norm())
        .fold(0.0, f64::max);
    let momentum_change = (0..n)
        .map(|k| (new_momentum[k] - targets.momentum[k]).norm())
        .fold(0.0, f64::max);
    // Dimensionless: COM change over the COM height, momentum change over m·v·h (the
    // momentum of the whole mass at walking speed about a lever arm of the COM height).
    let h = scenario.params.com_height;
    let speed = scenario.params.com_initial.1.norm().max(0.1);
    let residual = (com_change / h).max(momentum_change / (scenario.params.mass * speed * h));
    let w = settings.relaxation.clamp(0.0, 1.0);
    for k in 0..n {
        targets.com[k] = (1.0 - w) * targets.com[k] + w * new_com[k];
        targets.momentum[k] = (1.0 - w) * targets.momentum[k] + w * new_momentum[k];
    }
    (residual, com_change, momentum_change)
}

impl PlanResult {
    /// Fills the largest COM tracking error, contact error and level slacks over the points.
    fn with_kinematic_maxima(mut self) -> Self {
        let points = &self.points;
        // No kinematic pass ran (the first plan-qp failed): the kinematic measures are unknown,
        // not zero.
        let none = points.is_empty();
        let max_or_unknown = |v: f64| if none { f64::NAN } else { v };
        self.max_level_slacks = {
            let mut m = [if none { f64::NAN } else { 0.0 }; 4];
            for p in points {
                for (a, b) in m.iter_mut().zip(&p.level_slacks) {
                    *a = a.max(*b);
                }
            }
            m
        };
        self.max_com_tracking_error = max_or_unknown(
            points
                .iter()
                .map(|p| (p.kinematic_com - p.com).norm())
                .fold(0.0, f64::max),
        );
        self.max_contact_error =
            max_or_unknown(points.iter().map(|p| p.contact_error).fold(0.0, f64::max));
        self
    }
}

/// Largest distance of a foot point from its target at q.
fn contact_error(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    feet: &[(usize, Vector3<f64>)],
) -> Result<f64, ProblemError> {
    forward_kinematics(model, data, q)?;
    Ok(feet
        .iter()
        .map(|(i, t)| {
            let cp = &model.contact_points()[*i];
            (data.o_m_i[cp.body].act_point(&cp.position) - t).norm()
        })
        .fold(0.0, f64::max))
}

fn plan_qp_instance(
    scenario: &PlanScenario,
    plan: &PlanQp,
    outer: usize,
    _targets: &PlanTargets,
) -> Instance {
    let mut parameters = std::collections::BTreeMap::new();
    parameters.insert("horizon".into(), scenario.horizon as f64);
    parameters.insert("outer_iteration".into(), outer as f64);
    Instance {
        id: format!("plan-qp-{}-outer{outer:02}", scenario.name),
        family: Family::PlanQp,
        class: "trajectory".into(),
        scenario: scenario.name.clone(),
        time: 0.0,
        robot: format!("point-mass {} kg", scenario.params.mass),
        state: None,
        seed: 0,
        parameters,
        properties: vec![task_properties(
            "equalities-first-step",
            &first_rows(plan.qp.a(), 9),
        )],
        problem: Problem::Qp(plan.qp.clone()),
    }
}

fn plan_hqp_instance(
    scenario: &PlanScenario,
    hqp: &solvers::hqp::Hqp,
    outer: usize,
    k: usize,
    q: &DVector<f64>,
) -> Instance {
    let mut parameters = std::collections::BTreeMap::new();
    parameters.insert("outer_iteration".into(), outer as f64);
    parameters.insert("point".into(), k as f64);
    Instance {
        id: format!("plan-hqp-{}-outer{outer:02}-k{k:03}", scenario.name),
        family: Family::PlanHqp,
        class: "trajectory".into(),
        scenario: scenario.name.clone(),
        time: k as f64 * scenario.params.dt,
        robot: scenario.model.name().to_string(),
        state: Some(RobotState {
            q: q.as_slice().to_vec(),
            v: vec![0.0; scenario.model.nv()],
        }),
        seed: 0,
        parameters,
        properties: hqp
            .levels()
            .iter()
            .map(|l| task_properties(&l.name, &l.a))
            .collect(),
        problem: Problem::Hqp(hqp.clone()),
    }
}

/// The first `rows` rows of a matrix.
fn first_rows(m: &solvers::CscMatrix, rows: usize) -> solvers::CscMatrix {
    let keep: Vec<usize> = (0..rows.min(m.nrows())).collect();
    m.select_rows(&keep, &vec![1.0; keep.len()])
}
