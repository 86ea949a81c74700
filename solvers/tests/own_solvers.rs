//! The solvers written in this repository, `active-set` and `admm`, beyond the shared battery:
//! seeded random problems with dependent rows and semidefinite P against a tight Clarabel
//! reference, degenerate vertices that make a naive active-set loop cycle, rank-deficient
//! contact rows, the two factorisation strategies, working-set warm starts, infeasibility.
#![allow(clippy::needless_range_loop)]

use solvers::random::{RandomQpSpec, Rng};
use solvers::{
    solve_once, solver_by_name, ActiveConstraint, ActiveSetSettings, ActiveSetSolver, AntiCycling,
    CscMatrix, KktUpdate, Qp, Runner, Settings, Solution, Solver, SolverError, SolverOutput,
    Status, ToleranceProfile,
};

const INF: f64 = f64::INFINITY;

fn dense(rows: usize, cols: usize, v: &[f64]) -> CscMatrix {
    CscMatrix::from_dense(rows, cols, v).unwrap()
}

fn high() -> Settings {
    Settings::for_profile(ToleranceProfile::High)
}

/// ADMM is first order: asked for 1e-8 (it does not test the gap itself) and judged at mid.
fn admm_settings() -> Settings {
    let mut s = Settings::for_profile(ToleranceProfile::Mid);
    s.eps_abs = Some(1e-8);
    s.max_iterations = Some(200_000);
    s
}

fn active_set(settings: ActiveSetSettings) -> Box<dyn Solver> {
    Box::new(ActiveSetSolver::new(settings))
}

fn reference(qp: &Qp) -> Solution {
    let r = solve_once(solver_by_name("clarabel").unwrap(), qp, &high()).unwrap();
    assert!(
        ToleranceProfile::High.success(r.status, &r.metrics),
        "reference: {:?} {:?}",
        r.status,
        r.metrics
    );
    r
}

fn assert_matches(name: &str, s: &Solution, r: &Solution, profile: ToleranceProfile, obj_tol: f64) {
    assert!(
        profile.success(s.status, &s.metrics),
        "{name}: {:?} {:?} {:?}",
        s.status,
        s.metrics,
        s.message
    );
    let f = r.metrics.objective;
    assert!(
        (s.metrics.objective - f).abs() <= obj_tol * (1.0 + f.abs()),
        "{name}: objective {} vs {f}",
        s.metrics.objective
    );
}

/// Seeded random problems of 5 to 120 variables, strictly convex and semidefinite with
/// dependent equality rows: active-set at the high profile, both factorisation strategies.
#[test]
fn active_set_matches_clarabel_on_random_problems() {
    let mut rng = Rng::new(77);
    for &n in &[5usize, 12, 30, 60, 120] {
        for spec in [
            RandomQpSpec::strictly_convex(n),
            RandomQpSpec::semidefinite(n),
        ] {
            let (qp, _) = spec.generate(&mut rng);
            let r = reference(&qp);
            for update in [KktUpdate::Updated, KktUpdate::Recomputed] {
                let opts = ActiveSetSettings {
                    kkt_update: update,
                    ..ActiveSetSettings::default()
                };
                let s = solve_once(active_set(opts), &qp, &high()).unwrap();
                assert_matches(
                    &format!("active-set {update:?} n = {n} rank {}", spec.rank),
                    &s,
                    &r,
                    ToleranceProfile::High,
                    1e-8,
                );
                if spec.rank == n {
                    let scale = 1.0 + r.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    for (a, b) in s.x.iter().zip(&r.x) {
                        assert!((a - b).abs() <= 1e-6 * scale, "x on n = {n}");
                    }
                }
            }
        }
    }
}

