// What a glTF file brings into a scene besides its animation: meshes (every
// index type and topology, normalised attributes), materials, cameras, lights,
// node names, and the [[import]] table's overrides in the scene loader.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>

#include "gltf/importer.h"
#include "gltf/test_support.h"
#include "scene/loader.h"

namespace smear::gltf {
namespace {

using testing::Container;
using testing::GltfBuilder;
using testing::json;
using testing::Load;

// Quantities here pass through float32 (positions, factors) or are computed
// in double from such values; 1e-6 is a few float ulps at magnitudes near 1.
constexpr double kFloatTolerance = 1e-6;

bool HasWarning(const Import& i, const std::string& text) {
    for (const Diagnostic& d : i.warnings)
        if (d.message.find(text) != std::string::npos) return true;
    return false;
}

std::string AllWarnings(const Import& i) {
    std::string text;
    for (const Diagnostic& d : i.warnings) text += d.ToString() + "\n";
    return text;
}

// ---------------------------------------------------------------------------
// Meshes.

struct IndexCase {
    const char* name;
    int component_type;  // 0: no indices accessor
};

class IndexTypeTest : public ::testing::TestWithParam<IndexCase> {};

TEST_P(IndexTypeTest, QuadWithNormalsAndUvs) {
    const int type = GetParam().component_type;
    // Indexed: four corners shared by two triangles. Not indexed: six vertices.
    const std::vector<float> positions =
        type ? std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}
             : std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
    const size_t vertices = positions.size() / 3;
    std::vector<float> normals, uvs;
    for (size_t v = 0; v < vertices; ++v) {
        normals.insert(normals.end(), {0, 0, 1});
        uvs.insert(uvs.end(), {positions[3 * v], positions[3 * v + 1]});
    }
    GltfBuilder b;
    json primitive = {{"attributes",
                       {{"POSITION", b.AddFloats(positions, "VEC3")},
                        {"NORMAL", b.AddFloats(normals, "VEC3")},
                        {"TEXCOORD_0", b.AddFloats(uvs, "VEC2")}}}};
    const std::vector<uint32_t> corners = {0, 1, 2, 0, 2, 3};
    if (type == testing::kUByte)
        primitive["indices"] =
            b.AddAccessor(std::vector<uint8_t>(corners.begin(), corners.end()), type, "SCALAR");
    else if (type == testing::kUShort)
        primitive["indices"] =
            b.AddAccessor(std::vector<uint16_t>(corners.begin(), corners.end()), type, "SCALAR");
    else if (type == testing::kUInt)
        primitive["indices"] = b.AddAccessor(corners, type, "SCALAR");
    b.doc()["meshes"] = {{{"primitives", {primitive}}}};
    b.AddNode({{"name", "quad"}, {"mesh", 0}});
    const Import i = Load(b, Container::Glb);
    ASSERT_EQ(i.meshes.size(), 1u);
    const scene::Mesh& m = i.meshes[0];
    EXPECT_EQ(i.objects[0].mesh, 0);
    EXPECT_EQ(m.TriangleCount(), 2u);
    const std::vector<uint32_t> sequential = {0, 1, 2, 3, 4, 5};
    EXPECT_EQ(m.indices, type ? corners : sequential);
    ASSERT_EQ(m.positions.size(), vertices);
    ASSERT_EQ(m.normals.size(), vertices);
    ASSERT_EQ(m.uvs.size(), vertices);
    for (size_t v = 0; v < vertices; ++v) {
        EXPECT_EQ(m.positions[v],
                  glm::vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]));
        EXPECT_EQ(m.normals[v], glm::vec3(0, 0, 1));
        EXPECT_EQ(m.uvs[v], glm::vec2(uvs[2 * v], uvs[2 * v + 1]));
    }
    EXPECT_EQ(m.triangle_materials, (std::vector<int>{0, 0}));
    EXPECT_EQ(m.bounds_lower, glm::vec3(0, 0, 0));
    EXPECT_EQ(m.bounds_upper, glm::vec3(1, 1, 0));
}

