//! Configurations and velocities: layout, validation and integration on the manifold.
//!
//! `q` stacks each joint's coordinates in body order: a free flyer takes
//! `[x, y, z, qw, qx, qy, qz]` (base position in the world, unit quaternion of its orientation), a
//! revolute joint its angle, a prismatic joint its displacement; nq = nv + 1 for a floating-base
//! tree of one-degree-of-freedom joints. `v` stacks
//! the velocities: the free flyer's spatial velocity `[ω; v]` in base coordinates, then the joint
//! rates (DESIGN.md).

use crate::error::ModelError;
use crate::joint::JointType;
pub(crate) use crate::model::check_len;
pub use crate::model::{neutral, validate_configuration, QUATERNION_TOLERANCE};
use crate::model::{quaternion_norm, Model};
use crate::spatial::{quat_exp, quat_mul, quat_to_matrix, Motion, SE3};
use nalgebra::{DVector, Vector3};

/// The model's initial configuration: for the thesis humanoids the initial posture of annex C.2
/// (hips (−0.6435, 0), knees 1.287, ankles (−0.6435, 0), torso (0, 0), shoulders (0, 0), elbows
/// −π/2, base at the origin so the feet stand at y = −0.8); for URDF models zero angles with the
/// base turned so the URDF's z-up, x-forward convention maps to the world's y up, z forward.
pub fn initial_posture(model: &Model) -> DVector<f64> {
    model.initial_configuration().clone()
}

/// Validates `q` like [`validate_configuration`] and then rescales every quaternion to unit
/// norm exactly.
pub fn normalize_configuration(model: &Model, q: &mut DVector<f64>) -> Result<(), ModelError> {
    validate_configuration(model, q)?;
    for b in model.bodies() {
        if let JointType::FreeFlyer = b.joint {
            let s = &mut q.as_mut_slice()[b.idx_q + 3..b.idx_q + 7];
            let n = quaternion_norm(s);
            s.iter_mut().for_each(|x| *x /= n);
        }
    }
    Ok(())
}

/// Errors unless `v` has length nv and is finite.
pub fn validate_velocity(model: &Model, v: &DVector<f64>) -> Result<(), ModelError> {
    check_len("v", v.len(), model.nv())?;
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(ModelError::InvalidState(format!("v[{i}] is not finite")));
    }
    Ok(())
}

/// `q_out = q ⊕ v·dt`: integrates the constant velocity `v` over `dt` on the configuration
/// manifold. The free flyer moves along the SE(3) exponential of its body twist,
/// `T ← T · exp(v dt)` (2.51), its quaternion renormalised; revolute angles and prismatic
/// displacements add `v dt`.
pub fn integrate(
    model: &Model,
    q: &(impl AsRef<[f64]> + ?Sized),
    v: &(impl AsRef<[f64]> + ?Sized),
    dt: f64,
    q_out: &mut DVector<f64>,
) -> Result<(), ModelError> {
    let (q, v) = (q.as_ref(), v.as_ref());
    check_len("q", q.len(), model.nq())?;
    check_len("v", v.len(), model.nv())?;
    check_len("q_out", q_out.len(), model.nq())?;
    q_out.as_mut_slice().copy_from_slice(q);
    integrate_in_place(model, q_out, v, dt)
}

/// `q ← q ⊕ v·dt` in place (see [`integrate`]).
pub fn integrate_in_place(
    model: &Model,
    q: &mut DVector<f64>,
    v: &(impl AsRef<[f64]> + ?Sized),
    dt: f64,
) -> Result<(), ModelError> {
    let v = v.as_ref();
    check_len("q", q.len(), model.nq())?;
    check_len("v", v.len(), model.nv())?;
    let qs = q.as_mut_slice();
    for b in model.bodies() {
        let (iq, iv) = (b.idx_q, b.idx_v);
        match b.joint {
            JointType::FreeFlyer => {
                let quat = [qs[iq + 3], qs[iq + 4], qs[iq + 5], qs[iq + 6]];
                let xi = Motion::new(
                    Vector3::new(v[iv], v[iv + 1], v[iv + 2]) * dt,
                    Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * dt,
                );
                let step = SE3::exp(&xi);
                let r = quat_to_matrix(&quat);
                let dp = r * step.translation;
                let mut qn = quat_mul(&quat, &quat_exp(&xi.angular));
                let n = quaternion_norm(&qn);
                qn.iter_mut().for_each(|x| *x /= n);
                for k in 0..3 {
                    qs[iq + k] += dp[k];
                }
                qs[iq + 3..iq + 7].copy_from_slice(&qn);
            }
            JointType::Revolute(_) | JointType::Prismatic(_) => qs[iq] += v[iv] * dt,
            JointType::Fixed => {}
        }
    }
    Ok(())
}

