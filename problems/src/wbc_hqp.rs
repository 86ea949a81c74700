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

use crate::assembly::{Source, SourcedTriplets, TreeStructure, ValueMap};
use crate::contacts::ContactSet;
use crate::wbc_qp::{
    check_floating, contact_bodies, posture_reference_into, BalanceReferences, BalanceTerms,
};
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

/// Value slots of the wbc-hqp structure: A_G, the cross products of level 1, J.
const SLOT_AG: usize = 0;
const SLOT_CROSS: usize = 1;
const SLOT_J: usize = 2;

/// The wbc-hqp instance of one robot and contact set, built once and refilled in place.
///
/// [`WbcHqpBuilder::new`] makes the hierarchy of table 4.2 with the structural sparsity of the
/// kinematic tree and, for every level, a map from each stored entry of its task matrix that
/// changes with the state to its source (A_G, J, or the lever arms (c_j − r) of the contact
/// wrenches); the friction pyramids, the identities and the structure do not change.
/// [`WbcHqpBuilder::fill`] computes J, J̇q̇, A_G, b_G and the contact positions at a state
/// into held buffers and writes the levels' values through the HQP's value setters: nothing is
/// sorted or allocated, and the HQP keeps its pattern id, so that a
/// [`solvers::hqp::HqpCascade`] keeps its level QPs.
pub struct WbcHqpBuilder {
    contacts: ContactSet,
    params: WbcHqpParams,
    layout: WbcHqpLayout,
    nq: usize,
    mass: f64,
    gravity: Vector3<f64>,
    terms: BalanceTerms,
    hqp: Hqp,
    maps: Vec<ValueMap>,
    /// (c_j − r)× of every contact, row-major 3 × 3 each.
    cross: Vec<f64>,
    values: Vec<f64>,
    b: Vec<f64>,
}

impl WbcHqpBuilder {
    /// The structure of the wbc-hqp instances of `model` with `contacts` and `params`.
    pub fn new(
        model: &Model,
        contacts: &ContactSet,
        params: WbcHqpParams,
    ) -> Result<Self, ProblemError> {
        let na = check_floating(model)?;
        let body_of_contact = contact_bodies(model, contacts)?;
        let nv = model.nv();
        let nc = contacts.len();
        let n = nv + 3 * nc;
        let structure = TreeStructure::new(model);

        // 1. Centroidal dynamics: A_G q̇̇ − Σ [(c_j − r)×; I] λ_j.
        let mut t1 = SourcedTriplets::default();
        t1.dense(0, 0, SLOT_AG, (6, nv), 1.0, |_, _| true);
        for c in 0..nc {
            for i in 0..3 {
                for k in 0..3 {
                    t1.push(
                        i,
                        nv + 3 * c + k,
                        Source::Slot {
                            slot: SLOT_CROSS,
                            index: 9 * c + 3 * i + k,
                            inner: -1.0,
                            outer: 1.0,
                        },
                    );
                }
            }
            t1.identity(3, nv + 3 * c, 3, -1.0);
        }
        // 2. Contact acceleration.
        let mut t2 = SourcedTriplets::default();
        t2.dense(0, 0, SLOT_J, (3 * nc, nv), 1.0, |r, k| {
            structure.moves(body_of_contact[r / 3], k)
        });
        // 3. Momentum.
        let mut t3 = SourcedTriplets::default();
        t3.dense(0, 0, SLOT_AG, (6, nv), 1.0, |_, _| true);
        // 4. Posture (and, optionally, the pelvis orientation).
        let mut t4 = SourcedTriplets::default();
        t4.identity(0, 6, na, 1.0);
        let mut rows4 = na;
        if params.kp_base > 0.0 {
            t4.identity(na, 0, 3, 1.0);
            rows4 += 3;
        }
        let mut levels = Vec::with_capacity(4);
        let mut maps = Vec::with_capacity(4);
        for (k, (t, rows)) in [(&t1, 6), (&t2, 3 * nc), (&t3, 6), (&t4, rows4)]
            .into_iter()
            .enumerate()
        {
            let (a, map) = ValueMap::new(rows, n, t)?;
            levels.push(HqpLevel::equalities(WBC_HQP_LEVELS[k], a, vec![0.0; rows]));
            maps.push(map);
        }
        // Hard friction pyramids.
        let mut tp = SourcedTriplets::default();
        for (c, contact) in contacts.contacts.iter().enumerate() {
            for (r, row) in contact.pyramid_rows().iter().enumerate() {
                for k in 0..3 {
                    tp.push(4 * c + r, nv + 3 * c + k, Source::Const(row[k]));
                }
            }
        }
        let (pyramid, _) = ValueMap::new(4 * nc, n, &tp)?;
        let hqp = Hqp::new(n, levels)?.with_hard_inequalities(pyramid, vec![0.0; 4 * nc])?;
        let most = hqp
            .levels()
            .iter()
            .map(|l| l.a.nnz().max(l.n_eq()))
            .max()
            .unwrap_or(0);
        Ok(Self {
            contacts: contacts.clone(),
            params,
            layout: WbcHqpLayout { nv, nc },
            nq: model.nq(),
            mass: model.mass(),
            gravity: model.gravity(),
            terms: BalanceTerms::new(model, nc, false),
            hqp,
            maps,
            cross: vec![0.0; 9 * nc],
            values: vec![0.0; most],
            b: vec![0.0; most],
        })
    }

