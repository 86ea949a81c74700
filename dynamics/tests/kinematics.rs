//! Kinematics: point and frame Jacobians against velocities and finite differences, J̇q̇ against
//! finite differences of J q̇, the COM Jacobian, and integration on the manifold.

mod common;

use common::*;
use dynamics::{
    centroidal_momentum_matrix, com, com_jacobian, com_velocity, contact_kinematics, difference,
    forward_kinematics, forward_kinematics_velocity, frame_bias_acceleration, frame_jacobian,
    frame_velocity, integrate, point_bias_acceleration, point_jacobian, point_position,
    point_velocity, Data, Model, ReferenceFrame,
};
use nalgebra::{DMatrix, DVector, Vector3};

const TOL: f64 = 1e-9;
const FRAMES: [ReferenceFrame; 3] = [
    ReferenceFrame::Local,
    ReferenceFrame::LocalWorldAligned,
    ReferenceFrame::World,
];

/// A few (body, point) pairs spread over the tree.
fn sample_points(model: &Model, u: &mut Uniform) -> Vec<(usize, Vector3<f64>)> {
    let n = model.nbodies();
    let mut pts: Vec<(usize, Vector3<f64>)> = model
        .contact_points()
        .iter()
        .map(|c| (c.body, c.position))
        .collect();
    for b in [0, n / 3, n / 2, n - 1] {
        pts.push((b, u.vector3() * 0.3));
    }
    pts
}

#[test]
fn point_jacobians_give_point_velocities_and_position_derivatives() {
    let mut u = Uniform::new(31);
    for model in all_models() {
        let mut data = Data::new(&model);
        let mut j = DMatrix::zeros(3, model.nv());
        let mut qt = DVector::zeros(model.nq());
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut u);
            for (body, p) in sample_points(&model, &mut u) {
                forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
                point_jacobian(&model, &data, body, &p, &mut j).unwrap();
                let jv = &j * &v;
                let pv = point_velocity(&model, &data, body, &p).unwrap();
                assert_close_v(jv.as_slice(), pv.as_slice(), TOL, "J v = point velocity");
                let eps = 1e-6;
                let mut pos = |t: f64| {
                    integrate(&model, &q, &v, t, &mut qt).unwrap();
                    forward_kinematics(&model, &mut data, &qt).unwrap();
                    point_position(&model, &data, body, &p).unwrap()
                };
                let fd = (pos(eps) - pos(-eps)) / (2.0 * eps);
                assert_close_v(fd.as_slice(), pv.as_slice(), 1e-7, "d/dt position");
            }
        }
    }
}

#[test]
fn point_bias_matches_finite_difference_of_jacobian_times_velocity() {
    let mut u = Uniform::new(32);
    for model in all_models() {
        let mut data = Data::new(&model);
        let mut j = DMatrix::zeros(3, model.nv());
        let mut qt = DVector::zeros(model.nq());
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut u);
            for (body, p) in sample_points(&model, &mut u) {
                forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
                let bias = point_bias_acceleration(&model, &data, body, &p).unwrap();
                let eps = 1e-5;
                let mut jv = |t: f64| {
                    integrate(&model, &q, &v, t, &mut qt).unwrap();
                    forward_kinematics(&model, &mut data, &qt).unwrap();
                    point_jacobian(&model, &data, body, &p, &mut j).unwrap();
                    &j * &v
                };
                let fd = (jv(eps) - jv(-eps)) / (2.0 * eps);
                assert_close_v(bias.as_slice(), fd.as_slice(), 1e-6, "J̇q̇ of a point");
            }
        }
    }
}

#[test]
fn frame_jacobians_and_biases_in_every_reference_frame() {
    let mut u = Uniform::new(33);
    for model in all_models() {
        let mut data = Data::new(&model);
        let mut j = DMatrix::zeros(6, model.nv());
        let mut qt = DVector::zeros(model.nq());
        let (q, v, _) = random_state(&model, &mut u);
        for body in [0, model.nbodies() / 2, model.nbodies() - 1] {
            for frame in FRAMES {
                forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
                frame_jacobian(&model, &data, body, frame, &mut j).unwrap();
                let vel = frame_velocity(&model, &data, body, frame).unwrap();
                let bias = frame_bias_acceleration(&model, &data, body, frame).unwrap();
                let jv = &j * &v;
                assert_close_v(
                    jv.as_slice(),
                    vel.to_vector().as_slice(),
                    TOL,
                    "J v = frame velocity",
                );
                let eps = 1e-5;
                let mut jvt = |t: f64| {
                    integrate(&model, &q, &v, t, &mut qt).unwrap();
                    forward_kinematics(&model, &mut data, &qt).unwrap();
                    frame_jacobian(&model, &data, body, frame, &mut j).unwrap();
                    &j * &v
                };
                let fd = (jvt(eps) - jvt(-eps)) / (2.0 * eps);
                assert_close_v(bias.to_vector().as_slice(), fd.as_slice(), 1e-6, "frame J̇q̇");
            }
        }
    }
}

