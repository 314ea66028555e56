#!/usr/bin/env python3
"""Writes scenes/house.json: a building full of mirrors, for occlusion-aware
planning (docs/planner.md, "Occlusion"). Deterministic, no randomness.

Plan (x right, z towards the viewer, metres; walls 0.2 thick, 3 high):

    z = 12 +-------+-------+-------+-------+
           |  N0   |  N1 F |  N2   =  N3   |      N0..N3, S0..S3: 5 x 5 rooms
    z =  7 +--d----+--d----+--d----+--d----+      d: doorways to the corridor
           A          corridor              B     A, B: facing mirrors, 20 m apart
    z =  5 +--d----+--d----+--d----+--d----+      =: doorways between rooms
           |  S0   =  S1 * |  S2   |  S3   |      F: the floor mirror
    z =  0 +-------+-------+-------+-------+      *: the camera, looking through
          x=0     5      10      15      20           S1's doorway into N1

Every room has wall mirrors on three walls (clear of its doorways) and a
box and a ball; the corridor has a mirror at each end (A at x = 0.12 facing
+x, B at x = 19.88 facing -x) and two on its walls. 8 rooms x 3 + 2 + 2 +
the floor mirror = 29 mirrors. The walls are boxes cut around the
doorways (a piece on each side and a lintel above), with a floor and a
ceiling slab: all of them occluders for the planner.
"""
import json
import pathlib

T = 0.2          # wall thickness
H = 3.0          # wall height
DOOR_H = 2.1     # doorway height
DOOR_W = 1.0     # doorway width
LENGTH = 20.0
ROOM = 5.0
CORRIDOR = (5.0, 7.0)   # z range of the corridor
DEPTH = 12.0

objects = []
mirrors = []


def box(lo, hi, color):
    c = [round((a + b) / 2, 4) for a, b in zip(lo, hi)]
    e = [round((b - a) / 2, 4) for a, b in zip(lo, hi)]
    objects.append({"kind": "box", "center": c, "half_extents": e, "color": color})


WALL_COLOR = [0.78, 0.76, 0.7]


def wall_x(z, x0, x1, doors):
    """A wall along x at z from x0 to x1 (overlapping the corners by T/2),
    cut around the doorways, each (d0, d1)."""
    h = T / 2
    edges = [x0 - h] + [d for pair in doors for d in pair] + [x1 + h]
    for a, b in zip(edges[0::2], edges[1::2]):
        box([a, 0, z - h], [b, H, z + h], WALL_COLOR)
    for d0, d1 in doors:
        box([d0, DOOR_H, z - h], [d1, H, z + h], WALL_COLOR)


def wall_z(x, z0, z1, doors):
    h = T / 2
    edges = [z0 - h] + [d for pair in doors for d in pair] + [z1 + h]
    for a, b in zip(edges[0::2], edges[1::2]):
        box([x - h, 0, a], [x + h, H, b], WALL_COLOR)
    for d0, d1 in doors:
        box([x - h, DOOR_H, d0], [x + h, H, d1], WALL_COLOR)


def door_at(u):
    return (u, u + DOOR_W)


def mirror(center, normal, half, reflectance):
    mirrors.append({"center": [round(v, 4) for v in center], "normal": normal,
                    "up": [0, 1, 0] if normal[1] == 0 else [0, 0, -1],
                    "half_size": half, "reflectance": reflectance})


# Slabs.
box([-T, -0.1, -T], [LENGTH + T, 0, DEPTH + T], [0.55, 0.5, 0.45])
box([-T, H, -T], [LENGTH + T, H + 0.1, DEPTH + T], [0.9, 0.9, 0.9])

# Doorways from each room to the corridor, 1.5 m into the room's width.
corridor_doors = [door_at(i * ROOM + 1.5) for i in range(4)]
wall_x(0.0, 0.0, LENGTH, [])
wall_x(CORRIDOR[0], 0.0, LENGTH, corridor_doors)
wall_x(CORRIDOR[1], 0.0, LENGTH, corridor_doors)
wall_x(DEPTH, 0.0, LENGTH, [])
# End walls (x = 0, x = 20) over the whole depth; room partitions at
# x = 5, 10, 15 on both sides, with doorways between S0 and S1 and between
# N2 and N3.
wall_z(0.0, 0.0, DEPTH, [])
wall_z(LENGTH, 0.0, DEPTH, [])
for i in (1, 2, 3):
    x = i * ROOM
    wall_z(x, 0.0, CORRIDOR[0], [door_at(2.0)] if i == 1 else [])
    wall_z(x, CORRIDOR[1], DEPTH, [door_at(CORRIDOR[1] + 2.0)] if i == 3 else [])

