#pragma once
// Per-property keyframe channels, as glTF 2.0 animates a node: translation,
// rotation and scale each have their own sampler with its own key times and
// interpolation, unlike a Track whose keys carry every property at once.
// Interpolation follows the glTF 2.0 specification, Appendix C, exactly.

#include <optional>
#include <string>
#include <vector>

#include "anim/rotation.h"
#include "anim/transform.h"

namespace smear::anim {

enum class SamplerInterpolation {
    Step,         // the value of the last key at or before the time
    Linear,       // lerp; rotations slerped on the short arc
    CubicSpline,  // cubic Hermite with per-key in/out tangents, scaled by the key interval
};

// One glTF animation sampler. Times strictly increasing; before the first key
// the first value holds, after the last the last value holds (the spec's
// clamping). CubicSpline keys also carry a_k (in_tangents) and b_k
// (out_tangents), one per key, in value units per second.
template <typename T>
struct KeySampler {
    SamplerInterpolation interpolation = SamplerInterpolation::Linear;
    std::vector<double> times;
    std::vector<T> values;
    std::vector<T> in_tangents;   // CubicSpline only
    std::vector<T> out_tangents;  // CubicSpline only
};
using Vec3Sampler = KeySampler<glm::dvec3>;
using QuatSampler = KeySampler<Quat>;

// Throws AnimError naming the key (AnimError::key_index) when times are not
// finite or not strictly increasing, a value or tangent is not finite, the
// tangent counts do not match the keys, or (Step and Linear rotations) a
// quaternion has zero length. Linear and Step rotations are normalised in
// place; CubicSpline rotations are left alone, since their tangents are not
// unit quaternions and the spec normalises the interpolated result instead.
void ValidateSampler(Vec3Sampler& sampler);
void ValidateSampler(QuatSampler& sampler);

// Appendix C evaluation at `time` (finite; AnimError otherwise).
glm::dvec3 Sample(const Vec3Sampler& sampler, double time);
Quat Sample(const QuatSampler& sampler, double time);

std::string_view SamplerInterpolationName(SamplerInterpolation interpolation);

class TrsChannels {
public:
    TrsChannels() = default;  // the identity, forever
    // `rest` gives every property that has no sampler (a glTF node's own
    // translation, rotation and scale). Samplers are validated
    // (ValidateSampler); the AnimError's message names the channel.
    TrsChannels(Transform rest, std::optional<Vec3Sampler> translation,
                std::optional<QuatSampler> rotation, std::optional<Vec3Sampler> scale);

    // Throws AnimError for a non-finite time. No allocation; O(log keys).
    Transform Evaluate(double time) const;

    // No sampler changes its value: one Embree time step is enough.
    bool IsStatic() const { return is_static_; }
    // The keyed span over every channel ([0, 0] when none is animated).
    double StartTime() const { return start_time_; }
    double EndTime() const { return end_time_; }

    const Transform& rest() const { return rest_; }
    const std::optional<Vec3Sampler>& translation() const { return translation_; }
    const std::optional<QuatSampler>& rotation() const { return rotation_; }
    const std::optional<Vec3Sampler>& scale() const { return scale_; }

    // "translation linear (5 keys), rotation cubic-spline (3 keys), t 0..2 s"
    // or "static", for summaries.
    std::string Describe() const;

private:
    Transform rest_;
    std::optional<Vec3Sampler> translation_;
    std::optional<QuatSampler> rotation_;
    std::optional<Vec3Sampler> scale_;
    bool is_static_ = true;
    double start_time_ = 0.0;
    double end_time_ = 0.0;
};

}  // namespace smear::anim
