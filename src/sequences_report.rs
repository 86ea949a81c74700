//! `REPORT.md` and the SVGs of `hqpbench sequences`, written from the files the run wrote
//! (`replay.csv`, `peers_replay.csv`, `rollout.csv`, `rollout_runs.jsonl`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use solvers::{Qp, SOLVER_NAMES};

use crate::environment::{builtin_version, Environment};
use crate::output::read_csv;
use crate::plots::{panel_plot_scaled, Panel, Scale, Series};
use crate::report::display_path;
use crate::sequences_rows::{ReplayRow, RolloutRow, RolloutRun, RunSpec, MODES};

/// Median, 90th, 99th percentile and maximum (nearest rank) of a series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dist {
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

impl Dist {
    /// Of `values` (NaN everywhere when empty).
    pub fn of(values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
        if v.is_empty() {
            return Self {
                median: f64::NAN,
                p90: f64::NAN,
                p99: f64::NAN,
                max: f64::NAN,
            };
        }
        v.sort_by(|a, b| a.total_cmp(b));
        let rank = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            median: rank(0.5),
            p90: rank(0.9),
            p99: rank(0.99),
            max: v[v.len() - 1],
        }
    }

    fn cells(&self, digits: usize) -> String {
        let f = |x: f64| {
            if x.is_nan() {
                "–".to_string()
            } else {
                format!("{x:.digits$}")
            }
        };
        format!(
            "{} | {} | {} | {}",
            f(self.median),
            f(self.p90),
            f(self.p99),
            f(self.max)
        )
    }
}

/// Solvers in report order: the built-in ones as [`SOLVER_NAMES`] lists them, then the rest.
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

fn replay_table(rows: &[ReplayRow], warm_used: &BTreeMap<String, String>) -> String {
    let mut s = String::new();
    s.push_str(
        "| solver | mode | warm start used | ticks | solved | success | time median | p90 | p99 | max (µs) | iterations median | p90 | p99 | max | max rel. Δx vs cold |\n",
    );
    s.push_str("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    for solver in order(rows.iter().map(|r| r.solver.clone())) {
        for mode in MODES {
            let rs: Vec<&ReplayRow> = rows
                .iter()
                .filter(|r| r.solver == solver && r.mode == mode)
                .collect();
            if rs.is_empty() {
                continue;
            }
            let time = Dist::of(&rs.iter().map(|r| r.total_us).collect::<Vec<_>>());
            let it = Dist::of(
                &rs.iter()
                    .map(|r| f64::from(r.iterations))
                    .collect::<Vec<_>>(),
            );
            let diff = rs
                .iter()
                .filter_map(|r| r.x_rel_diff_cold)
                .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))));
            let used = match mode {
                "warm" => warm_used
                    .get(&solver)
                    .cloned()
                    .unwrap_or_else(|| "?".into()),
                _ => "–".into(),
            };
            let _ = writeln!(
                s,
                "| {solver} | {mode} | {used} | {} | {} | {} | {} | {} | {} |",
                rs.len(),
                rs.iter().filter(|r| r.status == "solved").count(),
                rs.iter().filter(|r| r.success).count(),
                time.cells(1),
                it.cells(0),
                diff.map_or("–".into(), |d| format!("{d:.1e}"))
            );
        }
    }
    s
}

/// Setup + solve time per tick, one panel per start mode (cold, hot, warm) on a log axis, a
/// curve per solver, from rows of (solver, mode, tick, µs); `solvers` gives the curves' order.
fn time_panels(solvers: &[String], rows: &[(&str, &str, usize, f64)]) -> Vec<Panel<'static>> {
    MODES
        .iter()
        .map(|&mode| {
            let series = solvers
                .iter()
                .filter_map(|solver| {
                    let pts: Vec<(f64, f64)> = rows
                        .iter()
                        .filter(|r| r.0 == solver && r.1 == mode && r.3 > 0.0)
                        .map(|r| (r.2 as f64, r.3))
                        .collect();
                    (!pts.is_empty()).then(|| Series::new(solver.clone(), pts))
                })
                .collect();
            let label = match mode {
                "cold" => "cold: µs",
                "hot" => "hot: µs",
                _ => "warm: µs",
            };
            (label, series)
        })
        .filter(|(_, s): &Panel| !s.is_empty())
        .collect()
}

fn replay_panels(rows: &[ReplayRow]) -> Vec<Panel<'static>> {
    let solvers = order(rows.iter().map(|r| r.solver.clone()));
    let points: Vec<_> = rows
        .iter()
        .map(|r| (r.solver.as_str(), r.mode.as_str(), r.tick, r.total_us))
        .collect();
    time_panels(&solvers, &points)
}

