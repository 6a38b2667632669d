#!/usr/bin/python3
"""Regenerates the binary fixtures of tests/bad-inputs (the YAML, OBJ, PLY-ascii and PCD-ascii
fixtures are plain text, written by hand). Run from anywhere: python3 make_fixtures.py.
Every file is deterministic; the committed copies are what the cases use."""
import base64
import json
import math
import pathlib
import struct
import zipfile
import zlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def write(rel, data):
    path = HERE / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data if isinstance(data, bytes) else data.encode())


# ---------------------------------------------------------------- meshes
def triangle_glb(length_field=None):
    """A one-triangle binary glTF 2.0 file (positions + uint16 indices)."""
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 1)
    idx = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    binary = pos + idx
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "buffers": [{"byteLength": len(binary)}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                            {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 0, 1]},
                          {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]}
    j = json.dumps(gltf, separators=(",", ":")).encode()
    j += b" " * ((4 - len(j) % 4) % 4)
    body = struct.pack("<I", len(j)) + b"JSON" + j + struct.pack("<I", len(binary)) + b"BIN\0" + binary
    total = 12 + len(body)
    return b"glTF" + struct.pack("<II", 2, total if length_field is None else length_field) + body


def gltf_with_data_uri(position_count=3, index_offset=36):
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 1)
    idx = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    binary = pos + idx
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "buffers": [{"byteLength": len(binary),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode()}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                            {"buffer": 0, "byteOffset": index_offset, "byteLength": 6}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": position_count, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 0, 1]},
                          {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]}
    return json.dumps(gltf, indent=1) + "\n"


good_glb = triangle_glb()
write("mesh/truncated_bin.glb", good_glb[:len(good_glb) - 20])          # cut inside the BIN chunk
write("mesh/length_lies.glb", triangle_glb(length_field=4 * len(good_glb)))  # header length 4x the file
write("mesh/truncated_header.glb", (ROOT / "assets/props/wheel_loader.glb").read_bytes()[:1000])
write("mesh/person_truncated.glb", (ROOT / "assets/people/humanoid.glb").read_bytes()[:5000])
write("mesh/accessor_out_of_range.gltf", gltf_with_data_uri(position_count=3000))
write("mesh/vertex_bomb.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n")

# ---------------------------------------------------------------- PCD (binary ones)
FIELDS = "x y z range azimuth elevation doppler power rcs label instance"
ROWS = [(10, 0, 0, 10, 0, 0, -0.5, 30, -10, 1, 1), (12, 1, 0.5, 12.05, 0.083, 0.04, 0.2, 25, -12, 0, 0),
        (8, -1, -0.2, 8.07, -0.124, -0.025, 0, 20, -15, 2, 0)]


def pcd_header(points=3, data="binary"):
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + FIELDS +
            "\nSIZE 4 4 4 4 4 4 4 4 4 2 2\nTYPE F F F F F F F F F U U\nCOUNT 1 1 1 1 1 1 1 1 1 1 1\n"
            f"WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n").encode()


def pcd_rows(rows):
    return b"".join(struct.pack("<9f", *r[:9]) + struct.pack("<2H", *r[9:]) for r in rows)


write("pcd/points_lie_binary/seq01/000001.pcd", pcd_header(points=5) + pcd_rows(ROWS))
write("pcd/truncated_binary/seq01/000001.pcd", (pcd_header() + pcd_rows(ROWS))[:-7])
write("pcd/inf_binary/seq01/000001.pcd",
      pcd_header() + pcd_rows(ROWS[:2] + [(math.inf, 0, 0, 10, 0, 0, 0, 30, -10, 0, 0)]))
write("pcd/compressed_garbage/seq01/000001.pcd",
      pcd_header(data="binary_compressed") + struct.pack("<II", 1000, 100000) + b"\x01\x02garbage")
write("pcd/points_bomb/seq01/000001.pcd", pcd_header(points=4000000000) + pcd_rows(ROWS))
# A well-formed file PCL cannot read: PCL's header parser goes on reading lines past DATA while
# they look like header lines, and a data "line" that is just DATA (the first float's bytes, then
# a newline as the second float's first byte) makes it index a second word that is not there.
write("pcd/data_starts_like_a_header_line/seq01/000001.pcd",
      pcd_header() + pcd_rows([(struct.unpack("<f", b"DATA")[0], struct.unpack("<f", b"\n\0\0\0")[0]) + ROWS[0][2:]] +
                              ROWS[1:]))


