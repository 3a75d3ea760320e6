#include "anim/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtx/string_cast.hpp>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "anim/error.h"

namespace smear::anim {
namespace {

constexpr double kPi = std::numbers::pi;

// Round trips go through a few dozen flops on unit-sized values, each adding
// ~1e-16; 1e-12 is the accuracy the scene layer promises and leaves three
// orders of magnitude of margin.
constexpr double kRoundTrip = 1e-12;

// Distance between orientations as quaternions, blind to the q / -q sign.
double QuatDistance(const Quat& a, const Quat& b) {
    const Quat d = a - b, s = a + b;
    return std::min(std::sqrt(glm::dot(d, d)), std::sqrt(glm::dot(s, s)));
}

Quat RandomQuat(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    return NormalizeOrThrow(Quat(normal(rng), normal(rng), normal(rng), normal(rng)));
}

glm::dvec3 RandomAxis(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    const glm::dvec3 v(normal(rng), normal(rng), normal(rng));
    return v / glm::length(v);
}

// Matrices from their rows as written on paper (glm stores columns).
glm::dmat3 Rows(double a, double b, double c, double d, double e, double f, double g, double h,
                double i) {
    return glm::transpose(glm::dmat3(a, b, c, d, e, f, g, h, i));
}
glm::dmat3 RotX(double t) {
    return Rows(1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t));
}
glm::dmat3 RotY(double t) {
    return Rows(std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t));
}
glm::dmat3 RotZ(double t) {
    return Rows(std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1);
}
glm::dmat3 RotAxis(int axis, double t) {
    return axis == 0 ? RotX(t) : axis == 1 ? RotY(t) : RotZ(t);
}

double MaxAbsDifference(const glm::dmat3& a, const glm::dmat3& b) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) worst = std::max(worst, std::abs(a[c][r] - b[c][r]));
    return worst;
}

// A sample of orientations that includes the hard cases: 180 degree turns
// (about random axes and about x, y, z) and near-identity turns.
std::vector<Quat> SampleOrientations(uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Quat> qs;
    for (int i = 0; i < 2000; ++i) qs.push_back(RandomQuat(rng));
    for (int i = 0; i < 200; ++i) qs.push_back(QuatFromAxisAngle(RandomAxis(rng), kPi));
    for (int axis = 0; axis < 3; ++axis) {
        glm::dvec3 unit(0.0);
        unit[axis] = 1.0;
        qs.push_back(QuatFromAxisAngle(unit, kPi));
        qs.push_back(QuatFromAxisAngle(unit, -kPi));
        qs.push_back(QuatFromAxisAngle(unit, kPi / 2));
    }
    std::uniform_real_distribution<double> log_angle(-9.0, -6.0);
    for (int i = 0; i < 200; ++i) {
        qs.push_back(QuatFromAxisAngle(RandomAxis(rng), std::pow(10.0, log_angle(rng))));
    }
    qs.push_back(Quat(1, 0, 0, 0));
    return qs;
}

constexpr EulerOrder kOrders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                                  EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};
constexpr EulerConvention kConventions[] = {EulerConvention::Extrinsic, EulerConvention::Intrinsic};

// The axes named by an order, in the order the letters are written.
std::array<int, 3> Letters(EulerOrder order) {
    switch (order) {
        case EulerOrder::XYZ:
            return {0, 1, 2};
        case EulerOrder::XZY:
            return {0, 2, 1};
        case EulerOrder::YXZ:
            return {1, 0, 2};
        case EulerOrder::YZX:
            return {1, 2, 0};
        case EulerOrder::ZXY:
            return {2, 0, 1};
        case EulerOrder::ZYX:
            return {2, 1, 0};
    }
    return {0, 1, 2};
}

TEST(QuatWxyz, FileOrderIsWFirst) {
    const Quat q = QuatFromWxyz({1.0, 2.0, 3.0, 4.0});
    EXPECT_EQ(q.w, 1.0);
    EXPECT_EQ(q.x, 2.0);
    EXPECT_EQ(q.y, 3.0);
    EXPECT_EQ(q.z, 4.0);
    const std::array<double, 4> back = ToWxyz(q);
    EXPECT_EQ(back, (std::array<double, 4>{1.0, 2.0, 3.0, 4.0}));
}