    /// Computes the dynamics quantities at `state` (with `model`, the one the builder was made
    /// for, and its `data`) and writes this state's values into the held HQP, which it returns.
    /// Allocates nothing (unless the state or the references are rejected).
    pub fn fill(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        refs: &BalanceReferences,
    ) -> Result<&Hqp, ProblemError> {
        self.compute_terms(model, data, state)?;
        self.write_values(state, refs)
    }

    /// The dynamics part of [`WbcHqpBuilder::fill`]: J, J̇q̇, A_G, b_G, h_G, the COM and the
    /// contact positions at `state` into the held buffers.
    pub fn compute_terms(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState,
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
        self.terms.compute(model, data, state, &self.contacts)
    }

    /// The problem-update part of [`WbcHqpBuilder::fill`]: every level's values at the
    /// quantities last computed by [`WbcHqpBuilder::compute_terms`] (for `state`, the same
    /// state, and `refs`), written into the held HQP.
    pub fn write_values(
        &mut self,
        state: &RobotState,
        refs: &BalanceReferences,
    ) -> Result<&Hqp, ProblemError> {
        let t = &self.terms;
        let params = &self.params;
        let (nv, nc) = (self.layout.nv, self.layout.nc);
        for (c, p) in t.contact_positions.iter().enumerate() {
            let d: Vector3<f64> = p - t.com;
            let cross = [0.0, -d.z, d.y, d.z, 0.0, -d.x, -d.y, d.x, 0.0];
            self.cross[9 * c..9 * c + 9].copy_from_slice(&cross);
        }
        let slots = [t.ag.as_slice(), &self.cross[..], t.j.as_slice()];
        for (k, map) in self.maps.iter().enumerate() {
            let nnz = self.hqp.levels()[k].a.nnz();
            let values = &mut self.values[..nnz];
            values.copy_from_slice(self.hqp.levels()[k].a.values());
            map.fill(&slots, values);
            self.hqp.set_level_a_values(k, values)?;
        }
        // Right-hand sides.
        let (m, g) = (self.mass, self.gravity);
        let b = &mut self.b;
        for i in 0..6 {
            b[i] = (if i < 3 { 0.0 } else { m * g[i - 3] }) - t.bg[i];
        }
        self.hqp.set_level_b(0, &b[..6])?;
        refs.contact_rhs_into(&t.jdot_v, &mut b[..3 * nc])?;
        self.hqp.set_level_b(1, &b[..3 * nc])?;
        let hdes = t.momentum_rate_reference(
            m,
            &refs.com,
            params.kp_com,
            params.kv_com,
            params.k_momentum,
        );
        for i in 0..6 {
            b[i] = hdes[i] - t.bg[i];
        }
        self.hqp.set_level_b(2, &b[..6])?;
        let na = nv - 6;
        posture_reference_into(
            state,
            &refs.posture,
            (params.kp_posture, params.kv_posture),
            &mut b[..na],
        )?;
        let mut rows4 = na;
        if params.kp_base > 0.0 {
            // Base angular velocity and acceleration are in base coordinates (x[0..3]); the
            // error log(Rᵀ R_ref) with R_ref = I is in base coordinates too.
            let r = quat_to_matrix(&[state.q[3], state.q[4], state.q[5], state.q[6]]);
            let e = so3_log(&r.transpose());
            let kv = 2.0 * params.kp_base.sqrt();
            for i in 0..3 {
                b[na + i] = params.kp_base * e[i] - kv * state.v[i];
            }
            rows4 += 3;
        }
        self.hqp.set_level_b(3, &b[..rows4])?;
        Ok(&self.hqp)
    }

    /// The HQP of the last fill.
    pub fn hqp(&self) -> &Hqp {
        &self.hqp
    }

