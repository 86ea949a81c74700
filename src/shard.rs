//! Sharding a benchmark matrix: the problem × solver × profile cells of `hqpbench bench`
//! split into N deterministic slices of about equal estimated cost, so that N processes — on one
//! machine (`--jobs`) or on a cluster's nodes (`--shard K/N` per array task) — run one each and
//! `hqpbench bench merge` puts their rows together.
//!
//! - **Matrix order**: cell `(i, s, p)` of problem `i`, solver `s`, profile `p` has index
//!   `(i·S + s)·P + p`, the order in which the unsharded bench runs and writes them.
//! - **Cost estimate** ([`estimated_seconds`]): the problem's stored nonzeros (P, A, G and one
//!   per bound and per row) at a rate of [`SECONDS_PER_NONZERO`], capped at the time limit (a
//!   solve stops there) plus a floor per cell ([`CELL_OVERHEAD_S`]). It does not depend on the
//!   solver. Only its ranking matters to the balance.
//! - **Assignment** ([`assign`]): greedy longest processing time first (Graham 1969): cells by
//!   decreasing cost, ties by matrix index, each to the shard with the least estimated load so
//!   far, ties to the lowest shard. The same matrix gives the same slices in every process.
//! - **Manifest** ([`Manifest`], `shard.json` in a shard's folder): what matrix a shard belongs
//!   to and which cells are its, so that the merge can check that the shards are of one matrix,
//!   that none is missing and that each is complete.

use std::fmt;
use std::path::Path;

use problems::corpus::Problem;
use serde::{Deserialize, Serialize};

use crate::bench_matrix::{CellKey, MatrixInfo};
use crate::environment::Environment;

/// The file of a shard's folder that describes it.
pub const MANIFEST_FILE: &str = "shard.json";

/// The format tag of [`MANIFEST_FILE`].
pub const MANIFEST_FORMAT: &str = "hqpbench-shard/1";

/// Estimated seconds of work per stored nonzero of a problem (one solve at one profile). A
/// rough rate measured on this suite's Maros–Meszaros runs (dr-ipm and Clarabel: AUG2D, 80 000
/// nonzeros, 0.05–5 s; BOYD1, 1.1 million, at the 10 s limit); only the order it gives matters.
pub const SECONDS_PER_NONZERO: f64 = 1e-5;

/// Estimated fixed cost of a cell (process-side work around a solve), in seconds.
pub const CELL_OVERHEAD_S: f64 = 1e-3;

