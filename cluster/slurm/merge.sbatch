#!/usr/bin/env bash
# The merge after a sharded run (submit.sh submits it with --dependency=afterok on the array):
# the N shard folders OUT/shards/K-of-N put together into OUT/results.csv and OUT/REPORT.md.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID cluster/slurm/merge.sbatch OUT N
#SBATCH --job-name=hqpbench-merge
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
set -euo pipefail

if [ "$#" -ne 2 ]; then
    echo "usage: sbatch merge.sbatch OUT N" >&2
    exit 2
fi
out=$1
n=$2
cd "${SLURM_SUBMIT_DIR:-.}"
bin=${HQPBENCH_BIN:-./target/release/hqpbench}
dirs=()
for k in $(seq 1 "$n"); do
    dirs+=("$out/shards/$k-of-$n")
done
"$bin" bench merge "${dirs[@]}" --out "$out"
