// `smear render SCENE`: render a frame range into multi-channel EXRs, with
// farm chunks, resume, progress, tonemapped PNGs, an MP4 preview and per-frame
// statistics.
//
// Every output is written under a temporary name in its own folder and
// renamed into place, so a killed render never leaves a truncated file under
// a final name; the first SIGINT/SIGTERM stops the render at the next tile,
// removes the frame in progress and reports what is complete (exit 128+sig).

#include <fmt/format.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "cli/command.h"
#include "cli/limit_options.h"
#include "cli/output_guard.h"
#include "image/exr_output.h"
#include "image/frame_status.h"
#include "image/image_io.h"
#include "image/preview_video.h"
#include "image/tonemap.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "util/atomic_file.h"
#include "util/checked_write.h"
#include "util/frame_pattern.h"
#include "util/frame_range.h"
#include "util/progress.h"

#ifndef SMEAR_VERSION
#define SMEAR_VERSION "unknown"
#endif

namespace smear::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using json = nlohmann::ordered_json;

struct RenderArgs {
    std::string scene;
    std::optional<int> frame;
    std::optional<std::string> frames;
    int frame_step = 1;
    std::optional<std::string> chunk;
    std::optional<int> spp;
    std::optional<std::string> out;
    int threads = 0;
    std::optional<uint64_t> seed;
    bool full_float = false;
    bool variance = false;
    double motion_tolerance = 0.1;
    bool resume = false;
    std::optional<std::string> preview;
    bool png = false;
    double exposure = 0.0;
    std::string tone = "standard";
    std::optional<std::string> stats;
    bool quiet = false;
    std::optional<std::string> resolution;
    std::string shading = "path";
    ResourceLimits limits;
};

double SecondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// "640x360" -> {640, 360}.
std::pair<int, int> ParseResolution(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
        w <= 0 || h <= 0)
        throw std::invalid_argument(fmt::format(
            "--resolution \"{}\": expected WIDTHxHEIGHT with positive sizes, e.g. 320x180", text));
    return {w, h};
}

render::Shading ParseShading(const std::string& text) {
    if (text == "path") return render::Shading::PathTraced;
    if (text == "eye-light") return render::Shading::EyeLight;
    throw std::invalid_argument(
        fmt::format("--shading \"{}\": expected \"path\" or \"eye-light\"", text));
}

// Where frame F goes. A pattern without a frame number is accepted as a plain
// file name only when a single frame is rendered.
class OutputNames {
public:
    OutputNames(std::string pattern, size_t frame_count) : pattern_(std::move(pattern)) {
        try {
            ValidateFramePattern(pattern_);
        } catch (const std::invalid_argument&) {
            const bool has_placeholder = pattern_.find_first_of("#%") != std::string::npos;
            if (frame_count != 1 || has_placeholder) throw;
            literal_ = true;
        }
    }
    std::string For(int frame) const {
        return literal_ ? pattern_ : ExpandFramePattern(pattern_, frame);
    }

private:
    std::string pattern_;
    bool literal_ = false;
};

std::string PngBeside(const std::string& exr_path) {
    return fs::path(exr_path).replace_extension(".png").string();
}

// "1-4, 7, 9-12": the runs of consecutive entries of `done` within `frames`.
std::string DescribeFrames(const std::vector<int>& frames, const std::vector<bool>& done,
                           int step) {
    std::string text;
    for (size_t i = 0; i < frames.size();) {
        if (!done[i]) {
            ++i;
            continue;
        }
        size_t j = i;
        while (j + 1 < frames.size() && done[j + 1]) ++j;
        if (!text.empty()) text += ", ";
        text += j == i ? fmt::format("{}", frames[i]) : fmt::format("{}-{}", frames[i], frames[j]);
        if (j > i && step > 1) text += fmt::format(" every {}", step);
        i = j + 1;
    }
    return text.empty() ? "none" : text;
}

std::vector<float> ColourOfExr(const std::string& path) {
    const image::Image img = image::ReadImageParts(path).front();
    const int r = img.ChannelIndex("R"), g = img.ChannelIndex("G"), b = img.ChannelIndex("B");
    if (r < 0 || g < 0 || b < 0) throw std::runtime_error(path + ": no R, G, B channels");
    std::vector<float> rgb(3 * static_cast<size_t>(img.width) * static_cast<size_t>(img.height));
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const size_t p =
                static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x);
            rgb[3 * p] = img.At(x, y, r);
            rgb[3 * p + 1] = img.At(x, y, g);
            rgb[3 * p + 2] = img.At(x, y, b);
        }
    return rgb;
}

