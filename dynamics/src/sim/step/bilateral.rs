//! The bilateral branch of the step: the thesis's glued feet (4.22).

use nalgebra::Vector3;

use super::Simulator;
use crate::sim::bilateral::bilateral_impulses;
use crate::sim::contact::ActiveContact;
use crate::sim::error::SimError;
use crate::sim::StepInfo;

impl Simulator {
    pub(super) fn bilateral(
        &mut self,
        alpha: f64,
        beta: f64,
        t: f64,
        dt: f64,
        info: &mut StepInfo,
    ) -> Result<usize, SimError> {
        let nv = self.model.nv();
        let g = self.glued.len();
        let m = 3 * g;
        self.contacts.clear();
        for gi in 0..g {
            let gl = &self.glued[gi];
            let surface = &self.world.surfaces[gl.surface];
            let anchor = surface.origin_at(t) + surface.rotation * gl.anchor_local;
            let vel = surface.motion.velocity(t, dt);
            let offset = self.data.contact_positions[gl.point] - anchor;
            info.max_penetration = info.max_penetration.max(offset.norm());
            let pr = 3 * gl.point;
            for d in 0..3 {
                let mut dot = 0.0;
                for j in 0..nv {
                    let val = self.data.contact_jacobian[(pr + d, j)];
                    self.jc[(3 * gi + d, j)] = val;
                    dot += val * self.v_free[j];
                }
                self.rhs[3 * gi + d] = vel[d] - alpha * offset[d] - dot;
            }
            let r = &surface.rotation;
            self.contacts.push(ActiveContact {
                point: gl.point,
                surface: gl.surface,
                frame: nalgebra::Matrix3::from_columns(&[
                    r.column(1).into_owned(),
                    r.column(0).into_owned(),
                    r.column(2).into_owned(),
                ]),
                gap: offset.dot(&r.column(1).into_owned()),
                surface_velocity: vel,
                mu: surface.mu,
            });
        }
        info.contacts = g;
        info.loaded_contacts = g;
        self.forces_world
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
        if g == 0 {
            return Ok(0);
        }
        self.delassus(m);
        if !bilateral_impulses(&mut self.delassus, m, beta, &mut self.rhs) {
            return Err(SimError::Singular(
                "regularised Delassus matrix of the glued points (β too small?)",
            ));
        }
        self.impulse[..m].copy_from_slice(&self.rhs[..m]);
        if let Some(i) = self.impulse[..m].iter().position(|x| !x.is_finite()) {
            return Err(SimError::NonFinite(format!("glue impulse {i}")));
        }
        for gi in 0..g {
            let p = self.glued[gi].point;
            self.forces_world[p] = Vector3::new(
                self.impulse[3 * gi],
                self.impulse[3 * gi + 1],
                self.impulse[3 * gi + 2],
            ) / dt;
        }
        Ok(m)
    }
}
