//! The level QPs of an HQP held at the reference cascade's points: level k's QP (4.21) as the
//! plain cascade poses it (what the benchmark measures solvers on), with the earlier levels
//! held at the point [`HqpCascade::reference`] reaches after level k − 1 — the reference with
//! all its fallbacks, not a re-implementation of it. The program's exports for other tools
//! (`hqpbench corpus export`, `hqpbench peers export`) are made of these.

use super::{level_problem, Hqp, HqpCascade};
use crate::{Qp, Status};

/// The level QPs of one HQP.
pub struct ReferenceLevels {
    /// Level QPs 0, 1, …: all of them, or those up to the first level the reference did not
    /// solve (a later level's holds would need the reference's point after it).
    pub qps: Vec<Qp>,
    /// Why the later levels are missing, when some are.
    pub failure: Option<String>,
}

/// The level QPs of `hqp` at the reference cascade's points.
///
/// The reference cascade keeps only its final point, so the point after level k − 1 is that of
/// the reference solving the HQP truncated to levels 0 … k − 1 (the cascade is the same level by
/// level, so it is the same point); this costs L(L − 1)/2 reference level solves for L levels.
pub fn reference_level_qps(hqp: &Hqp) -> Result<ReferenceLevels, String> {
    let eps = HqpCascade::reference().regularization();
    let mut previous = vec![0.0; hqp.n()];
    let mut qps = Vec::with_capacity(hqp.levels().len());
    for (k, level) in hqp.levels().iter().enumerate() {
        if k > 0 {
            let head = truncated(hqp, k)?;
            let sol = HqpCascade::reference().solve(&head);
            if sol.status != Status::Solved {
                let at = sol
                    .levels
                    .iter()
                    .find(|l| l.status != Status::Solved)
                    .map(|l| format!("level {} ({})", l.name, l.status))
                    .unwrap_or_else(|| format!("a level before {}", level.name));
                return Ok(ReferenceLevels {
                    qps,
                    failure: Some(format!(
                        "the reference cascade failed at {at}: levels {k}.. not exported"
                    )),
                });
            }
            previous = sol.x;
        }
        qps.push(level_problem(hqp, k, &previous, eps).map_err(|e| e.to_string())?);
    }
    Ok(ReferenceLevels { qps, failure: None })
}

/// The HQP of the first `k` levels of `hqp`, with its hard constraints.
fn truncated(hqp: &Hqp, k: usize) -> Result<Hqp, String> {
    Hqp::with_bounds(
        hqp.n(),
        hqp.levels()[..k].to_vec(),
        hqp.lb().to_vec(),
        hqp.ub().to_vec(),
    )
    .and_then(|h| h.with_hard_inequalities(hqp.hard_g().clone(), hqp.hard_h().to_vec()))
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hqp::HqpLevel;
    use crate::CscMatrix;

    #[test]
    fn the_last_level_is_held_at_the_reference_point() {
        // Level 0: x0 + x1 = 2 (one of many); level 1: x0 = 0.5 (reachable within it).
        let l0 = HqpLevel::equalities(
            "sum",
            CscMatrix::from_dense(1, 2, &[1.0, 1.0]).unwrap(),
            vec![2.0],
        );
        let l1 = HqpLevel::equalities(
            "x0",
            CscMatrix::from_dense(1, 2, &[1.0, 0.0]).unwrap(),
            vec![0.5],
        );
        let hqp = Hqp::new(2, vec![l0, l1]).unwrap();
        let levels = reference_level_qps(&hqp).unwrap();
        assert!(levels.failure.is_none());
        assert_eq!(levels.qps.len(), 2);
        // Level 1 holds level 0's row at A x̄ = 2: its b has the level's target, then the hold.
        let b = levels.qps[1].b();
        assert_eq!(b.len(), 2);
        assert_eq!(b[0], 0.5);
        assert!((b[1] - 2.0).abs() < 1e-8, "{b:?}");
        // Level 0 is held at nothing before it.
        assert_eq!(levels.qps[0].b(), &[2.0]);
    }
}
