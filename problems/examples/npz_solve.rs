//! Solves problems of a peers export folder (`hqpbench peers export`, `hqpbench battery
//! --export`: one `problems/<name>.npz` each) with solvers of the suite, printing status,
//! iterations and metrics — for looking into one problem a report flags.
//!
//! ```text
//! cargo run --release -p hqp-problems --example npz_solve -- --solvers dr-ipm --tol mid FILE.npz…
//! ```

use solvers::{solve_once, solver_by_name, Settings, ToleranceProfile};

fn main() {
    // The suite's allocator policy for timed runs (solvers::memory).
    solvers::memory::hold_freed_memory();
    let mut solvers = vec!["dr-ipm".to_string()];
    let mut tol = ToleranceProfile::Mid;
    let mut files = Vec::new();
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
            _ => files.push(a),
        }
    }
    for f in &files {
        let qp = problems::npz::read_peers_qp(std::path::Path::new(f)).expect("a peers npz");
        for s in &solvers {
            let mut settings = Settings::for_profile(tol);
            settings.verbose = std::env::var("VERBOSE").is_ok();
            match solve_once(solver_by_name(s).expect("a solver"), &qp, &settings) {
                Ok(sol) => println!(
                    "{f} {s} {} ok {} it {} p {:.1e} d {:.1e} g {:.1e} obj {:.6e} {}",
                    sol.status.name(),
                    tol.success(sol.status, &sol.metrics),
                    sol.iterations,
                    sol.metrics.primal_residual,
                    sol.metrics.dual_residual,
                    sol.metrics.duality_gap,
                    sol.metrics.objective,
                    sol.message.unwrap_or_default()
                ),
                Err(e) => println!("{f} {s} setup error: {e}"),
            }
        }
    }
}
