#include "render/lights.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "render/chi_square_testing.h"
#include "util/test_temp_dir.h"

namespace smear::render {
namespace {

using scene::Light;
using testing::Uniform;

// Chi-square tests at kLevel in this file: sphere light outside, environment map.
constexpr int kChiSquareTests = 2;
const double kLevel = testing::SidakLevel(0.01, kChiSquareTests);
constexpr double kInf = std::numeric_limits<double>::infinity();

Light Sphere(glm::dvec3 position, double radius, double power, glm::dvec3 color = glm::dvec3(1.0)) {
    Light l;
    l.type = Light::Type::Sphere;
    l.position = position;
    l.radius = radius;
    l.power = power;
    l.color = color;
    return l;
}

Light Directional(glm::dvec3 direction, double angle, double irradiance) {
    Light l;
    l.type = Light::Type::Directional;
    l.direction = direction;
    l.angle = angle;
    l.irradiance = irradiance;
    return l;
}

Light Environment(double intensity, std::string map = {}, glm::dvec3 color = glm::dvec3(1.0)) {
    Light l;
    l.type = Light::Type::Environment;
    l.intensity = intensity;
    l.map_path = std::move(map);
    l.color = color;
    return l;
}

double SphereRadiance(double power, double radius) {
    return power / (4 * kPi * kPi * radius * radius);
}

std::string TempPath(const std::string& name) {
    static const smear::test::TempDir dir("lights_test");
    return (dir / name).string();
}

// A 32x16 lat-long map: a dim sky gradient and one bright 2x1-texel spot.
constexpr int kMapWidth = 32, kMapHeight = 16;
glm::dvec3 MapTexel(int x, int y) {
    if ((x == 20 || x == 21) && y == 5) return {200.0, 150.0, 100.0};
    return {0.1 + 0.02 * y, 0.2 + 0.01 * x, 0.3};
}

std::string WriteTestMap(const std::string& name) {
    const std::string path = TempPath(name);
    std::vector<float> pixels;
    for (int y = 0; y < kMapHeight; ++y)
        for (int x = 0; x < kMapWidth; ++x)
            for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(MapTexel(x, y)[c]));
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error("cannot create " + path);
    OIIO::ImageSpec spec(kMapWidth, kMapHeight, 3, OIIO::TypeDesc::FLOAT);
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()))
        throw std::runtime_error("cannot write " + path + ": " + out->geterror());
    out->close();
    return path;
}

struct Estimate {
    double mean, standard_error;
};

// Irradiance at p on a surface with normal n, by light sampling.
Estimate IrradianceByLightSampling(const LightSet& lights, const glm::dvec3& p, const glm::dvec3& n,
                                   int count, uint64_t seed) {
    std::mt19937_64 rng(seed);
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < count; ++i) {
        double v = 0.0;
        if (auto s = lights.Sample(p, Uniform(rng), {Uniform(rng), Uniform(rng)}))
            v = s->radiance.x * std::max(0.0, glm::dot(n, s->wi)) / s->pdf;
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / count;
    return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean) / count)};
}

TEST(LightSet, SphereSampleMatchesPdfAndGeometry) {
    const glm::dvec3 c(1.0, 2.0, -3.0);
    const double r = 0.5, power = 80.0;
    LightSet lights({Sphere(c, r, power)});
    std::mt19937_64 rng(101);
    for (const glm::dvec3& p :
         {glm::dvec3(0.0), glm::dvec3(1.0, 2.0, -1.0), glm::dvec3(50, -20, 7)}) {
        const double dc = glm::length(c - p);
        const double cos_max = std::sqrt(1.0 - r * r / (dc * dc));
        const double analytic_pdf = 1.0 / (2.0 * kPi * (1.0 - cos_max));
        for (int i = 0; i < 200; ++i) {
            auto s = lights.Sample(p, Uniform(rng), {Uniform(rng), Uniform(rng)});
            ASSERT_TRUE(s);
            EXPECT_FALSE(s->is_delta);
            EXPECT_EQ(lights.Pdf(p, s->wi), s->pdf);
            // 1 - cos_max is computed as sin^2/(1+cos) in the code: agrees to ~1e-12 relative
            // with this textbook form at these distances.
            EXPECT_NEAR(s->pdf / analytic_pdf, 1.0, 1e-9);
            EXPECT_GE(glm::dot(s->wi, glm::normalize(c - p)), cos_max - 1e-12);
            const glm::dvec3 hit = p + s->distance * s->wi;
            EXPECT_NEAR(glm::length(hit - c), r, 1e-9);  // on the sphere
            EXPECT_LT(s->distance, dc);                  // the near side
            EXPECT_NEAR(s->radiance.x, SphereRadiance(power, r), 1e-12);
        }
        // Directions outside the cone cannot come from this light.
        EXPECT_EQ(lights.Pdf(p, -glm::normalize(c - p)), 0.0);
    }
}

