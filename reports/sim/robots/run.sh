#!/bin/sh
# Reproduces reports/sim/robots: the URDF robots of robots/ (TALOS, Unitree G1) in the closed
# loop, each in ch3-0 (stand, COM target 4 cm higher), ch3-1 (the chapter 3 push, scaled by the
# robot's mass over the thesis humanoid's) and ch4-1 (single-leg stance, the chapter 4 push),
# under the unilateral (Coulomb cone) contact model, with dr-ipm and active-set-dual at the
# default profile for chapter 3 (wbc-qp) and hqp-ns and the cascade over dr-ipm for chapter 4
# (wbc-hqp), G1's ch4-1 again with smaller pushes (--push-scale); then the table (table.py,
# Python 3 standard library only).
#
#   sh reports/sim/robots/run.sh          # the runs missing from reports/sim/robots/summaries
#   RUNS=/somewhere sh reports/sim/robots/run.sh   # where the time series go (default /tmp)
set -e
cd "$(dirname "$0")/../../.."
cargo build --release --locked
BIN=./target/release/hqpbench
RUNS=${RUNS:-/tmp/hqpbench-robot-runs}
OUT=reports/sim/robots/summaries
mkdir -p "$OUT"
run() { # robot scenario solver [push scale]
  tag=$1-$2${4:+@$4}-$3
  s=$OUT/$tag.json
  [ -s "$s" ] && return 0
  echo "== $tag"
  $BIN sim --robot "robots/$1.json" --scenario "$2" --solver "$3" --no-plots \
    ${4:+--push-scale $4} --out "$RUNS/$tag" --json > "$s.tmp"
  mv "$s.tmp" "$s"
}
for robot in talos g1; do
  for sc in ch3-0 ch3-1; do
    for solver in dr-ipm active-set-dual; do run "$robot" "$sc" "$solver"; done
  done
  for solver in hqp-ns dr-ipm; do run "$robot" ch4-1 "$solver"; done
done
# G1's single-leg push is past its foot's capture limit (NOTES.md): the same run with half the
# push, and the largest fraction that still stands.
for solver in hqp-ns dr-ipm; do run g1 ch4-1 "$solver" 0.5; done
run g1 ch4-1 hqp-ns 0.6
python3 reports/sim/robots/table.py