TEST(RotationMatrix, RoundTripsThroughQuaternion) {
    for (const Quat& q : SampleOrientations(0x5eed0001)) {
        const glm::dmat3 m = ToRotationMatrix(q);
        const Quat back = QuatFromRotationMatrix(m);
        ASSERT_LE(QuatDistance(back, q), kRoundTrip) << glm::to_string(q);
        ASSERT_LE(MaxAbsDifference(ToRotationMatrix(back), m), kRoundTrip);
    }
}

TEST(RotationMatrix, RejectsMatricesThatAreNotRotations) {
    struct Case {
        const char* name;
        glm::dmat3 m;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Case cases[] = {
        {"uniform scale 2", glm::dmat3(2.0)},
        {"scale on one axis", Rows(1, 0, 0, 0, 1.01, 0, 0, 0, 1)},
        {"shear", Rows(1, 0.1, 0, 0, 1, 0, 0, 0, 1)},
        {"reflection", Rows(1, 0, 0, 0, 1, 0, 0, 0, -1)},
        {"point reflection", glm::dmat3(-1.0)},
        {"zero", glm::dmat3(0.0)},
        {"NaN entry", Rows(1, 0, 0, 0, nan, 0, 0, 0, 1)},
        {"infinite entry", Rows(1, 0, 0, 0, 1, 0, 0, 0, HUGE_VAL)},
    };
    for (const Case& c : cases) {
        EXPECT_THROW(QuatFromRotationMatrix(c.m), AnimError) << c.name;
    }
    // Within the tolerance is accepted (a rotation stored in float, say).
    EXPECT_NO_THROW(QuatFromRotationMatrix(Rows(1, 0, 0, 0, 1 + 1e-8, 0, 0, 0, 1)));
}

TEST(PolarDecompose, RecoversRotationAndSymmetricStretch) {
    std::mt19937_64 rng(0x5eed0002);
    std::uniform_real_distribution<double> scale(0.05, 20.0);
    for (int i = 0; i < 500; ++i) {
        const glm::dmat3 rotation = ToRotationMatrix(RandomQuat(rng));
        // Symmetric positive definite: a scale along rotated axes.
        const glm::dmat3 frame = ToRotationMatrix(RandomQuat(rng));
        const glm::dmat3 diagonal = Rows(scale(rng), 0, 0, 0, scale(rng), 0, 0, 0, scale(rng));
        const glm::dmat3 stretch = frame * diagonal * glm::transpose(frame);
        const glm::dmat3 m = rotation * stretch;
        const PolarDecomposition p = PolarDecompose(m);
        // Condition numbers up to 400 here; the rotation is recovered to
        // roughly kappa * 1e-16 (Higham 1986), so 1e-11 bounds it.
        EXPECT_LE(MaxAbsDifference(p.rotation, rotation), 1e-11);
        EXPECT_LE(MaxAbsDifference(p.stretch, stretch), 1e-11 * 20.0);
        EXPECT_LE(MaxAbsDifference(p.stretch, glm::transpose(p.stretch)), 1e-12 * 20.0);
        EXPECT_LE(MaxAbsDifference(p.rotation * p.stretch, m), 1e-12 * 20.0);
        EXPECT_NEAR(glm::determinant(p.rotation), 1.0, 1e-12);
    }
}

TEST(PolarDecompose, MirrorKeepsRotationProper) {
    const glm::dmat3 rotation = ToRotationMatrix(QuatFromAxisAngle({1, 2, 3}, 0.7));
    const glm::dmat3 m = rotation * Rows(2, 0, 0, 0, 3, 0, 0, 0, -1);
    const PolarDecomposition p = PolarDecompose(m);
    EXPECT_NEAR(glm::determinant(p.rotation), 1.0, 1e-12);  // rounding of a unit matrix
    EXPECT_LE(MaxAbsDifference(p.rotation * p.stretch, m), 1e-12);
}

TEST(PolarDecompose, RejectsSingularAndNonFinite) {
    EXPECT_THROW(PolarDecompose(Rows(1, 0, 0, 0, 1, 0, 0, 0, 0)), AnimError);
    EXPECT_THROW(PolarDecompose(glm::dmat3(0.0)), AnimError);
    EXPECT_THROW(PolarDecompose(glm::dmat3(std::numeric_limits<double>::quiet_NaN())), AnimError);
}

TEST(Euler, BlenderXyzIsRzRyRxBuiltByHand) {
    std::mt19937_64 rng(0x5eed0003);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int i = 0; i < 500; ++i) {
        const double a = angle(rng), b = angle(rng), c = angle(rng);
        const glm::dmat3 expected = RotZ(c) * RotY(b) * RotX(a);
        const Quat q = QuatFromEuler({a, b, c}, EulerOrder::XYZ, EulerConvention::Extrinsic);
        // Products of three matrices of unit entries: ~1e-15.
        EXPECT_LE(MaxAbsDifference(ToRotationMatrix(q), expected), kRoundTrip);
    }
}

