#!/usr/bin/env bash
# Submits a sharded `cushion search` to Slurm, in two phases:
#
#   1. an N-task job array of family shards (shard.sbatch): the exact stage;
#   2. merge 1, `merge.sbatch --screen`: candidates, static, linear and QP
#      stages, stopping before the nonlinear sweeps (WORKDIR/screen);
#   3. an M-task job array of sweep shards (sweep.sbatch): the nonlinear
#      sweeps, split round-robin over M tasks;
#   4. merge 2, `merge.sbatch --sweeps`: the one-machine result.
#
# Each job starts only when the one before it succeeded
# (--dependency=afterok, --kill-on-invalid-dep=yes, so a failure cancels
# the rest instead of leaving it pending).
#
#   deploy/slurm/submit.sh SPEC N WORKDIR [--] [extra sbatch arguments]
#
# SPEC     the search spec (TOML); its path is made absolute, so it and the
#          files it names must be on a file system every node sees.
# N        number of family shards (array tasks 0..N-1).
# WORKDIR  shared folder: WORKDIR/shard-I per family shard, WORKDIR/screen,
#          WORKDIR/sweep-I per sweep shard, WORKDIR/result for the merged
#          result, WORKDIR/logs for the job output, WORKDIR/timings.
# Extra arguments (after an optional --) go to every sbatch call, e.g.
#   -- --partition=short --time=30 --cpus-per-task=4
#
# Environment: SWEEP_SHARDS, the number M of sweep shards (default: N). The
# nonlinear stage has at most top_k + 1 sweeps (the stiff seat and the
# top_k targets), so tasks beyond that are idle (they finish at once).
# SWEEP_SHARDS=0 submits the one-phase job instead: the family array and
# one merge that runs everything after the exact stage.
# CUSHION_BIN, the cushion binary (default: `cushion` on PATH; made
# absolute and passed to the jobs). SBATCH, the sbatch command (default:
# sbatch).
#
# Prints `array_job=ID`, `screen_job=ID`, `sweep_job=ID` and `merge_job=ID`
# (one-phase: `array_job` and `merge_job`) on standard output and writes
# the same lines to WORKDIR/jobs.env. Re-running it with the same WORKDIR,
# spec, N and M resumes the shards from their checkpoints; another spec, N
# or M is refused (WORKDIR/submitted records them).
set -euo pipefail

die() {
    echo "submit.sh: $*" >&2
    exit 1
}

[[ $# -ge 3 ]] || die "usage: submit.sh SPEC N WORKDIR [--] [extra sbatch arguments]"
spec=$1
n=$2
work=$3
shift 3
if [[ ${1:-} == "--" ]]; then
    shift
fi
extra=("$@")

[[ -f $spec && -r $spec ]] || die "$spec: the spec is not a readable file"
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N: must be a positive integer (got '$n')"
m=${SWEEP_SHARDS-$n}
[[ $m =~ ^(0|[1-9][0-9]*)$ ]] || die "SWEEP_SHARDS: must be 0 (one-phase job) or a positive integer (got '$m')"
sbatch=${SBATCH:-sbatch}
command -v "$sbatch" >/dev/null || die "'$sbatch' not found: is this a Slurm submit host?"
cushion=${CUSHION_BIN:-cushion}
cushion=$(command -v "$cushion") || die "cushion binary '${CUSHION_BIN:-cushion}' not found (set CUSHION_BIN)"
cushion=$(realpath "$cushion")
spec=$(realpath "$spec")
mkdir -p "$work/logs" "$work/timings"
work=$(realpath "$work")
here=$(dirname "$(realpath "${BASH_SOURCE[0]}")")

# A shard that finds a checkpoint resumes it with the spec and shard count
# recorded there, so a WORKDIR must not be reused for another spec or shard
# count: that would silently give the old spec's result, or shards that do
# not merge.
stamp="$work/submitted"
this="spec_sha256=$(sha256sum <"$spec" | cut -d' ' -f1) shards=$n sweep_shards=$m"
if [[ -f $stamp ]]; then
    before=$(<"$stamp")
    # A folder of a one-phase job recorded before sweep shards existed.
    [[ $before == *sweep_shards=* ]] || before="$before sweep_shards=0"
    [[ $before == "$this" ]] ||
        die "$work holds a run of another spec or shard count ($before, now $this): use a new WORKDIR, or delete this one"
fi
echo "$this" >"$stamp"

# `sbatch --parsable` prints "jobid" or "jobid;cluster".
submit() {
    local what=$1 out id
    shift
    out=$(CUSHION_BIN=$cushion "$sbatch" --parsable --export=ALL --chdir="$work" "$@") ||
        die "sbatch of $what failed${queued:+ (queued: $queued; scancel $queued to drop it)}"
    id=${out%%;*}
    [[ $id =~ ^[0-9]+$ ]] || die "sbatch gave no job id for $what (output: '$out')${queued:+ (queued: $queued)}"
    queued="${queued:+$queued }$id"
    job=$id
}
queued=
job=

submit "the shard array" --array="0-$((n - 1))" --output="$work/logs/shard-%a.out" \
    "${extra[@]}" "$here/shard.sbatch" "$spec" "$work"
array_job=$job
if ((m == 0)); then
    submit "the merge" --dependency="afterok:$array_job" --kill-on-invalid-dep=yes --output="$work/logs/merge.out" \
        "${extra[@]}" "$here/merge.sbatch" "$n" "$work"
    merge_job=$job
    printf 'array_job=%s\nmerge_job=%s\n' "$array_job" "$merge_job" | tee "$work/jobs.env"
    echo "submitted $n shards (job $array_job) and the merge (job $merge_job); result in $work/result" >&2
    exit 0
fi
submit "the screen merge" --dependency="afterok:$array_job" --kill-on-invalid-dep=yes --job-name=cushion-screen --output="$work/logs/screen.out" \
    "${extra[@]}" "$here/merge.sbatch" --screen "$n" "$work"
screen_job=$job
submit "the sweep array" --dependency="afterok:$screen_job" --kill-on-invalid-dep=yes --array="0-$((m - 1))" --output="$work/logs/sweep-%a.out" \
    "${extra[@]}" "$here/sweep.sbatch" "$work"
sweep_job=$job
submit "the merge" --dependency="afterok:$sweep_job" --kill-on-invalid-dep=yes --output="$work/logs/merge.out" \
    "${extra[@]}" "$here/merge.sbatch" --sweeps "$m" "$work"
merge_job=$job
printf 'array_job=%s\nscreen_job=%s\nsweep_job=%s\nmerge_job=%s\n' "$array_job" "$screen_job" "$sweep_job" "$merge_job" |
    tee "$work/jobs.env"
echo "submitted $n family shards (job $array_job), the screen merge (job $screen_job), $m sweep shards (job $sweep_job) and the merge (job $merge_job); result in $work/result" >&2
