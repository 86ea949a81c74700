#!/bin/sh
# Reproduces reports/sim: every scenario × solver × contact model at the thesis's durations
# (ch. 3: 8000 steps, ch. 4: 16000 steps of 1 ms; a run stops when the robot falls), one run at a
# time, then the plots and series of the runs shown, then the table (table.py, Python 3 standard
# library only).
#
#   sh reports/sim/run.sh            # all runs missing from reports/sim/summaries, then the table
#   RUNS=/somewhere sh reports/sim/run.sh   # where the full-resolution runs go (default /tmp)
set -e
cd "$(dirname "$0")/../.."
cargo build --release
BIN=./target/release/hqpbench
RUNS=${RUNS:-/tmp/hqpbench-sim-runs}
mkdir -p reports/sim/summaries
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4 ch4-1 ch4-2 ch4-3 ch4-4; do
  for solver in $($BIN solvers --list | tr , ' '); do
    for cm in unilateral bilateral; do
      s=reports/sim/summaries/$sc-$solver-$cm.json
      [ -s "$s" ] && continue
      echo "== $sc $solver $cm"
      $BIN sim --scenario "$sc" --solver "$solver" --contact-model "$cm" --out "$RUNS/$sc/$solver-$cm" --json > "$s.tmp"
      mv "$s.tmp" "$s"
    done
  done
done
# Plots and time series (every 40th tick) of dr-ipm's runs, the ones the report shows.
rm -rf reports/sim/plots reports/sim/series
mkdir -p reports/sim/plots reports/sim/series
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4 ch4-1 ch4-2 ch4-3 ch4-4; do
  for cm in unilateral bilateral; do
    d=$RUNS/$sc/dr-ipm-$cm
    [ -s "$d/timeseries.csv" ] || continue
    for svg in "$d"/*.svg; do
      [ -e "$svg" ] && cp "$svg" "reports/sim/plots/$sc-dr-ipm-$cm-$(basename "$svg")"
    done
    awk -F, 'NR == 1 || $1 % 40 == 0' "$d/timeseries.csv" > "reports/sim/series/$sc-dr-ipm-$cm.csv"
  done
done
python3 reports/sim/table.py
