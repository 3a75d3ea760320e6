#pragma once
// Resampling a motion onto equidistant time steps, as Embree's motion blur
// needs (2 to 129 steps, blended linearly, rotations slerped).

#include <functional>
#include <vector>

#include "anim/transform.h"

namespace smear::anim {

using TransformAt = std::function<Transform(double time)>;

// `count` transforms at t0 + (t1 - t0) * i / (count - 1); count >= 2 (1 gives t0).
std::vector<Transform> ResampleUniform(const TransformAt& motion, double t0, double t1, int count);

struct Bounds3 {
    glm::dvec3 lower{0.0};
    glm::dvec3 upper{0.0};
};

struct AdaptiveResampling {
    std::vector<Transform> steps;  // equidistant over [t0, t1]
    double max_deviation = 0.0;    // measured world-space error of the piecewise motion
};

// The fewest equidistant steps (min_steps..max_steps) whose piecewise motion
// (Interpolate between neighbours, as Embree blends) stays within `tolerance`
// world units of the true motion at every corner of `local_bounds`, checked at
// dense times between steps (16 per interval; a count is accepted at
// tolerance * (1 - 1/64) so the peak between check times stays under
// `tolerance`). Every count from min_steps up is tried, so the answer is the
// fewest. Falls back to max_steps, reporting the deviation it reaches, when
// even that is not enough. Throws AnimError on a non-positive tolerance,
// t1 < t0 or 1 > min_steps > max_steps.
AdaptiveResampling ResampleWithinTolerance(const TransformAt& motion, double t0, double t1,
                                           const Bounds3& local_bounds, double tolerance,
                                           int min_steps = 2, int max_steps = 129);

}  // namespace smear::anim
