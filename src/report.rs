//! qpbenchmark-style reports: per profile, success rate and shifted geometric means of runtime
//! and of the three optimality metrics, normalised by the best solver; and a performance
//! profile plot.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;
use solvers::ToleranceProfile;

use crate::results::ResultRow;

/// qpbenchmark's shift.
pub const SHIFT: f64 = 10.0;

/// Shifted geometric mean sh·(exp(mean(ln(1 + v/sh))) − 1), the same value as
/// exp(mean(ln(v + sh))) − sh but exact for values much smaller than the shift.
pub fn shifted_geometric_mean(values: &[f64], shift: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mean = values.iter().map(|v| (v / shift).ln_1p()).sum::<f64>() / values.len() as f64;
    shift * mean.exp_m1()
}

/// How the report was produced, stated in it.
pub struct ReportContext<'a> {
    /// Title (test set name).
    pub title: &'a str,
    /// Time limit per solve (s).
    pub time_limit_s: f64,
    /// Solvers in column order.
    pub solvers: &'a [String],
    /// Profiles reported.
    pub profiles: &'a [ToleranceProfile],
    /// Free text lines added under the title (machine, command…).
    pub notes: &'a [String],
}

struct Summary {
    success: f64,
    runtime: f64,
    primal: f64,
    dual: f64,
    gap: f64,
    median_iterations: Option<f64>,
    solved: usize,
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let k = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[k]
    } else {
        0.5 * (v[k - 1] + v[k])
    })
}

/// Problems that every solver has a row for, at `profile`.
fn common_problems(rows: &[ResultRow], solvers: &[String], profile: &str) -> BTreeSet<String> {
    let mut by_solver: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.profile == profile) {
        by_solver
            .entry(r.solver.as_str())
            .or_default()
            .insert(r.problem.as_str());
    }
    let mut common: Option<BTreeSet<String>> = None;
    for s in solvers {
        let set: BTreeSet<String> = by_solver
            .get(s.as_str())
            .map(|p| p.iter().map(|x| x.to_string()).collect())
            .unwrap_or_default();
        common = Some(match common {
            None => set,
            Some(c) => c.intersection(&set).cloned().collect(),
        });
    }
    common.unwrap_or_default()
}

fn summarise(rows: &[&ResultRow], tol: f64, time_limit: f64) -> Summary {
    let n = rows.len().max(1) as f64;
    let pick = |r: &&ResultRow, v: Option<f64>, fail: f64| {
        if r.success {
            v.unwrap_or(fail)
        } else {
            fail
        }
    };
    let runtime: Vec<f64> = rows
        .iter()
        .map(|r| pick(r, Some(r.runtime_s), time_limit))
        .collect();
    let primal: Vec<f64> = rows
        .iter()
        .map(|r| pick(r, r.primal_residual, tol))
        .collect();
    let dual: Vec<f64> = rows.iter().map(|r| pick(r, r.dual_residual, tol)).collect();
    let gap: Vec<f64> = rows.iter().map(|r| pick(r, r.duality_gap, tol)).collect();
    let mut its: Vec<f64> = rows
        .iter()
        .filter(|r| r.success)
        .map(|r| r.iterations as f64)
        .collect();
    let solved = rows.iter().filter(|r| r.success).count();
    Summary {
        success: 100.0 * solved as f64 / n,
        runtime: shifted_geometric_mean(&runtime, SHIFT),
        primal: shifted_geometric_mean(&primal, SHIFT),
        dual: shifted_geometric_mean(&dual, SHIFT),
        gap: shifted_geometric_mean(&gap, SHIFT),
        median_iterations: median(&mut its),
        solved,
    }
}

