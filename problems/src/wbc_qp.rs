//! `wbc-qp`: the chapter 3 whole-body balance QP in elastic mode ((3.13)–(3.32), annex C.1).
//!
//! x = [q̈, τ, λ, β] with four weighted tasks stacked as A x = b (3.29):
//!
//! 1. (3.17)/(3.18) dynamics and friction basis: [M −Sᵀ −Jᵀ 0; 0 0 I −W] x = [−h; 0]
//! 2. (3.22) contact acceleration: [J 0 0 0] x = −J̇q̇
//! 3. (3.25)–(3.26) centroidal momentum: [A_G 0 0 0] x = ḣ_des − Ȧ_G q̇ with
//!    ḣ_des = [−k_G k; m k_p (r_d − r) − k_v l]
//! 4. (3.27)–(3.28) posture of the joints: [0 I 0 0 0] x = k_p (q_d − q) − k_v q̇ (annex C.1's T4
//!    acts on the n_J joint accelerations, which is what gives the thesis's 96 equalities)
//!
//! and the friction cone β ≥ 0 as w₁[0 0 0 −I] x ≤ 0 (3.30). The elastic program (3.31) adds
//! u₁, v₁ (one per equality row) and u₂, v₂ (one per inequality row), all non-negative, with
//! A x − b + u₁ = v₁ and G x − d + u₂ ≤ v₂, penalised by γ eᵀ(u + v). The cost is
//! ½τᵀτ (3.32) plus annex C.1's identity on every x variable (Q = diag(0, I, I, 0) + I, i.e.
//! 2 on τ and λ, 1 on q̈ and β) plus annex C.1's δ = 1e-6 on the slacks.
//!
//! For the thesis humanoid on both feet (n_c = 8): x has 24 + 18 + 24 + 32 = 98 variables, A has
//! 48 + 24 + 6 + 18 = 96 rows, G 32 rows, so (3.31) has 98 + 2·96 + 2·32 = 354 variables, 96
//! equalities and 32 + 2·96 + 2·32 = 288 inequalities. Here the 256 sign constraints of the
//! slacks are stored as lower bounds (lb = 0), so the QP has 354 variables, 96 equality rows,
//! 32 inequality rows and 256 finite lower bounds — the same 288 inequalities.

use dynamics::nalgebra::{DMatrix, DVector, Vector3};
use dynamics::spatial::{quat_to_matrix, so3_log};
use dynamics::{
    centroidal_dynamics, contact_kinematics, crba, nonlinear_effects, validate_configuration,
    validate_velocity, Data, Model,
};
use serde::{Deserialize, Serialize};
use solvers::{CscMatrix, Qp};

use crate::assembly::{check_finite, Source, SourcedTriplets, TreeStructure, ValueMap};
use crate::contacts::{ContactSet, CopRows};
use crate::{ProblemError, RobotState};

/// Weights, gains and penalties of the chapter 3 controller (annex C.1's values as defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WbcQpParams {
    /// Task weights w₁…w₄ (dynamics, contacts, momentum, posture): (1000, 100, 1, 1).
    pub weights: [f64; 4],
    /// Elastic penalty γ (1e6).
    pub gamma: f64,
    /// Regularisation of the slack variables in the cost (annex C.1's δ = 1e-6).
    pub slack_regularization: f64,
    /// Add annex C.1's identity to the cost of every x variable.
    pub identity_cost: bool,
    /// COM gain k_p of (3.26) (10).
    pub kp_com: f64,
    /// COM damping k_v of (3.26) (2√10).
    pub kv_com: f64,
    /// Angular-momentum gain k_G of (3.26) (annex C.1: 40).
    pub k_momentum: f64,
    /// Posture gain of (3.27) (annex C.1: 40).
    pub kp_posture: f64,
    /// Posture damping of (3.27) (2√40).
    pub kv_posture: f64,
    /// Gain of an optional pelvis-orientation task appended to the posture task (0, the
    /// default: off, as in annex C.1, whose T4 acts on the joints only). When positive the task
    /// also asks the base's angular acceleration for k log(Rᵀ) − 2√k ω (critically damped
    /// towards upright), with the posture task's weight.
    #[serde(default)]
    pub kp_base: f64,
    /// Weight of the pelvis-orientation rows (`None`: the posture task's w₄, so that they are
    /// least squares with the joints; larger holds the pelvis before the joint angles).
    #[serde(default)]
    pub base_weight: Option<f64>,
    /// Weight of the angular rows of the momentum task, k̇ = −k_G k (`None`: the task's w₃, as
    /// in (3.29); smaller makes it a damping the linear momentum — the COM — goes before,
    /// so that the robot may use angular momentum when the COM needs it).
    #[serde(default)]
    pub angular_weight: Option<f64>,
    /// Centre-of-pressure constraints per foot ([`crate::contacts::CopRows`]) with this margin
    /// (m), elastic rows of the inequality G weighted w₁ as the friction cone (`None`, the
    /// default: none, as in annex C.1).
    #[serde(default)]
    pub cop_margin: Option<f64>,
}

impl Default for WbcQpParams {
    fn default() -> Self {
        Self {
            weights: [1000.0, 100.0, 1.0, 1.0],
            gamma: 1e6,
            slack_regularization: 1e-6,
            identity_cost: true,
            kp_com: 10.0,
            kv_com: 2.0 * 10f64.sqrt(),
            k_momentum: 40.0,
            kp_posture: 40.0,
            kv_posture: 2.0 * 40f64.sqrt(),
            kp_base: 0.0,
            base_weight: None,
            angular_weight: None,
            cop_margin: None,
        }
    }
}