void WriteJsonAtomic(const std::string& path, const json& document) {
    AtomicFile file(path);
    const std::string text = document.dump(2) + "\n";
    // Checked to the last byte: an ofstream loses a failure at its final flush.
    WriteFileChecked(file.temp_path(),
                     {reinterpret_cast<const unsigned char*>(text.data()), text.size()});
    file.Commit();
}

json FrameJson(const render::FrameStats& s, const std::string& output, int width, int height,
               double wall_seconds, double write_seconds) {
    json steps = json::object();
    for (const render::ObjectSteps& o : s.objects) steps[o.name] = o.steps;
    const uint64_t samples =
        static_cast<uint64_t>(width) * static_cast<uint64_t>(height) * static_cast<uint64_t>(s.spp);
    return {
        {"frame", s.frame},
        {"status", "rendered"},
        {"output", output},
        {"wall_seconds", wall_seconds},
        {"bvh_build_seconds", s.build_seconds},
        {"trace_seconds", s.trace_seconds},
        {"trace_cpu_seconds", s.trace_cpu_seconds},
        {"write_seconds", write_seconds},
        {"rays", s.rays},
        {"mrays_per_second",
         s.trace_seconds > 0.0 ? 1e-6 * static_cast<double>(s.rays) / s.trace_seconds : 0.0},
        {"spp", s.spp},
        {"samples", samples},
        {"time_steps", steps},
        {"nonfinite_samples", s.nonfinite_samples},
        {"peak_rss_bytes", PeakRssBytes()},
        {"rss_bytes", CurrentRssBytes()},
    };
}

