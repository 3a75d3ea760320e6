// `smear render SCENE --frame F`: render one frame into a multi-channel EXR.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/command.h"
#include "image/exr_output.h"
#include "render/renderer.h"
#include "scene/loader.h"

#ifndef SMEAR_VERSION
#define SMEAR_VERSION "unknown"
#endif

namespace smear::cli {
namespace {

struct RenderArgs {
    std::string scene;
    int frame = 1;
    std::optional<int> spp;
    std::optional<std::string> out;
    int threads = 0;
    std::optional<uint64_t> seed;
    bool full_float = false;
    bool variance = false;
    double motion_tolerance = 0.1;
};

// Every run of '#' becomes the frame number zero-padded to the run's length.
std::string ExpandFramePattern(const std::string& pattern, int frame) {
    std::string out;
    for (size_t i = 0; i < pattern.size();) {
        if (pattern[i] != '#') {
            out += pattern[i++];
            continue;
        }
        size_t run = 0;
        while (i + run < pattern.size() && pattern[i + run] == '#') ++run;
        out += fmt::format("{:0{}d}", frame, static_cast<int>(run));
        i += run;
    }
    return out;
}

void Render(const RenderArgs& args) {
    namespace fs = std::filesystem;
    const scene::Scene scene = scene::LoadScene(args.scene);
    for (const Diagnostic& w : scene.warnings) std::fprintf(stderr, "%s\n", w.ToString().c_str());

    // --out is relative to where the user typed it; the scene's own output
    // setting is relative to the scene file's folder.
    fs::path output = args.out ? fs::path(ExpandFramePattern(*args.out, args.frame))
                               : fs::path(ExpandFramePattern(scene.render.output, args.frame));
    if (!args.out && output.is_relative()) output = fs::path(scene.directory) / output;

    render::RenderOptions options;
    options.frame = args.frame;
    options.spp = args.spp;
    options.seed = args.seed;
    options.threads = args.threads;
    options.motion_tolerance_pixels = args.motion_tolerance;

    const render::Renderer renderer(scene);
    const render::RenderedFrame frame = renderer.Render(options);

    render::ExrOptions exr;
    exr.full_float = args.full_float;
    exr.variance = args.variance;
    exr.version = SMEAR_VERSION;
    exr.hash = render::SceneSettingsHash(scene, options, exr);
    image::WriteExrAtomic(output.string(), render::MakeExrFrame(scene, frame, exr));

    const render::FrameStats& s = frame.stats;
    std::string steps;
    for (const render::ObjectSteps& o : s.objects)
        steps += fmt::format("{}{}={}", steps.empty() ? "" : " ", o.name, o.steps);
    const double seconds = s.build_seconds + s.trace_seconds;
    std::printf("%s\n",
                fmt::format("frame {} t=[{:.6g}, {:.6g}] s: {}x{} {} spp in {:.2f} s, {:.2f} Mrays/s; "
                            "time steps: {} -> {}",
                            s.frame, s.interval.open, s.interval.close, frame.image.width,
                            frame.image.height, s.spp, seconds,
                            s.trace_seconds > 0.0 ? 1e-6 * static_cast<double>(s.rays) / s.trace_seconds : 0.0,
                            steps.empty() ? "(no objects)" : steps, output.string())
                    .c_str());
    for (const render::ObjectSteps& o : s.objects)
        if (o.max_deviation > o.tolerance && o.steps > 1)
            std::fprintf(stderr,
                         "smear: warning: object \"%s\": %d Embree time steps leave a motion error of "
                         "%.3g (allowed %.3g); the blur path is approximate\n",
                         o.name.c_str(), o.steps, o.max_deviation, o.tolerance);
    if (s.nonfinite_samples > 0)
        std::fprintf(stderr, "smear: warning: %llu path samples were NaN or infinite and were dropped\n",
                     static_cast<unsigned long long>(s.nonfinite_samples));
}

void AddRenderCommand(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "render", "Render one frame of a scene into a multi-channel OpenEXR file (colour, alpha, depth, "
                  "normal, albedo, motion vectors, object id).");
    auto args = std::make_shared<RenderArgs>();
    cmd->add_option("SCENE", args->scene, "The scene file (TOML, see scenes/README.md)")->required();
    cmd->add_option("--frame", args->frame, "Frame number to render (time = frame / fps)")->required();
    cmd->add_option("--spp", args->spp, "Samples per pixel (default: the scene's)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--out", args->out,
                    "Output path; #### becomes the zero-padded frame number. Relative to the current "
                    "folder (the scene's own output setting is relative to the scene file)");
    cmd->add_option("--threads", args->threads, "Worker threads (0 = every core)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--seed", args->seed, "Sampler seed (default: the scene's)");
    cmd->add_flag("--float", args->full_float, "Store colour channels as 32-bit float instead of half");
    cmd->add_flag("--variance", args->variance,
                  "Add R/G/B.variance channels: the variance of each pixel's mean (for smear diff)");
    cmd->add_option("--motion-tolerance", args->motion_tolerance,
                    "Largest error of the Embree motion steps, in pixels at the object's distance")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([args]() { Render(*args); });
}

}  // namespace

static CommandRegistrar reg(40, &AddRenderCommand);

}  // namespace smear::cli
