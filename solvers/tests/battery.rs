//! The solver battery: hand-made QPs with known solutions, seeded random QPs against a tight
//! Clarabel reference, infeasible and unbounded problems, and bad input.

use solvers::random::{RandomQpSpec, Rng};
use solvers::{
    solve_once, solver_by_name, CscMatrix, Qp, Runner, Settings, Solution, Solver, Status,
    ToleranceProfile,
};

const INF: f64 = f64::INFINITY;

fn run(name: &str, qp: &Qp, profile: ToleranceProfile) -> Solution {
    let mut settings = Settings::for_profile(profile);
    if name == "osqp" || name == "admm" {
        // First-order: give it room to reach tight tolerances.
        settings.max_iterations = Some(200_000);
    }
    solve_once(solver_by_name(name).unwrap(), qp, &settings).unwrap()
}

fn dense(rows: usize, cols: usize, v: &[f64]) -> CscMatrix {
    CscMatrix::from_dense(rows, cols, v).unwrap()
}

/// A hand-made problem and its known optimum.
struct Case {
    name: &'static str,
    qp: Qp,
    x: Vec<f64>,
    objective: f64,
}

fn cases() -> Vec<Case> {
    vec![
        // min ½‖x‖² s.t. x0 + x1 + x2 = 3: x = (1, 1, 1), y = −1.
        Case {
            name: "equality only",
            qp: Qp::builder(CscMatrix::identity(3), vec![0.0; 3])
                .equalities(dense(1, 3, &[1.0, 1.0, 1.0]), vec![3.0])
                .build()
                .unwrap(),
            x: vec![1.0, 1.0, 1.0],
            objective: 1.5,
        },
        // min ½‖x − (2, −3)‖² s.t. −1 ≤ x ≤ 1: x = (1, −1).
        Case {
            name: "box constrained",
            qp: Qp::builder(CscMatrix::identity(2), vec![-2.0, 3.0])
                .bounds(vec![-1.0, -1.0], vec![1.0, 1.0])
                .build()
                .unwrap(),
            x: vec![1.0, -1.0],
            objective: 0.5 * 2.0 - 2.0 - 3.0,
        },
        // min ½‖x − (2, 2)‖² s.t. x0 ≤ 1, x1 ≤ 1, x0 + x1 ≤ 2, 2x0 + x1 ≤ 3: four constraints
        // active at the vertex (1, 1), with dependent gradients (degenerate).
        Case {
            name: "degenerate vertex",
            qp: Qp::builder(CscMatrix::identity(2), vec![-2.0, -2.0])
                .inequalities(
                    dense(4, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0]),
                    vec![1.0, 1.0, 2.0, 3.0],
                )
                .build()
                .unwrap(),
            x: vec![1.0, 1.0],
            objective: 1.0 - 4.0,
        },
        // Semidefinite P = diag(1, 0): min ½x0² − x0 − x1 s.t. x1 ≤ 2: x = (1, 2).
        Case {
            name: "semidefinite P",
            qp: Qp::builder(dense(2, 2, &[1.0, 0.0, 0.0, 0.0]), vec![-1.0, -1.0])
                .bounds(vec![-INF, -INF], vec![INF, 2.0])
                .build()
                .unwrap(),
            x: vec![1.0, 2.0],
            objective: 0.5 - 1.0 - 2.0,
        },
        // A redundant (dependent) equality row: x0 + x1 = 2 twice over.
        Case {
            name: "redundant equality",
            qp: Qp::builder(CscMatrix::identity(2), vec![0.0, 0.0])
                .equalities(dense(2, 2, &[1.0, 1.0, 2.0, 2.0]), vec![2.0, 4.0])
                .build()
                .unwrap(),
            x: vec![1.0, 1.0],
            objective: 1.0,
        },
        // A fixed variable (lb = ub) and an inequality with h = +∞.
        Case {
            name: "fixed variable",
            qp: Qp::builder(CscMatrix::identity(2), vec![-1.0, -1.0])
                .inequalities(dense(2, 2, &[1.0, 1.0, 1.0, -1.0]), vec![INF, 0.5])
                .bounds(vec![0.25, -INF], vec![0.25, INF])
                .build()
                .unwrap(),
            x: vec![0.25, 1.0],
            objective: 0.5 * (0.0625 + 1.0) - 1.25,
        },
    ]
}

