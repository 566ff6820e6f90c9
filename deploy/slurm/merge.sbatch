#!/usr/bin/env bash
# A merge of a sharded `cushion search`: runs after every task of the array
# before it succeeded (submit.sh gives it --dependency=afterok:<array job>).
#
#   sbatch --dependency=afterok:JOBID merge.sbatch [--screen | --sweeps] N WORKDIR
#
# (no flag)  merges the family shards WORKDIR/shard-0 … WORKDIR/shard-(N-1)
#            into WORKDIR/result in one go (the one-phase job);
# --screen   merges the family shards into WORKDIR/screen and stops before
#            the nonlinear sweeps (`cushion merge --screen`: merge 1 of the
#            two-phase job; sweep.sbatch reads WORKDIR/screen);
# --sweeps   merges the sweep shards WORKDIR/sweep-0 … WORKDIR/sweep-(N-1)
#            into WORKDIR/result (merge 2 of the two-phase job); when the
#            screen merge finished the search (no nonlinear sweeps, as in a
#            surface search with the default fidelity.nonlinear_top_k = 0),
#            WORKDIR/screen is copied to WORKDIR/result.
# WORKDIR/result then holds the same files as a one-machine
# `cushion search SPEC --out`. Start and end times go to
# WORKDIR/timings/merge.tsv (kind `merge`), or WORKDIR/timings/screen.tsv
# (kind `screen`) with --screen.
#
# Environment: CUSHION_BIN, the cushion binary (default: `cushion` on PATH);
# CUSHION_THREADS, worker threads (default: SLURM_CPUS_PER_TASK, else 1).
#
#SBATCH --job-name=cushion-merge
#SBATCH --ntasks=1
#SBATCH --open-mode=append
set -euo pipefail

die() {
    echo "merge.sbatch: $*" >&2
    exit 1
}

usage="usage: sbatch merge.sbatch [--screen | --sweeps] N WORKDIR"
mode=all
case ${1:-} in
--screen) mode=screen && shift ;;
--sweeps) mode=sweeps && shift ;;
-*) die "unknown option '$1'; $usage" ;;
esac
[[ $# -eq 2 ]] || die "$usage (got $# arguments after the option)"
n=$1
work=$2
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer (got '$n')"
cushion=${CUSHION_BIN:-cushion}
command -v "$cushion" >/dev/null || die "cushion binary '$cushion' not found (set CUSHION_BIN)"
threads=${CUSHION_THREADS:-${SLURM_CPUS_PER_TASK:-1}}

case $mode in
all) prefix=shard kind=merge out=$work/result flags=() what="$n family shards" ;;
screen) prefix=shard kind=screen out=$work/screen flags=(--screen) what="$n family shards (screen only)" ;;
sweeps) prefix=sweep kind=merge out=$work/result flags=() what="$n sweep shards" ;;
esac
shards=()
for ((i = 0; i < n; i++)); do
    shards+=("$work/$prefix-$i")
done
mkdir -p "$work/timings"
start=$(date +%s.%N)
echo "merging $what of $work on $(hostname) (job ${SLURM_JOB_ID:-?}, $threads threads) into $out"
if [[ $mode == sweeps && -f "$work/screen/ranking.json" ]]; then
    # The screen merge finished the search (no nonlinear sweeps, e.g. a
    # surface search with nonlinear_top_k = 0): its folder is the result,
    # copied byte for byte.
    echo "$work/screen is a finished search (no nonlinear sweeps): copying it to $out"
    mkdir -p "$out"
    cp -a "$work/screen/." "$out/"
else
    "$cushion" merge "${shards[@]}" "${flags[@]}" --out "$out" --threads "$threads" --quiet
fi
end=$(date +%s.%N)
printf '%s\t-\t%s\t%s\t%s\n' "$kind" "$start" "$end" "$(hostname)" >"$work/timings/$kind.tsv"
echo "$kind done in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }') s"
