#!/usr/bin/env bash
# Submits a sharded hqpbench benchmark to Slurm: an array of N tasks (bench.sbatch, one shard
# each) and a merge job that runs once they have all succeeded (merge.sbatch). Prints the two
# job ids on one line.
#
#   cluster/slurm/submit.sh N OUT BENCH_ARGUMENTS...
#
# e.g. cluster/slurm/submit.sh 32 out/mm --set maros-meszaros --solvers dr-ipm,clarabel \
#          --tol high,mid,low,default --time-limit 10
#
# Extra sbatch options for both jobs (partition, account, time, memory) come from
# $SBATCH_OPTIONS, e.g. SBATCH_OPTIONS="--partition=short --time=02:00:00 --mem-per-cpu=8G".
# The jobs run in the folder submit.sh was called from (relative OUT and paths resolve there)
# and run $HQPBENCH_BIN, by default target/release/hqpbench of the repository holding this
# script (passed to the jobs in their environment); OUT and the program must be on a file system
# every node sees. Logs: OUT/logs/shard-K.log and OUT/logs/merge.log.
set -euo pipefail

if [ "$#" -lt 2 ]; then
    echo "usage: $0 N OUT BENCH_ARGUMENTS..." >&2
    exit 2
fi
n=$1
out=$2
shift 2
case "$n" in
    '' | *[!0-9]* | 0) echo "$0: N must be a positive integer, got '$n'" >&2; exit 2 ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
HQPBENCH_BIN=${HQPBENCH_BIN:-$(cd "$here/../.." && pwd)/target/release/hqpbench}
if [ ! -x "$HQPBENCH_BIN" ]; then
    echo "$0: $HQPBENCH_BIN is not an executable (cargo build --release, or set HQPBENCH_BIN)" >&2
    exit 2
fi
export HQPBENCH_BIN
mkdir -p "$out/logs"
# shellcheck disable=SC2086  # SBATCH_OPTIONS is a list of options
array=$(sbatch --parsable ${SBATCH_OPTIONS:-} --array="1-$n" \
    --output="$out/logs/shard-%a.log" "$here/bench.sbatch" "$out" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_OPTIONS:-} --dependency="afterok:$array" \
    --output="$out/logs/merge.log" "$here/merge.sbatch" "$out" "$n")
merge=${merge%%;*}
echo "$array $merge"
