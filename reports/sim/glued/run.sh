#!/bin/bash
# Reproduces reports/sim/glued: the thesis's contact model (glued feet, (4.22)) on all nine
# scenarios with dr-ipm, Clarabel and the dual active-set method (chapter 4: the HQP cascade over
# each), each at its default profile, the thesis's durations (ch. 3: 8 s, ch. 4: 16 s). Two
# controllers per scenario: the thesis's own (chapter 3: wbc-qp, chapter 4: wbc-hqp), and on the
# four scenarios it does not hold (ch3-3, ch4-2/3/4) the wbc-hqp controller with every variant of
# reports/sim/variants ("all"). Resumable (runs missing from summaries/), then the table
# (table.py, Python 3 standard library only). About 20 minutes on two cores.
set -e
cd "$(dirname "$0")/../../.."
cargo build --release --locked
B=./target/release/hqpbench
ALL="--controller wbc-hqp --com-reference capture --pelvis-gain 10 --base-weight 10 --angular-momentum damping --cop-margin 0.02 --contact-task feet"
runs=${RUNS:-/tmp/hqpbench-glued-runs}
mkdir -p reports/sim/glued/summaries
for solver in dr-ipm clarabel active-set-dual; do
  for sc in ch3-0 ch3-1 ch3-2 ch3-3 ch3-4 ch4-1 ch4-2 ch4-3 ch4-4; do
    for v in thesis all; do
      case "$v:$sc" in all:ch3-3|all:ch4-2|all:ch4-3|all:ch4-4|thesis:*) ;; *) continue ;; esac
      opts=""; [ "$v" = all ] && opts="$ALL"
      out=reports/sim/glued/summaries/$sc-$solver-$v
      [ -s "$out.json" ] && continue
      echo "== $sc $solver $v"
      # shellcheck disable=SC2086
      $B sim --scenario "$sc" --solver "$solver" --contact-model bilateral $opts --no-plots --json \
        --out "$runs/$sc-$solver-$v" > "$out.tmp" && mv "$out.tmp" "$out.json"
    done
  done
done
python3 reports/sim/glued/table.py
