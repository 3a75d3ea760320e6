#!/usr/bin/env python3
"""Writes shot.gltf, the glTF file of the gltf_import render case.

Run from this folder; the output is deterministic (no dates, no randomness),
so re-running it reproduces the committed file byte for byte. Standard
library only. What each node does, and what the frame should show, is in
scene.toml.
"""
import base64
import json
import math
import struct

FLOAT, UBYTE, USHORT = 5126, 5121, 5123

buffer = bytearray()
views, accessors = [], []


def add(data, component, type_, count, normalized=False):
    while len(buffer) % 4:
        buffer.append(0)
    views.append({"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data)})
    buffer.extend(data)
    accessor = {"bufferView": len(views) - 1, "componentType": component,
                "count": count, "type": type_}
    if normalized:
        accessor["normalized"] = True
    accessors.append(accessor)
    return len(accessors) - 1


def floats(values, type_, per):
    data = struct.pack("<%df" % len(values), *values)
    return add(data, FLOAT, type_, len(values) // per)


def vec3_with_bounds(values):
    index = floats(values, "VEC3", 3)
    accessors[index]["min"] = [min(values[c::3]) for c in range(3)]
    accessors[index]["max"] = [max(values[c::3]) for c in range(3)]
    return index


def cube(half):
    """24 vertices (flat normals per face), 36 unsigned-short indices."""
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0, 0, 0]
            n[axis] = sign
            u = [0, 0, 0]
            u[(axis + 1) % 3] = 1
            v = [0, 0, 0]
            v[(axis + 2) % 3] = 1
            base = len(positions) // 3
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions += [half * (n[c] + a * u[c] + b * v[c]) for c in range(3)]
                normals += n
            # Counter-clockwise seen from outside.
            quad = [0, 1, 2, 0, 2, 3] if sign > 0 else [0, 2, 1, 0, 3, 2]
            indices += [base + q for q in quad]
    return positions, normals, indices


def quat_axis_angle(axis, degrees):
    """glTF order x, y, z, w."""
    h = math.radians(degrees) / 2
    n = math.sqrt(sum(a * a for a in axis))
    return [axis[0] / n * math.sin(h), axis[1] / n * math.sin(h),
            axis[2] / n * math.sin(h), math.cos(h)]


def look_at(eye, target):
    """Camera rotation (x, y, z, w): -Z towards target, +Y up."""
    f = [t - e for t, e in zip(target, eye)]
    fl = math.sqrt(sum(x * x for x in f))
    f = [x / fl for x in f]
    r = [f[1] * 0 - f[2] * 1, f[2] * 0 - f[0] * 0, f[0] * 1 - f[1] * 0]  # f x up
    rl = math.sqrt(sum(x * x for x in r))
    r = [x / rl for x in r]
    u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    z = [-x for x in f]
    m = [[r[0], u[0], z[0]], [r[1], u[1], z[1]], [r[2], u[2], z[2]]]  # columns r, u, z
    w = math.sqrt(max(0.0, 1 + m[0][0] + m[1][1] + m[2][2])) / 2
    return [(m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w),
            (m[1][0] - m[0][1]) / (4 * w), w]


meshes = []


def add_mesh(name, positions, normals, indices, material, index_type):
    if index_type == UBYTE:
        idx = add(bytes(indices), UBYTE, "SCALAR", len(indices))
    else:
        idx = add(struct.pack("<%dH" % len(indices), *indices), USHORT, "SCALAR", len(indices))
    meshes.append({"name": name, "primitives": [{
        "attributes": {"POSITION": vec3_with_bounds(positions),
                       "NORMAL": floats(normals, "VEC3", 3)},
        "indices": idx, "material": material}]})
    return len(meshes) - 1


materials = [
    {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.45, 0.45, 0.5, 1],
                                               "metallicFactor": 0}},
    {"name": "hand", "pbrMetallicRoughness": {"baseColorFactor": [0.85, 0.25, 0.2, 1],
                                              "metallicFactor": 0}},
    {"name": "slider", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.45, 0.9, 1],
                                                "metallicFactor": 0}},
    {"name": "pulse", "pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.8, 0.35, 1],
                                               "metallicFactor": 0}},
]