void Render(const RenderArgs& args) {
    const Clock::time_point start = Clock::now();
    InstallInterruptCleanup(/*graceful=*/true);

    // Everything that can be refused is refused before the first frame.
    const image::TonemapSettings tonemap{args.exposure, image::ParseToneCurve(args.tone)};
    const render::Shading shading = ParseShading(args.shading);
    std::string ffmpeg;
    if (args.preview) ffmpeg = image::RequireH264Encoder();
    std::optional<Chunk> chunk;
    if (args.chunk) chunk = ParseChunk(*args.chunk);

    scene::LoadOptions load;
    load.limits = args.limits;
    scene::Scene scene = scene::LoadScene(args.scene, load);
    for (const Diagnostic& w : scene.warnings) std::fprintf(stderr, "%s\n", w.ToString().c_str());
    if (args.resolution) {
        std::tie(scene.render.width, scene.render.height) = ParseResolution(*args.resolution);
        CheckLimit("--resolution " + *args.resolution,
                   std::int64_t{scene.render.width} * scene.render.height, args.limits.max_pixels,
                   "pixels", limit_flags::kPixels);
    }
    if (args.spp) CheckLimit("--spp", *args.spp, args.limits.max_spp, "", limit_flags::kSpp);
    const int width = scene.render.width, height = scene.render.height;

    FrameRange range{scene.render.first_frame, scene.render.last_frame, 1};
    if (args.frame) range.first = range.last = *args.frame;
    if (args.frames) range = ParseFrameRange(*args.frames);
    range.step = args.frame_step;
    // Before FramesOf holds them all.
    CheckLimit(fmt::format("the frame range {}-{}", range.first, range.last),
               (std::int64_t{range.last} - range.first) / range.step + 1, args.limits.max_frames,
               "frames", limit_flags::kFrames);
    const std::vector<int> frames = chunk ? FramesOfChunk(range, *chunk) : FramesOf(range);

    // --out is relative to where the user typed it; the scene's own output
    // setting is relative to the scene file's folder.
    fs::path pattern = args.out ? fs::path(*args.out) : fs::path(scene.render.output);
    if (!args.out && pattern.is_relative()) pattern = fs::path(scene.directory) / pattern;
    const OutputNames names(pattern.string(), frames.size());
    if (args.png &&
        fs::path(names.For(frames.empty() ? range.first : frames.front())).extension() == ".png")
        throw std::invalid_argument(
            "--png writes a PNG beside each EXR, but --out already ends in .png");
    // Refused before the first frame, not discovered by destroying an input.
    const InputGuard inputs(SceneInputs(scene));
    for (int f : frames) {
        inputs.Refuse(names.For(f), fmt::format("frame {}'s output", f));
        if (args.png) inputs.Refuse(PngBeside(names.For(f)), fmt::format("frame {}'s PNG", f));
    }
    if (args.stats) inputs.Refuse(*args.stats, "--stats");
    if (args.preview) inputs.Refuse(*args.preview, "--preview");
    CheckSceneImages(scene, args.limits);

    render::RenderOptions options;
    options.spp = args.spp;
    options.seed = args.seed;
    options.threads = args.threads;
    options.motion_tolerance_pixels = args.motion_tolerance;
    options.shading = shading;
    options.should_stop = [] { return StopRequested(); };
    render::ExrOptions exr;
    exr.full_float = args.full_float;
    exr.variance = args.variance;
    exr.version = SMEAR_VERSION;
    // The scene and settings hash each frame carries (and --resume compares).
    const auto hash_of = [&](int frame) {
        render::RenderOptions o = options;
        o.frame = frame;
        return render::SceneSettingsHash(scene, o, exr);
    };

    const Progress::Style style = args.quiet ? Progress::Style::Quiet : Progress::Style::Auto;
    const auto say = [&](Progress& progress, const std::string& line) {
        if (!args.quiet) progress.Message(line);
    };

    // Resume: which frames are already done, decided up front for the ETA.
    std::vector<bool> skip(frames.size(), false);
    std::vector<std::string> redo_reasons(frames.size());
    if (args.resume)
        for (size_t i = 0; i < frames.size(); ++i) {
            const image::FrameStatus status =
                image::CheckFrameFile(names.For(frames[i]), frames[i], hash_of(frames[i]));
            skip[i] = status.state == image::FrameState::Complete;
            if (status.state == image::FrameState::Damaged ||
                status.state == image::FrameState::Stale)
                redo_reasons[i] = fmt::format("{} is {} ({}): rendering it again", status.path,
                                              image::FrameStateName(status.state), status.detail);
        }
    const int to_render = static_cast<int>(std::count(skip.begin(), skip.end(), false));
    Progress progress(style, to_render);

    const Clock::time_point setup_start = Clock::now();
    const render::Renderer renderer(scene);
    const double scene_setup_seconds = SecondsSince(setup_start);

    std::unique_ptr<image::PreviewVideo> preview;
    if (args.preview && !frames.empty())  // an empty farm chunk makes no movie
        preview = std::make_unique<image::PreviewVideo>(ffmpeg, *args.preview, width, height,
                                                        scene.render.fps / range.step);

    json stats = {{"scene", scene.path},
                  {"width", width},
                  {"height", height},
                  {"spp", options.spp.value_or(scene.render.spp)},
                  {"shading", args.shading},
                  {"threads", args.threads > 0 ? args.threads : tbb::info::default_concurrency()},
                  {"hash", frames.empty() ? "" : hash_of(frames.front())},
                  {"scene_setup_seconds", scene_setup_seconds},
                  {"frames", json::array()}};
    uint64_t total_rays = 0, total_samples = 0, total_nonfinite = 0;
    double total_trace = 0.0, total_build = 0.0;
    int rendered = 0, skipped = 0;
    std::vector<bool> done(frames.size(), false);
    const auto write_stats = [&](bool finished, bool interrupted) {
        if (!args.stats) return;
        stats["totals"] = {
            {"frames_rendered", rendered},
            {"frames_skipped", skipped},
            {"wall_seconds", SecondsSince(start)},
            {"scene_setup_seconds", scene_setup_seconds},
            {"bvh_build_seconds", total_build},
            {"trace_seconds", total_trace},
            {"rays", total_rays},
            {"samples", total_samples},
            {"nonfinite_samples", total_nonfinite},
            {"mrays_per_second",
             total_trace > 0.0 ? 1e-6 * static_cast<double>(total_rays) / total_trace : 0.0},
            {"peak_rss_bytes", PeakRssBytes()},
        };
        stats["finished"] = finished;
        stats["interrupted"] = interrupted;
        WriteJsonAtomic(*args.stats, stats);
    };

    const auto report_interrupt = [&](int frame_in_progress) {
        const int sig = StopSignal();
        std::string line =
            fmt::format("smear: interrupted by {}", sig == SIGTERM ? "SIGTERM" : "SIGINT");
        if (frame_in_progress != 0)
            line += fmt::format(" during frame {}, which was not written", frame_in_progress);
        line += fmt::format("; frames complete: {} ({} of {})",
                            DescribeFrames(frames, done, range.step),
                            std::count(done.begin(), done.end(), true), frames.size());
        if (preview) line += fmt::format("; preview {} not written", *args.preview);
        preview.reset();
        progress.Message(line);
        write_stats(false, true);
        SetExitCode(128 + (sig > 0 ? sig : SIGINT));
    };

    for (size_t i = 0; i < frames.size(); ++i) {
        if (StopRequested()) return report_interrupt(0);
        const int frame = frames[i];
        const std::string output = names.For(frame);
        std::vector<float> colour;  // for --png and --preview

        if (skip[i]) {
            ++skipped;
            done[i] = true;
            stats["frames"].push_back(
                {{"frame", frame}, {"status", "skipped"}, {"output", output}});
            say(progress,
                fmt::format("frame {}: {} is complete, skipped (--resume)", frame, output));
            if (preview || (args.png && !fs::exists(PngBeside(output))))
                colour = ColourOfExr(output);
        } else {
            if (!redo_reasons[i].empty())
                say(progress, fmt::format("frame {}: {}", frame, redo_reasons[i]));
            const Clock::time_point frame_start = Clock::now();
            AtomicFile file(output);  // probes the folder before the work
            options.frame = frame;
            exr.hash = hash_of(frame);
            progress.StartFrame(frame, render::TileCount(width, height, options.tile_size));
            options.on_tile_done = [&progress](uint64_t rays) { progress.TileDone(rays); };
            render::RenderedFrame result;
            try {
                result = renderer.Render(options);
            } catch (const render::RenderInterrupted&) {
                return report_interrupt(frame);
            }
            const Clock::time_point write_start = Clock::now();
            try {
                image::WriteExrAtomic(file.temp_path(), render::MakeExrFrame(scene, result, exr));
                file.Commit();
            } catch (const std::runtime_error& e) {
                // Frames already written stay; this one leaves no file behind.
                throw std::runtime_error(
                    fmt::format("frame {}: {} not written: {}", frame, output, e.what()));
            }
            const double write_seconds = SecondsSince(write_start);
            done[i] = true;
            ++rendered;

            const render::FrameStats& s = result.stats;
            total_rays += s.rays;
            total_nonfinite += s.nonfinite_samples;
            total_samples += static_cast<uint64_t>(width) * static_cast<uint64_t>(height) *
                             static_cast<uint64_t>(s.spp);
            total_trace += s.trace_seconds;
            total_build += s.build_seconds;
            if (!args.full_float) {
                const auto bright =
                    std::count_if(result.image.color.begin(), result.image.color.end(),
                                  [](float v) { return std::abs(v) > render::kHalfMax; });
                if (bright > 0)
                    progress.Message(fmt::format(
                        "smear: warning: frame {}: {} colour values above {} (the largest half) "
                        "were saturated; --float keeps them",
                        frame, bright, render::kHalfMax));
            }
            colour = std::move(result.image.color);
            result.image = {};  // the peak RSS below is measured without this frame's buffers
            for (const render::ObjectSteps& o : s.objects)
                if (o.max_deviation > o.tolerance && o.steps > 1)
                    progress.Message(
                        fmt::format("smear: warning: frame {}: object \"{}\": {} Embree time steps "
                                    "leave a motion error "
                                    "of {:.3g} (allowed {:.3g}); the blur path is approximate",
                                    frame, o.name, o.steps, o.max_deviation, o.tolerance));
            if (s.nonfinite_samples > 0)
                progress.Message(
                    fmt::format("smear: warning: frame {}: {} path samples were NaN or infinite "
                                "and were dropped",
                                frame, s.nonfinite_samples));

            std::string steps;
            for (const render::ObjectSteps& o : s.objects)
                steps += fmt::format("{}{}={}", steps.empty() ? "" : " ", o.name, o.steps);
            const double wall = SecondsSince(frame_start);
            progress.EndFrame(fmt::format(
                "frame {} ({}/{}) t=[{:.6g}, {:.6g}] s: {}x{} {} spp in {:.2f} s, {:.2f} Mrays/s; "
                "time steps: {} -> {}",
                frame, rendered, to_render, s.interval.open, s.interval.close, width, height, s.spp,
                wall,
                s.trace_seconds > 0.0 ? 1e-6 * static_cast<double>(s.rays) / s.trace_seconds : 0.0,
                steps.empty() ? "(no objects)" : steps, output));
            stats["frames"].push_back(FrameJson(s, output, width, height, wall, write_seconds));
        }

        if (!colour.empty()) {
            const std::vector<std::uint8_t> rgb8 = image::TonemapToRgb8(colour, tonemap);
            if (args.png && !(skip[i] && fs::exists(PngBeside(output))))
                image::WritePngAtomic(PngBeside(output), width, height, rgb8);
            if (preview) preview->AddFrame(rgb8);
        }
        write_stats(false, false);
    }
    if (StopRequested()) return report_interrupt(0);

    if (preview) preview->Finish();
    write_stats(true, false);
    if (frames.empty())
        say(progress, fmt::format("chunk {} of frames {}-{} holds no frames: nothing to render",
                                  args.chunk.value_or("1/1"), range.first, range.last));
    say(progress,
        fmt::format("rendered {} frame{}{} in {:.1f} s{}", rendered, rendered == 1 ? "" : "s",
                    skipped > 0 ? fmt::format(", skipped {} complete (--resume)", skipped) : "",
                    SecondsSince(start), preview ? "; preview: " + *args.preview : ""));
}

