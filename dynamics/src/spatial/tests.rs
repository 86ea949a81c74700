//! Identities of the spatial algebra, each checked against the 6×6 matrix form of the thesis.

use super::*;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rv(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

fn rand_se3(rng: &mut ChaCha8Rng) -> SE3 {
    SE3::new(so3_exp(&(rv(rng) * 2.0)), rv(rng))
}

fn rand_motion(rng: &mut ChaCha8Rng) -> Motion {
    Motion::new(rv(rng), rv(rng))
}

fn rand_force(rng: &mut ChaCha8Rng) -> Force {
    Force::new(rv(rng), rv(rng))
}

fn rand_inertia(rng: &mut ChaCha8Rng) -> Inertia {
    let a = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let ic = a * a.transpose() + Matrix3::identity() * 0.1;
    Inertia::from_mass_com_inertia(rng.random_range(0.5..3.0), rv(rng), ic)
}

fn hat(m: &Motion) -> Matrix4<f64> {
    let mut h = Matrix4::zeros();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&m.angular));
    h.fixed_view_mut::<3, 1>(0, 3).copy_from(&m.linear);
    h
}

#[test]
fn transforms_match_their_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..20 {
        let t = rand_se3(&mut rng);
        let m = rand_motion(&mut rng);
        let f = rand_force(&mut rng);
        let x = t.action_matrix();
        let xs = t.dual_action_matrix();
        assert!((t.act_motion(&m).to_vector() - x * m.to_vector()).norm() < 1e-12);
        assert!((t.act_force(&f).to_vector() - xs * f.to_vector()).norm() < 1e-12);
        let xi = x.try_inverse().unwrap();
        assert!((t.inv_act_motion(&m).to_vector() - xi * m.to_vector()).norm() < 1e-12);
        assert!((t.inverse().action_matrix() - xi).norm() < 1e-12);
        // X* = X⁻ᵀ (2.25) and power is invariant.
        assert!((xs - xi.transpose()).norm() < 1e-12);
        assert!((t.act_motion(&m).dot(&t.act_force(&f)) - m.dot(&f)).abs() < 1e-12);
        // Ad* = Adᵀ (2.45), and Ad*_T maps forces back like inv_act_force.
        assert!((t.coadjoint() - t.adjoint().transpose()).norm() < 1e-15);
        assert!((t.inv_act_force(&f).to_vector() - t.coadjoint() * f.to_vector()).norm() < 1e-12);
        // Ad_T(h) = T h T⁻¹ (2.42).
        let g = t.to_homogeneous();
        let lhs = hat(&t.act_motion(&m));
        let rhs = g * hat(&m) * t.inverse().to_homogeneous();
        assert!((lhs - rhs).norm() < 1e-12);
        // Composition and points.
        let t2 = rand_se3(&mut rng);
        let p = rv(&mut rng);
        assert!(((t * t2).act_point(&p) - t.act_point(&t2.act_point(&p))).norm() < 1e-12);
        assert!((t.inv_act_point(&t.act_point(&p)) - p).norm() < 1e-12);
        assert!(((t * t2).action_matrix() - x * t2.action_matrix()).norm() < 1e-12);
    }
}

#[test]
fn cross_products_match_2_28() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..20 {
        let v = rand_motion(&mut rng);
        let m = rand_motion(&mut rng);
        let f = rand_force(&mut rng);
        assert!((v.cross(&m).to_vector() - v.cross_matrix() * m.to_vector()).norm() < 1e-12);
        assert!(
            (v.cross_force(&f).to_vector() - v.cross_force_matrix() * f.to_vector()).norm() < 1e-12
        );
        assert!((v.cross_force_matrix() + v.cross_matrix().transpose()).norm() < 1e-15);
        // (X v)× = X v× X⁻¹ and (X v)×* = X* v×* X*⁻¹.
        let t = rand_se3(&mut rng);
        let lhs = t.act_motion(&v).cross_matrix();
        let rhs = t.action_matrix() * v.cross_matrix() * t.inverse().action_matrix();
        assert!((lhs - rhs).norm() < 1e-12);
        let lhs = t.act_motion(&v).cross_force_matrix();
        let rhs =
            t.dual_action_matrix() * v.cross_force_matrix() * t.inverse().dual_action_matrix();
        assert!((lhs - rhs).norm() < 1e-12);
        // Jacobi identity (2.37).
        let w = rand_motion(&mut rng);
        let j = v.cross(&m.cross(&w)) + w.cross(&v.cross(&m)) + m.cross(&w.cross(&v));
        assert!(j.to_vector().norm() < 1e-12);
    }
}

