"""Sequence mode: every peer through an exported QP sequence, cold, hot and warm.

    python run_sequence.py EXPORT_DIR --solvers osqp,piqp,qpalm,daqp,... --profile mid \
        --out SOLUTIONS.jsonl [--modes cold,hot,warm] [--time-limit S] [--fresh]

The export is a sequence (``hqpbench sequences`` writes one QP per closed-loop tick in
``OUT/sequence``, all with one sparsity pattern), solved in the manifest's order.  Modes:

- ``cold``: the harness's adapter, a fresh solver for every QP (exactly what
  ``run_peers.py`` does);
- ``hot``: one solver object over the sequence, each QP loaded through the solver's own update
  API (OSQP ``update``, PIQP ``update``, QPALM ``update_q``/``update_bounds``/``update_Q_A``), which
  keeps the factorisation (or its symbolic part), started without a warm point;
- ``warm``: as hot, plus the solver's warm start from the previous QP's solution when that one
  was solved (OSQP ``warm_start``, QPALM ``warm_start``).  PIQP has no warm-start API.

Solvers without these APIs (DAQP, quadprog, Clarabel, HiGHS in their Python packages) run
cold only.  Lines are the ``run_peers.py`` lines with the solver named ``py-x/mode``, so
``hqpbench sequences --peers`` (or ``hqpbench peers judge``) judges them.  A (solver, mode)
whose lines cover the sequence is skipped on a rerun; an incomplete one is run again.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import warnings
from typing import Dict, List, Optional, Tuple

import numpy as np
import scipy.sparse as spa

from .allocator import hold_freed_memory
from .cli import dumps, quiet_stdout, record, resolve_solvers, solve_one
from .export_format import load_entry, read_manifest
from .problem import Prepared
from .settings import PROFILES, solver_settings
from .solvers import ADAPTERS, Outcome, _vec, _zeros_if_empty

MODES = ("cold", "hot", "warm")


def _osqp_rows(prep: Prepared):
    """OSQP's rows as its adapter builds them: [G; A; I], l = [-inf; b; lb], u = [h; b; ub]."""
    n = prep.n
    blocks, lo, up = [], [], []
    m = 0 if prep.G is None else prep.G.shape[0]
    if prep.G is not None:
        blocks.append(prep.G)
        lo.append(np.full(m, -np.inf))
        up.append(prep.h)
    if prep.A is not None:
        blocks.append(prep.A)
        lo.append(prep.b)
        up.append(prep.b)
    if prep.has_bounds:
        blocks.append(spa.identity(n, format="csc"))
        lo.append(prep.lb_full)
        up.append(prep.ub_full)
    if not blocks:
        return spa.csc_matrix((0, n)), np.zeros(0), np.zeros(0), m
    C = spa.vstack(blocks, format="csc")
    C.sort_indices()
    return C, np.concatenate(lo), np.concatenate(up), m


def _same_pattern(a, b) -> bool:
    return (a.shape == b.shape and np.array_equal(a.indptr, b.indptr)
            and np.array_equal(a.indices, b.indices))


class Sequence:
    """A solver kept over a sequence. ``step`` solves the next QP."""

    modes: Tuple[str, ...] = ()

    def __init__(self, mode: str, opts: Dict, time_limit: Optional[float]):
        self.mode = mode
        self.opts = opts
        self.time_limit = time_limit
        self.prev: Optional[Outcome] = None

    def warm_point(self) -> Optional[Outcome]:
        p = self.prev
        if self.mode != "warm" or p is None or p.status != "solved" or p.x is None:
            return None
        return p


