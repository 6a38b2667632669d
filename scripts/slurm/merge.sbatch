#!/usr/bin/env bash
#SBATCH --job-name=radar4d-merge
# Writes the indices and statistics of a Dataset4d whose shards (generate_array.sbatch) are all
# done (scripts/slurm/README.md):
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch DIR
#
# runs $RADAR4D generate --merge DIR. It fails, naming the frame, if a shard is not finished.
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch DIR" >&2
  exit 2
fi
radar4d=${RADAR4D:-radar4d}

echo "radar4d-merge: job ${SLURM_JOB_ID:-?} on $(hostname): $radar4d generate --merge $1"
exec "$radar4d" generate --merge "$1"
