//! The export folder the peers harness (`peers/`) and qpbenchmark read, format
//! `hqpbench-peers/1` (`peers/README.md`):
//!
//! ```text
//! OUT/manifest.json        {"format": "hqpbench-peers/1", "problems": [...], "hqps": [...]}
//! OUT/problems/<name>.npz  q, h, b, lb, ub (float64); P, G, A as CSC (int64 indices)
//! ```
//!
//! A QP is one problem; an HQP is one problem per level, `<id>.level<k>`, the level QPs (4.21)
//! held at the reference cascade's points ([`solvers::hqp::reference_level_qps`]). `hqps` (which the
//! harness does not read) lists each HQP with its dimensions and how many of its levels were
//! exported, so that `hqpbench peers judge` can put the levels together again.

use std::path::Path;

use problems::corpus::Problem;
use problems::npz::{export_peers_qp, PEERS_FORMAT};
use serde::{Deserialize, Serialize};
use solvers::Qp;

use crate::problem_run::Item;
use solvers::hqp::reference_level_qps;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// `manifest.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Manifest {
    /// [`PEERS_FORMAT`].
    pub format: String,
    /// What was exported (a test set or a corpus, and the command).
    #[serde(default)]
    pub source: String,
    /// One entry per exported QP.
    pub problems: Vec<Entry>,
    /// The HQPs whose levels are among the problems.
    #[serde(default)]
    pub hqps: Vec<HqpEntry>,
}

/// One exported QP.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// Problem name (a QP's name, or `<id>.level<k>`).
    pub name: String,
    /// Its archive, relative to the folder.
    pub file: String,
    /// Family.
    pub family: String,
    /// Singular-stack class (empty for the test sets).
    pub class: String,
    /// The HQP and level it is, or null.
    pub hqp: Option<HqpRef>,
    /// Variables.
    pub n: usize,
    /// Equality rows.
    pub n_eq: usize,
    /// Inequality rows (all of G, rows with h = +∞ included).
    pub n_ineq: usize,
}

/// Which level of which HQP an entry is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HqpRef {
    /// The HQP's id.
    pub id: String,
    /// Level index (0 first).
    pub level: usize,
    /// Levels of the HQP.
    pub levels: usize,
}

/// One HQP of the export.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HqpEntry {
    /// Its id.
    pub id: String,
    /// Family.
    pub family: String,
    /// Class.
    pub class: String,
    /// Levels.
    pub levels: usize,
    /// Levels exported (fewer when the reference cascade failed on one).
    pub exported_levels: usize,
    /// The HQP's variables, equality rows and inequality rows (summed over levels, hard
    /// constraints included), as the built-in solvers' rows give them.
    pub n: usize,
    /// See `n`.
    pub n_eq: usize,
    /// See `n`.
    pub n_ineq: usize,
    /// Why levels are missing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl Manifest {
    /// Reads `dir/manifest.json`, checking its format tag.
    pub fn load(dir: &Path) -> Result<Self, String> {
        let path = dir.join(MANIFEST);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let m: Manifest =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if m.format != PEERS_FORMAT {
            return Err(format!(
                "{}: format {:?}, expected {PEERS_FORMAT:?}",
                path.display(),
                m.format
            ));
        }
        Ok(m)
    }
}

/// What an export wrote.
pub struct ExportSummary {
    /// QPs written.
    pub problems: usize,
    /// HQPs among the items.
    pub hqps: usize,
    /// HQPs with levels left out.
    pub incomplete: usize,
}

/// A name that is safe as a file name (the names here are already; this guards the rest).
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn entry(name: String, item: &Item, qp: &Qp, hqp: Option<HqpRef>) -> Entry {
    Entry {
        file: format!("problems/{}.npz", file_stem(&name)),
        name,
        family: item.family.clone(),
        class: item.class.clone(),
        hqp,
        n: qp.n(),
        n_eq: qp.n_eq(),
        n_ineq: qp.n_ineq(),
    }
}

/// Writes `items` into `out` in the peers format.
pub fn export(items: &[Item], out: &Path, source: &str) -> Result<ExportSummary, String> {
    let problems_dir = out.join("problems");
    std::fs::create_dir_all(&problems_dir)
        .map_err(|e| format!("{}: {e}", problems_dir.display()))?;
    let bar = crate::output::progress(items.len(), "export", "problems");
    let mut manifest = Manifest {
        format: PEERS_FORMAT.into(),
        source: source.into(),
        problems: Vec::new(),
        hqps: Vec::new(),
    };
    let mut incomplete = 0;
    let write =
        |e: &Entry, qp: &Qp| export_peers_qp(qp, &out.join(&e.file)).map_err(|e| e.to_string());
    for item in items {
        bar.set_message(item.name.clone());
        match &item.problem {
            Problem::Qp(qp) => {
                let e = entry(item.name.clone(), item, qp, None);
                write(&e, qp)?;
                manifest.problems.push(e);
            }
            Problem::Hqp(hqp) => {
                let levels = reference_level_qps(hqp).map_err(|e| format!("{}: {e}", item.name))?;
                let total = hqp.levels().len();
                for (k, qp) in levels.qps.iter().enumerate() {
                    let e = entry(
                        format!("{}.level{k}", item.name),
                        item,
                        qp,
                        Some(HqpRef {
                            id: item.name.clone(),
                            level: k,
                            levels: total,
                        }),
                    );
                    write(&e, qp)?;
                    manifest.problems.push(e);
                }
                if let Some(why) = &levels.failure {
                    bar.println(format!("warning: {}: {why}", item.name));
                    incomplete += 1;
                }
                let (n, n_eq, n_ineq) = item.problem.dimensions();
                manifest.hqps.push(HqpEntry {
                    id: item.name.clone(),
                    family: item.family.clone(),
                    class: item.class.clone(),
                    levels: total,
                    exported_levels: levels.qps.len(),
                    n,
                    n_eq,
                    n_ineq,
                    note: levels.failure,
                });
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    crate::output::write_json(&out.join(MANIFEST), &manifest)?;
    Ok(ExportSummary {
        problems: manifest.problems.len(),
        hqps: manifest.hqps.len(),
        incomplete,
    })
}

/// The qpbenchmark test-set module (`peers/qpbenchmark_testset.py`), written beside an export.
pub const QPBENCHMARK_MODULE: &str = include_str!("../peers/qpbenchmark_testset.py");

/// Checks a module name for qpbenchmark's loader: a Python identifier that does not shadow
/// the modules the test set imports. qpbenchmark imports `OUT/<name>.py` as module `<name>`
/// and looks for the class `name.title().replace("_", "")`, which the module binds.
pub fn check_module_name(name: &str) -> Result<(), String> {
    let ident = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ident {
        return Err(format!(
            "module name {name:?} is not a Python identifier (letters, digits, _; not a digit first)"
        ));
    }
    const TAKEN: [&str; 10] = [
        "qpbenchmark",
        "qpsolvers",
        "numpy",
        "scipy",
        "json",
        "os",
        "typing",
        "sys",
        "pandas",
        "hqpbench_peers",
    ];
    if TAKEN.contains(&name) {
        return Err(format!(
            "module name {name:?} would shadow the installed module of that name"
        ));
    }
    Ok(())
}

/// Writes the qpbenchmark module as `out/<module>.py`.
pub fn write_qpbenchmark_module(out: &Path, module: &str) -> Result<std::path::PathBuf, String> {
    check_module_name(module)?;
    let path = out.join(format!("{module}.py"));
    crate::output::write_text(&path, QPBENCHMARK_MODULE)?;
    Ok(path)
}
