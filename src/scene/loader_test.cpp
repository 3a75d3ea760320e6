#include "scene/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "anim/rotation.h"
#include "util/test_temp_dir.h"

namespace smear::scene {
namespace {
namespace fs = std::filesystem;

// Quaternions built here by hand; conversions in the loader go through a few
// trigonometric calls and a normalisation, so agreement to 1e-12 (some 5000
// ulps at unit scale) leaves room for any correct ordering of those steps.
constexpr double kQuatTolerance = 1e-12;

// q and -q are the same rotation.
void ExpectSameRotation(const anim::Quat& got, const std::array<double, 4>& wxyz,
                        const std::string& what) {
    const auto g = anim::ToWxyz(got);
    const double sign =
        (g[0] * wxyz[0] + g[1] * wxyz[1] + g[2] * wxyz[2] + g[3] * wxyz[3]) < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(sign * g[static_cast<size_t>(i)], wxyz[static_cast<size_t>(i)], kQuatTolerance)
            << what << " component " << i;
}

// A scratch folder holding meshes/tri.obj, the triangle the scenes below name.
test::TempDir SceneFolder() {
    test::TempDir dir("loader_test");
    dir.Write("meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    return dir;
}

const char* kFullScene = R"(format = 1
[render]
width = 320
height = 200
fps = 25
frames = [3, 9]
spp = 8
shutter = 0.25
shutter_position = "start"
shutter_curve = { table = [0, 1, 1, 0] }
rolling_shutter = 0.1
max_bounces = 2
seed = 99
output = "out/x.####.exr"

[camera]
fov_deg = 30
  [[camera.key]]
  frame = 0
  position = [0, 0, 5]
  look_at = [0, 0, 0]
  [[camera.key]]
  frame = 25
  position = [5, 0, 0]
  look_at = [0, 0, 0]

[[material]]
name = "red"
color = [0.8, 0.1, 0.1]
[[material]]
name = "lamp"
type = "emissive"
color = [1, 0.5, 0.25]
strength = 4
[[material]]
name = "glass"
type = "glass"
ior = 1.33

[[light]]
type = "sphere"
position = [1, 2, 3]
radius = 0.5
power = 800
[[light]]
type = "directional"
direction = [0, -2, 0]
angle_deg = 1
irradiance = 3
[[light]]
type = "environment"
color = [0.5, 0.6, 0.7]
intensity = 0.25

[[object]]
name = "child"
parent = "root"
mesh = "meshes/tri.obj"
position = [0, 0, -1]

[[object]]
name = "root"
mesh = "meshes/tri.obj"
material = "red"
path = "linear"
  [[object.key]]
  time = 0
  position = [1, 0, 0]
  rotation = { axis = [0, 1, 0], angle_deg = 90 }
  scale = 2
  [[object.key]]
  frame = 50
  position = [3, 0, 0]
  rotation = { euler_deg = [0, 90, 0] }
  scale = [1, 2, 3]

[[object]]
name = "flyer"
path = "centripetal"
timing = "arc-length"
speed = { type = "trapezoid", accelerate = 0.2, decelerate = 0.3 }
orientation = "follow-path"
up = [0, 0, 2]
bank_deg = 10
extrapolate = "cycle"
  [[object.key]]
  time = 0
  position = [0, 0, 0]
  [[object.key]]
  time = 1
  position = [1, 1, 0]
  [[object.key]]
  time = 2
  position = [2, 0, 0]
)";

TEST(LoadScene, ReadsEveryTableAndKey) {
    const test::TempDir dir = SceneFolder();
    const std::string path = dir.Write("full.toml", kFullScene);
    const Scene scene = LoadScene(path);
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front().ToString();
    EXPECT_EQ(scene.path, fs::path(path).lexically_normal().string());

    const RenderSettings& r = scene.render;
    EXPECT_EQ(r.width, 320);
    EXPECT_EQ(r.height, 200);
    EXPECT_EQ(r.fps, 25.0);
    EXPECT_EQ(r.first_frame, 3);
    EXPECT_EQ(r.last_frame, 9);
    EXPECT_EQ(r.spp, 8);
    EXPECT_EQ(r.shutter, 0.25);
    EXPECT_EQ(r.shutter_position, ShutterPosition::Start);
    EXPECT_EQ(r.shutter_curve, ShutterCurve::Table);
    EXPECT_EQ(r.shutter_table, (std::vector<double>{0, 1, 1, 0}));
    EXPECT_EQ(r.rolling_shutter, 0.1);
    EXPECT_EQ(r.max_bounces, 2);
    EXPECT_EQ(r.seed, 99u);
    EXPECT_EQ(r.output, "out/x.####.exr");
    EXPECT_EQ(r.loc.line, 2);

    EXPECT_NEAR(scene.camera.fov_y, M_PI / 6.0, 1e-15);  // one multiplication by pi/180
    ASSERT_EQ(scene.camera.track.keys().size(), 2u);
    EXPECT_EQ(scene.camera.track.keys()[1].time, 1.0);  // frame 25 at 25 fps
    // Looking from +Z at the origin is the identity; from +X it is +90 degrees about Y.
    ExpectSameRotation(scene.camera.track.keys()[0].rotation, {1, 0, 0, 0}, "camera key 1");
    ExpectSameRotation(scene.camera.track.keys()[1].rotation,
                       {std::sqrt(0.5), 0, std::sqrt(0.5), 0}, "camera key 2");

    ASSERT_EQ(scene.materials.size(), 3u);
    EXPECT_EQ(scene.materials[0].type, Material::Type::Diffuse);
    EXPECT_EQ(scene.materials[0].color, glm::dvec3(0.8, 0.1, 0.1));
    EXPECT_EQ(scene.materials[1].type, Material::Type::Emissive);
    EXPECT_EQ(scene.materials[1].emission, glm::dvec3(4, 2, 1));
    EXPECT_EQ(scene.materials[2].type, Material::Type::Glass);
    EXPECT_EQ(scene.materials[2].ior, 1.33);

    ASSERT_EQ(scene.lights.size(), 3u);
    EXPECT_EQ(scene.lights[0].type, Light::Type::Sphere);
    EXPECT_EQ(scene.lights[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(scene.lights[0].radius, 0.5);
    EXPECT_EQ(scene.lights[0].power, 800.0);
    EXPECT_EQ(scene.lights[1].type, Light::Type::Directional);
    EXPECT_EQ(scene.lights[1].direction, glm::dvec3(0, -1, 0));
    EXPECT_NEAR(scene.lights[1].angle, M_PI / 180.0, 1e-17);  // one multiplication
    EXPECT_EQ(scene.lights[1].irradiance, 3.0);
    EXPECT_EQ(scene.lights[2].type, Light::Type::Environment);
    EXPECT_EQ(scene.lights[2].intensity, 0.25);

    // Parents first: "root" moves ahead of "child", "flyer" keeps its place.
    ASSERT_EQ(scene.objects.size(), 3u);
    EXPECT_EQ(scene.objects[0].name, "root");
    EXPECT_EQ(scene.objects[1].name, "child");
    EXPECT_EQ(scene.objects[2].name, "flyer");
    EXPECT_EQ(scene.objects[1].parent, 0);
    EXPECT_EQ(scene.objects[0].parent, -1);
    EXPECT_EQ(scene.objects[0].material, 0);
    EXPECT_EQ(scene.objects[1].material, -1);
    EXPECT_EQ(scene.objects[2].mesh, -1);
    // Both objects name the same file: one mesh.
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.objects[0].mesh, 0);
    EXPECT_EQ(scene.objects[1].mesh, 0);
    EXPECT_EQ(scene.meshes[0].TriangleCount(), 1u);

    const anim::Track& root = scene.objects[0].track;
    ASSERT_EQ(root.keys().size(), 2u);
    EXPECT_EQ(root.settings().path, anim::PathKind::Linear);
    EXPECT_EQ(root.keys()[1].time, 2.0);  // frame 50 at 25 fps
    EXPECT_EQ(root.keys()[0].scale, glm::dvec3(2.0));
    EXPECT_EQ(root.keys()[1].scale, glm::dvec3(1, 2, 3));
    ExpectSameRotation(root.keys()[0].rotation, {std::sqrt(0.5), 0, std::sqrt(0.5), 0},
                       "axis-angle");
    ExpectSameRotation(root.keys()[1].rotation, {std::sqrt(0.5), 0, std::sqrt(0.5), 0}, "euler");

    const anim::TrackSettings& flyer = scene.objects[2].track.settings();
    EXPECT_EQ(flyer.path, anim::PathKind::Centripetal);
    EXPECT_EQ(flyer.timing, anim::TimingMode::ArcLength);
    EXPECT_EQ(flyer.speed.kind, anim::SpeedKind::Trapezoid);
    EXPECT_EQ(flyer.speed.accelerate_fraction, 0.2);
    EXPECT_EQ(flyer.speed.decelerate_fraction, 0.3);
    EXPECT_EQ(flyer.orientation, anim::OrientationMode::FollowPath);
    EXPECT_EQ(flyer.up, glm::dvec3(0, 0, 1));
    EXPECT_NEAR(flyer.bank, M_PI / 18.0, 1e-16);  // one multiplication
    EXPECT_EQ(flyer.extrapolation, anim::Extrapolation::Cycle);
}

TEST(LoadScene, EveryRotationFormGivesTheSameRotation) {
    // Each is 120 degrees about (1, 1, 1)/sqrt(3), which cycles the axes
    // x -> y -> z -> x: q = (cos 60, sin 60 / sqrt 3 * (1, 1, 1)) = (0.5, 0.5, 0.5, 0.5).
    struct Case {
        const char* rotation;
    };
    const Case cases[] = {
        {"{ axis = [1, 1, 1], angle_deg = 120 }"},
        {"{ axis = [2, 2, 2], angle_deg = -240 }"},
        {"{ quat_wxyz = [1, 1, 1, 1] }"},  // normalised by the loader
        {"{ quat_wxyz = [-0.5, -0.5, -0.5, -0.5] }"},
        // Columns are the images of x, y, z: x -> y, y -> z, z -> x.
        {"{ matrix = [[0, 0, 1], [1, 0, 0], [0, 1, 0]] }"},
        // Extrinsic XYZ (R = Rz Ry Rx) of (90, 0, 90) and intrinsic ZYX of the same angles.
        {"{ euler_deg = [90, 0, 90], order = \"XYZ\" }"},
        {"{ euler_deg = [90, 0, 90], order = \"zyx\", convention = \"intrinsic\" }"},
    };
    for (const Case& c : cases) {
        const std::string text =
            std::string("[camera]\n[[object]]\nname = \"o\"\nrotation = ") + c.rotation + "\n";
        const Scene scene = LoadSceneFromString(text, "rot.toml");
        ASSERT_EQ(scene.objects.size(), 1u);
        ASSERT_EQ(scene.objects[0].track.keys().size(), 1u);
        ExpectSameRotation(scene.objects[0].track.keys()[0].rotation, {0.5, 0.5, 0.5, 0.5},
                           c.rotation);
    }
}

TEST(LoadScene, KeysThatLeaveAChannelOutKeepThePreviousKeys) {
    const char* text = R"([camera]
[[object]]
name = "o"
  [[object.key]]
  time = 0
  position = [2, 0, 0]
  rotation = { axis = [0, 1, 0], angle_deg = 90 }
  scale = 3
  [[object.key]]
  time = 1
  rotation = { axis = [0, 1, 0], angle_deg = 180 }
  [[object.key]]
  time = 2
  position = [4, 0, 0]
)";
    const Scene scene = LoadSceneFromString(text, "carry.toml");
    const auto& keys = scene.objects.at(0).track.keys();
    ASSERT_EQ(keys.size(), 3u);
    const double h = std::sqrt(0.5);  // cos and sin of 45 degrees: half of the 90-degree turn
    struct Want {
        glm::dvec3 position;
        std::array<double, 4> rotation;
        double scale;
    };
    const Want want[] = {{{2, 0, 0}, {h, 0, h, 0}, 3},
                         {{2, 0, 0}, {0, 0, 1, 0}, 3},   // position and scale carried
                         {{4, 0, 0}, {0, 0, 1, 0}, 3}};  // rotation and scale carried
    for (size_t i = 0; i < keys.size(); ++i) {
        EXPECT_EQ(keys[i].position, want[i].position) << "key " << i + 1;
        ExpectSameRotation(keys[i].rotation, want[i].rotation, "key " + std::to_string(i + 1));
        EXPECT_EQ(keys[i].scale, glm::dvec3(want[i].scale)) << "key " << i + 1;
    }
}

TEST(LoadScene, LookAtBuildsACameraLookingDownMinusZ) {
    // Property: for random eyes and targets, the camera's -Z points at the
    // target and its +X is horizontal (perpendicular to up).
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    for (int i = 0; i < 200; ++i) {
        const glm::dvec3 eye(u(rng), u(rng), u(rng)), target(u(rng), u(rng), u(rng));
        const anim::Quat q = LookAtRotation(eye, target, {0, 1, 0});
        const glm::dvec3 forward = anim::Rotate(q, {0, 0, -1});
        const glm::dvec3 right = anim::Rotate(q, {1, 0, 0});
        const glm::dvec3 want = glm::normalize(target - eye);
        // Rotations of unit vectors by a unit quaternion: a few ulps each.
        EXPECT_NEAR(glm::length(forward - want), 0.0, 1e-12);
        EXPECT_NEAR(right.y, 0.0, 1e-12);
        EXPECT_GT(anim::Rotate(q, {0, 1, 0}).y, 0.0);  // not upside down
    }
    EXPECT_THROW(LookAtRotation({0, 0, 0}, {0, 5, 0}, {0, 1, 0}), std::invalid_argument);
    EXPECT_THROW(LookAtRotation({1, 1, 1}, {1, 1, 1}, {0, 1, 0}), std::invalid_argument);
}

TEST(LoadScene, WorldTransformsComposeThroughParents) {
    const test::TempDir dir = SceneFolder();
    const Scene scene = LoadScene(dir.Write("full.toml", kFullScene));
    // At t = 0 root is at (1, 0, 0), turned +90 degrees about Y, scale 2; the
    // child sits at (0, 0, -1) in root's frame: world = (1, 0, 0) + 2 * Ry(90) (0, 0, -1)
    // = (1, 0, 0) + 2 * (-1, 0, 0) = (-1, 0, 0).
    const anim::Transform world = scene.WorldTransform(1, 0.0);
    EXPECT_NEAR(world.translation.x, -1.0, 1e-12);  // one quaternion rotation, a few ulps
    EXPECT_NEAR(world.translation.y, 0.0, 1e-12);
    EXPECT_NEAR(world.translation.z, 0.0, 1e-12);
    ExpectSameRotation(world.rotation, {std::sqrt(0.5), 0, std::sqrt(0.5), 0},
                       "child world rotation");
}

TEST(LoadScene, CollectsEveryErrorInFileOrder) {
    const char* text = R"([render]
spp = -1
fps = 0
[camera]
fov_deg = 400
[[object]]
name = "a"
mesh = "missing.obj"
)";
    try {
        (void)LoadSceneFromString(text, "many.toml");
        FAIL() << "expected errors";
    } catch (const DiagnosticError& e) {
        ASSERT_EQ(e.diagnostics().size(), 4u) << e.what();
        EXPECT_EQ(e.diagnostics()[0].loc.line, 2);
        EXPECT_EQ(e.diagnostics()[1].loc.line, 3);
        EXPECT_EQ(e.diagnostics()[2].loc.line, 5);
        EXPECT_EQ(e.diagnostics()[3].loc.line, 8);
    }
}

TEST(LoadScene, ObjWarningsAreKeptAndMeshesCanBeSkipped) {
    const test::TempDir dir = SceneFolder();
    dir.Write("meshes/partial.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n");
    const std::string path =
        dir.Write("w.toml", "[camera]\n[[object]]\nname = \"p\"\nmesh = \"meshes/partial.obj\"\n");
    const Scene scene = LoadScene(path);
    ASSERT_EQ(scene.warnings.size(), 1u);
    EXPECT_NE(scene.warnings[0].loc.file.find("partial.obj"), std::string::npos);
    EXPECT_EQ(scene.meshes.size(), 1u);
    const Scene animation_only = LoadScene(path, LoadOptions{.load_meshes = false, .limits = {}});
    EXPECT_TRUE(animation_only.meshes.empty());
    EXPECT_EQ(animation_only.objects[0].mesh, -1);
}

TEST(LoadScene, UnreadableFileIsADiagnostic) {
    try {
        (void)LoadScene("/nonexistent/scene.toml");
        FAIL();
    } catch (const DiagnosticError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u);
        EXPECT_EQ(e.diagnostics()[0].ToString(),
                  "/nonexistent/scene.toml: error: cannot open the scene file");
    }
}

}  // namespace
}  // namespace smear::scene