void AddRenderCommand(CLI::App& app) {
    CLI::App* cmd =
        app.add_subcommand("render",
                           "Render a scene's frames into multi-channel OpenEXR files (colour, "
                           "alpha, depth, normal, albedo, "
                           "motion vectors, object id). Default: the scene's render.frames.");
    auto args = std::make_shared<RenderArgs>();
    cmd->add_option("SCENE", args->scene, "The scene file (TOML, see scenes/README.md)")
        ->required();
    CLI::Option* frame =
        cmd->add_option("--frame", args->frame, "One frame to render (time = frame / fps)");
    cmd->add_option("--frames", args->frames,
                    "Frame range A-B, inclusive (default: the scene's render.frames)")
        ->excludes(frame);
    cmd->add_option("--frame-step", args->frame_step, "Render every K-th frame of the range")
        ->check(CLI::PositiveNumber);
    cmd->add_option(
        "--chunk", args->chunk,
        "Render only the I-th of N equal shares of the frames (1-based), for farm array jobs");
    cmd->add_option("--spp", args->spp, "Samples per pixel (default: the scene's)")
        ->check(CLI::PositiveNumber);
    cmd->add_option(
        "--out", args->out,
        "Output pattern: #### (or %04d) becomes the zero-padded frame number; folders are "
        "created. Relative to the current folder (the scene's own output setting is "
        "relative to the scene file)");
    cmd->add_option("--threads", args->threads, "Worker threads (0 = every core)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--seed", args->seed, "Sampler seed (default: the scene's)");
    cmd->add_flag("--float", args->full_float,
                  "Store colour channels as 32-bit float instead of half");
    cmd->add_flag(
        "--variance", args->variance,
        "Add R/G/B.variance channels: the variance of each pixel's mean (for smear diff)");
    cmd->add_option("--motion-tolerance", args->motion_tolerance,
                    "Largest error of the Embree motion steps, in pixels at the object's distance")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag(
        "--resume", args->resume,
        "Skip frames whose EXR exists, reads back in full and carries this render's scene and "
        "settings hash; damaged, foreign or stale files are rendered again");
    cmd->add_option(
        "--preview", args->preview,
        "Also encode the frames, tonemapped, into this H.264 MP4 at the scene's fps (divided "
        "by --frame-step) with ffmpeg");
    cmd->add_flag("--png", args->png, "Also write a tonemapped 8-bit PNG beside each EXR");
    cmd->add_option("--exposure", args->exposure, "Exposure in stops for --png and --preview");
    cmd->add_option(
        "--tone", args->tone,
        "Tone curve for --png and --preview: standard (clip at 1) or filmic (ACES fit)");
    cmd->add_option(
        "--stats", args->stats,
        "Write per-frame and total statistics as JSON (wall time, rays, Mrays/s, samples, "
        "Embree time steps per object, BVH build time, peak RSS)");
    cmd->add_flag("--quiet", args->quiet,
                  "No progress or summary lines (warnings and errors still print)");
    cmd->add_option(
        "--resolution", args->resolution,
        "Override the scene's image size, WIDTHxHEIGHT (e.g. 320x180); the field of view "
        "stays vertical");
    cmd->add_option(
        "--shading", args->shading,
        "path (the path tracer) or eye-light (albedo x cosine to the camera, one ray per "
        "sample: a fast layout preview)");
    AddLimitOptions(cmd, &args->limits);
    cmd->callback([args]() { Render(*args); });
}

}  // namespace

static CommandRegistrar reg(40, &AddRenderCommand);

}  // namespace smear::cli
