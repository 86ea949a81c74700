"""How far each equality task of a wbc-qp corpus is from being consistent, instance by instance.

For every instance and every equality block named in its `properties` (dynamics, contact
acceleration, momentum, posture, in row order), the block's rows M (on the task variables, the
first `cols` columns: the elastic slacks left out) and right-hand side b: the part of b outside
the range of M, ‖b − Q Qᵀb‖₂ with Q an orthonormal basis of that range (singular values above
`rows · ε · σ_max`, NumPy's rank rule, as the properties' rank). A block whose rows are rank
deficient (the thesis form's redundant contact points: 24 rows of rank 12) holds exactly only when
this is zero; otherwise the elastic slacks must absorb it, at the cost γ per unit, and a solver's
duality gap sees yᵀ(Ax − b) with |y| up to γ on those rows.

    peers/.venv/bin/python peers/inconsistency.py CORPUS_DIR [--block contact-acceleration]
        [--results BENCH_DIR/results.csv --solver dr-ipm --profile mid] [--write-consistent DIR]

With `--results` (a `hqpbench bench` run over the corpus), each line also says whether the solver
succeeded there. With `--write-consistent DIR`, each instance is also written as
DIR/instances/NAME.consistent.json with the block's right-hand side replaced by its projection
Q Qᵀb on the rows' range (the defect removed, nothing else changed): a diagnostic copy for
`corpus_solve`. It keeps the original's checksum, so hqpbench's corpus loader refuses it as
modified. On ch3-1's t002700 and t002800 (defects 2.3e-9 and 3.6e-9) dr-ipm fails the originals at
mid and solves the copies in 19 and 21 iterations.
Needs numpy and scipy (the peers venv has both).
"""
from __future__ import annotations

import argparse
import csv
import glob
import json
import os
import sys

import numpy as np
import scipy.sparse as sp


def blocks(instance: dict):
    """(name, first row, rows, cols) of each equality block, from the instance's properties."""
    row = 0
    for p in instance.get("properties") or []:
        yield p["name"], row, p["rows"], p["cols"]
        row += p["rows"]


def projection(a: np.ndarray, b: np.ndarray) -> tuple[int, np.ndarray]:
    """(rank, Q Qᵀb): the rank of the rows `a` and the projection of `b` on their range."""
    if a.size == 0:
        return 0, np.zeros_like(b)
    u, s, _ = np.linalg.svd(a, full_matrices=False)
    tol = max(a.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    rank = int((s > tol).sum())
    q = u[:, :rank]
    return rank, q @ (q.T @ b)


def inconsistency(a: np.ndarray, b: np.ndarray) -> tuple[int, float]:
    """(rank, ‖b − proj_range(a) b‖₂) of the rows `a` with right-hand side `b`."""
    rank, p = projection(a, b)
    return rank, float(np.linalg.norm(b - p))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("corpus", help="a corpus directory (with instances/) of wbc-qp instances")
    ap.add_argument("--block", default="contact-acceleration",
                    help="the block to report (default: contact-acceleration)")
    ap.add_argument("--results", help="results.csv of a hqpbench bench run over the corpus")
    ap.add_argument("--solver", default="dr-ipm")
    ap.add_argument("--profile", default="mid")
    ap.add_argument("--write-consistent", metavar="DIR",
                    help="also write each instance with the block's right-hand side projected on its range")
    a = ap.parse_args(argv)
    out_dir = os.path.join(a.write_consistent, "instances") if a.write_consistent else None
    if out_dir:
        os.makedirs(out_dir, exist_ok=True)
    success = {}
    if a.results:
        with open(a.results, newline="") as f:
            for r in csv.DictReader(f):
                if r["solver"] == a.solver and r["profile"] == a.profile:
                    success[r["problem"]] = r["success"] == "true"
    files = sorted(glob.glob(os.path.join(a.corpus, "instances", "*.json")))
    if not files:
        raise SystemExit(f"no instances under {a.corpus}/instances")
    print(f"{'instance':44s} {'rows':>4s} {'rank':>4s} {'inconsistency':>13s}"
          + (f"  {a.solver} at {a.profile}" if a.results else ""))
    for path in files:
        try:
            with open(path) as f:
                doc = json.load(f)
            inst = doc["instance"]
            qp = inst["problem"].get("qp")
            if qp is None:
                continue
            m = qp["a"]
            a_full = sp.csc_matrix((m["values"], m["row_idx"], m["col_ptr"]),
                                   shape=(m["nrows"], m["ncols"])).toarray()
            b_full = np.asarray(qp["b"], dtype=float)
        except (OSError, ValueError, KeyError, TypeError) as exn:
            raise SystemExit(f"{path}: not a readable corpus instance ({type(exn).__name__}: {exn})")
        for name, first, rows, cols in blocks(inst):
            if name != a.block:
                continue
            if first + rows > a_full.shape[0] or cols > a_full.shape[1]:
                raise SystemExit(f"{path}: block {name} does not fit the equality rows")
            block, rhs = a_full[first:first + rows, :cols], b_full[first:first + rows]
            rank, dist = inconsistency(block, rhs)
            if out_dir:
                b_full[first:first + rows] = projection(block, rhs)[1]
                qp["b"] = b_full.tolist()
                name = os.path.basename(path)[:-len(".json")] + ".consistent.json"
                with open(os.path.join(out_dir, name), "w") as f:
                    json.dump(doc, f)
            verdict = ""
            if a.results:
                s = success.get(inst["id"])
                verdict = "  " + ("-" if s is None else "solved" if s else "FAILED")
            print(f"{inst['id']:44s} {rows:4d} {rank:4d} {dist:13.2e}{verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
