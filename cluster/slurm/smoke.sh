#!/usr/bin/env bash
# The Slurm scripts' smoke test on one machine: a small matrix run once directly (unsharded) and
# once as an N-shard Slurm job array with its dependent merge job (submit.sh), then the two
# results.csv compared on every column except the three times. Exits 0 when they agree, 1 when
# they do not or a job failed, 2 on a usage or setup error. Rerunnable: it starts from a fresh
# output folder every time and reuses a Slurm that is already up.
#
#   cluster/slurm/smoke.sh          # set up Slurm when needed, run the test
#   cluster/slurm/smoke.sh setup    # only set up and start the local single-node cluster
#   cluster/slurm/smoke.sh stop     # stop the local cluster's daemons (and munged) it started
#   cluster/slurm/smoke.sh compare A/results.csv B/results.csv   # only the comparison
#
# Slurm: with SMOKE_SLURM=auto (the default), a cluster that `scontrol ping` already reaches
# (the machine's own /etc/slurm/slurm.conf or $SLURM_CONF) is used as it is; otherwise a
# single-node cluster on this machine is set up: the Debian packages munge and slurm-wlm
# installed with apt-get when missing, a slurm.conf for this node (its name, CPUs and memory
# from `slurmd -C`; no cgroups, no accounting) written to $HQPBENCH_SLURM_DIR (default
# /var/tmp/hqpbench-slurm, which also holds the daemons' state, logs and pid files), and munged,
# slurmctld and slurmd started as plain daemons (no systemd). That needs root; running the test
# on a cluster that is already up does not. SMOKE_SLURM=local forces the local cluster,
# SMOKE_SLURM=existing refuses to set one up. Extra sbatch options (a partition, a time limit)
# come from $SBATCH_OPTIONS as for submit.sh.
#
# The program is $HQPBENCH_BIN (default target/release/hqpbench of this repository): build it
# first with `cargo build --release`; this script does not build. What runs, and where:
#   SMOKE_OUT         output folder (default target/slurm-smoke; removed and rewritten each run;
#                     on a real cluster it must be on a file system the nodes share)
#                       unsharded/   the direct run
#                       slurm/       submit.sh's OUT: shards/K-of-N, logs/, the merged results
#   SMOKE_SHARDS      array tasks (default 4)
#   SMOKE_PROBLEMS    Maros–Meszaros problems (default eight small ones, 16 cells in all)
#   SMOKE_SOLVERS     default dr-ipm,clarabel
#   SMOKE_TOL         default mid
#   SMOKE_TIME_LIMIT  seconds per solve (default 5)
#   SMOKE_TIMEOUT     seconds to wait for the Slurm jobs (default 900)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
action=${1:-run}
case "$action" in
    run | setup | stop | compare) ;;
    *) echo "usage: $0 [run|setup|stop|compare A.csv B.csv]" >&2; exit 2 ;;
esac

mode=${SMOKE_SLURM:-auto}
sdir=${HQPBENCH_SLURM_DIR:-/var/tmp/hqpbench-slurm}
shards=${SMOKE_SHARDS:-4}
problems=${SMOKE_PROBLEMS:-QAFIRO,HS21,HS35,HS118,DUALC1,QPCBLEND,LOTSCHD,ZECEVIC2}
solvers=${SMOKE_SOLVERS:-dr-ipm,clarabel}
tol=${SMOKE_TOL:-mid}
time_limit=${SMOKE_TIME_LIMIT:-5}
timeout=${SMOKE_TIMEOUT:-900}
out=${SMOKE_OUT:-$root/target/slurm-smoke}
bin=${HQPBENCH_BIN:-$root/target/release/hqpbench}

say() { echo "smoke: $*" >&2; }
die() { echo "smoke: $*" >&2; exit "${2:-2}"; }
need_root() {
    [ "$(id -u)" -eq 0 ] || die "$1 needs root (apt-get, munged, slurmd): run it with sudo, or set up Slurm yourself"
}

# --- The local single-node cluster ---------------------------------------------------------

local_conf=$sdir/slurm.conf

