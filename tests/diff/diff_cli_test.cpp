// Drives the real `smear diff` binary on EXRs written here, checking exit
// codes, the JSON report, sequence mode and the image outputs.

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "image/heatmap.h"
#include "image/image_io.h"
#include "util/test_temp_dir.h"

namespace smear {
namespace {

namespace fs = std::filesystem;
using image::Image;

const std::string kSmear = std::string(SMEAR_BINARY_DIR) + "/bin/smear";

struct RunResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

std::string Slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class DiffCli : public ::testing::Test {
protected:
    // A failed test's folder stays, for reading the images and report it wrote.
    void TearDown() override {
        if (HasFailure()) dir_.Keep();
    }

    fs::path Path(const std::string& name) const { return dir_ / name; }

    std::string Write(const std::string& name, const Image& image) {
        fs::create_directories(Path(name).parent_path());
        image::WriteFloatExr(Path(name).string(), std::vector<Image>{image});
        return Path(name).string();
    }

    RunResult Smear(const std::string& args) const {
        const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
        const std::string command = Quote(kSmear) + " diff " + args + " >" + Quote(out.string()) +
                                    " 2>" + Quote(err.string());
        const int status = std::system(command.c_str());
        RunResult run;
        run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        run.out = Slurp(out);
        run.err = Slurp(err);
        return run;
    }

    static std::string Quote(const std::string& s) { return "'" + s + "'"; }

    test::TempDir dir_{std::string("diff_cli_") +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name()};
};

Image Gradient(int w, int h, std::vector<std::string> channels = {"R", "G", "B"}) {
    Image image = image::MakeImage(w, h, std::move(channels));
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] = static_cast<float>(i % 97) / 97.0f;
    return image;
}

Image Offset(Image image, float delta, int count) {
    for (int i = 0; i < count; ++i) image.pixels[static_cast<std::size_t>(i)] += delta;
    return image;
}

TEST_F(DiffCli, ExitCodesFollowIdiff) {
    const std::string ref = Write("ref.exr", Gradient(16, 12));
    const std::string same = Write("same.exr", Gradient(16, 12));
    const std::string small = Write("small.exr", Offset(Gradient(16, 12), 1e-3f, 3));
    const std::string big = Write("big.exr", Offset(Gradient(16, 12), 0.5f, 1));
    const std::string other_size = Write("size.exr", Gradient(16, 13));
    const std::string other_channels = Write("y.exr", Gradient(16, 12, {"Y"}));
    Image with_nan = Gradient(16, 12);
    with_nan.pixels[40] = std::numeric_limits<float>::quiet_NaN();
    const std::string nan = Write("nan.exr", with_nan);
    const std::string missing = Path("missing.exr").string();

    const struct {
        std::string args;
        int expected;
    } cases[] = {
        {ref + " " + same, 0},
        {ref + " " + small, 2},                               // default fail 1e-6
        {ref + " " + small + " --warn 1e-4 --fail 1e-2", 1},  // 3 values of 1e-3
        {ref + " " + small + " --fail 1e-2 --warn 1e-2", 0},
        {ref + " " + big + " --fail 1 --warn 1 --hardfail 0.4", 2},
        {ref + " " + big + " --fail 0.1 --failpercent 1 --warn 1", 0},  // 1 pixel of 192 = 0.52%
        {ref + " " + other_size, 3},
        {ref + " " + other_channels, 3},
        {ref + " " + same + " --channels R,Z", 3},
        {ref + " " + same + " --channels B,G", 0},
        {ref + " " + nan + " --fail 10 --warn 10", 2},
        {ref + " " + missing, 4},
        {missing + " " + ref, 4},
        {ref + " " + dir_.path().string(), 4},
        // Usage errors are errors, never 1 (warn): a mistyped option or value.
        {ref + " " + same + " --wran 1e-4", 4},
        {ref + " " + same + " --warn lots", 4},
        {ref, 4},
        {ref + " " + same + " --help", 0},
    };
    for (const auto& c : cases) {
        const RunResult run = Smear(c.args);
        EXPECT_EQ(run.exit_code, c.expected) << c.args << "\n" << run.out << run.err;
    }
    const RunResult missing_run = Smear(ref + " " + missing);
    EXPECT_NE(missing_run.err.find(missing), std::string::npos) << missing_run.err;
    EXPECT_NE(missing_run.err.find("no such file"), std::string::npos) << missing_run.err;
    const RunResult size_run = Smear(ref + " " + other_size);
    EXPECT_NE(size_run.out.find("16x12"), std::string::npos) << size_run.out;
    EXPECT_NE(size_run.out.find("16x13"), std::string::npos) << size_run.out;
}

TEST_F(DiffCli, TruncatedAndOversizedFilesAreFileErrors) {
    const std::string ref = Write("ref.exr", Gradient(64, 64));
    const fs::path cut = Path("cut.exr");
    {
        std::string bytes(fs::file_size(ref), '\0');
        std::ifstream(ref, std::ios::binary)
            .read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        std::ofstream(cut, std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    const RunResult truncated = Smear(ref + " " + cut.string());
    EXPECT_EQ(truncated.exit_code, 4) << truncated.out << truncated.err;
    EXPECT_NE(truncated.err.find(cut.string()), std::string::npos) << truncated.err;

    // 600x600x1 float = 1.37 MB, over a 1 MB limit: refused before reading pixels.
    const std::string large = Write("large.exr", Gradient(600, 600, {"Y"}));
    const RunResult oversized = Smear(large + " " + large + " --max-image-mb 1");
    EXPECT_EQ(oversized.exit_code, 4);
    EXPECT_NE(oversized.err.find("over the limit of 1 MB"), std::string::npos) << oversized.err;
    EXPECT_EQ(Smear(large + " " + large).exit_code, 0);
}

TEST_F(DiffCli, JsonReportParsesAndHasTheFields) {
    const std::string ref = Write("ref.exr", Gradient(16, 12));
    Image test_image = Gradient(16, 12);
    // Pixel (5, 2) channel G: index (2 * 16 + 5) * 3 + 1.
    test_image.pixels[(2 * 16 + 5) * 3 + 1] += 0.25f;
    const std::string test = Write("test.exr", test_image);
    const RunResult run = Smear(ref + " " + test + " --json");
    EXPECT_EQ(run.exit_code, 2);
    const nlohmann::json j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j.at("status"), "fail");
    EXPECT_EQ(j.at("exit_code"), 2);
    EXPECT_FALSE(j.at("reasons").empty());
    EXPECT_EQ(j.at("options").at("fail"), 1e-6);
    ASSERT_EQ(j.at("parts").size(), 1u);
    const auto& part = j.at("parts")[0];
    EXPECT_EQ(part.at("width"), 16);
    EXPECT_EQ(part.at("height"), 12);
    ASSERT_EQ(part.at("channels").size(), 3u);
    const auto& overall = part.at("overall");
    EXPECT_NEAR(overall.at("max_error").get<double>(), 0.25, 1e-6);  // float storage of 0.25 + v
    EXPECT_EQ(overall.at("max_at").at("x"), 5);
    EXPECT_EQ(overall.at("max_at").at("y"), 2);
    EXPECT_EQ(overall.at("max_at").at("channel"), "G");
    EXPECT_EQ(overall.at("fail_count"), 1);
    // One error of 0.25 among 576 values.
    EXPECT_NEAR(overall.at("rms_error").get<double>(), 0.25 / std::sqrt(576.0), 1e-6);
    for (const char* key :
         {"mean_error", "psnr", "warn_percent", "fail_percent", "test_nan", "test_inf", "ssim"})
        EXPECT_TRUE(overall.contains(key)) << key;
    EXPECT_EQ(part.at("channels")[0].at("psnr"), "inf");  // R identical
    EXPECT_EQ(part.at("noise").at("performed"), false);

    const RunResult missing = Smear(ref + " " + Path("nope.exr").string() + " --json");
    EXPECT_EQ(missing.exit_code, 4);
    const nlohmann::json m = nlohmann::json::parse(missing.out);
    EXPECT_EQ(m.at("status"), "file_error");
    EXPECT_NE(m.at("error").get<std::string>().find("nope.exr"), std::string::npos);
}

TEST_F(DiffCli, MultiPartFilesCompareEveryPartByName) {
    Image beauty = Gradient(8, 8);
    beauty.part_name = "beauty";
    Image depth = Gradient(8, 8, {"Z"});
    depth.part_name = "depth";
    const std::string ref = Path("ref.exr").string();
    image::WriteFloatExr(ref, std::vector<Image>{beauty, depth});
    Image changed = Offset(depth, 0.5f, 1);
    const std::string test = Path("test.exr").string();
    image::WriteFloatExr(test, std::vector<Image>{changed, beauty});  // other order
    const RunResult run = Smear(ref + " " + test + " --json");
    EXPECT_EQ(run.exit_code, 2) << run.out;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    ASSERT_EQ(j.at("parts").size(), 2u);
    EXPECT_EQ(j.at("parts")[0].at("name"), "beauty");
    EXPECT_EQ(j.at("parts")[0].at("status"), "pass");
    EXPECT_EQ(j.at("parts")[1].at("name"), "depth");
    EXPECT_EQ(j.at("parts")[1].at("status"), "fail");
}

Image Noisy(int w, int h, double mean, double sigma, std::mt19937_64& rng) {
    Image image = image::MakeImage(w, h, {"R", "G", "B", "R.variance", "G.variance", "B.variance"});
    std::normal_distribution<double> noise(0.0, sigma);
    for (std::size_t p = 0; p < static_cast<std::size_t>(w * h); ++p)
        for (std::size_t c = 0; c < 3; ++c) {
            image.pixels[p * 6 + c] = static_cast<float>(mean + noise(rng));
            image.pixels[p * 6 + 3 + c] = static_cast<float>(sigma * sigma);
        }
    return image;
}

TEST_F(DiffCli, NoiseAwareModeIsAutomaticWithVarianceChannels) {
    std::mt19937_64 rng(2718);
    const std::string ref = Write("ref.exr", Noisy(48, 48, 0.5, 0.02, rng));
    const std::string fair = Write("fair.exr", Noisy(48, 48, 0.5, 0.02, rng));
    const std::string biased = Write("biased.exr", Noisy(48, 48, 0.505, 0.02, rng));
    const struct {
        std::string args;
        int expected;
    } cases[] = {
        {ref + " " + fair, 0},
        {ref + " " + biased, 2},
        {ref + " " + fair + " --no-noise-aware", 2},  // noise exceeds the 1e-6 threshold
        {ref + " " + fair + " --no-noise-aware --fail 1 --warn 1", 0},
        {ref + " " + fair + " --noise-aware --alpha 0.05", 0},
    };
    for (const auto& c : cases) {
        const RunResult run = Smear(c.args);
        EXPECT_EQ(run.exit_code, c.expected) << c.args << "\n" << run.out << run.err;
    }
    const nlohmann::json j = nlohmann::json::parse(Smear(ref + " " + biased + " --json").out);
    const auto& noise = j.at("parts")[0].at("noise");
    EXPECT_EQ(noise.at("performed"), true);
    EXPECT_EQ(noise.at("passed"), false);
    EXPECT_EQ(noise.at("variance_source"), "ref+test");
}

TEST_F(DiffCli, DiffImageAndHeatmapHaveTheRightSize) {
    const std::string ref = Write("ref.exr", Gradient(24, 10, {"R", "G", "B", "A"}));
    const std::string test =
        Write("test.exr", Offset(Gradient(24, 10, {"R", "G", "B", "A"}), 0.1f, 9));
    const std::string diff = Path("out/diff.exr").string();
    const std::string heat = Path("heat.png").string();
    fs::create_directories(Path("out"));
    const RunResult run = Smear(ref + " " + test + " --diff-image " + diff + " --heatmap " + heat);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;

    const auto d = image::ReadImageParts(diff);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0].width, 24);
    EXPECT_EQ(d[0].height, 10);
    EXPECT_EQ(d[0].channels, (std::vector<std::string>{"R", "G", "B", "A"}));
    EXPECT_NEAR(d[0].pixels[0], 0.1f, 1e-6);  // |(v + 0.1f) - v| in float
    EXPECT_EQ(d[0].pixels[20], 0.0f);

