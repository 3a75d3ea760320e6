// Properties of rendered motion blur, each against an analytic result or a
// second render, with tolerances from the measured or the analytic noise.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>

#include "image/exr_output.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace smear::render {
namespace {

using namespace testing;
using Type = scene::Material::Type;

RenderedFrame RenderScene(const scene::Scene& s, int threads = 2, int tile = 16) {
    const Renderer renderer(s);
    RenderOptions options;
    options.frame = s.render.first_frame;
    options.threads = threads;
    options.tile_size = tile;
    return renderer.Render(options);
}

float Red(const FrameBuffers& b, int x, int y) { return b.color[3 * (y * b.width + x)]; }
float RedVariance(const FrameBuffers& b, int x, int y) { return b.variance[3 * (y * b.width + x)]; }

// Five standard deviations: with the few hundred pixels a test checks, a
// correct renderer fails with probability ~1e-4 (two-sided normal tail 5.7e-7
// per pixel). Renders are seeded, so a pass is also reproducible.
constexpr double kSigmas = 5.0;

// Mean coverage over time of raster interval [i, i+1) by a segment of width
// `w` px whose centre moves linearly from c0 to c1 px across the shutter:
// the segment convolved with a box of length |c1 - c0| and with the pixel.
// Midpoint rule over 20000 instants; the integrand is piecewise linear with
// at most four kinks, so the error is below 4 * (1/20000)^2 ~ 1e-8.
double BlurredCoverage(int i, double w, double c0, double c1) {
    constexpr int kSteps = 20000;
    double total = 0.0;
    for (int k = 0; k < kSteps; ++k) {
        const double c = c0 + (c1 - c0) * (k + 0.5) / kSteps;
        const double lo = std::max<double>(i, c - 0.5 * w), hi = std::min<double>(i + 1, c + 0.5 * w);
        total += std::max(0.0, hi - lo);
    }
    return total / kSteps;
}

// --- 2. Analytic blur of a moving emissive square ---------------------------

TEST(RenderBlur, MovingEmissiveSquareMatchesBoxConvolution) {
    // Camera at the origin, tan(fov/2) = 0.1 over 8 rows: 40 px per world unit
    // at distance 1, so 8 px per unit on the square's plane at z = -5.
    constexpr int kW = 64, kH = 8, kSpp = 64;
    constexpr double kPxPerUnit = 40.0 / 5.0;
    constexpr double kRadiance = 2.0;
    scene::Scene s = BaseScene(kW, kH, kSpp, 0.1);
    const int mat = AddMaterial(s, Type::Emissive, glm::dvec3(0.0), glm::dvec3(kRadiance));
    // 0.5 x 2 units: 4 px wide, taller than the image.
    const int quad = AddMesh(s, RectangleMesh(-0.25f, 0.25f, -1.0f, 1.0f));
    AddObject(s, quad, mat, LinearTrack({Key(-0.5, {-2.0, 0.0, -5.0}), Key(0.5, {2.0, 0.0, -5.0})}));

    const RenderedFrame f = RenderScene(s);
    const double c0 = kW / 2 - 2.0 * kPxPerUnit, c1 = kW / 2 + 2.0 * kPxPerUnit;  // 16 .. 48 px
    int blurred_pixels = 0;
    double total = 0.0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const double p = BlurredCoverage(x, 0.5 * kPxPerUnit, c0, c1);
            // Each camera sample sees the square or not: Bernoulli(p), so the
            // pixel mean's standard deviation is at most radiance *
            // sqrt(p(1-p)/spp) (stratification only lowers it); 1e-5 covers
            // float storage of values ~2.
            const double sigma = kRadiance * std::sqrt(p * (1.0 - p) / kSpp);
            EXPECT_NEAR(Red(f.image, x, y), kRadiance * p, kSigmas * sigma + 1e-5) << x << "," << y;
            if (p > 0.05 && p < 0.95) ++blurred_pixels;
            total += Red(f.image, x, y);
        }
    }
    // The square covers 4 px of every row for the whole shutter: blur moves
    // energy, never creates it. Bernoulli bound summed over the row pixels.
    EXPECT_NEAR(total / kH, kRadiance * 0.5 * kPxPerUnit, 0.05 * kRadiance * 0.5 * kPxPerUnit);
    // A sharp square would have 4 px per row at full value and no partial ones
    // beyond the two edge pixels.
    EXPECT_GE(blurred_pixels, kH * 30);
}