/// Writes `REPORT.md` (and `performance_<profile>.svg`) into `dir` from `rows`.
pub fn write_report(dir: &Path, rows: &[ResultRow], ctx: &ReportContext) -> Result<(), String> {
    let mut md = String::new();
    let _ = writeln!(md, "# {}\n", ctx.title);
    for line in ctx.notes {
        let _ = writeln!(md, "{line}  ");
    }
    let _ = writeln!(
        md,
        "\nSolvers are compared by qpbenchmark's rules. *Success*: the solver reports `solved` and the \
         primal residual, dual residual and duality gap (DESIGN.md's definitions, computed by one \
         function for every solver) are all within the profile's tolerance. *Runtime*: setup plus \
         solve time measured by the suite's clock, in **seconds**; a failure counts as the time limit \
         of **{} s**. Every column is a shifted geometric mean (shm) with shift **sh = {}** (in the \
         unit of the column), normalised by the best solver (1.0 is the best); a failure counts as \
         the profile's tolerance in the residual columns. With shift 10 and values far below it, the \
         shm behaves like an arithmetic mean. Only problems that every solver ran at a profile enter \
         that profile's table.\n",
        ctx.time_limit_s, SHIFT
    );
    for &profile in ctx.profiles {
        let pname = profile.name();
        let problems = common_problems(rows, ctx.solvers, pname);
        if problems.is_empty() {
            continue;
        }
        let tol = profile.tolerance();
        let mut sums = Vec::new();
        for s in ctx.solvers {
            let rs: Vec<&ResultRow> = rows
                .iter()
                .filter(|r| r.profile == pname && &r.solver == s && problems.contains(&r.problem))
                .collect();
            sums.push((s, summarise(&rs, tol, ctx.time_limit_s)));
        }
        let best = |f: &dyn Fn(&Summary) -> f64| {
            sums.iter().map(|(_, x)| f(x)).fold(f64::INFINITY, f64::min)
        };
        let (br, bp, bd, bg) = (
            best(&|x| x.runtime),
            best(&|x| x.primal),
            best(&|x| x.dual),
            best(&|x| x.gap),
        );
        let _ = writeln!(
            md,
            "## {} profile (tolerance {:e}, {} problems)\n",
            pname,
            tol,
            problems.len()
        );
        let _ = writeln!(
            md,
            "| solver | success rate (%) | solved | runtime (shm) | primal residual (shm) | dual residual (shm) | duality gap (shm) | median iterations (solved) |"
        );
        let _ = writeln!(md, "|:--|--:|--:|--:|--:|--:|--:|--:|");
        for (s, x) in &sums {
            let ratio = |v: f64, b: f64| if b > 0.0 { v / b } else { f64::NAN };
            let _ = writeln!(
                md,
                "| {} | {:.1} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
                s,
                x.success,
                x.solved,
                ratio(x.runtime, br),
                ratio(x.primal, bp),
                ratio(x.dual, bd),
                ratio(x.gap, bg),
                x.median_iterations
                    .map_or("–".into(), |m| format!("{m:.0}"))
            );
        }
        let _ = writeln!(
            md,
            "\nAbsolute shm runtime (s, shift {SHIFT}): {}\n",
            sums.iter()
                .map(|(s, x)| format!("{s} {:.3e}", x.runtime))
                .collect::<Vec<_>>()
                .join(", ")
        );
        // Per family and class (corpus runs).
        let groups: BTreeSet<(String, String)> = rows
            .iter()
            .filter(|r| r.profile == pname && problems.contains(&r.problem) && !r.class.is_empty())
            .map(|r| (r.family.clone(), r.class.clone()))
            .collect();
        if !groups.is_empty() {
            let _ = writeln!(md, "By family and class ({pname} profile):\n");
            let _ = writeln!(md, "| family | class | solver | instances | success rate (%) | runtime (shm, s) | median iterations (solved) |");
            let _ = writeln!(md, "|:--|:--|:--|--:|--:|--:|--:|");
            for (family, class) in &groups {
                for s in ctx.solvers {
                    let rs: Vec<&ResultRow> = rows
                        .iter()
                        .filter(|r| {
                            r.profile == pname
                                && &r.solver == s
                                && &r.family == family
                                && &r.class == class
                                && problems.contains(&r.problem)
                        })
                        .collect();
                    if rs.is_empty() {
                        continue;
                    }
                    let x = summarise(&rs, tol, ctx.time_limit_s);
                    let _ = writeln!(
                        md,
                        "| {family} | {class} | {s} | {} | {:.1} | {:.3e} | {} |",
                        rs.len(),
                        x.success,
                        x.runtime,
                        x.median_iterations
                            .map_or("–".into(), |m| format!("{m:.0}"))
                    );
                }
            }
            let _ = writeln!(md);
        }
        let svg = format!("performance_{pname}.svg");
        if performance_profile(&dir.join(&svg), rows, ctx.solvers, pname, &problems).is_ok() {
            let _ = writeln!(md, "![performance profile, {pname}]({svg})\n");
            let _ = writeln!(
                md,
                "Performance profile: for each solver, the fraction of problems solved within a factor \
                 τ of the fastest successful solver on that problem.\n"
            );
        }
    }
    // Failures by status.
    let _ = writeln!(md, "## Statuses\n");
    let _ = writeln!(md, "| solver | profile | solved & within tolerance | solved, outside tolerance | other statuses |");
    let _ = writeln!(md, "|:--|:--|--:|--:|:--|");
    for s in ctx.solvers {
        for &profile in ctx.profiles {
            let rs: Vec<&ResultRow> = rows
                .iter()
                .filter(|r| &r.solver == s && r.profile == profile.name())
                .collect();
            if rs.is_empty() {
                continue;
            }
            let ok = rs.iter().filter(|r| r.success).count();
            let loose = rs
                .iter()
                .filter(|r| !r.success && r.status == "solved")
                .count();
            let mut other: BTreeMap<&str, usize> = BTreeMap::new();
            for r in rs.iter().filter(|r| r.status != "solved") {
                *other.entry(r.status.as_str()).or_default() += 1;
            }
            let other = other
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                md,
                "| {s} | {} | {ok} | {loose} | {other} |",
                profile.name()
            );
        }
    }
    std::fs::write(dir.join("REPORT.md"), md).map_err(|e| format!("{}: {e}", dir.display()))
}

