#include "figure/slerp_figure.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace smear::figure {
namespace {

constexpr int kCurveSamples = 400;
constexpr double kDegrees = 180.0 / std::numbers::pi;
// Central-difference step in u: the rates vary on a scale of 1 in u, so the
// truncation error (~h²) is far below a plotted point.
constexpr double kRateStep = 1e-5;

anim::Quat FromVec4(const glm::dvec4& v) {
    return anim::Quat(v[0], v[1], v[2], v[3]);
}

anim::Quat Lerp(double u, const glm::dvec4& a, const glm::dvec4& b) {
    return FromVec4((1.0 - u) * a + u * b);
}

// The rotation a (possibly non-unit) quaternion applies: q v q̄ / |q|², so its
// direction on the sphere.
anim::Quat RotationOf(const anim::Quat& q) {
    return glm::normalize(q);
}

std::vector<glm::dvec2> Arc(double from, double to, int count) {
    std::vector<glm::dvec2> points;
    for (int i = 0; i <= count; ++i) {
        const double a = from + (to - from) * i / count;
        points.push_back({std::cos(a), std::sin(a)});
    }
    return points;
}

SlerpGeometry Compute(const anim::Quat& q0_in, const anim::Quat& q1_in, const glm::dvec4& e1,
                      const glm::dvec4& e2_hint, int steps) {
    if (steps < 1 || steps > 1000)
        throw std::invalid_argument(
            fmt::format("--marks {} out of range (expected 1 to 1000)", steps));
    SlerpGeometry g;
    g.steps = steps;
    g.q0 = glm::normalize(q0_in);
    g.q1 = glm::normalize(q1_in);
    g.q1_near = anim::AlignHemisphere(g.q1, g.q0);
    g.flipped = glm::dot(g.q1, g.q0) < 0.0;
    const glm::dvec4 a = ToVec4(g.q0);
    const glm::dvec4 b = ToVec4(g.q1_near);
    g.half_angle = 0.5 * anim::AngleBetween(g.q0, g.q1);
    // Below about 0.01 degrees of rotation the figure would show one dot.
    if (g.half_angle < 1e-4)
        throw std::invalid_argument("the two orientations are the same (nothing to interpolate)");
    // nlerp divides by |lerp(1/2)| = cos(half angle): undefined at 180 degrees.
    if (g.half_angle > 0.5 * std::numbers::pi - 1e-6)
        throw std::invalid_argument(
            "the two orientations are 180 degrees apart: lerp passes through zero and nlerp is "
            "undefined halfway (choose orientations less than 180 degrees apart)");
    g.e1 = e1;
    g.e2 = e2_hint;
    if (glm::length(g.e2) == 0.0) {
        const glm::dvec4 rest = b - glm::dot(b, e1) * e1;
        g.e2 = glm::normalize(rest);
    }
    g.p0 = PlaneCoordinates(g, g.q0);
    g.p1 = PlaneCoordinates(g, g.q1);
    g.p1_near = PlaneCoordinates(g, g.q1_near);

    for (int i = 0; i <= steps; ++i) {
        const double u = static_cast<double>(i) / steps;
        const anim::Quat lerp = Lerp(u, a, b);
        g.lerp_marks.push_back(PlaneCoordinates(g, lerp));
        g.nlerp_marks.push_back(PlaneCoordinates(g, glm::normalize(lerp)));
        g.slerp_marks.push_back(PlaneCoordinates(g, anim::Slerp(u, g.q0, g.q1)));
    }
    // The rotation rate of an interpolation at u, in degrees per unit u:
    // central differences inside, second-order one-sided ones at the ends
    // (f'(0) = (4 f(h) - f(2h)) / 2h with f the angle turned from u).
    auto rate = [](auto&& q, double u) {
        const double h = kRateStep;
        if (u - h < 0.0 || u + h > 1.0) {
            const double d = u - h < 0.0 ? h : -h;
            const double f1 = anim::AngleBetween(q(u), q(u + d));
            const double f2 = anim::AngleBetween(q(u), q(u + 2.0 * d));
            return (4.0 * f1 - f2) / (2.0 * h) * kDegrees;
        }
        return anim::AngleBetween(q(u - h), q(u + h)) / (2.0 * h) * kDegrees;
    };
    auto nlerp_at = [&](double u) { return RotationOf(Lerp(u, a, b)); };
    auto slerp_at = [&](double u) { return anim::Slerp(u, g.q0, g.q1); };
    for (int i = 0; i <= kCurveSamples; ++i) {
        const double u = static_cast<double>(i) / kCurveSamples;
        const double nlerp_rate = rate(nlerp_at, u);
        const double slerp_rate = rate(slerp_at, u);
        g.lerp_rate.push_back({u, nlerp_rate});
        g.nlerp_rate.push_back({u, nlerp_rate});
        g.slerp_rate.push_back({u, slerp_rate});
        const anim::Quat lerp = Lerp(u, a, b);
        g.lerp_norm.push_back({u, glm::length(lerp)});
        g.nlerp_norm.push_back({u, glm::length(glm::normalize(lerp))});
        g.slerp_norm.push_back({u, glm::length(anim::Slerp(u, g.q0, g.q1))});
    }
    const double start = std::atan2(g.p0.y, g.p0.x);
    double end = std::atan2(g.p1_near.y, g.p1_near.x);
    // The short arc turns by the half angle, one way or the other.
    if (std::remainder(end - start, 2.0 * std::numbers::pi) > 0.0) {
        end = start + g.half_angle;
        g.short_arc = Arc(start, end, 120);
        g.long_arc = Arc(start, start - (std::numbers::pi - g.half_angle), 240);
    } else {
        end = start - g.half_angle;
        g.short_arc = Arc(start, end, 120);
        g.long_arc = Arc(start, start + (std::numbers::pi - g.half_angle), 240);
    }
    return g;
}

Polyline Circle(Color color, double width) {
    return {Arc(0.0, 2.0 * std::numbers::pi, 240), color, width, Dash::Solid, true, ""};
}

TextLabel Outside(glm::dvec2 at, std::string text, Color color, double distance = 10.0) {
    TextLabel label;
    label.at = at;
    const glm::dvec2 n = glm::length(at) > 0.0 ? glm::normalize(at) : glm::dvec2(0.0, 1.0);
    label.offset = distance * n;
    label.text = std::move(text);
    label.h = n.x > 0.35 ? HAlign::Left : n.x < -0.35 ? HAlign::Right : HAlign::Center;
    label.v = n.y > 0.35 ? VAlign::Bottom : n.y < -0.35 ? VAlign::Top : VAlign::Middle;
    label.size = 11.0;
    label.color = color;
    return label;
}

Polyline Axes() {
    return {{{-1.15, 0.0}, {1.15, 0.0}}, palette::kLightGrey, 0.8, Dash::Solid, false, ""};
}

}  // namespace