#[test]
fn inertia_operations_match_2_30() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..20 {
        let i = rand_inertia(&mut rng);
        let v = rand_motion(&mut rng);
        let im = i.to_matrix();
        assert!((i.mul_motion(&v).to_vector() - im * v.to_vector()).norm() < 1e-12);
        assert!((im - im.transpose()).norm() < 1e-15);
        // Transport ᴬX_B* I ᴮX_A.
        let t = rand_se3(&mut rng);
        let expect = t.dual_action_matrix() * im * t.inverse().action_matrix();
        assert!((t.act_inertia(&i).to_matrix() - expect).norm() < 1e-12);
        let back = t.inv_act_inertia(&t.act_inertia(&i));
        assert!((back.to_matrix() - im).norm() < 1e-12);
        // The rate v×* I − I v× and its transport (linear, zero mass).
        let d = i.variation(&v);
        let dm = v.cross_force_matrix() * im - im * v.cross_matrix();
        assert!((d.to_matrix() - dm).norm() < 1e-12);
        let expect = t.dual_action_matrix() * dm * t.inverse().action_matrix();
        assert!((t.act_inertia(&d).to_matrix() - expect).norm() < 1e-12);
        // Kinetic energy is frame independent.
        let e1 = i.kinetic_energy(&v);
        let e2 = t.act_inertia(&i).kinetic_energy(&t.act_motion(&v));
        assert!((e1 - e2).abs() < 1e-12);
        // Centre of mass and inertia about it round-trip.
        let j = Inertia::from_mass_com_inertia(i.mass, i.com(), i.inertia_about_com());
        assert!((j.to_matrix() - im).norm() < 1e-12);
    }
    let c = Inertia::cylinder_y(2.0, 0.1, 0.5, Vector3::new(0.0, -0.25, 0.0));
    let ic = c.inertia_about_com();
    assert!((ic[(0, 0)] - 2.0 * (3.0 * 0.01 + 0.25) / 12.0).abs() < 1e-15);
    assert!((ic[(1, 1)] - 0.5 * 2.0 * 0.01).abs() < 1e-15);
    assert!((ic[(2, 2)] - ic[(0, 0)]).abs() < 1e-15);
}

#[test]
fn exponential_and_logarithm() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..20 {
        let xi = rand_motion(&mut rng);
        let t = SE3::exp(&xi);
        assert!((t.log().to_vector() - xi.to_vector()).norm() < 1e-12);
        // d/ds exp(s ξ) at s = 0 is ξ̂, and exp((s+ε)ξ) = exp(sξ) exp(εξ).
        let eps = 1e-6;
        let d = (SE3::exp(&(xi * eps)).to_homogeneous() - SE3::exp(&(xi * -eps)).to_homogeneous())
            / (2.0 * eps);
        assert!((d - hat(&xi)).norm() < 1e-8);
        let a = SE3::exp(&(xi * 0.3)) * SE3::exp(&(xi * 0.4));
        assert!((a.to_homogeneous() - SE3::exp(&(xi * 0.7)).to_homogeneous()).norm() < 1e-12);
        // Small-twist branch.
        let small = xi * 1e-8;
        let ts = SE3::exp(&small);
        assert!((ts.log().to_vector() - small.to_vector()).norm() < 1e-20);
    }
    let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
    let r = SE3::revolute_exp(&axis, 0.9);
    let e = SE3::exp(&Motion::new(axis * 0.9, Vector3::zeros()));
    assert!((r.to_homogeneous() - e.to_homogeneous()).norm() < 1e-14);
    let v6 = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    assert_eq!(Motion::from_vector(&v6).to_vector(), v6);
    assert_eq!(Force::from_vector(&v6).to_vector(), v6);
}