/// The K-th of N slices (K from 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardSpec {
    /// K, from 1 to `count`.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl ShardSpec {
    /// Parses `K/N` (1 ≤ K ≤ N).
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard {s:?}: expected K/N with 1 ≤ K ≤ N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// The name of this shard's folder under a `--jobs` run's `shards/`: `K-of-N`.
    pub fn folder_name(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Stored nonzeros of a problem: P, A, G (for an HQP every level's and the hard rows), plus one
/// per variable and per row.
pub fn problem_nonzeros(problem: &Problem) -> usize {
    match problem {
        Problem::Qp(qp) => {
            qp.p().nnz() + qp.a().nnz() + qp.g().nnz() + qp.n() + qp.n_eq() + qp.n_ineq()
        }
        Problem::Hqp(h) => {
            let levels: usize = h
                .levels()
                .iter()
                .map(|l| l.a.nnz() + l.g.nnz() + l.n_eq() + l.n_ineq())
                .sum();
            levels + h.hard_g().nnz() + h.hard_h().len() + h.n()
        }
    }
}

/// Estimated seconds of one cell on a problem of `nonzeros` stored nonzeros (see the module
/// doc): `CELL_OVERHEAD_S + min(time_limit, nonzeros · SECONDS_PER_NONZERO)`.
pub fn estimated_seconds(nonzeros: usize, time_limit_s: f64) -> f64 {
    CELL_OVERHEAD_S + (nonzeros as f64 * SECONDS_PER_NONZERO).min(time_limit_s)
}

/// Greedy longest-processing-time assignment of cells of the given costs to `shards` shards:
/// the shard (from 0) of each cell. Deterministic: cells in decreasing cost, ties by index; each
/// to the least loaded shard, ties to the lowest. Its largest load is at most 4/3 of the best
/// possible (Graham 1969), and at most the mean load plus the largest cell.
pub fn assign(costs: &[f64], shards: usize) -> Vec<usize> {
    let shards = shards.max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut load = vec![0.0f64; shards];
    let mut out = vec![0; costs.len()];
    for c in order {
        let mut best = 0;
        for k in 1..shards {
            if load[k] < load[best] {
                best = k;
            }
        }
        out[c] = best;
        load[best] += costs[c];
    }
    out
}

/// What a shard's folder holds (`shard.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: String,
    /// Which slice.
    pub shard: ShardSpec,
    /// The whole matrix the slice is cut from.
    pub matrix: MatrixInfo,
    /// Where this shard ran (its first run, when resumed).
    pub environment: Environment,
    /// This shard's estimated cost (s, see [`estimated_seconds`]).
    pub estimated_s: f64,
    /// The whole matrix's estimated cost (s).
    pub matrix_estimated_s: f64,
    /// This shard's cells, in the order it runs them (matrix order).
    pub cells: Vec<CellKey>,
}

impl Manifest {
    /// Reads `DIR/shard.json`; an error names the file and says what is wrong.
    pub fn load(dir: &Path) -> Result<Self, String> {
        let path = dir.join(MANIFEST_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                format!(
                    "{}: no {MANIFEST_FILE} (not a folder written by `hqpbench bench --shard`)",
                    dir.display()
                )
            } else {
                format!("{}: {e}", path.display())
            }
        })?;
        let m: Self =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if m.format != MANIFEST_FORMAT {
            return Err(format!(
                "{}: format {:?}, expected {MANIFEST_FORMAT:?}",
                path.display(),
                m.format
            ));
        }
        Ok(m)
    }

    /// Writes `DIR/shard.json` (through a temporary file and a rename).
    pub fn save(&self, dir: &Path) -> Result<(), String> {
        crate::output::write_json(&dir.join(MANIFEST_FILE), self)
    }

    /// The first difference between this shard's matrix and cut and `other`'s, if any.
    pub fn difference(&self, other: &Self) -> Option<String> {
        if self.shard.count != other.shard.count {
            return Some(format!(
                "shard counts differ ({} vs {})",
                self.shard.count, other.shard.count
            ));
        }
        self.matrix.difference(&other.matrix)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_parse_and_bad_ones_are_named() {
        assert_eq!(
            ShardSpec::parse("2/8").unwrap(),
            ShardSpec { index: 2, count: 8 }
        );
        assert_eq!(ShardSpec::parse("1/1").unwrap().to_string(), "1/1");
        assert_eq!(ShardSpec::parse("3/4").unwrap().folder_name(), "3-of-4");
        for bad in ["0/4", "5/4", "1/0", "2", "a/b", "-1/4", "1/4/2", ""] {
            let e = ShardSpec::parse(bad).unwrap_err();
            assert!(e.contains("expected K/N"), "{bad}: {e}");
        }
    }

    #[test]
    fn the_cost_grows_with_the_nonzeros_and_stops_at_the_time_limit() {
        assert!(estimated_seconds(10, 10.0) < estimated_seconds(10_000, 10.0));
        assert_eq!(
            estimated_seconds(100_000_000, 10.0),
            estimated_seconds(200_000_000, 10.0)
        );
        assert!((estimated_seconds(100_000_000, 10.0) - 10.001).abs() < 1e-12);
        assert!((estimated_seconds(0, 10.0) - CELL_OVERHEAD_S).abs() < 1e-15);
    }

    #[test]
    fn lpt_assigns_every_cell_once_deterministically_and_balances() {
        // Costs spread over four orders of magnitude, as the test set's problems are.
        let costs: Vec<f64> = (0..137u64)
            .map(|i| {
                let u = (i.wrapping_mul(2654435761) % 1000) as f64 / 1000.0;
                10f64.powf(4.0 * u - 3.0)
            })
            .collect();
        for shards in [1, 2, 3, 4, 7, 16] {
            let a = assign(&costs, shards);
            assert_eq!(a, assign(&costs, shards), "deterministic");
            assert_eq!(a.len(), costs.len());
            assert!(a.iter().all(|&k| k < shards));
            let mut load = vec![0.0; shards];
            for (c, &k) in a.iter().enumerate() {
                load[k] += costs[c];
            }
            let total: f64 = costs.iter().sum();
            let largest = costs.iter().cloned().fold(0.0, f64::max);
            let max = load.iter().cloned().fold(0.0, f64::max);
            assert!(
                max <= total / shards as f64 + largest + 1e-9,
                "{shards}: {load:?}"
            );
            // Every shard gets work while there are more cells than shards.
            assert!(load.iter().all(|&l| l > 0.0), "{shards}: {load:?}");
        }
        // By decreasing cost 3 (cell 1), 3 (cell 3), 2 (cell 0), 1 (cell 2): 1 → A, 3 → B,
        // 0 → A (tie of load: the lower shard; A = 5), 2 → B (4). Alternating by index would
        // give A = 2 + 1 = 3 and B = 6.
        let a = assign(&[2.0, 3.0, 1.0, 3.0], 2);
        assert_eq!(a, vec![0, 0, 1, 1]);
        // Ties of cost go by index, ties of load to the lowest shard.
        assert_eq!(assign(&[1.0, 1.0, 1.0], 2), vec![0, 1, 0]);
        assert!(assign(&[], 3).is_empty());
    }
}
