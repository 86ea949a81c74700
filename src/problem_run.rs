//! Running one problem — a QP, or an HQP through the cascade — with one solver at one
//! tolerance profile, the same way for `solve` and `bench`.

use std::path::Path;
use std::time::Duration;

use problems::corpus::{Instance, Problem};
use solvers::hqp::{judge_hqp, HqpCascade, HqpLevelResult, HqpSolution, LexicographicReport};
use solvers::{
    maros, solver_by_name, Metrics, Qp, Runner, Settings, Solution, Status, ToleranceProfile,
};

/// A problem to run, with its labels.
pub struct Item {
    /// Name (problem or instance id).
    pub name: String,
    /// Family (`maros-meszaros` for the test set).
    pub family: String,
    /// Class (empty for the test set).
    pub class: String,
    /// The problem.
    pub problem: Problem,
}

/// Loads a problem file: a Maros–Meszaros `.mat` file or a corpus instance `.json`.
pub fn load_item(path: &Path) -> Result<Item, String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("mat") => maros::load(path)
            .map(|p| Item {
                name: p.name,
                family: "maros-meszaros".into(),
                class: String::new(),
                problem: Problem::Qp(p.qp),
            })
            .map_err(|e| e.to_string()),
        Some("json") => Instance::load(path).map(item_of).map_err(|e| e.to_string()),
        _ => Err(format!(
            "{}: unknown problem format (expected a Maros–Meszaros .mat file or a corpus instance .json)",
            path.display()
        )),
    }
}

/// A corpus instance as an item.
pub fn item_of(inst: Instance) -> Item {
    Item {
        name: inst.id,
        family: inst.family.name().into(),
        class: inst.class,
        problem: inst.problem,
    }
}

/// What a run gives.
pub struct Outcome {
    /// Status (for an HQP: `solved` when every level was, else the first failure's).
    pub status: Status,
    /// qpbenchmark success (HQP: every level solved and the result lexicographically optimal
    /// at its own levels within 10× the profile's tolerance, `solvers::hqp::judge_hqp`).
    pub success: bool,
    /// Iterations (summed over levels).
    pub iterations: u32,
    /// Setup time (summed over levels).
    pub setup_time: Duration,
    /// Solve time (summed over levels).
    pub solve_time: Duration,
    /// Metrics (for an HQP: the worst of each over the levels; objective: the last level's
    /// violation).
    pub metrics: Metrics,
    /// Per-level results of an HQP.
    pub levels: Option<Vec<HqpLevelResult>>,
    /// The lexicographic comparison with the reference, for an HQP.
    pub lexicographic: Option<LexicographicReport>,
    /// Solver message.
    pub message: Option<String>,
}

/// The settings of a profile with a time limit.
pub fn settings(profile: ToleranceProfile, time_limit: Option<Duration>) -> Settings {
    let mut s = Settings::for_profile(profile);
    s.time_limit = time_limit;
    s
}

fn qp_outcome(profile: ToleranceProfile, s: Solution) -> Outcome {
    Outcome {
        status: s.status,
        success: profile.success(s.status, &s.metrics),
        iterations: s.iterations,
        setup_time: s.setup_time,
        solve_time: s.solve_time,
        metrics: s.metrics,
        levels: None,
        lexicographic: None,
        message: s.message,
    }
}

/// Runs `item` with `solver` and `settings`, judged at `profile`. For an HQP, `reference` is
/// the reference cascade's solution (computed here when absent).
pub fn run_item(
    item: &Item,
    solver: &str,
    profile: ToleranceProfile,
    settings: Settings,
    reference: Option<&HqpSolution>,
) -> Result<Outcome, String> {
    match &item.problem {
        Problem::Qp(qp) => {
            if solvers::HQP_SOLVER_NAMES.contains(&solver) {
                return Err(format!("{solver} solves HQPs: {} is a QP", item.name));
            }
            let s = Runner::new(solver_by_name(solver).map_err(|e| e.to_string())?, settings)
                .solve(qp, None)
                .unwrap_or_else(|e| Solution::setup_error(&e));
            Ok(qp_outcome(profile, s))
        }
        Problem::Hqp(hqp) => {
            let sol = HqpCascade::new(solver, settings)
                .map_err(|e| e.to_string())?
                .solve(hqp);
            let owned;
            let reference = match reference {
                Some(r) => r,
                None => {
                    owned = HqpCascade::reference().solve(hqp);
                    &owned
                }
            };
            let verdict = judge_hqp(hqp, &sol, reference, profile);
            let worst = |f: &dyn Fn(&Metrics) -> f64| {
                sol.levels.iter().map(|l| f(&l.metrics)).fold(0.0, f64::max)
            };
            let metrics = Metrics {
                primal_residual: worst(&|m| m.primal_residual),
                dual_residual: worst(&|m| m.dual_residual),
                duality_gap: worst(&|m| m.duality_gap),
                objective: sol.levels.last().map_or(f64::NAN, |l| l.violation),
            };
            Ok(Outcome {
                status: sol.status,
                success: verdict.success,
                iterations: sol.iterations(),
                setup_time: sol.levels.iter().map(|l| l.setup_time).sum(),
                // The solver's whole time less the levels' setups: for a cascade the levels' solve
                // times, for hqp-ns also its null-space updates between the levels.
                solve_time: sol
                    .solver_time
                    .saturating_sub(sol.levels.iter().map(|l| l.setup_time).sum()),
                metrics,
                levels: Some(sol.levels.clone()),
                lexicographic: Some(verdict.lexicographic),
                message: verdict.message,
            })
        }
    }
}

/// Whether two QPs are the same, bit for bit (structure and every value).
pub fn same_qp(a: &Qp, b: &Qp) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    let mat = |m: &solvers::CscMatrix, n: &solvers::CscMatrix| {
        m.nrows() == n.nrows()
            && m.ncols() == n.ncols()
            && m.col_ptr() == n.col_ptr()
            && m.row_idx() == n.row_idx()
            && bits(m.values()) == bits(n.values())
    };
    mat(a.p(), b.p())
        && mat(a.g(), b.g())
        && mat(a.a(), b.a())
        && bits(a.q()) == bits(b.q())
        && bits(a.h()) == bits(b.h())
        && bits(a.b()) == bits(b.b())
        && bits(a.lb()) == bits(b.lb())
        && bits(a.ub()) == bits(b.ub())
}
