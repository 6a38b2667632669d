#!/usr/bin/python3
"""An independent reader of ASCII PCD files (v0.7), standard library only, for the tests.

Usage: read_ascii_pcd.py FILE

Prints the header's FIELDS, SIZE, TYPE and COUNT lines as read, then `POINTS N`, then one
line per point with one token per value:
  - F 4 (float32): the value parsed and rounded to float32, printed as its IEEE-754 bit
    pattern (an unsigned decimal integer), so a reader can compare it bit for bit;
  - F 8 (float64): the IEEE-754 bit pattern of the double;
  - U and I: the integer.
Exits with status 1 and a message on stderr when the file is not a well-formed ASCII PCD.
"""
import struct
import sys


def fail(message):
    sys.stderr.write("read_ascii_pcd.py: %s\n" % message)
    sys.exit(1)


def float32_bits(token):
    value = float(token)
    return struct.unpack("<I", struct.pack("<f", value))[0]


def float64_bits(token):
    return struct.unpack("<Q", struct.pack("<d", float(token)))[0]


def main():
    if len(sys.argv) != 2:
        fail("usage: read_ascii_pcd.py FILE")
    with open(sys.argv[1], "rb") as f:
        text = f.read().decode("ascii")
    lines = text.split("\n")
    header = {}
    order = ["VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"]
    index = 0
    seen = []
    while index < len(lines):
        line = lines[index].strip()
        index += 1
        if not line or line.startswith("#"):
            continue
        key, _, rest = line.partition(" ")
        if key not in order:
            fail("unknown header key %r" % key)
        header[key] = rest.split()
        seen.append(key)
        if key == "DATA":
            break
    if seen != order:
        fail("header keys %s, expected %s" % (seen, order))
    if header["DATA"] != ["ascii"]:
        fail("DATA is %s, expected ascii" % header["DATA"])
    fields, sizes, types, counts = header["FIELDS"], header["SIZE"], header["TYPE"], header["COUNT"]
    if not (len(fields) == len(sizes) == len(types) == len(counts)):
        fail("FIELDS, SIZE, TYPE and COUNT differ in length")
    width, height, points = int(header["WIDTH"][0]), int(header["HEIGHT"][0]), int(header["POINTS"][0])
    if width * height != points:
        fail("WIDTH * HEIGHT = %d but POINTS = %d" % (width * height, points))
    converters = []
    for size, kind, count in zip(sizes, types, counts):
        if kind == "F" and size == "4":
            conv = float32_bits
        elif kind == "F" and size == "8":
            conv = float64_bits
        elif kind in ("U", "I") and size in ("1", "2", "4", "8"):
            bits = 8 * int(size)
            low, high = (0, 2 ** bits - 1) if kind == "U" else (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1)

            def conv(token, low=low, high=high):
                value = int(token)
                if not low <= value <= high:
                    fail("integer %d out of range" % value)
                return value
        else:
            fail("unsupported TYPE %s SIZE %s" % (kind, size))
        converters.extend([conv] * int(count))

    out = [
        "FIELDS " + " ".join(fields),
        "SIZE " + " ".join(sizes),
        "TYPE " + " ".join(types),
        "COUNT " + " ".join(counts),
        "POINTS %d" % points,
    ]
    data = [line for line in lines[index:] if line.strip()]
    if len(data) != points:
        fail("%d data lines, POINTS says %d" % (len(data), points))
    for number, line in enumerate(data):
        tokens = line.split()
        if len(tokens) != len(converters):
            fail("point %d has %d values, expected %d" % (number, len(tokens), len(converters)))
        out.append(" ".join(str(conv(token)) for conv, token in zip(converters, tokens)))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
