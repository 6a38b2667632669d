#!/usr/bin/python3
"""Checks the output of `radar4d infer` with NumPy and an independent PNG decoder.

Usage: check_predictions.py OUT [THRESHOLD]

Every OUT/<sequence>/<frame>.mask.png must be a non-interlaced 8-bit grayscale 128 x 128 PNG
holding only 0 and 255, beside a <frame>.probs.npy that NumPy loads as float32 (2, 128, 128),
sums to 1 over axis 0, and whose argmax is the mask (person 255), or with THRESHOLD whose
person probability is above float32(THRESHOLD) exactly where the mask is person. Prints `ok N
predictions`; exits with status 1 and a message otherwise.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "infer"))
from read_png16 import read_gray  # noqa: E402  (the tests' independent PNG decoder)


def fail(message):
    sys.stderr.write("check_predictions.py: %s\n" % message)
    sys.exit(1)


def read_gray8_png(path):
    _, rows = read_gray(path, depth=8)
    return np.array(rows, dtype=np.uint8)


def main():
    out = sys.argv[1]
    threshold = np.float32(sys.argv[2]) if len(sys.argv) > 2 else None
    count = 0
    for sequence in sorted(os.listdir(out)):
        folder = os.path.join(out, sequence)
        if sequence.startswith(".") or not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".mask.png"):
                continue
            frame = name[: -len(".mask.png")]
            mask = read_gray8_png(os.path.join(folder, name))
            if mask.shape != (128, 128):
                fail("%s: mask shape %s" % (name, mask.shape))
            if not set(np.unique(mask)) <= {0, 255}:
                fail("%s: mask values %s" % (name, np.unique(mask)))
            probs_file = os.path.join(folder, frame + ".probs.npy")
            probs = np.load(probs_file)
            if probs.dtype != np.float32 or probs.shape != (2, 128, 128):
                fail("%s: dtype %s shape %s" % (probs_file, probs.dtype, probs.shape))
            if not np.allclose(probs.sum(axis=0), 1.0, atol=1e-5) or probs.min() < 0:
                fail("%s: not a softmax over axis 0" % probs_file)
            if threshold is None:
                if not np.array_equal(np.argmax(probs, axis=0).astype(np.uint8) * 255, mask):
                    fail("%s: argmax does not agree with the mask" % probs_file)
            elif not np.array_equal((probs[1] > threshold).astype(np.uint8) * 255, mask):
                fail("%s: the person probability above %s does not agree with the mask" % (probs_file, sys.argv[2]))
            count += 1
    if count == 0:
        fail("no prediction in %s" % out)
    files = sum(len(files) for _, _, files in os.walk(out))
    if files != 2 * count:
        fail("%d files for %d masks" % (files, count))
    print("ok %d predictions" % count)


if __name__ == "__main__":
    main()
