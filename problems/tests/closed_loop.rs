//! Closed-loop balance over short horizons: the chapter 3 and 4 controllers against the
//! contact simulator, failed solves, glued against unilateral feet, and the corpus of a run.
//! (The full-length runs belong to the benchmark, `hqpbench sim`, not to the tests.)

use std::cell::Cell;
use std::rc::Rc;

use dynamics::nalgebra::{DVector, Vector3};
use dynamics::sample_models::thesis_humanoid;
use dynamics::{com, forward_kinematics, Data};
use problems::control::*;
use problems::corpus::Problem;
use problems::wbc_qp::{build_wbc_qp, BalanceReferences, WbcQpParams};
use solvers::{
    solver_by_name, Qp, Settings, Solver, SolverError, SolverOutput, Status, ToleranceProfile,
    WarmStart,
};

fn run(
    name: &str,
    kind: ControllerKind,
    solver: &str,
    steps: usize,
    model_kind: ContactModelKind,
    edit: impl FnOnce(&mut Scenario),
) -> (Summary, Vec<TickRecord>) {
    let model = thesis_humanoid();
    let mut sc = scenario(name, &model).unwrap();
    edit(&mut sc);
    let settings = Settings {
        warm_start: true,
        ..Settings::default()
    };
    let mut controller = kind.make(&model, solver, settings).unwrap();
    let mut records = Vec::new();
    let summary = run_closed_loop(
        &model,
        &sc,
        controller.as_mut(),
        &RunOptions::new(steps, model_kind),
        &mut |r, _| {
            records.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    (summary, records)
}

#[test]
fn chapter_3_scenario_1_with_dr_ipm_stays_upright_over_a_short_horizon() {
    let (s, recs) = run(
        "ch3-1",
        ControllerKind::WbcQp,
        "dr-ipm",
        250,
        ContactModelKind::Unilateral,
        |_| {},
    );
    assert!(!s.fell, "{s:?}");
    assert_eq!(s.steps_run, 250);
    assert_eq!(s.failed_solves, 0, "{:?}", s.failure_statuses);
    assert!(s.max_com_error < 2e-3, "COM error {}", s.max_com_error);
    // The feet carry the robot: the normal forces add up to its weight.
    let weight = 80.0 * 9.81;
    let last = recs.last().unwrap();
    let total: f64 = last.normal_forces.iter().sum();
    assert!(
        (total - weight).abs() < 0.02 * weight,
        "normal forces {total} N"
    );
    assert_eq!(last.loaded_contacts, 8);
    assert!(s.solve_time_us.mean > 0.0 && s.tick_time_us.p99 >= s.solve_time_us.p99 * 0.5);
}

#[test]
fn a_push_moves_the_com_and_the_controller_recovers() {
    // ch3-1's push, moved to 20 ms so that it falls inside a short horizon.
    let (s, recs) = run(
        "ch3-1",
        ControllerKind::WbcQp,
        "clarabel",
        450,
        ContactModelKind::Unilateral,
        |sc| sc.pushes[0].start = 0.02,
    );
    assert!(!s.fell, "{s:?}");
    assert_eq!(
        recs.iter()
            .filter(|r| r.push[0] == 200.0 && r.push[2] == 100.0)
            .count(),
        80
    );
    let peak = recs
        .iter()
        .map(|r| r.com[0])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        peak > 2e-3,
        "the push should move the COM along +x (peak {peak})"
    );
    // The COM is on its way back at the end of the run: past its peak, moving towards −x.
    let last = recs.last().unwrap();
    assert!(
        last.com[0] < peak && last.momentum[3] < -0.1,
        "x {} (peak {peak}), momentum {}",
        last.com[0],
        last.momentum[3]
    );
    assert!(s.max_com_error < 0.1);
}

/// A solver that fails every other call (and otherwise is `inner`).
struct Flaky {
    inner: Box<dyn Solver>,
    calls: Rc<Cell<usize>>,
}

impl Solver for Flaky {
    fn name(&self) -> &'static str {
        "flaky"
    }
    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        self.inner.setup(qp, settings)
    }
    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        self.inner.update(qp)
    }
    fn warm_start(&mut self, start: &WarmStart) -> bool {
        self.inner.warm_start(start)
    }
    fn solve(&mut self, out: &mut SolverOutput) {
        let k = self.calls.get();
        self.calls.set(k + 1);
        self.inner.solve(out);
        if k % 2 == 1 {
            out.status = Some(Status::MaxIterations);
        }
    }
}

