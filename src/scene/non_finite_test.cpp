// NaN and Inf anywhere in a scene are rejected at load, at the position of
// the key that holds them (TOML spells them nan, inf, -inf; an OBJ or .mtl
// number too large for a float reads as Inf). One row per place a number can
// sit; docs/robustness.md lists the same table.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/loader.h"
#include "scene/obj.h"
#include "util/test_temp_dir.h"

namespace smear::scene {
namespace {
namespace fs = std::filesystem;

constexpr const char* kPrefix = "format = 1\n[camera]\nfov_deg = 40\n";

struct NonFiniteCase {
    const char* name;
    // Appended to kPrefix unless it starts with "format". '@' marks where the
    // first error must point (removed before loading).
    const char* text;
    const char* message_part;
};

const NonFiniteCase kCases[] = {
    {"fps", "[render]\n@fps = nan\n", "\"fps\" must be a finite number, got nan"},
    {"shutter", "[render]\n@shutter = inf\n", "\"shutter\" must be a finite number, got inf"},
    {"rolling shutter", "[render]\n@rolling_shutter = -inf\n", "must be a finite number"},
    {"shutter table element", "[render]\nshutter_curve = { @table = [0, nan, 1] }\n",
     "\"table\" element 2 must be finite, got nan"},
    {"camera fov", "format = 1\n[camera]\n@fov_deg = nan\n", "\"fov_deg\" must be a finite"},
    {"camera position", "format = 1\n[camera]\nfov_deg = 40\n@position = [0, nan, 5]\n",
     "camera: \"position\" element 2 must be finite, got nan"},
    {"camera look_at",
     "format = 1\n[camera]\nfov_deg = 40\n  [[camera.key]]\n  @look_at = [inf, 0, 0]\n",
     "\"look_at\" element 1 must be finite, got inf"},
    {"camera up", "format = 1\n[camera]\nfov_deg = 40\n@up = [0, -inf, 0]\n",
     "\"up\" element 2 must be finite"},
    {"material colour", "[[material]]\nname = \"m\"\n@color = [nan, 0, 0]\n",
     "material \"m\": \"color\" element 1 must be finite"},
    {"emission strength", "[[material]]\nname = \"m\"\ntype = \"emissive\"\n@strength = inf\n",
     "\"strength\" must be a finite number, got inf"},
    {"emission times strength overflows",
     "[[material]]\nname = \"m\"\ntype = \"emissive\"\nemission = [1e300, 1, 1]\n@strength = "
     "1e10\n",
     "emission [1e+300, 1.0, 1.0] x strength 10000000000.0 overflows to infinity"},
    {"glass ior", "[[material]]\nname = \"m\"\ntype = \"glass\"\n@ior = nan\n",
     "\"ior\" must be a finite number"},
    {"metal roughness", "[[material]]\nname = \"m\"\ntype = \"metal\"\n@roughness = nan\n",
     "\"roughness\" must be a finite number"},
    {"light position", "[[light]]\ntype = \"sphere\"\n@position = [0, 0, nan]\n",
     "\"position\" element 3 must be finite"},
    {"light power", "[[light]]\ntype = \"sphere\"\n@power = inf\n", "\"power\" must be a finite"},
    {"light direction", "[[light]]\ntype = \"directional\"\n@direction = [0, nan, 0]\n",
     "\"direction\" element 2 must be finite"},
    {"light angle", "[[light]]\ntype = \"directional\"\n@angle_deg = nan\n",
     "\"angle_deg\" must be a finite"},
    {"environment intensity", "[[light]]\ntype = \"environment\"\n@intensity = inf\n",
     "\"intensity\" must be a finite"},
    {"key time", "[[object]]\nname = \"o\"\n  [[object.key]]\n  @time = nan\n",
     "object \"o\" key 1: \"time\" must be a finite number, got nan"},
    {"key frame", "[[object]]\nname = \"o\"\n  [[object.key]]\n  @frame = inf\n",
     "\"frame\" must be a finite number, got inf"},
    {"key position", "[[object]]\nname = \"o\"\n  [[object.key]]\n  @position = [1, 2, nan]\n",
     "object \"o\" key 1: \"position\" element 3 must be finite, got nan"},
    {"static position", "[[object]]\nname = \"o\"\n@position = [-inf, 0, 0]\n",
     "\"position\" element 1 must be finite, got -inf"},
    {"rotation axis",
     "[[object]]\nname = \"o\"\nrotation = { @axis = [nan, 1, 0], angle_deg = 9 }\n",
     "\"axis\" element 1 must be finite"},
    {"rotation angle",
     "[[object]]\nname = \"o\"\nrotation = { axis = [0, 1, 0], @angle_deg = inf }\n",
     "\"angle_deg\" must be a finite number, got inf"},
    {"euler angles", "[[object]]\nname = \"o\"\nrotation = { @euler_deg = [0, nan, 0] }\n",
     "\"euler_deg\" element 2 must be finite"},
    {"quaternion", "[[object]]\nname = \"o\"\nrotation = { @quat_wxyz = [1, 0, 0, nan] }\n",
     "\"quat_wxyz\" element 4 must be finite"},
    {"matrix row",
     "[[object]]\nname = \"o\"\nrotation = { @matrix = [[1, 0, 0], [0, inf, 0], [0, 0, 1]] }\n",
     "\"matrix\" row 2 element 2 must be finite, got inf"},
    {"uniform scale", "[[object]]\nname = \"o\"\n@scale = nan\n",
     "\"scale\" must be a finite number, got nan"},
    {"scale vector", "[[object]]\nname = \"o\"\n@scale = [1, inf, 1]\n",
     "\"scale\" element 2 must be finite"},
    {"tcb", "[[object]]\nname = \"o\"\npath = \"tcb\"\n  [[object.key]]\n  @tcb = [0, nan, 0]\n",
     "\"tcb\" element 2 must be finite"},
    {"tension", "[[object]]\nname = \"o\"\npath = \"tcb\"\n  [[object.key]]\n  @tension = nan\n",
     "\"tension\" must be a finite number"},
    {"bezier tangent",
     "[[object]]\nname = \"o\"\npath = \"bezier\"\n  [[object.key]]\n  @tangent_out = [0, 0, "
     "inf]\n",
     "\"tangent_out\" element 3 must be finite"},
    {"follow-path up",
     "[[object]]\nname = \"o\"\norientation = \"follow-path\"\n@up = [nan, 1, 0]\n"
     "  [[object.key]]\n  time = 0\n  [[object.key]]\n  time = 1\n  position = [1, 0, 0]\n",
     "\"up\" element 1 must be finite"},
    {"bank",
     "[[object]]\nname = \"o\"\norientation = \"follow-path\"\n@bank_deg = inf\n"
     "  [[object.key]]\n  time = 0\n  [[object.key]]\n  time = 1\n  position = [1, 0, 0]\n",
     "\"bank_deg\" must be a finite number, got inf"},
    {"trapezoid fraction",
     "[[object]]\nname = \"o\"\ntiming = \"arc-length\"\nspeed = { type = \"trapezoid\", "
     "@accelerate = nan }\n"
     "  [[object.key]]\n  time = 0\n  [[object.key]]\n  time = 1\n  position = [1, 0, 0]\n",
     "\"accelerate\" must be a finite number"},
    {"speed table point",
     "[[object]]\nname = \"o\"\ntiming = \"arc-length\"\n"
     "speed = { type = \"table\", @points = [[0, 1], [0.5, nan], [1, 1]] }\n"
     "  [[object.key]]\n  time = 0\n  [[object.key]]\n  time = 1\n  position = [1, 0, 0]\n",
     "\"points\" entry 2 element 2 must be finite, got nan"},
};

class NonFinite : public ::testing::Test {
protected:
    test::TempDir dir_{"nonfinite"};
};

TEST_F(NonFinite, EveryNumberInASceneIsRejectedAtItsKey) {
    static_assert(std::size(kCases) >= 30);
    for (const NonFiniteCase& c : kCases) {
        SCOPED_TRACE(c.name);
        std::string text = c.text;
        if (text.rfind("format", 0) != 0) text = kPrefix + text;
        const size_t at = text.find('@');
        ASSERT_NE(at, std::string::npos) << "case without an @ marker";
        const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
        const int column = static_cast<int>(at - text.rfind('\n', at));
        text.erase(at, 1);
        const fs::path path = dir_ / "scene.toml";
        std::ofstream(path, std::ios::trunc) << text;
        try {
            (void)LoadScene(path.string());
            ADD_FAILURE() << "loaded without an error";
        } catch (const DiagnosticError& e) {
            ASSERT_FALSE(e.diagnostics().empty());
            const Diagnostic& first = e.diagnostics().front();
            EXPECT_EQ(first.loc.file, path.string());
            EXPECT_EQ(first.loc.line, line) << first.ToString();
            EXPECT_EQ(first.loc.column, column) << first.ToString();
            EXPECT_NE(first.message.find(c.message_part), std::string::npos)
                << first.ToString() << "\n  expected to contain: " << c.message_part;
        }
    }
}

// OBJ and .mtl numbers beyond float range read as Inf (tinyobjloader
// converts through float). Found by fuzz/obj_fuzzer for normals: the
// regression input is fuzz/regressions/obj/non_finite_normal.
TEST(NonFiniteObj, VerticesNormalsUvsAndMtlValuesAreRejected) {
    constexpr const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    struct ObjCase {
        const char* name;
        std::string obj, mtl;
        const char* message_part;
    };
    const ObjCase cases[] = {
        {"vertex", std::string(kTriangle) + "v 1e999 0 0\nf 1 2 3\n", "",
         "vertex 4 has a non-finite coordinate"},
        {"normal", std::string(kTriangle) + "vn 0 0 1\nvn 0 -1e999 0\nf 1//2 2//1 3//1\n", "",
         "normal 2 has a non-finite component"},
        {"uv", std::string(kTriangle) + "vt 0 1e999\nf 1/1 2/1 3/1\n", "",
         "texture coordinate 1 has a non-finite component"},
        {"mtl diffuse", "mtllib m.mtl\n" + std::string(kTriangle) + "usemtl red\nf 1 2 3\n",
         "newmtl red\nKd 1 1e999 0\n", ".mtl material \"red\": Kd is not finite"},
        {"mtl ior", "mtllib m.mtl\n" + std::string(kTriangle) + "usemtl g\nf 1 2 3\n",
         "newmtl g\nd 0.5\nNi -1e999\n", ".mtl material \"g\": Ni is not finite"},
    };
    for (const ObjCase& c : cases) {
        SCOPED_TRACE(c.name);
        Mesh mesh;
        std::vector<Diagnostic> messages;
        EXPECT_FALSE(LoadObjMeshFromString(c.obj, c.mtl, "bad.obj", &mesh, &messages));
        bool found = false;
        for (const Diagnostic& d : messages) {
            if (d.severity == Severity::Error &&
                d.message.find(c.message_part) != std::string::npos) {
                found = true;
                EXPECT_EQ(d.loc.file, "bad.obj");
            }
        }
        EXPECT_TRUE(found) << (messages.empty() ? std::string("no messages")
                                                : messages.front().ToString());
        EXPECT_TRUE(mesh.positions.empty());
    }
}

}  // namespace
}  // namespace smear::scene
