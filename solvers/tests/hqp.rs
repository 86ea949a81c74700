//! The HQP cascade on small hand-made stacks with known lexicographic solutions, run by every
//! solver and checked against the tight Clarabel reference.

use solvers::hqp::{check_lexicographic, weighted_qp, Hqp, HqpCascade, HqpLevel};
use solvers::{
    solve_once, solver_by_name, CscMatrix, Settings, Status, ToleranceProfile, SOLVER_NAMES,
};

fn m(rows: usize, cols: usize, v: &[f64]) -> CscMatrix {
    CscMatrix::from_dense(rows, cols, v).unwrap()
}

fn settings_for(solver: &str) -> Settings {
    let mut s = Settings::for_profile(ToleranceProfile::High);
    if solver == "osqp" {
        s.eps_abs = Some(1e-9);
        s.max_iterations = Some(200_000);
    }
    s
}

/// (name, HQP, expected x, expected level violations)
fn stacks() -> Vec<(&'static str, Hqp, Vec<f64>, Vec<f64>)> {
    vec![
        (
            // x0 + x1 = 2 first; then x = (3, 3) as far as possible: (1, 1).
            "conflict with a higher level",
            Hqp::new(
                2,
                vec![
                    HqpLevel::equalities("line", m(1, 2, &[1.0, 1.0]), vec![2.0]),
                    HqpLevel::equalities("target", CscMatrix::identity(2), vec![3.0, 3.0]),
                ],
            )
            .unwrap(),
            vec![1.0, 1.0],
            vec![0.0, 4.0],
        ),
        (
            // x0 ≤ −1 and x0 ≥ 1 cannot both hold: the best is x0 = 0 with slacks (1, 1); the
            // next level moves x1 only.
            "infeasible level",
            Hqp::new(
                2,
                vec![
                    HqpLevel::inequalities(
                        "contradiction",
                        m(2, 2, &[1.0, 0.0, -1.0, 0.0]),
                        vec![-1.0, -1.0],
                    ),
                    HqpLevel::equalities("target", CscMatrix::identity(2), vec![5.0, 2.0]),
                ],
            )
            .unwrap(),
            vec![0.0, 2.0],
            vec![1.0, 12.5],
        ),
        (
            // A rank-deficient level (two proportional rows, consistent) then a target:
            // x0 + x1 = 1 holds, x2 = 3, (x0, x1) the projection of (2, 0): (1.5, −0.5).
            "rank-deficient level",
            Hqp::new(
                3,
                vec![
                    HqpLevel::equalities(
                        "redundant",
                        m(2, 3, &[1.0, 1.0, 0.0, 2.0, 2.0, 0.0]),
                        vec![1.0, 2.0],
                    ),
                    HqpLevel::equalities("target", CscMatrix::identity(3), vec![2.0, 0.0, 3.0]),
                ],
            )
            .unwrap(),
            vec![1.5, -0.5, 3.0],
            vec![0.0, 0.25],
        ),
        (
            // Rank-deficient and inconsistent: x0 + x1 = 1 and 2x0 + 2x1 = 4 → least squares
            // t = x0 + x1 = 1.8; then x1 = 0 is met.
            "rank-deficient inconsistent level",
            Hqp::new(
                2,
                vec![
                    HqpLevel::equalities(
                        "inconsistent",
                        m(2, 2, &[1.0, 1.0, 2.0, 2.0]),
                        vec![1.0, 4.0],
                    ),
                    HqpLevel::equalities("x1 zero", m(1, 2, &[0.0, 1.0]), vec![0.0]),
                ],
            )
            .unwrap(),
            vec![1.8, 0.0],
            vec![0.5 * (0.64 + 0.16), 0.0],
        ),
        (
            // Hard bound x0 ≤ 0.5, then x0 ≥ 1 (soft, violated by 0.5), then x0 = 0.
            "bounds and a violated inequality",
            Hqp::with_bounds(
                1,
                vec![
                    HqpLevel::inequalities("x0 at least 1", m(1, 1, &[-1.0]), vec![-1.0]),
                    HqpLevel::equalities("x0 zero", m(1, 1, &[1.0]), vec![0.0]),
                ],
                vec![f64::NEG_INFINITY],
                vec![0.5],
            )
            .unwrap(),
            vec![0.5],
            vec![0.125, 0.125],
        ),
    ]
}

