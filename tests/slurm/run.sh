#!/usr/bin/env bash
# The sharded search on a real Slurm: a one-node cluster on localhost.
#
#   tests/slurm/run.sh [CUSHION_BIN]        (or CUSHION_BIN=... tests/slurm/run.sh)
#
# 1. Checks that Debian's slurm-wlm and munge are installed (`.ci/setup`
#    installs them) and that it runs as root.
# 2. Writes a single-node slurm.conf (localhost, 2 CPUs, proctrack/linuxproc,
#    task/none, no cgroups) and a munge key into a temporary state folder,
#    and starts munged, slurmctld and slurmd on free ports.
# 3. Runs the spec on one machine, then the two-phase job with
#    deploy/slurm/submit.sh: a SHARDS-task family array, the screen merge,
#    a SWEEP_SHARDS-task sweep array and the final merge; waits for the
#    merge (bounded) and compares every result file with the one-machine
#    run (cmp). Submits again into the same folder (every shard resumes)
#    and compares again; checks that submit.sh refuses the folder for
#    another shard count, and that merges given one shard too few fail and
#    name it; runs the one-phase job (SWEEP_SHARDS=0) and compares it too.
# 4. Prints the job timings the job scripts recorded.
# Whatever happens, the daemons it started (and their job processes) are
# stopped by PID and the state folder is removed. Every wait is bounded.
#
# Environment: SPEC (default tests/slurm/spec.toml), SHARDS (default 4),
# SWEEP_SHARDS (default 3, at least 2), TIMEOUT seconds for all the jobs
# (default 300), KEEP=1 keeps the state folder.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cushion=${1:-${CUSHION_BIN:-}}
spec=${SPEC:-$repo/tests/slurm/spec.toml}
shards=${SHARDS:-4}
sweep_shards=${SWEEP_SHARDS:-3}
job_timeout=${TIMEOUT:-300}

failure=
fail() {
    failure=$*
    echo "slurm test: FAILED: $*" >&2
    exit 1
}
log() { echo "slurm test: $*" >&2; }

[[ -n $cushion ]] || fail "no cushion binary: pass its path as the argument or set CUSHION_BIN"
[[ -x $cushion ]] || fail "$cushion: not an executable cushion binary"
cushion=$(realpath "$cushion")
[[ -f $spec ]] || fail "$spec: no such spec"
[[ $shards =~ ^[2-9]$|^[1-9][0-9]+$ ]] || fail "SHARDS: at least 2 (got '$shards')"
[[ $sweep_shards =~ ^[2-9]$|^[1-9][0-9]+$ ]] || fail "SWEEP_SHARDS: at least 2 (got '$sweep_shards')"

# --- 1. Slurm and munge (installed by .ci/setup) ---------------------------
missing() {
    local t
    for t in munged munge unmunge slurmctld slurmd sbatch scontrol sinfo squeue scancel; do
        command -v "$t" >/dev/null || return 0
    done
    return 1
}
! missing || fail "Slurm or munge is not installed: run 'sudo bash .ci/setup' (it installs Debian's slurm-wlm and munge)"

# --- 2. A one-node cluster in a temporary folder --------------------------
# slurmd starts jobs as their user and slurmctld runs as SlurmUser=root here.
[[ $(id -u) -eq 0 ]] || fail "this test starts munged, slurmctld and slurmd as root; run it as root"
state=$(mktemp -d /tmp/cushion-slurm.XXXXXX)
chmod 755 "$state"
conf=$state/slurm.conf
pids=()
tag="CUSHION_SLURM_TEST=$state"
started_jobs=()

