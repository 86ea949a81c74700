//! Free-floating simulation with ABA: energy and momentum are conserved to integrator accuracy.

mod common;

use common::*;
use dynamics::{
    aba, centroidal_momentum, com, crba, forward_kinematics_velocity, integrate, Data, Model,
};
use nalgebra::{DVector, Vector3};

/// Kinetic energy ½ vᵀ M v.
fn kinetic(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> f64 {
    let m = crba(model, data, q).unwrap();
    0.5 * v.dot(&(m * v))
}

/// Total energy: kinetic plus the potential −m g·c.
fn energy(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> f64 {
    let c = *com(model, data, q).unwrap();
    kinetic(model, data, q, v) - model.mass() * model.gravity().dot(&c)
}

/// One classical Runge–Kutta step of (q, v) with the velocity increments applied through the
/// manifold's exponential (zero joint torques, unactuated base).
fn rk4_step(model: &Model, data: &mut Data, q: &mut DVector<f64>, v: &mut DVector<f64>, dt: f64) {
    let tau = DVector::zeros(model.nv());
    let mut qt = DVector::zeros(model.nq());
    let acc = |qq: &DVector<f64>, vv: &DVector<f64>, data: &mut Data| {
        aba(model, data, qq, vv, &tau, None).unwrap().clone()
    };
    let k1v = acc(q, v, data);
    let k1q = v.clone();
    integrate(model, &*q, &k1q, dt / 2.0, &mut qt).unwrap();
    let v2 = &*v + &k1v * (dt / 2.0);
    let k2v = acc(&qt, &v2, data);
    integrate(model, &*q, &v2, dt / 2.0, &mut qt).unwrap();
    let v3 = &*v + &k2v * (dt / 2.0);
    let k3v = acc(&qt, &v3, data);
    integrate(model, &*q, &v3, dt, &mut qt).unwrap();
    let v4 = &*v + &k3v * dt;
    let k4v = acc(&qt, &v4, data);
    let dq = (&k1q + &v2 * 2.0 + &v3 * 2.0 + &v4) / 6.0;
    let dv = (&k1v + &k2v * 2.0 + &k3v * 2.0 + &k4v) / 6.0;
    integrate(model, &*q, &dq, dt, &mut qt).unwrap();
    q.copy_from(&qt);
    *v += dv * dt;
}

/// Largest relative energy change over `steps` steps of `dt`.
fn drift(model: &Model, q0: &DVector<f64>, v0: &DVector<f64>, dt: f64, steps: usize) -> f64 {
    let mut data = Data::new(model);
    let (mut q, mut v) = (q0.clone(), v0.clone());
    let e0 = energy(model, &mut data, &q, &v);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        rk4_step(model, &mut data, &mut q, &mut v, dt);
        worst = worst.max((energy(model, &mut data, &q, &v) - e0).abs() / e0.abs());
    }
    worst
}

#[test]
fn kinetic_energy_from_the_mass_matrix_equals_the_sum_over_bodies() {
    let mut u = Uniform::new(41);
    for model in all_models() {
        let mut data = Data::new(&model);
        let (q, v, _) = random_state(&model, &mut u);
        let e = kinetic(&model, &mut data, &q, &v);
        forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
        let sum: f64 = model
            .bodies()
            .iter()
            .enumerate()
            .map(|(i, b)| b.inertia.kinetic_energy(&data.v[i]))
            .sum();
        assert!(
            (e - sum).abs() < 1e-9 * e.max(1.0),
            "{}: {e} vs {sum}",
            model.name()
        );
    }
}

#[test]
fn free_floating_energy_and_momentum_are_conserved_without_gravity() {
    let mut u = Uniform::new(42);
    for model in [
        dynamics::sample_models::thesis_humanoid(),
        dynamics::sample_models::simple_humanoid(),
        dynamics::sample_models::prismatic_robot(),
    ] {
        let model = model.with_gravity(Vector3::zeros());
        let (q0, v0, _) = random_state(&model, &mut u);
        let v0 = v0 * 0.5;
        let coarse = drift(&model, &q0, &v0, 4e-3, 50);
        let fine = drift(&model, &q0, &v0, 2e-3, 100);
        println!(
            "{}: energy drift {coarse:.2e} (dt 4 ms), {fine:.2e} (dt 2 ms)",
            model.name()
        );
        assert!(
            fine < 1e-6,
            "{}: relative energy drift {fine:.2e}",
            model.name()
        );
        assert!(
            coarse > fine * 3.0,
            "the drift shrinks with the step: {coarse:.2e} → {fine:.2e}"
        );
        // Centroidal momentum is constant without external forces.
        let mut data = Data::new(&model);
        let h0 = *centroidal_momentum(&model, &mut data, &q0, &v0).unwrap();
        let (mut q, mut v) = (q0.clone(), v0.clone());
        for _ in 0..50 {
            rk4_step(&model, &mut data, &mut q, &mut v, 2e-3);
        }
        let h1 = *centroidal_momentum(&model, &mut data, &q, &v).unwrap();
        assert!(
            (h1 - h0).norm() < 1e-6 * h0.norm().max(1.0),
            "{}: Δh = {:.2e}",
            model.name(),
            (h1 - h0).norm()
        );
    }
}

#[test]
fn energy_is_conserved_with_gravity() {
    let mut u = Uniform::new(43);
    let model = dynamics::sample_models::thesis_humanoid();
    let (q0, v0, _) = random_state(&model, &mut u);
    let fine = drift(&model, &q0, &(v0 * 0.5), 2e-3, 100);
    assert!(fine < 1e-6, "relative energy drift {fine:.2e}");
    // Prismatic joints exchange potential energy with gravity too (the lift and the shanks).
    let model = dynamics::sample_models::prismatic_robot();
    let (q0, v0, _) = random_state(&model, &mut u);
    let fine = drift(&model, &q0, &(v0 * 0.5), 2e-3, 100);
    assert!(
        fine < 1e-6,
        "prismatic robot: relative energy drift {fine:.2e}"
    );
}
