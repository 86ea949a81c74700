//! Singular and inconsistent task stacks (DESIGN.md "Singular task stacks"): a generator of
//! labelled instances of every class over the thesis humanoid's postures, each stored with the
//! measured rank deficiency and condition number of its task matrices.
//!
//! Classes, and how each instance of a class is made (the i-th of a class cycles through the
//! five postures of [`Posture::ALL`]; from the second cycle on, joint angles and velocities get
//! seeded N(0, 0.05²) perturbations):
//!
//! - `redundant-contacts`: the thesis's contact set, four points per rigid foot — 12 rows of
//!   rank 6 per foot (24 of rank 11 on both feet: the legs have no yaw joint);
//! - `kinematic-singularity`: straight knees (hips, knees and ankles at zero), perturbed by
//!   up to 0.01 rad, approaching the legs' singularity;
//! - `conflicting-tasks`: the COM reference 0.3 m + 0.1 m·(i mod 5) ahead of the support
//!   polygon, which the dynamics and friction cone cannot follow;
//! - `infeasible-equalities`: desired contact-point accelerations drawn at random per point
//!   (σ = 1 m/s²), which no rigid foot can produce — the contact task has no exact solution;
//! - `near-duplicate-rows`: every foot point doubled by a twin 10⁻⁷ m away;
//! - `ill-conditioned`: the four points of each foot shrunk to a square of half-side
//!   0.1·10^(−(i mod 6)) m, from the thesis's 0.1 m down to 1 µm.
//!
//! wbc-qp and wbc-hqp instances come from all six classes. plan-hqp instances come from the
//! classes that make sense for the kinematic planner (`redundant-contacts` — its level 1 holds
//! every foot point —, `kinematic-singularity`, `conflicting-tasks`); plan-qp instances, which
//! have no robot state, from the chapter 5 scenarios with horizons swept over 20, 40, 80 and
//! 160 points (class `horizon-sweep`).

use std::collections::BTreeMap;

use dynamics::nalgebra::{Matrix3, Vector3};
use dynamics::{sample_models, Data, Model};
use serde::{Deserialize, Serialize};
use solvers::random::Rng;
use solvers::CscMatrix;

use crate::corpus::{Family, Instance, Problem};
use crate::plan_hqp::{build_plan_hqp, PlanHqpParams, PlanHqpTargets};
use crate::plan_qp::{
    build_plan_qp, Gait, PlanQpParams, PlanTargets, DEFAULT_FORCE_REGULARIZATION,
};
use crate::wbc_hqp::{build_wbc_hqp, WbcHqpParams};
use crate::wbc_qp::{build_wbc_qp, BalanceReferences, WbcQpParams};
use crate::{task_properties, ContactSet, Feet, Posture, ProblemError, RobotState, TaskProperties};

/// The singular-stack classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StackClass {
    /// Four contact points per rigid foot.
    RedundantContacts,
    /// Straight knees.
    KinematicSingularity,
    /// COM target outside the support polygon.
    ConflictingTasks,
    /// Contact accelerations no rigid foot can have.
    InfeasibleEqualities,
    /// Every contact point doubled 1e-7 m away.
    NearDuplicateRows,
    /// Contact points shrunk towards one point.
    IllConditioned,
    /// plan-qp horizons of 20 to 160 points.
    HorizonSweep,
}

impl StackClass {
    /// The classes of the balance families.
    pub const BALANCE: [StackClass; 6] = [
        Self::RedundantContacts,
        Self::KinematicSingularity,
        Self::ConflictingTasks,
        Self::InfeasibleEqualities,
        Self::NearDuplicateRows,
        Self::IllConditioned,
    ];

    /// Every class.
    pub const ALL: [StackClass; 7] = [
        Self::RedundantContacts,
        Self::KinematicSingularity,
        Self::ConflictingTasks,
        Self::InfeasibleEqualities,
        Self::NearDuplicateRows,
        Self::IllConditioned,
        Self::HorizonSweep,
    ];

