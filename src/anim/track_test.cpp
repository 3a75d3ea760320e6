#include "anim/track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "anim/error.h"
#include "anim/resample.h"

namespace smear::anim {
namespace {

constexpr double kPi = std::numbers::pi;

double QuatDistance(const Quat& a, const Quat& b) {
    const Quat d = a - b, s = a + b;
    return std::min(std::sqrt(glm::dot(d, d)), std::sqrt(glm::dot(s, s)));
}

Quat AboutY(double degrees) {
    return QuatFromAxisAngle({0, 1, 0}, glm::radians(degrees));
}
Quat AboutZ(double degrees) {
    return QuatFromAxisAngle({0, 0, 1}, glm::radians(degrees));
}

TrackKey Key(double time, glm::dvec3 position, Quat rotation = Quat(1, 0, 0, 0),
             glm::dvec3 scale = glm::dvec3(1.0)) {
    TrackKey k;
    k.time = time;
    k.position = position;
    k.rotation = rotation;
    k.scale = scale;
    return k;
}

std::vector<TrackKey> RandomKeys(std::mt19937_64& rng, int count) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(0.2, 1.0);
    std::vector<TrackKey> keys;
    double time = unit(rng);
    for (int i = 0; i < count; ++i) {
        keys.push_back(Key(time, glm::dvec3(unit(rng), unit(rng), unit(rng)) * 10.0,
                           NormalizeOrThrow(Quat(unit(rng), unit(rng), unit(rng), unit(rng))),
                           glm::dvec3(1.5) + glm::dvec3(unit(rng), unit(rng), unit(rng))));
        time += gap(rng);
    }
    return keys;
}

// A straight path along x through x = 0, 1, 10 at t = 0, 1, 2: arc length
// equals x, so distance-based results can be written down by hand.
std::vector<TrackKey> LineKeys() {
    return {Key(0, {0, 0, 0}, AboutY(0), glm::dvec3(1)),
            Key(1, {1, 0, 0}, AboutY(90), glm::dvec3(2)),
            Key(2, {10, 0, 0}, AboutY(180), glm::dvec3(3))};
}

TEST(Track, DefaultIsIdentityForever) {
    const Track track;
    for (double t : {-1e9, 0.0, 3.5}) {
        const Transform x = track.Evaluate(t);
        EXPECT_EQ(x.translation, glm::dvec3(0.0));
        EXPECT_EQ(x.rotation, Quat(1, 0, 0, 0));
        EXPECT_EQ(x.scale, glm::dvec3(1.0));
    }
    EXPECT_TRUE(track.IsStatic());
    EXPECT_EQ(track.PathLength(), 0.0);
}

TEST(Track, PassesThroughEveryKeyAtKeyTimes) {
    struct Case {
        PathKind path;
        OrientationMode orientation;
    };
    const Case cases[] = {{PathKind::CatmullRom, OrientationMode::Slerp},
                          {PathKind::Centripetal, OrientationMode::Slerp},
                          {PathKind::CatmullRom, OrientationMode::Squad},
                          {PathKind::Linear, OrientationMode::Squad}};
    std::mt19937_64 rng(0x7ac0001);
    for (const Case& c : cases) {
        const std::vector<TrackKey> keys = RandomKeys(rng, 9);
        TrackSettings settings;
        settings.path = c.path;
        settings.orientation = c.orientation;
        const Track track(keys, settings);
        for (size_t i = 0; i < keys.size(); ++i) {
            const Transform x = track.Evaluate(keys[i].time);
            // Hermite evaluation at u = 0 or 1 of values ~10: rounding only.
            EXPECT_LE(glm::length(x.translation - keys[i].position), 1e-12) << i;
            EXPECT_LE(QuatDistance(x.rotation, NormalizeOrThrow(keys[i].rotation)), 1e-12) << i;
            EXPECT_LE(glm::length(x.scale - keys[i].scale), 1e-12) << i;
            EXPECT_NEAR(track.ParameterAt(keys[i].time), static_cast<double>(i), 1e-12);
        }
    }
}

TEST(Track, SlerpBetweenKeysMatchesSlerp) {
    std::mt19937_64 rng(0x7ac0002);
    const std::vector<TrackKey> keys = RandomKeys(rng, 6);
    const Track track(keys, TrackSettings{});
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
        for (int k = 0; k < 20; ++k) {
            const double u = unit(rng);
            const double t = keys[i].time + u * (keys[i + 1].time - keys[i].time);
            const Quat expected =
                Slerp((t - keys[i].time) / (keys[i + 1].time - keys[i].time),
                      NormalizeOrThrow(keys[i].rotation), NormalizeOrThrow(keys[i + 1].rotation));
            // Precomputed cos/sin form vs the library Slerp: ~1e-16 each.
            EXPECT_LE(QuatDistance(track.Evaluate(t).rotation, expected), 1e-14);
        }
    }
}

