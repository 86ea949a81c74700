//! Lexicographic optimality of an HQP result, judged by the tight Clarabel cascade
//! ([`super::HqpCascade::reference`]) two ways.
//!
//! - **Against the reference point** ([`check_lexicographic`]): the candidate's level violations
//!   beside the reference cascade's, level by level; the first level where they differ beyond
//!   the tolerance orders them.
//! - **At the candidate's own levels** ([`check_conditional`], the benchmark's verdict): level k's
//!   least violation with every earlier level held at the candidate's point, as the cascade
//!   (4.21) holds them, solved by the reference; the candidate is lexicographically optimal
//!   when no level's violation exceeds that optimum beyond the tolerance. The candidate is then
//!   the exact lexicographic optimum of a hierarchy whose upper levels are met to within the
//!   tolerance — the HQP counterpart of judging a QP by its own KKT residuals.
//!
//! The two agree where the hierarchy is well conditioned. Where an upper level is ill
//! conditioned they need not: a change of its violation far inside the tolerance can move a
//! lower level's optimum by much more than the tolerance, so that two points that both meet
//! every level at their own upper levels differ at a lower level, and the comparison with the
//! reference point orders them by the reference's rounding. On the seeded corpus's
//! wbc-hqp-ill-conditioned-0004 the contact level's violation is about 9.5e-8; the reference,
//! hqp-ns and the cascade over Clarabel at mid differ there by 4e-11 to 9e-9, and the posture
//! level's violation is 216.25 (the reference), 216.35 (hqp-ns) and 195.60 (Clarabel at mid):
//! against the reference point hqp-ns is "worse" and Clarabel "better" at the posture level,
//! by 5e-4 and 1e-1 relative, so the reference point itself is not lexicographically optimal
//! by that comparison.

use serde::{Deserialize, Serialize};

use super::{Hqp, HqpCascade, HqpSolution};
use crate::{Settings, Status, ToleranceProfile};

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
    /// Optimality at the candidate's own levels ([`check_conditional`]; absent from a bare
    /// comparison with the reference point).
    #[serde(default)]
    pub conditional: Option<ConditionalReport>,
}

/// Lexicographic optimality at the candidate's own levels (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionalReport {
    /// Level k's least violation with every earlier level held at the candidate's point, for
    /// the levels up to the first one the reference could not solve.
    pub optimum: Vec<f64>,
    /// The first level whose violation at the candidate exceeds that optimum beyond the
    /// tolerance.
    pub worse_at: Option<usize>,
    /// The first level whose held QP the reference cascade solved in none of its attempts, and
    /// why (the candidate is then not judged from that level on).
    pub unsolved: Option<(usize, String)>,
}

impl ConditionalReport {
    /// Whether every level was judged and none is worse than its optimum at the candidate's
    /// own levels.
    pub fn is_optimal(&self) -> bool {
        self.worse_at.is_none() && self.unsolved.is_none()
    }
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
        conditional: None,
    }
}

/// Judges `candidate` at its own levels: for each level k in order, level k's QP (4.21) with
/// every earlier level held at the candidate's point, solved by `reference` (normally
/// [`HqpCascade::reference`], with its fallbacks); level k is met when the candidate's
/// violation is at most that optimum plus `tol · (1 + optimum)`. The candidate is feasible for
/// each of these QPs (up to its hard-constraint violation), so a smaller violation than the
/// optimum is the reference's rounding, not a failure. Where `reference` solves a level in
/// none of its attempts, the level is solved by every one of `cross_checks` instead, and their
/// least violation is the optimum when they all solve it and agree within the same tolerance
/// (two independent methods, for the held levels that Clarabel stalls on: optima of 1e-11 on
/// the kinematic-singularity class). Stops at the first level that is not met or not solved.
pub fn check_conditional(
    hqp: &Hqp,
    candidate: &[f64],
    reference: &HqpCascade,
    cross_checks: &[HqpCascade],
    tol: f64,
) -> ConditionalReport {
    let n = hqp.n();
    if candidate.len() != n {
        return ConditionalReport {
            optimum: Vec::new(),
            worse_at: None,
            unsolved: Some((
                0,
                format!("a point of {} entries for {n} variables", candidate.len()),
            )),
        };
    }
    let cand = hqp.violations(candidate);
    let mut report = ConditionalReport {
        optimum: Vec::with_capacity(cand.len()),
        worse_at: None,
        unsolved: None,
    };
    let level_violation = |k: usize, c: &HqpCascade| {
        c.solve_level_at(hqp, k, candidate)
            .map(|sol| hqp.levels()[k].violation(&sol.x[..n]))
    };
    for (k, &ck) in cand.iter().enumerate() {
        let best = level_violation(k, reference).or_else(|first| {
            let mut values = Vec::with_capacity(cross_checks.len());
            for c in cross_checks {
                values.push(level_violation(k, c).map_err(|e| {
                    format!(
                        "{}: {first}; {}: {e}",
                        reference.solver_name(),
                        c.solver_name()
                    )
                })?);
            }
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if values.is_empty() || !at_most(hi - lo, tol * (1.0 + lo)) {
                return Err(format!(
                    "{}: {first}; the cross-checks disagree ({lo:e} to {hi:e})",
                    reference.solver_name()
                ));
            }
            Ok(lo)
        });
        match best {
            Ok(best) => {
                report.optimum.push(best);
                if !at_most(ck, best + tol * (1.0 + best)) {
                    report.worse_at = Some(k);
                    break;
                }
            }
            Err(why) => {
                report.unsolved = Some((k, why));
                break;
            }
        }
    }
    report
}

