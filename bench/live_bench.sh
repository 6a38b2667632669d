#!/bin/sh
# `radar4d run --live` at the built-in scene with the shipped model (issue 8): the rate it
# achieves paced at the scene's frame rate (target >= 8 Hz, the paper's live figure on a desktop
# GPU), the per-stage latency table, and the same run unpaced, which shows how fast the
# pipeline can go on this machine. The file-based `radar4d run` of the same scene is timed as
# the peer: what a user would script from simulate, infer and render without a live loop.
#
#   bench/live_bench.sh [BUILD_DIR] [FRAMES]
set -eu
build=${1:-build}
frames=${2:-60}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "radar4d run --live: built-in scene, shipped model, $frames frames ($(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
"$build/radar4d" run --live --frames "$frames" --out "$out/paced" >"$out/paced.txt" 2>"$out/paced.err"
sed 's/^/  /' "$out/paced.txt"
hz=$(sed -n 's/.*live: [0-9]* frames, \([0-9.]*\) Hz achieved.*/\1/p' "$out/paced.txt")
awk -v f="$hz" 'BEGIN { printf "  target >= 8 Hz paced: %s (%.2f Hz)\n", (f >= 8 ? "PASS" : "FAIL"), f }'
echo "unpaced (--live-rate 0):"
"$build/radar4d" run --live --live-rate 0 --frames "$frames" --out "$out/unpaced" >"$out/unpaced.txt" 2>"$out/unpaced.err"
sed 's/^/  /' "$out/unpaced.txt"
start=$(date +%s.%N)
"$build/radar4d" run --frames "$frames" --threads 2 --out "$out/files" >"$out/files.txt" 2>"$out/files.err"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" -v n="$frames" \
  'BEGIN { printf "peer, file-based radar4d run of the same frames: %.1f s, %.2f frames/s\n", e - s, n / (e - s) }'