    auto in = OIIO::ImageInput::open(heat);
    ASSERT_TRUE(in);
    const image::HeatmapLayout layout = image::HeatmapCanvas(24, 10);
    EXPECT_EQ(in->spec().width, layout.width);
    EXPECT_EQ(in->spec().height, layout.height);

    const RunResult bad =
        Smear(ref + " " + test + " --diff-image " + Path("no/such/dir/d.exr").string());
    EXPECT_EQ(bad.exit_code, 4);
    EXPECT_NE(bad.err.find("no/such/dir/d.exr"), std::string::npos) << bad.err;
}

std::string FrameName(const char* pattern, int frame) {
    char name[128];
    std::snprintf(name, sizeof name, pattern, frame);
    return name;
}

TEST_F(DiffCli, SequencesPairFramesByNumber) {
    // Different naming on each side: only the last run of digits pairs frames.
    for (int f : {1, 2, 3}) Write(FrameName("ref/beauty.%04d.exr", f), Gradient(8, 8));
    for (int f : {1, 2}) Write(FrameName("test/v2_render_%d.exr", f), Gradient(8, 8));
    std::ofstream(Path("test/notes.txt")) << "not an image";
    const std::string dirs = Path("ref").string() + " " + Path("test").string();

    const RunResult missing = Smear(dirs);
    EXPECT_EQ(missing.exit_code, 2) << missing.out << missing.err;
    EXPECT_NE(missing.out.find("frame 3"), std::string::npos) << missing.out;
    EXPECT_NE(missing.out.find("missing in TEST"), std::string::npos) << missing.out;
    EXPECT_NE(missing.out.find("summary: 2 frames compared: 2 pass"), std::string::npos)
        << missing.out;

    const nlohmann::json j = nlohmann::json::parse(Smear(dirs + " --json").out);
    EXPECT_EQ(j.at("status"), "fail");
    EXPECT_EQ(j.at("missing_in_test"), nlohmann::json::array({3}));
    EXPECT_EQ(j.at("missing_in_ref"), nlohmann::json::array());
    ASSERT_EQ(j.at("frames").size(), 3u);
    EXPECT_EQ(j.at("frames")[0].at("status"), "pass");
    EXPECT_EQ(j.at("counts").at("pass"), 2);

    // Complete, with one frame over the warn threshold only: worst frame wins.
    Write(FrameName("test/v2_render_%d.exr", 3), Offset(Gradient(8, 8), 1e-3f, 1));
    EXPECT_EQ(Smear(dirs + " --warn 1e-4 --fail 1e-2").exit_code, 1);
    EXPECT_EQ(Smear(dirs + " --warn 1e-2 --fail 1e-2").exit_code, 0);
    Write(FrameName("test/v2_render_%d.exr", 2), Gradient(9, 8));
    EXPECT_EQ(Smear(dirs + " --warn 1e-4 --fail 1e-2").exit_code, 3);

    // Per-frame outputs land in the named directories.
    const RunResult outputs = Smear(dirs + " --warn 1 --fail 1 --diff-image " + Path("d").string() +
                                    " --heatmap " + Path("h").string());
    EXPECT_TRUE(fs::exists(Path("d/v2_render_1.diff.exr")));
    EXPECT_TRUE(fs::exists(Path("h/v2_render_3.heatmap.png")));

    // Two files with the same frame number on one side cannot be paired.
    Write(FrameName("test/other_%d.exr", 1), Gradient(8, 8));
    const RunResult ambiguous = Smear(dirs);
    EXPECT_EQ(ambiguous.exit_code, 4);
    EXPECT_NE(ambiguous.err.find("frame 1 is ambiguous"), std::string::npos) << ambiguous.err;
}

}  // namespace
}  // namespace smear
