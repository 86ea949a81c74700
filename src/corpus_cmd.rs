//! `hqpbench corpus …`: generate a corpus of labelled instances, export it for qpsolvers, list it.

use std::path::PathBuf;

use problems::corpus::{instance_paths, read_manifest, write_corpus, Instance, Problem};
use problems::npz::export_qp;
use problems::singular::{generate, GenerateOptions, StackClass};

use crate::options::{list_of, solver_name, ClassArg, ContactModelArg, FamilyArg, Tol};
use crate::peers_export::{check_module_name, write_qpbenchmark_module};
use solvers::hqp::reference_level_qps;

/// Arguments of `hqpbench corpus`.
#[derive(clap::Args)]
pub struct CorpusArgs {
    #[command(subcommand)]
    cmd: CorpusCmd,
}

/// `corpus export --format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ExportFormat {
    /// Every QP as `<id>.npz`.
    Npz,
    /// The peers layout with a qpbenchmark test-set module.
    Qpbenchmark,
}

#[derive(clap::Subcommand)]
enum CorpusCmd {
    /// Generate labelled instances (deterministic: the same arguments give the same bytes).
    Generate {
        /// Family: wbc-qp, wbc-hqp, plan-qp or plan-hqp (with --from-sim: the controller, wbc-qp
        /// or wbc-hqp, by default the scenario's chapter's).
        #[arg(long, required_unless_present = "from_sim")]
        family: Option<FamilyArg>,
        /// Comma-separated singular-stack classes (default: every class of the family).
        #[arg(long, value_delimiter = ',', value_parser = list_of::<ClassArg>())]
        classes: Option<Vec<ClassArg>>,
        /// Instances per class.
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Instead of singular stacks, the instances met along a simulated closed-loop run of
        /// this scenario (ch3-0 … ch4-4), each with the state that produced it.
        #[arg(long)]
        from_sim: Option<String>,
        /// With --from-sim: the solver of the simulated controller.
        #[arg(long, default_value = "dr-ipm", requires = "from_sim", value_parser = solver_name())]
        solver: String,
        /// With --from-sim: keep every k-th tick (ticks 0, k, 2k, …).
        #[arg(long, default_value_t = 100, requires = "from_sim")]
        every: usize,
        /// With --from-sim: simulated steps (default: the scenario's full duration).
        #[arg(long, requires = "from_sim")]
        steps: Option<usize>,
        /// With --from-sim: contact model, unilateral or bilateral.
        #[arg(long, default_value = "unilateral", requires = "from_sim")]
        contact_model: ContactModelArg,
        /// With --from-sim: the robot's description (robots/talos.json, …; default the thesis
        /// humanoid). The seeded singular classes are built on the thesis humanoid only.
        #[arg(long, value_name = "FILE", requires = "from_sim")]
        robot: Option<PathBuf>,
        /// With --from-sim: the simulated controller's tolerance profile, as `hqpbench sim
        /// --tol` takes it (default: the solver's own; reports/realtime runs at mid).
        #[arg(long, default_value = "default", requires = "from_sim")]
        tol: Tol,
    },
    /// Export a corpus for Python. `npz`: every QP as `<id>.npz` (qpsolvers.Problem.load reads
    /// it), every HQP as the QPs of its levels held at the reference cascade's points,
    /// `<id>.level<k>.npz`. `qpbenchmark`: the same problems in the peers layout
    /// (manifest.json, problems/) with a qpbenchmark test-set module, `OUT/<module>.py`, so
    /// that `qpbenchmark OUT/<module>.py run` benchmarks the corpus.
    Export {
        /// Format: npz or qpbenchmark.
        #[arg(long, default_value = "npz")]
        format: ExportFormat,
        /// With --format qpbenchmark: the module's name (qpbenchmark imports `<module>.py` and
        /// takes the class `module.title().replace("_", "")`, which the module defines).
        #[arg(long, default_value = "hqpbench_corpus")]
        module: String,
        /// Corpus folder.
        dir: PathBuf,
        /// Output folder.
        out: PathBuf,
    },
    /// Copy a corpus with the objective of every QP instance multiplied by a factor (P and q):
    /// the same minimisers, multipliers, dual residuals and duality gaps scaled by the factor.
    /// A benchmark's absolute tolerances are in the objective's units; `bench --corpus` on the
    /// copy shows what the units do to each solver's success. HQP instances are refused.
    Rescale {
        /// Factor on the objective (positive), e.g. 1e-6 for the elastic wbc-qp's γ = 1e6.
        #[arg(long)]
        cost: f64,
        /// Corpus folder.
        dir: PathBuf,
        /// Output folder (a new corpus).
        #[arg(long)]
        out: PathBuf,
    },
    /// List the instances of a corpus.
    List {
        /// Corpus folder.
        dir: PathBuf,
    },
}

