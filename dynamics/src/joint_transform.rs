//! Structured joint transforms: the parent-to-child transform of an axis-aligned revolute joint
//! whose placement has no rotation is a translation followed by a rotation about a coordinate
//! axis, and its actions on motions, forces and inertias cost a fraction of the general ones.
//! The recursions use these actions wherever a body's transform to its parent appears (every
//! joint of the thesis humanoid and of the URDF humanoid qualifies). Results equal the general
//! `SE3` actions up to rounding (checked in the tests below).

use crate::spatial::{Force, Inertia, Motion, SE3};
use nalgebra::{Matrix3, Vector3};

/// The rotation of a parent-to-child transform, as the recursions can exploit it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RotKind {
    /// Any rotation: use the matrix.
    General,
    /// A rotation by the angle with cosine `c`, sine `s` about coordinate axis `a` (0, 1, 2),
    /// turning the plane (i, j) (cyclic: x → (y, z), y → (z, x), z → (x, y)).
    Axis { a: usize, i: usize, j: usize, c: f64, s: f64 },
}

impl RotKind {
    /// The rotation about coordinate axis `axis` (0, 1, 2) with cosine `c` and sine `s`.
    #[inline(always)]
    pub(crate) fn axis(axis: usize, c: f64, s: f64) -> Self {
        let (i, j) = match axis {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        RotKind::Axis { a: axis, i, j, c, s }
    }

    /// Its matrix (for the stored `SE3`).
    #[inline(always)]
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        match *self {
            RotKind::General => Matrix3::identity(),
            RotKind::Axis { a, i, j, c, s } => {
                let mut r = Matrix3::zeros();
                r[(a, a)] = 1.0;
                r[(i, i)] = c;
                r[(i, j)] = -s;
                r[(j, i)] = s;
                r[(j, j)] = c;
                r
            }
        }
    }
}

/// `R v`.
#[inline(always)]
pub(crate) fn rot_mul(k: RotKind, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        RotKind::General => r * v,
        RotKind::Axis { a, i, j, c, s } => {
            let mut o = Vector3::zeros();
            o[a] = v[a];
            o[i] = c * v[i] - s * v[j];
            o[j] = s * v[i] + c * v[j];
            o
        }
    }
}

/// `Rᵀ v`.
#[inline(always)]
pub(crate) fn rot_tr_mul(k: RotKind, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        RotKind::General => r.tr_mul(v),
        RotKind::Axis { a, i, j, c, s } => {
            let mut o = Vector3::zeros();
            o[a] = v[a];
            o[i] = c * v[i] + s * v[j];
            o[j] = -s * v[i] + c * v[j];
            o
        }
    }
}

/// `R M Rᵀ` for a symmetric M.
#[inline(always)]
pub(crate) fn rot_sandwich(k: RotKind, r: &Matrix3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    match k {
        RotKind::General => r * m * r.transpose(),
        RotKind::Axis { a, i, j, c, s } => {
            let (mii, mij, mjj) = (m[(i, i)], m[(i, j)], m[(j, j)]);
            let (mai, maj) = (m[(a, i)], m[(a, j)]);
            let (cc, ss, cs) = (c * c, s * s, c * s);
            let mut o = Matrix3::zeros();
            o[(a, a)] = m[(a, a)];
            let oai = c * mai - s * maj;
            let oaj = s * mai + c * maj;
            o[(a, i)] = oai;
            o[(i, a)] = oai;
            o[(a, j)] = oaj;
            o[(j, a)] = oaj;
            o[(i, i)] = cc * mii - 2.0 * cs * mij + ss * mjj;
            o[(j, j)] = ss * mii + 2.0 * cs * mij + cc * mjj;
            let oij = cs * (mii - mjj) + (cc - ss) * mij;
            o[(i, j)] = oij;
            o[(j, i)] = oij;
            o
        }
    }
}