# Every process this test's daemons start carries $tag in its environment
# (slurmstepd and the job scripts inherit slurmd's), so leftovers are found
# by PID even after the daemons are gone.
tagged_pids() {
    local p
    for p in /proc/[0-9]*; do
        p=${p#/proc/}
        [[ $p == "$$" ]] && continue
        if tr '\0' '\n' 2>/dev/null <"/proc/$p/environ" | grep -qxF "$tag"; then
            echo "$p"
        fi
    done
}

cleanup() {
    local rc=$? p i
    set +e
    # A closed output pipe must not stop the clean-up half way.
    trap '' PIPE
    if ((${#started_jobs[@]})); then
        timeout 10 scancel "${started_jobs[@]}" >/dev/null 2>&1
    fi
    # Daemons in reverse order of start: slurmd, slurmctld, munged.
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill -TERM "${pids[i]}" 2>/dev/null
    done
    for _ in $(seq 50); do
        alive=
        for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
        [[ -z $alive ]] && break
        sleep 0.2
    done
    for p in "${pids[@]}" $(tagged_pids); do
        kill -KILL "$p" 2>/dev/null
    done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
    if [[ $rc -ne 0 ]]; then
        for f in "$state"/*.out "$state"/*.log "$state"/work/logs/*.out; do
            [[ -f $f ]] || continue
            echo "----- $f (last 30 lines)" >&2
            tail -n 30 "$f" >&2
        done
    fi
    # The reason again, after the logs, so that it is the last line.
    [[ -n $failure ]] && echo "slurm test: FAILED: $failure" >&2
    if [[ ${KEEP:-} == 1 ]]; then
        echo "slurm test: state kept in $state" >&2
    else
        rm -rf "$state"
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP
trap 'exit 141' PIPE

# Two free TCP ports on localhost (a port that refuses a connection is free);
# drawn in this shell, so that RANDOM advances between the two.
free_port() {
    local p
    for _ in $(seq 200); do
        p=$((20000 + RANDOM % 20000))
        [[ $p == "${1:-}" ]] && continue
        if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
            port=$p
            return
        fi
    done
    fail "no free TCP port found on 127.0.0.1"
}
port=
free_port
ctld_port=$port
free_port "$ctld_port"
slurmd_port=$port
host=$(hostname -s)
node=localhost

mkdir -p "$state/munge" "$state/ctld" "$state/spool"
chmod 755 "$state/munge"
dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge/munge.key"
socket=$state/munge/munge.socket

cat >"$conf" <<EOF
# One-node test cluster (written by tests/slurm/run.sh).
ClusterName=cushiontest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$state/jobcomp.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=$node NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf

# Starts a daemon in the foreground of a background job, tagged; records its PID.
start() {
    local name=$1
    shift
    env "$tag" "$@" >"$state/$name.out" 2>&1 &
    pids+=("$!")
}
# Waits up to $1 seconds for the command after it to succeed; fails if any
# started daemon died meanwhile.
wait_for() {
    local limit=$1 what=$2 p
    shift 2
    local deadline=$((SECONDS + limit))
    until "$@" >/dev/null 2>&1; do
        for p in "${pids[@]}"; do
            kill -0 "$p" 2>/dev/null ||
                fail "Slurm could not start: a daemon (PID $p) exited while waiting for $what (its output is above)"
        done
        ((SECONDS < deadline)) || fail "Slurm could not start: $what not within ${limit} s"
        sleep 0.5
    done
}

log "state in $state; slurmctld on port $ctld_port, slurmd on $slurmd_port"
start munged munged --foreground --force --key-file="$state/munge/munge.key" --socket="$socket" \
    --pid-file="$state/munge/munged.pid" --log-file="$state/munged.log" --seed-file="$state/munge/munge.seed"
wait_for 15 "munged to answer" sh -c "munge -n -S '$socket' | unmunge -S '$socket'"
start slurmctld slurmctld -D -c -f "$conf"
wait_for 30 "slurmctld to answer" sh -c "timeout 5 scontrol ping | grep -q UP"
start slurmd slurmd -D -f "$conf" -N "$node"
node_idle() { [[ $(timeout 5 sinfo -h -N -n "$node" -o %t 2>/dev/null) == idle ]]; }
wait_for 60 "node '$node' to become idle" node_idle
log "cluster up: $(timeout 5 sinfo -h -N -o '%N %t %c CPUs'); $(sbatch --version), $(munged --version | head -n 1)"

# --- 3. One machine, then the sharded runs --------------------------------
one=$state/one
work=$state/work
t0=$(date +%s.%N)
timeout "$job_timeout" "$cushion" search "$spec" --out "$one" --threads 1 --quiet >"$state/one.log" 2>&1 ||
    { cat "$state/one.log" >&2; fail "the one-machine search failed"; }
t1=$(date +%s.%N)
one_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
log "one-machine run: $one_s s"
for f in ranking.json ranking.csv pareto.json; do
    [[ -f $one/$f ]] || fail "the one-machine run wrote no $f"
done
deadline=$((SECONDS + job_timeout))

job_state() { timeout 5 scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
# One line per job (or array task) of job $1, named $2: state and exit code.
job_report() {
    timeout 5 scontrol -o show job "$1" 2>/dev/null |
        sed -E -e "s/.*ArrayTaskId=([0-9]+) .*JobState=([A-Z_]+) .*ExitCode=([0-9:]+) .*/  $2 task \\1: \\2, exit code \\3/" \
            -e "s/^JobId=[0-9]+ .*JobState=([A-Z_]+) .*ExitCode=([0-9:]+) .*/  $2: \\1, exit code \\2/" >&2 || true
}
# Waits (within the overall deadline) until job $1 has ended; sets `ended`
# to its final state. $2 says what the job is, for the messages.
wait_job() {
    local id=$1 what=$2 st
    while :; do
        st=$(job_state "$id")
        case $st in
        COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
            ended=$st
            return
            ;;
        esac
        if timeout 5 scontrol -o show job "$id" 2>/dev/null | grep -q 'Reason=DependencyNeverSatisfied'; then
            ended=DEPENDENCY_NEVER_SATISFIED
            return
        fi
        ((SECONDS < deadline)) || fail "$what: job $id did not finish within $job_timeout s (state: ${st:-unknown})"
        sleep 0.5
    done
}
ended=

# Compares every result file of the one-machine run with folder $2; $1 says
# which run it is.
compare_result() {
    local what=$1 result=$2 f rel compared=0
    [[ -d $result ]] || fail "$what: the merge wrote no $result"
    while IFS= read -r -d '' f; do
        rel=${f#"$one"/}
        case $rel in checkpoint.json | .lock) continue ;; esac
        [[ -f $result/$rel ]] || fail "$what: $rel: written by the one-machine run but not by the merge"
        cmp "$one/$rel" "$result/$rel" || fail "$what: $rel: the merged file differs from the one-machine run"
        compared=$((compared + 1))
    done < <(find "$one" -type f -print0 | sort -z)
    ((compared >= 5)) || fail "$what: only $compared result files to compare"
    log "$what: the $compared result files of the merge (ranking.json, ranking.csv, pareto.json, designs/, plots/) are byte-identical to the one-machine run"
}

# Submits the job with deploy/slurm/submit.sh into folder $2 with $3 sweep
# shards (0: the one-phase job), waits for the final merge and compares
# every result file.
sharded_run() {
    local what=$1 dir=$2 m=$3 out array_job screen_job sweep_job merge_job
    out=$(SWEEP_SHARDS=$m CUSHION_BIN=$cushion CUSHION_THREADS=1 timeout 30 env "$tag" "$repo/deploy/slurm/submit.sh" "$spec" "$shards" "$dir" -- --time=10) ||
        fail "$what: deploy/slurm/submit.sh failed"
    array_job=$(sed -n 's/^array_job=//p' <<<"$out")
    screen_job=$(sed -n 's/^screen_job=//p' <<<"$out")
    sweep_job=$(sed -n 's/^sweep_job=//p' <<<"$out")
    merge_job=$(sed -n 's/^merge_job=//p' <<<"$out")
    [[ -n $array_job && -n $merge_job ]] || fail "$what: submit.sh printed no job ids: $out"
    [[ $out == "$(cat "$dir/jobs.env")" ]] || fail "$what: $dir/jobs.env differs from what submit.sh printed"
    if ((m > 0)); then
        [[ -n $screen_job && -n $sweep_job ]] || fail "$what: submit.sh printed no screen or sweep job id: $out"
        started_jobs+=("$array_job" "$screen_job" "$sweep_job" "$merge_job")
        log "$what: family array $array_job ($shards shards), screen merge $screen_job, sweep array $sweep_job ($m shards), merge $merge_job"
    else
        [[ -z $screen_job && -z $sweep_job ]] || fail "$what: the one-phase job has a screen or sweep job: $out"
        started_jobs+=("$array_job" "$merge_job")
        log "$what: family array $array_job ($shards shards), merge $merge_job (one phase)"
    fi
    wait_job "$merge_job" "$what (merge)"
    if [[ $ended != COMPLETED ]]; then
        job_report "$array_job" "family array"
        [[ -n $screen_job ]] && job_report "$screen_job" "screen merge"
        [[ -n $sweep_job ]] && job_report "$sweep_job" "sweep array"
        job_report "$merge_job" "merge"
        fail "$what: the merge job $merge_job ended $ended (a job before it failed, or a merge refused its shards; states above)"
    fi
    if ((m > 0)); then
        [[ -f $dir/screen/screen.json && -f $dir/screen/checkpoint.json ]] ||
            fail "$what: the screen merge left no screened search in $dir/screen"
        [[ ! -e $dir/screen/ranking.json ]] || fail "$what: the screen merge wrote a ranking; it must stop before the sweeps"
        for ((i = 0; i < m; i++)); do
            grep -q '"phase": "sweep"' "$dir/sweep-$i/shard.json" 2>/dev/null ||
                fail "$what: $dir/sweep-$i/shard.json is not a sweep shard's manifest"
        done
    fi
    compare_result "$what" "$dir/result"
}

# Wall times of the jobs in folder $1, from the timestamps the job scripts
# wrote: family shards, screen merge, sweep shards, final merge.
timing_table() {
    local dir=$1 f kind id s e first
    first=$(cut -f3 "$dir"/timings/*.tsv | sort -g | head -n 1)
    printf '%-8s %8s %8s %8s\n' job start end wall
    for f in "$dir"/timings/shard-*.tsv "$dir"/timings/screen.tsv "$dir"/timings/sweep-*.tsv "$dir"/timings/merge.tsv; do
        [[ -f $f ]] || continue
        IFS=$'\t' read -r kind id s e _ <"$f"
        [[ $id != - ]] && kind="$kind-$id"
        awk -v n="$kind" -v f="$first" -v a="$s" -v b="$e" 'BEGIN { printf "%-8s %8.2f %8.2f %8.2f\n", n, a - f, b - f, b - a }'
    done
}
# Every job of a run in folder $1 with $2 sweep shards recorded its timing.
check_timings() {
    local dir=$1 m=$2 f i
    local want=()
    for ((i = 0; i < shards; i++)); do want+=("shard-$i"); done
    if ((m > 0)); then
        want+=(screen)
        for ((i = 0; i < m; i++)); do want+=("sweep-$i"); done
    fi
    want+=(merge)
    for f in "${want[@]}"; do
        [[ -f $dir/timings/$f.tsv ]] || fail "$dir/timings/$f.tsv: the job script recorded no timing"
    done
}

sharded_run "two-phase run" "$work" "$sweep_shards"
check_timings "$work" "$sweep_shards"
table=$(timing_table "$work")

# Re-submitting into the same folder resumes every shard from its checkpoint.
rm -rf "$work/result"
sharded_run "resubmitted (shards resume)" "$work" "$sweep_shards"
for ((i = 0; i < shards; i++)); do
    grep -q "resuming from" "$work/logs/shard-$i.out" || fail "the resubmitted family shard $i did not resume from its checkpoint"
done
for ((i = 0; i < sweep_shards; i++)); do
    grep -q "resuming from" "$work/logs/sweep-$i.out" || fail "the resubmitted sweep shard $i did not resume from its checkpoint"
done
log "resubmitted: every family and sweep shard resumed from its checkpoint"

# The same folder with another shard count is refused before anything is queued.
refused() {
    local what=$1 n=$2 m=$3
    if SWEEP_SHARDS=$m CUSHION_BIN=$cushion timeout 30 env "$tag" "$repo/deploy/slurm/submit.sh" "$spec" "$n" "$work" >"$state/reuse.out" 2>&1; then
        fail "submit.sh accepted a work folder of $shards shards and $sweep_shards sweep shards for $what"
    fi
    grep -q "holds a run of another spec or shard count" "$state/reuse.out" ||
        fail "submit.sh refused the reused folder for $what without saying why: $(cat "$state/reuse.out")"
}
refused "$((shards + 1)) shards" "$((shards + 1))" "$sweep_shards"
refused "$((sweep_shards + 1)) sweep shards" "$shards" "$((sweep_shards + 1))"
refused "the one-phase job" "$shards" 0
log "submit.sh refuses to reuse the folder for another shard count, sweep shard count or the one-phase job"

# Merge jobs given one shard folder too few must fail and name the missing
# shard: the family shards (one-phase merge), and the sweep shards.
bad=$(timeout 30 env "$tag" CUSHION_BIN="$cushion" sbatch --parsable --chdir="$work" --output="$work/logs/bad-merge.out" \
    "$repo/deploy/slurm/merge.sbatch" "$((shards - 1))" "$work") || fail "cannot submit the bad merge"
bad=${bad%%;*}
# Both write WORKDIR/result, so the second waits for the first (a merge
# refuses a folder another one is writing into).
bad_sweep=$(timeout 30 env "$tag" CUSHION_BIN="$cushion" sbatch --parsable --dependency="afterany:$bad" --chdir="$work" --output="$work/logs/bad-sweep-merge.out" \
    "$repo/deploy/slurm/merge.sbatch" --sweeps "$((sweep_shards - 1))" "$work") || fail "cannot submit the bad sweep merge"
bad_sweep=${bad_sweep%%;*}
started_jobs+=("$bad" "$bad_sweep")

# The one-phase job (SWEEP_SHARDS=0) in a folder of its own, queued behind the bad merges.
sharded_run "one-phase run (SWEEP_SHARDS=0)" "$state/work1" 0
check_timings "$state/work1" 0
table1=$(timing_table "$state/work1")

wait_job "$bad" "the bad merge"
[[ $ended == FAILED ]] || fail "the merge of $((shards - 1)) of $shards shards ended $ended; it must fail and refuse the missing shard"
grep -q "missing shard(s) $((shards - 1)) of $shards" "$work/logs/bad-merge.out" ||
    fail "the failed merge job did not name the missing shard $((shards - 1)): $(cat "$work/logs/bad-merge.out")"
log "a merge job with shard $((shards - 1)) missing failed and named it: $(grep -m1 "missing shard" "$work/logs/bad-merge.out")"
wait_job "$bad_sweep" "the bad sweep merge"
[[ $ended == FAILED ]] || fail "the merge of $((sweep_shards - 1)) of $sweep_shards sweep shards ended $ended; it must fail and refuse the missing shard"
grep -q "missing shard(s) $((sweep_shards - 1)) of $sweep_shards" "$work/logs/bad-sweep-merge.out" ||
    fail "the failed sweep merge job did not name the missing sweep shard $((sweep_shards - 1)): $(cat "$work/logs/bad-sweep-merge.out")"
log "a merge job with sweep shard $((sweep_shards - 1)) missing failed and named it: $(grep -m1 "missing shard" "$work/logs/bad-sweep-merge.out")"

# --- 4. Timings -----------------------------------------------------------
echo "job timings (s) of the two-phase run, $shards family shards and $sweep_shards sweep shards on a 2-CPU node, spec $(basename "$spec"):"
echo "$table"
echo "job timings (s) of the one-phase run (SWEEP_SHARDS=0):"
echo "$table1"
echo "one-machine run (1 thread): $one_s s"
if [[ -f $state/jobcomp.log ]]; then
    echo "Slurm job records (jobcomp/filetxt, every job):"
    sed -E -e 's/.*JobId=([0-9]+) .* Name=([^ ]+) .*JobState=([A-Z]+) .*StartTime=([^ ]+) EndTime=([^ ]+) .*ArrayJobId=([0-9]+) ArrayTaskId=([0-9]+) .*/  job \1 \2 (array \6_\7) \3 \4 → \5/' \
        -e 's/.*JobId=([0-9]+) .* Name=([^ ]+) .*JobState=([A-Z]+) .*StartTime=([^ ]+) EndTime=([^ ]+) .*/  job \1 \2 \3 \4 → \5/' "$state/jobcomp.log"
fi
log "PASSED"