TEST(LightSet, SphereIrradianceMatchesAnalytic) {
    // A uniform-radiance spherical cap of half-angle t about the direction a,
    // wholly above the surface of normal n: E = integral of L (n.w) dw = L n . (integral
    // of w dw) = L (n.a) pi sin^2 t, since the cap's first moment is pi sin^2 t a.
    const glm::dvec3 c(0.0, 3.0, 0.0);
    const double r = 1.0, power = 1000.0;
    LightSet lights({Sphere(c, r, power)});
    const double L = SphereRadiance(power, r);
    struct Case {
        glm::dvec3 p, n;
    };
    const Case cases[] = {
        {{0, 0, 0}, {0, 1, 0}},                                // facing
        {{0, 0, 0}, glm::normalize(glm::dvec3(0.5, 1.0, 0))},  // tilted, cap still above
        {{0, 1.5, 0}, {0, 1, 0}},                              // close: a wide cap
    };
    for (const Case& c_ : cases) {
        const glm::dvec3 axis = glm::normalize(c - c_.p);
        const double sin2 = r * r / glm::dot(c - c_.p, c - c_.p);
        const double analytic = L * kPi * sin2 * glm::dot(c_.n, axis);
        Estimate e = IrradianceByLightSampling(lights, c_.p, c_.n, 200000, 7);
        // 5 standard errors of the estimate.
        EXPECT_NEAR(e.mean, analytic, 5.0 * e.standard_error) << "p.y " << c_.p.y;
        EXPECT_GT(e.standard_error, 0.0);
    }
    // Inside the sphere every direction sees the inner surface: E = pi L.
    Estimate inside =
        IrradianceByLightSampling(lights, c + glm::dvec3(0.3, 0, 0), {0, 1, 0}, 200000, 8);
    EXPECT_NEAR(inside.mean, kPi * L, 5.0 * inside.standard_error);
}

// Irradiance at p (normal n) as the path integrator estimates it: one light
// sample and one cosine-weighted sample per estimate, combined by the power
// heuristic with the densities Sample() and Pdf() report. A light the set leaves
// out of light sampling (a constant environment) must be found by the cosine
// samples alone, at full weight.
// With per_point, the light is chosen for (p, n) (the integrator's way).
Estimate IrradianceByMis(const LightSet& lights, const glm::dvec3& p, const glm::dvec3& n,
                         int count, uint64_t seed, bool per_point = false) {
    std::mt19937_64 rng(seed);
    const Frame frame = Frame::FromZ(n);
    double sum = 0.0, sum2 = 0.0;
    LightSet::Choice choice;
    lights.Choose(p, n, false, &choice);
    const auto sample = [&](double u_choice, glm::dvec2 u) {
        return per_point ? lights.Sample(choice, p, u_choice, u) : lights.Sample(p, u_choice, u);
    };
    const auto pdf = [&](const glm::dvec3& wi) {
        return per_point ? lights.Pdf(choice, p, wi) : lights.Pdf(p, wi);
    };
    for (int i = 0; i < count; ++i) {
        double v = 0.0;
        if (auto s = sample(Uniform(rng), {Uniform(rng), Uniform(rng)})) {
            EXPECT_EQ(pdf(s->wi), s->pdf);
            const double cos = std::max(0.0, glm::dot(n, s->wi));
            v += s->radiance.x * cos / s->pdf * PowerHeuristic(s->pdf, CosineHemispherePdf(cos));
        }
        const glm::dvec3 local = SampleCosineHemisphere({Uniform(rng), Uniform(rng)});
        const glm::dvec3 wi = frame.FromLocal(local);
        const double bsdf_pdf = CosineHemispherePdf(local.z);
        if (bsdf_pdf > 0.0) {
            const auto hit = lights.IntersectSpheres(p, wi, kInf);
            const double radiance = hit ? hit->radiance.x : lights.Escaped(wi).x;
            v += radiance * local.z / bsdf_pdf * PowerHeuristic(bsdf_pdf, pdf(wi));
        }
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / count;
    return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean) / count)};
}

