//! `hqpbench model ...`: inspect the dynamics quantities of a robot model at a state, and run the
//! scaling study of the centroidal algorithms.

use dynamics::nalgebra::{DMatrix, DVector};
use dynamics::sample_models;
use dynamics::{
    centroidal_bias_reference, centroidal_dynamics, centroidal_momentum_matrix, com_velocity,
    contact_kinematics, crba, initial_posture, nonlinear_effects, normalize_configuration,
    random_configuration, random_velocity, validate_velocity, Data, Model,
};
use plotters::prelude::*;
use serde_json::{json, Value};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `hqpbench model`.
#[derive(clap::Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    cmd: ModelCmd,
}

#[derive(clap::Subcommand)]
enum ModelCmd {
    /// Print nq, nv, mass, joint names, COM, M, h, A_G, b_G and the contact points (position,
    /// Jacobian, J̇q̇) of a model at a state.
    Inspect(InspectArgs),
    /// Time the thesis's O(N) centroidal algorithm (A_G and b_G) against the CRBA + RNEA
    /// reference on generated chains and binary trees; write scaling.csv, scaling.svg and
    /// scaling.md. Run it from a release build.
    Scaling(ScalingArgs),
    /// List the built-in model names.
    List,
}

#[derive(clap::Args)]
struct InspectArgs {
    /// thesis-humanoid, thesis-humanoid-noarms (ch. 5, 67.5 kg), thesis-humanoid-arms-ch5
    /// (ch. 5, 77.5 kg), simple-humanoid (the embedded URDF), or a path to a URDF file.
    #[arg(long)]
    model: String,
    /// JSON file {"q": [...], "v": [...]} ("v" optional, zero by default). q = [base position
    /// (3), quaternion w, x, y, z (4), joint angles]; v = [base [ω; v] in base coordinates (6),
    /// joint rates], in the order of `joint_names`. A quaternion whose norm is within 1e-6 of 1
    /// is normalised, otherwise it is an error. Without a file: the model's initial posture and
    /// zero velocity.
    #[arg(long)]
    state: Option<PathBuf>,
    /// Print one JSON object instead of a readable summary.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct ScalingArgs {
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

/// Runs `hqpbench model`.
pub fn run(args: ModelArgs) -> Result<(), String> {
    match args.cmd {
        ModelCmd::Inspect(a) => inspect(a),
        ModelCmd::Scaling(a) => scaling(a),
        ModelCmd::List => {
            for (name, what) in BUILT_IN {
                println!("{name:28} {what}");
            }
            println!(
                "{:28} a URDF file (floating base, fixed joints merged)",
                "PATH.urdf"
            );
            Ok(())
        }
    }
}

const BUILT_IN: [(&str, &str); 4] = [
    (
        "thesis-humanoid",
        "annex C.2 humanoid, 80 kg, nv = 24, 8 foot contacts",
    ),
    (
        "thesis-humanoid-noarms",
        "ch. 5 model without arms, point feet, 67.5 kg, nv = 14",
    ),
    (
        "thesis-humanoid-arms-ch5",
        "ch. 5 model with arms, point feet, 77.5 kg, nv = 20",
    ),
    (
        "simple-humanoid",
        "embedded simple_humanoid.urdf, 130.8 kg, nv = 35",
    ),
];

fn load_model(name: &str) -> Result<Model, String> {
    match name {
        "thesis-humanoid" => Ok(sample_models::thesis_humanoid()),
        "thesis-humanoid-noarms" => Ok(sample_models::thesis_humanoid_noarms()),
        "thesis-humanoid-arms-ch5" => Ok(sample_models::thesis_humanoid_arms_ch5()),
        "simple-humanoid" => Ok(sample_models::simple_humanoid()),
        path => {
            let p = Path::new(path);
            if !p.exists() {
                let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
                return Err(format!(
                    "unknown model '{path}': not a built-in model ({}) and no such file",
                    names.join(", ")
                ));
            }
            dynamics::urdf::load(p).map_err(|e| format!("cannot load '{path}': {e}"))
        }
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    q: Vec<f64>,
    #[serde(default)]
    v: Option<Vec<f64>>,
}

/// The state to inspect: from the file, validated (lengths, finite values, unit quaternion within
/// 1e-6, then normalised), or the initial posture at rest.
fn load_state(model: &Model, path: Option<&Path>) -> Result<(DVector<f64>, DVector<f64>), String> {
    let Some(path) = path else {
        return Ok((initial_posture(model), DVector::zeros(model.nv())));
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read state file '{}': {e}", path.display()))?;
    let state: StateFile = serde_json::from_str(&text).map_err(|e| {
        format!(
            "state file '{}' is not a JSON object {{\"q\": [...], \"v\": [...]}} of numbers: {e}",
            path.display()
        )
    })?;
    let mut q = DVector::from_vec(state.q);
    let v = DVector::from_vec(state.v.unwrap_or_else(|| vec![0.0; model.nv()]));
    normalize_configuration(model, &mut q)
        .map_err(|e| format!("state file '{}': {e}", path.display()))?;
    validate_velocity(model, &v).map_err(|e| format!("state file '{}': {e}", path.display()))?;
    Ok((q, v))
}

/// Writes `text` to standard output; a closed pipe (`| head`) is not an error.
fn emit(text: &str) -> Result<(), String> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("cannot write: {e}")),
        _ => Ok(()),
    }
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::from(m.row(r).iter().copied().collect::<Vec<f64>>()))
            .collect(),
    )
}

