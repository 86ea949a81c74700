"""Built-in solvers against a peer, interleaved problem by problem.

On a shared machine, two benchmark runs made minutes apart can differ by 1.5x or more, with nothing
changed on either side. So this script solves one problem with the peer and then with each build,
and only then moves to the next problem. Per problem, the problems' order is repeated ROUNDS times.

- The peer runs in-process through this harness's adapter. It is timed by its own clock,
  setup + solve, best of REPEAT fresh solves (`hqpbench_peers.cli.solve_one`, as `run_peers.py
  --repeat` does).
- Each build is the `corpus_solve` example of the solvers crate. It runs in its own process,
  best of REPEAT setup + solve by the suite's clock (`Runner`).
- Both under the suite's allocator policy (`hqpbench_peers/allocator.py`, solvers/src/memory.rs):
  freed memory stays with the process; `HQPBENCH_ALLOCATOR=default` keeps glibc's in both.

Each entry is the fastest of its rounds. The script prints the median over the problems, and the
median and geometric mean of the per-problem ratios to the peer. A problem that the peer or a build
does not solve is left out of the comparison and named.

HQPs (an export whose manifest groups level QPs under an HQP id, as `hqpbench peers export` writes
for wbc-hqp and plan-hqp): the peer solves each exported level QP (the earlier levels held at the
reference cascade's point) and its time is the sum over the levels of each level's best of REPEAT;
it has solved the HQP when its status is `solved` on every level. A build runs its whole cascade
(`corpus_solve` on the HQP's JSON file; the solver may be a cascade's level solver or an HQP method
such as `hqp-ns`), best of REPEAT, and has solved it when its status is `solved`.

Verdicts: on a QP a build has solved the problem when `corpus_solve` says `ok true` (the suite's
metrics within the profile), the peer when its own status is `solved`; on an HQP both are statuses.
The suite's judgement of the peers' points, and of lexicographic optimality, is `hqpbench bench`'s
and `hqpbench peers judge`'s (the corpus report); this script only times.

    cargo build --release -p hqp-solvers --example corpus_solve
    peers/.venv/bin/python peers/side_by_side.py --export target/peers/corpus-wbc-qp \\
        --instances reports/corpus/instances/wbc-qp/instances --solver active-set-dual \\
        --peer py-piqp --profile mid --rounds 3 target/release/examples/corpus_solve [OTHER_BUILD ...]

`--export` is the npz export of the same instances (`hqpbench peers export`). The instances' JSON
files are named by the export's problem names.
"""
from __future__ import annotations

import argparse
import collections
import os
import statistics
import subprocess
import sys
from typing import Any, Dict, List, Optional

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from hqpbench_peers.allocator import hold_freed_memory  # noqa: E402
from hqpbench_peers.cli import solve_one  # noqa: E402
from hqpbench_peers.export_format import load_entry, read_manifest  # noqa: E402
from hqpbench_peers.problem import Prepared  # noqa: E402
from hqpbench_peers.solvers import ADAPTERS  # noqa: E402


def built_in(binary: str, solver: str, profile: str, repeat: int, path: str) -> Optional[float]:
    """Best setup + solve (µs) of `corpus_solve` on one instance; None unless it succeeded (a QP:
    the profile met; an HQP: status `solved`)."""
    out = subprocess.run([binary, "--solvers", solver, "--tol", profile, "--repeat", str(repeat), path],
                         capture_output=True, text=True, check=False)
    words = out.stdout.split()
    try:
        micros = float(words[words.index("µs") - 1])
        ok = words[words.index("ok") + 1] == "true" if "ok" in words else words[2] == "solved"
    except (ValueError, IndexError):
        raise SystemExit(f"{binary} on {path}: unreadable output\n{out.stdout}{out.stderr}")
    return micros if ok else None


def problems(entries: List[Dict[str, Any]]) -> Dict[str, List[Dict[str, Any]]]:
    """The export's problems by name: a QP's one entry, or an HQP's level entries in order."""
    out: Dict[str, List[Dict[str, Any]]] = {}
    for e in entries:
        h = e.get("hqp")
        out.setdefault(h["id"] if h else e["name"], []).append(e)
    for levels in out.values():
        levels.sort(key=lambda e: e["hqp"]["level"] if e.get("hqp") else 0)
    return out


def peer_time(adapter, export: str, levels: List[Dict[str, Any]], profile: str,
              repeat: int) -> Optional[float]:
    """The peer's setup + solve (µs) summed over a problem's level QPs (one for a QP), each the
    best of `repeat`; None unless every level is solved."""
    total = 0.0
    for e in levels:
        out = solve_one(adapter, Prepared(load_entry(export, e)), profile, 10.0, repeat)
        if out.status != "solved":
            return None
        total += 1e6 * ((out.setup_time or 0.0) + (out.solve_time or 0.0))
    return total


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--export", required=True)
    ap.add_argument("--instances", required=True)
    ap.add_argument("--solver", default="active-set-dual",
                    help="the built-in solver, or several separated by commas (each build runs each)")
    ap.add_argument("--peer", default="py-piqp")
    ap.add_argument("--profile", default="mid")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("builds", nargs="+")
    a = ap.parse_args(argv)
    # The peer in this process and the builds (which set it themselves) under one policy.
    print(f"allocator: {hold_freed_memory()}", file=sys.stderr)
    adapter = ADAPTERS[a.peer]
    reason = adapter.unavailable()
    if reason:
        raise SystemExit(f"{a.peer} is not available: {reason}")
    times = collections.defaultdict(lambda: collections.defaultdict(list))
    failed = collections.defaultdict(set)
    by_name = problems(read_manifest(a.export))
    runs = [(f"{i}:{solver}:{b}", b, solver) for i, b in enumerate(a.builds)
            for solver in a.solver.split(",")]
    labels = [label for label, _, _ in runs]
    for _ in range(a.rounds):
        for name, levels in by_name.items():
            t = peer_time(adapter, a.export, levels, a.profile, a.repeat)
            if t is None:
                failed[a.peer].add(name)
            else:
                times[a.peer][name].append(t)
            for label, b, solver in runs:
                t = built_in(b, solver, a.profile, a.repeat, os.path.join(a.instances, name + ".json"))
                if t is None:
                    failed[label].add(name)
                else:
                    times[label][name].append(t)
    left_out = set().union(*failed.values()) if failed else set()
    kept = [n for n in by_name if n not in left_out]
    kind = "HQPs (peer: summed over the levels)" if any(len(v) > 1 for v in by_name.values()) \
        else "problems"
    print(f"{len(kept)} {kind}, {a.profile} profile, best of {a.rounds} rounds x {a.repeat} solves")
    for label in [a.peer] + labels:
        if failed[label]:
            print(f"  {label} did not solve (left out): {' '.join(sorted(failed[label]))}")
    if not kept:
        return 1
    peer = {n: min(times[a.peer][n]) for n in kept}
    for label in [a.peer] + labels:
        best = {n: min(times[label][n]) for n in kept}
        ratios = [best[n] / peer[n] for n in kept]
        print(f"{label:40s} median {statistics.median(best.values()):8.1f} µs;"
              f" per-problem ratio to {a.peer}: median {statistics.median(ratios):.3f},"
              f" geometric mean {statistics.geometric_mean(ratios):.3f};"
              f" faster on {sum(1 for r in ratios if r < 1)}/{len(ratios)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
