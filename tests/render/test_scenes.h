#pragma once
// Scenes built in code for the render tests: tiny meshes, simple tracks, a
// camera at the origin looking down -Z unless a test moves it.

#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "anim/rotation.h"
#include "anim/track.h"
#include "scene/scene.h"

namespace smear::render::testing {

inline void SetBounds(scene::Mesh& m) {
    m.bounds_lower = m.bounds_upper = m.positions.front();
    for (const glm::vec3& p : m.positions) {
        m.bounds_lower = glm::min(m.bounds_lower, p);
        m.bounds_upper = glm::max(m.bounds_upper, p);
    }
    m.triangle_materials.assign(m.TriangleCount(), 0);
    m.materials = {scene::Material{}};
}

// Rectangle [x0,x1] x [y0,y1] in the plane z = 0, counter-clockwise seen from +Z.
inline scene::Mesh RectangleMesh(float x0, float x1, float y0, float y1) {
    scene::Mesh m;
    m.positions = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    SetBounds(m);
    return m;
}

// Axis-aligned box centred on the origin, outward counter-clockwise faces.
inline scene::Mesh BoxMesh(glm::vec3 h) {
    scene::Mesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.emplace_back(i & 1 ? h.x : -h.x, i & 2 ? h.y : -h.y, i & 4 ? h.z : -h.z);
    m.indices = {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5};
    SetBounds(m);
    return m;
}

// UV sphere without vertex normals (flat facets keep it exactly convex).
inline scene::Mesh SphereMesh(float radius, int stacks, int slices) {
    scene::Mesh m;
    for (int i = 0; i <= stacks; ++i) {
        const double theta = M_PI * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const double phi = 2.0 * M_PI * j / slices;
            m.positions.emplace_back(radius * std::sin(theta) * std::cos(phi),
                                     radius * std::cos(theta),
                                     radius * std::sin(theta) * std::sin(phi));
        }
    }
    const auto at = [slices](int i, int j) { return static_cast<uint32_t>(i * slices + (j % slices)); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            if (i > 0) m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
            if (i + 1 < stacks)
                m.indices.insert(m.indices.end(), {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
        }
    SetBounds(m);
    return m;
}

inline anim::TrackKey Key(double time, glm::dvec3 position,
                          anim::Quat rotation = anim::Quat(1.0, 0.0, 0.0, 0.0)) {
    anim::TrackKey k;
    k.time = time;
    k.position = position;
    k.rotation = rotation;
    return k;
}

inline anim::Track LinearTrack(std::vector<anim::TrackKey> keys) {
    anim::TrackSettings settings;
    settings.path = anim::PathKind::Linear;
    settings.orientation = anim::OrientationMode::Slerp;
    return anim::Track(std::move(keys), settings);
}

inline anim::Track StaticTrack(glm::dvec3 position,
                               anim::Quat rotation = anim::Quat(1.0, 0.0, 0.0, 0.0)) {
    return LinearTrack({Key(0.0, position, rotation)});
}

inline anim::Quat RotationZ(double degrees) {
    return anim::QuatFromAxisAngle({0.0, 0.0, 1.0}, degrees * M_PI / 180.0);
}

// Frame 0 at 1 fps with the shutter open the whole frame, centred: the
// interval is [-0.5, 0.5] s, so tracks keyed at -0.5 and 0.5 span it.
inline scene::Scene BaseScene(int width, int height, int spp, double tan_half_fov) {
    scene::Scene s;
    s.render.width = width;
    s.render.height = height;
    s.render.spp = spp;
    s.render.fps = 1.0;
    s.render.shutter = 1.0;
    s.render.shutter_position = scene::ShutterPosition::Center;
    s.render.first_frame = s.render.last_frame = 0;
    s.render.max_bounces = 0;
    s.render.seed = 7;
    s.camera.fov_y = 2.0 * std::atan(tan_half_fov);
    s.camera.track = StaticTrack({0.0, 0.0, 0.0});
    return s;
}

inline int AddMaterial(scene::Scene& s, scene::Material::Type type, glm::dvec3 color,
                       glm::dvec3 emission = glm::dvec3(0.0)) {
    scene::Material m;
    m.name = "m" + std::to_string(s.materials.size());
    m.type = type;
    m.color = color;
    m.emission = emission;
    s.materials.push_back(m);
    return static_cast<int>(s.materials.size()) - 1;
}

inline int AddMesh(scene::Scene& s, scene::Mesh mesh) {
    s.meshes.push_back(std::move(mesh));
    return static_cast<int>(s.meshes.size()) - 1;
}

inline int AddObject(scene::Scene& s, int mesh, int material, anim::Track track,
                     int parent = -1) {
    scene::Object o;
    o.name = "o" + std::to_string(s.objects.size());
    o.mesh = mesh;
    o.material = material;
    o.parent = parent;
    o.track = std::move(track);
    s.objects.push_back(std::move(o));
    return static_cast<int>(s.objects.size()) - 1;
}

inline scene::Light DirectionalLight(glm::dvec3 direction, double irradiance) {
    scene::Light l;
    l.type = scene::Light::Type::Directional;
    l.direction = direction;
    l.irradiance = irradiance;
    l.angle = 0.0;
    return l;
}

inline scene::Light Environment(double intensity) {
    scene::Light l;
    l.type = scene::Light::Type::Environment;
    l.intensity = intensity;
    return l;
}

}  // namespace smear::render::testing
