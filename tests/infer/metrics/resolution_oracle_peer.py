#!/usr/bin/env python3
"""The EA view's resolution oracle in NumPy, written from its definition
(infer/metrics/resolution_oracle.hpp), to check the C++ one.

  resolution_oracle_peer.py masks MASK.npy...           confusion counts over these masks
  resolution_oracle_peer.py dataset ROOT SPLIT FRAMES   over a Dataset4d split's evaluated frames
                                                        (each sequence's from frame FRAMES - 1 on)

MASK.npy: (128, 128) labels or a (2, 128, 128) one-hot annotation. Prints JSON: per threshold
{"threshold", "tp", "fp", "fn", "tn"}, and the best threshold's person Dice and IoU as
the paper's code computes them.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "heatmap"))
from reference_projection import py_round, resize_linear  # noqa: E402  (the projection's peer)

THRESHOLDS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
WIDTH, HEIGHT = 640, 512


def cells_of_mask_pixels(width, height):
    # The labels' resizes W x H -> 512 x 512 -> 128 x 128 are OpenCV INTER_NEAREST: destination x
    # reads source floor(x * src / dst). Each mask pixel's thermal pixel is binned as a point.
    def source(x, src, dst):
        return min(int(np.floor(x * (src / dst))), src - 1)
    rows = [source(source(r, 512, 128), height, 512) for r in range(128)]
    cols = [source(source(c, 512, 128), width, 512) for c in range(128)]
    e = np.array([py_round(v * 27 / (height - 1)) for v in rows], dtype=np.int64)
    a = np.array([py_round(u * 43 / (width - 1)) for u in cols], dtype=np.int64)
    return e[:, None] * 44 + a[None, :]


CELL = cells_of_mask_pixels(WIDTH, HEIGHT).ravel()
PIXELS = np.bincount(CELL, minlength=28 * 44).astype(np.float64)


def labels_of(array):
    return (array[1] if array.ndim == 3 else array).astype(np.int64).ravel()


def add(counts, labels):
    person = np.bincount(CELL, weights=labels.astype(np.float64), minlength=28 * 44)
    fraction = np.divide(person, PIXELS, out=np.zeros_like(person), where=PIXELS > 0)
    up = resize_linear(fraction.reshape(28, 44), (128, 128)).ravel()
    truth = labels == 1
    for k, t in enumerate(THRESHOLDS):
        predicted = up >= t
        counts[k] += [np.sum(predicted & truth), np.sum(predicted & ~truth), np.sum(~predicted & truth),
                      np.sum(~predicted & ~truth)]


def best_of(counts):
    best = None
    for t, (tp, fp, fn, _) in zip(THRESHOLDS, counts.tolist()):
        precision = tp / (tp + fp) if tp + fp else 0.0
        recall = tp / (tp + fn) if tp + fn else 0.0
        dice = 2 * precision * recall / (precision + recall + 1e-8)
        iou = tp / (tp + fp + fn) if tp + fp + fn else 0.0
        if best is None or dice > best["dice"]:
            best = {"threshold": t, "dice": dice, "iou": iou}
    return best


def report(counts):
    thresholds = [{"threshold": t, "tp": tp, "fp": fp, "fn": fn, "tn": tn}
                  for t, (tp, fp, fn, tn) in zip(THRESHOLDS, counts.tolist())]
    print(json.dumps({"thresholds": thresholds, "best": best_of(counts)}))


def main(argv):
    counts = np.zeros((len(THRESHOLDS), 4), dtype=np.int64)
    if len(argv) >= 2 and argv[1] == "masks":
        for path in argv[2:]:
            add(counts, labels_of(np.load(path)))
    elif len(argv) == 5 and argv[1] == "dataset":
        root, split, frames = argv[2], argv[3], int(argv[4])
        splits = json.load(open(os.path.join(root, "data_seq_ref.json")))
        index = json.load(open(os.path.join(root, "light_dataset_frame_oriented.json")))
        for sequence in sorted(index):
            if split != "all" and splits[sequence]["split"] != split:
                continue
            for frame in index[sequence][frames - 1:]:
                path = os.path.join(root, sequence, "annotations", "dense", frame, "elevation_azimuth.npy")
                add(counts, labels_of(np.load(path)))
    else:
        sys.exit(__doc__)
    report(counts)


if __name__ == "__main__":
    main(sys.argv)
