//! Judging the peers' solutions: every line the harness wrote (x, y, z, z_box, status, times)
//! is evaluated on the exported problem it solved, read back from its archive, with the suite's
//! one metrics function and the profile's success rule, and becomes a results row like a
//! built-in solver's. An HQP's levels are put together into one row for the HQP.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use problems::npz::read_peers_qp;
use serde::Deserialize;
use solvers::{Metrics, MetricsWork, Qp, Status, ToleranceProfile, SOLVER_NAMES};

use crate::peers_export::{Entry, HqpEntry, Manifest};
use crate::results::ResultRow;

/// One line of the harness's output (`peers/README.md`, "Output"); other keys are ignored.
#[derive(Clone, Debug, Deserialize)]
pub struct PeerLine {
    /// Exported problem name.
    pub problem: String,
    /// `py-…`.
    pub solver: String,
    /// Profile name.
    pub profile: String,
    /// Status name.
    pub status: String,
    /// Point (null: none).
    pub x: Option<Vec<f64>>,
    /// Equality multipliers.
    pub y: Option<Vec<f64>>,
    /// Inequality multipliers (every G row).
    pub z: Option<Vec<f64>>,
    /// Bound multipliers.
    pub z_box: Option<Vec<f64>>,
    /// Iterations (null: not reported; HiGHS reports −1 after an error, read as none).
    pub iterations: Option<i64>,
    /// Setup time (s).
    pub setup_time_s: Option<f64>,
    /// Solve time (s).
    pub solve_time_s: Option<f64>,
    /// `solver` or `wall`.
    pub clock: String,
    /// Package versions.
    #[serde(default)]
    pub version: String,
    /// The solver's own status and notes.
    #[serde(default)]
    pub message: String,
}

/// A parsed line and where it was.
struct Line {
    number: usize,
    line: PeerLine,
    profile: ToleranceProfile,
    status: Status,
}

/// One judged solve of one exported QP.
struct Judged {
    status: Status,
    success: bool,
    metrics: Metrics,
    iterations: u32,
    setup: f64,
    solve: f64,
    note: Option<String>,
}

/// What judging gives.
pub struct Judgement {
    /// One row per (problem or HQP, solver, profile).
    pub rows: Vec<ResultRow>,
    /// Lines left out, with the reason (HQPs whose levels are not all in the file).
    pub warnings: Vec<String>,
}

/// Reads and checks the solutions file; an error names the line.
fn read_lines(path: &Path, manifest: &Manifest) -> Result<Vec<Line>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let names: HashMap<&str, &Entry> = manifest
        .problems
        .iter()
        .map(|e| (e.name.as_str(), e))
        .collect();
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let number = k + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let at = |why: String| format!("{} line {number}: {why}", path.display());
        let line: PeerLine = serde_json::from_str(raw).map_err(|e| at(e.to_string()))?;
        let profile = ToleranceProfile::from_name(&line.profile)
            .ok_or_else(|| at(format!("unknown profile {:?}", line.profile)))?;
        let status = Status::from_name(&line.status)
            .ok_or_else(|| at(format!("unknown status {:?}", line.status)))?;
        if !matches!(line.clock.as_str(), "solver" | "wall") {
            return Err(at(format!(
                "clock {:?} (expected \"solver\" or \"wall\")",
                line.clock
            )));
        }
        if SOLVER_NAMES.contains(&line.solver.as_str()) || line.solver.is_empty() {
            return Err(at(format!(
                "solver {:?} is not a peer's name (a built-in solver's, or empty)",
                line.solver
            )));
        }
        let entry = names.get(line.problem.as_str()).ok_or_else(|| {
            at(format!(
                "problem {:?} is not in the export's manifest (solutions of another export?)",
                line.problem
            ))
        })?;
        let sizes = [
            ("x", &line.x, entry.n),
            ("y", &line.y, entry.n_eq),
            ("z", &line.z, entry.n_ineq),
            ("z_box", &line.z_box, entry.n),
        ];
        for (what, v, expected) in sizes {
            if let Some(v) = v {
                if v.len() != expected {
                    return Err(at(format!(
                        "{what} has {} entries but {} has {expected} (solutions of another export?)",
                        v.len(),
                        line.problem
                    )));
                }
            }
        }
        for (what, t) in [
            ("setup_time_s", line.setup_time_s),
            ("solve_time_s", line.solve_time_s),
        ] {
            if t.is_some_and(|t| t.is_nan() || t < 0.0) {
                return Err(at(format!("{what} = {t:?} is not a time")));
            }
        }
        out.push(Line {
            number,
            line,
            profile,
            status,
        });
    }
    Ok(out)
}

