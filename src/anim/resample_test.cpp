#include "anim/resample.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "anim/error.h"
#include "anim/transform.h"

namespace smear::anim {
namespace {

constexpr double kPi = std::numbers::pi;

std::array<glm::dvec3, 8> Corners(const Bounds3& b) {
    std::array<glm::dvec3, 8> corners;
    for (int i = 0; i < 8; ++i) {
        corners[i] = glm::dvec3((i & 1) ? b.upper.x : b.lower.x, (i & 2) ? b.upper.y : b.lower.y,
                                (i & 4) ? b.upper.z : b.lower.z);
    }
    return corners;
}

// The test's own measurement, at 97 times per interval (coprime with the
// resampler's 16, so no check time is shared except the steps themselves).
// For a fixed time both transforms are affine in the point, so their
// difference is largest at a corner of the box.
double IndependentDeviation(const TransformAt& motion, double t0, double t1,
                            const std::vector<Transform>& steps, const Bounds3& bounds) {
    const int count = static_cast<int>(steps.size());
    double worst = 0.0;
    for (int i = 0; i + 1 < count; ++i) {
        const double a = t0 + (t1 - t0) * i / (count - 1);
        const double b = t0 + (t1 - t0) * (i + 1) / (count - 1);
        for (int j = 1; j < 97; ++j) {
            const double u = j / 97.0;
            const Transform truth = motion(a + (b - a) * u);
            const Transform piecewise = Interpolate(u, steps[i], steps[i + 1]);
            for (const glm::dvec3& c : Corners(bounds)) {
                worst = std::max(
                    worst, glm::length(TransformPoint(truth, c) - TransformPoint(piecewise, c)));
            }
        }
    }
    return worst;
}

// A random smooth motion: cubic translation, a turn whose angle accelerates
// about a fixed axis after a random base orientation, a slowly changing scale.
struct RandomMotion {
    glm::dvec3 c0, c1, c2, c3;
    Quat base;
    glm::dvec3 axis;
    double angular_speed, angular_acceleration;
    glm::dvec3 scale_rate;

    Transform operator()(double t) const {
        Transform x;
        x.translation = c0 + t * (c1 + t * (c2 + t * c3));
        x.rotation = QuatFromAxisAngle(axis, t * (angular_speed + t * angular_acceleration)) * base;
        x.scale = glm::dvec3(1.0) + t * scale_rate;
        return x;
    }
};

RandomMotion MakeRandomMotion(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto vec = [&](double size) { return glm::dvec3(unit(rng), unit(rng), unit(rng)) * size; };
    RandomMotion m;
    m.c0 = vec(5.0);
    m.c1 = vec(3.0);
    m.c2 = vec(2.0);
    m.c3 = vec(1.0);
    m.base = NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng)));
    m.axis = vec(1.0);
    m.angular_speed = 4.0 * unit(rng);
    m.angular_acceleration = 2.0 * unit(rng);
    m.scale_rate = vec(0.3);
    return m;
}

TEST(Transform, MatrixAgreesWithTransformPoint) {
    std::mt19937_64 rng(0x7e570001);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 500; ++i) {
        Transform t;
        t.translation = {unit(rng) * 10, unit(rng) * 10, unit(rng) * 10};
        t.rotation = NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng)));
        t.scale = {1.5 + unit(rng), 1.5 + unit(rng), 1.5 + unit(rng)};
        const glm::dvec3 p(unit(rng), unit(rng), unit(rng));
        const glm::dvec4 m = ToMatrix(t) * glm::dvec4(p, 1.0);
        // Values up to ~15 through a dozen flops: 1e-13 is ~50 ulps.
        ASSERT_LE(glm::length(glm::dvec3(m) - TransformPoint(t, p)), 1e-13);
        ASSERT_EQ(m.w, 1.0);
    }
    // Scale first, then rotate, then translate: (1,0,0) scaled by 2 on x,
    // turned 90 degrees about z to (0,2,0), moved by (10,0,0).
    const Transform t{{10, 0, 0}, QuatFromAxisAngle({0, 0, 1}, kPi / 2), {2, 3, 4}};
    const glm::dvec3 p = TransformPoint(t, {1, 0, 0});
    EXPECT_NEAR(p.x, 10.0, 1e-15);
    EXPECT_NEAR(p.y, 2.0, 1e-15);
    EXPECT_NEAR(p.z, 0.0, 1e-15);
}

