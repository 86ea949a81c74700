//! `REPORT.md` of `hqpbench battery`, written from `battery.csv` and `peers.csv`.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::path::Path;

use solvers::SOLVER_NAMES;

use crate::battery_gen::BatteryQp;
use crate::battery_judge::{classes, consensus, verdict, BatteryRow, Consensus, Verdict};
use crate::environment::{builtin_version, Environment};
use crate::output::read_csv;
use crate::sequences_report::Dist;

/// Counts of one solver (over a set of problems).
#[derive(Default)]
struct Tally {
    solves: usize,
    panics: usize,
    solved_but_metrics_disagree: usize,
    decided: usize,
    agrees: usize,
    wrong_infeasible: usize,
    wrong_solved: usize,
    missed: usize,
    construction_agrees: usize,
}

fn expected_agrees(r: &BatteryRow) -> bool {
    if r.expected == "solved" {
        r.success
    } else {
        r.status == r.expected
    }
}

fn tally(rows: &[&BatteryRow], cons: &HashMap<String, Consensus>) -> Tally {
    let mut t = Tally::default();
    for r in rows {
        t.solves += 1;
        t.panics += usize::from(r.panicked);
        t.solved_but_metrics_disagree += usize::from(r.status == "solved" && !r.success);
        t.construction_agrees += usize::from(expected_agrees(r));
        if let Some(v) = cons.get(&r.problem).and_then(|c| verdict(r, c)) {
            t.decided += 1;
            match v {
                Verdict::Agrees => t.agrees += 1,
                Verdict::WrongInfeasible => t.wrong_infeasible += 1,
                Verdict::WrongSolved => t.wrong_solved += 1,
                Verdict::Missed => t.missed += 1,
            }
        }
    }
    t
}

fn pct(a: usize, b: usize) -> String {
    if b == 0 {
        "–".into()
    } else {
        format!("{:.2} %", 100.0 * a as f64 / b as f64)
    }
}

fn order(names: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = names.collect();
    v.sort();
    v.dedup();
    v.sort_by_key(|n| {
        SOLVER_NAMES
            .iter()
            .position(|s| s == n)
            .unwrap_or(usize::MAX)
    });
    v
}

