//! The `admm` solver on the thesis's elastic form (3.31) in miniature: core variables, rows
//! weighted by 1000, 100 and 1, one pair of elastic slacks per row with γ = 1e6 on each and a
//! quadratic cost of 1e-6 — the scale that defeats an ADMM with one ρ (the slack bounds'
//! multipliers must reach γ while the rest of the problem is of order one). Checked against a
//! tight Clarabel solve; warm starts along a drifting sequence carry ρ.

use solvers::random::Rng;
use solvers::{
    solve_once, solver_by_name, AdmmSettings, AdmmSolver, CscMatrix, Qp, Settings, Solution,
    Solver, SolverOutput, ToleranceProfile, WarmStart,
};

const GAMMA: f64 = 1e6;
const EPS: f64 = 1e-6;
const N_CORE: usize = 10;
const WEIGHTS: [f64; 6] = [1000.0, 1000.0, 100.0, 100.0, 1.0, 1.0];
const N_INEQ: usize = 4;

/// The elastic QP of seed `seed`: x = [core; u₁; v₁; u₂; v₂], A_c x_c − b + u₁ − v₁ = 0,
/// G_c x_c − h + u₂ − v₂ ≤ 0, slacks ≥ 0, cost ½‖x_c‖² + ε/2 ‖slacks‖² + γ Σ slacks. With
/// `conflict`, row 1 repeats row 0 with another right-hand side, so that no x_c meets both and
/// the slacks of one of them are active; `shift` moves b (a sequence of ticks).
fn elastic(seed: u64, conflict: bool, shift: f64) -> Qp {
    let mut rng = Rng::new(seed);
    let me = WEIGHTS.len();
    let n = N_CORE + 2 * me + 2 * N_INEQ;
    let mut a = vec![0.0; me * n];
    let mut b = vec![0.0; me];
    for i in 0..me {
        for j in 0..N_CORE {
            a[i * n + j] = WEIGHTS[i] * rng.normal();
        }
        b[i] = WEIGHTS[i] * (rng.normal() + shift);
        a[i * n + N_CORE + i] = 1.0;
        a[i * n + N_CORE + me + i] = -1.0;
    }
    if conflict {
        for j in 0..N_CORE {
            a[n + j] = a[j];
        }
        b[1] = b[0] + WEIGHTS[0] * 0.5;
    }
    let mut g = vec![0.0; N_INEQ * n];
    let mut h = vec![0.0; N_INEQ];
    for i in 0..N_INEQ {
        for j in 0..N_CORE {
            g[i * n + j] = rng.normal();
        }
        h[i] = 0.1 * rng.uniform();
        g[i * n + N_CORE + 2 * me + i] = 1.0;
        g[i * n + N_CORE + 2 * me + N_INEQ + i] = -1.0;
    }
    let mut p = vec![0.0; n * n];
    let mut q = vec![0.0; n];
    let mut lb = vec![f64::NEG_INFINITY; n];
    for j in 0..n {
        if j < N_CORE {
            p[j * n + j] = 1.0;
        } else {
            p[j * n + j] = EPS;
            q[j] = GAMMA;
            lb[j] = 0.0;
        }
    }
    let dense = |r, c, v: &[f64]| CscMatrix::from_dense(r, c, v).unwrap();
    Qp::builder(dense(n, n, &p), q)
        .equalities(dense(me, n, &a), b)
        .inequalities(dense(N_INEQ, n, &g), h)
        .bounds(lb, vec![f64::INFINITY; n])
        .build()
        .unwrap()
}

fn mid() -> Settings {
    Settings::for_profile(ToleranceProfile::Mid)
}

fn reference(qp: &Qp) -> Solution {
    let high = Settings::for_profile(ToleranceProfile::High);
    let r = solve_once(solver_by_name("dr-ipm").unwrap(), qp, &high).unwrap();
    // At γ = 1e6 the objective is up to 5e8: high accuracy is out of reach in double
    // precision, and dr-ipm may stop on that; its point is judged at mid.
    assert!(
        r.metrics.within(1e-6),
        "reference: {:?} {:?}",
        r.status,
        r.metrics
    );
    r
}

