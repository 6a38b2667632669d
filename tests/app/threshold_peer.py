#!/usr/bin/python3
"""The person Dice per decision threshold, from `radar4d infer` output, with NumPy.

Usage: threshold_peer.py PREDICTIONS DATASET4D_DIR

For every PREDICTIONS/<sequence>/<frame>.probs.npy (softmax, 2x128x128) the ground truth is the
EA annotation DATASET4D_DIR/<sequence>/annotations/dense/<frame>/elevation_azimuth.npy (one-hot,
channel 1 person). For each threshold t = k / 20, k = 1 ... 19, person is probs[1] > float32(t)
(NumPy's comparison of a float32 array with a float32 scalar); one confusion count over every
frame, then the paper's Dice = 2PR / (P + R + 1e-8), 0 for 0 / 0. Prints
[{"threshold": t, "dice": d}, ...] as JSON.
"""
import json
import os
import sys

import numpy as np


def ratio(a, b):
    return a / b if b else 0.0


def main():
    predictions, dataset = sys.argv[1:3]
    thresholds = [k / 20.0 for k in range(1, 20)]
    counts = np.zeros((len(thresholds), 3), dtype=np.int64)
    for sequence in sorted(os.listdir(predictions)):
        folder = os.path.join(predictions, sequence)
        if sequence.startswith(".") or not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".probs.npy"):
                continue
            frame = name[: -len(".probs.npy")]
            person = np.load(os.path.join(folder, name))[1]
            truth = np.load(os.path.join(dataset, sequence, "annotations", "dense", frame, "elevation_azimuth.npy"))[1] > 0.5
            for k, t in enumerate(thresholds):
                predicted = person > np.float32(t)
                counts[k] += [np.sum(predicted & truth), np.sum(predicted & ~truth), np.sum(~predicted & truth)]
    rows = []
    for t, (tp, fp, fn) in zip(thresholds, counts.tolist()):
        precision, recall = ratio(tp, tp + fp), ratio(tp, tp + fn)
        rows.append({"threshold": t, "dice": 2 * precision * recall / (precision + recall + 1e-8)})
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
