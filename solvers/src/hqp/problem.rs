//! The HQP problem type.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::qp::{dot, finite_or_none, none_to};
use crate::{CscMatrix, QpError};

/// Why an HQP was rejected.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum HqpError {
    /// A level's data are inconsistent.
    #[error("level {level} ({name}): {source}")]
    Level {
        /// Level index (0 is the highest priority).
        level: usize,
        /// Level name.
        name: String,
        /// Cause.
        source: QpError,
    },
    /// The hard bounds are inconsistent.
    #[error("bounds: {0}")]
    Bounds(QpError),
    /// The hard inequalities are inconsistent.
    #[error("hard inequalities: {0}")]
    Hard(QpError),
    /// A value setter named a level the HQP does not have.
    #[error("no level {level} (the HQP has {levels})")]
    NoLevel {
        /// The index asked for.
        level: usize,
        /// How many levels there are.
        levels: usize,
    },
}

/// One priority level: equality tasks A x = b and inequality tasks G x ≤ h, all soft.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "HqpLevelRaw", into = "HqpLevelRaw")]
pub struct HqpLevel {
    /// A name for reports (`dynamics`, `contacts`, `posture`, …).
    pub name: String,
    /// Equality task matrix.
    pub a: CscMatrix,
    /// Equality task target.
    pub b: Vec<f64>,
    /// Inequality task matrix.
    pub g: CscMatrix,
    /// Inequality task bound.
    pub h: Vec<f64>,
}

/// Serialised level: infinite h as `null`.
#[derive(Clone, Serialize, Deserialize)]
struct HqpLevelRaw {
    name: String,
    a: CscMatrix,
    b: Vec<f64>,
    g: CscMatrix,
    h: Vec<Option<f64>>,
}

impl From<HqpLevel> for HqpLevelRaw {
    fn from(l: HqpLevel) -> Self {
        Self {
            h: finite_or_none(&l.h),
            name: l.name,
            a: l.a,
            b: l.b,
            g: l.g,
        }
    }
}

impl TryFrom<HqpLevelRaw> for HqpLevel {
    type Error = QpError;
    fn try_from(r: HqpLevelRaw) -> Result<Self, QpError> {
        Ok(Self {
            h: none_to(&r.h, f64::INFINITY),
            name: r.name,
            a: r.a,
            b: r.b,
            g: r.g,
        })
    }
}

impl HqpLevel {
    /// A level of equality tasks only.
    pub fn equalities(name: &str, a: CscMatrix, b: Vec<f64>) -> Self {
        let n = a.ncols();
        Self {
            name: name.to_string(),
            a,
            b,
            g: CscMatrix::zeros(0, n),
            h: Vec::new(),
        }
    }

    /// A level of inequality tasks only.
    pub fn inequalities(name: &str, g: CscMatrix, h: Vec<f64>) -> Self {
        let n = g.ncols();
        Self {
            name: name.to_string(),
            a: CscMatrix::zeros(0, n),
            b: Vec::new(),
            g,
            h,
        }
    }

    /// Equality rows.
    pub fn n_eq(&self) -> usize {
        self.a.nrows()
    }

    /// Inequality rows.
    pub fn n_ineq(&self) -> usize {
        self.g.nrows()
    }

    /// The level's violation at x: ½‖A x − b‖² + ½‖(G x − h)⁺‖², the objective (4.21)
    /// minimises.
    pub fn violation(&self, x: &[f64]) -> f64 {
        let (eq, ineq) = self.slack_norms(x);
        0.5 * (eq * eq + ineq * ineq)
    }

    /// ‖A x − b‖₂ and ‖(G x − h)⁺‖₂ at x.
    pub fn slack_norms(&self, x: &[f64]) -> (f64, f64) {
        self.slack_norms_with(x, &mut Vec::new())
    }

    /// [`HqpLevel::slack_norms`] with a caller's scratch buffer (reused: nothing is allocated
    /// once it has the size of the level's larger block).
    pub fn slack_norms_with(&self, x: &[f64], work: &mut Vec<f64>) -> (f64, f64) {
        work.clear();
        work.extend(self.b.iter().map(|v| -v));
        self.a.mul_add(1.0, x, work);
        let eq = dot(work, work).sqrt();
        work.clear();
        work.extend(self.h.iter().map(|v| -v));
        self.g.mul_add(1.0, x, work);
        work.iter_mut().for_each(|v| *v = v.max(0.0));
        (eq, dot(work, work).sqrt())
    }
}

