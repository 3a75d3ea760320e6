// The renderer's own contracts: eye-light shading, the progress and stop
// hooks, and CameraRays() as the exact list of camera rays a render traces
// (through the tabulated camera motion).

#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "anim/rotation.h"
#include "render/shutter.h"

namespace smear::render {
namespace {

anim::TrackKey Key(double time, glm::dvec3 position,
                   anim::Quat rotation = anim::Quat(1.0, 0.0, 0.0, 0.0)) {
    anim::TrackKey k;
    k.time = time;
    k.position = position;
    k.rotation = rotation;
    return k;
}

anim::Track TrackOf(std::vector<anim::TrackKey> keys,
                    anim::PathKind path = anim::PathKind::Linear) {
    anim::TrackSettings settings;
    settings.path = path;
    return anim::Track(std::move(keys), settings);
}

// Frame 0 at 1 fps, shutter open the whole frame ([-0.5, 0.5] s); camera at
// the origin looking down -Z with tan(fov / 2) = 0.1.
scene::Scene BaseScene(int width, int height, int spp) {
    scene::Scene s;
    s.render.width = width;
    s.render.height = height;
    s.render.spp = spp;
    s.render.fps = 1.0;
    s.render.shutter = 1.0;
    s.render.first_frame = s.render.last_frame = 0;
    s.render.max_bounces = 0;
    s.camera.fov_y = 2.0 * std::atan(0.1);
    s.camera.track = TrackOf({Key(0.0, {0, 0, 0})});
    return s;
}

// The quad [x0, x1] x [-10, 10] at z = -5, facing +Z, diffuse albedo 0.5.
void AddQuad(scene::Scene& s, float x0, float x1) {
    scene::Mesh m;
    m.positions = {{x0, -10, -5}, {x1, -10, -5}, {x1, 10, -5}, {x0, 10, -5}};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.bounds_lower = {x0, -10, -5};
    m.bounds_upper = {x1, 10, -5};
    s.meshes.push_back(m);
    scene::Material diffuse;
    diffuse.color = glm::dvec3(0.5);
    s.materials.push_back(diffuse);
    scene::Object o;
    o.name = "quad";
    o.mesh = static_cast<int>(s.meshes.size()) - 1;
    o.material = static_cast<int>(s.materials.size()) - 1;
    o.track = TrackOf({Key(0.0, {0, 0, 0})});
    s.objects.push_back(o);
}

TEST(EyeLight, IsAlbedoTimesTheCosineToTheCameraAndBlackOnMisses) {
    // The quad covers x < 0.2 at z = -5: the image's left half and a bit.
    scene::Scene s = BaseScene(16, 8, 16);
    AddQuad(s, -10.0f, 0.2f);
    const Renderer renderer(s);
    RenderOptions options;
    options.frame = 0;
    options.shading = Shading::EyeLight;
    const RenderedFrame f = renderer.Render(options);
    EXPECT_EQ(f.stats.rays, static_cast<uint64_t>(16 * 8 * (16 + 1)));  // samples plus centre rays
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            const size_t p = static_cast<size_t>(y * 16 + x);
            const double cx = (2.0 * (x + 0.5) / 16 - 1.0) * 0.1 * 2.0,
                         cy = (1.0 - 2.0 * (y + 0.5) / 8) * 0.1;
            // A pixel is 0.025 wide in tan units: half of it either side of cx.
            const bool on_quad = 5.0 * (cx + 0.0125) < 0.2;  // the whole pixel is left of the edge
            const bool off_quad = 5.0 * (cx - 0.0125) > 0.2;
            if (on_quad) {
                // cos = |d.z| for d = normalize(x, y, -1). Across a pixel the cosine
                // changes linearly by up to |x| 0.0125 = 2.5e-3 each side, which the
                // stratified samples average to within ~1/16 of it (3e-4), plus the
                // curvature 0.0125^2 / 2 = 8e-5: 1e-3 bounds both.
                const double cosine = 1.0 / std::sqrt(1.0 + cx * cx + cy * cy);
                EXPECT_NEAR(f.image.color[3 * p], 0.5 * cosine, 1e-3) << x << "," << y;
                EXPECT_FLOAT_EQ(f.image.albedo[3 * p], 0.5f);
                EXPECT_FLOAT_EQ(f.image.alpha[p], 1.0f);
                EXPECT_NEAR(f.image.normal[3 * p + 2], 1.0, 1e-6);
            } else if (off_quad) {
                EXPECT_EQ(f.image.color[3 * p], 0.0f) << x << "," << y;
                EXPECT_EQ(f.image.alpha[p], 0.0f);
            }
        }
}

TEST(RenderHooks, EveryTileReportsItsRaysAndAStopEndsTheRender) {
    scene::Scene s = BaseScene(40, 24, 2);
    AddQuad(s, -10.0f, 10.0f);
    const Renderer renderer(s);
    RenderOptions options;
    options.frame = 0;
    options.threads = 1;  // tiles in index order, so the stop below is exact
    std::atomic<int> tiles{0};
    std::atomic<uint64_t> rays{0};
    options.on_tile_done = [&](uint64_t r) {
        ++tiles;
        rays += r;
    };
    const RenderedFrame f = renderer.Render(options);
    EXPECT_EQ(tiles.load(), TileCount(40, 24, options.tile_size));  // 3 x 2 tiles of 16
    EXPECT_EQ(TileCount(40, 24, 16), 6);
    EXPECT_EQ(rays.load(), f.stats.rays);

    tiles = 0;
    options.should_stop = [&] { return tiles.load() >= 3; };
    EXPECT_THROW(renderer.Render(options), RenderInterrupted);
    EXPECT_EQ(tiles.load(), 3);  // polled before each tile: the fourth never starts
}

TEST(CameraRays, AreTheRaysOfTheMovingCameraAtEachSampleTime) {
    // A camera that dollies on a curved path and turns 60 degrees within the
    // frame's one-second shutter: the tabulated motion must still give the
    // track's rays to float precision. A rolling shutter puts each row's
    // centre ray at its own instant, between the table's steps.
    scene::Scene s = BaseScene(24, 16, 4);
    s.render.rolling_shutter = 0.37;
    s.camera.track = TrackOf({Key(-0.5, {0, 0, 0}, anim::QuatFromAxisAngle({0, 1, 0}, 0.0)),
                              Key(0.0, {1, 0.5, -1}, anim::QuatFromAxisAngle({0, 1, 0}, 0.5)),
                              Key(0.5, {2, 0, -3}, anim::QuatFromAxisAngle({0.3, 1, 0}, 1.05))},
                             anim::PathKind::Centripetal);
    AddQuad(s, -10.0f, 10.0f);
    RenderOptions options;
    options.frame = 0;
    const std::vector<CameraRaySample> rays = CameraRays(s, options);
    ASSERT_EQ(rays.size(), static_cast<size_t>(24 * 16 * (4 + 1)));

    // An eye-light render traces exactly as many.
    options.shading = Shading::EyeLight;
    EXPECT_EQ(Renderer(s).Render(options).stats.rays, rays.size());

    // Each tile lists its samples, then its centre rays: the pixel centre at
    // the centre of its row's exposure. Compare those with the track
    // evaluated exactly at that instant.
    const CameraModel camera(s.camera, 24, 16);
    const ShutterSampler shutter(s.render);
    size_t index = 0;
    for (int t = 0; t < TileCount(24, 16, 16); ++t) {
        const int x0 = (t % 2) * 16, y0 = (t / 2) * 16;
        const int x1 = std::min(x0 + 16, 24), y1 = std::min(y0 + 16, 16);
        index += static_cast<size_t>((x1 - x0) * (y1 - y0) * 4);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x, ++index) {
                const CameraRaySample& r = rays[index];
                const double fraction = shutter.RowStart(y, 16) + 0.5 * (1.0 - 0.37);
                EXPECT_FLOAT_EQ(r.time, static_cast<float>(fraction));
                const Ray exact = camera.GenerateRay(glm::dvec2(x + 0.5, y + 0.5), -0.5 + fraction);
                // Float storage rounds each component by 6e-8 relative; the table adds < 2e-8 rad.
                EXPECT_LT(glm::length(glm::dvec3(r.direction) - exact.direction), 2e-7)
                    << x << "," << y;
                EXPECT_LT(glm::length(glm::dvec3(r.origin) - exact.origin),
                          1e-6 * (1.0 + glm::length(exact.origin)));
            }
    }
}

}  // namespace
}  // namespace smear::render