TEST(PointImportance, PowerOverDistanceSquaredBoundedByTheHorizon) {
    const glm::dvec3 up(0, 1, 0), none(0.0);
    struct Case {
        const char* name;
        glm::dvec3 centre;
        double radius;
        glm::dvec3 n;
        double expected;
    };
    const double s = std::sqrt(0.5);  // a cone of half-angle 45 degrees at distance 2 ...
    const Case cases[] = {
        {"overhead", {0, 2, 0}, 0.5, up, 100.0 / 4.0},
        {"no surface", {0, -2, 0}, 0.5, none, 100.0 / 4.0},
        {"around the point", {0, 0.1, 0}, 0.5, up, 100.0 / 0.25},
        {"wholly below", {0, -2, 0}, 0.5, up, 0.0},
        // ... whose axis is 30 degrees below the horizon: cos(120 - 45 degrees).
        {"partly below",
         {2 * std::cos(kPi / 6), -2 * std::sin(kPi / 6), 0},
         2 * s,
         up,
         100.0 / 4.0 * std::cos(kPi * 75.0 / 180.0)},
        // Axis 60 degrees from the normal, cone 45: cos(15 degrees).
        {"tilted",
         {2 * std::sin(kPi / 3), 2 * std::cos(kPi / 3), 0},
         2 * s,
         up,
         100.0 / 4.0 * std::cos(kPi / 12)},
        // The cone holds the normal: nothing to bound.
        {"cone holds the normal",
         {2 * std::sin(kPi / 6), 2 * std::cos(kPi / 6), 0},
         2 * s,
         up,
         100.0 / 4.0},
    };
    for (const Case& c : cases)
        // Double arithmetic on values of order 1-400: 1e-12 relative.
        EXPECT_NEAR(PointImportance(100.0, c.centre, c.radius, {0, 0, 0}, c.n), c.expected,
                    1e-12 * (1.0 + c.expected))
            << c.name;
}

TEST(LightSet, ChoicePerPointIsUnbiasedAndFavoursTheLightsThatMatter) {
    // A dim lamp close overhead, a bright one far off and one below the
    // floor: chosen for the point, the lamp below is never sampled (it cannot
    // light the floor), and the near lamp gets most of the choice.
    const glm::dvec3 near_c(0.3, 1.0, 0.0), far_c(-20.0, 15.0, 4.0), below_c(0.0, -2.0, 0.0);
    const double r = 0.2;
    LightSet lights(
        {Sphere(near_c, r, 40.0), Sphere(far_c, r, 4000.0), Sphere(below_c, r, 4000.0)});
    const glm::dvec3 p(0.0), n(0, 1, 0);
    double analytic = 0.0;
    for (const auto& [c, power] : {std::pair{near_c, 40.0}, std::pair{far_c, 4000.0}}) {
        const glm::dvec3 axis = glm::normalize(c - p);
        analytic += SphereRadiance(power, r) * kPi * r * r / glm::dot(c - p, c - p) *
                    glm::dot(n, axis);  // caps wholly above the floor (see above)
    }
    LightSet::Choice choice;
    lights.Choose(p, n, true, &choice);
    EXPECT_TRUE(choice.per_point);
    EXPECT_EQ(choice.probability[2], 0.0);  // below the floor
    EXPECT_EQ(lights.Pdf(choice, p, glm::normalize(below_c - p)), 0.0);
    // The finite share (no infinite light here) split by importance at p.
    const double near_importance = PointImportance(40.0, near_c, r, p, n);
    const double far_importance = PointImportance(4000.0, far_c, r, p, n);
    EXPECT_DOUBLE_EQ(choice.sphere_importance, near_importance + far_importance);
    EXPECT_DOUBLE_EQ(choice.probability[0], near_importance / (near_importance + far_importance));
    EXPECT_GT(lights.Pdf(p, glm::normalize(below_c - p)), 0.0);  // the power-only choice
    const Estimate per_point = IrradianceByMis(lights, p, n, 200000, 21, true);
    const Estimate by_power = IrradianceByMis(lights, p, n, 200000, 21, false);
    // 5 standard errors each.
    EXPECT_NEAR(per_point.mean, analytic, 5.0 * per_point.standard_error);
    EXPECT_NEAR(by_power.mean, analytic, 5.0 * by_power.standard_error);
    // By power the near lamp gets 40 / 8040 of the light samples although it
    // gives 90% of the light: measured, standard errors 0.00021 against 0.032.
    EXPECT_LT(per_point.standard_error, 0.1 * by_power.standard_error);
}