fn assert_solves(s: &Solution, r: &Solution, what: &str) {
    assert!(
        ToleranceProfile::Mid.success(s.status, &s.metrics),
        "{what}: {:?} {:?} after {} iterations",
        s.status,
        s.metrics,
        s.iterations
    );
    let f = r.metrics.objective;
    assert!(
        (s.metrics.objective - f).abs() <= 1e-6 * f.abs().max(1.0),
        "{what}: objective {} vs {f}",
        s.metrics.objective
    );
}

#[test]
fn the_elastic_form_is_solved_at_mid() {
    for seed in 0..4 {
        for conflict in [false, true] {
            let qp = elastic(seed, conflict, 0.0);
            let r = reference(&qp);
            let s = solve_once(solver_by_name("admm").unwrap(), &qp, &mid()).unwrap();
            assert_solves(&s, &r, &format!("seed {seed} conflict {conflict}"));
            if conflict {
                // One of the two conflicting rows is met only through its slacks.
                let me = WEIGHTS.len();
                let slack = |i: usize| s.x[N_CORE + i] + s.x[N_CORE + me + i];
                assert!(
                    slack(0).max(slack(1)) > 1e-3,
                    "seed {seed}: slacks {} {}",
                    slack(0),
                    slack(1)
                );
            }
        }
    }
}

#[test]
fn warm_starts_along_a_sequence_carry_rho() {
    let seq: Vec<Qp> = (0..12)
        .map(|k| elastic(7, k % 4 == 3, 0.002 * k as f64))
        .collect();
    let mut cold_iterations = 0;
    let mut warm_iterations = 0;
    let mut warm_factorizations = 0;
    let mut admm = AdmmSolver::new(AdmmSettings::default());
    let mut settings = mid();
    settings.warm_start = true;
    admm.setup(&seq[0], &settings).unwrap();
    let mut out = SolverOutput::default();
    let mut previous: Option<WarmStart> = None;
    for (k, qp) in seq.iter().enumerate() {
        let r = reference(qp);
        let cold = solve_once(solver_by_name("admm").unwrap(), qp, &mid()).unwrap();
        assert_solves(&cold, &r, &format!("cold, step {k}"));
        cold_iterations += cold.iterations;
        if k > 0 {
            let before = admm.rho().unwrap();
            admm.update(qp).unwrap();
            // The update keeps the adapted ρ of the last solve.
            assert_eq!(admm.rho().unwrap(), before, "step {k}");
            assert!(admm.warm_start(previous.as_ref().unwrap()));
        }
        admm.solve(&mut out);
        let mut warm = Solution::empty();
        warm.x = out.x.clone();
        warm.y = out.y.clone();
        warm.z = out.z.clone();
        warm.z_box = out.z_box.clone();
        warm.status = out.status.unwrap();
        warm.iterations = out.iterations;
        warm.metrics = solvers::compute_metrics(qp, &out.x, &out.y, &out.z, &out.z_box);
        assert_solves(&warm, &r, &format!("warm, step {k}"));
        if k > 0 {
            warm_iterations += out.iterations;
            warm_factorizations += out.factorizations;
        }
        previous = Some(WarmStart::from_solution(&warm));
    }
    let cold_rest = cold_iterations
        - solve_once(solver_by_name("admm").unwrap(), &seq[0], &mid())
            .unwrap()
            .iterations;
    assert!(
        warm_iterations < cold_rest,
        "warm {warm_iterations} iterations, cold {cold_rest}"
    );
    // Warm-started solves mostly keep the factorisation of the carried ρ.
    assert!(
        warm_factorizations < 11 * 3,
        "{warm_factorizations} factorisations over 11 warm solves"
    );
}
