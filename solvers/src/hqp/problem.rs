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
        let mut r = self.b.iter().map(|v| -v).collect::<Vec<_>>();
        self.a.mul_add(1.0, x, &mut r);
        let mut s = self.h.iter().map(|v| -v).collect::<Vec<_>>();
        self.g.mul_add(1.0, x, &mut s);
        s.iter_mut().for_each(|v| *v = v.max(0.0));
        (dot(&r, &r).sqrt(), dot(&s, &s).sqrt())
    }
}

/// A hierarchical QP over `n` variables: levels in priority order (0 first), and hard
/// constraints that hold at every level: bounds lb ≤ x ≤ ub and inequalities G x ≤ h (a
/// friction pyramid, say).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "HqpRaw", into = "HqpRaw")]
pub struct Hqp {
    n: usize,
    levels: Vec<HqpLevel>,
    lb: Vec<f64>,
    ub: Vec<f64>,
    hard_g: CscMatrix,
    hard_h: Vec<f64>,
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
        Ok(self)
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
