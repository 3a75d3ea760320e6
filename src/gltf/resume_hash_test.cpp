// `smear render --resume` trusts a frame only when it carries the hash of the
// render's inputs: for an imported scene that must cover the glTF file, whose
// animation the scene file does not contain.

#include <gtest/gtest.h>

#include "gltf/test_support.h"
#include "render/renderer.h"
#include "scene/loader.h"

namespace smear::gltf {
namespace {

using testing::GltfBuilder;

std::string HashWithTranslationEnd(const test::TempDir& dir, float x) {
    GltfBuilder b;
    const int node = b.AddNode({{"name", "n"}});
    b.AddChannel(0, node, "translation", {0.0f, 1.0f}, b.AddFloats({0, 0, 0, x, 0, 0}, "VEC3"),
                 "LINEAR");
    testing::WriteBytes(dir / "shot.glb", b.Glb());
    const scene::Scene scene = scene::LoadScene((dir / "scene.toml").string());
    return render::SceneSettingsHash(scene, render::RenderOptions{}, render::ExrOptions{});
}

TEST(ResumeHash, ChangesWhenOnlyTheGltfFileChanges) {
    const test::TempDir dir("gltf_resume_hash");
    testing::WriteText(dir / "scene.toml",
                       "[camera]\nposition = [0, 0, 5]\n[[import]]\ngltf = \"shot.glb\"\n");
    const std::string a = HashWithTranslationEnd(dir, 1.0f);
    EXPECT_EQ(HashWithTranslationEnd(dir, 1.0f), a);  // same inputs, same hash
    EXPECT_NE(HashWithTranslationEnd(dir, 2.0f), a);  // the scene file is unchanged
}

}  // namespace
}  // namespace smear::gltf