/// `v_out = q1 ⊖ q0`, the velocity that [`integrate`] turns into `q1` from `q0` in unit time:
/// the SE(3) logarithm of `T0⁻¹ T1` for the free flyer, angle (or displacement) differences
/// otherwise.
pub fn difference(
    model: &Model,
    q0: &(impl AsRef<[f64]> + ?Sized),
    q1: &(impl AsRef<[f64]> + ?Sized),
    v_out: &mut DVector<f64>,
) -> Result<(), ModelError> {
    let (q0, q1) = (q0.as_ref(), q1.as_ref());
    check_len("q0", q0.len(), model.nq())?;
    check_len("q1", q1.len(), model.nq())?;
    check_len("v_out", v_out.len(), model.nv())?;
    for b in model.bodies() {
        let (iq, iv) = (b.idx_q, b.idx_v);
        match b.joint {
            JointType::FreeFlyer => {
                let t0 = b.joint.transform(&q0[iq..iq + 7]);
                let t1 = b.joint.transform(&q1[iq..iq + 7]);
                let xi = (t0.inverse() * t1).log();
                let (w, lin) = (xi.angular, xi.linear);
                for k in 0..3 {
                    v_out[iv + k] = w[k];
                    v_out[iv + 3 + k] = lin[k];
                }
            }
            JointType::Revolute(_) | JointType::Prismatic(_) => v_out[iv] = q1[iq] - q0[iq],
            JointType::Fixed => {}
        }
    }
    Ok(())
}

/// A configuration with every coordinate drawn from `uniform` (which must return numbers in
/// [−1, 1]): base position in the unit cube, a unit quaternion of a random rotation, joint angles
/// in [−π/2, π/2], prismatic displacements in [−0.5, 0.5] m (one draw per coordinate, limits
/// ignored). Tests, benchmarks and the scaling study use it with a seeded generator.
pub fn random_configuration(model: &Model, uniform: &mut impl FnMut() -> f64) -> DVector<f64> {
    let mut q = neutral(model);
    for b in model.bodies() {
        let iq = b.idx_q;
        match b.joint {
            JointType::FreeFlyer => {
                for k in 0..3 {
                    q[iq + k] = uniform();
                }
                let w = Vector3::new(uniform(), uniform(), uniform()) * std::f64::consts::PI;
                let quat = quat_exp(&w);
                for k in 0..4 {
                    q[iq + 3 + k] = quat[k];
                }
            }
            JointType::Revolute(_) => q[iq] = uniform() * std::f64::consts::FRAC_PI_2,
            JointType::Prismatic(_) => q[iq] = uniform() * 0.5,
            JointType::Fixed => {}
        }
    }
    q
}

/// A velocity with every coordinate `scale · uniform()`.
pub fn random_velocity(
    model: &Model,
    scale: f64,
    uniform: &mut impl FnMut() -> f64,
) -> DVector<f64> {
    DVector::from_fn(model.nv(), |_, _| scale * uniform())
}

/// Checks the configuration arguments every algorithm takes: length nq and a usable (non-zero,
/// finite) quaternion for each free flyer.
pub(crate) fn check_q(model: &Model, q: &[f64]) -> Result<(), ModelError> {
    check_len("q", q.len(), model.nq())?;
    // A free flyer can only be the root (ModelBuilder::add_body), so its quaternion is q[3..7].
    if model.is_floating_base() {
        let n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
        if !(n2 > 1e-12 && n2.is_finite()) {
            return Err(ModelError::InvalidState(format!(
                "the quaternion of joint '{}' is zero or not finite",
                model.bodies()[0].joint_name
            )));
        }
    }
    Ok(())
}
