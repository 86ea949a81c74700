//! Structured joint transforms: the parent-to-child transform of an axis-aligned revolute joint
//! whose placement has no rotation is a translation followed by a rotation about a coordinate
//! axis, and its actions on motions, forces and inertias cost a fraction of the general ones.
//! The recursions use these actions wherever a body's transform to its parent appears (every
//! joint of the thesis humanoid and of the URDF humanoid qualifies). Results equal the general
//! `SE3` actions up to rounding (checked in the tests below).

use crate::joint::{Axis, JointType};
use crate::spatial::skew;
use crate::spatial::{Force, Inertia, Motion, SE3};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The rotation of a parent-to-child transform, as the recursions can exploit it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RotKind {
    /// Any rotation: use the matrix.
    General,
    /// A rotation about x with cosine and sine `(c, s)`.
    X(f64, f64),
    /// A rotation about y.
    Y(f64, f64),
    /// A rotation about z.
    Z(f64, f64),
}

/// The plane (i, j) a rotation about coordinate axis `A` turns (x → (y, z), y → (z, x),
/// z → (x, y)), so that `v_i' = c v_i − s v_j`, `v_j' = s v_i + c v_j`.
const fn plane(a: usize) -> (usize, usize) {
    match a {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

impl RotKind {
    /// The rotation about coordinate axis `axis` (0, 1, 2) with cosine `c` and sine `s`.
    #[inline(always)]
    pub(crate) fn axis(axis: usize, c: f64, s: f64) -> Self {
        match axis {
            0 => RotKind::X(c, s),
            1 => RotKind::Y(c, s),
            _ => RotKind::Z(c, s),
        }
    }

    /// Its matrix (for the stored `SE3`); the identity for `General`.
    #[inline(always)]
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        match *self {
            RotKind::General => Matrix3::identity(),
            RotKind::X(c, s) => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            RotKind::Y(c, s) => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            RotKind::Z(c, s) => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        }
    }
}

#[inline(always)]
fn ax_mul<const A: usize>(c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (i, j) = const { plane(A) };
    let mut o = *v;
    o[i] = c * v[i] - s * v[j];
    o[j] = s * v[i] + c * v[j];
    o
}

#[inline(always)]
fn ax_tr_mul<const A: usize>(c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (i, j) = const { plane(A) };
    let mut o = *v;
    o[i] = c * v[i] + s * v[j];
    o[j] = -s * v[i] + c * v[j];
    o
}

#[inline(always)]
fn ax_sandwich<const A: usize>(c: f64, s: f64, m: &Matrix3<f64>) -> Matrix3<f64> {
    let (i, j) = const { plane(A) };
    let (mii, mij, mjj) = (m[(i, i)], m[(i, j)], m[(j, j)]);
    let (mai, maj) = (m[(A, i)], m[(A, j)]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let mut o = *m;
    let oai = c * mai - s * maj;
    let oaj = s * mai + c * maj;
    o[(A, i)] = oai;
    o[(i, A)] = oai;
    o[(A, j)] = oaj;
    o[(j, A)] = oaj;
    o[(i, i)] = cc * mii - 2.0 * cs * mij + ss * mjj;
    o[(j, j)] = ss * mii + 2.0 * cs * mij + cc * mjj;
    let oij = cs * (mii - mjj) + (cc - ss) * mij;
    o[(i, j)] = oij;
    o[(j, i)] = oij;
    o
}

#[inline(always)]
fn ax_compose<const A: usize>(c: f64, s: f64, r: &Matrix3<f64>) -> Matrix3<f64> {
    let (i, j) = const { plane(A) };
    let mut out = *r;
    for row in 0..3 {
        let (ri, rj) = (r[(row, i)], r[(row, j)]);
        out[(row, i)] = c * ri + s * rj;
        out[(row, j)] = c * rj - s * ri;
    }
    out
}

/// `R v`.
#[inline(always)]
pub(crate) fn rot_mul(k: RotKind, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        RotKind::General => r * v,
        RotKind::X(c, s) => ax_mul::<0>(c, s, v),
        RotKind::Y(c, s) => ax_mul::<1>(c, s, v),
        RotKind::Z(c, s) => ax_mul::<2>(c, s, v),
    }
}

/// `Rᵀ v`.
#[inline(always)]
pub(crate) fn rot_tr_mul(k: RotKind, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        RotKind::General => r.tr_mul(v),
        RotKind::X(c, s) => ax_tr_mul::<0>(c, s, v),
        RotKind::Y(c, s) => ax_tr_mul::<1>(c, s, v),
        RotKind::Z(c, s) => ax_tr_mul::<2>(c, s, v),
    }
}

