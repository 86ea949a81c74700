//! `hqpbench corpus …`: generate a corpus of labelled instances, export it for qpsolvers, list it.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use problems::corpus::{instance_paths, read_manifest, write_corpus, Family, Instance, Problem};
use problems::npz::export_qp;
use problems::singular::{generate, GenerateOptions, StackClass};
use solvers::hqp::{level_problem, level_problem_with, HqpCascade};

/// Arguments of `hqpbench corpus`.
#[derive(clap::Args)]
pub struct CorpusArgs {
    #[command(subcommand)]
    cmd: CorpusCmd,
}

#[derive(clap::Subcommand)]
enum CorpusCmd {
    /// Generate labelled instances (deterministic: the same arguments give the same bytes).
    Generate {
        /// Family: wbc-qp, wbc-hqp, plan-qp or plan-hqp (with --from-sim: the controller, wbc-qp
        /// or wbc-hqp, by default the scenario's chapter's).
        #[arg(long, required_unless_present = "from_sim")]
        family: Option<String>,
        /// Comma-separated singular-stack classes (default: every class of the family).
        #[arg(long)]
        classes: Option<String>,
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
        #[arg(long, default_value = "dr-ipm", requires = "from_sim")]
        solver: String,
        /// With --from-sim: keep every k-th tick (ticks 0, k, 2k, …).
        #[arg(long, default_value_t = 100, requires = "from_sim")]
        every: usize,
        /// With --from-sim: simulated steps (default: the scenario's full duration).
        #[arg(long, requires = "from_sim")]
        steps: Option<usize>,
        /// With --from-sim: contact model, unilateral or bilateral.
        #[arg(long, default_value = "unilateral", requires = "from_sim")]
        contact_model: String,
    },
    /// Export a corpus for Python: every QP as `<id>.npz` (qpsolvers.Problem.load reads it);
    /// every HQP as the QPs of its levels along the reference cascade, `<id>.level<k>.npz`.
    Export {
        /// Format (npz).
        #[arg(long, default_value = "npz")]
        format: String,
        /// Corpus folder.
        dir: PathBuf,
        /// Output folder.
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
        } => {
            if let Some(sc) = from_sim {
                return crate::sim_cmd::corpus_from_sim_cmd(
                    &sc,
                    family.as_deref(),
                    &solver,
                    every,
                    steps,
                    None,
                    &contact_model,
                    &out,
                );
            }
            let family = family.ok_or("--family is required")?;
            let fam = Family::from_name(&family).ok_or_else(|| {
                format!(
                    "unknown family {family:?} (expected {})",
                    Family::ALL
                        .iter()
                        .map(|f| f.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?;
            let classes = match classes {
                None => Vec::new(),
                Some(list) => list
                    .split(',')
                    .map(str::trim)
                    .filter(|c| !c.is_empty())
                    .map(|c| StackClass::from_name(c).ok_or_else(|| format!("unknown class {c:?}")))
                    .collect::<Result<_, _>>()?,
            };
            let spinner =
                ProgressBar::new_spinner().with_message(format!("generating {family} instances"));
            spinner.enable_steady_tick(std::time::Duration::from_millis(120));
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
        CorpusCmd::Export { format, dir, out } => {
            if format != "npz" {
                return Err(format!("unknown export format {format:?} (expected npz)"));
            }
            std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            let paths = instance_paths(&dir).map_err(|e| e.to_string())?;
            let bar = ProgressBar::new(paths.len() as u64).with_style(
                ProgressStyle::with_template("export {bar:40} {pos}/{len} {msg}")
                    .expect("valid template"),
            );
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
                        // Level k's QP as the plain cascade poses it, held at the reference
                        // (tight Clarabel) point after level k − 1.
                        let eps = HqpCascade::reference().regularization();
                        let mut previous = vec![0.0; hqp.n()];
                        for (k, level) in hqp.levels().iter().enumerate() {
                            let qp =
                                level_problem(hqp, k, &previous, eps).map_err(|e| e.to_string())?;
                            let f = format!("{}.level{k}.npz", inst.id);
                            export_qp(&qp, &out.join(&f)).map_err(|e| e.to_string())?;
                            index.push_str(&format!(
                                "{f},{},{},{},{}\n",
                                inst.id,
                                inst.family.name(),
                                inst.class,
                                level.name
                            ));
                            files += 1;
                            if k + 1 < hqp.levels().len() {
                                // The reference point comes from the compressed (well-posed)
                                // form of the same level, as the reference cascade solves it.
                                let compressed = level_problem_with(hqp, k, &previous, eps, true)
                                    .map_err(|e| e.to_string())?;
                                match reference_solve(&compressed, hqp.n(), k) {
                                    Ok(x) => previous = x,
                                    Err(e) => {
                                        bar.println(format!(
                                            "warning: {}: {e}; its later levels are not exported",
                                            inst.id
                                        ));
                                        break;
                                    }
                                }
                            }
                        }
                    }
                }
            }
            bar.finish_and_clear();
            std::fs::write(out.join("index.csv"), index).map_err(|e| e.to_string())?;
            eprintln!(
                "wrote {files} .npz files and index.csv to {}",
                out.display()
            );
            Ok(())
        }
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

/// The reference (Clarabel at the high profile) solution of a level QP, restricted to x.
fn reference_solve(qp: &solvers::Qp, n: usize, k: usize) -> Result<Vec<f64>, String> {
    let settings = solvers::Settings::for_profile(solvers::ToleranceProfile::High);
    let s = solvers::solve_once(
        solvers::solver_by_name("clarabel").map_err(|e| e.to_string())?,
        qp,
        &settings,
    )
    .map_err(|e| e.to_string())?;
    if s.status != solvers::Status::Solved {
        return Err(format!(
            "the reference solve of level {k} failed: {}",
            s.status
        ));
    }
    Ok(s.x[..n].to_vec())
}
