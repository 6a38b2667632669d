#!/usr/bin/env bash
#SBATCH --job-name=radar4d-stress
# One sweep point of radar4d stress per task of a Slurm job array (scripts/slurm/README.md).
#
#   sbatch --array=1-POINTS stress_array.sbatch SWEEP CHECKPOINT DIR [STRESS_OPTIONS...]
#
# Task K of the array runs
#   $RADAR4D stress SWEEP --checkpoint CHECKPOINT --out DIR --point K [STRESS_OPTIONS...]
# which makes DIR/points/<NN>/; the array's indices are the sweep's points, 1-based.
# Without --threads in the options LibTorch uses the CPUs Slurm gave the task (--cpus-per-task).
# When every point is done, stress_report.sbatch writes the report (submit_stress.sh queues both).
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=1-POINTS stress_array.sbatch SWEEP CHECKPOINT DIR [STRESS_OPTIONS...]" >&2
  exit 2
fi
sweep=$1
checkpoint=$2
out=$3
shift 3
radar4d=${RADAR4D:-radar4d}

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "stress_array.sbatch: not a Slurm array task; submit it with sbatch --array=1-POINTS" >&2
  exit 2
fi
k=$SLURM_ARRAY_TASK_ID

args=("$@")
threads_given=0
for arg in "$@"; do
  case $arg in
    --threads|--threads=*) threads_given=1 ;;
  esac
done
cpus=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-}}
if [ "$threads_given" -eq 0 ] && [ -n "$cpus" ]; then
  args+=(--threads "$cpus")
fi

echo "radar4d-stress: job ${SLURM_ARRAY_JOB_ID:-?} point $k on $(hostname): $radar4d stress $sweep --checkpoint $checkpoint --out $out --point $k ${args[*]}"
exec "$radar4d" stress "$sweep" --checkpoint "$checkpoint" --out "$out" --point "$k" "${args[@]}"