/// Dolan–Moré performance profile of successful runtimes, as an SVG.
fn performance_profile(
    path: &Path,
    rows: &[ResultRow],
    solvers: &[String],
    profile: &str,
    problems: &BTreeSet<String>,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut best: BTreeMap<&str, f64> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.profile == profile && r.success && problems.contains(&r.problem))
    {
        let e = best.entry(r.problem.as_str()).or_insert(f64::INFINITY);
        *e = e.min(r.runtime_s.max(1e-9));
    }
    let total = problems.len().max(1) as f64;
    let mut curves = Vec::new();
    let mut max_ratio: f64 = 10.0;
    for s in solvers {
        let mut ratios: Vec<f64> = rows
            .iter()
            .filter(|r| {
                r.profile == profile && &r.solver == s && r.success && problems.contains(&r.problem)
            })
            .filter_map(|r| {
                best.get(r.problem.as_str())
                    .map(|b| r.runtime_s.max(1e-9) / b)
            })
            .collect();
        ratios.sort_by(|a, b| a.total_cmp(b));
        if let Some(&m) = ratios.last() {
            max_ratio = max_ratio.max(m * 1.2);
        }
        curves.push((s.clone(), ratios));
    }
    let root = SVGBackend::new(path, (720, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Performance profile ({profile} profile)"),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d((1.0f64..max_ratio).log_scale(), 0.0f64..1.0)?;
    chart
        .configure_mesh()
        .x_desc("τ (runtime / best runtime)")
        .y_desc("fraction of problems solved")
        .draw()?;
    for (k, (name, ratios)) in curves.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let mut pts = vec![(1.0, 0.0)];
        for (i, &r) in ratios.iter().enumerate() {
            pts.push((r, i as f64 / total));
            pts.push((r, (i + 1) as f64 / total));
        }
        pts.push((max_ratio, ratios.len() as f64 / total));
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
            .label(name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifted_geometric_mean_matches_its_definition() {
        let v = [1.0, 4.0, 16.0];
        let direct = ((1.0f64 + 10.0) * (4.0 + 10.0) * (16.0 + 10.0)).powf(1.0 / 3.0) - 10.0;
        assert!((shifted_geometric_mean(&v, 10.0) - direct).abs() < 1e-12);
        // Tiny values: close to the arithmetic mean, and still accurate.
        let tiny = [1e-12, 3e-12];
        assert!((shifted_geometric_mean(&tiny, 10.0) - 2e-12).abs() < 1e-24);
    }
}
