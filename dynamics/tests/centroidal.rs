//! The centroidal momentum matrix and b_G = Ȧ_G q̇: Orin's A_G, the thesis's O(N) algorithm and
//! the CRBA/RNEA reference against each other, against the definition (sum of the bodies'
//! momenta about the COM) and against central finite differences.

mod common;

use common::*;
use dynamics::{
    centroidal_bias_reference, centroidal_dynamics, centroidal_momentum,
    centroidal_momentum_matrix, com_velocity, forward_kinematics, forward_kinematics_velocity,
    integrate, Data, Force, Inertia, Model, ModelError, SE3,
};
use nalgebra::{DMatrix, DVector, Vector6};

const TOL: f64 = 1e-9;

fn mat6(x: &Vector6<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(6, 1, x.as_slice())
}

/// Σ_i (momentum of body i about the COM, world axes), from forward kinematics only.
fn momentum_by_definition(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> Vector6<f64> {
    com_velocity(model, data, q, v).unwrap();
    let c = data.com;
    let mut total = Force::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        let hi = b.inertia.mul_motion(&data.v[i]);
        total += data.o_m_i[i].act_force(&hi);
    }
    total.shifted_to(&c).to_vector()
}

#[test]
fn the_three_centroidal_matrices_agree() {
    let mut u = Uniform::new(21);
    for model in floating_models() {
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let (q, v, _) = random_state(&model, &mut u);
            let orin = centroidal_momentum_matrix(&model, &mut data, &q)
                .unwrap()
                .clone();
            let (thesis, _) = centroidal_dynamics(&model, &mut data, &q, &v).unwrap();
            let thesis = thesis.clone();
            let (reference, _) = centroidal_bias_reference(&model, &mut data, &q, &v).unwrap();
            assert_close(&thesis, &orin, TOL, "A_G: O(N) vs Orin");
            assert_close(reference, &orin, TOL, "A_G: CRBA reference vs Orin");
        }
    }
}

#[test]
fn centroidal_momentum_is_the_sum_of_body_momenta_about_the_com() {
    let mut u = Uniform::new(22);
    for model in floating_models() {
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let (q, v, _) = random_state(&model, &mut u);
            let expect = momentum_by_definition(&model, &mut data, &q, &v);
            let cdot = *com_velocity(&model, &mut data, &q, &v).unwrap();
            let hg = *centroidal_momentum(&model, &mut data, &q, &v).unwrap();
            assert_close(&mat6(&hg), &mat6(&expect), TOL, "A_G v = Σ momenta");
            let ag = centroidal_momentum_matrix(&model, &mut data, &q)
                .unwrap()
                .clone();
            let agv = &ag * &v;
            assert_close_v(agv.as_slice(), expect.as_slice(), TOL, "A_G v (Orin)");
            let lin = (cdot * model.mass()).iter().copied().collect::<Vec<_>>();
            assert_close_v(
                &agv.as_slice()[3..6],
                &lin,
                TOL,
                "linear rows of A_G v = m ċ",
            );
            let (_, _) = centroidal_dynamics(&model, &mut data, &q, &v).unwrap();
            assert_close(
                &mat6(&data.hg),
                &mat6(&expect),
                TOL,
                "h_G of the O(N) algorithm",
            );
        }
    }
}

#[test]
fn bias_matches_reference_and_finite_differences() {
    let mut u = Uniform::new(23);
    for model in floating_models() {
        let mut data = Data::new(&model);
        let mut qt = DVector::zeros(model.nq());
        for _ in 0..5 {
            let (q, v, _) = random_state(&model, &mut u);
            let (_, bg) = centroidal_dynamics(&model, &mut data, &q, &v).unwrap();
            let bg = *bg;
            let (_, bref) = centroidal_bias_reference(&model, &mut data, &q, &v).unwrap();
            assert_close(&mat6(&bg), &mat6(bref), TOL, "b_G: O(N) vs reference");
            // Central difference of A_G(q(t)) v along q(t) = q ⊕ t v.
            let eps = 1e-5;
            let mut hv = |t: f64, data: &mut Data| {
                integrate(&model, &q, &v, t, &mut qt).unwrap();
                let ag = centroidal_momentum_matrix(&model, data, &qt).unwrap();
                ag * &v
            };
            let fd = (hv(eps, &mut data) - hv(-eps, &mut data)) / (2.0 * eps);
            assert_close_v(
                bg.as_slice(),
                fd.as_slice(),
                1e-6,
                "b_G vs finite difference",
            );
        }
    }
}

