#include "anim/resample.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "anim/error.h"

namespace smear::anim {
namespace {

// Check times per step interval: 16 equal parts (the midpoint is part 8),
// enough to see a slerp taking the short way round a >= 180 degree turn (the
// error is then largest mid-interval) and the sag of a curved path between two
// lerped steps. Endpoints are skipped: there the steps equal the true motion.
constexpr int kChecksPerInterval = 16;

// Between check times 1/16 of an interval apart the error can peak above the
// largest sample by |e''| / 2 * (1/32)^2. Interpolation error is a bump that
// vanishes at both steps, |e''| ~ 8 * peak per interval^2, so the shortfall is
// about peak / 256. Accepting only at tolerance * (1 - 1/64) keeps the true
// maximum under the tolerance with a factor 4 to spare.
constexpr double kAcceptFraction = 1.0 - 1.0 / 64.0;

// Embree slerps between neighbouring steps the short way, deciding which way
// that is from the sign of their float dot product. Steps half a turn apart
// have a dot product near 0, where that sign is rounding noise, so the
// direction Embree takes need not be the one checked here. Steps must be
// less than 175 degrees apart: |cos(half angle)| above cos(87.5 degrees).
constexpr double kMinStepHalfAngleCosine = 0.04361938736533600;  // cos(87.5 deg)

bool StepsTooFarApartToSlerpSafely(const std::vector<Transform>& steps) {
    for (std::size_t i = 0; i + 1 < steps.size(); ++i)
        if (std::fabs(glm::dot(steps[i].rotation, steps[i + 1].rotation)) < kMinStepHalfAngleCosine)
            return true;
    return false;
}

void CheckInterval(double t0, double t1) {
    if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
        throw AnimError("resampling interval [" + std::to_string(t0) + ", " + std::to_string(t1) +
                        "] must be finite with t1 >= t0");
    }
}

double StepTime(double t0, double t1, int i, int count) {
    if (count <= 1) return t0;
    // Exactly t1 at the last step, whatever the rounding of the product.
    if (i == count - 1) return t1;
    return t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(count - 1);
}

std::array<glm::dvec3, 8> Corners(const Bounds3& b) {
    std::array<glm::dvec3, 8> corners;
    for (int i = 0; i < 8; ++i) {
        corners[i] = glm::dvec3((i & 1) ? b.upper.x : b.lower.x, (i & 2) ? b.upper.y : b.lower.y,
                                (i & 4) ? b.upper.z : b.lower.z);
    }
    return corners;
}

double CornerDeviation(const Transform& truth, const Transform& approximation,
                       const std::array<glm::dvec3, 8>& corners) {
    double worst = 0.0;
    for (const glm::dvec3& c : corners) {
        worst = std::max(worst,
                         glm::length(TransformPoint(truth, c) - TransformPoint(approximation, c)));
    }
    return worst;
}

// The largest corner deviation of the piecewise motion through `steps`; stops
// early (returning the first value over `give_up_above`) when only pass/fail
// matters.
double MeasureDeviation(const TransformAt& motion, double t0, double t1,
                        const std::vector<Transform>& steps,
                        const std::array<glm::dvec3, 8>& corners, double give_up_above) {
    const int count = static_cast<int>(steps.size());
    double worst = 0.0;
    if (count == 1) {
        for (int j = 1; j <= kChecksPerInterval; ++j) {
            const double t = t0 + (t1 - t0) * j / kChecksPerInterval;
            worst = std::max(worst, CornerDeviation(motion(t), steps[0], corners));
            if (worst > give_up_above) return worst;
        }
        return worst;
    }
    for (int i = 0; i + 1 < count; ++i) {
        const double a = StepTime(t0, t1, i, count);
        const double b = StepTime(t0, t1, i + 1, count);
        for (int j = 1; j < kChecksPerInterval; ++j) {
            const double u = static_cast<double>(j) / kChecksPerInterval;
            const Transform approximation = Interpolate(u, steps[i], steps[i + 1]);
            worst =
                std::max(worst, CornerDeviation(motion(a + (b - a) * u), approximation, corners));
            if (worst > give_up_above) return worst;
        }
    }
    return worst;
}

}  // namespace

std::vector<Transform> ResampleUniform(const TransformAt& motion, double t0, double t1, int count) {
    CheckInterval(t0, t1);
    if (count < 1) {
        throw AnimError("resampling needs at least one step, got " + std::to_string(count));
    }
    std::vector<Transform> steps;
    steps.reserve(count);
    for (int i = 0; i < count; ++i) steps.push_back(motion(StepTime(t0, t1, i, count)));
    return steps;
}

AdaptiveResampling ResampleWithinTolerance(const TransformAt& motion, double t0, double t1,
                                           const Bounds3& local_bounds, double tolerance,
                                           int min_steps, int max_steps) {
    CheckInterval(t0, t1);
    if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
        throw AnimError("resampling tolerance " + std::to_string(tolerance) +
                        " must be a positive finite distance");
    }
    if (min_steps < 1 || max_steps < min_steps) {
        throw AnimError("resampling step range [" + std::to_string(min_steps) + ", " +
                        std::to_string(max_steps) + "] must satisfy 1 <= min <= max");
    }
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(local_bounds.lower[k]) || !std::isfinite(local_bounds.upper[k])) {
            throw AnimError("resampling bounds must be finite");
        }
    }
    const std::array<glm::dvec3, 8> corners = Corners(local_bounds);
    // Every count in turn, so the answer is the fewest that passes even when
    // the deviation is not monotone in the count (it is not: steps can land
    // on the turning points of a wiggle). Failing counts usually fail on an
    // early check and cost little.
    const double accept = tolerance * kAcceptFraction;
    for (int count = min_steps; count < max_steps; ++count) {
        std::vector<Transform> steps = ResampleUniform(motion, t0, t1, count);
        if (StepsTooFarApartToSlerpSafely(steps)) continue;
        const double deviation = MeasureDeviation(motion, t0, t1, steps, corners, accept);
        if (deviation <= accept) return {std::move(steps), deviation};
    }
    std::vector<Transform> steps = ResampleUniform(motion, t0, t1, max_steps);
    const double deviation = MeasureDeviation(motion, t0, t1, steps, corners, HUGE_VAL);
    return {std::move(steps), deviation};
}

}  // namespace smear::anim
