// Emissive triangles as lights: the sampling density against geometry, and
// rendered direct light against the view factor of a square lamp.

#include "render/emitters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "anim/rotation.h"
#include "render/integrator.h"
#include "render/renderer.h"

namespace smear::render {
namespace {

anim::Track TrackThrough(std::vector<glm::dvec3> positions, std::vector<double> times,
                         anim::Quat rotation = anim::Quat(1.0, 0.0, 0.0, 0.0)) {
    std::vector<anim::TrackKey> keys;
    for (size_t i = 0; i < positions.size(); ++i) {
        anim::TrackKey k;
        k.time = times[i];
        k.position = positions[i];
        k.rotation = rotation;
        keys.push_back(k);
    }
    anim::TrackSettings settings;
    settings.path = anim::PathKind::Linear;
    return anim::Track(std::move(keys), settings);
}

int AddMaterial(scene::Scene& s, scene::Material m) {
    s.materials.push_back(std::move(m));
    return static_cast<int>(s.materials.size()) - 1;
}

// The square [-h, h] x [-h, h] in x and z at height y, as two triangles.
int AddSquareMesh(scene::Scene& s, float y, float h) {
    scene::Mesh m;
    m.positions = {{-h, y, -h}, {h, y, -h}, {h, y, h}, {-h, y, h}};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.bounds_lower = {-h, y, -h};
    m.bounds_upper = {h, y, h};
    s.meshes.push_back(m);
    return static_cast<int>(s.meshes.size()) - 1;
}

void AddObject(scene::Scene& s, const std::string& name, int mesh, int material,
               anim::Track track) {
    scene::Object o;
    o.name = name;
    o.mesh = mesh;
    o.material = material;
    o.track = std::move(track);
    s.objects.push_back(std::move(o));
}

constexpr double kLampHeight = 1.0, kLampHalfSide = 0.5, kLampRadiance = 2.0, kAlbedo = 0.5;

// An emissive square of side 1 at kLampHeight, centred on its track.
void AddLamp(scene::Scene& s, const std::string& name, double radiance, anim::Track track) {
    scene::Material lamp;
    lamp.name = name;
    lamp.type = scene::Material::Type::Emissive;
    lamp.emission = glm::dvec3(radiance);
    AddObject(s, name, AddSquareMesh(s, static_cast<float>(kLampHeight), kLampHalfSide),
              AddMaterial(s, lamp), std::move(track));
}

// A diffuse floor at y = 0 and a square emissive lamp of side 1 at height 1
// above the origin, moving from x = -travel to x = +travel over the frame's
// one-second shutter; the camera, below the lamp, sees only the floor around
// the origin (8x8 pixels over +-1.5 cm there). Direct light only.
scene::Scene LampScene(double travel, int spp, glm::dvec3 shift = glm::dvec3(0.0)) {
    scene::Scene s;
    s.render.width = s.render.height = 8;
    s.render.spp = spp;
    s.render.fps = 1.0;
    s.render.shutter = 1.0;  // frame 0: [-0.5, 0.5] s
    s.render.first_frame = s.render.last_frame = 0;
    s.render.max_bounces = 1;
    s.camera.fov_y = 2.0 * std::atan(0.005);
    s.camera.track = TrackThrough({shift + glm::dvec3(0.0, 0.5, 3.0)}, {0.0},
                                  anim::QuatFromAxisAngle({1, 0, 0}, -std::atan2(0.5, 3.0)));
    scene::Material floor;
    floor.color = glm::dvec3(kAlbedo);
    AddObject(s, "floor", AddSquareMesh(s, 0.0f, 50.0f), AddMaterial(s, floor),
              TrackThrough({shift}, {0.0}));
    AddLamp(s, "lamp", kLampRadiance,
            TrackThrough({shift + glm::dvec3(-travel, 0, 0), shift + glm::dvec3(travel, 0, 0)},
                         {-0.5, 0.5}));
    return s;
}

// A second, static lamp ten times as bright and ten times as powerful at the
// same height, centred 3 m along +x: by power it would get 10/11 of the
// lamps' samples, though from the origin it gives less light than the first.
constexpr double kSecondLampRadiance = 20.0, kSecondLampOffset = 3.0;
void AddSecondLamp(scene::Scene& s, glm::dvec3 shift) {
    AddLamp(s, "second lamp", kSecondLampRadiance,
            TrackThrough({shift + glm::dvec3(kSecondLampOffset, 0, 0)}, {0.0}));
}

// View factor from a point to a parallel rectangle [0, a] x [0, b] at height
// c whose corner is straight above it (the classic corner formula).
double CornerViewFactor(double a, double b, double c) {
    const double x = a / c, y = b / c;
    return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
            y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
           (2.0 * kPi);
}

// The lamp [x0, x1] x [-h, h] (0 < x0) seen from the origin.
double OffsetLampViewFactor(double x0, double x1) {
    const double h = kLampHalfSide;
    return 2.0 * (CornerViewFactor(x1, h, kLampHeight) - CornerViewFactor(x0, h, kLampHeight));
}

// The lamp centred at x = offset (|offset| < half side), seen from the origin.
double LampViewFactor(double offset) {
    const double h = kLampHalfSide;
    return 2.0 * (CornerViewFactor(h - offset, h, kLampHeight) +
                  CornerViewFactor(h + offset, h, kLampHeight));
}

// Averaged over the shutter (midpoint rule; the integrand is smooth, so 2000
// points are exact to ~1e-8).
double MeanLampViewFactor(double travel) {
    constexpr int n = 2000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += LampViewFactor(-travel + 2.0 * travel * (i + 0.5) / n);
    return sum / n;
}

TEST(ViewFactor, CornerFormulaKnownValue) {
    // A unit square one unit above a corner: F = 0.13853 (Howell's catalogue, C-11).
    EXPECT_NEAR(CornerViewFactor(1, 1, 1), 0.13853, 5e-6);
}

struct FrameSetup {
    scene::Scene scene;
    MeshLibrary meshes;
    CameraModel camera;
    FrameGeometry geometry;
    MaterialTable materials;
    FrameSetup(scene::Scene s)
        : scene(std::move(s)),
          meshes(SharedDevice(), scene.meshes),
          camera(scene.camera, scene.render.width, scene.render.height),
          geometry(SharedDevice(), scene, meshes, camera,
                   scene::ShutterIntervalForFrame(scene.render, 0), MotionSettings{}),
          materials(scene) {}
};

TEST(EmissiveTriangles, OnlyEmissiveTrianglesOfRenderedObjects) {
    FrameSetup f(LampScene(0.0, 1));
    const EmissiveTriangles emitters(f.scene, f.materials, f.geometry);
    ASSERT_FALSE(emitters.empty());
    // Two triangles of area 1/2 at radiance 2, both faces: 2 pi L A.
    EXPECT_NEAR(emitters.TotalPower(), 2.0 * kPi * kLampRadiance * 1.0, 1e-12);
    SurfaceHit floor_hit;
    floor_hit.object = 0;
    floor_hit.position = {0, 0, 0};
    EXPECT_EQ(emitters.Pdf({0, 0.5, 0}, floor_hit, 0.5), 0.0);  // the floor does not emit

    scene::Scene dark = LampScene(0.0, 1);
    dark.materials[1].type = scene::Material::Type::Diffuse;
    FrameSetup g(dark);
    EXPECT_TRUE(EmissiveTriangles(g.scene, g.materials, g.geometry).empty());
}

TEST(EmissiveTriangles, SamplesLieOnTheLampAtTheRayTimeAndPdfIntegratesToItsSolidAngle) {
    // E[1 / pdf] over sampled directions is the solid angle the lamp subtends;
    // for the square of side 1 one unit above its centre, 4 asin(1/5).
    struct Case {
        double travel, time;
    };
    const Case cases[] = {{0.0, 0.5}, {0.3, 0.0}, {0.3, 0.5}, {0.3, 1.0}};
    for (const Case& c : cases) {
        FrameSetup f(LampScene(c.travel, 1));
        const EmissiveTriangles emitters(f.scene, f.materials, f.geometry);
        const double centre_x = -c.travel + 2.0 * c.travel * c.time;
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> uniform(0.0, 1.0);
        constexpr int n = 200000;
        const glm::dvec3 p(centre_x, 0.0, 0.0);  // below the lamp's centre at that time
        double sum = 0.0, sum2 = 0.0;
        for (int i = 0; i < n; ++i) {
            const auto s = emitters.Sample(p, uniform(rng), {uniform(rng), uniform(rng)}, c.time);
            ASSERT_TRUE(s.has_value());
            const glm::dvec3 point = p + s->distance * s->wi;
            // On the lamp where Embree places it at that time (float transform: 1e-6).
            ASSERT_NEAR(point.y, kLampHeight, 1e-6);
            ASSERT_LE(std::abs(point.x - centre_x), kLampHalfSide + 1e-6);
            ASSERT_LE(std::abs(point.z), kLampHalfSide + 1e-6);
            EXPECT_EQ(s->radiance, glm::dvec3(kLampRadiance));
            // The density a BSDF ray reaching that point would be weighted with.
            SurfaceHit hit;
            hit.object = 1;
            hit.primitive = (point.x - centre_x) > point.z ? 0u : 1u;  // the diagonal splits them
            hit.position = point;
            const double pdf = emitters.Pdf(p, hit, c.time);
            ASSERT_NEAR(pdf, s->pdf, 1e-9 * s->pdf) << "travel " << c.travel << " time " << c.time;
            sum += 1.0 / s->pdf;
            sum2 += 1.0 / (s->pdf * s->pdf);
        }
        const double mean = sum / n;
        const double standard_error = std::sqrt((sum2 / n - mean * mean) / n);
        // 5 standard errors: fails by chance with probability 6e-7.
        EXPECT_NEAR(mean, 4.0 * std::asin(0.2), 5.0 * standard_error)
            << "travel " << c.travel << " time " << c.time;
    }
}

TEST(EmitterLighting, FloorUnderTheLampMatchesTheViewFactor) {
    // Radiance of the diffuse floor at the origin, direct light only:
    //   albedo / pi * (pi L_lamp F + pi L_sky (1 - F) + E_sphere)
    // with F the lamp's view factor (averaged over the shutter when it moves;
    // the lamp also hides that much of a constant sky) and E_sphere the
    // irradiance of a sphere light off to the side, which the lamp does not hide.
    struct Case {
        const char* name;
        double travel;  // of the lamp over the shutter, each way
        double sky;     // constant environment radiance (0: none)
        bool sphere_light;
        glm::dvec3 shift{0.0};  // of the whole scene
        bool second_lamp = false;
    };
    const Case cases[] = {
        {"static lamp", 0.0, 0.0, false},
        {"moving lamp", 0.3, 0.0, false},
        {"lamp under a sky", 0.0, 0.4, false},
        {"lamp and a sphere light", 0.0, 0.0, true},
        {"moving lamp, sky and a sphere light", 0.3, 0.4, true},
        // Far from the origin the shadow ray's start moves off the floor by
        // 5e-5 x 81 m, 40 times the 1e-4 x 1 m it stops short of the lamp:
        // aimed from the floor point, it used to end inside the lamp.
        {"static lamp 80 m from the origin", 0.0, 0.0, false, {80.0, 0.0, -30.0}},
        {"moving lamp 80 m from the origin", 0.3, 0.4, true, {80.0, 0.0, -30.0}},
        {"two lamps", 0.0, 0.0, false, {0.0, 0.0, 0.0}, true},
        {"two lamps, sky and a sphere light", 0.3, 0.4, true, {0.0, 0.0, 0.0}, true},
    };
    constexpr double kSphereRadius = 0.1, kSpherePower = 50.0;
    const glm::dvec3 sphere_position(2.0, 1.5, 0.0);  // 2.5 m away, cos 0.6 to the floor
    for (const Case& c : cases) {
        scene::Scene s = LampScene(c.travel, 64, c.shift);
        double second_lamp = 0.0;  // its radiance x view factor
        if (c.second_lamp) {
            AddSecondLamp(s, c.shift);
            second_lamp =
                kSecondLampRadiance * OffsetLampViewFactor(kSecondLampOffset - kLampHalfSide,
                                                           kSecondLampOffset + kLampHalfSide);
        }
        if (c.sky > 0.0) {
            scene::Light sky;
            sky.type = scene::Light::Type::Environment;
            sky.color = glm::dvec3(1.0);
            sky.intensity = c.sky;
            s.lights.push_back(sky);
        }
        double sphere_irradiance = 0.0;
        if (c.sphere_light) {
            scene::Light sphere;
            sphere.type = scene::Light::Type::Sphere;
            sphere.position = c.shift + sphere_position;
            sphere.radius = kSphereRadius;
            sphere.power = kSpherePower;
            sphere.color = glm::dvec3(1.0);
            s.lights.push_back(sphere);
            // pi L (r / d)^2 cos for a Lambertian sphere wholly above the horizon.
            const double radiance = kSpherePower / (4 * kPi * kPi * kSphereRadius * kSphereRadius);
            const double d = glm::length(sphere_position);
            sphere_irradiance =
                kPi * radiance * (kSphereRadius / d) * (kSphereRadius / d) * sphere_position.y / d;
        }
        const double f = c.travel > 0.0 ? MeanLampViewFactor(c.travel) : LampViewFactor(0.0);
        const double expected =
            kAlbedo *
            (kLampRadiance * f + second_lamp +
             c.sky * (1.0 - f - (second_lamp > 0.0 ? second_lamp / kSecondLampRadiance : 0.0)) +
             sphere_irradiance / kPi);

        const Renderer renderer(s);
        RenderOptions options;
        options.frame = 0;
        const RenderedFrame frame = renderer.Render(options);
        double sum = 0.0, variance_of_sum = 0.0, worst_relative_error = 0.0;
        const int pixels = 64;
        for (int p = 0; p < pixels; ++p) {
            const double mean = frame.image.color[3 * p];
            const double variance = frame.image.variance[3 * p];  // of the pixel's mean
            sum += mean;
            variance_of_sum += variance;
            worst_relative_error = std::max(worst_relative_error, std::sqrt(variance) / mean);
        }
        const double mean = sum / pixels;
        // 5 standard errors of the 64-pixel mean (i.i.d. variance, an upper
        // bound for Sobol' samples), plus 2e-4 for the view factor varying over
        // the +-1.5 cm the pixels see (second order in 0.015 / 1) and float storage.
        const double tolerance = 5.0 * std::sqrt(variance_of_sum) / pixels + 2e-4 * expected;
        EXPECT_NEAR(mean, expected, tolerance) << c.name;
        // The lamps are light-sampled and chosen well: BSDF rays alone
        // (cosine-weighted, hitting the first lamp with probability F = 0.24)
        // would leave each 64-sample pixel a relative error of
        // sqrt((1 - F) / (64 F)) = 0.22 from that lamp alone; measured with
        // light sampling, 0.025-0.034 with one lamp, 0.064 with two. Chosen by
        // power alone, the lamp with the sphere light measured 0.15 and the
        // two lamps 0.19 (the far one, ten times as powerful, took 10/11 of
        // the samples); by importance at the point each gets what it gives.
        EXPECT_LT(worst_relative_error, 0.08) << c.name;
    }
}

}  // namespace
}  // namespace smear::render