INSTANTIATE_TEST_SUITE_P(EveryIndexType, IndexTypeTest,
                         ::testing::Values(IndexCase{"none", 0},
                                           IndexCase{"unsigned_byte", testing::kUByte},
                                           IndexCase{"unsigned_short", testing::kUShort},
                                           IndexCase{"unsigned_int", testing::kUInt}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Meshes, StripsAndFansBecomeTriangleListsKeepingTheWinding) {
    struct Row {
        int mode;
        std::vector<uint32_t> triangles;  // §3.7.2.1
    };
    const Row rows[] = {
        {4, {0, 1, 2}},           // TRIANGLES (4 vertices: the 4th is left over, with a warning)
        {5, {0, 1, 2, 2, 1, 3}},  // TRIANGLE_STRIP: odd triangles swap their first two
        {6, {1, 2, 0, 2, 3, 0}},  // TRIANGLE_FAN: around vertex 0
    };
    for (const Row& row : rows) {
        GltfBuilder b;
        const int mesh = b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
        b.doc()["meshes"][mesh]["primitives"][0]["mode"] = row.mode;
        b.AddNode({{"mesh", mesh}});
        const Import i = Load(b, Container::Gltf);
        EXPECT_EQ(i.meshes[0].indices, row.triangles) << "mode " << row.mode;
        EXPECT_EQ(HasWarning(i, "not a multiple of 3"), row.mode == 4) << AllWarnings(i);
    }
}

TEST(Meshes, PointsAndLinesAreSkippedWithAWarning) {
    GltfBuilder b;
    const int mesh = b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
    json lines = b.doc()["meshes"][mesh]["primitives"][0];
    lines["mode"] = 1;
    b.doc()["meshes"][mesh]["primitives"].push_back(lines);
    b.AddNode({{"mesh", mesh}});
    const Import i = Load(b, Container::Gltf);
    EXPECT_EQ(i.meshes[0].TriangleCount(), 1u);
    EXPECT_TRUE(HasWarning(i, "mesh 0 primitive 1: mode 1 (points or lines) is not rendered"))
        << AllWarnings(i);
}

TEST(Meshes, NormalisedIntegerAttributesAreDecoded) {
    // KHR_mesh_quantization: positions as normalised shorts, normals as
    // normalised bytes, UVs as normalised unsigned bytes (§3.11 decoding).
    GltfBuilder b;
    b.doc()["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.doc()["extensionsRequired"] = {"KHR_mesh_quantization"};
    const int pos = b.AddAccessor(std::vector<int16_t>{0, 0, 0, 32767, 0, 0, 0, -32768, 0, 0},
                                  testing::kShort, "VEC3", true);
    // VEC3 of shorts is 6 bytes; the last pad short keeps the view 4-byte sized.
    b.doc()["accessors"][pos]["count"] = 3;
    // Normals 4 bytes apart (byteStride 4): 3 components and a pad byte each.
    const int nor = b.AddAccessor(std::vector<int8_t>{0, 0, 127, 0, 0, 127, 0, 0, 0, -128, 0, 0},
                                  testing::kByte, "VEC3", true);
    b.doc()["accessors"][nor]["count"] = 3;
    b.doc()["bufferViews"][b.doc()["accessors"][nor]["bufferView"].get<int>()]["byteStride"] = 4;
    const int uv =
        b.AddAccessor(std::vector<uint8_t>{0, 0, 255, 51, 102, 255}, testing::kUByte, "VEC2", true);
    b.doc()["meshes"] = {
        {{"primitives",
          {{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}, {"TEXCOORD_0", uv}}}}}}}};
    b.AddNode({{"mesh", 0}});
    const Import i = Load(b, Container::Gltf);
    const scene::Mesh& m = i.meshes[0];
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[1], glm::vec3(1, 0, 0));
    EXPECT_EQ(m.positions[2], glm::vec3(0, -1, 0));  // -32768 clamps to -1
    EXPECT_EQ(m.normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(m.normals[1], glm::vec3(0, 1, 0));
    EXPECT_EQ(m.normals[2], glm::vec3(0, -1, 0));  // -128 clamps to -1
    EXPECT_EQ(m.uvs[1], glm::vec2(1.0f, 0.2f));
    EXPECT_EQ(m.uvs[2], glm::vec2(0.4f, 1.0f));
}