class OsqpSequence(Sequence):
    modes = ("hot", "warm")

    def __init__(self, *a):
        super().__init__(*a)
        self.solver = None
        self.P = self.C = None

    def step(self, prep: Prepared) -> Outcome:
        import osqp

        C, l, u, m = _osqp_rows(prep)
        P = prep.P_triu
        kwargs = dict(self.opts)
        kwargs["verbose"] = False
        kwargs["warm_starting"] = self.mode == "warm"
        note = ""
        t0 = time.perf_counter()
        fresh = (self.solver is None or not _same_pattern(P, self.P)
                 or not _same_pattern(C, self.C))
        if fresh:
            if self.solver is not None:
                note = "; pattern changed: set up afresh"
            self.solver = osqp.OSQP()
            self.solver.setup(P=P, q=prep.q, A=C, l=l, u=u, **kwargs)
        else:
            # Only the matrices whose values changed (OSQP refactorises on a matrix update).
            upd = dict(q=prep.q, l=l, u=u)
            if not np.array_equal(P.data, self.P.data):
                upd["Px"] = P.data
            if not np.array_equal(C.data, self.C.data):
                upd["Ax"] = C.data
            self.solver.update(**upd)
            w = self.warm_point()
            if w is not None:
                self.solver.warm_start(x=w.x, y=self._rows_y(w, m, prep))
        self.P, self.C = P, C
        res = self.solver.solve(raise_error=False)
        wall = time.perf_counter() - t0
        info = res.info
        S = osqp.SolverStatus
        status = {
            S.OSQP_SOLVED: "solved",
            S.OSQP_SOLVED_INACCURATE: "max_iterations",
            S.OSQP_PRIMAL_INFEASIBLE: "primal_infeasible",
            S.OSQP_PRIMAL_INFEASIBLE_INACCURATE: "primal_infeasible",
            S.OSQP_DUAL_INFEASIBLE: "dual_infeasible",
            S.OSQP_DUAL_INFEASIBLE_INACCURATE: "dual_infeasible",
            S.OSQP_MAX_ITER_REACHED: "max_iterations",
            S.OSQP_TIME_LIMIT_REACHED: "time_limit",
        }.get(info.status_val, "numerical_error")
        yy = _vec(res.y, C.shape[0])
        y = z = z_box = None
        if yy is not None:
            z, y = yy[:m], yy[m:m + prep.n_eq]
            z_box = yy[m + prep.n_eq:] if prep.has_bounds else np.zeros(prep.n)
        setup = float(info.setup_time) if fresh else float(getattr(info, "update_time", 0.0))
        out = Outcome(status=status, x=_vec(res.x, prep.n), y=y, z=z, z_box=z_box,
                      iterations=int(info.iter), setup_time=setup,
                      solve_time=float(info.solve_time) + float(info.polish_time),
                      wall_time=wall, clock="solver",
                      message=f"osqp status {info.status}{note}")
        self.prev = out
        return out

    @staticmethod
    def _rows_y(w: Outcome, m: int, prep: Prepared) -> np.ndarray:
        parts = [w.z if w.z is not None else np.zeros(m)]
        if prep.n_eq:
            parts.append(w.y if w.y is not None else np.zeros(prep.n_eq))
        if prep.has_bounds:
            parts.append(w.z_box if w.z_box is not None else np.zeros(prep.n))
        return np.concatenate(parts)


class PiqpSequence(Sequence):
    modes = ("hot",)

    def __init__(self, *a):
        super().__init__(*a)
        self.solver = None
        self.pattern = None

    def step(self, prep: Prepared) -> Outcome:
        import piqp

        mats = (prep.P, prep.A, prep.G)
        pattern = [None if M is None else (M.shape, M.indptr.copy(), M.indices.copy())
                   for M in mats]

        def same(p, q):
            return all((a is None) == (b is None) and (a is None or (
                a[0] == b[0] and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])))
                for a, b in zip(p, q))

        t0 = time.perf_counter()
        fresh = self.solver is None or not same(pattern, self.pattern)
        if fresh:
            self.solver = piqp.SparseSolver()
            self.solver.settings.verbose = False
            self.solver.settings.compute_timings = True
            for key, value in self.opts.items():
                setattr(self.solver.settings, key, value)
            self.solver.setup(prep.P, prep.q, prep.A, prep.b, prep.G, None, prep.h,
                              prep.lb, prep.ub)
        else:
            self.solver.update(P=prep.P, c=prep.q, A=prep.A, b=prep.b, G=prep.G, h_u=prep.h,
                               x_l=prep.lb, x_u=prep.ub)
        self.pattern = pattern
        status = self.solver.solve()
        wall = time.perf_counter() - t0
        res = self.solver.result
        info = res.info
        S = piqp.Status
        st = {S.PIQP_SOLVED: "solved", S.PIQP_MAX_ITER_REACHED: "max_iterations",
              S.PIQP_PRIMAL_INFEASIBLE: "primal_infeasible",
              S.PIQP_DUAL_INFEASIBLE: "dual_infeasible"}.get(status, "numerical_error")
        n = prep.n
        m = 0 if prep.G is None else prep.G.shape[0]
        z_box = np.zeros(n)
        if prep.has_bounds:
            zbu, zbl = _vec(res.z_bu, n), _vec(res.z_bl, n)
            z_box = None if zbu is None or zbl is None else zbu - zbl
        setup = float(info.setup_time) if fresh else float(getattr(info, "update_time", 0.0))
        out = Outcome(status=st, x=_vec(res.x, n), y=_zeros_if_empty(prep.n_eq, res.y),
                      z=_zeros_if_empty(m, res.z_u), z_box=z_box, iterations=int(info.iter),
                      setup_time=setup, solve_time=float(info.solve_time), wall_time=wall,
                      clock="solver", message=f"piqp status {status.name}")
        self.prev = out
        return out


