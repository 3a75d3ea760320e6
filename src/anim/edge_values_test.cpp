// Inputs the track fuzzer (fuzz/track_fuzzer.cpp) found to hang or to
// produce NaN, each now either evaluated to finite values or rejected with
// AnimError. The raw fuzzer inputs are in fuzz/regressions/track/.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "anim/error.h"
#include "anim/rotation.h"
#include "anim/speed.h"
#include "anim/track.h"

namespace smear::anim {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kDenormal = std::numeric_limits<double>::denorm_min();

TrackKey Key(double time, glm::dvec3 position) {
    TrackKey k;
    k.time = time;
    k.position = position;
    return k;
}

bool Finite(const Transform& t) {
    return std::isfinite(t.translation.x + t.translation.y + t.translation.z) &&
           std::isfinite(t.rotation.w + t.rotation.x + t.rotation.y + t.rotation.z) &&
           std::isfinite(t.scale.x + t.scale.y + t.scale.z);
}

struct RejectedCase {
    const char* name;
    std::vector<TrackKey> keys;
    TrackSettings settings;
    const char* message_part;
};

std::vector<RejectedCase> RejectedCases() {
    std::vector<RejectedCase> cases;
    {
        // |P'|² overflows: the adaptive arc-length quadrature used to halve
        // its NaN budget 2^50 times (a hang).
        RejectedCase c{"position so large its length overflows", {}, {}, "beyond +-1e+100"};
        c.keys = {Key(100, {100, 100, 1e300}), Key(110, {-57, -57, 100})};
        c.settings.path = PathKind::Linear;
        c.settings.timing = TimingMode::ArcLength;
        cases.push_back(c);
    }
    {
        RejectedCase c{"Bezier tangent at the largest double", {}, {}, "tangent_in"};
        c.keys = {Key(92, {92, 92, 100}), Key(101, {-48, -21, -1}), Key(102, {0, 0, 0})};
        c.keys[1].tangent_in = glm::dvec3(46, kMax, 1e12);
        c.settings.path = PathKind::Bezier;
        c.settings.orientation = OrientationMode::Squad;
        cases.push_back(c);
    }
    {
        RejectedCase c{"scale at minus the largest double", {}, {}, "scale"};
        c.keys = {Key(45, {93, 33, 5}), Key(50, {-29, -82, -69})};
        c.keys[0].scale = glm::dvec3(-kMax, 2.8, 7.8);
        cases.push_back(c);
    }
    {
        RejectedCase c{"key time at the largest double", {}, {}, "time"};
        c.keys = {Key(-80, {0, 0, 0}), Key(kMax, {1, 0, 0})};
        cases.push_back(c);
    }
    {
        // 1 / (t1 - t0) is Inf: every u in the segment would be NaN.
        RejectedCase c{"key times one denormal apart", {}, {}, "too close"};
        c.keys = {Key(0, {0, 0, 0}), Key(kDenormal, {1, 0, 0})};
        cases.push_back(c);
    }
    {
        RejectedCase c{"speed table with speeds whose area overflows", {}, {}, "too large"};
        c.keys = {Key(0, {0, 0, 0}), Key(1, {1, 0, 0})};
        c.settings.timing = TimingMode::ArcLength;
        c.settings.speed.kind = SpeedKind::Table;
        c.settings.speed.table = {{0.0, kMax}, {0.5, kMax}, {1.0, kMax}};
        cases.push_back(c);
    }
    {
        // The slope between the two points is Inf: distance came out -Inf.
        RejectedCase c{"speed table points a denormal apart", {}, {}, "too close"};
        c.keys = {Key(0, {0, 0, 0}), Key(1, {1, 0, 0})};
        c.settings.timing = TimingMode::ArcLength;
        c.settings.speed.kind = SpeedKind::Table;
        c.settings.speed.table = {{0.0, 1.0}, {kDenormal, 0.0}, {1.0, 1.0}};
        cases.push_back(c);
    }
    return cases;
}

TEST(EdgeValues, RejectedWithAnAnimErrorNamingTheValue) {
    for (const RejectedCase& c : RejectedCases()) {
        SCOPED_TRACE(c.name);
        try {
            const Track track(c.keys, c.settings);
            ADD_FAILURE() << "accepted; evaluates to x = " << track.Evaluate(0.5).translation.x;
        } catch (const AnimError& e) {
            EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos) << e.what();
        }
    }
}

TEST(EdgeValues, DenormalQuaternionNormalisesToAUnitRotation) {
    // 1 / denorm_min overflows to Inf; the normalisation used to multiply by
    // it and return NaN.
    const Quat q = NormalizeOrThrow(Quat(0.0, 0.0, 0.0, kDenormal));
    EXPECT_EQ(q, Quat(0.0, 0.0, 0.0, 1.0));
    std::vector<TrackKey> keys = {Key(89, {99, -20, 100}), Key(99, {-66, -95, 100}),
                                  Key(103, {99, 1e12, 1e12})};
    keys[0].rotation = Quat(0.0, 0.0, 0.0, kDenormal);
    keys[1].rotation = Quat(1.0, -0.3, -0.94, 1e12);
    TrackSettings settings;
    settings.path = PathKind::Step;
    settings.orientation = OrientationMode::Squad;
    const Track track(keys, settings);
    for (double t : {63.4, 89.0, 95.0, 99.0, 101.0, 103.0})
        EXPECT_TRUE(Finite(track.Evaluate(t))) << "t = " << t;
}

TEST(EdgeValues, LinearExtrapolationBeyondDoubleRangeThrows) {
    TrackSettings settings;
    settings.extrapolation = Extrapolation::Linear;
    const Track track({Key(0, {0, 0, 0}), Key(1, {1e10, 0, 0})}, settings);
    EXPECT_TRUE(Finite(track.Evaluate(1e6)));
    EXPECT_THROW((void)track.Evaluate(kMax), AnimError);
    EXPECT_THROW((void)track.Evaluate(-kMax), AnimError);
}

TEST(EdgeValues, LargestAcceptedValuesStillEvaluateFinitely) {
    // Positions, tangents and times at the accepted bound (1e100), on every
    // path kind: the bound is low enough that nothing overflows.
    for (PathKind path : {PathKind::Step, PathKind::Linear, PathKind::CatmullRom,
                          PathKind::Centripetal, PathKind::Tcb, PathKind::Bezier}) {
        SCOPED_TRACE(static_cast<int>(path));
        std::vector<TrackKey> keys = {Key(-1e100, {1e100, -1e100, 1e100}),
                                      Key(0, {-1e100, 1e100, 0}),
                                      Key(1e100, {1e100, 1e100, 1e100})};
        keys[1].tangent_in = glm::dvec3(1e100);
        keys[1].tangent_out = glm::dvec3(-1e100);
        keys[2].scale = glm::dvec3(1e100);
        TrackSettings settings;
        settings.path = path;
        settings.timing = TimingMode::ArcLength;
        const Track track(keys, settings);
        EXPECT_TRUE(std::isfinite(track.PathLength()));
        for (double t : {-1e100, -3e99, 0.0, 5e99, 1e100})
            EXPECT_TRUE(Finite(track.Evaluate(t))) << "t = " << t;
    }
}

}  // namespace
}  // namespace smear::anim