TEST(Meshes, PrimitivesWithoutNormalsGetFlatOnesBesidePrimitivesWithThem) {
    GltfBuilder b;
    const int with = b.AddFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    const int normals = b.AddFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
    const int without = b.AddFloats({0, 0, 0, 0, 0, 1, 0, 1, 0}, "VEC3");  // in the YZ plane
    b.doc()["meshes"] = {{{"primitives",
                           {{{"attributes", {{"POSITION", with}, {"NORMAL", normals}}}},
                            {{"attributes", {{"POSITION", without}}}}}}}};
    b.AddNode({{"mesh", 0}});
    const Import i = Load(b, Container::Gltf);
    const scene::Mesh& m = i.meshes[0];
    ASSERT_EQ(m.normals.size(), m.positions.size());
    // (0,0,1)-(0,0,0) x (0,1,0)-(0,0,0) = (-1, 0, 0)
    for (size_t v = 3; v < 6; ++v) EXPECT_EQ(m.normals[v], glm::vec3(-1, 0, 0));
}

// ---------------------------------------------------------------------------
// Materials.

TEST(Materials, PbrFactorsMapToSmearMaterials) {
    GltfBuilder b;
    b.doc()["materials"] = {
        {{"name", "paint"},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {0.2, 0.4, 0.6, 1}}, {"metallicFactor", 0}}}},
        {{"name", "chrome"},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {0.9, 0.8, 0.7, 1}},
           {"metallicFactor", 1},
           {"roughnessFactor", 0.3}}}},
        {{"name", "lamp"},
         {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}}},
         {"emissiveFactor", {1, 0.5, 0}},
         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}},
        {{"name", "water"},
         {"pbrMetallicRoughness", {{"metallicFactor", 0}}},
         {"extensions",
          {{"KHR_materials_transmission", {{"transmissionFactor", 1}}},
           {"KHR_materials_ior", {{"ior", 1.33}}}}}},
    };
    json primitives = json::array();
    for (int m = -1; m < 4; ++m) {
        json p = {{"attributes", {{"POSITION", b.AddFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3")}}}};
        if (m >= 0) p["material"] = m;
        primitives.push_back(p);
    }
    b.doc()["meshes"] = {{{"primitives", primitives}}};
    b.AddNode({{"mesh", 0}});
    const Import i = Load(b, Container::Gltf);
    const scene::Mesh& mesh = i.meshes[0];
    ASSERT_EQ(mesh.materials.size(), 5u);
    EXPECT_EQ(mesh.triangle_materials, (std::vector<int>{0, 1, 2, 3, 4}));
    using Type = scene::Material::Type;
    const scene::Material& none = mesh.materials[0];
    EXPECT_EQ(none.name, "default");
    EXPECT_EQ(none.type, Type::Diffuse);
    EXPECT_EQ(none.color, glm::dvec3(0.8));  // smear's default, not glTF's white metal
    const scene::Material& paint = mesh.materials[1];
    EXPECT_EQ(paint.type, Type::Diffuse);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(paint.color[c], 0.2 * (c + 1), kFloatTolerance);
    const scene::Material& chrome = mesh.materials[2];
    EXPECT_EQ(chrome.type, Type::Metal);
    EXPECT_NEAR(chrome.roughness, 0.3, kFloatTolerance);  // both use GGX alpha = roughness²
    const scene::Material& lamp = mesh.materials[3];
    EXPECT_EQ(lamp.type, Type::Emissive);
    EXPECT_EQ(lamp.emission, glm::dvec3(4, 2, 0));
    const scene::Material& water = mesh.materials[4];
    EXPECT_EQ(water.type, Type::Glass);
    EXPECT_NEAR(water.ior, 1.33, kFloatTolerance);
    EXPECT_EQ(i.material_names,
              (std::vector<std::string>{"default", "paint", "chrome", "lamp", "water"}));
}

// A 24-bit BMP (stb_image reads it; tinygltf accepts data:image/bmp URIs).
std::vector<uint8_t> Bmp(int width, int height, const std::vector<std::array<uint8_t, 3>>& rgb) {
    const int row = (3 * width + 3) / 4 * 4;
    const uint32_t size = 54 + static_cast<uint32_t>(row * height);
    std::vector<uint8_t> out(size, 0);
    const auto put = [&out](size_t at, uint32_t v, int bytes) {
        for (int i = 0; i < bytes; ++i)
            out[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
    };
    out[0] = 'B';
    out[1] = 'M';
    put(2, size, 4);
    put(10, 54, 4);
    put(14, 40, 4);
    put(18, static_cast<uint32_t>(width), 4);
    put(22, static_cast<uint32_t>(height), 4);
    put(26, 1, 2);
    put(28, 24, 2);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto& p =
                rgb[static_cast<size_t>((height - 1 - y) * width + x)];  // rows bottom-up
            const size_t at = 54 + static_cast<size_t>(y * row + 3 * x);
            out[at] = p[2];
            out[at + 1] = p[1];
            out[at + 2] = p[0];
        }
    return out;
}

double SrgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

TEST(Materials, BaseColourTextureIsAveragedInLinearSpaceWithAWarning) {
    const std::vector<std::array<uint8_t, 3>> texels = {
        {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {128, 128, 128}};
    GltfBuilder b;
    b.doc()["images"] = {{{"uri", "data:image/bmp;base64," + testing::Base64(Bmp(2, 2, texels))}}};
    b.doc()["textures"] = {{{"source", 0}}};
    b.doc()["materials"] = {{{"name", "tex"},
                             {"pbrMetallicRoughness",
                              {{"baseColorFactor", {0.5, 1, 1, 1}},
                               {"baseColorTexture", {{"index", 0}}},
                               {"metallicFactor", 0}}}}};
    b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, 0);
    b.AddNode({{"mesh", 0}});
    const Import i = Load(b, Container::Glb);
    glm::dvec3 average(0.0);
    for (const auto& t : texels)
        for (int c = 0; c < 3; ++c)
            average[c] += SrgbToLinear(t[static_cast<size_t>(c)] / 255.0) / 4.0;
    const glm::dvec3 color = i.meshes[0].materials[0].color;
    EXPECT_NEAR(color.x, 0.5 * average.x, 1e-12);  // the same double arithmetic on both sides
    EXPECT_NEAR(color.y, average.y, 1e-12);
    EXPECT_NEAR(color.z, average.z, 1e-12);
    EXPECT_TRUE(HasWarning(i, "material 0 \"tex\" approximated")) << AllWarnings(i);
    EXPECT_TRUE(HasWarning(i, "baseColorTexture averaged")) << AllWarnings(i);
}

// ---------------------------------------------------------------------------
// Nodes: names, matrices, skins and morph targets.

TEST(Nodes, NamesAreUniqueAndCameraIsReserved) {
    GltfBuilder b;
    b.AddNode({{"name", "arm"}});
    b.AddNode({{"name", "arm"}});
    b.AddNode(json::object());
    b.AddNode({{"name", "camera"}});
    const Import i = Load(b, Container::Gltf);
    std::vector<std::string> names;
    for (const scene::Object& o : i.objects) names.push_back(o.name);
    EXPECT_EQ(names, (std::vector<std::string>{"arm", "arm#1", "node2", "camera#3"}));
    EXPECT_TRUE(HasWarning(i, "node name \"arm\" is used more than once; renamed arm#1"))
        << AllWarnings(i);
    EXPECT_TRUE(HasWarning(i, "node name \"camera\" is reserved for the camera")) << AllWarnings(i);
}

TEST(Nodes, MatrixIsDecomposedIntoTranslationRotationScale) {
    const glm::dvec3 t(1, -2, 3), s(2, 0.5, 1.5);
    const glm::dquat r = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 3)));
    glm::dmat4 m = glm::mat4_cast(r);
    for (int c = 0; c < 3; ++c) m[c] *= s[c];
    m[3] = glm::dvec4(t, 1);
    std::vector<double> column_major;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) column_major.push_back(m[c][row]);
    GltfBuilder b;
    b.AddNode({{"name", "m"}, {"matrix", column_major}});
    const Import i = Load(b, Container::Gltf);
    const anim::Transform rest = i.objects[0].channels->Evaluate(0.0);
    // The matrix went through JSON text at 17 digits and a polar
    // decomposition; 1e-9 is far above both.
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(rest.translation[c], t[c], 1e-9);
        EXPECT_NEAR(rest.scale[c], s[c], 1e-9);
    }
    EXPECT_LT(std::min(glm::length(rest.rotation - r), glm::length(rest.rotation + r)), 1e-9);
    EXPECT_TRUE(i.warnings.empty()) << AllWarnings(i);
}

