#include "anim/curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "anim/error.h"

namespace smear::anim {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

const PathKind kAllKinds[] = {PathKind::Step,        PathKind::Linear, PathKind::CatmullRom,
                              PathKind::Centripetal, PathKind::Tcb,    PathKind::Bezier};

std::string KindName(PathKind kind) {
    switch (kind) {
        case PathKind::Step:
            return "Step";
        case PathKind::Linear:
            return "Linear";
        case PathKind::CatmullRom:
            return "CatmullRom";
        case PathKind::Centripetal:
            return "Centripetal";
        case PathKind::Tcb:
            return "Tcb";
        case PathKind::Bezier:
            return "Bezier";
    }
    return "?";
}

std::vector<PathKey> KeysAt(const std::vector<glm::dvec3>& points) {
    std::vector<PathKey> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keys[i].position = points[i];
    return keys;
}

// Random keys with uneven spacing (some chords 100x shorter than others),
// random TCB parameters and, for half of the keys, explicit tangents.
std::vector<PathKey> RandomKeys(std::mt19937_64& rng, int count, bool tcb_continuity) {
    std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
    std::uniform_real_distribution<double> step_scale(0.01, 1.0);
    std::uniform_real_distribution<double> tcb(-0.9, 0.9);
    std::vector<PathKey> keys(count);
    glm::dvec3 p(coordinate(rng), coordinate(rng), coordinate(rng));
    for (int i = 0; i < count; ++i) {
        keys[i].position = p;
        p += step_scale(rng) * glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng));
        keys[i].tension = tcb(rng);
        keys[i].continuity = tcb_continuity ? tcb(rng) : 0.0;
        keys[i].bias = tcb(rng);
        if (i % 2 == 0) {
            keys[i].tangent_in = glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng));
            keys[i].tangent_out = glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng));
        }
    }
    return keys;
}

double MaxCoordinate(const std::vector<PathKey>& keys) {
    double m = 0.0;
    for (const PathKey& k : keys)
        m = std::max({m, std::abs(k.position.x), std::abs(k.position.y), std::abs(k.position.z)});
    return m;
}

TEST(PathCurveTest, EveryKindPassesThroughEveryKey) {
    std::mt19937_64 rng(20240611);
    for (PathKind kind : kAllKinds) {
        for (int trial = 0; trial < 20; ++trial) {
            const std::vector<PathKey> keys = RandomKeys(rng, 2 + trial % 7, true);
            const PathCurve curve(keys, kind);
            // Hermite basis values at u = 0 and 1 are exact, so only the
            // rounding of one multiply-add chain of magnitude |P| remains.
            const double tolerance = 1e-12 * std::max(1.0, MaxCoordinate(keys));
            for (std::size_t i = 0; i < keys.size(); ++i) {
                const glm::dvec3 p = curve.Evaluate(static_cast<double>(i));
                EXPECT_NEAR(glm::length(p - keys[i].position), 0.0, tolerance)
                    << KindName(kind) << " trial " << trial << " key " << i;
            }
        }
    }
}

TEST(PathCurveTest, SingleKeyIsConstant) {
    for (PathKind kind : kAllKinds) {
        const PathCurve curve(KeysAt({{1.0, 2.0, 3.0}}), kind);
        EXPECT_EQ(curve.SegmentCount(), 0);
        EXPECT_EQ(curve.ParameterEnd(), 0.0);
        for (double U : {-1.0, 0.0, 0.5, 3.0}) {
            EXPECT_EQ(curve.Evaluate(U), glm::dvec3(1.0, 2.0, 3.0)) << KindName(kind);
            EXPECT_EQ(curve.Derivative(U), glm::dvec3(0.0)) << KindName(kind);
            EXPECT_EQ(curve.SecondDerivative(U), glm::dvec3(0.0)) << KindName(kind);
        }
    }
}