# ---------------------------------------------------------------- PNG
def png(width, height, bit_depth=8, color_type=0, fill=0):
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    row = b"\x00" + bytes([fill]) * (width * channels * bit_depth // 8)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(row * height, 9)) + chunk(b"IEND", b""))


thermal16 = png(640, 512, 16, 0, 0)
write("images/thermal_truncated/seq01/thermal/000001.png", thermal16[:200])
write("images/thermal_not_png/seq01/thermal/000001.png", "this is not a PNG image\n")
crc = bytearray(thermal16)
crc[-20] ^= 0xFF                                   # inside the IDAT data: its CRC no longer matches
write("images/thermal_bad_crc/seq01/thermal/000001.png", bytes(crc))
write("images/labels_rgb/seq01/labels/000001.png", png(640, 512, 8, 2, 255))
write("images/labels_wrong_size/seq01/labels/000001.png", png(320, 256, 8, 0, 255))
write("images/camera_truncated.png", png(640, 512, 8, 2, 90)[:60])
write("images/camera_grayscale.png", png(640, 512, 8, 0, 90))
write("images/thermal_8bit.png", png(640, 512, 8, 0, 100))
write("images/labels_320x256.png", png(320, 256, 16, 0, 0))


# ---------------------------------------------------------------- .npy
def npy(descr, shape, data, version=(1, 0), header=None):
    h = header if header is not None else "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, repr(tuple(shape)))
    h += " " * (64 - (10 + len(h) + 1) % 64) + "\n"
    return b"\x93NUMPY" + bytes(version) + struct.pack("<H", len(h)) + h.encode() + data


write("npy/truncated.npy", npy("<f8", (128, 128), b"\0" * 800))
write("npy/not_npy.npy", "this is not a NumPy file\n")
write("npy/wrong_shape.npy", npy("<f8", (4, 4), b"\0" * 128))
write("npy/wrong_dtype.npy", npy("|i1", (128, 256), b"\0" * (128 * 256)))
write("npy/header_garbage.npy", npy(None, None, b"\0" * 64, header="{'descr': '<f8', 'shape': (128,"))
short = npy("<f8", (4, 4), b"")
write("npy/header_length_lies.npy", short[:8] + struct.pack("<H", 60000) + short[10:])
write("npy/version9.npy", npy("<f8", (4, 4), b"\0" * 128, version=(9, 0)))
write("npy/empty.npy", b"")
write("npy/mask_wrong_shape.npy", npy("<f8", (2, 4, 4), b"\0" * 256))

# ---------------------------------------------------------------- checkpoints
shipped = ROOT / "assets/models/default/model.ckpt"
write("checkpoint/text.ckpt", "this is not a checkpoint\n")
write("checkpoint/empty.ckpt", b"")
write("checkpoint/truncated.ckpt", shipped.read_bytes()[:4096])
with zipfile.ZipFile(HERE / "checkpoint/other_zip.ckpt", "w") as z:
    z.writestr(zipfile.ZipInfo("hello.txt", (1980, 1, 1, 0, 0, 0)), "a zip, but not torch.save's\n")
with zipfile.ZipFile(HERE / "checkpoint/bad_pickle.ckpt", "w") as z:
    z.writestr(zipfile.ZipInfo("archive/data.pkl", (1980, 1, 1, 0, 0, 0)), b"\x80\x02garbage pickle")
    z.writestr(zipfile.ZipInfo("archive/version", (1980, 1, 1, 0, 0, 0)), b"3\n")
with zipfile.ZipFile(shipped) as src, zipfile.ZipFile(HERE / "checkpoint/no_tensors.ckpt", "w") as z:
    for name in ("archive/data.pkl", "archive/version"):   # the pickle, none of its data/<n> records
        z.writestr(zipfile.ZipInfo(name, (1980, 1, 1, 0, 0, 0)), src.read(name))
write("checkpoint/not_a_state_dict.pt", "this is not a torch.save file\n")
