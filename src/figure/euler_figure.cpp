#include "figure/euler_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace smear::figure {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

int SegmentAt(const std::vector<anim::TrackKey>& keys, double time) {
    const auto it = std::upper_bound(keys.begin(), keys.end(), time,
                                     [](double t, const anim::TrackKey& k) { return t < k.time; });
    const int after = static_cast<int>(it - keys.begin());
    return std::clamp(after - 1, 0, static_cast<int>(keys.size()) - 2);
}

double LocalU(const std::vector<anim::TrackKey>& keys, int segment, double time) {
    return std::clamp((time - keys[segment].time) / (keys[segment + 1].time - keys[segment].time),
                      0.0, 1.0);
}

double PathLength(const std::vector<glm::dvec3>& path) {
    double length = 0.0;
    for (size_t i = 1; i < path.size(); ++i) length += glm::length(path[i] - path[i - 1]);
    return length;
}

// Splits a path on the sphere into runs on the front and the back hemisphere.
void AddSpherePath(Panel* panel, const std::vector<glm::dvec3>& path, const OrthoView& view,
                   Color color, double width, const std::string& legend) {
    std::vector<glm::dvec2> run;
    bool front = path.empty() || view.Front(path.front());
    bool labelled = false;
    auto flush = [&]() {
        if (run.size() >= 2) {
            panel->lines.push_back({run, color, front ? width : 0.7 * width,
                                    front ? Dash::Solid : Dash::Dotted, false,
                                    front && !labelled ? legend : ""});
            if (front) labelled = true;
        }
        run.clear();
    };
    for (const glm::dvec3& p : path) {
        const bool f = view.Front(p);
        if (f != front) {
            run.push_back(view.Project(p));  // joins the runs at the rim
            flush();
            front = f;
        }
        run.push_back(view.Project(p));
    }
    flush();
    if (!labelled && !panel->lines.empty() && panel->lines.back().color == color)
        panel->lines.back().legend = legend + " (behind)";
}

std::vector<glm::dvec2> GreatCircle(const glm::dvec3& normal, const OrthoView& view,
                                    bool front_half) {
    const glm::dvec3 n = glm::normalize(normal);
    const glm::dvec3 a = glm::normalize(
        glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 b = glm::cross(n, a);
    std::vector<glm::dvec2> points;
    for (int i = 0; i <= 360; ++i) {
        const double angle = 2.0 * std::numbers::pi * i / 360;
        const glm::dvec3 p = std::cos(angle) * a + std::sin(angle) * b;
        if (view.Front(p) == front_half) points.push_back(view.Project(p));
    }
    return points;
}

}  // namespace

glm::dvec3 KeyEulerAngles(const anim::TrackKey& key) {
    if (key.euler_radians) return *key.euler_radians;
    return anim::ToEuler(key.rotation, key.euler_order);
}

anim::Quat EulerInterpolated(const std::vector<anim::TrackKey>& keys, double time) {
    const int s = SegmentAt(keys, time);
    const double u = LocalU(keys, s, time);
    const glm::dvec3 angles = glm::mix(KeyEulerAngles(keys[s]), KeyEulerAngles(keys[s + 1]), u);
    return anim::QuatFromEuler(angles, keys[s].euler_order);
}

anim::Quat SlerpInterpolated(const std::vector<anim::TrackKey>& keys, double time) {
    const int s = SegmentAt(keys, time);
    return anim::Slerp(LocalU(keys, s, time), keys[s].rotation, keys[s + 1].rotation);
}

EulerGeometry ComputeEulerGeometry(const anim::Track& track, const std::optional<glm::dvec3>& axis,
                                   int steps, int samples_per_segment) {
    const std::vector<anim::TrackKey>& keys = track.keys();
    if (keys.size() < 2)
        throw std::invalid_argument("the object has fewer than two keys, so it does not turn");
    if (steps < 1 || steps > 1000)
        throw std::invalid_argument(
            fmt::format("--marks {} out of range (expected 1 to 1000)", steps));
    EulerGeometry g;
    const int segments = static_cast<int>(keys.size()) - 1;
    for (int s = 0; s < segments; ++s)
        for (int i = (s == 0 ? 0 : 1); i <= samples_per_segment; ++i)
            g.times.push_back(keys[s].time +
                              (keys[s + 1].time - keys[s].time) * i / samples_per_segment);

    auto trace = [&](const glm::dvec3& a, auto interpolate) {
        std::vector<glm::dvec3> path;
        for (double t : g.times) path.push_back(anim::Rotate(interpolate(keys, t), a));
        return path;
    };
    if (axis) {
        if (!(glm::length(*axis) > 0.0)) throw std::invalid_argument("--axis must be non-zero");
        g.axis = glm::normalize(*axis);
    } else {
        double best = -1.0;
        for (const glm::dvec3& a :
             {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}) {
            const double travel =
                PathLength(trace(a, EulerInterpolated)) + PathLength(trace(a, SlerpInterpolated));
            // Strictly greater: +Y wins ties against +Z, +X against both.
            if (travel > best + 1e-12) {
                best = travel;
                g.axis = a;
            }
        }
    }
    g.euler_path = trace(g.axis, EulerInterpolated);
    g.quaternion_path = trace(g.axis, SlerpInterpolated);
    for (const anim::TrackKey& key : keys) g.key_tips.push_back(anim::Rotate(key.rotation, g.axis));
    for (int s = 0; s < segments; ++s)
        for (int i = 1; i < steps; ++i) {
            const double t = keys[s].time + (keys[s + 1].time - keys[s].time) * i / steps;
            g.euler_ticks.push_back(anim::Rotate(EulerInterpolated(keys, t), g.axis));
            g.quaternion_ticks.push_back(anim::Rotate(SlerpInterpolated(keys, t), g.axis));
        }

    // Look from the middle of everything drawn, tipped up a little so the
    // sphere reads as a sphere; from the side when the paths circle around.
    glm::dvec3 centre(0.0);
    for (const glm::dvec3& p : g.euler_path) centre += p;
    for (const glm::dvec3& p : g.quaternion_path) centre += p;
    centre /= static_cast<double>(g.euler_path.size() + g.quaternion_path.size());
    glm::dvec3 toward = glm::length(centre) > 0.2 ? glm::normalize(centre)
                                                  : glm::normalize(glm::dvec3(1.0, 0.6, 1.3));
    toward = glm::normalize(toward + glm::dvec3(0.0, 0.35, 0.0));
    g.view = ViewFrom(toward);

    // Angular speed by differences between neighbouring samples within a
    // segment (never across a key, where the speed may jump).
    for (int s = 0; s < segments; ++s) {
        const double dt = (keys[s + 1].time - keys[s].time) / samples_per_segment;
        for (int i = 0; i < samples_per_segment; ++i) {
            const double ta = keys[s].time + dt * i;
            const double tb = ta + dt;
            const double mid = 0.5 * (ta + tb);
            g.euler_speed.push_back(
                {mid, anim::AngleBetween(EulerInterpolated(keys, ta), EulerInterpolated(keys, tb)) /
                          dt * kDegrees});
            g.quaternion_speed.push_back(
                {mid, anim::AngleBetween(SlerpInterpolated(keys, ta), SlerpInterpolated(keys, tb)) /
                          dt * kDegrees});
        }
    }
    return g;
}

