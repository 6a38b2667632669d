#!/bin/sh
# Regenerates the shipped model, assets/models/default/, from scratch: a Dataset4d from the
# scene library and the training variations (scenes/*.yaml and assets/models/training/*.yaml,
# 120 frames each: 158 sequences, 9,350 frames), split by split group (a scene, its clear twin
# and each sweep's points are one group each), stratified by action and visibility with split
# seed 119, so the Test groups share no sequence with training; TMVA4D-CNN-5 at width 1/8
# trained for 6,000 steps in stops of 500; each stop's checkpoint scored on Validation by the
# person Dice of the masks it writes, at the person decision threshold that Validation chooses
# for it, and the best stop shipped; its Test-split metrics broken down by scene tags; and a
# `radar4d run` of the built-in scene (which is in neither) as a figure. An interrupted run
# continues where it stopped (generate, train and the stops all resume). On 2 cores, 9–17 min
# of generating and about 115 min of training and scoring.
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

# The stops. train's own best.ckpt keeps the paper's rule (validation mean Dice at argmax); the
# shipped stop is chosen by what `run`, `infer` and `stress` write, the masks at the threshold.
steps=6000
stops="$work/stops"
mkdir -p "$stops"
: >"$stops/scores.txt"
best_dice=0
best_step=
n=500
while [ "$n" -le "$steps" ]; do
  if [ ! -f "$stops/validation-$n.txt" ]; then
    resume=""
    [ -f "$work/run/last.ckpt" ] && resume="--resume"
    "$radar4d" train "$work/dataset" --model tmva4d-cnn-5 --width 0.125 --batch 6 --lr 2e-3 --lr-decay 0.8 \
      --lr-decay-epochs 1 --epochs 8 --max-steps "$n" --val-every 500 --seed 1 --threads 2 $resume --out "$work/run"
    "$radar4d" eval "$work/dataset" --checkpoint "$work/run/last.ckpt" --split Validation \
      --choose-threshold "$stops/step$n.ckpt" --threads 2 --out "$stops/validation-$n.json" >"$stops/validation-$n.part"
    # A run killed between a stop's log row and its checkpoint leaves last.ckpt a stop behind, and
    # train (above) redoes those steps; a run already past this stop (made without the stops) has
    # no checkpoint of it left, and is refused rather than scored as another step.
    if ! "$radar4d" models show "$stops/step$n.ckpt" | grep -q "\"step\": $n,"; then
      echo "make_default_model.sh: $work/run/last.ckpt is not step $n; remove $work/run and $stops to train again" >&2
      exit 1
    fi
    mv "$stops/validation-$n.part" "$stops/validation-$n.txt"
  fi
  # "chosen person threshold 0.90 (dice 0.6294); checkpoint with it written to ..."
  scored=$(sed -n 's/^chosen person threshold \([0-9.]*\) (dice \([0-9.]*\)).*/\1 \2/p' "$stops/validation-$n.txt")
  if [ -z "$scored" ]; then
    echo "make_default_model.sh: no chosen threshold in $stops/validation-$n.txt" >&2
    exit 1
  fi
  threshold=${scored% *}
  dice=${scored#* }
  echo "step $n: Validation person Dice $dice at threshold $threshold" | tee -a "$stops/scores.txt"
  if awk "BEGIN { exit !($dice > $best_dice) }"; then
    best_dice=$dice
    best_step=$n
  fi
  n=$((n + 500))
done
echo "shipped: step $best_step (Validation person Dice $best_dice at its threshold)" | tee -a "$stops/scores.txt"
shipped="$stops/step$best_step.ckpt"

"$radar4d" eval "$work/dataset" --checkpoint "$shipped" --split Test \
  --by environment motion visibility action group --threads 2 --out "$work/metrics-test.json" | tee "$work/eval-test.txt"

mkdir -p "$dest"
cp "$shipped" "$dest/model.ckpt"
cp "$work/run/log.csv" "$work/run/curves.png" "$work/metrics-test.json" "$work/eval-test.txt" "$stops/scores.txt" "$dest/"
# train records the dataset as it was named here (relative to the repository, as are the checkpoint
# stops), and run the scene's canonical path: the copies name it relative to the repository, so that
# the committed files hold no path of the machine they were made on.
relative() { sed "s|\"$PWD/|\"|g" "$1" >"$2"; }
relative "$work/run/summary.json" "$dest/summary.json"
"$radar4d" run --checkpoint "$dest/model.ckpt" --threads 2 --out "$work/demo"
cp "$work/demo/strip.png" "$dest/demo-strip.png"
relative "$work/demo/metrics.json" "$dest/demo-metrics.json"
