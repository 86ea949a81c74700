#!/usr/bin/env bash
# One array task of a sharded hqpbench benchmark: task K of an array of N runs shard K/N of the
# problem × solver × profile matrix into OUT/shards/K-of-N. Submitted by submit.sh (which adds
# the dependent merge job), or by hand:
#
#   sbatch --array=1-N cluster/slurm/bench.sbatch OUT BENCH_ARGUMENTS...
#
# BENCH_ARGUMENTS are those of `hqpbench bench` without --out, --shard and --jobs, the same for
# every task (e.g. --set maros-meszaros --solvers dr-ipm,clarabel --tol high,mid). The program
# is $HQPBENCH_BIN (submit.sh sets it to its repository's target/release/hqpbench), by default
# target/release/hqpbench under the submission folder, which every node must see (a shared file
# system), as it must see OUT.
#
# A task resumes its folder: submitting the same array again reruns only the cells without a
# row. A task that dies of a signal (exit status above 128: the out-of-memory killer, an abort)
# is started again up to $HQPBENCH_MAX_RESTARTS times (default 20) within the same allocation;
# hqpbench records a cell that killed it twice as a failure, so every restart makes progress.
#SBATCH --job-name=hqpbench-shard
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
set -euo pipefail

if [ "$#" -lt 1 ]; then
    echo "usage: sbatch --array=1-N bench.sbatch OUT BENCH_ARGUMENTS..." >&2
    exit 2
fi
out=$1
shift
k=${SLURM_ARRAY_TASK_ID:-}
n=${SLURM_ARRAY_TASK_COUNT:-}
if [ -z "$k" ] || [ -z "$n" ]; then
    echo "bench.sbatch: not an array task (submit with sbatch --array=1-N)" >&2
    exit 2
fi
if [ "$k" -lt 1 ] || [ "$k" -gt "$n" ]; then
    echo "bench.sbatch: array task $k of $n: the array must be 1-N (sbatch --array=1-$n)" >&2
    exit 2
fi
cd "${SLURM_SUBMIT_DIR:-.}"
bin=${HQPBENCH_BIN:-./target/release/hqpbench}
if [ ! -x "$bin" ]; then
    echo "bench.sbatch: $bin is not an executable (set HQPBENCH_BIN)" >&2
    exit 2
fi
dir=$out/shards/$k-of-$n
mkdir -p "$dir"
echo "shard $k/$n on $(hostname) from $(date -u +%FT%TZ): $bin bench $* --shard $k/$n --out $dir" >&2

# A restart resumes: --fresh only on the first run.
again=()
for a in "$@"; do
    [ "$a" = --fresh ] || again+=("$a")
done
restarts=0
max=${HQPBENCH_MAX_RESTARTS:-20}
args=("$@")
while :; do
    status=0
    "$bin" bench "${args[@]}" --shard "$k/$n" --out "$dir" || status=$?
    args=("${again[@]}")
    if [ "$status" -eq 0 ]; then
        echo "shard $k/$n done at $(date -u +%FT%TZ)" >&2
        exit 0
    fi
    if [ "$status" -le 128 ] || [ "$restarts" -ge "$max" ]; then
        echo "shard $k/$n failed (exit status $status)" >&2
        exit "$status"
    fi
    restarts=$((restarts + 1))
    echo "shard $k/$n died (exit status $status, signal $((status - 128))): starting it again ($restarts of at most $max)" >&2
done
