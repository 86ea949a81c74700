"""Builds reports/sim/table.csv and reports/sim/REPORT.md from reports/sim/summaries/*.json and
reports/sim/summaries_extra/*.json (the `hqpbench sim --json` summaries written by run.sh).
Python 3 standard library only."""

import csv
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = ["ch3-0", "ch3-1", "ch3-2", "ch3-3", "ch3-4", "ch4-1", "ch4-2", "ch4-3", "ch4-4"]
SOLVERS = ["dr-ipm", "active-set-dual", "clarabel", "hqp-ns", "active-set-primal", "admm", "osqp"]
MODELS = ["unilateral", "bilateral"]


def load(sub="summaries"):
    runs = {}
    d = os.path.join(HERE, sub)
    if not os.path.isdir(d):
        return runs
    for name in sorted(os.listdir(d)):
        if name.endswith(".json"):
            with open(os.path.join(d, name)) as f:
                s = json.load(f)
            runs[(s["scenario"], s["solver"], s["contact_model"])] = s
    return runs


def machine(env):
    cores = "%d logical CPUs" % env.get("logical_cpus", 0)
    if env.get("physical_cores"):
        cores += " (%d physical cores)" % env["physical_cores"]
    return "%s, %s" % (env.get("cpu", "unknown CPU"), cores)


def header(summaries):
    """Machine, commit and solver versions, as `hqpbench sim` records them in each summary."""
    envs, commits, versions, missing = [], [], {}, 0
    for s in summaries:
        env = s.get("environment")
        if env is None:
            missing += 1
            continue
        if machine(env) not in envs:
            envs.append(machine(env))
        commit = env.get("commit", "unknown")
        if commit not in commits:
            commits.append(commit)
        if s.get("solver_version"):
            versions.setdefault(s["solver"], s["solver_version"])
    lines = []
    if envs:
        lines.append("Machine: " + "; and ".join(envs) + "; commit " + ", ".join(commits) + ".  ")
    if versions:
        lines.append("Solver versions: " + "; ".join("%s: %s" % (k, versions[k]) for k in SOLVERS if k in versions) + ".  ")
    if missing:
        lines.append("Machine, commit and solver versions: not recorded in %d of the %d summaries (written before `hqpbench sim` "
                     "recorded them; `sh reports/sim/run.sh` again records them)." % (missing, len(summaries)))
    return lines


def outcome(s):
    if s["fell"]:
        why = s.get("fall_reason") or "?"
        return "fell %.2f s (%s)" % (s["fell_at_s"], why)
    if s["steps_run"] < s["steps_requested"]:
        return "upright"
    if s["steps_requested"] < (8000 if s["scenario"].startswith("ch3") else 16000):
        return "upright at %.0f s (shortened run)" % (s["steps_run"] / 1000.0)
    return "upright"


def failures(s):
    """Failed solves / ticks, with the longest run of consecutive failures (the controller kept
    the last torques through it)."""
    cell = "%d / %d" % (s["failed_solves"], s["steps_run"])
    if s["failed_solves"]:
        cell += " (longest %d)" % s["longest_failure_streak"]
    return cell


def load_extra():
    d = os.path.join(HERE, "summaries_extra")
    if not os.path.isdir(d):
        return []
    out = []
    for name in sorted(os.listdir(d)):
        if name.endswith(".json"):
            with open(os.path.join(d, name)) as f:
                out.append(json.load(f))
    order = {sc: i for i, sc in enumerate(SCENARIOS)}
    out.sort(key=lambda s: (s.get("acceptance", "status") == "status", order.get(s["scenario"], 99), s["contact_model"] != "unilateral"))
    return out