TEST(LightSet, MixturePdfAndOcclusionBetweenLights) {
    // A sphere overhead in front of a constant environment: the sphere hides its
    // cap of the sky, so E = pi (L_s sin^2 t + L_e cos^2 t) on an upward surface.
    const glm::dvec3 c(0.0, 2.0, 0.0);
    const double r = 1.0, power = 50.0, env = 0.7;
    LightSet lights({Sphere(c, r, power), Environment(env)});
    // The constant environment is left to BSDF sampling: every light sample goes
    // to the sphere, and no direction has a light-sampling density from the sky.
    EXPECT_DOUBLE_EQ(lights.SelectionProbability(0), 1.0);
    EXPECT_EQ(lights.SelectionProbability(1), 0.0);
    EXPECT_EQ(lights.Pdf({0, 0, 0}, {0, -1, 0}), 0.0);
    const glm::dvec3 p(0.0);
    std::mt19937_64 rng(9);
    for (int i = 0; i < 500; ++i) {
        auto s = lights.Sample(p, Uniform(rng), {Uniform(rng), Uniform(rng)});
        ASSERT_TRUE(s);
        EXPECT_EQ(lights.Pdf(p, s->wi), s->pdf);
        EXPECT_TRUE(lights.IntersectSpheres(p, s->wi, kInf).has_value());
        EXPECT_EQ(s->radiance.x, SphereRadiance(power, r));
    }
    const double sin2 = r * r / 4.0;
    // Light sampling alone now sees the sphere only.
    Estimate light_only = IrradianceByLightSampling(lights, p, {0, 1, 0}, 200000, 10);
    EXPECT_NEAR(light_only.mean, kPi * SphereRadiance(power, r) * sin2,
                5.0 * light_only.standard_error);  // 5 standard errors
    // Both strategies together: the whole sky, less the cap the sphere hides.
    const double analytic = kPi * (SphereRadiance(power, r) * sin2 + env * (1.0 - sin2));
    Estimate e = IrradianceByMis(lights, p, {0, 1, 0}, 400000, 11);
    EXPECT_NEAR(e.mean, analytic, 5.0 * e.standard_error);  // 5 standard errors
    EXPECT_GT(e.standard_error, 0.0);
}

TEST(LightSet, ConstantEnvironmentAloneIsNotLightSampled) {
    // Only a constant sky: nothing to light-sample (the integrator then skips
    // next-event estimation), and cosine sampling alone gives E = pi L with no
    // variance at all on an unoccluded surface.
    const double env = 0.7;
    LightSet lights({Environment(env)});
    EXPECT_TRUE(lights.empty());
    EXPECT_FALSE(lights.Sample({0, 0, 0}, 0.5, {0.5, 0.5}));
    EXPECT_EQ(lights.Escaped({0.3, -0.4, 0.1}), glm::dvec3(env));
    const Estimate e =
        IrradianceByMis(lights, {0, 0, 0}, glm::normalize(glm::dvec3(1, 2, 3)), 1000, 12);
    // Each estimate is L cos / (cos / pi) = pi L up to rounding.
    EXPECT_NEAR(e.mean, kPi * env, 1e-12);
    // Zero variance; the one-pass formula sum2/n - mean^2 cancels to ~1e-16 * mean^2,
    // so its square root is ~1e-8 / sqrt(n) at most. Light-sampling the sky
    // uniformly as well would give ~1e-2.
    EXPECT_LT(e.standard_error, 1e-6);
}

