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
use dynamics::{centroidal_dynamics, contact_kinematics, crba, nonlinear_effects, Data, Model};
use serde::{Deserialize, Serialize};
use solvers::{CscMatrix, Qp};

use crate::assembly::{check_finite, TreeStructure, Triplets};
use crate::contacts::ContactSet;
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

    /// The contact task's right-hand side a_d − J̇q̇ (3 per contact).
    pub(crate) fn contact_rhs(&self, jdot_v: &DVector<f64>) -> Result<Vec<f64>, ProblemError> {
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
        Ok(jdot_v
            .iter()
            .enumerate()
            .map(|(i, v)| a.get(i).copied().unwrap_or(0.0) - v)
            .collect())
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

/// The robot quantities every balance formulation needs at one state.
pub(crate) struct BalanceTerms {
    pub m: DMatrix<f64>,
    pub h: DVector<f64>,
    pub j: DMatrix<f64>,
    pub jdot_v: DVector<f64>,
    pub ag: DMatrix<f64>,
    pub bg: DVector<f64>,
    pub hg: DVector<f64>,
    pub com: Vector3<f64>,
    pub contact_positions: Vec<Vector3<f64>>,
}

impl BalanceTerms {
    /// M, h, the contact Jacobian and J̇q̇ of the contacts in `contacts`, A_G, b_G, h_G, COM.
    pub fn compute(
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        contacts: &ContactSet,
        need_mass: bool,
    ) -> Result<Self, ProblemError> {
        state.validate(model)?;
        let (q, v) = (&state.q, &state.v);
        let m = if need_mass {
            crba(model, data, q)?.clone()
        } else {
            DMatrix::zeros(0, 0)
        };
        let h = if need_mass {
            nonlinear_effects(model, data, q, v)?.clone()
        } else {
            DVector::zeros(0)
        };
        contact_kinematics(model, data, q, v)?;
        let nc = contacts.len();
        let nv = model.nv();
        let mut j = DMatrix::zeros(3 * nc, nv);
        let mut jdot_v = DVector::zeros(3 * nc);
        let mut positions = Vec::with_capacity(nc);
        for (c, contact) in contacts.contacts.iter().enumerate() {
            let p = contact.point;
            if p >= model.contact_points().len() {
                return Err(ProblemError::invalid(format!(
                    "contact point index {p} out of range"
                )));
            }
            j.rows_mut(3 * c, 3)
                .copy_from(&data.contact_jacobian.rows(3 * p, 3));
            jdot_v
                .rows_mut(3 * c, 3)
                .copy_from(&data.contact_bias.rows(3 * p, 3));
            positions.push(data.contact_positions[p]);
        }
        let (ag, bg) = centroidal_dynamics(model, data, q, v)?;
        let (ag, bg) = (ag.clone(), DVector::from_column_slice(bg.as_slice()));
        let hg = DVector::from_column_slice(data.hg.as_slice());
        let com = data.com;
        for (what, vec) in [("h", &h), ("J̇q̇", &jdot_v), ("b_G", &bg)] {
            check_finite(what, vec)?;
        }
        Ok(Self {
            m,
            h,
            j,
            jdot_v,
            ag,
            bg,
            hg,
            com,
            contact_positions: positions,
        })
    }

    /// ḣ_des of (3.26): [−k_G k; m k_p (r_d − r) − k_v l].
    pub fn momentum_rate_reference(
        &self,
        mass: f64,
        com_ref: &Vector3<f64>,
        kp: f64,
        kv: f64,
        kg: f64,
    ) -> DVector<f64> {
        let mut out = DVector::zeros(6);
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

/// The posture acceleration of (3.27) on the joints: k_p (q_d − q) − k_v q̇.
pub(crate) fn posture_reference(
    state: &RobotState,
    posture: &[f64],
    kp: f64,
    kv: f64,
) -> Result<Vec<f64>, ProblemError> {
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
    Ok(qa
        .iter()
        .zip(state.joint_rates())
        .zip(posture)
        .map(|((q, v), qd)| kp * (qd - q) - kv * v)
        .collect())
}

/// Builds the wbc-qp instance at `state` with `contacts`.
pub fn build_wbc_qp(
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
    let t = BalanceTerms::compute(model, data, state, contacts, true)?;
    let nv = model.nv();
    let nc = contacts.len();
    let structure = TreeStructure::new(model);
    let (qdd, tau, lambda, beta) = (0, nv, nv + na, nv + na + 3 * nc);
    let n_core = beta + 4 * nc;
    let [w1, w2, w3, w4] = params.weights;
    let r1 = nv + 3 * nc;
    let r2 = 3 * nc;
    let r3 = 6;
    let r4 = na;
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
    let a4 = t4.build(r4, n_core);
    let mut tg = Triplets::default();
    tg.identity(0, beta, 4 * nc, -1.0);
    let g_core = tg.build(rg, n_core);

    // Right-hand sides.
    let mut b = Vec::with_capacity(ra);
    b.extend(t.h.iter().map(|v| -w1 * v));
    b.extend(std::iter::repeat_n(0.0, 3 * nc));
    b.extend(refs.contact_rhs(&t.jdot_v)?.iter().map(|v| w2 * v));
    let hdes = t.momentum_rate_reference(
        model.mass(),
        &refs.com,
        params.kp_com,
        params.kv_com,
        params.k_momentum,
    );
    b.extend((0..6).map(|i| w3 * (hdes[i] - t.bg[i])));
    let qdd_des = posture_reference(state, &refs.posture, params.kp_posture, params.kv_posture)?;
    b.extend(qdd_des.iter().map(|v| w4 * v));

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
