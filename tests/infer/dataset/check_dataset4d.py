#!/usr/bin/python3
"""Independent check of a Dataset4d folder, as the authors' PyTorch code would see it.

Written from heatmaps-and-datasets.md, not from radar4d's code: every .npy of every listed
frame loads with NumPy with the spec's shape and dtype (little-endian float64, C order), the
JSON indices list exactly the files on disk, the annotation is one-hot, and the per-view
statistics and class weights are recomputed here from the arrays themselves.

usage: check_dataset4d.py DATASET4D_DIR [--no-annotations] [--no-camera-images]
       prints "ok <frames> frames"
"""
import json
import os
import sys

import numpy as np

VIEWS = {
    "ea": ("elevation_azimuth", (128, 128)),
    "er": ("elevation_range", (128, 256)),
    "ed": ("elevation_doppler", (128, 256)),
    "ra": ("range_azimuth", (256, 128)),
    "da": ("doppler_azimuth", (256, 128)),
}


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def load(path, shape):
    array = np.load(path, allow_pickle=False)
    if array.dtype != np.dtype("<f8"):
        fail("%s: dtype %s, expected <f8" % (path, array.dtype))
    if array.shape != shape:
        fail("%s: shape %s, expected %s" % (path, array.shape, shape))
    if not array.flags["C_CONTIGUOUS"]:
        fail("%s: not C order" % path)
    with open(path, "rb") as f:
        if f.read(8) != b"\x93NUMPY\x01\x00":
            fail("%s: not a version 1.0 .npy file" % path)
    return array


def main():
    root = sys.argv[1]
    annotations = "--no-annotations" not in sys.argv
    camera_images = "--no-camera-images" not in sys.argv
    with open(os.path.join(root, "data_seq_ref.json")) as f:
        splits = json.load(f)
    with open(os.path.join(root, "light_dataset_frame_oriented.json")) as f:
        frames = json.load(f)
    if sorted(splits) != sorted(frames):
        fail("data_seq_ref.json and light_dataset_frame_oriented.json list different sequences")
    for seq, entry in splits.items():
        if set(entry) != {"split"} or entry["split"] not in ("Train", "Validation", "Test"):
            fail("data_seq_ref.json: bad entry for %s: %r" % (seq, entry))
    with open(os.path.join(root, "pcd_stats.json")) as f:
        pcd_stats = json.load(f)
    for key in ("range", "power", "doppler"):
        if set(pcd_stats[key]) != {"min", "max"}:
            fail("pcd_stats.json: %s needs exactly min and max" % key)

    values = {v: [] for v in VIEWS}
    person = 0
    pixels = 0
    count = 0
    for seq, names in frames.items():
        if names != sorted(names) or any(len(n) != 6 or not n.isdigit() for n in names):
            fail("%s: frame names must be sorted six-digit counters" % seq)
        for view, (folder, shape) in VIEWS.items():
            on_disk = sorted(n[:-4] for n in os.listdir(os.path.join(root, seq, folder + "_processed")) if n.endswith(".npy"))
            if on_disk != names:
                fail("%s/%s_processed holds %d files, the index lists %d" % (seq, folder, len(on_disk), len(names)))
        if annotations:
            dense = sorted(os.listdir(os.path.join(root, seq, "annotations", "dense")))
            if dense != names:
                fail("%s/annotations/dense does not match the index" % seq)
        for name in names:
            count += 1
            for view, (folder, shape) in VIEWS.items():
                values[view].append(load(os.path.join(root, seq, folder + "_processed", name + ".npy"), shape))
            if annotations:
                a = load(os.path.join(root, seq, "annotations", "dense", name, "elevation_azimuth.npy"), (2, 128, 128))
                if not np.all((a == 0) | (a == 1)) or not np.all(a.sum(axis=0) == 1):
                    fail("%s/%s: annotation is not one-hot" % (seq, name))
                person += int(a[1].sum())
                pixels += a[1].size
            if camera_images and not os.path.isfile(os.path.join(root, seq, "camera_images", name + ".png")):
                fail("%s/%s: no camera image" % (seq, name))

    for view in VIEWS:
        with open(os.path.join(root, view + "_stats_all.json")) as f:
            stats = json.load(f)
        if list(stats) != ["mean", "std", "min_val", "max_val"]:
            fail("%s_stats_all.json keys are %s" % (view, list(stats)))
        all_values = np.stack(values[view])
        expected = {"mean": all_values.mean(), "std": all_values.std(), "min_val": all_values.min(), "max_val": all_values.max()}
        for key, value in expected.items():
            if not np.isclose(stats[key], value, rtol=1e-9, atol=1e-12):
                fail("%s_stats_all.json: %s is %r, NumPy says %r" % (view, key, stats[key], value))
    if annotations:
        with open(os.path.join(root, "ea_weights.json")) as f:
            weights = json.load(f)
        fraction = person / pixels
        if not np.isclose(weights["background"], fraction, rtol=1e-12) or not np.isclose(weights["person"], 1 - fraction, rtol=1e-12):
            fail("ea_weights.json %r, person pixel fraction is %r" % (weights, fraction))
    print("ok %d frames" % count)


if __name__ == "__main__":
    main()
