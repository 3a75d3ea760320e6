// `smear sample`: print an object's (or the camera's) interpolated transform at
// chosen times. The output format is a contract documented in scenes/README.md.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "anim/transform.h"
#include "cli/command.h"
#include "cli/limit_options.h"
#include "scene/loader.h"
#include "util/text.h"

namespace smear::cli {
namespace {

struct SampleOptions {
    std::string scene;
    std::string object;
    std::vector<double> times;
    std::vector<double> frames;
    std::vector<std::string> ranges;
    std::string format = "json";
    bool local = false;
    ResourceLimits limits;
};

struct Sample {
    double time = 0.0;
    anim::Transform transform;
    std::optional<double> s;
};

// "A:B:N": N times from A to B inclusive, evenly spaced.
std::vector<double> ParseRange(const std::string& text) {
    const size_t first = text.find(':');
    const size_t second =
        first == std::string::npos ? std::string::npos : text.find(':', first + 1);
    auto fail = [&]() {
        return std::invalid_argument(fmt::format(
            "--range \"{}\" must be START:END:COUNT (seconds, seconds, a count of at least 1)",
            text));
    };
    if (second == std::string::npos || text.find(':', second + 1) != std::string::npos)
        throw fail();
    double a = 0.0, b = 0.0;
    long long n = 0;
    try {
        size_t used = 0;
        const std::string a_text = text.substr(0, first),
                          b_text = text.substr(first + 1, second - first - 1),
                          n_text = text.substr(second + 1);
        a = std::stod(a_text, &used);
        if (used != a_text.size()) throw fail();
        b = std::stod(b_text, &used);
        if (used != b_text.size()) throw fail();
        n = std::stoll(n_text, &used);
        if (used != n_text.size()) throw fail();
    } catch (const std::logic_error&) {
        throw fail();
    }
    if (n < 1 || n > 1000000 || !std::isfinite(a) || !std::isfinite(b)) throw fail();
    std::vector<double> times;
    for (long long i = 0; i < n; ++i)
        times.push_back(n == 1 ? a
                               : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1));
    return times;
}

std::string Number(double v) {
    if (!std::isfinite(v)) return "nan";
    return fmt::format("{}", v);  // shortest text that reads back to the same double
}

void PrintJson(const std::vector<Sample>& samples) {
    // One sample per line: easy to read, diff and grep, and still one JSON array.
    std::string text = "[";
    for (const Sample& s : samples) {
        const glm::dmat4 m = anim::ToMatrix(s.transform);
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
        const auto q = anim::ToWxyz(s.transform.rotation);
        const glm::dvec3& t = s.transform.translation;
        const glm::dvec3& sc = s.transform.scale;
        nlohmann::ordered_json j = {
            {"time", s.time},
            {"translation", {t.x, t.y, t.z}},
            {"rotation_wxyz", {q[0], q[1], q[2], q[3]}},
            {"scale", {sc.x, sc.y, sc.z}},
            {"matrix", rows},
        };
        if (s.s) j["s"] = *s.s;
        text += (text.size() == 1 ? "\n  " : ",\n  ") + j.dump();
    }
    text += samples.empty() ? "]" : "\n]";
    std::printf("%s\n", text.c_str());
}

void PrintCsv(const std::vector<Sample>& samples, bool arc_length) {
    std::string header = "time,tx,ty,tz,qw,qx,qy,qz,sx,sy,sz";
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) header += fmt::format(",m{}{}", r, c);
    if (arc_length) header += ",s";
    std::printf("%s\n", header.c_str());
    for (const Sample& s : samples) {
        const glm::dmat4 m = anim::ToMatrix(s.transform);
        const auto q = anim::ToWxyz(s.transform.rotation);
        const glm::dvec3& t = s.transform.translation;
        const glm::dvec3& sc = s.transform.scale;
        std::string line =
            fmt::format("{},{},{},{},{},{},{},{},{},{},{}", Number(s.time), Number(t.x),
                        Number(t.y), Number(t.z), Number(q[0]), Number(q[1]), Number(q[2]),
                        Number(q[3]), Number(sc.x), Number(sc.y), Number(sc.z));
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) line += "," + Number(m[c][r]);
        if (arc_length) line += "," + Number(s.s.value_or(0.0));
        std::printf("%s\n", line.c_str());
    }
}