    /// Layout of x.
    pub fn layout(&self) -> &WbcHqpLayout {
        &self.layout
    }

    /// The contact set the structure was built for.
    pub fn contacts(&self) -> &ContactSet {
        &self.contacts
    }

    /// The parameters the structure was built with.
    pub fn params(&self) -> &WbcHqpParams {
        &self.params
    }

    /// The instance of the last fill (a copy of the HQP).
    pub fn instance(&self) -> WbcHqp {
        WbcHqp {
            hqp: self.hqp.clone(),
            layout: self.layout.clone(),
        }
    }

    /// The instance of the last fill, taking the builder's HQP.
    pub fn into_instance(self) -> WbcHqp {
        WbcHqp {
            hqp: self.hqp,
            layout: self.layout,
        }
    }
}

/// Builds the wbc-hqp instance at `state` (a [`WbcHqpBuilder`] made and filled once; a
/// controller keeps the builder instead).
pub fn build_wbc_hqp(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    refs: &BalanceReferences,
    params: &WbcHqpParams,
) -> Result<WbcHqp, ProblemError> {
    let mut builder = WbcHqpBuilder::new(model, contacts, params.clone())?;
    builder.fill(model, data, state, refs)?;
    Ok(builder.into_instance())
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
    let mut fext = vec![Force::zero(); model.nbodies()];
    let mut tau = vec![0.0; model.nv().saturating_sub(6)];
    let base = torques_from_solution_into(model, data, state, contacts, x, &mut fext, &mut tau)?;
    Ok((tau, base))
}

/// [`torques_from_solution`] into caller-owned buffers: `fext` (one force per body) and `tau`
/// (one torque per actuated joint). Returns the residual base wrench; allocates nothing.
pub fn torques_from_solution_into(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    x: &[f64],
    fext: &mut [Force],
    tau: &mut [f64],
) -> Result<[f64; 6], ProblemError> {
    let nv = model.nv();
    if x.len() != nv + 3 * contacts.len() {
        return Err(ProblemError::invalid(format!(
            "solution has {} entries, expected {}",
            x.len(),
            nv + 3 * contacts.len()
        )));
    }
    if tau.len() != nv.saturating_sub(6) {
        return Err(ProblemError::invalid(format!(
            "a torque buffer of {} entries for {} joints",
            tau.len(),
            nv.saturating_sub(6)
        )));
    }
    contact_forces_as_external_into(model, data, state, contacts, &x[nv..], fext)?;
    let all = rnea(model, data, &state.q, &state.v, &x[..nv], Some(fext))?;
    let mut base = [0.0; 6];
    base.copy_from_slice(&all.as_slice()[..6]);
    tau.copy_from_slice(&all.as_slice()[6..]);
    Ok(base)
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
    let mut fext = vec![Force::zero(); model.nbodies()];
    contact_forces_as_external_into(model, data, state, contacts, lambda, &mut fext)?;
    Ok(fext)
}

/// [`contact_forces_as_external`] into `fext` (one force per body, overwritten).
pub fn contact_forces_as_external_into(
    model: &Model,
    data: &mut Data,
    state: &RobotState,
    contacts: &ContactSet,
    lambda: &[f64],
    fext: &mut [Force],
) -> Result<(), ProblemError> {
    if fext.len() != model.nbodies() || lambda.len() != 3 * contacts.len() {
        return Err(ProblemError::invalid(format!(
            "{} external forces for {} bodies, {} contact forces for {} contacts",
            fext.len(),
            model.nbodies(),
            lambda.len(),
            contacts.len()
        )));
    }
    dynamics::forward_kinematics(model, data, &state.q)?;
    fext.iter_mut().for_each(|f| *f = Force::zero());
    for (c, contact) in contacts.contacts.iter().enumerate() {
        let cp = model.contact_points().get(contact.point).ok_or_else(|| {
            ProblemError::invalid(format!(
                "contact point index {} out of range",
                contact.point
            ))
        })?;
        let r = data.o_m_i[cp.body].rotation;
        let f_world = Vector3::new(lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]);
        let f = r.transpose() * f_world;
        let moment = cp.position.cross(&f);
        let e = &mut fext[cp.body];
        *e = Force::new(e.angular + moment, e.linear + f);
    }
    Ok(())
}