/// Judges one line on its problem.
fn judge_line(qp: &Qp, l: &Line, work: &mut MetricsWork) -> Judged {
    let p = &l.line;
    let (metrics, note) = match (&p.x, &p.y, &p.z, &p.z_box) {
        (Some(x), Some(y), Some(z), Some(zb)) => (work.evaluate(qp, x, y, z, zb), None),
        (None, ..) => (Metrics::NONE, Some("no point".to_string())),
        _ => (
            Metrics::NONE,
            Some("no multipliers (null or not finite)".to_string()),
        ),
    };
    Judged {
        status: l.status,
        success: note.is_none() && l.profile.success(l.status, &metrics),
        metrics,
        iterations: p.iterations.map_or(0, |i| {
            if i < 0 {
                0
            } else {
                u32::try_from(i).unwrap_or(u32::MAX)
            }
        }),
        setup: p.setup_time_s.unwrap_or(0.0),
        solve: p.solve_time_s.unwrap_or(0.0),
        note,
    }
}

/// Which metrics of a solved level are outside the tolerance.
fn outside(m: &Metrics, tol: f64) -> String {
    let over: Vec<String> = [
        ("primal residual", m.primal_residual),
        ("dual residual", m.dual_residual),
        ("duality gap", m.duality_gap),
    ]
    .iter()
    .filter(|(_, v)| v.is_nan() || *v > tol)
    .map(|(what, v)| format!("{what} {v:.1e}"))
    .collect();
    format!("; outside {tol:e}: {}", over.join(", "))
}

fn message(line: &PeerLine, note: &Option<String>) -> String {
    match note {
        Some(n) if line.message.is_empty() => n.clone(),
        Some(n) => format!("{}; {n}", line.message),
        None => line.message.clone(),
    }
}

#[allow(clippy::too_many_arguments)]
fn row(
    problem: &str,
    family: &str,
    class: &str,
    line: &PeerLine,
    profile: ToleranceProfile,
    j: &Judged,
    dims: (usize, usize, usize),
    clock: &str,
    message: String,
) -> ResultRow {
    let finite = |v: f64| v.is_finite().then_some(v);
    ResultRow {
        problem: problem.into(),
        family: family.into(),
        class: class.into(),
        solver: line.solver.clone(),
        profile: profile.name().into(),
        status: j.status.name().into(),
        success: j.success,
        iterations: j.iterations,
        setup_time_s: j.setup,
        solve_time_s: j.solve,
        runtime_s: j.setup + j.solve,
        primal_residual: finite(j.metrics.primal_residual),
        dual_residual: finite(j.metrics.dual_residual),
        duality_gap: finite(j.metrics.duality_gap),
        objective: finite(j.metrics.objective),
        n: dims.0,
        n_eq: dims.1,
        n_ineq: dims.2,
        message,
        clock: clock.into(),
        version: line.version.clone(),
    }
}

