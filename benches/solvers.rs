//! Criterion benchmarks of the QP solvers: one group per solver on a handful of
//! Maros–Meszaros problems (setup + solve, mid profile), and the dense-versus-sparse KKT
//! factorisation of dr-ipm on random problems of growing size (which sets
//! `solvers::ipm::DENSE_LIMIT`).
//!
//! `cargo bench --bench solvers` (add `-- --quick` for a fast pass).

use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, BenchmarkId, Criterion};
use solvers::ldl::LdlBackend;
use solvers::random::{RandomQpSpec, Rng};
use solvers::{
    maros, solve_once, solver_by_name, DrIpm, IpmSettings, Settings, ToleranceProfile, SOLVER_NAMES,
};

/// Small and medium problems of the dense subset that every solver of the suite solves.
const PROBLEMS: &[&str] = &[
    "HS21", "HS35", "HS118", "QAFIRO", "DUALC1", "CVXQP1_S", "QPCBLEND",
];

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join("maros_meszaros")
}

fn per_solver(c: &mut Criterion) {
    let problems: Vec<_> = PROBLEMS
        .iter()
        .map(|name| maros::load(&data_dir().join(format!("{name}.mat"))).expect("test-set problem"))
        .collect();
    let settings = Settings::for_profile(ToleranceProfile::Mid);
    for &solver in SOLVER_NAMES {
        let mut group = c.benchmark_group(format!("solver/{solver}"));
        group
            .sample_size(20)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(2));
        for p in &problems {
            group.bench_with_input(BenchmarkId::from_parameter(&p.name), &p.qp, |b, qp| {
                b.iter(|| solve_once(solver_by_name(solver).expect("registered"), qp, &settings))
            });
        }
        group.finish();
    }
}

fn kkt_backend(c: &mut Criterion) {
    let settings = Settings::for_profile(ToleranceProfile::Mid);
    let mut group = c.benchmark_group("dr-ipm/kkt_backend");
    group
        .sample_size(15)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for n in [8usize, 16, 24, 32, 48, 64, 128] {
        let (qp, _) = RandomQpSpec::strictly_convex(n).generate(&mut Rng::new(n as u64));
        let dim = qp.n() + qp.n_eq() + qp.n_ineq();
        for (label, backend) in [("dense", LdlBackend::Dense), ("sparse", LdlBackend::Sparse)] {
            let opts = IpmSettings {
                backend,
                ..IpmSettings::default()
            };
            group.bench_with_input(BenchmarkId::new(label, dim), &qp, |b, qp| {
                b.iter(|| solve_once(Box::new(DrIpm::new(opts.clone())), qp, &settings))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, per_solver, kkt_backend);
/// `criterion_main!`'s main, with the suite's allocator policy set first (`solvers::memory`).
fn main() {
    solvers::memory::hold_freed_memory();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
