//! The battery's rules: one solve as a row, the peers' consensus on a problem, and the verdict
//! on a solver's row against it (used by `hqpbench battery` and its report).

use serde::{Deserialize, Serialize};

use crate::battery_gen::CLASSES;

/// One solve (`battery.csv`, `peers.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatteryRow {
    /// Problem.
    pub problem: String,
    /// Class.
    pub class: String,
    /// Status its construction implies.
    pub expected: String,
    /// Solver.
    pub solver: String,
    /// Status.
    pub status: String,
    /// Success at the profile.
    pub success: bool,
    /// Objective at the point (empty without one).
    pub objective: Option<f64>,
    /// Iterations.
    pub iterations: u32,
    /// Setup plus solve, µs.
    pub total_us: f64,
    /// Whether the solver panicked (caught).
    pub panicked: bool,
    /// Message.
    pub message: String,
}

/// What the peers agree a problem is.
#[derive(Clone, Debug, PartialEq)]
pub enum Consensus {
    /// Solved, with the reference objective.
    Solved(f64),
    /// Primal infeasible.
    PrimalInfeasible,
    /// Dual infeasible.
    DualInfeasible,
    /// No consensus.
    Undecided,
}

/// Relative agreement of two objectives.
pub fn objectives_agree(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-5 * 1f64.max(a.abs()).max(b.abs())
}

/// The consensus of the peers' rows of one problem (see the module doc).
pub fn consensus(rows: &[&BatteryRow]) -> Consensus {
    let mut objs: Vec<f64> = rows
        .iter()
        .filter(|r| r.success)
        .filter_map(|r| r.objective)
        .collect();
    if objs.len() >= 2 {
        let all = objs
            .iter()
            .all(|a| objs.iter().all(|b| objectives_agree(*a, *b)));
        if !all {
            return Consensus::Undecided;
        }
        objs.sort_by(|a, b| a.total_cmp(b));
        return Consensus::Solved(objs[objs.len() / 2]);
    }
    if !objs.is_empty() {
        return Consensus::Undecided;
    }
    let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
    let (p, d) = (count("primal_infeasible"), count("dual_infeasible"));
    if p >= 2 && p > d {
        Consensus::PrimalInfeasible
    } else if d >= 2 && d > p {
        Consensus::DualInfeasible
    } else {
        Consensus::Undecided
    }
}

/// How a built-in solver's row compares with a consensus.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// It agrees.
    Agrees,
    /// It claims an infeasibility the consensus does not have.
    WrongInfeasible,
    /// It claims solved where the consensus is infeasible.
    WrongSolved,
    /// It failed (limit, numerical error) or found another objective on a solvable problem.
    Missed,
}

/// The verdict of `row` against `c` (`None` when `c` is undecided).
pub fn verdict(row: &BatteryRow, c: &Consensus) -> Option<Verdict> {
    let infeasible = |s: &str| s == "primal_infeasible" || s == "dual_infeasible";
    Some(match c {
        Consensus::Undecided => return None,
        Consensus::Solved(f) => {
            if row.success && row.objective.is_some_and(|o| objectives_agree(o, *f)) {
                Verdict::Agrees
            } else if infeasible(&row.status) {
                Verdict::WrongInfeasible
            } else {
                Verdict::Missed
            }
        }
        Consensus::PrimalInfeasible | Consensus::DualInfeasible => {
            let want = if *c == Consensus::PrimalInfeasible {
                "primal_infeasible"
            } else {
                "dual_infeasible"
            };
            if row.status == want {
                Verdict::Agrees
            } else if infeasible(&row.status) {
                Verdict::WrongInfeasible
            } else if row.status == "solved" {
                Verdict::WrongSolved
            } else {
                Verdict::Missed
            }
        }
    })
}

/// Classes in report order.
pub fn classes() -> &'static [&'static str] {
    &CLASSES
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(status: &str, success: bool, objective: Option<f64>) -> BatteryRow {
        BatteryRow {
            problem: "p".into(),
            class: "feasible".into(),
            expected: "solved".into(),
            solver: "s".into(),
            status: status.into(),
            success,
            objective,
            iterations: 0,
            total_us: 0.0,
            panicked: false,
            message: String::new(),
        }
    }

    #[test]
    fn consensus_needs_two_agreeing_peers() {
        let a = row("solved", true, Some(1.0));
        let b = row("solved", true, Some(1.0 + 1e-7));
        let c = row("solved", true, Some(2.0));
        let inf = row("primal_infeasible", false, None);
        assert_eq!(consensus(&[&a, &b, &inf]), Consensus::Solved(1.0 + 1e-7));
        assert_eq!(consensus(&[&a, &c]), Consensus::Undecided);
        assert_eq!(consensus(&[&a, &inf, &inf]), Consensus::Undecided);
        assert_eq!(consensus(&[&inf, &inf]), Consensus::PrimalInfeasible);
        let dual = row("dual_infeasible", false, None);
        assert_eq!(consensus(&[&inf, &dual]), Consensus::Undecided);
        assert_eq!(consensus(&[&dual, &dual, &inf]), Consensus::DualInfeasible);
        // A "solved" status the metrics reject is no vote for solved.
        let bad = row("solved", false, Some(1.0));
        assert_eq!(consensus(&[&bad, &a]), Consensus::Undecided);
    }

    #[test]
    fn verdicts() {
        let solved = Consensus::Solved(1.0);
        assert_eq!(
            verdict(&row("solved", true, Some(1.0)), &solved),
            Some(Verdict::Agrees)
        );
        assert_eq!(
            verdict(&row("solved", true, Some(1.1)), &solved),
            Some(Verdict::Missed)
        );
        assert_eq!(
            verdict(&row("dual_infeasible", false, None), &solved),
            Some(Verdict::WrongInfeasible)
        );
        assert_eq!(
            verdict(
                &row("solved", true, Some(1.0)),
                &Consensus::PrimalInfeasible
            ),
            Some(Verdict::WrongSolved)
        );
        assert_eq!(
            verdict(
                &row("dual_infeasible", false, None),
                &Consensus::PrimalInfeasible
            ),
            Some(Verdict::WrongInfeasible)
        );
        assert_eq!(
            verdict(
                &row("max_iterations", false, None),
                &Consensus::DualInfeasible
            ),
            Some(Verdict::Missed)
        );
        assert_eq!(
            verdict(&row("solved", true, Some(1.0)), &Consensus::Undecided),
            None
        );
    }
}