TEST(Euler, WorkedExamplesInBlenderConvention) {
    struct Case {
        glm::dvec3 degrees;
        glm::dvec3 v, expected;
    };
    const Case cases[] = {
        {{90, 0, 0}, {0, 1, 0}, {0, 0, 1}},   // +90 about X takes +Y to +Z
        {{0, 90, 0}, {0, 0, 1}, {1, 0, 0}},   // +90 about Y takes +Z to +X
        {{0, 0, 90}, {1, 0, 0}, {0, 1, 0}},   // +90 about Z takes +X to +Y
        {{90, 90, 0}, {0, 1, 0}, {1, 0, 0}},  // X first: Y -> Z, then Y: Z -> X
        {{90, 0, 90}, {1, 0, 0}, {0, 1, 0}},  // X leaves X alone, then Z: X -> Y
        {{90, 0, 90}, {0, 1, 0}, {0, 0, 1}},  // X: Y -> Z, then Z leaves Z alone
    };
    for (const Case& c : cases) {
        const Quat q = QuatFromEuler(glm::radians(c.degrees), EulerOrder::XYZ);
        const glm::dvec3 r = Rotate(q, c.v);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], c.expected[k], kRoundTrip);
    }
}

TEST(Euler, EveryOrderAndConventionMatchesMatrixProduct) {
    std::mt19937_64 rng(0x5eed0004);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (EulerOrder order : kOrders) {
        const std::array<int, 3> axes = Letters(order);
        for (int i = 0; i < 200; ++i) {
            const glm::dvec3 xyz(angle(rng), angle(rng), angle(rng));
            const glm::dmat3 ra = RotAxis(axes[0], xyz[axes[0]]);
            const glm::dmat3 rb = RotAxis(axes[1], xyz[axes[1]]);
            const glm::dmat3 rc = RotAxis(axes[2], xyz[axes[2]]);
            // Extrinsic ABC: A about the world axis first, so leftmost is C.
            EXPECT_LE(MaxAbsDifference(
                          ToRotationMatrix(QuatFromEuler(xyz, order, EulerConvention::Extrinsic)),
                          rc * rb * ra),
                      kRoundTrip);
            // Intrinsic ABC: each rotation about the already-rotated axes.
            EXPECT_LE(MaxAbsDifference(
                          ToRotationMatrix(QuatFromEuler(xyz, order, EulerConvention::Intrinsic)),
                          ra * rb * rc),
                      kRoundTrip);
        }
    }
}

TEST(Euler, RoundTripsInEveryOrderAndConvention) {
    const std::vector<Quat> qs = SampleOrientations(0x5eed0005);
    for (EulerOrder order : kOrders) {
        for (EulerConvention convention : kConventions) {
            for (const Quat& q : qs) {
                const glm::dvec3 angles = ToEuler(q, order, convention);
                const Quat back = QuatFromEuler(angles, order, convention);
                ASSERT_LE(QuatDistance(back, q), kRoundTrip)
                    << "order " << static_cast<int>(order) << " convention "
                    << static_cast<int>(convention) << " q " << glm::to_string(q);
            }
        }
    }
}