TEST(LightSet, SelectionFollowsPowerAndSkipsDarkLights) {
    LightSet two({Sphere({0, 5, 0}, 0.1, 100.0), Sphere({3, 5, 0}, 0.1, 300.0),
                  Sphere({9, 9, 9}, 0.1, 0.0)});
    EXPECT_DOUBLE_EQ(two.SelectionProbability(0), 0.25);
    EXPECT_DOUBLE_EQ(two.SelectionProbability(1), 0.75);
    EXPECT_EQ(two.SelectionProbability(2), 0.0);
    // A directional light takes the whole infinite half: the constant
    // environment beside it is not light-sampled.
    LightSet mixed(
        {Sphere({0, 5, 0}, 0.1, 100.0), Directional({0, -1, 0}, 0.0, 3.0 * kPi), Environment(1.0)});
    EXPECT_DOUBLE_EQ(mixed.SelectionProbability(0), 0.5);
    EXPECT_DOUBLE_EQ(mixed.SelectionProbability(1), 0.5);
    EXPECT_EQ(mixed.SelectionProbability(2), 0.0);
    EXPECT_TRUE(LightSet({}).empty());
    EXPECT_TRUE(LightSet({Sphere({0, 0, 0}, 1, 0.0)}).empty());
    EXPECT_FALSE(two.empty());
    EXPECT_FALSE(LightSet({}).Sample({0, 0, 0}, 0.5, {0.5, 0.5}));
}

TEST(LightSet, DeltaDirectionalLight) {
    LightSet lights({Directional({1, -1, 0}, 0.0, 4.0)});
    const glm::dvec3 to_light = glm::normalize(glm::dvec3(-1, 1, 0));
    auto s = lights.Sample({0, 0, 0}, 0.3, {0.1, 0.2});
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->is_delta);
    EXPECT_NEAR(glm::length(s->wi - to_light), 0.0, 1e-15);
    EXPECT_EQ(s->radiance, glm::dvec3(4.0));  // irradiance, for a delta light
    EXPECT_EQ(s->pdf, 1.0);
    EXPECT_TRUE(std::isinf(s->distance));
    EXPECT_EQ(lights.Pdf({0, 0, 0}, to_light), 0.0);  // BSDF rays never hit a delta light
    EXPECT_EQ(lights.Escaped(to_light), glm::dvec3(0.0));
    // A sphere light between the point and the sun shades it.
    LightSet shaded({Directional({1, -1, 0}, 0.0, 4.0), Sphere(3.0 * to_light, 0.5, 1.0)});
    bool any = false;
    for (double u : {0.1, 0.3, 0.5}) {
        auto t = shaded.Sample({0, 0, 0}, u, {0.5, 0.5});
        if (t) {
            EXPECT_FALSE(t->is_delta) << "the sun is behind the sphere";
        }
        any = any || t.has_value();
    }
    EXPECT_TRUE(any);
}

TEST(LightSet, SunDiscSpreadsIrradianceOverItsCone) {
    const double angle = 0.2, irradiance = 5.0;  // angular diameter, W/m^2
    const glm::dvec3 dir = glm::normalize(glm::dvec3(0.2, -1.0, 0.3));
    LightSet lights({Directional(dir, angle, irradiance)});
    const double half = angle / 2;
    const double L = irradiance / (kPi * std::sin(half) * std::sin(half));
    EXPECT_NEAR(lights.Escaped(-dir).x, L, 1e-9 * L);
    EXPECT_EQ(lights.Escaped(dir).x, 0.0);
    // A direction just inside and just outside the rim.
    const Frame f = Frame::FromZ(-dir);
    EXPECT_GT(lights.Escaped(f.FromLocal({std::sin(half * 0.99), 0, std::cos(half * 0.99)})).x,
              0.0);
    EXPECT_EQ(lights.Escaped(f.FromLocal({std::sin(half * 1.01), 0, std::cos(half * 1.01)})).x,
              0.0);
    // On a surface facing the light, the irradiance is the configured value.
    Estimate e = IrradianceByLightSampling(lights, {0, 0, 0}, -dir, 100000, 11);
    EXPECT_NEAR(e.mean, irradiance, 5.0 * e.standard_error);  // 5 standard errors
}