/// `o · x` where x's rotation is described by `k`.
#[inline(always)]
pub(crate) fn compose(o: &SE3, x: &SE3, k: RotKind) -> SE3 {
    let rot = match k {
        RotKind::General => o.rotation * x.rotation,
        RotKind::Axis { i, j, c, s, .. } => {
            let r = &o.rotation;
            let mut out = *r;
            let (ci, cj) = (r.column(i).into_owned(), r.column(j).into_owned());
            out.set_column(i, &(ci * c + cj * s));
            out.set_column(j, &(cj * c - ci * s));
            out
        }
    };
    SE3::new(rot, o.rotation * x.translation + o.translation)
}

/// `ᶜX_p m` (parent to child), see [`SE3::inv_act_motion`].
#[inline(always)]
pub(crate) fn inv_act_motion(x: &SE3, k: RotKind, m: &Motion) -> Motion {
    Motion::new(
        rot_tr_mul(k, &x.rotation, &m.angular),
        rot_tr_mul(k, &x.rotation, &(m.linear - x.translation.cross(&m.angular))),
    )
}

/// `ᵖX_c* f` (child to parent), see [`SE3::act_force`].
#[inline(always)]
pub(crate) fn act_force(x: &SE3, k: RotKind, f: &Force) -> Force {
    let lin = rot_mul(k, &x.rotation, &f.linear);
    Force::new(
        rot_mul(k, &x.rotation, &f.angular) + x.translation.cross(&lin),
        lin,
    )
}

/// `ᵖX_c* I ᶜX_p` (child to parent), see [`SE3::act_inertia`].
#[inline(always)]
pub(crate) fn act_inertia(x: &SE3, k: RotKind, inertia: &Inertia) -> Inertia {
    let hr = rot_mul(k, &x.rotation, &inertia.h);
    let rot = rot_sandwich(k, &x.rotation, &inertia.rotational);
    let p = &x.translation;
    let m = inertia.mass;
    // Parallel-axis shift by p (see SE3::act_inertia): −h'×p× − p×h'× − m p×p×.
    let hp = hr.dot(p);
    let pp = p.dot(p);
    let mut out = rot;
    for a in 0..3 {
        for b in 0..3 {
            out[(a, b)] -= p[a] * hr[b] + hr[a] * p[b] + m * p[a] * p[b];
        }
        out[(a, a)] += 2.0 * hp + m * pp;
    }
    Inertia {
        mass: m,
        h: hr + p * m,
        rotational: out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_y, rot_z};

    #[test]
    fn structured_actions_equal_the_general_ones() {
        let t = Vector3::new(0.3, -0.7, 0.2);
        let o = SE3::new(
            crate::spatial::so3_exp(&Vector3::new(0.4, -1.0, 0.3)),
            Vector3::new(1.0, 2.0, 3.0),
        );
        let m = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(1.0, -2.0, 0.5));
        let f = Force::new(Vector3::new(-0.4, 0.2, 0.9), Vector3::new(3.0, 1.0, -2.0));
        let inertia = Inertia::from_mass_com_inertia(
            2.0,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.4),
        );
        for (axis, r) in [(0, rot_x(0.7)), (1, rot_y(0.7)), (2, rot_z(0.7))] {
            let (s, c) = 0.7f64.sin_cos();
            let k = RotKind::axis(axis, c, s);
            assert!((k.matrix() - r).norm() < 1e-15);
            let x = SE3::new(r, t);
            let e = 1e-14;
            assert!((inv_act_motion(&x, k, &m).to_vector() - x.inv_act_motion(&m).to_vector()).norm() < e);
            assert!((act_force(&x, k, &f).to_vector() - x.act_force(&f).to_vector()).norm() < e);
            let a = act_inertia(&x, k, &inertia);
            assert!((a.to_matrix() - x.act_inertia(&inertia).to_matrix()).norm() < e);
            let g = act_inertia(&x, RotKind::General, &inertia);
            assert!((g.to_matrix() - x.act_inertia(&inertia).to_matrix()).norm() < e);
            let comp = compose(&o, &x, k);
            let expect = o * x;
            assert!((comp.to_homogeneous() - expect.to_homogeneous()).norm() < e);
        }
    }
}
