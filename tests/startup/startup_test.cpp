// smear links OpenEXR, Embree, TBB and cairo, not OpenImageIO: OpenImageIO's
// ~270 dependencies cost ~0.5 s and 130 MB at every start (the test suites,
// farm tasks and `smear sample` loops start smear thousands of times). It is
// loaded through libsmear_oiio_plugin.so only for a file in another format.
// These tests watch the dynamic loader (LD_DEBUG=files lists every library a
// process maps, at start or by dlopen), so re-linking OpenImageIO into smear
// fails them.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <regex>
#include <span>
#include <string>
#include <vector>

#include "../scene/cli_support.h"
#include "image/image_io.h"
#include "image/tonemap.h"

namespace smear {
namespace {

using test::Quote;
using test::RunResult;
using test::SceneDir;

// `smear ARGS` in `dir` with the loader reporting each library it maps to
// <dir>/ld.<pid>; `env` goes before the command.
struct Traced {
    RunResult run;
    std::string loader;  // LD_DEBUG's output
};

Traced TracedSmear(const std::string& args, const SceneDir& dir, const std::string& env = "") {
    const std::filesystem::path log = dir.path() / "ld";
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        if (entry.path().filename().string().rfind("ld.", 0) == 0)
            std::filesystem::remove(entry.path());
    const std::filesystem::path err = dir.path() / "stderr.txt";
    const std::string command = "cd " + Quote(dir.path().string()) + " && " + env +
                                " LD_DEBUG=files LD_DEBUG_OUTPUT=" + Quote(log.string()) + " " +
                                Quote(std::string(SMEAR_BINARY_DIR) + "/bin/smear") + " " + args +
                                " 2>" + Quote(err.string());
    Traced t;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return t;
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) t.run.out.append(buffer, n);
    const int status = ::pclose(pipe);
    t.run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    t.run.err = test::ReadFile(err);
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        if (entry.path().filename().string().rfind("ld.", 0) == 0)
            t.loader += test::ReadFile(entry.path());
    return t;
}

// A library the loader mapped, by its file name ("libOpenImageIO.so").
bool Mapped(const Traced& t, const std::string& library) {
    return std::regex_search(t.loader, std::regex("file=[^ ]*/?" + library + "[^ ]* \\["));
}

std::string WriteExr(const SceneDir& dir, const std::string& name, float value) {
    image::Image image = image::MakeImage(4, 2, {"R", "G", "B"});
    std::fill(image.pixels.begin(), image.pixels.end(), value);
    const std::string path = (dir.path() / name).string();
    image::WriteFloatExr(path, std::span<const image::Image>(&image, 1));
    return path;
}

std::string WritePng(const SceneDir& dir, const std::string& name) {
    const std::string path = (dir.path() / name).string();
    image::WritePngAtomic(path, 4, 2, std::vector<std::uint8_t>(4 * 2 * 3, 128));
    return path;
}

// Radiance RGBE, written by hand so this test needs no OpenImageIO: flat
// (not run-length encoded) scanlines, every pixel (128, 128, 128, 129) =
// 128/256 * 2^(129-128) = 1.0 in each channel.
std::string WriteHdr(const SceneDir& dir, const std::string& name) {
    std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n";
    for (int i = 0; i < 8; ++i) bytes += std::string{'\x80', '\x80', '\x80', '\x81'};
    return dir.Write(name, bytes);
}

std::string EnvironmentScene(const std::string& map) {
    return "format = 1\n"
           "[render]\nwidth = 16\nheight = 9\nfps = 12\nframes = [1, 1]\nspp = 1\n"
           "output = \"out/f.####.exr\"\n"
           "[camera]\nfov_deg = 40\nposition = [0.3, 0.3, 3]\n"
           "[[light]]\ntype = \"environment\"\nmap = \"" +
           map +
           "\"\n"
           "[[object]]\nname = \"tri\"\nmesh = \"meshes/tri.obj\"\n"
           "  [[object.key]]\n  time = 0\n"
           "  [[object.key]]\n  time = 1\n  position = [0.5, 0, 0]\n";
}

TEST(Startup, TheLoaderTraceSeesWhatSmearLinks) {
    // The check below is only as good as the trace: it must list smear's own
    // libraries, or an absent OpenImageIO would prove nothing.
    SceneDir dir("startup_trace");
    const Traced t = TracedSmear("--version", dir);
    EXPECT_EQ(t.run.exit_code, 0) << t.run.err;
    EXPECT_TRUE(Mapped(t, "libembree3.so")) << t.loader;
    EXPECT_TRUE(Mapped(t, "libOpenEXR")) << t.loader;
}

TEST(Startup, OnlyExrWorkNeverLoadsOpenImageIo) {
    SceneDir dir("startup_exr");
    const std::string a = WriteExr(dir, "a.exr", 0.5f);
    const std::string b = WriteExr(dir, "b.exr", 0.5f);
    dir.Write("scene.toml", EnvironmentScene(WriteExr(dir, "sky.exr", 1.0f)));
    const struct {
        std::string args;
        int exit_code;
    } cases[] = {
        {"--version", 0},
        {"diff --help", 0},
        {"diff " + Quote(a) + " " + Quote(b), 0},
        {"validate scene.toml", 0},
        {"render scene.toml --quiet", 0},
    };
    for (const auto& c : cases) {
        const Traced t = TracedSmear(c.args, dir);
        EXPECT_EQ(t.run.exit_code, c.exit_code) << c.args << "\n" << t.run.err;
        EXPECT_FALSE(t.loader.empty()) << c.args;
        EXPECT_FALSE(Mapped(t, "libOpenImageIO.so")) << c.args;
        EXPECT_FALSE(Mapped(t, "libsmear_oiio_plugin.so")) << c.args;
    }
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out/f.0001.exr"));
}

TEST(Startup, NonExrFilesLoadThePluginAndWork) {
    SceneDir dir("startup_plugin");
    const std::string a = WritePng(dir, "a.png");
    const std::string b = WritePng(dir, "b.png");
    const Traced diff = TracedSmear("diff " + Quote(a) + " " + Quote(b), dir);
    EXPECT_EQ(diff.run.exit_code, 0) << diff.run.err;
    EXPECT_TRUE(Mapped(diff, "libsmear_oiio_plugin.so")) << diff.loader;
    EXPECT_TRUE(Mapped(diff, "libOpenImageIO.so")) << diff.loader;

    dir.Write("scene.toml", EnvironmentScene(WriteHdr(dir, "sky.hdr")));
    const Traced render = TracedSmear("render scene.toml --quiet", dir);
    EXPECT_EQ(render.run.exit_code, 0) << render.run.err;
    EXPECT_TRUE(Mapped(render, "libOpenImageIO.so"));
    // The .hdr sky is 1.0 everywhere, so it must light the frame: an
    // unreadable map would have failed the render, a black one left zeros.
    const image::Image frame =
        image::ReadImageParts((dir.path() / "out/f.0001.exr").string()).front();
    const int r = frame.ChannelIndex("R");
    ASSERT_GE(r, 0);
    EXPECT_GT(frame.At(0, 0, r), 0.0f);
}

TEST(Startup, AMissingPluginNamesTheFileThatNeededIt) {
    SceneDir dir("startup_missing");
    const std::string png = WritePng(dir, "a.png");
    const std::string exr = WriteExr(dir, "a.exr", 0.5f);
    const std::string nowhere = (dir.path() / "no/libsmear_oiio_plugin.so").string();
    const std::string env = "SMEAR_OIIO_PLUGIN=" + Quote(nowhere);

    const Traced diff = TracedSmear("diff " + Quote(png) + " " + Quote(png), dir, env);
    EXPECT_EQ(diff.run.exit_code, 4) << diff.run.err;  // smear diff's "cannot read"
    for (const std::string& text : {png, std::string("cannot be loaded"), nowhere})
        EXPECT_NE(diff.run.err.find(text), std::string::npos) << text << "\n" << diff.run.err;

    dir.Write("scene.toml", EnvironmentScene(WriteHdr(dir, "sky.hdr")));
    const Traced render = TracedSmear("render scene.toml --quiet", dir, env);
    EXPECT_EQ(render.run.exit_code, 1);
    EXPECT_NE(render.run.err.find("sky.hdr"), std::string::npos) << render.run.err;
    EXPECT_NE(render.run.err.find("cannot be loaded"), std::string::npos) << render.run.err;

    // EXR needs no plugin.
    const Traced exr_diff = TracedSmear("diff " + Quote(exr) + " " + Quote(exr), dir, env);
    EXPECT_EQ(exr_diff.run.exit_code, 0) << exr_diff.run.err;
}

}  // namespace
}  // namespace smear