class QpalmSequence(Sequence):
    modes = ("hot", "warm")

    def __init__(self, *a):
        super().__init__(*a)
        self.solver = None
        self.Q = self.C = None

    def step(self, prep: Prepared) -> Outcome:
        import qpalm

        n = prep.n
        blocks, lo, up = [], [], []
        m = 0 if prep.G is None else prep.G.shape[0]
        if prep.A is not None:
            blocks.append(prep.A)
            lo.append(prep.b)
            up.append(prep.b)
        if prep.G is not None:
            blocks.append(prep.G)
            lo.append(np.full(m, -np.inf))
            up.append(prep.h)
        if prep.has_bounds:
            blocks.append(spa.identity(n, format="csc"))
            lo.append(prep.lb_full)
            up.append(prep.ub_full)
        mtot = sum(B.shape[0] for B in blocks)
        C = spa.vstack(blocks, format="csc") if blocks else spa.csc_matrix((0, n))
        C.sort_indices()
        bmin = np.concatenate(lo) if lo else np.zeros(0)
        bmax = np.concatenate(up) if up else np.zeros(0)
        Q = prep.P
        t0 = time.perf_counter()
        fresh = (self.solver is None or not _same_pattern(Q, self.Q)
                 or not _same_pattern(C, self.C))
        if fresh:
            data = qpalm.Data(n, mtot)
            if mtot:
                data.A, data.bmin, data.bmax = C, bmin, bmax
            data.Q, data.q = Q, prep.q
            settings = qpalm.Settings()
            settings.verbose = False
            for key, value in self.opts.items():
                setattr(settings, key, value)
            self.solver = qpalm.Solver(data, settings)
        else:
            self.solver.update_q(prep.q)
            if mtot:
                self.solver.update_bounds(bmin, bmax)
            if not (np.array_equal(Q.data, self.Q.data) and np.array_equal(C.data, self.C.data)):
                self.solver.update_Q_A(Q.data, C.data)
            w = self.warm_point()
            if w is not None:
                parts = []
                if prep.n_eq:
                    parts.append(w.y if w.y is not None else np.zeros(prep.n_eq))
                parts.append(w.z if w.z is not None else np.zeros(m))
                if prep.has_bounds:
                    parts.append(w.z_box if w.z_box is not None else np.zeros(n))
                self.solver.warm_start(w.x, np.concatenate(parts) if parts else None)
        self.Q, self.C = Q, C
        t1 = time.perf_counter()
        self.solver.solve()
        wall = time.perf_counter() - t0
        info = self.solver.info
        st = {1: "solved", -2: "max_iterations", -3: "primal_infeasible",
              -4: "dual_infeasible", -5: "time_limit"}.get(int(info.status_val),
                                                            "numerical_error")
        yy = _vec(self.solver.solution.y, mtot)
        y = z = z_box = None
        if yy is not None:
            y = yy[:prep.n_eq]
            z = yy[prep.n_eq:prep.n_eq + m]
            z_box = yy[prep.n_eq + m:] if prep.has_bounds else np.zeros(n)
        # QPALM's setup clock covers the constructor; an update is timed by perf_counter.
        setup = float(info.setup_time) if fresh else t1 - t0
        out = Outcome(status=st, x=_vec(self.solver.solution.x, n), y=y, z=z, z_box=z_box,
                      iterations=int(info.iter), setup_time=setup,
                      solve_time=float(info.solve_time), wall_time=wall, clock="solver",
                      message=f"qpalm status {info.status}")
        self.prev = out
        return out