TEST(Track, ArcLengthConstantSpeedHasConstantSpeed) {
    std::mt19937_64 rng(0x7ac0003);
    // Smooth paths only: a linear path's corners are where a chord is short.
    for (PathKind path : {PathKind::Centripetal, PathKind::CatmullRom}) {
        // Keys about 10 apart with gentle turns: curvature below ~1.
        std::vector<TrackKey> keys;
        std::uniform_real_distribution<double> jitter(-3.0, 3.0);
        for (int i = 0; i < 6; ++i) {
            keys.push_back(Key(0.5 * i, {10.0 * i, jitter(rng), jitter(rng)}));
        }
        TrackSettings settings;
        settings.path = path;
        settings.timing = TimingMode::ArcLength;
        const Track track(keys, settings);
        const double expected = track.PathLength() / (keys.back().time - keys.front().time);
        // Central differences with h = 1e-4 s. The speed is v ~ 20 m/s, so
        // the chord spans an arc of l = 2 v h = 4e-3 m and is shorter than it
        // by (kappa l)^2 / 24 relative: 7e-9 for these gentle curves (kappa
        // < 0.1), 7e-7 even at kappa = 1. Rounding of positions ~50 m adds
        // 1e-14 / 2e-4 / v ~ 3e-12, and inverting s(U) to 1e-12 of the length
        // adds 5e-11 / 2e-4 / v ~ 1e-8. Hence 1e-6 relative.
        const double h = 1e-4;
        for (int k = 1; k < 200; ++k) {
            const double t = keys.back().time * k / 200.0;
            const double ds = track.DistanceAt(t + h) - track.DistanceAt(t - h);
            ASSERT_NEAR(ds / (2 * h), expected, 1e-6 * expected) << static_cast<int>(path);
            const glm::dvec3 chord =
                track.Evaluate(t + h).translation - track.Evaluate(t - h).translation;
            ASSERT_NEAR(glm::length(chord) / (2 * h), expected, 1e-6 * expected)
                << static_cast<int>(path) << " at " << t;
        }
    }
}

TEST(Track, TimingModesTable) {
    // LineKeys: keyed at x = 0, 1, 10 at t = 0, 1, 2 on a straight line.
    struct Case {
        const char* name;
        TimingMode timing;
        SpeedKind speed;
        double time;
        double expected_x;
    };
    const double ease_in_out_quarter = (1 - std::cos(kPi / 4)) / 2;  // s at tau = 1/4
    const Case cases[] = {
        {"keys, first half of segment 0", TimingMode::Keys, SpeedKind::Constant, 0.5, 0.5},
        {"keys, middle of segment 1", TimingMode::Keys, SpeedKind::Constant, 1.5, 5.5},
        {"keys, end", TimingMode::Keys, SpeedKind::Constant, 2.0, 10.0},
        {"arc length constant, quarter", TimingMode::ArcLength, SpeedKind::Constant, 0.5, 2.5},
        {"arc length constant, at key 1's time", TimingMode::ArcLength, SpeedKind::Constant, 1.0,
         5.0},
        {"arc length ease-in-out, quarter", TimingMode::ArcLength, SpeedKind::EaseInOut, 0.5,
         10 * ease_in_out_quarter},
        {"arc length ease-in-out, half", TimingMode::ArcLength, SpeedKind::EaseInOut, 1.0, 5.0},
        {"arc length ease-in, half", TimingMode::ArcLength, SpeedKind::EaseIn, 1.0,
         10 * (1 - std::cos(kPi / 4))},
        {"arc length ease-out, half", TimingMode::ArcLength, SpeedKind::EaseOut, 1.0,
         10 * std::sin(kPi / 4)},
    };
    for (const Case& c : cases) {
        TrackSettings settings;
        settings.path = PathKind::Linear;
        settings.timing = c.timing;
        settings.speed.kind = c.speed;
        const Track track(LineKeys(), settings);
        const Transform x = track.Evaluate(c.time);
        // Straight segments: arc length is exact up to the 1e-12 quadrature
        // tolerance of a length-10 path.
        EXPECT_NEAR(x.translation.x, c.expected_x, 1e-10) << c.name;
        EXPECT_NEAR(track.DistanceAt(c.time), c.expected_x, 1e-10) << c.name;
        EXPECT_EQ(x.translation.y, 0.0) << c.name;
    }
}

