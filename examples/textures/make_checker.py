#!/usr/bin/env python3
"""Writes checker.png (a 256×256 black-and-white checkerboard of 8×8-texel squares) and
ground.obj (a 200 × 200 ground quad at y = 0 whose texture coordinates repeat the checker
50 times each way), the inputs of the mipmap examples. Standard library only."""
import struct
import zlib

SIZE, SQUARE, REPEATS, HALF = 256, 8, 50, 100.0


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def checker():
    rows = []
    for y in range(SIZE):
        row = bytearray([0])  # filter type: none
        for x in range(SIZE):
            value = 255 if ((x // SQUARE) + (y // SQUARE)) % 2 == 0 else 0
            row += bytes([value] * 3)
        rows.append(bytes(row))
    header = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"".join(rows), 9))
    return png + chunk(b"IEND", b"")


with open("checker.png", "wb") as f:
    f.write(checker())

with open("ground.obj", "w") as f:
    f.write("# A 200 x 200 ground quad at y = 0, the checker repeated 50 times each way.\n")
    for x, z in [(-HALF, HALF), (HALF, HALF), (HALF, -HALF), (-HALF, -HALF)]:
        f.write(f"v {x} 0 {z}\n")
    for u, v in [(0, 0), (REPEATS, 0), (REPEATS, REPEATS), (0, REPEATS)]:
        f.write(f"vt {u} {v}\n")
    f.write("vn 0 1 0\n")
    f.write("f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