/// ADMM on the same kind of problems, at the mid profile.
#[test]
fn admm_matches_clarabel_on_random_problems() {
    let mut rng = Rng::new(78);
    for &n in &[5usize, 12, 30, 60] {
        for spec in [
            RandomQpSpec::strictly_convex(n),
            RandomQpSpec::semidefinite(n),
        ] {
            let (qp, _) = spec.generate(&mut rng);
            let r = reference(&qp);
            let s = solve_once(solver_by_name("admm").unwrap(), &qp, &admm_settings()).unwrap();
            assert_matches(
                &format!("admm n = {n} rank {}", spec.rank),
                &s,
                &r,
                ToleranceProfile::Mid,
                1e-5,
            );
        }
    }
}

/// Beale's (1955) linear program, the classic example on which the simplex method with
/// Dantzig's rule cycles at the degenerate vertex x = 0:
/// min −¾x₄ + 20x₅ − ½x₆ + 6x₇ s.t. ¼x₄ − 8x₅ − x₆ + 9x₇ ≤ 0, ½x₄ − 12x₅ − ½x₆ + 3x₇ ≤ 0,
/// x₆ ≤ 1, x ≥ 0; optimum −5/4 at x = (1, 0, 1, 0).
fn beale() -> Qp {
    Qp::builder(CscMatrix::zeros(4, 4), vec![-0.75, 20.0, -0.5, 6.0])
        .inequalities(
            dense(2, 4, &[0.25, -8.0, -1.0, 9.0, 0.5, -12.0, -0.5, 3.0]),
            vec![0.0, 0.0],
        )
        .bounds(vec![0.0; 4], vec![INF, INF, 1.0, INF])
        .build()
        .unwrap()
}

/// min ½‖x − (0.3, −0.2, 3)‖² over the pyramid below the apex (0, 0, 1) cut by eight planes
/// through the apex (and a ninth, x₃ ≤ 1, also through it): nine constraints active at the
/// optimum, the apex, in three dimensions.
fn pyramid() -> Qp {
    let mut rows = Vec::new();
    let mut h = Vec::new();
    for k in 0..8 {
        let t = k as f64 * std::f64::consts::PI / 4.0;
        // a·(x₁, x₂) + x₃ ≤ 1 passes through (0, 0, 1).
        rows.push(vec![t.cos(), t.sin(), 1.0]);
        h.push(1.0);
    }
    rows.push(vec![0.0, 0.0, 1.0]);
    h.push(1.0);
    Qp::builder(CscMatrix::identity(3), vec![-0.3, 0.2, -3.0])
        .inequalities(CscMatrix::from_rows(3, &rows).unwrap(), h)
        .build()
        .unwrap()
}