SEQUENCES = {"py-osqp": OsqpSequence, "py-piqp": PiqpSequence, "py-qpalm": QpalmSequence}


def modes_of(name: str) -> Tuple[str, ...]:
    """The modes a peer runs in: cold always, hot and warm where its API has them."""
    seq = SEQUENCES.get(name)
    return ("cold",) + (seq.modes if seq else ())


def _done(path: str, n_problems: int) -> Dict[str, List[str]]:
    """Lines per solver/mode already in ``path``; incomplete groups are dropped from it."""
    groups: Dict[str, List[str]] = {}
    if not os.path.exists(path):
        return groups
    with open(path) as fh:
        for line in fh:
            try:
                obj = json.loads(line)
                groups.setdefault(obj["solver"], []).append(line.rstrip("\n"))
            except (ValueError, KeyError, TypeError):
                continue
    complete = {k: v for k, v in groups.items() if len(v) == n_problems}
    with open(path + ".tmp", "w") as fh:
        for lines in complete.values():
            for line in lines:
                fh.write(line + "\n")
    os.replace(path + ".tmp", path)
    return complete


def run(export_dir: str, solvers: List[str], profile: str, modes: List[str], out_path: str,
        time_limit: Optional[float], fresh: bool = False, log=None) -> int:
    """Runs every (solver, mode); returns the number of lines written now."""
    log = log or sys.stderr
    entries = read_manifest(export_dir)
    if fresh and os.path.exists(out_path):
        os.remove(out_path)
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    done = _done(out_path, len(entries))
    preps = [Prepared(load_entry(export_dir, e)) for e in entries]
    written = 0
    with open(out_path, "a") as fh, quiet_stdout():
        for name in solvers:
            adapter = ADAPTERS[name]
            reason = adapter.unavailable()
            if reason:
                print(f"run_sequence: skipping {reason}", file=log)
                continue
            opts = solver_settings(adapter.qpsolvers_name, profile, time_limit)
            for mode in [m for m in modes if m in modes_of(name)]:
                label = f"{name}/{mode}"
                if label in done:
                    continue
                seq = None if mode == "cold" else SEQUENCES[name](mode, opts, time_limit)
                t_start = time.perf_counter()
                for k, (entry, prep) in enumerate(zip(entries, preps)):
                    if seq is None:
                        out = solve_one(adapter, prep, profile, time_limit, 1)
                    else:
                        try:
                            with warnings.catch_warnings():
                                warnings.simplefilter("ignore")
                                out = seq.step(prep)
                        except Exception as exn:  # record, set up afresh next time
                            out = Outcome(status="numerical_error", clock="wall",
                                          message=f"exception: {type(exn).__name__}: {exn}")
                            seq = SEQUENCES[name](mode, opts, time_limit)
                    fh.write(dumps(record(entry["name"], label, profile, out, prep, adapter,
                                          1)) + "\n")
                    fh.flush()
                    written += 1
                    if (k + 1) % 100 == 0 or k + 1 == len(entries):
                        print(f"[{label}] {k + 1}/{len(entries)} "
                              f"({time.perf_counter() - t_start:.1f} s)", file=log, flush=True)
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="run_sequence.py", description=__doc__.split("\n")[0])
    parser.add_argument("export_dir")
    parser.add_argument("--solvers", default="osqp,piqp,qpalm,daqp,quadprog,clarabel,highs")
    parser.add_argument("--profile", default="mid", choices=list(PROFILES))
    parser.add_argument("--modes", default=",".join(MODES))
    parser.add_argument("--time-limit", type=float, default=1.0)
    parser.add_argument("--out", required=True)
    parser.add_argument("--fresh", action="store_true")
    args = parser.parse_args(argv)
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    for m in modes:
        if m not in MODES:
            parser.error(f"unknown mode {m!r}; known: {', '.join(MODES)}")
    solvers = resolve_solvers(args.solvers)
    print(f"run_sequence: allocator: {hold_freed_memory()}", file=sys.stderr)
    try:
        n = run(args.export_dir, solvers, args.profile, modes, args.out, args.time_limit,
                args.fresh)
    except (OSError, ValueError) as exn:
        print(f"run_sequence: {exn}", file=sys.stderr)
        return 1
    print(f"run_sequence: {n} lines written to {args.out}", file=sys.stderr)
    return 0
