"""What every back end needs from an exported problem, prepared once.

Preparation happens before any clock starts:

- rows of G with h = +inf are dropped (they can never bind; their multiplier
  is reported as 0);
- an empty G or A becomes None;
- bounds: ``lb``/``ub`` keep their infinite entries for the back ends that take
  infinite bounds natively (PIQP, ProxQP, OSQP, QPALM, HiGHS, DAQP, SCS's box
  cone, qpmad).  For the back ends that only take linear rows (quadprog,
  Clarabel, ECOS, CVXOPT, KVXOPT, QTQP, SIP) the *finite* bounds become rows
  ``x_i ≤ ub_i`` and ``-x_i ≤ -lb_i`` appended to G, and their multipliers
  are folded back into ``z_box = z_ub - z_lb`` (qpsolvers' convention: z_box
  negative at an active lower bound, positive at an active upper bound).
  qpsolvers itself appends *every* bound as a row, infinite ones included
  (``linear_from_box_inequalities``); rows with an infinite right-hand side
  are useless at best and break some solvers, so they are left out here.
"""

from __future__ import annotations

from typing import Optional, Tuple

import numpy as np
import scipy.sparse as spa

from .export_format import ExportedProblem


class Prepared:
    """An exported problem in the shapes the adapters use."""

    def __init__(self, prob: ExportedProblem):
        self.name = prob.name
        self.n = prob.n
        self.n_eq = prob.n_eq
        self.n_ineq = prob.n_ineq
        n = self.n
        self.P = spa.csc_matrix(prob.P)
        self.P.sort_indices()
        self.q = np.ascontiguousarray(prob.q, dtype=np.float64)

        h = np.asarray(prob.h, dtype=np.float64)
        keep = np.flatnonzero(~(h == np.inf))
        self.keep_rows = keep
        if keep.size > 0:
            self.G: Optional[spa.csc_matrix] = spa.csc_matrix(prob.G[keep, :])
            self.G.sort_indices()
            self.h: Optional[np.ndarray] = np.ascontiguousarray(h[keep])
        else:
            self.G = None
            self.h = None

        if prob.n_eq > 0:
            self.A: Optional[spa.csc_matrix] = spa.csc_matrix(prob.A)
            self.A.sort_indices()
            self.b: Optional[np.ndarray] = np.ascontiguousarray(prob.b, dtype=np.float64)
        else:
            self.A = None
            self.b = None

        lb = np.asarray(prob.lb, dtype=np.float64)
        ub = np.asarray(prob.ub, dtype=np.float64)
        self.lb_finite = np.flatnonzero(np.isfinite(lb))
        self.ub_finite = np.flatnonzero(np.isfinite(ub))
        self.has_bounds = bool(self.lb_finite.size or self.ub_finite.size)
        self.lb_full = lb
        self.ub_full = ub
        # None when every entry is infinite, as qpsolvers expects.
        self.lb: Optional[np.ndarray] = np.ascontiguousarray(lb) if self.lb_finite.size else None
        self.ub: Optional[np.ndarray] = np.ascontiguousarray(ub) if self.ub_finite.size else None
        self._dense = {}
        self._rows = None

    # --- dense copies (made once, outside the clocks) -------------------
    def dense(self, key: str) -> Optional[np.ndarray]:
        if key not in self._dense:
            M = getattr(self, key)
            self._dense[key] = None if M is None else np.ascontiguousarray(M.toarray())
        return self._dense[key]

    @property
    def P_triu(self) -> spa.csc_matrix:
        if "P_triu" not in self._dense:
            T = spa.triu(self.P, format="csc")
            T.sort_indices()
            self._dense["P_triu"] = T
        return self._dense["P_triu"]

    # --- finite bounds as rows -----------------------------------------
    def bound_rows(self) -> Tuple[Optional[spa.csc_matrix], Optional[np.ndarray]]:
        """Rows ``E x ≤ e`` for the finite bounds: upper bounds first, then lower."""
        if self._rows is None:
            n = self.n
            iu, il = self.ub_finite, self.lb_finite
            m = iu.size + il.size
            if m == 0:
                self._rows = (None, None)
            else:
                rows = np.arange(m)
                cols = np.concatenate([iu, il])
                vals = np.concatenate([np.ones(iu.size), -np.ones(il.size)])
                E = spa.csc_matrix((vals, (rows, cols)), shape=(m, n))
                E.sort_indices()
                e = np.concatenate([self.ub_full[iu], -self.lb_full[il]])
                self._rows = (E, e)
        return self._rows

    def G_with_bounds(self) -> Tuple[Optional[spa.csc_matrix], Optional[np.ndarray]]:
        """[G; E] and [h; e]: the kept inequality rows, then the finite-bound rows."""
        E, e = self.bound_rows()
        if E is None:
            return self.G, self.h
        if self.G is None:
            return E, e
        GE = spa.vstack([self.G, E], format="csc")
        GE.sort_indices()
        return GE, np.concatenate([self.h, e])

    def split_bound_duals(self, z_rows: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """Split multipliers of [G; E] rows into (z for kept G rows, z_box)."""
        z_rows = np.asarray(z_rows, dtype=np.float64)
        m = 0 if self.G is None else self.G.shape[0]
        z = z_rows[:m]
        z_box = np.zeros(self.n)
        iu, il = self.ub_finite, self.lb_finite
        rest = z_rows[m:]
        if iu.size:
            z_box[iu] += rest[: iu.size]
        if il.size:
            z_box[il] -= rest[iu.size: iu.size + il.size]
        return z, z_box

    # --- back to the exported shapes ------------------------------------
    def full_z(self, z_kept: Optional[np.ndarray]) -> np.ndarray:
        """Multipliers for ALL exported G rows: 0 for the dropped +inf rows."""
        out = np.zeros(self.n_ineq)
        if z_kept is not None and self.keep_rows.size:
            out[self.keep_rows] = np.asarray(z_kept, dtype=np.float64).ravel()
        return out
