#pragma once
// The arc-length figure: a path with marks at equal steps of its curve
// parameter u beside marks at equal steps of arc length s, and s against u.

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "anim/curve.h"
#include "figure/plot.h"
#include "figure/projection.h"

namespace smear::figure {

struct ArcLengthGeometry {
    Plane plane = Plane::XY;
    int steps = 10;
    double length = 0.0;
    std::vector<glm::dvec3> path;  // dense samples, U from 0 to the end
    std::vector<glm::dvec3> keys;
    // Index i is at u = i/steps, u = U / ParameterEnd() the normalised parameter.
    std::vector<glm::dvec3> parameter_marks;
    std::vector<double> parameter_mark_s;  // s(u_i)
    // Index i is at s = i/steps * length.
    std::vector<glm::dvec3> arclength_marks;
    std::vector<double> arclength_mark_u;  // u(s_i), normalised
    std::vector<glm::dvec2> s_of_u;        // dense (u, s)
};

// Throws std::invalid_argument when the curve has no length (a single key or
// all keys at one place) or steps < 1.
ArcLengthGeometry ComputeArcLengthGeometry(const anim::PathCurve& curve, int steps,
                                           std::optional<Plane> plane);

// Mark ids: "u-marks" (path, equal u), "s-marks" (path, equal s), "u-marks-plot" and
// "s-marks-plot" (on the s(u) plot), "keys".
Figure ArcLengthFigure(const ArcLengthGeometry& geometry, const std::string& title);

// "u = 0", "1/10", ..., "u = 1": the textbook's labels for mark i of steps.
std::string FractionLabel(int i, int steps, const std::string& variable, const std::string& one);

}  // namespace smear::figure