/// The references a balance controller tracks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BalanceReferences {
    /// Desired COM position r_d (world).
    pub com: Vector3<f64>,
    /// Desired joint angles q_d (n_J).
    pub posture: Vec<f64>,
    /// Desired accelerations of the contact points (3 per contact, world), the right-hand side
    /// J q̈ + J̇q̇ = a_d of the contact task; empty means zero (feet at rest, (3.20)).
    #[serde(default)]
    pub contact_accelerations: Vec<f64>,
}

impl BalanceReferences {
    /// The thesis's references: the COM and joint angles of the initial posture (annex C.1
    /// targets the COM of the initial stance).
    pub fn initial(model: &Model) -> Result<Self, ProblemError> {
        let q = dynamics::initial_posture(model);
        let mut data = Data::new(model);
        let com = *dynamics::com(model, &mut data, &q)?;
        Ok(Self {
            com,
            posture: q.as_slice()[7..].to_vec(),
            contact_accelerations: Vec::new(),
        })
    }

    /// The contact task's right-hand side a_d − J̇q̇ (3 per contact), into `out`.
    pub(crate) fn contact_rhs_into(
        &self,
        jdot_v: &DVector<f64>,
        out: &mut [f64],
    ) -> Result<(), ProblemError> {
        let a = &self.contact_accelerations;
        if !a.is_empty() && a.len() != jdot_v.len() {
            return Err(ProblemError::invalid(format!(
                "{} desired contact accelerations for {} contact rows",
                a.len(),
                jdot_v.len()
            )));
        }
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(ProblemError::invalid(format!(
                "desired contact acceleration [{i}] is not finite"
            )));
        }
        for (i, (o, v)) in out.iter_mut().zip(jdot_v.iter()).enumerate() {
            *o = a.get(i).copied().unwrap_or(0.0) - v;
        }
        Ok(())
    }
}

/// Where each block of variables and rows sits in a wbc-qp instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WbcQpLayout {
    /// Velocity dimension.
    pub nv: usize,
    /// Actuated joints.
    pub na: usize,
    /// Contacts.
    pub nc: usize,
    /// Offset of q̈.
    pub qdd: usize,
    /// Offset of τ.
    pub tau: usize,
    /// Offset of λ.
    pub lambda: usize,
    /// Offset of β.
    pub beta: usize,
    /// Number of core variables [q̈, τ, λ, β].
    pub n_core: usize,
    /// Offsets of u₁, v₁, u₂, v₂.
    pub slacks: [usize; 4],
    /// Rows of the four tasks (dynamics + basis, contacts, momentum, posture).
    pub task_rows: [usize; 4],
}

impl WbcQpLayout {
    /// τ in a solution.
    pub fn torques<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[self.tau..self.tau + self.na]
    }

    /// λ in a solution (3 per contact, world).
    pub fn forces<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[self.lambda..self.lambda + 3 * self.nc]
    }

    /// q̈ in a solution.
    pub fn accelerations<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[self.qdd..self.qdd + self.nv]
    }

    /// β in a solution.
    pub fn pyramid_weights<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[self.beta..self.beta + 4 * self.nc]
    }
}

/// A wbc-qp instance: the QP, its layout, and its four (unweighted) task matrices on x.
#[derive(Clone, Debug)]
pub struct WbcQp {
    /// The elastic QP (3.31).
    pub qp: Qp,
    /// Variable and row layout.
    pub layout: WbcQpLayout,
    /// The task matrices A₁…A₄ (unweighted, over [q̈, τ, λ, β]) and the inequality G, named.
    pub tasks: Vec<(String, CscMatrix)>,
}

/// The robot quantities every balance formulation needs at one state, in buffers made once for
/// a model and a number of contacts and refilled in place by [`BalanceTerms::compute`].
pub(crate) struct BalanceTerms {
    /// M (nv × nv; 0 × 0 when the formulation needs no mass matrix).
    pub m: DMatrix<f64>,
    /// h = C q̇ + g (nv; empty without the mass matrix).
    pub h: DVector<f64>,
    /// Contact Jacobian, 3 rows per contact of the set (world).
    pub j: DMatrix<f64>,
    /// J̇q̇ of the contacts.
    pub jdot_v: DVector<f64>,
    /// A_G (6 × nv).
    pub ag: DMatrix<f64>,
    /// b_G = Ȧ_G q̇.
    pub bg: DVector<f64>,
    /// h_G = A_G q̇.
    pub hg: DVector<f64>,
    /// COM (world).
    pub com: Vector3<f64>,
    /// Positions of the contacts of the set (world).
    pub contact_positions: Vec<Vector3<f64>>,
    need_mass: bool,
    /// The state as vectors, for the model's checks.
    q: DVector<f64>,
    v: DVector<f64>,
}

impl BalanceTerms {
    /// Buffers for `model` and `nc` contacts; `need_mass` adds M and h.
    pub fn new(model: &Model, nc: usize, need_mass: bool) -> Self {
        let nv = model.nv();
        let nm = if need_mass { nv } else { 0 };
        Self {
            m: DMatrix::zeros(nm, nm),
            h: DVector::zeros(nm),
            j: DMatrix::zeros(3 * nc, nv),
            jdot_v: DVector::zeros(3 * nc),
            ag: DMatrix::zeros(6, nv),
            bg: DVector::zeros(6),
            hg: DVector::zeros(6),
            com: Vector3::zeros(),
            contact_positions: vec![Vector3::zeros(); nc],
            need_mass,
            q: DVector::zeros(model.nq()),
            v: DVector::zeros(nv),
        }
    }

