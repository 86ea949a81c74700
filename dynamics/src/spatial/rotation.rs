//! Rotations: elementary rotations (annex B.3), axis–angle (Rodrigues), unit quaternions
//! (w, x, y, z), the exponential and logarithm of SO(3) (section 2.3.1) and URDF roll–pitch–yaw.

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `a×` of (2.38): `skew(a) * b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rotation about the x axis by `q` radians, annex B.3 `rotateX`.
#[inline]
pub fn rot_x(q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about the y axis by `q` radians.
#[inline]
pub fn rot_y(q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation about the z axis by `q` radians, annex B.3 `rotateZ`.
#[inline]
pub fn rot_z(q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation by `q` radians about the unit axis `axis` (Rodrigues' formula,
/// `R = I + sin q a× + (1 − cos q) a×²`). The axis must be a unit vector.
#[inline]
pub fn axis_angle(axis: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    let k = skew(axis);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// The exponential of so(3): the rotation `exp(ω×)` by `|ω|` about `ω/|ω|`.
/// Accurate near ω = 0 (Taylor series below 1e-6 rad).
pub fn so3_exp(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = w.norm_squared();
    let k = skew(w);
    let (a, b) = if theta2 < 1e-12 {
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        let theta = theta2.sqrt();
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    Matrix3::identity() + k * a + k * k * b
}

/// The logarithm of SO(3): the rotation vector ω with `so3_exp(ω) = R`, |ω| ≤ π.
pub fn so3_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let q = quat_from_matrix(r);
    quat_log(&q)
}

/// Rotation matrix of the quaternion `q = (w, x, y, z)` (annex B.3 `quaternion2matrix`).
/// The quaternion is normalised on the way (`s = 2/|q|²`), so a slightly non-unit quaternion still
/// gives an orthonormal matrix; the zero quaternion gives garbage (callers validate it).
#[inline]
pub fn quat_to_matrix(q: &[f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = *q;
    let n2 = w * w + x * x + y * y + z * z;
    let s = 2.0 / n2;
    let (xx, yy, zz) = (s * x * x, s * y * y, s * z * z);
    let (xy, xz, yz) = (s * x * y, s * x * z, s * y * z);
    let (wx, wy, wz) = (s * w * x, s * w * y, s * w * z);
    Matrix3::new(
        1.0 - yy - zz,
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - xx - zz,
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - xx - yy,
    )
}

/// Unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix (Shepperd's method).
pub fn quat_from_matrix(r: &Matrix3<f64>) -> [f64; 4] {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let mut q = if tr > 0.0 {
        let s = (tr + 1.0).sqrt() * 2.0;
        [
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        ]
    } else if r[(0, 0)] > r[(1, 1)] && r[(0, 0)] > r[(2, 2)] {
        let s = (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt() * 2.0;
        [
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        ]
    } else if r[(1, 1)] > r[(2, 2)] {
        let s = (1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]).sqrt() * 2.0;
        [
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        ]
    } else {
        let s = (1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]).sqrt() * 2.0;
        [
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        ]
    };
    if q[0] < 0.0 {
        q.iter_mut().for_each(|c| *c = -*c);
    }
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    q.iter_mut().for_each(|c| *c /= n);
    q
}

/// Hamilton product `a ⊗ b` of quaternions (w, x, y, z): the rotation `R(a) R(b)`.
#[inline]
pub fn quat_mul(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    let [aw, ax, ay, az] = *a;
    let [bw, bx, by, bz] = *b;
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// Unit quaternion of the rotation `so3_exp(ω)`.
pub fn quat_exp(w: &Vector3<f64>) -> [f64; 4] {
    let theta = w.norm();
    let half = 0.5 * theta;
    // sin(θ/2)/θ, with its Taylor series near 0.
    let k = if theta < 1e-6 {
        0.5 - theta * theta / 48.0
    } else {
        half.sin() / theta
    };
    [half.cos(), k * w.x, k * w.y, k * w.z]
}

/// Rotation vector (|ω| ≤ π) of a unit quaternion.
pub fn quat_log(q: &[f64; 4]) -> Vector3<f64> {
    let (mut w, mut v) = (q[0], Vector3::new(q[1], q[2], q[3]));
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let s = v.norm();
    if s < 1e-9 {
        // θ ≈ 2 s / w; keep the first-order series.
        return v * (2.0 / w);
    }
    let theta = 2.0 * s.atan2(w);
    v * (theta / s)
}

/// URDF roll–pitch–yaw: `R = Rz(yaw) Ry(pitch) Rx(roll)` (fixed axes x, y, z).
pub fn rpy_to_matrix(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_round_trip_and_product() {
        let w = Vector3::new(0.3, -1.1, 0.7);
        let r = so3_exp(&w);
        let q = quat_exp(&w);
        assert!((quat_to_matrix(&q) - r).norm() < 1e-14);
        let q2 = quat_from_matrix(&r);
        assert!((quat_to_matrix(&q2) - r).norm() < 1e-14);
        assert!((quat_log(&q) - w).norm() < 1e-14);
        assert!((so3_log(&r) - w).norm() < 1e-13);
        let w2 = Vector3::new(-0.2, 0.4, 2.0);
        let p = quat_mul(&q, &quat_exp(&w2));
        assert!((quat_to_matrix(&p) - r * so3_exp(&w2)).norm() < 1e-14);
    }

    #[test]
    fn elementary_rotations_match_axis_angle() {
        let q = 0.83;
        assert!((rot_x(q) - axis_angle(&Vector3::x(), q)).norm() < 1e-15);
        assert!((rot_y(q) - axis_angle(&Vector3::y(), q)).norm() < 1e-15);
        assert!((rot_z(q) - axis_angle(&Vector3::z(), q)).norm() < 1e-15);
        assert!((so3_exp(&(Vector3::z() * q)) - rot_z(q)).norm() < 1e-15);
        // Small-angle branch agrees with the closed form.
        let tiny = Vector3::new(1e-8, -2e-8, 3e-8);
        assert!((so3_exp(&tiny) - axis_angle(&tiny.normalize(), tiny.norm())).norm() < 1e-15);
        assert!(
            (rpy_to_matrix(0.1, 0.2, 0.3) - rot_z(0.3) * rot_y(0.2) * rot_x(0.1)).norm() < 1e-15
        );
        let a = Vector3::new(1.0, 2.0, 3.0);
        let b = Vector3::new(-0.5, 0.1, 4.0);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
    }
}