#[test]
fn a_failed_solve_keeps_the_last_torques_and_is_counted() {
    let model = thesis_humanoid();
    let sc = scenario("ch3-1", &model).unwrap();
    let calls = Rc::new(Cell::new(0));
    let flaky = Flaky {
        inner: solver_by_name("clarabel").unwrap(),
        calls: calls.clone(),
    };
    let mut controller = WbcQpController::with_solver(
        &model,
        Box::new(flaky),
        Settings::default(),
        WbcQpParams::default(),
    );
    let contacts = sc.contact_set(&model).unwrap();
    let refs = BalanceReferences::initial(&model).unwrap();
    let mut state = sc.initial.clone();
    let mut previous: Option<Vec<f64>> = None;
    for k in 0..6 {
        // A slightly different state every tick, so that the solutions differ.
        state.v[6] = 0.01 * k as f64;
        let r = controller
            .tick(&TickInput {
                state: &state,
                contacts: &contacts,
                refs: &refs,
                time: 0.0,
                keep_instance: false,
            })
            .unwrap();
        assert_eq!(r.failed, k % 2 == 1, "tick {k}");
        assert!(r.torques.iter().any(|t| t.abs() > 1.0));
        if let Some(p) = &previous {
            if r.failed {
                assert_eq!(r.torques, &p[..], "tick {k} keeps the last torques");
                assert!(r.planned_forces.is_empty());
            } else {
                assert_ne!(r.torques, &p[..], "tick {k} has new torques");
            }
        }
        previous = Some(r.torques.to_vec());
    }
    assert_eq!(calls.get(), 6);

    // In the loop, failures are counted and, all in a row, drop the robot: a solver given a
    // nanosecond never solves (it stops at its first check of the time limit, before any step;
    // one iteration is not enough any more: dr-ipm's crossover solves some ticks from it), the
    // torques stay at zero, and the robot falls like a passive one.
    let settings = Settings {
        time_limit: Some(std::time::Duration::from_nanos(1)),
        ..Settings::default()
    };
    let mut never = ControllerKind::WbcQp
        .make(&model, "dr-ipm", settings)
        .unwrap();
    let s = run_closed_loop(
        &model,
        &sc,
        never.as_mut(),
        &RunOptions::new(1500, ContactModelKind::Unilateral),
        &mut |_, _| Ok(()),
    )
    .unwrap();
    assert!(s.fell, "{s:?}");
    assert_eq!(s.fall_reason.as_deref(), Some("com-height"));
    assert_eq!(s.failed_solves, s.steps_run);
    assert_eq!(s.longest_failure_streak, s.steps_run);
    assert!(s.steps_run < 1500);
}

#[test]
fn feet_slip_on_unilateral_contacts_and_stay_glued_on_bilateral_ones() {
    // ch3-2: the platform starts at 0.4 m/s under a robot at rest.
    let (u, _) = run(
        "ch3-2",
        ControllerKind::WbcQp,
        "clarabel",
        60,
        ContactModelKind::Unilateral,
        |_| {},
    );
    let (b, brecs) = run(
        "ch3-2",
        ControllerKind::WbcQp,
        "clarabel",
        60,
        ContactModelKind::Bilateral,
        |_| {},
    );
    assert!(
        u.max_slip_speed > 0.2,
        "unilateral feet slip at the start ({})",
        u.max_slip_speed
    );
    assert_eq!(b.max_slip_speed, 0.0);
    assert!(
        b.max_penetration < 0.01,
        "glued points stay within 1 cm of their anchors ({})",
        b.max_penetration
    );
    assert_eq!(b.contact_model, "bilateral");
    assert!(brecs.iter().all(|r| r.contacts == 8));
}

#[test]
fn the_single_leg_start_balances_on_foot_1() {
    let model = thesis_humanoid();
    let q = single_leg_posture(&model, 0.05).unwrap();
    let q0 = dynamics::initial_posture(&model);
    let mut d = Data::new(&model);
    let c = *com(&model, &mut d, &q).unwrap();
    forward_kinematics(&model, &mut d, &q).unwrap();
    let (f1, f2) = (
        model.body_index("foot1").unwrap(),
        model.body_index("foot2").unwrap(),
    );
    let (p1, p2, pelvis) = (d.o_m_i[f1], d.o_m_i[f2], d.o_m_i[0]);
    let mut d0 = Data::new(&model);
    forward_kinematics(&model, &mut d0, &q0).unwrap();
    assert!(
        (p1.translation - d0.o_m_i[f1].translation).norm() < 1e-9,
        "foot 1 stays"
    );
    assert!(
        (p1.rotation - dynamics::nalgebra::Matrix3::identity()).norm() < 1e-9,
        "foot 1 flat"
    );
    assert!(
        (p2.rotation - dynamics::nalgebra::Matrix3::identity()).norm() < 1e-9,
        "foot 2 flat"
    );
    assert!(
        (p2.translation.y - d0.o_m_i[f2].translation.y - 0.05).abs() < 1e-9,
        "foot 2 lifted 5 cm"
    );
    assert!(
        (c.x - p1.translation.x).abs() < 1e-9 && (c.z - p1.translation.z).abs() < 1e-9,
        "COM over foot 1: {c:?}"
    );
    let tilt = pelvis.rotation[(1, 1)].acos().to_degrees();
    assert!(tilt < 15.0, "pelvis tilt {tilt}°");

    // ch4-1 starts from it on foot 1 alone and stays there.
    let (s, recs) = run(
        "ch4-1",
        ControllerKind::WbcHqp,
        "osqp",
        150,
        ContactModelKind::Unilateral,
        |_| {},
    );
    assert!(!s.fell, "{s:?}");
    assert!(s.max_com_error < 0.01, "COM error {}", s.max_com_error);
    let last = recs.last().unwrap();
    let foot2: f64 = last.normal_forces[4..].iter().sum();
    let foot1: f64 = last.normal_forces[..4].iter().sum();
    assert_eq!(foot2, 0.0, "foot 2 stays in the air");
    assert!(
        (foot1 - 80.0 * 9.81).abs() < 0.05 * 80.0 * 9.81,
        "foot 1 carries {foot1} N"
    );
}

