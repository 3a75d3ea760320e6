#include "cli/limit_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "image/image_io.h"
#include "image/oiio_plugin.h"

namespace smear::cli {

void AddLimitOptions(CLI::App* cmd, ResourceLimits* limits) {
    const std::string group = "Resource limits (a request above one fails at once, naming it)";
    const auto add = [&](std::string_view flag, std::int64_t* value, const std::string& what) {
        cmd->add_option(std::string(flag), *value, what)
            ->group(group)
            ->check(CLI::PositiveNumber)
            ->default_val(*value);
    };
    add(limit_flags::kPixels, &limits->max_pixels, "Largest width x height of a frame, in pixels");
    add(limit_flags::kSpp, &limits->max_spp, "Largest samples per pixel");
    add(limit_flags::kFrames, &limits->max_frames,
        "Most frames in a scene's frame range or one render");
    add(limit_flags::kKeys, &limits->max_keys, "Most keys in one object's or the camera's track");
    add(limit_flags::kTriangles, &limits->max_triangles,
        "Most triangles over all of a scene's meshes");
    add(limit_flags::kImageMb, &limits->max_image_mb,
        "Largest image read (environment maps), decoded as 32-bit float, in MB");
    add(limit_flags::kFileMb, &limits->max_file_mb, "Largest scene or mesh file, in MB");
}

void CheckSceneImages(const scene::Scene& scene, const ResourceLimits& limits) {
    // Applied to OpenImageIO when (if) its plugin loads for a non-EXR map.
    image::SetOiioLimits(limits.max_image_mb, 1024);
    for (const scene::Light& light : scene.lights) {
        if (light.map_path.empty()) continue;
        image::ImageHeader spec;
        try {
            spec = image::ReadImageHeader(light.map_path);
        } catch (const std::exception&) {
            continue;  // the renderer reports unreadable maps with their position
        }
        // The renderer keeps up to 3 channels as float. In long double: an
        // EXR data window may span 2^32 pixels a side.
        const long double bytes =
            static_cast<long double>(std::max<std::int64_t>(spec.width, 0)) *
            static_cast<long double>(std::max<std::int64_t>(spec.height, 0)) *
            static_cast<long double>(std::clamp<std::int64_t>(spec.channels, 0, 3)) * sizeof(float);
        const long double mb_exact = std::ceil(bytes / (1 << 20));
        const std::int64_t mb = mb_exact > 9.0e18L ? std::numeric_limits<std::int64_t>::max()
                                                   : static_cast<std::int64_t>(mb_exact);
        if (mb > limits.max_image_mb) {
            const std::string where = light.loc.line > 0 ? light.loc.ToString() + ": " : "";
            throw LimitError(where +
                             LimitMessage(fmt::format("environment map \"{}\" ({} x {})",
                                                      light.map_path, spec.width, spec.height),
                                          mb, limits.max_image_mb, "MB", limit_flags::kImageMb));
        }
    }
}

}  // namespace smear::cli