TEST(LightSet, IntersectSpheresFindsTheNearest) {
    // Index 0 is not a sphere: light_index refers to the constructor's vector.
    LightSet lights({Directional({0, -1, 0}, 0.0, 1.0), Sphere({0, 0, -10}, 1.0, 10.0),
                     Sphere({0, 0, -5}, 1.0, 20.0)});
    struct Case {
        glm::dvec3 o, d;
        double t_max;
        bool hit;
        double distance;
        int index;
    };
    const Case cases[] = {
        {{0, 0, 0}, {0, 0, -1}, kInf, true, 4.0, 2},
        {{0, 0, 0}, {0, 0, -2}, kInf, true, 2.0, 2},   // unnormalised d: t in units of d
        {{0, 0, 0}, {0, 0, -1}, 3.9, false, 0, 0},     // beyond t_max
        {{0, 0, -5}, {0, 0, -1}, kInf, true, 1.0, 2},  // from inside: the inner surface
        {{0, 0, -7}, {0, 0, -1}, kInf, true, 2.0, 1},
        {{0, 0, 0}, {0, 0, 1}, kInf, false, 0, 0},             // behind the origin
        {{0, 1.5, 0}, {0, 0, -1}, kInf, false, 0, 0},          // passes above both
        {{1e6, 0, -5}, {-1, 0, 0}, kInf, true, 1e6 - 1.0, 2},  // far away: still accurate
    };
    for (const Case& c : cases) {
        auto h = lights.IntersectSpheres(c.o, c.d, c.t_max);
        ASSERT_EQ(h.has_value(), c.hit) << c.o.z << " " << c.d.z;
        if (!h) continue;
        EXPECT_NEAR(h->distance, c.distance, 1e-9 * std::max(1.0, c.distance));
        EXPECT_EQ(h->light_index, c.index);
        EXPECT_NEAR(h->radiance.x, SphereRadiance(c.index == 1 ? 10.0 : 20.0, 1.0), 1e-12);
    }
}

TEST(LightSet, RejectsImpossibleLights) {
    struct Case {
        Light light;
        const char* expected_text;
    };
    const Case cases[] = {
        {Sphere({0, 0, 0}, 0.0, 1.0), "radius = 0"},
        {Sphere({0, 0, 0}, 1.0, -2.0), "power = -2"},
        {Directional({0, 0, 0}, 0.0, 1.0), "direction"},
        {Directional({0, -1, 0}, 4.0, 1.0), "angle = 4"},
        {Environment(std::numeric_limits<double>::quiet_NaN()), "intensity = nan"},
    };
    for (const Case& c : cases) {
        Light l = c.light;
        l.loc = FileLoc{"scene.toml", 20, 1};
        try {
            LightSet s({l});
            ADD_FAILURE() << "no exception for " << c.expected_text;
        } catch (const std::invalid_argument& e) {
            std::string what = e.what();
            EXPECT_NE(what.find("scene.toml:20:1: light 0"), std::string::npos) << what;
            EXPECT_NE(what.find(c.expected_text), std::string::npos) << what;
        }
    }
}

