// TrsChannels: validation, static detection and the summary text. The
// interpolation itself is checked against the glTF specification's formulas
// through real files in src/gltf/animation_test.cpp.

#include "anim/trs_channels.h"

#include <gtest/gtest.h>

#include <limits>

#include "anim/error.h"

namespace smear::anim {
namespace {

Vec3Sampler Linear(std::vector<double> times, std::vector<glm::dvec3> values) {
    Vec3Sampler s;
    s.interpolation = SamplerInterpolation::Linear;
    s.times = std::move(times);
    s.values = std::move(values);
    return s;
}

TEST(TrsChannels, DefaultIsTheIdentityForever) {
    const TrsChannels c;
    EXPECT_TRUE(c.IsStatic());
    const Transform t = c.Evaluate(123.0);
    EXPECT_EQ(t.translation, glm::dvec3(0));
    EXPECT_EQ(t.scale, glm::dvec3(1));
    EXPECT_EQ(t.rotation, Quat(1, 0, 0, 0));
    EXPECT_EQ(c.Describe(), "static");
}

TEST(TrsChannels, InvalidSamplersNameTheChannelAndKey) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Row {
        const char* name;
        std::optional<Vec3Sampler> translation;
        std::optional<QuatSampler> rotation;
        const char* message;
        int key;
    };
    QuatSampler zero;
    zero.times = {0, 1};
    zero.values = {Quat(1, 0, 0, 0), Quat(0, 0, 0, 0)};
    QuatSampler cubic_without_tangents;
    cubic_without_tangents.interpolation = SamplerInterpolation::CubicSpline;
    cubic_without_tangents.times = {0};
    cubic_without_tangents.values = {Quat(1, 0, 0, 0)};
    const Row rows[] = {
        {"equal times", Linear({0, 1, 1}, {{}, {}, {}}), std::nullopt,
         "translation key 2: time 1 is not after key 1's time 1", 2},
        {"NaN time", Linear({0, nan}, {{}, {}}), std::nullopt,
         "translation key 1: time nan is not finite", 1},
        {"NaN value", Linear({0, 1}, {{}, {nan, 0, 0}}), std::nullopt,
         "translation key 1: value is not finite", 1},
        {"fewer values than times", Linear({0, 1}, {{}}), std::nullopt,
         "translation 2 key times but 1 values", -1},
        {"no keys", Linear({}, {}), std::nullopt, "translation a sampler needs at least one key",
         -1},
        {"zero quaternion", std::nullopt, zero, "rotation", 1},
        {"cubic without tangents", std::nullopt, cubic_without_tangents,
         "rotation cubic-spline keys need an in- and an out-tangent each", -1},
    };
    for (const Row& r : rows) {
        try {
            TrsChannels(Transform{}, r.translation, r.rotation, std::nullopt);
            ADD_FAILURE() << r.name << ": accepted";
        } catch (const AnimError& e) {
            EXPECT_NE(std::string(e.what()).find(r.message), std::string::npos)
                << r.name << ": " << e.what();
            EXPECT_EQ(e.key_index(), r.key) << r.name;
        }
    }
}

TEST(TrsChannels, StaticWhenNoSamplerChangesItsValue) {
    // Keys that repeat one value (rotations up to sign) do not move.
    QuatSampler same_rotation;
    same_rotation.times = {0, 1};
    same_rotation.values = {Quat(0, 0, 1, 0), Quat(0, 0, -1, 0)};
    EXPECT_TRUE(TrsChannels({}, Linear({0, 1}, {{1, 2, 3}, {1, 2, 3}}), same_rotation, std::nullopt)
                    .IsStatic());
    EXPECT_FALSE(TrsChannels({}, Linear({0, 1}, {{1, 2, 3}, {1, 2, 4}}), std::nullopt, std::nullopt)
                     .IsStatic());
    // Equal values with a non-zero tangent still move between the keys.
    Vec3Sampler cubic = Linear({0, 1}, {{0, 0, 0}, {0, 0, 0}});
    cubic.interpolation = SamplerInterpolation::CubicSpline;
    cubic.in_tangents = {{0, 0, 0}, {0, 0, 0}};
    cubic.out_tangents = {{1, 0, 0}, {0, 0, 0}};
    const TrsChannels moving({}, cubic, std::nullopt, std::nullopt);
    EXPECT_FALSE(moving.IsStatic());
    EXPECT_GT(moving.Evaluate(0.5).translation.x, 0.0);
}

TEST(TrsChannels, SpanAndSummaryCoverEveryChannel) {
    Vec3Sampler step = Linear({0.5, 2.0}, {{}, {1, 1, 1}});
    step.interpolation = SamplerInterpolation::Step;
    const TrsChannels c({}, Linear({1, 3}, {{}, {1, 0, 0}}), std::nullopt, step);
    EXPECT_EQ(c.StartTime(), 0.5);
    EXPECT_EQ(c.EndTime(), 3.0);
    EXPECT_EQ(c.Describe(), "translation linear (2 keys), scale step (2 keys), t 0.5..3 s");
    EXPECT_THROW(c.Evaluate(std::numeric_limits<double>::infinity()), AnimError);
}

}  // namespace
}  // namespace smear::anim