TEST(Track, ArcLengthModeInterpolatesRotationAndScaleByDistance) {
    // Constant speed 5 m/s along x; rotation keys at s = 0, 1, 10.
    struct Case {
        double time;
        double expected_degrees;
        double expected_scale_by_distance;
        double expected_scale_by_time;
    };
    const Case cases[] = {
        {0.1, 45.0, 1.5, 1.1},   // s = 0.5: half way from key 0 to key 1
        {1.1, 135.0, 2.5, 2.1},  // s = 5.5: half way from key 1 to key 2
        {0.2, 90.0, 2.0, 1.2},   // s = 1: at key 1
        {2.0, 180.0, 3.0, 3.0},  // the end
    };
    for (ChannelDriver driver : {ChannelDriver::ArcLength, ChannelDriver::Time}) {
        TrackSettings settings;
        settings.path = PathKind::Linear;
        settings.timing = TimingMode::ArcLength;
        settings.scale_driver = driver;
        const Track track(LineKeys(), settings);
        for (const Case& c : cases) {
            const Transform x = track.Evaluate(c.time);
            // Distances on a straight path are exact to the quadrature's 1e-12
            // relative tolerance; slerp adds rounding.
            EXPECT_NEAR(AngleBetween(x.rotation, Quat(1, 0, 0, 0)),
                        glm::radians(c.expected_degrees), 1e-9)
                << c.time;
            const double expected_scale = driver == ChannelDriver::ArcLength
                                              ? c.expected_scale_by_distance
                                              : c.expected_scale_by_time;
            EXPECT_NEAR(x.scale.x, expected_scale, 1e-9) << c.time;
        }
    }
}

TEST(Track, ArcLengthRotationFollowsDistanceNotTheCurveParameter) {
    // A straight Bezier segment from x = 0 to 10 whose speed in U is uneven
    // (tangents 20 and 5): at U = 0.5 it is at x = 6.875, not 5. Constant
    // speed over 1 s puts it at s = 5 at t = 0.5, where the rotation from 0
    // to 90 degrees must be half done.
    std::vector<TrackKey> keys = {Key(0, {0, 0, 0}, AboutZ(0)), Key(1, {10, 0, 0}, AboutZ(90))};
    keys[0].tangent_out = glm::dvec3(20, 0, 0);
    keys[1].tangent_in = glm::dvec3(5, 0, 0);
    TrackSettings settings;
    settings.path = PathKind::Bezier;
    settings.timing = TimingMode::ArcLength;
    const Track track(keys, settings);
    ASSERT_NEAR(track.path()->Evaluate(0.5).x, 6.875, 1e-12);  // the unevenness is real
    const Transform x = track.Evaluate(0.5);
    EXPECT_NEAR(x.translation.x, 5.0, 1e-9);  // arc-length inversion, 1e-12 relative
    EXPECT_NEAR(AngleBetween(x.rotation, Quat(1, 0, 0, 0)), glm::radians(45.0), 1e-9);
}

