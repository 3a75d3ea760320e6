#include "figure/projection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace smear::figure {

std::string PlaneName(Plane plane) {
    switch (plane) {
        case Plane::XY:
            return "xy";
        case Plane::XZ:
            return "xz";
        case Plane::YZ:
            return "yz";
    }
    return "xy";
}

glm::ivec2 PlaneAxes(Plane plane) {
    switch (plane) {
        case Plane::XY:
            return {0, 1};
        case Plane::XZ:
            return {0, 2};
        case Plane::YZ:
            return {1, 2};
    }
    return {0, 1};
}

glm::dvec2 Project(const glm::dvec3& p, Plane plane) {
    const glm::ivec2 axes = PlaneAxes(plane);
    return {p[axes.x], p[axes.y]};
}

Plane WidestPlane(const std::vector<glm::dvec3>& points) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    glm::dvec3 hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (points.empty()) return Plane::XY;
    const glm::dvec3 extent = hi - lo;
    // Drop the axis of least extent; on a tie keep the earlier plane.
    const Plane planes[] = {Plane::XY, Plane::XZ, Plane::YZ};
    const int dropped[] = {2, 1, 0};
    int best = 0;
    for (int i = 1; i < 3; ++i)
        if (extent[dropped[i]] < extent[dropped[best]]) best = i;
    return planes[best];
}

OrthoView ViewFrom(const glm::dvec3& toward) {
    const double length = glm::length(toward);
    if (!(length > 0.0) || !std::isfinite(length))
        throw std::invalid_argument("view direction must be a finite non-zero vector");
    OrthoView view;
    view.toward = toward / length;
    glm::dvec3 world_up(0.0, 1.0, 0.0);
    // Within about 3 degrees of vertical the cross product loses its direction.
    if (std::abs(glm::dot(world_up, view.toward)) > 0.9986) world_up = {0.0, 0.0, -1.0};
    view.right = glm::normalize(glm::cross(world_up, view.toward));
    view.up = glm::cross(view.toward, view.right);
    return view;
}

}  // namespace smear::figure
