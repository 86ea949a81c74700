//! Lexicographic optimality of an HQP result, judged against a reference point (normally the
//! tight Clarabel cascade, [`super::HqpCascade::reference`]).

use serde::{Deserialize, Serialize};

use super::Hqp;

/// The level-by-level comparison of a candidate with a reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LexicographicReport {
    /// Violation ½‖A_k x − b_k‖² + ½‖(G_k x − h_k)⁺‖² of every level at the candidate.
    pub candidate: Vec<f64>,
    /// The same at the reference.
    pub reference: Vec<f64>,
    /// Largest violation of the hard constraints (bounds, inequalities) at the candidate.
    pub bound_violation: f64,
    /// The first level where the candidate is worse than the reference beyond the tolerance
    /// (it is then not lexicographically optimal).
    pub worse_at: Option<usize>,
    /// The first level where the candidate is better beyond the tolerance (the reference is
    /// then not optimal, or the candidate broke a higher level).
    pub better_at: Option<usize>,
}

impl LexicographicReport {
    /// Whether the candidate is lexicographically optimal within the tolerance: no level is
    /// worse before the levels part ways, no level is better, and the bounds hold.
    pub fn is_optimal(&self) -> bool {
        self.worse_at.is_none() && self.better_at.is_none()
    }
}

/// Compares `candidate` with `reference` level by level: level k matches when the violations
/// differ by at most `tol · (1 + reference violation)`; the first level that does not decides
/// the lexicographic order. A hard-constraint violation beyond `tol` counts as worse at level 0.
pub fn check_lexicographic(
    hqp: &Hqp,
    candidate: &[f64],
    reference: &[f64],
    tol: f64,
) -> LexicographicReport {
    let cand = hqp.violations(candidate);
    let refv = hqp.violations(reference);
    let bound_violation = hqp.hard_violation(candidate).max(0.0);
    let mut worse_at = (bound_violation > tol).then_some(0);
    let mut better_at = None;
    if worse_at.is_none() {
        for k in 0..cand.len() {
            let slack = tol * (1.0 + refv[k]);
            if cand[k] > refv[k] + slack {
                worse_at = Some(k);
                break;
            }
            if cand[k] < refv[k] - slack {
                better_at = Some(k);
                break;
            }
        }
    }
    LexicographicReport {
        candidate: cand,
        reference: refv,
        bound_violation,
        worse_at,
        better_at,
    }
}