    /// M and h (when asked for at [`BalanceTerms::new`]), the contact Jacobian and J̇q̇ of the
    /// contacts in `contacts`, A_G, b_G, h_G and the COM at `state`, into the buffers (nothing
    /// is allocated unless the state is rejected).
    pub fn compute(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        contacts: &ContactSet,
    ) -> Result<(), ProblemError> {
        if state.q.len() != self.q.len() || state.v.len() != self.v.len() {
            // The model's own message for a state of the wrong size.
            state.validate(model)?;
            return Err(ProblemError::invalid("the state does not fit the model"));
        }
        self.q.as_mut_slice().copy_from_slice(&state.q);
        self.v.as_mut_slice().copy_from_slice(&state.v);
        validate_configuration(model, &self.q)?;
        validate_velocity(model, &self.v)?;
        if contacts.len() != self.contact_positions.len() {
            return Err(ProblemError::invalid(format!(
                "{} contacts for buffers of {}",
                contacts.len(),
                self.contact_positions.len()
            )));
        }
        let (q, v) = (&state.q, &state.v);
        if self.need_mass {
            self.m.copy_from(crba(model, data, q)?);
            self.h.copy_from(nonlinear_effects(model, data, q, v)?);
        }
        contact_kinematics(model, data, q, v)?;
        for (c, contact) in contacts.contacts.iter().enumerate() {
            let p = contact.point;
            if p >= model.contact_points().len() {
                return Err(ProblemError::invalid(format!(
                    "contact point index {p} out of range"
                )));
            }
            self.j
                .rows_mut(3 * c, 3)
                .copy_from(&data.contact_jacobian.rows(3 * p, 3));
            self.jdot_v
                .rows_mut(3 * c, 3)
                .copy_from(&data.contact_bias.rows(3 * p, 3));
            self.contact_positions[c] = data.contact_positions[p];
        }
        let (ag, bg) = centroidal_dynamics(model, data, q, v)?;
        self.ag.copy_from(ag);
        self.bg.as_mut_slice().copy_from_slice(bg.as_slice());
        self.hg.as_mut_slice().copy_from_slice(data.hg.as_slice());
        self.com = data.com;
        for (what, vec) in [("h", &self.h), ("J̇q̇", &self.jdot_v), ("b_G", &self.bg)] {
            check_finite(what, vec)?;
        }
        Ok(())
    }

    /// ḣ_des of (3.26): [−k_G k; m k_p (r_d − r) − k_v l].
    pub fn momentum_rate_reference(
        &self,
        mass: f64,
        com_ref: &Vector3<f64>,
        kp: f64,
        kv: f64,
        kg: f64,
    ) -> [f64; 6] {
        let mut out = [0.0; 6];
        for i in 0..3 {
            out[i] = -kg * self.hg[i];
            out[3 + i] = mass * kp * (com_ref[i] - self.com[i]) - kv * self.hg[3 + i];
        }
        out
    }
}

/// Checks that a model is a floating-base robot with only one-degree-of-freedom joints after
/// the base (so that joint angles and rates align, q[7 + i] ↔ v[6 + i]).
pub(crate) fn check_floating(model: &Model) -> Result<usize, ProblemError> {
    if !model.is_floating_base() {
        return Err(ProblemError::invalid(
            "balance formulations need a floating-base model",
        ));
    }
    if model.nq() != model.nv() + 1 {
        return Err(ProblemError::invalid(
            "only revolute joints are supported after the base",
        ));
    }
    Ok(model.nv() - 6)
}

/// The posture acceleration of (3.27) on the joints, k_p (q_d − q) − k_v q̇, into `out` (one
/// entry per joint).
pub(crate) fn posture_reference_into(
    state: &RobotState,
    posture: &[f64],
    (kp, kv): (f64, f64),
    out: &mut [f64],
) -> Result<(), ProblemError> {
    let qa = state.joint_angles();
    if posture.len() != qa.len() {
        return Err(ProblemError::invalid(format!(
            "posture reference has {} angles, the robot {} joints",
            posture.len(),
            qa.len()
        )));
    }
    if let Some(i) = posture.iter().position(|v| !v.is_finite()) {
        return Err(ProblemError::invalid(format!(
            "posture reference [{i}] is not finite"
        )));
    }
    for (o, ((q, v), qd)) in out
        .iter_mut()
        .zip(qa.iter().zip(state.joint_rates()).zip(posture))
    {
        *o = kp * (qd - q) - kv * v;
    }
    Ok(())
}

/// The pelvis-orientation reference of the optional base task: the base's angular
/// acceleration k log(Rᵀ) − 2√k ω that turns it back to upright (R = I) with critical damping,
/// in base coordinates (as the base's angular velocity ω = v[0..3] and acceleration q̈[0..3]).
pub(crate) fn base_orientation_reference(state: &RobotState, kp: f64) -> [f64; 3] {
    let r = quat_to_matrix(&[state.q[3], state.q[4], state.q[5], state.q[6]]);
    let e = so3_log(&r.transpose());
    let kv = 2.0 * kp.sqrt();
    [
        kp * e[0] - kv * state.v[0],
        kp * e[1] - kv * state.v[1],
        kp * e[2] - kv * state.v[2],
    ]
}