TEST(Track, OrientationModesTable) {
    // Two keys 1 s apart on a straight path along +X.
    struct Case {
        const char* name;
        OrientationMode mode;
        glm::dvec3 euler0_degrees, euler1_degrees;
        double time;
        Quat expected;
    };
    const glm::dvec3 e0(90, 0, 0), e1(0, 90, 0);
    const Quat q0 = QuatFromEuler(glm::radians(e0), EulerOrder::XYZ);
    const Quat q1 = QuatFromEuler(glm::radians(e1), EulerOrder::XYZ);
    // -Z onto +X with Y up: a quarter turn about -Y.
    const Quat facing_x = AboutY(-90);
    const Case cases[] = {
        {"slerp middle", OrientationMode::Slerp, e0, e1, 0.5, Slerp(0.5, q0, q1)},
        // End controls are the end keys (reflected phantom keys, as the
        // curves do), so a two-key squad is a slerp.
        {"squad with two keys is slerp", OrientationMode::Squad, e0, e1, 0.5, Slerp(0.5, q0, q1)},
        {"squad quarter", OrientationMode::Squad, e0, e1, 0.25, Slerp(0.25, q0, q1)},
        {"linear euler middle", OrientationMode::LinearEuler, e0, e1, 0.5,
         QuatFromEuler(glm::radians(glm::dvec3(45, 45, 0)), EulerOrder::XYZ)},
        {"follow path ignores keys", OrientationMode::FollowPath, e0, e1, 0.3, facing_x},
    };
    for (const Case& c : cases) {
        std::vector<TrackKey> keys = {Key(0, {0, 0, 0}, q0), Key(1, {4, 0, 0}, q1)};
        keys[0].euler_radians = glm::radians(c.euler0_degrees);
        keys[1].euler_radians = glm::radians(c.euler1_degrees);
        TrackSettings settings;
        settings.path = PathKind::Linear;
        settings.orientation = c.mode;
        const Track track(keys, settings);
        // Rounding of a handful of trig evaluations.
        EXPECT_LE(QuatDistance(track.Evaluate(c.time).rotation, c.expected), 1e-12) << c.name;
    }
    // Linear Euler really differs from slerp (that is what the figures show).
    EXPECT_GT(QuatDistance(Slerp(0.5, q0, q1),
                           QuatFromEuler(glm::radians(glm::dvec3(45, 45, 0)), EulerOrder::XYZ)),
              0.05);
}

TEST(Track, SquadIsSmootherThanSlerpAtKeys) {
    // Keys turning about z by 0, 90, 90+90, ... with uneven steps: slerp's
    // angular velocity jumps at each key, squad's does not (uniform key times).
    std::vector<TrackKey> keys;
    const double degrees[] = {0, 80, 100, 200, 210};
    for (int i = 0; i < 5; ++i) keys.push_back(Key(i, {i * 1.0, 0, 0}, AboutZ(degrees[i])));
    TrackSettings squad_settings;
    squad_settings.orientation = OrientationMode::Squad;
    const Track squad(keys, squad_settings);
    const Track slerp(keys, TrackSettings{});
    const double h = 1e-6;
    auto jump = [&](const Track& track, double t) {
        const double before =
            AngleBetween(track.Evaluate(t - h).rotation, track.Evaluate(t).rotation) / h;
        const double after =
            AngleBetween(track.Evaluate(t).rotation, track.Evaluate(t + h).rotation) / h;
        return std::abs(after - before);
    };
    for (int i = 1; i < 4; ++i) {
        // Finite differences with h = 1e-6 of angles ~1: accurate to ~1e-5.
        EXPECT_LT(jump(squad, i), 1e-4) << i;
        EXPECT_GT(jump(slerp, i), 0.1) << i;
    }
}

