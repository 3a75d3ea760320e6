#pragma once
// glTF 2.0 import (.gltf with embedded or external buffers, and .glb), parsed
// with tinygltf, into smear's scene data model: meshes, a node hierarchy whose
// nodes carry per-property animation channels (anim::TrsChannels), materials,
// perspective cameras and KHR_lights_punctual lights. The scene loader merges
// an Import into a Scene for each [[import]] table (scenes/README.md).
//
// This module uses the plain structs of scene/scene.h but no function of
// smear_scene, which links this one.

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "util/fileloc.h"
#include "util/limits.h"

namespace smear::gltf {

struct ImportOptions {
    // The animation played: by name, or by index; neither = the file's first
    // animation, if it has any. Naming one the file does not have is an error.
    std::optional<std::string> animation_name;
    std::optional<int64_t> animation_index;
    // false: meshes and images are not decoded (objects keep mesh = -1),
    // for tools that need only the animation.
    bool load_meshes = true;
    // Triangles over all meshes of the file (and three vertices per
    // triangle), checked primitive by primitive while they are built: a few
    // hundred bytes of JSON can declare millions of vertices without a
    // bufferView (zeros), reused by any number of primitives.
    int64_t max_triangles = ResourceLimits{}.max_triangles;
};

struct ImportedCamera {
    std::string node_name;      // the name of the object made for its node
    int object = -1;            // index into Import::objects
    scene::Camera camera;       // fov_y and node_chain
    double aspect_ratio = 0.0;  // width / height as the file gives it; 0 when it does not
};

struct Import {
    std::string path;  // absolute
    // Objects refer to meshes and to each other (parent) by index into these
    // vectors; parents come before children. Each object is one glTF node of
    // the file's default scene, named after it (see ObjectName rules in the
    // .cpp: unnamed nodes become "node<i>", repeated names get "#<i>").
    std::vector<scene::Mesh> meshes;
    std::vector<scene::Object> objects;
    std::vector<int> object_nodes;  // the glTF node index of each object
    std::vector<ImportedCamera> cameras;
    std::vector<scene::Light> lights;
    // Names of the file's materials as meshes' Material::name carries them
    // ("default" for primitives without one, then one per glTF material), for
    // the loader's override checks.
    std::vector<std::string> material_names;
    // The played animation, and its keyed span over every channel.
    int animation = -1;  // -1 when the file has none
    std::string animation_name;
    double start_time = 0.0;
    double end_time = 0.0;
    // The external buffer and image files the file names (absolute), for
    // Scene::source_files.
    std::vector<std::string> external_files;
    // Things loaded with a loss (skins, morph targets, averaged textures...).
    std::vector<Diagnostic> warnings;
};

// The animation ImportOptions names is not in the file; the message lists
// the file's animations.
class UnknownAnimation : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Throws DiagnosticError (at `display_path`, how messages name the file) when
// the file cannot be read: not glTF 2.0, a truncated GLB, missing buffers, an
// accessor out of range, non-increasing key times, a node hierarchy that is
// not a forest, an extension it requires that smear does not read.
Import ImportGltf(const std::string& path, const std::string& display_path,
                  const ImportOptions& options = {});

// The same from bytes already in memory (for tests and fuzzing); external
// buffers and images resolve against `base_dir`.
Import ImportGltfFromMemory(std::span<const unsigned char> bytes, const std::string& display_path,
                            const std::string& base_dir, const ImportOptions& options = {});

}  // namespace smear::gltf
