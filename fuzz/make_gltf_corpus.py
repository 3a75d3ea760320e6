#!/usr/bin/env python3
"""Writes the glTF fuzz seeds in fuzz/corpus/gltf/ and the dictionary
fuzz/gltf.dict. Every seed is built here from scratch (no external files:
the fuzz target resolves external URIs against /nonexistent), as .gltf with
the buffer in a base64 data: URI or as .glb with a BIN chunk, each under
8 KB:

  valid    each sampler (STEP, LINEAR, CUBICSPLINE) on each path (translation,
           rotation, scale), normalised-integer outputs (BYTE, UNSIGNED_BYTE,
           SHORT, UNSIGNED_SHORT), a node hierarchy with a matrix, cameras,
           punctual lights, materials, strips/fans/sparse accessors, several
           animations, a skinned and morphed mesh (the warning paths)
  broken   a few of the breakages in src/gltf/bad_file_test.cpp (accessor
           past its view, repeated key time, a node its own child, missing
           external buffer, truncated and version-1 GLB containers, ...)

The output is deterministic; run it again after changing it.
"""
import base64
import copy
import json
import pathlib
import struct

ROOT = pathlib.Path(__file__).resolve().parent.parent
FUZZ = ROOT / "fuzz"
OUT = FUZZ / "corpus" / "gltf"
MAX_SEED_BYTES = 8192

