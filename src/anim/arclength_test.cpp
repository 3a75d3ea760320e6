#include "anim/arclength.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace smear::anim {
namespace {

std::vector<PathKey> KeysAt(const std::vector<glm::dvec3>& points) {
    std::vector<PathKey> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keys[i].position = points[i];
    return keys;
}

std::vector<PathKey> RandomKeys(std::mt19937_64& rng, int count) {
    std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
    std::uniform_real_distribution<double> step_scale(0.05, 1.0);
    std::vector<PathKey> keys(count);
    glm::dvec3 p(coordinate(rng), coordinate(rng), coordinate(rng));
    for (int i = 0; i < count; ++i) {
        keys[i].position = p;
        p += step_scale(rng) * glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng));
    }
    return keys;
}

// An independent reference: composite Simpson on |P'| from PathCurve's own
// Derivative, 2 * 4096 panels per unit of U. Its error is (h^4/180) |s''''|
// per unit, with h = 1/8192: ~1e-18 |s''''|, far below what is checked.
double ReferenceLength(const PathCurve& curve, double U) {
    constexpr int kPanelsPerUnit = 8192;
    double total = 0.0;
    for (int i = 0; i < curve.SegmentCount() && i < U; ++i) {
        const double a = i, b = std::min(U, i + 1.0);
        const int panels =
            std::max(2, static_cast<int>(std::ceil((b - a) * kPanelsPerUnit / 2)) * 2);
        const double h = (b - a) / panels;
        // Stay inside segment i: Derivative at a segment's own end is its
        // left-hand value only at U = ParameterEnd(), so evaluate at b - 0.
        const auto speed = [&](double x) {
            return glm::length(curve.Derivative(std::min(x, std::nextafter(i + 1.0, 0.0))));
        };
        double sum = speed(a) + speed(b);
        for (int k = 1; k < panels; ++k) sum += (k % 2 ? 4.0 : 2.0) * speed(a + k * h);
        total += sum * h / 3.0;
    }
    return total;
}

TEST(ArcLengthTest, StraightLinesHaveExactLength) {
    struct Case {
        const char* name;
        PathKind kind;
        std::vector<glm::dvec3> points;
        double length;
        double U, length_at_U;
    };
    const Case cases[] = {
        {"linear 3-4-5", PathKind::Linear, {{0, 0, 0}, {3, 4, 0}}, 5.0, 0.5, 2.5},
        {"linear polyline",
         PathKind::Linear,
         {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 2, 2}},
         5.0,
         1.5,
         2.0},
        {"centripetal two keys", PathKind::Centripetal, {{1, 1, 1}, {1, 1, 4}}, 3.0, 0.25, 0.75},
        {"catmull-rom collinear evenly spaced",
         PathKind::CatmullRom,
         {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}},
         3.0,
         2.5,
         2.5},
        {"step measures its jumps",
         PathKind::Step,
         {{0, 0, 0}, {0, 2, 0}, {0, 2, 1}},
         3.0,
         1.5,
         2.5},
    };
    for (const Case& c : cases) {
        const PathCurve curve(KeysAt(c.points), c.kind);
        const ArcLength arc(curve);
        // Constant speed: the Gauss rule is exact up to rounding of ~40 terms.
        EXPECT_NEAR(arc.TotalLength(), c.length, 1e-13) << c.name;
        EXPECT_NEAR(arc.LengthAt(c.U), c.length_at_U, 1e-13) << c.name;
        EXPECT_NEAR(arc.ParameterAt(c.length_at_U), c.U, 1e-13) << c.name;
    }
}

TEST(ArcLengthTest, SingleKeyHasZeroLength) {
    const PathCurve curve(KeysAt({{1, 2, 3}}), PathKind::Centripetal);
    const ArcLength arc(curve);
    EXPECT_EQ(arc.TotalLength(), 0.0);
    EXPECT_EQ(arc.LengthAt(0.5), 0.0);
    EXPECT_EQ(arc.ParameterAt(1.0), 0.0);
}

