//! Forward kinematics (2.50–2.51): poses, velocities and accelerations of every body.

use crate::configuration::{check_len, check_q};
use crate::data::Data;
use crate::error::ModelError;
use crate::joint::{Axis, JointType};
use crate::joint_transform::{compose, inv_act_motion, RotKind};
use crate::model::{Body, Model};
use crate::spatial::{Motion, SE3};

/// Pose of body `i` in its parent frame, `placement · e^{S q}` (2.51), with the structure of its
/// rotation (about a coordinate axis for an axis-aligned revolute joint whose placement does not
/// rotate; a prismatic joint keeps its placement's rotation).
#[inline(always)]
pub(crate) fn joint_placement(model: &Model, i: usize, body: &Body, q: &[f64]) -> (SE3, RotKind) {
    let p = &body.placement;
    match body.joint {
        JointType::Revolute(axis) => {
            let angle = q[body.idx_q];
            if model.placement_rot_identity[i] {
                let coordinate = match axis {
                    Axis::X => Some(0),
                    Axis::Y => Some(1),
                    Axis::Z => Some(2),
                    Axis::Unit(_) => None,
                };
                if let Some(a) = coordinate {
                    let (s, c) = angle.sin_cos();
                    let k = RotKind::axis(a, c, s);
                    return (SE3::new(k.matrix(), p.translation), k);
                }
                (
                    SE3::new(axis.rotation(angle), p.translation),
                    RotKind::General,
                )
            } else {
                (
                    SE3::new(p.rotation * axis.rotation(angle), p.translation),
                    RotKind::General,
                )
            }
        }
        JointType::Prismatic(axis) => {
            // placement · Translation(q a): the rotation is the placement's.
            let d = axis.vector() * q[body.idx_q];
            if model.placement_rot_identity[i] {
                (SE3::new(p.rotation, p.translation + d), RotKind::General)
            } else {
                (
                    SE3::new(p.rotation, p.translation + p.rotation * d),
                    RotKind::General,
                )
            }
        }
        JointType::Fixed => (*p, RotKind::General),
        JointType::FreeFlyer => {
            let x = body.joint.transform(&q[body.idx_q..body.idx_q + 7]);
            if model.placement_rot_identity[i] && p.translation.norm_squared() == 0.0 {
                (x, RotKind::General)
            } else {
                (*p * x, RotKind::General)
            }
        }
    }
}

/// Forward kinematics of positions (2.50): fills `data.li_m_i` and `data.o_m_i` (the pose of
/// every body in its parent and in the world).
pub fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(), ModelError> {
    let q = q.as_ref();
    data.check(model)?;
    check_q(model, q)?;
    for (i, b) in model.bodies().iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        data.o_m_i[i] = match b.parent {
            Some(p) => compose(&data.o_m_i[p], &li, k),
            None => li,
        };
    }
    Ok(())
}

/// Forward kinematics of positions and velocities. Fills `data.li_m_i`, `data.o_m_i`, the body
/// velocities `data.v` and, in `data.a`, the accelerations the bodies would have with zero joint
/// accelerations and no gravity, `a_i = ⁱX_λ a_λ + v_i × S_i q̇_i` (annex A.3's bias): the
/// velocity-product terms J̇q̇ of every Jacobian.
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(), ModelError> {
    fk_second_order(model, data, q.as_ref(), v.as_ref(), None)
}

/// Forward kinematics of positions, velocities and accelerations for joint accelerations `a`
/// (no gravity term): fills `data.li_m_i`, `data.o_m_i`, `data.v` and `data.a`.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
    a: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(), ModelError> {
    fk_second_order(model, data, q.as_ref(), v.as_ref(), Some(a.as_ref()))
}

fn fk_second_order(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: Option<&[f64]>,
) -> Result<(), ModelError> {
    data.check(model)?;
    check_q(model, q)?;
    check_len("v", v.len(), model.nv())?;
    if let Some(a) = a {
        check_len("a", a.len(), model.nv())?;
    }
    for (i, b) in model.bodies().iter().enumerate() {
        let (li, k) = joint_placement(model, i, b, q);
        let nvj = b.joint.nv();
        let vj = b.joint.joint_velocity(&v[b.idx_v..b.idx_v + nvj]);
        let aj = match a {
            Some(a) => b.joint.joint_velocity(&a[b.idx_v..b.idx_v + nvj]),
            None => Motion::zero(),
        };
        data.li_m_i[i] = li;
        data.li_rot[i] = k;
        match b.parent {
            Some(p) => {
                data.o_m_i[i] = compose(&data.o_m_i[p], &li, k);
                let vi = inv_act_motion(&li, k, &data.v[p]) + vj;
                data.a[i] = inv_act_motion(&li, k, &data.a[p]) + aj + vi.cross(&vj);
                data.v[i] = vi;
            }
            None => {
                data.o_m_i[i] = li;
                data.v[i] = vj;
                data.a[i] = aj;
            }
        }
    }
    Ok(())
}
