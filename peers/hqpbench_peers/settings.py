"""Solver settings for the four tolerance profiles, as qpbenchmark sets them.

Replicated from qpbenchmark 2.7.1 (``qpbenchmark/solver_settings.py``,
``SolverSettings.set_eps_abs / set_eps_rel / set_time_limit``, and
``qpbenchmark/test_set.py``, ``TestSet.define_solver_settings``), so that the
harness does not import qpbenchmark at run time.  Keys are qpsolvers' solver
names; values are the solvers' own option names (qpsolvers forwards them
unchanged).

- ``high`` / ``mid`` / ``low``: every absolute tolerance qpbenchmark knows for
  the solver set to 1e-9 / 1e-6 / 1e-3, every relative one to 0, and
  ``check_duality_gap = True`` for PIQP and ProxQP.
- ``default``: the solver's own defaults (only the time limit is set).

The time limit goes where qpbenchmark puts it (HiGHS, OSQP, QPALM, SCS, SIP)
and, beyond qpbenchmark, to Clarabel, whose ``time_limit`` setting qpbenchmark
2.7.1 leaves unset.  Solvers qpbenchmark has no settings for (qpmad, QTQP) run
at their defaults at every profile.
"""

from typing import Any, Dict

QPBENCHMARK_VERSION = "2.7.1"

PROFILES = ("high", "mid", "low", "default")

# qpbenchmark's names for the profiles (its "settings" column).
QPBENCHMARK_PROFILE = {
    "high": "high_accuracy",
    "mid": "mid_accuracy",
    "low": "low_accuracy",
    "default": "default",
}

EPS_ABS = {"high": 1e-9, "mid": 1e-6, "low": 1e-3}


def _eps_abs(e: float) -> Dict[str, Dict[str, Any]]:
    return {
        "clarabel": {"tol_feas": e, "tol_gap_abs": e},
        "cvxopt": {"feastol": e},
        "daqp": {"dual_tol": e, "primal_tol": e},
        "ecos": {"feastol": e},
        "highs": {"dual_feasibility_tolerance": e, "primal_feasibility_tolerance": e},
        "jaxopt_osqp": {"tol": e},
        "kvxopt": {"feastol": e},
        "osqp": {"eps_abs": e},
        "piqp": {"eps_abs": e, "eps_duality_gap_abs": e},
        "proxqp": {"eps_abs": e, "eps_duality_gap_abs": e},
        "qpalm": {"eps_abs": e},
        # qpbenchmark notes that qpax checks KKT residuals
        "qpax": {"solver_tol": e},
        "scs": {"eps_abs": e},
        "sip": {"eps_abs": e},
    }


def _eps_rel(e: float) -> Dict[str, Dict[str, Any]]:
    return {
        "clarabel": {"tol_gap_rel": e},
        "osqp": {"eps_rel": e},
        "piqp": {"eps_duality_gap_rel": e, "eps_rel": e},
        "proxqp": {"eps_duality_gap_rel": e, "eps_rel": e},
        "qpalm": {"eps_rel": e},
        "scs": {"eps_rel": e},
        "sip": {"eps_rel": e},
    }


def _time_limit(t: float) -> Dict[str, Dict[str, Any]]:
    return {
        "highs": {"time_limit": t},
        "osqp": {"time_limit": t},
        "qpalm": {"time_limit": t},
        "scs": {"time_limit_secs": t},
        "sip": {"time_limit": t},
        # not in qpbenchmark 2.7.1:
        "clarabel": {"time_limit": t},
    }


def solver_settings(solver: str, profile: str, time_limit: float) -> Dict[str, Any]:
    """Options for qpsolvers solver name ``solver`` at ``profile``."""
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r} (expected one of {', '.join(PROFILES)})")
    out: Dict[str, Any] = {}
    if profile != "default":
        out.update(_eps_abs(EPS_ABS[profile]).get(solver, {}))
        out.update(_eps_rel(0.0).get(solver, {}))
        if solver in ("piqp", "proxqp"):
            out["check_duality_gap"] = True
    if time_limit is not None:
        out.update(_time_limit(float(time_limit)).get(solver, {}))
    return out
