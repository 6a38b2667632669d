#!/usr/bin/env bash
#SBATCH --job-name=radar4d-generate
# One shard of a Dataset4d per task of a Slurm job array (scripts/slurm/README.md).
#
#   sbatch --array=1-N generate_array.sbatch DIR SCENE... [GENERATE_OPTIONS...]
#
# Task K of the array runs
#   $RADAR4D generate SCENE... [GENERATE_OPTIONS...] --out DIR --shard K/N
# where N is $RADAR4D_SHARDS, else the array's task count. The array's indices must be 1-N
# (shards are K/N with 1 <= K <= N). Set RADAR4D_SHARDS when the array is not the whole 1-N,
# e.g. when resubmitting failed shards: RADAR4D_SHARDS=16 sbatch --array=3,7 ...
# Without --threads in the options the shard uses the CPUs Slurm gave the task
# (--cpus-per-task), not every core of the node. When every shard is done, merge.sbatch
# writes the indices and statistics (submit_generate.sh queues both).
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=1-N generate_array.sbatch DIR SCENE... [GENERATE_OPTIONS...]" >&2
  exit 2
fi
out=$1
shift
radar4d=${RADAR4D:-radar4d}

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "generate_array.sbatch: not a Slurm array task; submit it with sbatch --array=1-N" >&2
  exit 2
fi
k=$SLURM_ARRAY_TASK_ID
n=${RADAR4D_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}
if ! [[ $n =~ ^[1-9][0-9]*$ ]] || [ "$k" -lt 1 ] || [ "$k" -gt "$n" ]; then
  echo "generate_array.sbatch: task $k of ${n:-?} shards: the array's indices must be 1-N (sbatch --array=1-N)" >&2
  exit 2
fi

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

echo "radar4d-generate: job ${SLURM_ARRAY_JOB_ID:-?} task $k/$n on $(hostname): $radar4d generate ${args[*]} --out $out --shard $k/$n"
exec "$radar4d" generate "${args[@]}" --out "$out" --shard "$k/$n"