TEST(PathCurveTest, ParameterIsClamped) {
    const std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {1, 2, 0}, {3, 1, 1}});
    for (PathKind kind : kAllKinds) {
        const PathCurve curve(keys, kind);
        EXPECT_EQ(curve.Evaluate(-5.0), curve.Evaluate(0.0)) << KindName(kind);
        EXPECT_EQ(curve.Evaluate(7.0), curve.Evaluate(2.0)) << KindName(kind);
        EXPECT_EQ(curve.Derivative(7.0), curve.Derivative(2.0)) << KindName(kind);
    }
}

TEST(PathCurveTest, StepHoldsEachKeyUntilTheNext) {
    const std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {1, 0, 0}, {1, 5, 0}});
    const PathCurve curve(keys, PathKind::Step);
    struct Case {
        double U;
        int held_key;
    };
    const Case cases[] = {{0.0, 0}, {0.5, 0},   {std::nextafter(1.0, 0.0), 0},
                          {1.0, 1}, {1.999, 1}, {2.0, 2}};
    for (const Case& c : cases) {
        EXPECT_EQ(curve.Evaluate(c.U), keys[c.held_key].position) << "U = " << c.U;
        EXPECT_EQ(curve.Derivative(c.U), glm::dvec3(0.0));
    }
}

TEST(PathCurveTest, LinearMidpointsAndConstantDerivative) {
    const PathCurve curve(KeysAt({{0, 0, 0}, {2, 0, 0}, {2, 4, 0}}), PathKind::Linear);
    EXPECT_EQ(curve.Evaluate(0.5), glm::dvec3(1, 0, 0));
    EXPECT_EQ(curve.Evaluate(1.25), glm::dvec3(2, 1, 0));
    EXPECT_EQ(curve.Derivative(0.3), glm::dvec3(2, 0, 0));
    EXPECT_EQ(curve.Derivative(1.7), glm::dvec3(0, 4, 0));
}

// Derivative at U approached from the left: the previous segment at its end.
glm::dvec3 LeftDerivative(const PathCurve& curve, int key) {
    return curve.Derivative(std::nextafter(static_cast<double>(key), 0.0));
}

TEST(PathCurveTest, UniformCatmullRomAndTcbAreC1AtInteriorKeys) {
    std::mt19937_64 rng(7);
    for (PathKind kind : {PathKind::CatmullRom, PathKind::Tcb}) {
        for (int trial = 0; trial < 20; ++trial) {
            const std::vector<PathKey> keys =
                RandomKeys(rng, 3 + trial % 6, /*tcb_continuity=*/false);
            const PathCurve curve(keys, kind);
            for (int i = 1; i + 1 < static_cast<int>(keys.size()); ++i) {
                const glm::dvec3 left = LeftDerivative(curve, i);
                const glm::dvec3 right = curve.Derivative(static_cast<double>(i));
                // nextafter moves u by ~1e-16, changing P' by |P''| 1e-16;
                // derivatives here are below 1e3, so 1e-9 has ample margin.
                EXPECT_NEAR(glm::length(left - right), 0.0, 1e-9)
                    << KindName(kind) << " trial " << trial << " key " << i;
            }
        }
    }
}

TEST(PathCurveTest, CentripetalIsC1InItsKnotParameter) {
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 20; ++trial) {
        const std::vector<PathKey> keys = RandomKeys(rng, 3 + trial % 6, false);
        const PathCurve curve(keys, PathKind::Centripetal);
        for (int i = 1; i + 1 < static_cast<int>(keys.size()); ++i) {
            // dP/dt = dP/dU / d for the segment's knot interval d.
            const double d_before = std::sqrt(glm::length(keys[i].position - keys[i - 1].position));
            const double d_after = std::sqrt(glm::length(keys[i + 1].position - keys[i].position));
            const glm::dvec3 left = LeftDerivative(curve, i) / d_before;
            const glm::dvec3 right = curve.Derivative(static_cast<double>(i)) / d_after;
            // As above; division by d >= 0.3 keeps the error well below 1e-9.
            EXPECT_NEAR(glm::length(left - right), 0.0, 1e-9) << "trial " << trial << " key " << i;
        }
    }
}

