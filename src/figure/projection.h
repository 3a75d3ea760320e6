#pragma once
// Flattening 3-D figure geometry onto the page: a coordinate plane for paths,
// an orthographic view for points on the unit sphere.

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace smear::figure {

enum class Plane { XY, XZ, YZ };

std::string PlaneName(Plane plane);  // "xy", ...
// The two world axes a plane keeps, horizontal first.
glm::ivec2 PlaneAxes(Plane plane);
glm::dvec2 Project(const glm::dvec3& p, Plane plane);
// The plane of the two axes along which the points' bounding box is largest
// (ties favour xy, then xz, as a reader expects for a Y-up world).
Plane WidestPlane(const std::vector<glm::dvec3>& points);

// Orthographic view: screen x = right, screen y = up, towards the viewer = toward.
struct OrthoView {
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    glm::dvec3 toward{0.0, 0.0, 1.0};
    glm::dvec2 Project(const glm::dvec3& p) const { return {glm::dot(p, right), glm::dot(p, up)}; }
    bool Front(const glm::dvec3& p) const { return glm::dot(p, toward) >= 0.0; }
};
// Looking from `toward` (any length > 0) with world +Y as close to up as it
// can be (world -Z when toward is along Y: a top view).
OrthoView ViewFrom(const glm::dvec3& toward);

}  // namespace smear::figure
