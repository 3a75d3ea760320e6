// `smear validate SCENE`: load everything a render would load and summarise it.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/command.h"
#include "cli/limit_options.h"
#include "scene/loader.h"

namespace smear::cli {
namespace {

std::string TrackSummary(const anim::Track& track) {
    const anim::TrackSettings& s = track.settings();
    const size_t keys = track.keys().size();
    std::string text = fmt::format("{} key{}", keys, keys == 1 ? "" : "s");
    if (keys < 2) return text + " (static)";
    text += fmt::format(", path {}, timing {}", scene::PathKindName(s.path),
                        scene::TimingModeName(s.timing));
    if (s.timing == anim::TimingMode::ArcLength)
        text += fmt::format(" ({})", scene::SpeedKindName(s.speed.kind));
    text += fmt::format(", orientation {}, t {}..{} s", scene::OrientationModeName(s.orientation),
                        track.StartTime(), track.EndTime());
    return text;
}

void Validate(const std::string& path, const ResourceLimits& limits) {
    scene::LoadOptions load;
    load.limits = limits;
    const scene::Scene scene = scene::LoadScene(path, load);
    for (const Diagnostic& w : scene.warnings) std::fprintf(stderr, "%s\n", w.ToString().c_str());
    const scene::RenderSettings& r = scene.render;
    std::printf(
        "%s\n",
        fmt::format(
            "{}: {}x{}, frames {}..{} at {} fps, {} spp, shutter {}; {} object{}, {} mesh{}, "
            "{} material{}, {} light{}",
            path, r.width, r.height, r.first_frame, r.last_frame, r.fps, r.spp, r.shutter,
            scene.objects.size(), scene.objects.size() == 1 ? "" : "s", scene.meshes.size(),
            scene.meshes.size() == 1 ? "" : "es", scene.materials.size(),
            scene.materials.size() == 1 ? "" : "s", scene.lights.size(),
            scene.lights.size() == 1 ? "" : "s")
            .c_str());
    std::printf("%s\n",
                fmt::format("  camera: fov {:.4g} deg, {}",
                            scene.camera.fov_y * 180.0 / 3.14159265358979323846,
                            scene.camera.node_chain.empty()
                                ? TrackSummary(scene.camera.track)
                                : "glTF camera node, " + scene.camera.node_chain.back().Describe())
                    .c_str());
    for (const scene::Object& o : scene.objects) {
        std::string what = "no mesh (a transform for its children)";
        if (o.mesh >= 0) {
            const scene::Mesh& m = scene.meshes[static_cast<size_t>(o.mesh)];
            std::error_code ec;
            std::string shown = std::filesystem::relative(m.path, scene.directory, ec).string();
            if (ec || shown.empty()) shown = m.path;
            what = fmt::format("{} triangles ({})", m.TriangleCount(), shown);
        }
        std::string parent;
        if (o.parent >= 0)
            parent =
                fmt::format(", parent \"{}\"", scene.objects[static_cast<size_t>(o.parent)].name);
        std::printf("%s\n", fmt::format("  object \"{}\": {}, {}{}", o.name, what,
                                        o.channels ? "glTF " + o.channels->Describe()
                                                   : TrackSummary(o.track),
                                        parent)
                                .c_str());
    }
}

void AddValidateCommand(CLI::App& app) {
    CLI::App* cmd =
        app.add_subcommand("validate",
                           "Load a scene file and every mesh it names, report every error as "
                           "file:line:column, and print a one-line "
                           "summary per object. Exit code 0 when the scene is valid, 1 otherwise.");
    auto path = std::make_shared<std::string>();
    cmd->add_option("SCENE", *path, "The scene file (TOML, see scenes/README.md)")->required();
    auto limits = std::make_shared<ResourceLimits>();
    AddLimitOptions(cmd, limits.get());
    cmd->callback([path, limits]() { Validate(*path, *limits); });
}

}  // namespace

static CommandRegistrar reg(20, &AddValidateCommand);

}  // namespace smear::cli
