#!/bin/sh
# Regenerates the shipped model, assets/models/default/, from scratch: a Dataset4d from the
# scene library (scenes/*.yaml, 200 frames each, split by sequence with the default ratios, so
# the Test scenes share no sequence with training), TMVA4D-CNN-5 at width 1/8 trained on it, its
# Test-split metrics broken down by scene tags, and a `radar4d run` of the built-in scene (which
# is not in the library) as a figure. An interrupted run continues where it stopped (generate and
# train both resume). About 10 min of generating and 1.7 h of training on 2 cores.
#
#   assets/models/make_default_model.sh [BUILD_DIR] [WORK_DIR]
set -eu
# Paths relative to the repository, so the files it copies record no absolute path.
cd "$(dirname "$0")/../.."
build=${1:-build}
work=${2:-out/default-model}
radar4d="$build/radar4d"
dest=assets/models/default

resume=""
[ -d "$work/dataset/Dataset4d" ] && resume="--resume"
"$radar4d" generate scenes/*.yaml --frames 200 --threads 2 $resume --out "$work/dataset"

resume=""
[ -f "$work/run/last.ckpt" ] && resume="--resume"
"$radar4d" train "$work/dataset" --model tmva4d-cnn-5 --width 0.125 --batch 6 --lr 2e-3 --lr-decay 0.8 \
  --lr-decay-epochs 1 --epochs 12 --val-every 250 --seed 1 --threads 2 $resume --out "$work/run"

"$radar4d" eval "$work/dataset" --checkpoint "$work/run/best.ckpt" --split Test \
  --by environment motion visibility action --threads 2 --out "$work/metrics-test.json" | tee "$work/eval-test.txt"

mkdir -p "$dest"
cp "$work/run/best.ckpt" "$dest/model.ckpt"
cp "$work/run/log.csv" "$work/run/curves.png" "$work/run/summary.json" "$work/metrics-test.json" "$work/eval-test.txt" "$dest/"
"$radar4d" run --checkpoint "$dest/model.ckpt" --threads 2 --out "$work/demo"
cp "$work/demo/strip.png" "$dest/demo-strip.png"
cp "$work/demo/metrics.json" "$dest/demo-metrics.json"