// --- 1. Zero shutter is the instant; blur is the average over the shutter ----

scene::Scene LitMovingBoxScene(int spp) {
    scene::Scene s = BaseScene(32, 32, spp, 0.4);
    s.render.max_bounces = 1;
    const int grey = AddMaterial(s, Type::Diffuse, glm::dvec3(0.5));
    const int red = AddMaterial(s, Type::Diffuse, glm::dvec3(0.8, 0.2, 0.1));
    AddObject(s, AddMesh(s, RectangleMesh(-5, 5, -5, 5)), grey, StaticTrack({0, 0, -6}));
    AddObject(s, AddMesh(s, BoxMesh({0.4f, 0.4f, 0.4f})), red,
              LinearTrack({Key(-0.5, {-0.8, 0.1, -4}, RotationZ(0)),
                           Key(0.5, {0.8, -0.1, -4}, RotationZ(60))}));
    s.lights.push_back(DirectionalLight(glm::normalize(glm::dvec3(0.3, -0.4, -1.0)), 3.0));
    return s;
}

// The same motion, keyed so that at time 0 the object is where the original
// is at `instant` (the camera and everything else are static).
scene::Scene ShiftedInTime(const scene::Scene& original, double instant) {
    scene::Scene s = original;
    for (scene::Object& o : s.objects) {
        std::vector<anim::TrackKey> keys = o.track.keys();
        for (anim::TrackKey& k : keys) k.time -= instant;
        o.track = anim::Track(keys, o.track.settings());
    }
    return s;
}

TEST(RenderShutter, ZeroShutterRendersTheExactInstant) {
    scene::Scene moving = LitMovingBoxScene(4);
    moving.render.shutter = 0.0;
    // The same frame with the box held still where the track puts it at t = 0.
    scene::Scene held = moving;
    const anim::Transform at0 = moving.objects[1].track.Evaluate(0.0);
    held.objects[1].track = StaticTrack(at0.translation, at0.rotation);

    const RenderedFrame a = RenderScene(moving), b = RenderScene(held);
    ASSERT_EQ(a.stats.objects.size(), 2u);
    EXPECT_EQ(a.stats.objects[1].steps, 1);  // a zero-length shutter needs no motion
    // Same sampler, same transforms: bit-identical.
    EXPECT_EQ(0, std::memcmp(a.image.color.data(), b.image.color.data(),
                             a.image.color.size() * sizeof(float)));
}

TEST(RenderShutter, BlurEqualsAverageOfSharpInstants) {
    constexpr int kSpp = 64, kInstants = 32, kSharpSpp = 8;
    const scene::Scene blurred_scene = LitMovingBoxScene(kSpp);
    const RenderedFrame blurred = RenderScene(blurred_scene);
    EXPECT_GE(blurred.stats.objects[1].steps, 2);

    const size_t n = blurred.image.color.size();
    std::vector<double> mean(n, 0.0), variance(n, 0.0);
    for (int k = 0; k < kInstants; ++k) {
        const double instant = -0.5 + (k + 0.5) / kInstants;  // midpoints of 32 strata
        scene::Scene sharp = ShiftedInTime(blurred_scene, instant);
        sharp.render.shutter = 0.0;
        sharp.render.spp = kSharpSpp;
        sharp.render.seed = 100 + k;  // independent noise per instant
        const RenderedFrame f = RenderScene(sharp);
        for (size_t i = 0; i < n; ++i) {
            mean[i] += f.image.color[i] / kInstants;
            variance[i] += f.image.variance[i] / (double(kInstants) * kInstants);
        }
    }
    // The box moves 1.6 units at depth 4 (~16 px) over the shutter: 0.5 px
    // between instants. The midpoint rule on a pixel value that is piecewise
    // linear in time errs by at most (slope jump) * h^2 / 8 per kink: slope
    // jumps of ~2 * 16 px/shutter * (max radiance ~0.45) and h = 1/32 give
    // ~1.4e-3 per kink; 4e-3 covers a few kinks per pixel.
    constexpr double kQuadratureError = 4e-3;
    int compared = 0, differing = 0;
    for (size_t i = 0; i < n; ++i) {
        const double sigma = std::sqrt(blurred.image.variance[i] + variance[i]);
        EXPECT_NEAR(blurred.image.color[i], mean[i], kSigmas * sigma + kQuadratureError) << "value " << i;
        ++compared;
        if (std::abs(blurred.image.color[i] - mean[i]) > 1e-3) ++differing;
    }
    EXPECT_EQ(compared, 32 * 32 * 3);
    // The comparison must be about a blurred image: sharp and blurred differ.
    scene::Scene centre = blurred_scene;
    centre.render.shutter = 0.0;
    const RenderedFrame sharp = RenderScene(centre);
    double blur_vs_sharp = 0.0;
    for (size_t i = 0; i < n; ++i) blur_vs_sharp += std::abs(blurred.image.color[i] - sharp.image.color[i]);
    EXPECT_GT(blur_vs_sharp, 10.0);
}