/// The contacts' bodies, checking their point indices.
pub(crate) fn contact_bodies(
    model: &Model,
    contacts: &ContactSet,
) -> Result<Vec<usize>, ProblemError> {
    contacts
        .contacts
        .iter()
        .map(|c| match model.contact_points().get(c.point) {
            Some(p) => Ok(p.body),
            None => Err(ProblemError::invalid(format!(
                "contact point index {} out of range",
                c.point
            ))),
        })
        .collect()
}

/// Value slots of the wbc-qp structure: M, J, A_G (column-major), the CoP rows'
/// coefficients.
const SLOT_M: usize = 0;
const SLOT_J: usize = 1;
const SLOT_AG: usize = 2;
const SLOT_COP: usize = 3;

/// The wbc-qp instance of one robot and contact set, built once and refilled in place.
///
/// [`WbcQpBuilder::new`] makes the structure: the elastic QP (3.31) with the structural
/// sparsity of the kinematic tree (every instance of one robot and contact set has the same
/// pattern), and a map from each stored entry of A that changes with the state to the
/// dynamics quantity it comes from. [`WbcQpBuilder::fill`] then computes M, h, J, J̇q̇, A_G and
/// b_G at a state into held buffers and writes the values of A and b through the QP's value
/// setters (P, q, G, h and the bounds do not depend on the state): no triplets, no sort, no
/// allocation. The QP keeps its pattern id, so a [`solvers::Runner`] takes each tick's
/// problem as a numeric update.
pub struct WbcQpBuilder {
    contacts: ContactSet,
    params: WbcQpParams,
    layout: WbcQpLayout,
    nq: usize,
    mass: f64,
    terms: BalanceTerms,
    qp: Qp,
    a_map: ValueMap,
    a_values: Vec<f64>,
    b: Vec<f64>,
    /// The CoP rows ([`WbcQpParams::cop_margin`]), their coefficients, and the map and buffer
    /// of G's values (only with CoP rows: G is constant otherwise).
    cop: Option<CopRows>,
    cop_values: Vec<f64>,
    g_map: Option<ValueMap>,
    g_values: Vec<f64>,
    /// The contact task's and the posture task's right-hand sides before weighting.
    contact_rhs: Vec<f64>,
    posture_rhs: Vec<f64>,
    /// The unweighted task matrices (pattern with constants) and their maps.
    tasks: Vec<(&'static str, CscMatrix, ValueMap)>,
}

impl WbcQpBuilder {
    /// The structure of the wbc-qp instances of `model` with `contacts` and `params`.
    pub fn new(
        model: &Model,
        contacts: &ContactSet,
        params: WbcQpParams,
    ) -> Result<Self, ProblemError> {
        let na = check_floating(model)?;
        let body_of_contact = contact_bodies(model, contacts)?;
        let nv = model.nv();
        let nc = contacts.len();
        let structure = TreeStructure::new(model);
        let (qdd, tau, lambda, beta) = (0, nv, nv + na, nv + na + 3 * nc);
        let n_core = beta + 4 * nc;
        let [w1, w2, w3, w4] = params.weights;
        let r1 = nv + 3 * nc;
        let r2 = 3 * nc;
        let r3 = 6;
        let r4 = na + if params.kp_base > 0.0 { 3 } else { 0 };
        let ra = r1 + r2 + r3 + r4;
        let cop = match params.cop_margin {
            Some(m) => Some(CopRows::new(contacts, &body_of_contact, m)?),
            None => None,
        };
        let rg = 4 * nc + cop.as_ref().map_or(0, CopRows::rows);

        // Task matrices on the core variables (unweighted).
        let mut t1 = SourcedTriplets::default();
        t1.dense(0, qdd, SLOT_M, (nv, nv), 1.0, |i, k| {
            structure.mass_entry(i, k)
        });
        t1.identity(6, tau, na, -1.0);
        t1.dense_transposed(0, lambda, SLOT_J, (3 * nc, nv), -1.0, |k, r| {
            structure.moves(body_of_contact[r / 3], k)
        });
        t1.identity(nv, lambda, 3 * nc, 1.0);
        for (c, contact) in contacts.contacts.iter().enumerate() {
            let w = contact.basis();
            for i in 0..3 {
                for k in 0..4 {
                    t1.push(nv + 3 * c + i, beta + 4 * c + k, Source::Const(-w[(i, k)]));
                }
            }
        }
        let mut t2 = SourcedTriplets::default();
        t2.dense(0, qdd, SLOT_J, (3 * nc, nv), 1.0, |r, k| {
            structure.moves(body_of_contact[r / 3], k)
        });
        let mut t3 = SourcedTriplets::default();
        t3.dense(0, qdd, SLOT_AG, (6, nv), 1.0, |_, _| true);
        let mut t4 = SourcedTriplets::default();
        t4.identity(0, 6, na, 1.0);
        if params.kp_base > 0.0 {
            t4.identity(na, 0, 3, 1.0);
        }
        let mut tg = SourcedTriplets::default();
        tg.identity(0, beta, 4 * nc, -1.0);
        let mut tcop = SourcedTriplets::default();
        if let Some(rows) = &cop {
            for (row, contact, k, index) in rows.pattern(contacts) {
                tcop.push(
                    row,
                    lambda + 3 * contact + k,
                    Source::Slot {
                        slot: SLOT_COP,
                        index,
                        inner: 1.0,
                        outer: 1.0,
                    },
                );
            }
        }

        // The elastic QP (3.31) over [x, u₁, v₁, u₂, v₂]: each task stacked with its weight;
        // with their own weights, the momentum task's angular rows and the posture task's
        // pelvis rows are stacked apart (each block at its task's first row).
        let (u1, v1, u2, v2) = (n_core, n_core + ra, n_core + 2 * ra, n_core + 2 * ra + rg);
        let n = n_core + 2 * ra + 2 * rg;
        let mut ta = SourcedTriplets::default();
        ta.stack(0, 0, &t1, w1);
        ta.stack(r1, 0, &t2, w2);
        match params.angular_weight {
            None => ta.stack(r1 + r2, 0, &t3, w3),
            Some(wa) => {
                let mut angular = SourcedTriplets::default();
                angular.dense(0, qdd, SLOT_AG, (6, nv), 1.0, |i, _| i < 3);
                let mut linear = SourcedTriplets::default();
                linear.dense(0, qdd, SLOT_AG, (6, nv), 1.0, |i, _| i >= 3);
                ta.stack(r1 + r2, 0, &angular, wa);
                ta.stack(r1 + r2, 0, &linear, w3);
            }
        }
        let mut joints = SourcedTriplets::default();
        joints.identity(0, 6, na, 1.0);
        ta.stack(r1 + r2 + r3, 0, &joints, w4);
        if params.kp_base > 0.0 {
            let mut base = SourcedTriplets::default();
            base.identity(na, 0, 3, 1.0);
            ta.stack(r1 + r2 + r3, 0, &base, params.base_weight.unwrap_or(w4));
        }
        ta.identity(0, u1, ra, 1.0);
        ta.identity(0, v1, ra, -1.0);
        let (a, a_map) = ValueMap::new(ra, n, &ta)?;
        let mut tgg = SourcedTriplets::default();
        tgg.stack(0, 0, &tg, w1);
        tgg.stack(4 * nc, 0, &tcop, w1);
        tgg.identity(0, u2, rg, 1.0);
        tgg.identity(0, v2, rg, -1.0);
        let (g, g_map) = ValueMap::new(rg, n, &tgg)?;
        let h = vec![0.0; rg];
        let g_values0 = g.values().to_vec();
        let mut pd = vec![0.0; n];
        for (i, p) in pd.iter_mut().enumerate().take(n_core) {
            let torque_or_force = (tau..lambda + 3 * nc).contains(&i);
            *p = f64::from(u8::from(torque_or_force)) + f64::from(u8::from(params.identity_cost));
        }
        for p in pd.iter_mut().skip(n_core) {
            *p = params.slack_regularization;
        }
        let idx: Vec<usize> = (0..n).filter(|&i| pd[i] != 0.0).collect();
        let vals: Vec<f64> = idx.iter().map(|&i| pd[i]).collect();
        let p = CscMatrix::from_triplets(n, n, &idx, &idx, &vals)?;
        let mut q = vec![0.0; n];
        q[n_core..].iter_mut().for_each(|v| *v = params.gamma);
        let mut lb = vec![f64::NEG_INFINITY; n];
        lb[n_core..].iter_mut().for_each(|v| *v = 0.0);
        let a_values = a.values().to_vec();
        let qp = Qp::builder(p, q)
            .equalities(a, vec![0.0; ra])
            .inequalities(g, h)
            .bounds(lb, vec![f64::INFINITY; n])
            .build()?;
        let mut tasks = Vec::new();
        for (name, t, rows) in [
            ("dynamics", &t1, r1),
            ("contact-acceleration", &t2, r2),
            ("momentum", &t3, r3),
            ("posture", &t4, r4),
            ("friction-cone", &tg, 4 * nc),
        ] {
            let (m, map) = ValueMap::new(rows, n_core, t)?;
            tasks.push((name, m, map));
        }
        if let Some(rows) = &cop {
            let (m, map) = ValueMap::new(rows.rows(), n_core, &tcop)?;
            tasks.push(("centre-of-pressure", m, map));
        }
        Ok(Self {
            contacts: contacts.clone(),
            params,
            layout: WbcQpLayout {
                nv,
                na,
                nc,
                qdd,
                tau,
                lambda,
                beta,
                n_core,
                slacks: [u1, v1, u2, v2],
                task_rows: [r1, r2, r3, r4],
            },
            nq: model.nq(),
            mass: model.mass(),
            terms: BalanceTerms::new(model, nc, true),
            qp,
            a_map,
            a_values,
            b: vec![0.0; ra],
            g_values: g_values0,
            g_map: cop.is_some().then_some(g_map),
            cop_values: vec![0.0; cop.as_ref().map_or(0, CopRows::values_len)],
            cop,
            contact_rhs: vec![0.0; 3 * nc],
            posture_rhs: vec![0.0; na],
            tasks,
        })
    }

