#!/usr/bin/env python3
"""Writes scenes/models/statue.gltf (+ statue.bin) and scenes/models/statue.glb:
the same small glTF 2.0 model twice, a low-poly statue on a pedestal.

    node 0 "Statue"      root, no mesh
      node 1 "Pedestal"  translation (0, 0.2, 0), scale (0.9, 0.4, 0.9):
                         mesh 0 "Pedestal", a unit cube (12 triangles), material 0 "Stone"
      node 2 "Figure"    translation (0, 0.4, 0), rotation 30 degrees about +y:
                         mesh 1 "Figure", primitive 0: a tapered octagonal column
                         (32 triangles), material 1 "Bronze"; primitive 1: an
                         octahedron head on top (8 triangles), material 1 "Bronze"

Positions are float32 VEC3, indices uint16, every triangle counter-clockwise
seen from outside (all three shapes are convex: the script checks that each
face's normal points away from its shape's centre). No normals, texture
coordinates or images. Python 3 standard library only; deterministic, so
that crates/speculum-scene/tests/gltf.rs can check the committed files
against a fresh run.

    scripts/make-gltf-model.py [--out DIR]      (default: scenes/models)
"""
import argparse
import json
import math
import pathlib
import struct

STONE = [0.82, 0.78, 0.7, 1.0]
BRONZE = [0.72, 0.45, 0.2, 1.0]


def f32(x):
    """x rounded to float32, so that the JSON's min/max equal the binary's."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def cube():
    """The unit cube [-0.5, 0.5]^3 as 8 corners and 12 triangles."""
    v = [(x - 0.5, y - 0.5, z - 0.5) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return v, [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]


def column(sides=8, r0=0.28, r1=0.2, h=0.9):
    """A tapered prism on y = 0 with radius r0 at the bottom, r1 at the top."""
    v = []
    for y, r in ((0.0, r0), (h, r1)):
        for k in range(sides):
            a = 2 * math.pi * k / sides
            v.append((r * math.cos(a), y, r * math.sin(a)))
    bottom, top = len(v), len(v) + 1
    v += [(0.0, 0.0, 0.0), (0.0, h, 0.0)]
    tris = []
    for k in range(sides):
        n = (k + 1) % sides
        tris += [(k, n, sides + n), (k, sides + n, sides + k)]
        tris += [(bottom, n, k), (top, sides + k, sides + n)]
    return v, tris


def octahedron(center=(0.0, 1.08, 0.0), r=0.2):
    cx, cy, cz = center
    v = [(cx + r, cy, cz), (cx - r, cy, cz), (cx, cy + r, cz), (cx, cy - r, cz), (cx, cy, cz + r), (cx, cy, cz - r)]
    tris = [(a, b, c) for a in (0, 1) for b in (2, 3) for c in (4, 5)]
    return v, tris


def outward(vertices, triangles):
    """The triangles wound counter-clockwise seen from outside a convex shape."""
    n = len(vertices)
    centre = [sum(p[i] for p in vertices) / n for i in range(3)]
    out = []
    for a, b, c in triangles:
        pa, pb, pc = vertices[a], vertices[b], vertices[c]
        u = [pb[i] - pa[i] for i in range(3)]
        w = [pc[i] - pa[i] for i in range(3)]
        normal = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        away = sum(normal[i] * (pa[i] - centre[i]) for i in range(3))
        assert away != 0, "a degenerate face"
        out.append((a, b, c) if away > 0 else (a, c, b))
    return out


class Writer:
    """Accumulates buffer views and accessors in one binary buffer."""

    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.views) - 1

    def positions(self, vertices):
        vs = [tuple(f32(c) for c in p) for p in vertices]
        data = b"".join(struct.pack("<3f", *p) for p in vs)
        self.accessors.append({
            "bufferView": self._view(data, 34962), "componentType": 5126, "count": len(vs), "type": "VEC3",
            "min": [min(p[i] for p in vs) for i in range(3)], "max": [max(p[i] for p in vs) for i in range(3)],
        })
        return len(self.accessors) - 1

    def indices(self, triangles):
        flat = [i for t in triangles for i in t]
        data = struct.pack(f"<{len(flat)}H", *flat)
        self.accessors.append({"bufferView": self._view(data, 34963), "componentType": 5123, "count": len(flat), "type": "SCALAR"})
        return len(self.accessors) - 1


def model():
    """The glTF JSON (without the buffer's uri) and the binary buffer."""
    w = Writer()

    def primitive(shape, material):
        v, t = shape
        return {"attributes": {"POSITION": w.positions(v)}, "indices": w.indices(outward(v, t)), "material": material}

    meshes = [
        {"name": "Pedestal", "primitives": [primitive(cube(), 0)]},
        {"name": "Figure", "primitives": [primitive(column(), 1), primitive(octahedron(), 1)]},
    ]
    half = math.radians(30) / 2
    while len(w.bin) % 4:
        w.bin.append(0)
    doc = {
        "asset": {"version": "2.0", "generator": "speculum scripts/make-gltf-model.py"},
        "scene": 0,
        "scenes": [{"name": "Statue", "nodes": [0]}],
        "nodes": [
            {"name": "Statue", "children": [1, 2]},
            {"name": "Pedestal", "mesh": 0, "translation": [0, 0.2, 0], "scale": [0.9, 0.4, 0.9]},
            {"name": "Figure", "mesh": 1, "translation": [0, 0.4, 0],
             "rotation": [0, f32(math.sin(half)), 0, f32(math.cos(half))]},
        ],
        "meshes": meshes,
        "materials": [
            {"name": "Stone", "pbrMetallicRoughness": {"baseColorFactor": STONE, "metallicFactor": 0, "roughnessFactor": 0.9}},
            {"name": "Bronze", "pbrMetallicRoughness": {"baseColorFactor": BRONZE, "metallicFactor": 0.8, "roughnessFactor": 0.4}},
        ],
        "accessors": w.accessors,
        "bufferViews": w.views,
        "buffers": [{"byteLength": len(w.bin)}],
    }
    return doc, bytes(w.bin)


def glb(doc, binary):
    """The binary container: header, JSON chunk (space-padded), BIN chunk (zero-padded)."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=root / "scenes" / "models")
    out = parser.parse_args().out
    out.mkdir(parents=True, exist_ok=True)
    doc, binary = model()
    (out / "statue.glb").write_bytes(glb(doc, binary))
    doc["buffers"][0]["uri"] = "statue.bin"
    (out / "statue.gltf").write_text(json.dumps(doc, indent=1) + "\n")
    (out / "statue.bin").write_bytes(binary)
    print(f"wrote {out}/statue.gltf, statue.bin, statue.glb")


if __name__ == "__main__":
    main()