TEST(Euler, AnglesInPrincipalRangeComeBackUnchanged) {
    std::mt19937_64 rng(0x5eed0006);
    // Middle angle strictly inside (-pi/2, pi/2) and outer ones inside
    // (-pi, pi): there the Tait-Bryan angles are unique.
    std::uniform_real_distribution<double> outer(-3.1, 3.1), middle(-1.5, 1.5);
    for (EulerOrder order : kOrders) {
        const std::array<int, 3> axes = Letters(order);
        for (EulerConvention convention : kConventions) {
            for (int i = 0; i < 300; ++i) {
                glm::dvec3 xyz;
                xyz[axes[0]] = outer(rng);
                xyz[axes[1]] = middle(rng);
                xyz[axes[2]] = outer(rng);
                const glm::dvec3 back =
                    ToEuler(QuatFromEuler(xyz, order, convention), order, convention);
                // cos(1.5) = 0.07 amplifies rounding by ~14x: still < 1e-12.
                for (int k = 0; k < 3; ++k) ASSERT_NEAR(back[k], xyz[k], kRoundTrip);
            }
        }
    }
}

TEST(Euler, GimbalLockSetsThirdAngleToZero) {
    std::mt19937_64 rng(0x5eed0007);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (EulerOrder order : kOrders) {
        const std::array<int, 3> axes = Letters(order);
        for (EulerConvention convention : kConventions) {
            for (double middle : {kPi / 2, -kPi / 2}) {
                for (int i = 0; i < 50; ++i) {
                    glm::dvec3 xyz;
                    xyz[axes[0]] = angle(rng);
                    xyz[axes[1]] = middle;
                    xyz[axes[2]] = angle(rng);
                    const Quat q = QuatFromEuler(xyz, order, convention);
                    const glm::dvec3 back = ToEuler(q, order, convention);
                    EXPECT_EQ(back[axes[2]], 0.0);
                    EXPECT_NEAR(back[axes[1]], middle, 1e-7);  // asin-like: sqrt(1e-16)
                    EXPECT_LE(QuatDistance(QuatFromEuler(back, order, convention), q), kRoundTrip);
                }
            }
        }
    }
}

TEST(AxisAngle, RoundTripsIncludingHalfTurnsAndTinyAngles) {
    std::mt19937_64 rng(0x5eed0008);
    std::uniform_real_distribution<double> angle(0.0, kPi);
    std::uniform_real_distribution<double> log_angle(-9.0, -6.0);
    struct Case {
        glm::dvec3 axis;
        double radians;
    };
    std::vector<Case> cases = {
        {{1, 0, 0}, kPi}, {{0, 1, 0}, kPi}, {{0, 0, 1}, kPi}, {{0, 0, 1}, 1e-9}, {{3, 4, 0}, 1.0}};
    for (int i = 0; i < 1000; ++i) cases.push_back({RandomAxis(rng), angle(rng)});
    for (int i = 0; i < 200; ++i) cases.push_back({RandomAxis(rng), kPi});
    for (int i = 0; i < 200; ++i) cases.push_back({RandomAxis(rng), std::pow(10, log_angle(rng))});
    for (const Case& c : cases) {
        const glm::dvec3 unit = c.axis / glm::length(c.axis);
        glm::dvec3 axis;
        double radians = 0.0;
        ToAxisAngle(QuatFromAxisAngle(c.axis, c.radians), &axis, &radians);
        ASSERT_NEAR(radians, c.radians, kRoundTrip);
        // A half turn about -axis is the same rotation: accept either sign then.
        const double along = glm::dot(axis, unit);
        if (c.radians == kPi) {
            ASSERT_NEAR(std::abs(along), 1.0, kRoundTrip);
        } else {
            ASSERT_NEAR(along, 1.0, kRoundTrip);
        }
        ASSERT_NEAR(glm::length(axis), 1.0, kRoundTrip);
    }
    glm::dvec3 axis;
    double radians = -1.0;
    ToAxisAngle(Quat(1, 0, 0, 0), &axis, &radians);
    EXPECT_EQ(radians, 0.0);
    EXPECT_EQ(axis, glm::dvec3(1, 0, 0));
}