TEST(PathCurveTest, TcbWithZeroParametersIsUniformCatmullRom) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 10; ++trial) {
        std::vector<PathKey> keys = RandomKeys(rng, 2 + trial, true);
        for (PathKey& k : keys) k.tension = k.continuity = k.bias = 0.0;
        const PathCurve tcb(keys, PathKind::Tcb);
        const PathCurve catmull_rom(keys, PathKind::CatmullRom);
        // Same tangents by two groupings of the same sums: a few ulps of |P|.
        const double tolerance = 1e-12 * std::max(1.0, MaxCoordinate(keys));
        for (double U = 0.0; U <= tcb.ParameterEnd(); U += 0.01) {
            EXPECT_NEAR(glm::length(tcb.Evaluate(U) - catmull_rom.Evaluate(U)), 0.0, tolerance);
            EXPECT_NEAR(glm::length(tcb.Derivative(U) - catmull_rom.Derivative(U)), 0.0, tolerance);
        }
    }
}

// Tangents at the middle key of (0,0,0) (1,0,0) (1,2,0) for parameter values
// whose Kochanek-Bartels tangents have a simple closed form; chord_before =
// (1,0,0), chord_after = (0,2,0).
TEST(PathCurveTest, TcbParametersShapeTheTangentsAsInThePaper) {
    struct Case {
        const char* name;
        double tension, continuity, bias;
        glm::dvec3 incoming, outgoing;
    };
    const Case cases[] = {
        {"catmull-rom", 0, 0, 0, {0.5, 1, 0}, {0.5, 1, 0}},
        {"tension 1 stops at the key", 1, 0, 0, {0, 0, 0}, {0, 0, 0}},
        {"tension -1 doubles the tangent", -1, 0, 0, {1, 2, 0}, {1, 2, 0}},
        {"bias 1 follows the chord before", 0, 0, 1, {1, 0, 0}, {1, 0, 0}},
        {"bias -1 follows the chord after", 0, 0, -1, {0, 2, 0}, {0, 2, 0}},
        {"continuity -1 is a corner", 0, -1, 0, {1, 0, 0}, {0, 2, 0}},
        {"continuity 1 swaps the chords", 0, 1, 0, {0, 2, 0}, {1, 0, 0}},
    };
    for (const Case& c : cases) {
        std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}});
        keys[1].tension = c.tension;
        keys[1].continuity = c.continuity;
        keys[1].bias = c.bias;
        const PathCurve curve(keys, PathKind::Tcb);
        // Products of small dyadic numbers: exact up to a couple of ulps.
        EXPECT_NEAR(glm::length(LeftDerivative(curve, 1) - c.incoming), 0.0, 1e-12) << c.name;
        EXPECT_NEAR(glm::length(curve.Derivative(1.0) - c.outgoing), 0.0, 1e-12) << c.name;
    }
}

TEST(PathCurveTest, EndsUseReflectedPhantomPoints) {
    // P_{-1} = 2 P_0 - P_1 makes the end tangent the chord to the neighbour.
    const std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {2, 1, 0}, {3, 3, 1}});
    for (PathKind kind : {PathKind::CatmullRom, PathKind::Tcb, PathKind::Bezier}) {
        const PathCurve curve(keys, kind);
        EXPECT_NEAR(glm::length(curve.Derivative(0.0) - glm::dvec3(2, 1, 0)), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(curve.Derivative(2.0) - glm::dvec3(1, 2, 1)), 0.0, 1e-12);
    }
    // Two centripetal keys: a straight line at constant speed.
    const PathCurve line(KeysAt({{0, 0, 0}, {3, 4, 0}}), PathKind::Centripetal);
    for (double U : {0.0, 0.25, 0.5, 1.0}) {
        EXPECT_NEAR(glm::length(line.Evaluate(U) - U * glm::dvec3(3, 4, 0)), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(line.Derivative(U) - glm::dvec3(3, 4, 0)), 0.0, 1e-12);
    }
}

