#pragma once
// The Euler figure: where the tip of a body axis goes when an object's keyed
// orientations are interpolated as Euler angles (component by component) and
// as quaternions (slerp), drawn on the unit sphere in an orthographic view,
// with the angular speed of each against time.

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "anim/track.h"
#include "figure/plot.h"
#include "figure/projection.h"

namespace smear::figure {

struct EulerGeometry {
    glm::dvec3 axis{0.0, 1.0, 0.0};  // body axis whose tip is traced, unit
    OrthoView view;
    std::vector<double> times;                // shared by both paths
    std::vector<glm::dvec3> euler_path;       // tip, Euler angles interpolated
    std::vector<glm::dvec3> quaternion_path;  // tip, slerp between keys
    std::vector<glm::dvec3> key_tips;
    // Tips at equal time steps (steps per segment), showing each method's pace.
    std::vector<glm::dvec3> euler_ticks, quaternion_ticks;
    std::vector<glm::dvec2> euler_speed, quaternion_speed;  // (t, degrees per second)
};

// The key's Euler angles: as written in the file when the loader kept them,
// else recovered from its quaternion.
glm::dvec3 KeyEulerAngles(const anim::TrackKey& key);
// Componentwise interpolation of the keys' Euler angles at `time`.
anim::Quat EulerInterpolated(const std::vector<anim::TrackKey>& keys, double time);
anim::Quat SlerpInterpolated(const std::vector<anim::TrackKey>& keys, double time);

// axis: null picks +X, +Y or +Z, whichever tip travels farthest. Throws
// std::invalid_argument with fewer than two keys.
EulerGeometry ComputeEulerGeometry(const anim::Track& track, const std::optional<glm::dvec3>& axis,
                                   int steps, int samples_per_segment = 200);

// Mark ids: "keys", "euler-ticks", "quaternion-ticks".
Figure EulerFigure(const EulerGeometry& geometry, const std::string& title);

}  // namespace smear::figure
