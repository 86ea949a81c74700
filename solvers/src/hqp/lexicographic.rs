//! Lexicographic optimality of an HQP result, judged against a reference point (normally the
//! tight Clarabel cascade, [`super::HqpCascade::reference`]).

use serde::{Deserialize, Serialize};

use super::{Hqp, HqpSolution};
use crate::{Status, ToleranceProfile};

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

/// The benchmark's verdict on an HQP result (DESIGN.md, README "The corpus"), one rule for the
/// program, the Criterion benches and the exports.
#[derive(Clone, Debug, PartialEq)]
pub struct HqpVerdict {
    /// Every level solved, the reference solved, and the result lexicographically optimal
    /// against it within [`lexicographic_tolerance`].
    pub success: bool,
    /// The level-by-level comparison.
    pub lexicographic: LexicographicReport,
    /// Why it cannot be judged (the reference failed, and at which level), or the first
    /// level's message.
    pub message: Option<String>,
}

/// Tolerance of the lexicographic comparison at a profile: ten times the profile's.
pub fn lexicographic_tolerance(profile: ToleranceProfile) -> f64 {
    10.0 * profile.tolerance()
}

/// Judges `solution` of `hqp` against the reference cascade's `reference` at `profile`.
pub fn judge_hqp(
    hqp: &Hqp,
    solution: &HqpSolution,
    reference: &HqpSolution,
    profile: ToleranceProfile,
) -> HqpVerdict {
    let lexicographic = check_lexicographic(
        hqp,
        &solution.x,
        &reference.x,
        lexicographic_tolerance(profile),
    );
    let success = solution.status == Status::Solved
        && reference.status == Status::Solved
        && lexicographic.is_optimal();
    let message = if reference.status != Status::Solved {
        let at = reference
            .levels
            .iter()
            .find(|l| l.status != Status::Solved)
            .map(|l| {
                format!(
                    " at level {} ({}{})",
                    l.name,
                    l.status,
                    l.message
                        .as_deref()
                        .map(|m| format!(": {m}"))
                        .unwrap_or_default()
                )
            })
            .unwrap_or_default();
        Some(format!(
            "the reference cascade failed ({}){at}: optimality cannot be judged",
            reference.status
        ))
    } else {
        solution.levels.iter().find_map(|l| l.message.clone())
    };
    HqpVerdict {
        success,
        lexicographic,
        message,
    }
}
