#include "cli/limit_options.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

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
    OIIO::attribute("limits:imagesize_MB",
                    static_cast<int>(std::min<std::int64_t>(limits.max_image_mb,
                                                            std::numeric_limits<int>::max())));
    for (const scene::Light& light : scene.lights) {
        if (light.map_path.empty()) continue;
        auto in = OIIO::ImageInput::open(light.map_path);
        if (!in) continue;  // the renderer reports unreadable maps with their position
        const OIIO::ImageSpec& spec = in->spec();
        // The renderer decodes up to 3 channels as float; 64-bit products of
        // values each below 2^31 cannot overflow.
        const std::int64_t bytes =
            static_cast<std::int64_t>(std::max(spec.width, 0)) * std::max(spec.height, 0) *
            std::min(std::max(spec.nchannels, 0), 3) * static_cast<std::int64_t>(sizeof(float));
        const std::int64_t mb = (bytes + (1 << 20) - 1) >> 20;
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
