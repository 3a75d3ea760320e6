#pragma once
// The in-memory scene: what a scene file (or a glTF import) loads into, and
// what the renderer and the CLI read. Plain values; loading and validation
// live in loader.h.

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "anim/track.h"
#include "anim/trs_channels.h"
#include "util/fileloc.h"

namespace smear::scene {

enum class ShutterPosition { Start, Center, End };
enum class ShutterCurve { Box, Triangle, Table };

struct RenderSettings {
    int width = 640;
    int height = 360;
    double fps = 24.0;
    int first_frame = 1;  // inclusive
    int last_frame = 1;   // inclusive
    int spp = 16;
    double shutter = 0.5;  // open fraction of a frame interval; 0 = the exact instant
    ShutterPosition shutter_position = ShutterPosition::Center;
    ShutterCurve shutter_curve = ShutterCurve::Box;
    // ShutterCurve::Table: relative openness at equally spaced points across
    // the open interval (at least 2 values, >= 0, not all 0).
    std::vector<double> shutter_table;
    // Rolling shutter: rows are exposed top to bottom, the last row starting
    // this fraction of the open interval after the first (0 = global shutter).
    double rolling_shutter = 0.0;
    int max_bounces = 4;
    uint64_t seed = 1;
    std::string output = "out/frame.####.exr";  // relative to the scene file's folder
    FileLoc loc;
};

// Scene time of frame F's shutter, by shutter_position:
// nominal time F / fps; open length = shutter / fps;
// start: [F/fps, F/fps + open], center: centred on F/fps, end: [F/fps - open, F/fps].
struct ShutterInterval {
    double open = 0.0;
    double close = 0.0;
};
ShutterInterval ShutterIntervalForFrame(const RenderSettings& settings, int frame);

struct Material {
    enum class Type { Diffuse, Metal, Glass, Emissive };
    std::string name;
    Type type = Type::Diffuse;
    glm::dvec3 color{0.8};     // diffuse albedo / metal reflectance / glass tint
    double roughness = 0.0;    // metal: GGX alpha = roughness²
    double ior = 1.5;          // glass
    glm::dvec3 emission{0.0};  // emissive: radiance (colour * strength)
    FileLoc loc;
};

struct Light {
    enum class Type { Sphere, Directional, Environment };
    Type type = Type::Sphere;
    glm::dvec3 color{1.0};
    // Sphere: total emitted power in watts (radiance follows from area).
    glm::dvec3 position{0.0};
    double radius = 0.1;
    double power = 100.0;
    // Directional: direction the light travels (towards the scene), angular
    // diameter in radians, irradiance (W/m²) on a surface facing it.
    glm::dvec3 direction{0.0, -1.0, 0.0};
    double angle = 0.0;
    double irradiance = 1.0;
    // Environment: constant radiance colour * intensity, or a lat-long map.
    double intensity = 1.0;
    std::string map_path;  // absolute, or empty
    FileLoc loc;
};

// A triangle mesh, shared by every object that names the same file.
struct Mesh {
    std::string path;  // absolute
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;       // per vertex, empty when the file has none
    std::vector<glm::vec2> uvs;           // per vertex, empty when the file has none
    std::vector<uint32_t> indices;        // 3 per triangle
    std::vector<int> triangle_materials;  // index into Mesh::materials per triangle
    std::vector<Material> materials;      // from the OBJ's .mtl (at least one default)
    glm::vec3 bounds_lower{0.0f};
    glm::vec3 bounds_upper{0.0f};
    size_t TriangleCount() const { return indices.size() / 3; }
};

struct Object {
    std::string name;
    int mesh = -1;      // index into Scene::meshes
    int material = -1;  // index into Scene::materials; -1 = the mesh's own .mtl
    int parent = -1;    // index into Scene::objects; keys are local to the parent
    anim::Track track;
    // An imported glTF node: per-property channels, each with its own key
    // times, replacing `track` (which then stays the identity).
    std::optional<anim::TrsChannels> channels;
    FileLoc loc;

    // Relative to the parent: the channels when there are any, else the track.
    anim::Transform LocalTransform(double time) const {
        return channels ? channels->Evaluate(time) : track.Evaluate(time);
    }
    bool IsStatic() const { return channels ? channels->IsStatic() : track.IsStatic(); }
};

struct Camera {
    double fov_y = 0.6981317007977318;  // radians (40 degrees); vertical field of view
    anim::Track track;                  // camera-to-world; the camera looks down -Z
    // An imported glTF camera: the channels of its node and of every ancestor,
    // root first. When not empty, their composition replaces `track`.
    std::vector<anim::TrsChannels> node_chain;
    FileLoc loc;

    anim::Transform CameraToWorld(double time) const;
};

struct Scene {
    std::string path;       // the scene file, absolute
    std::string directory;  // folder relative paths resolve against
    RenderSettings render;
    Camera camera;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Light> lights;
    std::vector<Object> objects;  // parents before children
    // Files other than the scene file and its OBJ meshes that the scene was
    // loaded from (imported glTF files, their external buffers and images),
    // absolute: what a settings hash must cover besides Mesh::path.
    std::vector<std::string> source_files;
    // Messages that did not stop loading (OBJ warnings, unused keys); the
    // commands print them.
    std::vector<Diagnostic> warnings;

    int FindObject(const std::string& name) const;  // -1 if none
    // The object's transform in world space at `time`: its local transform
    // composed with every ancestor's, evaluated at the same time.
    anim::Transform WorldTransform(int object, double time) const;
};

}  // namespace smear::scene
