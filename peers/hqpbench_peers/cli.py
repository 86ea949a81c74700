"""Command line: solve every exported problem with every chosen solver/profile.

    python run_peers.py EXPORT_DIR --solvers piqp,daqp,... --profiles high,mid,low,default \
        --out SOLUTIONS.jsonl [--time-limit SECONDS] [--repeat K] [--fresh]

One JSON line per (problem, solver, profile) is appended to --out as soon as
it is computed; a rerun skips the triples already in the file (unless
--fresh).  Progress goes to stderr.  The solutions are not judged here.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import time
import traceback
import warnings
from contextlib import contextmanager
from importlib import metadata
from typing import Any, Dict, Iterable, List, Optional, Set, Tuple

import numpy as np

from . import FORMAT
from .allocator import hold_freed_memory
from .export_format import load_entry, read_manifest
from .problem import Prepared
from .settings import PROFILES, QPBENCHMARK_VERSION, solver_settings
from .solvers import ADAPTERS, STATUSES, Adapter, Outcome, ViaQpsolvers

# Solvers with a time limit of their own (the limit is passed to them);
# for the others a solve that ran past the limit is reported as time_limit.
OWN_TIME_LIMIT = {"py-highs", "py-osqp", "py-qpalm", "py-scs", "py-clarabel", "py-sip"}

Key = Tuple[str, str, str]


def resolve_solvers(spec: str) -> List[str]:
    """Names from a comma list; 'all' = every adapter; 'piqp' means 'py-piqp'."""
    names: List[str] = []
    for raw in spec.split(","):
        raw = raw.strip()
        if not raw:
            continue
        if raw == "all":
            names.extend(ADAPTERS)
            continue
        name = raw if raw.startswith("py-") else f"py-{raw}"
        if name not in ADAPTERS:
            raise SystemExit(
                f"run_peers: unknown solver '{raw}'; known: {', '.join(ADAPTERS)}"
            )
        names.append(name)
    seen: Set[str] = set()
    return [n for n in names if not (n in seen or seen.add(n))]


def resolve_profiles(spec: str) -> List[str]:
    out = [p.strip() for p in spec.split(",") if p.strip()]
    for p in out:
        if p not in PROFILES:
            raise SystemExit(f"run_peers: unknown profile '{p}'; known: {', '.join(PROFILES)}")
    return out


def version_string(adapter: Adapter) -> str:
    v = adapter.version()
    if isinstance(adapter, ViaQpsolvers):
        try:
            v += f" (via qpsolvers {metadata.version('qpsolvers')})"
        except metadata.PackageNotFoundError:
            pass
    return v


# --- JSON output -----------------------------------------------------------
def _num(v) -> Optional[float]:
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def _arr(v) -> Optional[List[float]]:
    """A finite vector as a list; a missing one, or one with any NaN/inf, as null."""
    if v is None:
        return None
    a = np.asarray(v, dtype=np.float64).ravel()
    if not np.all(np.isfinite(a)):
        return None
    return [float(t) for t in a]


def record(prob_name: str, solver: str, profile: str, out: Outcome, prep: Optional[Prepared],
           adapter: Adapter, repeat: int) -> Dict[str, Any]:
    """The JSON object for one solve, sized as the EXPORTED problem."""
    x = y = z = z_box = None
    if (prep is not None and out.x is not None and len(out.x) == prep.n
            and np.all(np.isfinite(out.x))):
        x = out.x
        if out.y is not None and len(out.y) == prep.n_eq:
            y = out.y
        kept = 0 if prep.G is None else prep.G.shape[0]
        if out.z is not None and len(out.z) == kept:
            z = prep.full_z(out.z)
        if out.z_box is not None and len(out.z_box) == prep.n:
            z_box = out.z_box
    if out.status not in STATUSES:
        raise ValueError(f"adapter {solver} returned unknown status {out.status!r}")
    return {
        "problem": prob_name,
        "solver": solver,
        "profile": profile,
        "status": out.status,
        "x": _arr(x),
        "y": _arr(y),
        "z": _arr(z),
        "z_box": _arr(z_box),
        # HiGHS reports -1 after an error: no count.
        "iterations": None if out.iterations is None or out.iterations < 0 else int(out.iterations),
        "setup_time_s": _num(out.setup_time),
        "solve_time_s": _num(out.solve_time),
        "clock": out.clock,
        "backend": adapter.backend,
        "version": version_string(adapter),
        "message": out.message,
        "wall_time_s": _num(out.wall_time),
        "repeat": repeat,
    }


def dumps(obj: Dict[str, Any]) -> str:
    # allow_nan=False: a NaN that slipped through is a bug, not a token to write.
    return json.dumps(obj, allow_nan=False, separators=(",", ":"))


# --- resume ------------------------------------------------------------------
def load_done(path: str) -> Set[Key]:
    """Keys already in ``path``; drops unparsable lines (e.g. a cut last line)."""
    done: Set[Key] = set()
    if not os.path.exists(path):
        return done
    with open(path, "rb") as fh:
        raw = fh.read()
    good: List[bytes] = []
    bad = 0
    for line in raw.split(b"\n"):
        if not line.strip():
            continue
        try:
            obj = json.loads(line)
            key = (obj["problem"], obj["solver"], obj["profile"])
        except (ValueError, KeyError, TypeError):
            bad += 1
            continue
        good.append(line)
        done.add(key)
    if bad or (raw and not raw.endswith(b"\n")):
        # rewrite without the broken lines, so appends start on a fresh line
        tmp = path + ".tmp"
        with open(tmp, "wb") as fh:
            for line in good:
                fh.write(line + b"\n")
        os.replace(tmp, path)
        if bad:
            print(f"run_peers: dropped {bad} unparsable line(s) from {path}", file=sys.stderr)
    return done


# --- in flight ---------------------------------------------------------------
# A solver that crashes the process (a native abort: HiGHS 1.16's "double free or corruption"
# on STADAT1 killed a whole-set run) leaves no row. Before each solve its key is written to
# OUT.inflight; a run that finds the file, with no row for its key, records that solve as a
# failure and goes on, instead of crashing on it again at every resume. The cell timeout is
# the same mechanism: a solver that does not stop at its time limit inside native code (PIQP
# took 932 s on CVXQP1_L at high with a 10 s limit: one factorisation) is killed by SIGALRM,
# whose default action ends the process wherever it is, and the rerun (told the signal)
# records a time_limit.
def inflight_path(out_path: str) -> str:
    return out_path + ".inflight"


def mark_inflight(path: str, key: Key) -> None:
    with open(path, "w") as fh:
        json.dump({"problem": key[0], "solver": key[1], "profile": key[2]}, fh)
        fh.flush()
        os.fsync(fh.fileno())


def crashed_solve(path: str) -> Optional[Key]:
    """The key of the solve that was running when the last run died, if any."""
    if not os.path.exists(path):
        return None
    try:
        with open(path) as fh:
            obj = json.load(fh)
        return (obj["problem"], obj["solver"], obj["profile"])
    except (ValueError, KeyError, TypeError, OSError):
        return None


# --- solving -----------------------------------------------------------------
@contextmanager
def quiet_stdout():
    """Send fd 1 to /dev/null while solvers run (HiGHS prints a banner, etc.)."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.close(devnull)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def solve_one(adapter: Adapter, prep: Prepared, profile: str, time_limit: Optional[float],
              repeat: int) -> Outcome:
    """Best of ``repeat`` fresh solves (fastest setup + solve); never raises."""
    opts = solver_settings(adapter.qpsolvers_name, profile, time_limit)
    best: Optional[Outcome] = None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out = adapter.run(prep, opts, time_limit)
        except Exception as exn:  # a solver failure must not stop the run
            elapsed = time.perf_counter() - t0
            msg = f"{type(exn).__name__}: {exn}".strip()
            return Outcome(status="numerical_error", message=f"exception: {msg}",
                           setup_time=0.0, solve_time=elapsed, wall_time=elapsed,
                           clock="wall")
        total = (out.setup_time or 0.0) + (out.solve_time or 0.0)
        if best is None or total < (best.setup_time or 0.0) + (best.solve_time or 0.0):
            best = out
    assert best is not None
    total = (best.setup_time or 0.0) + (best.solve_time or 0.0)
    if (time_limit is not None and adapter.name not in OWN_TIME_LIMIT
            and total > time_limit and best.status != "time_limit"):
        best.message += f"; ran {total:.3g} s > time limit {time_limit:g} s " \
                        f"(solver status was {best.status})"
        best.status = "time_limit"
    return best