#[test]
fn hand_made_problems_are_solved_by_every_solver() {
    for case in cases() {
        for (solver, profile, tol) in [
            ("dr-ipm", ToleranceProfile::High, 1e-7),
            ("clarabel", ToleranceProfile::High, 1e-7),
            ("active-set-primal", ToleranceProfile::High, 1e-7),
            ("active-set-dual", ToleranceProfile::High, 1e-7),
            ("osqp", ToleranceProfile::Mid, 1e-4),
            ("admm", ToleranceProfile::Mid, 1e-4),
        ] {
            let s = run(solver, &case.qp, profile);
            assert!(
                profile.success(s.status, &s.metrics),
                "{solver} on {}: {:?} {:?}",
                case.name,
                s.status,
                s.metrics
            );
            for (a, e) in s.x.iter().zip(&case.x) {
                assert!(
                    (a - e).abs() < tol,
                    "{solver} on {}: x = {:?}",
                    case.name,
                    s.x
                );
            }
            assert!(
                (s.metrics.objective - case.objective).abs() < tol,
                "{solver} on {}",
                case.name
            );
        }
    }
}

#[test]
fn multipliers_follow_the_qpsolvers_signs() {
    // Box case: upper bound active on x0 (z_box > 0), lower on x1 (z_box < 0).
    let case = &cases()[1];
    for solver in [
        "dr-ipm",
        "active-set-dual",
        "active-set-primal",
        "admm",
        "clarabel",
        "osqp",
    ] {
        let s = run(solver, &case.qp, ToleranceProfile::Mid);
        assert!((s.z_box[0] - 1.0).abs() < 1e-4, "{solver}: {:?}", s.z_box);
        assert!((s.z_box[1] + 2.0).abs() < 1e-4, "{solver}: {:?}", s.z_box);
    }
    // Equality-only: y = −1.
    let case = &cases()[0];
    for solver in [
        "dr-ipm",
        "active-set-dual",
        "active-set-primal",
        "admm",
        "clarabel",
        "osqp",
    ] {
        let s = run(solver, &case.qp, ToleranceProfile::Mid);
        assert!((s.y[0] + 1.0).abs() < 1e-4, "{solver}: {:?}", s.y);
    }
}

/// Seeded random problems (5 to 200 variables, dependent equality rows, semidefinite P):
/// Clarabel at 1e-9 is the reference; dr-ipm must reach the high profile and match it, osqp
/// must pass the mid profile and match it to that accuracy.
#[test]
fn random_problems_agree_with_a_tight_clarabel_reference() {
    let mut rng = Rng::new(2026);
    let mut count = 0;
    for &n in &[5usize, 12, 30, 80, 200] {
        for spec in [
            RandomQpSpec::strictly_convex(n),
            RandomQpSpec::semidefinite(n),
        ] {
            let (qp, _) = spec.generate(&mut rng);
            let reference = run("clarabel", &qp, ToleranceProfile::High);
            assert!(
                ToleranceProfile::High.success(reference.status, &reference.metrics),
                "reference failed on n = {n}: {:?} {:?}",
                reference.status,
                reference.metrics
            );
            let f = reference.metrics.objective;
            let ipm = run("dr-ipm", &qp, ToleranceProfile::High);
            assert!(
                ToleranceProfile::High.success(ipm.status, &ipm.metrics),
                "dr-ipm on n = {n} (rank {}): {:?} {:?} {:?}",
                spec.rank,
                ipm.status,
                ipm.metrics,
                ipm.message
            );
            assert!(
                (ipm.metrics.objective - f).abs() <= 1e-7 * (1.0 + f.abs()),
                "dr-ipm objective on n = {n}"
            );
            // OSQP does not test the duality gap: asked for 1e-6 it can end a little above it
            // on the gap, so it is asked for 1e-8 and judged at the mid profile.
            let mut tight = Settings::for_profile(ToleranceProfile::Mid);
            tight.eps_abs = Some(1e-8);
            tight.max_iterations = Some(200_000);
            let osqp = solve_once(solver_by_name("osqp").unwrap(), &qp, &tight).unwrap();
            assert!(
                ToleranceProfile::Mid.success(osqp.status, &osqp.metrics),
                "osqp on n = {n}: {:?} {:?}",
                osqp.status,
                osqp.metrics
            );
            assert!(
                (osqp.metrics.objective - f).abs() <= 1e-4 * (1.0 + f.abs()),
                "osqp objective on n = {n}"
            );
            if spec.rank == n {
                // Strictly convex: the minimiser is unique.
                let scale = 1.0 + reference.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (a, b) in ipm.x.iter().zip(&reference.x) {
                    assert!((a - b).abs() <= 1e-6 * scale, "dr-ipm x on n = {n}");
                }
            }
            count += 1;
        }
    }
    assert_eq!(count, 10);
}

