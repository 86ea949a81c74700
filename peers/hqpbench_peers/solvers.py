"""One adapter per solver back end.

Each adapter turns a :class:`~hqpbench_peers.problem.Prepared` problem into
the solver's own input (outside any clock), runs the solver once, and returns
an :class:`Outcome`: status mapped onto the suite's six statuses, the point and
the multipliers in qpsolvers' convention (y for Ax = b, z ≥ 0 for Gx ≤ h,
z_box < 0 at an active lower bound and > 0 at an active upper bound, so that
Px + q + Aᵀy + Gᵀz + z_box = 0), iterations, and the times.

Most adapters call the solver's own Python API (to reach its status codes,
iteration count and clocks); the conversions and multiplier extractions follow
qpsolvers 4.13's wrappers for the same solver.  The solvers beyond the main
set (ECOS, CVXOPT, KVXOPT, QTQP, SIP, qpmad) go through
``qpsolvers.solve_problem``, so their multipliers are exactly qpsolvers'.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass
from importlib import metadata
from typing import Any, Callable, Dict, List, Optional

import numpy as np
import scipy.sparse as spa

from .problem import Prepared

STATUSES = ("solved", "primal_infeasible", "dual_infeasible", "max_iterations",
            "time_limit", "numerical_error")


@dataclass
class Outcome:
    status: str
    x: Optional[np.ndarray] = None
    y: Optional[np.ndarray] = None
    z: Optional[np.ndarray] = None        # multipliers of the KEPT G rows
    z_box: Optional[np.ndarray] = None
    iterations: Optional[int] = None
    setup_time: Optional[float] = None
    solve_time: Optional[float] = None
    wall_time: Optional[float] = None     # perf_counter over the solver's calls
    clock: str = "wall"
    message: str = ""


def _vec(v, size: int) -> Optional[np.ndarray]:
    """A float64 copy of v if it has ``size`` entries, else None."""
    if v is None:
        return None
    a = np.array(v, dtype=np.float64).ravel()
    return a if a.shape[0] == size else None


def _zeros_if_empty(size: int, v) -> Optional[np.ndarray]:
    return np.zeros(0) if size == 0 else _vec(v, size)


class Adapter:
    """Base class: name, back end, packages; ``run`` does the work."""

    name = ""            # the suite's name for it, "py-..."
    qpsolvers_name = ""  # the key of its settings in settings.py
    backend = "sparse"
    modules: tuple = ()  # import names needed
    dists: tuple = ()    # distribution names for the version string

    def unavailable(self) -> Optional[str]:
        """None if importable, else a one-line reason."""
        for mod in self.modules:
            try:
                importlib.import_module(mod)
            except Exception as exn:  # ImportError, or a broken binary
                return f"{self.name}: cannot import {mod} ({type(exn).__name__}: {exn})"
        return None

    def version(self) -> str:
        parts = []
        for dist in self.dists:
            try:
                parts.append(f"{dist} {metadata.version(dist)}")
            except metadata.PackageNotFoundError:
                parts.append(f"{dist} ?")
        return ", ".join(parts)

    def run(self, prep: Prepared, opts: Dict[str, Any], time_limit: Optional[float]) -> Outcome:
        raise NotImplementedError


# ---------------------------------------------------------------------------
# ProxQP (proxsuite): dense and sparse back ends
# ---------------------------------------------------------------------------
class ProxQP(Adapter):
    qpsolvers_name = "proxqp"
    modules = ("proxsuite",)
    dists = ("proxsuite",)

    def __init__(self, backend: str):
        self.backend = backend
        self.name = "py-proxqp" if backend == "dense" else "py-proxqp-sparse"

    def run(self, prep, opts, time_limit):
        from proxsuite import proxqp

        n = prep.n
        # As qpsolvers: C = [G; I] with l = [-inf; lb], u = [h; ub]
        # (combine_linear_box_inequalities), equalities apart.
        blocks, lo, up = [], [], []
        if prep.G is not None:
            blocks.append(prep.G)
            lo.append(np.full(prep.G.shape[0], -np.inf))
            up.append(prep.h)
        if prep.has_bounds:
            blocks.append(spa.identity(n, format="csc"))
            lo.append(prep.lb_full)
            up.append(prep.ub_full)
        C = spa.vstack(blocks, format="csc") if blocks else None
        l = np.concatenate(lo) if lo else None
        u = np.concatenate(up) if up else None
        n_in = 0 if C is None else C.shape[0]
        n_eq = prep.n_eq
        if self.backend == "dense":
            H = prep.dense("P")
            A = prep.dense("A")
            C = None if C is None else np.ascontiguousarray(C.toarray())
            qp = proxqp.dense.QP(n, n_eq, n_in)
        else:
            H, A = prep.P, prep.A
            qp = proxqp.sparse.QP(n, n_eq, n_in)
        qp.settings.verbose = False
        qp.settings.compute_timings = True
        for key, value in opts.items():
            setattr(qp.settings, key, value)
        t0 = time.perf_counter()
        qp.init(H, prep.q, A, prep.b, C, l, u)
        qp.solve()
        wall = time.perf_counter() - t0
        res = qp.results
        info = res.info
        S = proxqp.QPSolverOutput
        status_map = {
            S.PROXQP_SOLVED: "solved",
            S.PROXQP_MAX_ITER_REACHED: "max_iterations",
            S.PROXQP_PRIMAL_INFEASIBLE: "primal_infeasible",
            S.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: "primal_infeasible",
            S.PROXQP_DUAL_INFEASIBLE: "dual_infeasible",
        }
        status = status_map.get(info.status, "numerical_error")
        zc = _vec(res.z, n_in)
        z = z_box = None
        if zc is not None:
            m = 0 if prep.G is None else prep.G.shape[0]
            z = zc[:m]
            z_box = zc[m:] if prep.has_bounds else np.zeros(n)
        elif n_in == 0:
            z, z_box = np.zeros(0), np.zeros(n)
        return Outcome(
            status=status,
            x=_vec(res.x, n),
            y=_zeros_if_empty(n_eq, res.y),
            z=z,
            z_box=z_box,
            iterations=int(info.iter),
            setup_time=info.setup_time * 1e-6,  # microseconds
            solve_time=info.solve_time * 1e-6,
            wall_time=wall,
            clock="solver",
            message=f"proxqp status {info.status.name}",
        )


# ---------------------------------------------------------------------------
# PIQP: sparse and dense back ends
# ---------------------------------------------------------------------------
class PIQP(Adapter):
    qpsolvers_name = "piqp"
    modules = ("piqp",)
    dists = ("piqp",)

    def __init__(self, backend: str):
        self.backend = backend
        self.name = "py-piqp" if backend == "sparse" else "py-piqp-dense"

    def run(self, prep, opts, time_limit):
        import piqp

        n = prep.n
        if self.backend == "sparse":
            solver = piqp.SparseSolver()
            P, A, G = prep.P, prep.A, prep.G
        else:
            solver = piqp.DenseSolver()
            P, A, G = prep.dense("P"), prep.dense("A"), prep.dense("G")
        solver.settings.verbose = False
        solver.settings.compute_timings = True
        for key, value in opts.items():
            setattr(solver.settings, key, value)
        t0 = time.perf_counter()
        # piqp >= 0.6: setup(P, c, A, b, G, h_l, h_u, x_l, x_u)
        solver.setup(P, prep.q, A, prep.b, G, None, prep.h, prep.lb, prep.ub)
        status = solver.solve()
        wall = time.perf_counter() - t0
        res = solver.result
        info = res.info
        S = piqp.Status
        status_map = {
            S.PIQP_SOLVED: "solved",
            S.PIQP_MAX_ITER_REACHED: "max_iterations",
            S.PIQP_PRIMAL_INFEASIBLE: "primal_infeasible",
            S.PIQP_DUAL_INFEASIBLE: "dual_infeasible",
        }
        m = 0 if G is None else G.shape[0]
        z_box = np.zeros(n)
        if prep.has_bounds:
            zbu, zbl = _vec(res.z_bu, n), _vec(res.z_bl, n)
            z_box = None if zbu is None or zbl is None else zbu - zbl
        return Outcome(
            status=status_map.get(status, "numerical_error"),
            x=_vec(res.x, n),
            y=_zeros_if_empty(prep.n_eq, res.y),
            z=_zeros_if_empty(m, res.z_u),
            z_box=z_box,
            iterations=int(info.iter),
            setup_time=float(info.setup_time),
            solve_time=float(info.solve_time),
            wall_time=wall,
            clock="solver",
            message=f"piqp status {status.name}",
        )


# ---------------------------------------------------------------------------
# OSQP 1.x
# ---------------------------------------------------------------------------
class OSQP(Adapter):
    name = "py-osqp"
    qpsolvers_name = "osqp"
    backend = "sparse"
    modules = ("osqp",)
    dists = ("osqp",)

    def run(self, prep, opts, time_limit):
        import osqp

        n = prep.n
        # As qpsolvers: rows [G; A; I], l = [-inf; b; lb], u = [h; b; ub].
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
        if blocks:
            Aos = spa.vstack(blocks, format="csc")
            l, u = np.concatenate(lo), np.concatenate(up)
        else:
            Aos, l, u = spa.csc_matrix((0, n)), np.zeros(0), np.zeros(0)
        P = prep.P_triu
        solver = osqp.OSQP()
        kwargs = dict(opts)
        kwargs["verbose"] = False
        t0 = time.perf_counter()
        solver.setup(P=P, q=prep.q, A=Aos, l=l, u=u, **kwargs)
        res = solver.solve(raise_error=False)
        wall = time.perf_counter() - t0
        info = res.info
        S = osqp.SolverStatus
        status_map = {
            S.OSQP_SOLVED: "solved",
            # "inaccurate" is OSQP's verdict at the iteration limit when the
            # relaxed (10x) criteria hold: not solved to the requested accuracy.
            S.OSQP_SOLVED_INACCURATE: "max_iterations",
            S.OSQP_PRIMAL_INFEASIBLE: "primal_infeasible",
            S.OSQP_PRIMAL_INFEASIBLE_INACCURATE: "primal_infeasible",
            S.OSQP_DUAL_INFEASIBLE: "dual_infeasible",
            S.OSQP_DUAL_INFEASIBLE_INACCURATE: "dual_infeasible",
            S.OSQP_MAX_ITER_REACHED: "max_iterations",
            S.OSQP_TIME_LIMIT_REACHED: "time_limit",
        }
        status = status_map.get(info.status_val, "numerical_error")
        yy = _vec(res.y, Aos.shape[0])
        y = z = z_box = None
        if yy is not None:
            z = yy[:m]
            y = yy[m:m + prep.n_eq]
            z_box = yy[m + prep.n_eq:] if prep.has_bounds else np.zeros(n)
        x = _vec(res.x, n)
        if status != "solved" and x is not None and not np.all(np.isfinite(x)):
            x = None
        return Outcome(
            status=status,
            x=x,
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(info.iter),
            setup_time=float(info.setup_time),
            solve_time=float(info.solve_time) + float(info.polish_time),
            wall_time=wall,
            clock="solver",
            message=f"osqp status {info.status}",
        )


# ---------------------------------------------------------------------------
# Clarabel
# ---------------------------------------------------------------------------
class Clarabel(Adapter):
    name = "py-clarabel"
    qpsolvers_name = "clarabel"
    backend = "sparse"
    modules = ("clarabel",)
    dists = ("clarabel",)

    def run(self, prep, opts, time_limit):
        import clarabel

        n = prep.n
        Gb, hb = prep.G_with_bounds()
        blocks, rhs, cones = [], [], []
        if prep.A is not None:
            blocks.append(prep.A)
            rhs.append(prep.b)
            cones.append(clarabel.ZeroConeT(prep.n_eq))
        if Gb is not None:
            blocks.append(Gb)
            rhs.append(hb)
            cones.append(clarabel.NonnegativeConeT(Gb.shape[0]))
        if blocks:
            Ac = spa.vstack(blocks, format="csc")
            bc = np.concatenate(rhs)
        else:  # unconstrained: Clarabel takes an empty constraint set
            Ac, bc = spa.csc_matrix((0, n)), np.zeros(0)
        Ac.sort_indices()
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        for key, value in opts.items():
            setattr(settings, key, value)
        t0 = time.perf_counter()
        solver = clarabel.DefaultSolver(prep.P_triu, prep.q, Ac, bc, cones, settings)
        t1 = time.perf_counter()
        res = solver.solve()
        wall = time.perf_counter() - t0
        status_map = {
            "Solved": "solved",
            "PrimalInfeasible": "primal_infeasible",
            "AlmostPrimalInfeasible": "primal_infeasible",
            "DualInfeasible": "dual_infeasible",
            "AlmostDualInfeasible": "dual_infeasible",
            "MaxIterations": "max_iterations",
            "MaxTime": "time_limit",
            # AlmostSolved: stopped early with only the reduced tolerances met.
            "AlmostSolved": "numerical_error",
        }
        st = str(res.status)
        zz = _vec(res.z, Ac.shape[0])
        y = z = z_box = None
        if zz is not None:
            y = zz[:prep.n_eq]
            z, z_box = prep.split_bound_duals(zz[prep.n_eq:])
        return Outcome(
            status=status_map.get(st, "numerical_error"),
            x=_vec(res.x, n),
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(res.iterations),
            # Clarabel's Python API exposes no setup clock: its setup (the
            # DefaultSolver constructor) is timed with perf_counter.
            setup_time=t1 - t0,
            solve_time=float(res.solve_time),
            wall_time=wall,
            clock="solver",
            message=f"clarabel status {st}",
        )


# ---------------------------------------------------------------------------
# HiGHS
# ---------------------------------------------------------------------------
class HiGHS(Adapter):
    name = "py-highs"
    qpsolvers_name = "highs"
    backend = "sparse"
    modules = ("highspy",)
    dists = ("highspy",)

    def run(self, prep, opts, time_limit):
        import highspy

        n = prep.n
        inf = highspy.kHighsInf
        model = highspy.HighsModel()
        Pl = spa.tril(prep.P, format="csc")
        Pl.sort_indices()
        model.hessian_.dim_ = n
        model.hessian_.start_ = Pl.indptr
        model.hessian_.index_ = Pl.indices
        model.hessian_.value_ = Pl.data
        lp = model.lp_
        lp.num_col_ = n
        lp.col_cost_ = prep.q
        lp.col_lower_ = np.where(np.isfinite(prep.lb_full), prep.lb_full, -inf)
        lp.col_upper_ = np.where(np.isfinite(prep.ub_full), prep.ub_full, inf)
        m = 0 if prep.G is None else prep.G.shape[0]
        blocks, lo, up = [], [], []
        if prep.G is not None:
            blocks.append(prep.G)
            lo.append(np.full(m, -inf))
            up.append(prep.h)
        if prep.A is not None:
            blocks.append(prep.A)
            lo.append(prep.b)
            up.append(prep.b)
        lp.num_row_ = m + prep.n_eq
        if blocks:
            R = spa.vstack(blocks, format="csc")
            R.sort_indices()
            lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
            lp.a_matrix_.start_ = R.indptr
            lp.a_matrix_.index_ = R.indices
            lp.a_matrix_.value_ = R.data
            lp.a_matrix_.num_row_ = R.shape[0]
            lp.a_matrix_.num_col_ = n
            lp.row_lower_ = np.concatenate(lo)
            lp.row_upper_ = np.concatenate(up)
        solver = highspy.Highs()
        solver.setOptionValue("output_flag", False)
        for key, value in opts.items():
            solver.setOptionValue(key, value)
        t0 = time.perf_counter()
        solver.passModel(model)
        t1 = time.perf_counter()
        solver.run()
        wall = time.perf_counter() - t0
        run_time = solver.getRunTime()
        ms = solver.getModelStatus()
        M = highspy.HighsModelStatus
        status_map = {
            M.kOptimal: "solved",
            M.kInfeasible: "primal_infeasible",
            # HiGHS cannot tell which: report the primal side.
            M.kUnboundedOrInfeasible: "primal_infeasible",
            M.kUnbounded: "dual_infeasible",
            M.kTimeLimit: "time_limit",
            M.kIterationLimit: "max_iterations",
        }
        sol = solver.getSolution()
        info = solver.getInfo()
        x = _vec(sol.col_value, n) if sol.value_valid else None
        y = z = z_box = None
        if sol.dual_valid:
            rd = _vec(sol.row_dual, m + prep.n_eq)
            cd = _vec(sol.col_dual, n)
            if rd is not None and cd is not None:
                # HiGHS duals have the opposite sign of qpsolvers' (as in
                # qpsolvers' highs wrapper).
                z = -rd[:m]
                y = -rd[m:]
                z_box = -cd if prep.has_bounds else np.zeros(n)
        return Outcome(
            status=status_map.get(ms, "numerical_error"),
            x=x,
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(info.qp_iteration_count),
            # passModel is timed with perf_counter; run() by HiGHS's own clock.
            setup_time=t1 - t0,
            solve_time=float(run_time),
            wall_time=wall,
            clock="solver",
            message=f"highs status {solver.modelStatusToString(ms)}",
        )


# ---------------------------------------------------------------------------
# QPALM
# ---------------------------------------------------------------------------
class QPALM(Adapter):
    name = "py-qpalm"
    qpsolvers_name = "qpalm"
    backend = "sparse"
    modules = ("qpalm",)
    dists = ("qpalm",)

    def run(self, prep, opts, time_limit):
        import qpalm

        n = prep.n
        # As qpsolvers: rows [A; G; I], bmin = [b; -inf; lb], bmax = [b; h; ub].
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
        data = qpalm.Data(n, mtot)
        if blocks:
            C = spa.vstack(blocks, format="csc")
            C.sort_indices()
            data.A = C
            data.bmin = np.concatenate(lo)
            data.bmax = np.concatenate(up)
        data.Q = prep.P
        data.q = prep.q
        settings = qpalm.Settings()
        settings.verbose = False
        for key, value in opts.items():
            setattr(settings, key, value)
        t0 = time.perf_counter()
        solver = qpalm.Solver(data, settings)
        solver.solve()
        wall = time.perf_counter() - t0
        info = solver.info
        status_map = {
            1: "solved",
            -2: "max_iterations",
            -3: "primal_infeasible",
            -4: "dual_infeasible",
            -5: "time_limit",
        }
        yy = _vec(solver.solution.y, mtot)
        y = z = z_box = None
        if yy is not None:
            y = yy[:prep.n_eq]
            z = yy[prep.n_eq:prep.n_eq + m]
            z_box = yy[prep.n_eq + m:] if prep.has_bounds else np.zeros(n)
        return Outcome(
            status=status_map.get(int(info.status_val), "numerical_error"),
            x=_vec(solver.solution.x, n),
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(info.iter),
            setup_time=float(info.setup_time),
            solve_time=float(info.solve_time),
            wall_time=wall,
            clock="solver",
            message=f"qpalm status {info.status}",
        )


# ---------------------------------------------------------------------------
# DAQP (dense)
# ---------------------------------------------------------------------------
DAQP_INF = 1e30


class DAQP(Adapter):
    name = "py-daqp"
    qpsolvers_name = "daqp"
    backend = "dense"
    modules = ("daqp",)
    dists = ("daqp",)

    def run(self, prep, opts, time_limit):
        import daqp
        from ctypes import c_int

        n = prep.n
        m = 0 if prep.G is None else prep.G.shape[0]
        meq = prep.n_eq
        ms = n if prep.has_bounds else 0
        # As qpsolvers: simple bounds first (DAQP's convention: the first
        # entries of bupper/blower beyond the rows of A are bounds), then
        # G rows, then A rows with sense 5 (equality).  Infinite entries are
        # given as DAQP's own infinity, 1e30.
        rows = [M for M in (prep.dense("G"), prep.dense("A")) if M is not None]
        Atot = np.ascontiguousarray(np.vstack(rows)) if rows else np.zeros((0, n))
        bu, bl = [], []
        if ms:
            bu.append(np.minimum(prep.ub_full, DAQP_INF))
            bl.append(np.maximum(prep.lb_full, -DAQP_INF))
        if m:
            bu.append(prep.h)
            bl.append(np.full(m, -DAQP_INF))
        if meq:
            bu.append(prep.b)
            bl.append(prep.b)
        bupper = np.ascontiguousarray(np.concatenate(bu)) if bu else np.zeros(0)
        blower = np.ascontiguousarray(np.concatenate(bl)) if bl else np.zeros(0)
        sense = np.zeros(ms + m + meq, dtype=c_int)
        sense[ms + m:] = 5
        H = prep.dense("P")
        t0 = time.perf_counter()
        x, _obj, exitflag, info = daqp.solve(H, prep.q, Atot, bupper, blower, sense, **opts)
        wall = time.perf_counter() - t0
        status_map = {
            1: "solved",
            -1: "primal_infeasible",
            -3: "dual_infeasible",
            -4: "max_iterations",
        }
        status = status_map.get(int(exitflag), "numerical_error")
        names = {2: "soft optimal", 1: "optimal", -1: "infeasible", -2: "cycling",
                 -3: "unbounded", -4: "iteration limit", -5: "nonconvex",
                 -6: "overdetermined initial active set"}
        lam = _vec(info.get("lam"), ms + m + meq)
        y = z = z_box = None
        xv = None
        if exitflag > 0:
            xv = _vec(x, n)
            if lam is not None:
                z_box = lam[:ms] if ms else np.zeros(n)
                z = lam[ms:ms + m]
                y = lam[ms + m:]
        return Outcome(
            status=status,
            x=xv,
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(info.get("iterations")) if info.get("iterations") is not None else None,
            setup_time=float(info.get("setup_time", 0.0)),
            solve_time=float(info.get("solve_time", 0.0)),
            wall_time=wall,
            clock="solver",
            message=f"daqp exitflag {int(exitflag)} ({names.get(int(exitflag), 'unknown')})",
        )


# ---------------------------------------------------------------------------
# quadprog (dense, Goldfarb–Idnani); no clock of its own
# ---------------------------------------------------------------------------
class Quadprog(Adapter):
    name = "py-quadprog"
    qpsolvers_name = "quadprog"
    backend = "dense"
    modules = ("quadprog",)
    dists = ("quadprog",)

    def run(self, prep, opts, time_limit):
        import quadprog

        n = prep.n
        Gb, hb = prep.G_with_bounds()
        rows, rhs = [], []
        if prep.A is not None:
            rows.append(prep.dense("A"))
            rhs.append(prep.b)
        if Gb is not None:
            rows.append(Gb.toarray())
            rhs.append(hb)
        # quadprog: min ½xᵀGx − aᵀx s.t. Cᵀx ≥ b, the first meq with equality.
        if rows:
            qp_C = np.ascontiguousarray(-np.vstack(rows).T)
            qp_b = np.ascontiguousarray(-np.concatenate(rhs))
        else:
            qp_C = np.zeros((n, 0))
            qp_b = np.zeros(0)
        meq = prep.n_eq
        qp_G = np.array(prep.dense("P"), copy=True)  # quadprog overwrites nothing, but be safe
        qp_a = np.ascontiguousarray(-prep.q)
        args = (qp_C, qp_b, meq) if qp_b.size else ()  # quadprog takes no empty C
        t0 = time.perf_counter()
        try:
            x, _f, _xu, iters, lag, _iact = quadprog.solve_qp(qp_G, qp_a, *args, **opts)
        except ValueError as exn:
            wall = time.perf_counter() - t0
            msg = str(exn)
            status = "primal_infeasible" if "inconsistent" in msg else "numerical_error"
            return Outcome(status=status, setup_time=0.0, solve_time=wall, wall_time=wall,
                           clock="wall", message=f"quadprog: {msg}")
        wall = time.perf_counter() - t0
        lag = np.asarray(lag, dtype=np.float64)
        y = lag[:meq]
        z, z_box = prep.split_bound_duals(lag[meq:])
        return Outcome(
            status="solved",
            x=_vec(x, n),
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(iters[0]),
            setup_time=0.0,  # one call: set-up and solve are timed together
            solve_time=wall,
            wall_time=wall,
            clock="wall",
            message="quadprog solved",
        )


# ---------------------------------------------------------------------------
# SCS 3
# ---------------------------------------------------------------------------
class SCS(Adapter):
    name = "py-scs"
    qpsolvers_name = "scs"
    backend = "sparse"
    modules = ("scs",)
    dists = ("scs",)

    def run(self, prep, opts, time_limit):
        import scs

        n = prep.n
        m = 0 if prep.G is None else prep.G.shape[0]
        # As qpsolvers: rows [A (zero cone); G (nonnegative cone); box cone
        # (one row with b = 1 for the scaling t, then -I with b = 0)].
        blocks, rhs = [], []
        cone: Dict[str, Any] = {}
        if prep.A is not None:
            blocks.append(prep.A)
            rhs.append(prep.b)
            cone["z"] = prep.n_eq
        if prep.G is not None:
            blocks.append(prep.G)
            rhs.append(prep.h)
            cone["l"] = m
        if prep.has_bounds:
            blocks.append(spa.csc_matrix((1, n)))
            rhs.append(np.ones(1))
            blocks.append(-spa.identity(n, format="csc"))
            rhs.append(np.zeros(n))
            cone["bl"] = prep.lb_full
            cone["bu"] = prep.ub_full
        if not blocks:
            # SCS needs a cone: an unconstrained QP gets the void row 0ᵀx ≤ 1
            # (qpsolvers would hand such a problem to SciPy instead of SCS).
            blocks.append(spa.csc_matrix((1, n)))
            rhs.append(np.ones(1))
            cone["l"] = 1
        As = spa.vstack(blocks, format="csc")
        bs = np.concatenate(rhs)
        As.sort_indices()
        data = {"P": prep.P_triu, "A": As, "b": bs, "c": prep.q}
        kwargs = dict(opts)
        kwargs["verbose"] = False
        t0 = time.perf_counter()
        solver = scs.SCS(data, cone, **kwargs)
        res = solver.solve()
        wall = time.perf_counter() - t0
        info = res["info"]
        sv = int(info["status_val"])
        status_map = {1: "solved", -1: "dual_infeasible", -2: "primal_infeasible",
                      -6: "dual_infeasible", -7: "primal_infeasible"}
        status = status_map.get(sv, "numerical_error")
        total = (float(info["setup_time"]) + float(info["solve_time"])) * 1e-3
        if sv == 2:  # solved inaccurate: stopped by max_iters or the time limit
            status = "time_limit" if time_limit is not None and total >= 0.99 * time_limit \
                else "max_iterations"
        yy = _vec(res["y"], As.shape[0])
        y = z = z_box = None
        if yy is not None:
            y = yy[:prep.n_eq]
            z = yy[prep.n_eq:prep.n_eq + m]
            z_box = -yy[-n:] if prep.has_bounds else np.zeros(n)
        x = _vec(res["x"], n)
        if x is not None and not np.all(np.isfinite(x)):
            x = None
        return Outcome(
            status=status,
            x=x,
            y=y,
            z=z,
            z_box=z_box,
            iterations=int(info["iter"]),
            setup_time=float(info["setup_time"]) * 1e-3,  # milliseconds
            solve_time=float(info["solve_time"]) * 1e-3,
            wall_time=wall,
            clock="solver",
            message=f"scs status {info['status']}",
        )


# ---------------------------------------------------------------------------
# qpmad (dense Goldfarb–Idnani with simple bounds); no clock of its own
# ---------------------------------------------------------------------------
class Qpmad(Adapter):
    name = "py-qpmad"
    qpsolvers_name = "pyqpmad"
    backend = "dense"
    modules = ("pyqpmad",)
    dists = ("pyqpmad",)

    def run(self, prep, opts, time_limit):
        import pyqpmad

        n = prep.n
        m = 0 if prep.G is None else prep.G.shape[0]
        meq = prep.n_eq
        # As qpsolvers' pyqpmad wrapper: general rows [A; G] with
        # Alb = [b; -inf], Aub = [b; h]; bounds as qpmad's simple bounds.
        rows, lo, up = [], [], []
        if prep.A is not None:
            rows.append(prep.dense("A"))
            lo.append(prep.b)
            up.append(prep.b)
        if prep.G is not None:
            rows.append(prep.dense("G"))
            lo.append(np.full(m, -np.inf))
            up.append(prep.h)
        A = np.asfortranarray(np.vstack(rows)) if rows else None
        Alb = np.concatenate(lo) if lo else None
        Aub = np.concatenate(up) if up else None
        lb = prep.lb_full.copy() if prep.has_bounds else None
        ub = prep.ub_full.copy() if prep.has_bounds else None
        H = np.array(prep.dense("P"), dtype=np.float64, order="F", copy=True)  # factorised in place
        x = np.zeros(n)
        params = pyqpmad.SolverParameters()
        for key, value in opts.items():
            setattr(params, key, value)
        solver = pyqpmad.Solver()
        t0 = time.perf_counter()
        try:
            status = solver.solve(x, H, prep.q, lb, ub, A, Alb, Aub, params)
        except RuntimeError as exn:
            wall = time.perf_counter() - t0
            msg = str(exn).strip()
            st = "primal_infeasible" if "nfeasib" in msg else "numerical_error"
            return Outcome(status=st, setup_time=0.0, solve_time=wall, wall_time=wall,
                           clock="wall", message=f"qpmad: {msg}")
        wall = time.perf_counter() - t0
        iters = int(solver.get_num_iterations())
        if status != pyqpmad.ReturnStatus.OK:
            st = "max_iterations" if status == pyqpmad.ReturnStatus.MAXIMAL_NUMBER_OF_ITERATIONS \
                else "numerical_error"
            return Outcome(status=st, x=_vec(x, n), iterations=iters, setup_time=0.0,
                           solve_time=wall, wall_time=wall, clock="wall",
                           message=f"qpmad status {status.name}")
        # qpmad reports the multipliers of its active inequalities (bounds
        # first, then general rows), not of the equalities: y is recovered by
        # least squares from stationarity, as qpsolvers' wrapper does.
        z = np.zeros(m)
        z_box = np.zeros(n)
        dual = solver.get_inequality_dual()
        for idx, d, low in zip(dual.indices, dual.dual, dual.is_lower):
            ci, d = int(idx), float(d)
            if prep.has_bounds and ci < n:
                z_box[ci] = -d if low else d
            else:
                j = ci - (n if prep.has_bounds else 0) - meq
                if 0 <= j < m:
                    z[j] = -d if low else d
        y = np.zeros(0)
        if meq:
            P = prep.dense("P")
            r = P @ x + prep.q + z_box
            if m:
                r = r + prep.dense("G").T @ z
            y = np.linalg.lstsq(prep.dense("A").T, -r, rcond=None)[0]
        return Outcome(
            status="solved",
            x=_vec(x, n),
            y=y,
            z=z,
            z_box=z_box,
            iterations=iters,
            setup_time=0.0,  # one call: factorisation and solve are timed together
            solve_time=wall,
            wall_time=wall,
            clock="wall",
            message="qpmad status OK",
        )


# ---------------------------------------------------------------------------
# Back ends reached through qpsolvers.solve_problem
# ---------------------------------------------------------------------------
class ViaQpsolvers(Adapter):
    """Calls ``qpsolvers.solve_problem``; multipliers are qpsolvers' own.

    ``rows_for_bounds``: give the finite bounds as G rows (for solvers whose
    qpsolvers wrapper would otherwise append every bound, infinite ones
    included, as a row).  Times: qpsolvers' ``build_time`` and ``solve_time``
    (perf_counter over its wrapper's conversions, then over the solver's call);
    where a wrapper sets none, a perf_counter around the whole call.
    """

    def __init__(self, name, qps, backend, modules, dists, rows_for_bounds,
                 status_fn: Optional[Callable] = None, iter_fn: Optional[Callable] = None):
        self.name = name
        self.qpsolvers_name = qps
        self.backend = backend
        self.modules = ("qpsolvers",) + tuple(modules)
        self.dists = tuple(dists)
        self.rows_for_bounds = rows_for_bounds
        self.status_fn = status_fn
        self.iter_fn = iter_fn

    def unavailable(self):
        reason = super().unavailable()
        if reason:
            return reason
        import qpsolvers

        if self.qpsolvers_name not in qpsolvers.available_solvers:
            return f"{self.name}: qpsolvers does not list '{self.qpsolvers_name}' as available"
        return None

    def run(self, prep, opts, time_limit):
        import qpsolvers

        n = prep.n
        dense = self.backend == "dense"

        def mat(M):
            if M is None:
                return None
            return np.ascontiguousarray(M.toarray()) if dense else M

        P = prep.dense("P") if dense else prep.P
        if self.rows_for_bounds:
            G, h = prep.G_with_bounds()
            lb = ub = None
        else:
            G, h = prep.G, prep.h
            lb = prep.lb_full if prep.has_bounds else None
            ub = prep.ub_full if prep.has_bounds else None
        problem = qpsolvers.Problem(P, prep.q, mat(G), h, mat(prep.A), prep.b, lb, ub)
        t0 = time.perf_counter()
        sol = qpsolvers.solve_problem(problem, solver=self.qpsolvers_name, verbose=False, **opts)
        wall = time.perf_counter() - t0
        # qpsolvers times its wrapper in two parts with perf_counter: build_time
        # (its conversions, and the solver's constructor where the wrapper
        # builds one: QTQP, SIP) and solve_time (the solver's call).  Both are
        # reported, so setup + solve is the whole call, as qpbenchmark times it.
        if sol.solve_time is not None:
            solve_time = float(sol.solve_time)
            setup_time = float(sol.build_time) if sol.build_time is not None else 0.0
        else:
            solve_time, setup_time = wall, 0.0
        status, detail = ("solved", "found") if sol.found else ("numerical_error", "not found")
        if self.status_fn is not None:
            status, detail = self.status_fn(sol)
        x = _vec(sol.x, n) if sol.x is not None else None
        y = z = z_box = None
        mG = 0 if G is None else G.shape[0]
        zz = _zeros_if_empty(mG, sol.z)
        if zz is not None:
            if self.rows_for_bounds:
                z, z_box = prep.split_bound_duals(zz)
            else:
                z = zz
                z_box = _vec(sol.z_box, n) if prep.has_bounds else np.zeros(n)
        y = _zeros_if_empty(prep.n_eq, sol.y)
        if x is None:
            y = z = z_box = None
        iters = self.iter_fn(sol) if self.iter_fn is not None else None
        return Outcome(
            status=status,
            x=x,
            y=y,
            z=z,
            z_box=z_box,
            iterations=iters,
            setup_time=setup_time,
            solve_time=solve_time,
            wall_time=wall,
            clock="wall",
            message=f"{self.qpsolvers_name} via qpsolvers: {detail}",
        )


def _ecos_status(sol):
    flag = sol.extras.get("exitFlag") if isinstance(sol.extras, dict) else None
    table = {0: "solved", 1: "primal_infeasible", 2: "dual_infeasible", -1: "max_iterations",
             10: "numerical_error", 11: "primal_infeasible", 12: "dual_infeasible"}
    if flag is None:
        return ("solved", "found") if sol.found else ("numerical_error", "no exit flag")
    status = table.get(int(flag), "numerical_error")
    return status, f"exitFlag {flag} ({sol.extras.get('infostring', '')})"


def _cvxopt_status(sol):
    st = sol.extras.get("status") if isinstance(sol.extras, dict) else None
    if st == "optimal":
        return "solved", "status optimal"
    if st is None:
        return ("solved", "found") if sol.found else ("numerical_error", "no status")
    # cvxopt's qp reports 'unknown' for iteration limit and failure alike
    return "numerical_error", f"status {st}"


def _qtqp_status(sol):
    st = sol.extras.get("status") if isinstance(sol.extras, dict) else None
    if st is None:
        return "numerical_error", ("qpsolvers' qtqp wrapper ran no QTQP solve "
                                   "(it needs inequality constraints)")
    name = str(getattr(st, "name", st))
    table = {"SOLVED": "solved", "INFEASIBLE": "primal_infeasible",
             "UNBOUNDED": "dual_infeasible", "HIT_MAX_ITER": "max_iterations"}
    # ALMOST_SOLVED, FAILED, UNFINISHED -> numerical_error
    return table.get(name, "numerical_error"), f"status {name}"


def _sip_info(sol):
    ex = sol.extras if isinstance(sol.extras, dict) else {}
    return ex.get("sip_output")


def _sip_status(sol):
    info = _sip_info(sol)
    st = getattr(info, "exit_status", None)
    name = str(getattr(st, "name", st))
    table = {"SOLVED": "solved", "LOCALLY_INFEASIBLE": "primal_infeasible",
             "ITERATION_LIMIT": "max_iterations", "TIMEOUT": "time_limit"}
    # SUBOPTIMAL, line-search and factorisation failures -> numerical_error
    return table.get(name, "numerical_error"), f"exit_status {name}"


def _sip_iter(sol):
    info = _sip_info(sol)
    it = getattr(info, "num_iterations", None)
    return None if it is None else int(it)


def _qpax_status(sol):
    ex = sol.extras if isinstance(sol.extras, dict) else {}
    conv = bool(ex.get("info", {}).get("converged", sol.found))
    # qpax iterates until converged or max_iter: not converged = iteration limit
    return ("solved", "converged") if conv else ("max_iterations", "not converged")


def _qpax_iter(sol):
    ex = sol.extras if isinstance(sol.extras, dict) else {}
    it = ex.get("info", {}).get("iterations")
    try:
        return None if it is None else int(it)
    except (TypeError, ValueError):
        return None


def _jaxopt_status(sol):
    st = sol.extras.get("status") if isinstance(sol.extras, dict) else None
    table = {1: "solved", 2: "dual_infeasible", 3: "primal_infeasible", 0: "max_iterations"}
    names = {1: "SOLVED", 2: "DUAL_INFEASIBLE", 3: "PRIMAL_INFEASIBLE", 0: "UNSOLVED"}
    if st is None:
        return ("solved", "found") if sol.found else ("numerical_error", "no status")
    return table.get(int(st), "numerical_error"), f"status {names.get(int(st), st)}"


class ViaQpsolversJax(ViaQpsolvers):
    """JAX back ends: computed in float64 (``jax_enable_x64``), as every other
    solver here; JAX's default is float32, which qpbenchmark leaves as is.
    The first solve of a problem shape includes JIT compilation (use
    ``--repeat`` to time the compiled solver)."""

    def run(self, prep, opts, time_limit):
        import jax

        jax.config.update("jax_enable_x64", True)
        return super().run(prep, opts, time_limit)


def _extras_iter(*keys):
    def get(sol):
        ex = sol.extras if isinstance(sol.extras, dict) else {}
        for key in keys:
            if key in ex and ex[key] is not None:
                try:
                    return int(ex[key])
                except (TypeError, ValueError):
                    return None
        return None
    return get


def all_adapters() -> List[Adapter]:
    return [
        PIQP("sparse"),
        PIQP("dense"),
        ProxQP("dense"),
        ProxQP("sparse"),
        DAQP(),
        Quadprog(),
        QPALM(),
        HiGHS(),
        OSQP(),
        Clarabel(),
        SCS(),
        ViaQpsolvers("py-ecos", "ecos", "dense", ("ecos",), ("ecos",), True,
                     _ecos_status, _extras_iter("iter")),
        ViaQpsolvers("py-cvxopt", "cvxopt", "sparse", ("cvxopt",), ("cvxopt",), True,
                     _cvxopt_status, _extras_iter("iterations")),
        ViaQpsolvers("py-kvxopt", "kvxopt", "sparse", ("kvxopt",), ("kvxopt",), True,
                     _cvxopt_status, _extras_iter("iterations")),
        Qpmad(),
        ViaQpsolvers("py-qtqp", "qtqp", "sparse", ("qtqp",), ("qtqp",), True,
                     _qtqp_status, None),
        ViaQpsolvers("py-sip", "sip", "sparse", ("sip_qp_python",), ("sip_qp_python",), True,
                     _sip_status, _sip_iter),
        ViaQpsolversJax("py-qpax", "qpax", "dense", ("qpax", "jax"), ("qpax", "jax"), True,
                        _qpax_status, _qpax_iter),
        ViaQpsolversJax("py-jaxopt-osqp", "jaxopt_osqp", "dense", ("jaxopt", "jax"),
                        ("jaxopt", "jax"), True, _jaxopt_status, _extras_iter("iter_num")),
    ]


ADAPTERS: Dict[str, Adapter] = {a.name: a for a in all_adapters()}
