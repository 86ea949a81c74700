//! The plots of `hqpbench sim` (the thesis's figures, contact forces, solver timing) and
//! `--replot`, which draws them again from a run's files.

use std::path::Path;

use problems::control::{scenario_for_robot, Scenario, Summary, TickRecord};

use crate::models::robot_of;
use crate::plots::{panel_plot, Panel, Series};

/// Reads a run's timeseries.csv back into records (the columns the plots use).
pub(crate) fn read_series(path: &Path) -> Result<(Vec<TickRecord>, Vec<String>), String> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(str::to_string)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{}: no column {name}", path.display()))
    };
    let points: Vec<(usize, String)> = header
        .iter()
        .enumerate()
        .filter_map(|(i, h)| h.strip_prefix("fn_").map(|n| (i, n.to_string())))
        .collect();
    let names: Vec<String> = points.iter().map(|(_, n)| n.clone()).collect();
    let idx = |n: &str| col(n);
    let (step, time) = (idx("step")?, idx("time")?);
    let com: Vec<usize> = ["com_x", "com_y", "com_z"]
        .iter()
        .map(|c| idx(c))
        .collect::<Result<_, _>>()?;
    let com_ref: Vec<usize> = ["com_ref_x", "com_ref_y", "com_ref_z"]
        .iter()
        .map(|c| idx(c))
        .collect::<Result<_, _>>()?;
    let herr: Vec<usize> = ["ang_x", "ang_y", "ang_z", "lin_x", "lin_y", "lin_z"]
        .iter()
        .map(|c| idx(&format!("hg_err_{c}")))
        .collect::<Result<_, _>>()?;
    let (solve, tick) = (idx("solve_time_us")?, idx("tick_time_us")?);
    let mut out = Vec::new();
    for (line, row) in rd.records().enumerate() {
        let row = row.map_err(|e| format!("{}: {e}", path.display()))?;
        let num = |i: usize| -> Result<f64, String> {
            row.get(i)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or_else(|| {
                    format!(
                        "{}: row {}: column {i} is not a number",
                        path.display(),
                        line + 2
                    )
                })
        };
        let mut r = TickRecord {
            step: num(step)? as usize,
            time: num(time)?,
            com: [num(com[0])?, num(com[1])?, num(com[2])?],
            com_ref: [num(com_ref[0])?, num(com_ref[1])?, num(com_ref[2])?],
            com_error: 0.0,
            momentum: [0.0; 6],
            momentum_error: [0.0; 6],
            normal_forces: points
                .iter()
                .map(|(i, _)| num(*i))
                .collect::<Result<_, _>>()?,
            push: [0.0; 3],
            status: solvers::Status::Solved,
            failed: false,
            accepted_unsolved: false,
            iterations: 0,
            solve_time_us: num(solve)?,
            tick_time_us: num(tick)?,
            sim_time_us: 0.0,
            contacts: 0,
            loaded_contacts: 0,
            pgs_iterations: 0,
            max_slip_speed: 0.0,
            max_penetration: 0.0,
            base_tilt_deg: 0.0,
        };
        for (k, &c) in herr.iter().enumerate() {
            r.momentum_error[k] = num(c)?;
        }
        out.push(r);
    }
    Ok((out, names))
}

/// `--replot DIR`: the plots of a run from its files.
pub(crate) fn replot(dir: &Path, robot: Option<&Path>) -> Result<(), String> {
    let (records, names) = read_series(&dir.join("timeseries.csv"))?;
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let summary: Summary = serde_json::from_str(&text)
        .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let robot = robot_of(robot)?;
    if robot.model.name() != summary.robot {
        return Err(format!(
            "{} is a run of the robot {}: give its description with --robot",
            dir.display(),
            summary.robot
        ));
    }
    let sc = scenario_for_robot(&summary.scenario, &robot).map_err(|e| e.to_string())?;
    plots(dir, &sc, &summary, &records, &names).map_err(|e| format!("plots: {e}"))?;
    eprintln!(
        "drew the plots of {} ticks in {}",
        records.len(),
        dir.display()
    );
    Ok(())
}

