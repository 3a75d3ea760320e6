// FrameGeometry's hits: the geometric normal's convention (it comes from
// Embree's Ng) and the 16-ray packet path against one ray at a time.

#include "render/embree_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "anim/rotation.h"

namespace smear::render {
namespace {

scene::Mesh Triangle() {
    scene::Mesh m;
    // Counter-clockwise seen from +Z: (v1 - v0) x (v2 - v0) = +Z.
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    m.bounds_lower = {0, 0, 0};
    m.bounds_upper = {1, 1, 0};
    return m;
}

scene::Mesh Sphere(int stacks, int slices) {
    scene::Mesh m;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const double theta = M_PI * i / stacks, phi = 2.0 * M_PI * j / slices;
            m.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                                     std::sin(theta) * std::sin(phi));
        }
    const auto at = [slices](int i, int j) {
        return static_cast<uint32_t>(i * slices + (j % slices));
    };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            if (i > 0) m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
            if (i + 1 < stacks)
                m.indices.insert(m.indices.end(), {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
        }
    m.bounds_lower = {-1, -1, -1};
    m.bounds_upper = {1, 1, 1};
    return m;
}

anim::Track Moving(glm::dvec3 from, glm::dvec3 to, anim::Quat r0, anim::Quat r1,
                   double scale = 1.0) {
    anim::TrackKey a, b;
    a.time = 0.0;
    a.position = from;
    a.rotation = r0;
    a.scale = glm::dvec3(scale);
    b.time = 1.0;
    b.position = to;
    b.rotation = r1;
    b.scale = glm::dvec3(scale);
    anim::TrackSettings settings;
    settings.path = anim::PathKind::Linear;
    return anim::Track({a, b}, settings);
}

struct World {
    scene::Scene scene;
    std::unique_ptr<MeshLibrary> meshes;
    std::unique_ptr<CameraModel> camera;
    std::unique_ptr<FrameGeometry> geometry;

    void Build() {
        scene.render.width = 64;
        scene.render.height = 64;
        scene.render.fps = 1.0;
        meshes = std::make_unique<MeshLibrary>(SharedDevice(), scene.meshes);
        camera = std::make_unique<CameraModel>(scene.camera, 64, 64);
        geometry =
            std::make_unique<FrameGeometry>(SharedDevice(), scene, *meshes, *camera,
                                            scene::ShutterInterval{0.0, 1.0}, MotionSettings{0.01});
    }
    void Add(int mesh, anim::Track track) {
        scene::Object o;
        o.name = "o" + std::to_string(scene.objects.size());
        o.mesh = mesh;
        o.track = std::move(track);
        scene.objects.push_back(std::move(o));
    }
};

TEST(FrameGeometry, GeometricNormalIsTheWindingNormalCarriedByTheMotion) {
    World w;
    w.scene.meshes = {Triangle()};
    const anim::Quat identity(1.0, 0.0, 0.0, 0.0);
    // One static, one turning a quarter turn about Y over the shutter (its
    // normal +Z swings towards +X).
    w.Add(0, Moving({0, 0, 0}, {0, 0, 0}, identity, identity));
    w.Add(0, Moving({5, 0, 0}, {5, 0, 0}, identity, anim::QuatFromAxisAngle({0, 1, 0}, M_PI / 2)));
    w.Build();

    struct Case {
        glm::dvec3 origin, direction;
        double time;
        int object;
        glm::dvec3 normal;
    };
    const double s = std::sqrt(0.5);
    const std::vector<Case> cases = {
        {{0.2, 0.2, 3}, {0, 0, -1}, 0.0, 0, {0, 0, 1}},  // from the front
        {{0.2, 0.2, -3}, {0, 0, 1}, 1.0, 0, {0, 0, 1}},  // from behind: still the winding normal
        {{5.1, 0.2, 3}, {0, 0, -1}, 0.0, 1, {0, 0, 1}},  // the turning one before it turns
        // Halfway, turned 45 degrees about Y: +Z goes to (sin 45, 0, cos 45).
        {{5.0 + 0.2 * s + 3 * s, 0.2, -0.2 * s + 3 * s}, {-s, 0, -s}, 0.5, 1, {s, 0, s}},
    };
    for (const Case& c : cases) {
        const auto hit = w.geometry->Intersect(Ray{c.origin, c.direction}, INFINITY, c.time);
        ASSERT_TRUE(hit) << "case object " << c.object << " time " << c.time;
        EXPECT_EQ(hit->object, c.object);
        // Float geometry and Embree's float interpolation of the turn: 1e-6.
        EXPECT_NEAR(hit->geometric_normal.x, c.normal.x, 1e-6);
        EXPECT_NEAR(hit->geometric_normal.y, c.normal.y, 1e-6);
        EXPECT_NEAR(hit->geometric_normal.z, c.normal.z, 1e-6);
    }
}

TEST(FrameGeometry, PacketsOfSixteenFindWhatSingleRaysFind) {
    World w;
    w.scene.meshes = {Sphere(24, 48)};
    const anim::Quat identity(1.0, 0.0, 0.0, 0.0);
    w.Add(0, Moving({-1, 0, -6}, {1, 0, -6}, identity, anim::QuatFromAxisAngle({0, 1, 0}, 2.0)));
    w.Add(0, Moving({0, -1.5, -9}, {0, -1.5, -9}, identity, identity, 1.5));
    w.Build();

    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-0.45, 0.45), t(0.0, 1.0);
    int hits = 0;
    for (int packet = 0; packet < 64; ++packet) {
        const int count = 1 + packet % 16;  // every packet fill, 1 to 16
        Ray rays[16];
        double times[16];
        for (int k = 0; k < count; ++k) {
            rays[k] = Ray{{0, 0, 0}, glm::normalize(glm::dvec3(u(rng), u(rng), -1.0))};
            times[k] = t(rng);
        }
        std::optional<SurfaceHit> packed[16];
        w.geometry->Intersect16(rays, times, count, packed);
        for (int k = 0; k < count; ++k) {
            const auto single = w.geometry->Intersect(rays[k], INFINITY, times[k]);
            ASSERT_EQ(single.has_value(), packed[k].has_value())
                << "packet " << packet << " ray " << k;
            if (!single) continue;
            ++hits;
            EXPECT_EQ(single->object, packed[k]->object);
            EXPECT_EQ(single->primitive, packed[k]->primitive);
            // Embree's packet and single-ray kernels run the same float
            // arithmetic; allow a few float ulps of the ~6 unit distance.
            EXPECT_NEAR(single->distance, packed[k]->distance, 1e-5);
            EXPECT_NEAR(glm::length(single->geometric_normal - packed[k]->geometric_normal), 0.0,
                        1e-6);
        }
    }
    EXPECT_GT(hits, 100);  // the rays mostly hit the spheres: the comparison means something
}

}  // namespace
}  // namespace smear::render
