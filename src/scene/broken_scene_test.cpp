// Table of broken scene files: each must fail with exactly the expected
// errors, the first at the expected line:column and naming the key at fault.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/loader.h"
#include "util/test_temp_dir.h"

namespace smear::scene {
namespace {
namespace fs = std::filesystem;

// Most cases start from this valid prefix, so their own text begins on line 4.
constexpr const char* kPrefix = "format = 1\n[camera]\nfov_deg = 40\n";

struct BrokenCase {
    const char* name;
    const char* text;  // appended to kPrefix unless `standalone`
    int line;
    int column;
    const char* message_part;  // the key and what is wrong with it
    size_t error_count = 1;
    bool standalone = false;
};

const BrokenCase kCases[] = {
    {"toml syntax error", "[render]\nwidth = = 3\n", 5, 9, "Error while parsing"},
    {"unknown table with suggestion", "[rendr]\nwidth = 64\n", 4, 2,
     "unknown key \"rendr\" (did you mean \"render\"?)"},
    {"unknown render key with suggestion", "[render]\nshuter = 0.5\n", 5, 1,
     "[render]: unknown key \"shuter\" (did you mean \"shutter\"?)"},
    {"negative spp", "[render]\nspp = -4\n", 5, 1, "\"spp\" must be in [1, 1048576], got -4"},
    {"fps zero", "[render]\nfps = 0\n", 5, 1, "\"fps\" must be in (0.0, 10000.0], got 0.0"},
    {"shutter above one", "[render]\nshutter = 1.5\n", 5, 1,
     "\"shutter\" must be in [0.0, 1.0], got 1.5"},
    {"shutter not finite", "[render]\nshutter = nan\n", 5, 1,
     "\"shutter\" must be a finite number, got nan"},
    {"frames reversed", "[render]\nframes = [48, 1]\n", 5, 1, "\"frames\" [48, 1] is reversed"},
    {"width as string", "[render]\nwidth = \"640\"\n", 5, 1,
     "\"width\" must be an integer, got string \"640\""},
    {"spp as float", "[render]\nspp = 64.0\n", 5, 1,
     "\"spp\" must be an integer, got floating-point 64.0"},
    {"negative max_bounces", "[render]\nmax_bounces = -1\n", 5, 1,
     "\"max_bounces\" must be in [0, 1024], got -1"},
    {"shutter_position typo", "[render]\nshutter_position = \"centre\"\n", 5, 1,
     "\"shutter_position\" must be one of \"start\", \"center\", \"end\", got \"centre\" (did you "
     "mean \"center\"?)"},
    {"format 2", "format = 2\n[camera]\n", 1, 1, "unsupported \"format\" 2", 1, true},
    {"missing camera", "format = 1\n[render]\nspp = 4\n", 1, 1, "missing [camera] table", 1, true},
    {"fov 180", "[camera]\nfov_deg = 180\n", 2, 1,
     "camera: \"fov_deg\" must be less than 180, got 180.0", 1, true},
    {"look_at is the camera position", "[camera]\nposition = [1, 2, 3]\nlook_at = [1, 2, 3]\n", 3,
     1, "\"look_at\" [1.0, 2.0, 3.0] is the camera position itself", 1, true},
    {"scale in a camera key", "[camera]\n  [[camera.key]]\n  position = [0, 0, 5]\n  scale = 2\n",
     4, 3, "camera key 1: unknown key \"scale\"", 1, true},
    {"object as a single table", "[object]\nname = \"a\"\n", 4, 2,
     "\"object\" must be an array of tables"},
    {"object without a name", "[[object]]\nmesh = \"meshes/tri.obj\"\n", 4, 1,
     "object 1: missing required key \"name\""},
    {"key time not after the previous",
     "[[object]]\nname = \"top\"\n  [[object.key]]\n  time = 1.0\n  [[object.key]]\n  time = 0.5\n",
     9, 3, "object \"top\" key 2: time 0.5 is not after key 1's time 1.0"},
    {"key frame not after the previous",
     "[[object]]\nname = \"top\"\n  [[object.key]]\n  frame = 24\n  [[object.key]]\n  frame = 24\n",
     9, 3,
     "object \"top\" key 2: frame 24.0 (time 1.0) is not after key 1's frame 24.0 (time 1.0)"},
    {"key missing its time",
     "[[object]]\nname = \"top\"\n  [[object.key]]\n  time = 0\n  [[object.key]]\n  position = [1, "
     "0, 0]\n",
     8, 3, "object \"top\" key 2: missing required key \"time\""},
    {"time and frame together",
     "[[object]]\nname = \"o\"\n  [[object.key]]\n  time = 0\n  frame = 0\n", 8, 3,
     "object \"o\" key 1: give either \"time\" or \"frame\", not both"},
    {"key typo with suggestion",
     "[[object]]\nname = \"o\"\n  [[object.key]]\n  posiiton = [0, 0, 0]\n", 7, 3,
     "object \"o\" key 1: unknown key \"posiiton\" (did you mean \"position\"?)"},
    {"position of two numbers", "[[object]]\nname = \"o\"\nposition = [1, 2]\n", 6, 1,
     "object \"o\": \"position\" must have 3 numbers [x, y, z], got 2"},
    {"missing mesh file", "[[object]]\nname = \"o\"\nmesh = \"meshes/nope.obj\"\n", 6, 1,
     "object \"o\": mesh file \"meshes/nope.obj\" not found"},
    {"mesh without faces", "[[object]]\nname = \"o\"\nmesh = \"meshes/empty.obj\"\n", 6, 1,
     "object \"o\": could not load mesh \"meshes/empty.obj\"", 2},
    {"unknown material with suggestion",
     "[[material]]\nname = \"red\"\n[[object]]\nname = \"o\"\nmesh = \"meshes/tri.obj\"\nmaterial "
     "= \"redd\"\n",
     9, 1, "object \"o\": unknown material \"redd\" (did you mean \"red\"?)"},
    {"duplicate material names", "[[material]]\nname = \"m\"\n[[material]]\nname = \"m\"\n", 7, 1,
     "material name \"m\" is already used at line 5"},
    {"key of another material type", "[[material]]\nname = \"m\"\ntype = \"diffuse\"\nior = 1.5\n",
     7, 1, "material \"m\": \"ior\" is not used by diffuse materials (only by glass)"},
    {"diffuse colour above one", "[[material]]\nname = \"m\"\ncolor = [1.5, 0, 0]\n", 6, 1,
     "\"color\" components must be in [0, 1.0], got [1.5, 0.0, 0.0]"},
    {"light without type", "[[light]]\nposition = [0, 1, 0]\n", 4, 1,
     "light 1: missing required key \"type\""},
    {"sphere light with zero radius", "[[light]]\ntype = \"sphere\"\nradius = 0\n", 6, 1,
     "light 1: \"radius\" must be greater than 0.0, got 0.0"},
    {"two environment lights",
     "[[light]]\ntype = \"environment\"\n[[light]]\ntype = \"environment\"\n", 7, 1,
     "a scene has at most one environment light; another is at line 4"},
    {"zero-length quaternion",
     "[[object]]\nname = \"o\"\nrotation = { quat_wxyz = [0, 0, 0, 0] }\n", 6, 14,
     "quaternion quat_wxyz has zero length"},
    {"zero-length axis",
     "[[object]]\nname = \"o\"\nrotation = { axis = [0, 0, 0], angle_deg = 10 }\n", 6, 14,
     "object \"o\" rotation: rotation axis [0.0, 0.0, 0.0] has zero length"},
    {"scaling matrix",
     "[[object]]\nname = \"o\"\nrotation = { matrix = [[2, 0, 0], [0, 2, 0], [0, 0, 2]] }\n", 6, 14,
     "\"matrix\" is not a rotation: its columns have lengths [2.0, 2.0, 2.0]; put scale in the "
     "key's \"scale\""},
    {"mirroring matrix",
     "[[object]]\nname = \"o\"\nrotation = { matrix = [[-1, 0, 0], [0, 1, 0], [0, 0, 1]] }\n", 6,
     14, "\"matrix\" is not a rotation: its determinant is -1.0"},
    {"two rotation forms",
     "[[object]]\nname = \"o\"\nrotation = { quat_wxyz = [1, 0, 0, 0], euler_deg = [0, 0, 0] }\n",
     6, 1, "\"rotation\" must use exactly one of"},
    {"bad euler order",
     "[[object]]\nname = \"o\"\nrotation = { euler_deg = [0, 0, 0], order = \"XYX\" }\n", 6, 37,
     "\"order\" must be one of \"XYZ\""},
    {"negative scale", "[[object]]\nname = \"o\"\nscale = -1\n", 6, 1,
     "object \"o\": \"scale\" must be positive, got -1.0"},
    {"speed without arc-length", "[[object]]\nname = \"o\"\nspeed = \"ease-in-out\"\n", 6, 1,
     "\"speed\" only applies with timing = \"arc-length\""},
    {"path typo", "[[object]]\nname = \"o\"\npath = \"centripedal\"\n", 6, 1,
     "(did you mean \"centripetal\"?)"},
    {"tcb on a centripetal path", "[[object]]\nname = \"o\"\n  [[object.key]]\n  tcb = [0, 0, 0]\n",
     7, 3, "object \"o\" key 1: \"tcb\" only applies with path = \"tcb\""},
    {"duplicate object names", "[[object]]\nname = \"a\"\n[[object]]\nname = \"a\"\n", 7, 1,
     "duplicate object name \"a\" (first used at line 5)"},
    {"object named camera", "[[object]]\nname = \"camera\"\n", 5, 1, "\"camera\" is reserved"},
    {"unknown parent with suggestion",
     "[[object]]\nname = \"base\"\n[[object]]\nname = \"arm\"\nparent = \"bse\"\n", 8, 1,
     "object \"arm\": unknown parent \"bse\" (did you mean \"base\"?)"},
    {"parent cycle",
     "[[object]]\nname = \"a\"\nparent = \"b\"\n[[object]]\nname = \"b\"\nparent = "
     "\"c\"\n[[object]]\nname = \"c\"\n"
     "parent = \"a\"\n",
     6, 1, "object \"a\": the parent chain is a cycle: \"a\" -> \"b\" -> \"c\" -> \"a\""},
    {"own parent", "[[object]]\nname = \"a\"\nparent = \"a\"\n", 6, 1,
     "object \"a\" cannot be its own parent"},
};

class BrokenScenes : public ::testing::Test {
protected:
    void SetUp() override {
        dir_.Write("meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        dir_.Write("meshes/empty.obj", "v 0 0 0\n");
    }
    test::TempDir dir_{"broken"};
};

TEST_F(BrokenScenes, EachFailsAtTheKeyItNames) {
    static_assert(std::size(kCases) >= 25);
    for (const BrokenCase& c : kCases) {
        SCOPED_TRACE(c.name);
        const fs::path path = dir_ / "broken.toml";
        std::ofstream(path, std::ios::trunc) << (c.standalone ? "" : kPrefix) << c.text;
        try {
            (void)LoadScene(path.string());
            ADD_FAILURE() << "loaded without an error";
        } catch (const DiagnosticError& e) {
            ASSERT_FALSE(e.diagnostics().empty());
            const Diagnostic& first = e.diagnostics().front();
            EXPECT_EQ(e.diagnostics().size(), c.error_count) << e.what();
            EXPECT_EQ(first.severity, Severity::Error);
            EXPECT_EQ(first.loc.file, path.string());
            EXPECT_EQ(first.loc.line, c.line) << first.ToString();
            EXPECT_EQ(first.loc.column, c.column) << first.ToString();
            EXPECT_NE(first.message.find(c.message_part), std::string::npos)
                << first.ToString() << "\n  expected to contain: " << c.message_part;
            // The whole line reads like a compiler's.
            EXPECT_EQ(first.ToString().rfind(
                          fmt::format("{}:{}:{}: error: ", path.string(), c.line, c.column), 0),
                      0u);
        }
    }
}

// Loading never crashes or accepts garbage: every prefix of a valid scene
// either loads or throws DiagnosticError.
TEST_F(BrokenScenes, TruncatedFilesFailCleanly) {
    const std::string valid =
        std::string(kPrefix) +
        "[render]\nframes = [1, 4]\n[[object]]\nname = \"o\"\nmesh = \"meshes/tri.obj\"\n"
        "  [[object.key]]\n  time = 0\n  rotation = { axis = [0, 1, 0], angle_deg = 30 }\n"
        "  [[object.key]]\n  time = 1\n  position = [1, 2, 3]\n";
    int loaded = 0, rejected = 0;
    for (size_t n = 0; n <= valid.size(); ++n) {
        const fs::path path = dir_ / "cut.toml";
        std::ofstream(path, std::ios::trunc) << valid.substr(0, n);
        try {
            (void)LoadScene(path.string());
            ++loaded;
        } catch (const DiagnosticError& e) {
            ++rejected;
            for (const Diagnostic& d : e.diagnostics()) EXPECT_FALSE(d.message.empty());
        }
    }
    EXPECT_GT(loaded, 0);
    EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace smear::scene
