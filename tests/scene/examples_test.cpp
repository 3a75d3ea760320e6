// Every scene in scenes/ loads and validates; `smear validate` reports errors
// like a compiler; the command-line help is complete.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <vector>

#include "cli_support.h"
#include "scene/loader.h"

namespace smear {
namespace {
namespace fs = std::filesystem;
using test::Quote;
using test::RunSmear;
using test::TempDir;

std::vector<fs::path> ExampleScenes() {
    std::vector<fs::path> scenes;
    for (const auto& entry : fs::directory_iterator(fs::path(SMEAR_SOURCE_DIR) / "scenes"))
        if (entry.path().extension() == ".toml") scenes.push_back(entry.path());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

size_t CountLines(const std::string& text) {
    return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(ExampleScenes, EveryOneLoadsCleanly) {
    const std::vector<fs::path> scenes = ExampleScenes();
    ASSERT_GE(scenes.size(), 4u);  // three showcases and demo.toml
    for (const fs::path& path : scenes) {
        SCOPED_TRACE(path.string());
        scene::Scene s;
        ASSERT_NO_THROW(s = scene::LoadScene(path.string()));
        for (const Diagnostic& w : s.warnings) ADD_FAILURE() << w.ToString();
        EXPECT_FALSE(s.objects.empty());
        EXPECT_FALSE(s.lights.empty());
        for (const scene::Object& o : s.objects) {
            ASSERT_GE(o.mesh, 0) << o.name;
            EXPECT_GT(s.meshes[static_cast<size_t>(o.mesh)].TriangleCount(), 0u) << o.name;
        }
        // Each example's meshes stay small enough to keep in the repository;
        // the benchmark scene is the exception the render benchmark needs
        // (at least 200k triangles), capped at a few megabytes per mesh.
        const bool benchmark = path.filename() == "bench.toml";
        for (const scene::Mesh& m : s.meshes)
            EXPECT_LT(fs::file_size(m.path), (benchmark ? 5u * 1024u : 200u) * 1024u) << m.path;
    }
}

TEST(ExampleScenes, DemoIsTheSceneTheReadmeRenders) {
    const scene::Scene s = scene::LoadScene(std::string(SMEAR_SOURCE_DIR) + "/scenes/demo.toml");
    EXPECT_EQ(s.render.width, 640);
    EXPECT_EQ(s.render.height, 360);
    EXPECT_EQ(s.render.fps, 24.0);
    EXPECT_EQ(s.render.first_frame, 1);
    EXPECT_EQ(s.render.last_frame, 24);
    std::set<scene::Light::Type> lights;
    for (const scene::Light& l : s.lights) lights.insert(l.type);
    EXPECT_TRUE(lights.count(scene::Light::Type::Sphere));
    EXPECT_TRUE(lights.count(scene::Light::Type::Environment));
    ASSERT_GE(s.FindObject("top"), 0);
    ASSERT_GE(s.FindObject("dart"), 0);
    ASSERT_GE(s.FindObject("ground"), 0);
    const anim::Track& dart = s.objects[static_cast<size_t>(s.FindObject("dart"))].track;
    EXPECT_EQ(dart.settings().timing, anim::TimingMode::ArcLength);
    EXPECT_EQ(dart.settings().path, anim::PathKind::Centripetal);
    // Every frame's shutter interval lies inside the keyed span of the moving
    // objects, so no frame shows an object frozen by extrapolation.
    const double last_close = scene::ShutterIntervalForFrame(s.render, s.render.last_frame).close;
    for (const scene::Object& o : s.objects)
        if (o.track.keys().size() > 1) {
            EXPECT_GE(o.track.EndTime(), last_close) << o.name;
        }
}

TEST(ExampleScenes, TheSpinningTopTurnsForwardThroughEvery170DegreeKey) {
    // Each key turns the top 170 degrees further about one axis. Shortest-path
    // slerp must go forward through every step: half-way between keys the top
    // has turned 85 degrees from the earlier key, never -95.
    const scene::Scene s =
        scene::LoadScene(std::string(SMEAR_SOURCE_DIR) + "/scenes/spinning_top.toml");
    const anim::Track& top = s.objects[static_cast<size_t>(s.FindObject("top"))].track;
    ASSERT_GE(top.keys().size(), 3u);
    for (size_t i = 0; i + 1 < top.keys().size(); ++i) {
        const double t0 = top.keys()[i].time, t1 = top.keys()[i + 1].time;
        const anim::Quat q0 = top.keys()[i].rotation;
        const anim::Quat mid = top.Evaluate(0.5 * (t0 + t1)).rotation;
        // Relative rotation from the earlier key: q0^-1 * mid, its angle from w.
        const anim::Quat rel = glm::conjugate(q0) * mid;
        const double angle_deg = 2.0 * std::acos(std::min(1.0, std::abs(rel.w))) * 180.0 / M_PI;
        // acos near 85 degrees is well conditioned; 1e-9 deg covers the rounding.
        EXPECT_NEAR(angle_deg, 85.0, 1e-9) << "between keys " << i + 1 << " and " << i + 2;
        // Forward: the relative rotation's axis agrees with the keyed axis (+Y side).
        EXPECT_GT((rel.w < 0 ? -rel.y : rel.y), 0.0)
            << "between keys " << i + 1 << " and " << i + 2;
    }
}

TEST(ValidateCommand, SummarisesEveryObject) {
    TempDir dir("validate");
    for (const fs::path& path : ExampleScenes()) {
        SCOPED_TRACE(path.string());
        const scene::Scene s = scene::LoadScene(path.string());
        const test::RunResult r = RunSmear("validate " + Quote(path.string()), dir);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        // A header line, a camera line, then one line per object.
        EXPECT_EQ(CountLines(r.out), 2 + s.objects.size()) << r.out;
        for (const scene::Object& o : s.objects) {
            EXPECT_NE(r.out.find("object \"" + o.name + "\": "), std::string::npos) << o.name;
            if (o.mesh >= 0) {
                EXPECT_NE(r.out.find(std::to_string(
                                         s.meshes[static_cast<size_t>(o.mesh)].TriangleCount()) +
                                     " triangles"),
                          std::string::npos);
            }
        }
    }
}

TEST(ValidateCommand, ReportsEveryErrorWithItsPositionAndExitsOne) {
    TempDir dir("validate_errors");
    const std::string path = dir.Write("bad.toml",
                                       "format = 1\n"
                                       "[render]\n"
                                       "shuter = 0.5\n"
                                       "[camera]\n"
                                       "[[object]]\n"
                                       "name = \"top\"\n"
                                       "mesh = \"meshes/missing.obj\"\n"
                                       "  [[object.key]]\n"
                                       "  time = 1.0\n"
                                       "  [[object.key]]\n"
                                       "  time = 0.5\n");
    const test::RunResult r = RunSmear("validate " + Quote(path), dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.out.empty()) << r.out;
    const std::string expected_lines[] = {
        path + ":3:1: error: [render]: unknown key \"shuter\" (did you mean \"shutter\"?)\n",
        path + ":7:1: error: object \"top\": mesh file \"meshes/missing.obj\" not found",
        path + ":11:3: error: object \"top\" key 2: time 0.5 is not after key 1's time 1.0\n",
    };
    size_t at = 0;
    for (const std::string& line : expected_lines) {
        const size_t found = r.err.find(line, at);
        EXPECT_NE(found, std::string::npos) << "missing or out of order: " << line << "\nin:\n"
                                            << r.err;
        if (found != std::string::npos) at = found;
    }
    EXPECT_EQ(CountLines(r.err), 3u) << r.err;
}

TEST(ValidateCommand, InvalidTomlGetsTheParserPosition) {
    TempDir dir("validate_toml");
    const std::string path = dir.Write("syntax.toml", "[render]\nwidth = 640\nheight = [1, 2\n");
    const test::RunResult r = RunSmear("validate " + Quote(path), dir);
    EXPECT_EQ(r.exit_code, 1);
    // toml++ places the unterminated array's error at the end of line 3.
    EXPECT_EQ(
        r.err.rfind(path + ":3:16: error: Error while parsing array: encountered end-of-file", 0),
        0u)
        << r.err;
}

TEST(ValidateCommand, MissingSceneFile) {
    TempDir dir("validate_missing");
    const test::RunResult r = RunSmear("validate /nonexistent/x.toml", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "/nonexistent/x.toml: error: cannot open the scene file\n");
}

TEST(Help, ListsEveryCommandAndOption) {
    TempDir dir("help");
    const test::RunResult top = RunSmear("--help", dir);
    EXPECT_EQ(top.exit_code, 0);
    for (const char* word : {"validate", "sample", "--version"})
        EXPECT_NE(top.out.find(word), std::string::npos) << word << "\n" << top.out;
    const test::RunResult validate = RunSmear("validate --help", dir);
    EXPECT_EQ(validate.exit_code, 0);
    EXPECT_NE(validate.out.find("SCENE"), std::string::npos) << validate.out;
    const test::RunResult sample = RunSmear("sample --help", dir);
    EXPECT_EQ(sample.exit_code, 0);
    for (const char* word :
         {"SCENE", "--object", "--time", "--frame", "--range", "--format", "--local", "camera"})
        EXPECT_NE(sample.out.find(word), std::string::npos) << word << "\n" << sample.out;
}

}  // namespace
}  // namespace smear
