#!/usr/bin/env bash
# Submits a radar4d stress sweep to Slurm, one sweep point per task (scripts/slurm/README.md):
#
#   submit_stress.sh POINTS SWEEP CHECKPOINT DIR [-- STRESS_OPTIONS...]
#
# queues a job array of POINTS tasks (stress_array.sbatch: task K runs point K into
# DIR/points/<NN>/) and a report job (stress_report.sbatch: report.md, report.html, report.json)
# that starts when every task has succeeded, and is cancelled if one fails. POINTS is the number
# of points of the sweep (the product of its axes' value counts; a wrong count fails: too many
# tasks are refused by --point, too few leave the report a point short). STRESS_OPTIONS (after --)
# go to every task and to the report: --frames, --live, --threads, --device (not --checkpoint,
# --out, --point or --report, which the scripts set). Prints the two job ids on stdout,
# "ARRAY_JOB_ID REPORT_JOB_ID".
#
# Environment: as submit_generate.sh (RADAR4D, RADAR4D_SBATCH_ARGS, RADAR4D_ARRAY_SBATCH_ARGS,
# RADAR4D_ARRAY_LIMIT, RADAR4D_SLURM_LOGS, and sbatch's own SBATCH_* variables).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
die() {
  echo "submit_stress: $*" >&2
  exit 2
}
usage() {
  echo "usage: submit_stress.sh POINTS SWEEP CHECKPOINT DIR [-- STRESS_OPTIONS...]" >&2
  exit 2
}

[ $# -ge 4 ] || usage
points=$1
sweep=$2
checkpoint=$3
dir=$4
shift 4
[[ $points =~ ^[1-9][0-9]*$ ]] || die "POINTS ($points) must be the sweep's number of points, 1 or more"
[ -n "$dir" ] || usage
options=()
if [ $# -gt 0 ]; then
  [ "$1" = "--" ] || die "$1: options go after --, e.g. submit_stress.sh $points $sweep $checkpoint $dir -- --frames 8"
  shift
  options=("$@")
fi
[ -f "$sweep" ] || die "sweep $sweep: no such file (paths are relative to this folder, where the jobs run too)"
[ -e "$checkpoint" ] || die "checkpoint $checkpoint: not found"
for option in ${options[@]+"${options[@]}"}; do
  case $option in
    --checkpoint|--checkpoint=*|--out|--out=*|--point|--point=*|--report)
      die "$option: the scripts set --checkpoint, --out, --point and --report" ;;
  esac
done

# shellcheck source=submit_common.sh
source "$here/submit_common.sh"
prepare_submission submit_stress "$points"
# The logs stay out of DIR: stress refuses an --out folder that holds anything but its own output.

array_id=$(sbatch --parsable --array="$array" --output="$logs/stress-%A_%a.out" \
  ${common[@]+"${common[@]}"} ${array_only[@]+"${array_only[@]}"} \
  "$here/stress_array.sbatch" "$sweep" "$checkpoint" "$dir" ${options[@]+"${options[@]}"}) ||
  die "sbatch of the stress array failed"
array_id=${array_id%%;*}  # --parsable prints "id" or "id;cluster"
if ! report_id=$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="$logs/stress-report-%j.out" ${common[@]+"${common[@]}"} \
  "$here/stress_report.sbatch" "$sweep" "$checkpoint" "$dir" ${options[@]+"${options[@]}"}); then
  echo "submit_stress: array job $array_id is queued, but sbatch of the report failed; report by hand:" >&2
  echo "  sbatch --dependency=afterok:$array_id $here/stress_report.sbatch $sweep $checkpoint $dir" >&2
  exit 1
fi
report_id=${report_id%%;*}

echo "submit_stress: array job $array_id: $points points of $radar4d stress $sweep into $dir/points (logs: $logs/stress-${array_id}_K.out)" >&2
echo "submit_stress: report job $report_id after it (log: $logs/stress-report-$report_id.out)" >&2
echo "$array_id $report_id"