TEST(Transform, ComposeIsParentAfterChildForUniformParentScale) {
    std::mt19937_64 rng(0x7e570002);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 500; ++i) {
        const double parent_scale = 1.5 + unit(rng);
        const Transform parent{{unit(rng), unit(rng), unit(rng)},
                               NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng))),
                               glm::dvec3(parent_scale)};
        const Transform child{{unit(rng), unit(rng), unit(rng)},
                              NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng))),
                              {1.5 + unit(rng), 1.5 + unit(rng), 1.5 + unit(rng)}};
        const glm::dvec3 p(unit(rng), unit(rng), unit(rng));
        const glm::dvec3 nested = TransformPoint(parent, TransformPoint(child, p));
        ASSERT_LE(glm::length(TransformPoint(Compose(parent, child), p) - nested), 1e-13);
        const glm::dmat4 product = ToMatrix(parent) * ToMatrix(child);
        ASSERT_LE(glm::length(glm::dvec3(product * glm::dvec4(p, 1.0)) - nested), 1e-13);
    }
}

TEST(Transform, InterpolateLerpsAndSlerpsWithExactEnds) {
    const Transform a{{0, 0, 0}, Quat(1, 0, 0, 0), {1, 1, 1}};
    const Transform b{{2, 4, 6}, QuatFromAxisAngle({0, 1, 0}, 1.0), {3, 1, 1}};
    const Transform mid = Interpolate(0.5, a, b);
    EXPECT_EQ(mid.translation, glm::dvec3(1, 2, 3));
    EXPECT_EQ(mid.scale, glm::dvec3(2, 1, 1));
    EXPECT_NEAR(AngleBetween(mid.rotation, a.rotation), 0.5, 1e-15);  // exact arithmetic
    EXPECT_EQ(Interpolate(0.0, a, b).rotation, a.rotation);
    EXPECT_EQ(Interpolate(1.0, a, b).translation, b.translation);
    // Short way: 350 degrees one way is 10 degrees the other.
    const Transform c{{0, 0, 0}, QuatFromAxisAngle({0, 1, 0}, glm::radians(350.0)), {1, 1, 1}};
    EXPECT_NEAR(AngleBetween(Interpolate(0.5, a, c).rotation, a.rotation), glm::radians(5.0),
                1e-14);
}

TEST(ResampleUniform, StepsAtEquidistantTimes) {
    struct Case {
        double t0, t1;
        int count;
    };
    const Case cases[] = {
        {0.0, 1.0, 2}, {0.1, 0.7, 5}, {-2.0, 3.0, 129}, {0.3, 0.3, 4}, {1.0, 2.0, 1}};
    for (const Case& c : cases) {
        std::vector<double> times;
        const TransformAt record = [&](double t) {
            times.push_back(t);
            return Transform{{t, 0, 0}};
        };
        const std::vector<Transform> steps = ResampleUniform(record, c.t0, c.t1, c.count);
        ASSERT_EQ(static_cast<int>(steps.size()), c.count);
        ASSERT_EQ(times.size(), steps.size());
        EXPECT_EQ(times.front(), c.t0);
        if (c.count > 1) {
            EXPECT_EQ(times.back(), c.t1);
        }
        for (int i = 0; i < c.count; ++i) {
            const double expected = c.count == 1 ? c.t0 : c.t0 + (c.t1 - c.t0) * i / (c.count - 1);
            EXPECT_NEAR(times[i], expected, 1e-15 * (1 + std::abs(expected)));  // one rounding
            EXPECT_EQ(steps[i].translation.x, times[i]);
        }
    }
}

