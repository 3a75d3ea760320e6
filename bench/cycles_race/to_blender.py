"""Build a smear scene in Blender and render one frame with Cycles.

Run by race.py as
    blender --background --factory-startup --python to_blender.py -- \
        --scene S.toml --smear path/to/smear --frame F --out frame.exr [options]

Blender is a benchmark-only tool here: nothing in smear depends on it.

How the smear scene maps (see README.md in this folder for what cannot):
  * geometry: each object's OBJ, imported with the axes left as they are
    (smear's Y-up world is used unchanged as Blender's world; nothing in the
    mapping depends on which axis is "up" except environment maps, which are
    re-oriented in the world shader);
  * motion: the world matrix of every object and of the camera comes from
    `smear sample` (so parents, arc-length timing, squad, ... are evaluated by
    smear itself) at exactly the sub-frame times at which Cycles samples
    motion: 2^steps + 1 times evenly spread over the open shutter. Cycles then
    interpolates between them (decomposed, quaternion) as smear's Embree time
    steps do;
  * camera: smear's fov_deg is the vertical field of view, the camera looks
    down its -Z with Y up, exactly as a Blender camera does;
  * smear max_bounces counts scattering vertices (1 = direct light only);
    Cycles' max_bounces counts indirect bounces (0 = direct light only), so
    Cycles gets max_bounces - 1;
  * sphere light -> point light with shadow_soft_size = radius and
    energy = power * LIGHT_POWER_FACTOR (both are the sphere's total emitted
    watts; the factor is checked by race.py --calibrate).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time
import tomllib

import bpy
from mathutils import Matrix

# Cycles' point light of energy P watts and radius r has surface radiance
# P / (4 pi^2 r^2) (scene/light.cpp: invarea = 1/(pi r^2), eval_fac = invarea/(4 pi)),
# which is smear's sphere light formula (render/lights.cpp). race.py --calibrate
# measures the ratio of the two renders of a lit plane; the measured value is
# recorded in README.md.
LIGHT_POWER_FACTOR = 1.0


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="to_blender.py")
    p.add_argument("--scene", required=True)
    p.add_argument("--smear", required=True, help="the smear binary (for `smear sample`)")
    p.add_argument("--frame", type=int, required=True)
    p.add_argument("--out", required=True, help="output EXR (32-bit float RGBA)")
    p.add_argument("--width", type=int)
    p.add_argument("--height", type=int)
    p.add_argument("--spp", type=int)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--max-bounces", type=int, help="smear's meaning (1 = direct light only)")
    p.add_argument("--motion-steps", type=int, default=4,
                   help="Cycles object motion steps: 2^steps + 1 transforms across the shutter")
    p.add_argument("--light-power-factor", type=float, default=LIGHT_POWER_FACTOR)
    p.add_argument("--timing-json", help="write build/render wall times and Cycles' own report here")
    p.add_argument("--save-blend", help="also save the built .blend (for inspection)")
    return p.parse_args(argv)


def fail(message):
    print(f"to_blender.py: error: {message}", file=sys.stderr)
    sys.exit(2)


WARNINGS = []


def warn(message):
    WARNINGS.append(message)
    print(f"to_blender.py: warning: {message}", file=sys.stderr)


# ---------------------------------------------------------------- materials


def node_material(name, build):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.target = "CYCLES"
    shader = build(nt)
    nt.links.new(shader.outputs[0], out.inputs["Surface"])
    return mat


def rgba(c):
    return (float(c[0]), float(c[1]), float(c[2]), 1.0)


def make_material(name, kind, color, roughness=0.0, ior=1.5, emission=None):
    """One smear material (render/bsdf.h) as a Cycles node tree."""
    if kind == "diffuse":
        def build(nt):
            d = nt.nodes.new("ShaderNodeBsdfDiffuse")
            d.inputs["Color"].default_value = rgba(color)
            d.inputs["Roughness"].default_value = 0.0  # Lambert, as smear
            return d
    elif kind == "metal":
        # smear: single-scattering GGX, alpha = roughness^2, Schlick Fresnel with F0 =
        # colour at the microfacet normal. Principled (metallic 1, GGX, not multiscatter)
        # is the same lobe with alpha = roughness^2; its Fresnel is Cycles' F0-to-white
        # blend driven by a dielectric curve, close to but not exactly Schlick.
        def build(nt):
            b = nt.nodes.new("ShaderNodeBsdfPrincipled")
            b.distribution = "GGX"
            b.inputs["Base Color"].default_value = rgba(color)
            b.inputs["Metallic"].default_value = 1.0
            b.inputs["Roughness"].default_value = float(roughness)
            b.inputs["Specular"].default_value = 0.5
            return b
    elif kind == "glass":
        # smear: reflection untinted, transmission tinted, chosen by Fresnel. A sharp
        # Glass BSDF would tint both, so: mix(refraction * tint, white mirror, Fresnel).
        def build(nt):
            fres = nt.nodes.new("ShaderNodeFresnel")
            fres.inputs["IOR"].default_value = float(ior)
            refr = nt.nodes.new("ShaderNodeBsdfRefraction")
            refr.distribution = "SHARP"
            refr.inputs["Color"].default_value = rgba(color)
            refr.inputs["IOR"].default_value = float(ior)
            refl = nt.nodes.new("ShaderNodeBsdfGlossy")
            refl.distribution = "SHARP"
            refl.inputs["Color"].default_value = (1, 1, 1, 1)
            mix = nt.nodes.new("ShaderNodeMixShader")
            nt.links.new(fres.outputs[0], mix.inputs[0])
            nt.links.new(refr.outputs[0], mix.inputs[1])
            nt.links.new(refl.outputs[0], mix.inputs[2])
            return mix
    elif kind == "emissive":
        def build(nt):
            e = nt.nodes.new("ShaderNodeEmission")
            e.inputs["Color"].default_value = rgba(emission)
            e.inputs["Strength"].default_value = 1.0  # Cycles: strength 1 = radiance 1
            return e
    else:
        fail(f"material {name!r}: unknown type {kind!r}")
    return node_material(name, build)


def scene_material(m):
    kind = m.get("type", "diffuse")
    color = m.get("color", [0.8, 0.8, 0.8])
    emission = None
    if kind == "emissive":
        e = m.get("emission", color)
        s = m.get("strength", 1.0)
        emission = [c * s for c in e]
    return make_material("smear:" + m["name"], kind, color, m.get("roughness", 0.0),
                         m.get("ior", 1.5), emission)


def mtl_materials(mtl_path):
    """The .mtl rules of scenes/README.md ([[object]] without `material`)."""
    mats, cur = {}, None
    with open(mtl_path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            key, *vals = line.split()
            if key == "newmtl":
                cur = mats.setdefault(" ".join(vals), {})
            elif cur is not None:
                cur[key] = [float(v) for v in vals] if key != "illum" else int(vals[0])
    out = {}
    for name, d in mats.items():
        kd = d.get("Kd", [0.8, 0.8, 0.8])
        ks = d.get("Ks", [0.0, 0.0, 0.0])
        ke = d.get("Ke", [0.0, 0.0, 0.0])
        dissolve = d.get("d", [1.0])[0]
        illum = d.get("illum", -1)
        if max(ke) > 0:
            mat = make_material(name, "emissive", kd, emission=ke)
        elif dissolve < 1 or illum in (4, 6, 7):
            tint = d.get("Tf", kd)
            ni = d.get("Ni", [1.5])[0]
            mat = make_material(name, "glass", tint, ior=ni if ni > 1 else 1.5)
        elif "Pm" in d and d["Pm"][0] >= 0.5:
            mat = make_material(name, "metal", kd, roughness=d.get("Pr", [0.0])[0])
        elif sum(ks) > sum(kd):  # "Ks brighter than Kd"
            ns = d.get("Ns", [0.0])[0]
            alpha = math.sqrt(2.0 / (ns + 2.0))  # Walter et al.
            mat = make_material(name, "metal", ks, roughness=math.sqrt(alpha))
        else:
            mat = make_material(name, "diffuse", kd)
        out[name] = mat
    return out


# ---------------------------------------------------------------- motion


def motion_times(render, frame):
    """Sub-frame times (in frames) at which Cycles samples motion, and the shutter."""
    shutter = float(render.get("shutter", 0.5))
    position = render.get("shutter_position", "center")
    offset = {"start": 0.5, "center": 0.0, "end": -0.5}[position] * shutter
    return shutter, position, offset


def sample_world(smear, scene_path, name, times):
    cmd = [smear, "sample", scene_path, "--object", name, "--format", "json"]
    for t in times:
        cmd += ["--time", repr(t)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"`{' '.join(cmd[:5])}` failed: {r.stderr.strip()}")
    return [Matrix(s["matrix"]) for s in json.loads(r.stdout)]


def key_world_matrices(obj, frames, matrices):
    """Keyframe obj's world transform at sub-frame times (linear, quaternions)."""
    obj.rotation_mode = "QUATERNION"
    static = all(m == matrices[0] for m in matrices)
    prev_q = None
    for f, m in zip(frames, matrices):
        loc, q, scale = m.decompose()
        if prev_q is not None and prev_q.dot(q) < 0:  # keep keys on one hemisphere
            q.negate()
        prev_q = q
        obj.location, obj.rotation_quaternion, obj.scale = loc, q, scale
        if not static:
            for path in ("location", "rotation_quaternion", "scale"):
                obj.keyframe_insert(data_path=path, frame=f)
    if not static and obj.animation_data and obj.animation_data.action:
        for fc in obj.animation_data.action.fcurves:
            for kp in fc.keyframe_points:
                kp.interpolation = "LINEAR"
    obj.cycles.use_motion_blur = not static
    return static


