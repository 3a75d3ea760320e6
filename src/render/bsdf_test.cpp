#include "render/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "render/chi_square_testing.h"
#include "render/sampling.h"

namespace smear::render {
namespace {

using scene::Material;
using testing::Uniform;

// Chi-square tests at kLevel in this file: diffuse, and GGX at 2 roughnesses x 2 angles.
constexpr int kChiSquareTests = 5;
const double kLevel = testing::SidakLevel(0.01, kChiSquareTests);

Material MakeMaterial(Material::Type type, glm::dvec3 color, double roughness = 0.0,
                      double ior = 1.5) {
    Material m;
    m.name = "test";
    m.type = type;
    m.color = color;
    m.roughness = roughness;
    m.ior = ior;
    return m;
}

glm::dvec3 DirectionAt(double theta, double phi) {
    return testing::SphericalToDirection(theta, phi);
}

glm::dvec3 RandomUpper(std::mt19937_64& rng) {
    glm::dvec3 w = SampleUniformSphere({Uniform(rng), Uniform(rng)});
    w.z = std::abs(w.z);
    return w;
}

double MaxRelativeDifference(const glm::dvec3& a, const glm::dvec3& b) {
    double m = 0.0;
    for (int i = 0; i < 3; ++i)
        m = std::max(m, std::abs(a[i] - b[i]) / std::max(std::abs(a[i]), 1e-300));
    return m;
}

TEST(Bsdf, DiffuseAndMetalAreReciprocal) {
    const Material materials[] = {
        MakeMaterial(Material::Type::Diffuse, {0.8, 0.5, 0.2}),
        MakeMaterial(Material::Type::Metal, {0.95, 0.64, 0.54}, 0.3),
        MakeMaterial(Material::Type::Metal, {0.9, 0.9, 0.9}, 0.7),
        MakeMaterial(Material::Type::Metal, {0.5, 0.5, 0.5}, 0.05),
    };
    std::mt19937_64 rng(11);
    for (const Material& m : materials) {
        Bsdf b = Bsdf::FromMaterial(m);
        for (int i = 0; i < 1000; ++i) {
            glm::dvec3 wo = RandomUpper(rng), wi = RandomUpper(rng);
            if (i % 2) wo.z = -wo.z, wi.z = -wi.z;  // the back side too: two-sided
            glm::dvec3 f = b.Evaluate(wo, wi);
            ASSERT_GT(f.x, 0.0);
            // Same formula with the arguments' roles swapped: only rounding differs.
            ASSERT_LT(MaxRelativeDifference(f, b.Evaluate(wi, wo)), 1e-12)
                << "roughness " << m.roughness;
        }
    }
}

TEST(Bsdf, SampleAgreesWithEvaluateAndPdf) {
    const Material materials[] = {
        MakeMaterial(Material::Type::Diffuse, {0.8, 0.5, 0.2}),
        MakeMaterial(Material::Type::Metal, {0.95, 0.64, 0.54}, 0.3),
        MakeMaterial(Material::Type::Metal, {0.9, 0.9, 0.9}, 0.7),
    };
    std::mt19937_64 rng(12);
    for (const Material& m : materials) {
        Bsdf b = Bsdf::FromMaterial(m);
        EXPECT_FALSE(b.IsDelta());
        for (int i = 0; i < 2000; ++i) {
            glm::dvec3 wo = RandomUpper(rng);
            if (i % 2) wo.z = -wo.z;
            auto s = b.Sample(wo, Uniform(rng), {Uniform(rng), Uniform(rng)});
            if (!s) continue;  // masked microfacet reflection
            ASSERT_FALSE(s->is_delta);
            ASSERT_GT(s->wi.z * wo.z, 0.0);  // same side as wo
            ASSERT_NEAR(glm::length(s->wi), 1.0, 1e-12);
            ASSERT_LT(MaxRelativeDifference(s->f, b.Evaluate(wo, s->wi)), 1e-12);
            ASSERT_NEAR(s->pdf / b.Pdf(wo, s->wi), 1.0, 1e-12);
        }
    }
}

struct Estimate {
    double mean, standard_error;
};

// Directional albedo integral of f cos over the hemisphere of wo, by a given sampler.
template <typename Sampler>
Estimate EstimateAlbedo(Sampler&& sample_weight, int n, uint64_t seed) {
    std::mt19937_64 rng(seed);
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
        double w = sample_weight(rng);
        sum += w;
        sum2 += w * w;
    }
    double mean = sum / n;
    double variance = std::max(0.0, sum2 / n - mean * mean);
    return {mean, std::sqrt(variance / n)};
}

// f cos / pdf with wi uniform over the hemisphere: independent of the BSDF's own sampler.
Estimate UniformHemisphereAlbedo(const Bsdf& b, const glm::dvec3& wo, int n, uint64_t seed) {
    return EstimateAlbedo(
        [&](std::mt19937_64& rng) {
            glm::dvec3 wi = SampleUniformSphere({Uniform(rng), Uniform(rng)});
            wi.z = std::abs(wi.z);
            return b.Evaluate(wo, wi).x * wi.z * 2.0 * kPi;
        },
        n, seed);
}

Estimate SampledAlbedo(const Bsdf& b, const glm::dvec3& wo, int n, uint64_t seed) {
    return EstimateAlbedo(
        [&](std::mt19937_64& rng) {
            auto s = b.Sample(wo, Uniform(rng), {Uniform(rng), Uniform(rng)});
            return s ? s->f.x * std::abs(s->wi.z) / s->pdf : 0.0;
        },
        n, seed);
}

// Tolerances below: 5 standard errors of the Monte Carlo estimate (a correct
// BSDF fails with probability ~6e-7 per check).
TEST(Bsdf, DiffuseWhiteFurnace) {
    Bsdf b = Bsdf::FromMaterial(MakeMaterial(Material::Type::Diffuse, glm::dvec3(0.8)));
    for (double theta : {0.0, 1.0, 1.5}) {
        glm::dvec3 wo = DirectionAt(theta, 0.3);
        Estimate e = UniformHemisphereAlbedo(b, wo, 200000, 21);
        EXPECT_NEAR(e.mean, 0.8, 5.0 * e.standard_error);
        EXPECT_GT(e.standard_error, 0.0);  // a real estimate, not a constant
        // Importance sampling cancels exactly: f cos / pdf = albedo for every sample.
        Estimate s = SampledAlbedo(b, wo, 1000, 22);
        EXPECT_NEAR(s.mean, 0.8, 1e-12);
    }
}

TEST(Bsdf, GgxWhiteFurnaceLosesOnlyMaskedEnergy) {
    // F0 = 1: no absorption, so the single-scattering albedo is 1 minus what the
    // Smith masking-shadowing removes: at most 1, and above 0.8 for alpha = 0.25.
    Bsdf b = Bsdf::FromMaterial(MakeMaterial(Material::Type::Metal, glm::dvec3(1.0), 0.5));
    for (double theta : {0.0, 0.8, 1.2}) {
        glm::dvec3 wo = DirectionAt(theta, 1.0);
        Estimate s = SampledAlbedo(b, wo, 200000, 31);
        Estimate u = UniformHemisphereAlbedo(b, wo, 400000, 32);
        EXPECT_LT(s.mean, 1.0 + 5.0 * s.standard_error) << "theta " << theta;
        EXPECT_GT(s.mean - 5.0 * s.standard_error, 0.8) << "theta " << theta;
        // Two independent estimators of one integral agree: ties Sample's pdf to Evaluate.
        double combined =
            std::sqrt(s.standard_error * s.standard_error + u.standard_error * u.standard_error);
        EXPECT_NEAR(s.mean, u.mean, 5.0 * combined) << "theta " << theta;
    }
}

TEST(Bsdf, MetalBelowMirrorRoughnessIsAPerfectMirror) {
    const glm::dvec3 f0(0.9, 0.6, 0.3);
    for (double roughness : {0.0, 5e-4}) {
        Bsdf b = Bsdf::FromMaterial(MakeMaterial(Material::Type::Metal, f0, roughness));
        EXPECT_TRUE(b.IsDelta());
        glm::dvec3 wo = DirectionAt(0.7, 2.0);
        auto s = b.Sample(wo, 0.5, {0.2, 0.9});
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->is_delta);
        EXPECT_NEAR(glm::length(s->wi - glm::dvec3(-wo.x, -wo.y, wo.z)), 0.0, 1e-15);
        glm::dvec3 throughput = s->f * std::abs(s->wi.z) / s->pdf;
        EXPECT_LT(MaxRelativeDifference(throughput, FresnelSchlick(f0, wo.z)), 1e-12);
        EXPECT_EQ(b.Evaluate(wo, s->wi), glm::dvec3(0.0));  // delta: never hit by other directions
        EXPECT_EQ(b.Pdf(wo, s->wi), 0.0);
    }
    EXPECT_FALSE(Bsdf::FromMaterial(MakeMaterial(Material::Type::Metal, f0, 2e-3)).IsDelta());
}