TEST(ResampleWithinTolerance, RandomMotionsStayWithinToleranceWhenRemeasured) {
    std::mt19937_64 rng(0x7e570003);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double tolerances[] = {1e-2, 3e-3, 1e-3};
    int above_minimum = 0;
    for (int i = 0; i < 30; ++i) {
        const RandomMotion motion = MakeRandomMotion(rng);
        const Bounds3 bounds{{-1 + 0.5 * unit(rng), -1 + 0.5 * unit(rng), -1 + 0.5 * unit(rng)},
                             {1 + 0.5 * unit(rng), 1 + 0.5 * unit(rng), 1 + 0.5 * unit(rng)}};
        const double t0 = unit(rng), t1 = t0 + 0.05 + 0.2 * std::abs(unit(rng));
        const double tolerance = tolerances[i % 3];
        const AdaptiveResampling r =
            ResampleWithinTolerance(motion, t0, t1, bounds, tolerance, 2, 129);
        const int count = static_cast<int>(r.steps.size());
        ASSERT_GE(count, 2);
        ASSERT_LT(count, 129) << "case " << i << " should be resolvable";
        const double measured = IndependentDeviation(motion, t0, t1, r.steps, bounds);
        EXPECT_LE(measured, tolerance) << "case " << i << " with " << count << " steps";
        EXPECT_LE(r.max_deviation, tolerance);
        // The reported deviation is a sample of the same function: close to
        // the denser measurement (within the 1/64 acceptance margin).
        EXPECT_NEAR(r.max_deviation, measured, tolerance / 64) << "case " << i;
        if (count > 2) {
            ++above_minimum;
            // One step fewer does not do: the count really is the fewest.
            const AdaptiveResampling fewer =
                ResampleWithinTolerance(motion, t0, t1, bounds, tolerance, count - 1, count - 1);
            EXPECT_GT(fewer.max_deviation, tolerance * (1 - 1.0 / 64)) << "case " << i;
        }
    }
    EXPECT_GT(above_minimum, 10);  // the sample really exercises the search
}

TEST(ResampleWithinTolerance, StaticMotionNeedsOnlyMinSteps) {
    const Transform still{{1, 2, 3}, QuatFromAxisAngle({1, 1, 0}, 0.3), {2, 2, 2}};
    const TransformAt motion = [&](double) { return still; };
    const Bounds3 bounds{{-1, -1, -1}, {1, 1, 1}};
    for (int min_steps : {1, 2, 5}) {
        const AdaptiveResampling r =
            ResampleWithinTolerance(motion, 0.0, 1.0, bounds, 1e-9, min_steps, 129);
        EXPECT_EQ(static_cast<int>(r.steps.size()), min_steps);
        EXPECT_LE(r.max_deviation, 1e-14);  // slerp of equal rotations renormalises: ulps
    }
}

TEST(ResampleWithinTolerance, LinearTranslationNeedsExactlyTwo) {
    const TransformAt motion = [](double t) {
        return Transform{glm::dvec3(1, -2, 0.5) + t * glm::dvec3(30, 4, -7),
                         QuatFromAxisAngle({0, 0, 1}, 0.2),
                         {1, 2, 3}};
    };
    const AdaptiveResampling r =
        ResampleWithinTolerance(motion, 0.0, 0.5, {{-1, -1, -1}, {1, 1, 1}}, 1e-9);
    EXPECT_EQ(r.steps.size(), 2u);
    EXPECT_LE(r.max_deviation, 1e-13);  // lerp of a line: rounding only
}

TEST(ResampleWithinTolerance, SpinsOfHalfATurnOrMoreNeedMoreThanTwoSteps) {
    // The short-way slerp between two steps 350 degrees apart turns 10 degrees
    // backwards: two steps must fail however loose the tolerance within reason.
    const Bounds3 bounds{{-1, -1, -1}, {1, 1, 1}};
    struct Case {
        double degrees;
        int at_least;
    };
    // Exactly 180 degrees between steps is left out: which way the slerp goes
    // then depends on rounding, and the dense check accepts it when it is right.
    const Case cases[] = {{350, 3}, {200, 3}, {360, 3}, {719, 5}, {170, 2}};
    for (const Case& c : cases) {
        const TransformAt spin = [&](double t) {
            return Transform{{0, 0, 0}, QuatFromAxisAngle({0, 1, 0}, glm::radians(c.degrees) * t)};
        };
        const AdaptiveResampling r = ResampleWithinTolerance(spin, 0.0, 1.0, bounds, 1e-2);
        EXPECT_GE(static_cast<int>(r.steps.size()), c.at_least) << c.degrees;
        EXPECT_LE(IndependentDeviation(spin, 0.0, 1.0, r.steps, bounds), 1e-2) << c.degrees;
        if (c.at_least > 2) {
            const AdaptiveResampling fewer =
                ResampleWithinTolerance(spin, 0.0, 1.0, bounds, 1e-2, 2, c.at_least - 1);
            // A corner sqrt 2 from the axis swept the wrong way: far off.
            EXPECT_GT(fewer.max_deviation, 0.1) << c.degrees;
        }
    }
}