    /// Computes the dynamics quantities at `state` (with `model`, the one the builder was made
    /// for, and its `data`) and writes this state's values into the held QP, which it returns.
    /// Allocates nothing (unless the state or the references are rejected).
    pub fn fill(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        refs: &BalanceReferences,
    ) -> Result<&Qp, ProblemError> {
        self.compute_terms(model, data, state, refs)?;
        self.write_values(state, refs)?;
        Ok(&self.qp)
    }

    /// The dynamics part of [`WbcQpBuilder::fill`]: M, h, J, J̇q̇, A_G, b_G at `state` into the
    /// held buffers (the QP is not touched until [`WbcQpBuilder::write_values`]).
    pub fn compute_terms(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        refs: &BalanceReferences,
    ) -> Result<(), ProblemError> {
        if model.nv() != self.layout.nv || model.nq() != self.nq {
            return Err(ProblemError::invalid(format!(
                "a model with nq = {}, nv = {} for a structure built for nq = {}, nv = {}",
                model.nq(),
                model.nv(),
                self.nq,
                self.layout.nv
            )));
        }
        if !refs.com.iter().all(|v| v.is_finite()) {
            return Err(ProblemError::invalid("COM reference is not finite"));
        }
        self.terms.compute(model, data, state, &self.contacts)
    }

