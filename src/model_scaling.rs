//! `hqpbench model scaling`: the timing study of the thesis's O(N) centroidal algorithm
//! against the CRBA + RNEA reference on generated chains and binary trees.

use dynamics::nalgebra::DVector;
use dynamics::sample_models;
use dynamics::{
    centroidal_bias_reference, centroidal_dynamics, centroidal_momentum_matrix,
    random_configuration, random_velocity, Data, Model,
};

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::plots::{chart, Chart, Legend, Markers, RGBColor, Scale, Series};

#[derive(clap::Args)]
pub(crate) struct ScalingArgs {
    /// Output directory.
    #[arg(long, default_value = "reports/dynamics")]
    out: PathBuf,
    /// Numbers of bodies (comma separated).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10,20,50,100,200,500,1000"
    )]
    bodies: Vec<usize>,
    /// Rounds over all sizes and algorithms; the measurements of one point are spread over the
    /// rounds so that a burst of load on the machine does not bias one point.
    #[arg(long, default_value_t = 7)]
    rounds: usize,
    /// Timed batches per point and round (the median over all rounds is reported).
    #[arg(long, default_value_t = 7)]
    samples: usize,
    /// Smallest duration of one batch, in microseconds (the number of calls per batch is chosen
    /// to reach it).
    #[arg(long, default_value_t = 2000.0)]
    batch_us: f64,
}

/// A small deterministic generator of numbers in [−1, 1] (xorshift64*), for reproducible states.
struct Xorshift(u64);

impl Xorshift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Time per call (ns) of one batch of `reps` calls.
fn batch_ns(f: &mut dyn FnMut(), reps: usize) -> f64 {
    let s = Instant::now();
    for _ in 0..reps {
        f();
    }
    s.elapsed().as_secs_f64() * 1e9 / reps as f64
}

/// The number of calls that makes one batch last at least `batch_us`.
fn calibrate(f: &mut dyn FnMut(), batch_us: f64) -> usize {
    let mut reps = 1usize;
    loop {
        let us = batch_ns(f, reps) * reps as f64 / 1e3;
        if us >= batch_us || reps >= 1 << 24 {
            return reps;
        }
        let grow = if us > 0.0 { batch_us / us * 1.1 } else { 10.0 };
        reps = ((reps as f64 * grow).ceil() as usize).max(reps + 1);
    }
}

struct Row {
    structure: &'static str,
    bodies: usize,
    nv: usize,
    algorithm: &'static str,
    median_ns: f64,
    min_ns: f64,
    reps: usize,
}

const ALGORITHMS: [&str; 3] = [
    "thesis O(N): A_G + b_G",
    "reference CRBA + RNEA: A_G + b_G",
    "Orin: A_G only",
];

/// Least-squares slope of log(time) against log(bodies) over rows with at least `from` bodies.
fn slope(rows: &[&Row], from: usize) -> f64 {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.bodies >= from)
        .map(|r| ((r.bodies as f64).ln(), r.median_ns.ln()))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return f64::NAN;
    }
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx).powi(2))
    });
    num / den
}