TEST(Nodes, SkinsAndMorphTargetsLoadWithWarningsNamingThem) {
    GltfBuilder b;
    const int mesh = b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int target = b.AddFloats({0, 0, 0.1f, 0, 0, 0.1f, 0, 0, 0.1f}, "VEC3");
    b.doc()["meshes"][mesh]["name"] = "face";
    b.doc()["meshes"][mesh]["primitives"][0]["targets"] = {{{"POSITION", target}}};
    b.doc()["meshes"][mesh]["weights"] = {0.5};
    const int joint = b.AddNode({{"name", "bone"}});
    b.doc()["skins"] = {{{"joints", {joint}}}};
    const int body = b.AddNode({{"name", "body"}, {"mesh", mesh}, {"skin", 0}});
    b.AddChannel(0, body, "weights", {0.0f, 1.0f}, b.AddFloats({0, 1}, "SCALAR"), "LINEAR");
    const Import i = Load(b, Container::Gltf);
    EXPECT_EQ(i.meshes[0].TriangleCount(), 1u);
    EXPECT_TRUE(HasWarning(i, "mesh 0 \"face\": morph targets are not supported"))
        << AllWarnings(i);
    EXPECT_TRUE(HasWarning(i, "skins are not supported")) << AllWarnings(i);
    EXPECT_TRUE(HasWarning(i, "node 1 \"body\"")) << AllWarnings(i);
    EXPECT_TRUE(HasWarning(
        i, "morph-target weight channels are not supported and are ignored: node 1 \"body\""))
        << AllWarnings(i);
}