def main():
    runs = load()
    rows = []
    for sc in SCENARIOS:
        for so in SOLVERS:
            for m in MODELS:
                s = runs.get((sc, so, m))
                if s is None:
                    continue
                rows.append(
                    {
                        "scenario": sc,
                        "controller": s["controller"],
                        "solver": so,
                        "contact_model": m,
                        "upright": not s["fell"],
                        "fell_at_s": s["fell_at_s"] if s["fell"] else "",
                        "fall_reason": s.get("fall_reason") or "",
                        "steps_run": s["steps_run"],
                        "steps_requested": s["steps_requested"],
                        "max_com_error_m": "%.4f" % s["max_com_error"],
                        "rms_com_error_m": "%.4f" % s["rms_com_error"],
                        "failed_solves": s["failed_solves"],
                        "longest_failure_streak": s["longest_failure_streak"],
                        "solve_time_mean_us": "%.0f" % s["solve_time_us"]["mean"],
                        "tick_time_p99_us": "%.0f" % s["tick_time_us"]["p99"],
                        "tick_time_max_us": "%.0f" % s["tick_time_us"]["max"],
                        "max_slip_speed_m_s": "%.3f" % s["max_slip_speed"],
                        "error": s.get("error") or "",
                    }
                )
    with open(os.path.join(HERE, "table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    out = []
    out.append("# Closed-loop balance: every scenario × solver × contact model")
    out.append("")
    out.append("Generated by `sh reports/sim/run.sh` (about fifteen minutes on two cores) from the")
    out.append("`hqpbench sim --json` summaries in `summaries/` and `summaries_extra/`; the same numbers as CSV in `table.csv`;")
    out.append("plots of dr-ipm's runs in `plots/`, their time series (every 40th tick) in `series/` (every run's full series: `run.sh` keeps them under `$RUNS`).")
    out.append("")
    out.append("The methods that keep up with a closed loop (dr-ipm, active-set-dual, clarabel, and hqp-ns on the chapter 4")
    out.append("hierarchies) run for the thesis's durations; the others (active-set-primal, admm, osqp: up to tens of milliseconds")
    out.append("per tick) for the first second only, marked \"shortened run\": their rows show failed solves and tick times, not whether")
    out.append("the robot falls later. Runs went two at a time (one per core), so the p99 ticks here were measured beside another")
    out.append("run; `reports/realtime/` measures the tick alone. The controller variants that make ch3-3 and ch4-2/3/4 stand are")
    out.append("in `reports/sim/variants/` (unilateral) and `reports/sim/glued/` (glued feet), the thesis's own reported quantities")
    out.append("in `reports/sim/thesis_reference.md`.")
    out.append("")
    out.extend(header(list(runs.values()) + load_extra()))
    out.append("")
    out.append("Each run: the scenario's controller (chapter 3: wbc-qp, chapter 4: wbc-hqp through the HQP cascade), the solver at its")
    out.append("default tolerance profile, warm-started from the previous tick where the controller allows it, Δt = 1 ms, the")
    out.append("thesis's durations (chapter 3: 8 s, chapter 4: 16 s); a run stops when the robot falls (COM below the threshold or")
    out.append("base tilt above 45°). Unilateral: Coulomb cone contacts by projected Gauss–Seidel; glued: the thesis's bilateral")
    out.append("Baumgarte/CFM model (4.22). A failed solve keeps the last torques (for as many ticks as the longest run of consecutive failures")
    out.append("says). p99 tick = controller build + solve, per tick.")
    out.append("")
    out.append("| scenario | solver | unilateral: outcome | max COM err (m) | failed solves / ticks (longest run) | p99 tick (ms) | glued (bilateral): outcome | max COM err (m) | failed solves / ticks (longest run) | p99 tick (ms) |")
    out.append("|:--|:--|:--|--:|--:|--:|:--|--:|--:|--:|")
    for sc in SCENARIOS:
        for so in SOLVERS:
            if not any((sc, so, m) in runs for m in MODELS):
                continue
            cells = [sc, so]
            for m in MODELS:
                s = runs.get((sc, so, m))
                if s is None:
                    cells += ["–", "–", "–", "–"]
                    continue
                cells += [
                    outcome(s),
                    "%.3f" % s["max_com_error"],
                    failures(s),
                    "%.2f" % (s["tick_time_us"]["p99"] / 1000.0),
                ]
            out.append("| " + " | ".join(cells) + " |")
    out.append("")
    out.append("Disagreements (same scenario and solver, the robot stays up under one contact model and falls under the other):")
    out.append("")
    any_dis = False
    for sc in SCENARIOS:
        glued_only = [so for so in SOLVERS if (sc, so, "unilateral") in runs and (sc, so, "bilateral") in runs and runs[(sc, so, "unilateral")]["fell"] and not runs[(sc, so, "bilateral")]["fell"]]
        unil_only = [so for so in SOLVERS if (sc, so, "unilateral") in runs and (sc, so, "bilateral") in runs and not runs[(sc, so, "unilateral")]["fell"] and runs[(sc, so, "bilateral")]["fell"]]
        if glued_only or unil_only:
            any_dis = True
            parts = []
            if glued_only:
                parts.append("upright only with glued feet: " + ", ".join(glued_only))
            if unil_only:
                parts.append("upright only with unilateral contacts: " + ", ".join(unil_only))
            out.append("- **%s**: %s" % (sc, "; ".join(parts)))
    if not any_dis:
        out.append("- none")
    extra = load_extra()
    if extra:
        out.append("")
        out.append("Supplementary runs:")
        out.append("")
        out.append("| scenario | solver | variant | contact model | outcome | max COM err (m) | failed solves / ticks | unsolved accepted on residuals | p99 tick (ms) |")
        out.append("|:--|:--|:--|:--|:--|--:|--:|--:|--:|")
        for s in extra:
            variant = []
            if (s.get("tolerance") or "default") != "default":
                variant.append("tol " + s["tolerance"])
            if s.get("acceptance", "status") != "status":
                variant.append("accept " + s["acceptance"])
            if s.get("com_reference", "world") != "world":
                variant.append("COM reference " + s["com_reference"])
            default = "wbc-qp" if s["scenario"].startswith("ch3") else "wbc-hqp"
            if s["controller"] != default:
                variant.append("controller " + s["controller"])
            out.append(
                "| %s | %s | %s | %s | %s | %.3f | %d / %d | %d | %.2f |"
                % (s["scenario"], s["solver"], ", ".join(variant) or "–", s["contact_model"], outcome(s), s["max_com_error"], s["failed_solves"], s["steps_run"], s.get("accepted_unsolved", 0), s["tick_time_us"]["p99"] / 1000.0)
            )
    with open(os.path.join(HERE, "REPORT.md"), "w") as f:
        f.write("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
