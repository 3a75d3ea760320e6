// Damaged and invalid glTF files: each gets a DiagnosticError at the file that
// names what is wrong (the accessor, node, animation or chunk), never a crash.

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "gltf/importer.h"
#include "gltf/test_support.h"

namespace smear::gltf {
namespace {

using testing::GltfBuilder;
using testing::json;

// A valid file to break: one indexed triangle on node 0 ("tri"), one LINEAR
// rotation channel (accessors: 0 positions, 1 indices, 2 rotations, 3 times;
// each accessor on the buffer view of its number).
GltfBuilder Valid() {
    GltfBuilder b;
    const int positions = b.AddFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    const int indices =
        b.AddAccessor(std::vector<uint16_t>{0, 1, 2, 0}, testing::kUShort, "SCALAR");
    b.doc()["accessors"][indices]["count"] = 3;
    b.doc()["meshes"] = {
        {{"primitives", {{{"attributes", {{"POSITION", positions}}}, {"indices", indices}}}}}};
    const int node = b.AddNode({{"name", "tri"}, {"mesh", 0}});
    b.AddChannel(0, node, "rotation", {0.0f, 0.5f, 1.0f},
                 b.AddFloats({0, 0, 0, 1, 0, 0, 0.7071068f, 0.7071068f, 0, 0, 1, 0}, "VEC4"),
                 "LINEAR");
    b.doc()["animations"][0]["name"] = "spin";
    return b;
}

// The importer's message for `bytes` saved as `name`, or "" when it imports.
std::string ErrorFor(const std::vector<uint8_t>& bytes, const std::string& name) {
    const test::TempDir dir("gltf_bad_file");
    testing::WriteBytes(dir / name, bytes);
    try {
        ImportGltf((dir / name).string(), name);
    } catch (const DiagnosticError& e) {
        EXPECT_EQ(e.diagnostics().front().loc.file, name) << "errors are reported at the file";
        return e.what();
    }
    return "";
}

std::vector<uint8_t> Bytes(const std::string& text) {
    return {text.begin(), text.end()};
}

void PutU32(std::vector<uint8_t>& bytes, size_t at, uint32_t v) {
    std::memcpy(bytes.data() + at, &v, 4);
}

struct JsonCase {
    const char* name;
    std::function<void(GltfBuilder&)> breakit;
    const char* expected;
};

// The rotation times (accessor 3) as written, for cases that change them.
void SetTimes(GltfBuilder& b, std::vector<float> times) {
    const json& view = b.doc()["bufferViews"][b.doc()["accessors"][3]["bufferView"].get<size_t>()];
    std::memcpy(b.bin().data() + view["byteOffset"].get<size_t>(), times.data(), 4 * times.size());
}

const JsonCase kJsonCases[] = {
    {"accessor past its buffer view",
     [](GltfBuilder& b) { b.doc()["accessors"][2]["byteOffset"] = 8; },
     "file.gltf: error: accessor 2 (output of animation 0 \"spin\" channel 0 rotation of node 0 "
     "\"tri\", sampler 0): needs bytes 8..56 of bufferView 2, which is only 48 bytes long "
     "(accessor out of range)"},
    {"accessor count beyond the data",
     [](GltfBuilder& b) { b.doc()["accessors"][0]["count"] = 20; },
     "accessor 0 (POSITION of mesh 0 primitive 0): needs bytes 0..240 of bufferView 0, which is "
     "only 36 bytes long"},
    {"huge accessor count",
     [](GltfBuilder& b) {
         b.doc()["accessors"][0]["count"] = std::numeric_limits<uint32_t>::max();
     },
     "accessor 0 (POSITION of mesh 0 primitive 0): count 4294967295 is larger than any buffer"},
    {"buffer view past its buffer",
     [](GltfBuilder& b) { b.doc()["bufferViews"][0]["byteLength"] = 4096; },
     "bufferView 0 covers bytes 0..4096 of buffer 0, which has only"},
    {"buffer view naming no buffer",
     [](GltfBuilder& b) { b.doc()["bufferViews"][0]["buffer"] = 7; },
     "bufferView 0 names buffer 7, which does not exist"},
    {"accessor naming no buffer view",
     [](GltfBuilder& b) { b.doc()["accessors"][2]["bufferView"] = 99; },
     "accessor 2 (output of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler "
     "0): bufferView 99 does not exist"},
    {"repeated key time",
     [](GltfBuilder& b) {
         SetTimes(b, {0.0f, 0.5f, 0.5f});
     },
     "accessor 3 (input of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler 0): "
     "key 2 time 0.5 is not after key 1's time 0.5 (key times must increase)"},
    {"decreasing key time",
     [](GltfBuilder& b) {
         SetTimes(b, {0.0f, 0.75f, 0.25f});
     },
     "key 2 time 0.25 is not after key 1's time 0.75"},
    {"NaN key time",
     [](GltfBuilder& b) {
         SetTimes(b, {0.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f});
     },
     "accessor 3 (input of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler 0): "
     "key 1 time is not finite"},
    {"missing external buffer", [](GltfBuilder& b) { b.external_buffer = "gone.bin"; },
     "file.gltf: error: not a readable glTF 2.0 JSON (.gltf) file: File not found : gone.bin"},
    {"output count not matching the keys",
     [](GltfBuilder& b) { b.doc()["accessors"][2]["count"] = 2; },
     "animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler 0: 2 values for 3 key "
     "times"},
    {"cubic spline without tangents",
     [](GltfBuilder& b) {
         b.doc()["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
     },
     "3 values for 3 key times (CUBICSPLINE needs 3 per key: in-tangent, value, out-tangent)"},
    {"unknown interpolation",
     [](GltfBuilder& b) { b.doc()["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH"; },
     "interpolation \"SMOOTH\" is not LINEAR, STEP or CUBICSPLINE"},
    {"times that are not scalars", [](GltfBuilder& b) { b.doc()["accessors"][3]["type"] = "VEC2"; },
     "accessor 3 (input of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler 0): "
     "type VEC2 where SCALAR is expected"},
    {"rotation stored as unsigned int",
     [](GltfBuilder& b) { b.doc()["accessors"][2]["componentType"] = testing::kUInt; },
     "component type UNSIGNED_INT where FLOAT, or normalized BYTE, UNSIGNED_BYTE, SHORT, "
     "UNSIGNED_SHORT is expected"},
    {"normalized float", [](GltfBuilder& b) { b.doc()["accessors"][0]["normalized"] = true; },
     "accessor 0 (POSITION of mesh 0 primitive 0): component type normalized FLOAT"},
    {"index past the vertices",
     [](GltfBuilder& b) {
         const json& view =
             b.doc()["bufferViews"][b.doc()["accessors"][1]["bufferView"].get<size_t>()];
         const uint16_t seven = 7;
         std::memcpy(b.bin().data() + view["byteOffset"].get<size_t>() + 2, &seven, 2);
     },
     "accessor 1 (indices of mesh 0 primitive 0): index 1 is 7, but there are only 3 vertices"},
    {"zero-length rotation key",
     [](GltfBuilder& b) {
         const json& view =
             b.doc()["bufferViews"][b.doc()["accessors"][2]["bufferView"].get<size_t>()];
         std::memset(b.bin().data() + view["byteOffset"].get<size_t>() + 16, 0, 16);
     },
     "accessor 2 (output of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler "
     "0): key 1: "},
    {"channel on a node that does not exist",
     [](GltfBuilder& b) { b.doc()["animations"][0]["channels"][0]["target"]["node"] = 5; },
     "animation 0 \"spin\" channel 0: target node 5 does not exist (the file has 1)"},
    {"channel naming no sampler",
     [](GltfBuilder& b) { b.doc()["animations"][0]["channels"][0]["sampler"] = 3; },
     "animation 0 \"spin\" channel 0: sampler 3 does not exist (the animation has 1)"},
    {"one path animated twice",
     [](GltfBuilder& b) {
         b.doc()["animations"][0]["channels"].push_back(b.doc()["animations"][0]["channels"][0]);
     },
     "animation 0 \"spin\" channel 1: node 0 \"tri\" rotation is animated twice in one animation"},
    {"child that does not exist", [](GltfBuilder& b) { b.doc()["nodes"][0]["children"] = {4}; },
     "node 0 \"tri\" names node 4 as a child, which does not exist (the file has 1 nodes)"},
    {"node that is its own child", [](GltfBuilder& b) { b.doc()["nodes"][0]["children"] = {0}; },
     "node 0 \"tri\" is reached twice (again as a child of node 0 \"tri\")"},
    {"node with two parents",
     [](GltfBuilder& b) {
         b.AddNode({{"name", "a"}, {"children", {0}}});
     },
     "node 0 \"tri\" is reached twice (again as a child of node 1 \"a\")"},
    {"zero rotation on a node",
     [](GltfBuilder& b) {
         b.doc()["nodes"][0]["rotation"] = {0, 0, 0, 0};
     },
     "node 0 \"tri\": rotation has zero length"},
    {"translation of two numbers",
     [](GltfBuilder& b) {
         b.doc()["nodes"][0]["translation"] = {1, 2};
     },
     "node 0 \"tri\": translation has 2 numbers, not 3"},
    {"singular matrix",
     [](GltfBuilder& b) {
         b.doc()["animations"] = json::array();
         b.doc()["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
     },
     "node 0 \"tri\": matrix is singular"},
    {"mesh that does not exist", [](GltfBuilder& b) { b.doc()["nodes"][0]["mesh"] = 2; },
     "node 0 \"tri\": mesh 2 does not exist (the file has 1)"},
    {"material that does not exist",
     [](GltfBuilder& b) { b.doc()["meshes"][0]["primitives"][0]["material"] = 4; },
     "mesh 0 primitive 0: material 4 does not exist (the file has 0)"},
    {"camera with no field of view",
     [](GltfBuilder& b) {
         b.doc()["cameras"] = {
             {{"type", "perspective"}, {"perspective", {{"yfov", 4.0}, {"znear", 0.1}}}}};
         b.doc()["nodes"][0]["camera"] = 0;
     },
     "node 0 \"tri\": camera 0 yfov 4 must be in (0, pi) radians"},
    {"light that does not exist",
     [](GltfBuilder& b) {
         b.doc()["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 2}}}};
     },
     "node 0 \"tri\": light 2 does not exist (the file has 0)"},
    {"required extension smear cannot read",
     [](GltfBuilder& b) {
         b.doc()["extensionsUsed"] = {"KHR_draco_mesh_compression"};
         b.doc()["extensionsRequired"] = {"KHR_draco_mesh_compression"};
     },
     "the file requires extension KHR_draco_mesh_compression, which smear cannot read"},
    {"sparse indices out of order",
     [](GltfBuilder& b) {
         const int idx = b.AddView(std::vector<uint8_t>{1, 0, 0, 0});
         const int val = b.AddView(std::vector<uint8_t>(24, 0));
         b.doc()["accessors"][0]["sparse"] = {
             {"count", 2},
             {"indices", {{"bufferView", idx}, {"componentType", testing::kUByte}}},
             {"values", {{"bufferView", val}}}};
     },
     "accessor 0 (POSITION of mesh 0 primitive 0) sparse index 1 is 0: sparse indices must "
     "increase and stay below count 3"},
    {"default scene that does not exist", [](GltfBuilder& b) { b.doc()["scene"] = 3; },
     "scene 3 does not exist"},
    // Found by fuzz/gltf_fuzzer.cpp (fuzz/regressions/gltf/ has the inputs).
    {"NaN position",
     [](GltfBuilder& b) {
         const json& view = b.doc()["bufferViews"][0];
         const float nan = std::numeric_limits<float>::quiet_NaN();
         std::memcpy(b.bin().data() + view["byteOffset"].get<size_t>() + 16, &nan, 4);
     },
     "accessor 0 (POSITION of mesh 0 primitive 0): element 1 is not finite"},
    {"infinite normal",
     [](GltfBuilder& b) {
         const float inf = std::numeric_limits<float>::infinity();
         b.doc()["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] =
             b.AddFloats({0, 0, 1, 0, 0, 1, 0, inf, 1}, "VEC3");
     },
     "accessor 4 (NORMAL of mesh 0 primitive 0): element 2 is not finite"},
    {"cubic-spline rotation key of zero length",
     [](GltfBuilder& b) {
         // Tangents 0; key values: identity, zero, a quarter turn about z.
         std::vector<float> keys(36, 0.0f);
         keys[4 + 3] = 1.0f;
         keys[28 + 2] = 0.7071068f;
         keys[28 + 3] = 0.7071068f;
         b.doc()["animations"][0]["samplers"][0]["output"] = b.AddFloats(keys, "VEC4");
         b.doc()["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
     },
     "accessor 4 (output of animation 0 \"spin\" channel 0 rotation of node 0 \"tri\", sampler "
     "0): key 1: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) has zero length"},
    {"point light whose power overflows",
     [](GltfBuilder& b) {
         b.doc()["extensions"] = {
             {"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 1e308}}}}}}};
         b.doc()["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
     },
     "light 0 on node 0 \"tri\": intensity 1e+308 candela is inf W in all, beyond double range"},
    {"light index beyond int",
     [](GltfBuilder& b) {
         b.doc()["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 4.4e25}}}};
     },
     "node 0 \"tri\": light 4.4e+25 does not exist (the file has 0)"},
    {"translation beyond 1e100 under its parent's scale",
     [](GltfBuilder& b) {
         b.doc()["nodes"][0]["translation"] = {1e95, 0, 0};
         const int parent =
             b.AddNode({{"name", "big"}, {"scale", {1e10, 1, 1}}, {"children", {0}}});
         b.doc()["scenes"][0]["nodes"] = {parent};
     },
     "node 0 \"tri\": its translations and scales, composed with its parents', reach 1e+105 in "
     "world space, beyond 1e+100"},
    {"glass of negative ior",
     [](GltfBuilder& b) {
         b.doc()["materials"] = {{{"extensions",
                                   {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                    {"KHR_materials_ior", {{"ior", -1.0}}}}}}};
         b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
     },
     "material 0 \"material0\": KHR_materials_ior ior -1 must be finite and > 0"},
};

TEST(BadFiles, JsonFilesTable) {
    // The unbroken file imports.
    EXPECT_EQ(ErrorFor(Bytes(Valid().Gltf()), "file.gltf"), "");
    for (const JsonCase& c : kJsonCases) {
        GltfBuilder b = Valid();
        c.breakit(b);
        const std::string message = ErrorFor(Bytes(b.Gltf()), "file.gltf");
        EXPECT_NE(message.find(c.expected), std::string::npos)
            << c.name << "\nexpected: " << c.expected << "\ngot: " << message;
    }
}

TEST(BadFiles, TheSameBreakagesInsideGlbFiles) {
    EXPECT_EQ(ErrorFor(Valid().Glb(), "file.glb"), "");
    for (const JsonCase& c : kJsonCases) {
        if (std::string(c.name) == "missing external buffer") continue;  // a GLB carries its own
        GltfBuilder b = Valid();
        c.breakit(b);
        const std::string message = ErrorFor(b.Glb(), "file.glb");
        // The same message, at the .glb instead.
        std::string expected = c.expected;
        if (expected.rfind("file.gltf", 0) == 0) expected.replace(0, 9, "file.glb");
        EXPECT_NE(message.find(expected), std::string::npos)
            << c.name << "\nexpected: " << expected << "\ngot: " << message;
    }
}

TEST(BadFiles, GlbContainerTable) {
    const std::vector<uint8_t> good = Valid().Glb();
    const uint32_t json_length = [&] {
        uint32_t v;
        std::memcpy(&v, good.data() + 12, 4);
        return v;
    }();
    const size_t bin_at = 20 + json_length;
    struct Row {
        const char* name;
        std::function<void(std::vector<uint8_t>&)> breakit;
        const char* expected;
    };
    const Row rows[] = {
        {"cut in half", [](auto& g) { g.resize(g.size() / 2); },
         "file.glb: error: truncated GLB: its header says"},
        {"header only", [](auto& g) { g.resize(10); },
         "truncated GLB: 10 bytes, less than its 12-byte header"},
        {"version 1", [](auto& g) { PutU32(g, 4, 1); },
         "GLB container version 1; smear reads version 2"},
        {"JSON chunk longer than the file",
         [](auto& g) { PutU32(g, 12, static_cast<uint32_t>(g.size())); },
         "truncated GLB: the JSON chunk says"},
        {"first chunk not JSON", [](auto& g) { PutU32(g, 16, 0x004E4942); },
         "the first chunk is not JSON"},
        {"BIN chunk longer than the file",
         [bin_at](auto& g) { PutU32(g, bin_at, static_cast<uint32_t>(g.size())); },
         "truncated GLB: the BIN chunk says"},
        {"BIN chunk dropped",
         [bin_at](auto& g) {
             g.resize(bin_at);
             PutU32(g, 8, static_cast<uint32_t>(bin_at));
         },
         "not a readable glTF 2.0 binary (.glb) file"},
        {"JSON damaged", [](auto& g) { g[21] = '!'; },
         "not a readable glTF 2.0 binary (.glb) file"},
    };
    for (const Row& r : rows) {
        std::vector<uint8_t> bytes = good;
        r.breakit(bytes);
        const std::string message = ErrorFor(bytes, "file.glb");
        EXPECT_NE(message.find(r.expected), std::string::npos)
            << r.name << "\nexpected: " << r.expected << "\ngot: " << message;
    }
}

TEST(BadFiles, NotGltfAtAll) {
    for (const char* text : {"", "hello", "{", "[1, 2]", "{\"asset\": {}}"}) {
        const std::string message = ErrorFor(Bytes(text), "file.gltf");
        EXPECT_NE(message.find("file.gltf: error:"), std::string::npos) << text << ": " << message;
    }
    const test::TempDir dir("gltf_bad_file");
    try {
        ImportGltf((dir / "absent.gltf").string(), "absent.gltf");
        FAIL() << "a missing file must not import";
    } catch (const DiagnosticError& e) {
        EXPECT_STREQ(e.what(), "absent.gltf: error: cannot open the glTF file");
    }
}

// The triangle limit (ImportOptions::max_triangles, the scene's
// --max-triangles), checked per primitive before its vertices are copied: a
// glTF fuzz input of 461 bytes declared 8 primitives of 4194304 zero vertices
// and took 32 s and 850 MB to import.
TEST(BadFiles, TriangleLimitTable) {
    struct Row {
        const char* name;
        std::function<void(GltfBuilder&)> change;
        const char* expected;
    };
    const Row rows[] = {
        {"a second primitive past one triangle",
         [](GltfBuilder& b) {
             b.doc()["meshes"][0]["primitives"].push_back(b.doc()["meshes"][0]["primitives"][0]);
         },
         "file.gltf: error: mesh 0 primitive 1: the file's triangle count is 2 triangles, over the "
         "limit of 1 triangles (raise it with --max-triangles)"},
        {"a hundred zero vertices for one triangle",
         [](GltfBuilder& b) {
             b.doc()["accessors"].push_back(
                 {{"componentType", testing::kFloat}, {"count", 100}, {"type", "VEC3"}});
             b.doc()["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 4;
         },
         "file.gltf: error: mesh 0 primitive 0: the file's vertex count (3 per triangle allowed) "
         "is "
         "100 vertices, over the limit of 3 vertices (raise it with --max-triangles)"},
    };
    ImportOptions options;
    options.max_triangles = 1;
    EXPECT_NO_THROW(
        ImportGltfFromMemory(Bytes(Valid().Gltf()), "file.gltf", "/nonexistent", options));
    for (const Row& r : rows) {
        GltfBuilder b = Valid();
        r.change(b);
        try {
            ImportGltfFromMemory(Bytes(b.Gltf()), "file.gltf", "/nonexistent", options);
            ADD_FAILURE() << r.name << ": imported";
        } catch (const DiagnosticError& e) {
            EXPECT_EQ(std::string(e.what()), r.expected) << r.name;
        }
    }
}

// Extreme values a file may hold that still import: each row changes the
// valid file, and what it imports must be finite. Found by
// fuzz/gltf_fuzzer.cpp (fuzz/regressions/gltf/ has the inputs).
struct AcceptedCase {
    const char* name;
    std::function<void(GltfBuilder&)> change;
    std::function<void(const Import&)> check;
};

void SetPositions(GltfBuilder& b, std::vector<float> positions) {
    const json& view = b.doc()["bufferViews"][0];
    std::memcpy(b.bin().data() + view["byteOffset"].get<size_t>(), positions.data(),
                4 * positions.size());
}

const AcceptedCase kAcceptedCases[] = {
    {"flat normals of a triangle near the float maximum",
     [](GltfBuilder& b) {
         // The edges' cross product, 3.6e77, overflows a float: Inf / Inf was NaN.
         SetPositions(b, {-3e38f, -3e38f, 0, 3e38f, -3e38f, 0, -3e38f, 3e38f, 0});
         // A second primitive with normals gives the first flat ones.
         b.doc()["meshes"][0]["primitives"].push_back(
             {{"attributes",
               {{"POSITION", 0}, {"NORMAL", b.AddFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")}}}});
     },
     [](const Import& i) {
         ASSERT_EQ(i.meshes.size(), 1u);
         ASSERT_GE(i.meshes[0].normals.size(), 3u);
         for (size_t v = 0; v < 3; ++v)
             EXPECT_EQ(i.meshes[0].normals[v], glm::vec3(0, 0, 1)) << "vertex " << v;
     }},
    {"a renamed node taking an earlier node's name",
     [](GltfBuilder& b) {
         b.AddNode({{"name", "tri#2"}});
         b.AddNode({{"name", "tri"}});  // node 2: renamed "tri#2", which node 1 has
     },
     [](const Import& i) {
         ASSERT_EQ(i.objects.size(), 3u);
         EXPECT_EQ(i.objects[0].name, "tri");
         EXPECT_EQ(i.objects[1].name, "tri#2");
         EXPECT_EQ(i.objects[2].name, "tri#2#2");
     }},
};

TEST(BadFiles, ExtremeValuesThatImportStayFinite) {
    for (const AcceptedCase& c : kAcceptedCases) {
        SCOPED_TRACE(c.name);
        GltfBuilder b = Valid();
        c.change(b);
        const std::string text = b.Gltf();
        const std::vector<uint8_t> glb = b.Glb();
        for (const std::vector<uint8_t>& bytes : {Bytes(text), glb})
            c.check(ImportGltfFromMemory(bytes, "file.gltf", "/nonexistent"));
    }
}

// Every prefix of a GLB and single-byte corruptions anywhere in it: each
// either imports or throws DiagnosticError; anything else (another exception,
// a crash) fails the test. The damage is deterministic (a fixed seed).
TEST(BadFiles, TruncationsAndByteFlipsNeverCrash) {
    const std::vector<uint8_t> good = Valid().Glb();
    int errors = 0, imported = 0;
    const auto attempt = [&](const std::vector<uint8_t>& bytes) {
        try {
            ImportGltfFromMemory(bytes, "fuzz.glb", "/nonexistent");
            ++imported;
        } catch (const DiagnosticError&) {
            ++errors;
        }
    };
    for (size_t n = 0; n < good.size(); ++n)
        attempt(std::vector<uint8_t>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)));
    std::mt19937 rng(20261216);
    for (int i = 0; i < 2000; ++i) {
        std::vector<uint8_t> bytes = good;
        const size_t at = rng() % bytes.size();
        bytes[at] = static_cast<uint8_t>(rng());
        attempt(bytes);
    }
    EXPECT_GT(errors, 0);
    EXPECT_GT(imported, 0);  // many flips land in padding or harmless digits
}

}  // namespace
}  // namespace smear::gltf
