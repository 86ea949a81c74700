//! The balance families on the thesis humanoid: dimensions, structure, and the physics of
//! their solutions.

use dynamics::nalgebra::{DMatrix, DVector, Vector3};
use dynamics::{crba, nonlinear_effects, sample_models, Data};
use problems::wbc_hqp::{build_wbc_hqp, torques_from_solution, WbcHqpParams, WBC_HQP_LEVELS};
use problems::wbc_qp::{build_wbc_qp, BalanceReferences, WbcQpParams};
use problems::{ContactSet, Feet, RobotState};
use solvers::hqp::HqpCascade;
use solvers::{solve_once, solver_by_name, Settings, Status, ToleranceProfile};

#[test]
fn wbc_qp_has_the_thesis_dimensions() {
    let model = sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let contacts = ContactSet::flat(&model, Feet::Both, 0.8).unwrap();
    let refs = BalanceReferences::initial(&model).unwrap();
    let w = build_wbc_qp(
        &model,
        &mut data,
        &RobotState::initial(&model),
        &contacts,
        &refs,
        &WbcQpParams::default(),
    )
    .unwrap();
    assert_eq!(w.layout.n_core, 98);
    assert_eq!(w.layout.task_rows, [48, 24, 6, 18]);
    assert_eq!(w.qp.n(), 354);
    assert_eq!(w.qp.n_eq(), 96);
    let bounds = w.qp.lb().iter().filter(|v| v.is_finite()).count();
    assert_eq!(w.qp.n_ineq() + bounds, 288);
    // Structure: the contact-acceleration task has 24 rows (4 points per rigid foot) but rank
    // 11, not 12: each foot moves rigidly (6 dof), and the legs have no yaw joint, so both feet
    // share the base's yaw. A foot's rows do not touch the other leg's joints.
    let p = problems::task_properties("contacts", &w.tasks[1].1);
    assert_eq!(p.rank, 11);
    assert_eq!(p.rank_deficiency, 13);
    let a2 = &w.tasks[1].1;
    // Foot 1's rows (0..12) have no entry in leg 2's columns (velocity indices 11..16).
    assert!(a2
        .iter()
        .all(|(r, c, _)| !(r < 12 && (11..16).contains(&c))));
    // Single support: 4 contacts.
    let one = ContactSet::flat(&model, Feet::Foot1, 0.8).unwrap();
    let w1 = build_wbc_qp(
        &model,
        &mut data,
        &RobotState::initial(&model),
        &one,
        &refs,
        &WbcQpParams::default(),
    )
    .unwrap();
    assert_eq!(w1.layout.n_core, 24 + 18 + 12 + 16);
}

#[test]
fn the_solved_wbc_qp_obeys_the_dynamics_and_the_friction_pyramid() {
    let model = sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let contacts = ContactSet::flat(&model, Feet::Both, 0.8).unwrap();
    let refs = BalanceReferences::initial(&model).unwrap();
    let state = RobotState::initial(&model);
    let w = build_wbc_qp(
        &model,
        &mut data,
        &state,
        &contacts,
        &refs,
        &WbcQpParams::default(),
    )
    .unwrap();
    for solver in ["dr-ipm", "clarabel"] {
        let s = solve_once(
            solver_by_name(solver).unwrap(),
            &w.qp,
            &Settings::for_profile(ToleranceProfile::High),
        )
        .unwrap();
        assert_eq!(s.status, Status::Solved, "{solver}");
        let l = &w.layout;
        let qdd = DVector::from_column_slice(l.accelerations(&s.x));
        let tau = l.torques(&s.x);
        let lambda = l.forces(&s.x);
        let m = crba(&model, &mut data, &state.q).unwrap().clone();
        let h = nonlinear_effects(&model, &mut data, &state.q, &state.v)
            .unwrap()
            .clone();
        dynamics::contact_kinematics(&model, &mut data, &state.q, &state.v).unwrap();
        let j: DMatrix<f64> = data.contact_jacobian.clone();
        let mut rhs = j.transpose() * DVector::from_column_slice(lambda);
        for i in 0..tau.len() {
            rhs[6 + i] += tau[i];
        }
        let residual = (&m * &qdd + &h - rhs).amax();
        assert!(residual < 1e-6, "{solver}: dynamics residual {residual}");
        for (c, contact) in contacts.contacts.iter().enumerate() {
            let f = Vector3::new(lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]);
            assert!(contact.in_pyramid(&f, 1e-8), "{solver}: force {c} = {f:?}");
        }
        // Standing still: the feet carry the weight.
        let fy: f64 = (0..8).map(|c| lambda[3 * c + 1]).sum();
        assert!(
            (fy - model.mass() * 9.81).abs() < 1.0,
            "{solver}: vertical force {fy}"
        );
    }
}

