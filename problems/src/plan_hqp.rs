//! `plan-hqp`: the chapter 5 kinematic planner at one planning point (table 5.1, (5.14)).
//!
//! Over q̇ (nv), four levels with the error dynamics ė + λe = 0 (5.9):
//!
//! 1. contact positions (5.10): J_FK,j q̇ = −λ (FK_j(q) − c_j^d) for every foot point;
//! 2. COM (5.11): J_COM q̇ = −λ (COM(q) − r^d);
//! 3. angular momentum (5.12): A_G,ang q̇ = k^d (the first three rows of A_G);
//! 4. posture (5.13): I q̇ = −λ (q ⊖ q^d), the error measured on the configuration manifold.
//!
//! The planner integrates q ← q ⊕ q̇* δt; with λ = 1/δt each step aims at the targets exactly.

use dynamics::nalgebra::{DMatrix, DVector, Vector3};
use dynamics::{
    centroidal_momentum_matrix, com_jacobian, difference, forward_kinematics, point_jacobian, Data,
    Model,
};
use serde::{Deserialize, Serialize};
use solvers::hqp::{Hqp, HqpLevel};

use crate::assembly::{TreeStructure, Triplets};
use crate::ProblemError;

/// Names of the four levels.
pub const PLAN_HQP_LEVELS: [&str; 4] = ["contact-positions", "com", "angular-momentum", "posture"];

/// What the kinematic planner tracks at one point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanHqpTargets {
    /// (contact point index, desired world position) of every foot point.
    pub feet: Vec<(usize, Vector3<f64>)>,
    /// Desired COM r^d.
    pub com: Vector3<f64>,
    /// Desired angular momentum k^d about the COM.
    pub momentum: Vector3<f64>,
    /// Desired configuration q^d (nq).
    pub posture: Vec<f64>,
}

/// Error gain λ of (5.9).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanHqpParams {
    /// λ (1/s).
    pub gain: f64,
}

/// Builds the HQP of one planning point at configuration `q`.
pub fn build_plan_hqp(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    targets: &PlanHqpTargets,
    params: &PlanHqpParams,
) -> Result<Hqp, ProblemError> {
    let nv = model.nv();
    if !(params.gain.is_finite() && params.gain > 0.0) {
        return Err(ProblemError::invalid(format!(
            "gain {} must be positive",
            params.gain
        )));
    }
    if targets.posture.len() != model.nq() {
        return Err(ProblemError::invalid(format!(
            "posture target has {} coordinates, the model {}",
            targets.posture.len(),
            model.nq()
        )));
    }
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if !targets.feet.iter().all(|(_, p)| finite(p))
        || !finite(&targets.com)
        || !finite(&targets.momentum)
    {
        return Err(ProblemError::invalid("a target is not finite"));
    }
    dynamics::validate_configuration(model, &DVector::from_column_slice(q))?;
    let lambda = params.gain;
    let structure = TreeStructure::new(model);
    forward_kinematics(model, data, q)?;

    // 1. Contact positions.
    let mut t1 = Triplets::default();
    let mut b1 = Vec::new();
    let mut jp = DMatrix::zeros(3, nv);
    for (r, (point, target)) in targets.feet.iter().enumerate() {
        let cp = model
            .contact_points()
            .get(*point)
            .ok_or_else(|| ProblemError::invalid(format!("contact point {point} out of range")))?;
        point_jacobian(model, data, cp.body, &cp.position, &mut jp)?;
        let pos = data.o_m_i[cp.body].act_point(&cp.position);
        t1.dense(3 * r, 0, &jp, 1.0, |_, k| structure.moves(cp.body, k));
        b1.extend((0..3).map(|i| -lambda * (pos[i] - target[i])));
    }
    let level1 = HqpLevel::equalities(PLAN_HQP_LEVELS[0], t1.build(3 * targets.feet.len(), nv), b1);

    // 2. COM.
    let jc = com_jacobian(model, data, q)?.clone();
    let c = data.com;
    let mut t2 = Triplets::default();
    t2.dense(0, 0, &jc, 1.0, |_, _| true);
    let level2 = HqpLevel::equalities(
        PLAN_HQP_LEVELS[1],
        t2.build(3, nv),
        (0..3).map(|i| -lambda * (c[i] - targets.com[i])).collect(),
    );

    // 3. Angular momentum.
    let ag = centroidal_momentum_matrix(model, data, q)?.clone();
    let mut t3 = Triplets::default();
    t3.dense(0, 0, &ag.rows(0, 3).into_owned(), 1.0, |_, _| true);
    let level3 = HqpLevel::equalities(
        PLAN_HQP_LEVELS[2],
        t3.build(3, nv),
        targets.momentum.iter().copied().collect(),
    );

    // 4. Posture.
    let mut err = DVector::zeros(nv);
    difference(model, &targets.posture, q, &mut err)?;
    let mut t4 = Triplets::default();
    t4.identity(0, 0, nv, 1.0);
    let level4 = HqpLevel::equalities(
        PLAN_HQP_LEVELS[3],
        t4.build(nv, nv),
        err.iter().map(|e| -lambda * e).collect(),
    );

    Ok(Hqp::new(nv, vec![level1, level2, level3, level4])?)
}