    /// Name used in corpus files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::RedundantContacts => "redundant-contacts",
            Self::KinematicSingularity => "kinematic-singularity",
            Self::ConflictingTasks => "conflicting-tasks",
            Self::InfeasibleEqualities => "infeasible-equalities",
            Self::NearDuplicateRows => "near-duplicate-rows",
            Self::IllConditioned => "ill-conditioned",
            Self::HorizonSweep => "horizon-sweep",
        }
    }

    /// Parses a name of [`StackClass::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }

    /// The classes a family is generated from.
    pub fn for_family(family: Family) -> &'static [StackClass] {
        match family {
            Family::WbcQp | Family::WbcHqp => &Self::BALANCE,
            Family::PlanHqp => &[
                Self::RedundantContacts,
                Self::KinematicSingularity,
                Self::ConflictingTasks,
            ],
            Family::PlanQp => &[Self::HorizonSweep],
        }
    }
}

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerateOptions {
    /// Family.
    pub family: Family,
    /// Classes (empty: every class of the family).
    pub classes: Vec<StackClass>,
    /// Instances per class.
    pub count: usize,
    /// Seed.
    pub seed: u64,
}

/// A seed for instance `index` of `class`, derived from the corpus seed.
fn instance_seed(seed: u64, class: StackClass, index: usize) -> u64 {
    let mut r = Rng::new(seed ^ ((class as u64 + 1) << 32) ^ index as u64);
    r.next_u64()
}

