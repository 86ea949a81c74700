//! The HQP cascade on small hand-made stacks with known lexicographic solutions, run by every
//! solver and checked against the tight Clarabel reference.

use solvers::hqp::{
    check_conditional, check_lexicographic, conditional_cross_checks, judge_hqp, weighted_qp, Hqp,
    HqpCascade, HqpLevel, HqpSolution,
};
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

/// An ill-conditioned upper level: level 0 fits (x0, x1) exactly through rows [1 0] and
/// [1 ε] (x = (1, 5), violation 0; ε = 4e-3), level 1 asks x1 = 0 and x2 = 3.
fn ill_conditioned_stack() -> Hqp {
    let eps = 4e-3;
    Hqp::new(
        3,
        vec![
            HqpLevel::equalities(
                "fit",
                m(2, 3, &[1.0, 0.0, 0.0, 1.0, eps, 0.0]),
                vec![1.0, 1.0 + 5.0 * eps],
            ),
            HqpLevel::equalities(
                "rest",
                m(2, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
                vec![0.0, 3.0],
            ),
        ],
    )
    .unwrap()
}

#[test]
fn the_conditional_check_judges_a_point_at_its_own_upper_levels() {
    let hqp = ill_conditioned_stack();
    let reference = HqpCascade::reference().solve(&hqp);
    assert_eq!(reference.status, Status::Solved);
    let tol = 1e-5;
    let cross = conditional_cross_checks();
    let check = |x: &[f64]| check_conditional(&hqp, x, &HqpCascade::reference(), &cross, tol);
    // The reference point is optimal at its own levels.
    let r = check(&reference.x);
    assert!(r.is_optimal(), "{r:?}");
    // (The cascade's Tikhonov term ε = 1e-8 against σ_min² ≈ 8e-6 biases x1 by about 1e-3.)
    assert!((reference.x[1] - 5.0).abs() < 1e-2, "{:?}", reference.x);
    // x1 = 4 breaks level 0 by ½(ε·1)² = 8e-6, inside the tolerance, and then level 1 is the
    // exact optimum with level 0 held there (it pins x0, x1): optimal at its own levels, though
    // "better" than the reference point at level 1 (by 12.5 − 8), which the comparison with the
    // reference point counts as a failure.
    let b = [1.0, 4.0, 3.0];
    let r = check(&b);
    assert!(r.is_optimal(), "{r:?}");
    assert_eq!(
        check_lexicographic(&hqp, &b, &reference.x, tol).better_at,
        Some(1)
    );
    // x2 = 2 is not level 1's optimum with level 0 held at the point (x2 = 3 is): worse at 1.
    let r = check(&[1.0, 4.0, 2.0]);
    assert_eq!(r.worse_at, Some(1), "{r:?}");
    assert!((r.optimum[1] - 8.0).abs() < 1e-6, "{r:?}");
    // x1 = 0 breaks level 0 beyond the tolerance (½(5ε)² = 2e-4): worse at 0.
    let r = check(&[1.0, 0.0, 3.0]);
    assert_eq!(r.worse_at, Some(0), "{r:?}");
    // A point of the wrong size is not judged (no panic).
    let r = check(&[1.0, 4.0]);
    assert!(r.unsolved.is_some() && !r.is_optimal(), "{r:?}");
    // The verdict: a solved result is judged at its own levels.
    let mut sol = HqpSolution::empty();
    sol.status = Status::Solved;
    sol.x = b.to_vec();
    let verdict = judge_hqp(&hqp, &sol, &reference, ToleranceProfile::Mid);
    assert!(verdict.success, "{verdict:?}");
    sol.x = vec![1.0, 4.0, 2.0];
    let verdict = judge_hqp(&hqp, &sol, &reference, ToleranceProfile::Mid);
    assert!(!verdict.success);
    assert!(
        verdict
            .message
            .as_deref()
            .unwrap_or("")
            .contains("level rest"),
        "{verdict:?}"
    );
    // A result that is not solved is not judged at its own levels.
    sol.x = reference.x.clone();
    sol.status = Status::MaxIterations;
    let verdict = judge_hqp(&hqp, &sol, &reference, ToleranceProfile::Mid);
    assert!(!verdict.success && verdict.lexicographic.conditional.is_none());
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
    // One setup per level for both solves: the second was an update of each level's QP.
    let levels = hqp.levels().len();
    assert!(levels >= 2);
    for k in 0..levels {
        assert_eq!(cascade.level_setups(k), Some(1), "level {k}");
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

/// Panics unless the two problems have the same pattern and the same bits everywhere.
fn assert_same_qp(what: &str, a: &solvers::Qp, b: &solvers::Qp) {
    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }
    for (m, (x, y)) in [
        ("P", (a.p(), b.p())),
        ("A", (a.a(), b.a())),
        ("G", (a.g(), b.g())),
    ] {
        assert!(x.same_pattern(y), "{what}: pattern of {m}");
        assert_eq!(bits(x.values()), bits(y.values()), "{what}: values of {m}");
    }
    for (v, (x, y)) in [
        ("q", (a.q(), b.q())),
        ("b", (a.b(), b.b())),
        ("h", (a.h(), b.h())),
        ("lb", (a.lb(), b.lb())),
        ("ub", (a.ub(), b.ub())),
    ] {
        assert_eq!(bits(x), bits(y), "{what}: {v}");
    }
}

/// A three-level stack with every kind of row: soft inequalities (violated at some values, not
/// at others), a rank-deficient equality level, hard inequalities and a bound.
fn mixed_stack(t: f64) -> Hqp {
    Hqp::with_bounds(
        3,
        vec![
            HqpLevel {
                name: "limits".into(),
                a: CscMatrix::zeros(0, 3),
                b: vec![],
                g: m(2, 3, &[1.0, 0.0, 0.0, -1.0, 0.0, 0.0]),
                h: vec![-1.0 + t, f64::INFINITY],
            },
            HqpLevel::equalities(
                "redundant",
                m(2, 3, &[1.0, 1.0 + t, 0.0, 2.0, 2.0 + 2.0 * t, 0.0]),
                vec![1.0, 2.0 + t],
            ),
            HqpLevel::equalities("target", CscMatrix::identity(3), vec![2.0, -t, 3.0]),
        ],
        vec![f64::NEG_INFINITY, f64::NEG_INFINITY, -0.5],
        vec![f64::INFINITY, 4.0, f64::INFINITY],
    )
    .unwrap()
    .with_hard_inequalities(m(1, 3, &[0.0, 1.0, 1.0]), vec![5.0 + t])
    .unwrap()
}

/// Moves the values of `hqp` to those of `mixed_stack(t)` through the value setters.
fn move_to(hqp: &mut Hqp, t: f64) {
    let target = mixed_stack(t);
    for (k, l) in target.levels().iter().enumerate() {
        hqp.set_level_a_values(k, l.a.values()).unwrap();
        hqp.set_level_b(k, &l.b).unwrap();
        hqp.set_level_g_values(k, l.g.values()).unwrap();
        hqp.set_level_h(k, &l.h).unwrap();
    }
    hqp.set_hard_g_values(target.hard_g().values()).unwrap();
    hqp.set_hard_h(target.hard_h()).unwrap();
    assert_eq!(hqp, &target);
}

#[test]
fn kept_level_problems_are_the_ones_built_afresh_and_their_setups_are_reused() {
    for solver in ["dr-ipm", "clarabel", "active-set-primal"] {
        let mut hqp = mixed_stack(0.0);
        let id = hqp.pattern_id();
        let mut cascade = HqpCascade::new(solver, settings_for(solver)).unwrap();
        let mut out = solvers::hqp::HqpSolution::empty();
        for (tick, t) in [0.0, 0.3, -0.2, 1.5, 0.05].into_iter().enumerate() {
            move_to(&mut hqp, t);
            assert_eq!(hqp.pattern_id(), id, "the setters keep the pattern id");
            cascade.solve_into(&hqp, &mut out);
            assert_eq!(out.status, Status::Solved, "{solver}, tick {tick}");
            assert_eq!(out.levels.len(), 3);
            let mut previous = vec![0.0; 3];
            for k in 0..3 {
                let fresh = solvers::hqp::level_problem(&hqp, k, &previous, 1e-8).unwrap();
                let kept = cascade.level_qp(k).unwrap();
                assert_same_qp(&format!("{solver}, tick {tick}, level {k}"), kept, &fresh);
                assert_eq!(
                    cascade.level_setups(k),
                    Some(1),
                    "{solver}: one setup per level"
                );
                previous.copy_from_slice(&cascade.level_solution(k).unwrap().x[..3]);
            }
            assert_eq!(out.x, previous);
            // The same answer as a cascade that builds everything afresh.
            let again = HqpCascade::new(solver, settings_for(solver))
                .unwrap()
                .solve(&hqp);
            for (a, b) in out.x.iter().zip(&again.x) {
                assert!((a - b).abs() < 1e-6, "{solver}, tick {tick}: {a} vs {b}");
            }
            for (l, r) in out.levels.iter().zip(&again.levels) {
                assert_eq!(l.name, r.name);
                assert_eq!(
                    (l.n_variables, l.n_eq, l.n_ineq),
                    (r.n_variables, r.n_eq, r.n_ineq)
                );
            }
        }
        // A separately built HQP of the same structure is refilled too; another structure is
        // built anew (and solved right).
        cascade.solve_into(&mixed_stack(0.7), &mut out);
        assert_eq!(out.status, Status::Solved);
        let fresh = solvers::hqp::level_problem(
            &mixed_stack(0.7),
            1,
            &cascade.level_solution(0).unwrap().x[..3],
            1e-8,
        )
        .unwrap();
        assert_same_qp(
            "same structure, new id",
            cascade.level_qp(1).unwrap(),
            &fresh,
        );
        let (_, other, x, _) = stacks().remove(2);
        cascade.solve_into(&other, &mut out);
        assert_eq!(out.status, Status::Solved, "{solver}");
        assert_eq!(out.levels.len(), 2);
        for (a, e) in out.x.iter().zip(&x) {
            assert!((a - e).abs() < 1e-5, "{solver}: {:?}", out.x);
        }
        assert_eq!(cascade.level_qp(0).unwrap().n(), 3 + 2);
    }
}

#[test]
fn structure_changes_are_refused_by_the_hqp_setters() {
    let mut hqp = mixed_stack(0.0);
    // h[1] of level 0 is +∞: it cannot become finite, nor a finite one infinite.
    assert!(hqp.set_level_h(0, &[0.0, 1.0]).is_err());
    assert!(hqp.set_level_h(0, &[f64::INFINITY, f64::INFINITY]).is_err());
    assert!(hqp.set_level_b(1, &[1.0]).is_err());
    assert!(hqp.set_level_b(1, &[1.0, f64::NAN]).is_err());
    assert!(hqp.set_level_a_values(5, &[]).is_err());
    assert!(hqp.set_hard_h(&[f64::NEG_INFINITY]).is_err());
    assert_eq!(hqp, mixed_stack(0.0), "a refused change leaves the values");
    assert!(hqp.same_structure(&mixed_stack(2.0)));
    assert!(!hqp.same_structure(&stacks().remove(2).1));
    assert_ne!(hqp.pattern_id(), mixed_stack(0.0).pattern_id());
    assert_eq!(hqp.clone().pattern_id(), hqp.pattern_id());
}