# ---------------------------------------------------------------- scene


def main():
    args = parse_args()
    t_start = time.perf_counter()
    scene_path = os.path.abspath(args.scene)
    scene_dir = os.path.dirname(scene_path)
    with open(scene_path, "rb") as f:
        doc = tomllib.load(f)
    if doc.get("import"):
        fail("[[import]] (glTF) scenes are not mapped")
    render = doc.get("render", {})
    width = args.width or render.get("width", 640)
    height = args.height or render.get("height", 360)
    spp = args.spp or render.get("spp", 16)
    max_bounces = args.max_bounces if args.max_bounces is not None else render.get("max_bounces", 4)
    fps = float(render.get("fps", 24))
    shutter, position, offset = motion_times(render, args.frame)
    if render.get("shutter_curve", "box") != "box":
        warn("shutter_curve other than box is rendered as box")

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_set(args.frame)

    # Cycles samples motion at 2^steps + 1 times across the open shutter; keying at
    # exactly those times makes Blender's sub-frame evaluation return smear's matrices.
    n_times = (2 << (args.motion_steps - 1)) + 1
    if shutter > 0:
        key_frames = [args.frame + offset + shutter * (k / (n_times - 1) - 0.5)
                      for k in range(n_times)]
    else:
        key_frames = [float(args.frame)]
    key_times = [f / fps for f in key_frames]

    materials = {m["name"]: scene_material(m) for m in doc.get("material", [])}

    mesh_cache = {}  # OBJ path -> (mesh datablock, {mtl name: material})
    n_objects = n_static = 0
    for o in doc.get("object", []):
        if "mesh" not in o:
            continue  # a null transform: children's world matrices come from smear
        path = os.path.normpath(os.path.join(scene_dir, o["mesh"]))
        if path not in mesh_cache:
            before = set(bpy.data.objects)
            bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
            new = [x for x in bpy.data.objects if x not in before]
            if len(new) > 1:  # several `o` groups: one mesh, as smear loads it
                with bpy.context.temp_override(active_object=new[0], selected_editable_objects=new):
                    bpy.ops.object.join()
            src = new[0]
            mtl = {}
            with open(path) as f:
                for line in f:
                    if line.startswith("mtllib"):
                        mtl.update(mtl_materials(os.path.join(os.path.dirname(path),
                                                              line.split(None, 1)[1].strip())))
            mesh_cache[path] = (src.data, mtl)
            bpy.data.objects.remove(src)
        mesh, mtl = mesh_cache[path]
        obj = bpy.data.objects.new(o["name"], mesh)  # shared mesh: Cycles instances it
        scene.collection.objects.link(obj)
        if "material" in o:
            obj.data  # slots live on the object so instances can differ
            for i in range(max(1, len(mesh.materials))):
                if i >= len(obj.material_slots):
                    mesh.materials.append(None)
                obj.material_slots[i].link = "OBJECT"
                obj.material_slots[i].material = materials[o["material"]]
        else:
            for i, slot in enumerate(obj.material_slots):
                base = mesh.materials[i]
                name = base.name if base else None
                slot.link = "OBJECT"
                if name in mtl:
                    slot.material = mtl[name]
                else:
                    # smear's default for a face without a material is diffuse 0.8 grey
                    slot.material = materials.setdefault(
                        "__default", make_material("smear:default", "diffuse", [0.8] * 3))
        obj.cycles.motion_steps = args.motion_steps
        n_static += key_world_matrices(
            obj, key_frames, sample_world(args.smear, scene_path, o["name"], key_times))
        n_objects += 1

    # Camera
    cam_cfg = doc.get("camera", {})
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.sensor_height = 24.0
    fov = math.radians(cam_cfg.get("fov_deg", 40.0))
    cam_data.lens = 0.5 * cam_data.sensor_height / math.tan(0.5 * fov)
    cam_data.clip_start = 1e-4
    cam_data.clip_end = 1e6
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    cam.cycles.motion_steps = args.motion_steps
    key_world_matrices(cam, key_frames, sample_world(args.smear, scene_path, "camera", key_times))

    # Lights
    world = bpy.data.worlds.new("world")
    scene.world = world
    world.use_nodes = True
    wt = world.node_tree
    bg = wt.nodes["Background"]
    bg.inputs["Color"].default_value = (0, 0, 0, 1)
    bg.inputs["Strength"].default_value = 1.0
    for i, l in enumerate(doc.get("light", [])):
        kind = l["type"]
        color = l.get("color", [1.0, 1.0, 1.0])
        if kind == "sphere":
            d = bpy.data.lights.new(l.get("name", f"light{i}"), "POINT")
            d.energy = l.get("power", 100.0) * args.light_power_factor
            d.shadow_soft_size = l.get("radius", 0.1)
            d.color = color
            ob = bpy.data.objects.new(d.name, d)
            ob.location = l.get("position", [0, 0, 0])
            scene.collection.objects.link(ob)
        elif kind == "directional":
            d = bpy.data.lights.new(l.get("name", f"light{i}"), "SUN")
            d.energy = l.get("irradiance", 1.0)  # Cycles sun strength is W/m^2
            d.angle = math.radians(l.get("angle_deg", 0.0))
            d.color = color
            ob = bpy.data.objects.new(d.name, d)
            from mathutils import Vector
            direction = Vector(l.get("direction", [0, -1, 0])).normalized()
            ob.rotation_mode = "QUATERNION"
            ob.rotation_quaternion = direction.to_track_quat("-Z", "Y")  # sun shines down -Z
            scene.collection.objects.link(ob)
        elif kind == "environment":
            s = l.get("intensity", 1.0)
            if "map" in l:
                # smear: +Y up, image centre facing -Z. Cycles' equirect on a direction D
                # (Z up, centre facing +X): D = (-d.z, -d.x, d.y) maps one onto the other.
                tc = wt.nodes.new("ShaderNodeTexCoord")
                sep = wt.nodes.new("ShaderNodeSeparateXYZ")
                neg = wt.nodes.new("ShaderNodeVectorMath")
                neg.operation = "SCALE"
                neg.inputs["Scale"].default_value = -1.0
                negsep = wt.nodes.new("ShaderNodeSeparateXYZ")
                comb = wt.nodes.new("ShaderNodeCombineXYZ")
                wt.links.new(tc.outputs["Generated"], sep.inputs[0])
                wt.links.new(tc.outputs["Generated"], neg.inputs[0])
                wt.links.new(neg.outputs[0], negsep.inputs[0])
                wt.links.new(negsep.outputs["Z"], comb.inputs["X"])
                wt.links.new(negsep.outputs["X"], comb.inputs["Y"])
                wt.links.new(sep.outputs["Y"], comb.inputs["Z"])
                tex = wt.nodes.new("ShaderNodeTexEnvironment")
                tex.interpolation = "Closest"  # smear looks maps up nearest-texel
                tex.image = bpy.data.images.load(os.path.join(scene_dir, l["map"]))
                tex.image.colorspace_settings.name = "Non-Color"
                wt.links.new(comb.outputs[0], tex.inputs["Vector"])
                mul = wt.nodes.new("ShaderNodeMixRGB")
                mul.blend_type = "MULTIPLY"
                mul.inputs[0].default_value = 1.0
                mul.inputs[2].default_value = rgba([c * s for c in color])
                wt.links.new(tex.outputs[0], mul.inputs[1])
                wt.links.new(mul.outputs[0], bg.inputs["Color"])
                warn("environment map orientation is derived, not checked by a test render")
            else:
                bg.inputs["Color"].default_value = rgba([c * s for c in color])
        else:
            fail(f"light type {kind!r} not mapped")

    # Render settings: equal spp and path length, nothing that biases or adapts.
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.feature_set = "SUPPORTED"
    c.samples = spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = args.seed
    c.use_animated_seed = False
    c.pixel_filter_type = "BOX"  # smear: one uniform jitter inside the pixel (box, 1 px)
    c.filter_width = 1.0
    cycles_bounces = max(0, max_bounces - 1)
    if max_bounces == 0:
        warn("max_bounces = 0 (emission only) has no Cycles equivalent; using direct light")
    c.max_bounces = cycles_bounces
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = cycles_bounces
    c.volume_bounces = 0
    c.transparent_max_bounces = cycles_bounces
    c.min_light_bounces = 0
    c.min_transparent_bounces = 0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0  # "filter glossy" is a bias
    c.light_sampling_threshold = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.use_guiding = False  # smear has no path guiding
    c.film_exposure = 1.0  # Cycles' film exposure is a linear multiplier: 1 = unchanged
    c.use_auto_tile = False
    scene.render.use_persistent_data = False
    scene.render.film_transparent = False
    scene.render.use_motion_blur = shutter > 0
    scene.render.motion_blur_shutter = shutter
    c.motion_blur_position = {"start": "START", "center": "CENTER", "end": "END"}[position]
    rolling = float(render.get("rolling_shutter", 0.0))
    if rolling > 0:
        c.rolling_shutter_type = "TOP"
        c.rolling_shutter_duration = rolling
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.threads_mode = "FIXED"
    scene.render.threads = args.threads
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    img = scene.render.image_settings
    img.file_format = "OPEN_EXR"
    img.color_depth = "32"
    img.color_mode = "RGBA"
    img.exr_codec = "ZIP"
    scene.render.filepath = os.path.abspath(args.out)
    scene.render.use_file_extension = False
    if args.save_blend:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save_blend))

    t_built = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    t_done = time.perf_counter()

    # Cycles' own clock (render_time, synchronization_time, total_time) is in the
    # EXR's metadata; race.py reads it from there.
    timing = {
        "scene_build_s": t_built - t_start,
        "render_call_s": t_done - t_built,
        "objects": n_objects,
        "static_objects": n_static,
        "motion_keys": len(key_frames),
        "cycles_max_bounces": cycles_bounces,
        "warnings": WARNINGS,
    }
    if args.timing_json:
        with open(args.timing_json, "w") as f:
            json.dump(timing, f, indent=1)
    print("to_blender.py: " + json.dumps(timing))


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except Exception as e:  # a Blender script error must not look like success
        import traceback
        traceback.print_exc()
        sys.exit(3)