/// Four contact points on a rigid foot: 12 acceleration rows [I, −[pᵢ]×] on the foot's 6
/// coordinates, of rank 6, inside a 20-variable problem with friction-like inequalities.
fn contact_problem(rng: &mut Rng) -> Qp {
    let n = 20;
    let mut rows = Vec::new();
    for &(px, pz) in &[(0.1, 0.1), (0.1, -0.1), (-0.1, 0.1), (-0.1, -0.1)] {
        let p = [px, 0.0, pz];
        // Linear acceleration of point p: a + ω̇ × p = a − [p]× ω̇, coordinates (ω̇, a) at 0..6.
        let skew = [[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]];
        for r in 0..3 {
            let mut row = vec![0.0; n];
            for c in 0..3 {
                row[c] = -skew[r][c];
            }
            row[3 + r] = 1.0;
            // The same rows also touch the joint accelerations through a shared Jacobian.
            row[6 + r] = 0.5;
            rows.push(row);
        }
    }
    let x0: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let b: Vec<f64> = rows
        .iter()
        .map(|r| r.iter().zip(&x0).map(|(a, x)| a * x).sum())
        .collect();
    let g_rows: Vec<Vec<f64>> = (0..10)
        .map(|_| {
            (0..n)
                .map(|_| {
                    if rng.uniform() < 0.3 {
                        rng.normal()
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let h: Vec<f64> = g_rows
        .iter()
        .map(|r| r.iter().zip(&x0).map(|(a, x)| a * x).sum::<f64>() + rng.range(0.0, 0.5))
        .collect();
    // Semidefinite cost: only the last 14 variables are penalised.
    let mut p = vec![0.0; n * n];
    for i in 6..n {
        p[i * n + i] = 1.0;
    }
    let q: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    Qp::builder(CscMatrix::from_dense(n, n, &p).unwrap(), q)
        .equalities(CscMatrix::from_rows(n, &rows).unwrap(), b)
        .inequalities(CscMatrix::from_rows(n, &g_rows).unwrap(), h)
        .bounds(vec![-5.0; n], vec![5.0; n])
        .build()
        .unwrap()
}

#[test]
fn degenerate_and_rank_deficient_problems_are_solved() {
    let mut rng = Rng::new(4);
    let contact = contact_problem(&mut rng);
    for (name, qp, objective) in [
        ("beale", beale(), Some(-1.25)),
        (
            "pyramid",
            pyramid(),
            Some(0.5 * (0.09 + 0.04 + 4.0) - 0.5 * (0.09 + 0.04 + 9.0)),
        ),
        ("contact", contact, None),
    ] {
        // Clarabel misses 1e-9 on Beale's degenerate vertex: the known optimum is the
        // reference there.
        let mut r = solve_once(solver_by_name("clarabel").unwrap(), &qp, &high()).unwrap();
        match objective {
            Some(f) => {
                assert!(
                    (r.metrics.objective - f).abs() < 1e-7,
                    "{name}: reference {}",
                    r.metrics.objective
                );
                r.metrics.objective = f;
            }
            None => assert!(
                ToleranceProfile::High.success(r.status, &r.metrics),
                "{name} reference"
            ),
        }
        let s = solve_once(solver_by_name("active-set-primal").unwrap(), &qp, &high()).unwrap();
        assert_matches(
            &format!("active-set on {name}"),
            &s,
            &r,
            ToleranceProfile::High,
            1e-8,
        );
        let s = solve_once(solver_by_name("admm").unwrap(), &qp, &admm_settings()).unwrap();
        assert_matches(
            &format!("admm on {name}"),
            &s,
            &r,
            ToleranceProfile::Mid,
            1e-5,
        );
    }
}

/// Two cones of six planes through the origin of R³ (all active at the apex, gradients
/// dependent), min ½‖x‖² + qᵀx s.t. G x ≤ 0, found by a seeded search on which the literal
/// loop of Fig. 2.1 cycles (see [`naive_loop`]).
fn cones() -> Vec<(Vec<Vec<f64>>, Vec<f64>)> {
    vec![
        (
            vec![
                vec![0.2, -1.0, -1.4],
                vec![1.4, -0.1, 0.8],
                vec![-0.7, -0.5, -0.2],
                vec![-1.8, -0.4, -0.1],
                vec![1.1, -0.6, 0.4],
                vec![2.1, -0.7, -0.5],
            ],
            vec![-2.1, -5.0, -2.9],
        ),
        (
            vec![
                vec![-1.8, 0.4, 0.3],
                vec![0.1, -1.1, 0.0],
                vec![-1.3, 0.2, 0.6],
                vec![2.2, -0.7, 1.2],
                vec![0.9, 0.9, 0.6],
                vec![1.1, 0.0, 0.4],
            ],
            vec![2.5, -2.5, 4.0],
        ),
    ]
}

/// Solves the small dense system `k x = b` (row-major) by Gaussian elimination with partial
/// pivoting.
fn dense_solve(mut k: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let piv = (c..n)
            .max_by(|&i, &j| k[i * n + c].abs().total_cmp(&k[j * n + c].abs()))
            .unwrap();
        for j in 0..n {
            k.swap(c * n + j, piv * n + j);
        }
        b.swap(c, piv);
        for i in c + 1..n {
            let f = k[i * n + c] / k[c * n + c];
            for j in c..n {
                k[i * n + j] -= f * k[c * n + j];
            }
            b[i] -= f * b[c];
        }
    }
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|j| k[c * n + j] * b[j]).sum();
        b[c] = (b[c] - s) / k[c * n + c];
    }
    b
}

/// The thesis's Fig. 2.1 as written, with P = I: solve (2.5) on the working set (regularised
/// by −10⁻¹⁰ I on the multipliers so that dependent rows do not make it singular), add every
/// violated inequality, drop every negative multiplier, stop when neither happens. Returns
/// the iteration at which a working set comes back (a cycle), or `None` if it stopped.
fn naive_loop(g: &[Vec<f64>], q: &[f64], max_iterations: usize) -> Option<usize> {
    let n = q.len();
    let mut w: Vec<usize> = Vec::new();
    let mut seen: Vec<Vec<usize>> = Vec::new();
    for it in 0..max_iterations {
        let mut key = w.clone();
        key.sort_unstable();
        if seen.contains(&key) {
            return Some(it);
        }
        seen.push(key);
        let dim = n + w.len();
        let mut k = vec![0.0; dim * dim];
        let mut b = vec![0.0; dim];
        for i in 0..n {
            k[i * dim + i] = 1.0;
            b[i] = -q[i];
        }
        for (r, &row) in w.iter().enumerate() {
            for j in 0..n {
                k[(n + r) * dim + j] = g[row][j];
                k[j * dim + n + r] = g[row][j];
            }
            k[(n + r) * dim + n + r] = -1e-10;
        }
        let sol = dense_solve(k, b);
        let add: Vec<usize> = (0..g.len())
            .filter(|&j| {
                !w.contains(&j) && g[j].iter().zip(&sol).map(|(a, x)| a * x).sum::<f64>() > 1e-9
            })
            .collect();
        let drop: Vec<usize> = w
            .iter()
            .enumerate()
            .filter(|&(r, _)| sol[n + r] < -1e-9)
            .map(|(_, &j)| j)
            .collect();
        if add.is_empty() && drop.is_empty() {
            return None;
        }
        w.retain(|j| !drop.contains(j));
        w.extend(add);
    }
    None
}

/// The degenerate cones make the literal Fig. 2.1 loop cycle; the active-set solver, with
/// either drop rule, terminates on them with Clarabel's optimum at the high profile.
#[test]
fn degenerate_cones_cycle_the_naive_loop_but_not_the_solver() {
    for (g, q) in cones() {
        assert!(
            naive_loop(&g, &q, 50).is_some(),
            "the naive loop did not cycle on {g:?}"
        );
        let qp = Qp::builder(CscMatrix::identity(3), q.clone())
            .inequalities(CscMatrix::from_rows(3, &g).unwrap(), vec![0.0; g.len()])
            .build()
            .unwrap();
        let r = reference(&qp);
        for rule in [AntiCycling::Bland, AntiCycling::None] {
            let opts = ActiveSetSettings {
                anti_cycling: rule,
                ..ActiveSetSettings::default()
            };
            let s = solve_once(active_set(opts), &qp, &high()).unwrap();
            assert_matches(
                &format!("active-set {rule:?}"),
                &s,
                &r,
                ToleranceProfile::High,
                1e-8,
            );
            assert!(s.iterations < 50, "{rule:?}: {} iterations", s.iterations);
        }
        let s = solve_once(solver_by_name("admm").unwrap(), &qp, &admm_settings()).unwrap();
        assert_matches("admm", &s, &r, ToleranceProfile::Mid, 1e-5);
    }
}

/// Checks (y, z, z_box) as a Farkas certificate of `qp`: Aᵀy + Gᵀz + z_box ≈ 0 with z ≥ 0,
/// z_box of the sign of an existing bound, and bᵀy + hᵀz + lbᵀz_box⁻ + ubᵀz_box⁺ < 0.
fn is_farkas(qp: &Qp, s: &Solution, tol: f64) -> bool {
    let norm =
        s.y.iter()
            .chain(&s.z)
            .chain(&s.z_box)
            .fold(0.0f64, |m, v| m.max(v.abs()));
    if norm == 0.0 {
        return false;
    }
    let mut r = vec![0.0; qp.n()];
    qp.a().tmul_add(1.0 / norm, &s.y, &mut r);
    qp.g().tmul_add(1.0 / norm, &s.z, &mut r);
    let mut value: f64 = qp.b().iter().zip(&s.y).map(|(b, y)| b * y).sum();
    for (i, &z) in s.z.iter().enumerate() {
        if z < -tol * norm {
            return false;
        }
        if z != 0.0 {
            value += qp.h()[i] * z;
        }
    }
    for i in 0..qp.n() {
        let zb = s.z_box[i];
        r[i] += zb / norm;
        if zb < 0.0 {
            if !qp.lb()[i].is_finite() {
                return false;
            }
            value += qp.lb()[i] * zb;
        } else if zb > 0.0 {
            if !qp.ub()[i].is_finite() {
                return false;
            }
            value += qp.ub()[i] * zb;
        }
    }
    r.iter().all(|v| v.abs() < tol) && value / norm < -tol
}

#[test]
fn infeasibility_certificates_are_valid() {
    // Random feasible constraints plus one contradicting row: a·x ≤ −1 − max over the box.
    let mut rng = Rng::new(21);
    let (base, _) = RandomQpSpec::strictly_convex(15).generate(&mut rng);
    let n = base.n();
    let (p, q, g, mut h, a, b, lb, ub) = base.into_parts();
    let mut rows = g.to_rows();
    // x₀ + x₁ ≥ 3 and x₀ + x₁ ≤ 1 together.
    let mut r1 = vec![0.0; n];
    r1[0] = 1.0;
    r1[1] = 1.0;
    rows.push(r1.clone());
    h.push(1.0);
    rows.push(r1.iter().map(|v| -v).collect());
    h.push(-3.0);
    let qp = Qp::builder(p, q)
        .equalities(a, b)
        .inequalities(CscMatrix::from_rows(n, &rows).unwrap(), h)
        .bounds(lb, ub)
        .build()
        .unwrap();
    // ADMM's certificate is the last δy, exact to its infeasibility tolerance (1e-4).
    for (name, settings, tol) in [
        ("active-set-primal", high(), 1e-8),
        ("admm", admm_settings(), 1e-4),
    ] {
        let s = solve_once(solver_by_name(name).unwrap(), &qp, &settings).unwrap();
        assert_eq!(
            s.status,
            Status::PrimalInfeasible,
            "{name}: {:?}",
            s.message
        );
        assert!(
            is_farkas(&qp, &s, tol),
            "{name}: not a certificate: y {:?} z {:?} z_box {:?}",
            s.y,
            s.z,
            s.z_box
        );
    }
}

#[test]
fn unbounded_directions_are_rays() {
    // min −x₀ + x₁² s.t. x₀ − x₂ ≤ 1, x₂ ≥ 0, x₁ free: unbounded along every d with
    // 0 < d₀ ≤ d₂, d₁ = 0.
    let p = dense(3, 3, &[0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0]);
    let qp = Qp::builder(p, vec![-1.0, 0.0, 0.0])
        .inequalities(dense(1, 3, &[1.0, 0.0, -1.0]), vec![1.0])
        .bounds(vec![-INF, -INF, 0.0], vec![INF, INF, INF])
        .build()
        .unwrap();
    for (name, settings) in [("active-set-primal", high()), ("admm", admm_settings())] {
        let s = solve_once(solver_by_name(name).unwrap(), &qp, &settings).unwrap();
        assert_eq!(s.status, Status::DualInfeasible, "{name}: {:?}", s.message);
        let d = &s.x;
        let norm = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(norm > 0.0, "{name}: no ray");
        let tol = 1e-4 * norm;
        assert!(
            d[0] > tol && d[0] - d[2] <= tol && d[2] >= -tol && d[1].abs() <= tol,
            "{name}: ray {d:?}"
        );
    }
}

#[test]
fn bad_settings_and_non_convex_costs_are_setup_errors() {
    let qp = beale();
    let bad = ActiveSetSettings {
        proximal_weight: -1.0,
        ..ActiveSetSettings::default()
    };
    let e = solve_once(active_set(bad), &qp, &high()).unwrap_err();
    assert!(matches!(e, SolverError::InvalidSettings(_)), "{e}");
    assert!(e.to_string().contains("proximal_weight"));
    let bad = solvers::AdmmSettings {
        alpha: 2.5,
        ..solvers::AdmmSettings::default()
    };
    let e = solve_once(Box::new(solvers::AdmmSolver::new(bad)), &qp, &high()).unwrap_err();
    assert!(matches!(e, SolverError::InvalidSettings(_)), "{e}");
    assert!(e.to_string().contains("alpha"));
    // A concave cost: P = −I.
    let concave = Qp::builder(dense(2, 2, &[-1.0, 0.0, 0.0, -1.0]), vec![0.0, 0.0])
        .bounds(vec![-1.0; 2], vec![1.0; 2])
        .build()
        .unwrap();
    let e = solve_once(
        solver_by_name("active-set-primal").unwrap(),
        &concave,
        &high(),
    )
    .unwrap_err();
    assert!(matches!(e, SolverError::SetupFailed(_)), "{e}");
    assert!(e.to_string().contains("semidefinite"));
}

/// Both dense active-set methods refuse a problem past their size limit at setup, before
/// they allocate their n × n factors; the dual method takes one variable fewer (the primal
/// one does too, but its 3000 bound steps take a minute).
#[test]
fn the_dense_methods_refuse_problems_past_their_size_limit() {
    let diagonal = |n: usize| {
        let idx: Vec<usize> = (0..n).collect();
        let p = CscMatrix::from_triplets(n, n, &idx, &idx, &vec![1.0; n]).unwrap();
        Qp::builder(p, vec![1.0; n])
            .bounds(vec![0.0; n], vec![INF; n])
            .build()
            .unwrap()
    };
    let (over, at) = (
        diagonal(solvers::MAX_DENSE_VARIABLES + 1),
        diagonal(solvers::MAX_DENSE_VARIABLES),
    );
    for name in ["active-set-primal", "active-set-dual"] {
        let e = solve_once(solver_by_name(name).unwrap(), &over, &high()).unwrap_err();
        assert!(matches!(e, SolverError::SetupFailed(_)), "{name}: {e}");
        assert!(
            e.to_string().contains("limited to 3000 variables"),
            "{name}: {e}"
        );
    }
    let s = solve_once(solver_by_name("active-set-dual").unwrap(), &at, &high()).unwrap();
    assert_eq!(s.status, Status::Solved);
    assert!(s.x.iter().all(|&v| v == 0.0), "the optimum is x = 0");
}

/// A working set and point handed over explicitly: the next problem of a small change is
/// solved from them in fewer iterations, to the same optimum.
#[test]
fn a_given_working_set_warm_starts_the_active_set_solver() {
    let mut rng = Rng::new(31);
    let (qp, _) = RandomQpSpec::strictly_convex(40).generate(&mut rng);
    let mut solver = ActiveSetSolver::default();
    solver.setup(&qp, &high()).unwrap();
    let mut first = SolverOutput::default();
    solver.solve(&mut first);
    assert_eq!(first.status, Some(Status::Solved));
    let set: Vec<ActiveConstraint> = solver.working_set().to_vec();
    assert!(!set.is_empty());
    // Every constraint of the working set is active at the solution.
    for c in &set {
        let active = match *c {
            ActiveConstraint::Inequality(i) => {
                let mut gx = vec![0.0; qp.n_ineq()];
                qp.g().mul_add(1.0, &first.x, &mut gx);
                (gx[i] - qp.h()[i]).abs() < 1e-8
            }
            ActiveConstraint::Lower(i) => (first.x[i] - qp.lb()[i]).abs() < 1e-8,
            ActiveConstraint::Upper(i) => (first.x[i] - qp.ub()[i]).abs() < 1e-8,
        };
        assert!(active, "{c:?} is not active");
    }
    let mut next = qp.clone();
    next.set_q(&qp.q().iter().map(|v| v + 1e-3).collect::<Vec<_>>())
        .unwrap();
    solver.update(&next).unwrap();
    assert!(solver.warm_start_from(&first.x, &set));
    let mut warm = SolverOutput::default();
    solver.solve(&mut warm);
    let cold = solve_once(solver_by_name("active-set-primal").unwrap(), &next, &high()).unwrap();
    assert_eq!(warm.status, Some(Status::Solved));
    assert!(
        warm.iterations < cold.iterations / 2,
        "warm {} cold {}",
        warm.iterations,
        cold.iterations
    );
    let fw = next.objective(&warm.x);
    assert!((fw - cold.metrics.objective).abs() < 1e-9 * (1.0 + fw.abs()));
    // A point of the wrong size is refused.
    assert!(!solver.warm_start_from(&[0.0], &set));
}

/// The runner's `update` path keeps the active-set and ADMM solutions right when only the
/// vectors change, and when the matrices change too.
#[test]
fn updates_with_new_vectors_or_new_matrices_stay_right() {
    let mut rng = Rng::new(41);
    let (qp, _) = RandomQpSpec::semidefinite(24).generate(&mut rng);
    let (p, q, g, h, a, b, lb, ub) = qp.clone().into_parts();
    let mut p2 = p.clone();
    p2.values_mut().iter_mut().for_each(|v| *v *= 1.5);
    let scaled = Qp::builder(p2, q.clone())
        .equalities(a, b)
        .inequalities(g, h)
        .bounds(lb, ub)
        .build()
        .unwrap();
    let mut shifted = qp.clone();
    shifted
        .set_q(&q.iter().map(|v| v - 0.2).collect::<Vec<_>>())
        .unwrap();
    for (name, settings, profile, tol) in [
        ("active-set-primal", high(), ToleranceProfile::High, 1e-8),
        ("admm", admm_settings(), ToleranceProfile::Mid, 1e-5),
    ] {
        let mut runner = Runner::new(solver_by_name(name).unwrap(), settings.clone());
        for problem in [&qp, &shifted, &scaled, &qp] {
            let s = runner.solve(problem, None).unwrap();
            let r = reference(problem);
            assert_matches(&format!("{name} via update"), &s, &r, profile, tol);
        }
    }
}

/// dr-ipm's crossover (`ipm/polish.rs`): stopped by a small iteration limit, the interior
/// point's last iterate already tells the active rows apart (z > s), and the QP solved on them
/// is the reference's solution to the high profile; without the crossover the same solve ends
/// at the limit. Strictly convex and semidefinite problems (dependent equality rows, boxes).
#[test]
fn the_interior_points_crossover_finishes_from_an_identified_face() {
    use solvers::{DrIpm, IpmSettings};
    let mut rng = Rng::new(41);
    let mut crossed = 0;
    for n in [12, 30, 60] {
        for spec in [
            RandomQpSpec::strictly_convex(n),
            RandomQpSpec::semidefinite(n),
        ] {
            let (qp, _) = spec.generate(&mut rng);
            let r = reference(&qp);
            let mut settings = high();
            // Enough iterations to identify the face, too few to meet 1e-9.
            settings.max_iterations = Some(7);
            let with = solve_once(Box::new(DrIpm::default()), &qp, &settings).unwrap();
            let without = solve_once(
                Box::new(DrIpm::new(IpmSettings {
                    polish: false,
                    fallback_equilibration: None,
                    ..IpmSettings::default()
                })),
                &qp,
                &settings,
            )
            .unwrap();
            if without.status == Status::Solved {
                continue;
            }
            crossed += 1;
            let name = format!("n = {n} rank {}", spec.rank);
            assert_matches(&name, &with, &r, ToleranceProfile::High, 1e-9);
            let dx = with
                .x
                .iter()
                .zip(&r.x)
                .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
            assert!(dx < 1e-6, "{name}: |x - x_ref| = {dx:e}");
        }
    }
    assert!(crossed >= 2, "only {crossed} problems needed the crossover");
}