#[test]
fn the_corpus_of_a_run_holds_the_instances_met_with_their_states() {
    let model = thesis_humanoid();
    let sc = scenario("ch3-0", &model).unwrap();
    let mut controller = ControllerKind::WbcQp
        .make(&model, "clarabel", Settings::default())
        .unwrap();
    let (insts, summary) = corpus_from_sim(
        &model,
        &sc,
        controller.as_mut(),
        10,
        &RunOptions::new(25, ContactModelKind::Unilateral),
    )
    .unwrap();
    assert_eq!(summary.steps_run, 25);
    assert_eq!(insts.len(), 3);
    for (inst, tick) in insts.iter().zip([0, 10, 20]) {
        assert_eq!(inst.class, "trajectory");
        assert_eq!(inst.scenario, "ch3-0");
        assert!((inst.time - tick as f64 * 1e-3).abs() < 1e-12);
        assert_eq!(inst.parameters["tick"], tick as f64);
        assert!(!inst.properties.is_empty());
        // The instance is the one the controller builds at the stored state.
        let state = inst.state.clone().unwrap();
        let mut d = Data::new(&model);
        let c0 = *com(&model, &mut d, &DVector::from_column_slice(&sc.initial.q)).unwrap();
        let refs = BalanceReferences {
            com: c0 + Vector3::new(0.0, 0.04, 0.0),
            posture: sc.posture.clone(),
            contact_accelerations: Vec::new(),
        };
        let w = build_wbc_qp(
            &model,
            &mut d,
            &state,
            &sc.contact_set(&model).unwrap(),
            &refs,
            &WbcQpParams::default(),
        )
        .unwrap();
        assert_eq!(inst.problem, Problem::Qp(w.qp), "tick {tick}");
    }
    // The robot moved between the stored ticks (ch3-0 raises the arms).
    assert_ne!(insts[0].state, insts[2].state);
    let mut again = ControllerKind::WbcQp
        .make(&model, "clarabel", Settings::default())
        .unwrap();
    assert!(corpus_from_sim(
        &model,
        &sc,
        again.as_mut(),
        0,
        &RunOptions::new(5, ContactModelKind::Unilateral)
    )
    .is_err());
}

#[test]
fn residual_acceptance_uses_unsolved_points_whose_residuals_are_small() {
    // ch3-0's first ticks at the high profile (absolute 1e-9, no relative part): dr-ipm stops
    // with "stalled" on the elastic QP (objective ~2e7, the slacks of the raised-arms posture
    // active) although its point is accurate to 1e-6. (Its default profile is relative and
    // solves these.)
    let model = thesis_humanoid();
    let sc = scenario("ch3-0", &model).unwrap();
    let high = Settings::for_profile(ToleranceProfile::High);
    let mut strict = ControllerKind::WbcQp
        .make(&model, "dr-ipm", high.clone())
        .unwrap();
    let opts = RunOptions::new(20, ContactModelKind::Unilateral);
    let s = run_closed_loop(&model, &sc, strict.as_mut(), &opts, &mut |_, _| Ok(())).unwrap();
    assert!(s.failed_solves >= 15, "{s:?}");
    assert_eq!(s.accepted_unsolved, 0);
    let mut lenient = ControllerKind::WbcQp
        .make(&model, "dr-ipm", high.clone())
        .unwrap();
    let mut opts = opts.clone();
    opts.acceptance = Acceptance::Residuals(1e-6);
    let l = run_closed_loop(&model, &sc, lenient.as_mut(), &opts, &mut |_, _| Ok(())).unwrap();
    assert_eq!(l.failed_solves, 0, "{l:?}");
    assert!(l.accepted_unsolved >= 15, "{l:?}");
    assert_eq!(l.acceptance, "residuals 1e-6");
    // The cascade hands back no point of a failed level: the HQP controller refuses.
    let mut hqp = ControllerKind::WbcHqp.make(&model, "dr-ipm", high).unwrap();
    assert!(run_closed_loop(&model, &sc, hqp.as_mut(), &opts, &mut |_, _| Ok(())).is_err());
}
