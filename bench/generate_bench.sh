#!/bin/sh
# End-to-end `radar4d generate` throughput on the default scene library (issue 6): frames per
# second with thermal images and labels on the given thread count, the per-stage times, and
# what that means for a paper-sized dataset (67,345 frames). Scene loading (meshes, BVHs) is
# reported apart from the frame loop. As a yardstick of the machine, the simulator benchmark's
# frame rate is printed too (it was 106-108 frames/s on the 2-core machine of 2026-12-12).
#
#   bench/generate_bench.sh [BUILD_DIR] [FRAMES_PER_SCENE] [THREADS]
set -eu
build=${1:-build}
frames=${2:-8}
threads=${3:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

start=$(date +%s.%N)
"$build/radar4d" generate "$root"/scenes/*.yaml --frames "$frames" --threads "$threads" --out "$out/d" >"$out/stdout" 2>"$out/stderr"
end=$(date +%s.%N)
made=$(grep "generate: made" "$out/stderr" | sed 's/.*generate: //')
stages=$(grep "generate: per frame" "$out/stderr" | sed 's/.*generate: //')
fps=$(echo "$made" | sed -n 's/.*(\([0-9.]*\) frames\/s).*/\1/p')
scenes=$(ls "$root"/scenes/*.yaml | wc -l)
echo "radar4d generate: $scenes scenes x $frames frames, $threads threads ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
echo "  $made"
echo "  $stages"
awk -v s="$start" -v e="$end" 'BEGIN { printf "  whole command (scene loading, frames, indices): %.1f s\n", e - s }'
awk -v f="$fps" 'BEGIN { printf "  a paper-sized dataset (67,345 frames) at this rate: %.1f h (target < 2 h)\n", 67345 / f / 3600 }'
awk -v f="$fps" 'BEGIN { printf "  target >= 10 frames/s: %s (%.1f frames/s)\n", (f >= 10 ? "PASS" : "FAIL"), f }'
sed -n 's/^/  /p' "$out/stdout"
if [ -x "$build/bench/radar4d_sim_bench" ]; then
  yardstick=$("$build/bench/radar4d_sim_bench" --threads "$threads" 2>&1 | sed -n 's/^Summary: \([0-9.]*\) frames\/s.*/\1/p')
  echo "  machine yardstick: radar4d_sim_bench $yardstick frames/s today (106-108 on the 2026-12-12 machine)"
fi
