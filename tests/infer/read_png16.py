#!/usr/bin/python3
"""An independent reader of 16-bit grayscale PNG files, standard library only, for the tests.

Usage: read_png16.py FILE [--histogram]

Checks the signature and every chunk's CRC, inflates the IDAT stream and undoes the five PNG
row filters itself. Prints `WIDTH HEIGHT BIT_DEPTH COLOR_TYPE`, then either one line per image
row with one decimal value per pixel, or with --histogram one `VALUE COUNT` line per distinct
value, ascending. Exits with status 1 and a message on stderr for anything but a non-interlaced
16-bit grayscale PNG. Other tests import read_gray() for 8-bit grayscale files too.
"""
import struct
import sys
import zlib


def fail(message):
    sys.stderr.write("read_png16.py: %s\n" % message)
    sys.exit(1)


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_gray(path, depth=16):
    """(IHDR fields, rows of pixel values) of a non-interlaced grayscale PNG of `depth` bits (8 or 16)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("not a PNG file")
    at, header, idat = 8, None, b""
    while at < len(data):
        if at + 12 > len(data):
            fail("truncated chunk")
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        (crc,) = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        if zlib.crc32(kind + body) != crc:
            fail("bad CRC in chunk %r" % kind)
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        at += 12 + length
    if header is None:
        fail("no IHDR chunk")
    width, height, _, color, _, _, interlace = header
    if header[2] != depth or color != 0 or interlace != 0:
        fail("%s: not a non-interlaced %d-bit grayscale PNG (depth %d, colour type %d)" % (path, depth, header[2], color))
    raw = zlib.decompress(idat)
    bpp = depth // 8
    stride = bpp * width
    if len(raw) != height * (stride + 1):
        fail("image data has %d bytes, expected %d" % (len(raw), height * (stride + 1)))
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - bpp] if i >= bpp else 0
            up = previous[i]
            up_left = previous[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + left) & 0xFF
            elif kind == 2:
                line[i] = (line[i] + up) & 0xFF
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 0xFF
            elif kind == 4:
                line[i] = (line[i] + paeth(left, up, up_left)) & 0xFF
            elif kind != 0:
                fail("unknown row filter %d" % kind)
        rows.append(struct.unpack(">%d%s" % (width, "H" if bpp == 2 else "B"), bytes(line)))
        previous = line
    return header, rows


def main():
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] != "--histogram"):
        fail("usage: read_png16.py FILE [--histogram]")
    (width, height, depth, color, _, _, _), rows = read_gray(sys.argv[1])
    out = ["%d %d %d %d" % (width, height, depth, color)]
    if len(sys.argv) == 3:
        counts = {}
        for row in rows:
            for value in row:
                counts[value] = counts.get(value, 0) + 1
        out += ["%d %d" % (value, counts[value]) for value in sorted(counts)]
    else:
        out += [" ".join(str(value) for value in row) for row in rows]
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
