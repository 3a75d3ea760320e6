// Resource limits at load (util/limits.h): each request over a limit is an
// error at the key that asks, naming the limit and the flag that raises it;
// raising the limit lets the same scene load.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "scene/loader.h"
#include "util/test_temp_dir.h"

namespace smear::scene {
namespace {
namespace fs = std::filesystem;

constexpr const char* kPrefix = "format = 1\n[camera]\nfov_deg = 40\n";

std::string Keys(int count) {
    std::string text = "[[object]]\nname = \"o\"\n";
    for (int i = 0; i < count; ++i)
        text += "  [[object.key]]\n  time = " + std::to_string(i) + "\n";
    return text;
}

struct LimitCase {
    const char* name;
    std::string text;  // appended to kPrefix
    int line;          // of the first error
    const char* message;
    std::function<void(ResourceLimits&)> tighten;  // the limit the case runs under
    std::function<void(ResourceLimits&)> raise;    // a limit under which it loads
};

class Limits : public ::testing::Test {
protected:
    void SetUp() override {
        // Two triangles.
        dir_.Write("meshes/quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
        // Just over 1 MB, almost all of it a comment.
        dir_.Write("meshes/padded.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n#" +
                                            std::string((1 << 20) + 16, 'x') + "\n");
    }
    std::string Write(const std::string& text) const { return dir_.Write("scene.toml", text); }
    test::TempDir dir_{"limits"};
};

TEST_F(Limits, EachLimitFailsAtTheKeyNamingTheFlagAndRaisingItLoads) {
    const auto none = [](ResourceLimits&) {};
    const LimitCase cases[] = {
        {"a hundred million pixels", "[render]\nwidth = 10000\nheight = 10000\n", 5,
         "[render]: width x height = 10000 x 10000 is 100000000 pixels, over the limit of "
         "33554432 pixels (raise it with --max-pixels)",
         none, [](ResourceLimits& l) { l.max_pixels = 100000000; }},
        {"pixels from the default width", "[render]\nheight = 100\n", 5,
         "width x height = 640 x 100 is 64000 pixels, over the limit of 1000 pixels",
         [](ResourceLimits& l) { l.max_pixels = 1000; },
         [](ResourceLimits& l) { l.max_pixels = 64000; }},
        {"spp", "[render]\nspp = 2000000\n", 5,
         "[render]: \"spp\" is 2000000, over the limit of 1048576 (raise it with --max-spp)", none,
         [](ResourceLimits& l) { l.max_spp = 2000000; }},
        {"frames", "[render]\nframes = [1, 200000]\n", 5,
         "\"frames\" [1, 200000] is 200000 frames, over the limit of 100000 frames (raise it "
         "with --max-frames)",
         none, [](ResourceLimits& l) { l.max_frames = 200000; }},
        {"keys", Keys(4), 6,
         "object \"o\": the track is 4 keys, over the limit of 3 keys (raise it with --max-keys)",
         [](ResourceLimits& l) { l.max_keys = 3; }, [](ResourceLimits& l) { l.max_keys = 4; }},
        {"triangles", "[[object]]\nname = \"a\"\nmesh = \"meshes/quad.obj\"\n", 6,
         "object \"a\": with mesh \"meshes/quad.obj\" (2 triangles) the scene's triangle count is "
         "2 triangles, over the limit of 1 triangles (raise it with --max-triangles)",
         [](ResourceLimits& l) { l.max_triangles = 1; },
         [](ResourceLimits& l) { l.max_triangles = 2; }},
        {"mesh file size", "[[object]]\nname = \"a\"\nmesh = \"meshes/padded.obj\"\n", 6,
         "object \"a\": mesh file \"meshes/padded.obj\" is 2 MB, over the limit of 1 MB (raise it "
         "with --max-file-mb)",
         [](ResourceLimits& l) { l.max_file_mb = 1; },
         [](ResourceLimits& l) { l.max_file_mb = 2; }},
    };
    for (const LimitCase& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string path = Write(kPrefix + c.text);
        LoadOptions options;
        c.tighten(options.limits);
        try {
            (void)LoadScene(path, options);
            ADD_FAILURE() << "loaded without an error";
        } catch (const DiagnosticError& e) {
            ASSERT_FALSE(e.diagnostics().empty());
            const Diagnostic& first = e.diagnostics().front();
            EXPECT_EQ(first.loc.line, c.line) << first.ToString();
            EXPECT_NE(first.message.find(c.message), std::string::npos)
                << first.ToString() << "\n  expected to contain: " << c.message;
        }
        c.raise(options.limits);
        EXPECT_NO_THROW((void)LoadScene(path, options));
    }
}

TEST_F(Limits, TrianglesCountOverEveryMeshOfTheScene) {
    // 2 + 2 triangles, but the same file twice loads once: 2 in all.
    const std::string twice =
        Write(std::string(kPrefix) + "[[object]]\nname = \"a\"\nmesh = \"meshes/quad.obj\"\n" +
              "[[object]]\nname = \"b\"\nmesh = \"meshes/quad.obj\"\n");
    LoadOptions options;
    options.limits.max_triangles = 3;
    EXPECT_NO_THROW((void)LoadScene(twice, options));
    // 2 + 1 triangles over a limit of 2: the second mesh is the one at fault.
    const std::string two_meshes =
        Write(std::string(kPrefix) + "[[object]]\nname = \"a\"\nmesh = \"meshes/quad.obj\"\n" +
              "[[object]]\nname = \"b\"\nmesh = \"meshes/padded.obj\"\n");
    options.limits.max_triangles = 2;
    try {
        (void)LoadScene(two_meshes, options);
        ADD_FAILURE() << "loaded without an error";
    } catch (const DiagnosticError& e) {
        EXPECT_EQ(e.diagnostics().front().loc.line, 9) << e.what();
        EXPECT_NE(e.diagnostics().front().message.find("scene's triangle count is 3 triangles"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(Limits, SceneFileOverTheLimitIsRefusedBeforeParsing) {
    const std::string path =
        Write(std::string(kPrefix) + "#" + std::string((1 << 20) + 16, 'x') + "\n");
    LoadOptions options;
    options.limits.max_file_mb = 1;
    try {
        (void)LoadScene(path, options);
        ADD_FAILURE() << "loaded without an error";
    } catch (const DiagnosticError& e) {
        EXPECT_EQ(e.diagnostics().front().ToString(),
                  path +
                      ": error: the scene file is 2 MB, over the limit of 1 MB (raise it with "
                      "--max-file-mb)");
    }
    options.limits.max_file_mb = 2;
    EXPECT_NO_THROW((void)LoadScene(path, options));
}

TEST_F(Limits, AStreamThatNeverEndsStopsAtTheFileLimit) {
    // /dev/zero has no size to check up front: reading stops one chunk past
    // the limit instead of filling memory.
    LoadOptions options;
    options.limits.max_file_mb = 1;
    try {
        (void)LoadScene("/dev/zero", options);
        ADD_FAILURE() << "loaded without an error";
    } catch (const DiagnosticError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "the scene file (read so far) is 2 MB, over the limit of 1 MB"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace smear::scene