// --- 3. Rotation takes the keyed arc ------------------------------------------

// Mean red per 20-degree sector of the annulus 10..22 px around the image
// centre; angles counter-clockwise on screen from +x.
std::vector<double> SectorMeans(const FrameBuffers& b) {
    std::vector<double> sum(18, 0.0), count(18, 0.0);
    for (int y = 0; y < b.height; ++y)
        for (int x = 0; x < b.width; ++x) {
            const double dx = x + 0.5 - b.width / 2.0, dy = -(y + 0.5 - b.height / 2.0);
            const double r = std::hypot(dx, dy);
            if (r < 10.0 || r > 22.0) continue;
            double a = std::atan2(dy, dx) * 180.0 / M_PI;
            if (a < 0) a += 360.0;
            const int sector = std::min(17, static_cast<int>(a / 20.0));
            sum[sector] += Red(b, x, y);
            count[sector] += 1.0;
        }
    for (int i = 0; i < 18; ++i) sum[i] /= std::max(1.0, count[i]);
    return sum;
}

scene::Scene SpinningArm(std::vector<anim::TrackKey> keys) {
    // 64 px per unit on the plane z = -5; the arm runs from the pivot to
    // 0.4 units (25.6 px) and is 0.06 units (3.8 px) wide.
    scene::Scene s = BaseScene(64, 64, 32, 0.1);
    const int mat = AddMaterial(s, Type::Emissive, glm::dvec3(0.0), glm::dvec3(1.0));
    AddObject(s, AddMesh(s, RectangleMesh(0.0f, 0.4f, -0.03f, 0.03f)), mat, LinearTrack(std::move(keys)));
    return s;
}

TEST(RenderRotation, KeysAHundredAndSeventyDegreesApartBlurAlongTheShortArc) {
    const RenderedFrame f = RenderScene(
        SpinningArm({Key(-0.5, {0, 0, -5}, RotationZ(0)), Key(0.5, {0, 0, -5}, RotationZ(170))}));
    const std::vector<double> sectors = SectorMeans(f.image);
    // The arm's half-width reaches 11 degrees at r = 10 px and a pixel spans
    // 6 more, so only sectors well inside [0, 170] are fully swept and only
    // sectors beyond 190 and below 340 can never be touched: those are exact zeros.
    double swept = 0.0;
    for (int i = 1; i <= 6; ++i) swept += sectors[i] / 6.0;  // 20..140 degrees
    ASSERT_GT(swept, 0.02);
    for (int i = 1; i <= 6; ++i) {
        // Constant angular speed: every fully swept sector sees the arm for the
        // same share of the shutter. ~250 hits per sector at 32 spp: 6 %
        // relative noise, so a factor of 1.5 is ~8 sigma.
        EXPECT_GT(sectors[i], swept / 1.5) << "sector " << i * 20;
        EXPECT_LT(sectors[i], swept * 1.5) << "sector " << i * 20;
    }
    for (int i = 10; i <= 16; ++i) EXPECT_EQ(sectors[i], 0.0) << "sector " << i * 20 << " (long arc)";
}

TEST(RenderRotation, ThreeHundredFiftyDegreeSpinWithIntermediateKeysBlursAllRound) {
    const RenderedFrame f = RenderScene(SpinningArm({Key(-0.5, {0, 0, -5}, RotationZ(0)),
                                                     Key(-0.25, {0, 0, -5}, RotationZ(90)),
                                                     Key(0.0, {0, 0, -5}, RotationZ(180)),
                                                     Key(0.25, {0, 0, -5}, RotationZ(270)),
                                                     Key(0.5, {0, 0, -5}, RotationZ(350))}));
    // Embree slerps each step on the short arc: a 350-degree turn needs > 2 steps.
    ASSERT_EQ(f.stats.objects.size(), 1u);
    EXPECT_GE(f.stats.objects[0].steps, 3);
    const std::vector<double> sectors = SectorMeans(f.image);
    double swept = 0.0;
    for (int i = 1; i <= 15; ++i) swept += sectors[i] / 15.0;  // 20..320 degrees
    ASSERT_GT(swept, 0.01);
    // Angular speed 360/s except 320/s in the last quarter: sectors differ by
    // at most 1.125x, within the factor 1.6 that also absorbs ~9 % noise.
    for (int i = 1; i <= 15; ++i) {
        EXPECT_GT(sectors[i], swept / 1.6) << "sector " << i * 20;
        EXPECT_LT(sectors[i], swept * 1.6) << "sector " << i * 20;
    }
}

