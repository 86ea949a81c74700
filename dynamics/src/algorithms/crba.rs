//! The composite-rigid-body algorithm for the joint-space mass matrix M(q) (annex A.1).

use super::kinematics::joint_placement;
use crate::configuration::check_q;
use crate::data::Data;
use crate::error::ModelError;
use crate::joint_transform::{act_force, act_inertia};
use crate::model::Model;
use nalgebra::DMatrix;

/// The composite inertias `I_i^c` of every subtree in body coordinates, the recursion (4.11a):
/// `I_λ(i)^c += ᵏX_i* I_i^c ⁱX_λ(i)`. Fills `data.li_m_i` and `data.ic`.
pub(crate) fn composite_inertias(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, b) in model.bodies().iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        data.ic[i] = b.inertia;
    }
    for (i, b) in model.bodies().iter().enumerate().rev() {
        if let Some(p) = b.parent {
            let moved = act_inertia(&data.li_m_i[i], data.li_rot[i], &data.ic[i]);
            data.ic[p] += moved;
        }
    }
}

/// The joint-space mass matrix M(q) by the composite-rigid-body algorithm (annex A.1,
/// Featherstone 2008 §6.2): for every body i and column k of its motion subspace, the force
/// `F = I_i^c S_ik` is carried towards the root, giving `M_jk = S_jᵀ F` for every ancestor j.
/// Cost O(N·d), d the depth of the tree (O(N²) for a chain).
///
/// Fills `data.li_m_i`, `data.ic` and `data.m` (nv × nv, symmetric, both triangles written).
pub fn crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a DMatrix<f64>, ModelError> {
    let q = q.as_ref();
    data.check(model)?;
    check_q(model, q)?;
    composite_inertias(model, data, q);
    let bodies = model.bodies();
    for (i, b) in bodies.iter().enumerate() {
        for k in 0..b.joint.nv() {
            let col = b.idx_v + k;
            let mut f = data.ic[i].mul_motion(&b.joint.subspace_column(k));
            for kk in 0..b.joint.nv() {
                data.m[(b.idx_v + kk, col)] = b.joint.project_force(kk, &f);
            }
            let mut j = i;
            while let Some(p) = bodies[j].parent {
                f = act_force(&data.li_m_i[j], data.li_rot[j], &f);
                j = p;
                let bj = &bodies[j];
                for kk in 0..bj.joint.nv() {
                    let value = bj.joint.project_force(kk, &f);
                    data.m[(bj.idx_v + kk, col)] = value;
                    data.m[(col, bj.idx_v + kk)] = value;
                }
            }
        }
    }
    Ok(&data.m)
}
