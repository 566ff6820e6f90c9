#!/usr/bin/env bash
# One sweep shard of a two-phase `cushion search`, as a Slurm job-array task.
#
#   sbatch --array=0-$((M-1)) sweep.sbatch WORKDIR
#
# Task I of an M-task array runs
#   cushion sweep WORKDIR/screen --shard I/M --out WORKDIR/sweep-I
# on the screened search that `merge.sbatch --screen` left in
# WORKDIR/screen: the nonlinear sweep units u with u mod M = I (unit 0 is
# the stiff seat, unit j+1 the target j). The array must be numbered
# 0..M-1 (I is SLURM_ARRAY_TASK_ID, M is SLURM_ARRAY_TASK_COUNT). A task
# that finds a checkpoint in its folder (a requeued or re-submitted task)
# resumes from it. Start and end times go to WORKDIR/timings/sweep-I.tsv.
#
# Environment: CUSHION_BIN, the cushion binary (default: `cushion` on PATH);
# CUSHION_THREADS, worker threads (default: SLURM_CPUS_PER_TASK, else 1).
# submit.sh submits this script after the screen merge and before the final
# merge. A search without nonlinear sweeps (a surface search with the default
# fidelity.nonlinear_top_k = 0) is finished by the screen merge; the task then
# does nothing.
#
#SBATCH --job-name=cushion-sweep
#SBATCH --ntasks=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

die() {
    echo "sweep.sbatch: $*" >&2
    exit 1
}

[[ $# -eq 1 ]] || die "usage: sbatch --array=0-\$((M-1)) sweep.sbatch WORKDIR (got $# arguments)"
work=$1
[[ -n ${SLURM_ARRAY_TASK_ID:-} && -n ${SLURM_ARRAY_TASK_COUNT:-} ]] ||
    die "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT are not set: submit as a job array (sbatch --array=0-\$((M-1)))"
id=$SLURM_ARRAY_TASK_ID
count=$SLURM_ARRAY_TASK_COUNT
# The shard index must be 0..M-1: an array numbered otherwise would leave
# sweeps out or run one twice.
[[ ${SLURM_ARRAY_TASK_MIN:-0} -eq 0 && ${SLURM_ARRAY_TASK_MAX:-$((count - 1))} -eq $((count - 1)) ]] ||
    die "the array must be --array=0-$((count - 1)) (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} with $count tasks)"
((id >= 0 && id < count)) || die "task id $id is outside 0..$((count - 1))"

cushion=${CUSHION_BIN:-cushion}
command -v "$cushion" >/dev/null || die "cushion binary '$cushion' not found (set CUSHION_BIN)"
threads=${CUSHION_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
screen="$work/screen"
out="$work/sweep-$id"
mkdir -p "$work/timings"
timing="$work/timings/sweep-$id.tsv"

start=$(date +%s.%N)
echo "sweep shard $id/$count on $(hostname) (job ${SLURM_JOB_ID:-?}, $threads threads): $screen -> $out"
if [[ -f "$screen/ranking.json" ]]; then
    # The screen merge finished the search: it had no nonlinear sweep (a
    # surface search sweeps nothing by default), so there is nothing to do here and
    # merge.sbatch --sweeps takes WORKDIR/screen as the result.
    echo "$screen is a finished search (no nonlinear sweeps): nothing to sweep"
elif [[ -f "$out/checkpoint.json" ]]; then
    echo "resuming from $out/checkpoint.json"
    "$cushion" search --resume "$out" --threads "$threads" --quiet
else
    "$cushion" sweep "$screen" --shard "$id/$count" --out "$out" --threads "$threads" --quiet
fi
end=$(date +%s.%N)
printf 'sweep\t%s\t%s\t%s\t%s\n' "$id" "$start" "$end" "$(hostname)" >"$timing"
echo "sweep shard $id/$count done in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }') s"