pub(crate) fn scaling(args: ScalingArgs) -> Result<(), String> {
    if cfg!(debug_assertions) {
        eprintln!("warning: this is a debug build; run `cargo run --release -- model scaling` for representative timings");
    }
    if args.bodies.is_empty() || args.bodies.contains(&0) {
        return Err("--bodies needs positive numbers of bodies".into());
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create '{}': {e}", args.out.display()))?;
    struct Case {
        structure: &'static str,
        model: Model,
        data: Data,
        q: DVector<f64>,
        v: DVector<f64>,
        reps: [usize; 3],
        times: [Vec<f64>; 3],
    }
    let mut cases: Vec<Case> = Vec::new();
    let mut worst_diff: f64 = 0.0;
    for (structure, make) in [
        ("chain", sample_models::chain as fn(usize) -> Model),
        ("tree", sample_models::branching_tree as fn(usize) -> Model),
    ] {
        for &n in &args.bodies {
            let model = make(n);
            let mut data = Data::new(&model);
            let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15 ^ n as u64);
            let q = random_configuration(&model, &mut || rng.next());
            let v = random_velocity(&model, 1.0, &mut || rng.next());
            // The two computations must agree before their times mean anything.
            let (ag, bg) =
                centroidal_dynamics(&model, &mut data, &q, &v).map_err(|e| e.to_string())?;
            let (ag, bg) = (ag.clone(), *bg);
            let (agr, bgr) =
                centroidal_bias_reference(&model, &mut data, &q, &v).map_err(|e| e.to_string())?;
            let diff = ((bg - bgr).amax() / bgr.amax().max(1.0))
                .max((&ag - agr).amax() / agr.amax().max(1.0));
            worst_diff = worst_diff.max(diff);
            cases.push(Case {
                structure,
                model,
                data,
                q,
                v,
                reps: [0; 3],
                times: [Vec::new(), Vec::new(), Vec::new()],
            });
        }
    }
    // One timed call of algorithm `k` on a case.
    fn call(k: usize, c: &mut Case) {
        let (m, d, q, v) = (&c.model, &mut c.data, &c.q, &c.v);
        match k {
            0 => {
                black_box(
                    centroidal_dynamics(m, d, black_box(q), black_box(v))
                        .map(|r| r.1[0])
                        .ok(),
                );
            }
            1 => {
                black_box(
                    centroidal_bias_reference(m, d, black_box(q), black_box(v))
                        .map(|r| r.1[0])
                        .ok(),
                );
            }
            _ => {
                black_box(
                    centroidal_momentum_matrix(m, d, black_box(q))
                        .map(|r| r[(0, 0)])
                        .ok(),
                );
            }
        }
    }
    for c in cases.iter_mut() {
        for k in 0..3 {
            c.reps[k] = calibrate(&mut || call(k, c), args.batch_us);
        }
    }
    for round in 0..args.rounds.max(1) {
        for c in cases.iter_mut() {
            for k in 0..3 {
                let reps = c.reps[k];
                let t: Vec<f64> = (0..args.samples.max(1))
                    .map(|_| batch_ns(&mut || call(k, c), reps))
                    .collect();
                c.times[k].extend(t);
            }
        }
        eprintln!("round {} of {} done", round + 1, args.rounds.max(1));
    }
    let mut table: Vec<Row> = Vec::new();
    for c in cases.iter_mut() {
        for (k, algorithm) in ALGORITHMS.iter().enumerate() {
            let t = &mut c.times[k];
            t.sort_by(|a, b| a.total_cmp(b));
            table.push(Row {
                structure: c.structure,
                bodies: c.model.nbodies(),
                nv: c.model.nv(),
                algorithm,
                median_ns: t[t.len() / 2],
                min_ns: t[0],
                reps: c.reps[k],
            });
        }
    }
    if worst_diff > 1e-8 {
        return Err(format!(
            "the O(N) algorithm and the reference disagree by {worst_diff:.2e} (relative)"
        ));
    }

    let batches = args.rounds.max(1) * args.samples.max(1);
    let mut csv =
        String::from("structure,bodies,nv,algorithm,median_ns,min_ns,calls_per_batch,batches\n");
    for r in &table {
        csv.push_str(&format!(
            "{},{},{},{},{:.1},{:.1},{},{}\n",
            r.structure, r.bodies, r.nv, r.algorithm, r.median_ns, r.min_ns, r.reps, batches
        ));
    }
    let csv_path = args.out.join("scaling.csv");
    crate::output::write_text(&csv_path, &csv)?;

    let svg_path = args.out.join("scaling.svg");
    plot(&table, &svg_path)?;

    // Summary: exponents and ratios.
    let mut md = String::from("| structure | algorithm | exponent (N ≥ 100) |");
    let sizes: Vec<usize> = args.bodies.clone();
    for n in &sizes {
        md.push_str(&format!(" {n} bodies (µs) |"));
    }
    md.push_str("\n|---|---|---|");
    md.push_str(&"---|".repeat(sizes.len()));
    md.push('\n');
    for structure in ["chain", "tree"] {
        for alg in ALGORITHMS {
            let sel: Vec<&Row> = table
                .iter()
                .filter(|r| r.structure == structure && r.algorithm == alg)
                .collect();
            md.push_str(&format!(
                "| {structure} | {alg} | {:.2} |",
                slope(&sel, 100)
            ));
            for n in &sizes {
                let t = sel
                    .iter()
                    .find(|r| r.bodies == *n)
                    .map(|r| r.median_ns / 1e3);
                md.push_str(&format!(
                    " {} |",
                    t.map(|t| format!("{t:.2}")).unwrap_or_default()
                ));
            }
            md.push('\n');
        }
        md.push_str(&format!("| {structure} | ratio reference / O(N) | |"));
        for n in &sizes {
            let get = |alg: &str| {
                table
                    .iter()
                    .find(|r| r.structure == structure && r.algorithm == alg && r.bodies == *n)
                    .map(|r| r.median_ns)
            };
            match (get(ALGORITHMS[1]), get(ALGORITHMS[0])) {
                (Some(a), Some(b)) => md.push_str(&format!(" {:.2} |", a / b)),
                _ => md.push_str(" |"),
            }
        }
        md.push('\n');
    }
    md.push_str(&format!(
        "\nLargest relative difference between the O(N) algorithm's and the reference's A_G, b_G \
         over all sizes: {worst_diff:.1e}.\n"
    ));
    let md_path = args.out.join("scaling.md");
    crate::output::write_text(&md_path, &md)?;
    println!("{md}");
    println!(
        "wrote {}, {} and {}",
        csv_path.display(),
        svg_path.display(),
        md_path.display()
    );
    Ok(())
}

