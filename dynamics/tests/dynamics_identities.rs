//! Identities between CRBA, RNEA and ABA on seeded random states, tolerance 1e-9 (scaled by the
//! size of the compared quantity).

mod common;

use common::*;
use dynamics::{
    aba, crba, forward_kinematics, frame_jacobian, nonlinear_effects, rnea, rnea_with_gravity,
    Data, Force, ReferenceFrame,
};
use nalgebra::{DMatrix, DVector, Vector3};

const TOL: f64 = 1e-9;
const STATES: usize = 6;

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut u = Uniform::new(11);
    for model in all_models() {
        let mut data = Data::new(&model);
        for _ in 0..STATES {
            let (q, _, _) = random_state(&model, &mut u);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            assert_close(&m, &m.transpose(), 1e-14, "M symmetric");
            let eig = m.clone().symmetric_eigen();
            let min = eig.eigenvalues.min();
            assert!(min > 1e-8, "{}: smallest eigenvalue {min}", model.name());
            assert!(m.clone().cholesky().is_some());
        }
    }
}

#[test]
fn rnea_equals_mass_matrix_times_acceleration_plus_bias() {
    let mut u = Uniform::new(12);
    for model in all_models() {
        let mut data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut u);
            let tau = rnea(&model, &mut data, &q, &v, &a, None).unwrap().clone();
            let h = nonlinear_effects(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let lhs = &m * &a + &h;
            assert_close_v(lhs.as_slice(), tau.as_slice(), TOL, "M a + h = RNEA");
        }
    }
}

#[test]
fn aba_inverts_rnea() {
    let mut u = Uniform::new(13);
    for model in all_models() {
        let mut data = Data::new(&model);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut u);
            let tau = rnea(&model, &mut data, &q, &v, &a, None).unwrap().clone();
            let ddq = aba(&model, &mut data, &q, &v, &tau, None).unwrap().clone();
            assert_close_v(ddq.as_slice(), a.as_slice(), TOL, "ABA(RNEA(a)) = a");
            // And ABA agrees with solving M a = τ − h.
            let h = nonlinear_effects(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let tau2 = DVector::from_fn(model.nv(), |i, _| (i as f64 * 0.37).sin() * 10.0);
            let sol = m.cholesky().unwrap().solve(&(&tau2 - &h));
            let ddq2 = aba(&model, &mut data, &q, &v, &tau2, None).unwrap().clone();
            assert_close_v(ddq2.as_slice(), sol.as_slice(), TOL, "ABA = M⁻¹(τ − h)");
        }
    }
}

#[test]
fn mass_matrix_columns_from_unit_accelerations() {
    let mut u = Uniform::new(14);
    for model in all_models() {
        let mut data = Data::new(&model);
        let (q, _, _) = random_state(&model, &mut u);
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let zero = DVector::zeros(model.nv());
        let mut cols = DMatrix::zeros(model.nv(), model.nv());
        for k in 0..model.nv() {
            let mut e = DVector::zeros(model.nv());
            e[k] = 1.0;
            let tau = rnea_with_gravity(&model, &mut data, &q, &zero, &e, None, Vector3::zeros())
                .unwrap();
            cols.set_column(k, tau);
        }
        assert_close(
            &cols,
            &m,
            TOL,
            "M columns = RNEA(q, 0, e_k) without gravity",
        );
    }
}

#[test]
fn external_forces_enter_through_the_body_jacobians() {
    // RNEA(q, v, a, f) = M a + h − Σ J_iᵀ f_i with J_i the body Jacobian in body coordinates,
    // and ABA with the same forces inverts it.
    let mut u = Uniform::new(15);
    for model in all_models() {
        let mut data = Data::new(&model);
        for _ in 0..3 {
            let (q, v, a) = random_state(&model, &mut u);
            let fext: Vec<Force> = (0..model.nbodies())
                .map(|_| Force::new(u.vector3() * 5.0, u.vector3() * 20.0))
                .collect();
            let tau_f = rnea(&model, &mut data, &q, &v, &a, Some(&fext))
                .unwrap()
                .clone();
            let tau = rnea(&model, &mut data, &q, &v, &a, None).unwrap().clone();
            forward_kinematics(&model, &mut data, &q).unwrap();
            let mut expect = tau.clone();
            let mut j = DMatrix::zeros(6, model.nv());
            for (i, f) in fext.iter().enumerate() {
                frame_jacobian(&model, &data, i, ReferenceFrame::Local, &mut j).unwrap();
                expect -= j.transpose() * f.to_vector();
            }
            assert_close_v(tau_f.as_slice(), expect.as_slice(), TOL, "RNEA with forces");
            let ddq = aba(&model, &mut data, &q, &v, &tau_f, Some(&fext))
                .unwrap()
                .clone();
            assert_close_v(ddq.as_slice(), a.as_slice(), TOL, "ABA with forces");
        }
    }
}

#[test]
fn free_floating_base_wrench_vanishes_for_aba_accelerations() {
    // With zero actuation on the base, ABA's accelerations make RNEA's base wrench zero.
    let mut u = Uniform::new(16);
    for model in floating_models() {
        let mut data = Data::new(&model);
        let (q, v, _) = random_state(&model, &mut u);
        let mut tau = DVector::from_fn(model.nv(), |_, _| u.next() * 30.0);
        tau.rows_mut(0, 6).fill(0.0);
        let ddq = aba(&model, &mut data, &q, &v, &tau, None).unwrap().clone();
        let back = rnea(&model, &mut data, &q, &v, &ddq, None).unwrap().clone();
        assert_close_v(back.as_slice(), tau.as_slice(), TOL, "RNEA(ABA(τ)) = τ");
        assert!(back.rows(0, 6).amax() < 1e-9 * tau.amax().max(1.0));
    }
}