TEST(Bsdf, FresnelAtNormalIncidence) {
    for (double eta : {1.33, 1.5, 2.42}) {
        const double r0 = (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1));
        // Closed forms agree to rounding.
        EXPECT_NEAR(FresnelDielectric(1.0, eta), r0, 1e-15) << eta;
        EXPECT_NEAR(FresnelDielectric(-1.0, eta), r0, 1e-15) << eta;  // from inside
        Bsdf glass =
            Bsdf::FromMaterial(MakeMaterial(Material::Type::Glass, glm::dvec3(1.0), 0.0, eta));
        auto reflect = glass.Sample({0, 0, 1}, r0 * 0.5, {0.5, 0.5});
        ASSERT_TRUE(reflect);
        EXPECT_NEAR(reflect->pdf, r0, 1e-15);
        EXPECT_EQ(reflect->wi, glm::dvec3(0, 0, 1));
    }
    EXPECT_NEAR(FresnelDielectric(0.3, 1.0), 0.0, 1e-15);  // index-matched: no interface
    EXPECT_DOUBLE_EQ(FresnelDielectric(0.0, 1.5), 1.0);    // grazing
}

TEST(Bsdf, GlassRefractionObeysSnell) {
    const double eta = 1.5;
    const glm::dvec3 tint(0.9, 0.8, 0.7);
    Bsdf glass = Bsdf::FromMaterial(MakeMaterial(Material::Type::Glass, tint, 0.0, eta));
    EXPECT_TRUE(glass.IsDelta());
    const double critical = std::asin(1.0 / eta);
    struct Case {
        double theta;  // of wo from +z; > pi/2 means inside the glass
        double phi;
    };
    const Case cases[] = {{0.1, 0.0}, {0.6, 1.0},       {1.2, 2.5},
                          {1.5, 4.0}, {kPi - 0.2, 0.5}, {kPi - (critical - 0.05), 3.0}};
    for (const Case& c : cases) {
        glm::dvec3 wo = DirectionAt(c.theta, c.phi);
        const bool entering = wo.z > 0;
        // u_lobe just below 1 picks refraction whenever it is possible (F < 1).
        auto s = glass.Sample(wo, 1.0 - 1e-12, {0.5, 0.5});
        ASSERT_TRUE(s);
        ASSERT_TRUE(s->is_delta);
        EXPECT_LT(s->wi.z * wo.z, 0.0) << "crosses the surface";
        const double sin_o = std::sqrt(wo.x * wo.x + wo.y * wo.y);
        const double sin_i = std::sqrt(s->wi.x * s->wi.x + s->wi.y * s->wi.y);
        // n_outside sin = n_inside sin, to rounding.
        if (entering)
            EXPECT_NEAR(sin_o, eta * sin_i, 1e-12) << c.theta;
        else
            EXPECT_NEAR(eta * sin_o, sin_i, 1e-12) << c.theta;
        EXPECT_NEAR(glm::length(s->wi), 1.0, 1e-12);
        // Same plane, opposite azimuth: wi.xy = -k wo.xy with k > 0.
        EXPECT_NEAR(s->wi.x * wo.y - s->wi.y * wo.x, 0.0, 1e-12);
        EXPECT_LT(s->wi.x * wo.x + s->wi.y * wo.y, 0.0);
        // Throughput = tint * T / pdf(T) / eta'^2 with eta' = eta entering, 1/eta leaving.
        const double eta_prime = entering ? eta : 1.0 / eta;
        const double transmittance = 1.0 - FresnelDielectric(wo.z, eta);
        EXPECT_NEAR(s->pdf, transmittance, 1e-15);
        glm::dvec3 throughput = s->f * std::abs(s->wi.z) / s->pdf;
        EXPECT_LT(MaxRelativeDifference(throughput, tint / (eta_prime * eta_prime)), 1e-12);
    }
}

