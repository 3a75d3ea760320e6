#include "figure/figures.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "figure/arclength_figure.h"
#include "figure/channels_figure.h"
#include "figure/euler_figure.h"
#include "figure/motion_figure.h"
#include "figure/slerp_figure.h"
#include "figure/speed_figure.h"
#include "figure/strobe_figure.h"

namespace smear::figure {
namespace {

constexpr double kRadians = std::numbers::pi / 180.0;

const scene::Object& TheObject(const FigureRequest& request) {
    if (request.scene == nullptr || request.object < 0 ||
        request.object >= static_cast<int>(request.scene->objects.size()))
        throw std::invalid_argument("this figure needs --object NAME");
    return request.scene->objects[request.object];
}

void ApplySize(const FigureOptions& options, Figure* figure) {
    if (options.width) figure->width = *options.width;
    if (options.height) figure->height = *options.height;
}

bool AlwaysNeedsObject(const FigureOptions&) {
    return true;
}
bool SlerpNeedsObject(const FigureOptions& options) {
    return !(options.from_degrees && options.to_degrees);
}

Figure BuildArcLength(const FigureRequest& request) {
    const scene::Object& object = TheObject(request);
    const anim::PathCurve* path = object.track.path();
    if (path == nullptr)
        throw std::invalid_argument(
            fmt::format("object \"{}\" has fewer than two keys, so no path", object.name));
    const ArcLengthGeometry g =
        ComputeArcLengthGeometry(*path, request.options.marks, request.options.plane);
    Figure figure =
        ArcLengthFigure(g, fmt::format(
                               "Arc length: \"{}\", {} path in the {} plane", object.name,
                               [&] {
                                   switch (path->kind()) {
                                       case anim::PathKind::Step:
                                           return "step";
                                       case anim::PathKind::Linear:
                                           return "linear";
                                       case anim::PathKind::CatmullRom:
                                           return "Catmull-Rom";
                                       case anim::PathKind::Centripetal:
                                           return "centripetal Catmull-Rom";
                                       case anim::PathKind::Tcb:
                                           return "Kochanek-Bartels";
                                       case anim::PathKind::Bezier:
                                           return "Bezier";
                                   }
                                   return "";
                               }(),
                               PlaneName(g.plane)));
    ApplySize(request.options, &figure);
    return figure;
}

Figure BuildSlerp(const FigureRequest& request) {
    const FigureOptions& o = request.options;
    SlerpGeometry g;
    std::string title;
    if (o.from_degrees && o.to_degrees) {
        g = SlerpGeometryFromAngles(*o.from_degrees * kRadians, *o.to_degrees * kRadians, o.marks);
        title = fmt::format("Interpolating a rotation from {:g}° to {:g}° about one axis",
                            *o.from_degrees, *o.to_degrees);
    } else {
        if (o.from_degrees || o.to_degrees)
            throw std::invalid_argument("--from and --to go together");
        const scene::Object& object = TheObject(request);
        const std::vector<anim::TrackKey>& keys = object.track.keys();
        if (keys.size() < 2)
            throw std::invalid_argument(fmt::format(
                "object \"{}\" has fewer than two rotation keys (or give --from and --to)",
                object.name));
        g = ComputeSlerpGeometry(keys[0].rotation, keys[1].rotation, o.marks);
        title = fmt::format("Interpolating \"{}\" from key 0 to key 1: a {:.4g}° rotation",
                            object.name, 2.0 * g.half_angle / kRadians);
    }
    Figure figure = SlerpFigure(g, title);
    ApplySize(o, &figure);
    return figure;
}

Figure BuildSpeed(const FigureRequest& request) {
    const scene::Object& object = TheObject(request);
    const SpeedGeometry g = ComputeSpeedGeometry(object.track);
    const anim::TrackSettings& s = object.track.settings();
    std::string timing = "timed by its keys";
    if (s.timing == anim::TimingMode::ArcLength) {
        const char* profile = "constant";
        switch (s.speed.kind) {
            case anim::SpeedKind::Constant:
                profile = "constant";
                break;
            case anim::SpeedKind::EaseIn:
                profile = "ease-in";
                break;
            case anim::SpeedKind::EaseOut:
                profile = "ease-out";
                break;
            case anim::SpeedKind::EaseInOut:
                profile = "ease-in-out";
                break;
            case anim::SpeedKind::Trapezoid:
                profile = "trapezoid";
                break;
            case anim::SpeedKind::Table:
                profile = "table";
                break;
        }
        timing = fmt::format("arc-length timing, {} speed", profile);
    }
    Figure figure = SpeedFigure(g, fmt::format("Timing of \"{}\": {}", object.name, timing));
    ApplySize(request.options, &figure);
    return figure;
}

Figure BuildChannels(const FigureRequest& request) {
    const scene::Object& object = TheObject(request);
    const std::vector<ChannelCurve> channels = ComputeChannels(object.track);
    if (channels.empty())
        throw std::invalid_argument(
            fmt::format("object \"{}\": no channel changes over its keys", object.name));
    Figure figure =
        ChannelsFigure(channels, fmt::format("Animated channels of \"{}\"", object.name));
    ApplySize(request.options, &figure);
    return figure;
}

Figure BuildEuler(const FigureRequest& request) {
    const scene::Object& object = TheObject(request);
    const EulerGeometry g =
        ComputeEulerGeometry(object.track, request.options.axis, request.options.marks);
    Figure figure = EulerFigure(
        g, fmt::format("Euler angles versus quaternions: the keys of \"{}\"", object.name));
    ApplySize(request.options, &figure);
    return figure;
}

bool NeverNeedsObject(const FigureOptions&) {
    return false;
}

FrameRequest RenderRequest(const FigureRequest& request) {
    const FigureOptions& o = request.options;
    FrameRequest r;
    r.frame = o.frame.value_or(request.scene->render.first_frame);
    r.width = o.render_width;
    r.spp = o.spp.value_or(r.spp);
    r.threads = o.threads;
    return r;
}

std::string SceneFileName(const scene::Scene& scene) {
    return std::filesystem::path(scene.path).filename().string();
}

std::string OnObject(const FigureRequest& request) {
    return request.object >= 0
               ? fmt::format(" on \"{}\"", request.scene->objects[request.object].name)
               : std::string();
}

Figure BuildStrobe(const FigureRequest& request) {
    if (request.scene == nullptr) throw std::invalid_argument("the strobe figure needs a SCENE");
    const FigureOptions& o = request.options;
    StrobeSettings settings;
    settings.render = RenderRequest(request);
    settings.instants = o.instants;
    settings.span = o.span;
    settings.composite = o.composite;
    if (request.object >= 0) settings.object = request.object;
    const StrobeGeometry g = ComputeStrobe(*request.scene, settings);
    const std::string when =
        o.span ? fmt::format("t = {:.4g} to {:.4g} s", g.interval.open, g.interval.close)
               : fmt::format("frame {}", g.frame);
    const std::string what =
        request.object >= 0
            ? fmt::format("\"{}\" in {}", request.scene->objects[request.object].name,
                          SceneFileName(*request.scene))
            : SceneFileName(*request.scene);
    Figure figure = StrobeFigure(g, o.composite,
                                 fmt::format("What motion blur integrates: {}, {}", what, when));
    ApplySize(o, &figure);
    return figure;
}

Figure BuildMotion(const FigureRequest& request) {
    if (request.scene == nullptr) throw std::invalid_argument("the motion figure needs a SCENE");
    const FigureOptions& o = request.options;
    MotionSettings settings;
    settings.render = RenderRequest(request);
    settings.grid = o.grid;
    settings.arrow_scale = o.arrow_scale;
    if (request.object >= 0) settings.object = request.object;
    const MotionGeometry g = ComputeMotion(*request.scene, settings);
    Figure figure =
        MotionFigure(g, fmt::format("Motion vectors{} in frame {} of {}", OnObject(request),
                                    g.frame, SceneFileName(*request.scene)));
    ApplySize(o, &figure);
    return figure;
}

const FigureKind kKinds[] = {
    {"arclength", "marks at equal steps of u and of arc length s, and s against u",
     AlwaysNeedsObject, BuildArcLength, false},
    {"speed", "distance s(t) and speed v(t) against time, keys marked", AlwaysNeedsObject,
     BuildSpeed, false},
    {"slerp", "lerp, nlerp and slerp on the unit circle, their angular velocity, q versus -q",
     SlerpNeedsObject, BuildSlerp, false},
    {"euler", "an axis tip on the sphere: Euler angles versus quaternion slerp", AlwaysNeedsObject,
     BuildEuler, false},
    {"channels", "every animated channel against time, keys and tangents marked", AlwaysNeedsObject,
     BuildChannels, false},
    {"strobe", "rendered: K sharp instants as an onion skin beside the motion-blurred frame",
     NeverNeedsObject, BuildStrobe, true},
    {"motion", "rendered: a frame with its motion-vector AOV drawn as arrows", NeverNeedsObject,
     BuildMotion, true},
};

double ParseNumber(std::string_view text, std::string_view what) {
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value))
        throw std::invalid_argument(fmt::format("{} \"{}\": expected a number", what, text));
    return value;
}

}  // namespace

