#!/bin/sh
# The two supplementary tables of reports/sim/REPORT.md:
#  - dr-ipm at qpbenchmark's absolute mid profile (eps_abs 1e-6, eps_rel 0) on the chapter 3
#    scenarios, plain and with --accept-residuals 1e-6 (does the robot stay up when the
#    controller uses dr-ipm's accurate but "stalled" points?);
#  - --com-reference follow-support on the platform scenarios (clarabel for ch. 3, osqp for
#    ch. 4: the solvers that fail least there);
#  - the inclined platforms of ch4-4 with the chapter 3 controller (clarabel), and with the
#    chapter 4 controller plus a pelvis-orientation task (every solver);
#  - the chapter 4 scenarios with the cascade's Tikhonov term ε = 1e-6 (dr-ipm, clarabel).
# Same conventions as run.sh (summaries in reports/sim/summaries_extra, runs under $RUNS).
set -e
cd "$(dirname "$0")/../.."
cargo build --release
BIN=./target/release/hqpbench
RUNS=${RUNS:-/tmp/hqpbench-sim-runs}
OUT=reports/sim/summaries_extra
mkdir -p $OUT
run() { # name, then the sim arguments
  name=$1; shift
  s=$OUT/$name.json
  [ -s "$s" ] && return 0
  echo "== $name"
  $BIN sim "$@" --out "$RUNS/extra/$name" --json > "$s.tmp"
  mv "$s.tmp" "$s"
}
for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4; do
  run "$sc-dr-ipm-unilateral-mid" --scenario $sc --solver dr-ipm --contact-model unilateral --tol mid
  run "$sc-dr-ipm-unilateral-mid-accept-residuals" --scenario $sc --solver dr-ipm --contact-model unilateral --tol mid --accept-residuals 1e-6
done
for cm in unilateral bilateral; do
  for sc in ch3-2 ch3-3; do
    run "$sc-clarabel-$cm-follow-support" --scenario $sc --solver clarabel --contact-model $cm --com-reference follow-support
  done
  for sc in ch4-2 ch4-3; do
    run "$sc-osqp-$cm-follow-support" --scenario $sc --solver osqp --contact-model $cm --com-reference follow-support
  done
  run "ch4-4-clarabel-$cm-wbc-qp" --scenario ch4-4 --controller wbc-qp --solver clarabel --contact-model $cm
done
# The chapter 4 controller with a pelvis-orientation task added to its posture level
# (--pelvis-gain 10, the gains of table 4.3) on the inclined platforms, every solver.
for solver in $($BIN solvers --list | tr , ' '); do
  for cm in unilateral bilateral; do
    run "ch4-4-$solver-$cm-pelvis" --scenario ch4-4 --solver "$solver" --contact-model $cm --pelvis-gain 10
  done
done
# The chapter 4 scenarios with the cascade's Tikhonov term at 1e-6 instead of 1e-8 (dr-ipm stalls
# on the flattest levels at 1e-8), the two interior points.
for sc in ch4-1 ch4-2 ch4-3 ch4-4; do
  for solver in dr-ipm clarabel; do
    for cm in unilateral bilateral; do
      run "$sc-$solver-$cm-eps1e-6" --scenario $sc --solver $solver --contact-model $cm --regularization 1e-6
    done
  done
done
python3 reports/sim/table.py
