//! Solves corpus instances (their JSON files) with solvers of this crate, repeatedly, and
//! prints the fastest setup + solve, the status and the metrics: a profiling harness that
//! needs nothing but this crate (`perf record cargo run --release --example corpus_solve`).
//!
//! ```text
//! cargo run --release -p hqp-solvers --example corpus_solve -- \
//!     --solvers dr-ipm,active-set-dual --tol mid --repeat 20 FILE.json [FILE.json …]
//! ```

use std::time::Duration;

use solvers::hqp::{Hqp, HqpCascade};
use solvers::{solver_by_name, Qp, Runner, Settings, ToleranceProfile};

/// The solver `name`, with settings the environment may change for experiments: dr-ipm's
/// IPM_REFINE, IPM_PRED_REFINE, IPM_REFINE_FRACTION, IPM_DELTA, IPM_DELTA_MIN,
/// IPM_INFEASIBILITY_TOL, IPM_RESCUE (a σ floor, or anything else for none),
/// IPM_CENTRING_FLOOR, IPM_FIXED_DELTA, IPM_KEEP_SCALING, IPM_ELIMINATE=0, IPM_REFINEMENT
/// (richardson, gmres or on-stall), IPM_GMRES_ATTEMPT=0, IPM_CARRY_GMRES=0; active-set-dual's
/// ASD_SCALING (Ruiz passes). DUMP_SOLUTION=DIR writes each QP's last point (x, y, z, z_box)
/// to DIR/NAME.SOLVER.json. DUMP_LEVELS=DIR writes each level QP a cascade over a solver built
/// (the earlier levels held at the points that solver reached) to DIR/NAME.SOLVER.levelK.json, a
/// corpus-instance file this program solves again.
fn make(name: &str) -> Box<dyn solvers::Solver> {
    if name == "dr-ipm" {
        let mut o = solvers::IpmSettings::default();
        if let Some(r) = std::env::var("IPM_REFINE")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.refinement_max = r;
        }
        match std::env::var("IPM_REFINEMENT").as_deref() {
            Ok("richardson") => o.refinement = solvers::IpmRefinement::Richardson,
            Ok("gmres") => o.refinement = solvers::IpmRefinement::Gmres,
            Ok("on-stall") => o.refinement = solvers::IpmRefinement::GmresOnStall,
            _ => {}
        }
        if std::env::var("IPM_GMRES_ATTEMPT").is_ok_and(|v| v == "0") {
            o.gmres_attempt = false;
        }
        if std::env::var("IPM_CARRY_GMRES").is_ok_and(|v| v == "0") {
            o.carry_gmres = false;
        }
        if let Some(r) = std::env::var("IPM_PRED_REFINE")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.predictor_refinement_max = r;
        }
        if let Some(r) = std::env::var("IPM_REFINE_FRACTION")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.refinement_fraction = r;
        }
        if let Some(r) = std::env::var("IPM_DELTA").ok().and_then(|v| v.parse().ok()) {
            o.delta = r;
        }
        if let Some(r) = std::env::var("IPM_DELTA_MIN")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.delta_min = r;
        }
        if let Some(r) = std::env::var("IPM_INFEASIBILITY_TOL")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.infeasibility_tol = r;
        }
        if let Ok(v) = std::env::var("IPM_RESCUE") {
            o.rescue_centring = v.parse().ok();
        }
        if let Some(v) = std::env::var("IPM_CENTRING_FLOOR")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            o.centring_floor = v;
        }
        if std::env::var("IPM_FIXED_DELTA").is_ok() {
            o.delta_min = o.delta;
        }
        if std::env::var("IPM_KEEP_SCALING").is_ok() {
            o.rescale_on_update = false;
        }
        if std::env::var("IPM_ELIMINATE").is_ok_and(|v| v == "0") {
            o.eliminate_singletons = false;
        }
        return Box::new(solvers::DrIpm::new(o));
    }
    if name == "active-set-dual" {
        if let Some(k) = std::env::var("ASD_SCALING")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            return Box::new(solvers::DualActiveSetSolver::new(
                solvers::DualActiveSetSettings {
                    scaling_iterations: k,
                    ..Default::default()
                },
            ));
        }
    }
    solver_by_name(name).expect("a solver")
}