glm::dvec2 ParseSpan(std::string_view text) {
    const size_t colon = text.find(':');
    if (colon == std::string_view::npos)
        throw std::invalid_argument(
            fmt::format("--span \"{}\": expected START:END in seconds (e.g. 0.5:1.5)", text));
    const double start = ParseNumber(text.substr(0, colon), "--span start");
    const double end = ParseNumber(text.substr(colon + 1), "--span end");
    if (!(end > start))
        throw std::invalid_argument(
            fmt::format("--span \"{}\": expected START < END (seconds)", text));
    return {start, end};
}

StrobeComposite ParseComposite(std::string_view text) {
    if (text == "fade") return StrobeComposite::Fade;
    if (text == "average") return StrobeComposite::Average;
    throw std::invalid_argument(fmt::format("--composite \"{}\": expected fade or average", text));
}

std::span<const FigureKind> FigureKinds() {
    return kKinds;
}

const FigureKind* FindFigureKind(std::string_view name) {
    for (const FigureKind& kind : kKinds)
        if (kind.name == name) return &kind;
    return nullptr;
}

Plane ParsePlane(std::string_view text) {
    if (text == "xy" || text == "yx") return Plane::XY;
    if (text == "xz" || text == "zx") return Plane::XZ;
    if (text == "yz" || text == "zy") return Plane::YZ;
    throw std::invalid_argument(fmt::format("--plane \"{}\": expected xy, xz or yz", text));
}

glm::dvec3 ParseAxis(std::string_view text) {
    std::string_view rest = text;
    double sign = 1.0;
    if (!rest.empty() && (rest.front() == '+' || rest.front() == '-') && rest.size() == 2) {
        sign = rest.front() == '-' ? -1.0 : 1.0;
        rest.remove_prefix(1);
    }
    if (rest == "x") return {sign, 0.0, 0.0};
    if (rest == "y") return {0.0, sign, 0.0};
    if (rest == "z") return {0.0, 0.0, sign};
    std::vector<double> parts;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = text.find(',', start);
        const std::string_view part = text.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        parts.push_back(ParseNumber(part, "--axis component"));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (parts.size() != 3)
        throw std::invalid_argument(
            fmt::format("--axis \"{}\": expected x, y, z, -x, ... or three numbers a,b,c", text));
    const glm::dvec3 axis(parts[0], parts[1], parts[2]);
    if (!(glm::length(axis) > 0.0))
        throw std::invalid_argument(fmt::format("--axis \"{}\" has zero length", text));
    return glm::normalize(axis);
}

}  // namespace smear::figure