/// A fresh pattern id of an HQP.
fn next_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Checks the length of a replacement vector and that every entry passes `ok` (the checks of
/// the [`crate::Qp`] value setters).
fn check_vector(
    what: &'static str,
    v: &[f64],
    len: usize,
    ok: impl Fn(f64) -> bool,
) -> Result<(), QpError> {
    if v.len() != len {
        return Err(QpError::DimensionMismatch(format!(
            "{what} has {} entries, expected {len}",
            v.len()
        )));
    }
    match v.iter().position(|&x| !ok(x)) {
        Some(index) => Err(QpError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// The error of a level's setter, naming the level (its name is copied only on failure).
fn level_check(k: usize, l: &HqpLevel, r: Result<(), QpError>) -> Result<(), HqpError> {
    r.map_err(|source| HqpError::Level {
        level: k,
        name: l.name.clone(),
        source,
    })
}

fn not_nan_or_minus_inf(x: f64) -> bool {
    !x.is_nan() && x != f64::NEG_INFINITY
}

/// A replacement bound vector must be finite where the old one was, and only there.
fn same_finiteness(what: &str, old: &[f64], new: &[f64]) -> Result<(), QpError> {
    match (0..new.len()).find(|&i| new[i].is_finite() != old[i].is_finite()) {
        Some(i) => Err(QpError::StructureChange(format!(
            "{what}[{i}] changes between finite and infinite"
        ))),
        None => Ok(()),
    }
}

/// A hierarchical QP over `n` variables: levels in priority order (0 first), and hard
/// constraints that hold at every level: bounds lb ≤ x ≤ ub and inequalities G x ≤ h (a
/// friction pyramid, say).
///
/// Like a [`crate::Qp`], an HQP carries a *pattern id*: HQPs built separately get different
/// ids, a clone and an HQP changed through the value setters ([`Hqp::set_level_a_values`],
/// [`Hqp::set_level_b`], …) keep theirs, so that a cascade holding the level QPs of one HQP
/// takes another with the same id as a numeric update (see [`crate::hqp::HqpCascade`]). The id
/// is not part of the value: equality compares the data only.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "HqpRaw", into = "HqpRaw")]
pub struct Hqp {
    id: u64,
    n: usize,
    levels: Vec<HqpLevel>,
    lb: Vec<f64>,
    ub: Vec<f64>,
    hard_g: CscMatrix,
    hard_h: Vec<f64>,
}

impl PartialEq for Hqp {
    fn eq(&self, o: &Self) -> bool {
        self.n == o.n
            && self.levels == o.levels
            && self.lb == o.lb
            && self.ub == o.ub
            && self.hard_g == o.hard_g
            && self.hard_h == o.hard_h
    }
}

/// Serialised HQP: infinite bounds as `null`; reading validates again.
#[derive(Clone, Serialize, Deserialize)]
struct HqpRaw {
    n: usize,
    levels: Vec<HqpLevel>,
    lb: Vec<Option<f64>>,
    ub: Vec<Option<f64>>,
    hard_g: CscMatrix,
    hard_h: Vec<Option<f64>>,
}

impl From<Hqp> for HqpRaw {
    fn from(h: Hqp) -> Self {
        Self {
            n: h.n,
            lb: finite_or_none(&h.lb),
            ub: finite_or_none(&h.ub),
            hard_h: finite_or_none(&h.hard_h),
            levels: h.levels,
            hard_g: h.hard_g,
        }
    }
}

impl TryFrom<HqpRaw> for Hqp {
    type Error = HqpError;
    fn try_from(r: HqpRaw) -> Result<Self, HqpError> {
        Hqp::with_bounds(
            r.n,
            r.levels,
            none_to(&r.lb, f64::NEG_INFINITY),
            none_to(&r.ub, f64::INFINITY),
        )?
        .with_hard_inequalities(r.hard_g, none_to(&r.hard_h, f64::INFINITY))
    }
}

impl Hqp {
    /// Builds and validates an HQP without hard bounds.
    pub fn new(n: usize, levels: Vec<HqpLevel>) -> Result<Self, HqpError> {
        Self::with_bounds(
            n,
            levels,
            vec![f64::NEG_INFINITY; n],
            vec![f64::INFINITY; n],
        )
    }

    /// Builds and validates an HQP with hard bounds.
    pub fn with_bounds(
        n: usize,
        levels: Vec<HqpLevel>,
        lb: Vec<f64>,
        ub: Vec<f64>,
    ) -> Result<Self, HqpError> {
        for (k, l) in levels.iter().enumerate() {
            let err = |source| HqpError::Level {
                level: k,
                name: l.name.clone(),
                source,
            };
            if l.a.ncols() != n || l.g.ncols() != n {
                return Err(err(QpError::DimensionMismatch(format!(
                    "task matrices have {} and {} columns, expected {n}",
                    l.a.ncols(),
                    l.g.ncols()
                ))));
            }
            if l.b.len() != l.a.nrows() || l.h.len() != l.g.nrows() {
                return Err(err(QpError::DimensionMismatch(format!(
                    "{} equality rows with {} targets, {} inequality rows with {} bounds",
                    l.a.nrows(),
                    l.b.len(),
                    l.g.nrows(),
                    l.h.len()
                ))));
            }
            for (what, m) in [("A", &l.a), ("G", &l.g)] {
                if let Some((i, _)) = m.first_non_finite() {
                    return Err(err(QpError::NonFinite { what, index: i }));
                }
            }
            if let Some(i) = l.b.iter().position(|v| !v.is_finite()) {
                return Err(err(QpError::NonFinite {
                    what: "b",
                    index: i,
                }));
            }
            if let Some(i) =
                l.h.iter()
                    .position(|v| v.is_nan() || *v == f64::NEG_INFINITY)
            {
                return Err(err(QpError::NonFinite {
                    what: "h",
                    index: i,
                }));
            }
        }
        if lb.len() != n || ub.len() != n {
            return Err(HqpError::Bounds(QpError::DimensionMismatch(format!(
                "bounds have {} and {} entries, expected {n}",
                lb.len(),
                ub.len()
            ))));
        }
        for i in 0..n {
            if lb[i].is_nan()
                || ub[i].is_nan()
                || lb[i] == f64::INFINITY
                || ub[i] == f64::NEG_INFINITY
            {
                return Err(HqpError::Bounds(QpError::NonFinite {
                    what: "bounds",
                    index: i,
                }));
            }
            if lb[i] > ub[i] {
                return Err(HqpError::Bounds(QpError::BoundsInverted {
                    index: i,
                    lb: lb[i],
                    ub: ub[i],
                }));
            }
        }
        Ok(Self {
            id: next_id(),
            n,
            levels,
            lb,
            ub,
            hard_g: CscMatrix::zeros(0, n),
            hard_h: Vec::new(),
        })
    }

    /// Adds hard inequalities G x ≤ h, held at every level.
    pub fn with_hard_inequalities(mut self, g: CscMatrix, h: Vec<f64>) -> Result<Self, HqpError> {
        let bad = |e| Err(HqpError::Hard(e));
        if g.ncols() != self.n || g.nrows() != h.len() {
            return bad(QpError::DimensionMismatch(format!(
                "hard inequalities are {} × {} with {} bounds, expected {} columns",
                g.nrows(),
                g.ncols(),
                h.len(),
                self.n
            )));
        }
        if let Some((i, _)) = g.first_non_finite() {
            return bad(QpError::NonFinite {
                what: "G",
                index: i,
            });
        }
        if let Some(i) = h.iter().position(|v| v.is_nan() || *v == f64::NEG_INFINITY) {
            return bad(QpError::NonFinite {
                what: "h",
                index: i,
            });
        }
        self.hard_g = g;
        self.hard_h = h;
        self.id = next_id();
        Ok(self)
    }

    /// The pattern id (see [`Hqp`]).
    pub fn pattern_id(&self) -> u64 {
        self.id
    }

    /// Whether `other` has the same structure: the same number of variables and levels, the
    /// same sparsity patterns of every task matrix and of the hard inequalities, the same rows
    /// of h (of every level and the hard ones) finite, and the same finite and fixed bounds —
    /// everything the cascade's level QPs (4.21) take their structure from.
    pub fn same_structure(&self, other: &Hqp) -> bool {
        fn same_finite(a: &[f64], b: &[f64]) -> bool {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.is_finite() == y.is_finite())
        }
        if self.id == other.id {
            return true;
        }
        self.n == other.n
            && self.levels.len() == other.levels.len()
            && self.levels.iter().zip(&other.levels).all(|(l, m)| {
                l.a.same_pattern(&m.a) && l.g.same_pattern(&m.g) && same_finite(&l.h, &m.h)
            })
            && self.hard_g.same_pattern(&other.hard_g)
            && same_finite(&self.hard_h, &other.hard_h)
            && same_finite(&self.lb, &other.lb)
            && same_finite(&self.ub, &other.ub)
            && self
                .lb
                .iter()
                .zip(&self.ub)
                .zip(other.lb.iter().zip(&other.ub))
                .all(|((l1, u1), (l2, u2))| (l1 == u1) == (l2 == u2))
    }

    fn level_mut(&mut self, k: usize) -> Result<&mut HqpLevel, HqpError> {
        let levels = self.levels.len();
        self.levels
            .get_mut(k)
            .ok_or(HqpError::NoLevel { level: k, levels })
    }

    /// Replaces the stored values of level k's A (its pattern, CSC order), all finite.
    pub fn set_level_a_values(&mut self, k: usize, values: &[f64]) -> Result<(), HqpError> {
        let l = self.level_mut(k)?;
        level_check(k, l, check_vector("A", values, l.a.nnz(), f64::is_finite))?;
        l.a.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Replaces level k's equality targets b (same length, finite).
    pub fn set_level_b(&mut self, k: usize, b: &[f64]) -> Result<(), HqpError> {
        let l = self.level_mut(k)?;
        level_check(k, l, check_vector("b", b, l.b.len(), f64::is_finite))?;
        l.b.copy_from_slice(b);
        Ok(())
    }

    /// Replaces the stored values of level k's G (its pattern, CSC order), all finite.
    pub fn set_level_g_values(&mut self, k: usize, values: &[f64]) -> Result<(), HqpError> {
        let l = self.level_mut(k)?;
        level_check(k, l, check_vector("G", values, l.g.nnz(), f64::is_finite))?;
        l.g.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Replaces level k's inequality bounds h: same length, and finite exactly where they
    /// were (a row that starts or stops binding changes the structure).
    pub fn set_level_h(&mut self, k: usize, h: &[f64]) -> Result<(), HqpError> {
        let l = self.level_mut(k)?;
        let checked = check_vector("h", h, l.h.len(), not_nan_or_minus_inf)
            .and_then(|()| same_finiteness("h", &l.h, h));
        level_check(k, l, checked)?;
        l.h.copy_from_slice(h);
        Ok(())
    }

    /// Replaces the stored values of the hard inequality matrix (its pattern), all finite.
    pub fn set_hard_g_values(&mut self, values: &[f64]) -> Result<(), HqpError> {
        check_vector("G", values, self.hard_g.nnz(), f64::is_finite).map_err(HqpError::Hard)?;
        self.hard_g.values_mut().copy_from_slice(values);
        Ok(())
    }

    /// Replaces the hard inequality bounds: same length, finite exactly where they were.
    pub fn set_hard_h(&mut self, h: &[f64]) -> Result<(), HqpError> {
        check_vector("h", h, self.hard_h.len(), not_nan_or_minus_inf)
            .and_then(|()| same_finiteness("h", &self.hard_h, h))
            .map_err(HqpError::Hard)?;
        self.hard_h.copy_from_slice(h);
        Ok(())
    }

    /// Hard inequality matrix.
    pub fn hard_g(&self) -> &CscMatrix {
        &self.hard_g
    }

    /// Hard inequality bounds.
    pub fn hard_h(&self) -> &[f64] {
        &self.hard_h
    }

    /// Largest violation of the hard constraints (bounds and inequalities) at x.
    pub fn hard_violation(&self, x: &[f64]) -> f64 {
        let mut gx = vec![0.0; self.hard_h.len()];
        self.hard_g.mul_add(1.0, x, &mut gx);
        let ineq = gx
            .iter()
            .zip(&self.hard_h)
            .map(|(g, h)| g - h)
            .fold(0.0, f64::max);
        x.iter()
            .zip(self.lb.iter().zip(&self.ub))
            .map(|(x, (l, u))| (l - x).max(x - u))
            .fold(ineq, f64::max)
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The levels, highest priority first.
    pub fn levels(&self) -> &[HqpLevel] {
        &self.levels
    }

    /// Hard lower bounds.
    pub fn lb(&self) -> &[f64] {
        &self.lb
    }

    /// Hard upper bounds.
    pub fn ub(&self) -> &[f64] {
        &self.ub
    }

    /// The violation of every level at x.
    pub fn violations(&self, x: &[f64]) -> Vec<f64> {
        self.levels.iter().map(|l| l.violation(x)).collect()
    }
}
