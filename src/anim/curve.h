#pragma once
// Position curves through keyed points. A curve with K keys has K-1 segments;
// the global parameter U runs from 0 to K-1, segment i covering [i, i+1].
//
// End conditions (documented in scenes/README.md too): Catmull-Rom, centripetal
// and TCB curves extend the key polygon with reflected phantom points
// P_{-1} = 2 P_0 - P_1 and P_K = 2 P_{K-1} - P_{K-2}, so the curve starts and
// ends heading straight at its neighbour. Bezier keys give explicit tangents;
// a missing tangent falls back to the Catmull-Rom one.

#include <glm/glm.hpp>
#include <optional>
#include <vector>

namespace smear::anim {

enum class PathKind {
    Step,         // holds each key's position until the next key
    Linear,       // straight segments (C0; shown mostly to show why it looks wrong)
    CatmullRom,   // uniform Catmull-Rom (C1; may cusp or loop on uneven spacing)
    Centripetal,  // knot spacing |P_{i+1} - P_i|^0.5: no cusps, no self-intersection
    Tcb,          // Kochanek-Bartels with per-key tension, continuity, bias
    Bezier,       // cubic Hermite with explicit tangents (in/out per key)
};

struct PathKey {
    glm::dvec3 position{0.0};
    // Kochanek-Bartels parameters, used by PathKind::Tcb.
    double tension = 0.0;
    double continuity = 0.0;
    double bias = 0.0;
    // Explicit Hermite tangents dP/dU (per unit of the global parameter),
    // used by PathKind::Bezier.
    std::optional<glm::dvec3> tangent_in;
    std::optional<glm::dvec3> tangent_out;
};

class PathCurve {
public:
    // Throws AnimError (naming the key) on NaN/Inf or fewer than one key.
    PathCurve(std::vector<PathKey> keys, PathKind kind);

    int SegmentCount() const { return segment_count_; }
    double ParameterEnd() const { return static_cast<double>(segment_count_); }
    PathKind kind() const { return kind_; }
    const std::vector<PathKey>& keys() const { return keys_; }

    // U is clamped to [0, ParameterEnd()]. At an integer U the derivatives are
    // those of segment U (the right-hand ones), at ParameterEnd() the last
    // segment's. Step's derivatives are zero. Centripetal segments are
    // parametrised by their knot interval d_i = |P_{i+1} - P_i|^0.5, so the
    // curve is C1 in the knot parameter but only G1 in U: dP/dU jumps by the
    // ratio d_i / d_{i-1} at key i (the direction does not).
    glm::dvec3 Evaluate(double U) const;
    glm::dvec3 Derivative(double U) const;        // dP/dU
    glm::dvec3 SecondDerivative(double U) const;  // d²P/dU²

    // The cubic of segment i in Hermite form (p0, p1 and tangents per unit u).
    // Step segments hold p0 but record the chord (m0 = m1 = p1 - p0) so that
    // ArcLength measures the distance their jumps cover.
    struct Segment {
        glm::dvec3 p0, p1, m0, m1;
    };
    const Segment& segment(int i) const { return segments_[i]; }

private:
    PathKind kind_;
    std::vector<PathKey> keys_;
    std::vector<Segment> segments_;
    int segment_count_ = 0;
};

}  // namespace smear::anim
