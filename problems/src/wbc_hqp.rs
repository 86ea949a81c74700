//! `wbc-hqp`: the chapter 4 hierarchical balance controller (table 4.2).
//!
//! x = [q̈, λ] (no torques: they follow from RNEA afterwards, [`torques_from_solution`]):
//!
//! 1. centroidal dynamics (4.17): A_G q̈ − Σ_j W_c,j(λ_j) = W_g − Ȧ_G q̇, with the contact wrench
//!    about the COM W_c,j = [(c_j − r) × λ_j; λ_j] and W_g = [0; m g]; the friction pyramid of
//!    every contact as hard inequalities (the same pyramid as (3.15)–(3.16), in its
//!    face form, see [`crate::Contact::pyramid_rows`]);
//! 2. contact acceleration (4.18): J q̈ = −J̇q̇;
//! 3. centroidal momentum (4.19): A_G q̈ = ḣ_des − Ȧ_G q̇, ḣ_des as (3.26) with table 4.3's gains;
//! 4. posture (4.20): q̈_a = k_p (q_d − q_a) − k_v q̇_a.

use dynamics::nalgebra::{DVector, Vector3};
use dynamics::spatial::{quat_to_matrix, so3_log, Force};
use dynamics::{rnea, Data, Model};
use serde::{Deserialize, Serialize};
use solvers::hqp::{Hqp, HqpLevel};

use crate::assembly::{TreeStructure, Triplets};
use crate::contacts::ContactSet;
use crate::wbc_qp::{check_floating, posture_reference, BalanceReferences, BalanceTerms};
use crate::{ProblemError, RobotState};

/// Gains of the chapter 4 controller (table 4.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WbcHqpParams {
    /// Angular-momentum gain K_G (10).
    pub k_momentum: f64,
    /// COM gains K_p, K_v (10, 2√10).
    pub kp_com: f64,
    /// COM damping.
    pub kv_com: f64,
    /// Posture gains K_p, K_v (10, 2√10).
    pub kp_posture: f64,
    /// Posture damping.
    pub kv_posture: f64,
    /// Gain of an optional pelvis-orientation task in the posture level (0, the default: off,
    /// as in the thesis, whose posture (4.20) acts on the joint angles only). When positive the
    /// level also asks the base's angular acceleration for k (log(Rᵀ)) − 2√k ω, which turns the
    /// pelvis back to upright (R = I) with critical damping.
    #[serde(default)]
    pub kp_base: f64,
}

impl Default for WbcHqpParams {
    fn default() -> Self {
        let kv = 2.0 * 10f64.sqrt();
        Self {
            k_momentum: 10.0,
            kp_com: 10.0,
            kv_com: kv,
            kp_posture: 10.0,
            kv_posture: kv,
            kp_base: 0.0,
        }
    }
}

/// Layout of a wbc-hqp instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WbcHqpLayout {
    /// Velocity dimension (q̈ is x[0..nv]).
    pub nv: usize,
    /// Contacts (λ is x[nv..nv + 3 nc]).
    pub nc: usize,
}

/// A wbc-hqp instance.
#[derive(Clone, Debug)]
pub struct WbcHqp {
    /// The hierarchy of table 4.2.
    pub hqp: Hqp,
    /// Layout of x.
    pub layout: WbcHqpLayout,
}

impl WbcHqp {
    /// The task matrices whose properties the corpus records: each level's A, then the
    /// friction pyramid (the hard inequalities).
    pub fn task_matrices(&self) -> Vec<(String, solvers::CscMatrix)> {
        let mut tasks: Vec<(String, solvers::CscMatrix)> = self
            .hqp
            .levels()
            .iter()
            .map(|l| (l.name.clone(), l.a.clone()))
            .collect();
        tasks.push(("friction-pyramid".into(), self.hqp.hard_g().clone()));
        tasks
    }
}

/// Names of the four levels.
pub const WBC_HQP_LEVELS: [&str; 4] = [
    "centroidal-dynamics",
    "contact-acceleration",
    "momentum",
    "posture",
];