INSET = T / 2 + 0.02   # mirrors 2 cm in front of the wall's face
SILVER = [0.85, 0.85, 0.85]
TINTS = [[0.9, 0.85, 0.8], [0.8, 0.85, 0.9], [0.85, 0.9, 0.85], [0.9, 0.9, 0.8]]

# Room mirrors: on the back wall (away from the corridor) and on both side
# walls, in the middle of each, clear of the doorways (these are 1 m wide at
# 1.5 to 2.5 m along the corridor wall and 2 to 3 m along the partitions).
for i in range(4):
    x0, x1 = i * ROOM, (i + 1) * ROOM
    tint = TINTS[i]
    # South room: back wall z = 0 facing +z; sides x0 (+x) and x1 (-x), kept
    # clear of the partition doorway (z in [2, 3]) by putting them at z = 3.8.
    mirror([x0 + 3.5, 1.5, 0.0 + INSET], [0, 0, 1], [0.9, 0.7], tint)
    mirror([x0 + INSET, 1.5, 3.8], [1, 0, 0], [0.6, 0.7], SILVER)
    mirror([x1 - INSET, 1.5, 3.8], [-1, 0, 0], [0.6, 0.7], SILVER)
    # North room: back wall z = 12 facing -z; sides at z = 8.2, clear of the
    # doorway z in [9, 10].
    mirror([x0 + 3.5, 1.5, DEPTH - INSET], [0, 0, -1], [0.9, 0.7], tint)
    mirror([x0 + INSET, 1.5, 8.2], [1, 0, 0], [0.6, 0.7], SILVER)
    mirror([x1 - INSET, 1.5, 8.2], [-1, 0, 0], [0.6, 0.7], SILVER)

# The corridor: a pair facing each other down its length, and two on its
# walls between doorways.
mirror([INSET, 1.5, 6.0], [1, 0, 0], [0.8, 1.0], [0.92, 0.92, 0.92])
mirror([LENGTH - INSET, 1.5, 6.0], [-1, 0, 0], [0.8, 1.0], [0.92, 0.92, 0.92])
mirror([9.0, 1.5, CORRIDOR[0] + INSET], [0, 0, 1], [0.8, 0.6], SILVER)
mirror([14.0, 1.5, CORRIDOR[1] - INSET], [0, 0, -1], [0.8, 0.6], SILVER)
# The floor mirror in N1, seen through the two doorways from the camera.
mirror([7.0, 0.01, 9.5], [0, 1, 0], [1.2, 0.9], [0.8, 0.82, 0.85])

# Furniture: a box and a ball in every room, the corridor empty.
COLORS = [[0.8, 0.25, 0.2], [0.2, 0.5, 0.8], [0.3, 0.7, 0.3], [0.85, 0.7, 0.2],
          [0.6, 0.3, 0.7], [0.2, 0.7, 0.7], [0.9, 0.5, 0.3], [0.5, 0.5, 0.55]]
for i in range(4):
    x0 = i * ROOM
    for k, (z0, zc) in enumerate([(0.0, 1.5), (CORRIDOR[1], DEPTH - 1.5)]):
        c = COLORS[2 * i + k]
        box([x0 + 0.7, 0, zc - 0.5], [x0 + 1.7, 0.8, zc + 0.5], c)
        objects.append({"kind": "sphere", "center": [x0 + 3.8, 0.45, zc + (0.9 if k == 0 else -0.9)],
                        "radius": 0.45, "color": COLORS[(2 * i + k + 3) % 8]})

scene = {
    "camera": {"eye": [6.8, 1.6, 0.8], "target": [7.2, 1.1, 9.5], "up": [0, 1, 0],
               "fov_y_deg": 60, "near": 0.05, "far": 100, "width": 640, "height": 400},
    "background": [0.05, 0.05, 0.08],
    "max_bounces": 4,
    "shading": "lambert",
    "light": {"direction_to_light": [0.35, 1.0, 0.5], "ambient": 0.35},
    "objects": objects,
    "mirrors": mirrors,
}
out = pathlib.Path(__file__).resolve().parent.parent / "scenes/house.json"


def dump(v):
    return json.dumps(v, separators=(", ", ": "))


# One object or mirror per line, for readable diffs.
lines = ["{"]
for key in ("camera", "background", "max_bounces", "shading", "light"):
    lines.append(f' "{key}": {dump(scene[key])},')
for key in ("objects", "mirrors"):
    items = ",\n".join(f"  {dump(item)}" for item in scene[key])
    lines.append(f' "{key}": [\n{items}\n ]' + ("," if key == "objects" else ""))
lines.append("}")
out.write_text("\n".join(lines) + "\n")
print(f"wrote {out}: {len(objects)} objects, {len(mirrors)} mirrors")