Figure EulerFigure(const EulerGeometry& g, const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 1000.0;
    figure.height = 480.0;
    figure.columns = 2;

    Panel sphere;
    sphere.title = fmt::format("Tip of the body axis ({:.2g}, {:.2g}, {:.2g}) on the unit sphere",
                               g.axis.x, g.axis.y, g.axis.z);
    sphere.frame = false;
    sphere.equal_aspect = true;
    std::vector<glm::dvec2> outline;
    for (int i = 0; i <= 360; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 360;
        outline.push_back({std::cos(a), std::sin(a)});
    }
    sphere.lines.push_back({outline, palette::kGrey, 1.2, Dash::Solid, true, ""});
    // Equator and two meridians, front halves only, to give the sphere depth.
    for (const glm::dvec3& n : {glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1)}) {
        std::vector<glm::dvec2> front = GreatCircle(n, g.view, true);
        sphere.lines.push_back({front, palette::kLightGrey, 0.8, Dash::Solid, false, ""});
    }
    // World axes from the centre, labelled at their tips.
    const char* names[] = {"+X", "+Y", "+Z"};
    for (int a = 0; a < 3; ++a) {
        glm::dvec3 dir(0.0);
        dir[a] = 1.0;
        sphere.lines.push_back({{{0.0, 0.0}, g.view.Project(dir)},
                                palette::kLightGrey,
                                0.8,
                                g.view.Front(dir) ? Dash::Solid : Dash::Dotted,
                                false,
                                ""});
        TextLabel label;
        label.at = g.view.Project(dir);
        label.text = names[a];
        label.color = palette::kGrey;
        label.offset = {3.0, 3.0};
        label.h = HAlign::Left;
        label.v = VAlign::Bottom;
        sphere.labels.push_back(label);
    }
    AddSpherePath(&sphere, g.euler_path, g.view, palette::kRed, 2.2, "Euler angles interpolated");
    AddSpherePath(&sphere, g.quaternion_path, g.view, palette::kBlue, 2.2, "quaternion slerp");
    auto project_all = [&](const std::vector<glm::dvec3>& points) {
        std::vector<glm::dvec2> out;
        for (const glm::dvec3& p : points) out.push_back(g.view.Project(p));
        return out;
    };
    sphere.marks.push_back({project_all(g.euler_ticks), MarkShape::Circle, palette::kRed, 4.5, true,
                            "", "euler-ticks"});
    sphere.marks.push_back({project_all(g.quaternion_ticks), MarkShape::Circle, palette::kBlue, 4.5,
                            true, "equal time steps", "quaternion-ticks"});
    sphere.marks.push_back(
        {project_all(g.key_tips), MarkShape::Diamond, palette::kBlack, 9.0, true, "keys", "keys"});
    for (size_t i = 0; i < g.key_tips.size(); ++i) {
        TextLabel label;
        label.at = g.view.Project(g.key_tips[i]);
        label.text = fmt::format("key {}", i);
        label.offset = {7.0, -7.0};
        label.h = HAlign::Left;
        label.v = VAlign::Top;
        sphere.labels.push_back(label);
    }
    figure.panels.push_back(sphere);

    Panel speed;
    speed.title = "Angular speed";
    speed.x.label = "time t (s)";
    speed.y.label = "degrees per second";
    speed.grid = true;
    double top = 0.0;
    for (const glm::dvec2& p : g.euler_speed) top = std::max(top, p.y);
    for (const glm::dvec2& p : g.quaternion_speed) top = std::max(top, p.y);
    // Headroom so the fastest line does not run along the frame.
    speed.y.range = glm::dvec2(0.0, std::max(1.08 * top, 1e-9));
    speed.lines.push_back(
        {g.euler_speed, palette::kRed, 2.0, Dash::Solid, false, "Euler angles interpolated"});
    speed.lines.push_back(
        {g.quaternion_speed, palette::kBlue, 2.0, Dash::Solid, false, "quaternion slerp"});
    figure.panels.push_back(speed);
    return figure;
}

}  // namespace smear::figure