/// Every k-th record (the first of each bucket) and, for the timing series, the bucket maxima,
/// so that plots stay small without hiding spikes.
pub(crate) fn buckets(n: usize) -> usize {
    n.div_ceil(1000).max(1)
}

/// The plots of the thesis's figures 3.3–3.12 and 4.5–4.8 (COM and its reference; COM and
/// momentum errors), and the contact normal forces and solver timing per tick.
pub(crate) fn plots(
    dir: &Path,
    sc: &Scenario,
    s: &Summary,
    recs: &[TickRecord],
    names: &[String],
) -> Result<(), Box<dyn std::error::Error>> {
    if recs.is_empty() {
        return Ok(());
    }
    let k = buckets(recs.len());
    let sampled: Vec<&TickRecord> = recs.iter().step_by(k).collect();
    let series = |f: &dyn Fn(&TickRecord) -> f64| -> Vec<(f64, f64)> {
        sampled.iter().map(|r| (r.time, f(r))).collect()
    };
    let tag = format!(
        "{} ({}), {} / {}, {} contacts",
        sc.name, sc.description, s.controller, s.solver, s.contact_model
    );
    let axes = ["x", "y", "z"];
    let com_panels: Vec<Panel> = (0..3)
        .map(|a| {
            (
                ["COM x (m)", "COM y (m)", "COM z (m)"][a],
                vec![
                    Series::new(format!("COM {}", axes[a]), series(&|r| r.com[a])),
                    Series::new(format!("reference {}", axes[a]), series(&|r| r.com_ref[a])),
                ],
            )
        })
        .collect();
    panel_plot(
        &dir.join("com.svg"),
        &format!("COM and its reference — {tag}"),
        "t (s)",
        &com_panels,
    )?;
    let norm3 = |v: &[f64]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let err_panels: Vec<Panel> = vec![
        (
            "COM error (m)",
            (0..3)
                .map(|a| {
                    Series::new(
                        format!("e_{}", axes[a]),
                        series(&|r| r.com[a] - r.com_ref[a]),
                    )
                })
                .collect(),
        ),
        (
            "linear momentum error (kg m/s)",
            vec![Series::new(
                "‖l − m ṙ_ref‖",
                series(&|r| norm3(&r.momentum_error[3..])),
            )],
        ),
        (
            "angular momentum (kg m²/s)",
            vec![Series::new(
                "‖k‖",
                series(&|r| norm3(&r.momentum_error[..3])),
            )],
        ),
    ];
    panel_plot(
        &dir.join("errors.svg"),
        &format!("COM, linear and angular momentum errors — {tag}"),
        "t (s)",
        &err_panels,
    )?;
    let feet: Vec<(String, Vec<usize>)> = ["foot1", "foot2"]
        .iter()
        .map(|f| {
            (
                format!("{f} normal force"),
                names
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| n.starts_with(f))
                    .map(|(i, _)| i)
                    .collect(),
            )
        })
        .collect();
    let force_panels: Vec<Panel> = vec![(
        "normal force (N)",
        feet.iter()
            .map(|(label, idx)| {
                Series::new(
                    label.clone(),
                    series(&|r| idx.iter().map(|&i| r.normal_forces[i]).sum()),
                )
            })
            .collect(),
    )];
    panel_plot(
        &dir.join("forces.svg"),
        &format!("Contact normal forces — {tag}"),
        "t (s)",
        &force_panels,
    )?;
    let maxima = |f: &dyn Fn(&TickRecord) -> f64| -> Vec<(f64, f64)> {
        recs.chunks(k)
            .map(|c| (c[0].time, c.iter().map(f).fold(0.0, f64::max)))
            .collect()
    };
    let timing_panels: Vec<Panel> = vec![(
        "time per tick (µs)",
        vec![
            Series::new("solve (setup + solve)", maxima(&|r| r.solve_time_us)),
            Series::new("controller tick", maxima(&|r| r.tick_time_us)),
        ],
    )];
    let note = if k > 1 {
        format!(" (maximum over each {k} ticks)")
    } else {
        String::new()
    };
    panel_plot(
        &dir.join("timing.svg"),
        &format!("Solver and tick time{note} — {tag}"),
        "t (s)",
        &timing_panels,
    )?;
    Ok(())
}
