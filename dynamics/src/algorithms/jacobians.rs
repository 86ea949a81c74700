//! Jacobians and velocity-product terms J̇q̇ of body frames (annex A.3) and of points on bodies
//! (annex A.2, A.8–A.10), and the stacked contact-point quantities.
//!
//! All functions here read the kinematics stored in `Data`: call
//! [`crate::forward_kinematics`] first for positions and Jacobians, or
//! [`crate::forward_kinematics_velocity`] for velocities and J̇q̇.

use super::kinematics::forward_kinematics_velocity;
use crate::data::Data;
use crate::error::ModelError;
use crate::joint::JointType;
use crate::model::Model;
use crate::spatial::Motion;
use nalgebra::{Dyn, Matrix, StorageMut, Vector3};

/// The frame in which a body's 6-row velocity, Jacobian and J̇q̇ are expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Body coordinates: the spatial velocity `[ω; v]` of annex A.3 (v = velocity of the body
    /// origin, both in body axes); J̇q̇ is the spatial acceleration in body coordinates.
    Local,
    /// World axes at the body origin: `[ω; ṗ]` with ṗ the world velocity of the body origin;
    /// J̇q̇ is `[ω̇; p̈]` at zero joint acceleration (classical acceleration).
    LocalWorldAligned,
    /// World coordinates (spatial velocity at the world origin); J̇q̇ is the spatial acceleration
    /// in world coordinates.
    World,
}

fn check_body(model: &Model, body: usize) -> Result<(), ModelError> {
    if body >= model.nbodies() {
        return Err(ModelError::BodyIndex {
            index: body,
            count: model.nbodies(),
        });
    }
    Ok(())
}

fn check_out<S: StorageMut<f64, Dyn, Dyn>>(
    out: &Matrix<f64, Dyn, Dyn, S>,
    rows: usize,
    cols: usize,
) -> Result<(), ModelError> {
    if out.nrows() != rows || out.ncols() != cols {
        return Err(ModelError::Dimension {
            what: "jacobian output (rows × cols flattened)",
            expected: rows * cols,
            got: out.nrows() * out.ncols(),
        });
    }
    Ok(())
}

/// Calls `f(column index, world spatial motion ⁰X_j S_jk)` for every degree of freedom k of every
/// joint j on the path from the root to `body`.
#[inline]
fn for_each_support_column(
    model: &Model,
    data: &Data,
    body: usize,
    mut f: impl FnMut(usize, Motion),
) {
    let mut j = Some(body);
    while let Some(jj) = j {
        let b = &model.bodies()[jj];
        let x = &data.o_m_i[jj];
        match b.joint {
            JointType::Revolute(axis) => {
                let w = x.rotation * axis.vector();
                f(b.idx_v, Motion::new(w, x.translation.cross(&w)));
            }
            JointType::Prismatic(axis) => {
                f(
                    b.idx_v,
                    Motion::new(Vector3::zeros(), x.rotation * axis.vector()),
                );
            }
            JointType::FreeFlyer => {
                for k in 0..6 {
                    f(b.idx_v + k, x.act_motion(&b.joint.subspace_column(k)));
                }
            }
            JointType::Fixed => {}
        }
        j = b.parent;
    }
}

/// The 6 × nv Jacobian of body `body` in `frame` (annex A.3, rows [angular; linear]):
/// `J v` is the body's velocity in that frame. Reads `data.o_m_i`; writes `out` (6 × nv).
pub fn frame_jacobian<S: StorageMut<f64, Dyn, Dyn>>(
    model: &Model,
    data: &Data,
    body: usize,
    frame: ReferenceFrame,
    out: &mut Matrix<f64, Dyn, Dyn, S>,
) -> Result<(), ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    check_out(out, 6, model.nv())?;
    out.fill(0.0);
    let xb = data.o_m_i[body];
    for_each_support_column(model, data, body, |k, s| {
        let col = match frame {
            ReferenceFrame::World => s,
            ReferenceFrame::Local => xb.inv_act_motion(&s),
            ReferenceFrame::LocalWorldAligned => {
                Motion::new(s.angular, s.linear + s.angular.cross(&xb.translation))
            }
        };
        for r in 0..3 {
            out[(r, k)] = col.angular[r];
            out[(r + 3, k)] = col.linear[r];
        }
    });
    Ok(())
}

