#!/bin/sh
# Reproduces reports/realtime: the controller tick in closed loop, per scenario × solver, at the
# mid profile with the unilateral (Coulomb) contact model, one run at a time on an otherwise idle
# machine, then the report (report.py, Python 3 standard library only).
#
#   sh reports/realtime/run.sh        # the runs missing from reports/realtime/summaries, then REPORT.md
#   RUNS=/somewhere sh reports/realtime/run.sh   # where the full time series go (default /tmp)
#
# Chapter 3 (wbc-qp controller, 8000 ticks): dr-ipm, active-set-dual, clarabel over the thesis's
# duration; admm, osqp and active-set-primal over the first 2000 ticks (they cannot keep 1 kHz:
# the report says so from those ticks). Chapter 4 (wbc-hqp, 16000 ticks): hqp-ns and the
# cascade over active-set-dual, dr-ipm and clarabel.
set -e
cd "$(dirname "$0")/../.."
cargo build --release --locked
BIN=./target/release/hqpbench
RUNS=${RUNS:-/tmp/hqpbench-realtime-runs}
OUT=reports/realtime/summaries
mkdir -p "$OUT"
run() { # scenario solver [extra sim arguments]
  sc=$1 solver=$2
  shift 2
  s=$OUT/$sc-$solver.json
  [ -s "$s" ] && [ -s "$OUT/$sc-$solver.ticks.json" ] && return 0
  echo "== $sc $solver $*"
  $BIN sim --scenario "$sc" --solver "$solver" --tol mid --no-plots --out "$RUNS/$sc-$solver" --json "$@" > "$s.tmp"
  mv "$s.tmp" "$s"
  # How many ticks exceed 250 µs, 500 µs and 1 ms (controller build + solve), from the run's
  # per-tick series.
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
           { t = $col["tick_time_us"]; n++; if (t > 250) a++; if (t > 500) b++; if (t > 1000) c++ }
           END { printf "{\"ticks\": %d, \"over_250us\": %d, \"over_500us\": %d, \"over_1ms\": %d}\n", n, a, b, c }' \
    "$RUNS/$sc-$solver/timeseries.csv" > "$OUT/$sc-$solver.ticks.json"
}
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4; do
  for solver in dr-ipm active-set-dual clarabel; do run "$sc" "$solver"; done
  for solver in admm osqp active-set-primal; do run "$sc" "$solver" --steps 2000; done
done
for sc in ch4-1 ch4-2 ch4-3 ch4-4; do
  for solver in hqp-ns active-set-dual dr-ipm clarabel; do run "$sc" "$solver"; done
done
python3 reports/realtime/report.py