fn vec_json(v: &[f64]) -> Value {
    Value::from(v.to_vec())
}

fn inspect(args: InspectArgs) -> Result<(), String> {
    let model = load_model(&args.model)?;
    let (q, v) = load_state(&model, args.state.as_deref())?;
    let mut data = Data::new(&model);
    let err = |e: dynamics::ModelError| e.to_string();
    let m = crba(&model, &mut data, &q).map_err(err)?.clone();
    let h = nonlinear_effects(&model, &mut data, &q, &v)
        .map_err(err)?
        .clone();
    let (ag, bg) = centroidal_dynamics(&model, &mut data, &q, &v).map_err(err)?;
    let (ag, bg, hg) = (ag.clone(), *bg, data.hg);
    let cdot = *com_velocity(&model, &mut data, &q, &v).map_err(err)?;
    let com = data.com;
    contact_kinematics(&model, &mut data, &q, &v).map_err(err)?;
    let contacts: Vec<Value> = model
        .contact_points()
        .iter()
        .enumerate()
        .map(|(c, cp)| {
            let j = data.contact_jacobian.rows(3 * c, 3).into_owned();
            json!({
                "name": cp.name,
                "body": model.bodies()[cp.body].name,
                "position": vec_json(data.contact_positions[c].as_slice()),
                "jacobian": rows(&j),
                "bias": vec_json(data.contact_bias.rows(3 * c, 3).into_owned().as_slice()),
            })
        })
        .collect();
    if args.json {
        let out = json!({
            "model": model.name(),
            "nq": model.nq(),
            "nv": model.nv(),
            "nbodies": model.nbodies(),
            "mass": model.mass(),
            "joint_names": model.joint_names(),
            "velocity_names": model.velocity_names(),
            "q": vec_json(q.as_slice()),
            "v": vec_json(v.as_slice()),
            "com": vec_json(com.as_slice()),
            "com_velocity": vec_json(cdot.as_slice()),
            "M": rows(&m),
            "h": vec_json(h.as_slice()),
            "A_G": rows(&ag),
            "h_G": vec_json(hg.as_slice()),
            "b_G": vec_json(bg.as_slice()),
            "contacts": contacts,
        });
        let text = serde_json::to_string(&out).map_err(|e| e.to_string())?;
        return emit(&(text + "\n"));
    }
    let fmt = |x: &[f64]| {
        x.iter()
            .map(|v| format!("{v:9.4}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(o, "model        {}", model.name());
    let _ = writeln!(
        o,
        "size         nq = {}, nv = {}, {} bodies, mass {:.4} kg",
        model.nq(),
        model.nv(),
        model.nbodies(),
        model.mass()
    );
    let _ = writeln!(o, "joints       {}", model.joint_names().join(", "));
    let _ = writeln!(o, "COM          {}", fmt(com.as_slice()));
    let _ = writeln!(o, "COM velocity {}", fmt(cdot.as_slice()));
    let diag: Vec<f64> = (0..m.nrows()).map(|i| m[(i, i)]).collect();
    let _ = writeln!(o, "M diagonal   {}", fmt(&diag));
    let _ = writeln!(o, "h            {}", fmt(h.as_slice()));
    let _ = writeln!(o, "h_G          {}", fmt(hg.as_slice()));
    let _ = writeln!(o, "b_G          {}", fmt(bg.as_slice()));
    let _ = writeln!(
        o,
        "A_G          6 × {} (use --json for the matrices)",
        ag.ncols()
    );
    if model.contact_points().is_empty() {
        let _ = writeln!(o, "contacts     none");
    }
    for (c, cp) in model.contact_points().iter().enumerate() {
        let _ = writeln!(
            o,
            "contact      {:10} on {:8} at {}   J̇q̇ {}",
            cp.name,
            model.bodies()[cp.body].name,
            fmt(data.contact_positions[c].as_slice()),
            fmt(data.contact_bias.rows(3 * c, 3).into_owned().as_slice())
        );
    }
    emit(&o)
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

fn scaling(args: ScalingArgs) -> Result<(), String> {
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
    std::fs::write(&csv_path, csv)
        .map_err(|e| format!("cannot write '{}': {e}", csv_path.display()))?;

    let svg_path = args.out.join("scaling.svg");
    plot(&table, &svg_path).map_err(|e| format!("cannot draw '{}': {e}", svg_path.display()))?;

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
    std::fs::write(&md_path, &md)
        .map_err(|e| format!("cannot write '{}': {e}", md_path.display()))?;
    println!("{md}");
    println!(
        "wrote {}, {} and {}",
        csv_path.display(),
        svg_path.display(),
        md_path.display()
    );
    Ok(())
}

fn plot(table: &[Row], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let (xmin, xmax) = table.iter().fold((f64::MAX, 0.0f64), |a, r| {
        (a.0.min(r.bodies as f64), a.1.max(r.bodies as f64))
    });
    let (ymin, ymax) = table.iter().fold((f64::MAX, 0.0f64), |a, r| {
        (a.0.min(r.median_ns / 1e3), a.1.max(r.median_ns / 1e3))
    });
    let root = SVGBackend::new(path, (820, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Centroidal momentum matrix and bias b_G: time per call vs bodies",
            ("sans-serif", 20),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(
            (xmin * 0.8..xmax * 1.25).log_scale(),
            (ymin * 0.6..ymax * 1.6).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("number of bodies N")
        .y_desc("time per call (µs)")
        .draw()?;
    let colors = [
        RGBColor(200, 30, 30),
        RGBColor(30, 70, 200),
        RGBColor(20, 140, 60),
    ];
    for structure in ["chain", "tree"] {
        for (k, alg) in ALGORITHMS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = table
                .iter()
                .filter(|r| r.structure == structure && r.algorithm == *alg)
                .map(|r| (r.bodies as f64, r.median_ns / 1e3))
                .collect();
            let color = colors[k].to_rgba();
            let chain = structure == "chain";
            let style = color.stroke_width(if chain { 2 } else { 1 });
            chart
                .draw_series(LineSeries::new(pts.clone(), style))?
                .label(format!("{structure}: {alg}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            if chain {
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
            } else {
                chart.draw_series(
                    pts.iter()
                        .map(|p| Circle::new(*p, 3, color.stroke_width(1))),
                )?;
            }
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
    let grey = RGBColor(150, 150, 150).to_rgba();
    for (alg, power, label) in [(ALGORITHMS[0], 1.0, "∝ N"), (ALGORITHMS[1], 2.0, "∝ N²")] {
        if let Some((n1, t1)) = last(alg) {
            let pts: Vec<(f64, f64)> = (0..=20)
                .map(|i| {
                    let n = xmin * (n1 / xmin).powf(i as f64 / 20.0);
                    (n, t1 * (n / n1).powf(power))
                })
                .filter(|p| p.1 >= ymin * 0.6)
                .collect();
            chart
                .draw_series(LineSeries::new(pts, grey.stroke_width(1)))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
