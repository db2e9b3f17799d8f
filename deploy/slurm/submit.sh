#!/usr/bin/env bash
# Submits a tiedarch study to Slurm: a job array of N shards (deploy/slurm/shard.sbatch),
# then a merge job (deploy/slurm/merge.sbatch) that starts when every shard has succeeded
# (--dependency=afterok) and is cancelled if one fails.
#
#   deploy/slurm/submit.sh [--wait] N TIEDARCH-ARGS...
#   deploy/slurm/submit.sh 8 sweep --study study.toml --csv rows.csv
#
# The shard files go to $TIEDARCH_SHARD_DIR (default shards-<date>-<time>, a fresh folder
# per submission); $TIEDARCH names the binary (default: tiedarch on PATH). With --wait it
# returns when the merge has ended, with its exit status.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
wait=()
if [ "${1:-}" = --wait ]; then
    wait=(--wait)
    shift
fi
if [ $# -lt 2 ] || ! [ "$1" -ge 1 ] 2>/dev/null; then
    echo "usage: $0 [--wait] N TIEDARCH-ARGS...   (N ≥ 1 shards)" >&2
    exit 2
fi
shards=$1
shift
dir="${TIEDARCH_SHARD_DIR:-shards-$(date +%Y%m%d-%H%M%S)}"
array=$(sbatch --parsable --array="1-$shards" "$here/shard.sbatch" "$@" --shard-dir "$dir")
echo "shards: job array $array (1-$shards) -> $dir"
merge=$(sbatch --parsable "${wait[@]}" --dependency="afterok:${array%%;*}" \
    --kill-on-invalid-dep=yes "$here/merge.sbatch" "$dir")
merge=${merge%%;*}
echo "merge: job $merge after array $array"
if [ ${#wait[@]} -gt 0 ]; then
    # sbatch --wait returns 0 for a merge cancelled because a shard failed: ask its state.
    state=$(scontrol show job "$merge" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    echo "merge: $state"
    [ "$state" = COMPLETED ] || exit 1
fi
