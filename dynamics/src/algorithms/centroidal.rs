//! Centroidal momentum: the matrix A_G (Orin et al. 2013, thesis Fig. 4.2), the thesis's O(N)
//! algorithm for A_G together with b_G = Ȧ_G q̇ (Fig. 4.3, annex A.4) with exact motion subspaces,
//! and an independent reference for both from CRBA and RNEA (Wensing & Orin 2016).
//!
//! Convention (DESIGN.md): rows of A_G are [angular; linear] momentum about the centre of mass,
//! in world axes; `h_G = A_G q̇` (4.9) and `ḣ_G = A_G q̈ + b_G` (4.10).
//!
//! # How the O(N) algorithm here differs from the thesis's Fig. 4.3 / annex A.4
//!
//! Write p = λ(j) for the parent of j and `ᵖX_j*` for the force transform from j to p. The
//! derivation of Fig. 4.3 drops two terms, which makes it exact only for a fixed root whose
//! children are leaves; this implementation keeps them:
//!
//! 1. (4.14) differentiates `ᵖX_j* I_j^c ʲX_p` but leaves out `ᵖX_j* İ_j^c ʲX_p`, the child's
//!    own composite-inertia rate. Here the backward pass is
//!    `İ_p^c += ᵖX_j* [İ_j^c + (S_j q̇_j)×* I_j^c − I_j^c (S_j q̇_j)×] ʲX_p`,
//!    so `İ_j^c` is the rate of the whole subtree's inertia seen from body j.
//! 2. (4.13) takes the rate of `ᴳX_j*` as `ᴳX_j* (S_j q̇_j)×*`, but frame j moves with its full
//!    velocity `v_j`, not only with its own joint's. Here
//!    `Ȧ_G,j q̇_j = ᴳX_j* (İ_j^c S_j q̇_j + v_j ×* I_j^c S_j q̇_j)`, summed over the joints. (The
//!    motion of the COM frame G itself adds `−ċ × m ċ = 0` to the sum and is dropped.)
//!
//! On random states of the humanoids the literal Fig. 4.3 recursion misses b_G by 50–140 %
//! (test `the_literal_thesis_recursion_is_not_exact`); the corrected one matches the reference
//! and a finite difference of `A_G(q(t)) q̇`.
//!
//! The 2-DoF "x then z" joints are two revolute joints through a massless body (exact motion
//! subspaces) rather than annex A.4's constant 6×2 subspace.

use super::crba::{composite_inertias, crba};
use super::kinematics::joint_placement;
use super::rnea::rnea_impl;
use crate::configuration::{check_len, check_q};
use crate::data::Data;
use crate::error::ModelError;
use crate::joint::JointType;
use crate::joint_transform::{
    act_force, act_inertia, compose, inv_act_motion, joint_momentum, joint_variation,
};
use crate::model::Model;
use crate::spatial::{Force, Inertia, SE3};
use nalgebra::{DMatrix, Vector3, Vector6};

/// World poses from `data.li_m_i` (already filled).
fn world_poses(model: &Model, data: &mut Data) {
    for (i, b) in model.bodies().iter().enumerate() {
        data.o_m_i[i] = match b.parent {
            Some(p) => compose(&data.o_m_i[p], &data.li_m_i[i], data.li_rot[i]),
            None => data.li_m_i[i],
        };
    }
}

/// The COM in world coordinates from the root's composite inertia.
fn com_from_root_composite(model: &Model, data: &Data) -> Result<Vector3<f64>, ModelError> {
    let ic0 = &data.ic[0];
    if model.mass().is_nan() || model.mass() <= 0.0 {
        return Err(ModelError::InvalidModel("the model has no mass".into()));
    }
    Ok(data.o_m_i[0].act_point(&(ic0.h / ic0.mass)))
}

