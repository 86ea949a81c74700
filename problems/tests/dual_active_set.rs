//! The dual active-set method (`active-set-dual`) on every singular class of the thesis's
//! families: the degenerate and rank-deficient stacks (redundant contacts, straight knees,
//! near-duplicate rows, ill-conditioning, conflicting and infeasible tasks) terminate — no
//! cycling under its degeneracy rule (Bland's least-index rule while steps have zero length) —
//! and at the optimum: wbc-qp instances meet the mid profile with Clarabel's objective at the
//! high profile, wbc-hqp and plan-hqp cascades are lexicographically optimal against the
//! reference cascade. A hot start from the previous solution reaches the same point, and so
//! does the reuse of the last solve's factors along a closed loop's ticks.

use dynamics::sample_models::thesis_humanoid;
use problems::control::{corpus_from_sim, scenario, ContactModelKind, ControllerKind, RunOptions};
use problems::corpus::{Family, Problem};
use problems::singular::{generate, GenerateOptions};
use solvers::hqp::{check_lexicographic, HqpCascade};
use solvers::{
    solve_once, solver_by_name, DualActiveSetSettings, DualActiveSetSolver, Qp, Runner, Settings,
    Solver, SolverOutput, Status, ToleranceProfile, WarmStart,
};

fn instances(family: Family) -> Vec<problems::corpus::Instance> {
    generate(&GenerateOptions {
        family,
        classes: Vec::new(),
        count: 1,
        seed: 11,
    })
    .unwrap()
}

#[test]
fn every_wbc_qp_class_is_solved_at_the_reference_optimum() {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let high = Settings::for_profile(ToleranceProfile::High);
    for inst in instances(Family::WbcQp) {
        let Problem::Qp(qp) = &inst.problem else {
            panic!("wbc-qp is a QP")
        };
        let s = solve_once(solver_by_name("active-set-dual").unwrap(), qp, &mid).unwrap();
        assert!(
            ToleranceProfile::Mid.success(s.status, &s.metrics),
            "{}: {:?} {:?} {:?}",
            inst.id,
            s.status,
            s.message,
            s.metrics
        );
        let r = solve_once(solver_by_name("clarabel").unwrap(), qp, &high).unwrap();
        assert_eq!(r.status, Status::Solved, "{}: reference", inst.id);
        let (a, b) = (s.metrics.objective, r.metrics.objective);
        assert!(
            (a - b).abs() <= 1e-6 * (1.0 + b.abs()),
            "{}: objective {a} vs reference {b}",
            inst.id
        );
        // Hot start from the solution: the same point, in no more working-set changes.
        let mut runner = Runner::new(solver_by_name("active-set-dual").unwrap(), {
            let mut w = mid.clone();
            w.warm_start = true;
            w
        });
        let cold = runner.solve(qp, None).unwrap();
        let hot = runner
            .solve(qp, Some(&WarmStart::from_solution(&cold)))
            .unwrap();
        assert!(ToleranceProfile::Mid.success(hot.status, &hot.metrics));
        assert!(hot.iterations <= cold.iterations, "{}", inst.id);
        assert!((hot.metrics.objective - a).abs() <= 1e-6 * (1.0 + a.abs()));
    }
}

#[test]
fn every_hierarchical_class_is_lexicographically_optimal() {
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    for family in [Family::WbcHqp, Family::PlanHqp] {
        for inst in instances(family) {
            let Problem::Hqp(hqp) = &inst.problem else {
                panic!("{} is an HQP", family.name())
            };
            let reference = HqpCascade::reference().solve(hqp);
            if reference.status != Status::Solved {
                // The reference itself cannot judge this instance (reported as such by the
                // benchmark); nothing to compare with.
                continue;
            }
            let sol = HqpCascade::new("active-set-dual", mid.clone())
                .unwrap()
                .solve(hqp);
            assert_eq!(sol.status, Status::Solved, "{}: {:?}", inst.id, sol.levels);
            let lex = check_lexicographic(hqp, &sol.x, &reference.x, 10.0 * 1e-6);
            assert!(lex.is_optimal(), "{}: {lex:?}", inst.id);
            // Each level started hot from the one above: the same lexicographic optimum.
            let hot = HqpCascade::new("active-set-dual", mid.clone())
                .unwrap()
                .with_level_warm_starts(true)
                .solve(hqp);
            assert_eq!(hot.status, Status::Solved, "{}: hot levels", inst.id);
            let lex = check_lexicographic(hqp, &hot.x, &reference.x, 10.0 * 1e-6);
            assert!(lex.is_optimal(), "{}: hot levels {lex:?}", inst.id);
        }
    }
}