TEST(Track, ExtrapolationModesTable) {
    // Straight line x = 5 t for t in [0, 2], turning from 0 to 90 degrees.
    struct Case {
        Extrapolation mode;
        double time;
        double expected_x;
        double expected_degrees;
    };
    const Case cases[] = {
        {Extrapolation::Hold, -1.0, 0.0, 0.0},    {Extrapolation::Hold, 3.0, 10.0, 90.0},
        {Extrapolation::Hold, 1.0, 5.0, 45.0},    {Extrapolation::Linear, -1.0, -5.0, 0.0},
        {Extrapolation::Linear, 3.0, 15.0, 90.0}, {Extrapolation::Linear, 1.0, 5.0, 45.0},
        {Extrapolation::Cycle, -1.0, 5.0, 45.0},  {Extrapolation::Cycle, 3.0, 5.0, 45.0},
        {Extrapolation::Cycle, 4.5, 2.5, 22.5},   {Extrapolation::Cycle, -3.5, 2.5, 22.5},
    };
    for (TimingMode timing : {TimingMode::Keys, TimingMode::ArcLength}) {
        for (const Case& c : cases) {
            TrackSettings settings;
            settings.path = PathKind::Linear;
            settings.timing = timing;
            settings.extrapolation = c.mode;
            const Track track({Key(0, {0, 0, 0}, AboutZ(0)), Key(2, {10, 0, 0}, AboutZ(90))},
                              settings);
            const Transform x = track.Evaluate(c.time);
            const std::string name = std::to_string(static_cast<int>(c.mode)) + " at " +
                                     std::to_string(c.time) + " timing " +
                                     std::to_string(static_cast<int>(timing));
            EXPECT_NEAR(x.translation.x, c.expected_x, 1e-10) << name;  // quadrature tolerance
            EXPECT_NEAR(AngleBetween(x.rotation, Quat(1, 0, 0, 0)),
                        glm::radians(c.expected_degrees), 1e-10)
                << name;
        }
    }
}

TEST(Track, LinearExtrapolationUsesEndVelocityOfTheCurve) {
    // Ease-in-out arrives at rest, so linear extrapolation holds still; the
    // Catmull-Rom curve in keys mode leaves with its end tangent.
    std::vector<TrackKey> keys = {Key(0, {0, 0, 0}), Key(1, {2, 1, 0}), Key(3, {4, 0, 1})};
    TrackSettings settings;
    settings.path = PathKind::CatmullRom;
    settings.extrapolation = Extrapolation::Linear;
    const Track track(keys, settings);
    const glm::dvec3 end = track.Evaluate(3.0).translation;
    // Finite-difference end velocity: O(h) = 1e-6 error on a cubic.
    const double h = 1e-6;
    const glm::dvec3 velocity = (end - track.Evaluate(3.0 - h).translation) / h;
    EXPECT_LE(glm::length(track.Evaluate(5.0).translation - (end + 2.0 * velocity)), 1e-5);

    settings.timing = TimingMode::ArcLength;
    settings.speed.kind = SpeedKind::EaseInOut;
    const Track eased(keys, settings);
    EXPECT_LE(glm::length(eased.Evaluate(10.0).translation - keys.back().position), 1e-12);
}