TEST(LightSet, UnreadableMapNamesTheFile) {
    const std::string missing = TempPath("does_not_exist.exr");
    try {
        LightSet s({Environment(1.0, missing)});
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    // A file that exists but is not an image.
    const std::string junk = TempPath("junk.exr");
    std::ofstream(junk) << "not an image";
    EXPECT_THROW(LightSet({Environment(1.0, junk)}), std::runtime_error);
    std::filesystem::remove(junk);
}

TEST(LightSet, NonFiniteMapPixelNamesFileAndPixel) {
    const std::string path = TempPath("nan_pixel.exr");
    std::vector<float> pixels(4 * 2 * 3, 1.0f);
    pixels[(1 * 4 + 2) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();  // pixel (2, 1), green
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, OIIO::ImageSpec(4, 2, 3, OIIO::TypeDesc::FLOAT)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    out->close();
    try {
        LightSet s({Environment(1.0, path)});
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find("pixel (2, 1) is not finite"), std::string::npos) << what;
    }
    std::filesystem::remove(path);
}

TEST(LightSet, EquirectMappingConventions) {
    struct Case {
        glm::dvec2 uv;
        glm::dvec3 d;
    };
    const Case cases[] = {
        {{0.5, 0.5}, {0, 0, -1}}, {{0.75, 0.5}, {1, 0, 0}}, {{0.25, 0.5}, {-1, 0, 0}},
        {{0.0, 0.5}, {0, 0, 1}},  {{0.5, 0.0}, {0, 1, 0}},  {{0.5, 1.0}, {0, -1, 0}},
    };
    for (const Case& c : cases) {
        EXPECT_NEAR(glm::length(EquirectDirection(c.uv) - c.d), 0.0, 1e-15);
        if (c.uv.y > 0 && c.uv.y < 1 && c.uv.x > 0) {  // the poles and the seam have no unique u
            EXPECT_NEAR(glm::length(EquirectUv(c.d) - c.uv), 0.0, 1e-15);
        }
    }
}

class EnvironmentMapTest : public ::testing::Test {
protected:
    void SetUp() override {
        path_ = WriteTestMap(
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".exr");
    }
    void TearDown() override { std::filesystem::remove(path_); }
    std::string path_;
};

TEST_F(EnvironmentMapTest, RadianceIsTheTexelTimesColourAndIntensity) {
    LightSet lights({Environment(2.0, path_, {1.0, 0.5, 0.25})});
    for (auto [x, y] : {std::pair{20, 5}, {0, 0}, {31, 15}, {7, 9}}) {
        glm::dvec3 d = EquirectDirection({(x + 0.5) / kMapWidth, (y + 0.5) / kMapHeight});
        glm::dvec3 expected = MapTexel(x, y) * glm::dvec3(2.0, 1.0, 0.5);
        // The EXR stores float: 1e-7 relative.
        EXPECT_LT(glm::length(lights.Escaped(d) - expected), 1e-6 * glm::length(expected));
    }
}

TEST_F(EnvironmentMapTest, PdfIntegratesToOneOverTheSphere) {
    LightSet lights({Environment(1.0, path_)});
    // Midpoint rule on a (theta, phi) grid whose cells nest inside texels: the
    // pdf is constant in each texel in (u,v), so only rounding remains.
    const int nt = 16 * kMapHeight, np = 16 * kMapWidth;
    double integral = 0.0;
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            const double theta = kPi * (i + 0.5) / nt, phi = 2 * kPi * (j + 0.5) / np - kPi;
            const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                               -std::sin(theta) * std::cos(phi));
            integral += lights.Pdf({0, 0, 0}, d) * std::sin(theta) * (kPi / nt) * (2 * kPi / np);
        }
    // pdf * sin(theta) is constant per texel, so the midpoint rule is exact: rounding
    // over 131072 terms (~1e-12) only.
    EXPECT_NEAR(integral, 1.0, 1e-9);
    // Independently: Monte Carlo over uniform directions, E[4 pi pdf] = 1, 5 standard errors.
    std::mt19937_64 rng(12);
    double sum = 0, sum2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        double v =
            4 * kPi * lights.Pdf({0, 0, 0}, SampleUniformSphere({Uniform(rng), Uniform(rng)}));
        sum += v, sum2 += v * v;
    }
    const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, 1.0, 5 * se);
}

