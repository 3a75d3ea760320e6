#include "figure/arclength_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "anim/arclength.h"

namespace smear::figure {
namespace {

// Dense enough that the polyline's chords are within a fraction of a point of
// the cubic on a 300 pt panel.
constexpr int kSamplesPerSegment = 120;

int LabelStride(int steps) {
    return std::max(1, (steps + 9) / 10);
}

std::vector<glm::dvec2> ProjectAll(const std::vector<glm::dvec3>& points, Plane plane) {
    std::vector<glm::dvec2> out;
    out.reserve(points.size());
    for (const glm::dvec3& p : points) out.push_back(Project(p, plane));
    return out;
}

std::string AxisName(Plane plane, int which) {
    const char names[] = {'x', 'y', 'z'};
    return fmt::format("{} (m)", names[PlaneAxes(plane)[which]]);
}

}  // namespace

std::string FractionLabel(int i, int steps, const std::string& variable, const std::string& one) {
    if (i == 0) return variable + " = 0";
    if (i == steps) return variable + " = " + one;
    const int d = std::gcd(i, steps);
    // Tenths stay tenths (the textbook writes 5/10, not 1/2) so marks read as a sequence.
    if (steps == 10) return fmt::format("{}/{}", i, steps);
    return fmt::format("{}/{}", i / d, steps / d);
}

ArcLengthGeometry ComputeArcLengthGeometry(const anim::PathCurve& curve, int steps,
                                           std::optional<Plane> plane) {
    if (steps < 1 || steps > 1000)
        throw std::invalid_argument(
            fmt::format("--marks {} out of range (expected 1 to 1000)", steps));
    if (curve.SegmentCount() < 1)
        throw std::invalid_argument("the path has a single key, so no length to mark");
    const anim::ArcLength arc(curve);
    ArcLengthGeometry g;
    g.steps = steps;
    g.length = arc.TotalLength();
    if (!(g.length > 0.0))
        throw std::invalid_argument("the path has zero length (every key at one place)");

    const double end = curve.ParameterEnd();
    const int samples = kSamplesPerSegment * curve.SegmentCount();
    for (int i = 0; i <= samples; ++i) {
        const double U = end * i / samples;
        g.path.push_back(curve.Evaluate(U));
        g.s_of_u.push_back({U / end, arc.LengthAt(U)});
    }
    for (const anim::PathKey& key : curve.keys()) g.keys.push_back(key.position);
    g.plane = plane ? *plane : WidestPlane(g.path);

    for (int i = 0; i <= steps; ++i) {
        const double u = static_cast<double>(i) / steps;
        g.parameter_marks.push_back(curve.Evaluate(u * end));
        g.parameter_mark_s.push_back(arc.LengthAt(u * end));
        const double U = arc.ParameterAt(u * g.length);
        g.arclength_marks.push_back(curve.Evaluate(U));
        g.arclength_mark_u.push_back(U / end);
    }
    return g;
}

Figure ArcLengthFigure(const ArcLengthGeometry& g, const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 1020.0;
    figure.height = 420.0;
    figure.columns = 3;

    const std::vector<glm::dvec2> path = ProjectAll(g.path, g.plane);
    const int stride = LabelStride(g.steps);

    auto path_panel = [&](const std::string& panel_title, const std::vector<glm::dvec3>& marks,
                          const std::string& id, MarkShape shape, Color color,
                          const std::string& variable, const std::string& one) {
        Panel panel;
        panel.title = panel_title;
        panel.x.label = AxisName(g.plane, 0);
        panel.y.label = AxisName(g.plane, 1);
        panel.equal_aspect = true;
        panel.lines.push_back({path, palette::kGrey, 1.5, Dash::Solid, false, "path"});
        panel.marks.push_back({ProjectAll(g.keys, g.plane), MarkShape::Diamond, palette::kBlack,
                               9.0, false, "keys", "keys"});
        panel.marks.push_back({ProjectAll(marks, g.plane), shape, color, 6.5, true, "", id});
        for (int i = 0; i <= g.steps; i += stride) {
            // The label sits off the path, alternating sides so neighbours
            // bunched together (the point of the figure) stay legible.
            const size_t sample = std::min(
                g.path.size() - 1,
                static_cast<size_t>(std::lround(
                    (id == "u-marks" ? static_cast<double>(i) / g.steps : g.arclength_mark_u[i]) *
                    static_cast<double>(g.path.size() - 1))));
            const glm::dvec3 before = g.path[sample == 0 ? 0 : sample - 1];
            const glm::dvec3 after = g.path[std::min(g.path.size() - 1, sample + 1)];
            glm::dvec2 tangent = Project(after - before, g.plane);
            if (glm::length(tangent) < 1e-15) tangent = {1.0, 0.0};
            tangent = glm::normalize(tangent);
            glm::dvec2 normal(-tangent.y, tangent.x);
            if ((i / stride) % 2 == 1) normal = -normal;
            TextLabel label;
            label.at = Project(marks[i], g.plane);
            label.offset = 9.0 * normal;
            label.text = FractionLabel(i, g.steps, variable, one);
            label.h = normal.x > 0.35    ? HAlign::Left
                      : normal.x < -0.35 ? HAlign::Right
                                         : HAlign::Center;
            label.v = normal.y > 0.35    ? VAlign::Bottom
                      : normal.y < -0.35 ? VAlign::Top
                                         : VAlign::Middle;
            label.color = color;
            panel.labels.push_back(label);
        }
        return panel;
    };

    figure.panels.push_back(
        path_panel(fmt::format("Equal steps of the parameter u (1/{})", g.steps), g.parameter_marks,
                   "u-marks", MarkShape::Circle, palette::kBlue, "u", "1"));
    figure.panels.push_back(path_panel(fmt::format("Equal steps of arc length s (L/{})", g.steps),
                                       g.arclength_marks, "s-marks", MarkShape::Square,
                                       palette::kOrange, "s", "L"));

    Panel plot;
    plot.title = fmt::format("Arc length against parameter (L = {:.3g} m)", g.length);
    plot.x.label = "parameter u";
    plot.y.label = "arc length s (m)";
    plot.x.range = glm::dvec2(0.0, 1.0);
    plot.y.range = glm::dvec2(0.0, g.length);
    plot.grid = true;
    plot.lines.push_back(
        {{{0.0, 0.0}, {1.0, g.length}}, palette::kGrey, 1.0, Dash::Dashed, false, "s = L·u"});
    plot.lines.push_back({g.s_of_u, palette::kBlack, 1.8, Dash::Solid, false, "s(u)"});
    MarkSeries u_marks{{},   MarkShape::Circle,  palette::kBlue, 6.5,
                       true, "equal steps of u", "u-marks-plot"};
    MarkSeries s_marks{{},   MarkShape::Square,  palette::kOrange, 6.5,
                       true, "equal steps of s", "s-marks-plot"};
    for (int i = 0; i <= g.steps; ++i) {
        u_marks.points.push_back({static_cast<double>(i) / g.steps, g.parameter_mark_s[i]});
        s_marks.points.push_back({g.arclength_mark_u[i], g.length * i / g.steps});
    }
    plot.marks.push_back(u_marks);
    plot.marks.push_back(s_marks);
    figure.panels.push_back(plot);
    return figure;
}

}  // namespace smear::figure
