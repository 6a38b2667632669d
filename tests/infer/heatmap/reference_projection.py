#!/usr/bin/python3
"""An independent NumPy implementation of the five-view heatmap projection, for the tests and
the benchmark. Written from docs heatmaps-and-datasets.md ("Binning", "Resize") and OpenCV's
documented INTER_LINEAR behaviour; it shares no code with the C++ and needs NumPy only (no
OpenCV bindings).

Usage:
  reference_projection.py project MANIFEST OUT_DIR
      MANIFEST is JSON: {"realizations": ["max-power", ...],
                         "frames": [{"name": N, "points": FILE, "stats": STATS, "image": [W, H]}]}
      FILE (relative to the manifest) holds float32 little-endian records of six values per
      point: u, v, range, power, Doppler, RCS. STATS is pcd_stats.json's layout plus "rcs":
      {"range": {"min": .., "max": ..}, "power": {..}, "doppler": {..}, "rcs": {..}}.
      Writes OUT_DIR/<N>/<realization>/raw_<view>.npy (the raw grids) and <view>.npy (resized),
      float64, view in ea er ed ra da. Each frame is binned twice, by a per-point loop with
      Python's round() and by a vectorized NumPy version; they must agree bit for bit.
  reference_projection.py bench FILE STATS_JSON [--repeats N] [--realization NAME]
      Times the vectorized projection (binning + resize of all five views) of the points in FILE
      (same record layout, image 640 x 512) and prints JSON {"points", "best_ms", "median_ms"}.

Binning: a = round(u * 43 / (W - 1)), e = round(v * 27 / (H - 1)), r = round((range - min) *
255 / span), d likewise with Doppler, value = power - power_min (RCS: rcs - rcs_min); skip when
a, e are outside the raw grid, r < 0 or value < 0; r clamped to <= 255, d to [0, 255]; round is
half-to-even. The choices the spec leaves open (as documented in infer/heatmap/heatmaps.hpp): a
NaN in u, v, range, Doppler or the value skips the point; a zero range span puts every point with
range >= min into bin 0 (others skipped); a zero Doppler span puts every point into bin 0.

Resize, OpenCV's INTER_LINEAR for float64 (cv::resize with an explicit size): per destination
index i, scale = 1 / (dst / src), f = float32((i + 0.5) * scale - 0.5), s = floor(f), f = f - s
in float32, weights float32 (1 - f, f) used as float64. Along columns (first pass): s < 0 is
replaced by s = 0, f = 0; s >= src - 1 by s = src - 1, f = 0; from the first i with s + 1 >= src
on, the value is the source sample itself, before that S[s] * w0 + S[s + 1] * w1. Along rows
(second pass, on the first pass's float64 rows): the weights are not clamped; the two rows are s
and s + 1, each clipped into [0, rows - 1]. A same-size resize is a copy.
"""
import json
import math
import os
import sys
import time

import numpy as np

AZIMUTH, ELEVATION, RANGE, DOPPLER = 44, 28, 256, 256
# name, raw (rows, cols), network (rows, cols)
VIEWS = [
    ("ea", (ELEVATION, AZIMUTH), (128, 128)),
    ("er", (ELEVATION, RANGE), (128, 256)),
    ("ed", (ELEVATION, DOPPLER), (128, 256)),
    ("ra", (RANGE, AZIMUTH), (256, 128)),
    ("da", (DOPPLER, AZIMUTH), (256, 128)),
]
REALIZATIONS = ["max-power", "mean-power", "sum-power", "max-rcs", "mean-rcs", "sum-rcs"]


def fail(message):
    sys.stderr.write("reference_projection.py: %s\n" % message)
    sys.exit(1)


def load_points(path):
    data = np.fromfile(path, dtype="<f4")
    if data.size % 6 != 0:
        fail("%s: %d floats is not a multiple of 6" % (path, data.size))
    return data.reshape(-1, 6)


def split_realization(name):
    if name not in REALIZATIONS:
        fail("unknown realization %r" % name)
    kind, field = name.split("-")
    return kind, field


# ---------------------------------------------------------------------------------------------
# Binning, the literal way: one point at a time, Python floats and round().

def py_round(x):
    return x if math.isinf(x) else float(round(x))