#[test]
fn the_cascade_finds_the_known_lexicographic_solutions_with_every_solver() {
    for (name, hqp, x, viol) in stacks() {
        let reference = HqpCascade::reference().solve(&hqp);
        assert_eq!(reference.status, Status::Solved, "reference on {name}");
        for (a, e) in reference.x.iter().zip(&x) {
            assert!(
                (a - e).abs() < 1e-6,
                "reference on {name}: {:?}",
                reference.x
            );
        }
        for (a, e) in hqp.violations(&reference.x).iter().zip(&viol) {
            assert!((a - e).abs() < 1e-6, "reference violations on {name}");
        }
        for &solver in SOLVER_NAMES {
            let sol = HqpCascade::new(solver, settings_for(solver))
                .unwrap()
                .solve(&hqp);
            assert_eq!(
                sol.status,
                Status::Solved,
                "{solver} on {name}: {:?}",
                sol.levels
            );
            assert_eq!(sol.levels.len(), hqp.levels().len());
            let report = check_lexicographic(&hqp, &sol.x, &reference.x, 1e-6);
            assert!(report.is_optimal(), "{solver} on {name}: {report:?}");
            for (a, e) in sol.x.iter().zip(&x) {
                assert!((a - e).abs() < 1e-4, "{solver} on {name}: {:?}", sol.x);
            }
            // Per-level records hold the achieved slacks.
            for (l, e) in sol.levels.iter().zip(&viol) {
                assert!(
                    (l.violation - e).abs() < 1e-5,
                    "{solver} on {name}: level {} {}",
                    l.name,
                    l.violation
                );
            }
        }
    }
}

#[test]
fn the_check_detects_a_point_that_is_not_lexicographically_optimal() {
    let (_, hqp, _, _) = stacks().remove(0);
    let reference = HqpCascade::reference().solve(&hqp);
    // (3, 3) meets level 1 but breaks level 0: worse at level 0.
    let r = check_lexicographic(&hqp, &[3.0, 3.0], &reference.x, 1e-6);
    assert_eq!(r.worse_at, Some(0));
    // (0, 2) meets level 0 but is worse at level 1.
    let r = check_lexicographic(&hqp, &[0.0, 2.0], &reference.x, 1e-6);
    assert_eq!(r.worse_at, Some(1));
    assert!(!r.is_optimal());
}

#[test]
fn weighted_levels_only_approximate_the_hierarchy() {
    // "conflict with a higher level" as one weighted QP: the higher level is no longer exact.
    let (_, hqp, _, _) = stacks().remove(0);
    let qp = weighted_qp(&hqp, &[1e3, 1.0]).unwrap();
    let s = solve_once(
        solver_by_name("clarabel").unwrap(),
        &qp,
        &Settings::for_profile(ToleranceProfile::High),
    )
    .unwrap();
    let v = hqp.violations(&s.x[..2]);
    // Exact optimum of the weighted problem: x0 + x1 − 2 = 4/(1000 + 1)·…; level 0 violated.
    assert!(v[0] > 1e-7 && v[0] < 1e-4, "{v:?}");
    assert!(v[1] < 4.0, "{v:?}");
    let reference = HqpCascade::reference().solve(&hqp);
    assert!(!check_lexicographic(&hqp, &s.x[..2], &reference.x, 1e-9).is_optimal());
    assert!(weighted_qp(&hqp, &[1.0]).is_err());
}

#[test]
fn invalid_hqps_are_errors() {
    assert!(Hqp::new(
        2,
        vec![HqpLevel::equalities(
            "bad",
            m(1, 3, &[1.0, 1.0, 1.0]),
            vec![1.0]
        )]
    )
    .is_err());
    assert!(Hqp::new(
        2,
        vec![HqpLevel::equalities(
            "nan",
            m(1, 2, &[1.0, 1.0]),
            vec![f64::NAN]
        )]
    )
    .is_err());
    assert!(Hqp::with_bounds(1, vec![], vec![1.0], vec![0.0]).is_err());
}