/// Writes `out/REPORT.md`.
pub fn write(
    out: &Path,
    problems: &[BatteryQp],
    tol: &str,
    seed: u64,
    time_limit: f64,
) -> Result<(), String> {
    let names: std::collections::HashSet<&str> = problems.iter().map(|b| b.name.as_str()).collect();
    let builtin: Vec<BatteryRow> = read_csv::<BatteryRow>(&out.join("battery.csv"))?
        .into_iter()
        .filter(|r| names.contains(r.problem.as_str()))
        .collect();
    let peers: Vec<BatteryRow> = read_csv::<BatteryRow>(&out.join("peers.csv"))?
        .into_iter()
        .filter(|r| names.contains(r.problem.as_str()))
        .collect();
    let peer_versions: BTreeMap<String, String> =
        std::fs::read_to_string(out.join("peers_versions.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
    let mut by_problem: HashMap<&str, Vec<&BatteryRow>> = HashMap::new();
    for r in &peers {
        by_problem.entry(r.problem.as_str()).or_default().push(r);
    }
    let cons: HashMap<String, Consensus> = problems
        .iter()
        .map(|b| {
            let rows = by_problem.get(b.name.as_str()).cloned().unwrap_or_default();
            (b.name.clone(), consensus(&rows))
        })
        .collect();
    let class_of: HashMap<&str, &str> = problems
        .iter()
        .map(|b| (b.name.as_str(), b.class))
        .collect();

    let env = Environment::current();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Robustness battery: {} random QPs, seed {seed}, {tol} profile\n",
        problems.len()
    );
    let _ = writeln!(s, "Machine: {}.\n", env.describe());
    s.push_str("Solvers:\n\n");
    let solvers = order(builtin.iter().map(|r| r.solver.clone()));
    for b in &solvers {
        let _ = writeln!(s, "- `{b}`: {}", builtin_version(b));
    }
    for (p, v) in &peer_versions {
        let _ = writeln!(s, "- `{p}`: {v} (peers harness)");
    }
    let _ = writeln!(
        s,
        "\nProblems (`src/battery_gen.rs`): at most 30 variables, the classes cycling with the \
         index (feasible, primal infeasible, dual infeasible, degenerate, rank-deficient A, \
         semidefinite P, huge scale ×10⁶/×10³, tiny scale ×10⁻⁶/×10⁻³), each seeded on its own. \
         Every solve at the {tol} profile (eps_abs = tolerance, eps_rel = 0), time limit {time_limit} s. \
         `active-set` is an alias of `active-set-dual`; `active-set-primal` is the other \
         active-set method.\n"
    );
    s.push_str(
        "Consensus (`src/battery_cmd.rs`): **solved** when ≥ 2 peers succeed (status solved and \
         the suite's metrics within the tolerance) and all succeeding peers' objectives agree \
         (|f_i − f_j| ≤ 1e-5·max(1, |f_i|, |f_j|)), f* their median; **primal (dual) infeasible** \
         when no peer succeeds, ≥ 2 peers report it and more than report the other \
         infeasibility; otherwise **undecided** (left out). A built-in solver agrees with a solved \
         consensus when it succeeds with its objective within the same tolerance of f*, with an \
         infeasible one when it reports that status. Wrong infeasibility claim: an infeasible \
         status where the consensus is solved or the other infeasibility. Wrong \"solved\" claim: \
         status solved where the suite's metrics are outside the tolerance (any problem; first \
         column) or the consensus is infeasible (second). Missed: any other disagreement \
         (iteration or time limit, numerical error, another objective). \"By construction\": \
         the status the generator implies (success for the solvable classes).\n\n",
    );

    if !peers.is_empty() {
        s.push_str("## The peers' consensus\n\n| class | problems | solved | primal infeasible | dual infeasible | undecided | consensus = construction |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n");
        for &c in classes() {
            let ps: Vec<&BatteryQp> = problems.iter().filter(|b| b.class == c).collect();
            let count =
                |f: &dyn Fn(&Consensus) -> bool| ps.iter().filter(|b| f(&cons[&b.name])).count();
            let same = ps
                .iter()
                .filter(|b| match &cons[&b.name] {
                    Consensus::Solved(_) => b.expected == solvers::Status::Solved,
                    Consensus::PrimalInfeasible => b.expected == solvers::Status::PrimalInfeasible,
                    Consensus::DualInfeasible => b.expected == solvers::Status::DualInfeasible,
                    Consensus::Undecided => false,
                })
                .count();
            let decided = ps.len() - count(&|c| *c == Consensus::Undecided);
            let _ = writeln!(
                s,
                "| {c} | {} | {} | {} | {} | {} | {} of {decided} |",
                ps.len(),
                count(&|c| matches!(c, Consensus::Solved(_))),
                count(&|c| *c == Consensus::PrimalInfeasible),
                count(&|c| *c == Consensus::DualInfeasible),
                count(&|c| *c == Consensus::Undecided),
                same
            );
        }
        s.push('\n');
    } else {
        s.push_str("No peers' solutions were judged into this run: the consensus columns are empty and only the construction's statuses are compared.\n\n");
    }

    let table = |rows: &[BatteryRow], title: &str, s: &mut String| {
        let _ = writeln!(s, "## {title}\n");
        s.push_str("| solver | solves | panics | wrong infeasibility claims | wrong \"solved\" (metrics) | wrong \"solved\" (consensus infeasible) | missed | decided | agreement with consensus | agreement with construction | time median | p99 | max (µs) |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
        for solver in order(rows.iter().map(|r| r.solver.clone())) {
            let rs: Vec<&BatteryRow> = rows.iter().filter(|r| r.solver == solver).collect();
            let t = tally(&rs, &cons);
            let time = Dist::of(&rs.iter().map(|r| r.total_us).collect::<Vec<_>>());
            let _ = writeln!(
                s,
                "| {solver} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} | {:.0} | {:.0} |",
                t.solves,
                t.panics,
                t.wrong_infeasible,
                t.solved_but_metrics_disagree,
                t.wrong_solved,
                t.missed,
                t.decided,
                pct(t.agrees, t.decided),
                pct(t.construction_agrees, t.solves),
                time.median,
                time.p99,
                time.max
            );
        }
        s.push('\n');
    };
    table(&builtin, "Built-in solvers", &mut s);

    s.push_str("## Agreement per class (built-in solvers)\n\nWith the consensus where it is decided (decided problems in brackets), else with the construction.\n\n| solver |");
    for c in classes() {
        let _ = write!(s, " {c} |");
    }
    s.push_str("\n| --- |");
    for _ in classes() {
        s.push_str(" ---: |");
    }
    s.push('\n');
    for solver in &solvers {
        let _ = write!(s, "| {solver} |");
        for &c in classes() {
            let rs: Vec<&BatteryRow> = builtin
                .iter()
                .filter(|r| &r.solver == solver && class_of[r.problem.as_str()] == c)
                .collect();
            let t = tally(&rs, &cons);
            if t.decided > 0 {
                let _ = write!(s, " {} ({}) |", pct(t.agrees, t.decided), t.decided);
            } else {
                let _ = write!(s, " {} c. |", pct(t.construction_agrees, t.solves));
            }
        }
        s.push('\n');
    }
    s.push('\n');
    if !peers.is_empty() {
        table(
            &peers,
            "Peers (each is one of the voters of the consensus it is compared with)",
            &mut s,
        );
    }
    // Where the built-in solvers failed, a few examples per solver.
    s.push_str("## Examples of disagreements (first three per solver)\n\n");
    for solver in &solvers {
        let bad: Vec<&BatteryRow> = builtin
            .iter()
            .filter(|r| &r.solver == solver)
            .filter(|r| {
                r.panicked
                    || (r.status == "solved" && !r.success)
                    || cons
                        .get(&r.problem)
                        .and_then(|c| verdict(r, c))
                        .is_some_and(|v| v != Verdict::Agrees)
            })
            .take(3)
            .collect();
        for r in bad {
            let c = match &cons[&r.problem] {
                Consensus::Solved(f) => format!("solved, f* = {f:.6e}"),
                Consensus::PrimalInfeasible => "primal infeasible".into(),
                Consensus::DualInfeasible => "dual infeasible".into(),
                Consensus::Undecided => "undecided".into(),
            };
            let msg: String = r.message.chars().take(120).collect();
            let _ = writeln!(
                s,
                "- `{solver}` on `{}` ({}): {} (success {}), consensus {c}{}",
                r.problem,
                r.class,
                r.status,
                r.success,
                if msg.is_empty() {
                    String::new()
                } else {
                    format!("; \"{msg}\"")
                }
            );
        }
    }
    let path = out.join("REPORT.md");
    crate::output::write_text(&path, &s)
}
