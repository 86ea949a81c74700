//! The planning families: (P1)'s dimensions and the physics of its solution, and the kinematic
//! HQP of one planning point.

use dynamics::nalgebra::Vector3;
use dynamics::{sample_models, Data};
use problems::plan_hqp::{build_plan_hqp, PlanHqpParams, PlanHqpTargets, PLAN_HQP_LEVELS};
use problems::plan_qp::{
    build_plan_qp, offsets, Gait, PlanQp, PlanQpParams, PlanTargets, VARS_PER_POINT,
};
use solvers::hqp::HqpCascade;
use solvers::{solve_once, solver_by_name, Settings, Status, ToleranceProfile};

fn scenario1(n: usize) -> PlanQpParams {
    PlanQpParams {
        dt: 1.0 / 80.0,
        mass: 67.5,
        gravity: Vector3::new(0.0, -9.81, 0.0),
        mu: 0.8,
        com_initial: (Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0)),
        com_final: (
            Vector3::new(0.0, 0.0, 2.0 * (n - 1) as f64 / 80.0),
            Vector3::new(0.0, 0.0, 2.0),
        ),
        com_height: 0.9,
        foot_offsets: [-0.2, 0.2],
        force_regularization: problems::plan_qp::DEFAULT_FORCE_REGULARIZATION,
    }
}

#[test]
fn plan_qp_has_29_variables_per_point_and_walks() {
    let n = 80;
    let params = scenario1(n);
    let gait = Gait::alternating(n, 10);
    let targets = PlanTargets::initial(&params, &gait);
    let plan = build_plan_qp(&params, &gait, &targets).unwrap();
    assert_eq!(plan.qp.n(), 29 * n);
    assert_eq!(VARS_PER_POINT, 29);
    for solver in ["dr-ipm", "clarabel"] {
        let s = solve_once(
            solver_by_name(solver).unwrap(),
            &plan.qp,
            &Settings::for_profile(ToleranceProfile::Mid),
        )
        .unwrap();
        assert_eq!(s.status, Status::Solved, "{solver}: {:?}", s.message);
        // Point 0's forces are free in (P1): r̈[1] enters no integration step.
        let mut sum = 0.0;
        for k in 1..n {
            let f1 = PlanQp::block(&s.x, k, offsets::FORCES);
            let f2 = Vector3::new(
                s.x[PlanQp::index(k, offsets::FORCES, 3)],
                s.x[PlanQp::index(k, offsets::FORCES, 4)],
                s.x[PlanQp::index(k, offsets::FORCES, 5)],
            );
            let (stance, swing) = if gait.stance[k][0] {
                (f1, f2)
            } else {
                (f2, f1)
            };
            // Single support: the stance foot carries the weight (normalised ≈ 1), the swing
            // foot nothing.
            // Single support: the stance foot pushes (0 ≤ normal force ≤ 3 weights), the swing
            // foot not at all.
            assert!(
                (-1e-6..3.0).contains(&stance.y),
                "{solver}: point {k} stance normal force {}",
                stance.y
            );
            assert!(
                swing.norm() < 1e-6,
                "{solver}: point {k} swing force {swing:?}"
            );
            sum += stance.y;
        }
        // Impulse balance: the COM starts and ends at the same height and vertical speed, so the
        // mean normal force is the weight (normalised: 1).
        let mean = sum / (n - 1) as f64;
        assert!(
            (mean - 1.0).abs() < 0.05,
            "{solver}: mean normal force {mean}"
        );
        let r_end = PlanQp::block(&s.x, n - 1, offsets::COM);
        let v_end = PlanQp::block(&s.x, n - 1, offsets::COM_VELOCITY);
        assert!(
            (r_end - params.com_final.0).norm() < 1e-6,
            "{solver}: {r_end:?}"
        );
        assert!(
            (v_end - params.com_final.1).norm() < 1e-6,
            "{solver}: {v_end:?}"
        );
    }
}

#[test]
fn plan_qp_rejects_bad_input() {
    let params = scenario1(10);
    let gait = Gait::alternating(10, 5);
    let mut targets = PlanTargets::initial(&params, &gait);
    targets.com[3].x = f64::NAN;
    assert!(build_plan_qp(&params, &gait, &targets).is_err());
    let targets = PlanTargets::initial(&params, &Gait::alternating(9, 5));
    assert!(build_plan_qp(&params, &gait, &targets).is_err());
    let mut p = params.clone();
    p.dt = 0.0;
    assert!(build_plan_qp(&p, &gait, &PlanTargets::initial(&params, &gait)).is_err());
}

#[test]
fn plan_hqp_meets_the_contact_positions_first() {
    let model = sample_models::thesis_humanoid_noarms();
    let mut data = Data::new(&model);
    let q = dynamics::initial_posture(&model);
    let feet: Vec<(usize, Vector3<f64>)> = model
        .contact_points()
        .iter()
        .enumerate()
        .map(|(i, cp)| {
            dynamics::forward_kinematics(&model, &mut data, &q).unwrap();
            let p = data.o_m_i[cp.body].act_point(&cp.position);
            // Move foot 2 forward by 5 cm, keep foot 1.
            (
                i,
                if cp.name.starts_with("foot2") {
                    p + Vector3::new(0.0, 0.0, 0.05)
                } else {
                    p
                },
            )
        })
        .collect();
    dynamics::com(&model, &mut data, &q).unwrap();
    let targets = PlanHqpTargets {
        feet,
        // A COM target ahead, while the posture target is the current configuration: the two
        // conflict (the posture level asks for q̇ = 0), and the COM must win.
        com: data.com + Vector3::new(0.0, 0.0, 0.1),
        momentum: Vector3::zeros(),
        posture: q.as_slice().to_vec(),
    };
    let hqp = build_plan_hqp(
        &model,
        &mut data,
        q.as_slice(),
        &targets,
        &PlanHqpParams { gain: 1.0 },
    )
    .unwrap();
    let names: Vec<&str> = hqp.levels().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, PLAN_HQP_LEVELS);
    for solver in ["dr-ipm", "clarabel"] {
        let sol = HqpCascade::new(solver, Settings::for_profile(ToleranceProfile::High))
            .unwrap()
            .solve(&hqp);
        assert_eq!(sol.status, Status::Solved, "{solver}");
        // The contact level is met (to first order: one velocity step) exactly.
        assert!(
            sol.levels[0].eq_slack_norm < 1e-6,
            "{solver}: {:?}",
            sol.levels[0]
        );
        // The COM level is met too; the posture level is not.
        assert!(
            sol.levels[1].eq_slack_norm < 1e-6,
            "{solver}: {:?}",
            sol.levels[1]
        );
        assert!(
            sol.levels[3].eq_slack_norm > 1e-3,
            "{solver}: {:?}",
            sol.levels[3]
        );
    }
}
