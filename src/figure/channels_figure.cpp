#include "figure/channels_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "anim/arclength.h"
#include "figure/speed_figure.h"

namespace smear::figure {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

bool Varies(const std::vector<glm::dvec2>& samples) {
    double lo = samples.front().y, hi = lo;
    for (const glm::dvec2& p : samples) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
    }
    // Relative to the channel's magnitude: a constant written in a file and
    // interpolated keeps to the last few bits.
    return hi - lo > 1e-9 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)));
}

double Interpolate(const std::vector<glm::dvec2>& samples, double t) {
    if (t <= samples.front().x) return samples.front().y;
    if (t >= samples.back().x) return samples.back().y;
    const auto it = std::lower_bound(samples.begin(), samples.end(), t,
                                     [](const glm::dvec2& p, double v) { return p.x < v; });
    const glm::dvec2 b = *it;
    const glm::dvec2 a = *(it - 1);
    return b.x == a.x ? b.y : a.y + (b.y - a.y) * (t - a.x) / (b.x - a.x);
}

}  // namespace

std::vector<ChannelCurve> ComputeChannels(const anim::Track& track, int samples) {
    const std::vector<anim::TrackKey>& keys = track.keys();
    if (keys.size() < 2)
        throw std::invalid_argument("the object has fewer than two keys, so nothing is animated");
    const double t0 = keys.front().time;
    const double t1 = keys.back().time;
    const anim::TrackSettings& settings = track.settings();
    const bool by_keys = settings.timing == anim::TimingMode::Keys;

    // When the object passes each key: the key's time, or under arc-length
    // timing the time it has covered the key's share of the path.
    std::vector<double> pass_times;
    std::optional<anim::ArcLength> arc;
    if (track.path() != nullptr) arc.emplace(*track.path());
    for (size_t i = 0; i < keys.size(); ++i)
        pass_times.push_back(by_keys || !arc ? keys[i].time
                                             : TimeAtDistance(track, arc->LengthAt(double(i))));

    std::vector<double> times;
    for (int i = 0; i <= samples; ++i) times.push_back(t0 + (t1 - t0) * i / samples);
    // Key times exactly, so a kink at a key is drawn at the key.
    for (double t : pass_times) times.push_back(t);
    for (const anim::TrackKey& key : keys) times.push_back(key.time);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());

    std::vector<anim::Transform> transforms;
    for (double t : times) transforms.push_back(track.Evaluate(t));

    std::vector<ChannelCurve> all;
    const char* axis_names[] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c) {
        ChannelCurve curve{axis_names[c], "m", {}, {}, {}};
        for (size_t i = 0; i < times.size(); ++i)
            curve.samples.push_back({times[i], transforms[i].translation[c]});
        for (size_t k = 0; k < keys.size(); ++k)
            curve.keys.push_back({pass_times[k], keys[k].position[c]});
        all.push_back(std::move(curve));
    }

    // The angle turned so far: unlike Euler angles or the angle from the first
    // key it neither wraps nor folds, and its slope is the angular speed.
    {
        ChannelCurve curve{"angle turned", "°", {}, {}, {}};
        double turned = 0.0;
        for (size_t i = 0; i < times.size(); ++i) {
            if (i > 0)
                turned += anim::AngleBetween(transforms[i - 1].rotation, transforms[i].rotation) *
                          kDegrees;
            curve.samples.push_back({times[i], turned});
        }
        for (const anim::TrackKey& key : keys)
            curve.keys.push_back({key.time, Interpolate(curve.samples, key.time)});
        all.push_back(std::move(curve));
    }

    const bool scale_by_time = settings.scale_driver == anim::ChannelDriver::Time;
    bool uniform = true;
    for (const anim::Transform& t : transforms)
        uniform = uniform && t.scale.x == t.scale.y && t.scale.x == t.scale.z;
    for (int c = 0; c < (uniform ? 1 : 3); ++c) {
        ChannelCurve curve{
            uniform ? std::string("scale") : std::string("scale ") + axis_names[c], "", {}, {}, {}};
        for (size_t i = 0; i < times.size(); ++i)
            curve.samples.push_back({times[i], transforms[i].scale[c]});
        for (size_t k = 0; k < keys.size(); ++k)
            curve.keys.push_back({scale_by_time ? keys[k].time : pass_times[k], keys[k].scale[c]});
        all.push_back(std::move(curve));
    }

    // Hermite tangents of the position channels, per unit time: dP/dU times
    // dU/dt on each side of the key.
    const anim::PathCurve* path = track.path();
    if (path != nullptr &&
        (path->kind() == anim::PathKind::Tcb || path->kind() == anim::PathKind::Bezier)) {
        const int segments = path->SegmentCount();
        const double span = t1 - t0;
        for (int c = 0; c < 3; ++c) {
            for (int k = 0; k <= segments; ++k) {
                TangentHandle h;
                h.key = all[c].keys[k];
                double reach = span;
                auto rate = [&](const glm::dvec3& m, int segment) -> std::optional<double> {
                    const double dt = pass_times[segment + 1] - pass_times[segment];
                    reach = std::min(reach, 0.25 * dt);
                    if (by_keys) return m[c] / dt;
                    const double speed_along = glm::length(m);
                    if (speed_along <= 0.0) return std::nullopt;
                    const double tau = std::clamp((h.key.x - t0) / span, 0.0, 1.0);
                    const double v =
                        arc->TotalLength() / span * anim::SpeedFraction(settings.speed, tau);
                    return m[c] / speed_along * v;
                };
                if (k > 0) h.slope_in = rate(path->segment(k - 1).m1, k - 1);
                if (k < segments) h.slope_out = rate(path->segment(k).m0, k);
                h.reach = reach;
                all[c].tangents.push_back(h);
            }
        }
    }

    std::vector<ChannelCurve> animated;
    for (ChannelCurve& curve : all)
        if (Varies(curve.samples)) animated.push_back(std::move(curve));
    return animated;
}

