#!/usr/bin/env bash
#SBATCH --job-name=radar4d-stress-report
# Writes report.md, report.html and report.json of a sweep whose points (stress_array.sbatch) are
# all done (scripts/slurm/README.md):
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID stress_report.sbatch SWEEP CHECKPOINT DIR [STRESS_OPTIONS...]
#
# runs $RADAR4D stress SWEEP --checkpoint CHECKPOINT --out DIR --report [STRESS_OPTIONS...].
# It fails, naming the point, if a point has not run.
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --dependency=afterok:ARRAY_JOB_ID stress_report.sbatch SWEEP CHECKPOINT DIR [STRESS_OPTIONS...]" >&2
  exit 2
fi
sweep=$1
checkpoint=$2
out=$3
shift 3
radar4d=${RADAR4D:-radar4d}

echo "radar4d-stress-report: job ${SLURM_JOB_ID:-?} on $(hostname): $radar4d stress $sweep --checkpoint $checkpoint --out $out --report $*"
exec "$radar4d" stress "$sweep" --checkpoint "$checkpoint" --out "$out" --report "$@"
