// libFuzzer target: bytes (a .glb or a .gltf) -> gltf::ImportGltfFromMemory
// -> an Import whose promises are checked. The importer may only reject its
// input with DiagnosticError (every message non-empty, at the file); an
// import it accepts must hold what importer.h and the scene loader rely on:
// every index in range, every number the renderer reads finite, key times
// strictly increasing, and every node's local and world transform finite
// with a unit rotation at a handful of times across the animation (before it,
// its ends, inside it, and inside the first key intervals of each sampler).
// The animation-only import (load_meshes = false, what `smear sample` uses)
// of an accepted file must also succeed and agree on objects and animation.
//
// External buffers and images resolve against /nonexistent, so a fuzzed URI
// can never read a file on the machine: only data: URIs and the GLB's own
// BIN chunk load.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "anim/trs_channels.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/scene_checks.h"
#include "gltf/importer.h"
#include "scene/scene.h"
#include "util/fileloc.h"

namespace {

using namespace smear;
using fuzz::Fail;
using fuzz::IsFinite;

// A small triangle limit: a few bytes of JSON can declare millions of zero
// vertices, legal up to the scene's --max-triangles but slow under ASan; the
// fuzzer checks that the limit holds, not how fast a large import is.
constexpr int64_t kMaxTriangles = 1 << 16;

constexpr const char* kDisplayPath = "fuzz.glb";
constexpr const char* kBaseDir = "/nonexistent";

// Rotations are unit quaternions; 1e-9 is far above double rounding after a
// slerp or a few normalised products, far below any real drift (the same
// tolerance as track_fuzzer.cpp).
constexpr double kUnitTolerance = 1e-9;

// How many key intervals of each sampler get a time in their middle: enough
// to reach every interpolation's inner formula, bounded for files of
// millions of keys.
constexpr size_t kIntervalsSampled = 4;

bool IsFinite(const anim::Quat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

bool IsUnit(const anim::Quat& q) {
    const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    return std::abs(n - 1.0) < kUnitTolerance;
}

void CheckDiagnostics(const DiagnosticError& e) {
    if (e.diagnostics().empty()) Fail("DiagnosticError without diagnostics");
    for (const Diagnostic& d : e.diagnostics()) {
        if (d.message.empty()) Fail("empty diagnostic message");
        if (d.loc.file != kDisplayPath) Fail("a diagnostic not at the file: " + d.loc.file);
    }
}

void CheckMaterial(const scene::Material& m, const std::string& what) {
    if (!IsFinite(m.color) || !IsFinite(m.emission) || !std::isfinite(m.roughness) ||
        !std::isfinite(m.ior))
        Fail(what + ": a non-finite value");
    if (glm::any(glm::lessThan(m.color, glm::dvec3(0.0))) ||
        glm::any(glm::greaterThan(m.color, glm::dvec3(1.0))))
        Fail(what + ": colour outside [0, 1]");
    if (glm::any(glm::lessThan(m.emission, glm::dvec3(0.0)))) Fail(what + ": negative emission");
    if (!(m.roughness >= 0.0 && m.roughness <= 1.0)) Fail(what + ": roughness outside [0, 1]");
    // What render/bsdf.cpp requires of a glass (it throws mid-render
    // otherwise): a finite ior > 0.
    if (m.type == scene::Material::Type::Glass && !(m.ior > 0.0))
        Fail(fmt::format("{}: glass ior {}", what, m.ior));
}

void CheckMesh(const scene::Mesh& mesh, size_t index) {
    const std::string what = fmt::format("mesh {}", index);
    fuzz::CheckMeshGeometry(mesh, what, /*may_be_empty=*/true);
    for (const glm::vec3& p : mesh.positions)
        if (glm::any(glm::lessThan(p, mesh.bounds_lower)) ||
            glm::any(glm::greaterThan(p, mesh.bounds_upper)))
            Fail(what + ": a position outside the bounds");
    for (size_t m = 0; m < mesh.materials.size(); ++m)
        CheckMaterial(mesh.materials[m], fmt::format("{} material {}", what, m));
}

// Key times finite and strictly increasing, one value (and with cubic
// splines one tangent each way) per key, everything finite; Linear and Step
// rotations already normalised.
template <typename T>
void CheckSampler(const anim::KeySampler<T>& s, const gltf::Import& imported,
                  const std::string& what) {
    if (s.times.empty()) Fail(what + ": no keys");
    for (size_t k = 0; k < s.times.size(); ++k) {
        if (!std::isfinite(s.times[k])) Fail(what + ": non-finite key time");
        if (k > 0 && !(s.times[k] > s.times[k - 1])) Fail(what + ": key times do not increase");
    }
    if (s.times.front() < imported.start_time || s.times.back() > imported.end_time)
        Fail(fmt::format("{}: keys {}..{} outside the animation's span {}..{}", what,
                         s.times.front(), s.times.back(), imported.start_time, imported.end_time));
    const bool cubic = s.interpolation == anim::SamplerInterpolation::CubicSpline;
    const size_t tangents = cubic ? s.times.size() : 0;
    if (s.values.size() != s.times.size() || s.in_tangents.size() != tangents ||
        s.out_tangents.size() != tangents)
        Fail(what + ": value or tangent count does not match the keys");
    for (size_t k = 0; k < s.values.size(); ++k) {
        if (!IsFinite(s.values[k])) Fail(what + ": non-finite value");
        if (cubic && (!IsFinite(s.in_tangents[k]) || !IsFinite(s.out_tangents[k])))
            Fail(what + ": non-finite tangent");
        if constexpr (std::is_same_v<T, anim::Quat>)
            if (!cubic && !IsUnit(s.values[k])) Fail(what + ": rotation key not unit length");
    }
}

template <typename T>
void AddIntervalTimes(const std::optional<anim::KeySampler<T>>& s, std::vector<double>& times) {
    if (!s) return;
    const size_t n = std::min(s->times.size(), kIntervalsSampled + 1);
    for (size_t k = 0; k + 1 < n; ++k) {
        times.push_back(s->times[k]);
        times.push_back(0.5 * (s->times[k] + s->times[k + 1]));
    }
    times.push_back(s->times.back());
}

void CheckTransform(const anim::Transform& t, const std::string& what, double time) {
    if (!IsFinite(t))
        Fail(
            fmt::format("{} at time {}: non-finite transform: translation ({} {} {}) rotation "
                        "({} {} {} {}) scale ({} {} {})",
                        what, time, t.translation.x, t.translation.y, t.translation.z, t.rotation.w,
                        t.rotation.x, t.rotation.y, t.rotation.z, t.scale.x, t.scale.y, t.scale.z));
    if (!IsUnit(t.rotation))
        Fail(fmt::format("{} at time {}: rotation not unit length", what, time));
}

anim::Transform World(const gltf::Import& imported, int object, double time) {
    anim::Transform world = imported.objects[static_cast<size_t>(object)].channels->Evaluate(time);
    for (int p = imported.objects[static_cast<size_t>(object)].parent; p >= 0;
         p = imported.objects[static_cast<size_t>(p)].parent)
        world =
            anim::Compose(imported.objects[static_cast<size_t>(p)].channels->Evaluate(time), world);
    return world;
}

void CheckImport(const gltf::Import& imported) {
    const size_t objects = imported.objects.size();
    if (imported.object_nodes.size() != objects) Fail("object_nodes does not match objects");
    if (imported.material_names.empty() || imported.material_names.front() != "default")
        Fail("material_names does not start with \"default\"");

    // The animation: none (and then nothing is animated), or a finite span.
    if (imported.animation < 0) {
        if (imported.start_time != 0.0 || imported.end_time != 0.0)
            Fail("no animation, but a time span");
    } else if (!std::isfinite(imported.start_time) || !std::isfinite(imported.end_time) ||
               imported.start_time > imported.end_time) {
        Fail(fmt::format("animation span {}..{}", imported.start_time, imported.end_time));
    }

    std::set<std::string> names;
    std::set<int> nodes;
    std::vector<double> times;
    for (size_t i = 0; i < objects; ++i) {
        const scene::Object& o = imported.objects[i];
        const std::string what = fmt::format("object {} \"{}\"", i, o.name);
        if (o.name.empty() || o.name == "camera") Fail(what + ": empty or reserved name");
        if (!names.insert(o.name).second) Fail(what + ": name used twice");
        if (!nodes.insert(imported.object_nodes[i]).second) Fail(what + ": node used twice");
        if (imported.object_nodes[i] < 0) Fail(what + ": negative node");
        if (o.parent < -1 || o.parent >= static_cast<int>(i))
            Fail(what + ": parent does not come before its child");
        if (o.mesh < -1 || o.mesh >= static_cast<int>(imported.meshes.size()))
            Fail(what + ": mesh out of range");
        if (o.material != -1) Fail(what + ": the importer sets no scene material");
        if (!o.channels) Fail(what + ": no channels");
        const anim::TrsChannels& c = *o.channels;
        if (!IsFinite(c.rest().translation) || !IsFinite(c.rest().scale) ||
            !IsFinite(c.rest().rotation) || !IsUnit(c.rest().rotation))
            Fail(what + ": rest transform not finite or rotation not unit");
        if (imported.animation < 0 && (c.translation() || c.rotation() || c.scale()))
            Fail(what + ": animated without an animation");
        if (c.translation()) CheckSampler(*c.translation(), imported, what + " translation");
        if (c.rotation()) CheckSampler(*c.rotation(), imported, what + " rotation");
        if (c.scale()) CheckSampler(*c.scale(), imported, what + " scale");
        AddIntervalTimes(c.translation(), times);
        AddIntervalTimes(c.rotation(), times);
        AddIntervalTimes(c.scale(), times);
    }
    for (size_t m = 0; m < imported.meshes.size(); ++m) CheckMesh(imported.meshes[m], m);

    const double start = imported.start_time, end = imported.end_time, span = end - start;
    for (double f : {-1.0, 0.0, 0.25, 0.5, 0.75, 1.0, 2.0}) times.push_back(start + f * span);
    times.push_back(start - 1.0);  // clamped to the first keys, even when the span is 0
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    for (double t : times) {
        if (!std::isfinite(t)) continue;  // start + 2 * span may overflow; never asked for
        for (size_t i = 0; i < objects; ++i) {
            const std::string what = fmt::format("object {} \"{}\"", i, imported.objects[i].name);
            CheckTransform(imported.objects[i].channels->Evaluate(t), what + " local", t);
            CheckTransform(World(imported, static_cast<int>(i), t), what + " world", t);
        }
    }

    for (size_t k = 0; k < imported.cameras.size(); ++k) {
        const gltf::ImportedCamera& c = imported.cameras[k];
        const std::string what = fmt::format("camera {}", k);
        if (c.object < 0 || static_cast<size_t>(c.object) >= objects)
            Fail(what + ": object out of range");
        if (c.node_name != imported.objects[static_cast<size_t>(c.object)].name)
            Fail(what + ": node_name is not its object's name");
        if (!(c.camera.fov_y > 0.0 && c.camera.fov_y < M_PI)) Fail(what + ": fov outside (0, pi)");
        if (!std::isfinite(c.aspect_ratio) || c.aspect_ratio < 0.0)
            Fail(what + ": aspect ratio not finite and >= 0");
        size_t depth = 0;
        for (int p = c.object; p >= 0; p = imported.objects[static_cast<size_t>(p)].parent) ++depth;
        if (c.camera.node_chain.size() != depth)
            Fail(what + ": node chain is not the object and its ancestors");
        for (double t : times) {
            if (!std::isfinite(t)) continue;
            const anim::Transform camera = c.camera.CameraToWorld(t);
            CheckTransform(camera, what, t);
            // The chain ends at the camera's own node. (Its composition is not
            // compared with World(): Compose drops shear under non-uniform
            // scale, which makes root-first and leaf-first composition differ.)
            const anim::Transform own = c.camera.node_chain.back().Evaluate(t);
            const anim::Transform node =
                imported.objects[static_cast<size_t>(c.object)].channels->Evaluate(t);
            if (own.translation != node.translation || own.rotation != node.rotation ||
                own.scale != node.scale)
                Fail(fmt::format("{} at time {}: its chain does not end at its node", what, t));
        }
    }

    for (size_t k = 0; k < imported.lights.size(); ++k) {
        const scene::Light& l = imported.lights[k];
        const std::string what = fmt::format("light {}", k);
        if (!IsFinite(l.color) || glm::any(glm::lessThan(l.color, glm::dvec3(0.0))))
            Fail(what + ": colour not finite and >= 0");
        if (l.type == scene::Light::Type::Sphere) {
            if (!IsFinite(l.position)) Fail(what + ": position not finite");
            if (!(l.radius > 0.0) || !std::isfinite(l.radius)) Fail(what + ": radius");
            if (!(l.power >= 0.0) || !std::isfinite(l.power))
                Fail(fmt::format("{}: power {} not finite and >= 0", what, l.power));
        } else if (l.type == scene::Light::Type::Directional) {
            if (!IsFinite(l.direction) || std::abs(glm::length(l.direction) - 1.0) > kUnitTolerance)
                Fail(what + ": direction not a finite unit vector");
            if (!(l.irradiance >= 0.0) || !std::isfinite(l.irradiance))
                Fail(fmt::format("{}: irradiance {} not finite and >= 0", what, l.irradiance));
        } else {
            Fail(what + ": the importer makes only sphere and directional lights");
        }
    }
}

// The animation-only import reads the same nodes and animation.
void CheckAnimationOnlyImport(std::span<const unsigned char> bytes, const gltf::Import& full) {
    gltf::ImportOptions options;
    options.load_meshes = false;
    options.max_triangles = kMaxTriangles;
    std::optional<gltf::Import> animation_only;
    try {
        animation_only = gltf::ImportGltfFromMemory(bytes, kDisplayPath, kBaseDir, options);
    } catch (const std::exception& e) {
        Fail(std::string("the full import succeeded, the animation-only one threw: ") + e.what());
    }
    if (!animation_only->meshes.empty()) Fail("the animation-only import has meshes");
    if (animation_only->objects.size() != full.objects.size() ||
        animation_only->animation != full.animation ||
        animation_only->start_time != full.start_time ||
        animation_only->end_time != full.end_time ||
        animation_only->cameras.size() != full.cameras.size())
        Fail("the animation-only import disagrees with the full one");
    for (size_t i = 0; i < full.objects.size(); ++i)
        if (animation_only->objects[i].name != full.objects[i].name ||
            animation_only->objects[i].parent != full.objects[i].parent ||
            animation_only->objects[i].mesh != -1)
            Fail(fmt::format("the animation-only import's object {} differs", i));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::span<const unsigned char> bytes(data, size);
    std::optional<gltf::Import> imported;
    gltf::ImportOptions options;
    options.max_triangles = kMaxTriangles;
    try {
        imported = gltf::ImportGltfFromMemory(bytes, kDisplayPath, kBaseDir, options);
    } catch (const DiagnosticError& e) {
        CheckDiagnostics(e);
        return 0;
    } catch (const std::exception& e) {
        Fail(std::string("the importer threw a non-diagnostic exception: ") + e.what());
    }
    try {
        CheckImport(*imported);
    } catch (const std::exception& e) {
        Fail(std::string("evaluating an accepted import threw: ") + e.what());
    }
    CheckAnimationOnlyImport(bytes, *imported);
    return 0;
}