TEST(ResampleWithinTolerance, NeighbouringStepsAreNeverNearlyHalfATurnApart) {
    // At half a turn between steps the slerp direction is decided by the
    // rounding of a dot product near 0 (Embree's in float), so whichever way
    // the check here went, Embree may go the other. A uniform 360 degree spin
    // used to get 3 steps exactly 180 degrees apart.
    const struct {
        double half_size;  // of the cube bounds
        double tolerance;
    } setups[] = {
        {1.0, 1e-2},  // the steps must follow the spin
        {1e-3, 1.0},  // any step count passes the deviation check
    };
    for (const auto& setup : setups) {
        const Bounds3 bounds{glm::dvec3(-setup.half_size), glm::dvec3(setup.half_size)};
        for (const double degrees : {180.0, 360.0, 540.0, 720.0}) {
            const TransformAt spin = [&](double t) {
                return Transform{{0, 0, 0},
                                 QuatFromAxisAngle({0, 1, 0}, glm::radians(degrees) * t)};
            };
            const AdaptiveResampling r =
                ResampleWithinTolerance(spin, 0.0, 1.0, bounds, setup.tolerance);
            EXPECT_LE(IndependentDeviation(spin, 0.0, 1.0, r.steps, bounds), setup.tolerance)
                << degrees;
            for (std::size_t i = 0; i + 1 < r.steps.size(); ++i) {
                // The angle of the rotation from one step to the next.
                const double cos_half =
                    std::fabs(glm::dot(r.steps[i].rotation, r.steps[i + 1].rotation));
                EXPECT_LT(glm::degrees(2.0 * std::acos(std::min(1.0, cos_half))), 175.0)
                    << degrees << " degrees, tolerance " << setup.tolerance << ", steps " << i
                    << " and " << i + 1 << " of " << r.steps.size();
            }
        }
    }
}

TEST(ResampleWithinTolerance, FallsBackToMaxStepsAndReportsDeviation) {
    const TransformAt circle = [](double t) {
        return Transform{{std::cos(6 * t), 0, std::sin(6 * t)}};
    };
    const AdaptiveResampling r =
        ResampleWithinTolerance(circle, 0.0, 1.0, {{0, 0, 0}, {0, 0, 0}}, 1e-12, 2, 8);
    EXPECT_EQ(r.steps.size(), 8u);
    // Chord sag of a unit circle over 6/7 radian: 1 - cos(3/7) = 0.09.
    EXPECT_NEAR(r.max_deviation, 1 - std::cos(3.0 / 7.0),
                1e-12);  // the peak is mid-interval, a check time
}

TEST(ResampleWithinTolerance, RejectsBadArguments) {
    const TransformAt motion = [](double t) { return Transform{{t, 0, 0}}; };
    const Bounds3 box{{-1, -1, -1}, {1, 1, 1}};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        double t0, t1, tolerance;
        int min_steps, max_steps;
        Bounds3 bounds;
    };
    const Case cases[] = {
        {0, 1, 0.0, 2, 129, box},    {0, 1, -1.0, 2, 129, box},
        {0, 1, nan, 2, 129, box},    {0, 1, 1e-3, 0, 129, box},
        {0, 1, 1e-3, 10, 9, box},    {1, 0, 1e-3, 2, 129, box},
        {nan, 1, 1e-3, 2, 129, box}, {0, 1, 1e-3, 2, 129, {{nan, 0, 0}, {1, 1, 1}}},
    };
    for (const Case& c : cases) {
        EXPECT_THROW(ResampleWithinTolerance(motion, c.t0, c.t1, c.bounds, c.tolerance, c.min_steps,
                                             c.max_steps),
                     AnimError);
    }
    EXPECT_THROW(ResampleUniform(motion, 0, 1, 0), AnimError);
}

}  // namespace
}  // namespace smear::anim
