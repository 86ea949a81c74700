//! The unilateral branch of the step: contacts detected near the surfaces, impulses by PGS on
//! the friction set.

use nalgebra::Vector3;

use super::Simulator;
use crate::sim::contact::detect_contacts;
use crate::sim::error::SimError;
use crate::sim::pgs::solve_pgs;
use crate::sim::settings::UnilateralSettings;
use crate::sim::StepInfo;

impl Simulator {
    pub(super) fn unilateral(
        &mut self,
        u: &UnilateralSettings,
        t: f64,
        dt: f64,
        info: &mut StepInfo,
    ) -> Result<usize, SimError> {
        let nv = self.model.nv();
        detect_contacts(
            &self.world,
            &self.data.contact_positions,
            t,
            dt,
            u.margin,
            u.max_depth,
            &mut self.contacts,
        );
        let k = self.contacts.len();
        let m = 3 * k;
        info.contacts = k;
        for (ci, c) in self.contacts.iter().enumerate() {
            let pr = 3 * c.point;
            for r in 0..3 {
                let axis = c.frame.column(r);
                let mut dot = 0.0;
                for j in 0..nv {
                    let val = axis[0] * self.data.contact_jacobian[(pr, j)]
                        + axis[1] * self.data.contact_jacobian[(pr + 1, j)]
                        + axis[2] * self.data.contact_jacobian[(pr + 2, j)];
                    self.jc[(3 * ci + r, j)] = val;
                    dot += val * self.v_free[j];
                }
                self.rhs[3 * ci + r] = dot - axis.dot(&c.surface_velocity);
            }
            let bias = if c.gap > 0.0 {
                c.gap / dt
            } else {
                u.erp * (c.gap + u.slop).min(0.0) / dt
            };
            self.rhs[3 * ci] += bias;
            info.max_penetration = info.max_penetration.max(-c.gap);
            self.mu[ci] = c.mu;
            let warm = u.warm_start && self.warm_surface[c.point] == Some(c.surface);
            let w = if warm {
                self.warm[c.point]
            } else {
                Vector3::zeros()
            };
            self.impulse[3 * ci..3 * ci + 3].copy_from_slice(w.as_slice());
        }
        if k == 0 {
            return Ok(0);
        }
        self.delassus(m);
        let mean = (0..m).map(|i| self.delassus[(i, i)]).sum::<f64>() / m as f64;
        for i in 0..m {
            self.delassus[(i, i)] += u.cfm * mean;
        }
        let pgs = solve_pgs(
            &self.delassus,
            m,
            &self.rhs,
            &self.mu,
            &mut self.impulse,
            &u.pgs,
        );
        info.iterations = pgs.iterations;
        info.converged = pgs.converged;
        if let Some(i) = self.impulse[..m].iter().position(|x| !x.is_finite()) {
            return Err(SimError::NonFinite(format!("contact impulse {i}")));
        }
        Ok(m)
    }

    /// Stores the impulses for the next warm start, the contact forces and the slip speeds.
    pub(super) fn record_unilateral(&mut self, m: usize, dt: f64, info: &mut StepInfo) {
        let nv = self.model.nv();
        self.forces_world
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
        self.warm_surface.iter_mut().for_each(|s| *s = None);
        for (ci, c) in self.contacts.iter().enumerate().take(m / 3) {
            let p = Vector3::new(
                self.impulse[3 * ci],
                self.impulse[3 * ci + 1],
                self.impulse[3 * ci + 2],
            );
            self.warm[c.point] = p;
            self.warm_surface[c.point] = Some(c.surface);
            self.forces_world[c.point] = c.frame * p / dt;
            if p[0] > 0.0 {
                info.loaded_contacts += 1;
                let mut ut = [0.0; 2];
                for (r, slot) in ut.iter_mut().enumerate() {
                    let row = 3 * ci + 1 + r;
                    let mut s = 0.0;
                    for j in 0..nv {
                        s += self.jc[(row, j)] * self.v[j];
                    }
                    *slot = s - c.frame.column(1 + r).dot(&c.surface_velocity);
                }
                info.max_slip_speed = info
                    .max_slip_speed
                    .max((ut[0] * ut[0] + ut[1] * ut[1]).sqrt());
            }
        }
    }
}