TEST(Track, RejectsBadKeysNamingTheKey) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        const char* name;
        std::vector<TrackKey> keys;
        int key;
        std::string message_part;
    };
    std::vector<TrackKey> zero_quat = {Key(0, {0, 0, 0}), Key(1, {1, 0, 0})};
    zero_quat[1].rotation = Quat(0, 0, 0, 0);
    std::vector<TrackKey> nan_tangent = {Key(0, {0, 0, 0}), Key(1, {1, 0, 0})};
    nan_tangent[0].tangent_out = glm::dvec3(nan);
    const std::vector<Case> cases = {
        {"decreasing time",
         {Key(0, {0, 0, 0}), Key(1, {0, 0, 0}), Key(0.5, {0, 0, 0})},
         2,
         "key 2: time 0.5 is not after key 1's time 1"},
        {"equal times",
         {Key(0, {0, 0, 0}), Key(0, {1, 0, 0})},
         1,
         "key 1: time 0 is not after key 0's time 0"},
        {"NaN time", {Key(0, {0, 0, 0}), Key(nan, {0, 0, 0})}, 1, "key 1: time"},
        {"NaN position",
         {Key(0, {0, 0, 0}), Key(1, {0, nan, 0}), Key(2, {0, 0, 0})},
         1,
         "key 1: position"},
        {"infinite scale", {Key(0, {}, Quat(1, 0, 0, 0), {1, HUGE_VAL, 1})}, 0, "key 0: scale"},
        {"zero quaternion", zero_quat, 1, "key 1: rotation quaternion"},
        {"NaN tangent", nan_tangent, 0, "key 0: tangent_out"},
    };
    for (const Case& c : cases) {
        try {
            const Track track(c.keys, TrackSettings{});
            ADD_FAILURE() << c.name << ": no error";
        } catch (const AnimError& e) {
            EXPECT_EQ(e.key_index(), c.key) << c.name;
            EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
                << c.name << ": " << e.what();
        }
    }
    EXPECT_THROW(Track({}, TrackSettings{}), AnimError);
    const Track ok({Key(0, {0, 0, 0}), Key(1, {1, 0, 0})}, TrackSettings{});
    EXPECT_THROW(ok.Evaluate(nan), AnimError);
    EXPECT_THROW(ok.Evaluate(HUGE_VAL), AnimError);
    TrackSettings follow;
    follow.orientation = OrientationMode::FollowPath;
    follow.up = glm::dvec3(0.0);
    EXPECT_THROW(Track({Key(0, {0, 0, 0}), Key(1, {1, 0, 0})}, follow), AnimError);
}

TEST(Track, IsStaticTable) {
    struct Case {
        const char* name;
        std::vector<TrackKey> keys;
        bool expected;
    };
    const std::vector<Case> cases = {
        {"one key", {Key(0, {1, 2, 3}, AboutZ(30))}, true},
        {"identical keys", {Key(0, {1, 2, 3}, AboutZ(30)), Key(1, {1, 2, 3}, AboutZ(30))}, true},
        {"q and -q", {Key(0, {1, 2, 3}, AboutZ(30)), Key(1, {1, 2, 3}, -AboutZ(30))}, true},
        {"moves", {Key(0, {1, 2, 3}), Key(1, {1, 2, 4})}, false},
        {"turns", {Key(0, {}, AboutZ(30)), Key(1, {}, AboutZ(31))}, false},
        {"scales", {Key(0, {}, AboutZ(0), {1, 1, 1}), Key(1, {}, AboutZ(0), {1, 2, 1})}, false},
    };
    for (const Case& c : cases) {
        const Track track(c.keys, TrackSettings{});
        EXPECT_EQ(track.IsStatic(), c.expected) << c.name;
        if (c.expected) {
            const Transform a = track.Evaluate(-5), b = track.Evaluate(0.3);
            EXPECT_EQ(a.translation, b.translation) << c.name;
            EXPECT_LE(QuatDistance(a.rotation, b.rotation), 1e-15) << c.name;
        }
    }
}

// Frame axes of a rotation in world space.
glm::dvec3 Forward(const Quat& q) {
    return Rotate(q, {0, 0, -1});
}
glm::dvec3 Up(const Quat& q) {
    return Rotate(q, {0, 1, 0});
}