/// `R M Rᵀ` for a symmetric M.
#[inline(always)]
pub(crate) fn rot_sandwich(k: RotKind, r: &Matrix3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    match k {
        RotKind::General => r * m * r.transpose(),
        RotKind::X(c, s) => ax_sandwich::<0>(c, s, m),
        RotKind::Y(c, s) => ax_sandwich::<1>(c, s, m),
        RotKind::Z(c, s) => ax_sandwich::<2>(c, s, m),
    }
}

/// `e_A × h`.
#[inline(always)]
fn ax_cross<const A: usize>(h: &Vector3<f64>) -> Vector3<f64> {
    let (i, j) = const { plane(A) };
    let mut o = Vector3::zeros();
    o[i] = -h[j];
    o[j] = h[i];
    o
}

/// `I [q̇ e_A; 0]`.
#[inline(always)]
fn ax_momentum<const A: usize>(inertia: &Inertia, qd: f64) -> Force {
    let col = inertia.rotational.column(A);
    Force::new(
        Vector3::new(col[0], col[1], col[2]) * qd,
        ax_cross::<A>(&inertia.h) * qd,
    )
}

/// `[q̇ e_A; 0]×* I − I [q̇ e_A; 0]×`.
#[inline(always)]
fn ax_variation<const A: usize>(inertia: &Inertia, qd: f64) -> Inertia {
    let (i, j) = const { plane(A) };
    let m = &inertia.rotational;
    // W = (e_A×) Ī: row A = 0, row i = −Ī[j, :], row j = Ī[i, :]; the result is q̇ (W + Wᵀ).
    let mut w = Matrix3::zeros();
    for c in 0..3 {
        w[(i, c)] = -m[(j, c)] * qd;
        w[(j, c)] = m[(i, c)] * qd;
    }
    Inertia {
        mass: 0.0,
        h: ax_cross::<A>(&inertia.h) * qd,
        rotational: w + w.transpose(),
    }
}

/// The momentum `I S q̇` of a joint's relative velocity, for the joint `joint` with velocity
/// coordinates `qd`.
#[inline(always)]
pub(crate) fn joint_momentum(joint: &JointType, inertia: &Inertia, qd: &[f64]) -> Force {
    match joint {
        JointType::Revolute(Axis::X) => ax_momentum::<0>(inertia, qd[0]),
        JointType::Revolute(Axis::Y) => ax_momentum::<1>(inertia, qd[0]),
        JointType::Revolute(Axis::Z) => ax_momentum::<2>(inertia, qd[0]),
        JointType::Revolute(Axis::Unit(a)) => inertia.mul_angular(&(a * qd[0])),
        JointType::Prismatic(a) => {
            // I [0; v] = [h × v; m v].
            let v = a.vector() * qd[0];
            Force::new(inertia.h.cross(&v), v * inertia.mass)
        }
        JointType::FreeFlyer => inertia.mul_motion(&joint.joint_velocity(qd)),
        JointType::Fixed => Force::zero(),
    }
}