// --- 5. Shadows of moving objects blur ----------------------------------------

TEST(RenderShadow, MovingOccluderCastsABlurredShadowOnAStaticFloor) {
    // Looking straight down from z = 5 at the floor z = 0: tan(fov/2) = 0.4
    // over 32 rows is 8 px per unit on the floor. A 0.5-unit box at height 2
    // moves from x = -1 to 1; the light travels along (0, 0.6, -1), so the box
    // (z 1.75..2.25) shadows y in [1.05, 1.35] with exactly its x extent.
    constexpr int kW = 64, kH = 32, kSpp = 64;
    constexpr double kPxPerUnit = 8.0;
    scene::Scene s = BaseScene(kW, kH, kSpp, 0.4);
    s.render.max_bounces = 1;  // direct light only: every sample is lit or not
    s.camera.track = StaticTrack({0, 0, 5});
    const int floor_mat = AddMaterial(s, Type::Diffuse, glm::dvec3(0.5));
    AddObject(s, AddMesh(s, RectangleMesh(-10, 10, -10, 10)), floor_mat, StaticTrack({0, 0, 0}));
    AddObject(s, AddMesh(s, BoxMesh({0.25f, 0.25f, 0.25f})), floor_mat,
              LinearTrack({Key(-0.5, {-1, 0, 2}), Key(0.5, {1, 0, 2})}));
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.0, 0.6, -1.0));
    constexpr double kIrradiance = 3.0;
    s.lights.push_back(DirectionalLight(d, kIrradiance));
    const RenderedFrame f = RenderScene(s);

    // Lambertian floor: L = albedo / pi * E * cos(theta).
    const double lit = 0.5 / M_PI * kIrradiance * -d.z;
    const int row = 6;  // raster y 6..7 is world y 1.25..1.125, inside the shadow band
    int penumbra = 0;
    for (int x = 0; x < kW; ++x) {
        const double shadowed = BlurredCoverage(x, 0.5 * kPxPerUnit, kW / 2 - kPxPerUnit, kW / 2 + kPxPerUnit);
        // Bernoulli per sample (lit or shadowed), as in the moving-square test.
        const double sigma = lit * std::sqrt(shadowed * (1.0 - shadowed) / kSpp);
        EXPECT_NEAR(Red(f.image, x, row), lit * (1.0 - shadowed), kSigmas * sigma + 1e-5) << "x " << x;
        const double v = Red(f.image, x, row) / lit;
        if (v > 0.1 && v < 0.9) ++penumbra;
    }
    // A shadow frozen at one instant (secondary rays at the wrong time) would
    // be a sharp 4 px gap; the blurred one ramps over the 16 px of motion.
    EXPECT_GE(penumbra, 14);
}

// --- 4. Moving camera = scene moving the other way ----------------------------