def run(export_dir: str, solvers: List[str], profiles: List[str], out_path: str,
        time_limit: Optional[float] = 1000.0, repeat: int = 1, fresh: bool = False,
        log=None, cell_timeout: Optional[float] = None,
        previous_signal: Optional[int] = None) -> Dict[str, int]:
    """Solve and append; returns counts {'solved_now', 'skipped', 'unavailable'}."""
    if log is None:
        log = sys.stderr
    entries = read_manifest(export_dir)
    usable: List[Adapter] = []
    unavailable = 0
    for name in solvers:
        adapter = ADAPTERS[name]
        reason = adapter.unavailable()
        if reason:
            print(f"run_peers: skipping {reason}", file=log)
            unavailable += 1
        else:
            usable.append(adapter)
    if fresh:
        for stale in (out_path, inflight_path(out_path)):
            if os.path.exists(stale):
                os.remove(stale)
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    done = load_done(out_path)
    marker = inflight_path(out_path)
    crashed = crashed_solve(marker)
    # Recorded only when the caller says the last run died by a signal (./run full's restart
    # loop does): a run stopped some other way (killed by hand, interrupted) retries the solve.
    if (crashed is not None and previous_signal is not None and crashed not in done
            and crashed[1] in ADAPTERS):
        if previous_signal == signal.SIGALRM:
            died = Outcome(status="time_limit", clock="wall",
                           message="stopped by the harness's cell timeout (the solver ran on "
                                   "past its time limit); recorded when the run was resumed")
        else:
            died = Outcome(status="numerical_error", clock="wall",
                           message=f"the solver process died during this solve (signal "
                                   f"{previous_signal}): a crash "
                                   "of the solver's native code; recorded as a failure when "
                                   "the run was resumed")
        with open(out_path, "a") as fh:
            fh.write(dumps(record(crashed[0], crashed[1], crashed[2], died, None,
                                  ADAPTERS[crashed[1]], repeat)) + "\n")
        done.add(crashed)
        print(f"run_peers: the last run died in {crashed[1]} on {crashed[0]} at "
              f"{crashed[2]}: recorded as {died.status}", file=log)
    if os.path.exists(marker):
        os.remove(marker)
    t_start = time.perf_counter()
    try:
        counts = _solve_all(export_dir, entries, usable, profiles, done, out_path, marker,
                            time_limit, repeat, log, cell_timeout)
    finally:
        # A Python-level exit (an interrupt, a bug) is not the solver's crash: no marker left.
        if os.path.exists(marker):
            os.remove(marker)
    solved_now, skipped = counts
    print(f"run_peers: {solved_now} solved now, {skipped} already in {out_path}, "
          f"{time.perf_counter() - t_start:.1f} s", file=log)
    return {"solved_now": solved_now, "skipped": skipped, "unavailable": unavailable}


