//! The matrix of `hqpbench bench`: its command-line arguments, the test set or corpus items ×
//! solvers × profiles it makes (a [`Plan`]), each cell's estimated cost and the deterministic
//! slices of `--shard K/N` — what the command runs and what `--jobs` hands to its processes.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use problems::corpus::{self, Instance, Problem};
use solvers::maros::{self, Subset};
use solvers::{ToleranceProfile, SOLVER_NAMES};

use crate::bench_matrix::{CellKey, MatrixInfo};
use crate::environment::Environment;
use crate::options::parse_time_limit;
use crate::options::{joined, list_of, solver_name, Tol};
use crate::problem_run::{item_of, Item};
use crate::report::display_path;
use crate::shard::{self, Manifest, ShardSpec, MANIFEST_FORMAT};

/// Arguments of `hqpbench bench`.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub(crate) action: Option<BenchAction>,
    /// Test set: maros-meszaros or maros-meszaros-dense.
    #[arg(
        long,
        default_value = "maros-meszaros-dense",
        conflicts_with = "corpus"
    )]
    set: TestSet,
    /// A corpus folder (from `hqpbench corpus generate`) instead of a test set; HQP instances run
    /// through the cascade over each solver.
    #[arg(long)]
    corpus: Option<PathBuf>,
    /// Comma-separated solver names.
    #[arg(long, default_value = "dr-ipm,clarabel,osqp", value_delimiter = ',', value_parser = solver_name())]
    solvers: Vec<String>,
    /// Comma-separated tolerance profiles.
    #[arg(long, default_value = "high,mid,low,default", value_delimiter = ',', value_parser = list_of::<Tol>())]
    tol: Vec<Tol>,
    /// Output folder (results.csv, REPORT.md, SVG plots; a shard's rows and shard.json).
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Folder of the Maros–Meszaros .mat files (default: the copy in this repository).
    #[arg(long)]
    data: Option<PathBuf>,
    /// Time limit of each solve, in seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Only these problems (comma-separated names).
    #[arg(long)]
    problems: Option<String>,
    /// Ignore and replace an existing results.csv instead of resuming it.
    #[arg(long)]
    pub(crate) fresh: bool,
    /// Published qpbenchmark results to show beside the suite's, per profile: a qpbenchmark
    /// results CSV (its report `.md` of the same stem beside it gives the run's machine and
    /// versions) or a qpbenchmark report `.md`.
    #[arg(long)]
    qpbenchmark: Option<PathBuf>,
    /// Add to the report a table of the problems that each solver is the only one to solve.
    #[arg(long)]
    unique_solves: bool,
    /// End the process when a cell is still running this many seconds after it started (a
    /// solver that does not stop at its time limit): the cell is recorded as a time_limit
    /// failure when the bench runs again, which --jobs and the Slurm script do at once.
    #[arg(long, value_name = "SECONDS")]
    cell_timeout: Option<f64>,
    /// Run only the K-th of N slices of the problem × solver × profile matrix (balanced by an
    /// estimate of each cell's cost); writes the slice's rows and shard.json to --out, for
    /// `hqpbench bench merge`.
    #[arg(long, value_name = "K/N", conflicts_with = "jobs")]
    pub(crate) shard: Option<String>,
    /// Run the matrix as J slices in J local processes at the same time (folders
    /// OUT/shards/K-of-J, logs in them), then merge them into --out.
    #[arg(long, value_name = "J", value_parser = clap::value_parser!(u32).range(1..=256))]
    pub(crate) jobs: Option<u32>,
}

#[derive(clap::Subcommand)]
pub enum BenchAction {
    /// Merge the folders of `hqpbench bench --shard K/N` runs into one results.csv and
    /// REPORT.md: the rows in the order the unsharded run writes them.
    Merge(crate::shard_merge::MergeArgs),
}

impl BenchArgs {
    /// The command line of the same matrix for a child process: shard `spec`, output `out`,
    /// started over when `fresh`.
    pub fn child_args(&self, spec: ShardSpec, out: &Path, fresh: bool) -> Vec<OsString> {
        let mut a: Vec<OsString> = vec!["bench".into()];
        let mut push = |k: &str, v: OsString| {
            a.push(k.into());
            a.push(v);
        };
        match &self.corpus {
            Some(c) => push("--corpus", c.into()),
            None => push("--set", self.set.name().into()),
        }
        push("--solvers", self.solvers.join(",").into());
        push("--tol", self.tol_list().into());
        push("--time-limit", self.time_limit.to_string().into());
        if let Some(d) = &self.data {
            push("--data", d.into());
        }
        if let Some(p) = &self.problems {
            push("--problems", p.clone().into());
        }
        if let Some(q) = &self.qpbenchmark {
            push("--qpbenchmark", q.into());
        }
        if let Some(t) = self.cell_timeout {
            push("--cell-timeout", t.to_string().into());
        }
        push("--shard", spec.to_string().into());
        push("--out", out.into());
        if self.unique_solves {
            a.push("--unique-solves".into());
        }
        if fresh {
            a.push("--fresh".into());
        }
        a
    }