install_packages() {
    local missing=()
    command -v munged >/dev/null 2>&1 || missing+=(munge)
    for c in slurmctld slurmd sbatch; do
        command -v "$c" >/dev/null 2>&1 || { missing+=(slurm-wlm); break; }
    done
    command -v python3 >/dev/null 2>&1 || missing+=(python3)
    [ "${#missing[@]}" -eq 0 ] && return
    need_root "installing ${missing[*]}"
    say "installing ${missing[*]} with apt-get"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
}

# A pid file's process, if it is alive (kill -0 would fail for another user's process).
alive() { [ -f "$1" ] && [ -d "/proc/$(cat "$1")" ]; }

start_munge() {
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        return
    fi
    need_root "starting munged"
    if [ ! -s /etc/munge/munge.key ]; then
        say "creating /etc/munge/munge.key"
        mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
            dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
        chown munge:munge /etc/munge/munge.key
        chmod 400 /etc/munge/munge.key
    fi
    mkdir -p /run/munge /var/lib/munge /var/log/munge
    chown munge:munge /run/munge /var/lib/munge /var/log/munge
    chmod 755 /run/munge
    say "starting munged"
    runuser -u munge -- /usr/sbin/munged </dev/null >/dev/null 2>&1
    touch "$sdir/munged.started"
    for _ in $(seq 1 20); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return
        sleep 0.5
    done
    die "munged did not start (see /var/log/munge/munged.log)"
}

# Writes the slurm.conf of this node to $1.
write_conf() {
    local node cpus mem host_line
    host_line=$(slurmd -C | head -n 1)
    node=$(sed -n 's/.*NodeName=\([^ ]*\).*/\1/p' <<<"$host_line")
    [ -n "$node" ] || die "slurmd -C did not give the node's name: $host_line"
    # The node line slurmd measured (CPUs, sockets, cores, threads, RealMemory), as it is.
    cpus=${host_line#NodeName=$node }
    mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$host_line")
    [ -n "$mem" ] || die "slurmd -C did not give the node's memory: $host_line"
    cat >"$1" <<EOF
# Written by cluster/slurm/smoke.sh: a single-node Slurm cluster on this machine for the smoke
# test of the hqpbench job-array scripts. No cgroups, no accounting, daemons as root.
ClusterName=hqpbench-smoke
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$sdir/state
SlurmdSpoolDir=$sdir/spool
SlurmctldPidFile=$sdir/slurmctld.pid
SlurmdPidFile=$sdir/slurmd.pid
SlurmctldLogFile=$sdir/log/slurmctld.log
SlurmdLogFile=$sdir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
DependencyParameters=kill_invalid_depend
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 $cpus State=UNKNOWN
PartitionName=smoke Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

stop_local() {
    local f
    for f in slurmd slurmctld; do
        if alive "$sdir/$f.pid"; then
            need_root "stopping $f"
            say "stopping $f (pid $(cat "$sdir/$f.pid"))"
            kill "$(cat "$sdir/$f.pid")"
            for _ in $(seq 1 20); do
                alive "$sdir/$f.pid" || break
                sleep 0.5
            done
        fi
        rm -f "$sdir/$f.pid"
    done
    # munged too, when setup started it (not a munged that was running before).
    if [ -f "$sdir/munged.started" ] && alive /run/munge/munged.pid; then
        say "stopping munged (pid $(cat /run/munge/munged.pid))"
        kill "$(cat /run/munge/munged.pid)"
    fi
    rm -f "$sdir/munged.started"
}

start_local() {
    install_packages
    [ -d "$sdir/log" ] || { need_root "creating $sdir"; mkdir -p "$sdir/state" "$sdir/spool" "$sdir/log"; }
    start_munge
    export SLURM_CONF=$local_conf
    local fresh
    fresh=$(mktemp)
    write_conf "$fresh"
    if [ -f "$local_conf" ] && cmp -s "$fresh" "$local_conf"; then
        rm -f "$fresh"
    else
        need_root "writing $local_conf"
        if alive "$sdir/slurmctld.pid" || alive "$sdir/slurmd.pid"; then
            need_root "restarting Slurm with a new slurm.conf"
            stop_local
        fi
        mv "$fresh" "$local_conf"
        chmod 644 "$local_conf"
        say "wrote $local_conf"
    fi
    if ! alive "$sdir/slurmctld.pid"; then
        need_root "starting slurmctld"
        say "starting slurmctld"
        # -c: a fresh state (no jobs of an earlier cluster); it puts itself in the background.
        slurmctld -c -f "$local_conf" </dev/null >>"$sdir/log/slurmctld.out" 2>&1
    fi
    if ! alive "$sdir/slurmd.pid"; then
        need_root "starting slurmd"
        say "starting slurmd"
        slurmd -f "$local_conf" </dev/null >>"$sdir/log/slurmd.out" 2>&1
    fi
    local node state=''
    node=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' "$local_conf")
    for _ in $(seq 1 60); do
        state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
        case "$state" in
            idle* | mixed* | allocated* | completing*) break ;;
            down* | drain*) scontrol update NodeName="$node" State=RESUME 2>/dev/null || true ;;
        esac
        sleep 1
    done
    case "$state" in
        idle* | mixed* | allocated* | completing*) ;;
        *) die "node $node is '${state:-unknown}', not up: see $sdir/log/slurmctld.log and slurmd.log" ;;
    esac
    say "local Slurm cluster up: node $node ($state), SLURM_CONF=$local_conf"
}

