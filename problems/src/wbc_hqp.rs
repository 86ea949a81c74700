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

use dynamics::nalgebra::{DMatrix, DVector, Vector3};
use dynamics::spatial::Force;
use dynamics::{rnea, Data, Model};
use serde::{Deserialize, Serialize};
use solvers::hqp::{Hqp, HqpLevel};

use crate::assembly::{Source, SourcedTriplets, TreeStructure, ValueMap};
use crate::contacts::{foot_runs, ContactSet, CopRows};
use crate::wbc_qp::{
    base_orientation_reference, check_floating, contact_bodies, posture_reference_into,
    BalanceReferences, BalanceTerms,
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
    /// Weight of the pelvis-orientation rows against the joint rows of the posture level
    /// (`None`: 1, least squares with the joints; 10 holds the pelvis before the joint angles —
    /// on feet split ±0.2 m the joint posture (4.20) cannot be met, and the unweighted
    /// compromise tilts the pelvis).
    #[serde(default)]
    pub base_weight: Option<f64>,
    /// How the centroidal angular momentum is regulated.
    #[serde(default)]
    pub angular_momentum: AngularMomentumTask,
    /// Centre-of-pressure constraints per foot: the CoP of every foot (the contacts on one
    /// body) kept this far (m) inside the extent of its contact points along each tangent of
    /// its surface, as hard inequalities beside the friction pyramids (`None`, the default:
    /// none, as in the thesis — four corner points with non-negative normal forces already
    /// keep the CoP on the foot, with no margin).
    #[serde(default)]
    pub cop_margin: Option<f64>,
    /// How the contact-acceleration level (4.18) is written.
    #[serde(default)]
    pub contact_task: ContactTask,
}

/// The rows of the contact-acceleration level (4.18).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactTask {
    /// The thesis's: J q̈ = a_d − J̇q̇ for every contact point, 3 rows each — 12 rows of rank 6
    /// for a rigid foot on four points, which every later level of the cascade holds as
    /// equalities (redundant rows an interior point or a KKT factorisation has to cope with).
    #[default]
    Points,
    /// Six rows per foot (the contacts on one body, at least three, not on a line), the same
    /// condition for a rigid foot with full rank: with dᵢ = cᵢ − c̄ the contacts' offsets from
    /// their centroid, the mean (1/k) Σᵢ eᵢ and the moment (1/Σ‖dᵢ‖²) Σᵢ dᵢ × eᵢ of the point
    /// equations eᵢ = Jᵢ q̈ + J̇ᵢq̇ − a_d,i. For a rigid foot eᵢ = e₀ + α × dᵢ, so the two are
    /// zero exactly when every eᵢ is (the moment is Σ dᵢ × (α × dᵢ), a positive definite map
    /// of α for contacts not on a line).
    Feet,
}

/// How the chapter 4 controller regulates the centroidal angular momentum k.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngularMomentumTask {
    /// The thesis's (4.19) with (3.26): k̇ = −K_G k in the momentum level, at the same priority
    /// as the linear momentum.
    #[default]
    Momentum,
    /// Damping in a level of its own (`angular-momentum`) after the linear momentum, before
    /// the posture: the linear momentum — the COM —
    /// comes first, and the robot may use angular momentum (hip strategy) when the COM task
    /// needs it, which is then damped with K_G where freedom is left.
    Damping,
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
            base_weight: None,
            angular_momentum: AngularMomentumTask::Momentum,
            cop_margin: None,
            contact_task: ContactTask::Points,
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

/// Names of the four levels of table 4.2.
pub const WBC_HQP_LEVELS: [&str; 4] = [
    "centroidal-dynamics",
    "contact-acceleration",
    "momentum",
    "posture",
];

/// Name of the angular-momentum level ([`AngularMomentumTask::Damping`]).
pub const ANGULAR_MOMENTUM_LEVEL: &str = "angular-momentum";

/// Value slots of the wbc-hqp structure: A_G, the cross products of level 1, J, the
/// coefficients of the CoP rows.
const SLOT_AG: usize = 0;
const SLOT_CROSS: usize = 1;
const SLOT_J: usize = 2;
const SLOT_COP: usize = 3;
const SLOT_FEET: usize = 4;

