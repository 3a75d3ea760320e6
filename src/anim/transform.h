#pragma once
// A rigid-plus-scale transform, the value every track evaluates to.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/rotation.h"

namespace smear::anim {

struct Transform {
    glm::dvec3 translation{0.0};
    Quat rotation{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
    glm::dvec3 scale{1.0};
};

// M = T * R * S (scale first, then rotate, then translate), column vectors.
glm::dmat4 ToMatrix(const Transform& t);

// The transform of `child` expressed in its parent's frame, carried into the
// parent's parent: world = parent * child. Exact for uniform parent scale;
// under non-uniform parent scale the shear that a matrix product would carry is
// dropped (as glTF viewers and Blender's TRS channels do).
Transform Compose(const Transform& parent, const Transform& child);

glm::dvec3 TransformPoint(const Transform& t, const glm::dvec3& p);

// Embree's motion model between two time steps: translation and scale lerped,
// rotation slerped on the short arc.
Transform Interpolate(double u, const Transform& a, const Transform& b);

}  // namespace smear::anim
