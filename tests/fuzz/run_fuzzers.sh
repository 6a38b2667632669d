#!/bin/sh
# Runs libFuzzer targets for a while each and prints what they did.
#
#   tests/fuzz/run_fuzzers.sh FUZZ_DIR SECONDS [FORMAT...]
#
# FUZZ_DIR holds the fuzz_<format> programs (build-asan/fuzz after scripts/sanitized_checks.sh);
# FORMAT is scene, sweep, pcd, npy, calibration or checkpoint (default: all six, one after the
# other). Each target starts from its committed seeds (tests/fuzz/corpus/<format>/) and the
# repository's own files of its kind (the scene library, tests/bad-inputs/...); what it adds goes
# to a temporary folder, so the committed corpora stay as they are. A finding (sanitizer report,
# uncaught exception other than InputError, crash, a timeout of 10 s or 4 GiB of memory) is kept
# under $RADAR4D_FUZZ_ARTIFACTS (default ./fuzz-artifacts/) and makes the script exit 1.
# The last line per target: "fuzz <format>: <execs> execs in <s> s, <n> corpus units, no finding".
set -u
fuzz_dir=$1
seconds=$2
shift 2
[ $# -gt 0 ] || set -- scene sweep pcd npy calibration checkpoint
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
artifacts=${RADAR4D_FUZZ_ARTIFACTS:-$PWD/fuzz-artifacts}
mkdir -p "$artifacts"
# Findings abort at once with a symbolised stack; leaks at exit are findings too.
# (intercept_tls_get_addr=0: see scripts/sanitized_checks.sh.)
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1:intercept_tls_get_addr=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside the libraries we do not build, each explained there.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0}"

seeds_of() {
  case $1 in
    scene) echo "$root/scenes $root/tests/data/bad_scenes $root/tests/bad-inputs/scene" ;;
    sweep) echo "$here/corpus/sweep $root/tests/bad-inputs/sweep $root/scenes/stress" ;;
    pcd) echo "$here/corpus/pcd $root/tests/bad-inputs/pcd $root/tests/bad-inputs/good/recording" ;;
    npy) echo "$here/corpus/npy $root/tests/bad-inputs/npy" ;;
    calibration) echo "$here/corpus/calibration $root/tests/bad-inputs/calib" ;;
    checkpoint) echo "$here/corpus/checkpoint $root/tests/bad-inputs/checkpoint" ;;
    *) return 1 ;;
  esac
}

status=0
for format in "$@"; do
  program="$fuzz_dir/fuzz_$format"
  if ! seeds=$(seeds_of "$format") || [ ! -x "$program" ]; then
    echo "fuzz $format: no such target ($program)" >&2
    status=1
    continue
  fi
  work=$(mktemp -d)
  log="$work/log"
  # shellcheck disable=SC2086  # the seed folders are separate arguments
  "$program" "$work" $seeds -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=262144 \
    -print_final_stats=1 -artifact_prefix="$artifacts/${format}-" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  units=$(find "$work" -maxdepth 1 -type f ! -name log | wc -l)
  if [ $rc -eq 0 ]; then
    echo "fuzz $format: ${execs:-?} execs in $seconds s, $units new corpus units, no finding"
  else
    tail -60 "$log"
    echo "fuzz $format: FINDING (exit $rc) after ${execs:-?} execs; input kept under $artifacts/${format}-*" >&2
    status=1
  fi
  rm -rf "$work"
done
exit $status