/// Judges the solutions in `solutions` against the export in `export`.
pub fn judge(solutions: &Path, export: &Path) -> Result<Judgement, String> {
    let manifest = Manifest::load(export)?;
    let lines = read_lines(solutions, &manifest)?;
    let entries: HashMap<&str, &Entry> = manifest
        .problems
        .iter()
        .map(|e| (e.name.as_str(), e))
        .collect();
    let hqps: HashMap<&str, &HqpEntry> = manifest.hqps.iter().map(|h| (h.id.as_str(), h)).collect();
    // The last line of a (problem, solver, profile) counts, in the order of the file.
    let mut latest: BTreeMap<(String, String, &'static str), usize> = BTreeMap::new();
    for (i, l) in lines.iter().enumerate() {
        let key = (
            l.line.problem.clone(),
            l.line.solver.clone(),
            l.profile.name(),
        );
        latest.insert(key, i);
    }
    let mut order: Vec<usize> = latest.values().copied().collect();
    order.sort_unstable();
    // Load each archive once, judge its lines.
    let mut qps: HashMap<&str, Qp> = HashMap::new();
    let mut work = MetricsWork::default();
    let mut judged: Vec<(usize, Judged)> = Vec::with_capacity(order.len());
    for &i in &order {
        let l = &lines[i];
        let entry = entries[l.line.problem.as_str()];
        if !qps.contains_key(entry.name.as_str()) {
            let qp = read_peers_qp(&export.join(&entry.file)).map_err(|e| e.to_string())?;
            if (qp.n(), qp.n_eq(), qp.n_ineq()) != (entry.n, entry.n_eq, entry.n_ineq) {
                return Err(format!(
                    "{}: the archive's dimensions differ from the manifest's",
                    entry.file
                ));
            }
            qps.insert(entry.name.as_str(), qp);
        }
        judged.push((i, judge_line(&qps[entry.name.as_str()], l, &mut work)));
    }
    let mut rows = Vec::new();
    let mut warnings = Vec::new();
    // HQP levels, gathered by (id, solver, profile).
    type Levels<'a> = BTreeMap<usize, (&'a Line, &'a Judged)>;
    let mut groups: BTreeMap<(String, String, &'static str), Levels> = BTreeMap::new();
    let mut group_order = Vec::new();
    for (i, j) in &judged {
        let l = &lines[*i];
        let e = entries[l.line.problem.as_str()];
        match &e.hqp {
            None => rows.push(row(
                &e.name,
                &e.family,
                &e.class,
                &l.line,
                l.profile,
                j,
                (e.n, e.n_eq, e.n_ineq),
                &l.line.clock,
                message(&l.line, &j.note),
            )),
            Some(h) => {
                let key = (h.id.clone(), l.line.solver.clone(), l.profile.name());
                if !groups.contains_key(&key) {
                    group_order.push(key.clone());
                }
                groups.entry(key).or_default().insert(h.level, (l, j));
            }
        }
    }
    for key in group_order {
        let levels = &groups[&key];
        let (id, solver, profile) = &key;
        let Some(h) = hqps.get(id.as_str()) else {
            return Err(format!(
                "{}: levels of HQP {id} but no entry for it in \"hqps\"",
                export.join(crate::peers_export::MANIFEST).display()
            ));
        };
        if levels.len() != h.exported_levels {
            let first = levels.values().next().map_or(0, |(l, _)| l.number);
            warnings.push(format!(
                "{id} {solver} {profile}: {} of its {} exported levels are in the solutions \
                 (from line {first}); not judged (run the harness again to complete it)",
                levels.len(),
                h.exported_levels
            ));
            continue;
        }
        let parts: Vec<(&Line, &Judged)> = levels.values().copied().collect();
        let (first_line, _) = parts[0];
        let complete = h.exported_levels == h.levels;
        let failed = parts.iter().find(|(_, j)| j.status != Status::Solved);
        let status = failed.map_or(Status::Solved, |(_, j)| j.status);
        let worst = |f: &dyn Fn(&Metrics) -> f64| {
            parts.iter().map(|(_, j)| f(&j.metrics)).fold(0.0, f64::max)
        };
        let judged = Judged {
            status,
            success: complete && parts.iter().all(|(_, j)| j.success),
            metrics: Metrics {
                primal_residual: worst(&|m| m.primal_residual),
                dual_residual: worst(&|m| m.dual_residual),
                duality_gap: worst(&|m| m.duality_gap),
                objective: parts.last().map_or(f64::NAN, |(_, j)| j.metrics.objective),
            },
            iterations: parts
                .iter()
                .fold(0u32, |a, (_, j)| a.saturating_add(j.iterations)),
            setup: parts.iter().map(|(_, j)| j.setup).sum(),
            solve: parts.iter().map(|(_, j)| j.solve).sum(),
            note: None,
        };
        let clock = if parts.iter().all(|(l, _)| l.line.clock == "solver") {
            "solver"
        } else {
            "wall"
        };
        let msg = if !complete {
            format!(
                "{}: optimality cannot be judged",
                h.note
                    .as_deref()
                    .unwrap_or("levels missing from the export")
            )
        } else if let Some((l, j)) = parts
            .iter()
            .find(|(_, j)| j.status != Status::Solved)
            .or_else(|| parts.iter().find(|(_, j)| !j.success))
        {
            let level = entries[l.line.problem.as_str()]
                .hqp
                .as_ref()
                .map_or(0, |r| r.level);
            let mut m = format!("level {level}: {}", message(&l.line, &j.note));
            if j.status == Status::Solved && j.note.is_none() {
                m.push_str(&outside(&j.metrics, l.profile.tolerance()));
            }
            m
        } else {
            first_line.line.message.clone()
        };
        rows.push(row(
            id,
            &h.family,
            &h.class,
            &first_line.line,
            first_line.profile,
            &judged,
            (h.n, h.n_eq, h.n_ineq),
            clock,
            msg,
        ));
    }
    Ok(Judgement { rows, warnings })
}