TEST_F(EnvironmentMapTest, SamplesFollowPdfChiSquare) {
    LightSet lights({Environment(1.0, path_)});
    const glm::dvec3 p(0.0);
    // Bins of 2x2 texels in (u, v), so the pdf is smooth inside each sub-cell.
    const int nu = kMapWidth / 2, nv = kMapHeight / 2, n = 1000000;
    std::vector<double> observed(nu * nv, 0.0);
    std::mt19937_64 rng(13);
    int bright = 0;
    for (int i = 0; i < n; ++i) {
        auto s = lights.Sample(p, Uniform(rng), {Uniform(rng), Uniform(rng)});
        ASSERT_TRUE(s);
        ASSERT_EQ(lights.Pdf(p, s->wi), s->pdf);
        glm::dvec2 uv = EquirectUv(s->wi);
        int bu = std::min(static_cast<int>(uv.x * nu), nu - 1);
        int bv = std::min(static_cast<int>(uv.y * nv), nv - 1);
        observed[bv * nu + bu] += 1.0;
        bright += s->radiance.x > 100.0;
    }
    EXPECT_GT(bright, n / 2);  // importance sampling finds the spot: it holds most of the power
    auto expected_for = [&](const std::function<double(const glm::dvec3&)>& pdf) {
        std::vector<double> expected(nu * nv, 0.0);
        const int sub = 8;  // 4x4 midpoints per texel, all strictly inside it
        for (int bv = 0; bv < nv; ++bv)
            for (int bu = 0; bu < nu; ++bu) {
                double e = 0.0;
                for (int a = 0; a < sub; ++a)
                    for (int b = 0; b < sub; ++b) {
                        glm::dvec2 uv((bu + (a + 0.5) / sub) / nu, (bv + (b + 0.5) / sub) / nv);
                        // d omega = 2 pi^2 sin(theta) du dv
                        e += pdf(EquirectDirection(uv)) * 2 * kPi * kPi * std::sin(kPi * uv.y) /
                             (sub * sub * nu * nv);
                    }
                expected[bv * nu + bu] = e * n;
            }
        return expected;
    };
    auto r = testing::ChiSquareTest(
        observed, expected_for([&](const glm::dvec3& d) { return lights.Pdf(p, d); }), n, kLevel);
    EXPECT_TRUE(r.passed) << r.message;
    // The test bites: a pdf that forgets the sin(theta) Jacobian, and a uniform one.
    auto no_jacobian =
        testing::ChiSquareTest(observed, expected_for([&](const glm::dvec3& d) {
                                   return lights.Pdf(p, d) * std::sqrt(d.x * d.x + d.z * d.z);
                               }),
                               n, kLevel);
    EXPECT_FALSE(no_jacobian.passed) << no_jacobian.message;
    auto uniform = testing::ChiSquareTest(
        observed, expected_for([](const glm::dvec3&) { return UniformSpherePdf(); }), n, kLevel);
    EXPECT_FALSE(uniform.passed) << uniform.message;
}

TEST_F(EnvironmentMapTest, IsLightSampledUnlikeAConstantSky) {
    // A map has bright spots BSDF sampling would find rarely: it keeps its share.
    EXPECT_FALSE(LightSet({Environment(1.0, path_)}).empty());
    LightSet lights({Sphere({0, 5, 0}, 0.1, 100.0), Environment(1.0, path_)});
    EXPECT_DOUBLE_EQ(lights.SelectionProbability(0), 0.5);
    EXPECT_DOUBLE_EQ(lights.SelectionProbability(1), 0.5);
}

TEST(LightSetChiSquare, SphereLightCone) {
    const glm::dvec3 c(0.5, 1.0, -2.0), p(0.1, 0.0, 0.3);
    const double r = 0.8;
    LightSet lights({Sphere(c, r, 10.0)});
    const glm::dvec3 axis = glm::normalize(c - p);
    const Frame frame = Frame::FromZ(axis);
    testing::SphericalChiSquareSetup setup;
    setup.theta_max = std::asin(r / glm::length(c - p));  // bins end at the silhouette
    setup.level = kLevel;
    const std::vector<double> observed = testing::SphericalHistogram(
        [&](std::mt19937_64& rng) -> std::optional<glm::dvec3> {
            auto s = lights.Sample(p, Uniform(rng), {Uniform(rng), Uniform(rng)});
            if (!s) return std::nullopt;
            return frame.ToLocal(s->wi);
        },
        setup, 14);
    auto pdf = [&](const LightSet& l) {
        return
            [&l, &frame, p](const glm::dvec3& local) { return l.Pdf(p, frame.FromLocal(local)); };
    };
    auto result = testing::ChiSquareTest(observed, testing::SphericalExpected(pdf(lights), setup),
                                         setup.samples, setup.level);
    EXPECT_TRUE(result.passed) << result.message;
    // The test bites: the pdf of a sphere 2% larger.
    LightSet larger({Sphere(c, r * 1.02, 10.0)});
    auto wrong = testing::ChiSquareTest(observed, testing::SphericalExpected(pdf(larger), setup),
                                        setup.samples, setup.level);
    EXPECT_FALSE(wrong.passed) << wrong.message;
}

}  // namespace
}  // namespace smear::render
