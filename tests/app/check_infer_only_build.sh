#!/usr/bin/env bash
# The infer-only configuration (RADAR4D_INFER_ONLY=ON) configures with every non-header-only
# package but LibTorch made unfindable, links nothing but LibTorch, the C++ runtime and the
# system's basics, and builds its torch-free libraries. With `full`, it builds everything (the
# networks module compiles LibTorch code for minutes: a slow test) and runs the binary.
#   check_infer_only_build.sh SOURCE_DIR WORK_DIR [full]
set -u
source_dir="$1"
work_dir="$2"
mode="${3:-quick}"
full_radar4d="${4:-}"
fail() { echo "infer-only build: $*"; exit 1; }

rm -rf "$work_dir"
# Packages the full build needs and this one must not look for: with them disabled, a
# find_package of any of them fails the configure.
disabled=()
for package in embree TBB assimp yaml-cpp PCL OpenCV spdlog GTest benchmark VTK Boost; do
  disabled+=("-DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON")
done
cmake -S "$source_dir" -B "$work_dir" -DRADAR4D_INFER_ONLY=ON "${disabled[@]}" >"$work_dir.configure.log" 2>&1 ||
  { cat "$work_dir.configure.log"; fail "configure failed"; }
grep -q "Torch" "$work_dir/CMakeCache.txt" || fail "no Torch in the cache"

# What every target links and includes: nothing of the full build's libraries.
forbidden='embree|assimp|opencv|libpcl|pcl_|yaml-cpp|libtbb|TBB::|OSMesa|libGL\.so|libGLX|libspdlog|libfmt\.so|vtk|boost'
link_files=$(find "$work_dir" -name link.txt -o -name flags.make)
[ -n "$link_files" ] || fail "no link.txt or flags.make under $work_dir"
if hits=$(grep -liE "$forbidden" $link_files); then
  for file in $hits; do grep -noiE "$forbidden" "$file" | head -3 | sed "s|^|$file: |"; done
  fail "a target links or includes a library of the full build"
fi
for target in radar4d radar4d_networks radar4d_model radar4d_infer_data radar4d_networks_api; do
  grep -q "$target" "$work_dir/Makefile" || fail "no target $target"
done
for target in radar4d_sim radar4d_infer radar4d_render test_tmva4d; do
  if grep -q "^$target:" "$work_dir/Makefile"; then fail "target $target is configured"; fi
done

if [ "$mode" != full ]; then
  cmake --build "$work_dir" --target radar4d_infer_data radar4d_networks_api -j2 >"$work_dir.build.log" 2>&1 ||
    { tail -40 "$work_dir.build.log"; fail "build of the torch-free libraries failed"; }
  echo "infer-only build: configured without the full build's packages; links clean; torch-free libraries built"
  exit 0
fi

cmake --build "$work_dir" -j2 >"$work_dir.build.log" 2>&1 || { tail -40 "$work_dir.build.log"; fail "build failed"; }
# The shared objects each needs directly: LibTorch's and the C and C++ runtime's, nothing else
# (Debian's LibTorch itself pulls in OpenCV, TBB and more; a CUDA LibTorch does not).
allowed='^(libtorch|libtorch_cpu|libtorch_cuda|libc10|libc10_cuda|libstdc\+\+|libm|libgcc_s|libc|libdl|libpthread|ld-linux-x86-64)\.so'
for binary in "$work_dir/radar4d" "$work_dir/libradar4d_networks.so"; do
  needed=$(readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  [ -n "$needed" ] || fail "readelf lists no NEEDED entries of $binary"
  if extra=$(echo "$needed" | grep -vE "$allowed"); then echo "$extra"; fail "$binary needs more than LibTorch and the runtime"; fi
done
"$work_dir/radar4d" --help | grep -q "train" || fail "radar4d --help lists no train"
if "$work_dir/radar4d" --help | grep -qE "^\s+(simulate|generate|project|render|golden)\b"; then
  fail "the infer-only radar4d lists a simulation command"
fi
"$work_dir/radar4d" models --json | grep -q '"parameters": 7723650' || fail "models --json lacks CNN-5's 7,723,650 parameters"
"$work_dir/radar4d" simulate x >/dev/null 2>&1
[ $? -eq 2 ] || fail "radar4d simulate should exit 2 in the infer-only build"
[ -x "$full_radar4d" ] || fail "full mode needs the full build's radar4d (got '$full_radar4d')"
data="$work_dir/data"
"$full_radar4d" generate "$source_dir/scenes/yard_demo.yaml" --frames 6 --out "$data" \
  >"$work_dir.generate.log" 2>&1 || { cat "$work_dir.generate.log"; fail "generate failed"; }
"$work_dir/radar4d" train "$data" --model tmva4d-cnn-1 --width 0.0625 --epochs 1 --max-steps 2 --batch 1 --threads 2 \
  --out "$work_dir/run" >"$work_dir.train.log" 2>&1 || { cat "$work_dir.train.log"; fail "train failed"; }
[ -f "$work_dir/run/best.ckpt" ] && [ -f "$work_dir/run/log.csv" ] || fail "train wrote no best.ckpt or log.csv"
"$work_dir/radar4d" eval "$data" --checkpoint "$work_dir/run/best.ckpt" --split all --threads 2 \
  >"$work_dir.eval.log" 2>&1 || { cat "$work_dir.eval.log"; fail "eval failed"; }
grep -q '"dice"' "$work_dir/run/metrics-all.json" || fail "eval wrote no metrics-all.json with a dice"
"$work_dir/radar4d" infer "$data" --checkpoint "$work_dir/run/best.ckpt" --out "$work_dir/predicted" --threads 2 \
  >"$work_dir.infer.log" 2>&1 || { cat "$work_dir.infer.log"; fail "infer failed"; }
/usr/bin/python3 "$source_dir/tests/app/check_predictions.py" "$work_dir/predicted" || fail "the predictions do not check"
"$work_dir/radar4d" infer "$source_dir/scenes" --checkpoint "$work_dir/run/best.ckpt" --out "$work_dir/p2" >/dev/null 2>&1
[ $? -eq 2 ] || fail "infer of a non-Dataset4d folder should exit 2 in the infer-only build"
echo "infer-only build: built; radar4d and libradar4d_networks.so need only LibTorch and the runtime; models, train, eval and infer run"
