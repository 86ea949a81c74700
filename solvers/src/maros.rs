//! The Maros–Meszaros test set: reading its `.mat` files and converting them to the standard
//! form exactly as qpbenchmark's `maros_meszaros.py` does.
//!
//! Each file holds `P`, `q`, `A`, `l`, `u`, `n`, `m` for min ½xᵀPx + qᵀx s.t. l ≤ Ax ≤ u, the
//! last n rows of A being the identity (box bounds) and ±1e20 meaning infinite. Values beyond
//! ±9e19 become infinite; rows C of A (all but the last n) with u − l < 1e-10 are equalities
//! (b = u); the others give G = [C; −C], h = [u; −l], keeping finite h only; the last n rows
//! give lb and ub.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::{MatError, MatFile, Qp, QpError};

/// Why a test-set problem could not be loaded.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MarosError {
    /// The file is not a readable MAT file.
    #[error(transparent)]
    Mat(#[from] MatError),
    /// The data do not describe a valid problem.
    #[error("{name}: {reason}")]
    Invalid {
        /// Problem name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// The converted problem fails validation.
    #[error("{name}: {source}")]
    Qp {
        /// Problem name.
        name: String,
        /// Cause.
        source: QpError,
    },
    /// The folder cannot be listed.
    #[error("cannot list {path}: {source}")]
    Io {
        /// Folder.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
}

/// A named problem of the test set.
#[derive(Clone, Debug)]
pub struct MarosProblem {
    /// File stem (`HS21`, `QAFIRO`, …).
    pub name: String,
    /// The problem in standard form.
    pub qp: Qp,
    /// The constant `r` of the objective ½xᵀPx + qᵀx + r (not part of [`Qp`]; the published
    /// optimal values include it).
    pub offset: f64,
}

/// Which problems of the folder a benchmark uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subset {
    /// All of them.
    All,
    /// qpbenchmark's dense subset: n ≤ 1000 and at most 1000 constraints, counting G and A rows
    /// and one row per lower bound (`maros_meszaros_dense.py`).
    Dense,
}

impl Subset {
    /// Whether `qp` belongs to the subset.
    pub fn contains(self, qp: &Qp) -> bool {
        match self {
            Subset::All => true,
            Subset::Dense => qp.n() <= 1000 && qp.n_ineq() + qp.n_eq() + qp.n() <= 1000,
        }
    }
}

/// Infinity as written in the files.
const INF_THRESHOLD: f64 = 9e19;

fn to_inf(v: f64) -> f64 {
    if v > INF_THRESHOLD {
        f64::INFINITY
    } else if v < -INF_THRESHOLD {
        f64::NEG_INFINITY
    } else {
        v
    }
}

/// Loads one problem file.
pub fn load(path: &Path) -> Result<MarosProblem, MarosError> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mat = MatFile::read(path)?;
    let invalid = |reason: String| MarosError::Invalid {
        name: name.clone(),
        reason,
    };
    let p = mat.sparse("P")?;
    let q = mat.vector("q")?;
    let a = mat.sparse("A")?;
    let l: Vec<f64> = mat.vector("l")?.into_iter().map(to_inf).collect();
    let u: Vec<f64> = mat.vector("u")?.into_iter().map(to_inf).collect();
    let offset = match mat.get("r") {
        Some(_) => mat.scalar("r")?,
        None => 0.0,
    };
    if !offset.is_finite() {
        return Err(invalid(format!(
            "the objective constant r = {offset} is not finite"
        )));
    }
    let n = mat.scalar("n")?;
    let m = mat.scalar("m")?;
    if n.fract() != 0.0 || m.fract() != 0.0 || n < 0.0 || m < 0.0 {
        return Err(invalid(format!("n = {n}, m = {m} are not counts")));
    }
    let (n, m) = (n as usize, m as usize);
    if a.nrows() != m || a.ncols() != n || p.nrows() != n || p.ncols() != n {
        return Err(invalid(format!(
            "A is {} × {}, P is {} × {}, expected m = {m}, n = {n}",
            a.nrows(),
            a.ncols(),
            p.nrows(),
            p.ncols()
        )));
    }
    if q.len() != n || l.len() != m || u.len() != m || m < n {
        return Err(invalid(format!(
            "q has {}, l {}, u {} entries (n = {n}, m = {m})",
            q.len(),
            l.len(),
            u.len()
        )));
    }
    if a.iter().any(|(_, _, v)| v.abs() > INF_THRESHOLD) {
        return Err(invalid("A holds infinite entries".into()));
    }
    let mc = m - n;
    // The last n rows must be the identity.
    let at = a.transpose();
    for i in mc..m {
        let cols = &at.row_idx()[at.col_ptr()[i]..at.col_ptr()[i + 1]];
        let vals = &at.values()[at.col_ptr()[i]..at.col_ptr()[i + 1]];
        if cols != [i - mc] || vals != [1.0] {
            return Err(invalid(format!(
                "row {i} of A is not a row of the identity"
            )));
        }
    }
    let lb = l[mc..].to_vec();
    let ub = u[mc..].to_vec();
    let is_equality = |i: usize| u[i] - l[i] < 1e-10;
    let eq_rows: Vec<usize> = (0..mc).filter(|&i| is_equality(i)).collect();
    let ineq_rows: Vec<usize> = (0..mc).filter(|&i| !is_equality(i)).collect();
    let a_eq = a.select_rows(&eq_rows, &vec![1.0; eq_rows.len()]);
    let b: Vec<f64> = eq_rows.iter().map(|&i| u[i]).collect();
    if let Some(i) = b.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "equality row {} has an infinite right-hand side",
            eq_rows[i]
        )));
    }
    // G = [C; −C], h = [u; −l], finite h only.
    let mut g_rows = Vec::new();
    let mut g_sign = Vec::new();
    let mut h = Vec::new();
    for &i in &ineq_rows {
        if u[i] < f64::INFINITY {
            g_rows.push(i);
            g_sign.push(1.0);
            h.push(u[i]);
        }
    }
    for &i in &ineq_rows {
        if -l[i] < f64::INFINITY {
            g_rows.push(i);
            g_sign.push(-1.0);
            h.push(-l[i]);
        }
    }
    let g = a.select_rows(&g_rows, &g_sign);
    let qp = Qp::builder(p, q)
        .inequalities(g, h)
        .equalities(a_eq, b)
        .bounds(lb, ub)
        .build()
        .map_err(|source| MarosError::Qp {
            name: name.clone(),
            source,
        })?;
    Ok(MarosProblem { name, qp, offset })
}

/// The `.mat` problem files of `dir`, sorted by name.
pub fn problem_files(dir: &Path) -> Result<Vec<PathBuf>, MarosError> {
    let entries = std::fs::read_dir(dir).map_err(|source| MarosError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "mat"))
        .collect();
    files.sort();
    Ok(files)
}
