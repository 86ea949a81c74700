"""Reader and writer of the ``hqpbench-peers/1`` export folder.

Layout::

    DIR/manifest.json
    DIR/problems/<name>.npz   (uncompressed numpy archive)

Each archive holds ``q, h, b, lb, ub`` (float64 vectors) and, for each of the
matrices ``P, G, A``, the four arrays ``M_shape`` (int64, [nrows, ncols]),
``M_indptr`` (int64 CSC column pointers), ``M_indices`` (int64 row indices)
and ``M_data`` (float64).  The problem is the qpsolvers standard form::

    minimise ½xᵀPx + qᵀx  s.t.  Gx ≤ h,  Ax = b,  lb ≤ x ≤ ub

with P stored whole (both triangles); h may hold +inf (a row that never
binds), lb may hold -inf and ub +inf.  G or A may have zero rows.

The Rust program writes this format (``hqpbench corpus export``); this module
is the Python side: the harness reads it, and the tests write tiny problems
with it so they need no Rust.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List, Optional

import numpy as np
import scipy.sparse as spa

from . import FORMAT

MATRICES = ("P", "G", "A")
VECTORS = ("q", "h", "b", "lb", "ub")


@dataclass
class ExportedProblem:
    """One exported QP, matrices as scipy CSC, vectors as float64 arrays."""

    name: str
    P: spa.csc_matrix
    q: np.ndarray
    G: spa.csc_matrix
    h: np.ndarray
    A: spa.csc_matrix
    b: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    family: str = ""
    klass: str = ""
    hqp: Optional[Dict[str, Any]] = None
    meta: Dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.q.shape[0])

    @property
    def n_eq(self) -> int:
        return int(self.A.shape[0])

    @property
    def n_ineq(self) -> int:
        return int(self.G.shape[0])

    def check(self) -> None:
        """Raise ValueError if the dimensions do not agree."""
        n = self.n
        if self.P.shape != (n, n):
            raise ValueError(f"{self.name}: P is {self.P.shape}, expected ({n}, {n})")
        if self.G.shape[1] != n or self.h.shape != (self.G.shape[0],):
            raise ValueError(f"{self.name}: G {self.G.shape} / h {self.h.shape} do not fit n={n}")
        if self.A.shape[1] != n or self.b.shape != (self.A.shape[0],):
            raise ValueError(f"{self.name}: A {self.A.shape} / b {self.b.shape} do not fit n={n}")
        if self.lb.shape != (n,) or self.ub.shape != (n,):
            raise ValueError(f"{self.name}: lb {self.lb.shape} / ub {self.ub.shape} do not fit n={n}")


def _csc(M, nrows: int, ncols: int) -> spa.csc_matrix:
    if M is None:
        return spa.csc_matrix((nrows, ncols))
    if spa.issparse(M):
        out = spa.csc_matrix(M, dtype=np.float64)
    else:
        out = spa.csc_matrix(np.asarray(M, dtype=np.float64).reshape(nrows, ncols))
    out.sort_indices()
    return out


def make_problem(name: str, P, q, G=None, h=None, A=None, b=None, lb=None, ub=None,
                 family: str = "", klass: str = "", hqp=None) -> ExportedProblem:
    """Build an ExportedProblem from dense or sparse pieces (None = empty)."""
    q = np.asarray(q, dtype=np.float64).ravel()
    n = q.shape[0]
    h = np.zeros(0) if h is None else np.asarray(h, dtype=np.float64).ravel()
    b = np.zeros(0) if b is None else np.asarray(b, dtype=np.float64).ravel()
    lb = np.full(n, -np.inf) if lb is None else np.asarray(lb, dtype=np.float64).ravel()
    ub = np.full(n, np.inf) if ub is None else np.asarray(ub, dtype=np.float64).ravel()
    prob = ExportedProblem(
        name=name,
        P=_csc(P, n, n),
        q=q,
        G=_csc(G, h.shape[0], n),
        h=h,
        A=_csc(A, b.shape[0], n),
        b=b,
        lb=lb,
        ub=ub,
        family=family,
        klass=klass,
        hqp=hqp,
    )
    prob.check()
    return prob


def save_npz(path: str, prob: ExportedProblem) -> None:
    """Write one problem archive (uncompressed)."""
    arrays: Dict[str, np.ndarray] = {}
    for key in VECTORS:
        arrays[key] = np.asarray(getattr(prob, key), dtype=np.float64)
    for key in MATRICES:
        M = spa.csc_matrix(getattr(prob, key))
        arrays[f"{key}_shape"] = np.asarray(M.shape, dtype=np.int64)
        arrays[f"{key}_indptr"] = np.asarray(M.indptr, dtype=np.int64)
        arrays[f"{key}_indices"] = np.asarray(M.indices, dtype=np.int64)
        arrays[f"{key}_data"] = np.asarray(M.data, dtype=np.float64)
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


def load_npz(path: str, name: str = "") -> ExportedProblem:
    """Read one problem archive."""
    with np.load(path, allow_pickle=False) as data:
        vec = {key: np.array(data[key], dtype=np.float64).ravel() for key in VECTORS}
        mats = {}
        for key in MATRICES:
            shape = tuple(int(s) for s in data[f"{key}_shape"])
            mats[key] = spa.csc_matrix(
                (
                    np.array(data[f"{key}_data"], dtype=np.float64),
                    np.array(data[f"{key}_indices"], dtype=np.int64),
                    np.array(data[f"{key}_indptr"], dtype=np.int64),
                ),
                shape=shape,
            )
    prob = ExportedProblem(name=name or os.path.splitext(os.path.basename(path))[0],
                           **mats, **vec)
    prob.check()
    return prob


def write_export(directory: str, problems: List[ExportedProblem]) -> str:
    """Write a whole export folder (manifest + archives); returns the manifest path."""
    os.makedirs(os.path.join(directory, "problems"), exist_ok=True)
    entries = []
    for prob in problems:
        rel = f"problems/{prob.name}.npz"
        save_npz(os.path.join(directory, rel), prob)
        entries.append({
            "name": prob.name,
            "file": rel,
            "family": prob.family,
            "class": prob.klass,
            "hqp": prob.hqp,
            "n": prob.n,
            "n_eq": prob.n_eq,
            "n_ineq": prob.n_ineq,
        })
    manifest = os.path.join(directory, "manifest.json")
    with open(manifest, "w") as fh:
        json.dump({"format": FORMAT, "problems": entries}, fh, indent=1)
        fh.write("\n")
    return manifest


def read_manifest(directory: str) -> List[Dict[str, Any]]:
    """Entries of DIR/manifest.json, after checking the format tag."""
    with open(os.path.join(directory, "manifest.json")) as fh:
        manifest = json.load(fh)
    fmt = manifest.get("format")
    if fmt != FORMAT:
        raise ValueError(f"{directory}/manifest.json: format {fmt!r}, expected {FORMAT!r}")
    return list(manifest.get("problems", []))


def load_entry(directory: str, entry: Dict[str, Any]) -> ExportedProblem:
    """Load the problem a manifest entry names, and check it against the entry."""
    prob = load_npz(os.path.join(directory, entry["file"]), name=entry["name"])
    prob.family = entry.get("family", "") or ""
    prob.klass = entry.get("class", "") or ""
    prob.hqp = entry.get("hqp")
    for key in ("n", "n_eq", "n_ineq"):
        if key in entry and int(entry[key]) != getattr(prob, key):
            raise ValueError(
                f"{entry['file']}: {key} = {getattr(prob, key)} but the manifest says {entry[key]}"
            )
    return prob


def iter_export(directory: str) -> Iterator[ExportedProblem]:
    for entry in read_manifest(directory):
        yield load_entry(directory, entry)
