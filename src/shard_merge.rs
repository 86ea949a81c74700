//! `hqpbench bench merge`: the folders of the N shards of one matrix (`bench --shard K/N`)
//! put together into one `results.csv` and `REPORT.md`, written by the same code as the
//! unsharded bench ([`crate::bench_matrix::finish`]): the rows in matrix order, so that the same
//! row values give the same file, byte for byte.
//!
//! Checked first: every folder is a shard of the same matrix cut into the same N, each of the N
//! shards is there once, their cells cover the matrix exactly, and every cell has its row. A
//! failure names the folder and what is missing.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::bench_matrix::{finish, CellKey, Csv};
use crate::report::display_path;
use crate::results::{read_rows, ResultRow};
use crate::shard::Manifest;

/// Arguments of `hqpbench bench merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shard folders, each written by `hqpbench bench --shard K/N`: all N shards of one
    /// matrix.
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Output folder: results.csv and REPORT.md of the whole matrix.
    #[arg(long)]
    out: PathBuf,
    /// Drop every row that --out/results.csv already holds. Without it, rows there of cells
    /// outside the matrix (peers judged into it, other problems) are kept; the matrix's cells
    /// always come from the shards.
    #[arg(long)]
    fresh: bool,
}

/// Runs `hqpbench bench merge`.
pub fn run(args: &MergeArgs) -> Result<(), String> {
    merge(&args.dirs, &args.out, args.fresh)
}

fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Merges the shard folders `dirs` into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path, fresh: bool) -> Result<(), String> {
    if dirs.is_empty() {
        return Err("no shard folder given".into());
    }
    let mut shards: Vec<(PathBuf, Manifest)> = Vec::new();
    for d in dirs {
        if same_folder(d, out) {
            return Err(format!(
                "--out {} is one of the shard folders: merge into another folder",
                out.display()
            ));
        }
        shards.push((d.clone(), Manifest::load(d)?));
    }
    let (first_dir, first) = (&shards[0].0, &shards[0].1);
    for (d, m) in &shards[1..] {
        if let Some(diff) = first.difference(m) {
            return Err(format!(
                "{} and {} are shards of different runs: {diff}",
                first_dir.display(),
                d.display()
            ));
        }
    }
    let count = first.shard.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (k, (d, m)) in shards.iter().enumerate() {
        let slot = &mut by_index[m.shard.index - 1];
        if let Some(other) = slot {
            return Err(format!(
                "{} and {} are both shard {}",
                shards[*other].0.display(),
                d.display(),
                m.shard
            ));
        }
        *slot = Some(k);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| by_index[k].is_none())
        .map(|k| format!("{}/{count}", k + 1))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "shard(s) {} missing: the merge needs the folders of all {count} shards",
            missing.join(", ")
        ));
    }
    // The shards' cells partition the matrix.
    let matrix = first.matrix.cells();
    let in_matrix: HashSet<&CellKey> = matrix.iter().collect();
    let mut owner: HashMap<&CellKey, usize> = HashMap::new();
    for (k, (d, m)) in shards.iter().enumerate() {
        for c in &m.cells {
            if !in_matrix.contains(c) {
                return Err(format!(
                    "{}: cell {} {} {} is not in the matrix",
                    d.display(),
                    c.0,
                    c.1,
                    c.2
                ));
            }
            if let Some(&j) = owner.get(c) {
                return Err(format!(
                    "{} and {} both hold cell {} {} {}",
                    shards[j].0.display(),
                    d.display(),
                    c.0,
                    c.1,
                    c.2
                ));
            }
            owner.insert(c, k);
        }
    }
    if owner.len() != matrix.len() {
        return Err(format!(
            "the shards' cells cover {} of the matrix's {} cells",
            owner.len(),
            matrix.len()
        ));
    }
    // Every shard's rows for its cells.
    let mut rows: Vec<ResultRow> = Vec::with_capacity(matrix.len());
    let mut incomplete = Vec::new();
    for (d, m) in &shards {
        let csv = d.join("results.csv");
        let (found, bad) = read_rows(&csv)?;
        if bad > 0 {
            eprintln!(
                "warning: {bad} unreadable row(s) in {} skipped",
                csv.display()
            );
        }
        let mine: HashSet<&CellKey> = m.cells.iter().collect();
        let mut got: HashMap<CellKey, ResultRow> = HashMap::new();
        let mut foreign = 0;
        for r in found {
            let key = r.key();
            if mine.contains(&key) {
                got.insert(key, r);
            } else {
                foreign += 1;
            }
        }
        if foreign > 0 {
            eprintln!(
                "warning: {foreign} row(s) of {} are not of shard {}'s cells: left out",
                csv.display(),
                m.shard
            );
        }
        let lacking = m.cells.len() - got.len();
        if lacking > 0 {
            incomplete.push(format!(
                "shard {} ({}) has no row for {lacking} of its {} cells",
                m.shard,
                d.display(),
                m.cells.len()
            ));
        }
        rows.extend(got.into_values());
    }
    if !incomplete.is_empty() {
        return Err(format!(
            "{}: run the incomplete shard(s) again with the same command (a shard resumes \
             where it stopped), then merge",
            incomplete.join("; ")
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    if !fresh {
        let (kept, _) = read_rows(&out.join("results.csv"))?;
        rows.extend(kept.into_iter().filter(|r| !in_matrix.contains(&r.key())));
    }
    let ordered: Vec<&Manifest> = by_index
        .iter()
        .map(|k| &shards[k.expect("every shard checked present")].1)
        .collect();
    let environment = ordered[0].environment.clone();
    let mut notes = vec![format!(
        "Run as {count} shards (`hqpbench bench … --shard K/{count}`, each in its own process, \
         shards possibly at the same time: each row's times are those of its own process), \
         merged by `hqpbench bench merge`."
    )];
    let elsewhere: Vec<String> = ordered
        .iter()
        .filter(|m| m.environment != environment)
        .map(|m| format!("shard {} on {}", m.shard, m.environment.describe()))
        .collect();
    if !elsewhere.is_empty() {
        notes.push(format!(
            "The shards did not all run on the machine and commit named below: {}.",
            elsewhere.join("; ")
        ));
    }
    eprintln!(
        "merging {count} shards ({} cells) into {}",
        matrix.len(),
        display_path(out)
    );
    finish(out, &first.matrix, rows, environment, notes, Csv::Rewrite)
}