TEST(Rotate, AgreesWithRotationMatrix) {
    std::mt19937_64 rng(0x5eed0009);
    std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
    for (const Quat& q : SampleOrientations(0x5eed000a)) {
        const glm::dvec3 v(coordinate(rng), coordinate(rng), coordinate(rng));
        const glm::dvec3 a = Rotate(q, v), b = ToRotationMatrix(q) * v;
        // Both are a few flops per coordinate on |v| <= 17: ~1e-14.
        ASSERT_LE(glm::length(a - b), kRoundTrip);
        ASSERT_NEAR(glm::length(a), glm::length(v), kRoundTrip);
    }
}

TEST(WorkedExamples, HalfTurnAboutXIsHalfTurnAboutYThenZ) {
    const Quat x = QuatFromAxisAngle({1, 0, 0}, kPi);
    const Quat y = QuatFromAxisAngle({0, 1, 0}, kPi);
    const Quat z = QuatFromAxisAngle({0, 0, 1}, kPi);
    // "first y, then z" is z * y; equal up to the quaternion's sign.
    EXPECT_LE(QuatDistance(z * y, x), kRoundTrip);
    EXPECT_LE(MaxAbsDifference(ToRotationMatrix(z * y), RotX(kPi)), kRoundTrip);
}

TEST(WorkedExamples, NegatedQuaternionRotatesEveryVectorAlike) {
    std::mt19937_64 rng(0x5eed000b);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        const Quat q = RandomQuat(rng);
        const glm::dvec3 v(coordinate(rng), coordinate(rng), coordinate(rng));
        ASSERT_LE(glm::length(Rotate(q, v) - Rotate(-q, v)), kRoundTrip);
    }
}

TEST(WorkedExamples, FirstQThenPIsPTimesQ) {
    const Quat q = QuatFromAxisAngle({0, 0, 1}, kPi / 2);  // X -> Y
    const Quat p = QuatFromAxisAngle({1, 0, 0}, kPi / 2);  // Y -> Z
    struct Case {
        Quat rotation;
        glm::dvec3 v, expected;
    };
    const Case cases[] = {
        {p * q, {1, 0, 0}, {0, 0, 1}},   // q: X -> Y, then p: Y -> Z
        {q * p, {1, 0, 0}, {0, 1, 0}},   // p leaves X, then q: X -> Y
        {p * q, {0, 0, 1}, {0, -1, 0}},  // q leaves Z, then p: Z -> -Y
    };
    for (const Case& c : cases) {
        const glm::dvec3 r = Rotate(c.rotation, c.v);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], c.expected[k], kRoundTrip);
    }
    std::mt19937_64 rng(0x5eed000c);
    for (int i = 0; i < 1000; ++i) {
        const Quat a = RandomQuat(rng), b = RandomQuat(rng);
        const glm::dvec3 v = RandomAxis(rng);
        ASSERT_LE(glm::length(Rotate(a * b, v) - Rotate(a, Rotate(b, v))), kRoundTrip);
    }
}

TEST(Slerp, ConstantAngularVelocity) {
    std::mt19937_64 rng(0x5eed000d);
    const std::vector<Quat> targets = SampleOrientations(0x5eed000e);
    for (const Quat& q1 : targets) {
        const Quat q0 = RandomQuat(rng);
        const Quat target = q0 * q1;  // every relative rotation in the sample
        const double total = AngleBetween(q0, target);
        for (int k = 0; k <= 16; ++k) {
            const double u = k / 16.0;
            const Quat q = Slerp(u, q0, target);
            ASSERT_NEAR(AngleBetween(q0, q), u * total, kRoundTrip);
            ASSERT_NEAR(AngleBetween(q, target), (1.0 - u) * total, kRoundTrip);
            ASSERT_NEAR(glm::length(q), 1.0, 1e-15);  // renormalised: a few ulp
        }
    }
}

TEST(Slerp, EndpointsAreExact) {
    std::mt19937_64 rng(0x5eed000f);
    for (int i = 0; i < 1000; ++i) {
        const Quat q0 = RandomQuat(rng), q1 = RandomQuat(rng);
        EXPECT_EQ(Slerp(0.0, q0, q1), q0);
        EXPECT_EQ(Slerp(1.0, q0, q1), AlignHemisphere(q1, q0));
    }
}