BYTE, UBYTE, SHORT, USHORT, UINT, FLOAT = 5120, 5121, 5122, 5123, 5125, 5126
PACK = {BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I", FLOAT: "f"}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


class Gltf:
    """The Python twin of src/gltf/test_support.h's GltfBuilder."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}]}
        self.bin = bytearray()

    def view(self, data, stride=0):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        self.bin += data
        self.doc.setdefault("bufferViews", []).append(view)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, values, component_type, type_, normalized=False):
        data = struct.pack("<%d%s" % (len(values), PACK[component_type]), *values)
        accessor = {"bufferView": self.view(data), "componentType": component_type,
                    "count": len(values) // COMPONENTS[type_], "type": type_}
        if normalized:
            accessor["normalized"] = True
        self.doc.setdefault("accessors", []).append(accessor)
        return len(self.doc["accessors"]) - 1

    def floats(self, values, type_):
        return self.accessor(values, FLOAT, type_)

    def node(self, node, root=True):
        self.doc.setdefault("nodes", []).append(node)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def channel(self, animation, node, path, times, output, interpolation):
        animations = self.doc.setdefault("animations", [])
        while len(animations) <= animation:
            animations.append({"channels": [], "samplers": []})
        a = animations[animation]
        a["samplers"].append({"input": self.floats(times, "SCALAR"), "output": output,
                              "interpolation": interpolation})
        a["channels"].append({"sampler": len(a["samplers"]) - 1,
                              "target": {"node": node, "path": path}})

    def triangle_mesh(self, positions=(0, 0, 0, 1, 0, 0, 0, 1, 0), material=None):
        primitive = {"attributes": {"POSITION": self.floats(list(positions), "VEC3")}}
        if material is not None:
            primitive["material"] = material
        self.doc.setdefault("meshes", []).append({"primitives": [primitive]})
        return len(self.doc["meshes"]) - 1

    def gltf(self, external=None):
        d = copy.deepcopy(self.doc)
        if self.bin:
            uri = external or ("data:application/octet-stream;base64," +
                               base64.b64encode(bytes(self.bin)).decode())
            d["buffers"] = [{"byteLength": len(self.bin), "uri": uri}]
        return json.dumps(d, separators=(",", ":")).encode()

    def glb(self):
        d = copy.deepcopy(self.doc)
        binary = bytes(self.bin) + b"\0" * (-len(self.bin) % 4)
        if binary:
            d["buffers"] = [{"byteLength": len(self.bin)}]
        text = json.dumps(d, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        total = 12 + 8 + len(text) + (8 + len(binary) if binary else 0)
        out = b"glTF" + struct.pack("<II", 2, total) + struct.pack("<II", len(text), 0x4E4F534A)
        out += text
        if binary:
            out += struct.pack("<II", len(binary), 0x004E4942) + binary
        return out


def valid():
    """bad_file_test.cpp's Valid(): an indexed triangle on node 0 "tri", one
    LINEAR rotation channel (accessors 0 positions, 1 indices, 2 rotations,
    3 times)."""
    g = Gltf()
    positions = g.floats([0, 0, 0, 1, 0, 0, 0, 1, 0], "VEC3")
    indices = g.accessor([0, 1, 2, 0], USHORT, "SCALAR")
    g.doc["accessors"][indices]["count"] = 3
    g.doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": positions},
                                        "indices": indices}]}]
    node = g.node({"name": "tri", "mesh": 0})
    g.channel(0, node, "rotation", [0.0, 0.5, 1.0],
              g.floats([0, 0, 0, 1, 0, 0, 0.7071068, 0.7071068, 0, 0, 1, 0], "VEC4"), "LINEAR")
    g.doc["animations"][0]["name"] = "spin"
    return g


def one_channel(path, interpolation):
    """A triangle on a node whose `path` is animated with `interpolation`."""
    g = Gltf()
    node = g.node({"name": f"{path}_{interpolation.lower()}", "mesh": g.triangle_mesh()})
    times = [0.0, 0.5, 1.25]
    cubic = interpolation == "CUBICSPLINE"
    if path == "rotation":
        keys = [[0, 0, 0, 1], [0, 0.3826834, 0, 0.9238795], [0, 0.7071068, 0, 0.7071068]]
        tangent = [0, 0.5, 0, -0.2]
        type_ = "VEC4"
    else:
        keys = [[0, 0, 0], [1, 2, -1], [0.5, 3, 2]] if path == "translation" else \
               [[1, 1, 1], [2, 0.5, 1], [0.25, 1, 3]]
        tangent = [0.5, -1, 2]
        type_ = "VEC3"
    values = []
    for k in keys:
        values += (tangent + k + [-t for t in tangent]) if cubic else k
    g.channel(0, node, path, times, g.floats(values, type_), interpolation)
    g.doc["animations"][0]["name"] = f"{path} {interpolation}"
    return g


def normalized_outputs():
    """Rotations as normalised BYTE and SHORT, translation as normalised
    UNSIGNED_SHORT, scale as normalised UNSIGNED_BYTE (§3.11)."""
    g = Gltf()
    a = g.node({"name": "byte_rotation", "mesh": g.triangle_mesh()})
    b = g.node({"name": "short_rotation"})
    times = [0.0, 1.0]
    g.channel(0, a, "rotation", times, g.accessor([0, 0, 0, 127, 0, 90, 0, 90], BYTE, "VEC4",
                                                   True), "LINEAR")
    g.channel(0, a, "translation", times,
              g.accessor([0, 0, 0, 65535, 32768, 0], USHORT, "VEC3", True), "LINEAR")
    g.channel(0, b, "rotation", times,
              g.accessor([0, 0, 0, 32767, -23170, 0, 0, 23170], SHORT, "VEC4", True), "STEP")
    g.channel(0, b, "scale", times, g.accessor([255, 255, 255, 128, 255, 64], UBYTE, "VEC3", True),
              "LINEAR")
    return g


def hierarchy():
    """Three levels: an animated root, a child with a matrix, a grandchild
    with TRS, and an unnamed node (named node<i> by the importer)."""
    g = Gltf()
    mesh = g.triangle_mesh()
    leaf = g.node({"name": "leaf", "mesh": mesh, "translation": [0, 1, 0],
                   "rotation": [0, 0, 0.3826834, 0.9238795], "scale": [1, 2, 1]}, root=False)
    middle = g.node({"name": "arm", "children": [leaf],
                     "matrix": [0, 0, -2, 0, 0, 2, 0, 0, 2, 0, 0, 0, 1, 2, 3, 1]}, root=False)
    unnamed = g.node({"mesh": mesh}, root=False)
    root = g.node({"name": "root", "children": [middle, unnamed]})
    g.channel(0, root, "translation", [0, 1, 2], g.floats([0, 0, 0, 1, 0, 0, 1, 1, 0], "VEC3"),
              "LINEAR")
    g.channel(0, middle, "rotation", [0, 2],
              g.floats([0, 0, 0, 1, 0, 1, 0, 0], "VEC4"), "LINEAR")
    return g


def cameras():
    """A perspective camera on an animated child node, an orthographic one
    (warned about and not used), and a duplicate node name."""
    g = Gltf()
    g.doc["cameras"] = [
        {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.5, "znear": 0.1}},
        {"type": "orthographic",
         "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}},
    ]
    lens = g.node({"name": "lens", "camera": 0, "translation": [0, 0, 5]}, root=False)
    rig = g.node({"name": "rig", "children": [lens]})
    g.node({"name": "rig", "camera": 1})
    g.node({"name": "camera", "mesh": g.triangle_mesh()})
    g.channel(0, rig, "rotation", [0, 1, 2],
              g.floats([0, 0, 0, 1, 0, 0.7071068, 0, 0.7071068, 0, 1, 0, 0], "VEC4"), "LINEAR")
    return g


def lights():
    """KHR_lights_punctual: point, spot (a warning), directional on a rotated
    node, and one of unknown type."""
    g = Gltf()
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "color": [1, 0.5, 0.25], "intensity": 20},
        {"type": "spot", "intensity": 5, "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}},
        {"type": "directional", "intensity": 3},
        {"type": "area", "intensity": 1},
    ]}}
    for i, name in enumerate(["bulb", "spot", "sun", "panel"]):
        node = {"name": name, "translation": [i, 2, 0],
                "extensions": {"KHR_lights_punctual": {"light": i}}}
        if name == "sun":
            node["rotation"] = [-0.3826834, 0, 0, 0.9238795]
        g.node(node)
    g.node({"name": "floor", "mesh": g.triangle_mesh([-5, 0, -5, 5, 0, -5, 0, 0, 5])})
    return g


def materials():
    """An indexed quad with normals and normalised UNSIGNED_BYTE uvs, a strip
    and a fan, a sparse accessor, and PBR materials mapping to diffuse,
    metal, glass and emissive."""
    g = Gltf()
    g.doc["extensionsUsed"] = ["KHR_materials_emissive_strength", "KHR_materials_transmission",
                               "KHR_materials_ior", "EXT_unknown"]
    g.doc["materials"] = [
        {"name": "paint", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.1, 1],
                                                   "metallicFactor": 0}},
        {"name": "steel", "pbrMetallicRoughness": {"metallicFactor": 0.7, "roughnessFactor": 0.3}},
        {"pbrMetallicRoughness": {"metallicFactor": 0},
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                        "KHR_materials_ior": {"ior": 1.33}}},
        {"name": "lamp", "emissiveFactor": [1, 0.9, 0.8], "alphaMode": "BLEND",
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}},
    ]
    positions = g.floats([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], "VEC3")
    normals = g.floats([0, 0, 1] * 4, "VEC3")
    uvs = g.accessor([0, 0, 255, 0, 255, 255, 0, 255], UBYTE, "VEC2", True)
    quad = g.accessor([0, 1, 2, 0, 2, 3], UINT, "SCALAR")
    sparse = g.floats([0, 0, 0] * 4, "VEC3")
    g.doc["accessors"][sparse]["sparse"] = {
        "count": 2,
        "indices": {"bufferView": g.view(struct.pack("<2H", 1, 3)), "componentType": USHORT},
        "values": {"bufferView": g.view(struct.pack("<6f", 2, 0, 0, 0, 2, 0))},
    }
    g.doc["meshes"] = [{"name": "panel", "primitives": [
        {"attributes": {"POSITION": positions, "NORMAL": normals, "TEXCOORD_0": uvs},
         "indices": quad, "material": 0},
        {"attributes": {"POSITION": positions}, "mode": 5, "material": 1},
        {"attributes": {"POSITION": sparse}, "mode": 6, "material": 2},
        {"attributes": {"POSITION": positions}, "mode": 0, "material": 3},
        {"attributes": {"POSITION": positions}, "material": 3},
    ]}]
    g.node({"name": "panel", "mesh": 0})
    return g


def skin_and_morph():
    """bad-file-test's skins and morph targets: loaded with warnings."""
    g = Gltf()
    mesh = g.triangle_mesh()
    target = g.floats([0, 0, 0.1, 0, 0, 0.1, 0, 0, 0.1], "VEC3")
    g.doc["meshes"][mesh]["name"] = "face"
    g.doc["meshes"][mesh]["primitives"][0]["targets"] = [{"POSITION": target}]
    g.doc["meshes"][mesh]["weights"] = [0.5]
    joint = g.node({"name": "bone"})
    g.doc["skins"] = [{"joints": [joint]}]
    body = g.node({"name": "body", "mesh": mesh, "skin": 0})
    g.channel(0, body, "weights", [0, 1], g.floats([0, 1], "SCALAR"), "LINEAR")
    g.channel(0, joint, "translation", [0, 1], g.floats([0, 0, 0, 0, 1, 0], "VEC3"), "STEP")
    return g


def two_animations():
    """Two animations (the first plays, with a warning), one channel with no
    target node, one with an unknown path, and a file without a scene."""
    g = Gltf()
    node = g.node({"name": "box", "mesh": g.triangle_mesh()})
    g.channel(0, node, "translation", [0, 1], g.floats([0, 0, 0, 1, 0, 0], "VEC3"), "LINEAR")
    g.channel(1, node, "scale", [0.5, 3], g.floats([1, 1, 1, 2, 2, 2], "VEC3"), "STEP")
    g.doc["animations"][0]["name"] = "slide"
    g.doc["animations"][1]["name"] = "grow"
    g.doc["animations"][1]["channels"].append({"sampler": 0, "target": {"path": "rotation"}})
    g.doc["animations"][1]["channels"].append({"sampler": 0, "target": {"node": 0,
                                                                        "path": "pointer"}})
    del g.doc["scene"]
    del g.doc["scenes"]
    return g


def put_u32(data, at, value):
    return data[:at] + struct.pack("<I", value) + data[at + 4:]


def broken():
    """Breakages from src/gltf/bad_file_test.cpp, each applied to valid()."""
    def with_times(times):
        def breakit(g):
            view = g.doc["bufferViews"][g.doc["accessors"][3]["bufferView"]]
            at = view["byteOffset"]
            g.bin[at:at + 4 * len(times)] = struct.pack("<%df" % len(times), *times)
        return breakit

    def set_(path, value):
        def breakit(g):
            target = g.doc
            for key in path[:-1]:
                target = target[key]
            target[path[-1]] = value
        return breakit

    json_cases = {
        "accessor_past_its_view": set_(["accessors", 2, "byteOffset"], 8),
        "accessor_count_beyond_data": set_(["accessors", 0, "count"], 20),
        "repeated_key_time": with_times([0.0, 0.5, 0.5]),
        "node_its_own_child": set_(["nodes", 0, "children"], [0]),
        "cubic_spline_without_tangents":
            set_(["animations", 0, "samplers", 0, "interpolation"], "CUBICSPLINE"),
        "zero_rotation_on_a_node": set_(["nodes", 0, "rotation"], [0, 0, 0, 0]),
        "sparse_indices_out_of_order": None,  # below
        "required_extension": set_(["extensionsRequired"], ["KHR_draco_mesh_compression"]),
    }
    for name, breakit in json_cases.items():
        g = valid()
        if name == "sparse_indices_out_of_order":
            idx = g.view(bytes([1, 0, 0, 0]))
            val = g.view(bytes(24))
            g.doc["accessors"][0]["sparse"] = {
                "count": 2, "indices": {"bufferView": idx, "componentType": UBYTE},
                "values": {"bufferView": val}}
        else:
            breakit(g)
        yield f"broken_{name}.gltf", g.gltf()
    yield "broken_missing_external_buffer.gltf", valid().gltf(external="gone.bin")

    good = valid().glb()
    json_length = struct.unpack_from("<I", good, 12)[0]
    bin_at = 20 + json_length
    yield "broken_glb_cut_in_half.glb", good[:len(good) // 2]
    yield "broken_glb_version_1.glb", put_u32(good, 4, 1)
    yield "broken_glb_bin_chunk_longer_than_file.glb", put_u32(good, bin_at, len(good))
    yield "broken_glb_first_chunk_not_json.glb", put_u32(good, 16, 0x004E4942)
    yield "broken_not_json.gltf", b"{\"asset\": {}}"


def seeds():
    yield "valid.gltf", valid().gltf()
    yield "valid.glb", valid().glb()
    for path in ("translation", "rotation", "scale"):
        for interpolation in ("STEP", "LINEAR", "CUBICSPLINE"):
            g = one_channel(path, interpolation)
            # Alternate containers so each path and sampler is in both.
            glb = (path == "rotation") != (interpolation == "LINEAR")
            name = f"{path}_{interpolation.lower()}"
            yield (name + ".glb", g.glb()) if glb else (name + ".gltf", g.gltf())
    yield "normalized_outputs.glb", normalized_outputs().glb()
    yield "normalized_outputs.gltf", normalized_outputs().gltf()
    yield "hierarchy.gltf", hierarchy().gltf()
    yield "cameras.glb", cameras().glb()
    yield "lights.gltf", lights().gltf()
    yield "materials.glb", materials().glb()
    yield "skin_and_morph.gltf", skin_and_morph().gltf()
    yield "two_animations_no_scene.gltf", two_animations().gltf()
    yield from broken()


# glTF 2.0 JSON property names and enum strings, the GLB magic and chunk
# types, and numbers at the edges of what the importer checks.
DICTIONARY = [
    "asset", "version", "2.0", "scene", "scenes", "nodes", "children", "mesh", "meshes",
    "primitives", "attributes", "POSITION", "NORMAL", "TEXCOORD_0", "TANGENT", "COLOR_0",
    "JOINTS_0", "WEIGHTS_0", "indices", "material", "materials", "mode", "targets", "weights",
    "accessors", "bufferView", "bufferViews", "byteOffset", "byteLength", "byteStride", "buffer",
    "buffers", "uri", "data:application/octet-stream;base64,", "data:image/png;base64,",
    "componentType", "count", "type", "normalized", "min", "max", "sparse", "values",
    "SCALAR", "VEC2", "VEC3", "VEC4", "MAT4", "5120", "5121", "5122", "5123", "5125", "5126",
    "animations", "channels", "samplers", "sampler", "target", "node", "path", "input", "output",
    "interpolation", "LINEAR", "STEP", "CUBICSPLINE", "translation", "rotation", "scale",
    "matrix", "name", "camera", "cameras", "perspective", "orthographic", "yfov", "aspectRatio",
    "znear", "zfar", "xmag", "ymag", "skin", "skins", "joints", "inverseBindMatrices",
    "extensions", "extensionsUsed", "extensionsRequired", "extras", "KHR_lights_punctual",
    "lights", "light", "point", "spot", "directional", "intensity", "color", "range",
    "innerConeAngle", "outerConeAngle", "KHR_materials_emissive_strength", "emissiveStrength",
    "KHR_materials_transmission", "transmissionFactor", "KHR_materials_ior", "ior",
    "KHR_mesh_quantization", "KHR_texture_transform", "KHR_draco_mesh_compression",
    "pbrMetallicRoughness", "baseColorFactor", "baseColorTexture", "metallicFactor",
    "roughnessFactor", "metallicRoughnessTexture", "emissiveFactor", "emissiveTexture",
    "normalTexture", "occlusionTexture", "alphaMode", "OPAQUE", "BLEND", "MASK", "doubleSided",
    "textures", "images", "source", "index", "texCoord", "mimeType", "image/png",
    "glTF", "\x02\x00\x00\x00", "JSON", "BIN\x00", "{", "}", "[", "]", ":", ",", "\"",
    "true", "false", "null", "0", "-1", "1e38", "3.5e38", "-3.5e38", "1e308", "-1e308", "1e400",
    "5e-324", "1e-45", "4294967295", "2147483648", "65535", "252", "256", "3.1415927",
]


def dictionary_line(index, token):
    escaped = "".join(c if c.isprintable() and c not in '"\\' else f"\\x{ord(c):02x}"
                      for c in token)
    return f'kw{index}="{escaped}"\n'


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.iterdir():
        old.unlink()
    for name, data in seeds():
        assert len(data) < MAX_SEED_BYTES, f"{name} is {len(data)} bytes"
        (OUT / name).write_bytes(data)
    tokens = sorted(set(DICTIONARY))
    (FUZZ / "gltf.dict").write_text("# Generated by fuzz/make_gltf_corpus.py.\n" +
                                    "".join(dictionary_line(i, t) for i, t in enumerate(tokens)))
    print(f"seeds: {len(list(OUT.iterdir()))} gltf, dictionary: {len(tokens)} tokens")


if __name__ == "__main__":
    main()