/// Writes the A_G columns of joint `i`: `ᴳX_i* I_i^c S_i` (Fig. 4.2), G at `com`, world axes;
/// returns their combination `Σ_k A_G,ik v_ik` with the joint's velocity coordinates `qd` (the
/// joint's share of h_G, 4.11b).
#[inline]
fn write_columns(
    model: &Model,
    data: &mut Data,
    i: usize,
    com: &Vector3<f64>,
    qd: &[f64],
) -> Force {
    let b = &model.bodies()[i];
    let x = &data.o_m_i[i];
    let xg = SE3::new(x.rotation, x.translation - com);
    let mut h = Force::zero();
    for k in 0..b.joint.nv() {
        let local = match b.joint {
            JointType::Revolute(_) => joint_momentum(&b.joint, &data.ic[i], &[1.0]),
            _ => data.ic[i].mul_motion(&b.joint.subspace_column(k)),
        };
        let f = xg.act_force(&local);
        data.ag.column_mut(b.idx_v + k).copy_from(&f.to_vector());
        if let Some(vk) = qd.get(k) {
            h += f * *vk;
        }
    }
    h
}

/// The centroidal momentum matrix A_G(q) by Orin et al. (2013), thesis Fig. 4.2: composite
/// inertias (4.11a) then `A_G,j = ᴳX_j* I_j^c S_j`. O(N).
///
/// Fills `data.li_m_i`, `data.o_m_i`, `data.ic`, `data.com` and `data.ag` (6 × nv).
pub fn centroidal_momentum_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a DMatrix<f64>, ModelError> {
    let q = q.as_ref();
    data.check(model)?;
    check_q(model, q)?;
    composite_inertias(model, data, q);
    world_poses(model, data);
    let com = com_from_root_composite(model, data)?;
    data.com = com;
    for i in 0..model.nbodies() {
        write_columns(model, data, i, &com, &[]);
    }
    Ok(&data.ag)
}

/// The centroidal momentum `h_G = A_G(q) q̇` (4.9), by [`centroidal_momentum_matrix`].
/// Fills what that function fills, and `data.hg`.
pub fn centroidal_momentum<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<&'a Vector6<f64>, ModelError> {
    let v = v.as_ref();
    check_len("v", v.len(), model.nv())?;
    centroidal_momentum_matrix(model, data, q)?;
    let mut hg = Vector6::zeros();
    for (k, vk) in v.iter().enumerate() {
        hg += data.ag.fixed_view::<6, 1>(0, k) * *vk;
    }
    data.hg = hg;
    Ok(&data.hg)
}

/// The thesis's O(N) algorithm (Fig. 4.3, annex A.4), with the corrections listed in the module
/// documentation: A_G(q), h_G = A_G q̇ and b_G = Ȧ_G q̇ jointly, in three passes over the tree.
///
/// 1. Forward: placements, world poses, body velocities v_j.
/// 2. Backward: composite inertias `I_j^c` (4.11a) and their rates `İ_j^c` (4.15b, with the
///    child's rate); at the same time the terms `İ_j^c S_j q̇_j + v_j ×* I_j^c S_j q̇_j` of
///    (4.13), summed up the tree in body coordinates (`data.bg_sub`), so that the root holds
///    `Σ_j ʳᵒᵒᵗX_j* (…)` and a single transform gives `b_G = Σ_j Ȧ_G,j q̇_j` (4.12).
/// 3. Columns `A_G,j = ᴳX_j* I_j^c S_j` (Fig. 4.2) and `h_G = Σ_j A_G,j q̇_j` (4.11b).
///
/// Fills `data.li_m_i`, `data.o_m_i`, `data.v`, `data.ic`, `data.ic_dot`, `data.bg_sub`,
/// `data.com`, `data.ag` (6 × nv), `data.hg` and `data.bg`.
pub fn centroidal_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(&'a DMatrix<f64>, &'a Vector6<f64>), ModelError> {
    let (q, v) = (q.as_ref(), v.as_ref());
    data.check(model)?;
    check_q(model, q)?;
    check_len("v", v.len(), model.nv())?;
    let bodies = model.bodies();

    // 1. Forward pass: placements, world poses, body velocities.
    for (i, b) in bodies.iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        let vj = b.joint.joint_velocity(&v[b.idx_v..b.idx_v + b.joint.nv()]);
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        match b.parent {
            Some(p) => {
                data.o_m_i[i] = compose(&data.o_m_i[p], &li, k);
                data.v[i] = inv_act_motion(&li, k, &data.v[p]) + vj;
            }
            None => {
                data.o_m_i[i] = li;
                data.v[i] = vj;
            }
        }
        data.ic[i] = b.inertia;
        data.ic_dot[i] = Inertia::zero();
        data.bg_sub[i] = Force::zero();
    }

    // 2. Backward pass: composite inertias (4.11a), their rates (4.15b with the child's rate),
    //    and the subtree sums of the b_G terms of (4.13).
    for (i, b) in bodies.iter().enumerate().rev() {
        let qd = &v[b.idx_v..b.idx_v + b.joint.nv()];
        if !qd.is_empty() {
            let (ic, icd) = (&data.ic[i], &data.ic_dot[i]);
            let mut term = data.v[i].cross_force(&joint_momentum(&b.joint, ic, qd));
            // A leaf's composite inertia does not change in its own frame.
            if !model.children(i).is_empty() {
                term += joint_momentum(&b.joint, icd, qd);
            }
            data.bg_sub[i] += term;
        }
        if let Some(p) = b.parent {
            let (x, k) = (data.li_m_i[i], data.li_rot[i]);
            let mut rate = data.ic_dot[i];
            rate += joint_variation(&b.joint, &data.ic[i], qd);
            let moved = act_inertia(&x, k, &data.ic[i]);
            let moved_rate = act_inertia(&x, k, &rate);
            let moved_bg = act_force(&x, k, &data.bg_sub[i]);
            data.ic[p] += moved;
            data.ic_dot[p] += moved_rate;
            data.bg_sub[p] += moved_bg;
        }
    }

    let com = com_from_root_composite(model, data)?;
    data.com = com;
    // The motion of G itself adds −ċ × m ċ = 0 and is left out (module documentation).
    data.bg = data.o_m_i[0]
        .act_force(&data.bg_sub[0])
        .shifted_to(&com)
        .to_vector();

    // 3. Columns of A_G (Fig. 4.2) and h_G = Σ A_G,j q̇_j (4.11b).
    let mut hg = Force::zero();
    for (i, b) in bodies.iter().enumerate() {
        if b.joint.nv() > 0 {
            hg += write_columns(model, data, i, &com, &v[b.idx_v..b.idx_v + b.joint.nv()]);
        }
    }
    data.hg = hg.to_vector();
    Ok((&data.ag, &data.bg))
}

