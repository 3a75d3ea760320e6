#pragma once
// The TOML scene loader (format documented in scenes/README.md). Every error
// it can find is collected and thrown together as one DiagnosticError whose
// messages read like a compiler's: "scene.toml:14:3: error: ...".

#include <string>
#include <string_view>

#include "anim/track.h"
#include "scene/scene.h"
#include "util/fileloc.h"
#include "util/limits.h"

namespace smear::scene {

struct LoadOptions {
    // false: objects keep their mesh paths unchecked and Scene::meshes stays
    // empty (Object::mesh = -1). For tools that need only the animation.
    bool load_meshes = true;
    // What the scene may ask for: pixels, spp, frames, keys per track,
    // triangles, scene and mesh file sizes. Exceeding one is an error at the
    // key that asks, naming the limit and its flag.
    ResourceLimits limits;
};

// Throws DiagnosticError with every error found (and only errors).
Scene LoadScene(const std::string& path, const LoadOptions& options = {});

// `path_for_messages` names the file in messages; relative mesh paths resolve
// against its folder.
Scene LoadSceneFromString(std::string_view text, const std::string& path_for_messages,
                          const LoadOptions& options = {});

// Names used in scene files, for summaries ("centripetal", "arc-length", ...).
std::string_view PathKindName(anim::PathKind kind);
std::string_view TimingModeName(anim::TimingMode mode);
std::string_view OrientationModeName(anim::OrientationMode mode);
std::string_view SpeedKindName(anim::SpeedKind kind);

// The camera-to-world rotation of a camera at `eye` looking at `target`
// (camera -Z towards the target, +Y as close to `up` as it can be). Throws
// std::invalid_argument when target == eye or up is parallel to the view.
anim::Quat LookAtRotation(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up);

}  // namespace smear::scene