    /// `--tol` as it is typed: the profiles' names, comma-separated.
    fn tol_list(&self) -> String {
        joined(&self.tol, |t: Tol| t.0.name())
    }

    /// The output folder (clap requires it unless a subcommand is given).
    pub fn out(&self) -> Result<&Path, String> {
        self.out
            .as_deref()
            .ok_or_else(|| "--out is required".to_string())
    }

    /// Whether to start over.
    pub fn fresh(&self) -> bool {
        self.fresh
    }

    /// The unsharded command of this matrix, without `--out`.
    fn command(&self) -> String {
        let mut c = format!(
            "hqpbench bench {} --solvers {} --tol {} --time-limit {}",
            match &self.corpus {
                Some(d) => format!("--corpus {}", display_path(d)),
                None => format!("--set {}", self.set.name()),
            },
            self.solvers.join(","),
            self.tol_list(),
            self.time_limit
        );
        if let Some(d) = &self.data {
            c += &format!(" --data {}", display_path(d));
        }
        if let Some(p) = &self.problems {
            c += &format!(" --problems {p}");
        }
        if let Some(q) = &self.qpbenchmark {
            c += &format!(" --qpbenchmark {}", display_path(q));
        }
        if let Some(t) = self.cell_timeout {
            c += &format!(" --cell-timeout {t}");
        }
        if self.unique_solves {
            c += " --unique-solves";
        }
        c
    }
}

/// The repository's copy of the test set.
pub fn default_maros_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join("maros_meszaros")
}

fn split_list(s: &str) -> Vec<String> {
    s.split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect()
}

/// A test set of `--set`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TestSet {
    /// Every Maros–Meszaros problem.
    MarosMeszaros,
    /// The Maros–Meszaros problems small enough for dense solvers.
    MarosMeszarosDense,
}

impl TestSet {
    /// Its name on the command line.
    pub fn name(self) -> String {
        crate::options::value_name(&self)
    }

    /// Its subset and title.
    pub fn subset(self) -> (Subset, &'static str) {
        match self {
            Self::MarosMeszaros => (Subset::All, "Maros–Meszaros test set"),
            Self::MarosMeszarosDense => (Subset::Dense, "Maros–Meszaros dense subset"),
        }
    }
}

/// Loads the items of a Maros–Meszaros subset.
pub fn test_set_items(
    data: &Path,
    subset: Subset,
    only: Option<&Vec<String>>,
) -> Result<(Vec<Item>, usize), String> {
    let files = maros::problem_files(data).map_err(|e| e.to_string())?;
    if files.is_empty() {
        return Err(format!("no .mat files in {}", data.display()));
    }
    let loading = crate::output::progress(files.len(), "loading", "files");
    let mut items = Vec::new();
    for f in &files {
        let stem = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        loading.set_message(stem.clone());
        loading.inc(1);
        if only.is_some_and(|o| !o.contains(&stem)) {
            continue;
        }
        match maros::load(f) {
            Ok(p) if subset.contains(&p.qp) => items.push(Item {
                name: p.name,
                family: "maros-meszaros".into(),
                class: String::new(),
                problem: Problem::Qp(p.qp),
            }),
            Ok(_) => {}
            Err(e) => loading.println(format!("warning: skipping {}: {e}", f.display())),
        }
    }
    loading.finish_and_clear();
    Ok((items, files.len()))
}

/// Loads the items of a corpus folder (a damaged instance is reported and skipped).
pub fn corpus_items(dir: &Path, only: Option<&Vec<String>>) -> Result<(Vec<Item>, usize), String> {
    let paths = corpus::instance_paths(dir).map_err(|e| e.to_string())?;
    let mut items = Vec::new();
    for p in &paths {
        match Instance::load(p) {
            Ok(inst) if only.is_none_or(|o| o.contains(&inst.id)) => items.push(item_of(inst)),
            Ok(_) => {}
            Err(e) => eprintln!("warning: skipping {e}"),
        }
    }
    Ok((items, paths.len()))
}

/// A bench run's problems, loaded, and the matrix they make with its solvers and profiles.
pub struct Plan {
    /// The problems, in matrix order.
    pub items: Vec<Item>,
    /// The matrix.
    pub info: MatrixInfo,
}

