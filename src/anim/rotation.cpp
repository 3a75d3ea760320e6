#include "anim/rotation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "anim/error.h"

namespace smear::anim {
namespace {

std::string KeyPrefix(int key_index) {
    return key_index >= 0 ? "key " + std::to_string(key_index) + ": " : std::string();
}

std::string FormatNumbers(std::initializer_list<double> values) {
    std::ostringstream out;
    out.precision(17);
    out << '(';
    bool first = true;
    for (double v : values) {
        if (!first) out << ", ";
        out << v;
        first = false;
    }
    out << ')';
    return out.str();
}

bool IsFinite(const Quat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool IsFinite(const glm::dmat3& m) {
    return IsFinite(m[0]) && IsFinite(m[1]) && IsFinite(m[2]);
}

double Norm4(const Quat& q) {
    return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}

Quat Scale(const Quat& q, double s) {
    return Quat(q.w * s, q.x * s, q.y * s, q.z * s);
}
Quat Add(const Quat& a, const Quat& b) {
    return Quat(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z);
}
Quat Sub(const Quat& a, const Quat& b) {
    return Quat(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z);
}
double Dot4(const Quat& a, const Quat& b) {
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// Division by the norm of the already-unit-ish result removes the few ulps
// of drift every interpolation formula leaves.
Quat Renormalize(const Quat& q) {
    return Scale(q, 1.0 / Norm4(q));
}

// Angle between two unit 4-vectors without the cancellation acos(dot) has
// near 0 and pi (Kahan's formula).
double Angle4(const Quat& a, const Quat& b) {
    return 2.0 * std::atan2(Norm4(Sub(a, b)), Norm4(Add(a, b)));
}

// Below this 4D angle the slerp weights sin(u phi)/sin(phi) still evaluate
// fine, but nlerp is indistinguishable (its angle error is O(phi^3) ~ 1e-30)
// and cannot divide by zero.
constexpr double kNlerpAngle = 1e-10;

// Slerp along the great arc from a to b as given (no hemisphere flip), which
// Squad needs: Shoemake's construction assumes the keys were aligned once.
Quat SlerpAsGiven(double u, const Quat& a, const Quat& b) {
    // Exact endpoints: a step interpolated at its own time is the step.
    if (u == 0.0) return a;
    if (u == 1.0) return b;
    const double phi = Angle4(a, b);
    if (phi < kNlerpAngle) return Renormalize(Add(Scale(a, 1.0 - u), Scale(b, u)));
    const double sin_phi = std::sin(phi);
    if (sin_phi < kNlerpAngle) {
        // a == -b: the same orientation, the "arc" a full turn about no axis
        // in particular. Take the short path, which stays put.
        return Renormalize(Add(Scale(a, 1.0 - u), Scale(Scale(b, -1.0), u)));
    }
    const double wa = std::sin((1.0 - u) * phi) / sin_phi;
    const double wb = std::sin(u * phi) / sin_phi;
    return Renormalize(Add(Scale(a, wa), Scale(b, wb)));
}

// Axis indices in the order the rotations are applied, about fixed axes.
std::array<int, 3> ExtrinsicAxes(EulerOrder order, EulerConvention convention) {
    std::array<int, 3> axes{};
    switch (order) {
        case EulerOrder::XYZ:
            axes = {0, 1, 2};
            break;
        case EulerOrder::XZY:
            axes = {0, 2, 1};
            break;
        case EulerOrder::YXZ:
            axes = {1, 0, 2};
            break;
        case EulerOrder::YZX:
            axes = {1, 2, 0};
            break;
        case EulerOrder::ZXY:
            axes = {2, 0, 1};
            break;
        case EulerOrder::ZYX:
            axes = {2, 1, 0};
            break;
    }
    // Intrinsic ABC (about the moving body axes) is extrinsic CBA.
    if (convention == EulerConvention::Intrinsic) std::swap(axes[0], axes[2]);
    return axes;
}

// R(row, column) for glm's column-major storage.
double At(const glm::dmat3& m, int row, int column) {
    return m[column][row];
}

// Below this cos(middle angle) we call it gimbal lock: the first and third
// axes coincide and only their combined angle is defined. Choosing the
// combined-angle formula there costs an orientation error of at most this
// (the neglected term is proportional to cos(middle)), far below the 1e-12
// round-trip accuracy, and it sits well above the ~1e-15 noise that matrix
// entries which should be zero carry at exact lock.
constexpr double kGimbalLockCos = 1e-13;

// Extrinsic X-then-Y-then-Z angles (R = Rz(c) Ry(b) Rx(a)) of a rotation
// matrix. At gimbal lock either a (zero_first) or c is set to zero.
glm::dvec3 EulerXyzExtrinsic(const glm::dmat3& r, bool zero_first_at_lock) {
    const double cos_b = std::hypot(At(r, 2, 1), At(r, 2, 2));
    const double b = std::atan2(-At(r, 2, 0), cos_b);
    if (cos_b < kGimbalLockCos) {
        if (zero_first_at_lock) {
            // R = Rz(c) Ry(b): row/column 1 hold (-sin c, cos c).
            return {0.0, b, std::atan2(-At(r, 0, 1), At(r, 1, 1))};
        }
        // R = Ry(b) Rx(a): row 1 is (0, cos a, -sin a).
        return {std::atan2(-At(r, 1, 2), At(r, 1, 1)), b, 0.0};
    }
    const double a = std::atan2(At(r, 2, 1), At(r, 2, 2));
    // c from the well-conditioned entries of R Rx(a)^T = Rz(c) Ry(b), so an
    // error in a near lock is compensated instead of compounded.
    const double ca = std::cos(a), sa = std::sin(a);
    const double m01 = At(r, 0, 1) * ca - At(r, 0, 2) * sa;
    const double m11 = At(r, 1, 1) * ca - At(r, 1, 2) * sa;
    return {a, b, std::atan2(-m01, m11)};
}

}  // namespace

Quat QuatFromWxyz(const std::array<double, 4>& wxyz) {
    return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

std::array<double, 4> ToWxyz(const Quat& q) {
    return {q.w, q.x, q.y, q.z};
}

Quat NormalizeOrThrow(const Quat& q, int key_index) {
    if (!IsFinite(q)) {
        throw AnimError(KeyPrefix(key_index) + "rotation quaternion (w, x, y, z) = " +
                            FormatNumbers({q.w, q.x, q.y, q.z}) +
                            " is not finite; expected four finite numbers",
                        key_index);
    }
    // Scaling by the largest component first keeps tiny and huge quaternions
    // from underflowing or overflowing in the sum of squares.
    const double largest = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    if (largest == 0.0) {
        throw AnimError(KeyPrefix(key_index) + "rotation quaternion (w, x, y, z) = " +
                            FormatNumbers({q.w, q.x, q.y, q.z}) +
                            " has zero length; expected a non-zero quaternion",
                        key_index);
    }
    // Divide rather than multiply by 1 / largest: that reciprocal overflows
    // to Inf for a denormal largest component (and 0 * Inf is NaN).
    const Quat scaled(q.w / largest, q.x / largest, q.y / largest, q.z / largest);
    return Scale(scaled, 1.0 / Norm4(scaled));
}

Quat QuatFromAxisAngle(const glm::dvec3& axis, double radians) {
    if (!IsFinite(axis) || !std::isfinite(radians)) {
        throw AnimError("rotation axis " + FormatNumbers({axis.x, axis.y, axis.z}) + " and angle " +
                        FormatNumbers({radians}) + " must be finite numbers");
    }
    const double largest = std::max({std::abs(axis.x), std::abs(axis.y), std::abs(axis.z)});
    if (largest == 0.0) {
        throw AnimError("rotation axis (0, 0, 0) has zero length; expected a non-zero axis");
    }
    const glm::dvec3 scaled = axis / largest;
    const glm::dvec3 unit = scaled / glm::length(scaled);
    const double s = std::sin(0.5 * radians);
    return Quat(std::cos(0.5 * radians), unit.x * s, unit.y * s, unit.z * s);
}

void ToAxisAngle(const Quat& q_in, glm::dvec3* axis, double* radians) {
    Quat q = NormalizeOrThrow(q_in);
    if (q.w < 0.0) q = Scale(q, -1.0);  // angle in [0, pi]
    const glm::dvec3 v(q.x, q.y, q.z);
    const double s = glm::length(v);
    if (s == 0.0) {
        *axis = glm::dvec3(1.0, 0.0, 0.0);
        *radians = 0.0;
        return;
    }
    *axis = v / s;
    *radians = 2.0 * std::atan2(s, q.w);
}

glm::dvec3 Rotate(const Quat& q, const glm::dvec3& v) {
    // q v q̄ for unit q, expanded: v + 2w (u x v) + 2 u x (u x v).
    const glm::dvec3 u(q.x, q.y, q.z);
    const glm::dvec3 t = 2.0 * glm::cross(u, v);
    return v + q.w * t + glm::cross(u, t);
}

glm::dmat3 ToRotationMatrix(const Quat& q) {
    const double w = q.w, x = q.x, y = q.y, z = q.z;
    glm::dmat3 m;
    m[0][0] = 1.0 - 2.0 * (y * y + z * z);
    m[0][1] = 2.0 * (x * y + w * z);
    m[0][2] = 2.0 * (x * z - w * y);
    m[1][0] = 2.0 * (x * y - w * z);
    m[1][1] = 1.0 - 2.0 * (x * x + z * z);
    m[1][2] = 2.0 * (y * z + w * x);
    m[2][0] = 2.0 * (x * z + w * y);
    m[2][1] = 2.0 * (y * z - w * x);
    m[2][2] = 1.0 - 2.0 * (x * x + y * y);
    return m;
}

Quat QuatFromRotationMatrix(const glm::dmat3& m, double tolerance) {
    if (!IsFinite(m)) throw AnimError("rotation matrix has NaN or infinite entries");
    const glm::dmat3 gram = glm::transpose(m) * m;
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
            worst = std::max(worst, std::abs(gram[c][r] - (r == c ? 1.0 : 0.0)));
        }
    }
    if (worst > tolerance) {
        throw AnimError(
            "matrix is not a rotation: its columns are not orthonormal (|M^T M - I| = " +
            FormatNumbers({worst}) + ", tolerance " + FormatNumbers({tolerance}) +
            "); expected a pure rotation without scale or shear");
    }
    if (glm::determinant(m) < 0.0) {
        throw AnimError("matrix is not a rotation: its determinant is negative (a reflection)");
    }
    // Shepperd (1978): 4w² = 1 + trace, 4x² = 1 + m00 - m11 - m22, ... Take
    // the square root of the largest so the divisions below are by at least 1/2.
    const double r00 = At(m, 0, 0), r11 = At(m, 1, 1), r22 = At(m, 2, 2);
    const double w2 = 1.0 + r00 + r11 + r22;
    const double x2 = 1.0 + r00 - r11 - r22;
    const double y2 = 1.0 - r00 + r11 - r22;
    const double z2 = 1.0 - r00 - r11 + r22;
    Quat q;
    if (w2 >= x2 && w2 >= y2 && w2 >= z2) {
        const double w4 = 2.0 * std::sqrt(w2);  // 4w
        q = Quat(0.25 * w4, (At(m, 2, 1) - At(m, 1, 2)) / w4, (At(m, 0, 2) - At(m, 2, 0)) / w4,
                 (At(m, 1, 0) - At(m, 0, 1)) / w4);
    } else if (x2 >= y2 && x2 >= z2) {
        const double x4 = 2.0 * std::sqrt(x2);
        q = Quat((At(m, 2, 1) - At(m, 1, 2)) / x4, 0.25 * x4, (At(m, 0, 1) + At(m, 1, 0)) / x4,
                 (At(m, 0, 2) + At(m, 2, 0)) / x4);
    } else if (y2 >= z2) {
        const double y4 = 2.0 * std::sqrt(y2);
        q = Quat((At(m, 0, 2) - At(m, 2, 0)) / y4, (At(m, 0, 1) + At(m, 1, 0)) / y4, 0.25 * y4,
                 (At(m, 1, 2) + At(m, 2, 1)) / y4);
    } else {
        const double z4 = 2.0 * std::sqrt(z2);
        q = Quat((At(m, 1, 0) - At(m, 0, 1)) / z4, (At(m, 0, 2) + At(m, 2, 0)) / z4,
                 (At(m, 1, 2) + At(m, 2, 1)) / z4, 0.25 * z4);
    }
    if (q.w < 0.0) q = Scale(q, -1.0);
    return Renormalize(q);
}

PolarDecomposition PolarDecompose(const glm::dmat3& m) {
    if (!IsFinite(m)) throw AnimError("matrix to decompose has NaN or infinite entries");
    const double frobenius =
        std::sqrt(glm::dot(m[0], m[0]) + glm::dot(m[1], m[1]) + glm::dot(m[2], m[2]));
    const double det = glm::determinant(m);
    // |det| / |M|_F^3 is scale-free; below this the matrix is numerically
    // singular (a zero scale) and the rotation is not determined.
    if (frobenius == 0.0 || std::abs(det) <= 1e-12 * frobenius * frobenius * frobenius) {
        throw AnimError("matrix is singular (determinant " + FormatNumbers({det}) +
                        "); a transform needs non-zero scale on every axis");
    }
    // Newton's iteration for the orthogonal polar factor (Higham 1986):
    // Q <- (Q + Q^-T) / 2, quadratically convergent from Q0 = M. Scaling by
    // gamma = sqrt(|Q^-1|_F / |Q|_F) speeds up the first steps for badly
    // scaled M; once close, plain steps finish the job.
    glm::dmat3 q = m;
    for (int iteration = 0; iteration < 100; ++iteration) {
        const glm::dmat3 inverse_transpose = glm::transpose(glm::inverse(q));
        auto norm = [](const glm::dmat3& a) {
            return std::sqrt(glm::dot(a[0], a[0]) + glm::dot(a[1], a[1]) + glm::dot(a[2], a[2]));
        };
        double gamma = std::sqrt(norm(inverse_transpose) / norm(q));
        if (std::abs(gamma - 1.0) < 1e-3) gamma = 1.0;
        const glm::dmat3 next = 0.5 * (gamma * q + inverse_transpose / gamma);
        const glm::dmat3 step = next - q;
        q = next;
        // Converged when the step is at rounding level of a unit-norm matrix
        // (Q's Frobenius norm is sqrt 3 at the fixed point).
        if (norm(step) <= 1e-15) break;
    }
    glm::dmat3 stretch = glm::transpose(q) * m;
    if (det < 0.0) {
        // The orthogonal factor of a mirroring matrix is a reflection. Keep
        // the rotation proper and let the stretch carry the mirror.
        q = -q;
        stretch = -stretch;
    }
    // Symmetric by construction; average away the rounding asymmetry.
    stretch = 0.5 * (stretch + glm::transpose(stretch));
    return {q, stretch};
}

Quat QuatFromEuler(const glm::dvec3& radians_xyz, EulerOrder order, EulerConvention convention) {
    if (!IsFinite(radians_xyz)) {
        throw AnimError("Euler angles " +
                        FormatNumbers({radians_xyz.x, radians_xyz.y, radians_xyz.z}) +
                        " must be finite numbers");
    }
    const std::array<int, 3> axes = ExtrinsicAxes(order, convention);
    Quat q(1.0, 0.0, 0.0, 0.0);
    for (int axis : axes) {
        glm::dvec3 unit(0.0);
        unit[axis] = 1.0;
        // Each later rotation about a fixed axis multiplies on the left.
        q = QuatFromAxisAngle(unit, radians_xyz[axis]) * q;
    }
    return q;
}

glm::dvec3 ToEuler(const Quat& q, EulerOrder order, EulerConvention convention) {
    const glm::dmat3 r = ToRotationMatrix(NormalizeOrThrow(q));
    const std::array<int, 3> axes = ExtrinsicAxes(order, convention);
    // Relabel axes so the order becomes extrinsic XYZ: R'(a, b) = R(axes[a],
    // axes[b]). For an odd permutation the relabelling is a reflection,
    // which flips the sign of every angle.
    glm::dmat3 relabelled;
    for (int row = 0; row < 3; ++row) {
        for (int column = 0; column < 3; ++column) {
            relabelled[column][row] = At(r, axes[row], axes[column]);
        }
    }
    const bool even = (axes[1] - axes[0] + 3) % 3 == 1;
    const double sign = even ? 1.0 : -1.0;
    // "Third angle" means the one about the order's last letter: applied last
    // for extrinsic, first (as extrinsic CBA) for intrinsic.
    const glm::dvec3 abc =
        EulerXyzExtrinsic(relabelled, convention == EulerConvention::Intrinsic) * sign;
    glm::dvec3 result(0.0);
    for (int k = 0; k < 3; ++k) result[axes[k]] = abc[k];
    return result;
}

Quat AlignHemisphere(const Quat& q, const Quat& reference) {
    return Dot4(q, reference) < 0.0 ? Scale(q, -1.0) : q;
}

double AngleBetween(const Quat& q0, const Quat& q1) {
    // The 4D angle between q0 and ±q1 is half the rotation angle between them.
    return 2.0 * Angle4(q0, AlignHemisphere(q1, q0));
}

Quat Slerp(double u, const Quat& q0, const Quat& q1) {
    if (!std::isfinite(u)) {
        throw AnimError("slerp parameter " + FormatNumbers({u}) + " is not finite");
    }
    return SlerpAsGiven(u, q0, AlignHemisphere(q1, q0));
}

Quat SlerpLongArc(double u, const Quat& q0, const Quat& q1) {
    if (!std::isfinite(u)) {
        throw AnimError("slerp parameter " + FormatNumbers({u}) + " is not finite");
    }
    // Relative rotation on the far hemisphere (w <= 0): angle in [pi, 2 pi].
    Quat d = glm::conjugate(q0) * q1;
    if (d.w > 0.0) d = Scale(d, -1.0);
    const glm::dvec3 v(d.x, d.y, d.z);
    const double s = glm::length(v);
    const double half_angle = std::atan2(s, d.w);  // in [pi/2, pi]
    // Identical orientations: a full turn, about x since no axis is implied.
    const glm::dvec3 axis = s > 0.0 ? v / s : glm::dvec3(1.0, 0.0, 0.0);
    const double h = u * half_angle;
    const double sh = std::sin(h);
    return Renormalize(q0 * Quat(std::cos(h), axis.x * sh, axis.y * sh, axis.z * sh));
}

Quat Log(const Quat& q) {
    const glm::dvec3 v(q.x, q.y, q.z);
    const double s = glm::length(v);
    const double half_angle = std::atan2(s, q.w);
    if (s == 0.0) {
        // q = 1 gives 0; q = -1 is a full turn about an unspecified axis.
        return Quat(0.0, half_angle, 0.0, 0.0);
    }
    const glm::dvec3 r = v * (half_angle / s);
    return Quat(0.0, r.x, r.y, r.z);
}

Quat Exp(const Quat& q) {
    const glm::dvec3 v(q.x, q.y, q.z);
    const double angle = glm::length(v);
    // e^w is 1 for the pure quaternions Squad passes; kept so exp(log) is exact
    // for any input.
    const double magnitude = std::exp(q.w);
    if (angle == 0.0) return Quat(magnitude, 0.0, 0.0, 0.0);
    const glm::dvec3 r = v * (magnitude * std::sin(angle) / angle);
    return Quat(magnitude * std::cos(angle), r.x, r.y, r.z);
}

Quat SquadControlPoint(const Quat& previous, const Quat& current, const Quat& next) {
    const Quat inverse = glm::conjugate(current);
    const Quat to_next = Log(inverse * next);
    const Quat to_previous = Log(inverse * previous);
    const Quat sum = Scale(Add(to_next, to_previous), -0.25);
    return Renormalize(current * Exp(sum));
}

Quat Squad(double u, const Quat& q0, const Quat& q1, const Quat& s0, const Quat& s1) {
    if (!std::isfinite(u)) {
        throw AnimError("squad parameter " + FormatNumbers({u}) + " is not finite");
    }
    return SlerpAsGiven(2.0 * u * (1.0 - u), SlerpAsGiven(u, q0, q1), SlerpAsGiven(u, s0, s1));
}

}  // namespace smear::anim