def bin_loop(points, stats, realization, width, height):
    kind, field = split_realization(realization)
    grids = {name: [[0.0] * raw[1] for _ in range(raw[0])] for name, raw, _ in VIEWS}
    counts = {name: [[0] * raw[1] for _ in range(raw[0])] for name, raw, _ in VIEWS}
    r_min, r_span = stats["range"]["min"], stats["range"]["max"] - stats["range"]["min"]
    d_min, d_span = stats["doppler"]["min"], stats["doppler"]["max"] - stats["doppler"]["min"]
    v_min = stats[field]["min"]
    for u, v, rng, power, doppler, rcs in points.tolist():
        if math.isnan(u) or math.isnan(v) or math.isnan(rng) or math.isnan(doppler):
            continue
        value = (power if field == "power" else rcs) - v_min
        if math.isnan(value) or value < 0:
            continue
        a = py_round(u * 43 / (width - 1))
        e = py_round(v * 27 / (height - 1))
        if not (0 <= a <= 43 and 0 <= e <= 27):
            continue
        if r_span > 0:
            r = py_round((rng - r_min) * 255 / r_span)
        else:
            r = 0.0 if rng - r_min >= 0 else -1.0
        if r < 0:
            continue
        r = min(r, 255.0)
        d = py_round((doppler - d_min) * 255 / d_span) if d_span > 0 else 0.0
        d = min(max(d, 0.0), 255.0)
        a, e, r, d = int(a), int(e), int(r), int(d)
        for name, (row, col) in (("ea", (e, a)), ("er", (e, r)), ("ed", (e, d)), ("ra", (r, a)), ("da", (d, a))):
            if kind == "max":
                grids[name][row][col] = max(grids[name][row][col], value)
            else:
                grids[name][row][col] += value
                counts[name][row][col] += 1
    out = {}
    for name, _, _ in VIEWS:
        g = np.array(grids[name], dtype=np.float64)
        if kind == "mean":
            c = np.array(counts[name], dtype=np.float64)
            g = np.where(c > 0, g / np.where(c > 0, c, 1.0), 0.0)
        out[name] = g
    return out


# ---------------------------------------------------------------------------------------------
# Binning, vectorized (the benchmark's peer). np.rint is half-to-even; np.maximum.at and
# np.bincount visit the points in order, so sums round as in the loop.

def bin_vectorized(points, stats, realization, width, height):
    kind, field = split_realization(realization)
    p = points.astype(np.float64)
    u, v, rng, doppler = p[:, 0], p[:, 1], p[:, 2], p[:, 4]
    value = (p[:, 3] if field == "power" else p[:, 5]) - stats[field]["min"]
    r_min, r_span = stats["range"]["min"], stats["range"]["max"] - stats["range"]["min"]
    d_min, d_span = stats["doppler"]["min"], stats["doppler"]["max"] - stats["doppler"]["min"]
    with np.errstate(invalid="ignore", over="ignore"):
        a = np.rint(u * 43 / (width - 1))
        e = np.rint(v * 27 / (height - 1))
        if r_span > 0:
            r = np.rint((rng - r_min) * 255 / r_span)
        else:
            r = np.where(rng - r_min >= 0, 0.0, np.where(np.isnan(rng), np.nan, -1.0))
        if d_span > 0:
            d = np.rint((doppler - d_min) * 255 / d_span)
        else:
            d = np.where(np.isnan(doppler), np.nan, 0.0)
        keep = (a >= 0) & (a <= 43) & (e >= 0) & (e <= 27) & (r >= 0) & (value >= 0) & ~np.isnan(d)
    a, e, value = a[keep].astype(np.int64), e[keep].astype(np.int64), value[keep]
    r = np.minimum(r[keep], 255).astype(np.int64)
    d = np.clip(d[keep], 0, 255).astype(np.int64)
    out = {}
    for name, (rows, cols), _ in VIEWS:
        row, col = {"ea": (e, a), "er": (e, r), "ed": (e, d), "ra": (r, a), "da": (d, a)}[name]
        flat = row * cols + col
        if kind == "max":
            g = np.zeros(rows * cols)
            np.maximum.at(g, flat, value)
        else:
            # (an empty frame's bincount is int64)
            g = np.bincount(flat, weights=value, minlength=rows * cols).astype(np.float64)
            if kind == "mean":
                c = np.bincount(flat, minlength=rows * cols)
                g = np.divide(g, c, out=np.zeros_like(g), where=c > 0)
        out[name] = g.reshape(rows, cols)
    return out


# ---------------------------------------------------------------------------------------------
# Resize