/// What one level of a wbc-hqp instance holds (its rows' right-hand sides are written from it).
#[derive(Clone, Copy, Debug, PartialEq)]
enum LevelKind {
    /// Centroidal dynamics (4.17), 6 rows.
    Dynamics,
    /// Contact accelerations (4.18), 3 per contact.
    Contacts,
    /// Momentum (4.19): rows `from..6` of ḣ_des (0: all six; 3: the linear part only).
    Momentum { from: usize },
    /// Angular-momentum damping, 3 rows.
    Angular,
    /// Posture (4.20), with the pelvis rows after the joints when `base`.
    Posture { base: bool },
}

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
    /// What each level holds.
    kinds: Vec<LevelKind>,
    /// The feet of the contact set (runs of contacts on one body) and, for
    /// [`ContactTask::Feet`], the level-2 rows (6 per foot × nv, column-major) and the point
    /// right-hand sides they combine.
    feet: Vec<(usize, usize)>,
    feet_rows: Vec<f64>,
    point_rhs: Vec<f64>,
    /// The CoP rows ([`WbcHqpParams::cop_margin`]) and their coefficients.
    cop: Option<CopRows>,
    cop_values: Vec<f64>,
    /// The map of the hard inequalities' values (pyramids constant, CoP rows from
    /// [`SLOT_COP`]) and their buffer; `None` without CoP rows.
    hard_map: Option<ValueMap>,
    hard_values: Vec<f64>,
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
        let feet = foot_runs(&body_of_contact);
        let contact_rows = match params.contact_task {
            ContactTask::Points => {
                t2.dense(0, 0, SLOT_J, (3 * nc, nv), 1.0, |r, k| {
                    structure.moves(body_of_contact[r / 3], k)
                });
                3 * nc
            }
            ContactTask::Feet => {
                if let Some((f, l)) = feet.iter().find(|(f, l)| l - f < 2) {
                    return Err(ProblemError::invalid(format!(
                        "the feet contact task needs three contacts per foot, not {} (contacts {f}..={l})",
                        l - f + 1
                    )));
                }
                let rows = 6 * feet.len();
                t2.dense(0, 0, SLOT_FEET, (rows, nv), 1.0, |r, k| {
                    structure.moves(body_of_contact[feet[r / 6].0], k)
                });
                rows
            }
        };
        // 3. Momentum (the linear rows only when the angular momentum has its own level).
        let split = params.angular_momentum == AngularMomentumTask::Damping;
        let from = if split { 3 } else { 0 };
        let mut t3 = SourcedTriplets::default();
        ag_rows(&mut t3, from..6, nv);
        let base = params.kp_base > 0.0;
        let mut tasks: Vec<(&str, SourcedTriplets, usize, LevelKind)> = vec![
            (WBC_HQP_LEVELS[0], t1, 6, LevelKind::Dynamics),
            (WBC_HQP_LEVELS[1], t2, contact_rows, LevelKind::Contacts),
            (
                WBC_HQP_LEVELS[2],
                t3,
                6 - from,
                LevelKind::Momentum { from },
            ),
        ];
        if split {
            let mut t = SourcedTriplets::default();
            ag_rows(&mut t, 0..3, nv);
            tasks.push((ANGULAR_MOMENTUM_LEVEL, t, 3, LevelKind::Angular));
        }
        // 4. Posture (and, optionally, the pelvis orientation).
        let mut t4 = SourcedTriplets::default();
        t4.identity(0, 6, na, 1.0);
        let mut rows4 = na;
        if base {
            t4.identity(na, 0, 3, params.base_weight.unwrap_or(1.0));
            rows4 += 3;
        }
        tasks.push((WBC_HQP_LEVELS[3], t4, rows4, LevelKind::Posture { base }));
        let mut levels = Vec::with_capacity(tasks.len());
        let mut maps = Vec::with_capacity(tasks.len());
        let mut kinds = Vec::with_capacity(tasks.len());
        for (name, t, rows, kind) in &tasks {
            let (a, map) = ValueMap::new(*rows, n, t)?;
            levels.push(HqpLevel::equalities(name, a, vec![0.0; *rows]));
            maps.push(map);
            kinds.push(*kind);
        }
        // Hard friction pyramids, then the CoP rows of every foot.
        let mut tp = SourcedTriplets::default();
        for (c, contact) in contacts.contacts.iter().enumerate() {
            for (r, row) in contact.pyramid_rows().iter().enumerate() {
                for k in 0..3 {
                    tp.push(4 * c + r, nv + 3 * c + k, Source::Const(row[k]));
                }
            }
        }
        let mut rows_hard = 4 * nc;
        let cop = match params.cop_margin {
            Some(m) => Some(CopRows::new(contacts, &body_of_contact, m)?),
            None => None,
        };
        if let Some(rows) = &cop {
            for (row, contact, k, index) in rows.pattern(contacts) {
                tp.push(
                    rows_hard + row,
                    nv + 3 * contact + k,
                    Source::Slot {
                        slot: SLOT_COP,
                        index,
                        inner: 1.0,
                        outer: 1.0,
                    },
                );
            }
            rows_hard += rows.rows();
        }
        let (pyramid, hard_map) = ValueMap::new(rows_hard, n, &tp)?;
        let hard_values = pyramid.values().to_vec();
        let hqp = Hqp::new(n, levels)?.with_hard_inequalities(pyramid, vec![0.0; rows_hard])?;
        let most = hqp
            .levels()
            .iter()
            .map(|l| l.a.nnz().max(l.n_eq()))
            .max()
            .unwrap_or(0);
        let feet_rows = match params.contact_task {
            ContactTask::Feet => 6 * feet.len() * nv,
            ContactTask::Points => 0,
        };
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
            kinds,
            feet_rows: vec![0.0; feet_rows],
            point_rhs: vec![0.0; 3 * nc],
            feet,
            cop_values: vec![0.0; cop.as_ref().map_or(0, CopRows::values_len)],
            hard_map: cop.is_some().then_some(hard_map),
            cop,
            hard_values,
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
        if let Some(rows) = &self.cop {
            rows.fill(
                &self.contacts,
                &self.terms.contact_positions,
                &mut self.cop_values,
            );
        }
        if self.params.contact_task == ContactTask::Feet {
            refs.contact_rhs_into(&self.terms.jdot_v, &mut self.point_rhs)?;
            feet_rows_into(
                &self.feet,
                &self.terms.j,
                &self.terms.contact_positions,
                &mut self.point_rhs,
                &mut self.feet_rows,
            );
        }
        let t = &self.terms;
        let params = &self.params;
        let (nv, nc) = (self.layout.nv, self.layout.nc);
        for (c, p) in t.contact_positions.iter().enumerate() {
            let d: Vector3<f64> = p - t.com;
            let cross = [0.0, -d.z, d.y, d.z, 0.0, -d.x, -d.y, d.x, 0.0];
            self.cross[9 * c..9 * c + 9].copy_from_slice(&cross);
        }
        let slots = [
            t.ag.as_slice(),
            &self.cross[..],
            t.j.as_slice(),
            &self.cop_values[..],
            &self.feet_rows[..],
        ];
        for (k, map) in self.maps.iter().enumerate() {
            let nnz = self.hqp.levels()[k].a.nnz();
            let values = &mut self.values[..nnz];
            values.copy_from_slice(self.hqp.levels()[k].a.values());
            map.fill(&slots, values);
            self.hqp.set_level_a_values(k, values)?;
        }
        if let Some(map) = &self.hard_map {
            map.fill(&slots, &mut self.hard_values);
            self.hqp.set_hard_g_values(&self.hard_values)?;
        }
        // Right-hand sides.
        let (m, g) = (self.mass, self.gravity);
        let na = nv - 6;
        let hdes = t.momentum_rate_reference(
            m,
            &refs.com,
            params.kp_com,
            params.kv_com,
            params.k_momentum,
        );
        let b = &mut self.b;
        for (k, kind) in self.kinds.iter().enumerate() {
            let rows = match *kind {
                LevelKind::Dynamics => {
                    for i in 0..6 {
                        b[i] = (if i < 3 { 0.0 } else { m * g[i - 3] }) - t.bg[i];
                    }
                    6
                }
                LevelKind::Contacts => match params.contact_task {
                    ContactTask::Points => {
                        refs.contact_rhs_into(&t.jdot_v, &mut b[..3 * nc])?;
                        3 * nc
                    }
                    ContactTask::Feet => {
                        let rows = 6 * self.feet.len();
                        b[..rows].copy_from_slice(&self.point_rhs[..rows]);
                        rows
                    }
                },
                LevelKind::Momentum { from } => {
                    for i in from..6 {
                        b[i - from] = hdes[i] - t.bg[i];
                    }
                    6 - from
                }
                LevelKind::Angular => {
                    for i in 0..3 {
                        b[i] = hdes[i] - t.bg[i];
                    }
                    3
                }
                LevelKind::Posture { base } => {
                    posture_reference_into(
                        state,
                        &refs.posture,
                        (params.kp_posture, params.kv_posture),
                        &mut b[..na],
                    )?;
                    if base {
                        // Base angular velocity and acceleration are in base coordinates
                        // (x[0..3]); the error log(Rᵀ R_ref) with R_ref = I is in base
                        // coordinates too.
                        let r = base_orientation_reference(state, params.kp_base);
                        match params.base_weight {
                            None => b[na..na + 3].copy_from_slice(&r),
                            Some(w) => {
                                for i in 0..3 {
                                    b[na + i] = w * r[i];
                                }
                            }
                        }
                        na + 3
                    } else {
                        na
                    }
                }
            };
            self.hqp.set_level_b(k, &b[..rows])?;
        }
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

