//! The articulated-body algorithm for forward dynamics (annex A.12).

use super::kinematics::joint_placement;
use crate::configuration::{check_len, check_q};
use crate::data::Data;
use crate::error::ModelError;
use crate::joint::JointType;
use crate::joint_transform::{act_articulated, act_force, inv_act_motion};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3, Vector6};

/// Forward dynamics `q̈ = M⁻¹ (τ − h(q, q̇) + Σ Jᵢᵀ fᵢ)` by the articulated-body algorithm
/// (annex A.12, Featherstone 2008 §7.3) with the model's gravity, in O(N).
///
/// `tau` has length nv; for a floating base its first six entries are a wrench `[n; f]` applied
/// through the free-flyer joint in base coordinates (zero for an unactuated base). `fext` is as in
/// [`crate::rnea`]: one spatial force per body in the body's frame. Unlike annex A.12 no damping
/// (`1e-9 q̇`) is added.
///
/// Fills `data.li_m_i`, `data.v`, `data.c`, `data.ia`, `data.pa`, `data.u_vec`, `data.d_inv`,
/// `data.u_scalar`, `data.a_gf` (accelerations plus the upward gravity acceleration) and
/// `data.ddq`. Errors with `Singular` if an articulated inertia is not positive definite (a
/// massless leaf on a revolute or prismatic joint, for instance).
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
    tau: &(impl AsRef<[f64]> + ?Sized),
    fext: Option<&[Force]>,
) -> Result<&'a DVector<f64>, ModelError> {
    let (q, v, tau) = (q.as_ref(), v.as_ref(), tau.as_ref());
    data.check(model)?;
    check_q(model, q)?;
    check_len("v", v.len(), model.nv())?;
    check_len("tau", tau.len(), model.nv())?;
    if let Some(fe) = fext {
        check_len("fext", fe.len(), model.nbodies())?;
    }
    let bodies = model.bodies();

    // Pass 1: velocities, velocity-product accelerations, rigid-body inertias and bias forces.
    for (i, b) in bodies.iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        let vj = b.joint.joint_velocity(&v[b.idx_v..b.idx_v + b.joint.nv()]);
        let (vi, ci) = match b.parent {
            Some(p) => {
                let vi = inv_act_motion(&li, k, &data.v[p]) + vj;
                (vi, vi.cross(&vj))
            }
            None => (vj, Motion::zero()),
        };
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        data.v[i] = vi;
        data.c[i] = ci;
        data.ia[i] = b.inertia.to_matrix();
        let mut p = vi.cross_force(&b.inertia.mul_motion(&vi));
        if let Some(fe) = fext {
            p -= fe[i];
        }
        data.pa[i] = p;
    }

    // Pass 2: articulated inertias and bias forces, leaves to root.
    for (i, b) in bodies.iter().enumerate().rev() {
        let (ia_a, pa_a) = match b.joint {
            JointType::Revolute(axis) => {
                let s = axis.vector();
                let ia = &data.ia[i];
                let u = ia.fixed_view::<6, 3>(0, 0) * s;
                let d = s.dot(&u.fixed_rows::<3>(0));
                if !(d > 0.0 && d.is_finite()) {
                    return Err(ModelError::Singular("articulated-body inertia (ABA)"));
                }
                let d_inv = 1.0 / d;
                let us = tau[b.idx_v] - s.dot(&data.pa[i].angular);
                data.u_vec[i] = u;
                data.d_inv[i] = d_inv;
                data.u_scalar[i] = us;
                if b.parent.is_none() {
                    continue;
                }
                let ia_a = ia - u * u.transpose() * d_inv;
                let pa_v = data.pa[i].to_vector() + ia_a * data.c[i].to_vector() + u * (us * d_inv);
                (ia_a, Force::from_vector(&pa_v))
            }
            JointType::Prismatic(axis) => {
                // S = [0; s]: U = IA S is the right half of IA times s.
                let s = axis.vector();
                let ia = &data.ia[i];
                let u = ia.fixed_view::<6, 3>(0, 3) * s;
                let d = s.dot(&u.fixed_rows::<3>(3));
                if !(d > 0.0 && d.is_finite()) {
                    return Err(ModelError::Singular("articulated-body inertia (ABA)"));
                }
                let d_inv = 1.0 / d;
                let us = tau[b.idx_v] - s.dot(&data.pa[i].linear);
                data.u_vec[i] = u;
                data.d_inv[i] = d_inv;
                data.u_scalar[i] = us;
                if b.parent.is_none() {
                    continue;
                }
                let ia_a = ia - u * u.transpose() * d_inv;
                let pa_v = data.pa[i].to_vector() + ia_a * data.c[i].to_vector() + u * (us * d_inv);
                (ia_a, Force::from_vector(&pa_v))
            }
            JointType::Fixed => {
                if b.parent.is_none() {
                    continue;
                }
                let pa_v = data.pa[i].to_vector() + data.ia[i] * data.c[i].to_vector();
                (data.ia[i], Force::from_vector(&pa_v))
            }
            JointType::FreeFlyer => continue,
        };
        if let Some(p) = b.parent {
            let x = &data.li_m_i[i];
            let moved = act_articulated(x, data.li_rot[i], &ia_a);
            data.ia[p] += moved;
            let fp = act_force(x, data.li_rot[i], &pa_a);
            data.pa[p] += fp;
        }
    }

    // Pass 3: accelerations, root to leaves.
    let a_world = Motion::new(Vector3::zeros(), -model.gravity());
    for (i, b) in bodies.iter().enumerate() {
        let (li, k) = (&data.li_m_i[i], data.li_rot[i]);
        let a_par = match b.parent {
            Some(p) => inv_act_motion(li, k, &data.a_gf[p]),
            None => inv_act_motion(li, k, &a_world),
        } + data.c[i];
        let ai = match b.joint {
            JointType::FreeFlyer => {
                let t = Vector6::from_column_slice(&tau[b.idx_v..b.idx_v + 6]);
                let rhs = t - data.pa[i].to_vector();
                let chol = data.ia[i].cholesky().ok_or(ModelError::Singular(
                    "articulated inertia of the base (ABA)",
                ))?;
                let a_full = Motion::from_vector(&chol.solve(&rhs));
                let qdd = a_full - a_par;
                data.ddq.rows_mut(b.idx_v, 6).copy_from(&qdd.to_vector());
                a_full
            }
            JointType::Revolute(axis) => {
                let av = a_par.to_vector();
                let qdd = (data.u_scalar[i] - data.u_vec[i].dot(&av)) * data.d_inv[i];
                data.ddq[b.idx_v] = qdd;
                a_par + Motion::new(axis.vector() * qdd, Vector3::zeros())
            }
            JointType::Prismatic(axis) => {
                let av = a_par.to_vector();
                let qdd = (data.u_scalar[i] - data.u_vec[i].dot(&av)) * data.d_inv[i];
                data.ddq[b.idx_v] = qdd;
                a_par + Motion::new(Vector3::zeros(), axis.vector() * qdd)
            }
            JointType::Fixed => a_par,
        };
        data.a_gf[i] = ai;
    }
    Ok(&data.ddq)
}
