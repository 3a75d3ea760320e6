#pragma once
// What a scene the loader accepted must satisfy, checked by the scene and OBJ
// fuzz targets: every index in range, every number the renderer will read
// finite, and every transform the renderer will ask for (each rendered
// frame's shutter open, centre and close) finite. A loader that accepts a
// scene breaking any of these has let bad input through to the renderer.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <string_view>

#include "fuzz/fuzz_support.h"
#include "scene/loader.h"
#include "scene/scene.h"

namespace smear::fuzz {

// What every loaded mesh promises, whoever loaded it. `may_be_empty`: the
// glTF importer skips points and lines, so its meshes may have no triangles
// (Embree takes an empty mesh); the OBJ loader refuses a mesh without any.
inline void CheckMeshGeometry(const scene::Mesh& mesh, const std::string& what, bool may_be_empty) {
    const auto finite3 = [](const glm::vec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if ((!may_be_empty && mesh.indices.empty()) || mesh.indices.size() % 3 != 0)
        Fail(what + ": index count " + std::to_string(mesh.indices.size()));
    if (mesh.triangle_materials.size() != mesh.TriangleCount())
        Fail(what + ": one material per triangle expected");
    if (mesh.materials.empty()) Fail(what + ": no materials");
    for (uint32_t i : mesh.indices)
        if (i >= mesh.positions.size()) Fail(what + ": index out of range");
    for (int m : mesh.triangle_materials)
        if (m < 0 || static_cast<size_t>(m) >= mesh.materials.size())
            Fail(what + ": triangle material out of range");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        Fail(what + ": normals do not match positions");
    if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size())
        Fail(what + ": uvs do not match positions");
    for (const glm::vec3& p : mesh.positions)
        if (!finite3(p)) Fail(what + ": non-finite position");
    for (const glm::vec3& n : mesh.normals)
        if (!finite3(n)) Fail(what + ": non-finite normal");
    for (const glm::vec2& t : mesh.uvs)
        if (!std::isfinite(t.x) || !std::isfinite(t.y)) Fail(what + ": non-finite uv");
    if (!mesh.positions.empty() && (!finite3(mesh.bounds_lower) || !finite3(mesh.bounds_upper)))
        Fail(what + ": non-finite bounds");
}

inline void CheckMesh(const scene::Mesh& mesh, size_t index) {
    const std::string what = fmt::format("mesh {}", index);
    CheckMeshGeometry(mesh, what, /*may_be_empty=*/false);
    for (const scene::Material& m : mesh.materials)
        if (!IsFinite(m.color) || !IsFinite(m.emission) || !std::isfinite(m.roughness) ||
            !std::isfinite(m.ior))
            Fail(what + ": .mtl material \"" + m.name + "\" has a non-finite value");
}

inline void CheckTransformAt(const scene::Scene& scene, int object, double time) {
    const anim::Transform t = scene.WorldTransform(object, time);
    if (!IsFinite(t))
        Fail(fmt::format("object \"{}\" at time {} has a non-finite transform",
                         scene.objects[static_cast<size_t>(object)].name, time));
}

inline void CheckLoadedScene(const scene::Scene& scene) {
    const scene::RenderSettings& r = scene.render;
    if (r.width < 1 || r.height < 1 || r.spp < 1 || r.max_bounces < 0)
        Fail("render settings out of range");
    if (!(r.fps > 0.0) || !std::isfinite(r.fps)) Fail("fps not positive and finite");
    if (r.first_frame > r.last_frame) Fail("frames reversed");
    if (!(r.shutter >= 0.0 && r.shutter <= 1.0)) Fail("shutter out of [0, 1]");
    if (!(r.rolling_shutter >= 0.0 && r.rolling_shutter <= 1.0))
        Fail("rolling shutter out of [0, 1]");
    if (!std::isfinite(scene.camera.fov_y) || !(scene.camera.fov_y > 0.0))
        Fail("fov not positive and finite");

    for (size_t m = 0; m < scene.meshes.size(); ++m) CheckMesh(scene.meshes[m], m);
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const scene::Object& o = scene.objects[i];
        if (o.mesh >= static_cast<int>(scene.meshes.size())) Fail("object mesh out of range");
        if (o.material >= static_cast<int>(scene.materials.size()))
            Fail("object material out of range");
        if (o.parent >= static_cast<int>(i)) Fail("parent does not come before its child");
    }
    for (const scene::Material& m : scene.materials)
        if (!IsFinite(m.color) || !IsFinite(m.emission) || !std::isfinite(m.roughness) ||
            !std::isfinite(m.ior))
            Fail("material \"" + m.name + "\" has a non-finite value");
    for (const scene::Light& l : scene.lights)
        if (!IsFinite(l.color) || !IsFinite(l.position) || !IsFinite(l.direction) ||
            !std::isfinite(l.radius) || !std::isfinite(l.power) || !std::isfinite(l.angle) ||
            !std::isfinite(l.irradiance) || !std::isfinite(l.intensity))
            Fail("a light has a non-finite value");

    // The first and last frames, and a few in between: the frame range can be
    // a hundred million frames long.
    const long long first = r.first_frame, last = r.last_frame;
    const long long frames[] = {first, first + (last - first) / 2, last};
    for (long long frame : frames) {
        const scene::ShutterInterval interval =
            scene::ShutterIntervalForFrame(r, static_cast<int>(frame));
        if (!std::isfinite(interval.open) || !std::isfinite(interval.close) ||
            interval.open > interval.close)
            Fail(fmt::format("frame {}: shutter interval [{}, {}]", frame, interval.open,
                             interval.close));
        const double times[] = {interval.open, 0.5 * (interval.open + interval.close),
                                interval.close};
        for (double time : times) {
            const anim::Transform camera = scene.camera.track.Evaluate(time);
            if (!IsFinite(camera)) Fail(fmt::format("camera at time {} is not finite", time));
            for (size_t i = 0; i < scene.objects.size(); ++i)
                CheckTransformAt(scene, static_cast<int>(i), time);
        }
    }
}

// The loader may only reject its input with DiagnosticError (anything else
// would reach the user without a file position); a scene it accepts must
// pass CheckLoadedScene without any exception.
inline void LoadAndCheck(std::string_view text, const std::string& scene_path) {
    std::optional<scene::Scene> loaded;
    try {
        loaded = scene::LoadSceneFromString(text, scene_path);
    } catch (const DiagnosticError& e) {
        if (e.diagnostics().empty()) Fail("DiagnosticError without diagnostics");
        for (const Diagnostic& d : e.diagnostics())
            if (d.message.empty()) Fail("empty diagnostic message");
        return;
    } catch (const std::exception& e) {
        Fail(std::string("the loader threw a non-diagnostic exception: ") + e.what());
    }
    try {
        CheckLoadedScene(*loaded);
    } catch (const std::exception& e) {
        Fail(std::string("evaluating an accepted scene threw: ") + e.what());
    }
}

}  // namespace smear::fuzz