glm::dvec4 ToVec4(const anim::Quat& q) {
    return {q.w, q.x, q.y, q.z};
}

glm::dvec2 PlaneCoordinates(const SlerpGeometry& g, const anim::Quat& q) {
    const glm::dvec4 v = ToVec4(q);
    return {glm::dot(v, g.e1), glm::dot(v, g.e2)};
}

SlerpGeometry ComputeSlerpGeometry(const anim::Quat& q0, const anim::Quat& q1, int steps) {
    const anim::Quat n0 = glm::normalize(q0);
    return Compute(q0, q1, ToVec4(n0), glm::dvec4(0.0), steps);
}

SlerpGeometry SlerpGeometryFromAngles(double from_radians, double to_radians, int steps) {
    const glm::dvec3 axis(0.0, 1.0, 0.0);
    return Compute(anim::QuatFromAxisAngle(axis, from_radians),
                   anim::QuatFromAxisAngle(axis, to_radians), glm::dvec4(1.0, 0.0, 0.0, 0.0),
                   glm::dvec4(0.0, axis.x, axis.y, axis.z), steps);
}

Figure SlerpFigure(const SlerpGeometry& g, const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 960.0;
    figure.height = 760.0;
    figure.columns = 2;
    const double rotation_deg = 2.0 * g.half_angle * kDegrees;
    const std::string q1_name = g.flipped ? "−q₁" : "q₁";

    Panel circle;
    circle.title = "Between q₀ and " + q1_name + " in their plane";
    circle.frame = false;
    circle.equal_aspect = true;
    circle.lines.push_back(Axes());
    circle.lines.push_back(
        {{{0.0, -1.15}, {0.0, 1.15}}, palette::kLightGrey, 0.8, Dash::Solid, false, ""});
    circle.lines.push_back(Circle(palette::kGrey, 1.0));
    for (const glm::dvec2& p : g.nlerp_marks)
        circle.lines.push_back({{{0.0, 0.0}, p}, palette::kLightGrey, 0.7, Dash::Solid, false, ""});
    circle.lines.push_back(
        {{g.p0, g.p1_near}, palette::kOrange, 1.2, Dash::Dashed, false, "lerp: the chord"});
    circle.marks.push_back({g.lerp_marks, MarkShape::Circle, palette::kOrange, 6.0, false,
                            "lerp (inside the circle)", "lerp-marks"});
    circle.marks.push_back({g.nlerp_marks, MarkShape::Square, palette::kGreen, 9.0, false,
                            "nlerp: lerp pushed out to the circle", "nlerp-marks"});
    circle.marks.push_back(
        {g.slerp_marks, MarkShape::Circle, palette::kBlue, 5.5, true,
         fmt::format("slerp: equal angles ({:.3g}° of rotation each)", rotation_deg / g.steps),
         "slerp-marks"});
    circle.labels.push_back(Outside(g.p0, "q₀", palette::kBlack));
    circle.labels.push_back(Outside(g.p1_near, q1_name, palette::kBlack));
    figure.panels.push_back(circle);

    Panel rate;
    rate.title = "Angular velocity of the rotation";
    rate.x.label = "u";
    rate.y.label = "degrees per unit u";
    rate.x.range = glm::dvec2(0.0, 1.0);
    double top = 0.0;
    for (const glm::dvec2& p : g.nlerp_rate) top = std::max(top, p.y);
    rate.y.range = glm::dvec2(0.0, 1.1 * top);
    rate.grid = true;
    rate.lines.push_back({g.nlerp_rate, palette::kGreen, 2.2, Dash::Solid, false, "nlerp"});
    rate.lines.push_back(
        {g.lerp_rate, palette::kOrange, 1.5, Dash::Dashed, false, "lerp (turns as nlerp)"});
    rate.lines.push_back({g.slerp_rate, palette::kBlue, 2.2, Dash::Solid, false,
                          fmt::format("slerp: constant {:.4g}°", rotation_deg)});
    figure.panels.push_back(rate);

    Panel norm;
    norm.title = "Length |q(u)| (a rotation needs 1)";
    norm.x.label = "u";
    norm.y.label = "|q(u)|";
    norm.x.range = glm::dvec2(0.0, 1.0);
    norm.y.range = glm::dvec2(0.0, 1.05);
    norm.grid = true;
    norm.lines.push_back({g.lerp_norm, palette::kOrange, 2.0, Dash::Dashed, false, "lerp"});
    norm.lines.push_back({g.nlerp_norm, palette::kGreen, 2.2, Dash::Solid, false, "nlerp"});
    norm.lines.push_back({g.slerp_norm, palette::kBlue, 1.5, Dash::Dashed, false, "slerp"});
    figure.panels.push_back(norm);

    Panel arcs;
    arcs.title = "q and −q are one orientation: slerp takes the short arc";
    arcs.frame = false;
    arcs.equal_aspect = true;
    arcs.lines.push_back(Axes());
    arcs.lines.push_back(Circle(palette::kLightGrey, 1.0));
    arcs.lines.push_back({{g.p1_near, -g.p1_near}, palette::kGrey, 0.8, Dash::Dotted, false, ""});
    arcs.lines.push_back({g.short_arc, palette::kBlue, 3.0, Dash::Solid, false,
                          fmt::format("slerp's arc: rotates {:.4g}°", rotation_deg)});
    arcs.lines.push_back(
        {g.long_arc, palette::kRed, 2.0, Dash::Dashed, false,
         fmt::format("the other arc: {:.4g}° the other way", 360.0 - rotation_deg)});
    arcs.marks.push_back({{g.p0}, MarkShape::Circle, palette::kBlack, 7.0, true, "", "q0"});
    arcs.marks.push_back(
        {{g.p1_near, -g.p1_near}, MarkShape::Circle, palette::kBlack, 7.0, false, "", "q1-pair"});
    arcs.labels.push_back(Outside(g.p0, "q₀", palette::kBlack));
    arcs.labels.push_back(Outside(g.p1_near, g.flipped ? "−q₁" : "q₁", palette::kBlue));
    arcs.labels.push_back(Outside(-g.p1_near, g.flipped ? "q₁ (as keyed)" : "−q₁", palette::kRed));
    figure.panels.push_back(arcs);
    return figure;
}

}  // namespace smear::figure
