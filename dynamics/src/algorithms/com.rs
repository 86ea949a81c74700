//! Centre of mass: position, velocity and Jacobian (annex A.7).

use super::kinematics::{forward_kinematics, forward_kinematics_velocity};
use crate::data::Data;
use crate::error::ModelError;
use crate::joint::JointType;
use crate::model::Model;
use nalgebra::{DMatrix, Vector3};

fn check_mass(model: &Model) -> Result<(), ModelError> {
    if model.mass().is_nan() || model.mass() <= 0.0 {
        return Err(ModelError::InvalidModel("the model has no mass".into()));
    }
    Ok(())
}

/// Centre of mass `c = Σ mᵢ cᵢ / m` in world coordinates (annex A.7). Runs
/// [`crate::forward_kinematics`]; fills `data.li_m_i`, `data.o_m_i` and `data.com`.
pub fn com<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a Vector3<f64>, ModelError> {
    check_mass(model)?;
    forward_kinematics(model, data, q)?;
    let mut h = Vector3::zeros();
    for (i, b) in model.bodies().iter().enumerate() {
        let x = &data.o_m_i[i];
        h += x.rotation * b.inertia.h + x.translation * b.inertia.mass;
    }
    data.com = h / model.mass();
    Ok(&data.com)
}

/// Centre of mass and its velocity `ċ = Σ mᵢ ċᵢ / m` in world coordinates (annex A.7). Runs
/// [`crate::forward_kinematics_velocity`]; fills `data.li_m_i`, `data.o_m_i`, `data.v`, `data.a`,
/// `data.com` and `data.vcom`, and returns the velocity.
pub fn com_velocity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a Vector3<f64>, ModelError> {
    check_mass(model)?;
    forward_kinematics_velocity(model, data, q, v)?;
    let mut h = Vector3::zeros();
    let mut p = Vector3::zeros();
    for (i, b) in model.bodies().iter().enumerate() {
        let x = &data.o_m_i[i];
        let vi = &data.v[i];
        h += x.rotation * b.inertia.h + x.translation * b.inertia.mass;
        // Linear momentum m (v + ω × c) = m v + ω × h, body axes.
        p += x.rotation * (vi.linear * b.inertia.mass + vi.angular.cross(&b.inertia.h));
    }
    data.com = h / model.mass();
    data.vcom = p / model.mass();
    Ok(&data.vcom)
}

/// The 3 × nv Jacobian of the centre of mass, `ċ = J_com q̇`, world coordinates. Each joint's
/// column is the velocity its unit rate gives the COM of its subtree, weighted by the subtree's
/// share of the mass: for the world twist `s = ⁰X_j S_j`,
/// `(m_sub s_lin + s_ang × h_sub) / m` with `h_sub` the subtree's first moment about the world
/// origin. Runs [`crate::forward_kinematics`]; fills `data.li_m_i`, `data.o_m_i`,
/// `data.subtree_mass`, `data.subtree_h`, `data.com` and `data.j_com`.
pub fn com_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a DMatrix<f64>, ModelError> {
    check_mass(model)?;
    forward_kinematics(model, data, q)?;
    let bodies = model.bodies();
    for (i, b) in bodies.iter().enumerate() {
        let x = &data.o_m_i[i];
        data.subtree_mass[i] = b.inertia.mass;
        data.subtree_h[i] = x.rotation * b.inertia.h + x.translation * b.inertia.mass;
    }
    for (i, b) in bodies.iter().enumerate().rev() {
        if let Some(p) = b.parent {
            let (m, h) = (data.subtree_mass[i], data.subtree_h[i]);
            data.subtree_mass[p] += m;
            data.subtree_h[p] += h;
        }
    }
    let mass = model.mass();
    data.com = data.subtree_h[0] / mass;
    for (i, b) in bodies.iter().enumerate() {
        let x = &data.o_m_i[i];
        let (ms, hs) = (data.subtree_mass[i], data.subtree_h[i]);
        match b.joint {
            JointType::Fixed => {}
            _ => {
                for k in 0..b.joint.nv() {
                    let s = x.act_motion(&b.joint.subspace_column(k));
                    let col = (s.linear * ms + s.angular.cross(&hs)) / mass;
                    for r in 0..3 {
                        data.j_com[(r, b.idx_v + k)] = col[r];
                    }
                }
            }
        }
    }
    Ok(&data.j_com)
}
