#!/usr/bin/python3
"""Scores a `radar4d run` folder independently of radar4d's metrics code, with NumPy.

Usage: check_run_metrics.py RUN_DIR DATASET4D_DIR SEQUENCE [THRESHOLD]

The predictions are RUN_DIR/frames/<frame>/probs.npy (softmax, 2x128x128), scored by argmax
(person where probs[1] > probs[0]) as "person", and the masks written beside them,
RUN_DIR/frames/<frame>/mask_pred.png (person 255), scored as "masks"; each mask must be
probs[1] > float32(THRESHOLD) when a threshold is given, else the argmax. The ground truth is the
EA annotation of the same frame in a Dataset4d made by `radar4d generate` of the same scene and
seed (DATASET4D_DIR/SEQUENCE/annotations/dense/<frame>/elevation_azimuth.npy, one-hot 2x128x128,
channel 1 person). One confusion matrix over all predicted frames, then the paper's person
metrics (tmva4d.md): precision = TP / (TP + FP), recall = TP / (TP + FN), IoU = TP / (TP + FP +
FN), Dice = 2PR / (P + R + 1e-8), 0 for 0 / 0. Prints them as JSON with the frame count, and the
EA view's resolution oracle on the same annotations (its NumPy peer,
tests/infer/metrics/resolution_oracle_peer.py) as "resolution_oracle": {"threshold", "dice", "iou"},
and the radar points labelled person (1) in each predicted frame's radar.pcd (binary PCD read
here with NumPy) as "person_points_per_frame": {"median" (the lower middle), "min", "max"}.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "infer"))
from read_png16 import read_gray  # noqa: E402  (the tests' independent PNG decoder)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "infer", "metrics"))
import resolution_oracle_peer as oracle  # noqa: E402


def ratio(a, b):
    return float(a) / float(b) if b else 0.0


def person_points(pcd_file):
    data = open(pcd_file, "rb").read()
    start = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = dict(line.split(" ", 1) for line in data[:start].decode().splitlines() if not line.startswith("#"))
    fields, sizes, types = header["FIELDS"].split(), header["SIZE"].split(), header["TYPE"].split()
    kinds = {"F": "f", "U": "u", "I": "i"}
    dtype = np.dtype([(f, "<" + kinds[t] + s) for f, s, t in zip(fields, sizes, types)])
    points = np.frombuffer(data[start:start + dtype.itemsize * int(header["POINTS"])], dtype=dtype)
    return int(np.sum(points["label"] == 1))


def scores(counts):
    tp, fp, fn = counts
    precision, recall = ratio(tp, tp + fp), ratio(tp, tp + fn)
    dice = 2 * precision * recall / (precision + recall + 1e-8)
    return {"precision": precision, "recall": recall, "iou": ratio(tp, tp + fp + fn), "dice": dice}


def add(counts, predicted, truth):
    counts[0] += int(np.sum(predicted & truth))
    counts[1] += int(np.sum(predicted & ~truth))
    counts[2] += int(np.sum(~predicted & truth))


def main():
    run_dir, dataset, sequence = sys.argv[1:4]
    threshold = np.float32(sys.argv[4]) if len(sys.argv) > 4 else None
    argmax_counts, mask_counts = [0, 0, 0], [0, 0, 0]
    frames = 0
    oracle_counts = np.zeros((len(oracle.THRESHOLDS), 4), dtype=np.int64)
    points = []
    for name in sorted(os.listdir(os.path.join(run_dir, "frames"))):
        mask_file = os.path.join(run_dir, "frames", name, "mask_pred.png")
        if not os.path.exists(mask_file):
            continue
        _, rows = read_gray(mask_file, depth=8)
        written = np.array(rows, dtype=np.uint8) > 0
        probs = np.load(os.path.join(run_dir, "frames", name, "probs.npy"))
        argmax = probs[1] > probs[0]
        expected = argmax if threshold is None else probs[1] > threshold
        if not np.array_equal(written, expected):
            sys.exit("check_run_metrics.py: %s is not the %s of probs.npy" %
                     (mask_file, "argmax" if threshold is None else "probability above %s" % sys.argv[4]))
        annotation = np.load(os.path.join(dataset, sequence, "annotations", "dense", name, "elevation_azimuth.npy"))
        truth = annotation[1] > 0.5
        oracle.add(oracle_counts, oracle.labels_of(annotation))
        points.append(person_points(os.path.join(run_dir, "frames", name, "radar.pcd")))
        if written.shape != truth.shape:
            sys.exit("check_run_metrics.py: %s is %s, the annotation %s" % (mask_file, written.shape, truth.shape))
        add(argmax_counts, argmax, truth)
        add(mask_counts, written, truth)
        frames += 1
    print(json.dumps({"frames": frames, "person": scores(argmax_counts), "masks": scores(mask_counts),
                      "resolution_oracle": oracle.best_of(oracle_counts),
                      "person_points_per_frame": {"median": sorted(points)[(len(points) - 1) // 2],
                                                  "min": min(points), "max": max(points)}}))


if __name__ == "__main__":
    main()
