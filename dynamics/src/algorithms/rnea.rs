//! The recursive Newton–Euler algorithm for inverse dynamics (annex A.5).

use super::kinematics::joint_placement;
use crate::configuration::{check_len, check_q};
use crate::data::Data;
use crate::error::ModelError;
use crate::joint_transform::{act_force, cross_joint, inv_act_motion};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3};

/// Inverse dynamics `τ = M(q) q̈ + h(q, q̇) − Σ Jᵢᵀ fᵢ` by the recursive Newton–Euler algorithm
/// (annex A.5, Featherstone 2008 §5.3) with the model's gravity.
///
/// `fext`, when given, holds one external spatial force per body (length `nbodies`), applied to
/// that body and expressed in its own frame (moment about the body origin). For a floating base
/// the first six entries of τ are the wrench `[n; f]` the free-flyer joint would have to
/// transmit, in base coordinates (zero for a motion the unactuated robot can perform).
///
/// Fills `data.li_m_i`, `data.v`, `data.a_gf` (accelerations plus the upward gravity
/// acceleration), `data.f` (joint forces; `data.f[0]` is the rate of change of the total momentum
/// minus gravity and external forces, root coordinates) and `data.tau`.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
    a: &(impl AsRef<[f64]> + ?Sized),
    fext: Option<&[Force]>,
) -> Result<&'a DVector<f64>, ModelError> {
    rnea_impl(
        model,
        data,
        q.as_ref(),
        v.as_ref(),
        Some(a.as_ref()),
        fext,
        model.gravity(),
    )
}

/// [`rnea`] with an explicit gravity vector instead of the model's (for example zero).
pub fn rnea_with_gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
    a: &(impl AsRef<[f64]> + ?Sized),
    fext: Option<&[Force]>,
    gravity: Vector3<f64>,
) -> Result<&'a DVector<f64>, ModelError> {
    rnea_impl(
        model,
        data,
        q.as_ref(),
        v.as_ref(),
        Some(a.as_ref()),
        fext,
        gravity,
    )
}

/// The nonlinear effects `h(q, q̇)` (Coriolis, centrifugal and gravity terms): [`rnea`] with
/// zero joint accelerations and no external force. Fills the same fields as [`rnea`].
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a DVector<f64>, ModelError> {
    rnea_impl(
        model,
        data,
        q.as_ref(),
        v.as_ref(),
        None,
        None,
        model.gravity(),
    )
}

pub(crate) fn rnea_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: Option<&[f64]>,
    fext: Option<&[Force]>,
    gravity: Vector3<f64>,
) -> Result<&'a DVector<f64>, ModelError> {
    data.check(model)?;
    check_q(model, q)?;
    check_len("v", v.len(), model.nv())?;
    if let Some(a) = a {
        check_len("a", a.len(), model.nv())?;
    }
    if let Some(fe) = fext {
        check_len("fext", fe.len(), model.nbodies())?;
    }
    let a_world = Motion::new(Vector3::zeros(), -gravity);
    let bodies = model.bodies();
    for (i, b) in bodies.iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        let nvj = b.joint.nv();
        let qd = &v[b.idx_v..b.idx_v + nvj];
        let vj = b.joint.joint_velocity(qd);
        let aj = match a {
            Some(a) => b.joint.joint_velocity(&a[b.idx_v..b.idx_v + nvj]),
            None => Motion::zero(),
        };
        let (vi, ai) = match b.parent {
            Some(p) => {
                let vi = inv_act_motion(&li, k, &data.v[p]) + vj;
                let ai =
                    inv_act_motion(&li, k, &data.a_gf[p]) + aj + cross_joint(&b.joint, &vi, qd);
                (vi, ai)
            }
            // The root's own velocity is vj, so v × vj vanishes.
            None => (vj, inv_act_motion(&li, k, &a_world) + aj),
        };
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        data.v[i] = vi;
        data.a_gf[i] = ai;
        let mut f = if model.massless[i] {
            Force::zero()
        } else {
            let inertia = &b.inertia;
            inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi))
        };
        if let Some(fe) = fext {
            f -= fe[i];
        }
        data.f[i] = f;
    }
    for (i, b) in bodies.iter().enumerate().rev() {
        let f = data.f[i];
        for k in 0..b.joint.nv() {
            data.tau[b.idx_v + k] = b.joint.project_force(k, &f);
        }
        if let Some(p) = b.parent {
            let fp = act_force(&data.li_m_i[i], data.li_rot[i], &f);
            data.f[p] += fp;
        }
    }
    Ok(&data.tau)
}