Figure ChannelsFigure(const std::vector<ChannelCurve>& channels, const std::string& title) {
    if (channels.empty()) throw std::invalid_argument("no channel of the object changes");
    Figure figure;
    figure.title = title;
    const int count = static_cast<int>(channels.size());
    figure.columns = count <= 3 ? count : (count <= 4 ? 2 : 3);
    const int rows = (count + figure.columns - 1) / figure.columns;
    figure.width = 1020.0;
    figure.height = 60.0 + 300.0 * rows;
    const Color colors[] = {palette::kRed,    palette::kGreen, palette::kBlue, palette::kPurple,
                            palette::kOrange, palette::kBrown, palette::kGrey};
    for (int i = 0; i < count; ++i) {
        const ChannelCurve& ch = channels[i];
        Panel panel;
        panel.title = ch.name;
        panel.x.label = "time t (s)";
        panel.y.label = ch.unit.empty() ? ch.name : fmt::format("{} ({})", ch.name, ch.unit);
        panel.grid = true;
        const Color color = colors[i % 7];
        panel.lines.push_back({ch.samples, color, 2.0, Dash::Solid, false, ""});
        for (const TangentHandle& h : ch.tangents) {
            if (h.slope_in)
                panel.lines.push_back({{h.key - h.reach * glm::dvec2(1.0, *h.slope_in), h.key},
                                       palette::kBlack,
                                       1.4,
                                       Dash::Solid,
                                       false,
                                       "tangent in"});
            if (h.slope_out)
                panel.lines.push_back({{h.key, h.key + h.reach * glm::dvec2(1.0, *h.slope_out)},
                                       palette::kGrey,
                                       1.4,
                                       Dash::Dashed,
                                       false,
                                       "tangent out"});
        }
        panel.marks.push_back(
            {ch.keys, MarkShape::Diamond, palette::kBlack, 8.0, true, "keys", "keys:" + ch.name});
        figure.panels.push_back(panel);
    }
    return figure;
}

}  // namespace smear::figure
