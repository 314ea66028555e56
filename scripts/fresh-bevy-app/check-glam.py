"""Reads `cargo metadata` of an app (stdin) and checks that the core's API
glam is Bevy's: the package `speculum` resolved with its feature
`glam-0-32`, and its dependency `glam_0_32` the very glam package that
`bevy_math` depends on. Prints what it found; exits 1 when it does not hold.
"""
import json
import sys

meta = json.load(sys.stdin)
nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
names = {p["id"]: (p["name"], p["version"]) for p in meta["packages"]}


def node(name):
    found = [n for i, n in nodes.items() if names[i][0] == name]
    if len(found) != 1:
        sys.exit(f"check-glam: {len(found)} packages named {name} in the resolution")
    return found[0]


def dep(n, dep_name):
    for d in n["deps"]:
        if d["name"] == dep_name:
            return d["pkg"]
    sys.exit(f"check-glam: {names[n['id']][0]} has no dependency {dep_name}")


core = node("speculum")
if "glam-0-32" not in core["features"]:
    sys.exit(f"check-glam: speculum resolved without glam-0-32 (features {core['features']})")
core_glam = dep(core, "glam_0_32")
bevy_glam = dep(node("bevy_math"), "glam")
if core_glam != bevy_glam:
    sys.exit(f"check-glam: the core's glam is {names[core_glam]}, Bevy's {names[bevy_glam]}")
print(f"check-glam: the core's API glam is Bevy's, glam {names[core_glam][1]}")
