// The smear binary on an imported glTF file: `smear sample --object` takes the
// glTF node's name (world and --local), `--object camera` samples the glTF
// camera, and `smear validate` summarises the channels. Expected values are
// worked out by hand from the keys below.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../../tests/scene/cli_support.h"
#include "gltf/test_support.h"

namespace smear::gltf {
namespace {

using testing::GltfBuilder;
using testing::json;

// "Body" slides from x = 0 to x = 2 over a second (LINEAR); its child "Arm"
// sits 1 above it and steps to 3 above at t = 0.5; "Cam" sits 5 in front.
void WriteFiles(const test::TempDir& dir) {
    GltfBuilder b;
    b.doc()["cameras"] = {
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}}}}};
    const int arm = b.AddNode({{"name", "Arm"}, {"translation", {0, 1, 0}}}, false);
    const int body = b.AddNode({{"name", "Body"}, {"children", {arm}}});
    b.AddNode({{"name", "Cam"}, {"camera", 0}, {"translation", {0, 0, 5}}});
    b.AddChannel(0, body, "translation", {0.0f, 1.0f}, b.AddFloats({0, 0, 0, 2, 0, 0}, "VEC3"),
                 "LINEAR");
    b.AddChannel(0, arm, "translation", {0.0f, 0.5f}, b.AddFloats({0, 1, 0, 0, 3, 0}, "VEC3"),
                 "STEP");
    testing::WriteBytes(dir.path() / "shot.glb", b.Glb());
    dir.Write("scene.toml", "[render]\nfps = 10\n[[import]]\ngltf = \"shot.glb\"\n");
}

std::vector<double> Translation(const std::string& json_text, size_t sample) {
    return json::parse(json_text)[sample]["translation"].get<std::vector<double>>();
}

TEST(GltfCli, SampleTakesTheNodeName) {
    test::TempDir dir("gltf_cli");
    WriteFiles(dir);
    const std::string scene = test::Quote((dir.path() / "scene.toml").string());
    const test::RunResult world =
        test::RunSmear("sample " + scene + " --object Arm --time 0.25 --time 0.75", dir);
    ASSERT_EQ(world.exit_code, 0) << world.err;
    EXPECT_EQ(Translation(world.out, 0), (std::vector<double>{0.5, 1, 0}));
    EXPECT_EQ(Translation(world.out, 1), (std::vector<double>{1.5, 3, 0}));
    const test::RunResult local =
        test::RunSmear("sample " + scene + " --object Arm --local --frame 5", dir);
    ASSERT_EQ(local.exit_code, 0) << local.err;
    EXPECT_EQ(Translation(local.out, 0), (std::vector<double>{0, 3, 0}));  // frame 5 = 0.5 s
    const test::RunResult camera =
        test::RunSmear("sample " + scene + " --object camera --time 0", dir);
    ASSERT_EQ(camera.exit_code, 0) << camera.err;
    EXPECT_EQ(Translation(camera.out, 0), (std::vector<double>{0, 0, 5}));
    const test::RunResult missing =
        test::RunSmear("sample " + scene + " --object Armm --time 0", dir);
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.err.find("did you mean \"Arm\""), std::string::npos) << missing.err;
}

TEST(GltfCli, ValidateSummarisesTheChannels) {
    test::TempDir dir("gltf_cli");
    WriteFiles(dir);
    const test::RunResult r =
        test::RunSmear("validate " + test::Quote((dir.path() / "scene.toml").string()), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("frames 0..10 at 10 fps"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("camera: fov 34.38 deg, glTF camera node, static"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("object \"Arm\": no mesh (a transform for its children), glTF "
                         "translation step (2 keys), t 0..0.5 s, parent \"Body\""),
              std::string::npos)
        << r.out;
}

}  // namespace
}  // namespace smear::gltf