TEST(RenderCamera, MovingCameraEqualsSceneMovingOppositeWay) {
    const auto build = [](bool camera_moves, bool anything_moves) {
        scene::Scene s = BaseScene(48, 32, 32, 0.4);
        s.render.max_bounces = 1;
        const glm::dvec3 offset(0.3, 0.1, 0.0);
        const int grey = AddMaterial(s, Type::Diffuse, glm::dvec3(0.5));
        const int red = AddMaterial(s, Type::Diffuse, glm::dvec3(0.8, 0.2, 0.1));
        const auto track = [&](glm::dvec3 p) {
            if (!anything_moves || camera_moves) return StaticTrack(p);
            return LinearTrack({Key(-0.5, p + offset), Key(0.5, p - offset)});
        };
        AddObject(s, AddMesh(s, RectangleMesh(-6, 6, -6, 6)), grey, track({0, 0, -6}));
        AddObject(s, AddMesh(s, BoxMesh({0.5f, 0.5f, 0.5f})), red, track({0.2, 0, -4}));
        if (anything_moves && camera_moves)
            s.camera.track = LinearTrack({Key(-0.5, -offset), Key(0.5, offset)});
        s.lights.push_back(DirectionalLight(glm::normalize(glm::dvec3(0.3, -0.4, -1.0)), 3.0));
        return s;
    };
    const RenderedFrame camera = RenderScene(build(true, true));
    const RenderedFrame scene = RenderScene(build(false, true));
    const RenderedFrame still = RenderScene(build(false, false));
    double difference = 0.0, blur = 0.0;
    for (size_t i = 0; i < camera.image.color.size(); ++i) {
        // Independent-noise bound from both measured variances; 1e-4 absorbs
        // float differences between moving the rays and moving the instances.
        const double sigma = std::sqrt(camera.image.variance[i] + scene.image.variance[i]);
        EXPECT_NEAR(camera.image.color[i], scene.image.color[i], kSigmas * sigma + 1e-4) << i;
        difference += std::abs(camera.image.color[i] - scene.image.color[i]);
        blur += std::abs(camera.image.color[i] - still.image.color[i]);
    }
    // The motion must matter, and the two renders agree far better than either
    // agrees with the still frame (same samples: they differ only where float
    // rounding flips an edge sample).
    EXPECT_GT(blur, 5.0);
    EXPECT_LT(difference, 0.05 * blur);
}

// --- 6. Thread count does not change a bit -----------------------------------

scene::Scene MixedScene() {
    scene::Scene s = BaseScene(32, 24, 8, 0.5);
    s.render.max_bounces = 5;
    const int diffuse = AddMaterial(s, Type::Diffuse, glm::dvec3(0.7, 0.6, 0.5));
    const int metal = AddMaterial(s, Type::Metal, glm::dvec3(0.9, 0.8, 0.6));
    s.materials[metal].roughness = 0.3;
    const int glass = AddMaterial(s, Type::Glass, glm::dvec3(1.0));
    AddObject(s, AddMesh(s, RectangleMesh(-6, 6, -6, 6)), diffuse, StaticTrack({0, 0, -6}));
    const int box = AddMesh(s, BoxMesh({0.5f, 0.5f, 0.5f}));
    const int parent = AddObject(s, box, metal,
                                 LinearTrack({Key(-0.5, {-0.5, 0, -4}, RotationZ(0)),
                                              Key(0.5, {0.5, 0, -4}, RotationZ(120))}));
    AddObject(s, AddMesh(s, SphereMesh(0.4f, 8, 12)), glass,
              LinearTrack({Key(-0.5, {1.2, 0, 0}), Key(0.5, {1.2, 0.3, 0})}), parent);
    s.lights.push_back(Environment(0.5));
    scene::Light sphere;
    sphere.position = {1, 2, -3};
    sphere.radius = 0.3;
    sphere.power = 200;
    s.lights.push_back(sphere);
    return s;
}

TEST(RenderDeterminism, OneAndTwoThreadsWriteIdenticalExrs) {
    const scene::Scene s = MixedScene();
    const std::filesystem::path folder =
        std::filesystem::path(SMEAR_BINARY_DIR) / "tests" / "render" / "determinism";
    std::vector<std::vector<image::Image>> files;
    for (const auto& [threads, tile] : {std::pair{1, 16}, std::pair{2, 8}, std::pair{2, 5}}) {
        const RenderedFrame f = RenderScene(s, threads, tile);
        ExrOptions exr;
        exr.variance = true;
        exr.full_float = true;
        exr.hash = SceneSettingsHash(s, RenderOptions{}, exr);
        const std::string path = (folder / ("t" + std::to_string(threads) + "_" + std::to_string(tile) + ".exr")).string();
        image::WriteExrAtomic(path, MakeExrFrame(s, f, exr));
        files.push_back(image::ReadImageParts(path));
    }
    for (size_t k = 1; k < files.size(); ++k) {
        ASSERT_EQ(files[k].size(), 1u);
        const image::Image& a = files[0][0];
        const image::Image& b = files[k][0];
        EXPECT_EQ(a.channels, b.channels);
        ASSERT_EQ(a.pixels.size(), b.pixels.size());
        EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)))
            << "run " << k;
        EXPECT_EQ(a.attributes.at("smear/hash"), b.attributes.at("smear/hash"));
    }
    // The scene must exercise something: a non-black image.
    const image::Image& a = files[0][0];
    EXPECT_GT(std::accumulate(a.pixels.begin(), a.pixels.end(), 0.0), 1.0);
}