fn main() {
    // The suite's allocator policy for timed runs (solvers::memory).
    solvers::memory::hold_freed_memory();
    let mut solvers = vec!["dr-ipm".to_string()];
    let mut tol = ToleranceProfile::Mid;
    let mut repeat = 1;
    let mut files = Vec::new();
    let mut dense_only = false;
    let mut sequence = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--solvers" => {
                solvers = args
                    .next()
                    .expect("--solvers needs a list")
                    .split(',')
                    .map(str::to_string)
                    .collect()
            }
            "--tol" => {
                tol = ToleranceProfile::from_name(&args.next().expect("--tol needs a name"))
                    .expect("a tolerance profile")
            }
            "--repeat" => {
                repeat = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--repeat needs a count")
            }
            "--dense-only" => dense_only = true,
            // One cascade (HQPs) kept across the files, in order, as a controller keeps it.
            "--sequence" => sequence = true,
            _ => files.push(a),
        }
    }
    let mut kept: Option<HqpCascade> = None;
    for f in &files {
        let v: serde_json::Value = if f.ends_with(".mat") {
            let p = solvers::maros::load(std::path::Path::new(f)).expect("a Maros–Meszaros file");
            if dense_only && !solvers::maros::Subset::Dense.contains(&p.qp) {
                continue;
            }
            serde_json::json!({"instance": {"id": p.name, "problem": {"qp": p.qp}}})
        } else {
            let text = std::fs::read_to_string(f).expect("readable file");
            serde_json::from_str(&text).expect("JSON")
        };
        let problem = &v["instance"]["problem"];
        let name = v["instance"]["id"].as_str().unwrap_or(f).to_string();
        for s in &solvers {
            let mut settings = Settings::for_profile(tol);
            settings.verbose = std::env::var("VERBOSE").is_ok();
            if let Some(qp) = problem.get("qp") {
                let qp: Qp = serde_json::from_value(qp.clone()).expect("a QP");
                let mut best = Duration::MAX;
                let (mut best_setup, mut best_solve) = (Duration::MAX, Duration::MAX);
                let mut last = None;
                let mut failed = None;
                for _ in 0..repeat {
                    let mut r = Runner::new(make(s), settings.clone());
                    let sol = match r.solve(&qp, None) {
                        Ok(sol) => sol,
                        Err(e) => {
                            failed = Some(e);
                            break;
                        }
                    };
                    best = best.min(sol.setup_time + sol.solve_time);
                    best_setup = best_setup.min(sol.setup_time);
                    best_solve = best_solve.min(sol.solve_time);
                    last = Some(sol);
                }
                if let Some(e) = failed {
                    println!("{name:40} {s:16} setup_error      ok false {e}");
                    continue;
                }
                let sol = last.expect("one run");
                if let Ok(dir) = std::env::var("DUMP_SOLUTION") {
                    let path = std::path::Path::new(&dir).join(format!("{name}.{s}.json"));
                    let point = serde_json::json!({
                        "x": sol.x, "y": sol.y, "z": sol.z, "z_box": sol.z_box,
                    });
                    std::fs::write(&path, point.to_string()).expect("a writable DUMP_SOLUTION");
                }
                println!(
                    "{name:40} {s:16} {:16} ok {:5} it {:4} {:9.1} µs (setup {:.1}, solve {:.1})  p {:.1e} d {:.1e} g {:.1e} {}",
                    sol.status.name(),
                    tol.success(sol.status, &sol.metrics),
                    sol.iterations,
                    best.as_secs_f64() * 1e6,
                    best_setup.as_secs_f64() * 1e6,
                    best_solve.as_secs_f64() * 1e6,
                    sol.metrics.primal_residual,
                    sol.metrics.dual_residual,
                    sol.metrics.duality_gap,
                    sol.message.unwrap_or_default()
                );
            } else if let Some(h) = problem.get("hqp") {
                let hqp: Hqp = serde_json::from_value(h.clone()).expect("an HQP");
                let mut best = Duration::MAX;
                let mut best_wall = Duration::MAX;
                let mut last = None;
                for _ in 0..repeat {
                    let sol = if sequence {
                        let c = kept.get_or_insert_with(|| {
                            if solvers::HQP_SOLVER_NAMES.contains(&s.as_str()) {
                                return HqpCascade::new(s, settings.clone()).expect("a method");
                            }
                            let name = s.clone();
                            HqpCascade::with_factory(
                                s,
                                Box::new(move || make(&name)),
                                settings.clone(),
                            )
                        });
                        c.solve(&hqp)
                    } else {
                        let solver = s.clone();
                        let mut c = if solvers::HQP_SOLVER_NAMES.contains(&s.as_str()) {
                            HqpCascade::new(s, settings.clone()).expect("a method")
                        } else {
                            HqpCascade::with_factory(
                                s,
                                Box::new(move || make(&solver)),
                                settings.clone(),
                            )
                            .with_level_warm_starts(std::env::var("LEVEL_WARM").is_ok())
                        };
                        let sol = c.solve(&hqp);
                        if let Ok(dir) = std::env::var("DUMP_LEVELS") {
                            dump_levels(&c, &dir, &name, s);
                        }
                        sol
                    };
                    best = best.min(sol.solver_time);
                    best_wall = best_wall.min(sol.wall_time);
                    last = Some(sol);
                }
                let sol = last.expect("one run");
                let levels: Vec<String> = sol
                    .levels
                    .iter()
                    .map(|l| {
                        format!(
                            "{}:{}/{}it/{:.0}µs",
                            l.name,
                            l.status.name(),
                            l.iterations,
                            (l.setup_time + l.solve_time).as_secs_f64() * 1e6
                        )
                    })
                    .collect();
                // The levels' setup + solve first (what the suite's reports time), then the
                // cascade's wall time with the level QPs' building (fastest of the repeats).
                println!(
                    "{name:40} {s:16} {:16} {:9.1} µs  {}  wall {:.1}µs",
                    sol.status.name(),
                    best.as_secs_f64() * 1e6,
                    levels.join(" "),
                    best_wall.as_secs_f64() * 1e6
                );
            }
        }
    }
}

/// The level QPs of a cascade's last solve as corpus-instance files (see DUMP_LEVELS).
fn dump_levels(c: &HqpCascade, dir: &str, name: &str, solver: &str) {
    let mut k = 0;
    while let Some(qp) = c.level_qp(k) {
        let id = format!("{name}.{solver}.level{k}");
        let path = std::path::Path::new(dir).join(format!("{id}.json"));
        let v = serde_json::json!({"instance": {"id": id, "problem": {"qp": qp}}});
        std::fs::write(&path, v.to_string()).expect("a writable DUMP_LEVELS");
        k += 1;
    }
}
