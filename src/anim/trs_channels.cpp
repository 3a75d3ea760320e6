#include "anim/trs_channels.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "anim/error.h"

namespace smear::anim {
namespace {

// Shortest text that reads back as the same number; key times read from
// float32 files print as the float they were ("0.53", not 0.5299999713897705).
std::string Number(double value) {
    char buffer[64];
    const auto as_float = static_cast<float>(value);
    const auto result = static_cast<double>(as_float) == value
                            ? std::to_chars(buffer, buffer + sizeof buffer, as_float)
                            : std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool IsFinite(const Quat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

[[noreturn]] void KeyError(size_t index, const std::string& what) {
    throw AnimError("key " + std::to_string(index) + ": " + what, static_cast<int>(index));
}

template <typename T>
void ValidateCommon(const KeySampler<T>& s) {
    if (s.times.empty()) throw AnimError("a sampler needs at least one key, got none");
    if (s.values.size() != s.times.size())
        throw AnimError(std::to_string(s.times.size()) + " key times but " +
                        std::to_string(s.values.size()) + " values");
    const bool cubic = s.interpolation == SamplerInterpolation::CubicSpline;
    const size_t tangents = cubic ? s.times.size() : 0;
    if (s.in_tangents.size() != tangents || s.out_tangents.size() != tangents)
        throw AnimError(cubic ? "cubic-spline keys need an in- and an out-tangent each"
                              : "only cubic-spline samplers have tangents");
    for (size_t k = 0; k < s.times.size(); ++k) {
        if (!std::isfinite(s.times[k]))
            KeyError(k, "time " + Number(s.times[k]) + " is not finite");
        if (k > 0 && !(s.times[k] > s.times[k - 1]))
            KeyError(k, "time " + Number(s.times[k]) + " is not after key " +
                            std::to_string(k - 1) + "'s time " + Number(s.times[k - 1]));
        if (!IsFinite(s.values[k])) KeyError(k, "value is not finite");
        if (cubic && (!IsFinite(s.in_tangents[k]) || !IsFinite(s.out_tangents[k])))
            KeyError(k, "tangent is not finite");
    }
}

// The key whose interval holds `time`: times[k] <= time < times[k + 1], and
// the interpolation parameter in it. Outside the keys, clamped to the ends
// (u = 0 at the first key, the last key with u = 0 past the end).
struct Where {
    size_t key;
    double u;
    double interval;  // t_{k+1} - t_k, 0 at the ends
};

template <typename T>
Where Locate(const KeySampler<T>& s, double time) {
    if (!std::isfinite(time)) throw AnimError("time " + Number(time) + " is not finite");
    const std::vector<double>& t = s.times;
    if (time <= t.front()) return {0, 0.0, 0.0};
    if (time >= t.back()) return {t.size() - 1, 0.0, 0.0};
    const size_t k =
        static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
    const double interval = t[k + 1] - t[k];
    return {k, (time - t[k]) / interval, interval};
}

// Appendix C's cubic Hermite spline: tangents are per second, so they are
// scaled by the interval t_d to become per-unit-parameter tangents.
template <typename T>
T Hermite(const KeySampler<T>& s, const Where& w) {
    const double u = w.u, u2 = u * u, u3 = u2 * u;
    const double td = w.interval;
    const T& v0 = s.values[w.key];
    const T& b0 = s.out_tangents[w.key];
    const T& v1 = s.values[w.key + 1];
    const T& a1 = s.in_tangents[w.key + 1];
    return (2.0 * u3 - 3.0 * u2 + 1.0) * v0 + (td * (u3 - 2.0 * u2 + u)) * b0 +
           (-2.0 * u3 + 3.0 * u2) * v1 + (td * (u3 - u2)) * a1;
}

template <typename T>
bool SameRotationOrValue(const T& a, const T& b) {
    return a == b;
}
template <>
bool SameRotationOrValue<Quat>(const Quat& a, const Quat& b) {
    return a == b || a == -b;  // q and -q are one rotation
}

template <typename T>
bool SamplerIsStatic(const KeySampler<T>& s, const T& zero) {
    for (const T& v : s.values)
        if (!SameRotationOrValue(v, s.values.front())) return false;
    for (const T& a : s.in_tangents)
        if (!(a == zero)) return false;
    for (const T& b : s.out_tangents)
        if (!(b == zero)) return false;
    return true;
}

template <typename T>
std::string DescribeSampler(const char* name, const KeySampler<T>& s) {
    return std::string(name) + " " + std::string(SamplerInterpolationName(s.interpolation)) + " (" +
           std::to_string(s.times.size()) + (s.times.size() == 1 ? " key)" : " keys)");
}

}  // namespace

std::string_view SamplerInterpolationName(SamplerInterpolation interpolation) {
    switch (interpolation) {
        case SamplerInterpolation::Step:
            return "step";
        case SamplerInterpolation::Linear:
            return "linear";
        case SamplerInterpolation::CubicSpline:
            return "cubic-spline";
    }
    return "?";
}

void ValidateSampler(Vec3Sampler& sampler) {
    ValidateCommon(sampler);
}

void ValidateSampler(QuatSampler& sampler) {
    ValidateCommon(sampler);
    if (sampler.interpolation == SamplerInterpolation::CubicSpline) return;
    for (size_t k = 0; k < sampler.values.size(); ++k)
        sampler.values[k] = NormalizeOrThrow(sampler.values[k], static_cast<int>(k));
}

glm::dvec3 Sample(const Vec3Sampler& s, double time) {
    const Where w = Locate(s, time);
    if (w.interval == 0.0) return s.values[w.key];
    switch (s.interpolation) {
        case SamplerInterpolation::Step:
            return s.values[w.key];
        case SamplerInterpolation::Linear:
            return (1.0 - w.u) * s.values[w.key] + w.u * s.values[w.key + 1];
        case SamplerInterpolation::CubicSpline:
            return Hermite(s, w);
    }
    return s.values[w.key];
}

Quat Sample(const QuatSampler& s, double time) {
    const Where w = Locate(s, time);
    const bool cubic = s.interpolation == SamplerInterpolation::CubicSpline;
    if (w.interval == 0.0 || s.interpolation == SamplerInterpolation::Step)
        return cubic ? NormalizeOrThrow(s.values[w.key]) : s.values[w.key];
    if (!cubic) return Slerp(w.u, s.values[w.key], s.values[w.key + 1]);
    // Componentwise Hermite, then normalised, as the spec says. A result of
    // zero length (tangents that cancel the values exactly) has no rotation;
    // the nearer key's is the continuous choice.
    const Quat q = Hermite(s, w);
    const double length = std::sqrt(glm::dot(q, q));
    if (length > 0.0 && std::isfinite(length)) return q / length;
    return NormalizeOrThrow(s.values[w.u < 0.5 ? w.key : w.key + 1]);
}

TrsChannels::TrsChannels(Transform rest, std::optional<Vec3Sampler> translation,
                         std::optional<QuatSampler> rotation, std::optional<Vec3Sampler> scale)
    : rest_(rest),
      translation_(std::move(translation)),
      rotation_(std::move(rotation)),
      scale_(std::move(scale)) {
    if (!IsFinite(rest_.translation) || !IsFinite(rest_.scale))
        throw AnimError("rest translation or scale is not finite");
    rest_.rotation = NormalizeOrThrow(rest_.rotation);
    const auto validate = [](auto& sampler, const char* name) {
        try {
            ValidateSampler(sampler);
        } catch (const AnimError& e) {
            throw AnimError(std::string(name) + " " + e.what(), e.key_index());
        }
    };
    bool any = false;
    const auto span = [&](const auto& s) {
        start_time_ = any ? std::min(start_time_, s.times.front()) : s.times.front();
        end_time_ = any ? std::max(end_time_, s.times.back()) : s.times.back();
        any = true;
    };
    if (translation_) {
        validate(*translation_, "translation");
        span(*translation_);
        is_static_ = is_static_ && SamplerIsStatic(*translation_, glm::dvec3(0.0));
    }
    if (rotation_) {
        validate(*rotation_, "rotation");
        span(*rotation_);
        is_static_ = is_static_ && SamplerIsStatic(*rotation_, Quat(0.0, 0.0, 0.0, 0.0));
    }
    if (scale_) {
        validate(*scale_, "scale");
        span(*scale_);
        is_static_ = is_static_ && SamplerIsStatic(*scale_, glm::dvec3(0.0));
    }
}

Transform TrsChannels::Evaluate(double time) const {
    if (!std::isfinite(time)) throw AnimError("time " + Number(time) + " is not finite");
    Transform t = rest_;
    if (translation_) t.translation = Sample(*translation_, time);
    if (rotation_) t.rotation = Sample(*rotation_, time);
    if (scale_) t.scale = Sample(*scale_, time);
    return t;
}

std::string TrsChannels::Describe() const {
    std::string text;
    const auto add = [&text](const std::string& part) {
        text += (text.empty() ? "" : ", ") + part;
    };
    if (translation_) add(DescribeSampler("translation", *translation_));
    if (rotation_) add(DescribeSampler("rotation", *rotation_));
    if (scale_) add(DescribeSampler("scale", *scale_));
    if (text.empty()) return "static";
    return text + ", t " + Number(start_time_) + ".." + Number(end_time_) + " s";
}

}  // namespace smear::anim