ground = add_mesh("ground", [-4, 0, -4, 4, 0, -4, 4, 0, 4, -4, 0, 4], [0, 1, 0] * 4,
                  [0, 2, 1, 0, 3, 2], 0, UBYTE)
small = cube(0.2)
hand = add_mesh("hand", *small, 1, USHORT)
slider = add_mesh("slider", *small, 2, USHORT)
pulse = add_mesh("pulse", *cube(0.2), 3, USHORT)

nodes = [
    {"name": "ground", "mesh": ground},
    {"name": "pivot", "translation": [-1.1, 0.45, 0], "children": [2]},
    {"name": "hand", "mesh": hand, "translation": [0.75, 0, 0]},
    {"name": "slider", "mesh": slider, "translation": [-0.5, 0.2, 1.0]},
    {"name": "pulse", "mesh": pulse, "translation": [0.4, 0.3, -1.0]},
    {"name": "Cam", "camera": 0, "translation": [0, 1.9, 3.9],
     "rotation": look_at([0, 1.9, 3.9], [-0.1, 0.3, 0])},
    {"name": "lamp", "translation": [1.0, 5.0, 2.0],
     "extensions": {"KHR_lights_punctual": {"light": 0}}},
]

samplers, channels = [], []


def channel(node, path, times, values, per, interpolation):
    samplers.append({"input": floats(times, "SCALAR", 1),
                     "output": floats(values, "VEC4" if per == 4 else "VEC3", per),
                     "interpolation": interpolation})
    channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})


# Frame 12 at 24 fps is t = 0.5; the half-frame shutter opens at 0.48958
# and closes at 0.51042.
#
# pivot: LINEAR rotation about Y, 90 degrees per 0.03 s. The third key is
# written as the negated quaternion of 180 degrees (the same rotation), so
# keys 1 and 2 lie on opposite hemispheres: only a shortest-path slerp keeps
# turning forward through the shutter.
k180 = [-c for c in quat_axis_angle([0, 1, 0], 180)]
channel(1, "rotation", [0.0, 0.47, 0.5, 0.53],
        quat_axis_angle([0, 1, 0], 0) + quat_axis_angle([0, 1, 0], 0) +
        quat_axis_angle([0, 1, 0], 90) + k180, 4, "LINEAR")

# slider: CUBICSPLINE translation along +X from x = -0.5 to x = 1.0 between
# t = 0.48 and 0.52. Key 0 leaves at 60 m/s (out-tangent), key 1 arrives at
# rest (in-tangent 0): fast early, slow late, so its streak is bright at the
# right end. Tangents are per second and the spec scales them by the 0.04 s
# interval.
def cubic_key(in_t, value, out_t):
    return in_t + value + out_t


channel(3, "translation", [0.0, 0.48, 0.52],
        cubic_key([0, 0, 0], [-0.5, 0.2, 1.0], [0, 0, 0]) +
        cubic_key([0, 0, 0], [-0.5, 0.2, 1.0], [60, 0, 0]) +
        cubic_key([0, 0, 0], [1.0, 0.2, 1.0], [0, 0, 0]), 3, "CUBICSPLINE")

# pulse: STEP scale 1, then 1.8 from t = 0.47, then 1 again from t = 0.53:
# held at 1.8 through the whole shutter, so a sharp large cube. (A step
# inside the shutter cannot be given to Embree, whose motion is linear
# between time steps; smear would approximate it with many steps and warn.)
channel(4, "scale", [0.0, 0.47, 0.53], [1, 1, 1, 1.8, 1.8, 1.8, 1, 1, 1], 3, "STEP")

doc = {
    "asset": {"version": "2.0", "generator": "tests/render/cases/gltf_import/make_shot.py"},
    "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"name": "lamp", "type": "point", "color": [1, 0.95, 0.9], "intensity": 64}]}},
    "scene": 0,
    "scenes": [{"nodes": [0, 1, 3, 4, 5, 6]}],
    "nodes": nodes,
    "meshes": meshes,
    "materials": materials,
    "cameras": [{"type": "perspective", "perspective": {
        "yfov": math.radians(35), "aspectRatio": 16 / 9, "znear": 0.1}}],
    "animations": [{"name": "shot", "samplers": samplers, "channels": channels}],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(buffer),
                 "uri": "data:application/octet-stream;base64," +
                        base64.b64encode(bytes(buffer)).decode("ascii")}],
}

with open("shot.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