/// Generates the instances (deterministic: the same options give the same instances).
pub fn generate(opts: &GenerateOptions) -> Result<Vec<Instance>, ProblemError> {
    let allowed = StackClass::for_family(opts.family);
    let classes: Vec<StackClass> = if opts.classes.is_empty() {
        allowed.to_vec()
    } else {
        opts.classes.clone()
    };
    if let Some(c) = classes.iter().find(|c| !allowed.contains(c)) {
        return Err(ProblemError::invalid(format!(
            "class {} is not generated for family {} (its classes: {})",
            c.name(),
            opts.family.name(),
            allowed
                .iter()
                .map(|c| c.name())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let mut out = Vec::new();
    for &class in &classes {
        for i in 0..opts.count {
            let seed = instance_seed(opts.seed, class, i);
            let mut inst = match opts.family {
                Family::WbcQp | Family::WbcHqp => balance_instance(opts.family, class, i, seed)?,
                Family::PlanHqp => plan_hqp_instance(class, i, seed)?,
                Family::PlanQp => plan_qp_instance(i, seed)?,
            };
            inst.id = format!("{}-{}-{i:04}", opts.family.name(), class.name());
            out.push(inst);
        }
    }
    Ok(out)
}

/// The robot, contacts and references of a balance instance of `class`.
struct BalanceSetup {
    model: Model,
    state: RobotState,
    contacts: ContactSet,
    refs: BalanceReferences,
    posture: Posture,
    parameters: BTreeMap<String, f64>,
}

fn foot_square(model: &Model, tag: &str, half: f64) -> Result<(Model, Vec<String>), ProblemError> {
    let mut m = model.clone();
    let mut names = Vec::new();
    for leg in ["1", "2"] {
        for (k, (sx, sz)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
            .iter()
            .enumerate()
        {
            let name = format!("{tag}{leg}_p{k}");
            m = m.with_contact_point(
                &name,
                &format!("foot{leg}"),
                Vector3::new(sx * half, 0.0, sz * half),
            )?;
            names.push(name);
        }
    }
    Ok((m, names))
}

fn balance_setup(
    class: StackClass,
    i: usize,
    seed: u64,
    mu: f64,
) -> Result<BalanceSetup, ProblemError> {
    let base = sample_models::thesis_humanoid();
    let mut rng = Rng::new(seed);
    let mut parameters = BTreeMap::new();
    let posture = match class {
        StackClass::KinematicSingularity => Posture::StraightKnees,
        _ => Posture::ALL[i % Posture::ALL.len()],
    };
    let sigma = match class {
        StackClass::KinematicSingularity => 0.01 * (i % 5) as f64 / 4.0,
        _ if i >= Posture::ALL.len() => 0.05,
        _ => 0.0,
    };
    parameters.insert("perturbation".into(), sigma);
    let state = posture.state(&base, sigma, &mut rng);
    let mut refs = BalanceReferences::initial(&base)?;
    let (model, contacts) = match class {
        StackClass::NearDuplicateRows => {
            let mut m = base.clone();
            let mut names: Vec<String> = Vec::new();
            let feet = ContactSet::flat(&base, posture.feet(), mu)?;
            for c in &feet.contacts {
                let cp = &base.contact_points()[c.point];
                let twin = format!("{}_twin", cp.name);
                let body = base.bodies()[cp.body].name.clone();
                m =
                    m.with_contact_point(&twin, &body, cp.position + Vector3::new(1e-7, 0.0, 0.0))?;
                names.push(cp.name.clone());
                names.push(twin);
            }
            parameters.insert("twin_distance".into(), 1e-7);
            let refs_names: Vec<&str> = names.iter().map(String::as_str).collect();
            let contacts = ContactSet::named(&m, &refs_names, mu, &Matrix3::identity())?;
            (m, contacts)
        }
        StackClass::IllConditioned => {
            let half = 0.1 * 10f64.powi(-((i % 6) as i32));
            parameters.insert("foot_half_size".into(), half);
            let (m, names) = foot_square(&base, "sq", half)?;
            let chosen: Vec<&str> = names
                .iter()
                .map(String::as_str)
                .filter(|n| posture.feet() == Feet::Both || n.starts_with("sq1"))
                .collect();
            let contacts = ContactSet::named(&m, &chosen, mu, &Matrix3::identity())?;
            (m, contacts)
        }
        _ => {
            let contacts = ContactSet::flat(&base, posture.feet(), mu)?;
            (base.clone(), contacts)
        }
    };
    match class {
        StackClass::ConflictingTasks => {
            let ahead = 0.3 + 0.1 * (i % 5) as f64;
            refs.com += Vector3::new(0.0, 0.0, ahead);
            parameters.insert("com_offset".into(), ahead);
        }
        StackClass::InfeasibleEqualities => {
            refs.contact_accelerations = (0..3 * contacts.len()).map(|_| rng.normal()).collect();
            parameters.insert("contact_acceleration_sigma".into(), 1.0);
        }
        _ => {}
    }
    Ok(BalanceSetup {
        model,
        state,
        contacts,
        refs,
        posture,
        parameters,
    })
}

/// Properties of every task and of the contact and momentum tasks stacked: with the feet held,
/// what is left of the momentum task — a kinematic singularity shows there, not in the contact
/// task alone (the floating base can still move the feet).
///
/// With `nv` (balance families, x starting with q̈) also the contact Jacobian's joint columns,
/// the map from joint rates to foot velocities relative to the base: a leg at its singularity
/// (straight knee) loses a rank there.
fn properties_of(tasks: &[(String, CscMatrix)], nv: Option<usize>) -> Vec<TaskProperties> {
    let mut props: Vec<TaskProperties> = tasks.iter().map(|(n, m)| task_properties(n, m)).collect();
    let find = |name: &str| tasks.iter().find(|(n, _)| n == name).map(|(_, m)| m);
    if let (Some(c), Some(m)) = (find("contact-acceleration"), find("momentum")) {
        if let Ok(stacked) = CscMatrix::vstack(&[c, m]) {
            props.push(task_properties("contacts+momentum", &stacked));
        }
    }
    if let (Some(c), Some(nv)) = (find("contact-acceleration"), nv) {
        let mut t = crate::assembly::Triplets::default();
        for (i, j, v) in c.iter() {
            if (6..nv).contains(&j) {
                t.push(i, j - 6, v);
            }
        }
        props.push(task_properties(
            "contact-joint-jacobian",
            &t.build(c.nrows(), nv - 6),
        ));
    }
    props
}

fn balance_instance(
    family: Family,
    class: StackClass,
    i: usize,
    seed: u64,
) -> Result<Instance, ProblemError> {
    let mu = if family == Family::WbcQp { 0.8 } else { 0.6 };
    let s = balance_setup(class, i, seed, mu)?;
    let mut data = Data::new(&s.model);
    let (problem, properties) = match family {
        Family::WbcQp => {
            let w = build_wbc_qp(
                &s.model,
                &mut data,
                &s.state,
                &s.contacts,
                &s.refs,
                &WbcQpParams::default(),
            )?;
            let props = properties_of(&w.tasks, Some(s.model.nv()));
            (Problem::Qp(w.qp), props)
        }
        _ => {
            let w = build_wbc_hqp(
                &s.model,
                &mut data,
                &s.state,
                &s.contacts,
                &s.refs,
                &WbcHqpParams::default(),
            )?;
            let tasks = w.task_matrices();
            (
                Problem::Hqp(w.hqp),
                properties_of(&tasks, Some(s.model.nv())),
            )
        }
    };
    Ok(Instance {
        id: String::new(),
        family,
        class: class.name().into(),
        scenario: format!("{}/{}", s.posture.name(), s.contacts.len()),
        time: 0.0,
        robot: s.model.name().to_string(),
        state: Some(s.state),
        seed,
        parameters: s.parameters,
        properties,
        problem,
    })
}

fn plan_hqp_instance(class: StackClass, i: usize, seed: u64) -> Result<Instance, ProblemError> {
    let model = sample_models::thesis_humanoid_noarms();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(seed);
    let mut parameters = BTreeMap::new();
    let (posture_name, mut q) = match class {
        StackClass::KinematicSingularity => {
            let mut q = dynamics::initial_posture(&model);
            for b in model.bodies().iter().filter(|b| b.joint.nv() == 1) {
                q[b.idx_q] = 0.0;
            }
            ("straight-legs", q)
        }
        _ => ("nominal", dynamics::initial_posture(&model)),
    };
    let sigma = if i > 0 { 0.05 } else { 0.0 };
    for b in model.bodies().iter().filter(|b| b.joint.nv() == 1) {
        q[b.idx_q] += sigma * rng.normal();
    }
    parameters.insert("perturbation".into(), sigma);
    dynamics::forward_kinematics(&model, &mut data, &q)?;
    // Feet targets: stance foot where it is, swing foot a step ahead.
    let step = 0.1 + 0.05 * (i % 4) as f64;
    parameters.insert("step".into(), step);
    let feet = model
        .contact_points()
        .iter()
        .enumerate()
        .map(|(k, cp)| {
            let p = data.o_m_i[cp.body].act_point(&cp.position);
            let lift = if cp.name.starts_with("foot2") {
                Vector3::new(0.0, 0.05, step)
            } else {
                Vector3::zeros()
            };
            (k, p + lift)
        })
        .collect();
    dynamics::com(&model, &mut data, &q)?;
    let mut com = data.com + Vector3::new(0.0, 0.0, 0.5 * step);
    if class == StackClass::ConflictingTasks {
        let ahead = 0.5 + 0.25 * (i % 4) as f64;
        com += Vector3::new(0.0, -0.3, ahead);
        parameters.insert("com_offset".into(), ahead);
    }
    let targets = PlanHqpTargets {
        feet,
        com,
        momentum: Vector3::zeros(),
        posture: dynamics::initial_posture(&model).as_slice().to_vec(),
    };
    let hqp = build_plan_hqp(
        &model,
        &mut data,
        q.as_slice(),
        &targets,
        &PlanHqpParams { gain: 80.0 },
    )?;
    let tasks: Vec<(String, CscMatrix)> = hqp
        .levels()
        .iter()
        .map(|l| (l.name.clone(), l.a.clone()))
        .collect();
    Ok(Instance {
        id: String::new(),
        family: Family::PlanHqp,
        class: class.name().into(),
        scenario: posture_name.into(),
        time: 0.0,
        robot: model.name().to_string(),
        state: Some(RobotState {
            q: q.as_slice().to_vec(),
            v: vec![0.0; model.nv()],
        }),
        seed,
        parameters,
        properties: properties_of(&tasks, None),
        problem: Problem::Hqp(hqp),
    })
}

/// Chapter 5 scenario parameters (DESIGN.md): (mass, Δt, distance, speed).
pub const CH5_SCENARIOS: [(&str, f64, f64, f64, f64); 4] = [
    ("ch5-1", 67.5, 1.0 / 80.0, 2.0, 2.0),
    ("ch5-2", 67.5, 1.0 / 80.0, 3.0, 3.0),
    ("ch5-3", 77.5, 1.0 / 100.0, 1.2, 1.5),
    ("ch5-4", 77.5, 1.0 / 100.0, 2.0, 2.5),
];

/// The (P1) parameters of a chapter 5 scenario with horizon `n`: the COM walks at the
/// scenario's speed for the horizon's duration, from 0 to speed·(n − 1)·Δt (at the thesis's
/// N = 80 that is the scenario's distance, up to one step).
pub fn ch5_plan_params(scenario: usize, n: usize) -> PlanQpParams {
    let (_, mass, dt, _dist, speed) = CH5_SCENARIOS[scenario % 4];
    let dist = speed * (n.max(2) - 1) as f64 * dt;
    PlanQpParams {
        dt,
        mass,
        gravity: Vector3::new(0.0, -9.81, 0.0),
        mu: 0.8,
        com_initial: (Vector3::zeros(), Vector3::new(0.0, 0.0, speed)),
        com_final: (Vector3::new(0.0, 0.0, dist), Vector3::new(0.0, 0.0, speed)),
        com_height: 0.9,
        foot_offsets: [-0.2, 0.2],
        force_regularization: DEFAULT_FORCE_REGULARIZATION,
    }
}

/// Properties of (P1)'s blocks at one point: its dynamics rows (the rows of point 1 over the
/// point's 29 variables) and one symplectic-Euler step (over two points). The whole equality
/// matrix (thousands of columns at N = 160) would need a dense SVD the size of the horizon; the
/// blocks repeat along it.
fn plan_qp_properties(qp: &solvers::Qp) -> Vec<TaskProperties> {
    use crate::plan_qp::VARS_PER_POINT as V;
    let a = qp.a();
    let block = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| {
        let mut t = crate::assembly::Triplets::default();
        for (i, j, v) in a.iter() {
            if rows.contains(&i) && cols.contains(&j) {
                t.push(i - rows.start, j - cols.start, v);
            }
        }
        t.build(rows.len(), cols.len())
    };
    let n = qp.n() / V;
    let euler = 9 * (n - 1);
    // Rows: 9 per step, then per point 12 (+1 per swing foot); point 1 follows point 0.
    let point0 = 12 + 1;
    vec![
        task_properties("symplectic-euler-step", &block(0..9, 0..2 * V)),
        task_properties(
            "dynamics-point",
            &block(euler + point0..euler + 2 * point0, V..2 * V),
        ),
    ]
}

fn plan_qp_instance(i: usize, seed: u64) -> Result<Instance, ProblemError> {
    let horizons = [20usize, 40, 80, 160];
    let n = horizons[i % 4];
    let scenario = (i / 4) % 4;
    let params = ch5_plan_params(scenario, n);
    let gait = Gait::alternating(n, 10);
    let targets = PlanTargets::initial(&params, &gait);
    let plan = build_plan_qp(&params, &gait, &targets)?;
    let mut parameters = BTreeMap::new();
    parameters.insert("horizon".into(), n as f64);
    parameters.insert("dt".into(), params.dt);
    Ok(Instance {
        id: String::new(),
        family: Family::PlanQp,
        class: StackClass::HorizonSweep.name().into(),
        scenario: CH5_SCENARIOS[scenario].0.into(),
        time: 0.0,
        robot: format!("point-mass {} kg", params.mass),
        state: None,
        seed,
        parameters,
        properties: plan_qp_properties(&plan.qp),
        problem: Problem::Qp(plan.qp),
    })
}
