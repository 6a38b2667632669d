#!/bin/sh
# Regenerates the shipped model, assets/models/default/, from scratch: a Dataset4d from the
# scene library and the training variations (scenes/*.yaml and assets/models/training/*.yaml,
# 120 frames each: 158 sequences, 9,350 frames), split by split group (a scene, its clear twin
# and each sweep's points are one group each), stratified by action and visibility with split
# seed 119, so the Test groups share no sequence with training; TMVA4D-CNN-5 at width 1/8
# trained on it for 2,000 steps, validated every 500, keeping the best validation (the paper's
# mean Dice at argmax) with the person decision threshold that validation chose; its Test-split
# metrics broken down by scene tags; and a `radar4d run` of the built-in scene (which is in
# neither) as a figure. An interrupted run continues where it stopped (generate and train both
# resume). On 2 cores, 9–17 min of generating and 35–70 min of training, by machine.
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
"$radar4d" generate scenes/*.yaml assets/models/training/*.yaml --frames 120 --stratify action visibility \
  --split-seed 119 --threads 2 $resume --out "$work/dataset"

resume=""
[ -f "$work/run/last.ckpt" ] && resume="--resume"
"$radar4d" train "$work/dataset" --model tmva4d-cnn-5 --width 0.125 --batch 6 --lr 2e-3 --lr-decay 0.8 \
  --lr-decay-epochs 1 --epochs 8 --max-steps 2000 --val-every 500 --seed 1 --threads 2 $resume --out "$work/run"

"$radar4d" eval "$work/dataset" --checkpoint "$work/run/best.ckpt" --split Test \
  --by environment motion visibility action group --threads 2 --out "$work/metrics-test.json" | tee "$work/eval-test.txt"

mkdir -p "$dest"
cp "$work/run/best.ckpt" "$dest/model.ckpt"
cp "$work/run/log.csv" "$work/run/curves.png" "$work/metrics-test.json" "$work/eval-test.txt" "$dest/"
# train records the dataset's canonical path and run the scene's: the copies name them relative to
# the repository, so that the committed files hold no path of the machine they were made on.
relative() { sed "s|\"$PWD/|\"|g" "$1" >"$2"; }
relative "$work/run/summary.json" "$dest/summary.json"
"$radar4d" run --checkpoint "$dest/model.ckpt" --threads 2 --out "$work/demo"
cp "$work/demo/strip.png" "$dest/demo-strip.png"
relative "$work/demo/metrics.json" "$dest/demo-metrics.json"
