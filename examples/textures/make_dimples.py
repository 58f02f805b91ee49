#!/usr/bin/env python3
"""Writes dimples.png, a 512×512 tangent-space normal map (OpenGL convention: RGB = (n + 1)/2,
green = +v, up in the image) of a 32×32 grid of round dimples, and quad.obj, a 2 × 2 square
in the xy-plane whose texture coordinates run from -0.5 to 1.5 (for the wrap modes).
Standard library only."""
import math
import struct
import zlib

SIZE, CELLS, RADIUS, DEPTH = 512, 32, 0.8, 0.6


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def normal(x, y):
    """The unit normal at texel centre (x, y), y counted upwards, of a height field whose
    cells each hold a spherical dimple."""
    cell = SIZE / CELLS
    cx = ((x + 0.5) % cell) / cell * 2.0 - 1.0
    cy = ((y + 0.5) % cell) / cell * 2.0 - 1.0
    r2 = cx * cx + cy * cy
    if r2 >= RADIUS * RADIUS:
        return (0.0, 0.0, 1.0)
    # Height -DEPTH * sqrt(R² - r²): its gradient points away from the dimple's centre.
    root = math.sqrt(RADIUS * RADIUS - r2)
    gx, gy = DEPTH * cx / root, DEPTH * cy / root
    length = math.sqrt(gx * gx + gy * gy + 1.0)
    return (-gx / length, -gy / length, 1.0 / length)


rows = []
for row in range(SIZE):
    y = SIZE - 1 - row
    line = bytearray([0])
    for x in range(SIZE):
        line += bytes(round((c + 1.0) / 2.0 * 255.0) for c in normal(x, y))
    rows.append(bytes(line))
header = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"".join(rows), 9))
with open("dimples.png", "wb") as f:
    f.write(png + chunk(b"IEND", b""))

with open("quad.obj", "w") as f:
    f.write("# A 2 x 2 square in the xy-plane facing +z, texture coordinates from -0.5 to 1.5.\n")
    f.write("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n")
    f.write("vt -0.5 -0.5\nvt 1.5 -0.5\nvt 1.5 1.5\nvt -0.5 1.5\n")
    f.write("vn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
