#!/usr/bin/python3
"""Checks the output of `radar4d infer` with NumPy and an independent PNG decoder.

Usage: check_predictions.py OUT

Every OUT/<sequence>/<frame>.mask.png must be a non-interlaced 8-bit grayscale 128 x 128 PNG
holding only 0 and 255, beside a <frame>.probs.npy that NumPy loads as float32 (2, 128, 128),
sums to 1 over axis 0, and whose argmax is the mask (person 255). Prints `ok N predictions`;
exits with status 1 and a message otherwise.
"""
import os
import struct
import sys
import zlib

import numpy as np


def fail(message):
    sys.stderr.write("check_predictions.py: %s\n" % message)
    sys.exit(1)


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_gray8_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("%s: not a PNG" % path)
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if zlib.crc32(kind + body) != struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]:
            fail("%s: bad CRC in %s" % (path, kind))
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour != 0 or interlace != 0:
        fail("%s: expected 8-bit grayscale, not interlaced (depth %d, colour type %d)" % (path, depth, colour))
    raw = zlib.decompress(idat)
    rows, previous = [], bytearray(width)
    for r in range(height):
        kind = raw[r * (width + 1)]
        line = bytearray(raw[r * (width + 1) + 1:(r + 1) * (width + 1)])
        for i in range(width):
            left = line[i - 1] if i > 0 else 0
            up = previous[i]
            up_left = previous[i - 1] if i > 0 else 0
            predictor = [0, left, up, (left + up) // 2, paeth(left, up, up_left)][kind]
            line[i] = (line[i] + predictor) & 0xFF
        rows.append(bytes(line))
        previous = line
    return np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(height, width)


def main():
    out = sys.argv[1]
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
            if not np.array_equal(np.argmax(probs, axis=0).astype(np.uint8) * 255, mask):
                fail("%s: argmax does not agree with the mask" % probs_file)
            count += 1
    if count == 0:
        fail("no prediction in %s" % out)
    files = sum(len(files) for _, _, files in os.walk(out))
    if files != 2 * count:
        fail("%d files for %d masks" % (files, count))
    print("ok %d predictions" % count)


if __name__ == "__main__":
    main()