# Uses a reachable cluster, or sets up the local one.
slurm_up() {
    if [ "$mode" != local ] && command -v scontrol >/dev/null 2>&1 &&
        scontrol ping 2>/dev/null | grep -q 'is UP'; then
        say "using the Slurm cluster that is up ($(scontrol ping | grep -m1 -o 'Slurmctld([^)]*)[^,]*'))"
        return
    fi
    case "$mode" in
        existing) die "SMOKE_SLURM=existing but no Slurm controller answers scontrol ping" ;;
        auto | local) start_local ;;
        *) die "SMOKE_SLURM must be auto, local or existing, got '$mode'" ;;
    esac
}

# Compares two results.csv on every column but the times: exit 0 when they agree.
compare() {
    python3 - "$1" "$2" <<'EOF'
import csv, sys

TIMES = {"setup_time_s", "solve_time_s", "runtime_s"}
def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]

(ha, ra), (hb, rb) = read(sys.argv[1]), read(sys.argv[2])
def say(s):
    print("smoke: " + s, file=sys.stderr)
if ha != hb:
    say(f"FAIL: the headers differ:\n  {ha}\n  {hb}")
    sys.exit(1)
if len(ra) != len(rb):
    say(f"FAIL: {len(ra)} rows in {sys.argv[1]}, {len(rb)} in {sys.argv[2]}")
    sys.exit(1)
compared = [i for i, h in enumerate(ha) if h not in TIMES]
timed = [i for i, h in enumerate(ha) if h in TIMES]
col = {h: i for i, h in enumerate(ha)}
bad = 0
for n, (a, b) in enumerate(zip(ra, rb), start=2):
    diff = [ha[i] for i in compared if a[i] != b[i]]
    if diff:
        bad += 1
        key = "/".join(a[col[c]] for c in ("problem", "solver", "profile"))
        say(f"  line {n} ({key}): {', '.join(f'{c} {a[col[c]]!r} vs {b[col[c]]!r}' for c in diff)}")
if bad:
    say(f"FAIL: {bad} of {len(ra)} rows differ outside the times")
    sys.exit(1)
other_times = sum(1 for a, b in zip(ra, rb) if any(a[i] != b[i] for i in timed))
solved = sum(1 for a in ra if a[col["success"]] == "true")
say(f"rows compared: {len(ra)} ({solved} successes), in the same order, equal on all "
    f"{len(compared)} columns but the times ({', '.join(ha[i] for i in timed)}: not compared, "
    f"they differ in {other_times} of {len(ra)} rows, as timings do from run to run)")
EOF
}

case "$action" in
    stop) stop_local; exit 0 ;;
    compare) [ "$#" -eq 3 ] || die "usage: $0 compare A/results.csv B/results.csv"; compare "$2" "$3"; exit ;;
    setup) slurm_up; exit 0 ;;
esac

# --- The test ------------------------------------------------------------------------------

start=$(date +%s)
[ -x "$bin" ] || die "$bin is not an executable: build it with cargo build --release, or set HQPBENCH_BIN"
case "$shards" in
    '' | *[!0-9]* | 0) die "SMOKE_SHARDS must be a positive integer, got '$shards'" ;;
esac
slurm_up
command -v python3 >/dev/null 2>&1 || die "python3 is needed to compare the results (apt-get install python3)"
say "$(sbatch --version)"

