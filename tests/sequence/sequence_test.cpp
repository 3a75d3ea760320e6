// `smear render` over frame sequences, driven through the real binary: frame
// ranges and patterns, farm chunks, --resume, interruption, progress, --stats,
// --png and --preview. The scenes are tiny (32x18 pixels, 1 sample) so each
// run costs about the binary's start-up time.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../scene/cli_support.h"
#include "image/image_io.h"
#include "image/tonemap.h"

namespace smear {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Quote;
using test::RunResult;
using test::SceneDir;

const std::string kSmear = std::string(SMEAR_BINARY_DIR) + "/bin/smear";

// Two objects on the test triangle, one static and one moving, a moving
// camera and an environment light; frames 1-4 at 12 fps.
std::string TinyScene(int first = 1, int last = 4) {
    return "format = 1\n"
           "[render]\nwidth = 32\nheight = 18\nfps = 12\nframes = [" +
           std::to_string(first) + ", " + std::to_string(last) +
           "]\nspp = 1\nshutter = 0.5\noutput = \"out/f.####.exr\"\n"
           "[camera]\nfov_deg = 40\n"
           "  [[camera.key]]\n  time = 0.0\n  position = [0.3, 0.4, 3]\n  look_at = [0.3, 0.4, 0]\n"
           "  [[camera.key]]\n  time = 1.0\n  position = [0.5, 0.4, 3]\n  look_at = [0.5, 0.4, 0]\n"
           "[[light]]\ntype = \"environment\"\ncolor = [1, 1, 1]\nintensity = 1\n"
           "[[object]]\nname = \"still\"\nmesh = \"meshes/tri.obj\"\n"
           "[[object]]\nname = \"mover\"\nmesh = \"meshes/tri.obj\"\n"
           "  [[object.key]]\n  time = 0.0\n  position = [-0.5, 0, -0.5]\n"
           "  [[object.key]]\n  time = 1.0\n  position = [0.5, 0, -0.5]\n";
}

class Sequence : public ::testing::Test {
protected:
    Sequence() : dir_("sequence"), scene_(dir_.Write("scene.toml", TinyScene())) {}

    // `smear render SCENE ARGS`; ARGS are already shell-quoted where needed.
    RunResult Render(const std::string& args, const std::string& env = "") const {
        return RunSmearWith(env, "render " + Quote(scene_) + " " + args);
    }
    RunResult RunSmearWith(const std::string& env, const std::string& args) const {
        const fs::path err_file = dir_.path() / "stderr.txt";
        const std::string command = "cd " + Quote(dir_.path().string()) + " && " + env + " " +
                                    Quote(kSmear) + " " + args + " 2>" + Quote(err_file.string());
        return test::RunCommandLine(command, err_file);
    }

    fs::path Path(const std::string& name) const { return dir_.path() / name; }

    // Visible files under `folder` (relative to the test folder), sorted.
    std::vector<std::string> Files(const std::string& folder) const {
        std::vector<std::string> names;
        std::error_code ec;
        for (const auto& e : fs::recursive_directory_iterator(Path(folder), ec))
            if (e.is_regular_file()) names.push_back(fs::relative(e.path(), Path(folder)).string());
        std::sort(names.begin(), names.end());
        return names;
    }

    json Stats(const std::string& name) const { return json::parse(test::ReadFile(Path(name))); }