#[test]
fn infeasible_and_unbounded_problems_are_recognised() {
    // x0 + x1 ≤ −1 with x ≥ 0: primal infeasible.
    let infeasible = Qp::builder(CscMatrix::identity(2), vec![1.0, 1.0])
        .inequalities(dense(1, 2, &[1.0, 1.0]), vec![-1.0])
        .bounds(vec![0.0, 0.0], vec![INF, INF])
        .build()
        .unwrap();
    // Contradictory equalities x0 = 1 and x0 = 2.
    let contradictory = Qp::builder(CscMatrix::identity(2), vec![0.0, 0.0])
        .equalities(dense(2, 2, &[1.0, 0.0, 1.0, 0.0]), vec![1.0, 2.0])
        .inequalities(dense(1, 2, &[0.0, 1.0]), vec![5.0])
        .build()
        .unwrap();
    // min −x0 − x1 s.t. x ≥ 0, x1 ≤ 1 (P = 0): unbounded along x0.
    let unbounded = Qp::builder(CscMatrix::zeros(2, 2), vec![-1.0, -1.0])
        .bounds(vec![0.0, 0.0], vec![INF, 1.0])
        .build()
        .unwrap();
    for (qp, expected) in [
        (&infeasible, Status::PrimalInfeasible),
        (&contradictory, Status::PrimalInfeasible),
        (&unbounded, Status::DualInfeasible),
    ] {
        for solver in [
            "dr-ipm",
            "active-set-dual",
            "active-set-primal",
            "admm",
            "clarabel",
        ] {
            let s = run(solver, qp, ToleranceProfile::Mid);
            assert_eq!(s.status, expected, "{solver}: {:?}", s.message);
            assert!(!ToleranceProfile::Low.success(s.status, &s.metrics));
        }
    }
}

#[test]
fn a_solver_used_before_setup_reports_a_status() {
    for name in solvers::SOLVER_NAMES {
        let mut s = solver_by_name(name).unwrap();
        let mut out = solvers::SolverOutput::default();
        s.solve(&mut out);
        assert_eq!(out.status, Some(Status::NumericalError), "{name}");
        assert!(s.update(&cases()[0].qp).is_err(), "{name}");
    }
    assert!(solver_by_name("no-such-solver").is_err());
}

#[test]
fn invalid_settings_are_a_setup_error_not_a_status_or_a_panic() {
    let mut settings = Settings::for_profile(ToleranceProfile::Mid);
    settings.eps_abs = Some(f64::NAN);
    for name in solvers::SOLVER_NAMES {
        let e = solve_once(solver_by_name(name).unwrap(), &cases()[0].qp, &settings).unwrap_err();
        assert!(
            matches!(e, solvers::SolverError::InvalidSettings(_)),
            "{name}: {e}"
        );
        assert!(e.to_string().contains("eps_abs"), "{name}: {e}");
    }
}

