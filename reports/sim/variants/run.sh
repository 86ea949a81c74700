#!/bin/bash
# Reproduces reports/sim/variants: the wbc-hqp controller (solved by hqp-ns, the solver's default
# profile) on the scenarios the thesis controller cannot hold, with each variant alone and all
# together, both contact models, the thesis durations; resumable (runs missing from summaries/).
# Then the table (table.py, Python 3 standard library only).
set -e
cd "$(dirname "$0")/../../.."
cargo build --release --locked
B=./target/release/hqpbench
declare -A V
V[thesis]=""
V[capture]="--com-reference capture"
V[follow]="--com-reference follow-support"
V[pelvis]="--pelvis-gain 10 --base-weight 10"
V[damping]="--angular-momentum damping"
V[cop]="--cop-margin 0.02"
V[feet]="--contact-task feet"
V[all]="--com-reference capture --pelvis-gain 10 --base-weight 10 --angular-momentum damping --cop-margin 0.02 --contact-task feet"
for sc in ch4-2 ch4-3 ch4-4 ch3-3 ch4-1; do for cm in bilateral unilateral; do for v in thesis capture follow pelvis damping cop feet all; do
  out=reports/sim/variants/summaries/$sc-$cm-$v; runs=${RUNS:-/tmp/hqpbench-variant-runs}
  [ -s $out.json ] && continue
  timeout 600 $B sim --scenario $sc --controller wbc-hqp --solver hqp-ns --contact-model $cm ${V[$v]} --no-plots --json --out $runs/$sc-$cm-$v > $out.tmp 2>/dev/null && mv $out.tmp $out.json
done; done; done
# The variants together ("all") with dr-ipm's cascade too, on the real (unilateral) contacts, where the
# thesis controller falls: issue 14's target asks dr-ipm to hold every scenario the report does not
# prove unholdable, with 0 failed solves. (Its glued runs are reports/sim/glued's.)
for sc in ch3-3 ch4-2 ch4-3 ch4-4; do
  out=reports/sim/variants/summaries/$sc-unilateral-all-dr-ipm; runs=${RUNS:-/tmp/hqpbench-variant-runs}
  [ -s $out.json ] && continue
  timeout 900 $B sim --scenario $sc --controller wbc-hqp --solver dr-ipm --contact-model unilateral ${V[all]} --no-plots --json --out $runs/$sc-unilateral-all-dr-ipm > $out.tmp 2>/dev/null && mv $out.tmp $out.json
done
python3 reports/sim/variants/table.py
