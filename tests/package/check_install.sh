#!/bin/sh
# Packaging (issue 9): installs BUILD_DIR into a temporary prefix and checks that the
# installation stands on its own: its layout; a project outside the build (consumer/) that
# finds it with find_package(radar4d) and uses radar4d::sim, radar4d::infer and radar4d::render;
# the installed radar4d loading its networks module from PREFIX/lib/radar4d; and the installed
# `radar4d run` (built-in scene, shipped model) from another working directory, reading its
# scene and meshes from PREFIX/share/radar4d, not from the source tree (checked with strace
# where it works).
#   check_install.sh BUILD_DIR SOURCE_DIR
set -u
build_dir=$(cd "$1" && pwd) || exit 2
source_dir=$(cd "$2" && pwd) || exit 2
fail() { echo "package: $*"; exit 1; }
# Only the installation's own lookups.
unset RADAR4D_NETWORKS_MODULE RADAR4D_DATA_DIR RADAR4D_ASSETS_DIR

tmp_root=${TMPDIR:-/tmp}
case "$tmp_root/" in "$source_dir"/*) tmp_root=/tmp ;; esac  # the checks below look for $source_dir
tmp=$(mktemp -d "$tmp_root/radar4d-package.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM
prefix="$tmp/prefix"

cmake --install "$build_dir" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
  { tail -20 "$tmp/install.log"; fail "cmake --install failed"; }

for file in bin/radar4d lib/radar4d/libradar4d_networks.so \
    share/radar4d/scenes/demo/mine_dust_walk.yaml share/radar4d/scenes/yard_demo.yaml \
    share/radar4d/scenes/stress/distance.yaml share/radar4d/assets/models/default/model.ckpt \
    share/radar4d/assets/people/humanoid.glb share/radar4d/assets/environments/mine.glb \
    share/radar4d/assets/primitives/box.obj share/radar4d/assets/props/wheel_loader.glb \
    lib/cmake/radar4d/radar4dConfig.cmake lib/cmake/radar4d/radar4dConfigVersion.cmake \
    lib/cmake/radar4d/radar4dTargets.cmake lib/libradar4d_sim.a lib/libradar4d_infer.a \
    lib/libradar4d_infer_data.a lib/libradar4d_render.a include/radar4d/core/radar_point.hpp \
    include/radar4d/sim/simulator.hpp include/radar4d/infer/heatmap/heatmaps.hpp \
    include/radar4d/render/panels.hpp; do
  [ -f "$prefix/$file" ] || fail "the installation has no $file"
done
[ -x "$prefix/bin/radar4d" ] || fail "bin/radar4d is not executable"
# No tests, benchmarks, tools or sources.
extra=$(find "$prefix" \( -name 'test_*' -o -name '*bench*' -o -name 'radar4d_make_assets' -o -name '*.cpp' \
  -o -name 'CMakeLists.txt' \) -print | head -5)
[ -z "$extra" ] || fail "the installation holds files it should not: $extra"
# The exported targets name no folder of the source or build tree.
if grep -rlF "$source_dir" "$prefix/lib/cmake/radar4d" >/dev/null; then
  grep -rnF "$source_dir" "$prefix/lib/cmake/radar4d" | head -5
  fail "lib/cmake/radar4d refers to the source or build tree"
fi

# A project of its own, from the installation only.
cmake -S "$source_dir/tests/package/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer-configure.log" 2>&1 ||
  { tail -30 "$tmp/consumer-configure.log"; fail "the consumer does not configure against the installation"; }
cmake --build "$tmp/consumer" -j2 >"$tmp/consumer-build.log" 2>&1 ||
  { tail -40 "$tmp/consumer-build.log"; fail "the consumer does not build against the installation"; }
consumer=$(cd / && "$tmp/consumer/radar4d_consumer" "$tmp/panel.png" 2>&1) ||
  { echo "$consumer"; fail "the consumer failed"; }
echo "$consumer"
echo "$consumer" | grep -q '^consumer: [1-9][0-9]* points' || fail "the consumer printed no points"
[ -s "$tmp/panel.png" ] || fail "the consumer wrote no panel"

# The installed binary finds its networks module in PREFIX/lib/radar4d.
"$prefix/bin/radar4d" models show "$prefix/share/radar4d/assets/models/default/model.ckpt" >"$tmp/show.log" 2>&1 ||
  { cat "$tmp/show.log"; fail "the installed radar4d models show failed"; }
grep -q 'tmva4d-' "$tmp/show.log" || { cat "$tmp/show.log"; fail "models show names no variant"; }
head -1 "$tmp/show.log"

# The main job from another working directory, with the installation's data only.
trace=""
if command -v strace >/dev/null 2>&1 && strace -f -o /dev/null true >/dev/null 2>&1; then
  trace="strace -f -e trace=open,openat -o $tmp/run.trace"
fi
(cd / && $trace "$prefix/bin/radar4d" run --frames 6 --out "$tmp/run") >"$tmp/run.log" 2>&1 ||
  { cat "$tmp/run.log"; fail "the installed radar4d run failed"; }
cat "$tmp/run.log"
grep -q "person dice" "$tmp/run.log" || fail "the installed radar4d run printed no person dice"
[ -s "$tmp/run/strip.png" ] || fail "the installed radar4d run wrote no strip.png"
grep -qF "$prefix/share/radar4d/assets/" "$tmp/run/scene.yaml" ||
  fail "the installed run's scene.yaml names no mesh under $prefix/share/radar4d/assets"
if grep -qF "$source_dir/" "$tmp/run/scene.yaml"; then fail "the installed run took meshes from $source_dir"; fi
if [ -n "$trace" ]; then
  # Every file opened: none of the source or build tree.
  opened=$(grep -v ENOENT "$tmp/run.trace" | grep -F "\"$source_dir/" | head -5)
  [ -z "$opened" ] || { echo "$opened"; fail "the installed radar4d run opened files of $source_dir"; }
  grep -qF "\"$prefix/share/radar4d/scenes/demo/mine_dust_walk.yaml\"" "$tmp/run.trace" ||
    fail "the installed radar4d run did not open share/radar4d/scenes/demo/mine_dust_walk.yaml"
  grep -qF "\"$prefix/lib/radar4d/libradar4d_networks.so\"" "$tmp/run.trace" ||
    fail "the installed radar4d run did not open lib/radar4d/libradar4d_networks.so"
  echo "package: the installed run opened nothing under $source_dir (strace)"
fi
echo "package: installed, consumer built and ran, installed radar4d runs from $prefix"