    /// The problem-update part of [`WbcQpBuilder::fill`]: the values of A and b at the
    /// quantities last computed by [`WbcQpBuilder::compute_terms`] (for `state`, the same
    /// state, and `refs`), written into the held QP.
    pub fn write_values(
        &mut self,
        state: &RobotState,
        refs: &BalanceReferences,
    ) -> Result<&Qp, ProblemError> {
        let t = &self.terms;
        let l = &self.layout;
        let params = &self.params;
        let [w1, w2, w3, w4] = params.weights;
        refs.contact_rhs_into(&t.jdot_v, &mut self.contact_rhs)?;
        let hdes = t.momentum_rate_reference(
            self.mass,
            &refs.com,
            params.kp_com,
            params.kv_com,
            params.k_momentum,
        );
        posture_reference_into(
            state,
            &refs.posture,
            (params.kp_posture, params.kv_posture),
            &mut self.posture_rhs,
        )?;
        let b = &mut self.b;
        let mut r = 0;
        for v in t.h.iter() {
            b[r] = -w1 * v;
            r += 1;
        }
        for _ in 0..3 * l.nc {
            b[r] = 0.0;
            r += 1;
        }
        for v in &self.contact_rhs {
            b[r] = w2 * v;
            r += 1;
        }
        for i in 0..6 {
            let w = match params.angular_weight {
                Some(wa) if i < 3 => wa,
                _ => w3,
            };
            b[r] = w * (hdes[i] - t.bg[i]);
            r += 1;
        }
        for v in &self.posture_rhs {
            b[r] = w4 * v;
            r += 1;
        }
        if params.kp_base > 0.0 {
            let wb = params.base_weight.unwrap_or(w4);
            for v in base_orientation_reference(state, params.kp_base) {
                b[r] = wb * v;
                r += 1;
            }
        }
        debug_assert_eq!(r, b.len());
        if let Some(rows) = &self.cop {
            rows.fill(&self.contacts, &t.contact_positions, &mut self.cop_values);
        }
        let slots = [
            t.m.as_slice(),
            t.j.as_slice(),
            t.ag.as_slice(),
            &self.cop_values[..],
        ];
        self.a_map.fill(&slots, &mut self.a_values);
        self.qp.set_a_values(&self.a_values)?;
        if let Some(map) = &self.g_map {
            map.fill(&slots, &mut self.g_values);
            self.qp.set_g_values(&self.g_values)?;
        }
        self.qp.set_b(&self.b)?;
        Ok(&self.qp)
    }

    /// The QP of the last fill.
    pub fn qp(&self) -> &Qp {
        &self.qp
    }

    /// Variable and row layout.
    pub fn layout(&self) -> &WbcQpLayout {
        &self.layout
    }

    /// The contact set the structure was built for.
    pub fn contacts(&self) -> &ContactSet {
        &self.contacts
    }

    /// The parameters the structure was built with.
    pub fn params(&self) -> &WbcQpParams {
        &self.params
    }

    /// The four unweighted task matrices and the friction-cone inequality at the state of the
    /// last fill, named (new matrices: for analysis, not for the tick).
    pub fn tasks(&self) -> Vec<(String, CscMatrix)> {
        let t = &self.terms;
        let slots = [
            t.m.as_slice(),
            t.j.as_slice(),
            t.ag.as_slice(),
            &self.cop_values[..],
        ];
        self.tasks
            .iter()
            .map(|(name, pattern, map)| {
                let mut m = pattern.clone();
                map.fill(&slots, m.values_mut());
                (name.to_string(), m)
            })
            .collect()
    }

    /// The instance of the last fill (a copy of the QP, with the task matrices).
    pub fn instance(&self) -> WbcQp {
        WbcQp {
            qp: self.qp.clone(),
            layout: self.layout.clone(),
            tasks: self.tasks(),
        }
    }

