//! The chapter 5 planner: the gait's forces, the COM's arrival, the hierarchy of the kinematic
//! plan, and independence from the solver.

use problems::planner::{plan, PlanResult, PlanScenario, PlannerSettings};

fn run(scenario: &str, horizon: usize, solver: &str, outer: usize) -> (PlanScenario, PlanResult) {
    let sc = PlanScenario::by_name(scenario, horizon).unwrap();
    let settings = PlannerSettings {
        solver: solver.into(),
        max_outer: outer,
        ..PlannerSettings::default()
    };
    let r = plan(&sc, &settings, None).unwrap();
    (sc, r)
}

#[test]
fn forces_alternate_with_the_weight_and_the_com_arrives() {
    let (sc, r) = run("ch5-1", 40, "dr-ipm", 3);
    assert_eq!(r.points.len(), 40);
    let mut total = 0.0;
    let mut phase: Vec<f64> = Vec::new();
    let mut means = Vec::new();
    for (k, p) in r.points.iter().enumerate().skip(1) {
        let (stance, swing) = if p.stance[0] { (0, 1) } else { (1, 0) };
        assert!(
            p.forces[swing].norm() < 1e-6,
            "point {k}: the swing foot pushes {:?}",
            p.forces[swing]
        );
        assert!(
            p.forces[stance].y > -1e-9,
            "point {k}: the stance foot pulls"
        );
        total += p.forces[stance].y;
        phase.push(p.forces[stance].y);
        if k % sc.period == sc.period - 1 {
            means.push(phase.iter().sum::<f64>() / phase.len() as f64);
            phase.clear();
        }
    }
    // Single support carries the weight: ≈ 1 per phase, 1 on average (impulse balance).
    assert!(means.iter().all(|m| (0.5..1.6).contains(m)), "{means:?}");
    let mean = total / 39.0;
    assert!((mean - 1.0).abs() < 0.05, "mean normal force {mean}");
    assert!(
        r.final_com_error < 1e-6 && r.final_velocity_error < 1e-6,
        "{} {}",
        r.final_com_error,
        r.final_velocity_error
    );
    let last = r.points.last().unwrap();
    assert!((last.com_velocity - sc.params.com_final.1).norm() < 1e-6);
}

#[test]
fn the_kinematic_plan_meets_the_feet_first_and_the_com_before_the_posture() {
    let (_, r) = run("ch5-3", 30, "dr-ipm", 2);
    // Contact positions to 1e-6 at every point.
    assert!(r.max_contact_error < 1e-6, "{}", r.max_contact_error);
    for p in &r.points {
        assert!(p.contact_error < 1e-6);
    }
    // The COM target conflicts with the posture target (the initial joint angles, which do not
    // walk): the COM level is met (its velocity-level slack, biased by the Tikhonov term, is
    // below 1e-4 m/s, i.e. 1e-6 m per point), the posture level is not (by tens of rad/s).
    assert!(r.max_level_slacks[1] < 1e-4, "{:?}", r.max_level_slacks);
    assert!(r.max_level_slacks[3] > 1.0, "{:?}", r.max_level_slacks);
    assert!(
        r.max_com_tracking_error < 1e-6,
        "{}",
        r.max_com_tracking_error
    );
}

#[test]
fn the_plan_does_not_depend_on_the_solver() {
    let (_, a) = run("ch5-2", 20, "dr-ipm", 2);
    for solver in ["clarabel", "active-set-primal"] {
        let (_, b) = run("ch5-2", 20, solver, 2);
        assert_eq!(a.outer.len(), b.outer.len(), "{solver}");
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!(
                (p.kinematic_com - q.kinematic_com).norm() < 1e-5,
                "{solver}: COM at t = {}",
                p.t
            );
            for j in 0..2 {
                assert!(
                    (p.forces[j] - q.forces[j]).norm() < 5e-3,
                    "{solver}: force at t = {}",
                    p.t
                );
            }
            let dq =
                p.q.iter()
                    .zip(&q.q)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            assert!(
                dq < 1e-3,
                "{solver}: configuration at t = {} differs by {dq}",
                p.t
            );
        }
    }
}

#[test]
fn bad_planner_input_is_an_error() {
    assert!(PlanScenario::by_name("ch5-9", 80).is_err());
    assert!(PlanScenario::by_name("ch5-1", 5).is_err());
    let sc = PlanScenario::by_name("ch5-1", 20).unwrap();
    let settings = PlannerSettings {
        solver: "nope".into(),
        ..PlannerSettings::default()
    };
    assert!(plan(&sc, &settings, None).is_err());
}
