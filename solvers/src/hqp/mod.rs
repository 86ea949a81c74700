//! Hierarchical QPs: an ordered list of levels of soft tasks, solved lexicographically by a
//! cascade of QPs over any [`crate::Solver`] ((4.21); DESIGN.md "Solver interface"), by the
//! nested null-space method `hqp-ns` ([`NullspaceHqp`], also reachable through
//! [`HqpCascade::new`]), or as one weighted QP (the chapter 3 alternative), and checked against
//! a tight reference cascade ([`judge_hqp`]; [`reference_level_qps`]: the level QPs at the
//! reference's points, what exports of an HQP's levels are made of).

mod cascade;
mod lexicographic;
mod nullspace;
mod problem;
mod reference_levels;
mod weighted;

pub use cascade::{
    level_problem, level_problem_with, Fallback, HqpCascade, HqpLevelResult, HqpSolution,
    DEFAULT_REGULARIZATION,
};
pub use lexicographic::{
    check_conditional, check_lexicographic, conditional_cross_checks, judge_hqp,
    lexicographic_tolerance, ConditionalReport, HqpVerdict, LexicographicReport,
};
pub use nullspace::{NullspaceHqp, NULLSPACE_HQP};
pub use problem::{Hqp, HqpError, HqpLevel};
pub use reference_levels::{reference_level_qps, ReferenceLevels};
pub use weighted::weighted_qp;