TEST(PathCurveTest, BezierUsesExplicitTangentsAndFallsBackToCatmullRom) {
    std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0}});
    const PathCurve no_tangents(keys, PathKind::Bezier);
    const PathCurve catmull_rom(keys, PathKind::CatmullRom);
    for (double U = 0.0; U <= 3.0; U += 0.125)
        EXPECT_EQ(no_tangents.Evaluate(U), catmull_rom.Evaluate(U)) << "U = " << U;

    keys[1].tangent_in = glm::dvec3(0, 3, 0);
    keys[1].tangent_out = glm::dvec3(5, 0, 0);
    const PathCurve bezier(keys, PathKind::Bezier);
    EXPECT_NEAR(glm::length(LeftDerivative(bezier, 1) - glm::dvec3(0, 3, 0)), 0.0, 1e-12);
    EXPECT_EQ(bezier.Derivative(1.0), glm::dvec3(5, 0, 0));
    // Key 2 has no tangents: Catmull-Rom's (P3 - P1) / 2 on both sides.
    EXPECT_EQ(bezier.Derivative(2.0), glm::dvec3(1, 0, 0));
    EXPECT_NEAR(glm::length(LeftDerivative(bezier, 2) - glm::dvec3(1, 0, 0)), 0.0, 1e-12);
}

TEST(PathCurveTest, DerivativesMatchFiniteDifferences) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> local(0.05, 0.95);
    const double h = 1e-4;
    for (PathKind kind : {PathKind::Linear, PathKind::CatmullRom, PathKind::Centripetal,
                          PathKind::Tcb, PathKind::Bezier}) {
        for (int trial = 0; trial < 10; ++trial) {
            const std::vector<PathKey> keys = RandomKeys(rng, 2 + trial % 5, true);
            const PathCurve curve(keys, kind);
            for (int i = 0; i < curve.SegmentCount(); ++i) {
                const PathCurve::Segment& s = curve.segment(i);
                // On a cubic the central differences' truncation error is
                // exactly h²/6 |P'''| (first) and 0 (second); |P'''| = 6|d|
                // with d = 2(p0 - p1) + m0 + m1. Rounding adds eps |P| / h and
                // eps |P| / h² respectively (times a small constant, 4).
                const double third = 6.0 * glm::length(2.0 * (s.p0 - s.p1) + s.m0 + s.m1);
                const double scale =
                    std::max(1.0, MaxCoordinate(keys) + glm::length(s.m0) + glm::length(s.m1));
                const double first_tolerance = h * h / 6.0 * third + 4.0 * kEpsilon * scale / h;
                const double second_tolerance = 4.0 * kEpsilon * scale / (h * h);
                const double U = i + local(rng);
                const glm::dvec3 p_minus = curve.Evaluate(U - h), p = curve.Evaluate(U),
                                 p_plus = curve.Evaluate(U + h);
                const glm::dvec3 first = (p_plus - p_minus) / (2.0 * h);
                const glm::dvec3 second = (p_plus - 2.0 * p + p_minus) / (h * h);
                EXPECT_NEAR(glm::length(curve.Derivative(U) - first), 0.0, first_tolerance)
                    << KindName(kind) << " U = " << U;
                EXPECT_NEAR(glm::length(curve.SecondDerivative(U) - second), 0.0, second_tolerance)
                    << KindName(kind) << " U = " << U;
                // And the first derivative of the derivative, for P''.
                const glm::dvec3 second_from_first =
                    (curve.Derivative(U + h) - curve.Derivative(U - h)) / (2.0 * h);
                EXPECT_NEAR(glm::length(curve.SecondDerivative(U) - second_from_first), 0.0,
                            first_tolerance)
                    << KindName(kind) << " U = " << U;
            }
        }
    }
}

// --- Centripetal versus uniform Catmull-Rom (Yuksel, Schaefer, Keyser 2011) ---