/// Builds the wbc-hqp instance at `state`.
pub fn build_wbc_hqp(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    refs: &BalanceReferences,
    params: &WbcHqpParams,
) -> Result<WbcHqp, ProblemError> {
    let na = check_floating(model)?;
    let t = BalanceTerms::compute(model, data, state, contacts, false)?;
    let nv = model.nv();
    let nc = contacts.len();
    let n = nv + 3 * nc;
    let structure = TreeStructure::new(model);
    let body_of_contact: Vec<usize> = contacts
        .contacts
        .iter()
        .map(|c| model.contact_points()[c.point].body)
        .collect();

    // 1. Centroidal dynamics.
    let mut t1 = Triplets::default();
    t1.dense(0, 0, &t.ag, 1.0, |_, _| true);
    for (c, p) in t.contact_positions.iter().enumerate() {
        let d: Vector3<f64> = p - t.com;
        // −[(c − r)×] on the angular rows, −I on the linear rows.
        let cross = [[0.0, -d.z, d.y], [d.z, 0.0, -d.x], [-d.y, d.x, 0.0]];
        for (i, row) in cross.iter().enumerate() {
            for (k, &v) in row.iter().enumerate() {
                t1.push(i, nv + 3 * c + k, -v);
            }
        }
        t1.identity(3, nv + 3 * c, 3, -1.0);
    }
    let g = model.gravity();
    let m = model.mass();
    let b1: Vec<f64> = (0..6)
        .map(|i| if i < 3 { 0.0 } else { m * g[i - 3] } - t.bg[i])
        .collect();
    let level1 = HqpLevel::equalities(WBC_HQP_LEVELS[0], t1.build(6, n), b1);

    // 2. Contact acceleration.
    let mut t2 = Triplets::default();
    t2.dense(0, 0, &t.j, 1.0, |r, k| {
        structure.moves(body_of_contact[r / 3], k)
    });
    let level2 = HqpLevel::equalities(
        WBC_HQP_LEVELS[1],
        t2.build(3 * nc, n),
        refs.contact_rhs(&t.jdot_v)?,
    );

    // 3. Momentum.
    let mut t3 = Triplets::default();
    t3.dense(0, 0, &t.ag, 1.0, |_, _| true);
    let hdes = t.momentum_rate_reference(
        m,
        &refs.com,
        params.kp_com,
        params.kv_com,
        params.k_momentum,
    );
    let level3 = HqpLevel::equalities(
        WBC_HQP_LEVELS[2],
        t3.build(6, n),
        (0..6).map(|i| hdes[i] - t.bg[i]).collect(),
    );

    // 4. Posture (and, optionally, the pelvis orientation).
    let mut t4 = Triplets::default();
    t4.identity(0, 6, na, 1.0);
    let mut b4 = posture_reference(state, &refs.posture, params.kp_posture, params.kv_posture)?;
    let mut rows4 = na;
    if params.kp_base > 0.0 {
        // Base angular velocity and acceleration are in base coordinates (x[0..3]); the error
        // log(Rᵀ R_ref) with R_ref = I is in base coordinates too.
        let r = quat_to_matrix(&[state.q[3], state.q[4], state.q[5], state.q[6]]);
        let e = so3_log(&r.transpose());
        let kv = 2.0 * params.kp_base.sqrt();
        t4.identity(na, 0, 3, 1.0);
        b4.extend((0..3).map(|i| params.kp_base * e[i] - kv * state.v[i]));
        rows4 += 3;
    }
    let level4 = HqpLevel::equalities(WBC_HQP_LEVELS[3], t4.build(rows4, n), b4);

    // Hard friction pyramids.
    let mut tp = Triplets::default();
    for (c, contact) in contacts.contacts.iter().enumerate() {
        for (r, row) in contact.pyramid_rows().iter().enumerate() {
            for k in 0..3 {
                tp.push(4 * c + r, nv + 3 * c + k, row[k]);
            }
        }
    }
    let hqp = Hqp::new(n, vec![level1, level2, level3, level4])?
        .with_hard_inequalities(tp.build(4 * nc, n), vec![0.0; 4 * nc])?;
    Ok(WbcHqp {
        hqp,
        layout: WbcHqpLayout { nv, nc },
    })
}

/// The joint torques that realise a wbc-hqp solution x = [q̈, λ]: inverse dynamics (RNEA) with
/// the contact forces as external forces, τ = (M q̈ + h − Jᵀλ) on the actuated joints. Also
/// returns the residual wrench on the unactuated base (zero when the solution meets level 1).
pub fn torques_from_solution(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    x: &[f64],
) -> Result<(Vec<f64>, [f64; 6]), ProblemError> {
    let nv = model.nv();
    if x.len() != nv + 3 * contacts.len() {
        return Err(ProblemError::invalid(format!(
            "solution has {} entries, expected {}",
            x.len(),
            nv + 3 * contacts.len()
        )));
    }
    let fext = contact_forces_as_external(model, data, state, contacts, &x[nv..])?;
    let tau = rnea(model, data, &state.q, &state.v, &x[..nv], Some(&fext))?;
    let mut base = [0.0; 6];
    base.copy_from_slice(&tau.as_slice()[..6]);
    Ok((tau.as_slice()[6..].to_vec(), base))
}

/// World contact forces λ (3 per contact, at the contact points) as one body-frame spatial force
/// per body, the form RNEA takes.
pub fn contact_forces_as_external(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    lambda: &[f64],
) -> Result<Vec<Force>, ProblemError> {
    dynamics::forward_kinematics(model, data, &state.q)?;
    let mut fext = vec![Force::zero(); model.nbodies()];
    for (c, contact) in contacts.contacts.iter().enumerate() {
        let cp = &model.contact_points()[contact.point];
        let r = data.o_m_i[cp.body].rotation;
        let f_world = Vector3::new(lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]);
        let f = r.transpose() * f_world;
        let moment = cp.position.cross(&f);
        let e = &mut fext[cp.body];
        *e = Force::new(e.angular + moment, e.linear + f);
    }
    Ok(fext)
}

/// Stacked λ of a solution as a vector (for checks).
pub fn forces_of(layout: &WbcHqpLayout, x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(&x[layout.nv..layout.nv + 3 * layout.nc])
}
