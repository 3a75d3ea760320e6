// `smear figure` end to end: every kind from a shipped scene in every output
// format, and the errors a user meets first.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "util/test_temp_dir.h"

namespace {

namespace fs = std::filesystem;

const std::string kSmear = std::string(SMEAR_BINARY_DIR) + "/bin/smear";
const std::string kScenes = std::string(SMEAR_SOURCE_DIR) + "/scenes/";

struct SmearRun {
    int status = -1;
    std::string output;  // stdout and stderr
};

SmearRun RunSmear(const std::string& args) {
    SmearRun run;
    const std::string command = kSmear + " " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return run;
    char buffer[4096];
    while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) run.output.append(buffer, n);
    const int status = pclose(pipe);
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class FigureCli : public ::testing::Test {
protected:
    smear::test::TempDir dir_{"figure_cli"};
};

// Each run costs most of a second of process start-up (Embree, OpenImageIO),
// so every kind is drawn once as SVG and one kind of each sort (drawn from
// keys, rendered) in the other formats too. What they draw is checked in
// figure_content_test.cpp and figure_rendered_test.cpp.
TEST_F(FigureCli, EveryKindAndEveryFormat) {
    struct Case {
        const char* kind;
        const char* scene;
        const char* object;
        const char* extra;  // the rendered kinds: tiny and few samples
    };
    const Case cases[] = {
        {"arclength", "flyer.toml", "dart", ""},
        {"speed", "flyer.toml", "dart", ""},
        {"slerp", "spinning_top.toml", "top", ""},
        {"euler", "demo.toml", "cube", ""},
        {"channels", "demo.toml", "cube", ""},
        {"strobe", "flyer.toml", "dart", " --frame 36 --render-width 48 --spp 1 --instants 3"},
        {"motion", "spinning_top.toml", "top", " --frame 6 --render-width 48 --spp 1"},
    };
    // The magic bytes that open each format.
    const std::pair<const char*, std::string> formats[] = {
        {"svg", "<?xml"}, {"pdf", "%PDF"}, {"png", "\x89PNG"}};
    for (const Case& c : cases) {
        for (const auto& [ext, magic] : formats) {
            const std::string kind = c.kind;
            if (std::string(ext) != "svg" && kind != "arclength" && kind != "motion") continue;
            const fs::path out = dir_ / (kind + "." + ext);
            const SmearRun run =
                RunSmear("figure " + kind + " " + kScenes + c.scene + " --object " + c.object +
                         c.extra + " --out " + out.string() + " --dpi 36");
            EXPECT_EQ(run.status, 0) << c.kind << "." << ext << ": " << run.output;
            const std::string data = ReadFile(out);
            EXPECT_EQ(data.rfind(magic, 0), 0u) << out;
            // Axes, labels and curves take kilobytes in any of the formats.
            EXPECT_GT(data.size(), 4000u) << out;
        }
    }
}

TEST_F(FigureCli, SlerpFromAnglesNeedsNoScene) {
    const fs::path out = dir_ / "slerp.svg";
    const SmearRun run = RunSmear("figure slerp --from 0 --to 250 --out " + out.string());
    EXPECT_EQ(run.status, 0) << run.output;
    EXPECT_NE(run.output.find("wrote"), std::string::npos);
    EXPECT_GT(fs::file_size(out), 4000u);
}

TEST_F(FigureCli, OptionsChangeTheFigure) {
    const fs::path xz = dir_ / "xz.svg", xy = dir_ / "xy.svg";
    ASSERT_EQ(
        RunSmear("figure arclength " + kScenes + "flyer.toml -o dart --out " + xz.string()).status,
        0);
    ASSERT_EQ(RunSmear("figure arclength " + kScenes +
                       "flyer.toml -o dart --plane xy --marks 5 "
                       "--size 800x300 --out " +
                       xy.string())
                  .status,
              0);
    EXPECT_NE(ReadFile(xz), ReadFile(xy));
    EXPECT_NE(ReadFile(xy).find("width=\"800pt\" height=\"300pt\""), std::string::npos);
}

TEST_F(FigureCli, ErrorsNameWhatIsWrong) {
    struct Case {
        std::string args;
        std::string message;
    };
    const std::string flyer = kScenes + "flyer.toml";
    const Case cases[] = {
        {"figure arclenght " + flyer + " -o dart", "did you mean \"arclength\""},
        {"figure arclength " + flyer + " -o dar", "did you mean \"dart\""},
        {"figure arclength " + flyer, "needs --object"},
        {"figure arclength " + flyer + " -o dart --out f.jpg", "expected .svg, .pdf or .png"},
        {"figure arclength " + flyer + " -o dart --plane xw", "expected xy, xz or yz"},
        {"figure euler " + flyer + " -o dart --axis 0,0,0", "zero length"},
        {"figure slerp --from 10", "needs a SCENE"},
        {"figure slerp --from 10 --to 10", "same"},
        {"figure speed " + kScenes + "no_such.toml -o dart", "no_such.toml"},
        // One key: the ground does not move.
        {"figure arclength " + flyer + " -o ground", "fewer than two keys"},
        {"figure strobe " + flyer + " -o ground --render-width 16", "does not move"},
        {"figure strobe " + flyer + " --span 2:1", "START < END"},
        {"figure strobe " + flyer + " --composite blend", "expected fade or average"},
        {"figure motion " + flyer + " --render-width 16 --grid 1", "--grid 1 out of range"},
        {"figure motion", "needs a SCENE"},
    };
    for (const Case& c : cases) {
        const bool has_out = c.args.find("--out") != std::string::npos;
        const SmearRun run =
            RunSmear(c.args + (has_out ? "" : " --out " + (dir_ / "e.svg").string()));
        EXPECT_EQ(run.status, 1) << c.args << ": " << run.output;
        EXPECT_NE(run.output.find(c.message), std::string::npos) << c.args << ": " << run.output;
    }
}

}  // namespace
