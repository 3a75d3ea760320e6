#include "render/shutter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "render/chi_square_testing.h"

namespace smear::render {
namespace {

using scene::ShutterCurve;
using testing::Uniform;

// Chi-square tests in this file: box, triangle, table, table with closed ends.
constexpr int kChiSquareTests = 4;
const double kLevel = testing::SidakLevel(0.01, kChiSquareTests);

scene::RenderSettings Settings(ShutterCurve curve, std::vector<double> table = {},
                               double rolling = 0.0) {
    scene::RenderSettings s;
    s.shutter_curve = curve;
    s.shutter_table = std::move(table);
    s.rolling_shutter = rolling;
    s.loc = FileLoc{"shot.toml", 12, 3};
    return s;
}

const std::vector<double> kFivePointTable = {0.0, 1.0, 0.5, 2.0, 0.25};

TEST(ShutterSampler, RejectsBadTablesWithAClearMessage) {
    struct Case {
        std::vector<double> table;
        double rolling;
        std::string expected_text;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const Case cases[] = {
        {{}, 0.0, "render.shutter_table has 0 value(s): expected at least 2"},
        {{1.0}, 0.0, "render.shutter_table has 1 value(s): expected at least 2"},
        {{1.0, -0.5}, 0.0, "render.shutter_table[1] = -0.5: expected a finite openness >= 0"},
        {{nan, 1.0}, 0.0, "render.shutter_table[0] = nan"},
        {{1.0, inf}, 0.0, "render.shutter_table[1] = inf"},
        {{0.0, 0.0, 0.0}, 0.0, "render.shutter_table is all zeros"},
        {{1.0, 1.0}, 1.5, "render.rolling_shutter = 1.5: expected"},
        {{1.0, 1.0}, -0.1, "render.rolling_shutter = -0.1: expected"},
    };
    for (const Case& c : cases) {
        try {
            ShutterSampler s(Settings(ShutterCurve::Table, c.table, c.rolling));
            ADD_FAILURE() << "no exception for " << c.expected_text;
        } catch (const std::invalid_argument& e) {
            std::string what = e.what();
            EXPECT_NE(what.find("shot.toml:12:3: "), std::string::npos) << what;
            EXPECT_NE(what.find(c.expected_text), std::string::npos) << what;
        }
    }
    // The table is only validated when the curve uses it.
    EXPECT_NO_THROW(ShutterSampler(Settings(ShutterCurve::Box, {})));
}

TEST(ShutterSampler, DensityIntegratesToOne) {
    const ShutterSampler samplers[] = {
        ShutterSampler(Settings(ShutterCurve::Box)),
        ShutterSampler(Settings(ShutterCurve::Triangle)),
        ShutterSampler(Settings(ShutterCurve::Table, kFivePointTable)),
        ShutterSampler(Settings(ShutterCurve::Table, {3.0, 3.0})),
    };
    for (const ShutterSampler& s : samplers) {
        // Simpson over 4 (or 2) aligned linear pieces is exact up to rounding.
        double integral = 0.0;
        for (int k = 0; k < 4; ++k)
            integral += testing::IntegrateSimpson1D([&](double f) { return s.Density(f); }, k / 4.0,
                                                    (k + 1) / 4.0, 2);
        EXPECT_NEAR(integral, 1.0, 1e-12);
        EXPECT_EQ(s.Density(-0.01), 0.0);
        EXPECT_EQ(s.Density(1.01), 0.0);
    }
}

// Exact CDF of a piecewise-linear table, independent of the sampler's code.
double TableCdf(const std::vector<double>& t, double f) {
    const int pieces = static_cast<int>(t.size()) - 1;
    double total = 0.0, below = 0.0;
    for (int k = 0; k < pieces; ++k) {
        const double a = k / static_cast<double>(pieces), b = (k + 1) / static_cast<double>(pieces);
        total += 0.5 * (t[k] + t[k + 1]) * (b - a);
        if (f >= b) {
            below += 0.5 * (t[k] + t[k + 1]) * (b - a);
        } else if (f > a) {
            const double x = (f - a) / (b - a);
            below += (t[k] * x + 0.5 * (t[k + 1] - t[k]) * x * x) * (b - a);
        }
    }
    return below / total;
}

TEST(ShutterSampler, TableInvertsTheCdfExactly) {
    const std::vector<std::vector<double>> tables = {
        kFivePointTable, {1.0, 1.0}, {0.0, 0.0, 1.0}, {2.0, 1.0, 1.0 + 1e-13, 0.0}};
    for (const auto& table : tables) {
        ShutterSampler s(Settings(ShutterCurve::Table, table));
        double previous = 0.0;
        for (int i = 0; i <= 1000; ++i) {
            const double u = std::min(i / 1000.0, 0x1.fffffffffffffp-1);
            const double f = s.SampleFraction(u);
            ASSERT_GE(f, previous);  // monotone
            ASSERT_LE(f, 1.0);
            // The quadratic root is solved in closed form: only rounding (~1e-15) remains.
            EXPECT_NEAR(TableCdf(table, f), u, 1e-12) << "u " << u;
            previous = f;
        }
    }
    // A closed start: the first open instant is where the openness starts rising.
    EXPECT_DOUBLE_EQ(
        ShutterSampler(Settings(ShutterCurve::Table, {0.0, 0.0, 1.0})).SampleFraction(0.0), 0.5);
}

TEST(ShutterSampler, BoxAndTriangleInverses) {
    ShutterSampler box(Settings(ShutterCurve::Box));
    ShutterSampler tri(Settings(ShutterCurve::Triangle));
    struct Case {
        double u, box, triangle;
    };
    // Triangle CDF: 2f^2 below 1/2, 1 - 2(1-f)^2 above.
    const Case cases[] = {
        {0.0, 0.0, 0.0}, {0.125, 0.125, 0.25}, {0.5, 0.5, 0.5}, {0.875, 0.875, 0.75}};
    for (const Case& c : cases) {
        EXPECT_DOUBLE_EQ(box.SampleFraction(c.u), c.box);
        EXPECT_DOUBLE_EQ(tri.SampleFraction(c.u), c.triangle);
    }
}

struct ChiSquareCase {
    const char* name;
    ShutterCurve curve;
    std::vector<double> table;
    ShutterCurve wrong_curve;  // the test must reject samples against this density
    std::vector<double> wrong_table;
};

testing::ChiSquareResult ShutterChiSquare(const ShutterSampler& sampler,
                                          const ShutterSampler& density, uint64_t seed) {
    // 40 bins: every table knot (multiples of 1/4) and the triangle's peak are bin
    // edges, so Simpson integrates the linear pieces exactly.
    const int bins = 40, n = 1000000;
    std::mt19937_64 rng(seed);
    std::vector<double> observed(bins, 0.0), expected(bins, 0.0);
    for (int i = 0; i < n; ++i)
        observed[std::min(static_cast<int>(sampler.SampleFraction(Uniform(rng)) * bins),
                          bins - 1)] += 1.0;
    for (int b = 0; b < bins; ++b)
        expected[b] = n * testing::IntegrateSimpson1D([&](double f) { return density.Density(f); },
                                                      b / double(bins), (b + 1) / double(bins), 2);
    return testing::ChiSquareTest(observed, expected, n, kLevel);
}

TEST(ShutterSamplerChiSquare, SamplesFollowDensity) {
    const ChiSquareCase cases[] = {
        {"box", ShutterCurve::Box, {}, ShutterCurve::Triangle, {}},
        {"triangle", ShutterCurve::Triangle, {}, ShutterCurve::Box, {}},
        {"five-point table",
         ShutterCurve::Table,
         kFivePointTable,
         ShutterCurve::Table,
         {0.0, 1.0, 0.5, 1.8, 0.25}},
        {"table with closed ends",
         ShutterCurve::Table,
         {0.0, 1.0, 1.0, 0.0},
         ShutterCurve::Triangle,
         {}},
    };
    uint64_t seed = 1;
    for (const ChiSquareCase& c : cases) {
        ShutterSampler sampler(Settings(c.curve, c.table));
        auto r = ShutterChiSquare(sampler, sampler, seed);
        EXPECT_TRUE(r.passed) << c.name << ": " << r.message;
        auto wrong =
            ShutterChiSquare(sampler, ShutterSampler(Settings(c.wrong_curve, c.wrong_table)), seed);
        EXPECT_FALSE(wrong.passed) << c.name << " against a wrong density: " << wrong.message;
        ++seed;
    }
}

TEST(ShutterSampler, RollingShutterOffsetsRows) {
    const double rolling = 0.25;
    const int height = 5;
    ShutterSampler s(Settings(ShutterCurve::Triangle, {}, rolling));
    struct Case {
        int row;
        double start;
    };
    const Case cases[] = {{0, 0.0}, {1, 0.0625}, {2, 0.125}, {4, 0.25}};
    for (const Case& c : cases) {
        EXPECT_DOUBLE_EQ(s.RowStart(c.row, height), c.start);
        for (double u : {0.0, 0.3, 0.5, 0.9}) {
            // Each row's exposure is the global curve compressed into (1 - rolling).
            EXPECT_DOUBLE_EQ(s.SampleFractionForRow(u, c.row, height),
                             c.start + (1.0 - rolling) * s.SampleFraction(u));
        }
    }
    // The last row closes with the interval: u -> 1 - 2^-53 maps to 1 - sqrt(2^-54) ~ 1 - 7.5e-9
    // through the triangle's square-root inverse.
    EXPECT_NEAR(s.SampleFractionForRow(0x1.fffffffffffffp-1, height - 1, height), 1.0, 1e-8);
    ShutterSampler global(Settings(ShutterCurve::Box));
    EXPECT_DOUBLE_EQ(global.SampleFractionForRow(0.7, 3, height), 0.7);
    EXPECT_DOUBLE_EQ(s.RowStart(0, 1), 0.0);  // a single row has no offset
}

}  // namespace
}  // namespace smear::render