/// The velocity of body `body` in `frame` (see [`ReferenceFrame`]). Reads `data.o_m_i`, `data.v`.
pub fn frame_velocity(
    model: &Model,
    data: &Data,
    body: usize,
    frame: ReferenceFrame,
) -> Result<Motion, ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    let x = &data.o_m_i[body];
    let v = &data.v[body];
    Ok(match frame {
        ReferenceFrame::Local => *v,
        ReferenceFrame::World => x.act_motion(v),
        ReferenceFrame::LocalWorldAligned => {
            Motion::new(x.rotation * v.angular, x.rotation * v.linear)
        }
    })
}

/// J̇q̇ of body `body` in `frame`: the derivative of `J(q) q̇` along the motion with constant
/// velocity coordinates (zero joint accelerations), see [`ReferenceFrame`]. Reads `data.o_m_i`,
/// `data.v` and the drift accelerations `data.a` of [`crate::forward_kinematics_velocity`].
pub fn frame_bias_acceleration(
    model: &Model,
    data: &Data,
    body: usize,
    frame: ReferenceFrame,
) -> Result<Motion, ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    let x = &data.o_m_i[body];
    let v = &data.v[body];
    let a = &data.a[body];
    Ok(match frame {
        ReferenceFrame::Local => *a,
        ReferenceFrame::World => x.act_motion(a),
        ReferenceFrame::LocalWorldAligned => Motion::new(
            x.rotation * a.angular,
            x.rotation * (a.linear + v.angular.cross(&v.linear)),
        ),
    })
}

/// World position of the point `p` (body-frame coordinates) of body `body`. Reads `data.o_m_i`.
pub fn point_position(
    model: &Model,
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
) -> Result<Vector3<f64>, ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    Ok(data.o_m_i[body].act_point(p))
}

/// World velocity of the point `p` of body `body`: `R (v + ω × p)` (annex A.9). Reads
/// `data.o_m_i` and `data.v`.
pub fn point_velocity(
    model: &Model,
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
) -> Result<Vector3<f64>, ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    Ok(data.o_m_i[body].rotation * data.v[body].point_velocity(p))
}

/// The 3 × nv Jacobian of the world position of point `p` (body-frame coordinates) of body
/// `body` (annex A.2): `J v` is the point's world velocity. Reads `data.o_m_i`; writes `out`.
pub fn point_jacobian<S: StorageMut<f64, Dyn, Dyn>>(
    model: &Model,
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
    out: &mut Matrix<f64, Dyn, Dyn, S>,
) -> Result<(), ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    check_out(out, 3, model.nv())?;
    out.fill(0.0);
    let pw = data.o_m_i[body].act_point(p);
    for_each_support_column(model, data, body, |k, s| {
        let col = s.linear + s.angular.cross(&pw);
        for r in 0..3 {
            out[(r, k)] = col[r];
        }
    });
    Ok(())
}

/// J̇q̇ of the point `p` of body `body`, world coordinates: its acceleration with zero joint
/// accelerations and no gravity, `R (a_lin + a_ang × p + ω × (v + ω × p))` (annex A.8). Reads
/// `data.o_m_i`, `data.v` and `data.a` of [`crate::forward_kinematics_velocity`].
pub fn point_bias_acceleration(
    model: &Model,
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
) -> Result<Vector3<f64>, ModelError> {
    data.check(model)?;
    check_body(model, body)?;
    let v = &data.v[body];
    let a = &data.a[body];
    let local = a.linear + a.angular.cross(p) + v.angular.cross(&v.point_velocity(p));
    Ok(data.o_m_i[body].rotation * local)
}

/// Positions, stacked Jacobians and stacked J̇q̇ of all the model's contact points at (q, v),
/// world coordinates, 3 rows per point in `model.contact_points()` order. Runs
/// [`crate::forward_kinematics_velocity`], then fills `data.contact_positions`,
/// `data.contact_jacobian` (3·nc × nv) and `data.contact_bias` (3·nc).
pub fn contact_kinematics(
    model: &Model,
    data: &mut Data,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
) -> Result<(), ModelError> {
    forward_kinematics_velocity(model, data, q, v)?;
    let mut jac = std::mem::replace(&mut data.contact_jacobian, nalgebra::DMatrix::zeros(0, 0));
    let mut result = Ok(());
    for (c, cp) in model.contact_points().iter().enumerate() {
        data.contact_positions[c] = data.o_m_i[cp.body].act_point(&cp.position);
        let mut rows = jac.rows_mut(3 * c, 3);
        if let Err(e) = point_jacobian(model, data, cp.body, &cp.position, &mut rows) {
            result = Err(e);
            break;
        }
        match point_bias_acceleration(model, data, cp.body, &cp.position) {
            Ok(b) => data.contact_bias.rows_mut(3 * c, 3).copy_from(&b),
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    data.contact_jacobian = jac;
    result
}
