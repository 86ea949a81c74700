//! The simulator: state, buffers and the time step; the two contact models' branches of the
//! step are in [`unilateral`] and [`bilateral`].

mod bilateral;
mod unilateral;

use nalgebra::{DMatrix, DVector, DVectorView, Vector3};
use serde::{Deserialize, Serialize};

use super::contact::ActiveContact;
use super::error::SimError;
use super::forces::ExternalForce;
use super::linalg::{cholesky_in_place, cholesky_solve_in_place};
use super::settings::{ContactModel, SimSettings};
use super::world::World;
use crate::{
    contact_kinematics, crba, integrate_in_place, rnea, validate_configuration, validate_velocity,
};
use crate::{Data, Force, Model};

/// What happened in one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepInfo {
    /// Contacts (unilateral: candidates near a surface; bilateral: glued points).
    pub contacts: usize,
    /// Contacts with a positive normal impulse (bilateral: all glued points).
    pub loaded_contacts: usize,
    /// PGS sweeps (0 for the bilateral model).
    pub iterations: u32,
    /// Whether PGS met its tolerance (always true for the bilateral model).
    pub converged: bool,
    /// Deepest penetration at the start of the step (m, ≥ 0); for the bilateral model the
    /// largest distance of a glued point from its anchor.
    pub max_penetration: f64,
    /// Largest tangential speed of a loaded contact relative to its surface after the step (m/s).
    pub max_slip_speed: f64,
}

#[derive(Clone, Debug)]
struct Glued {
    point: usize,
    surface: usize,
    anchor_local: Vector3<f64>,
}

/// A floating-base (or fixed-base) robot in a [`World`], stepped at the velocity level.
///
/// The state is `(q, v)` in the crate's conventions. [`Simulator::step`] takes the actuated
/// torques (nv − 6 for a floating base, nv otherwise) and advances the state by Δt.
pub struct Simulator {
    model: Model,
    data: Data,
    world: World,
    settings: SimSettings,
    forces: Vec<ExternalForce>,
    q: DVector<f64>,
    v: DVector<f64>,
    steps: u64,
    offset: usize,
    zero: DVector<f64>,
    v_free: DVector<f64>,
    chol: DMatrix<f64>,
    jc: DMatrix<f64>,
    minv_jt: DMatrix<f64>,
    column: Vec<f64>,
    delassus: DMatrix<f64>,
    rhs: Vec<f64>,
    impulse: Vec<f64>,
    mu: Vec<f64>,
    fext: Vec<Force>,
    contacts: Vec<ActiveContact>,
    warm: Vec<Vector3<f64>>,
    warm_surface: Vec<Option<usize>>,
    forces_world: Vec<Vector3<f64>>,
    glued: Vec<Glued>,
    last: StepInfo,
}