struct SegmentShape {
    double min_speed = 0.0;  // min |P'(u)| over dense samples, relative to the chord
    bool self_intersects = false;
};

double Cross2(const glm::dvec3& o, const glm::dvec3& a, const glm::dvec3& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool ProperlyIntersect(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                       const glm::dvec3& d) {
    return Cross2(c, d, a) * Cross2(c, d, b) < 0.0 && Cross2(a, b, c) * Cross2(a, b, d) < 0.0;
}

// Samples segment i densely (in the z = 0 plane) and tests the polyline for
// crossings between non-adjacent pieces: a loop shows up as a crossing.
SegmentShape ShapeOfSegment(const PathCurve& curve, int i) {
    constexpr int kSamples = 400;
    std::vector<glm::dvec3> points(kSamples + 1);
    SegmentShape shape;
    shape.min_speed = std::numeric_limits<double>::infinity();
    const double chord = glm::length(curve.segment(i).p1 - curve.segment(i).p0);
    for (int k = 0; k <= kSamples; ++k) {
        const double U = i + static_cast<double>(k) / kSamples;
        points[k] = curve.Evaluate(U);
        shape.min_speed = std::min(shape.min_speed, glm::length(curve.Derivative(U)) / chord);
    }
    for (int a = 0; a < kSamples && !shape.self_intersects; ++a)
        for (int b = a + 2; b < kSamples; ++b)
            if (ProperlyIntersect(points[a], points[a + 1], points[b], points[b + 1])) {
                shape.self_intersects = true;
                break;
            }
    return shape;
}

struct YukselCase {
    const char* name;
    std::vector<glm::dvec3> points;
    int segment;  // the segment where uniform Catmull-Rom misbehaves
};

const std::vector<YukselCase>& YukselCases() {
    static const std::vector<YukselCase> cases = {
        {"short middle chord", {{0, 0, 0}, {1, 1, 0}, {1.1, 1, 0}, {2, 0, 0}}, 1},
        {"very short middle chord", {{0, 0, 0}, {1, 1, 0}, {1.02, 1, 0}, {2, 0, 0}}, 1},
        {"short chord at a peak", {{0, 0, 0}, {2, 2, 0}, {2.1, 1.9, 0}, {3, 0, 0}}, 1},
        {"short chord turning right", {{0, 0, 0}, {0, 1, 0}, {0.1, 1.05, 0}, {1, 0.8, 0}}, 1},
        {"short chord in a corner", {{0, 0, 0}, {1, 0, 0}, {1.05, 0.05, 0}, {1, 1, 0}}, 1},
        {"short chord in a valley", {{-1, 1, 0}, {0, 0, 0}, {0.1, 0, 0}, {1.1, 1, 0}}, 1},
    };
    return cases;
}

TEST(PathCurveTest, UniformCatmullRomLoopsOnTheYukselPolygons) {
    // The contrast for the test below: the same polygons do break uniform
    // Catmull-Rom, so the centripetal test is not vacuous.
    for (const YukselCase& c : YukselCases()) {
        const PathCurve uniform(KeysAt(c.points), PathKind::CatmullRom);
        const SegmentShape shape = ShapeOfSegment(uniform, c.segment);
        EXPECT_TRUE(shape.self_intersects || shape.min_speed < 1e-3)
            << c.name << ": min speed " << shape.min_speed;
    }
}

TEST(PathCurveTest, CentripetalHasNoCuspOrLoopOnTheYukselPolygons) {
    for (const YukselCase& c : YukselCases()) {
        const PathCurve centripetal(KeysAt(c.points), PathKind::Centripetal);
        for (int i = 0; i < centripetal.SegmentCount(); ++i) {
            const SegmentShape shape = ShapeOfSegment(centripetal, i);
            EXPECT_FALSE(shape.self_intersects) << c.name << " segment " << i;
            // Yuksel et al. prove |P'| > 0; the bound 1e-3 of the chord per
            // unit u flags anything close to a cusp on these polygons.
            EXPECT_GT(shape.min_speed, 1e-3) << c.name << " segment " << i;
        }
    }
}

TEST(PathCurveTest, CentripetalHasNoCuspOrLoopOnRandomPolygons) {
    std::mt19937_64 rng(2011);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    std::uniform_real_distribution<double> log_scale(-3.0, 0.0);
    for (int trial = 0; trial < 40; ++trial) {
        std::vector<glm::dvec3> points;
        glm::dvec3 p(0.0);
        for (int k = 0; k < 5; ++k) {
            points.push_back(p);
            // Chords from 0.001 to 1: the uneven spacing that breaks uniform CR.
            p += std::pow(10.0, log_scale(rng)) *
                 glm::normalize(glm::dvec3(coordinate(rng), coordinate(rng), 0.0));
        }
        const PathCurve curve(KeysAt(points), PathKind::Centripetal);
        for (int i = 0; i < curve.SegmentCount(); ++i) {
            const SegmentShape shape = ShapeOfSegment(curve, i);
            EXPECT_FALSE(shape.self_intersects) << "trial " << trial << " segment " << i;
            EXPECT_GT(shape.min_speed, 0.0) << "trial " << trial << " segment " << i;
        }
    }
}

TEST(PathCurveTest, CentripetalCoincidentKeysGiveNoNaN) {
    const PathCurve curve(KeysAt({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 1, 0}, {2, 1, 0}}),
                          PathKind::Centripetal);
    for (double U = 0.0; U <= curve.ParameterEnd(); U += 0.05) {
        const glm::dvec3 p = curve.Evaluate(U), d = curve.Derivative(U),
                         dd = curve.SecondDerivative(U);
        for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(std::isfinite(p[c]) && std::isfinite(d[c]) && std::isfinite(dd[c]))
                << "U = " << U;
        }
    }
    // The zero-length segment is the point itself, and the curve arrives and
    // leaves with zero velocity (the limit as the two keys merge).
    EXPECT_EQ(curve.Evaluate(1.5), glm::dvec3(1, 0, 0));
    EXPECT_EQ(curve.Derivative(1.0), glm::dvec3(0.0));
    EXPECT_NEAR(glm::length(LeftDerivative(curve, 1)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(curve.Derivative(2.0)), 0.0, 1e-12);
}