    SceneDir dir_;
    std::string scene_;
};

std::string FrameOf(const std::string& exr) {
    return image::ReadImageParts(exr).front().attributes.at("smear/frame");
}

std::vector<int> FramesIn(const json& stats, const std::string& status) {
    std::vector<int> frames;
    for (const json& f : stats["frames"])
        if (f["status"] == status) frames.push_back(f["frame"].get<int>());
    return frames;
}

// --- Frame ranges, steps and output patterns -------------------------------

TEST_F(Sequence, RangesStepsAndPatternsNameTheExpectedFiles) {
    struct Case {
        std::string args;
        std::vector<std::string> files;  // under out/
    };
    const std::vector<Case> cases = {
        {"",
         {"f.0001.exr", "f.0002.exr", "f.0003.exr", "f.0004.exr"}},  // the scene's frames = [1, 4]
        {"--frame 3", {"f.0003.exr"}},
        {"--frames 2-3", {"f.0002.exr", "f.0003.exr"}},
        {"--frames 1-10 --frame-step 3", {"f.0001.exr", "f.0004.exr", "f.0007.exr", "f.0010.exr"}},
        {"--frames -1-0", {"f.-0001.exr", "f.0000.exr"}},  // the sign before the padding
        {"--frames 9-10 --out out/pct/%03d.exr", {"pct/009.exr", "pct/010.exr"}},
        {"--frames 7-7 --out out/a/b/c/s.#.exr", {"a/b/c/s.7.exr"}},  // folders created
        {"--frame 5 --out out/single.exr", {"single.exr"}},  // one frame: a plain name is fine
    };
    for (const Case& c : cases) {
        fs::remove_all(Path("out"));
        const RunResult r = Render("--quiet " + c.args);
        ASSERT_EQ(r.exit_code, 0) << c.args << "\n" << r.err;
        EXPECT_EQ(Files("out"), c.files) << c.args;
    }
    // Each file holds the frame its name says.
    fs::remove_all(Path("out"));
    ASSERT_EQ(Render("--quiet --frames 1-10 --frame-step 3").exit_code, 0);
    for (int f : {1, 4, 7, 10})
        EXPECT_EQ(FrameOf(Path("out/f." + std::string(f < 10 ? "000" : "00") + std::to_string(f) +
                               ".exr")),
                  std::to_string(f));
}

TEST_F(Sequence, BadRangesAndPatternsFailBeforeWritingAnything) {
    struct Case {
        std::string args;
        std::string message;  // a piece of the error
        int exit_code = 1;
    };
    const std::vector<Case> cases = {
        {"--frames 5-2", "reversed"},
        {"--frames 1-x", "is not a frame range"},
        {"--chunk 4/3", "1 <= I <= N"},
        {"--chunk 2", "is not a chunk"},
        {"--frames 1-3 --out out/fixed.exr", "has no frame number"},
        {"--out out/f.##.##.exr", "needs exactly one"},
        {"--resolution 0x5", "--resolution"},
        {"--tone punchy", "tone curve"},
        {"--shading toon", "--shading"},
        {"--frame 1 --frames 1-2", "excludes"},  // a CLI11 usage error: exit 1 too
    };
    for (const Case& c : cases) {
        const RunResult r = Render(c.args);
        EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(Files("out").empty()) << c.args;
    }
}

// --- Farm chunks --------------------------------------------------------------

TEST_F(Sequence, ChunksPartitionTheRangeExactlyOnceWithIdenticalPixels) {
    struct Case {
        std::string range;
        int chunks;
        std::vector<int> frames;  // the whole range, in order
    };
    const std::vector<Case> cases = {
        {"--frames 1-10", 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
        {"--frames 1-10 --frame-step 3", 4, {1, 4, 7, 10}},
        {"--frames 1-2", 3, {1, 2}},  // more chunks than frames: one chunk is empty
    };
    for (const Case& c : cases) {
        fs::remove_all(Path("out"));
        std::vector<int> rendered;
        for (int i = 1; i <= c.chunks; ++i) {
            const std::string stats = "chunk" + std::to_string(i) + ".json";
            const RunResult r = Render(
                fmt::format("--quiet {} --chunk {}/{} --stats {}", c.range, i, c.chunks, stats));
            ASSERT_EQ(r.exit_code, 0) << r.err;
            for (int f : FramesIn(Stats(stats), "rendered")) rendered.push_back(f);
        }
        // Chunks are contiguous and in order, so concatenating them is the range.
        EXPECT_EQ(rendered, c.frames) << c.range << " in " << c.chunks << " chunks";
    }
    // A frame's pixels depend only on the scene, the settings and the frame
    // number: the chunked frames equal an unchunked render bit for bit.
    fs::rename(Path("out"), Path("chunked"));
    ASSERT_EQ(Render("--quiet --frames 1-2").exit_code, 0);
    for (const std::string name : {"f.0001.exr", "f.0002.exr"})
        EXPECT_EQ(image::ReadImageParts(Path("chunked/" + name).string()).front().pixels,
                  image::ReadImageParts(Path("out/" + name).string()).front().pixels)
            << name;
}

// --- Resume ---------------------------------------------------------------------

TEST_F(Sequence, ResumeSkipsCompleteFramesAndRendersEverythingElseAgain) {
    ASSERT_EQ(Render("--quiet --frames 1-6").exit_code, 0);
    const auto mtime = [&](int f) {
        return fs::last_write_time(Path(fmt::format("out/f.{:04}.exr", f)));
    };
    const auto frame1_time = mtime(1);

    // 2: missing; 3: truncated; 4: a foreign EXR (no smear/hash); 5: frame 6's
    // file under frame 5's name (right hash, wrong frame); 1 and 6 untouched.
    fs::remove(Path("out/f.0002.exr"));
    fs::resize_file(Path("out/f.0003.exr"), fs::file_size(Path("out/f.0003.exr")) / 2);
    image::WriteFloatExr(Path("out/f.0004.exr").string(),
                         std::vector<image::Image>{image::MakeImage(32, 18, {"R", "G", "B"})});
    fs::copy_file(Path("out/f.0006.exr"), Path("out/f.0005.exr"),
                  fs::copy_options::overwrite_existing);

    RunResult r = Render("--frames 1-6 --resume --stats resume.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json stats = Stats("resume.json");
    EXPECT_EQ(FramesIn(stats, "skipped"), (std::vector<int>{1, 6}));
    EXPECT_EQ(FramesIn(stats, "rendered"), (std::vector<int>{2, 3, 4, 5}));
    EXPECT_EQ(mtime(1), frame1_time);  // not rewritten
    for (const char* why :
         {"f.0003.exr is damaged", "f.0004.exr is damaged", "f.0005.exr is damaged"})
        EXPECT_NE(r.err.find(why), std::string::npos) << why << "\n" << r.err;
    for (int f = 1; f <= 6; ++f)
        EXPECT_EQ(FrameOf(Path(fmt::format("out/f.{:04}.exr", f)).string()), std::to_string(f));

    // Everything complete: nothing to do.
    r = Render("--quiet --frames 1-6 --resume --stats again.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(FramesIn(Stats("again.json"), "skipped").size(), 6u);

    // Other settings make every frame stale.
    r = Render("--frames 1-6 --resume --spp 2 --stats stale.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(FramesIn(Stats("stale.json"), "rendered").size(), 6u);
    EXPECT_NE(r.err.find("is stale"), std::string::npos) << r.err;

    // So does a changed scene file (the hash covers its bytes).
    dir_.Write("scene.toml", TinyScene() + "# an edit\n");
    r = Render("--quiet --frames 1-6 --resume --spp 2 --stats edited.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(FramesIn(Stats("edited.json"), "rendered").size(), 6u);
}

// --- Interruption -------------------------------------------------------------

struct Child {
    pid_t pid = -1;
    std::string err_path;
};

Child Start(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& err) {
    return {test::StartInBackground(args, cwd, err), err.string()};
}

bool TempFileIn(const fs::path& folder, const std::string& stem) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
        if (e.path().filename().string().rfind("." + stem, 0) == 0) return true;
    return false;
}

TEST_F(Sequence, SignalMidFrameRemovesThePartialFileAndReportsCompleteFrames) {
    for (const int sig : {SIGINT, SIGTERM}) {
        fs::remove_all(Path("out"));
        fs::create_directories(Path("out"));
        // 160x90 at 256 spp: about a second a frame, while the signal is sent
        // within milliseconds of frame 2's start (when its temporary appears).
        const Child c = Start({kSmear, "render", scene_, "--frames", "1-3", "--resolution",
                               "160x90", "--spp", "256", "--stats", "int.json"},
                              dir_.path(), Path("err.txt"));
        ASSERT_GT(c.pid, 0);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!TempFileIn(Path("out"), "f.0002") && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        ASSERT_TRUE(TempFileIn(Path("out"), "f.0002")) << "frame 2 never started";
        kill(c.pid, sig);
        int status = 0;
        waitpid(c.pid, &status, 0);
        const std::string err = test::ReadFile(c.err_path);
        ASSERT_TRUE(WIFEXITED(status)) << err;
        EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << err;
        EXPECT_EQ(Files("out"), std::vector<std::string>{"f.0001.exr"})
            << "no partial or temporary file";
        const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        EXPECT_NE(err.find("interrupted by " + name +
                           " during frame 2, which was not written; frames "
                           "complete: 1 (1 of 3)"),
                  std::string::npos)
            << err;
        const json stats = Stats("int.json");
        EXPECT_TRUE(stats["interrupted"].get<bool>());
        EXPECT_EQ(FramesIn(stats, "rendered"), std::vector<int>{1});
    }
}

// --- Progress -------------------------------------------------------------------

TEST_F(Sequence, ProgressIsOneLinePerFrameInLogsAndSilentWhenQuiet) {
    RunResult r = Render("--frames 1-3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(r.err);
    std::vector<std::string> frame_lines;
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("frame ", 0) == 0) frame_lines.push_back(line);
    ASSERT_EQ(frame_lines.size(), 3u) << r.err;
    EXPECT_NE(frame_lines[1].find("frame 2 (2/3)"), std::string::npos) << frame_lines[1];
    EXPECT_NE(frame_lines[1].find("Mrays/s"), std::string::npos) << frame_lines[1];
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no bar redraws in a log";
    EXPECT_TRUE(r.out.empty()) << "progress goes to stderr: " << r.out;

    r = Render("--frames 1-3 --quiet");
    ASSERT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.err, "");
}

TEST_F(Sequence, ProgressIsALiveBarOnATerminal) {
    int master = -1;
    const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        if (chdir(dir_.path().c_str()) != 0) _exit(127);
        execl(kSmear.c_str(), kSmear.c_str(), "render", scene_.c_str(), "--frames", "1-2",
              "--resolution", "64x36", "--spp", "16", static_cast<char*>(nullptr));
        _exit(127);
    }
    std::string screen;
    char buffer[4096];
    ssize_t n;
    while ((n = read(master, buffer, sizeof buffer)) > 0)
        screen.append(buffer, static_cast<size_t>(n));
    int status = 0;
    waitpid(pid, &status, 0);
    close(master);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << screen;
    // The bar redraws in place (carriage return, erase line) with the frame,
    // its tile percentage, rays per second and the ETA.
    EXPECT_NE(screen.find("\r\033[Kframe 1 (1/2) ["), std::string::npos) << screen;
    EXPECT_NE(screen.find("%"), std::string::npos) << screen;
    EXPECT_NE(screen.find("Mrays/s  ETA"), std::string::npos) << screen;
}

// --- Statistics -------------------------------------------------------------------

TEST_F(Sequence, StatsDescribeEveryFrameAndAddUpToTheTotals) {
    const RunResult r =
        Render("--quiet --frames 1-3 --spp 2 --stats s/stats.json");  // folder created
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json stats = Stats("s/stats.json");
    ASSERT_EQ(stats["frames"].size(), 3u);
    uint64_t rays = 0;
    uint64_t previous_peak = 0;
    double trace = 0.0;
    for (const json& f : stats["frames"]) {
        SCOPED_TRACE(f.dump());
        const uint64_t samples = 32 * 18 * 2;
        EXPECT_EQ(f["samples"].get<uint64_t>(), samples);
        EXPECT_EQ(f["spp"].get<int>(), 2);
        // Every camera sample traces at least one ray, plus one centre ray a pixel (the AOVs).
        EXPECT_GE(f["rays"].get<uint64_t>(), samples + 32 * 18);
        const double seconds = f["trace_seconds"].get<double>();
        EXPECT_GT(seconds, 0.0);
        // Same numbers, printed as doubles: relative rounding only.
        EXPECT_NEAR(f["mrays_per_second"].get<double>(), 1e-6 * f["rays"].get<double>() / seconds,
                    1e-9 * f["mrays_per_second"].get<double>());
        EXPECT_GE(f["wall_seconds"].get<double>(), seconds + f["bvh_build_seconds"].get<double>());
        EXPECT_GE(f["bvh_build_seconds"].get<double>(), 0.0);
        EXPECT_EQ(f["time_steps"]["still"].get<int>(), 1);
        EXPECT_GT(f["time_steps"]["mover"].get<int>(), 1);
        EXPECT_GE(f["peak_rss_bytes"].get<uint64_t>(), previous_peak);  // a peak never falls
        EXPECT_GT(f["peak_rss_bytes"].get<uint64_t>(), 1u << 20);
        previous_peak = f["peak_rss_bytes"].get<uint64_t>();
        rays += f["rays"].get<uint64_t>();
        trace += seconds;
    }
    const json& totals = stats["totals"];
    EXPECT_EQ(totals["frames_rendered"].get<int>(), 3);
    EXPECT_EQ(totals["rays"].get<uint64_t>(), rays);
    EXPECT_EQ(totals["samples"].get<uint64_t>(), 3u * 32 * 18 * 2);
    EXPECT_NEAR(totals["trace_seconds"].get<double>(), trace, 1e-9);
    EXPECT_GE(totals["peak_rss_bytes"].get<uint64_t>(), previous_peak);
    EXPECT_TRUE(stats["finished"].get<bool>());
    EXPECT_FALSE(stats["interrupted"].get<bool>());
}

// Memory stays flat over a sequence: the per-frame Embree scene, buffers and
// EXR are all released. 320x180 makes a leaked frame's buffers (~70 bytes a
// pixel, 4 MB) add up to far more than the 5% allowed over 48 frames.
TEST_F(Sequence, PeakMemoryAfterFrameFiftyIsWithinFivePercentOfFrameTwo) {
    const std::string demo = std::string(SMEAR_SOURCE_DIR) + "/scenes/demo.toml";
    // Under AddressSanitizer (scripts/test_asan.sh) freed memory waits in a
    // quarantine of up to 256 MB, which would read as growth; without it the
    // check means the same there as in the release build.
    const RunResult r =
        RunSmearWith("ASAN_OPTIONS=\"${ASAN_OPTIONS}:quarantine_size_mb=0\"",
                     "render " + Quote(demo) +
                         " --quiet --frames 1-50 --spp 1 --resolution 320x180 --out "
                         "out/demo.####.exr --stats rss.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json stats = Stats("rss.json");
    ASSERT_EQ(stats["frames"].size(), 50u);
    const double after2 = stats["frames"][1]["peak_rss_bytes"].get<double>();
    const double after50 = stats["frames"][49]["peak_rss_bytes"].get<double>();
    EXPECT_LE(after50, 1.05 * after2)
        << "frame 2: " << after2 / 1e6 << " MB, frame 50: " << after50 / 1e6 << " MB";
}

// --- PNGs and the preview movie ---------------------------------------------------------

TEST_F(Sequence, PngBesideEachExrIsItsTonemappedColour) {
    const RunResult r = Render("--quiet --frames 1-2 --png --exposure 1 --tone filmic");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Files("out"),
              (std::vector<std::string>{"f.0001.exr", "f.0001.png", "f.0002.exr", "f.0002.png"}));
    const image::Image exr = image::ReadImageParts(Path("out/f.0002.exr").string()).front();
    const image::Image png = image::ReadImageParts(Path("out/f.0002.png").string()).front();
    ASSERT_EQ(png.width, 32);
    ASSERT_EQ(png.height, 18);
    ASSERT_EQ(png.num_channels(), 3);
    std::vector<float> rgb;
    for (int y = 0; y < exr.height; ++y)
        for (int x = 0; x < exr.width; ++x)
            for (const char* c : {"R", "G", "B"}) rgb.push_back(exr.At(x, y, exr.ChannelIndex(c)));
    const std::vector<uint8_t> expected =
        image::TonemapToRgb8(rgb, {1.0, image::ToneCurve::Filmic});
    int off = 0;
    for (size_t i = 0; i < expected.size(); ++i)
        // The PNG is made from the float colour, the EXR stores half: a half's
        // 2^-11 relative rounding moves an 8-bit code by at most one.
        off += std::abs(std::lround(png.pixels[i] * 255.0f) - expected[i]) > 1;
    EXPECT_EQ(off, 0);
}

std::map<std::string, std::string> Probe(const fs::path& movie) {
    const std::string command =
        "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
        "stream=codec_name,pix_fmt,r_frame_rate,nb_read_frames,width,height -of "
        "default=noprint_wrappers=1 " +
        Quote(movie.string());
    std::map<std::string, std::string> fields;
    FILE* pipe = ::popen(command.c_str(), "r");
    char line[256];
    while (pipe && std::fgets(line, sizeof line, pipe)) {
        std::string text(line);
        const size_t eq = text.find('=');
        if (eq != std::string::npos)
            fields[text.substr(0, eq)] = text.substr(eq + 1, text.find('\n') - eq - 1);
    }
    if (pipe) ::pclose(pipe);
    return fields;
}

TEST_F(Sequence, PreviewIsAnH264MovieWithOneFramePerRenderedFrame) {
    struct Case {
        std::string args;
        std::string frames, rate;
    };
    const std::vector<Case> cases = {
        {"--frames 1-5", "5", "12/1"},                // the scene's fps
        {"--frames 1-9 --frame-step 2", "5", "6/1"},  // a stepped preview lasts as long as the shot
        {"--frames 1-3 --resolution 33x17", "3", "12/1"},  // odd sizes are padded for yuv420p
    };
    for (const Case& c : cases) {
        fs::remove_all(Path("out"));
        const RunResult r = Render("--quiet --preview movies/p.mp4 " + c.args);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto probe = Probe(Path("movies/p.mp4"));
        EXPECT_EQ(probe.count("codec_name") ? probe.at("codec_name") : "", "h264") << c.args;
        EXPECT_EQ(probe.count("pix_fmt") ? probe.at("pix_fmt") : "", "yuv420p") << c.args;
        EXPECT_EQ(probe.count("nb_read_frames") ? probe.at("nb_read_frames") : "", c.frames)
            << c.args;
        EXPECT_EQ(probe.count("r_frame_rate") ? probe.at("r_frame_rate") : "", c.rate) << c.args;
    }
    // Resumed frames are read back into the movie.
    const RunResult r = Render(
        "--quiet --frames 1-3 --resume --resolution 33x17 --preview movies/q.mp4 "
        "--stats q.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(FramesIn(Stats("q.json"), "skipped").size(), 3u);
    EXPECT_EQ(Probe(Path("movies/q.mp4"))["nb_read_frames"], "3");
    // An empty farm chunk (3 shares of 2 frames) renders nothing and makes no movie.
    const RunResult empty = Render("--frames 1-2 --chunk 1/3 --preview movies/empty.mp4");
    ASSERT_EQ(empty.exit_code, 0) << empty.err;
    EXPECT_NE(empty.err.find("holds no frames"), std::string::npos) << empty.err;
    EXPECT_FALSE(fs::exists(Path("movies/empty.mp4")));
}

TEST_F(Sequence, PreviewWithoutFfmpegFailsBeforeRendering) {
    // A PATH with no ffmpeg on it (the binary itself is run by absolute path).
    fs::create_directories(Path("empty_bin"));
    const RunResult r = Render("--preview p.mp4", "PATH=" + Quote(Path("empty_bin").string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("smear: error: --preview needs ffmpeg, which is not on PATH"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(Files("out").empty());
    EXPECT_FALSE(fs::exists(Path("p.mp4")));
}

}  // namespace
}  // namespace smear