TEST(FollowPath, MinusZAlongTangentAndNoFlipOnPlanarSCurve) {
    // An S in the XZ plane: curvature changes sign at the middle key.
    const std::vector<TrackKey> keys = {Key(0, {0, 0, 0}), Key(1, {4, 0, -3}), Key(2, {8, 0, 0}),
                                        Key(3, {12, 0, 3}), Key(4, {16, 0, 0})};
    TrackSettings settings;
    settings.path = PathKind::CatmullRom;
    settings.orientation = OrientationMode::FollowPath;
    const Track track(keys, settings);
    const PathCurve& path = *track.path();
    glm::dvec3 previous_up = Up(track.Evaluate(0).rotation);
    glm::dvec3 first_binormal(0.0);
    for (int k = 0; k <= 400; ++k) {
        const double t = 4.0 * k / 400;
        const Quat q = track.Evaluate(t).rotation;
        const double U = track.ParameterAt(t);
        const glm::dvec3 tangent = glm::normalize(path.Derivative(U));
        // -Z is turned onto the exact tangent at every evaluation.
        ASSERT_LE(glm::length(Forward(q) - tangent), 1e-12) << t;
        // The rotation-minimising frame of a plane curve keeps the plane's
        // normal as its up (exactly, up to rounding of the reflections).
        ASSERT_LE(glm::length(Up(q) - glm::dvec3(0, 1, 0)), 1e-9) << t;
        // No sudden flips: consecutive frames 0.01 s apart stay close.
        ASSERT_GT(glm::dot(Up(q), previous_up), 0.999) << t;
        previous_up = Up(q);
        // Frenet's binormal T x N for comparison, with N along the curvature.
        const glm::dvec3 d = path.Derivative(U), dd = path.SecondDerivative(U);
        const glm::dvec3 b = glm::cross(d, dd);
        if (glm::length(b) > 1e-6 && first_binormal == glm::dvec3(0.0)) {
            first_binormal = glm::normalize(b);
        }
    }
    // Frenet's binormal flips at the inflections, where ours stayed put.
    bool frenet_flipped = false;
    glm::dvec3 previous_binormal = first_binormal;
    for (int k = 0; k <= 400; ++k) {
        const double U = path.ParameterEnd() * k / 400;
        const glm::dvec3 b = glm::cross(path.Derivative(U), path.SecondDerivative(U));
        if (glm::length(b) < 1e-6) continue;
        if (glm::dot(glm::normalize(b), previous_binormal) < -0.5) frenet_flipped = true;
        previous_binormal = glm::normalize(b);
    }
    EXPECT_TRUE(frenet_flipped);
}

TEST(FollowPath, FrameDoesNotTwistAboutTheTangentOnASpaceCurve) {
    // A helix-like space curve: the rotation-minimising frame's angular
    // velocity has no component along the tangent (that is its definition).
    std::vector<TrackKey> keys;
    for (int i = 0; i < 12; ++i) {
        keys.push_back(Key(i, {5 * std::cos(0.8 * i), 1.5 * i, 5 * std::sin(0.8 * i)}));
    }
    TrackSettings settings;
    settings.path = PathKind::Centripetal;
    settings.orientation = OrientationMode::FollowPath;
    const Track track(keys, settings);
    const double h = 1e-4;
    for (int k = 1; k < 200; ++k) {
        const double t = 11.0 * k / 200;
        const Quat a = track.Evaluate(t - h).rotation, b = track.Evaluate(t + h).rotation;
        glm::dvec3 axis;
        double angle = 0.0;
        ToAxisAngle(b * glm::conjugate(a), &axis, &angle);
        const glm::dvec3 omega = axis * angle / (2 * h);
        const glm::dvec3 tangent = Forward(track.Evaluate(t).rotation);
        // Twist rate against the turn rate: the frames are sampled 64 times
        // per segment and slerped between, and omega is a central difference
        // with h = 1e-4; together they leave 1.1e-5 (measured). A frame that
        // is not rotation-minimising (Frenet's twists at torsion / curvature
        // ~ 0.3 here; a frame that is not propagated fails at once) is far off.
        ASSERT_LT(std::abs(glm::dot(omega, tangent)), 1e-4 * glm::length(omega)) << t;
    }
}