/// `m × (S q̇)`: the velocity-product term of a joint, for the joint `joint` with velocity
/// coordinates `qd` and the body velocity `m`.
#[inline(always)]
pub(crate) fn cross_joint(joint: &JointType, m: &Motion, qd: &[f64]) -> Motion {
    match joint {
        JointType::Revolute(Axis::X) => ax_motion_cross::<0>(m, qd[0]),
        JointType::Revolute(Axis::Y) => ax_motion_cross::<1>(m, qd[0]),
        JointType::Revolute(Axis::Z) => ax_motion_cross::<2>(m, qd[0]),
        JointType::Revolute(Axis::Unit(_)) | JointType::Prismatic(_) | JointType::FreeFlyer => {
            m.cross(&joint.joint_velocity(qd))
        }
        JointType::Fixed => Motion::zero(),
    }
}

/// `m × [q̇ e_A; 0] = −q̇ [e_A × ω; e_A × v]`.
#[inline(always)]
fn ax_motion_cross<const A: usize>(m: &Motion, qd: f64) -> Motion {
    Motion::new(
        ax_cross::<A>(&m.angular) * -qd,
        ax_cross::<A>(&m.linear) * -qd,
    )
}

/// The inertia rate `(S q̇)×* I − I (S q̇)×` of (4.15b) for the joint `joint` with velocity
/// coordinates `qd`.
#[inline(always)]
pub(crate) fn joint_variation(joint: &JointType, inertia: &Inertia, qd: &[f64]) -> Inertia {
    match joint {
        JointType::Revolute(Axis::X) => ax_variation::<0>(inertia, qd[0]),
        JointType::Revolute(Axis::Y) => ax_variation::<1>(inertia, qd[0]),
        JointType::Revolute(Axis::Z) => ax_variation::<2>(inertia, qd[0]),
        JointType::Revolute(Axis::Unit(_)) | JointType::Prismatic(_) | JointType::FreeFlyer => {
            inertia.variation(&joint.joint_velocity(qd))
        }
        JointType::Fixed => Inertia::zero(),
    }
}

/// `o · x` where x's rotation is described by `k`.
#[inline(always)]
pub(crate) fn compose(o: &SE3, x: &SE3, k: RotKind) -> SE3 {
    let rot = match k {
        RotKind::General => o.rotation * x.rotation,
        RotKind::X(c, s) => ax_compose::<0>(c, s, &o.rotation),
        RotKind::Y(c, s) => ax_compose::<1>(c, s, &o.rotation),
        RotKind::Z(c, s) => ax_compose::<2>(c, s, &o.rotation),
    };
    SE3::new(rot, o.rotation * x.translation + o.translation)
}