TEST(Bsdf, GlassTotalInternalReflectionBeyondCriticalAngle) {
    const double eta = 1.5;
    const double critical = std::asin(1.0 / eta);
    Bsdf glass = Bsdf::FromMaterial(MakeMaterial(Material::Type::Glass, glm::dvec3(0.5), 0.0, eta));
    for (double beyond : {0.01, 0.3, 0.8}) {
        const double theta_inside = critical + beyond;
        glm::dvec3 wo = DirectionAt(kPi - theta_inside, 0.7);  // inside, below the surface
        EXPECT_EQ(FresnelDielectric(wo.z, eta), 1.0);
        glm::dvec3 wt;
        EXPECT_FALSE(Refract(wo, {0, 0, -1}, 1.0 / eta, &wt));
        auto s = glass.Sample(wo, 1.0 - 1e-12, {0.1, 0.1});
        ASSERT_TRUE(s);
        EXPECT_NEAR(glm::length(s->wi - glm::dvec3(-wo.x, -wo.y, wo.z)), 0.0, 1e-15);
        EXPECT_EQ(s->pdf, 1.0);
        // Reflection is untinted and lossless.
        EXPECT_NEAR(s->f.x * std::abs(s->wi.z), 1.0, 1e-12);
    }
    // Just inside the critical angle, refraction still happens.
    glm::dvec3 wo = DirectionAt(kPi - (critical - 0.01), 0.7);
    EXPECT_LT(FresnelDielectric(wo.z, eta), 1.0);
}

