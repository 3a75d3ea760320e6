#pragma once
// Unit quaternions and every conversion a scene file needs, in double
// precision. glm::dquat's constructor takes (w, x, y, z) but stores x, y, z, w,
// so every boundary with files goes through the explicit Wxyz functions.

#include <array>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smear::anim {

using Quat = glm::dquat;

Quat QuatFromWxyz(const std::array<double, 4>& wxyz);  // not normalised
std::array<double, 4> ToWxyz(const Quat& q);

// Normalises, or throws AnimError when |q| is zero, NaN or infinite.
Quat NormalizeOrThrow(const Quat& q, int key_index = -1);

// Rotation by `radians` about `axis` (any length > 0; throws on zero/NaN axis).
Quat QuatFromAxisAngle(const glm::dvec3& axis, double radians);
// Angle in [0, pi] and a unit axis ((1,0,0) for the identity).
void ToAxisAngle(const Quat& q, glm::dvec3* axis, double* radians);

// Rotates v by q as q v q̄ (the quaternion sandwich, not via a matrix).
glm::dvec3 Rotate(const Quat& q, const glm::dvec3& v);

glm::dmat3 ToRotationMatrix(const Quat& q);
// Shepperd's method: branch on the largest of w², x², y², z², stable for
// rotations near 180°. Throws AnimError when m is not a rotation (columns not
// orthonormal to `tolerance`, or det < 0).
Quat QuatFromRotationMatrix(const glm::dmat3& m, double tolerance = 1e-6);

// m = rotation * stretch with stretch symmetric positive semi-definite
// (Shoemake & Duff 1992). Throws AnimError for singular m. For det(m) < 0
// (a mirror) the rotation stays proper and the stretch is negated, carrying
// the reflection: rotation * stretch == m still holds.
struct PolarDecomposition {
    glm::dmat3 rotation;
    glm::dmat3 stretch;
};
PolarDecomposition PolarDecompose(const glm::dmat3& m);

// The order names the axes in the order their rotations are applied.
// Extrinsic: about the fixed world axes (Blender's "XYZ Euler" is extrinsic
// XYZ: X first, then Y, then Z, so R = Rz * Ry * Rx).
// Intrinsic: about the body's axes as they move (intrinsic XYZ: R = Rx * Ry * Rz).
enum class EulerOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };
enum class EulerConvention { Extrinsic, Intrinsic };

Quat QuatFromEuler(const glm::dvec3& radians_xyz, EulerOrder order,
                   EulerConvention convention = EulerConvention::Extrinsic);
// Angles (per axis, x y z) that give q back with QuatFromEuler; at gimbal lock
// the third angle (about the order's last-named axis) is set to zero.
glm::dvec3 ToEuler(const Quat& q, EulerOrder order,
                   EulerConvention convention = EulerConvention::Extrinsic);

// -q when q is on the other hemisphere from `reference` (dot < 0), else q.
Quat AlignHemisphere(const Quat& q, const Quat& reference);

// Rotation angle between two orientations, in [0, pi], computed as
// 4 atan2(|q0 - q1|, |q0 + q1|) after alignment (exact near identity; the
// 4D angle between the unit quaternions is half the rotation angle).
double AngleBetween(const Quat& q0, const Quat& q1);

// Shortest-path spherical linear interpolation (Shoemake 1985): constant
// angular velocity, q1 flipped onto q0's hemisphere, nlerp when the angle is
// too small to divide by. q0, q1 unit; throws AnimError for a non-finite u.
Quat Slerp(double u, const Quat& q0, const Quat& q1);
// The long way round; exists only for figures and for tests that prove the
// regression suite notices a wrong arc.
Quat SlerpLongArc(double u, const Quat& q0, const Quat& q1);

Quat Log(const Quat& q);  // of a unit quaternion: (0, axis * angle/2)
Quat Exp(const Quat& q);  // of a pure quaternion

// Squad (Shoemake): C1 through every key. Control point for key i from its
// neighbours, all three already on one hemisphere. The slerps inside Squad
// follow the arcs as given (no hemisphere flip, as Shoemake defines it), so
// align the key sequence beforehand.
Quat SquadControlPoint(const Quat& previous, const Quat& current, const Quat& next);
Quat Squad(double u, const Quat& q0, const Quat& q1, const Quat& s0, const Quat& s1);

}  // namespace smear::anim
