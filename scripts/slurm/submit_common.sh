# What submit_generate.sh and submit_stress.sh share, sourced by both after they set `die`:
# prepare_submission NAME TASKS checks that sbatch is here (and warns when the radar4d the jobs
# run is not), and sets `radar4d`, the sbatch options `common` (RADAR4D_SBATCH_ARGS, both jobs)
# and `array_only` (RADAR4D_ARRAY_SBATCH_ARGS), the `array` spec 1-TASKS (with
# %RADAR4D_ARRAY_LIMIT) and the absolute `logs` folder (RADAR4D_SLURM_LOGS, default ./slurm-logs).
prepare_submission() {
  local name=$1 tasks=$2
  radar4d=${RADAR4D:-radar4d}
  if ! command -v "$radar4d" >/dev/null 2>&1; then
    echo "$name: warning: $radar4d is not found here; the compute nodes need it (set RADAR4D)" >&2
  fi
  command -v sbatch >/dev/null 2>&1 || die "sbatch not found: is this a Slurm login node?"
  read -r -a common <<<"${RADAR4D_SBATCH_ARGS:-}"
  read -r -a array_only <<<"${RADAR4D_ARRAY_SBATCH_ARGS:-}"
  array="1-$tasks"
  if [ -n "${RADAR4D_ARRAY_LIMIT:-}" ]; then
    [[ $RADAR4D_ARRAY_LIMIT =~ ^[1-9][0-9]*$ ]] || die "RADAR4D_ARRAY_LIMIT ($RADAR4D_ARRAY_LIMIT) must be a whole number, 1 or more"
    array="$array%$RADAR4D_ARRAY_LIMIT"
  fi
  logs=${RADAR4D_SLURM_LOGS:-slurm-logs}
  mkdir -p "$logs"
  logs=$(cd "$logs" && pwd)
}
