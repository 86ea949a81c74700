//! The solvers written in this repository, `active-set` and `admm`, beyond the shared battery:
//! seeded random problems with dependent rows and semidefinite P against a tight Clarabel
//! reference, degenerate vertices that make a naive active-set loop cycle, rank-deficient
//! contact rows, the two factorisation strategies, working-set warm starts, infeasibility.

use solvers::random::{RandomQpSpec, Rng};
use solvers::{
    solve_once, solver_by_name, ActiveConstraint, ActiveSetSettings, ActiveSetSolver, AntiCycling,
    CscMatrix, KktUpdate, Qp, Runner, Settings, Solution, Solver, Status, ToleranceProfile,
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
    let r = solve_once(solver_by_name("clarabel").unwrap(), qp, &high());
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
                let s = solve_once(active_set(opts), &qp, &high());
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