#[test]
fn bias_is_zero_at_rest_and_quadratic_in_velocity() {
    let mut u = Uniform::new(24);
    let model = dynamics::sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let (q, v, _) = random_state(&model, &mut u);
    let zero = DVector::zeros(model.nv());
    let (_, b0) = centroidal_dynamics(&model, &mut data, &q, &zero).unwrap();
    assert_eq!(b0.norm(), 0.0);
    let (_, b1) = centroidal_dynamics(&model, &mut data, &q, &v).unwrap();
    let b1 = *b1;
    let v3 = &v * 3.0;
    let (_, b3) = centroidal_dynamics(&model, &mut data, &q, &v3).unwrap();
    assert_close(&mat6(b3), &mat6(&(b1 * 9.0)), TOL, "b_G(3v) = 9 b_G(v)");
    assert!(b1.norm() > 1.0, "a random state has a sizeable b_G");
}

/// The recursion of the thesis's Fig. 4.3 / annex A.4 written literally (on the exact model with
/// two revolutes per 2-DoF joint): the child's İ^c is not carried to its parent and ᴳX_j* is
/// differentiated with S_j q̇_j instead of v_j.
fn thesis_literal_bias(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> Vector6<f64> {
    forward_kinematics_velocity(model, data, q, v).unwrap();
    let n = model.nbodies();
    let mut ic: Vec<Inertia> = model.bodies().iter().map(|b| b.inertia).collect();
    let mut icd = vec![Inertia::zero(); n];
    for (i, b) in model.bodies().iter().enumerate().rev() {
        if let Some(p) = b.parent {
            let vj = b
                .joint
                .joint_velocity(&v.as_slice()[b.idx_v..b.idx_v + b.joint.nv()]);
            let x = data.li_m_i[i];
            let moved = x.act_inertia(&ic[i]);
            ic[p] += moved;
            icd[p] += x.act_inertia(&ic[i].variation(&vj));
        }
    }
    let com = data.o_m_i[0].act_point(&ic[0].com());
    let mut bg = Force::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        let vj = b
            .joint
            .joint_velocity(&v.as_slice()[b.idx_v..b.idx_v + b.joint.nv()]);
        let rate = icd[i].mul_motion(&vj) + vj.cross_force(&ic[i].mul_motion(&vj));
        let x = data.o_m_i[i];
        bg += SE3::new(x.rotation, x.translation - com).act_force(&rate);
    }
    bg.to_vector()
}

#[test]
fn the_literal_thesis_recursion_is_not_exact() {
    // Documents why centroidal_dynamics departs from Fig. 4.3: on the humanoids the literal
    // recursion misses b_G by a large fraction, while the corrected one matches the reference.
    let mut u = Uniform::new(25);
    for model in [
        dynamics::sample_models::thesis_humanoid(),
        dynamics::sample_models::simple_humanoid(),
    ] {
        let mut data = Data::new(&model);
        let mut worst: f64 = 0.0;
        for _ in 0..5 {
            let (q, v, _) = random_state(&model, &mut u);
            let literal = thesis_literal_bias(&model, &mut data, &q, &v);
            let (_, bref) = centroidal_bias_reference(&model, &mut data, &q, &v).unwrap();
            worst = worst.max((literal - bref).norm() / bref.norm());
        }
        println!(
            "{}: literal Fig. 4.3 b_G relative error up to {worst:.3}",
            model.name()
        );
        assert!(
            worst > 1e-2,
            "{}: literal Fig. 4.3 error only {worst:.2e}",
            model.name()
        );
    }
}

#[test]
fn reference_needs_a_floating_base_and_inputs_are_checked() {
    let arm = fixed_base_arm();
    let mut data = Data::new(&arm);
    let q = DVector::zeros(arm.nq());
    let v = DVector::zeros(arm.nv());
    assert!(matches!(
        centroidal_bias_reference(&arm, &mut data, &q, &v),
        Err(ModelError::NotFloatingBase)
    ));
    // The O(N) algorithm works for fixed-base trees too and matches the finite difference.
    let mut u = Uniform::new(26);
    let (q, v, _) = random_state(&arm, &mut u);
    let (_, bg) = centroidal_dynamics(&arm, &mut data, &q, &v).unwrap();
    let bg = *bg;
    let mut qt = DVector::zeros(arm.nq());
    let eps = 1e-5;
    let mut hv = |t: f64, data: &mut Data| {
        integrate(&arm, &q, &v, t, &mut qt).unwrap();
        centroidal_momentum_matrix(&arm, data, &qt).unwrap() * &v
    };
    let fd = (hv(eps, &mut data) - hv(-eps, &mut data)) / (2.0 * eps);
    assert_close_v(bg.as_slice(), fd.as_slice(), 1e-6, "fixed base b_G vs FD");
    let humanoid = dynamics::sample_models::thesis_humanoid();
    let mut hd = Data::new(&humanoid);
    let short = DVector::zeros(3);
    assert!(matches!(
        centroidal_dynamics(&humanoid, &mut hd, &short, &short),
        Err(ModelError::Dimension { .. })
    ));
    assert!(matches!(
        centroidal_momentum_matrix(&humanoid, &mut data, &DVector::zeros(humanoid.nq())),
        Err(ModelError::DataMismatch(_))
    ));
    let _ = forward_kinematics(&humanoid, &mut hd, &dynamics::initial_posture(&humanoid));
}