TEST(ArcLengthTest, MatchesIndependentIntegrationOnRandomCurves) {
    std::mt19937_64 rng(1990);
    for (PathKind kind : {PathKind::Centripetal, PathKind::CatmullRom, PathKind::Tcb}) {
        for (int trial = 0; trial < 6; ++trial) {
            const PathCurve curve(RandomKeys(rng, 3 + trial), kind);
            const ArcLength arc(curve);
            const double total = ReferenceLength(curve, curve.ParameterEnd());
            // The tables and the fixed rule (default tolerance 1e-12) against
            // the reference: 1e-12 of the path length, plus summation rounding.
            EXPECT_NEAR(arc.TotalLength(), total, 2e-12 * total) << trial;
            std::uniform_real_distribution<double> parameter(0.0, curve.ParameterEnd());
            for (int k = 0; k < 25; ++k) {
                const double U = parameter(rng);
                EXPECT_NEAR(arc.LengthAt(U), ReferenceLength(curve, U), 2e-12 * total)
                    << "trial " << trial << " U = " << U;
            }
        }
    }
}

TEST(ArcLengthTest, LooserToleranceStaysWithinItsBudget) {
    std::mt19937_64 rng(5);
    for (double tolerance : {1e-6, 1e-9}) {
        const PathCurve curve(RandomKeys(rng, 6), PathKind::Centripetal);
        const ArcLength arc(curve, tolerance);
        const double total = ReferenceLength(curve, curve.ParameterEnd());
        EXPECT_NEAR(arc.TotalLength(), total, tolerance * total) << tolerance;
        for (double U = 0.0; U <= curve.ParameterEnd(); U += 0.37)
            EXPECT_NEAR(arc.LengthAt(U), ReferenceLength(curve, U), tolerance * total);
    }
}

TEST(ArcLengthTest, ParameterAtInvertsLengthAt) {
    std::mt19937_64 rng(42);
    for (PathKind kind : {PathKind::Linear, PathKind::Centripetal, PathKind::CatmullRom,
                          PathKind::Bezier, PathKind::Step}) {
        for (int trial = 0; trial < 5; ++trial) {
            const PathCurve curve(RandomKeys(rng, 2 + 2 * trial), kind);
            const ArcLength arc(curve);
            std::uniform_real_distribution<double> parameter(0.0, curve.ParameterEnd());
            for (int k = 0; k < 200; ++k) {
                const double U = parameter(rng);
                // Random keys keep |P'| well away from zero, so the inverse is
                // well conditioned; 1e-10 leaves room for the Newton stop.
                EXPECT_NEAR(arc.ParameterAt(arc.LengthAt(U)), U, 1e-10)
                    << "kind " << static_cast<int>(kind) << " trial " << trial;
            }
            EXPECT_EQ(arc.ParameterAt(0.0), 0.0);
            EXPECT_EQ(arc.ParameterAt(arc.TotalLength()), curve.ParameterEnd());
            EXPECT_EQ(arc.ParameterAt(-1.0), 0.0);
            EXPECT_EQ(arc.ParameterAt(arc.TotalLength() + 1.0), curve.ParameterEnd());
        }
    }
}

TEST(ArcLengthTest, LengthAndParameterAreMonotonic) {
    std::mt19937_64 rng(8);
    const PathCurve curve(RandomKeys(rng, 7), PathKind::Centripetal);
    const ArcLength arc(curve);
    double previous_s = -1.0;
    for (double U = 0.0; U <= curve.ParameterEnd(); U += 1.0 / 1024) {
        const double s = arc.LengthAt(U);
        EXPECT_GE(s, previous_s) << "U = " << U;
        previous_s = s;
    }
    double previous_U = -1.0;
    for (int k = 0; k <= 5000; ++k) {
        const double U = arc.ParameterAt(arc.TotalLength() * k / 5000.0);
        EXPECT_GE(U, previous_U) << "k = " << k;
        previous_U = U;
    }
}

