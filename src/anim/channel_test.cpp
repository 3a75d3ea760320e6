#include "anim/channel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "anim/error.h"

namespace smear::anim {
namespace {

const ChannelInterpolation kAllInterpolations[] = {
    ChannelInterpolation::Step, ChannelInterpolation::Linear, ChannelInterpolation::CatmullRom};

// Unevenly spaced parameters (intervals from 0.01 to 2) with random values.
template <typename T>
std::vector<typename Channel<T>::Key> RandomKeys(std::mt19937_64& rng, int count,
                                                 T (*value)(std::mt19937_64&)) {
    std::uniform_real_distribution<double> log_interval(-2.0, 0.3);
    std::vector<typename Channel<T>::Key> keys;
    double p = -1.0;
    for (int i = 0; i < count; ++i) {
        keys.push_back({p, value(rng)});
        p += std::pow(10.0, log_interval(rng));
    }
    return keys;
}

double RandomScalar(std::mt19937_64& rng) {
    return std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
}
glm::dvec3 RandomVec3(std::mt19937_64& rng) {
    return {RandomScalar(rng), RandomScalar(rng), RandomScalar(rng)};
}
glm::dvec4 RandomVec4(std::mt19937_64& rng) {
    return {RandomScalar(rng), RandomScalar(rng), RandomScalar(rng), RandomScalar(rng)};
}

double Distance(double a, double b) {
    return std::abs(a - b);
}
template <int N>
double Distance(const glm::vec<N, double>& a, const glm::vec<N, double>& b) {
    return glm::length(a - b);
}

template <typename T>
void ExpectPassesThroughKeys(T (*value)(std::mt19937_64&)) {
    std::mt19937_64 rng(17);
    for (ChannelInterpolation interpolation : kAllInterpolations) {
        for (int trial = 0; trial < 10; ++trial) {
            const auto keys = RandomKeys<T>(rng, 1 + trial, value);
            const Channel<T> channel(keys, interpolation);
            for (const auto& key : keys) {
                // Hermite and lerp weights are exactly 0/1 at a key.
                EXPECT_NEAR(Distance(channel.Evaluate(key.parameter), key.value), 0.0, 1e-14)
                    << "interpolation " << static_cast<int>(interpolation);
            }
            // Holds the end values outside the keys.
            EXPECT_EQ(channel.Evaluate(keys.front().parameter - 5.0), keys.front().value);
            EXPECT_EQ(channel.Evaluate(keys.back().parameter + 5.0), keys.back().value);
        }
    }
}

TEST(ChannelTest, PassesThroughKeysAndHoldsOutside) {
    ExpectPassesThroughKeys<double>(&RandomScalar);
    ExpectPassesThroughKeys<glm::dvec3>(&RandomVec3);
    ExpectPassesThroughKeys<glm::dvec4>(&RandomVec4);
}

TEST(ChannelTest, StepHoldsUntilTheNextKey) {
    const Channel<double> channel({{0.0, 1.0}, {1.0, 5.0}, {3.0, -2.0}},
                                  ChannelInterpolation::Step);
    struct Case {
        double parameter, value;
    };
    const Case cases[] = {{-1.0, 1.0}, {0.0, 1.0}, {0.5, 1.0},  {std::nextafter(1.0, 0.0), 1.0},
                          {1.0, 5.0},  {2.9, 5.0}, {3.0, -2.0}, {10.0, -2.0}};
    for (const Case& c : cases) EXPECT_EQ(channel.Evaluate(c.parameter), c.value) << c.parameter;
}

TEST(ChannelTest, LinearInterpolatesByParameter) {
    const Channel<glm::dvec3> channel({{0.0, {0, 0, 0}}, {2.0, {2, 4, 6}}, {2.5, {0, 0, 0}}},
                                      ChannelInterpolation::Linear);
    struct Case {
        double parameter;
        glm::dvec3 value;
    };
    const Case cases[] = {{1.0, {1, 2, 3}}, {0.5, {0.5, 1, 1.5}}, {2.25, {1, 2, 3}}};
    for (const Case& c : cases)
        EXPECT_NEAR(Distance(channel.Evaluate(c.parameter), c.value), 0.0, 1e-15) << c.parameter;
}

TEST(ChannelTest, CatmullRomIsC1InTheParameterAtInteriorKeys) {
    std::mt19937_64 rng(23);
    for (int trial = 0; trial < 20; ++trial) {
        const auto keys = RandomKeys<glm::dvec3>(rng, 3 + trial % 5, &RandomVec3);
        const Channel<glm::dvec3> channel(keys, ChannelInterpolation::CatmullRom);
        for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
            // One-sided differences of step h; each differs from its one-sided
            // derivative by h |v''| / 2, |v''| < 6 * 3 * 2 / 0.01² ~ 4e5 in the
            // worst random case, so h = 1e-9 bounds the gap by ~2e-4 while
            // rounding adds eps |v| / h ~ 1e-6. A kink (C0 only) would show
            // as a gap of the order of the slopes themselves (~1 to 100).
            const double h = 1e-9, p = keys[i].parameter;
            const glm::dvec3 left = (channel.Evaluate(p) - channel.Evaluate(p - h)) / h;
            const glm::dvec3 right = (channel.Evaluate(p + h) - channel.Evaluate(p)) / h;
            EXPECT_NEAR(glm::length(left - right), 0.0, 1e-3 * (1.0 + glm::length(left)))
                << "trial " << trial << " key " << i;
        }
    }
}

// Time-aware Catmull-Rom gives every interior key the derivative of the
// parabola through it and its neighbours. On keys sampled from a quadratic
// that derivative is exact, and a cubic Hermite segment with exact end values
// and derivatives reproduces a quadratic: the segments between interior keys
// are the quadratic itself, however unevenly the keys are spaced. (The
// uniform-in-index form fails this for any uneven spacing.)
TEST(ChannelTest, CatmullRomReproducesQuadraticsBetweenInteriorKeys) {
    const auto f = [](double t) { return 2.0 * t * t - 3.0 * t + 1.0; };
    const std::vector<double> parameters = {0.0, 0.1, 2.0, 2.05, 5.0};
    std::vector<Channel<double>::Key> keys;
    for (double p : parameters) keys.push_back({p, f(p)});
    const Channel<double> channel(keys, ChannelInterpolation::CatmullRom);
    for (int k = 0; k <= 1000; ++k) {
        const double p = 0.1 + (2.05 - 0.1) * k / 1000.0;
        // Rounding only: a few operations on values below 50.
        EXPECT_NEAR(channel.Evaluate(p), f(p), 1e-12) << "p = " << p;
    }
}

// Keys rising then holding: 0 at t=0, 1 at t=1, 1 at t=1.01, 1 at t=3. Uniform
// Catmull-Rom in the key index gives key 1 the tangent (1 - 0) / 2 per index,
// i.e. 50 per unit parameter across the 0.01-long interval, and overshoots
// by ~0.07 there. The time-aware spline stays within 1e-3 of the plateau.
TEST(ChannelTest, CatmullRomDoesNotOvershootNextToAShortInterval) {
    const std::vector<Channel<double>::Key> keys = {
        {0.0, 0.0}, {1.0, 1.0}, {1.01, 1.0}, {3.0, 1.0}};
    const Channel<double> channel(keys, ChannelInterpolation::CatmullRom);
    // Uniform-in-index Catmull-Rom on the short interval, written out here for
    // the contrast: Hermite with tangents (v_{i+1} - v_{i-1}) / 2 per index.
    const auto uniform_on_short_interval = [](double u) {
        const double m0 = (1.0 - 0.0) / 2.0, m1 = (1.0 - 1.0) / 2.0;
        const double u2 = u * u, u3 = u2 * u;
        return (2 * u3 - 3 * u2 + 1) * 1.0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * 1.0 +
               (u3 - u2) * m1;
    };
    double channel_overshoot = 0.0, uniform_overshoot = 0.0;
    for (int k = 0; k <= 1000; ++k) {
        const double u = k / 1000.0;
        channel_overshoot = std::max(channel_overshoot, channel.Evaluate(1.0 + 0.01 * u) - 1.0);
        uniform_overshoot = std::max(uniform_overshoot, uniform_on_short_interval(u) - 1.0);
    }
    EXPECT_GT(uniform_overshoot, 0.05);
    EXPECT_LT(channel_overshoot, 1e-3);
}

TEST(ChannelTest, SingleKeyIsConstant) {
    const Channel<glm::dvec4> channel({{2.0, {1, 2, 3, 4}}}, ChannelInterpolation::CatmullRom);
    for (double p : {-1.0, 2.0, 7.0}) EXPECT_EQ(channel.Evaluate(p), glm::dvec4(1, 2, 3, 4));
}

TEST(ChannelTest, EmptyChannelRefusesToEvaluate) {
    const Channel<double> channel;
    EXPECT_TRUE(channel.empty());
    EXPECT_THROW(channel.Evaluate(0.0), AnimError);
}

TEST(ChannelTest, RejectsBadKeysNamingTheKey) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        const char* name;
        std::vector<Channel<glm::dvec3>::Key> keys;
        int bad_key;
        const char* expected_text;
    };
    const Case cases[] = {
        {"equal parameters",
         {{0, {0, 0, 0}}, {1, {0, 0, 0}}, {1, {1, 1, 1}}},
         2,
         "key 2: parameter 1 must be greater than the previous key's 1"},
        {"decreasing parameters", {{0, {0, 0, 0}}, {-1, {0, 0, 0}}}, 1, "key 1: parameter -1"},
        {"NaN value", {{0, {0, 0, 0}}, {1, {0, nan, 0}}}, 1, "key 1: value"},
        {"NaN parameter", {{nan, {0, 0, 0}}, {1, {0, 0, 0}}}, 0, "key 0: parameter"},
    };
    for (const Case& c : cases) {
        try {
            const Channel<glm::dvec3> channel(c.keys, ChannelInterpolation::Linear);
            ADD_FAILURE() << c.name << ": accepted";
        } catch (const AnimError& e) {
            EXPECT_EQ(e.key_index(), c.bad_key) << c.name;
            EXPECT_NE(std::string(e.what()).find(c.expected_text), std::string::npos)
                << c.name << ": " << e.what();
        }
    }
}

}  // namespace
}  // namespace smear::anim