/// Adds rows `rows` of A_G (slot [`SLOT_AG`], 6 × nv column-major) as rows 0.. of a block.
fn ag_rows(t: &mut SourcedTriplets, rows: std::ops::Range<usize>, nv: usize) {
    let from = rows.start;
    for j in 0..nv {
        for i in rows.clone() {
            t.push(
                i - from,
                j,
                Source::Slot {
                    slot: SLOT_AG,
                    index: i + 6 * j,
                    inner: 1.0,
                    outer: 1.0,
                },
            );
        }
    }
}

/// The rows of [`ContactTask::Feet`]: for every foot (contacts `first..=last`), the mean
/// (1/k) Σᵢ Jᵢ and the moment (1/Σ‖dᵢ‖²) Σᵢ [dᵢ]× Jᵢ of its contacts' Jacobian rows
/// (`j`, 3 rows per contact), dᵢ the offsets of the contact positions from their centroid,
/// into `rows` (6 per foot × nv, column-major); the same combinations of the point right-hand
/// sides `rhs` (3 per contact) into its first 6 per foot entries (in place: foot f's entries
/// 6f.. are written after its contacts' 3·first.. are read, and 6f ≤ 3·first).
fn feet_rows_into(
    feet: &[(usize, usize)],
    j: &DMatrix<f64>,
    positions: &[Vector3<f64>],
    rhs: &mut [f64],
    rows: &mut [f64],
) {
    let nv = j.ncols();
    let nr = 6 * feet.len();
    rows.iter_mut().for_each(|v| *v = 0.0);
    for (f, &(first, last)) in feet.iter().enumerate() {
        let k = (last - first + 1) as f64;
        let centroid: Vector3<f64> = (first..=last).map(|c| positions[c]).sum::<Vector3<f64>>() / k;
        let spread: f64 = (first..=last)
            .map(|c| (positions[c] - centroid).norm_squared())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let mut out = [0.0; 6];
        for c in first..=last {
            let d = positions[c] - centroid;
            let e = Vector3::new(rhs[3 * c], rhs[3 * c + 1], rhs[3 * c + 2]);
            let m = d.cross(&e);
            for i in 0..3 {
                out[i] += e[i] / k;
                out[3 + i] += m[i] / spread;
            }
            for col in 0..nv {
                let jc = Vector3::new(j[(3 * c, col)], j[(3 * c + 1, col)], j[(3 * c + 2, col)]);
                let mc = d.cross(&jc);
                let base = col * nr + 6 * f;
                for i in 0..3 {
                    rows[base + i] += jc[i] / k;
                    rows[base + 3 + i] += mc[i] / spread;
                }
            }
        }
        rhs[6 * f..6 * f + 6].copy_from_slice(&out);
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
    use dynamics::spatial::{quat_to_matrix, so3_log};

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