#[test]
fn wbc_hqp_solutions_give_consistent_torques() {
    let model = sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let contacts = ContactSet::flat(&model, Feet::Both, 0.6).unwrap();
    let refs = BalanceReferences::initial(&model).unwrap();
    let state = RobotState::initial(&model);
    let w = build_wbc_hqp(
        &model,
        &mut data,
        &state,
        &contacts,
        &refs,
        &WbcHqpParams::default(),
    )
    .unwrap();
    assert_eq!(w.hqp.n(), 24 + 24);
    let names: Vec<&str> = w.hqp.levels().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, WBC_HQP_LEVELS);
    assert_eq!(w.hqp.hard_h().len(), 32);
    let sol = HqpCascade::new("dr-ipm", Settings::for_profile(ToleranceProfile::High))
        .unwrap()
        .solve(&w.hqp);
    assert_eq!(sol.status, Status::Solved, "{:?}", sol.levels);
    // Levels 1 and 2 are met exactly at the nominal posture.
    assert!(
        sol.levels[0].violation < 1e-10 && sol.levels[1].violation < 1e-10,
        "{:?}",
        sol.levels
    );
    let (tau, base) = torques_from_solution(&model, &mut data, &state, &contacts, &sol.x).unwrap();
    assert_eq!(tau.len(), 18);
    // The unactuated base needs no wrench: the centroidal dynamics were met.
    assert!(base.iter().all(|v| v.abs() < 1e-5), "base wrench {base:?}");
}

#[test]
fn the_optional_pelvis_task_turns_a_tilted_base_back_to_upright() {
    let model = sample_models::thesis_humanoid();
    let mut data = Data::new(&model);
    let contacts = ContactSet::flat(&model, Feet::Both, 0.6).unwrap();
    let refs = BalanceReferences::initial(&model).unwrap();
    let mut state = RobotState::initial(&model);
    let params = WbcHqpParams {
        kp_base: 10.0,
        ..Default::default()
    };
    let rows = |state: &RobotState, data: &mut Data, params: &WbcHqpParams| {
        let w = build_wbc_hqp(&model, data, state, &contacts, &refs, params).unwrap();
        let l = &w.hqp.levels()[3];
        (l.a.nrows(), l.b.clone())
    };
    // Off by default (the thesis's posture acts on the 18 joints only).
    assert_eq!(rows(&state, &mut data, &WbcHqpParams::default()).0, 18);
    // Upright and at rest: three more rows, asking for no angular acceleration.
    let (n, b) = rows(&state, &mut data, &params);
    assert_eq!(n, 21);
    assert!(b[18..].iter().all(|v| v.abs() < 1e-12), "{:?}", &b[18..]);
    // The pelvis pitched by +0.2 rad about its x axis (quaternion w, x, y, z): the task asks
    // for k·(−0.2) about x, with the base turning at ω = 0.1 rad/s about x: −2√k·0.1 more.
    let half: f64 = 0.1;
    state.q[3] = half.cos();
    state.q[4] = half.sin();
    state.q[5] = 0.0;
    state.q[6] = 0.0;
    state.v[0] = 0.1;
    let (_, b) = rows(&state, &mut data, &params);
    let expected = -10.0 * 0.2 - 2.0 * 10f64.sqrt() * 0.1;
    assert!(
        (b[18] - expected).abs() < 1e-12,
        "{} against {expected}",
        b[18]
    );
    assert!(b[19].abs() < 1e-12 && b[20].abs() < 1e-12);
}
