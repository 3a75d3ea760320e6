#pragma once
// The resource-limit flags (util/limits.h) shared by every command that loads
// a scene, so each limit is named and raised the same way everywhere.

#include <CLI/CLI.hpp>

#include "scene/scene.h"
#include "util/limits.h"

namespace smear::cli {

// --max-pixels, --max-spp, --max-frames, --max-keys, --max-triangles,
// --max-image-mb and --max-file-mb, in a "Resource limits" group of `cmd`,
// each defaulting to the value already in *limits.
void AddLimitOptions(CLI::App* cmd, ResourceLimits* limits);

// The environment maps a render will read, checked from their headers
// against max_image_mb before any pixel is decoded (OpenImageIO 2.4's own
// limits:imagesize_MB is not enforced by its EXR or PNG readers). Throws
// LimitError naming the light's position in the scene, the file, the limit
// and the flag; also sets OpenImageIO's limits:imagesize_MB for the readers
// that do honour it.
void CheckSceneImages(const scene::Scene& scene, const ResourceLimits& limits);

}  // namespace smear::cli
