#include "anim/transform.h"

namespace smear::anim {

glm::dmat4 ToMatrix(const Transform& t) {
    const glm::dmat3 r = ToRotationMatrix(t.rotation);
    glm::dmat4 m(1.0);
    for (int column = 0; column < 3; ++column) {
        m[column] = glm::dvec4(r[column] * t.scale[column], 0.0);
    }
    m[3] = glm::dvec4(t.translation, 1.0);
    return m;
}

Transform Compose(const Transform& parent, const Transform& child) {
    Transform world;
    world.translation = TransformPoint(parent, child.translation);
    world.rotation = parent.rotation * child.rotation;
    // Componentwise product: the TRS approximation that drops the shear a
    // non-uniform parent scale would put on a rotated child.
    world.scale = parent.scale * child.scale;
    return world;
}

glm::dvec3 TransformPoint(const Transform& t, const glm::dvec3& p) {
    return t.translation + Rotate(t.rotation, t.scale * p);
}

Transform Interpolate(double u, const Transform& a, const Transform& b) {
    Transform t;
    t.translation = a.translation + u * (b.translation - a.translation);
    t.rotation = Slerp(u, a.rotation, b.rotation);
    t.scale = a.scale + u * (b.scale - a.scale);
    return t;
}

}  // namespace smear::anim