#[test]
fn com_jacobian_matches_finite_differences_and_the_centroidal_matrix() {
    let mut u = Uniform::new(34);
    for model in all_models() {
        let mut data = Data::new(&model);
        let mut qt = DVector::zeros(model.nq());
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut u);
            let jc = com_jacobian(&model, &mut data, &q).unwrap().clone();
            let c0 = data.com;
            assert_close_v(
                com(&model, &mut data, &q).unwrap().as_slice(),
                c0.as_slice(),
                TOL,
                "com",
            );
            // Column k: derivative of the COM along the k-th velocity coordinate.
            let mut fd = DMatrix::zeros(3, model.nv());
            let eps = 1e-6;
            for k in 0..model.nv() {
                let mut e = DVector::zeros(model.nv());
                e[k] = 1.0;
                integrate(&model, &q, &e, eps, &mut qt).unwrap();
                let cp = *com(&model, &mut data, &qt).unwrap();
                integrate(&model, &q, &e, -eps, &mut qt).unwrap();
                let cm = *com(&model, &mut data, &qt).unwrap();
                fd.set_column(k, &((cp - cm) / (2.0 * eps)));
            }
            assert_close(&jc, &fd, 1e-7, "COM Jacobian vs finite differences");
            let cdot = *com_velocity(&model, &mut data, &q, &v).unwrap();
            let jv = &jc * &v;
            assert_close_v(jv.as_slice(), cdot.as_slice(), TOL, "J_com v = ċ");
            let ag = centroidal_momentum_matrix(&model, &mut data, &q).unwrap();
            let lin = ag.rows(3, 3) / model.mass();
            assert_close(&lin.into_owned(), &jc, TOL, "A_G linear rows = m J_com");
        }
    }
}

#[test]
fn contact_kinematics_stacks_the_point_quantities() {
    let mut u = Uniform::new(35);
    let model = dynamics::sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let (q, v, _) = random_state(&model, &mut u);
    contact_kinematics(&model, &mut data, &q, &v).unwrap();
    let stacked = data.contact_jacobian.clone();
    let bias = data.contact_bias.clone();
    assert_eq!(stacked.shape(), (24, model.nv()));
    let mut j = DMatrix::zeros(3, model.nv());
    for (c, cp) in model.contact_points().iter().enumerate() {
        point_jacobian(&model, &data, cp.body, &cp.position, &mut j).unwrap();
        assert_eq!(stacked.rows(3 * c, 3), j);
        let b = point_bias_acceleration(&model, &data, cp.body, &cp.position).unwrap();
        assert_eq!(bias.rows(3 * c, 3), b);
        let p = point_position(&model, &data, cp.body, &cp.position).unwrap();
        assert_eq!(data.contact_positions[c], p);
    }
    // A rigid foot: the four points of one foot give 12 rows of rank 6.
    let foot = stacked.rows(0, 12).into_owned();
    let sv = foot.singular_values();
    let rank = sv.iter().filter(|s| **s > 1e-9 * sv.max()).count();
    assert_eq!(rank, 6);
}

#[test]
fn integrate_and_difference_are_inverse() {
    let mut u = Uniform::new(36);
    for model in all_models() {
        let mut q1 = DVector::zeros(model.nq());
        let mut back = DVector::zeros(model.nv());
        for _ in 0..5 {
            let (q, v, _) = random_state(&model, &mut u);
            integrate(&model, &q, &v, 0.3, &mut q1).unwrap();
            difference(&model, &q, &q1, &mut back).unwrap();
            assert_close_v(
                back.as_slice(),
                (&v * 0.3).as_slice(),
                1e-12,
                "q1 ⊖ q0 = v dt",
            );
            dynamics::validate_configuration(&model, &q1).unwrap();
            // Two half steps equal one step (constant body twist).
            let mut qa = DVector::zeros(model.nq());
            let mut qb = DVector::zeros(model.nq());
            integrate(&model, &q, &v, 0.15, &mut qa).unwrap();
            integrate(&model, &qa, &v, 0.15, &mut qb).unwrap();
            difference(&model, &q1, &qb, &mut back).unwrap();
            assert!(back.amax() < 1e-12);
        }
    }
}

#[test]
fn free_flyer_velocity_is_the_base_twist_in_base_coordinates() {
    // DESIGN.md's convention: v[0..3] is ω and v[3..6] the origin velocity, both in base axes.
    let model = dynamics::sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let mut u = Uniform::new(37);
    let (q, v, _) = random_state(&model, &mut u);
    forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
    let r = data.o_m_i[0].rotation;
    let w = frame_velocity(&model, &data, 0, ReferenceFrame::LocalWorldAligned).unwrap();
    let expect_w = r * Vector3::new(v[0], v[1], v[2]);
    let expect_v = r * Vector3::new(v[3], v[4], v[5]);
    assert!((w.angular - expect_w).norm() < 1e-14);
    assert!((w.linear - expect_v).norm() < 1e-14);
    // And the world velocity of the base origin is the derivative of q[0..3].
    let mut qt = DVector::zeros(model.nq());
    let eps = 1e-6;
    integrate(&model, &q, &v, eps, &mut qt).unwrap();
    let p1 = Vector3::new(qt[0], qt[1], qt[2]);
    integrate(&model, &q, &v, -eps, &mut qt).unwrap();
    let p0 = Vector3::new(qt[0], qt[1], qt[2]);
    assert!(((p1 - p0) / (2.0 * eps) - expect_v).norm() < 1e-8);
}