#[test]
fn a_repeated_structure_reuses_the_level_setups() {
    let (_, hqp, _, _) = stacks().remove(2);
    let mut cascade = HqpCascade::new("dr-ipm", settings_for("dr-ipm")).unwrap();
    let first = cascade.solve(&hqp);
    let second = cascade.solve(&hqp);
    assert_eq!(first.x.len(), second.x.len());
    for (a, b) in first.x.iter().zip(&second.x) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn hard_inequalities_hold_at_every_level() {
    // Hard x0 + x1 ≤ 1; level 0 wants x = (1, 1): the best is (0.5, 0.5) on the hard line.
    let hqp = Hqp::new(
        2,
        vec![HqpLevel::equalities(
            "target",
            CscMatrix::identity(2),
            vec![1.0, 1.0],
        )],
    )
    .unwrap()
    .with_hard_inequalities(m(1, 2, &[1.0, 1.0]), vec![1.0])
    .unwrap();
    for &solver in SOLVER_NAMES {
        let sol = HqpCascade::new(solver, settings_for(solver))
            .unwrap()
            .solve(&hqp);
        assert_eq!(sol.status, Status::Solved, "{solver}");
        assert!(
            (sol.x[0] - 0.5).abs() < 1e-4 && (sol.x[1] - 0.5).abs() < 1e-4,
            "{solver}: {:?}",
            sol.x
        );
        assert!(hqp.hard_violation(&sol.x) < 1e-6);
    }
    assert!(Hqp::new(2, vec![])
        .unwrap()
        .with_hard_inequalities(m(1, 3, &[1.0, 1.0, 1.0]), vec![1.0])
        .is_err());
}

#[test]
fn compressed_holds_give_the_same_hierarchy() {
    // A rank-deficient held level: the compressed and plain cascades agree.
    let (_, hqp, x, _) = stacks().remove(2);
    let plain = HqpCascade::new("clarabel", settings_for("clarabel"))
        .unwrap()
        .solve(&hqp);
    let compressed = HqpCascade::new("clarabel", settings_for("clarabel"))
        .unwrap()
        .with_compressed_holds(true)
        .solve(&hqp);
    assert_eq!(compressed.status, Status::Solved);
    for ((a, b), e) in plain.x.iter().zip(&compressed.x).zip(&x) {
        assert!((a - b).abs() < 1e-6 && (b - e).abs() < 1e-6);
    }
    // The compressed level 1 holds one row (rank 1), not the level's two.
    let qp = solvers::hqp::level_problem_with(&hqp, 1, &compressed.x, 0.0, true).unwrap();
    assert_eq!(qp.n_eq(), 3 + 1);
    let qp = solvers::hqp::level_problem(&hqp, 1, &compressed.x, 0.0).unwrap();
    assert_eq!(qp.n_eq(), 3 + 2);
}

#[test]
fn a_fallback_retries_a_level_the_first_attempt_did_not_solve() {
    use solvers::hqp::Fallback;
    let (_, hqp, x, _) = stacks().remove(0);
    // Settings the solver refuses: every level fails at first.
    let mut starved = Settings::for_profile(ToleranceProfile::High);
    starved.eps_abs = Some(-1.0);
    let plain = HqpCascade::new("clarabel", starved.clone())
        .unwrap()
        .solve(&hqp);
    assert_ne!(plain.status, Status::Solved);
    assert_eq!(plain.levels.len(), 1);
    let retried = HqpCascade::new("clarabel", starved)
        .unwrap()
        .with_fallbacks(vec![Fallback {
            settings: Settings::for_profile(ToleranceProfile::High),
            compress: true,
            label: "retry".into(),
        }])
        .solve(&hqp);
    assert_eq!(retried.status, Status::Solved);
    for (a, b) in retried.x.iter().zip(&x) {
        assert!((a - b).abs() < 1e-6, "{:?}", retried.x);
    }
    for l in &retried.levels {
        assert_eq!(l.message.as_deref(), Some("retry"));
    }
}
