#pragma once
// The slerp figure. Two unit quaternions and everything interpolated between
// them lie in one plane of 4-D space, so the plane holding q0 and q1 shows
// lerp, nlerp and slerp exactly as points on (or inside) the unit circle: the
// 2-D analogue is not an analogy here. An angle phi on the circle is a
// rotation by 2 phi, and q and -q (opposite points) are the same orientation.

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "anim/rotation.h"
#include "figure/plot.h"

namespace smear::figure {

struct SlerpGeometry {
    anim::Quat q0, q1;        // as keyed
    anim::Quat q1_near;       // q1 or -q1, whichever is on q0's hemisphere
    bool flipped = false;     // q1_near is -q1
    glm::dvec4 e1, e2;        // orthonormal (w, x, y, z) basis of the plane
    double half_angle = 0.0;  // between q0 and q1_near on the 4-D sphere; the rotation is twice it
    int steps = 10;
    glm::dvec2 p0, p1, p1_near;  // plane coordinates of q0, q1, q1_near
    // Index i at u = i / steps.
    std::vector<glm::dvec2> lerp_marks, nlerp_marks, slerp_marks;
    // (u, rotation rate in degrees per unit u), by central differences of the
    // rotation the quaternion applies.
    std::vector<glm::dvec2> lerp_rate, nlerp_rate, slerp_rate;
    std::vector<glm::dvec2> lerp_norm, nlerp_norm, slerp_norm;  // (u, |q(u)|)
    std::vector<glm::dvec2> short_arc;  // q0 to q1_near: the one slerp takes
    std::vector<glm::dvec2> long_arc;   // q0 to -q1_near: the same end orientation, the long way
};

glm::dvec4 ToVec4(const anim::Quat& q);  // (w, x, y, z)
glm::dvec2 PlaneCoordinates(const SlerpGeometry& g, const anim::Quat& q);

// Between two keyed orientations. Throws std::invalid_argument when they are the
// same orientation, 180 degrees apart (nlerp undefined halfway) or steps < 1.
SlerpGeometry ComputeSlerpGeometry(const anim::Quat& q0, const anim::Quat& q1, int steps);
// Rotations by two angles about one axis (the plane of w and that axis, so the
// circle shows the half angles as they are).
SlerpGeometry SlerpGeometryFromAngles(double from_radians, double to_radians, int steps);

// Mark ids: "slerp-marks", "nlerp-marks", "lerp-marks" (circle panel).
Figure SlerpFigure(const SlerpGeometry& geometry, const std::string& title);

}  // namespace smear::figure
