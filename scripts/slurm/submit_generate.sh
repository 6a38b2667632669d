#!/usr/bin/env bash
# Submits a sharded radar4d generate to Slurm (scripts/slurm/README.md):
#
#   submit_generate.sh N DIR SCENE... [-- GENERATE_OPTIONS...]
#
# queues a job array of N tasks (generate_array.sbatch: task K makes shard K/N into DIR) and a
# merge job (merge.sbatch) that starts when every task has succeeded, and is cancelled if one
# fails. GENERATE_OPTIONS (after --) go to every shard: --frames, --seed, --realization,
# --split-ratios, --split-seed, --resume, --threads (not --out, --shard or --merge, which the
# scripts set). Prints the two job ids on stdout, "ARRAY_JOB_ID MERGE_JOB_ID".
#
# Environment:
#   RADAR4D                    the radar4d binary, as the compute nodes see it (default: radar4d on PATH)
#   RADAR4D_SBATCH_ARGS        extra sbatch options for both jobs, e.g. "--partition=cpu --time=2:00:00"
#   RADAR4D_ARRAY_SBATCH_ARGS  extra sbatch options for the array only, e.g. "--cpus-per-task=4"
#   RADAR4D_ARRAY_LIMIT        run at most this many shards at once (--array=1-N%LIMIT)
#   RADAR4D_SLURM_LOGS         folder of the job logs (default: ./slurm-logs)
#   SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...  read by sbatch itself
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
die() {
  echo "submit_generate: $*" >&2
  exit 2
}
usage() {
  echo "usage: submit_generate.sh N DIR SCENE... [-- GENERATE_OPTIONS...]" >&2
  exit 2
}

[ $# -ge 3 ] || usage
n=$1
dir=$2
shift 2
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N ($n) must be a whole number of shards, 1 or more"
[ -n "$dir" ] || usage

scenes=()
options=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then
    shift
    options=("$@")
    break
  fi
  scenes+=("$1")
  shift
done
[ ${#scenes[@]} -gt 0 ] || die "no scene given"
for scene in "${scenes[@]}"; do
  case $scene in
    -*) die "$scene: options go after --, e.g. submit_generate.sh $n $dir SCENE... -- --frames 8" ;;
  esac
  [ -f "$scene" ] || die "scene $scene: no such file (paths are relative to this folder, where the jobs run too)"
done
for option in ${options[@]+"${options[@]}"}; do
  case $option in
    --out|--out=*|--shard|--shard=*|--merge|--merge=*) die "$option: the scripts set --out, --shard and --merge" ;;
  esac
done

# shellcheck source=submit_common.sh
source "$here/submit_common.sh"
prepare_submission submit_generate "$n"
# The tasks take N from the array (SLURM_ARRAY_TASK_COUNT); a stale RADAR4D_SHARDS must not win.
unset RADAR4D_SHARDS

array_id=$(sbatch --parsable --array="$array" --output="$logs/generate-%A_%a.out" \
  ${common[@]+"${common[@]}"} ${array_only[@]+"${array_only[@]}"} \
  "$here/generate_array.sbatch" "$dir" "${scenes[@]}" ${options[@]+"${options[@]}"}) ||
  die "sbatch of the generate array failed"
array_id=${array_id%%;*}  # --parsable prints "id" or "id;cluster"
if ! merge_id=$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="$logs/merge-%j.out" ${common[@]+"${common[@]}"} "$here/merge.sbatch" "$dir"); then
  echo "submit_generate: array job $array_id is queued, but sbatch of the merge failed; merge by hand:" >&2
  echo "  sbatch --dependency=afterok:$array_id $here/merge.sbatch $dir" >&2
  exit 1
fi
merge_id=${merge_id%%;*}

echo "submit_generate: array job $array_id: $n shards of $radar4d generate into $dir (logs: $logs/generate-${array_id}_K.out)" >&2
echo "submit_generate: merge job $merge_id after it (log: $logs/merge-$merge_id.out)" >&2
echo "$array_id $merge_id"