/// Stacked λ of a solution as a vector (for checks).
pub fn forces_of(layout: &WbcHqpLayout, x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(&x[layout.nv..layout.nv + 3 * layout.nc])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::test_support::{assert_same_csc, assert_same_vec, contact_sets, states};
    use crate::assembly::Triplets;

    /// The triplet assembly the builder replaced, kept as the yardstick of the in-place
    /// builder.
    fn triplet_wbc_hqp(
        model: &Model,
        data: &mut Data,
        state: &RobotState,
        contacts: &ContactSet,
        refs: &BalanceReferences,
        params: &WbcHqpParams,
    ) -> Result<WbcHqp, ProblemError> {
        let na = check_floating(model)?;
        let mut t = BalanceTerms::new(model, contacts.len(), false);
        t.compute(model, data, state, contacts)?;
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
        let level2 = HqpLevel::equalities(WBC_HQP_LEVELS[1], t2.build(3 * nc, n), {
            let mut rhs = vec![0.0; 3 * nc];
            refs.contact_rhs_into(&t.jdot_v, &mut rhs)?;
            rhs
        });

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
        let mut b4 = vec![0.0; na];
        posture_reference_into(
            state,
            &refs.posture,
            (params.kp_posture, params.kv_posture),
            &mut b4,
        )?;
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

    fn assert_same(a: &Hqp, b: &Hqp) {
        assert_eq!(a.n(), b.n());
        assert_eq!(a.levels().len(), b.levels().len());
        for (l, m) in a.levels().iter().zip(b.levels()) {
            assert_eq!(l.name, m.name);
            assert_same_csc(&l.name, &l.a, &m.a);
            assert_same_csc(&l.name, &l.g, &m.g);
            assert_same_vec(&l.name, &l.b, &m.b);
            assert_same_vec(&l.name, &l.h, &m.h);
        }
        assert_same_csc("hard G", a.hard_g(), b.hard_g());
        assert_same_vec("hard h", a.hard_h(), b.hard_h());
        assert_same_vec("lb", a.lb(), b.lb());
        assert_same_vec("ub", a.ub(), b.ub());
    }

    #[test]
    fn the_builder_refilled_in_place_gives_the_triplet_assembly_bit_for_bit() {
        let model = dynamics::sample_models::thesis_humanoid();
        let mut data = Data::new(&model);
        let mut refs = BalanceReferences::initial(&model).unwrap();
        refs.com.z -= 0.02;
        for kp_base in [0.0, 10.0] {
            let params = WbcHqpParams {
                kp_base,
                ..WbcHqpParams::default()
            };
            for contacts in contact_sets(&model) {
                let mut builder = WbcHqpBuilder::new(&model, &contacts, params.clone()).unwrap();
                let id = builder.hqp().pattern_id();
                for (k, state) in states(&model).iter().enumerate() {
                    refs.contact_accelerations = if k % 2 == 0 {
                        (0..3 * contacts.len()).map(|i| -0.02 * i as f64).collect()
                    } else {
                        Vec::new()
                    };
                    let reference =
                        triplet_wbc_hqp(&model, &mut data, state, &contacts, &refs, &params)
                            .unwrap();
                    builder.fill(&model, &mut data, state, &refs).unwrap();
                    assert_eq!(builder.hqp().pattern_id(), id, "the pattern id is kept");
                    assert_same(builder.hqp(), &reference.hqp);
                    let fresh =
                        build_wbc_hqp(&model, &mut data, state, &contacts, &refs, &params).unwrap();
                    assert_same(&fresh.hqp, &reference.hqp);
                    assert_eq!(fresh.layout, reference.layout);
                }
            }
        }
    }

    #[test]
    fn torques_into_buffers_are_the_allocating_ones() {
        let model = dynamics::sample_models::thesis_humanoid();
        let mut data = Data::new(&model);
        let contacts = ContactSet::flat(&model, crate::Feet::Both, 0.8).unwrap();
        let state = &states(&model)[1];
        let n = model.nv() + 3 * contacts.len();
        let x: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin()).collect();
        let (tau, base) = torques_from_solution(&model, &mut data, state, &contacts, &x).unwrap();
        let mut fext = vec![Force::zero(); model.nbodies()];
        let mut tau2 = vec![1.0; model.nv() - 6];
        let base2 = torques_from_solution_into(
            &model, &mut data, state, &contacts, &x, &mut fext, &mut tau2,
        )
        .unwrap();
        assert_same_vec("tau", &tau, &tau2);
        assert_same_vec("base", &base, &base2);
        assert!(tau.iter().any(|t| t.abs() > 1.0));
        let mut short = vec![0.0; 3];
        assert!(torques_from_solution_into(
            &model, &mut data, state, &contacts, &x, &mut fext, &mut short
        )
        .is_err());
    }
}