def _solve_all(export_dir, entries, usable, profiles, done, out_path, marker, time_limit,
               repeat, log, cell_timeout) -> Tuple[int, int]:
    """The solves of ``run`` not yet in ``done``; returns (solved now, skipped)."""
    total = len(entries) * len(usable) * len(profiles)
    count = skipped = solved_now = 0
    with open(out_path, "a") as fh, quiet_stdout():
        for entry in entries:
            name = entry.get("name", "?")
            todo = [(a, p) for a in usable for p in profiles if (name, a.name, p) not in done]
            n_skip = len(usable) * len(profiles) - len(todo)
            skipped += n_skip
            count += n_skip
            if not todo:
                continue
            prep: Optional[Prepared] = None
            load_error = ""
            try:
                prep = Prepared(load_entry(export_dir, entry))
            except Exception as exn:
                load_error = f"could not load problem: {type(exn).__name__}: {exn}"
            for adapter, profile in todo:
                count += 1
                if prep is None:
                    out = Outcome(status="numerical_error", message=load_error, clock="wall")
                else:
                    mark_inflight(marker, (name, adapter.name, profile))
                    if cell_timeout is not None:
                        signal.signal(signal.SIGALRM, signal.SIG_DFL)
                        signal.setitimer(signal.ITIMER_REAL, cell_timeout)
                    out = solve_one(adapter, prep, profile, time_limit, repeat)
                    if cell_timeout is not None:
                        signal.setitimer(signal.ITIMER_REAL, 0.0)
                try:
                    line = dumps(record(name, adapter.name, profile, out, prep, adapter, repeat))
                except Exception as exn:  # e.g. an adapter bug; keep going
                    bad = Outcome(status="numerical_error", clock="wall",
                                  message=f"harness could not record the result: {exn}")
                    line = dumps(record(name, adapter.name, profile, bad, None, adapter, repeat))
                fh.write(line + "\n")
                fh.flush()
                solved_now += 1
                t = (out.setup_time or 0.0) + (out.solve_time or 0.0)
                print(f"[{count}/{total}] {name} {adapter.name} {profile}: {out.status} "
                      f"({t:.3g} s)", file=log, flush=True)
    return solved_now, skipped


