#include "anim/curve.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "anim/error.h"

namespace smear::anim {
namespace {

bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string Describe(const glm::dvec3& v) {
    std::ostringstream out;
    out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return out.str();
}

void ValidateKeys(const std::vector<PathKey>& keys, PathKind kind) {
    if (keys.empty()) throw AnimError("path curve needs at least one key, got none");
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const int index = static_cast<int>(i);
        const PathKey& key = keys[i];
        const std::string where = "path key " + std::to_string(i) + ": ";
        if (!IsFinite(key.position))
            throw AnimError(where + "position " + Describe(key.position) + " is not finite", index);
        if (key.tangent_in && !IsFinite(*key.tangent_in))
            throw AnimError(where + "tangent_in " + Describe(*key.tangent_in) + " is not finite",
                            index);
        if (key.tangent_out && !IsFinite(*key.tangent_out))
            throw AnimError(where + "tangent_out " + Describe(*key.tangent_out) + " is not finite",
                            index);
        if (kind == PathKind::Tcb) {
            const std::pair<const char*, double> parameters[] = {
                {"tension", key.tension}, {"continuity", key.continuity}, {"bias", key.bias}};
            for (const auto& [name, value] : parameters) {
                if (!std::isfinite(value))
                    throw AnimError(where + name + " " + std::to_string(value) + " is not finite",
                                    index);
            }
        }
    }
}

// Key i of the polygon extended by the reflected phantom points documented in
// curve.h, so the end segments need no special tangent formulas.
glm::dvec3 ExtendedPoint(const std::vector<PathKey>& keys, int i) {
    const int last = static_cast<int>(keys.size()) - 1;
    if (i < 0) return 2.0 * keys[0].position - keys[1].position;
    if (i > last) return 2.0 * keys[last].position - keys[last - 1].position;
    return keys[i].position;
}

// Uniform Catmull-Rom tangent dP/dU at key i.
glm::dvec3 CatmullRomTangent(const std::vector<PathKey>& keys, int i) {
    return 0.5 * (ExtendedPoint(keys, i + 1) - ExtendedPoint(keys, i - 1));
}

// Chord divided by its centripetal knot interval |chord|^0.5. The quotient has
// magnitude |chord|^0.5, so it tends to zero with the chord: a zero knot
// interval (coincident keys) contributes zero instead of 0/0.
glm::dvec3 ChordOverKnotInterval(const glm::dvec3& chord, double interval) {
    return interval > 0.0 ? chord / interval : glm::dvec3(0.0);
}

double CentripetalInterval(const glm::dvec3& a, const glm::dvec3& b) {
    return std::sqrt(glm::length(b - a));
}

// dP/dt at key i of the centripetal curve in its knot parameter t: the
// derivative of the Barry-Goldman pyramid at t_i (Yuksel et al. 2011),
//   (P_i - P_{i-1})/d_{i-1} - (P_{i+1} - P_{i-1})/(d_{i-1} + d_i) + (P_{i+1} - P_i)/d_i
// with d_j = t_{j+1} - t_j. Each term goes to zero as its interval does, which
// is the limit of the curve as two keys merge: the curve stops at the double
// key rather than producing NaN.
glm::dvec3 CentripetalKnotTangent(const std::vector<PathKey>& keys, int i) {
    const glm::dvec3 previous = ExtendedPoint(keys, i - 1);
    const glm::dvec3 current = ExtendedPoint(keys, i);
    const glm::dvec3 next = ExtendedPoint(keys, i + 1);
    const double d_before = CentripetalInterval(previous, current);
    const double d_after = CentripetalInterval(current, next);
    return ChordOverKnotInterval(current - previous, d_before) -
           ChordOverKnotInterval(next - previous, d_before + d_after) +
           ChordOverKnotInterval(next - current, d_after);
}

// Kochanek-Bartels (1984) tangents at key i: `incoming` ends segment i-1
// (the paper's destination derivative DD_i), `outgoing` starts segment i (the
// source derivative DS_i). Keys are uniform in U, so the paper's correction for
// unequal frame counts between keys does not apply.
void TcbTangents(const std::vector<PathKey>& keys, int i, glm::dvec3* incoming,
                 glm::dvec3* outgoing) {
    const PathKey& key = keys[i];
    const glm::dvec3 chord_before = ExtendedPoint(keys, i) - ExtendedPoint(keys, i - 1);
    const glm::dvec3 chord_after = ExtendedPoint(keys, i + 1) - ExtendedPoint(keys, i);
    const double t = key.tension, c = key.continuity, b = key.bias;
    *incoming = 0.5 * (1.0 - t) *
                ((1.0 - c) * (1.0 + b) * chord_before + (1.0 + c) * (1.0 - b) * chord_after);
    *outgoing = 0.5 * (1.0 - t) *
                ((1.0 + c) * (1.0 + b) * chord_before + (1.0 - c) * (1.0 - b) * chord_after);
}

std::vector<PathCurve::Segment> BuildSegments(const std::vector<PathKey>& keys, PathKind kind) {
    const int count = static_cast<int>(keys.size()) - 1;
    std::vector<PathCurve::Segment> segments(std::max(count, 0));
    for (int i = 0; i < count; ++i) {
        PathCurve::Segment& s = segments[i];
        s.p0 = keys[i].position;
        s.p1 = keys[i + 1].position;
        switch (kind) {
            case PathKind::Step:
            case PathKind::Linear:
                // Step evaluates by holding p0; its segment records the chord so
                // ArcLength measures the distance the jumps cover.
                s.m0 = s.m1 = s.p1 - s.p0;
                break;
            case PathKind::CatmullRom:
                s.m0 = CatmullRomTangent(keys, i);
                s.m1 = CatmullRomTangent(keys, i + 1);
                break;
            case PathKind::Centripetal: {
                // Segment i spans knot interval d_i; u = (t - t_i) / d_i, so
                // dP/du = d_i dP/dt. A zero interval gives a point segment.
                const double interval = CentripetalInterval(s.p0, s.p1);
                s.m0 = interval * CentripetalKnotTangent(keys, i);
                s.m1 = interval * CentripetalKnotTangent(keys, i + 1);
                break;
            }
            case PathKind::Tcb: {
                glm::dvec3 unused;
                TcbTangents(keys, i, &unused, &s.m0);
                TcbTangents(keys, i + 1, &s.m1, &unused);
                break;
            }
            case PathKind::Bezier:
                s.m0 = keys[i].tangent_out.value_or(CatmullRomTangent(keys, i));
                s.m1 = keys[i + 1].tangent_in.value_or(CatmullRomTangent(keys, i + 1));
                break;
        }
    }
    return segments;
}

}  // namespace