// --- 7. Furnace ---------------------------------------------------------------

TEST(RenderFurnace, DiffuseSphereInWhiteEnvironmentReflectsItsAlbedo) {
    // A convex Lambertian object under uniform radiance L: every reflected ray
    // escapes, so the outgoing radiance is exactly albedo * L.
    constexpr double kAlbedo = 0.8, kEnvironment = 1.0;
    // 256 spp: the mean test's bound (~0.0035) is then tight enough to catch
    // a 10 % error in the NEE MIS weight (a bias of ~0.014).
    scene::Scene s = BaseScene(32, 32, 256, 0.3);
    s.render.max_bounces = 8;
    const int mat = AddMaterial(s, Type::Diffuse, glm::dvec3(kAlbedo));
    AddObject(s, AddMesh(s, SphereMesh(1.0f, 24, 48)), mat, StaticTrack({0, 0, -5}));
    s.lights.push_back(Environment(kEnvironment));
    const RenderedFrame f = RenderScene(s);
    double sum = 0.0, sum_variance = 0.0;
    int inside = 0, background = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const float alpha = f.image.alpha[y * 32 + x];
            if (alpha == 1.0f) {
                EXPECT_NEAR(Red(f.image, x, y), kAlbedo * kEnvironment,
                            kSigmas * std::sqrt(RedVariance(f.image, x, y)) + 1e-5);
                sum += Red(f.image, x, y);
                sum_variance += RedVariance(f.image, x, y);
                ++inside;
            } else if (alpha == 0.0f) {
                EXPECT_EQ(Red(f.image, x, y), static_cast<float>(kEnvironment));
                ++background;
            }
        }
    ASSERT_GT(inside, 100);
    ASSERT_GT(background, 100);
    // The mean over the sphere is sqrt(N) times tighter than any one pixel.
    EXPECT_NEAR(sum / inside, kAlbedo * kEnvironment, kSigmas * std::sqrt(sum_variance) / inside + 1e-6);
}

TEST(RenderFurnace, InsideADiffuseSphereAroundALightEveryBounceAddsAlbedoTimesTheLast) {
    // A light at the centre of a closed Lambertian sphere of albedo a and radius
    // R lights the wall uniformly, E = P / (4 pi R^2), so each bounce returns a
    // times the radiance of the one before: with max_bounces N the wall shows
    // L = (a / pi) E (1 + a + ... + a^(N-1)). The deep bounces (41 % of L for
    // a = 0.8, N = 8) are where Russian roulette acts, and the light is found
    // by both light sampling and BSDF rays, so this checks both are unbiased.
    constexpr double kAlbedo = 0.8, kRadius = 2.0, kPower = 100.0;
    constexpr int kBounces = 8;
    scene::Scene s = BaseScene(16, 16, 256, 0.5);
    s.render.max_bounces = kBounces;
    const int mat = AddMaterial(s, Type::Diffuse, glm::dvec3(kAlbedo));
    AddObject(s, AddMesh(s, SphereMesh(static_cast<float>(kRadius), 48, 96)), mat,
              StaticTrack({0, 0, 0}));
    // The camera looks down -Z from z = -0.5: the light at the centre is behind it.
    s.camera.track = StaticTrack({0.0, 0.0, -0.5});
    scene::Light light;
    light.type = scene::Light::Type::Sphere;
    light.position = glm::dvec3(0.0);
    light.radius = 0.02;
    light.power = kPower;
    s.lights.push_back(light);
    const RenderedFrame f = RenderScene(s);
    const double irradiance = kPower / (4.0 * kPi * kRadius * kRadius);
    const double expected =
        kAlbedo * kInvPi * irradiance * (1.0 - std::pow(kAlbedo, kBounces)) / (1.0 - kAlbedo);
    double sum = 0.0, sum_variance = 0.0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            sum += Red(f.image, x, y);
            sum_variance += RedVariance(f.image, x, y);
        }
    const double mean = sum / 256.0;
    // Noise: 5 standard errors of the mean. Model: the 48 x 96 polygon's faces
    // lie up to R (1 - cos(pi / 48)) = 0.2 % of R inside the sphere, so E on
    // them is up to 0.4 % higher, and the light hides ~(r / R)^2 / 4 of the
    // wall from itself: 0.5 % in all.
    EXPECT_NEAR(mean, expected, kSigmas * std::sqrt(sum_variance) / 256.0 + 0.005 * expected);
}

}  // namespace
}  // namespace smear::render