TEST(Bsdf, EmissiveEmitsAndDoesNotScatter) {
    Material m = MakeMaterial(Material::Type::Emissive, glm::dvec3(0.8));
    m.emission = {10.0, 5.0, 1.0};
    Bsdf b = Bsdf::FromMaterial(m);
    EXPECT_EQ(b.Emission(), glm::dvec3(10.0, 5.0, 1.0));
    EXPECT_EQ(b.Evaluate({0, 0, 1}, {0.6, 0, 0.8}), glm::dvec3(0.0));
    EXPECT_EQ(b.Pdf({0, 0, 1}, {0.6, 0, 0.8}), 0.0);
    EXPECT_FALSE(b.Sample({0, 0, 1}, 0.5, {0.5, 0.5}));
    EXPECT_EQ(b.Albedo(), glm::dvec3(0.0));
    EXPECT_EQ(Bsdf::FromMaterial(MakeMaterial(Material::Type::Diffuse, glm::dvec3(0.3))).Emission(),
              glm::dvec3(0.0));
}

TEST(Bsdf, RejectsNonFiniteParameters) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        Material material;
        const char* expected_text;
    };
    const Case cases[] = {
        {MakeMaterial(Material::Type::Metal, glm::dvec3(0.5), nan), "roughness = nan"},
        {MakeMaterial(Material::Type::Metal, glm::dvec3(0.5), -0.1), "roughness = -0.1"},
        {MakeMaterial(Material::Type::Glass, glm::dvec3(1.0), 0.0, 0.0), "ior = 0"},
        {MakeMaterial(Material::Type::Diffuse, glm::dvec3(0.5, nan, 0.5)),
         "color = [0.5, nan, 0.5]"},
    };
    for (const Case& c : cases) {
        Material m = c.material;
        m.loc = FileLoc{"scene.toml", 4, 9};
        try {
            Bsdf::FromMaterial(m);
            ADD_FAILURE() << "no exception for " << c.expected_text;
        } catch (const std::invalid_argument& e) {
            std::string what = e.what();
            EXPECT_NE(what.find("scene.toml:4:9: material \"test\""), std::string::npos) << what;
            EXPECT_NE(what.find(c.expected_text), std::string::npos) << what;
        }
    }
}