void RunSample(const SampleOptions& o, const scene::Scene& scene,
               const std::vector<double>& times) {
    const anim::Track* track = nullptr;
    int object = -1;
    if (o.object == "camera") {
        track = &scene.camera.track;
    } else {
        object = scene.FindObject(o.object);
        if (object < 0) {
            std::vector<std::string_view> names = {"camera"};
            for (const scene::Object& obj : scene.objects) names.push_back(obj.name);
            std::string list;
            for (std::string_view n : names)
                list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", n);
            throw std::invalid_argument(fmt::format("{} has no object \"{}\"{}; it has {}", o.scene,
                                                    o.object, DidYouMean(o.object, names), list));
        }
        track = &scene.objects[static_cast<size_t>(object)].track;
    }
    const bool arc_length = track->settings().timing == anim::TimingMode::ArcLength;
    std::vector<Sample> samples;
    for (double t : times) {
        Sample s;
        s.time = t;
        // Imported glTF nodes and cameras carry channels instead of a track.
        if (object < 0)
            s.transform = scene.camera.CameraToWorld(t);
        else
            s.transform = o.local ? scene.objects[static_cast<size_t>(object)].LocalTransform(t)
                                  : scene.WorldTransform(object, t);
        if (arc_length) s.s = track->DistanceAt(t);
        samples.push_back(s);
    }
    if (o.format == "csv")
        PrintCsv(samples, arc_length);
    else
        PrintJson(samples);
}

void AddSampleCommand(CLI::App& app) {
    auto o = std::make_shared<SampleOptions>();
    CLI::App* cmd = app.add_subcommand("sample",
                                       "Print an object's interpolated transform at the given "
                                       "times: translation, rotation (w, x, y, z), scale, "
                                       "the 4x4 matrix (row-major, column vectors: p' = M p) and, "
                                       "in arc-length timing, the distance s along the "
                                       "path. Times may be mixed and repeated; samples come out in "
                                       "command-line order. The format is documented in "
                                       "scenes/README.md.");
    cmd->add_option("SCENE", o->scene, "The scene file")->required();
    cmd->add_option("--object,-o", o->object, "The object's name, or \"camera\" for the camera")
        ->required();
    CLI::Option* time = cmd->add_option("--time,-t", o->times, "A time in seconds (repeatable)")
                            ->allow_extra_args(false)
                            ->type_size(1);
    CLI::Option* frame =
        cmd->add_option(
               "--frame,-f", o->frames,
               "A frame number, sampled at time FRAME / fps (repeatable; fractions allowed)")
            ->allow_extra_args(false)
            ->type_size(1);
    CLI::Option* range =
        cmd->add_option("--range,-r", o->ranges,
                        "START:END:COUNT: COUNT times from START to END seconds inclusive, evenly "
                        "spaced (repeatable)")
            ->allow_extra_args(false)
            ->type_size(1);
    cmd->add_option("--format", o->format, "Output format (default json)")
        ->check(CLI::IsMember({"json", "csv"}))
        ->capture_default_str();
    cmd->add_flag("--local", o->local,
                  "Print the object's own keyed transform (relative to its parent) instead of its "
                  "world transform");
    AddLimitOptions(cmd, &o->limits);
    cmd->callback([o, cmd, time, frame, range]() {
        if (o->times.empty() && o->frames.empty() && o->ranges.empty())
            throw std::invalid_argument(
                "smear sample needs at least one --time, --frame or --range");
        // The fps is in the scene, so frames become times after loading; keep
        // the command-line order of every request.
        struct Request {
            char kind;
            size_t index;
        };
        std::vector<Request> requests;
        size_t ti = 0, fi = 0, ri = 0;
        for (const CLI::Option* opt : cmd->parse_order()) {
            if (opt == time && ti < o->times.size()) requests.push_back({'t', ti++});
            if (opt == frame && fi < o->frames.size()) requests.push_back({'f', fi++});
            if (opt == range && ri < o->ranges.size()) requests.push_back({'r', ri++});
        }
        // Sampling needs only the animation, so meshes are not read.
        const scene::Scene scene = scene::LoadScene(
            o->scene, scene::LoadOptions{.load_meshes = false, .limits = o->limits});
        for (const Diagnostic& w : scene.warnings)
            std::fprintf(stderr, "%s\n", w.ToString().c_str());
        std::vector<double> times;
        for (const Request& r : requests) {
            if (r.kind == 't') times.push_back(o->times[r.index]);
            if (r.kind == 'f') times.push_back(o->frames[r.index] / scene.render.fps);
            if (r.kind == 'r')
                for (double t : ParseRange(o->ranges[r.index])) times.push_back(t);
        }
        RunSample(*o, scene, times);
    });
}

}  // namespace

static CommandRegistrar reg(30, &AddSampleCommand);

}  // namespace smear::cli
