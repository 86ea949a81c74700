#!/bin/sh
# Reproduces reports/sim: every scenario × method × contact model, then the plots and series of
# dr-ipm's runs, then the table (table.py, Python 3 standard library only). About 15 minutes on
# two cores (target: under 45), resumable: a run whose summary exists is not run again.
#
# - The methods that keep up with the closed loop (dr-ipm, active-set-dual, clarabel, and hqp-ns
#   on the chapter 4 hierarchies) run for the thesis's durations (ch. 3: 8 s, ch. 4: 16 s).
# - The others (active-set-primal, admm, osqp: up to tens of milliseconds per tick, see
#   reports/realtime/) run for the first SLOW_DURATION seconds (default 1 s): what they show
#   there is their failed solves and tick times, not whether the robot falls later; the table
#   says so per row.
# - Supplementary: dr-ipm at qpbenchmark's absolute mid profile on the chapter 3 scenarios,
#   plain and with --accept-residuals 1e-6 (does the robot stay up on dr-ipm's accurate but
#   unaccepted points?).
# (xargs -L 1 joins a line ending in a blank to the next: no job line ends in one.)
# Runs go JOBS at a time (default 2: one per core), so a run's tick times are measured beside
# another run; reports/realtime/ measures the tick alone.
#
#   sh reports/sim/run.sh                 # the runs missing from summaries/, then the table
#   RUNS=/somewhere sh reports/sim/run.sh # where the full-resolution runs go (default /tmp)
#   FRESH=1 sh reports/sim/run.sh         # discard the summaries first
set -e
cd "$(dirname "$0")/../.."
BIN=./target/release/hqpbench
RUNS=${RUNS:-/tmp/hqpbench-sim-runs}
OUT=reports/sim/summaries
EXTRA=reports/sim/summaries_extra
if [ "$1" = "--one" ]; then
  # One run: --one SUMMARY-PATH RUN-NAME sim-arguments…
  shift
  s=$1
  name=$2
  shift 2
  [ -s "$s" ] && exit 0
  echo "== $name"
  $BIN sim "$@" --out "$RUNS/$name" --json > "$s.tmp"
  mv "$s.tmp" "$s"
  exit 0
fi
cargo build --release --locked
SLOW=${SLOW_DURATION:-1}
if [ -n "$FRESH" ]; then
  rm -rf "$OUT" "$EXTRA"
fi
mkdir -p "$OUT" "$EXTRA"
jobs=$(mktemp)
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4 ch4-1 ch4-2 ch4-3 ch4-4; do
  methods="dr-ipm active-set-dual clarabel active-set-primal admm osqp"
  case $sc in ch4-*) methods="$methods hqp-ns" ;; esac
  for m in $methods; do
    case $m in
      active-set-primal | admm | osqp) dur="--duration $SLOW " ;;
      *) dur="" ;;
    esac
    for cm in unilateral bilateral; do
      echo "$OUT/$sc-$m-$cm.json $sc/$m-$cm $dur--scenario $sc --solver $m --contact-model $cm" >> "$jobs"
    done
  done
done
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4; do
  echo "$EXTRA/$sc-dr-ipm-unilateral-mid.json extra/$sc-dr-ipm-mid --scenario $sc --solver dr-ipm --tol mid" >> "$jobs"
  echo "$EXTRA/$sc-dr-ipm-unilateral-mid-accept-residuals.json extra/$sc-dr-ipm-mid-accept --scenario $sc --solver dr-ipm --tol mid --accept-residuals 1e-6" >> "$jobs"
done
xargs -P "${JOBS:-2}" -L 1 sh "$0" --one < "$jobs"
rm -f "$jobs"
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
