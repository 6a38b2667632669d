#!/usr/bin/python3
"""Writes the committed seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/): small
valid inputs of each format that the repository does not already hold. run_fuzzers.sh also
seeds each target with the repository's own files of its kind (the scene library, the sweeps,
tests/bad-inputs/). Deterministic: rerunning it rewrites the same bytes.

    tests/fuzz/make_corpus.py            (from anywhere; needs NumPy and PyTorch)
"""
import collections
import io
import os
import struct
import sys

import numpy
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")
sys.path.insert(0, os.path.join(HERE, "..", "infer", "model"))
import tmva4d_reference  # noqa: E402  (the PyTorch TMVA4D of the tests)


def write(target, name, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def torch_bytes(obj, protocol=2):
    buffer = io.BytesIO()
    torch.save(obj, buffer, pickle_protocol=protocol)
    return buffer.getvalue()


def npy_bytes(array):
    buffer = io.BytesIO()
    numpy.save(buffer, array)
    return buffer.getvalue()


def pcd_ascii(fields, types, sizes, rows):
    header = (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        f"FIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\nTYPE {' '.join(types)}\n"
        f"COUNT {' '.join('1' for _ in fields)}\nWIDTH {len(rows)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
        f"POINTS {len(rows)}\nDATA ascii\n")
    return header + "".join(" ".join(repr(v) if isinstance(v, float) else str(v) for v in row) + "\n" for row in rows)


def pcd_binary(fields, rows):
    header = (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        f"FIELDS {' '.join(fields)}\nSIZE {' '.join('4' for _ in fields)}\nTYPE {' '.join('F' for _ in fields)}\n"
        f"COUNT {' '.join('1' for _ in fields)}\nWIDTH {len(rows)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
        f"POINTS {len(rows)}\nDATA binary\n").encode()
    return header + b"".join(struct.pack(f"<{len(fields)}f", *row) for row in rows)


def main():
    torch.manual_seed(7)

    # checkpoint: a state_dict of TMVA4D-CNN-1 at width 1/8 as fuzz_checkpoint.cpp's network is
    # too large a seed (350 kB); width 1/128 keeps every tensor and name at a few bytes each.
    model = tmva4d_reference.TMVA4D("tmva4d-cnn-1", width=1 / 128)
    state = model.state_dict()
    write("checkpoint", "cnn1_w128_state_dict.pt", torch_bytes(state))
    write("checkpoint", "cnn1_w128_nested_protocol4.pt",
          torch_bytes({"state_dict": state, "epoch": 3, "best_dice": 0.5}, protocol=4))
    small = collections.OrderedDict([("ea_final.weight", torch.arange(4, dtype=torch.float32).reshape(2, 2, 1, 1)),
                                     ("ea_final.bias", torch.zeros(2)),
                                     ("steps", torch.tensor(5, dtype=torch.int64))])
    write("checkpoint", "three_tensors.pt", torch_bytes(small))
    write("checkpoint", "list_of_tensors.pt", torch_bytes([torch.ones(3, dtype=torch.float64), torch.ones(2).half()]))

    # npy: the Dataset4d dtypes and shapes, small.
    rng = numpy.random.default_rng(7)
    write("npy", "f8_2d.npy", npy_bytes(rng.random((4, 3))))
    write("npy", "f4_3d.npy", npy_bytes(rng.random((2, 3, 2)).astype("<f4")))
    write("npy", "f8_scalar.npy", npy_bytes(numpy.float64(1.5)))
    write("npy", "f8_empty.npy", npy_bytes(numpy.zeros((0, 5))))
    write("npy", "f8_fortran.npy", npy_bytes(numpy.asfortranarray(rng.random((3, 2)))))

    # pcd: the three layouts, ASCII and binary.
    ours = ["x", "y", "z", "range", "azimuth", "elevation", "doppler", "power", "rcs", "label", "instance"]
    write("pcd", "radar4d_ascii.pcd", pcd_ascii(ours, list("FFFFFFFFFUU"), [4] * 9 + [2, 2],
                                                 [[10.0, 0.5, 0.2, 10.01, 0.05, 0.02, -0.5, 30.0, -10.0, 1, 1],
                                                  [5.0, -1.0, 0.0, 5.1, -0.2, 0.0, 0.0, 12.5, -3.0, 0, 0]]))
    sensrad = ["x", "y", "z", "range", "elevation", "azimuth", "power", "doppler"]
    write("pcd", "sensrad_binary.pcd", pcd_binary(sensrad, [[10, 0.5, 0.2, 10.01, 0.02, 0.05, 30, -0.5],
                                                            [3, 1, -0.5, 3.2, -0.15, 0.32, 8, 1.25]]))
    write("pcd", "projected_ascii.pcd", pcd_ascii(["u", "v", "range", "power", "doppler"], list("FFFFF"), [4] * 5,
                                                  [[320.5, 255.5, 10.0, 30.0, -0.5], [0.0, 511.0, 2.5, -3.0, 1.0]]))
    write("pcd", "xyz_only_binary.pcd", pcd_binary(["x", "y", "z"], [[1, 2, 3], [4, 5, 6]]))

    # sweep: sweeps over base.yaml, the small scene beside each input (fuzz_sweep.cpp).
    write("sweep", "distance.yaml", "version: 1\nbase: base.yaml\nframes: 3\nvary:\n"
          "  - key: people[0].position_m[0]\n    values: [5, 10, 20]\n    label: distance_m\n")
    write("sweep", "grid.yaml", "version: 1\nbase: base.yaml\nvary:\n"
          "  - key: people[0].action\n    values: [stand, lie]\n"
          "  - key: particles[0].density\n    values: [0, 2.5]\n    shown: ['none', 'dense']\n")
    write("sweep", "take.yaml", "version: 1\nbase: base.yaml\nvary:\n  - key: people\n    take: [1, 2]\n"
          "    label: people\n")
    write("sweep", "list_value.yaml", "version: 1\nbase: base.yaml\nvary:\n  - key: ego.trajectory[1].position_m\n"
          "    values: [[0, 0, 0], [5, 0, 0]]\n    shown: [0, 1]\n")
    # calibration: the documented example and a rig with a turned, shifted thermal camera.
    write("calibration", "documented.yaml", "version: 1\nthermal:\n  width_px: 640\n  height_px: 512\n"
          "  fx_px: 772.55\n  fy_px: 772.55\n  cx_px: 319.5\n  cy_px: 255.5\nthermal_from_radar:\n"
          "  rotation: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]\n  translation_m: [0.0, 0.1, 0.0]\n")
    write("calibration", "turned.yaml", "version: 1\nthermal:\n  width_px: 320\n  height_px: 256\n"
          "  fx_px: 400\n  fy_px: 410.5\n  cx_px: 160\n  cy_px: 128.25\nthermal_from_radar:\n"
          "  rotation: [[0.0, -1.0, 0.0], [-0.25881904510252074, 0.0, -0.96592582628906831], "
          "[0.96592582628906831, 0.0, -0.25881904510252074]]\n  translation_m: [-0.05, 0.12, 0.03]\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