matrix=(--set maros-meszaros-dense --problems "$problems" --solvers "$solvers" --tol "$tol"
    --time-limit "$time_limit" --cell-timeout 60)
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd)

say "unsharded run: $bin bench ${matrix[*]} --out $out/unsharded"
"$bin" bench "${matrix[@]}" --out "$out/unsharded" >"$out/unsharded.log" 2>&1 ||
    die "the unsharded run failed: see $out/unsharded.log" 1

export HQPBENCH_BIN=$bin
slurm_start=$(date +%s)
ids=$("$here/submit.sh" "$shards" "$out/slurm" "${matrix[@]}") || die "submit.sh failed" 1
read -r array merge <<<"$ids"
say "submitted: array job $array (tasks 1-$shards), merge job $merge (afterok:$array)"

# Waits for both jobs to leave the queue; a merge job whose dependency can never be met (a shard
# failed) is cancelled by the local cluster's kill_invalid_depend, or here on another cluster.
while :; do
    queue=$(squeue -h -j "$array,$merge" -o '%i %T %r' 2>/dev/null || true)
    [ -n "$queue" ] || break
    if grep -q DependencyNeverSatisfied <<<"$queue"; then
        scancel "$merge" 2>/dev/null || true
        break
    fi
    if [ $(($(date +%s) - slurm_start)) -gt "$timeout" ]; then
        scancel "$array" "$merge" 2>/dev/null || true
        die "the jobs were not done after $timeout s (SMOKE_TIMEOUT); queue: $queue" 1
    fi
    sleep 2
done
slurm_end=$(date +%s)

failed=0
# The jobs' end states, while the controller still remembers them (MinJobAge): the array's
# tasks in task order, then the merge job.
job_states=$({
    scontrol -o show job "$array" 2>/dev/null | sed 's/.* ArrayTaskId=\([0-9]*\).*/\1 &/' | sort -n | cut -d' ' -f2-
    scontrol -o show job "$merge" 2>/dev/null
} || true)
if [ -n "$job_states" ]; then
    while read -r line; do
        field() { { grep -o " $1=[^ ]*" <<<" $line" || true; } | head -n1 | sed "s/^ $1=//"; }
        name=$(field JobId)
        task=$(field ArrayTaskId)
        [ -z "$task" ] || name="$(field ArrayJobId)_$task (job $name)"
        st=$(field JobState)
        node=$(field NodeList)
        say "  job $name $(field JobName) on ${node:-no node}: $st, exit code $(field ExitCode)"
        [ "$st" = COMPLETED ] || failed=1
    done <<<"$job_states"
else
    say "  (the controller no longer shows the jobs' states: judging by their logs and files)"
fi
for k in $(seq 1 "$shards"); do
    log=$out/slurm/logs/shard-$k.log
    csv=$out/slurm/shards/$k-of-$shards/results.csv
    rows=0
    [ -f "$csv" ] && rows=$(($(wc -l <"$csv") - 1))
    where=$(grep -o "shard $k/$shards on [^ ]*" "$log" 2>/dev/null | tail -n1 | sed 's/.* on //' || true)
    if grep -q "shard $k/$shards done" "$log" 2>/dev/null; then
        say "  shard $k/$shards: $rows result rows, ran on ${where:-?}, log $log"
    else
        say "  shard $k/$shards: NOT done (see $log)"
        failed=1
    fi
done
if [ ! -f "$out/slurm/results.csv" ]; then
    say "no merged $out/slurm/results.csv (see $out/slurm/logs/merge.log)"
    failed=1
fi
if [ "$failed" -ne 0 ]; then
    say "FAIL: a Slurm job did not complete"
    exit 1
fi
grep -q "$shards shards" "$out/slurm/REPORT.md" ||
    say "warning: the merged REPORT.md does not say it comes from $shards shards"

status=0
compare "$out/unsharded/results.csv" "$out/slurm/results.csv" || status=$?
end=$(date +%s)
if [ "$status" -ne 0 ]; then
    say "FAIL: the merged results differ from the unsharded run ($out)"
    exit 1
fi
say "PASS: $shards shards as a Slurm array + merge job equal the unsharded run; wall time $((end - start)) s (Slurm jobs $((slurm_end - slurm_start)) s); output in $out"