TEST(PathCurveTest, RejectsNoKeys) {
    EXPECT_THROW(PathCurve({}, PathKind::Linear), AnimError);
}

TEST(PathCurveTest, RejectsNonFiniteInputNamingTheKey) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    struct Case {
        const char* name;
        int bad_key;
        void (*corrupt)(PathKey&, double, double);
        const char* expected_text;
    };
    const Case cases[] = {
        {"NaN position", 2, [](PathKey& k, double n, double) { k.position.y = n; }, "position"},
        {"Inf position", 0, [](PathKey& k, double, double i) { k.position.x = i; }, "position"},
        {"NaN tangent_in", 1,
         [](PathKey& k, double n, double) { k.tangent_in = glm::dvec3(0, n, 0); }, "tangent_in"},
        {"Inf tangent_out", 3,
         [](PathKey& k, double, double i) { k.tangent_out = glm::dvec3(-i, 0, 0); }, "tangent_out"},
        {"NaN tension", 1, [](PathKey& k, double n, double) { k.tension = n; }, "tension"},
    };
    for (const Case& c : cases) {
        std::vector<PathKey> keys = KeysAt({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
        c.corrupt(keys[c.bad_key], nan, inf);
        try {
            PathCurve curve(keys, PathKind::Tcb);
            ADD_FAILURE() << c.name << ": no exception";
        } catch (const AnimError& e) {
            EXPECT_EQ(e.key_index(), c.bad_key) << c.name;
            const std::string message = e.what();
            EXPECT_NE(message.find("key " + std::to_string(c.bad_key)), std::string::npos)
                << message;
            EXPECT_NE(message.find(c.expected_text), std::string::npos) << message;
        }
    }
}

}  // namespace
}  // namespace smear::anim
