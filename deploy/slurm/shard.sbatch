#!/bin/bash
# One shard of a tiedarch study: one task of a job array. The array index is the shard
# (`--shard env` reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN),
# so the array may be 0-based or 1-based. The arguments are tiedarch's, e.g.
#   sbatch --array=1-8 deploy/slurm/shard.sbatch sweep --study study.toml --csv rows.csv
#SBATCH --job-name=tiedarch-shard
#SBATCH --output=tiedarch-shard-%A_%a.out
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
exec "${TIEDARCH:-tiedarch}" "$@" --shard env