PathCurve::PathCurve(std::vector<PathKey> keys, PathKind kind) : kind_(kind) {
    ValidateKeys(keys, kind);
    keys_ = std::move(keys);
    segments_ = BuildSegments(keys_, kind_);
    segment_count_ = static_cast<int>(segments_.size());
}

namespace {

// Splits a clamped global parameter into a segment and its local u in [0,1].
// An integer U starts segment U, except at the end where it closes the last.
inline int LocateSegment(double U, int segment_count, double* u) {
    U = std::clamp(U, 0.0, static_cast<double>(segment_count));
    const int i = std::min(static_cast<int>(U), segment_count - 1);
    *u = U - static_cast<double>(i);
    return i;
}

}  // namespace

glm::dvec3 PathCurve::Evaluate(double U) const {
    if (segment_count_ == 0) return keys_[0].position;
    double u;
    const int i = LocateSegment(U, segment_count_, &u);
    const Segment& s = segments_[i];
    switch (kind_) {
        case PathKind::Step:
            return u < 1.0 ? s.p0 : s.p1;
        case PathKind::Linear:
            // This form is exact at both ends, unlike p0 + u (p1 - p0).
            return (1.0 - u) * s.p0 + u * s.p1;
        default: {
            // Hermite basis rather than power basis: exact at u = 0 and u = 1,
            // so the curve passes through its keys to the last bit.
            const double u2 = u * u, u3 = u2 * u;
            const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
            const double h10 = u3 - 2.0 * u2 + u;
            const double h01 = -2.0 * u3 + 3.0 * u2;
            const double h11 = u3 - u2;
            return h00 * s.p0 + h10 * s.m0 + h01 * s.p1 + h11 * s.m1;
        }
    }
}

glm::dvec3 PathCurve::Derivative(double U) const {
    if (segment_count_ == 0 || kind_ == PathKind::Step) return glm::dvec3(0.0);
    double u;
    const Segment& s = segments_[LocateSegment(U, segment_count_, &u)];
    if (kind_ == PathKind::Linear) return s.p1 - s.p0;
    const double u2 = u * u;
    const double d00 = 6.0 * u2 - 6.0 * u;
    const double d10 = 3.0 * u2 - 4.0 * u + 1.0;
    const double d11 = 3.0 * u2 - 2.0 * u;
    return d00 * (s.p0 - s.p1) + d10 * s.m0 + d11 * s.m1;
}

glm::dvec3 PathCurve::SecondDerivative(double U) const {
    if (segment_count_ == 0 || kind_ == PathKind::Step || kind_ == PathKind::Linear)
        return glm::dvec3(0.0);
    double u;
    const Segment& s = segments_[LocateSegment(U, segment_count_, &u)];
    return (12.0 * u - 6.0) * (s.p0 - s.p1) + (6.0 * u - 4.0) * s.m0 + (6.0 * u - 2.0) * s.m1;
}

}  // namespace smear::anim