// ---------------------------------------------------------------------------
// Cameras and lights.

TEST(Cameras, PerspectiveCameraRidesItsAnimatedNodeChain) {
    GltfBuilder b;
    b.doc()["cameras"] = {{{"type", "perspective"},
                           {"perspective", {{"yfov", 0.5}, {"aspectRatio", 2.0}, {"znear", 0.1}}}}};
    const int cam = b.AddNode({{"name", "Cam"}, {"camera", 0}, {"translation", {0, 0, 4}}}, false);
    const int rig = b.AddNode({{"name", "rig"}, {"children", {cam}}});
    b.AddChannel(0, rig, "rotation", {0.0f, 1.0f},
                 b.AddFloats({0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f}, "VEC4"), "LINEAR");
    const test::TempDir dir("gltf_import");
    testing::WriteText(dir / "c.gltf", b.Gltf());
    testing::WriteText(dir / "scene.toml",
                       "[render]\nwidth = 200\n[[import]]\ngltf = \"c.gltf\"\n");
    const scene::Scene scene = scene::LoadScene((dir / "scene.toml").string());
    EXPECT_EQ(scene.camera.fov_y, 0.5);
    EXPECT_EQ(scene.render.height, 100);  // from the camera's aspect ratio
    ASSERT_EQ(scene.camera.node_chain.size(), 2u);
    for (double t : {0.0, 0.5, 1.0}) {
        const anim::Transform c = scene.camera.CameraToWorld(t);
        const anim::Transform node = scene.WorldTransform(scene.FindObject("Cam"), t);
        // The rig turns the camera about Y around the origin, radius 4.
        const double angle = 0.5 * M_PI * t;
        EXPECT_NEAR(c.translation.x, 4 * std::sin(angle), kFloatTolerance) << t;
        EXPECT_NEAR(c.translation.z, 4 * std::cos(angle), kFloatTolerance) << t;
        EXPECT_LT(glm::length(c.translation - node.translation), 1e-12);
    }
    EXPECT_EQ(scene.render.first_frame, 0);
    EXPECT_EQ(scene.render.last_frame, 24);  // 1 s at the default 24 fps
}