// A key whose neighbours coincide makes uniform Catmull-Rom's tangent there
// zero: s(U) is flat at U = 1 and the inverse is ill conditioned, which is
// where Newton alone would divide by zero.
TEST(ArcLengthTest, InvertsThroughZeroSpeedPoints) {
    struct Case {
        const char* name;
        PathKind kind;
        std::vector<glm::dvec3> points;
    };
    const Case cases[] = {
        {"catmull-rom turning back", PathKind::CatmullRom, {{0, 0, 0}, {2, 1, 0}, {0, 0, 0}}},
        {"centripetal repeated key",
         PathKind::Centripetal,
         {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 3, 0}}},
        {"linear repeated key", PathKind::Linear, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 3, 0}}},
    };
    for (const Case& c : cases) {
        const PathCurve curve(KeysAt(c.points), c.kind);
        const ArcLength arc(curve);
        const double total = ReferenceLength(curve, curve.ParameterEnd());
        EXPECT_NEAR(arc.TotalLength(), total, 1e-11 * total) << c.name;
        for (int k = 0; k <= 1000; ++k) {
            const double s = arc.TotalLength() * k / 1000.0;
            const double U = arc.ParameterAt(s);
            // Compare in s, which stays well conditioned where |P'| -> 0.
            EXPECT_NEAR(arc.LengthAt(U), s, 1e-11 * total) << c.name << " s = " << s;
        }
        // Away from the zero-speed point the parameter itself comes back.
        for (double U : {0.3, 0.7, curve.ParameterEnd() - 0.2}) {
            EXPECT_NEAR(arc.ParameterAt(arc.LengthAt(U)), U, 1e-10) << c.name;
        }
    }
}

// Uniform Catmull-Rom on a short middle chord loops, with |P'| small but not
// zero in places: the verified-fixed-rule fallback and the bisection guard.
TEST(ArcLengthTest, HandlesLoopingUniformCatmullRom) {
    const PathCurve curve(KeysAt({{0, 0, 0}, {1, 1, 0}, {1.02, 1, 0}, {2, 0, 0}}),
                          PathKind::CatmullRom);
    const ArcLength arc(curve);
    const double total = ReferenceLength(curve, curve.ParameterEnd());
    EXPECT_NEAR(arc.TotalLength(), total, 2e-12 * total);
    for (double U = 0.0; U <= 3.0; U += 0.01) {
        EXPECT_NEAR(arc.LengthAt(U), ReferenceLength(curve, U), 2e-12 * total) << U;
        EXPECT_NEAR(arc.LengthAt(arc.ParameterAt(arc.LengthAt(U))), arc.LengthAt(U), 1e-12 * total)
            << U;
    }
}

// A Hermite segment with P'(u) = (u - c) a + (u - c)² b, a ⟂ b: an exact cusp
// inside a table cell, where one fixed Gauss rule is only O(h²) accurate. With
// |a| = 1, |b| = 3, |P'| = |w| sqrt(1 + 9 w²) for w = u - c, whose integral is
// G(w) = (1 + 9 w²)^(3/2) / 27: a closed form to compare against.
TEST(ArcLengthTest, ExactAcrossACuspInsideACell) {
    const double c = 0.41;  // in cell 13 of 32, off its quarter points
    const glm::dvec3 a(1, 0, 0), b(0, 3, 0);
    const auto derivative = [&](double u) { return (u - c) * a + (u - c) * (u - c) * b; };
    std::vector<PathKey> keys(2);
    keys[1].position =
        a * ((1 - c) * (1 - c) - c * c) / 2.0 + b * ((1 - c) * (1 - c) * (1 - c) + c * c * c) / 3.0;
    keys[0].tangent_out = derivative(0.0);
    keys[1].tangent_in = derivative(1.0);
    const PathCurve curve(keys, PathKind::Bezier);
    ASSERT_NEAR(glm::length(curve.Derivative(c)), 0.0, 1e-15);

    const auto G = [](double w) { return std::pow(1.0 + 9.0 * w * w, 1.5) / 27.0; };
    const auto exact = [&](double U) {
        return U <= c ? G(c) - G(c - U) : G(c) - G(0.0) + G(U - c) - G(0.0);
    };
    const ArcLength arc(curve);
    const double total = exact(1.0);
    // The adaptive fallback at the default 1e-12 relative tolerance.
    EXPECT_NEAR(arc.TotalLength(), total, 1e-12 * total);
    for (int k = 0; k <= 400; ++k) {
        const double U = k / 400.0 + (k % 2 ? 0.0 : 1.0 / 3000.0);  // hits the cusp's cell often
        if (U > 1.0) continue;
        EXPECT_NEAR(arc.LengthAt(U), exact(U), 1e-12 * total) << "U = " << U;
        // Inversion compared in s: dU/ds is unbounded at the cusp.
        EXPECT_NEAR(arc.LengthAt(arc.ParameterAt(exact(U))), exact(U), 1e-12 * total)
            << "U = " << U;
    }
}

}  // namespace
}  // namespace smear::anim
