#!/usr/bin/env python3
"""Writes crates/speculum-wgpu/tests/scenes/torus.obj: a torus of 40 x 24
quads (1920 triangles), major radius 0.6, minor radius 0.25, in the xz
plane. Deterministic; used by the ray-casting tests and benches
(tests/scenes/tori.json)."""
import math
import pathlib

SEGMENTS, SIDES, MAJOR, MINOR = 40, 24, 0.6, 0.25
lines = [f"# torus {SEGMENTS} x {SIDES}, major {MAJOR}, minor {MINOR} (scripts/gen_torus.py)"]
for i in range(SEGMENTS):
    for j in range(SIDES):
        u = 2 * math.pi * i / SEGMENTS
        v = 2 * math.pi * j / SIDES
        ring = MAJOR + MINOR * math.cos(v)
        lines.append(f"v {ring * math.cos(u):.6f} {MINOR * math.sin(v):.6f} {ring * math.sin(u):.6f}")


def at(i, j):
    return (i % SEGMENTS) * SIDES + (j % SIDES) + 1


for i in range(SEGMENTS):
    for j in range(SIDES):
        a, b, c, d = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
        lines.append(f"f {a} {b} {c}")
        lines.append(f"f {a} {c} {d}")
out = pathlib.Path(__file__).resolve().parent.parent / "crates/speculum-wgpu/tests/scenes/torus.obj"
out.write_text("\n".join(lines) + "\n")
print(f"wrote {out}")
