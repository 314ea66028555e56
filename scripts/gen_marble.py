#!/usr/bin/env python3
"""Writes scenes/marble.png: a deterministic 64 x 64 8-bit RGB marble texture
(veins from a sine of x plus a fixed integer-hash turbulence), standard
library only. Run from the repository root: python3 scripts/gen_marble.py"""
import math, struct, zlib

W = H = 64

def hash01(x, y):
    h = (x * 374761393 + y * 668265263) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65535.0

def noise(x, y):
    # Value noise on an 8-texel lattice, bilinear.
    gx, gy = x / 8.0, y / 8.0
    x0, y0 = int(math.floor(gx)), int(math.floor(gy))
    fx, fy = gx - x0, gy - y0
    a, b = hash01(x0, y0), hash01(x0 + 1, y0)
    c, d = hash01(x0, y0 + 1), hash01(x0 + 1, y0 + 1)
    return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy

rows = []
for y in range(H):
    row = bytearray([0])  # filter type 0
    for x in range(W):
        t = 0.5 + 0.5 * math.sin((x + y) * 0.25 + 6.0 * noise(x, y))
        vein = t ** 3
        r = round(235 - 150 * vein)
        g = round(230 - 150 * vein)
        b = round(220 - 130 * vein)
        row += bytes([r, g, b])
    rows.append(bytes(row))

def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b"")
with open("scenes/marble.png", "wb") as f:
    f.write(png)
