#!/bin/bash
# The merge of a sharded tiedarch study, submitted with --dependency=afterok:<array job>:
# the shard files in the folder given (default shards) become the outputs the shards'
# command line names, exactly as the unsharded run writes them.
#SBATCH --job-name=tiedarch-merge
#SBATCH --output=tiedarch-merge-%j.out
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
exec "${TIEDARCH:-tiedarch}" merge "${1:-shards}"