def axis_coefficients(src, dst):
    scale = 1.0 / (dst / src)
    f = ((np.arange(dst, dtype=np.float64) + 0.5) * scale - 0.5).astype(np.float32)
    s = np.floor(f).astype(np.int64)
    f = (f - s.astype(np.float32)).astype(np.float32)
    return s, f


def weights(f):
    return (np.float32(1.0) - f).astype(np.float64), f.astype(np.float64)


_tables = {}


def column_table(src, dst):
    key = ("c", src, dst)
    if key not in _tables:
        s, f = axis_coefficients(src, dst)
        reach = np.nonzero(s + 1 >= src)[0]
        copy_from = int(reach[0]) if reach.size else dst
        f = np.where(s < 0, np.float32(0), f).astype(np.float32)
        s = np.where(s < 0, 0, s)
        f = np.where(s >= src - 1, np.float32(0), f).astype(np.float32)
        s = np.where(s >= src - 1, src - 1, s)
        w0, w1 = weights(f)
        _tables[key] = (s, w0, w1, copy_from)
    return _tables[key]


def row_table(src, dst):
    key = ("r", src, dst)
    if key not in _tables:
        s, f = axis_coefficients(src, dst)
        w0, w1 = weights(f)
        _tables[key] = (np.clip(s, 0, src - 1), np.clip(s + 1, 0, src - 1), w0, w1)
    return _tables[key]


def resize_linear(grid, shape):
    rows, cols = shape
    if grid.shape == (rows, cols):
        return grid.copy()
    s, w0, w1, copy_from = column_table(grid.shape[1], cols)
    first = np.empty((grid.shape[0], cols))
    lo = slice(0, copy_from)
    first[:, lo] = grid[:, s[lo]] * w0[lo] + grid[:, s[lo] + 1] * w1[lo]
    first[:, copy_from:] = grid[:, s[copy_from:]]
    r0, r1, b0, b1 = row_table(grid.shape[0], rows)
    return first[r0, :] * b0[:, None] + first[r1, :] * b1[:, None]


def project(points, stats, realization, width=640, height=512, binner=bin_vectorized):
    raw = binner(points, stats, realization, width, height)
    return raw, {name: resize_linear(raw[name], net) for name, _, net in VIEWS}


# ---------------------------------------------------------------------------------------------

def command_project(manifest_path, out_dir):
    with open(manifest_path) as f:
        manifest = json.load(f)
    base = os.path.dirname(os.path.abspath(manifest_path))
    for frame in manifest["frames"]:
        points = load_points(os.path.join(base, frame["points"]))
        width, height = frame.get("image", [640, 512])
        for realization in manifest["realizations"]:
            raw_loop = bin_loop(points, frame["stats"], realization, width, height)
            raw, resized = project(points, frame["stats"], realization, width, height)
            for name, _, _ in VIEWS:
                if raw[name].tobytes() != raw_loop[name].tobytes():
                    fail("frame %s %s view %s: the loop and vectorized binnings differ"
                         % (frame["name"], realization, name))
            folder = os.path.join(out_dir, frame["name"], realization)
            os.makedirs(folder, exist_ok=True)
            for name, _, _ in VIEWS:
                np.save(os.path.join(folder, "raw_%s.npy" % name), raw[name])
                np.save(os.path.join(folder, "%s.npy" % name), resized[name])


def command_bench(points_path, stats_path, repeats, realization):
    points = load_points(points_path)
    with open(stats_path) as f:
        stats = json.load(f)
    project(points, stats, realization)  # warm the tables
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        project(points, stats, realization)
        times.append((time.perf_counter() - start) * 1e3)
    times.sort()
    print(json.dumps({"points": int(points.shape[0]), "best_ms": times[0], "median_ms": times[len(times) // 2]}))


def main(argv):
    if len(argv) == 3 and argv[0] == "project":
        command_project(argv[1], argv[2])
    elif len(argv) >= 3 and argv[0] == "bench":
        repeats, realization = 50, "max-power"
        rest = argv[3:]
        while rest:
            if rest[0] == "--repeats" and len(rest) > 1:
                repeats = int(rest[1])
            elif rest[0] == "--realization" and len(rest) > 1:
                realization = rest[1]
            else:
                fail("unknown option %r" % rest[0])
            rest = rest[2:]
        command_bench(argv[1], argv[2], repeats, realization)
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv[1:])