/// Runs `hqpbench corpus`.
pub fn run(args: CorpusArgs) -> Result<(), String> {
    match args.cmd {
        CorpusCmd::Generate {
            family,
            classes,
            count,
            seed,
            out,
            from_sim,
            solver,
            every,
            steps,
            contact_model,
            robot,
            tol,
        } => {
            if let Some(sc) = from_sim {
                return crate::sim_corpus::corpus_from_sim_cmd(
                    robot.as_deref(),
                    &sc,
                    family.map(|f| f.0.name()),
                    &solver,
                    every,
                    steps,
                    None,
                    contact_model.0,
                    tol.0,
                    &out,
                );
            }
            let fam = family.ok_or("--family is required")?.0;
            let family = fam.name();
            let classes: Vec<StackClass> = classes
                .unwrap_or_default()
                .into_iter()
                .map(|c| c.0)
                .collect();
            let spinner = crate::output::spinner(format!("generating {family} instances"));
            let insts = generate(&GenerateOptions {
                family: fam,
                classes: classes.clone(),
                count,
                seed,
            })
            .map_err(|e| e.to_string())?;
            spinner.finish_and_clear();
            let cmd = format!(
                "hqpbench corpus generate --family {family}{} --count {count} --seed {seed}",
                if classes.is_empty() {
                    String::new()
                } else {
                    format!(
                        " --classes {}",
                        classes
                            .iter()
                            .map(|c| c.name())
                            .collect::<Vec<_>>()
                            .join(",")
                    )
                }
            );
            write_corpus(&out, &insts, &cmd).map_err(|e| e.to_string())?;
            eprintln!("wrote {} instances to {}", insts.len(), out.display());
            Ok(())
        }
        CorpusCmd::Export {
            format,
            module,
            dir,
            out,
        } => match format {
            ExportFormat::Npz => export_npz(&dir, &out),
            ExportFormat::Qpbenchmark => {
                check_module_name(&module)?;
                let (items, _) = crate::bench_plan::corpus_items(&dir, None)?;
                if items.is_empty() {
                    return Err(format!("{}: no instance to export", dir.display()));
                }
                let source = format!("corpus `{}`", crate::report::display_path(&dir));
                let s = crate::peers_export::export(&items, &out, &source)?;
                let name = module.clone();
                let module = write_qpbenchmark_module(&out, &module)?;
                eprintln!(
                    "wrote {} problems and {}; run it with\n  mkdir -p {results} && qpbenchmark {} \
                     --results-path {results}/{name}.csv run --author NAME",
                    s.problems,
                    module.display(),
                    module.display(),
                    results = out.join("results").display(),
                );
                Ok(())
            }
        },
        CorpusCmd::Rescale { cost, dir, out } => rescale(&dir, cost, &out),
        CorpusCmd::List { dir } => {
            let m = read_manifest(&dir).map_err(|e| e.to_string())?;
            println!("{} instances ({})", m.instances.len(), m.generator);
            for e in &m.instances {
                println!(
                    "{:40} {:9} {:22} {:28} n={:5} eq={:5} ineq={:5}",
                    e.id,
                    e.family.name(),
                    e.class,
                    e.scenario,
                    e.n,
                    e.n_eq,
                    e.n_ineq
                );
            }
            Ok(())
        }
    }
}

/// `corpus rescale`: every instance loaded, its objective scaled, written as a new corpus whose
/// manifest records the command after the original generator's.
fn rescale(dir: &std::path::Path, cost: f64, out: &std::path::Path) -> Result<(), String> {
    if out.join("manifest.json").exists() || out == dir {
        return Err(format!(
            "{}: already holds a corpus (give a new folder)",
            out.display()
        ));
    }
    let manifest = read_manifest(dir).map_err(|e| e.to_string())?;
    let mut insts = Vec::with_capacity(manifest.instances.len());
    for p in instance_paths(dir).map_err(|e| e.to_string())? {
        let inst = Instance::load(&p).map_err(|e| e.to_string())?;
        insts.push(inst.with_cost_scale(cost).map_err(|e| e.to_string())?);
    }
    let cmd = format!(
        "{}, then hqpbench corpus rescale --cost {cost:e}",
        manifest.generator
    );
    write_corpus(out, &insts, &cmd).map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {} instances to {} (objective × {cost:e})",
        insts.len(),
        out.display()
    );
    Ok(())
}

/// `corpus export --format npz`: qpsolvers' archives, the HQP levels held at the reference
/// cascade's points.
fn export_npz(dir: &std::path::Path, out: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let paths = instance_paths(dir).map_err(|e| e.to_string())?;
    let bar = crate::output::progress(paths.len(), "export", "instances");
    let mut files = 0;
    let mut index = String::from("file,instance,family,class,level\n");
    for p in &paths {
        bar.inc(1);
        let inst = match Instance::load(p) {
            Ok(i) => i,
            Err(e) => {
                bar.println(format!("warning: skipping {e}"));
                continue;
            }
        };
        bar.set_message(inst.id.clone());
        match &inst.problem {
            Problem::Qp(qp) => {
                let f = format!("{}.npz", inst.id);
                export_qp(qp, &out.join(&f)).map_err(|e| e.to_string())?;
                index.push_str(&format!(
                    "{f},{},{},{},\n",
                    inst.id,
                    inst.family.name(),
                    inst.class
                ));
                files += 1;
            }
            Problem::Hqp(hqp) => {
                let levels = reference_level_qps(hqp).map_err(|e| format!("{}: {e}", inst.id))?;
                for (k, qp) in levels.qps.iter().enumerate() {
                    let f = format!("{}.level{k}.npz", inst.id);
                    export_qp(qp, &out.join(&f)).map_err(|e| e.to_string())?;
                    index.push_str(&format!(
                        "{f},{},{},{},{}\n",
                        inst.id,
                        inst.family.name(),
                        inst.class,
                        hqp.levels()[k].name
                    ));
                    files += 1;
                }
                if let Some(why) = levels.failure {
                    bar.println(format!("warning: {}: {why}", inst.id));
                }
            }
        }
    }
    bar.finish_and_clear();
    crate::output::write_text(&out.join("index.csv"), &index)?;
    eprintln!(
        "wrote {files} .npz files and index.csv to {}",
        out.display()
    );
    Ok(())
}