#[test]
fn a_sequence_with_one_pattern_reuses_the_setup() {
    // Same structure, drifting q: the runner calls `update`, and the answers stay right.
    let (qp0, _) = RandomQpSpec::strictly_convex(20).generate(&mut Rng::new(5));
    for name in solvers::SOLVER_NAMES {
        let mut runner = Runner::new(
            solver_by_name(name).unwrap(),
            Settings::for_profile(ToleranceProfile::Mid),
        );
        for k in 0..4 {
            let mut qp = qp0.clone();
            let q: Vec<f64> = qp0.q().iter().map(|v| v + 0.1 * k as f64).collect();
            qp.set_q(&q).unwrap();
            let warm = runner.solve(&qp, None).unwrap();
            let cold = run(name, &qp, ToleranceProfile::Mid);
            assert!(
                ToleranceProfile::Mid.success(warm.status, &warm.metrics),
                "{name} step {k}"
            );
            assert!(
                (warm.metrics.objective - cold.metrics.objective).abs()
                    < 1e-4 * (1.0 + cold.metrics.objective.abs())
            );
        }
        // One setup for the whole sequence: every later problem was an update.
        assert_eq!(runner.setups(), 1, "{name}");
    }
}

#[test]
fn the_time_limit_is_a_status() {
    let (qp, _) = RandomQpSpec::strictly_convex(80).generate(&mut Rng::new(9));
    let settings = Settings::for_profile(ToleranceProfile::High)
        .with_time_limit(std::time::Duration::from_nanos(1));
    let s = solve_once(solver_by_name("dr-ipm").unwrap(), &qp, &settings).unwrap();
    assert_eq!(s.status, Status::TimeLimit);
}

#[test]
fn the_default_profile_is_relative_to_the_data_scale() {
    // min ½ s‖x − c‖² over the simplex, s = 1e10: the objective is ~1e10, so an absolute 1e-8
    // on the gap would ask for 18 digits. The default profile (each solver's own relative
    // tolerances) must still end solved, at the minimiser of the unscaled problem. (admm held
    // the suite's metrics to eps_rel times the largest data norm, 1e10 here, and reported a
    // point 0.93 from the minimiser as solved; it now shares the others' per-metric test.)
    let n = 20;
    let c: Vec<f64> = (0..n).map(|i| ((i * 7) % 11) as f64 / 5.0 - 1.0).collect();
    let simplex = |s: f64| {
        let mut p = CscMatrix::identity(n);
        p.values_mut().iter_mut().for_each(|v| *v = s);
        Qp::builder(p, c.iter().map(|v| -s * v).collect())
            .equalities(dense(1, n, &vec![1.0; n]), vec![1.0])
            .bounds(vec![0.0; n], vec![INF; n])
            .build()
            .unwrap()
    };
    let reference = run("clarabel", &simplex(1.0), ToleranceProfile::High);
    assert!(ToleranceProfile::High.success(reference.status, &reference.metrics));
    let scaled = simplex(1e10);
    for name in [
        "dr-ipm",
        "active-set-dual",
        "active-set-primal",
        "admm",
        "clarabel",
    ] {
        let sol = run(name, &scaled, ToleranceProfile::Default);
        assert_eq!(sol.status, Status::Solved, "{name}: {:?}", sol.message);
        assert!(
            sol.metrics.objective.abs() > 1e9,
            "{name}: the scale is real"
        );
        for (a, b) in sol.x.iter().zip(&reference.x) {
            assert!((a - b).abs() <= 1e-6, "{name}: x {a} against {b}");
        }
    }
}