def list_solvers(stream=sys.stdout) -> None:
    for name, adapter in ADAPTERS.items():
        reason = adapter.unavailable()
        state = "ok" if reason is None else f"unavailable ({reason})"
        v = version_string(adapter) if reason is None else ""
        print(f"{name:18s} {adapter.backend:6s} {v:40s} {state}", file=stream)


def main(argv: Optional[Iterable[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="run_peers.py",
        description=f"Solve an {FORMAT} export with the field's QP solvers; "
                    f"settings per profile as qpbenchmark {QPBENCHMARK_VERSION}.",
    )
    parser.add_argument("export_dir", nargs="?", help="folder with manifest.json and problems/")
    parser.add_argument("--solvers", default="all",
                        help="comma list (py-piqp or piqp, ...) or 'all' (default)")
    parser.add_argument("--profiles", default=",".join(PROFILES),
                        help="comma list of high,mid,low,default (default: all four)")
    parser.add_argument("--out", help="JSON-lines file to append to")
    parser.add_argument("--time-limit", type=float, default=1000.0,
                        help="seconds per solve (default 1000, qpbenchmark's)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="solve K times, keep the fastest (default 1)")
    parser.add_argument("--fresh", action="store_true", help="start --out over")
    parser.add_argument("--cell-timeout", type=float, default=None,
                        help="kill the process (SIGALRM) when one solve, its repeats included, "
                             "runs this many seconds: a solver that does not stop at its time "
                             "limit; rerun with --previous-signal 14 to record it as time_limit")
    parser.add_argument("--previous-signal", type=int, default=None,
                        help="the signal that ended the last run (how to record the solve it "
                             "died in)")
    parser.add_argument("--list", action="store_true", help="list solvers and exit")
    args = parser.parse_args(None if argv is None else list(argv))
    if args.list:
        list_solvers()
        return 0
    if not args.export_dir or not args.out:
        parser.error("EXPORT_DIR and --out are required")
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    if args.cell_timeout is not None and not args.cell_timeout > 0:
        parser.error("--cell-timeout must be a positive number of seconds")
    solvers = resolve_solvers(args.solvers)
    profiles = resolve_profiles(args.profiles)
    print(f"run_peers: allocator: {hold_freed_memory()}", file=sys.stderr)
    try:
        run(args.export_dir, solvers, profiles, args.out, args.time_limit, args.repeat, args.fresh,
            cell_timeout=args.cell_timeout, previous_signal=args.previous_signal)
    except (OSError, ValueError) as exn:
        print(f"run_peers: {exn}", file=sys.stderr)
        traceback.print_exc(file=sys.stderr)
        return 1
    return 0