/// The ticks of a closed loop (ch3-1, the push, thesis form, from its first tick), each
/// solved hot from the last tick's solution by a solver that reuses the last factors and by
/// one that factorises afresh: the same points, and the reuse taken on most ticks (the
/// skipped dependent equalities of the contact rows checked each time; a changed working set
/// found on the old factors counts as a reuse).
#[test]
fn reusing_the_last_factors_along_a_closed_loop_gives_the_fresh_points() {
    let model = thesis_humanoid();
    let sc = scenario("ch3-1", &model).unwrap();
    let mut settings = Settings::for_profile(ToleranceProfile::Mid);
    settings.warm_start = true;
    let mut controller = ControllerKind::WbcQp
        .make(&model, "active-set-dual", settings.clone())
        .unwrap();
    let steps = 120;
    let (insts, summary) = corpus_from_sim(
        &model,
        &sc,
        controller.as_mut(),
        1,
        &RunOptions::new(steps, ContactModelKind::Unilateral),
    )
    .unwrap();
    assert_eq!(summary.failed_solves, 0);
    let qps: Vec<&Qp> = insts
        .iter()
        .map(|i| match &i.problem {
            Problem::Qp(q) => q,
            Problem::Hqp(_) => panic!("wbc-qp instances are QPs"),
        })
        .collect();
    assert_eq!(qps.len(), steps);
    let replay = |reuse: bool| {
        let mut solver = DualActiveSetSolver::new(DualActiveSetSettings {
            reuse_factors: reuse,
            ..DualActiveSetSettings::default()
        });
        let mut out = SolverOutput::default();
        let mut outs: Vec<SolverOutput> = Vec::with_capacity(qps.len());
        for (k, qp) in qps.iter().enumerate() {
            if k == 0 {
                solver.setup(qp, &settings).unwrap();
            } else {
                solver.update(qp).unwrap();
                let last = &outs[k - 1];
                solver.warm_start(&WarmStart {
                    x: Some(last.x.clone()),
                    y: Some(last.y.clone()),
                    z: Some(last.z.clone()),
                    z_box: Some(last.z_box.clone()),
                });
            }
            solver.solve(&mut out);
            outs.push(out.clone());
        }
        (outs, solver.reused_solves() + solver.continued_solves())
    };
    let (on, reused) = replay(true);
    let (off, none) = replay(false);
    assert_eq!(none, 0);
    assert!(reused >= 100, "{reused} of {} hot ticks reused", steps - 1);
    for (k, (a, b)) in on.iter().zip(&off).enumerate() {
        assert_eq!(a.status, Some(Status::Solved), "tick {k}: {:?}", a.message);
        assert_eq!(b.status, Some(Status::Solved), "tick {k}: {:?}", b.message);
        let scale = 1.0 + b.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let dx =
            a.x.iter()
                .zip(&b.x)
                .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
        assert!(
            dx <= 1e-8 * scale,
            "tick {k}: x moved {dx:e} (scale {scale:e})"
        );
    }
}

/// Three recorded ch3-4 ticks (`problems/fixtures/late-ch3-4`, with how they were made): tick
/// 0, whose scaling a sequence keeps, then ticks 7674 and 7675, where the objective is 2.7e8
/// and the mid profile's absolute gap of 1e-6 is 8e-16 of the gap's terms — replayed as the
/// controller solves them, each warm-started from the last. With f64 residuals alone the
/// refinement left tick 7674 at a gap of 1.07e-6 (numerical_error); the refinement with
/// double-double residuals brings every tick inside the profile, and to the same point as
/// Clarabel at high.
#[test]
fn late_ch3_4_ticks_meet_the_mid_profile() {
    use std::io::Read;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/late-ch3-4");
    let qps: Vec<Qp> = ["t000000", "t007674", "t007675"]
        .iter()
        .map(|t| {
            let path = dir.join(format!("{t}.json.gz"));
            let mut text = String::new();
            flate2::read::GzDecoder::new(std::fs::File::open(&path).unwrap())
                .read_to_string(&mut text)
                .unwrap();
            match problems::corpus::Instance::from_json(&text, &path)
                .unwrap()
                .problem
            {
                Problem::Qp(qp) => qp,
                Problem::Hqp(_) => panic!("a wbc-qp tick"),
            }
        })
        .collect();
    let mid = Settings::for_profile(ToleranceProfile::Mid);
    let high = Settings::for_profile(ToleranceProfile::High);
    let mut runner = Runner::new(solver_by_name("active-set-dual").unwrap(), mid);
    let mut sol = solvers::Solution::empty();
    let mut warm = WarmStart::default();
    for (k, qp) in qps.iter().enumerate() {
        runner
            .solve_into(qp, (k > 0).then_some(&warm), &mut sol)
            .unwrap();
        assert!(
            ToleranceProfile::Mid.success(sol.status, &sol.metrics),
            "tick {k}: {:?} {:?} {:?}",
            sol.status,
            sol.message,
            sol.metrics
        );
        let r = solve_once(solver_by_name("clarabel").unwrap(), qp, &high).unwrap();
        let (a, b) = (sol.metrics.objective, r.metrics.objective);
        assert!(
            (a - b).abs() <= 1e-9 * b.abs(),
            "tick {k}: objective {a} vs Clarabel's {b}"
        );
        warm.copy_from_solution(&sol);
    }
}