/// `ᶜX_p m` (parent to child), see [`SE3::inv_act_motion`].
#[inline(always)]
pub(crate) fn inv_act_motion(x: &SE3, k: RotKind, m: &Motion) -> Motion {
    Motion::new(
        rot_tr_mul(k, &x.rotation, &m.angular),
        rot_tr_mul(
            k,
            &x.rotation,
            &(m.linear - x.translation.cross(&m.angular)),
        ),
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
    // Parallel-axis shift by p (see SE3::act_inertia): −h'×p× − p×h'× − m p×p×
    // = 2 (p·g) I − p gᵀ − g pᵀ with g = h' + m p / 2.
    let g = hr + p * (0.5 * m);
    let pg = p * g.transpose();
    let mut out = rot - pg - pg.transpose();
    let d = 2.0 * p.dot(&g);
    out[(0, 0)] += d;
    out[(1, 1)] += d;
    out[(2, 2)] += d;
    Inertia {
        mass: m,
        h: hr + p * m,
        rotational: out,
    }
}

/// `R M Rᵀ` for a general (non-symmetric) M.
#[inline(always)]
fn rot_sandwich_general(k: RotKind, r: &Matrix3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    match k {
        RotKind::General => r * m * r.transpose(),
        _ => {
            // R M Rᵀ = R (R Mᵀ)ᵀ: rotate the columns, then the rows.
            let mut rm = Matrix3::zeros();
            for c in 0..3 {
                let col = m.column(c).into_owned();
                rm.set_column(c, &rot_mul(k, r, &col));
            }
            let mut out = Matrix3::zeros();
            for row in 0..3 {
                let v = rm.row(row).transpose();
                out.set_row(row, &rot_mul(k, r, &v).transpose());
            }
            out
        }
    }
}

/// `ᵖX_c* IA ᶜX_p` for a symmetric 6×6 articulated inertia (child to parent), by 3×3 blocks:
/// with `IA = [A B; Bᵀ C]` rotated to `A', B', C'` and `t̂ = skew(p)`, the result is
/// `[A' + t̂B'ᵀ − B't̂ − t̂C't̂,  B' + t̂C';  (B' + t̂C')ᵀ,  C']`.
#[inline(always)]
pub(crate) fn act_articulated(x: &SE3, k: RotKind, ia: &Matrix6<f64>) -> Matrix6<f64> {
    let a = ia.fixed_view::<3, 3>(0, 0).into_owned();
    let b = ia.fixed_view::<3, 3>(0, 3).into_owned();
    let c = ia.fixed_view::<3, 3>(3, 3).into_owned();
    let r = &x.rotation;
    let a1 = rot_sandwich(k, r, &a);
    let b1 = rot_sandwich_general(k, r, &b);
    let c1 = rot_sandwich(k, r, &c);
    let t = skew(&x.translation);
    let tc = t * c1;
    let q = t * b1.transpose();
    let tl = a1 + q + q.transpose() - tc * t;
    let tr = b1 + tc;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&tl);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&tr);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&tr.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c1);
    out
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
            assert!(
                (inv_act_motion(&x, k, &m).to_vector() - x.inv_act_motion(&m).to_vector()).norm()
                    < e
            );
            assert!((act_force(&x, k, &f).to_vector() - x.act_force(&f).to_vector()).norm() < e);
            let a = act_inertia(&x, k, &inertia);
            assert!((a.to_matrix() - x.act_inertia(&inertia).to_matrix()).norm() < e);
            let g = act_inertia(&x, RotKind::General, &inertia);
            assert!((g.to_matrix() - x.act_inertia(&inertia).to_matrix()).norm() < e);
            let joint = JointType::Revolute(Axis::canonical(Vector3::ith(axis, 1.0)));
            let w = Motion::new(Vector3::ith(axis, 0.8), Vector3::zeros());
            let jm = joint_momentum(&joint, &inertia, &[0.8]);
            assert!((jm.to_vector() - inertia.mul_motion(&w).to_vector()).norm() < e);
            let jv = joint_variation(&joint, &inertia, &[0.8]);
            assert!((jv.to_matrix() - inertia.variation(&w).to_matrix()).norm() < e);
            let jc = cross_joint(&joint, &m, &[0.8]);
            assert!((jc.to_vector() - m.cross(&w).to_vector()).norm() < e);
            let prismatic = JointType::Prismatic(Axis::canonical(Vector3::ith(axis, 1.0)));
            let wp = Motion::new(Vector3::zeros(), Vector3::ith(axis, 0.8));
            let pm = joint_momentum(&prismatic, &inertia, &[0.8]);
            assert!((pm.to_vector() - inertia.mul_motion(&wp).to_vector()).norm() < e);
            let pv = joint_variation(&prismatic, &inertia, &[0.8]);
            assert!((pv.to_matrix() - inertia.variation(&wp).to_matrix()).norm() < e);
            let pc = cross_joint(&prismatic, &m, &[0.8]);
            assert!((pc.to_vector() - m.cross(&wp).to_vector()).norm() < e);
            let ia = inertia.to_matrix()
                + Motion::new(t, m.angular).cross_force_matrix()
                    * inertia.to_matrix()
                    * Motion::new(t, m.angular).cross_force_matrix().transpose();
            let xf = x.dual_action_matrix();
            let expect = xf * ia * xf.transpose();
            assert!((act_articulated(&x, k, &ia) - expect).norm() < 1e-13 * expect.norm());
            assert!(
                (act_articulated(&x, RotKind::General, &ia) - expect).norm()
                    < 1e-13 * expect.norm()
            );
            let comp = compose(&o, &x, k);
            let expect = o * x;
            assert!((comp.to_homogeneous() - expect.to_homogeneous()).norm() < e);
        }
    }
}
