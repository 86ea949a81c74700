"""A built-in solver against a peer, interleaved problem by problem.

On a shared machine, two benchmark runs made minutes apart can differ by 1.5x or more, with nothing
changed on either side. So this script solves one problem with the peer and then with each build,
and only then moves to the next problem. Per problem, the problems' order is repeated ROUNDS times.

- The peer runs in-process through this harness's adapter. It is timed by its own clock,
  setup + solve, best of REPEAT fresh solves (`hqpbench_peers.cli.solve_one`, as `run_peers.py
  --repeat` does).
- Each build is the `corpus_solve` example of the solvers crate. It runs in its own process,
  best of REPEAT setup + solve by the suite's clock (`Runner`).

Each entry is the fastest of its rounds. The script prints the median over the problems, and the
median and geometric mean of the per-problem ratios to the peer. A solve that does not meet the
profile stops the script.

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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from hqpbench_peers.cli import solve_one  # noqa: E402
from hqpbench_peers.export_format import load_entry, read_manifest  # noqa: E402
from hqpbench_peers.problem import Prepared  # noqa: E402
from hqpbench_peers.solvers import ADAPTERS  # noqa: E402


def built_in(binary: str, solver: str, profile: str, repeat: int, path: str) -> float:
    """Best setup + solve (µs) of `corpus_solve` on one instance; raises unless it succeeded."""
    out = subprocess.run([binary, "--solvers", solver, "--tol", profile, "--repeat", str(repeat), path],
                         capture_output=True, text=True, check=False)
    words = out.stdout.split()
    try:
        ok = words[words.index("ok") + 1] == "true"
        micros = float(words[words.index("µs") - 1])
    except (ValueError, IndexError):
        raise SystemExit(f"{binary} on {path}: unreadable output\n{out.stdout}{out.stderr}")
    if not ok:
        raise SystemExit(f"{binary} on {path} did not meet the profile:\n{out.stdout}")
    return micros


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--export", required=True)
    ap.add_argument("--instances", required=True)
    ap.add_argument("--solver", default="active-set-dual")
    ap.add_argument("--peer", default="py-piqp")
    ap.add_argument("--profile", default="mid")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("builds", nargs="+")
    a = ap.parse_args(argv)
    adapter = ADAPTERS[a.peer]
    reason = adapter.unavailable()
    if reason:
        raise SystemExit(f"{a.peer} is not available: {reason}")
    times = collections.defaultdict(lambda: collections.defaultdict(list))
    entries = read_manifest(a.export)
    labels = [f"{i}:{b}" for i, b in enumerate(a.builds)]
    for _ in range(a.rounds):
        for e in entries:
            name = e["name"]
            out = solve_one(adapter, Prepared(load_entry(a.export, e)), a.profile, 10.0, a.repeat)
            if out.status != "solved":
                raise SystemExit(f"{a.peer} on {name}: {out.status} {out.message}")
            times[a.peer][name].append(1e6 * ((out.setup_time or 0.0) + (out.solve_time or 0.0)))
            for label, b in zip(labels, a.builds):
                path = os.path.join(a.instances, name + ".json")
                times[label][name].append(built_in(b, a.solver, a.profile, a.repeat, path))
    peer = {n: min(v) for n, v in times[a.peer].items()}
    print(f"{len(peer)} problems, {a.profile} profile, best of {a.rounds} rounds x {a.repeat} solves")
    for label in [a.peer] + labels:
        best = {n: min(v) for n, v in times[label].items()}
        ratios = [best[n] / peer[n] for n in best]
        print(f"{label:40s} median {statistics.median(best.values()):8.1f} µs;"
              f" per-problem ratio to {a.peer}: median {statistics.median(ratios):.3f},"
              f" geometric mean {statistics.geometric_mean(ratios):.3f};"
              f" faster on {sum(1 for r in ratios if r < 1)}/{len(ratios)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
