//! Criterion benchmarks of the dynamics algorithms (not timed tests).
//!
//! - `thesis_humanoid/*` and `urdf_humanoid/*`: every algorithm on the two humanoids, at a seeded
//!   random state (targets on the thesis humanoid: RNEA ≤ 1 µs, CRBA ≤ 2 µs, A_G with b_G ≤ 1.5 µs).
//! - `talos_reduced/*` (nv 38), `g1_29dof/*` (nv 35) and `romeo/*` (nv 61): the same algorithms on
//!   example-robot-data's URDFs (committed in `dynamics/data/urdf/example-robot-data/`). Romeo has
//!   massless links on moving joints, so its M is singular and ABA is not timed on it.
//! - `scaling_chain/*`, `scaling_tree/*`: the thesis's O(N) centroidal algorithm against the
//!   CRBA + RNEA reference on generated chains and binary trees of 10 to 1000 bodies.
//!
//! Run: `cargo bench --bench dynamics` (add `-- --quick` for a fast pass, or a filter such as
//! `-- thesis_humanoid`). The plotted scaling study of `reports/dynamics/` comes from
//! `hqpbench model scaling`, which times the same calls with its own repetitions.

use criterion::{criterion_group, BenchmarkId, Criterion};
use dynamics::nalgebra::DVector;
use dynamics::sample_models::{branching_tree, chain, simple_humanoid, thesis_humanoid};
use dynamics::{
    aba, centroidal_bias_reference, centroidal_dynamics, centroidal_momentum_matrix, com_jacobian,
    contact_kinematics, crba, forward_kinematics, nonlinear_effects, random_configuration,
    random_velocity, rnea, urdf, Data, Model,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Duration;

fn state(model: &Model, seed: u64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut u = || rng.random_range(-1.0..1.0);
    let q = random_configuration(model, &mut u);
    let v = random_velocity(model, 1.0, &mut u);
    let a = random_velocity(model, 1.0, &mut u);
    (q, v, a)
}

fn bench_model(c: &mut Criterion, group_name: &str, model: &Model) {
    let mut data = Data::new(model);
    let (q, v, a) = state(model, 7);
    let tau = rnea(model, &mut data, &q, &v, &a, None).unwrap().clone();
    let mut g = c.benchmark_group(group_name);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    g.bench_function("forward_kinematics", |b| {
        b.iter(|| forward_kinematics(model, &mut data, black_box(&q)).unwrap())
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            rnea(
                model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
                None,
            )
            .unwrap()[0]
        })
    });
    g.bench_function("nonlinear_effects", |b| {
        b.iter(|| nonlinear_effects(model, &mut data, black_box(&q), black_box(&v)).unwrap()[0])
    });
    g.bench_function("crba", |b| {
        b.iter(|| crba(model, &mut data, black_box(&q)).unwrap()[(0, 0)])
    });
    // ABA needs a regular M (romeo.urdf's is singular: ModelError::Singular).
    if aba(model, &mut data, &q, &v, &tau, None).is_ok() {
        g.bench_function("aba", |b| {
            b.iter(|| {
                aba(
                    model,
                    &mut data,
                    black_box(&q),
                    black_box(&v),
                    black_box(&tau),
                    None,
                )
                .unwrap()[0]
            })
        });
    }
    g.bench_function("centroidal_dynamics_O(N)", |b| {
        b.iter(|| {
            centroidal_dynamics(model, &mut data, black_box(&q), black_box(&v))
                .unwrap()
                .1[0]
        })
    });
    g.bench_function("centroidal_momentum_matrix_orin", |b| {
        b.iter(|| centroidal_momentum_matrix(model, &mut data, black_box(&q)).unwrap()[(0, 0)])
    });
    g.bench_function("centroidal_bias_reference", |b| {
        b.iter(|| {
            centroidal_bias_reference(model, &mut data, black_box(&q), black_box(&v))
                .unwrap()
                .1[0]
        })
    });
    g.bench_function("com_jacobian", |b| {
        b.iter(|| com_jacobian(model, &mut data, black_box(&q)).unwrap()[(0, 0)])
    });
    if !model.contact_points().is_empty() {
        g.bench_function("contact_kinematics", |b| {
            b.iter(|| contact_kinematics(model, &mut data, black_box(&q), black_box(&v)).unwrap())
        });
    }
    g.finish();
}

/// A URDF of example-robot-data, from the committed copies.
fn example_robot(path: &str) -> Model {
    let full = format!(
        "{}/dynamics/data/urdf/example-robot-data/{path}",
        env!("CARGO_MANIFEST_DIR")
    );
    urdf::load(&full).unwrap_or_else(|e| panic!("{e}"))
}

fn humanoids(c: &mut Criterion) {
    bench_model(c, "thesis_humanoid", &thesis_humanoid());
    bench_model(c, "urdf_humanoid", &simple_humanoid());
    bench_model(
        c,
        "talos_reduced",
        &example_robot("talos_data/robots/talos_reduced.urdf"),
    );
    bench_model(
        c,
        "g1_29dof",
        &example_robot("g1_description/urdf/g1_29dof_rev_1_0.urdf"),
    );
    bench_model(
        c,
        "romeo",
        &example_robot("romeo_description/urdf/romeo.urdf"),
    );
}

fn scaling(c: &mut Criterion) {
    for (name, make) in [
        ("scaling_chain", chain as fn(usize) -> Model),
        ("scaling_tree", branching_tree as fn(usize) -> Model),
    ] {
        let mut g = c.benchmark_group(name);
        g.warm_up_time(Duration::from_millis(300));
        g.measurement_time(Duration::from_secs(1));
        g.sample_size(20);
        for n in [10usize, 30, 100, 300, 1000] {
            let model = make(n);
            let mut data = Data::new(&model);
            let (q, v, _) = state(&model, 11);
            g.bench_with_input(BenchmarkId::new("thesis_O(N)", n), &n, |b, _| {
                b.iter(|| {
                    centroidal_dynamics(&model, &mut data, black_box(&q), black_box(&v))
                        .unwrap()
                        .1[0]
                })
            });
            g.bench_with_input(BenchmarkId::new("reference_crba_rnea", n), &n, |b, _| {
                b.iter(|| {
                    centroidal_bias_reference(&model, &mut data, black_box(&q), black_box(&v))
                        .unwrap()
                        .1[0]
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, humanoids, scaling);
/// `criterion_main!`'s main, with the suite's allocator policy set first (`solvers::memory`).
fn main() {
    solvers::memory::hold_freed_memory();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