TEST(Cameras, SceneCameraTableOverridesTheImportedCamera) {
    GltfBuilder b;
    b.doc()["cameras"] = {
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.AddNode({{"name", "Cam"}, {"camera", 0}});
    const test::TempDir dir("gltf_import");
    testing::WriteText(dir / "c.gltf", b.Gltf());
    testing::WriteText(dir / "scene.toml",
                       "[camera]\nfov_deg = 30\nposition = [0, 0, 9]\n"
                       "[[import]]\ngltf = \"c.gltf\"\ncamera = \"Cam\"\n");
    const scene::Scene scene = scene::LoadScene((dir / "scene.toml").string());
    EXPECT_NEAR(scene.camera.fov_y, glm::radians(30.0), 1e-15);
    EXPECT_TRUE(scene.camera.node_chain.empty());
    ASSERT_EQ(scene.warnings.size(), 1u);
    EXPECT_NE(scene.warnings[0].message.find("\"camera\" is unused"), std::string::npos);
}

TEST(Lights, PunctualLightsBecomeSmearLights) {
    GltfBuilder b;
    b.doc()["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc()["extensions"] = {
        {"KHR_lights_punctual",
         {{"lights",
           {{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10}},
            {{"type", "directional"}, {"intensity", 3}},
            {{"type", "spot"}, {"intensity", 2}, {"spot", {{"outerConeAngle", 0.5}}}}}}}}};
    const auto light = [](int index) { return json{{"KHR_lights_punctual", {{"light", index}}}}; };
    b.AddNode({{"name", "bulb"}, {"translation", {1, 2, 3}}, {"extensions", light(0)}});
    // Rotated 90° about X: -Z turns to +Y... the light travels along R * (0, 0, -1).
    b.AddNode(
        {{"name", "sun"}, {"rotation", {0.7071068, 0, 0, 0.7071068}}, {"extensions", light(1)}});
    const int spot = b.AddNode({{"name", "spot"}, {"extensions", light(2)}});
    b.AddChannel(0, spot, "translation", {0.0f, 1.0f}, b.AddFloats({0, 0, 0, 0, 5, 0}, "VEC3"),
                 "LINEAR");
    const Import i = Load(b, Container::Gltf);
    ASSERT_EQ(i.lights.size(), 3u);
    using Type = scene::Light::Type;
    EXPECT_EQ(i.lights[0].type, Type::Sphere);
    EXPECT_EQ(i.lights[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(i.lights[0].color, glm::dvec3(1, 0.5, 0.25));
    EXPECT_NEAR(i.lights[0].power, 4 * M_PI * 10, 1e-12);  // 10 cd read as 10 W/sr, all around
    EXPECT_EQ(i.lights[1].type, Type::Directional);
    EXPECT_NEAR(i.lights[1].direction.y, 1.0, kFloatTolerance);
    EXPECT_NEAR(i.lights[1].irradiance, 3.0, 1e-15);
    EXPECT_EQ(i.lights[2].type, Type::Sphere);
    EXPECT_EQ(i.lights[2].position, glm::dvec3(0));  // where it is at the animation's start
    EXPECT_TRUE(HasWarning(i, "light 2 on node 2 \"spot\" is a spot light")) << AllWarnings(i);
    EXPECT_TRUE(HasWarning(i, "light 2 on node 2 \"spot\" is animated")) << AllWarnings(i);
}

// ---------------------------------------------------------------------------
// The [[import]] table in a scene file.

struct SceneFiles {
    const test::TempDir dir{"gltf_import"};
    std::string Write(const std::string& toml) {
        testing::WriteText(dir / "scene.toml", toml);
        return (dir / "scene.toml").string();
    }
};

GltfBuilder TwoNodesWithMaterials() {
    GltfBuilder b;
    b.doc()["materials"] = {{{"name", "skin"}}, {{"name", "cloth"}}};
    b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, 0);
    b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, 1);
    b.AddNode({{"name", "head"}, {"mesh", 0}});
    b.AddNode({{"name", "shirt"}, {"mesh", 1}});
    b.doc()["cameras"] = {
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.AddNode({{"name", "Cam"}, {"camera", 0}});
    return b;
}

std::string ErrorText(const std::string& path) {
    try {
        scene::LoadScene(path);
    } catch (const DiagnosticError& e) {
        return e.what();
    }
    return "";
}

TEST(ImportTable, ObjectsJoinTheSceneWithPrefixesAndMaterialOverrides) {
    SceneFiles f;
    testing::WriteText(f.dir / "m.gltf", TwoNodesWithMaterials().Gltf());
    const std::string path = f.Write(R"(
[[material]]
name = "red"
color = [0.9, 0.1, 0.1]

[[object]]
name = "head"
mesh = "m.obj"

[[import]]
gltf = "m.gltf"
prefix = "a/"
materials = { cloth = "red" }

[[import]]
gltf = "m.gltf"
prefix = "b/"
material = "red"
)");
    testing::WriteText(f.dir / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const scene::Scene scene = scene::LoadScene(path);
    for (const char* name : {"head", "a/head", "a/shirt", "a/Cam", "b/head", "b/shirt", "b/Cam"})
        EXPECT_GE(scene.FindObject(name), 0) << name;
    const scene::Object& a_shirt = scene.objects[static_cast<size_t>(scene.FindObject("a/shirt"))];
    const scene::Mesh& a_shirt_mesh = scene.meshes[static_cast<size_t>(a_shirt.mesh)];
    EXPECT_EQ(a_shirt_mesh.materials[0].name, "red");
    EXPECT_EQ(a_shirt_mesh.materials[0].color, glm::dvec3(0.9, 0.1, 0.1));
    const scene::Object& a_head = scene.objects[static_cast<size_t>(scene.FindObject("a/head"))];
    EXPECT_EQ(scene.meshes[static_cast<size_t>(a_head.mesh)].materials[0].name, "skin");
    EXPECT_EQ(scene.objects[static_cast<size_t>(scene.FindObject("b/head"))].material, 0);
    EXPECT_EQ(scene.objects[static_cast<size_t>(scene.FindObject("b/shirt"))].material, 0);
    EXPECT_EQ(scene.camera.node_chain.size(), 1u);  // the first import's camera
    EXPECT_EQ(scene.source_files.size(), 2u);
}

TEST(ImportTable, ErrorsPointAtTheKeyAtFault) {
    SceneFiles f;
    testing::WriteText(f.dir / "m.gltf", TwoNodesWithMaterials().Gltf());
    struct Row {
        std::string toml;
        std::string expected;
    };
    const Row rows[] = {
        {"[[object]]\nname = \"head\"\n[[import]]\ngltf = \"m.gltf\"\n",
         "scene.toml:4:1: error: import 1: node \"head\" of \"m.gltf\" has the name of object "
         "\"head\""},
        {"[[import]]\ngltf = \"m.gltf\"\nmaterials = { clth = \"red\" }\n[[material]]\nname = "
         "\"red\"\n",
         "scene.toml:3:15: error: import 1: \"m.gltf\" has no material \"clth\" (did you mean "
         "\"cloth\"?)"},
        {"[[import]]\ngltf = \"m.gltf\"\nmaterial = \"blue\"\n",
         "scene.toml:3:1: error: import 1: unknown material \"blue\""},
        {"[[import]]\ngltf = \"m.gltf\"\nanimation = \"walk\"\n",
         "scene.toml:3:1: error: import 1: "},
        {"[[import]]\ngltf = \"m.gltf\"\nanimation = 1.5\n",
         "\"animation\" must be an animation's name or its index"},
        {"[[import]]\ngltf = \"missing.glb\"\n", "glTF file \"missing.glb\" not found"},
        {"[[import]]\ngltf = \"m.gltf\"\ncamera = \"Camm\"\n",
         "has no perspective camera on a node named \"Camm\" (did you mean \"Cam\"?)"},
        {"[[import]]\nanimation = 0\n", "missing required key \"gltf\""},
        {"[[import]]\ngltf = \"m.gltf\"\nscale = 2\n", "unknown key \"scale\""},
    };
    for (const Row& row : rows) {
        const std::string text = ErrorText(f.Write(row.toml));
        EXPECT_NE(text.find(row.expected), std::string::npos) << "scene:\n"
                                                              << row.toml << "message:\n"
                                                              << text;
    }
    // Without [camera] and without a camera in any import.
    GltfBuilder no_camera;
    no_camera.AddNode({{"name", "n"}});
    testing::WriteText(f.dir / "n.gltf", no_camera.Gltf());
    EXPECT_NE(ErrorText(f.Write("[[import]]\ngltf = \"n.gltf\"\n"))
                  .find("no imported glTF file has a perspective camera"),
              std::string::npos);
}

TEST(ImportTable, HeightsAndFramesBeyondWhatARenderTakesAreErrors) {
    // Values the importer accepts (finite) but the scene cannot hold as ints.
    const struct {
        double aspect_ratio;
        float last_key_time;
        std::string expected;  // after "scene.toml:"
    } cases[] = {
        // The [[import]] table (no "camera" key), then the "gltf" key.
        {1e-300, 1.0f,
         "3:1: error: import 1: camera \"Cam\"'s aspect ratio 1e-300 makes the "
         "height 1.9999999999999998e+302 pixels at width 200, outside 1..65536"},
        {1e-3, 1.0f,
         "3:1: error: import 1: camera \"Cam\"'s aspect ratio 0.001 makes the height "
         "200000 pixels at width 200, outside 1..65536; set [render] height"},
        {2.0, 1e10f,
         "4:1: error: import 1: the animation's keys span 0 s .. 10000000000 s, frames "
         "0 .. 240000000000 at 24 fps: beyond +-1000000000 frames; set [render] "
         "frames"},
    };
    for (const auto& c : cases) {
        GltfBuilder b;
        b.doc()["cameras"] = {
            {{"type", "perspective"},
             {"perspective", {{"yfov", 0.5}, {"aspectRatio", c.aspect_ratio}, {"znear", 0.1}}}}};
        const int cam = b.AddNode({{"name", "Cam"}, {"camera", 0}}, false);
        const int rig = b.AddNode({{"name", "rig"}, {"children", {cam}}});
        b.AddChannel(0, rig, "translation", {0.0f, c.last_key_time},
                     b.AddFloats({0, 0, 0, 1, 0, 0}, "VEC3"), "LINEAR");
        SceneFiles f;
        testing::WriteText(f.dir / "c.gltf", b.Gltf());
        const std::string text =
            ErrorText(f.Write("[render]\nwidth = 200\n[[import]]\ngltf = \"c.gltf\"\n"));
        EXPECT_NE(text.find("scene.toml:" + c.expected), std::string::npos) << text;
    }
}

TEST(ImportTable, AnImportThatFailsNamesTheGltfFileAndWhy) {
    SceneFiles f;
    GltfBuilder b;
    b.AddNode({{"name", "n"}, {"mesh", 3}});
    testing::WriteText(f.dir / "bad.gltf", b.Gltf());
    const std::string text =
        ErrorText(f.Write("[camera]\nposition = [0, 0, 1]\n[[import]]\ngltf = \"bad.gltf\"\n"));
    EXPECT_NE(text.find("scene.toml:4:1: error: import 1: could not import \"bad.gltf\""),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("bad.gltf: error: node 0 \"n\": mesh 3 does not exist"), std::string::npos)
        << text;
}

TEST(ImportTable, GlbAndGltfOfOneDocumentImportAlike) {
    const GltfBuilder b = TwoNodesWithMaterials();
    const Import a = Load(b, Container::Gltf), c = Load(b, Container::Glb);
    ASSERT_EQ(a.meshes.size(), c.meshes.size());
    for (size_t m = 0; m < a.meshes.size(); ++m) {
        EXPECT_EQ(a.meshes[m].positions, c.meshes[m].positions);
        EXPECT_EQ(a.meshes[m].indices, c.meshes[m].indices);
    }
    ASSERT_EQ(a.objects.size(), c.objects.size());
    for (size_t o = 0; o < a.objects.size(); ++o) EXPECT_EQ(a.objects[o].name, c.objects[o].name);
}

TEST(ImportTable, ExternalBuffersAreReadAndListedAsSources) {
    GltfBuilder b;
    b.AddTriangleMesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
    b.AddNode({{"mesh", 0}});
    b.external_buffer = "my%20data.bin";  // §2.8: URIs are percent-encoded
    const test::TempDir dir("gltf_import");
    testing::WriteBytes(dir / "my data.bin", b.bin());
    testing::WriteText(dir / "e.gltf", b.Gltf());
    const Import i = ImportGltf((dir / "e.gltf").string(), "e.gltf");
    EXPECT_EQ(i.meshes[0].TriangleCount(), 1u);
    EXPECT_EQ(i.external_files, (std::vector<std::string>{(dir / "my data.bin").string()}));
}

}  // namespace
}  // namespace smear::gltf