// ---- chi-square tests of the sampled directions against Pdf ----

testing::SphericalChiSquareSetup HemisphereSetup() {
    testing::SphericalChiSquareSetup setup;
    setup.theta_max = kPi / 2;  // reflection only: the upper hemisphere
    setup.level = kLevel;
    return setup;
}

std::vector<double> BsdfHistogram(const Bsdf& b, const glm::dvec3& wo, uint64_t seed) {
    return testing::SphericalHistogram(
        [&](std::mt19937_64& rng) -> std::optional<glm::dvec3> {
            auto s = b.Sample(wo, Uniform(rng), {Uniform(rng), Uniform(rng)});
            if (!s) return std::nullopt;
            return s->wi;
        },
        HemisphereSetup(), seed);
}

testing::ChiSquareResult AgainstPdf(const std::vector<double>& observed,
                                    const std::function<double(const glm::dvec3&)>& pdf) {
    const auto setup = HemisphereSetup();
    return testing::ChiSquareTest(observed, testing::SphericalExpected(pdf, setup), setup.samples,
                                  setup.level);
}

TEST(BsdfChiSquare, Diffuse) {
    Bsdf b = Bsdf::FromMaterial(MakeMaterial(Material::Type::Diffuse, glm::dvec3(0.5)));
    const glm::dvec3 wo = DirectionAt(0.5, 0.0);
    auto r =
        AgainstPdf(BsdfHistogram(b, wo, 41), [&](const glm::dvec3& wi) { return b.Pdf(wo, wi); });
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(BsdfChiSquare, GgxVisibleNormals) {
    struct Case {
        double roughness, theta_o, wrong_roughness;
    };
    const Case cases[] = {{0.3, 0.35, 0.7}, {0.3, 1.2, 0.35}, {0.7, 0.35, 0.3}, {0.7, 1.2, 0.6}};
    uint64_t seed = 50;
    for (const Case& c : cases) {
        Bsdf b =
            Bsdf::FromMaterial(MakeMaterial(Material::Type::Metal, glm::dvec3(0.9), c.roughness));
        const glm::dvec3 wo = DirectionAt(c.theta_o, 0.4);
        const std::vector<double> observed = BsdfHistogram(b, wo, seed++);
        auto r = AgainstPdf(observed, [&](const glm::dvec3& wi) { return b.Pdf(wo, wi); });
        EXPECT_TRUE(r.passed) << "roughness " << c.roughness << " theta_o " << c.theta_o << ": "
                              << r.message;
        // The test bites: the same samples against a different roughness's pdf fail.
        Bsdf wrong = Bsdf::FromMaterial(
            MakeMaterial(Material::Type::Metal, glm::dvec3(0.9), c.wrong_roughness));
        auto w = AgainstPdf(observed, [&](const glm::dvec3& wi) { return wrong.Pdf(wo, wi); });
        EXPECT_FALSE(w.passed) << "roughness " << c.roughness << " vs " << c.wrong_roughness << ": "
                               << w.message;
        if (c.theta_o > 1.0) {
            // At grazing incidence the full-NDF pdf D cos(m) / (4 wo.m) differs from
            // the visible-normal one; the test tells the two samplers apart.
            const double alpha = c.roughness * c.roughness;
            auto ndf = AgainstPdf(observed, [&](const glm::dvec3& wi) {
                glm::dvec3 wm = glm::normalize(wo + wi);
                return GgxD(wm, alpha) * wm.z / (4.0 * glm::dot(wo, wm));
            });
            EXPECT_FALSE(ndf.passed)
                << "full-NDF pdf, roughness " << c.roughness << ": " << ndf.message;
        }
    }
}

}  // namespace
}  // namespace smear::render
