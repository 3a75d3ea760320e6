#include "figure/speed_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anim/arclength.h"

namespace smear::figure {
namespace {

// Speed at `time` from the track's own pieces: |dP/dU| dU/dt for key timing,
// L/T times the profile's relative speed for arc-length timing. `segment`
// picks the side of a key the speed is taken on.
double SpeedAt(const anim::Track& track, const anim::ArcLength& arc, double time, int segment) {
    const anim::PathCurve& curve = *track.path();
    const std::vector<anim::TrackKey>& keys = track.keys();
    const anim::TrackSettings& settings = track.settings();
    if (settings.timing == anim::TimingMode::ArcLength) {
        const double span = keys.back().time - keys.front().time;
        const double tau = std::clamp((time - keys.front().time) / span, 0.0, 1.0);
        return arc.TotalLength() / span * anim::SpeedFraction(settings.speed, tau);
    }
    const double dt = keys[segment + 1].time - keys[segment].time;
    const double local = std::clamp((time - keys[segment].time) / dt, 0.0, 1.0);
    // At local = 1 the curve's own Derivative would answer for the next
    // segment; the largest parameter below the key stays on this one.
    double U = segment + local;
    if (local >= 1.0) U = std::nextafter(U, -1.0);
    return glm::length(curve.Derivative(U)) / dt;
}

}  // namespace

double TimeAtDistance(const anim::Track& track, double distance) {
    double lo = track.StartTime();
    double hi = track.EndTime();
    // 200 halvings reach the resolution of a double from any span.
    for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if (track.DistanceAt(mid) < distance)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

SpeedGeometry ComputeSpeedGeometry(const anim::Track& track, int samples_per_segment) {
    if (track.path() == nullptr || track.keys().size() < 2)
        throw std::invalid_argument("the object has fewer than two keys, so it does not move");
    const anim::PathCurve& curve = *track.path();
    const anim::ArcLength arc(curve);
    const std::vector<anim::TrackKey>& keys = track.keys();
    SpeedGeometry g;
    g.start_time = keys.front().time;
    g.end_time = keys.back().time;
    g.length = arc.TotalLength();
    const int segments = static_cast<int>(keys.size()) - 1;
    const bool by_keys = track.settings().timing == anim::TimingMode::Keys;

    for (size_t i = 0; i < keys.size(); ++i) {
        const double t =
            by_keys ? keys[i].time : TimeAtDistance(track, arc.LengthAt(static_cast<double>(i)));
        g.key_times.push_back(t);
        g.distance_keys.push_back({t, track.DistanceAt(t)});
    }

    const int total = samples_per_segment * segments;
    for (int i = 0; i <= total; ++i) {
        const double t = g.start_time + (g.end_time - g.start_time) * i / total;
        g.distance.push_back({t, track.DistanceAt(t)});
    }

    if (by_keys) {
        for (int s = 0; s < segments; ++s) {
            std::vector<glm::dvec2> piece;
            for (int i = 0; i <= samples_per_segment; ++i) {
                const double t =
                    keys[s].time + (keys[s + 1].time - keys[s].time) * i / samples_per_segment;
                piece.push_back({t, SpeedAt(track, arc, t, s)});
            }
            g.speed.push_back(std::move(piece));
        }
        for (int k = 0; k <= segments; ++k) {
            // Both sides where they differ, so a jump in speed shows at its key.
            if (k > 0) g.speed_keys.push_back(g.speed[k - 1].back());
            if (k < segments &&
                (k == 0 || std::abs(g.speed[k].front().y - g.speed[k - 1].back().y) >
                               1e-9 * std::max(1.0, std::abs(g.speed[k].front().y))))
                g.speed_keys.push_back(g.speed[k].front());
        }
    } else {
        std::vector<glm::dvec2> piece;
        for (int i = 0; i <= total; ++i) {
            const double t = g.start_time + (g.end_time - g.start_time) * i / total;
            piece.push_back({t, SpeedAt(track, arc, t, 0)});
        }
        g.speed.push_back(std::move(piece));
        for (double t : g.key_times) g.speed_keys.push_back({t, SpeedAt(track, arc, t, 0)});
    }
    return g;
}

Figure SpeedFigure(const SpeedGeometry& g, const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 960.0;
    figure.height = 400.0;
    figure.columns = 2;

    Panel distance;
    distance.title = fmt::format("Distance along the path (L = {:.3g} m)", g.length);
    distance.x.label = "time t (s)";
    distance.y.label = "distance s (m)";
    distance.grid = true;
    distance.y.range = glm::dvec2(0.0, g.length);
    for (double t : g.key_times)
        distance.lines.push_back(
            {{{t, 0.0}, {t, g.length}}, palette::kLightGrey, 1.0, Dash::Dashed, false, ""});
    distance.lines.push_back({g.distance, palette::kBlue, 2.0, Dash::Solid, false, "s(t)"});
    distance.marks.push_back(
        {g.distance_keys, MarkShape::Diamond, palette::kRed, 9.0, true, "keys", "distance-keys"});
    for (size_t i = 0; i < g.distance_keys.size(); ++i) {
        TextLabel label;
        label.at = g.distance_keys[i];
        label.offset = {-6.0, 6.0};
        label.text = fmt::format("key {}", i);
        label.h = HAlign::Right;
        label.v = VAlign::Bottom;
        label.color = palette::kRed;
        distance.labels.push_back(label);
    }
    figure.panels.push_back(distance);

    Panel speed;
    speed.title = "Speed";
    speed.x.label = "time t (s)";
    speed.y.label = "speed v (m/s)";
    speed.grid = true;
    double top = 0.0;
    for (const auto& piece : g.speed)
        for (const glm::dvec2& p : piece) top = std::max(top, p.y);
    // Headroom so the top speed does not run along the frame.
    speed.y.range = glm::dvec2(0.0, std::max(1.05 * top, 1e-9));
    for (double t : g.key_times)
        speed.lines.push_back(
            {{{t, 0.0}, {t, top}}, palette::kLightGrey, 1.0, Dash::Dashed, false, ""});
    for (size_t i = 0; i < g.speed.size(); ++i)
        speed.lines.push_back(
            {g.speed[i], palette::kGreen, 2.0, Dash::Solid, false, "v(t) = ds/dt"});
    speed.lines.push_back({{{g.start_time, g.length / (g.end_time - g.start_time)},
                            {g.end_time, g.length / (g.end_time - g.start_time)}},
                           palette::kGrey,
                           1.0,
                           Dash::Dashed,
                           false,
                           "mean speed"});
    speed.marks.push_back(
        {g.speed_keys, MarkShape::Diamond, palette::kRed, 9.0, true, "keys", "speed-keys"});
    figure.panels.push_back(speed);
    return figure;
}

}  // namespace smear::figure
