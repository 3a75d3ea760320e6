#include "render/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <set>
#include <vector>

#include "render/chi_square_testing.h"

namespace smear::render {
namespace {

using testing::SphericalChiSquareSetup;
using testing::Uniform;

// Chi-square tests at kLevel in this file: cosine hemisphere, uniform sphere, two cones, tiny cone.
constexpr int kChiSquareTests = 5;
const double kLevel = testing::SidakLevel(0.01, kChiSquareTests);

std::vector<double> Dimensions(Sampler& s, int x, int y, int index, int count) {
    s.StartPixelSample(x, y, index);
    std::vector<double> v;
    for (int d = 0; d < count; ++d) v.push_back(s.Get1D());
    return v;
}

TEST(Sampler, SameInputsGiveSameValues) {
    Sampler a(7, 3, 64), b(7, 3, 64);
    for (int index : {0, 1, 63})
        EXPECT_EQ(Dimensions(a, 5, 9, index, 40), Dimensions(b, 5, 9, index, 40));
    // Call history in other pixels must not leak into a pixel's values.
    Sampler c(7, 3, 64);
    Dimensions(c, 100, 100, 12, 40);
    EXPECT_EQ(Dimensions(c, 5, 9, 1, 40), Dimensions(a, 5, 9, 1, 40));
}

TEST(Sampler, Get2DMatchesItsDimensionsAndAdvancesByTwo) {
    Sampler a(1, 1, 16);
    a.StartPixelSample(2, 3, 4);
    glm::dvec2 u = a.Get2D();
    EXPECT_EQ(a.dimension(), 2);
    double t = a.Get1D();
    EXPECT_EQ(a.dimension(), 3);
    Sampler b(1, 1, 16);
    b.StartPixelSample(2, 3, 4);
    EXPECT_EQ(b.Get2D(), u);
    EXPECT_EQ(b.Get1D(), t);
}

TEST(Sampler, DifferentInputsGiveDifferentValues) {
    struct Case {
        uint64_t seed;
        int frame, x, y, index;
    };
    const Case base{1, 1, 10, 20, 3};
    const std::vector<Case> changed = {
        {2, 1, 10, 20, 3}, {1, 2, 10, 20, 3}, {1, 1, 11, 20, 3},
        {1, 1, 10, 21, 3}, {1, 1, 10, 20, 4}, {1, 1, 20, 10, 3},  // swapped x, y
    };
    Sampler s0(base.seed, base.frame, 16);
    std::vector<double> v0 = Dimensions(s0, base.x, base.y, base.index, 40);
    for (const Case& c : changed) {
        Sampler s(c.seed, c.frame, 16);
        std::vector<double> v = Dimensions(s, c.x, c.y, c.index, 40);
        int equal = 0;
        for (size_t d = 0; d < v.size(); ++d) equal += v[d] == v0[d];
        // Two independent 32-bit (or 53-bit) values coincide with probability ~2^-32.
        EXPECT_EQ(equal, 0) << "seed " << c.seed << " frame " << c.frame << " pixel " << c.x << ","
                            << c.y << " index " << c.index;
    }
}

TEST(Sampler, ValuesLieInHalfOpenUnitInterval) {
    for (int spp : {1, 7, 256}) {
        Sampler s(12345, -2, spp);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x)
                for (int i = 0; i < spp; ++i) {
                    s.StartPixelSample(x, y, i);
                    for (int d = 0; d < 24; ++d) {
                        double v = s.Get1D();
                        ASSERT_GE(v, 0.0);
                        ASSERT_LT(v, 1.0);
                    }
                }
    }
}

// (0,m,2)-net: for every split m = i + j, each of the 2^i x 2^j elementary
// intervals holds exactly one of the 2^m points.
void ExpectNet(const std::vector<glm::dvec2>& pts, int m, const std::string& what) {
    for (int i = 0; i <= m; ++i) {
        const int nx = 1 << i, ny = 1 << (m - i);
        std::vector<int> count(nx * ny, 0);
        for (glm::dvec2 p : pts)
            ++count[static_cast<int>(p.y * ny) * nx + static_cast<int>(p.x * nx)];
        for (int c : count) ASSERT_EQ(c, 1) << what << ": strata " << nx << "x" << ny;
    }
}

TEST(Sampler, PixelAndOther2DDimensionsFormA0m2Net) {
    for (int m : {4, 6, 8}) {  // 16, 64, 256 spp
        const int spp = 1 << m;
        Sampler s(99, 4, spp);
        for (auto [x, y] : {std::pair{0, 0}, {17, 3}, {639, 359}})
            for (int dim : {0, 3, 7, 14}) {  // pixel, light position, BSDF direction, last LD pair
                std::vector<glm::dvec2> pts;
                for (int i = 0; i < spp; ++i) {
                    s.StartPixelSample(x, y, i);
                    for (int d = 0; d < dim; ++d) s.Get1D();
                    pts.push_back(s.Get2D());
                }
                ExpectNet(pts, m,
                          "spp " + std::to_string(spp) + " dim " + std::to_string(dim) + " pixel " +
                              std::to_string(x) + "," + std::to_string(y));
            }
    }
}

TEST(Sampler, TimeAndOther1DDimensionsHaveOneSamplePerInterval) {
    for (int spp : {16, 64, 256}) {
        Sampler s(5, 10, spp);
        for (int dim : {2, 3, 6, 9, 15}) {  // time, light choice, lobe, roulette, last LD
            std::vector<int> count(spp, 0);
            for (int i = 0; i < spp; ++i) {
                s.StartPixelSample(31, 7, i);
                for (int d = 0; d < dim; ++d) s.Get1D();
                ++count[static_cast<int>(s.Get1D() * spp)];
            }
            for (int c : count) ASSERT_EQ(c, 1) << "spp " << spp << " dim " << dim;
        }
    }
}

TEST(Sampler, NonPowerOfTwoCountsAreBalancedInDyadicIntervals) {
    const int spp = 100;
    Sampler s(5, 10, spp);
    std::vector<double> v;
    for (int i = 0; i < spp; ++i) {
        s.StartPixelSample(3, 4, i);
        s.Get2D();
        v.push_back(s.Get1D());  // time
    }
    for (int k = 0; (1 << k) <= spp; ++k) {
        const int n = 1 << k;
        std::vector<int> count(n, 0);
        for (double t : v) ++count[static_cast<int>(t * n)];
        for (int c : count) {
            EXPECT_GE(c, spp / n) << "intervals of 1/" << n;
            EXPECT_LE(c, (spp + n - 1) / n) << "intervals of 1/" << n;
        }
    }
}

TEST(Sampler, DimensionsAreDecorrelated) {
    // Owen scrambling alone would give every dimension pair the same leading
    // bits up to a flip (|r| ~ 0.75); the per-dimension index permutation removes it.
    const int spp = 256;
    Sampler s(3, 1, spp);
    std::vector<double> a, b, c;
    for (int p = 0; p < 64; ++p)
        for (int i = 0; i < spp; ++i) {
            s.StartPixelSample(p, 0, i);
            double d0 = s.Get1D();
            s.Get1D();
            double d2 = s.Get1D();
            for (int d = 3; d < 20; ++d) s.Get1D();
            a.push_back(d0);
            b.push_back(d2);
            c.push_back(s.Get1D());  // dimension 20: hashed
        }
    auto correlation = [](const std::vector<double>& x, const std::vector<double>& y) {
        double mx = 0, my = 0;
        for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
        mx /= static_cast<double>(x.size()), my /= static_cast<double>(y.size());
        double sxy = 0, sxx = 0, syy = 0;
        for (size_t i = 0; i < x.size(); ++i) {
            sxy += (x[i] - mx) * (y[i] - my);
            sxx += (x[i] - mx) * (x[i] - mx);
            syy += (y[i] - my) * (y[i] - my);
        }
        return sxy / std::sqrt(sxx * syy);
    };
    // Independent samples: r has standard error 1/sqrt(N) = 1/128; 5 sigma.
    const double tolerance = 5.0 / std::sqrt(static_cast<double>(a.size()));
    EXPECT_LT(std::abs(correlation(a, b)), tolerance);
    EXPECT_LT(std::abs(correlation(a, c)), tolerance);
    EXPECT_LT(std::abs(correlation(b, c)), tolerance);
}

TEST(Sampler, HashedDimensionsAreUniform) {
    Sampler s(8, 2, 16);
    const int bins = 20, n = 40000;
    std::vector<double> observed(bins, 0.0), expected(bins, static_cast<double>(n) / bins);
    for (int i = 0; i < n; ++i) {
        s.StartPixelSample(i % 200, i / 200, i % 16);
        for (int d = 0; d < 30; ++d) s.Get1D();
        observed[static_cast<int>(s.Get1D() * bins)] += 1.0;
    }
    auto r = testing::ChiSquareTest(observed, expected, n, 0.01);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(SobolSample32, FirstPointsMatchTheSequence) {
    // Sobol' dimension 0 is van der Corput; dimension 1 in natural index order.
    const double vdc[8] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
    const double sobol1[8] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (uint32_t i = 0; i < 8; ++i) {
        EXPECT_EQ(SobolSample32(i, 0) * 0x1p-32, vdc[i]) << i;
        EXPECT_EQ(SobolSample32(i, 1) * 0x1p-32, sobol1[i]) << i;
    }
}

TEST(FastOwenScramble, IsANestedPermutationOfEveryDyadicLevel) {
    // A nested scramble maps each elementary interval [a/2^k, (a+1)/2^k) onto
    // one such interval, bijectively at every level k: the top k output bits
    // are a permutation of the top k input bits. Checked exhaustively for the
    // top 8 bits (the lower 24 are held at a fixed pattern).
    for (uint32_t seed : {0u, 1u, 0x9e3779b9u, 0xdeadbeefu}) {
        for (int k = 1; k <= 8; ++k) {
            std::vector<int> image_of(1u << k, -1);
            std::set<uint32_t> seen;
            for (uint32_t top = 0; top < (1u << 8); ++top) {
                const uint32_t v = (top << 24) | 0x00a5c3e1u;
                const uint32_t prefix_in = v >> (32 - k);
                const uint32_t prefix_out = FastOwenScramble(v, seed) >> (32 - k);
                if (image_of[prefix_in] < 0) image_of[prefix_in] = static_cast<int>(prefix_out);
                ASSERT_EQ(image_of[prefix_in], static_cast<int>(prefix_out))
                    << "seed " << seed << " level " << k
                    << ": the prefix's image depends on lower bits";
                seen.insert(prefix_out);
            }
            EXPECT_EQ(seen.size(), 1u << k) << "seed " << seed << " level " << k;
        }
    }
}

TEST(PermutationElement, IsAPermutation) {
    for (uint32_t n : {1u, 2u, 3u, 16u, 100u, 257u})
        for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
            std::set<uint32_t> seen;
            for (uint32_t i = 0; i < n; ++i) {
                uint32_t p = PermutationElement(i, n, seed);
                ASSERT_LT(p, n);
                seen.insert(p);
            }
            EXPECT_EQ(seen.size(), n) << "n " << n << " seed " << seed;
        }
}

TEST(Frame, IsOrthonormalAndRoundTrips) {
    std::mt19937_64 rng(20240601);
    std::vector<glm::dvec3> normals = {
        {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, glm::normalize(glm::dvec3(1e-9, 0, -1))};
    for (int i = 0; i < 200; ++i)
        normals.push_back(SampleUniformSphere({Uniform(rng), Uniform(rng)}));
    // Double precision basis arithmetic: errors ~1e-16 per operation; 1e-12 is generous.
    const double eps = 1e-12;
    for (const glm::dvec3& n : normals) {
        Frame f = Frame::FromZ(n);
        EXPECT_NEAR(glm::length(f.x), 1.0, eps);
        EXPECT_NEAR(glm::length(f.y), 1.0, eps);
        EXPECT_NEAR(glm::dot(f.x, f.y), 0.0, eps);
        EXPECT_NEAR(glm::dot(f.x, f.z), 0.0, eps);
        EXPECT_NEAR(glm::dot(f.y, f.z), 0.0, eps);
        EXPECT_NEAR(glm::dot(glm::cross(f.x, f.y), f.z), 1.0, eps);  // right-handed
        glm::dvec3 v(0.3, -0.5, 0.8);
        glm::dvec3 back = f.ToLocal(f.FromLocal(v));
        EXPECT_NEAR(glm::length(back - v), 0.0, eps);
        EXPECT_NEAR(glm::length(f.FromLocal({0, 0, 1}) - n), 0.0, eps);
    }
}

TEST(CosSin2Pi, MatchesLibmAndIsExactAtQuarterTurns) {
    struct Exact {
        double u, cos, sin;
    };
    const Exact quarter_turns[] = {
        {0.0, 1, 0}, {0.25, 0, 1}, {0.5, -1, 0}, {0.75, 0, -1}, {1.0, 1, 0},
    };
    for (const Exact& e : quarter_turns) {
        const glm::dvec2 cs = CosSin2Pi(e.u);
        EXPECT_EQ(cs.x, e.cos) << "u " << e.u;
        EXPECT_EQ(cs.y, e.sin) << "u " << e.u;
    }
    // Libm is within 1 ulp; ours sums ~10 rounded terms and rounds x = (4u - q) pi/2
    // once: a few ulps of 1 (2.2e-16 each), so 1e-15 bounds the difference with room.
    // At the octant edges (u = k/8 +- tiny) the two series branches meet.
    std::vector<double> us = {
        0.125,  0.375,      0.625, 0.875, 1.0 / 8 - 1e-17, 1.0 / 8 + 1e-12, kOneMinusEpsilon,
        1e-300, 0.5 - 1e-16};
    std::mt19937_64 rng(7);
    for (int i = 0; i < 2000; ++i) us.push_back(Uniform(rng));
    for (double u : us) {
        const glm::dvec2 cs = CosSin2Pi(u);
        EXPECT_NEAR(cs.x, std::cos(2.0 * kPi * u), 1e-15) << "u " << u;
        EXPECT_NEAR(cs.y, std::sin(2.0 * kPi * u), 1e-15) << "u " << u;
        EXPECT_NEAR(glm::length(cs), 1.0, 1e-15) << "u " << u;
    }
}

TEST(PowerHeuristic, Values) {
    struct Case {
        double a, b, expected;
    };
    const Case cases[] = {
        {1, 1, 0.5}, {2, 1, 0.8}, {1, 3, 0.1}, {0, 1, 0}, {0, 0, 0}, {INFINITY, 5, 1},
    };
    for (const Case& c : cases)
        EXPECT_DOUBLE_EQ(PowerHeuristic(c.a, c.b), c.expected) << c.a << "," << c.b;
}

TEST(PiecewiseConstant, SamplesFollowWeightsAndSkipZeroCells) {
    const std::vector<double> w = {1, 0, 3, 4};
    PiecewiseConstant1D d(w);
    std::mt19937_64 rng(77);
    const int n = 80000;
    std::vector<double> observed(4, 0.0);
    for (int i = 0; i < n; ++i) {
        double pdf;
        int cell;
        double x = d.Sample(Uniform(rng), &pdf, &cell);
        ASSERT_NE(cell, 1);
        ASSERT_EQ(cell, static_cast<int>(x * 4));
        ASSERT_DOUBLE_EQ(pdf, d.Pdf(x));
        observed[cell] += 1.0;
    }
    std::vector<double> expected = {n / 8.0, 0.0, 3 * n / 8.0, 4 * n / 8.0};
    auto r = testing::ChiSquareTest(observed, expected, n, 0.01);
    EXPECT_TRUE(r.passed) << r.message;

    // The 2-D density integrates to 1 (it is constant per cell: midpoint sums are exact).
    const std::vector<double> w2 = {0, 1, 2, 3, 0, 0, 5, 1, 1};
    PiecewiseConstant2D d2(w2, 3, 3);
    double integral = 0.0;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) integral += d2.Pdf({(x + 0.5) / 3, (y + 0.5) / 3}) / 9.0;
    EXPECT_NEAR(integral, 1.0, 1e-12);  // rounding in the normalisation only
}

// ---- chi-square tests of the direction samplers ----

double UniformHemispherePdf(const glm::dvec3& w) {
    return w.z > 0 ? 1.0 / (2.0 * kPi) : 0.0;
}

// One histogram of the sampler, tested against the right pdf and a wrong one.
testing::ChiSquareResult Against(const std::vector<double>& observed,
                                 const std::function<double(const glm::dvec3&)>& pdf,
                                 const SphericalChiSquareSetup& setup) {
    return testing::ChiSquareTest(observed, testing::SphericalExpected(pdf, setup), setup.samples,
                                  setup.level);
}

TEST(SamplingChiSquare, CosineHemisphere) {
    auto sample = [](std::mt19937_64& rng) -> std::optional<glm::dvec3> {
        return SampleCosineHemisphere({Uniform(rng), Uniform(rng)});
    };
    auto pdf = [](const glm::dvec3& w) { return CosineHemispherePdf(w.z); };
    SphericalChiSquareSetup setup;
    setup.theta_max = kPi / 2;
    setup.level = kLevel;
    const auto observed = testing::SphericalHistogram(sample, setup, 1);
    auto r = Against(observed, pdf, setup);
    EXPECT_TRUE(r.passed) << r.message;
    // The test bites: the same samples against the uniform hemisphere pdf fail.
    auto wrong = Against(observed, UniformHemispherePdf, setup);
    EXPECT_FALSE(wrong.passed) << wrong.message;
}

TEST(SamplingChiSquare, UniformSphere) {
    auto sample = [](std::mt19937_64& rng) -> std::optional<glm::dvec3> {
        return SampleUniformSphere({Uniform(rng), Uniform(rng)});
    };
    SphericalChiSquareSetup setup;
    setup.level = kLevel;
    const auto observed = testing::SphericalHistogram(sample, setup, 2);
    auto r = Against(
        observed, [](const glm::dvec3&) { return UniformSpherePdf(); }, setup);
    EXPECT_TRUE(r.passed) << r.message;
    auto wrong = Against(
        observed, [](const glm::dvec3& w) { return 0.75 * (1 - w.z * w.z) / (2 * kPi); }, setup);
    EXPECT_FALSE(wrong.passed) << wrong.message;
}

TEST(SamplingChiSquare, UniformCone) {
    for (double cos_max : {0.8, -0.3}) {
        auto sample = [cos_max](std::mt19937_64& rng) -> std::optional<glm::dvec3> {
            return SampleUniformCone({Uniform(rng), Uniform(rng)}, cos_max);
        };
        auto pdf = [cos_max](const glm::dvec3& w) {
            return w.z >= cos_max ? UniformConePdf(cos_max) : 0.0;
        };
        SphericalChiSquareSetup setup;
        setup.theta_max = std::acos(cos_max);  // bins end at the rim, where the pdf jumps
        setup.level = kLevel;
        const auto observed = testing::SphericalHistogram(sample, setup, 3);
        auto r = Against(observed, pdf, setup);
        EXPECT_TRUE(r.passed) << "cos_max " << cos_max << ": " << r.message;
        // A cone of a slightly different angle: 2% too much mass per bin.
        const double wrong_cos = 1 - (1 - cos_max) * 0.98;
        auto wrong = Against(
            observed, [wrong_cos](const glm::dvec3&) { return UniformConePdf(wrong_cos); }, setup);
        EXPECT_FALSE(wrong.passed) << "cos_max " << cos_max << ": " << wrong.message;
    }
}

TEST(SamplingChiSquare, TinyConeKeepsItsShape) {
    // 1 - cos(theta_max) = 1e-12: a 0.1 m sphere light 100 km away. Check in
    // the scaled variable cos' = (1 - cos) / (1 - cos_max), uniform on [0,1].
    const double omc = 1e-12;
    std::mt19937_64 rng(4);
    const int n = 100000, bins = 20;
    std::vector<double> observed(bins, 0.0), expected(bins, static_cast<double>(n) / bins);
    for (int i = 0; i < n; ++i) {
        glm::dvec3 w = SampleUniformConeOneMinusCos({Uniform(rng), Uniform(rng)}, omc);
        ASSERT_NEAR(glm::length(w), 1.0, 1e-15);
        double s = (w.x * w.x + w.y * w.y) / (2.0 * omc);  // sin^2 / 2 = 1 - cos to first order
        ASSERT_LE(s, 1.0 + 1e-6);
        observed[std::min(static_cast<int>(s * bins), bins - 1)] += 1.0;
    }
    auto r = testing::ChiSquareTest(observed, expected, n, kLevel);
    EXPECT_TRUE(r.passed) << r.message;
}

}  // namespace
}  // namespace smear::render
