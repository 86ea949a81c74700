//! Warm starts through the `Solver` trait: along a sequence of 200 slowly varying QPs (a
//! random problem whose q and h drift smoothly), every solver started from the previous
//! solution returns the same solutions as when started cold, within its tolerance.

use solvers::random::drifting_sequence;
use solvers::{
    solver_by_name, DrIpm, IpmSettings, IpmStart, Qp, Runner, Settings, Solution, Solver,
    ToleranceProfile, WarmStart,
};

/// Runs the sequence with one runner, warm-started from the previous solution when `warm`.
fn run(solver: Box<dyn Solver>, settings: &Settings, seq: &[Qp], warm: bool) -> Vec<Solution> {
    let mut settings = settings.clone();
    settings.warm_start = warm;
    let mut runner = Runner::new(solver, settings);
    let mut previous: Option<WarmStart> = None;
    let mut out = Vec::with_capacity(seq.len());
    for qp in seq {
        let s = runner.solve(qp, previous.as_ref()).unwrap();
        previous = Some(WarmStart::from_solution(&s));
        out.push(s);
    }
    out
}

fn settings_for(name: &str) -> (Settings, ToleranceProfile, f64) {
    match name {
        "admm" | "osqp" => {
            let mut s = Settings::for_profile(ToleranceProfile::Mid);
            s.eps_abs = Some(1e-8);
            s.max_iterations = Some(200_000);
            (s, ToleranceProfile::Mid, 1e-5)
        }
        _ => (
            Settings::for_profile(ToleranceProfile::High),
            ToleranceProfile::High,
            1e-7,
        ),
    }
}

fn solver(name: &str, warm: bool) -> Box<dyn Solver> {
    if name == "dr-ipm" && warm {
        Box::new(DrIpm::new(IpmSettings {
            start: IpmStart::Warm,
            ..IpmSettings::default()
        }))
    } else {
        solver_by_name(name).unwrap()
    }
}

#[test]
fn warm_started_sequences_give_the_cold_solutions() {
    let seq = drifting_sequence(30, 200, 11);
    for name in solvers::SOLVER_NAMES {
        let (settings, profile, tol) = settings_for(name);
        let cold = run(solver(name, false), &settings, &seq, false);
        let warm = run(solver(name, true), &settings, &seq, true);
        for (k, (c, w)) in cold.iter().zip(&warm).enumerate() {
            assert!(
                profile.success(c.status, &c.metrics),
                "{name} cold, step {k}: {:?} {:?}",
                c.status,
                c.metrics
            );
            assert!(
                profile.success(w.status, &w.metrics),
                "{name} warm, step {k}: {:?} {:?}",
                w.status,
                w.metrics
            );
            let f = c.metrics.objective;
            assert!(
                (w.metrics.objective - f).abs() <= tol * (1.0 + f.abs()),
                "{name} step {k}: objective {} warm vs {f} cold",
                w.metrics.objective
            );
            // Strictly convex: the minimiser is unique.
            let scale = 1.0 + c.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in w.x.iter().zip(&c.x) {
                assert!(
                    (a - b).abs() <= 100.0 * tol.sqrt() * scale,
                    "{name} step {k}: x differs"
                );
            }
        }
    }
}

/// The active-set solver started from the previous point and working set needs fewer
/// iterations over the sequence than started cold (a count, not a time).
#[test]
fn warm_started_active_set_takes_fewer_iterations() {
    let seq = drifting_sequence(30, 60, 12);
    let (settings, _, _) = settings_for("active-set-primal");
    let cold: u32 = run(solver("active-set-primal", false), &settings, &seq, false)
        .iter()
        .map(|s| s.iterations)
        .sum();
    let warm: u32 = run(solver("active-set-primal", true), &settings, &seq, true)
        .iter()
        .map(|s| s.iterations)
        .sum();
    assert!(warm * 2 < cold, "warm {warm} iterations, cold {cold}");
}
