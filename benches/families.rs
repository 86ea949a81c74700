//! Criterion benchmarks of every solver on every problem family of the corpus: one group per
//! solver × family, one benchmark per singular class (its first instance, seed 0). QPs are
//! solved with a fresh setup each time; HQPs through one cascade per solver that keeps its
//! level setups from call to call, as a controller would, and by the hierarchical methods
//! (`hqp-ns`, [`solvers::HQP_SOLVER_NAMES`]) that solve every level in one pass.
//!
//! Beside Criterion's times, the suite's own runner records iterations, status and success of
//! every benchmarked instance in `target/criterion/hqpbench-families.csv` (one run each, before
//! timing), so that iteration counts and success rates on the singular classes sit next to the
//! times.
//!
//! `cargo bench --bench families` (add `-- --quick` for a fast pass, or a filter such as
//! `family/wbc-hqp`).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, BenchmarkId, Criterion};
use problems::corpus::{Family, Instance, Problem};
use problems::singular::{generate, GenerateOptions};
use solvers::hqp::{judge_hqp, HqpCascade};
use solvers::{
    solve_once, solver_by_name, Settings, Status, ToleranceProfile, HQP_SOLVER_NAMES, SOLVER_NAMES,
};

fn instances(family: Family) -> Vec<Instance> {
    generate(&GenerateOptions {
        family,
        classes: Vec::new(),
        count: 1,
        seed: 0,
    })
    .expect("the generator builds every class")
}

fn settings() -> Settings {
    Settings::for_profile(ToleranceProfile::Mid).with_time_limit(Duration::from_secs(5))
}

/// One untimed run: (status, iterations, success at the mid profile).
fn record(inst: &Instance, solver: &str) -> (Status, u32, bool) {
    match &inst.problem {
        Problem::Qp(qp) => {
            let s = solve_once(solver_by_name(solver).expect("registered"), qp, &settings())
                .unwrap_or_else(|e| solvers::Solution::setup_error(&e));
            (
                s.status,
                s.iterations,
                ToleranceProfile::Mid.success(s.status, &s.metrics),
            )
        }
        Problem::Hqp(h) => {
            let sol = HqpCascade::new(solver, settings())
                .expect("registered")
                .solve(h);
            let reference = HqpCascade::reference().solve(h);
            let ok = judge_hqp(h, &sol, &reference, ToleranceProfile::Mid).success;
            (sol.status, sol.iterations(), ok)
        }
    }
}

fn families(c: &mut Criterion) {
    let mut csv = String::from("family,class,instance,solver,status,iterations,success\n");
    for family in Family::ALL {
        let insts = instances(family);
        // The HQP methods that are not a cascade (hqp-ns) on the hierarchical families only.
        let hqp_only: &[&str] = if family.is_hierarchical() {
            HQP_SOLVER_NAMES
        } else {
            &[]
        };
        for &solver in SOLVER_NAMES.iter().chain(hqp_only) {
            for inst in &insts {
                let (status, its, ok) = record(inst, solver);
                let _ = writeln!(
                    csv,
                    "{},{},{},{solver},{},{its},{ok}",
                    family.name(),
                    inst.class,
                    inst.id,
                    status.name()
                );
            }
            let mut group = c.benchmark_group(format!("family/{}/{solver}", family.name()));
            group
                .sample_size(10)
                .warm_up_time(Duration::from_millis(200))
                .measurement_time(Duration::from_secs(1));
            for inst in &insts {
                match &inst.problem {
                    Problem::Qp(qp) => {
                        group.bench_with_input(
                            BenchmarkId::from_parameter(&inst.class),
                            qp,
                            |b, qp| {
                                b.iter(|| {
                                    solve_once(
                                        solver_by_name(solver).expect("registered"),
                                        qp,
                                        &settings(),
                                    )
                                })
                            },
                        );
                    }
                    Problem::Hqp(h) => {
                        let mut cascade = HqpCascade::new(solver, settings()).expect("registered");
                        group.bench_with_input(
                            BenchmarkId::from_parameter(&inst.class),
                            h,
                            |b, h| b.iter(|| cascade.solve(h)),
                        );
                    }
                }
            }
            group.finish();
        }
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("criterion");
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(dir.join("hqpbench-families.csv"), csv);
    }
}

criterion_group!(benches, families);
/// `criterion_main!`'s main, with the suite's allocator policy set first (`solvers::memory`).
fn main() {
    solvers::memory::hold_freed_memory();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
