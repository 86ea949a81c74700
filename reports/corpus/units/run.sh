#!/bin/bash
# Reproduces reports/corpus/units: the seeded wbc-qp corpus of the main job
# (reports/corpus/instances/wbc-qp) with its objective multiplied by 1e-3 and by 1e-6
# (`hqpbench corpus rescale`: the same minimisers; multipliers, dual residuals and gaps scaled),
# benchmarked as the main job benchmarks it (every built-in solver, the peers of PEERS_CORPUS,
# high and mid, a 2 s limit), then the table (table.py) beside the unscaled run of
# reports/corpus/wbc-qp. About 15 minutes on two cores.
set -e
cd "$(dirname "$0")/../../.."
cargo build --release --locked
B=./target/release/hqpbench
PEERS=${PEERS_CORPUS:-piqp,daqp,quadprog,osqp,clarabel,highs,qpalm}
solvers=$($B solvers --list)
for f in 1e-3 1e-6; do
  src=target/units/wbc-qp-$f
  out=reports/corpus/units/wbc-qp-$f
  rm -rf "$src"
  $B corpus rescale --cost "$f" reports/corpus/instances/wbc-qp --out "$src"
  $B bench --corpus "$src" --solvers "$solvers" --tol high,mid --time-limit 2 --out "$out" --fresh
  if sh peers/setup.sh; then
    dir=target/peers/units-$f
    rm -rf "$dir"
    $B peers export --corpus "$src" "$dir"
    peers/.venv/bin/python peers/run_peers.py "$dir" --solvers "$PEERS" --profiles high,mid \
      --time-limit 2 --out "$dir.jsonl" --fresh 2> "$dir.log"
    $B peers judge "$dir.jsonl" --export "$dir" --out "$out"
  fi
done
python3 reports/corpus/units/table.py
