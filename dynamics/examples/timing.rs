//! Quick timing of the algorithms on the thesis humanoid (median of batches), for development:
//! `cargo run --release -p hqp-dynamics --example timing`.

use dynamics::sample_models::{simple_humanoid, thesis_humanoid};
use dynamics::*;
use std::hint::black_box;
use std::time::Instant;

fn min_ns(mut f: impl FnMut()) -> f64 {
    for _ in 0..2000 {
        f();
    }
    let mut t = Vec::new();
    for _ in 0..101 {
        let n = 500;
        let s = Instant::now();
        for _ in 0..n {
            f();
        }
        t.push(s.elapsed().as_nanos() as f64 / n as f64);
    }
    t.sort_by(|a, b| a.partial_cmp(b).unwrap());
    t[0]
}

fn main() {
    for model in [thesis_humanoid(), simple_humanoid()] {
        let mut d = Data::new(&model);
        let mut x = 0.3f64;
        let mut u = || {
            x = (x * 3.7 + 0.1).fract();
            2.0 * x - 1.0
        };
        let q = random_configuration(&model, &mut u);
        let v = random_velocity(&model, 1.0, &mut u);
        let a = random_velocity(&model, 1.0, &mut u);
        let tau = rnea(&model, &mut d, &q, &v, &a, None).unwrap().clone();
        println!("{}", model.name());
        println!(
            "  fk        {:8.1} ns",
            min_ns(|| forward_kinematics(&model, &mut d, black_box(&q)).unwrap())
        );
        println!(
            "  rnea      {:8.1} ns",
            min_ns(|| {
                black_box(rnea(&model, &mut d, black_box(&q), &v, &a, None).unwrap()[0]);
            })
        );
        println!(
            "  crba      {:8.1} ns",
            min_ns(|| {
                black_box(crba(&model, &mut d, black_box(&q)).unwrap()[0]);
            })
        );
        println!(
            "  aba       {:8.1} ns",
            min_ns(|| {
                black_box(aba(&model, &mut d, black_box(&q), &v, &tau, None).unwrap()[0]);
            })
        );
        println!(
            "  cd O(N)   {:8.1} ns",
            min_ns(|| {
                black_box(
                    centroidal_dynamics(&model, &mut d, black_box(&q), &v)
                        .unwrap()
                        .1[0],
                );
            })
        );
        println!(
            "  orin      {:8.1} ns",
            min_ns(|| {
                black_box(centroidal_momentum_matrix(&model, &mut d, black_box(&q)).unwrap()[0]);
            })
        );
        println!(
            "  reference {:8.1} ns",
            min_ns(|| {
                black_box(
                    centroidal_bias_reference(&model, &mut d, black_box(&q), &v)
                        .unwrap()
                        .1[0],
                );
            })
        );
    }
}
