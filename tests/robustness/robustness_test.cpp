// Hostile input and faults, through the real smear binary: resource limits,
// non-finite numbers, outputs that cannot be written or would overwrite an
// input, a full disk, and interrupts. Each case states what smear must do:
// a clear message, a non-zero exit, no partial file, finished frames kept.
// docs/robustness.md is the same list as a table.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "../scene/cli_support.h"
#include "image/image_io.h"

namespace smear {
namespace {

namespace fs = std::filesystem;
using test::Quote;
using test::RunResult;
using test::SceneDir;

const std::string kSmear = std::string(SMEAR_BINARY_DIR) + "/bin/smear";

constexpr const char* kConstantSky = "[[light]]\ntype = \"environment\"\ncolor = [1, 1, 1]\n";

// A moving triangle in front of the camera, lit by `lights`; frames 1-4 at
// 12 fps, 32x18 pixels at 1 sample. `object_extra` goes into the object's
// table, `extra` at the end.
std::string TinyScene(const std::string& lights = kConstantSky,
                      const std::string& object_extra = "", const std::string& extra = "") {
    return "format = 1\n"
           "[render]\nwidth = 32\nheight = 18\nfps = 12\nframes = [1, 4]\nspp = 1\n"
           "output = \"out/f.####.exr\"\n"
           "[camera]\nfov_deg = 40\nposition = [0.3, 0.3, 3]\n" +
           lights + extra + "[[object]]\nname = \"tri\"\nmesh = \"meshes/tri.obj\"\n" +
           object_extra +
           "  [[object.key]]\n  time = 0\n"
           "  [[object.key]]\n  time = 1\n  position = [0.5, 0, 0]\n";
}

// Runs a shell command line (the smear binary is $SMEAR) in `dir`,
// capturing stdout and stderr.
RunResult Shell(const std::string& command, const SceneDir& dir) {
    const fs::path err = dir.path() / "stderr.txt";
    const std::string line = "cd " + Quote(dir.path().string()) + " && SMEAR=" + Quote(kSmear) +
                             " && (" + command + ") 2>" + Quote(err.string());
    return test::RunCommandLine(line, err);
}

RunResult Smear(const std::string& args, const SceneDir& dir) {
    return Shell("\"$SMEAR\" " + args, dir);
}

// Every entry of `folder`, hidden ones included, sorted.
std::vector<std::string> Entries(const fs::path& folder) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

bool Contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// Every value of every channel of the EXR at `path` is finite (and the file
// reads back in full).
bool AllFinite(const std::string& path) {
    for (const image::Image& part : image::ReadImageParts(path))
        for (float v : part.pixels)
            if (!std::isfinite(v)) return false;
    return true;
}

float LargestOf(const std::string& path, const std::string& channel) {
    const image::Image img = image::ReadImageParts(path).front();
    const int c = img.ChannelIndex(channel);
    float largest = -std::numeric_limits<float>::infinity();
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) largest = std::max(largest, img.At(x, y, c));
    return largest;
}

// --- Resource limits -------------------------------------------------------

TEST(Limits, AHundredMillionPixelsFailAtOnceNamingTheLimitAndTheFlag) {
    const SceneDir dir("robust_pixels");
    dir.Write("big.toml",
              "format = 1\n[render]\nwidth = 10000\nheight = 10000\n"
              "[camera]\nfov_deg = 40\n");
    for (const std::string command : {"validate big.toml", "render big.toml --out out/f.exr"}) {
        SCOPED_TRACE(command);
        const RunResult r = Smear(command, dir);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_TRUE(Contains(r.err,
                             "big.toml:3:1: error: [render]: width x height = 10000 x 10000 "
                             "is 100000000 pixels, over the limit of 33554432 pixels "
                             "(raise it with --max-pixels)"))
            << r.err;
        EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing written";
    }
    // The limit is a flag: raised, the same scene validates.
    const RunResult raised = Smear("validate big.toml --max-pixels 100000000", dir);
    EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

TEST(Limits, CommandLineRequestsAreCheckedBeforeAnyWork) {
    const SceneDir dir("robust_flags");
    dir.Write("scene.toml", TinyScene());
    struct Case {
        const char* args;
        const char* message;
    };
    const Case cases[] = {
        {"--resolution 10000x10000",
         "--resolution 10000x10000 is 100000000 pixels, over the limit of 33554432 pixels (raise "
         "it with --max-pixels)"},
        {"--spp 2000000", "--spp is 2000000, over the limit of 1048576 (raise it with --max-spp)"},
        // Two billion frames: refused before a vector of them is built.
        {"--frames 1-2000000000",
         "the frame range 1-2000000000 is 2000000000 frames, over the limit of 100000 frames "
         "(raise it with --max-frames)"},
        {"--frames 1-10 --max-frames 5",
         "the frame range 1-10 is 10 frames, over the limit of 5 frames"},
        // The scene's own range, at its key.
        {"--max-frames 3",
         "scene.toml:6:1: error: [render]: \"frames\" [1, 4] is 4 frames, over the limit of 3 "
         "frames (raise it with --max-frames)"},
        {"--max-keys 1",
         "object \"tri\": the track is 2 keys, over the limit of 1 keys (raise it "
         "with --max-keys)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        const RunResult r = Smear("render scene.toml --quiet " + std::string(c.args), dir);
        EXPECT_NE(r.exit_code, 0) << r.err;
        EXPECT_TRUE(Contains(r.err, c.message)) << r.err;
        EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing written";
    }
}

TEST(Limits, MeshesScenesAndImagesOverTheirLimitsAreRefusedBeforeReading) {
    const SceneDir dir("robust_files");
    dir.Write("meshes/quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    dir.Write("quad.toml",
              "format = 1\n[camera]\nfov_deg = 40\n"
              "[[object]]\nname = \"q\"\nmesh = \"meshes/quad.obj\"\n");
    RunResult r = Smear("validate quad.toml --max-triangles 1", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(Contains(r.err,
                         "quad.toml:6:1: error: object \"q\": with mesh \"meshes/quad.obj\" "
                         "(2 triangles) the scene's triangle count is 2 triangles, over "
                         "the limit of 1 triangles (raise it with --max-triangles)"))
        << r.err;

    dir.Write("padded.toml",
              "format = 1\n[camera]\nfov_deg = 40\n#" + std::string((1 << 20) + 16, 'x') + "\n");
    r = Smear("validate padded.toml --max-file-mb 1", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(Contains(r.err,
                         "the scene file is 2 MB, over the limit of 1 MB (raise it with "
                         "--max-file-mb)"))
        << r.err;

    // A 1024 x 1024 RGB environment map decodes to 12 MB of floats.
    image::Image map = image::MakeImage(1024, 1024, {"R", "G", "B"});
    std::fill(map.pixels.begin(), map.pixels.end(), 0.5f);
    image::WriteFloatExr((dir.path() / "sky.exr").string(), std::span<const image::Image>(&map, 1));
    dir.Write("sky.toml", TinyScene("[[light]]\ntype = \"environment\"\nmap = \"sky.exr\"\n"));
    r = Smear("render sky.toml --frame 1 --quiet --max-image-mb 4", dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(Contains(r.err, "environment map \"" + (dir.path() / "sky.exr").string() +
                                    "\" (1024 x 1024) is 12 MB, over the limit of 4 MB (raise it "
                                    "with --max-image-mb)"))
        << r.err;
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
    r = Smear("render sky.toml --frame 1 --quiet --max-image-mb 12", dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

// --- Numbers -----------------------------------------------------------------

TEST(Numbers, NanInASceneIsAnErrorAtItsPosition) {
    const SceneDir dir("robust_nan");
    dir.Write("nan.toml", "format = 1\n[camera]\nfov_deg = 40\nposition = [0, nan, 5]\n");
    const RunResult r = Smear("validate nan.toml", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(Contains(r.err,
                         "nan.toml:4:1: error: camera: \"position\" element 2 must be "
                         "finite, got nan"))
        << r.err;
}

TEST(Numbers, NonFiniteSamplesAreCountedDroppedAndReported) {
    // A 1e300 W sphere light of radius 1e-10 m: its radiance overflows to
    // Inf, so every sample that sees it directly is Inf.
    const SceneDir dir("robust_inf_samples");
    dir.Write("scene.toml", TinyScene(std::string(kConstantSky) +
                                      "[[light]]\ntype = \"sphere\"\nposition = [0.3, 0.3, 0.5]\n"
                                      "radius = 1e-10\npower = 1e300\n"));
    const RunResult r = Smear("render scene.toml --frame 1 --spp 16 --stats stats.json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(Contains(r.err, "smear: warning: frame 1: ")) << r.err;
    EXPECT_TRUE(Contains(r.err, "path samples were NaN or infinite and were dropped")) << r.err;
    const nlohmann::json stats = nlohmann::json::parse(test::ReadFile(dir.path() / "stats.json"));
    const auto per_frame = stats["frames"][0]["nonfinite_samples"].get<std::uint64_t>();
    EXPECT_GT(per_frame, 0u);
    EXPECT_EQ(stats["totals"]["nonfinite_samples"].get<std::uint64_t>(), per_frame);
    EXPECT_TRUE(AllFinite((dir.path() / "out/f.0001.exr").string())) << "no NaN or Inf written";
}

TEST(Numbers, ColourBeyondHalfSaturatesInsteadOfBecomingInf) {
    // A visible emitter of radiance 1e6: more than half's largest value.
    const SceneDir dir("robust_half");
    dir.Write("scene.toml", TinyScene(kConstantSky, "material = \"sun\"\n",
                                      "[[material]]\nname = \"sun\"\ntype = \"emissive\"\n"
                                      "emission = [1, 1, 1]\nstrength = 1e6\n"));
    RunResult r = Smear("render scene.toml --frame 1", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(Contains(r.err,
                         "colour values above 65504 (the largest half) were saturated; "
                         "--float keeps them"))
        << r.err;
    const std::string half = (dir.path() / "out/f.0001.exr").string();
    EXPECT_TRUE(AllFinite(half)) << "no Inf in the half channels";
    EXPECT_EQ(LargestOf(half, "R"), 65504.0f);
    r = Smear("render scene.toml --frame 1 --float --out float.exr --quiet", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(LargestOf((dir.path() / "float.exr").string(), "R"), 1e6f)
        << "--float keeps the value (a pixel the emitter covers at its one sample)";
}

// --- Paths -------------------------------------------------------------------

TEST(Paths, OutputsThatWouldOverwriteAnInputAreRefusedBeforeAnyFrame) {
    const SceneDir dir("robust_overwrite");
    dir.Write("scene.toml", TinyScene());
    const std::string scene = test::ReadFile(dir.path() / "scene.toml");
    const std::string mesh = test::ReadFile(dir.path() / "meshes/tri.obj");
    fs::create_symlink(dir.path() / "meshes", dir.path() / "linked");
    struct Case {
        const char* args;
        const char* message;
    };
    const Case cases[] = {
        {"--frame 1 --out scene.toml", "frame 1's output scene.toml is the scene file"},
        {"--frame 1 --out meshes/tri.obj",
         "frame 1's output meshes/tri.obj is the mesh of object \"tri\""},
        {"--frame 1 --out linked/../meshes/./tri.obj", "is the mesh of object \"tri\""},
        {"--frame 1 --stats meshes/tri.obj", "--stats meshes/tri.obj is the mesh"},
        // A pattern whose frame 1 is the scene: s#.toml renders s1.toml.
        {"--frames 1-2 --out 's#.toml'", "frame 1's output s1.toml is the scene file"},
    };
    dir.Write("s1.toml", TinyScene());
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        const std::string file = Contains(c.args, "s#") ? "s1.toml" : "scene.toml";
        const RunResult r = Smear("render " + file + " --quiet " + std::string(c.args), dir);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_TRUE(Contains(r.err, c.message)) << r.err;
        EXPECT_TRUE(Contains(r.err, "writing it would destroy an input: choose another output"))
            << r.err;
        EXPECT_EQ(test::ReadFile(dir.path() / "scene.toml"), scene);
        EXPECT_EQ(test::ReadFile(dir.path() / "s1.toml"), scene);
        EXPECT_EQ(test::ReadFile(dir.path() / "meshes/tri.obj"), mesh);
        EXPECT_FALSE(fs::exists(dir.path() / "out")) << "no frame rendered first";
    }
}

TEST(Paths, DiffRefusesToWriteOverItsInputs) {
    const SceneDir dir("robust_diff_overwrite");
    dir.Write("scene.toml", TinyScene());
    ASSERT_EQ(Smear("render scene.toml --frame 1 --quiet --out ref.exr", dir).exit_code, 0);
    fs::copy_file(dir.path() / "ref.exr", dir.path() / "test.exr");
    const std::string ref = test::ReadFile(dir.path() / "ref.exr");
    for (const std::string args : {"--diff-image ref.exr", "--heatmap ./test.exr"}) {
        SCOPED_TRACE(args);
        const RunResult r = Smear("diff ref.exr test.exr " + args, dir);
        EXPECT_EQ(r.exit_code, 4) << r.err;  // idiff's file error
        EXPECT_TRUE(Contains(r.err, "writing it would destroy an input")) << r.err;
        EXPECT_EQ(test::ReadFile(dir.path() / "ref.exr"), ref);
        EXPECT_EQ(test::ReadFile(dir.path() / "test.exr"), ref);
    }
}

TEST(Paths, UnwritableAndUncreatableFoldersFailWithTheFolderNamed) {
    const SceneDir dir("robust_folders");
    dir.Write("scene.toml", TinyScene());
    // A folder whose parent is a file cannot be created, even by root.
    dir.Write("scene.toml.d", "a file");
    RunResult r = Smear("render scene.toml --frame 1 --quiet --out scene.toml.d/x/f.exr", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(Contains(r.err, "smear: error: cannot create output folder")) << r.err;
    EXPECT_TRUE(Contains(r.err, "Not a directory")) << r.err;

    // A read-only folder. Root writes anywhere, so as root the render runs as
    // nobody (setpriv, util-linux).
    fs::create_directories(dir.path() / "ro");
    fs::permissions(dir.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec |
                                           fs::perms::group_read | fs::perms::group_exec |
                                           fs::perms::others_read | fs::perms::others_exec);
    const std::string as_user =
        ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    // mkdtemp made the test folder 0700: nobody must be able to reach the scene in it.
    fs::permissions(dir.path(),
                    fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                        fs::perms::others_exec,
                    fs::perm_options::add);
    r = Shell(as_user + "\"$SMEAR\" render scene.toml --frames 1-2 --quiet --out ro/f.####.exr",
              dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(Contains(r.err, "smear: error: cannot write in output folder")) << r.err;
    EXPECT_TRUE(Contains(r.err, "Permission denied")) << r.err;
    EXPECT_TRUE(Entries(dir.path() / "ro").empty()) << "no partial or temporary file";
}

TEST(Paths, AFullDiskFailsCleanlyAndKeepsFinishedFrames) {
    // `ulimit -f` caps the size of any file the process writes: past it a
    // write fails (smear ignores SIGXFSZ) as it would on a full disk.
    const SceneDir dir("robust_full_disk");
    dir.Write("scene.toml", TinyScene());
    ASSERT_EQ(Smear("render scene.toml --frame 1 --quiet", dir).exit_code, 0);
    const fs::path first = dir.path() / "out/f.0001.exr";
    const std::string finished = test::ReadFile(first);
    const auto finished_time = fs::last_write_time(first);
    ASSERT_GT(finished.size(), 1024u) << "the 1 KB limit below must be too small for a frame";

    // Frame 1 is complete and skipped; frame 2 cannot be written.
    const RunResult r =
        Shell("ulimit -f 1; \"$SMEAR\" render scene.toml --frames 1-2 --resume", dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(
        Contains(r.err, "smear: error: frame 2: " + (dir.path() / "out/f.0002.exr").string() +
                            " not written: cannot write "))
        << r.err;
    EXPECT_TRUE(Contains(r.err, ": File too large")) << r.err;
    EXPECT_EQ(Entries(dir.path() / "out"), std::vector<std::string>{"f.0001.exr"})
        << "no partial frame 2, no temporary file";
    EXPECT_EQ(test::ReadFile(first), finished);
    EXPECT_EQ(fs::last_write_time(first), finished_time);
}

TEST(Paths, AFullDiskFailsAFigureCleanlyInEveryFormat) {
    const SceneDir dir("robust_full_disk_figure");
    dir.Write("scene.toml", TinyScene());
    fs::create_directories(dir.path() / "fig");
    for (const std::string extension : {"pdf", "svg", "png"}) {
        const std::string out = "fig/channels." + extension;
        const std::string command =
            "\"$SMEAR\" figure channels scene.toml --object tri --out " + out;
        // The control: unlimited, the figure is written and over 4 KB.
        ASSERT_EQ(Shell(command, dir).exit_code, 0) << extension;
        ASSERT_GT(fs::file_size(dir.path() / out), 4096u) << "the limit below must bite";
        fs::remove(dir.path() / out);

        const RunResult r = Shell("ulimit -f 4; " + command, dir);
        EXPECT_EQ(r.exit_code, 1) << extension << ": " << r.err;
        EXPECT_TRUE(Contains(r.err, ": File too large")) << r.err;
        EXPECT_EQ(Entries(dir.path() / "fig"), std::vector<std::string>{})
            << extension << ": no partial figure, no temporary file";
    }
}

// --- Interrupts --------------------------------------------------------------

// Waits until frame `stem`'s temporary file appears: the frame has started.
bool WaitForFrameStart(const fs::path& folder, const std::string& stem) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (std::chrono::steady_clock::now() < deadline) {
        for (const std::string& name : Entries(folder))
            if (name.rfind("." + stem, 0) == 0) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
}

struct FileIdentity {
    ino_t inode = 0;
    std::string bytes;
    bool operator==(const FileIdentity&) const = default;
};

FileIdentity Identify(const fs::path& path) {
    struct stat st {};
    ::stat(path.c_str(), &st);
    return {st.st_ino, test::ReadFile(path)};
}

// 160x90 at 64 spp on one thread: a few tenths of a second per frame, while
// the signal follows the start of frame 2 within milliseconds.
const std::vector<std::string> kSlowRender = {"--frames", "1-4", "--resolution", "160x90",
                                              "--spp",    "64",  "--threads",    "1"};

// How a render signalled once frame 2 has started must end, and what it must
// leave in out/ (docs/robustness.md, "Interrupts").
struct InterruptCase {
    const char* name;          // the test name's suffix
    std::vector<int> signals;  // sent one after the other, at once
    // The accepted ways to end: exit status 128 + the signal (the handler's
    // stop at the next tile), or killed by the signal.
    bool may_exit;
    bool may_be_killed;
    // Says "during frame 2, which was not written" on stderr.
    bool names_the_unwritten_frame;
    // out/ holds exactly the finished, readable f.0001.exr; otherwise
    // f.0001.exr and hidden temporaries only, nothing under a final name.
    bool only_the_finished_frame;
    enum class Resume {
        None,
        // --resume skips frame 1 (same inode, same bytes) and writes 2-4.
        SkipsTheFinishedFrame,
        // --resume --quiet completes frames 1-4.
        Completes,
    } resume;
};

const InterruptCase kInterruptCases[] = {
    {"Sigint", {SIGINT}, true, false, true, true, InterruptCase::Resume::SkipsTheFinishedFrame},
    {"Sigterm", {SIGTERM}, true, false, true, true, InterruptCase::Resume::SkipsTheFinishedFrame},
    // The first SIGINT asks for a stop at the next tile; the second removes
    // the temporary and ends the process at once (util/atomic_file.h).
    // Whichever ends it, the folder holds only the finished frame.
    {"SecondSigint", {SIGINT, SIGINT}, true, true, false, true, InterruptCase::Resume::None},
    // SIGKILL cannot be caught: the frame in progress stays a hidden
    // temporary, never a truncated f.0002.exr, and --resume renders it.
    {"Sigkill", {SIGKILL}, false, true, false, false, InterruptCase::Resume::Completes},
};

std::string DescribeStatus(int status) {
    if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
    return "wait status " + std::to_string(status);
}

void ExpectFramesFinite(const fs::path& out, int first, int last) {
    for (int f = first; f <= last; ++f)
        EXPECT_TRUE(AllFinite((out / ("f.000" + std::to_string(f) + ".exr")).string()))
            << "frame " << f;
}

void PrintTo(const InterruptCase& c, std::ostream* os) {
    *os << c.name;
}

std::string CaseName(const ::testing::TestParamInfo<InterruptCase>& info) {
    return info.param.name;
}

class Interrupts : public ::testing::TestWithParam<InterruptCase> {};

TEST_P(Interrupts, MidFrameKeepsFinishedFramesAndNoPartialOne) {
    const InterruptCase& c = GetParam();
    const SceneDir dir(std::string("robust_interrupt_") + c.name);
    const fs::path out = dir.path() / "out";
    dir.Write("scene.toml", TinyScene());
    fs::create_directories(out);
    std::vector<std::string> args = {kSmear, "render", "scene.toml"};
    args.insert(args.end(), kSlowRender.begin(), kSlowRender.end());
    const pid_t pid = test::StartInBackground(args, dir.path(), dir.path() / "err.txt");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForFrameStart(out, "f.0002")) << "frame 2 never started";
    for (const int sig : c.signals) ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const int sig = c.signals.back();
    const std::string err = test::ReadFile(dir.path() / "err.txt");
    const bool by_exit = WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig;
    const bool by_signal = WIFSIGNALED(status) && WTERMSIG(status) == sig;
    EXPECT_TRUE((c.may_exit && by_exit) || (c.may_be_killed && by_signal))
        << DescribeStatus(status) << "\n"
        << err;
    if (c.names_the_unwritten_frame) {
        EXPECT_TRUE(Contains(err, "during frame 2, which was not written")) << err;
    }
    if (c.only_the_finished_frame) {
        ASSERT_EQ(Entries(out), std::vector<std::string>{"f.0001.exr"})
            << "no partial EXR, no temporary file";
        EXPECT_TRUE(AllFinite((out / "f.0001.exr").string()));
    } else {
        for (const std::string& name : Entries(out))
            EXPECT_TRUE(name == "f.0001.exr" || name[0] == '.') << name << " under a final name";
    }

    if (c.resume == InterruptCase::Resume::None) return;
    const bool quiet = c.resume == InterruptCase::Resume::Completes;
    const FileIdentity finished = Identify(out / "f.0001.exr");
    std::string resume =
        quiet ? "render scene.toml --resume --quiet" : "render scene.toml --resume";
    for (const std::string& a : kSlowRender) resume += " " + a;
    const RunResult r = Smear(resume, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (quiet) {
        ExpectFramesFinite(out, 1, 4);
        return;
    }
    EXPECT_TRUE(Contains(r.err, "frame 1: ")) << r.err;
    EXPECT_TRUE(Contains(r.err, "is complete, skipped (--resume)")) << r.err;
    EXPECT_TRUE(Identify(out / "f.0001.exr") == finished)
        << "the finished frame is neither rewritten nor replaced";
    EXPECT_EQ(Entries(out),
              (std::vector<std::string>{"f.0001.exr", "f.0002.exr", "f.0003.exr", "f.0004.exr"}));
    ExpectFramesFinite(out, 2, 4);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupts, ::testing::ValuesIn(kInterruptCases), CaseName);

}  // namespace
}  // namespace smear