/// An elastic QP in the thesis's form (3.31): A x − b + u − v = 0, u, v ≥ 0, cost ½‖x‖² +
/// γ eᵀ(u + v) + ½δ‖(u, v)‖². dr-ipm eliminates the 2m slack variables (each in one row, with
/// a diagonal cost and a bound) before factorising, and finds what it finds without doing so.
#[test]
fn dr_ipm_eliminates_the_elastic_slacks_and_solves_the_same_problem() {
    let (base, _) = RandomQpSpec::strictly_convex(12).generate(&mut Rng::new(31));
    // Every x variable in two rows (not eliminable), every slack in one.
    let (n, m) = (base.n(), 4);
    let mut rng = Rng::new(7);
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    for r in 0..m {
        for j in 0..n {
            if (r + j) % 2 == 0 {
                rows.push(r);
                cols.push(j);
                vals.push(rng.range(-1.0, 1.0));
            }
        }
        rows.extend([r, r]);
        cols.extend([n + r, n + m + r]);
        vals.extend([1.0, -1.0]);
    }
    let nt = n + 2 * m;
    let a = solvers::CscMatrix::from_triplets(m, nt, &rows, &cols, &vals).unwrap();
    let b: Vec<f64> = (0..m).map(|_| rng.range(-1.0, 1.0)).collect();
    let mut pd = vec![1.0; nt];
    pd[n..].iter_mut().for_each(|v| *v = 1e-6);
    let idx: Vec<usize> = (0..nt).collect();
    let p = solvers::CscMatrix::from_triplets(nt, nt, &idx, &idx, &pd).unwrap();
    let mut q = vec![0.0; nt];
    q[n..].iter_mut().for_each(|v| *v = 1e3);
    let mut lb = vec![f64::NEG_INFINITY; nt];
    lb[n..].iter_mut().for_each(|v| *v = 0.0);
    let qp = Qp::builder(p, q)
        .equalities(a, b)
        .bounds(lb, vec![f64::INFINITY; nt])
        .build()
        .unwrap();
    let settings = Settings::for_profile(ToleranceProfile::High);
    let mut with = solvers::DrIpm::default();
    with.setup(&qp, &settings).unwrap();
    assert_eq!(with.eliminated_variables(), Some(2 * m));
    let mut out = solvers::SolverOutput::default();
    with.solve(&mut out);
    let mut without = solvers::DrIpm::new(solvers::IpmSettings {
        eliminate_singletons: false,
        ..solvers::IpmSettings::default()
    });
    without.setup(&qp, &settings).unwrap();
    assert_eq!(without.eliminated_variables(), Some(0));
    let mut out0 = solvers::SolverOutput::default();
    without.solve(&mut out0);
    assert_eq!(out.status, Some(Status::Solved));
    assert_eq!(out0.status, Some(Status::Solved));
    let m1 = solvers::compute_metrics(&qp, &out.x, &out.y, &out.z, &out.z_box);
    assert!(m1.within(1e-9), "{m1:?}");
    for (a, b) in out.x.iter().zip(&out0.x) {
        assert!((a - b).abs() < 1e-7, "{a} vs {b}");
    }
}

/// A closed-loop instance (tests/data/README.md) on which a fixed δ leaves the primal residual
/// at δ's floor: dr-ipm lowers δ when the primal residual stalls and solves it at the mid
/// profile; held at δ = 1e-8 (delta_min = delta) with plain iterative refinement it stalls.
/// The GMRES refinement that the same stall switches on answers it at the fixed δ too: each
/// is enough alone. (At the default profile both now
/// answer: the stopping test lets the gap carry what the accepted residual implies, and the
/// residual at δ's floor, 9e-9 on rows whose multipliers are 1e6, implies the gap 3e-3.)
#[test]
fn dr_ipm_lowers_delta_when_the_primal_residual_stalls_at_its_floor() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/ch3-1-t445-wbc-qp.json"
    ))
    .unwrap();
    let qp: Qp = serde_json::from_str(&text).unwrap();
    let settings = Settings::for_profile(ToleranceProfile::Mid);
    let s = solve_once(Box::new(solvers::DrIpm::default()), &qp, &settings).unwrap();
    assert_eq!(s.status, Status::Solved, "{:?} {:?}", s.message, s.metrics);
    // Without the rescue attempt too: its held-up centring answers the instance even at δ's floor.
    let fixed = solvers::IpmSettings {
        delta_min: solvers::IpmSettings::default().delta,
        rescue_centring: None,
        ..solvers::IpmSettings::default()
    };
    let s = solve_once(Box::new(solvers::DrIpm::new(fixed.clone())), &qp, &settings).unwrap();
    assert_eq!(s.status, Status::Solved, "{:?} {:?}", s.message, s.metrics);
    let plain = solvers::IpmSettings {
        refinement: solvers::IpmRefinement::Richardson,
        ..fixed
    };
    let s = solve_once(Box::new(solvers::DrIpm::new(plain)), &qp, &settings).unwrap();
    assert_ne!(s.status, Status::Solved, "{:?}", s.metrics);
}