fn plot(table: &[Row], path: &Path) -> Result<(), String> {
    let (xmin, xmax) = table.iter().fold((f64::MAX, 0.0f64), |a, r| {
        (a.0.min(r.bodies as f64), a.1.max(r.bodies as f64))
    });
    let (ymin, ymax) = table.iter().fold((f64::MAX, 0.0f64), |a, r| {
        (a.0.min(r.median_ns / 1e3), a.1.max(r.median_ns / 1e3))
    });
    let colors = [
        RGBColor(200, 30, 30),
        RGBColor(30, 70, 200),
        RGBColor(20, 140, 60),
    ];
    let mut series = Vec::new();
    for structure in ["chain", "tree"] {
        for (k, alg) in ALGORITHMS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = table
                .iter()
                .filter(|r| r.structure == structure && r.algorithm == *alg)
                .map(|r| (r.bodies as f64, r.median_ns / 1e3))
                .collect();
            let chain = structure == "chain";
            series.push(
                Series::new(format!("{structure}: {alg}"), pts)
                    .color(colors[k])
                    .width(if chain { 2 } else { 1 })
                    .markers(if chain {
                        Markers::Filled
                    } else {
                        Markers::Hollow
                    }),
            );
        }
    }
    // Guide lines ∝ N and ∝ N² through the largest chain points (the asymptotic regime).
    let last = |alg: &str| {
        table
            .iter()
            .filter(|r| r.structure == "chain" && r.algorithm == alg)
            .max_by_key(|r| r.bodies)
            .map(|r| (r.bodies as f64, r.median_ns / 1e3))
    };
    for (alg, power, label) in [(ALGORITHMS[0], 1.0, "∝ N"), (ALGORITHMS[1], 2.0, "∝ N²")] {
        if let Some((n1, t1)) = last(alg) {
            let pts: Vec<(f64, f64)> = (0..=20)
                .map(|i| {
                    let n = xmin * (n1 / xmin).powf(i as f64 / 20.0);
                    (n, t1 * (n / n1).powf(power))
                })
                .filter(|p| p.1 >= ymin * 0.6)
                .collect();
            series.push(
                Series::new(label, pts)
                    .color(RGBColor(150, 150, 150))
                    .width(1),
            );
        }
    }
    let frame = Chart {
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        x_range: Some((xmin * 0.8, xmax * 1.25)),
        y_range: Some((ymin * 0.6, ymax * 1.6)),
        legend: Legend::UpperLeft,
        size: (820, 520),
        ..Chart::new(
            "Centroidal momentum matrix and bias b_G: time per call vs bodies",
            "number of bodies N",
            "time per call (µs)",
        )
    };
    chart(path, &frame, &series)
}