TEST(FollowPath, BanksIntoTurns) {
    // Half a circle of radius 10 about (0, 0, 10), starting along +X.
    std::vector<TrackKey> keys;
    for (int i = 0; i <= 8; ++i) {
        const double a = i * kPi / 8;
        keys.push_back(Key(i, {10 * std::sin(a), 0, -10 * std::cos(a) + 10}));
    }
    TrackSettings settings;
    settings.path = PathKind::Centripetal;
    settings.orientation = OrientationMode::FollowPath;
    settings.bank = 2.0;  // radians per unit curvature: 0.2 rad at radius 10
    const Track banked(keys, settings);
    settings.bank = 0.0;
    const Track level(keys, settings);
    // Mid-segment times sit on the bank table's samples (64 per segment),
    // where the roll is exactly bank * curvature.
    for (double t : {2.5, 4.5, 6.5}) {
        const Quat q = banked.Evaluate(t).rotation;
        const Quat flat = level.Evaluate(t).rotation;
        const glm::dvec3 position = banked.Evaluate(t).translation;
        const glm::dvec3 toward_centre = glm::normalize(glm::dvec3(0, 0, 10) - position);
        // Same heading, rolled about it by bank * curvature of the spline
        // (which only approximates the circle's 0.1 between its keys).
        const double U = banked.ParameterAt(t);
        const glm::dvec3 d = banked.path()->Derivative(U);
        const double curvature = glm::length(glm::cross(d, banked.path()->SecondDerivative(U))) /
                                 std::pow(glm::length(d), 3);
        EXPECT_LE(glm::length(Forward(q) - Forward(flat)), 1e-12);
        EXPECT_NEAR(AngleBetween(q, flat), 2.0 * curvature, 1e-12);  // rounding of a few products
        EXPECT_NEAR(curvature, 0.1, 0.03);
        EXPECT_GT(glm::dot(Up(q), toward_centre), 0.1);  // the roof tilts inwards
        EXPECT_NEAR(glm::dot(Up(flat), toward_centre), 0.0, 1e-9);
    }
}

TEST(FollowPath, BankedRollIsContinuousThroughKeys) {
    // An S-bend: the curvature of a Catmull-Rom path jumps at each key, so a
    // roll of bank * curvature would snap there. The tabulated roll must not.
    const std::vector<TrackKey> keys = {Key(0, {0, 0, 0}), Key(1, {2, 0, -1}),
                                        Key(2, {4, 0, 1}), Key(3, {6, 0, 0})};
    TrackSettings settings;
    settings.path = PathKind::Centripetal;
    settings.orientation = OrientationMode::FollowPath;
    settings.bank = 0.5;
    const Track track(keys, settings);
    for (double key_time : {1.0, 2.0}) {
        const double jump = AngleBetween(track.Evaluate(key_time - 1e-7).rotation,
                                         track.Evaluate(key_time + 1e-7).rotation);
        // The frame turns at a rate of order 1 rad/s, so 2e-7 s moves it by
        // well under 1e-5 rad; a snapping roll here jumps by ~0.1 rad.
        EXPECT_LT(jump, 1e-5) << "at key time " << key_time;
    }
}

TEST(Track, ResampledRandomTracksStayWithinTolerance) {
    std::mt19937_64 rng(0x7ac0004);
    for (int i = 0; i < 10; ++i) {
        const std::vector<TrackKey> keys = RandomKeys(rng, 6);
        TrackSettings settings;
        settings.orientation = i % 2 ? OrientationMode::Squad : OrientationMode::Slerp;
        settings.timing = i % 3 ? TimingMode::Keys : TimingMode::ArcLength;
        const Track track(keys, settings);
        const TransformAt motion = [&](double t) { return track.Evaluate(t); };
        const double t0 = keys[2].time, t1 = t0 + 0.04;  // a shutter interval
        const Bounds3 bounds{{-1, -1, -1}, {1, 1, 1}};
        const double tolerance = 1e-3;
        const AdaptiveResampling r = ResampleWithinTolerance(motion, t0, t1, bounds, tolerance);
        ASSERT_LT(r.steps.size(), 129u);
        // Re-measured here at 97 times per interval.
        const int count = static_cast<int>(r.steps.size());
        double worst = 0.0;
        for (int s = 0; s + 1 < count; ++s) {
            for (int j = 1; j < 97; ++j) {
                const double u = j / 97.0;
                const double t = t0 + (t1 - t0) * (s + u) / (count - 1);
                const Transform a = track.Evaluate(t);
                const Transform b = Interpolate(u, r.steps[s], r.steps[s + 1]);
                for (int c = 0; c < 8; ++c) {
                    const glm::dvec3 p((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
                    worst =
                        std::max(worst, glm::length(TransformPoint(a, p) - TransformPoint(b, p)));
                }
            }
        }
        EXPECT_LE(worst, tolerance) << i << " with " << count << " steps";
    }
}

}  // namespace
}  // namespace smear::anim