TEST(Slerp, PicksTheShortestArc) {
    std::mt19937_64 rng(0x5eed0010);
    for (int i = 0; i < 1000; ++i) {
        const Quat q0 = RandomQuat(rng);
        Quat q1 = RandomQuat(rng);
        if (glm::dot(q0, q1) > 0.0) q1 = -q1;  // the representation on the far side
        const double total = AngleBetween(q0, q1);
        ASSERT_LE(total, kPi);
        const Quat mid = Slerp(0.5, q0, q1);
        // On the short arc the midpoint is half the (<= 180 degree) angle away.
        ASSERT_NEAR(AngleBetween(q0, mid), 0.5 * total, kRoundTrip);
        ASSERT_LE(QuatDistance(mid, Slerp(0.5, q0, -q1)), kRoundTrip);
        // And the long arc's midpoint is a half turn away from it.
        ASSERT_NEAR(AngleBetween(mid, SlerpLongArc(0.5, q0, q1)), kPi, kRoundTrip);
        ASSERT_NEAR(AngleBetween(q0, SlerpLongArc(0.5, q0, q1)), kPi - 0.5 * total, kRoundTrip);
    }
}

TEST(Slerp, StableNearHalfTurnAndForIdenticalInputs) {
    const Quat q0 = QuatFromAxisAngle({0.3, -1, 2}, 0.4);
    for (double delta : {0.0, 1e-15, 1e-12, 1e-9, 1e-6, -1e-15, -1e-12, -1e-9, -1e-6}) {
        const Quat q1 = q0 * QuatFromAxisAngle({1, 1, 0}, kPi + delta);
        const double total = AngleBetween(q0, q1);
        EXPECT_NEAR(total, kPi - std::abs(delta), kRoundTrip) << delta;
        for (int k = 0; k <= 8; ++k) {
            const Quat q = Slerp(k / 8.0, q0, q1);
            ASSERT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) &&
                        std::isfinite(q.z));
            ASSERT_NEAR(AngleBetween(q0, q), total * k / 8.0, kRoundTrip) << delta;
        }
    }
    for (const Quat& q : {q0, Quat(1, 0, 0, 0), Quat(0, 0, 0, 1)}) {
        for (const Quat& other : {q, -q}) {
            for (double u : {0.0, 0.25, 0.5, 1.0}) {
                const Quat s = Slerp(u, q, other);
                ASSERT_LE(QuatDistance(s, q), 1e-15);  // nlerp of equal inputs: ulps
            }
        }
    }
}

TEST(Slerp, RejectsNonFiniteParameter) {
    EXPECT_THROW(
        Slerp(std::numeric_limits<double>::quiet_NaN(), Quat(1, 0, 0, 0), Quat(0, 1, 0, 0)),
        AnimError);
    EXPECT_THROW(SlerpLongArc(HUGE_VAL, Quat(1, 0, 0, 0), Quat(0, 1, 0, 0)), AnimError);
}

TEST(LogExp, AreInverse) {
    for (const Quat& q0 : SampleOrientations(0x5eed0011)) {
        const Quat q = q0.w < 0.0 ? -q0 : q0;  // log's range: angles up to pi
        const Quat l = Log(q);
        EXPECT_EQ(l.w, 0.0);
        ASSERT_LE(QuatDistance(Exp(l), q), kRoundTrip);
        glm::dvec3 axis;
        double radians = 0.0;
        ToAxisAngle(q, &axis, &radians);
        ASSERT_NEAR(glm::length(glm::dvec3(l.x, l.y, l.z)), radians / 2, kRoundTrip);
    }
}