/// Writes `out/REPORT.md` and the SVGs.
pub fn write(
    out: &Path,
    spec: &RunSpec,
    seq: &[Qp],
    uses_warm_start: &dyn Fn(&str, &Qp, &RunSpec) -> Result<bool, String>,
) -> Result<(), String> {
    let replay: Vec<ReplayRow> = read_csv(&out.join("replay.csv"))?;
    let peers: Vec<ReplayRow> = read_csv(&out.join("peers_replay.csv"))?;
    let rollout_rows: Vec<RolloutRow> = read_csv(&out.join("rollout.csv"))?;
    let runs: Vec<RolloutRun> = std::fs::read_to_string(out.join("rollout_runs.jsonl"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    let note = std::fs::read_to_string(out.join("sequence_note.txt")).unwrap_or_default();
    let peer_versions: BTreeMap<String, String> =
        std::fs::read_to_string(out.join("peers_versions.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
    let builtin = order(
        replay
            .iter()
            .map(|r| r.solver.clone())
            .chain(runs.iter().map(|r| r.solver.clone())),
    );
    let mut warm_used = BTreeMap::new();
    for s in &builtin {
        let used = match seq.first() {
            Some(qp) => match uses_warm_start(s, qp, spec) {
                Ok(true) => "yes".to_string(),
                Ok(false) => "no (ignored)".to_string(),
                Err(e) => format!("? ({e})"),
            },
            None => "?".into(),
        };
        warm_used.insert(s.clone(), used);
    }
    let mut peer_warm = BTreeMap::new();
    for p in order(peers.iter().map(|r| r.solver.clone())) {
        let has = |m: &str| peers.iter().any(|r| r.solver == p && r.mode == m);
        let v = if has("warm") {
            "own warm-start API"
        } else {
            "–"
        };
        peer_warm.insert(p, v.to_string());
    }

    let env = Environment::current();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Warm-start sequences: {} (wbc-qp controller, {} profile)\n",
        spec.scenario, spec.tol
    );
    let _ = writeln!(s, "Machine: {}.\n", env.describe());
    s.push_str("Solvers:\n\n");
    for b in &builtin {
        let _ = writeln!(s, "- `{b}`: {}", builtin_version(b));
    }
    for (p, v) in &peer_versions {
        let _ = writeln!(
            s,
            "- `{p}`: {v} (the peers harness, `peers/run_sequence.py`)"
        );
    }
    let _ = writeln!(
        s,
        "\nThe sequence: the closed loop of `{}` with the wbc-qp controller (3.31) over `{}`, \
         {} contacts, {} ticks asked for (Δt = 1 ms); {}. Every QP has one sparsity pattern \
         ({} variables, {} equality rows, {} inequality rows). Time limit {} s a solve. Export: \
         `{}`.\n",
        spec.scenario,
        spec.reference,
        spec.contact_model,
        spec.steps,
        note.trim(),
        seq.first().map_or(0, |q| q.n()),
        seq.first().map_or(0, |q| q.n_eq()),
        seq.first().map_or(0, |q| q.n_ineq()),
        spec.time_limit_s,
        display_path(&out.join("sequence"))
    );
    s.push_str(
        "Modes. **cold**: a fresh setup every tick, no starting point (the time is setup + \
         solve). **hot**: one setup, then each tick a numeric update of it (the solver keeps its \
         symbolic analysis and factorisation structure; OSQP and ADMM their factorisation when \
         the matrices did not change), no starting point (time: update + solve). **warm**: as \
         hot, plus a warm start from the previous tick's solution when that tick was solved. \
         Built-in solvers are timed by the suite's clock around their calls; a peer by its own \
         clock (`clock` column of the CSV). Success: status solved and the suite's three metrics \
         within the profile's tolerance. \"max rel. Δx vs cold\": max over ticks of \
         max|x − x_cold| / max(1, ‖x_cold‖∞) against the same solver's cold solve of the tick. \
         Percentiles are nearest-rank, over all ticks (failures included, at the time they \
         took).\n\n",
    );
    if !replay.is_empty() {
        s.push_str("## Replay: built-in solvers\n\n");
        s.push_str(&replay_table(&replay, &warm_used));
        s.push_str("\n![time per tick](replay.svg)\n\n");
        panel_plot_scaled(
            &out.join("replay.svg"),
            &format!("{} replay: setup + solve per tick", spec.scenario),
            "tick",
            &replay_panels(&replay),
            Scale::Log,
        )?;
    }
    if !peers.is_empty() {
        s.push_str("## Replay: peers\n\n");
        s.push_str(
            "The same exported QPs, solved by `peers/run_sequence.py` (cold: the harness's \
             adapter, a fresh solver per tick; hot: the solver's update API keeping its \
             factorisation, started cold; warm: the update API plus the solver's warm start \
             from the previous tick's solution, where the solver has those APIs — see \
             `peers/README.md`), judged with the suite's metrics.\n\n",
        );
        s.push_str(&replay_table(&peers, &peer_warm));
        s.push_str("\n![time per tick](peers_replay.svg)\n\n");
        panel_plot_scaled(
            &out.join("peers_replay.svg"),
            &format!("{} replay, peers: setup + solve per tick", spec.scenario),
            "tick",
            &replay_panels(&peers),
            Scale::Log,
        )?;
    }
    if !runs.is_empty() {
        s.push_str("## Rollout: each solver drives its own closed loop\n\n");
        s.push_str(
            "Each solver controls the robot from the scenario's initial state (the peers cannot: \
             they run outside the loop). A failed solve keeps the last torques. \"first QP = \
             replay's\": the rollout's tick-0 QP is bit for bit the replay's (same initial \
             state).\n\n",
        );
        s.push_str("| solver | mode | steps run | fell | failed solves | longest streak | RMS COM error (m) | time median | p90 | p99 | max (µs) | iterations median | p90 | p99 | max | first QP = replay's |\n");
        s.push_str("| --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
        for solver in order(runs.iter().map(|r| r.solver.clone())) {
            for mode in MODES {
                let Some(run) = runs.iter().find(|r| r.solver == solver && r.mode == mode) else {
                    continue;
                };
                let rs: Vec<&RolloutRow> = rollout_rows
                    .iter()
                    .filter(|r| r.solver == solver && r.mode == mode)
                    .collect();
                let time = Dist::of(&rs.iter().map(|r| r.total_us).collect::<Vec<_>>());
                let it = Dist::of(
                    &rs.iter()
                        .map(|r| f64::from(r.iterations))
                        .collect::<Vec<_>>(),
                );
                let _ = writeln!(
                    s,
                    "| {solver} | {mode} | {} | {} | {} | {} | {:.4} | {} | {} | {} |",
                    run.steps_run,
                    match run.fell_at_s {
                        Some(t) if run.fell => format!("at {t:.3} s"),
                        _ => "no".into(),
                    },
                    run.failed_solves,
                    run.longest_failure_streak,
                    run.rms_com_error,
                    time.cells(1),
                    it.cells(0),
                    if run.first_qp_matches_replay {
                        "yes"
                    } else {
                        "**no**"
                    }
                );
            }
        }
        let points: Vec<_> = rollout_rows
            .iter()
            .map(|r| (r.solver.as_str(), r.mode.as_str(), r.tick, r.total_us))
            .collect();
        let panels = time_panels(&order(runs.iter().map(|r| r.solver.clone())), &points);
        if !panels.is_empty() {
            panel_plot_scaled(
                &out.join("rollout.svg"),
                &format!("{} rollouts: setup + solve per tick", spec.scenario),
                "tick",
                &panels,
                Scale::Log,
            )?;
            s.push_str("\n![time per tick](rollout.svg)\n\n");
        }
    }
    s.push_str("## Reproduce\n\n```sh\n");
    let _ = writeln!(
        s,
        "hqpbench sequences --scenario {} --steps {} --solvers {} --mode both --tol {} \\\n    --reference {} --contact-model {} --time-limit {} --out {}",
        spec.scenario,
        spec.steps,
        builtin.join(","),
        spec.tol,
        spec.reference,
        spec.contact_model,
        spec.time_limit_s,
        display_path(out)
    );
    if !peers.is_empty() {
        let names: Vec<String> = order(peers.iter().map(|r| r.solver.clone()))
            .into_iter()
            .map(|p| p.trim_start_matches("py-").to_string())
            .collect();
        let _ = writeln!(
            s,
            "peers/.venv/bin/python peers/run_sequence.py {seq} --solvers {} --profile {} \\\n    --time-limit {} --out {seq}.jsonl\nhqpbench sequences ... --peers {seq}.jsonl   # the same arguments: judges them into the report",
            names.join(","),
            spec.tol,
            spec.time_limit_s,
            seq = display_path(&out.join("sequence"))
        );
    }
    s.push_str("```\n");
    let path = out.join("REPORT.md");
    crate::output::write_text(&path, &s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let d = Dist::of(&v);
        assert_eq!((d.median, d.p90, d.p99, d.max), (50.0, 90.0, 99.0, 100.0));
        let d = Dist::of(&[5.0]);
        assert_eq!((d.median, d.p99), (5.0, 5.0));
        assert!(Dist::of(&[]).median.is_nan());
    }

    #[test]
    fn built_in_solvers_come_first_in_their_order() {
        let names = ["py-osqp", "osqp", "dr-ipm", "clarabel"].map(String::from);
        assert_eq!(
            order(names.into_iter()),
            vec!["dr-ipm", "clarabel", "osqp", "py-osqp"]
        );
    }
}