    /// The instance of the last fill, taking the builder's QP.
    pub fn into_instance(self) -> WbcQp {
        let tasks = self.tasks();
        WbcQp {
            qp: self.qp,
            layout: self.layout,
            tasks,
        }
    }
}

/// Builds the wbc-qp instance at `state` with `contacts` (a [`WbcQpBuilder`] made and filled
/// once; a controller keeps the builder instead).
pub fn build_wbc_qp(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    refs: &BalanceReferences,
    params: &WbcQpParams,
) -> Result<WbcQp, ProblemError> {
    let mut builder = WbcQpBuilder::new(model, contacts, params.clone())?;
    builder.fill(model, data, state, refs)?;
    Ok(builder.into_instance())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::test_support::{assert_same_csc, assert_same_vec, contact_sets, states};
    use crate::assembly::Triplets;

    /// The triplet assembly the builder replaced (every block pushed as triplets, sorted into
    /// CSC each call), kept as the yardstick of the in-place builder.
    fn triplet_wbc_qp(
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        contacts: &ContactSet,
        refs: &BalanceReferences,
        params: &WbcQpParams,
    ) -> Result<WbcQp, ProblemError> {
        let na = check_floating(model)?;
        if !refs.com.iter().all(|v| v.is_finite()) {
            return Err(ProblemError::invalid("COM reference is not finite"));
        }
        let mut t = BalanceTerms::new(model, contacts.len(), true);
        t.compute(model, data, state, contacts)?;
        let nv = model.nv();
        let nc = contacts.len();
        let structure = TreeStructure::new(model);
        let (qdd, tau, lambda, beta) = (0, nv, nv + na, nv + na + 3 * nc);
        let n_core = beta + 4 * nc;
        let [w1, w2, w3, w4] = params.weights;
        let r1 = nv + 3 * nc;
        let r2 = 3 * nc;
        let r3 = 6;
        let r4 = na + if params.kp_base > 0.0 { 3 } else { 0 };
        let ra = r1 + r2 + r3 + r4;
        let rg = 4 * nc;

        // Task matrices on the core variables (unweighted), kept for analysis.
        let body_of_contact: Vec<usize> = contacts
            .contacts
            .iter()
            .map(|c| model.contact_points()[c.point].body)
            .collect();
        let mut t1 = Triplets::default();
        t1.dense(0, qdd, &t.m, 1.0, |i, k| structure.mass_entry(i, k));
        t1.identity(6, tau, na, -1.0);
        let jt = t.j.transpose();
        t1.dense(0, lambda, &jt, -1.0, |k, r| {
            structure.moves(body_of_contact[r / 3], k)
        });
        t1.identity(nv, lambda, 3 * nc, 1.0);
        for (c, contact) in contacts.contacts.iter().enumerate() {
            let w = contact.basis();
            for i in 0..3 {
                for k in 0..4 {
                    t1.push(nv + 3 * c + i, beta + 4 * c + k, -w[(i, k)]);
                }
            }
        }
        let a1 = t1.build(r1, n_core);
        let mut t2 = Triplets::default();
        t2.dense(0, qdd, &t.j, 1.0, |r, k| {
            structure.moves(body_of_contact[r / 3], k)
        });
        let a2 = t2.build(r2, n_core);
        let mut t3 = Triplets::default();
        t3.dense(0, qdd, &t.ag, 1.0, |_, _| true);
        let a3 = t3.build(r3, n_core);
        let mut t4 = Triplets::default();
        t4.identity(0, 6, na, 1.0);
        if params.kp_base > 0.0 {
            t4.identity(na, 0, 3, 1.0);
        }
        let a4 = t4.build(r4, n_core);
        let mut tg = Triplets::default();
        tg.identity(0, beta, 4 * nc, -1.0);
        let g_core = tg.build(rg, n_core);

        // Right-hand sides.
        let mut b = Vec::with_capacity(ra);
        b.extend(t.h.iter().map(|v| -w1 * v));
        b.extend(std::iter::repeat_n(0.0, 3 * nc));
        let mut rhs = vec![0.0; 3 * nc];
        refs.contact_rhs_into(&t.jdot_v, &mut rhs)?;
        b.extend(rhs.iter().map(|v| w2 * v));
        let hdes = t.momentum_rate_reference(
            model.mass(),
            &refs.com,
            params.kp_com,
            params.kv_com,
            params.k_momentum,
        );
        b.extend((0..6).map(|i| w3 * (hdes[i] - t.bg[i])));
        let mut qdd_des = vec![0.0; na];
        posture_reference_into(
            state,
            &refs.posture,
            (params.kp_posture, params.kv_posture),
            &mut qdd_des,
        )?;
        b.extend(qdd_des.iter().map(|v| w4 * v));
        if params.kp_base > 0.0 {
            // The pelvis back to upright: log(Rᵀ) in base coordinates, critically damped.
            let r = quat_to_matrix(&[state.q[3], state.q[4], state.q[5], state.q[6]]);
            let e = so3_log(&r.transpose());
            let kv = 2.0 * params.kp_base.sqrt();
            b.extend((0..3).map(|i| w4 * (params.kp_base * e[i] - kv * state.v[i])));
        }

        // The elastic QP (3.31) over [x, u₁, v₁, u₂, v₂].
        let (u1, v1, u2, v2) = (n_core, n_core + ra, n_core + 2 * ra, n_core + 2 * ra + rg);
        let n = n_core + 2 * ra + 2 * rg;
        let mut ta = Triplets::default();
        let mut row = 0;
        for (m, w) in [(&a1, w1), (&a2, w2), (&a3, w3), (&a4, w4)] {
            ta.csc(row, 0, m, w);
            row += m.nrows();
        }
        ta.identity(0, u1, ra, 1.0);
        ta.identity(0, v1, ra, -1.0);
        let a = ta.build(ra, n);
        let mut tgg = Triplets::default();
        tgg.csc(0, 0, &g_core, w1);
        tgg.identity(0, u2, rg, 1.0);
        tgg.identity(0, v2, rg, -1.0);
        let g = tgg.build(rg, n);
        let h = vec![0.0; rg];
        let mut pd = vec![0.0; n];
        for (i, p) in pd.iter_mut().enumerate().take(n_core) {
            let torque_or_force = (tau..lambda + 3 * nc).contains(&i);
            *p = f64::from(u8::from(torque_or_force)) + f64::from(u8::from(params.identity_cost));
        }
        for p in pd.iter_mut().skip(n_core) {
            *p = params.slack_regularization;
        }
        let idx: Vec<usize> = (0..n).filter(|&i| pd[i] != 0.0).collect();
        let vals: Vec<f64> = idx.iter().map(|&i| pd[i]).collect();
        let p = CscMatrix::from_triplets(n, n, &idx, &idx, &vals)?;
        let mut q = vec![0.0; n];
        q[n_core..].iter_mut().for_each(|v| *v = params.gamma);
        let mut lb = vec![f64::NEG_INFINITY; n];
        lb[n_core..].iter_mut().for_each(|v| *v = 0.0);
        let qp = Qp::builder(p, q)
            .equalities(a, b)
            .inequalities(g, h)
            .bounds(lb, vec![f64::INFINITY; n])
            .build()?;
        Ok(WbcQp {
            qp,
            layout: WbcQpLayout {
                nv,
                na,
                nc,
                qdd,
                tau,
                lambda,
                beta,
                n_core,
                slacks: [u1, v1, u2, v2],
                task_rows: [r1, r2, r3, r4],
            },
            tasks: vec![
                ("dynamics".into(), a1),
                ("contact-acceleration".into(), a2),
                ("momentum".into(), a3),
                ("posture".into(), a4),
                ("friction-cone".into(), g_core),
            ],
        })
    }

    fn assert_same(a: &WbcQp, b: &WbcQp) {
        let (x, y) = (&a.qp, &b.qp);
        assert_same_csc("P", x.p(), y.p());
        assert_same_csc("A", x.a(), y.a());
        assert_same_csc("G", x.g(), y.g());
        for (what, u, v) in [
            ("q", x.q(), y.q()),
            ("b", x.b(), y.b()),
            ("h", x.h(), y.h()),
            ("lb", x.lb(), y.lb()),
            ("ub", x.ub(), y.ub()),
        ] {
            assert_same_vec(what, u, v);
        }
        assert_eq!(a.layout, b.layout);
        assert_eq!(a.tasks.len(), b.tasks.len());
        for ((n1, m1), (n2, m2)) in a.tasks.iter().zip(&b.tasks) {
            assert_eq!(n1, n2);
            assert_same_csc(n1, m1, m2);
        }
    }

    #[test]
    fn the_builder_refilled_in_place_gives_the_triplet_assembly_bit_for_bit() {
        let model = dynamics::sample_models::thesis_humanoid();
        let mut data = Data::new(&model);
        let mut refs = BalanceReferences::initial(&model).unwrap();
        refs.com.y += 0.03;
        for (params, contacts) in [0.0, 10.0].into_iter().flat_map(|kp_base| {
            let params = WbcQpParams {
                kp_base,
                ..WbcQpParams::default()
            };
            contact_sets(&model)
                .into_iter()
                .map(move |c| (params.clone(), c))
        }) {
            let mut builder = WbcQpBuilder::new(&model, &contacts, params.clone()).unwrap();
            let id = builder.qp().pattern_id();
            for (k, state) in states(&model).iter().enumerate() {
                // Desired contact accelerations on every other state.
                refs.contact_accelerations = if k % 2 == 1 {
                    (0..3 * contacts.len()).map(|i| 0.01 * i as f64).collect()
                } else {
                    Vec::new()
                };
                let reference =
                    triplet_wbc_qp(&model, &mut data, state, &contacts, &refs, &params).unwrap();
                builder.fill(&model, &mut data, state, &refs).unwrap();
                assert_eq!(builder.qp().pattern_id(), id, "the pattern id is kept");
                assert_same(&builder.instance(), &reference);
                let fresh =
                    build_wbc_qp(&model, &mut data, state, &contacts, &refs, &params).unwrap();
                assert_same(&fresh, &reference);
                assert_ne!(fresh.qp.pattern_id(), id, "a new build is a new pattern");
            }
        }
    }

    #[test]
    fn a_rejected_state_is_an_error_and_the_builder_stays_usable() {
        let model = dynamics::sample_models::thesis_humanoid();
        let mut data = Data::new(&model);
        let refs = BalanceReferences::initial(&model).unwrap();
        let contacts = ContactSet::flat(&model, crate::Feet::Both, 0.8).unwrap();
        let mut builder = WbcQpBuilder::new(&model, &contacts, WbcQpParams::default()).unwrap();
        let good = RobotState::initial(&model);
        let mut bad = good.clone();
        bad.v[3] = f64::NAN;
        assert!(builder.fill(&model, &mut data, &bad, &refs).is_err());
        let mut short = good.clone();
        short.q.pop();
        assert!(builder.fill(&model, &mut data, &short, &refs).is_err());
        let mut far = refs.clone();
        far.com.x = f64::INFINITY;
        assert!(builder.fill(&model, &mut data, &good, &far).is_err());
        builder.fill(&model, &mut data, &good, &refs).unwrap();
        let reference = triplet_wbc_qp(
            &model,
            &mut data,
            &good,
            &contacts,
            &refs,
            &WbcQpParams::default(),
        )
        .unwrap();
        assert_same(&builder.instance(), &reference);
    }
}