/// a ≤ b, false when either is NaN.
fn at_most(a: f64, b: f64) -> bool {
    a.partial_cmp(&b).is_some_and(|o| o.is_le())
}

/// The cross-checks of [`judge_hqp`]'s conditional optima: the cascades over the dual
/// active-set method and the interior point at the high profile (1e-9).
pub fn conditional_cross_checks() -> Vec<HqpCascade> {
    let settings = Settings::for_profile(ToleranceProfile::High);
    ["active-set-dual", "dr-ipm"]
        .iter()
        .map(|s| HqpCascade::new(s, settings.clone()).expect("registered"))
        .collect()
}

/// The benchmark's verdict on an HQP result (DESIGN.md, README "The corpus"), one rule for the
/// program, the Criterion benches and the exports.
#[derive(Clone, Debug, PartialEq)]
pub struct HqpVerdict {
    /// Every level solved, the hard constraints held within [`lexicographic_tolerance`], and
    /// the result lexicographically optimal at its own levels ([`check_conditional`], by the
    /// reference cascade) within it.
    pub success: bool,
    /// The level-by-level comparison with the reference point, with the conditional
    /// optima in [`LexicographicReport::conditional`].
    pub lexicographic: LexicographicReport,
    /// Why it cannot be judged or is not optimal (at which level), else the first level's
    /// message, else that the reference cascade failed (and at which level).
    pub message: Option<String>,
}

/// Tolerance of the lexicographic comparison at a profile: ten times the profile's.
pub fn lexicographic_tolerance(profile: ToleranceProfile) -> f64 {
    10.0 * profile.tolerance()
}

/// Judges `solution` of `hqp` at `profile`: at its own levels ([`check_conditional`] by
/// [`HqpCascade::reference`]), and beside the reference cascade's point `reference`
/// ([`check_lexicographic`], reported, not deciding). A solution that is not solved is not
/// judged at its own levels. Where the reference cannot solve a level held at the solution's
/// point the solution is not a success, and the message says that optimality cannot be judged.
pub fn judge_hqp(
    hqp: &Hqp,
    solution: &HqpSolution,
    reference: &HqpSolution,
    profile: ToleranceProfile,
) -> HqpVerdict {
    let tol = lexicographic_tolerance(profile);
    let mut lexicographic = check_lexicographic(hqp, &solution.x, &reference.x, tol);
    let solved = solution.status == Status::Solved && lexicographic.bound_violation <= tol;
    if solved {
        lexicographic.conditional = Some(check_conditional(
            hqp,
            &solution.x,
            &HqpCascade::reference(),
            &conditional_cross_checks(),
            tol,
        ));
    }
    let name = |k: usize| hqp.levels()[k].name.as_str();
    let success = solved
        && lexicographic
            .conditional
            .as_ref()
            .is_some_and(|c| c.is_optimal());
    let conditional_message = lexicographic.conditional.as_ref().and_then(|c| {
        if let Some((k, why)) = &c.unsolved {
            Some(format!(
                "optimality cannot be judged: the reference cascade did not solve level {} held \
                 at this point ({why})",
                name(*k)
            ))
        } else {
            c.worse_at.map(|k| {
                format!(
                    "not lexicographically optimal: level {}'s violation {:.6e} exceeds its \
                     optimum {:.6e} with the levels above held at this point",
                    name(k),
                    lexicographic.candidate[k],
                    c.optimum[k]
                )
            })
        }
    });
    let reference_message = (reference.status != Status::Solved).then(|| {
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
        format!(
            "the reference cascade failed ({}){at}: no reference point to compare with",
            reference.status
        )
    });
    let hard_message = (solution.status == Status::Solved && !solved).then(|| {
        format!(
            "the hard constraints are violated by {:.1e}, beyond {tol:.0e}",
            lexicographic.bound_violation
        )
    });
    let message = conditional_message
        .or(hard_message)
        .or_else(|| solution.levels.iter().find_map(|l| l.message.clone()))
        .or(reference_message);
    HqpVerdict {
        success,
        lexicographic,
        message,
    }
}
