#include "image/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "util/test_temp_dir.h"

namespace smear::image {
namespace {

namespace fs = std::filesystem;

Image Random(int w, int h, std::vector<std::string> channels, std::uint64_t seed) {
    Image image = MakeImage(w, h, std::move(channels));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 10.0f);
    for (float& v : image.pixels) v = u(rng);
    return image;
}

TEST(ImageIo, MultiPartRoundTripKeepsNamesChannelsAttributesAndPixels) {
    const test::TempDir dir("image_io_parts");
    const fs::path path = dir / "parts.exr";
    Image beauty = Random(7, 5, {"R", "G", "B", "A", "R.variance"}, 1);
    beauty.part_name = "beauty";
    beauty.attributes["spp"] = "64";
    Image depth = Random(7, 5, {"Z"}, 2);
    depth.part_name = "depth";
    const std::vector<Image> parts = {beauty, depth};
    WriteFloatExr(path.string(), parts);

    const std::vector<Image> read = ReadImageParts(path.string());
    ASSERT_EQ(read.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(read[i].part_name, parts[i].part_name);
        EXPECT_EQ(read[i].width, 7);
        EXPECT_EQ(read[i].height, 5);
        EXPECT_EQ(read[i].pixels, parts[i].pixels);  // float EXR: bit exact
    }
    // OIIO puts R,G,B,A first; the set of names is what matters.
    auto sorted = [](std::vector<std::string> v) {
        std::sort(v.begin(), v.end());
        return v;
    };
    EXPECT_EQ(sorted(read[0].channels), sorted(beauty.channels));
    EXPECT_EQ(read[0].attributes.at("spp"), "64");
}

TEST(ImageIo, BadFilesNameTheFileAndSayWhatIsWrong) {
    const test::TempDir dir("image_io_bad_files");
    const fs::path good = dir / "good.exr";
    WriteFloatExr(good.string(), std::vector<Image>{Random(64, 64, {"R", "G", "B"}, 3)});

    const fs::path truncated = dir / "truncated.exr";
    {
        std::string bytes(fs::file_size(good), '\0');
        std::ifstream(good, std::ios::binary)
            .read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        std::ofstream(truncated, std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    const fs::path garbage = dir / "garbage.exr";
    std::ofstream(garbage) << "this is not an image";

    const struct {
        fs::path path;
        const char* expected_text;
        ReadLimits limits;
    } cases[] = {
        {dir / "missing.exr", "no such file", {}},
        {dir.path(), "is a directory", {}},
        {truncated, "", {}},
        {garbage, "", {}},
        // 64x64x3 floats = 48 KB is over a 0 MB limit.
        {good, "over the limit of 0 MB", ReadLimits{0, 1024}},
        {good, "over the limit of 2", ReadLimits{4096, 2}},
    };
    for (const auto& c : cases) {
        try {
            ReadImageParts(c.path.string(), c.limits);
            ADD_FAILURE() << c.path << " read without error";
        } catch (const ImageReadError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(c.path.string(), 0), 0u) << what;
            EXPECT_NE(what.find(c.expected_text), std::string::npos) << what;
            EXPECT_EQ(e.path(), c.path.string());
        }
    }
    EXPECT_EQ(ReadImageParts(good.string()).size(), 1u);
}

}  // namespace
}  // namespace smear::image