TEST(Squad, PassesThroughKeysAndIsC1) {
    std::mt19937_64 rng(0x5eed0012);
    std::vector<Quat> keys;
    for (int i = 0; i < 12; ++i) keys.push_back(RandomQuat(rng));
    for (size_t i = 1; i < keys.size(); ++i) keys[i] = AlignHemisphere(keys[i], keys[i - 1]);
    std::vector<Quat> controls(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
        const Quat& prev = keys[i == 0 ? 0 : i - 1];
        const Quat& next = keys[i + 1 == keys.size() ? i : i + 1];
        controls[i] = SquadControlPoint(prev, keys[i], next);
    }
    auto at = [&](size_t segment, double u) {
        return Squad(u, keys[segment], keys[segment + 1], controls[segment], controls[segment + 1]);
    };
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
        EXPECT_LE(QuatDistance(at(i, 0.0), keys[i]), kRoundTrip);
        EXPECT_LE(QuatDistance(at(i, 1.0), keys[i + 1]), kRoundTrip);
    }
    // Angular velocity leaving segment i-1 equals that entering segment i.
    // One-sided differences with h = 1e-5 each err by h |dw/du| / 2, about
    // 1e-4 for these random keys (measured 9e-5 at worst); rounding adds
    // 1e-16 / h = 1e-11. A wrong control point breaks continuity by > 1e-2.
    const double h = 1e-5;
    for (size_t i = 1; i + 1 < keys.size(); ++i) {
        const Quat incoming = Log(glm::conjugate(at(i - 1, 1.0 - h)) * at(i - 1, 1.0));
        const Quat outgoing = Log(glm::conjugate(at(i, 0.0)) * at(i, h));
        const glm::dvec3 w_in = glm::dvec3(incoming.x, incoming.y, incoming.z) * (2.0 / h);
        const glm::dvec3 w_out = glm::dvec3(outgoing.x, outgoing.y, outgoing.z) * (2.0 / h);
        EXPECT_LE(glm::length(w_in - w_out), 5e-4 * std::max(1.0, glm::length(w_in))) << i;
    }
}

TEST(Errors, ZeroOrNonFiniteQuaternionNamesTheKey) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        Quat q;
        int key;
        const char* expected_words;
    };
    const Case cases[] = {
        {Quat(0, 0, 0, 0), 3, "zero length"},
        {Quat(nan, 0, 0, 0), 0, "not finite"},
        {Quat(1, HUGE_VAL, 0, 0), 7, "not finite"},
        {Quat(1, 0, -HUGE_VAL, 0), 12, "not finite"},
    };
    for (const Case& c : cases) {
        try {
            NormalizeOrThrow(c.q, c.key);
            ADD_FAILURE() << "no throw for key " << c.key;
        } catch (const AnimError& e) {
            const std::string message = e.what();
            EXPECT_EQ(e.key_index(), c.key);
            EXPECT_NE(message.find("key " + std::to_string(c.key) + ":"), std::string::npos)
                << message;
            EXPECT_NE(message.find(c.expected_words), std::string::npos) << message;
        }
    }
    // Tiny and huge quaternions still have a direction.
    EXPECT_LE(QuatDistance(NormalizeOrThrow(Quat(1e-300, 0, 1e-300, 0)),
                           Quat(std::sqrt(0.5), 0, std::sqrt(0.5), 0)),
              kRoundTrip);
    EXPECT_LE(QuatDistance(NormalizeOrThrow(Quat(0, 1e300, 0, 1e300)),
                           Quat(0, std::sqrt(0.5), 0, std::sqrt(0.5))),
              kRoundTrip);
}

TEST(Errors, ZeroOrNonFiniteAxisAndAngles) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(QuatFromAxisAngle({0, 0, 0}, 1.0), AnimError);
    EXPECT_THROW(QuatFromAxisAngle({nan, 0, 1}, 1.0), AnimError);
    EXPECT_THROW(QuatFromAxisAngle({0, 0, 1}, nan), AnimError);
    EXPECT_THROW(QuatFromAxisAngle({0, 0, 1}, HUGE_VAL), AnimError);
    EXPECT_THROW(QuatFromEuler({0, nan, 0}, EulerOrder::ZXY), AnimError);
    EXPECT_THROW(ToEuler(Quat(0, 0, 0, 0), EulerOrder::XYZ), AnimError);
    glm::dvec3 axis;
    double radians = 0.0;
    EXPECT_THROW(ToAxisAngle(Quat(nan, 0, 0, 0), &axis, &radians), AnimError);
}

}  // namespace
}  // namespace smear::anim
