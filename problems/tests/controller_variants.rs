//! The chapter 4 controller's variants in closed loop (issue 14): on ch4-2 — single-leg stance on
//! a platform moving ±0.4 m/s along x — the thesis's controller (COM target fixed in the world)
//! falls at about 3 s with no failed solve (the target leaves the support: the controller plans
//! the fall), while the capture-point reference, which plans the COM with the platform's known
//! motion and keeps the centre of pressure inside the support, stands through it. Both with the
//! null-space HQP method, unilateral contacts; 3.5 s simulated (the full run, 16 s, is the
//! benchmark's: `hqpbench sim --scenario ch4-2 --com-reference capture`).

use dynamics::sample_models::thesis_humanoid;
use problems::control::*;
use problems::wbc_hqp::WbcHqpParams;
use solvers::hqp::HqpCascade;
use solvers::Settings;

fn run_ch4_2(reference: ComReference, steps: usize) -> Summary {
    let model = thesis_humanoid();
    let mut sc = scenario("ch4-2", &model).unwrap();
    sc.com_reference = reference;
    let cascade = HqpCascade::new("hqp-ns", Settings::default()).unwrap();
    let mut controller = WbcHqpController::with_cascade(&model, cascade, WbcHqpParams::default());
    run_closed_loop(
        &model,
        &sc,
        &mut controller,
        &RunOptions::new(steps, ContactModelKind::Unilateral),
        &mut |_, _| Ok(()),
    )
    .unwrap()
}

#[test]
fn on_a_moving_platform_the_capture_reference_stands_where_the_thesis_target_falls() {
    let thesis = run_ch4_2(ComReference::World, 3500);
    assert!(thesis.fell, "the world-fixed target: {thesis:?}");
    assert_eq!(
        thesis.failed_solves, 0,
        "the fall is the controller's, not the solver's"
    );
    let capture = run_ch4_2(ComReference::Capture, 3500);
    assert!(!capture.fell, "capture reference: {capture:?}");
    assert_eq!(capture.steps_run, 3500);
    assert_eq!(capture.failed_solves, 0);
    assert!(
        capture.max_com_error < 0.1,
        "COM error {}",
        capture.max_com_error
    );
}

/// ch4-4 on the thesis's glued feet (both feet on platforms inclined ±20° moving oppositely,
/// a push): the thesis's controller falls at about 3.3 s with no failed solve, the chapter 4
/// controller with every variant together (capture reference, pelvis task, angular-momentum
/// damping, CoP rows, six rows per foot) stands through the same 3.5 s — as in
/// reports/sim/glued, whose full runs (16 s) stand with dr-ipm, Clarabel and active-set-dual.
#[test]
fn on_glued_feet_ch4_4_stands_with_the_variants_where_the_thesis_controller_falls() {
    use problems::wbc_hqp::{AngularMomentumTask, ContactTask};
    let run = |all: bool| {
        let model = thesis_humanoid();
        let mut sc = scenario("ch4-4", &model).unwrap();
        let mut params = WbcHqpParams::default();
        if all {
            sc.com_reference = ComReference::Capture;
            params.kp_base = 10.0;
            params.base_weight = Some(10.0);
            params.angular_momentum = AngularMomentumTask::Damping;
            params.cop_margin = Some(0.02);
            params.contact_task = ContactTask::Feet;
        }
        let cascade = HqpCascade::new("hqp-ns", Settings::default()).unwrap();
        let mut controller = WbcHqpController::with_cascade(&model, cascade, params);
        run_closed_loop(
            &model,
            &sc,
            &mut controller,
            &RunOptions::new(3500, ContactModelKind::Bilateral),
            &mut |_, _| Ok(()),
        )
        .unwrap()
    };
    let thesis = run(false);
    assert!(thesis.fell, "the thesis's controller: {thesis:?}");
    assert_eq!(thesis.failed_solves, 0, "{thesis:?}");
    let all = run(true);
    assert!(!all.fell, "every variant: {all:?}");
    assert_eq!(all.steps_run, 3500);
    assert!(all.max_com_error < 0.1, "COM error {}", all.max_com_error);
}