impl Plan {
    /// The problem, solver and profile of cell `c` (matrix order).
    pub(crate) fn cell(&self, c: usize) -> (usize, &str, ToleranceProfile) {
        let (s, p) = (self.info.solvers.len(), self.info.profiles.len());
        (
            c / (s * p),
            self.info.solvers[(c / p) % s].as_str(),
            self.info.profiles[c % p],
        )
    }

    /// Number of cells.
    pub(crate) fn len(&self) -> usize {
        self.items.len() * self.info.solvers.len() * self.info.profiles.len()
    }

    /// The key of cell `c`.
    pub(crate) fn key(&self, c: usize) -> CellKey {
        let (i, s, p) = self.cell(c);
        (
            self.items[i].name.clone(),
            s.to_string(),
            p.name().to_string(),
        )
    }
}

/// Checks the arguments and loads the problems.
pub fn prepare(args: &BenchArgs) -> Result<Plan, String> {
    let (subset, title) = args.set.subset();
    if let Some(q) = &args.qpbenchmark {
        // Read it now, so a wrong file fails before the run rather than in the report.
        crate::qpbenchmark::Published::load(&q.to_string_lossy())?;
    }
    let solvers = args.solvers.clone();
    if solvers.is_empty() {
        return Err("no solver given".into());
    }
    for (k, s) in solvers.iter().enumerate() {
        solvers::check_solver_name(s)
            .map_err(|e| format!("{e} (known: {})", SOLVER_NAMES.join(", ")))?;
        if solvers[..k].contains(s) {
            return Err(format!("solver {s} is given twice in --solvers"));
        }
    }
    let profiles: Vec<ToleranceProfile> = args.tol.iter().map(|t| t.0).collect();
    if profiles.is_empty() {
        return Err("no tolerance profile given".into());
    }
    for (k, p) in profiles.iter().enumerate() {
        if profiles[..k].contains(p) {
            return Err(format!("profile {} is given twice in --tol", p.name()));
        }
    }
    parse_time_limit(args.time_limit)?;
    if let Some(t) = args.cell_timeout {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!(
                "--cell-timeout must be a positive number of seconds, got {t}"
            ));
        }
    }
    let only: Option<Vec<String>> = args.problems.as_deref().map(split_list);
    let (items, available, source) = match &args.corpus {
        Some(dir) => {
            let (items, n) = corpus_items(dir, only.as_ref())?;
            (items, n, format!("corpus `{}`", display_path(dir)))
        }
        None => {
            let data = args.data.clone().unwrap_or_else(default_maros_dir);
            let (items, n) = test_set_items(&data, subset, only.as_ref())?;
            (
                items,
                n,
                format!("{} of `{}`", args.set.name(), display_path(&data)),
            )
        }
    };
    if items.is_empty() {
        return Err("no problem was selected".into());
    }
    let info = MatrixInfo {
        problems: items.iter().map(|i| i.name.clone()).collect(),
        solvers,
        profiles,
        time_limit_s: args.time_limit,
        title: if args.corpus.is_some() {
            "hqpbench corpus".into()
        } else {
            title.into()
        },
        source,
        available,
        command: args.command(),
        qpbenchmark: args
            .qpbenchmark
            .as_ref()
            .map(|q| q.to_string_lossy().into_owned()),
        unique_solves: args.unique_solves,
        cell_timeout_s: args.cell_timeout,
    };
    Ok(Plan { items, info })
}

/// Estimated seconds of every cell of the plan (see [`shard::estimated_seconds`]).
fn cell_costs(plan: &Plan) -> Vec<f64> {
    let per_item = plan.info.solvers.len() * plan.info.profiles.len();
    plan.items
        .iter()
        .flat_map(|item| {
            let c = shard::estimated_seconds(
                shard::problem_nonzeros(&item.problem),
                plan.info.time_limit_s,
            );
            std::iter::repeat_n(c, per_item)
        })
        .collect()
}

/// The cells (matrix indices, ascending) of shard `spec` and the manifest of its folder.
pub fn shard_cells(plan: &Plan, spec: ShardSpec) -> (Vec<usize>, Manifest) {
    let costs = cell_costs(plan);
    let assignment = shard::assign(&costs, spec.count);
    let mine: Vec<usize> = (0..plan.len())
        .filter(|&c| assignment[c] == spec.index - 1)
        .collect();
    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        shard: spec,
        matrix: plan.info.clone(),
        environment: Environment::current(),
        estimated_s: mine.iter().map(|&c| costs[c]).sum(),
        matrix_estimated_s: costs.iter().sum(),
        cells: mine.iter().map(|&c| plan.key(c)).collect(),
    };
    (mine, manifest)
}
