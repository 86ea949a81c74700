#!/usr/bin/env python3
"""hqpbench corpus as a qpbenchmark test set.

This file is a template: ``hqpbench corpus export --format qpbenchmark DIR
OUT`` copies it into OUT beside the export layout (OUT/manifest.json and
OUT/problems/*.npz, format ``hqpbench-peers/1``; see peers/README.md).
Run it with qpbenchmark's command line (the folder of ``--results-path`` must
exist; ``--author`` keeps the closing report from prompting)::

    qpbenchmark OUT/hqpbench_corpus.py --results-path OUT/results/hqpbench_corpus.csv \
        run --solver clarabel --settings high_accuracy --author hqpbench

or as a script, which creates OUT/results/ and writes OUT/results/<module>.csv::

    python OUT/hqpbench_corpus.py run --solver clarabel --author hqpbench

qpbenchmark loads a test set by importing the file as a module named after
the file (its folder is appended to sys.path) and taking the class named
``file_stem.title().replace("_", "")`` (``hqpbench_corpus.py`` →
``HqpbenchCorpus``).  This module binds its class under that name whatever
the file is called, so OUT may name it as it likes — but not after an
installed module (``qpbenchmark.py``, ``qpsolvers.py``, ``scipy.py`` ...).

Every exported problem is one qpbenchmark problem named by its manifest
``name``; an HQP's levels are separate problems.  As qpbenchmark's own
Maros–Meszaros loader does, rows of G with h = +inf are dropped, infinite
bounds are passed as ±inf, and empty G/A/bounds become None.  The problems are
yielded dense (``DENSE = True``, like qpbenchmark's "Maros-Meszaros dense"
set: every solver runs, sparse-only ones get sparse copies) — set
``DENSE = False`` for a sparse-only test set.
"""

import json
import os
from typing import Iterator, Optional

import numpy as np
import qpbenchmark
import scipy.sparse as spa
from qpbenchmark.benchmark import main

FORMAT = "hqpbench-peers/1"
DENSE = True
TIME_LIMIT_S = 1000.0  # qpbenchmark's runtime tolerance for Maros-Meszaros


def _csc(data, key: str) -> spa.csc_matrix:
    shape = tuple(int(s) for s in data[f"{key}_shape"])
    return spa.csc_matrix(
        (data[f"{key}_data"], data[f"{key}_indices"], data[f"{key}_indptr"]),
        shape=shape,
    )


def load_problem(path: str, name: str) -> qpbenchmark.Problem:
    """One exported .npz as a qpbenchmark Problem in qpsolvers' form."""
    with np.load(path, allow_pickle=False) as data:
        P, G, A = _csc(data, "P"), _csc(data, "G"), _csc(data, "A")
        q = np.array(data["q"], dtype=float)
        h = np.array(data["h"], dtype=float)
        b = np.array(data["b"], dtype=float)
        lb = np.array(data["lb"], dtype=float)
        ub = np.array(data["ub"], dtype=float)
    keep = np.flatnonzero(h < np.inf)
    G, h = G[keep], h[keep]
    G_opt: Optional[spa.csc_matrix] = spa.csc_matrix(G) if G.shape[0] else None
    A_opt: Optional[spa.csc_matrix] = A if A.shape[0] else None
    problem = qpbenchmark.Problem(
        P,
        q,
        G_opt,
        h if G_opt is not None else None,
        A_opt,
        b if A_opt is not None else None,
        lb if np.isfinite(lb).any() else None,
        ub if np.isfinite(ub).any() else None,
        name=name,
    )
    return problem.to_dense() if DENSE else problem


class HqpbenchTestSet(qpbenchmark.TestSet):
    """Problems exported from an hqpbench corpus (QPs and HQP levels)."""

    @property
    def description(self) -> str:
        return (
            "QPs and hierarchical-QP levels from humanoid whole-body control "
            "and walking planning, exported by hqpbench."
        )

    @property
    def title(self) -> str:
        return "hqpbench corpus"

    @property
    def sparse_only(self) -> bool:
        return not DENSE

    def define_tolerances(self) -> None:
        super().define_tolerances(runtime=TIME_LIMIT_S)

    def __init__(self):
        self.data_dir = os.path.dirname(os.path.abspath(__file__))
        with open(os.path.join(self.data_dir, "manifest.json")) as fh:
            manifest = json.load(fh)
        if manifest.get("format") != FORMAT:
            raise ValueError(
                f"{self.data_dir}/manifest.json: format {manifest.get('format')!r}, "
                f"expected {FORMAT!r}"
            )
        self.entries = list(manifest.get("problems", []))
        super().__init__()

    def __iter__(self) -> Iterator[qpbenchmark.Problem]:
        for entry in self.entries:
            path = os.path.join(self.data_dir, entry["file"])
            yield load_problem(path, entry["name"])


# qpbenchmark looks the class up by a name derived from the file name.
_CLASS_NAME = os.path.splitext(os.path.basename(__file__))[0].title().replace("_", "")
globals()[_CLASS_NAME] = HqpbenchTestSet


if __name__ == "__main__":
    _path = os.path.abspath(__file__)
    _stem = os.path.splitext(os.path.basename(_path))[0]
    _results = os.path.join(os.path.dirname(_path), "results")
    os.makedirs(_results, exist_ok=True)
    main(test_set_path=_path, results_path=os.path.join(_results, f"{_stem}.csv"))