impl Simulator {
    /// A simulator of `model` in `world`, starting at `(q, v)` at t = 0, with the external
    /// forces `forces`. With the bilateral model every glued point is anchored where it is now,
    /// on the surface it is closest to (within 1 cm, over the surface's extent).
    pub fn new(
        model: &Model,
        world: World,
        settings: SimSettings,
        forces: Vec<ExternalForce>,
        q: &DVector<f64>,
        v: &DVector<f64>,
    ) -> Result<Self, SimError> {
        if !(settings.dt.is_finite() && settings.dt > 0.0) {
            return Err(SimError::Invalid(format!(
                "time step {} must be positive",
                settings.dt
            )));
        }
        for s in &world.surfaces {
            s.validate().map_err(SimError::Invalid)?;
        }
        for f in &forces {
            if f.body >= model.nbodies() {
                return Err(SimError::Invalid(format!(
                    "external force on body {} of {}",
                    f.body,
                    model.nbodies()
                )));
            }
            let finite = f.force.iter().chain(f.point.iter()).all(|x| x.is_finite())
                && f.start.is_finite()
                && f.duration.is_finite();
            if !finite {
                return Err(SimError::Invalid("an external force is not finite".into()));
            }
        }
        match &settings.contact {
            ContactModel::Unilateral(u) => {
                let ok = u.erp >= 0.0
                    && u.erp <= 1.0
                    && u.slop >= 0.0
                    && u.cfm >= 0.0
                    && u.margin >= 0.0
                    && u.max_depth > 0.0;
                if !ok
                    || u.pgs.max_iterations == 0
                    || !(u.pgs.tolerance.is_finite() && u.pgs.tolerance > 0.0)
                {
                    return Err(SimError::Invalid(
                        "unilateral contact settings out of range".into(),
                    ));
                }
            }
            ContactModel::Bilateral(b) => {
                if !(b.alpha >= 0.0 && b.beta >= 0.0 && b.alpha.is_finite() && b.beta.is_finite()) {
                    return Err(SimError::Invalid(
                        "Baumgarte α and CFM β must be finite and ≥ 0".into(),
                    ));
                }
                if let Some(&p) = b
                    .points
                    .iter()
                    .find(|&&p| p >= model.contact_points().len())
                {
                    return Err(SimError::Invalid(format!(
                        "glued point {p} is not a contact point of the model"
                    )));
                }
            }
        }
        validate_configuration(model, q)?;
        validate_velocity(model, v)?;
        let nv = model.nv();
        let ncp = model.contact_points().len();
        let offset = if model.is_floating_base() { 6 } else { 0 };
        let mut sim = Self {
            model: model.clone(),
            data: Data::new(model),
            world,
            settings,
            forces,
            q: q.clone(),
            v: v.clone(),
            steps: 0,
            offset,
            zero: DVector::zeros(nv),
            v_free: DVector::zeros(nv),
            chol: DMatrix::zeros(nv, nv),
            jc: DMatrix::zeros(3 * ncp, nv),
            minv_jt: DMatrix::zeros(nv, 3 * ncp),
            column: vec![0.0; nv],
            delassus: DMatrix::zeros(3 * ncp, 3 * ncp),
            rhs: vec![0.0; 3 * ncp],
            impulse: vec![0.0; 3 * ncp],
            mu: vec![0.0; ncp],
            fext: vec![Force::zero(); model.nbodies()],
            contacts: Vec::with_capacity(ncp),
            warm: vec![Vector3::zeros(); ncp],
            warm_surface: vec![None; ncp],
            forces_world: vec![Vector3::zeros(); ncp],
            glued: Vec::new(),
            last: StepInfo::default(),
        };
        if let ContactModel::Bilateral(b) = &sim.settings.contact {
            let points = b.points.clone();
            contact_kinematics(&sim.model, &mut sim.data, &sim.q, &sim.v)?;
            for p in points {
                let pos = sim.data.contact_positions[p];
                let found = sim
                    .world
                    .surfaces
                    .iter()
                    .enumerate()
                    .map(|(s, surf)| (s, surf.local(&pos, 0.0)))
                    .filter(|(s, l)| sim.world.surfaces[*s].covers(l) && l.y.abs() < 0.01)
                    .min_by(|a, b| a.1.y.abs().total_cmp(&b.1.y.abs()));
                let Some((surface, l)) = found else {
                    return Err(SimError::Invalid(format!(
                        "glued point '{}' is not on a surface",
                        sim.model.contact_points()[p].name
                    )));
                };
                sim.glued.push(Glued {
                    point: p,
                    surface,
                    anchor_local: Vector3::new(l.x, 0.0, l.z),
                });
            }
        }
        Ok(sim)
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The settings.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// Configuration.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// Velocity.
    pub fn v(&self) -> &DVector<f64> {
        &self.v
    }

    /// Simulated time (s): steps taken × Δt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.settings.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Replaces the state (checked).
    pub fn set_state(&mut self, q: &DVector<f64>, v: &DVector<f64>) -> Result<(), SimError> {
        validate_configuration(&self.model, q)?;
        validate_velocity(&self.model, v)?;
        self.q.copy_from(q);
        self.v.copy_from(v);
        Ok(())
    }

    /// The contacts of the last step, as detected at its start (bilateral: the glued points,
    /// with their surfaces' frames).
    pub fn contacts(&self) -> &[ActiveContact] {
        &self.contacts
    }

    /// The contact force of every model contact point over the last step (impulse / Δt, world,
    /// N); zero for points that did not touch.
    pub fn contact_forces(&self) -> &[Vector3<f64>] {
        &self.forces_world
    }

    /// What happened in the last step.
    pub fn last_step(&self) -> &StepInfo {
        &self.last
    }

    /// The external forces acting during the step that starts now, summed (world, N).
    pub fn active_external_force(&self) -> Vector3<f64> {
        let (t, dt) = (self.time(), self.settings.dt);
        self.forces
            .iter()
            .filter(|f| f.active(t, dt))
            .map(|f| f.force)
            .sum()
    }

    /// Advances the state by Δt with the actuated torques `tau` (length nv − 6 for a floating
    /// base, nv otherwise). On error the state is left as it was before the step, except when
    /// the new state is not finite, which is reported and kept (so it can be inspected).
    pub fn step(&mut self, tau: &[f64]) -> Result<StepInfo, SimError> {
        let nv = self.model.nv();
        let na = nv - self.offset;
        if tau.len() != na {
            return Err(SimError::Invalid(format!(
                "{} torques for {na} actuated joints",
                tau.len()
            )));
        }
        if let Some(i) = tau.iter().position(|x| !x.is_finite()) {
            return Err(SimError::NonFinite(format!("torque {i}")));
        }
        let dt = self.settings.dt;
        let t = self.time();

        // 1. Kinematics, external forces, τ_rnea = h − Σ J_extᵀ f_ext, M.
        contact_kinematics(&self.model, &mut self.data, &self.q, &self.v)?;
        self.fext.iter_mut().for_each(|f| *f = Force::zero());
        for f in &self.forces {
            if f.active(t, dt) {
                let bf = f.body_force(&self.data.o_m_i[f.body].rotation);
                self.fext[f.body] += bf;
            }
        }
        rnea(
            &self.model,
            &mut self.data,
            &self.q,
            &self.v,
            &self.zero,
            Some(&self.fext),
        )?;
        for i in 0..nv {
            self.v_free[i] = -self.data.tau[i];
        }
        for i in 0..na {
            self.v_free[self.offset + i] += tau[i];
        }
        crba(&self.model, &mut self.data, &self.q)?;
        self.chol.copy_from(&self.data.m);
        if !cholesky_in_place(&mut self.chol, nv) {
            return Err(SimError::Singular("mass matrix"));
        }

        // 2. Free velocity v⁻ = v + Δt M⁻¹ (Sᵀτ − τ_rnea).
        cholesky_solve_in_place(&self.chol, nv, self.v_free.as_mut_slice());
        for i in 0..nv {
            self.v_free[i] = self.v[i] + dt * self.v_free[i];
        }

        // 3–4. Contacts and impulses.
        let mut info = StepInfo {
            converged: true,
            ..StepInfo::default()
        };
        let m = match &self.settings.contact {
            ContactModel::Unilateral(u) => {
                let u = u.clone();
                self.unilateral(&u, t, dt, &mut info)?
            }
            ContactModel::Bilateral(b) => {
                let (alpha, beta) = (b.alpha, b.beta);
                self.bilateral(alpha, beta, t, dt, &mut info)?
            }
        };

        // 5. v⁺ = v⁻ + M⁻¹ Jᵀ p, q⁺ = q ⊕ v⁺ Δt.
        self.v.copy_from(&self.v_free);
        if m > 0 {
            let p = DVectorView::from_slice(&self.impulse[..m], m);
            self.v
                .gemv(1.0, &self.minv_jt.view((0, 0), (nv, m)), &p, 1.0);
        }
        if let ContactModel::Unilateral(_) = self.settings.contact {
            self.record_unilateral(m, dt, &mut info);
        }
        integrate_in_place(&self.model, &mut self.q, &self.v, dt)?;
        self.steps += 1;
        if let Some(i) = self.v.iter().position(|x| !x.is_finite()) {
            return Err(SimError::NonFinite(format!(
                "velocity {i} at t = {:.4} s",
                self.time()
            )));
        }
        if let Some(i) = self.q.iter().position(|x| !x.is_finite()) {
            return Err(SimError::NonFinite(format!(
                "configuration {i} at t = {:.4} s",
                self.time()
            )));
        }
        self.last = info;
        Ok(info)
    }

    /// Fills `minv_jt` = M⁻¹ J_cᵀ and the Delassus matrix J_c M⁻¹ J_cᵀ from the first `m` rows
    /// of `jc`.
    fn delassus(&mut self, m: usize) {
        let nv = self.model.nv();
        for r in 0..m {
            for j in 0..nv {
                self.column[j] = self.jc[(r, j)];
            }
            cholesky_solve_in_place(&self.chol, nv, &mut self.column);
            for j in 0..nv {
                self.minv_jt[(j, r)] = self.column[j];
            }
        }
        // A = J_c (M⁻¹ J_cᵀ), symmetric: one triangle computed, mirrored. (nalgebra's gemm
        // allocates packing buffers; the loops do not.)
        for c in 0..m {
            for r in 0..=c {
                let mut s = 0.0;
                for j in 0..nv {
                    s += self.jc[(r, j)] * self.minv_jt[(j, c)];
                }
                self.delassus[(r, c)] = s;
                self.delassus[(c, r)] = s;
            }
        }
    }
}