/// The reference computation of A_G and b_G (Wensing & Orin 2016), independent of the
/// centroidal recursions: with a free-flyer root, the first six rows of the mass matrix are the
/// base-frame momentum per unit velocity, so `A_G = ᴳX_1* U_1 M(q)` (M by [`crba`]), and the
/// root force of RNEA with q̈ = 0 and no gravity is the rate of change of the total momentum, so
/// `b_G = ᴳX_1* f_1(q, q̇, 0)`. Because it forms the whole of M it costs O(N·d) (O(N²) for a
/// chain), against O(N) for [`centroidal_dynamics`].
///
/// Fills `data.m`, `data.ic`, `data.li_m_i`, `data.v`, `data.a_gf`, `data.f`, `data.tau` (the
/// velocity-product torques without gravity), `data.com`, `data.ag_ref` and `data.bg_ref`.
/// Errors with `NotFloatingBase` unless the root is a free flyer.
pub fn centroidal_bias_reference<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(&'a DMatrix<f64>, &'a Vector6<f64>), ModelError> {
    let (q, v) = (q.as_ref(), v.as_ref());
    if !model.is_floating_base() {
        return Err(ModelError::NotFloatingBase);
    }
    crba(model, data, q)?;
    let root = data.li_m_i[0];
    let ic0 = data.ic[0];
    if ic0.mass.is_nan() || ic0.mass <= 0.0 {
        return Err(ModelError::InvalidModel("the model has no mass".into()));
    }
    let com_local = ic0.h / ic0.mass;
    let com = root.act_point(&com_local);
    data.com = com;
    // ᴳX_1*: base frame to the COM frame with world axes.
    let xg = SE3::new(root.rotation, root.translation - com);
    for col in 0..model.nv() {
        let f = Force::new(
            Vector3::new(data.m[(0, col)], data.m[(1, col)], data.m[(2, col)]),
            Vector3::new(data.m[(3, col)], data.m[(4, col)], data.m[(5, col)]),
        );
        let g = xg.act_force(&f);
        for r in 0..3 {
            data.ag_ref[(r, col)] = g.angular[r];
            data.ag_ref[(r + 3, col)] = g.linear[r];
        }
    }
    rnea_impl(model, data, q, v, None, None, Vector3::zeros())?;
    data.bg_ref = xg.act_force(&data.f[0]).to_vector();
    Ok((&data.ag_ref, &data.bg_ref))
}
