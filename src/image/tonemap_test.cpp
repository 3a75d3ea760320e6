#include "image/tonemap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "image/image_io.h"
#include "util/test_temp_dir.h"

namespace smear::image {
namespace {

TEST(SrgbEncode, MatchesTheStandardsPiecesAndClamps) {
    struct Case {
        float linear, encoded;
    };
    // IEC 61966-2-1: 12.92 x below 0.0031308, 1.055 x^(1/2.4) - 0.055 above;
    // the values at 0.5 and 0.18 from the formula in double precision.
    const Case cases[] = {
        {0.0f, 0.0f},         {0.001f, 0.01292f},  {0.0031308f, 0.040449936f},
        {0.18f, 0.46135613f}, {0.5f, 0.73535698f}, {1.0f, 1.0f},
        {4.0f, 1.0f},         {-1.0f, 0.0f},
    };
    for (const Case& c : cases)
        EXPECT_NEAR(SrgbEncode(c.linear), c.encoded, 2e-6f) << c.linear;  // float rounding
    EXPECT_EQ(SrgbEncode(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(FilmicCurve, RisesMonotonicallyFromZeroToAShoulderAtOne) {
    EXPECT_EQ(FilmicCurve(0.0f), 0.0f);
    EXPECT_EQ(FilmicCurve(-2.0f), 0.0f);
    EXPECT_EQ(FilmicCurve(std::numeric_limits<float>::infinity()), 1.0f);
    float previous = 0.0f;
    for (float x = 0.001f; x < 100.0f; x *= 1.1f) {
        const float y = FilmicCurve(x);
        EXPECT_GE(y, previous) << x;
        EXPECT_LE(y, 1.0f) << x;
        previous = y;
    }
    // Narkowicz's fit at 0.6 x 1 = 0.6: (0.6 (2.51 0.6 + 0.03)) / (0.6 (2.43 0.6 + 0.59) + 0.14).
    EXPECT_NEAR(FilmicCurve(1.0f), 0.9216f / 1.3688f, 1e-6f);
    // Unlike the standard curve, values above 1 still differ.
    EXPECT_LT(FilmicCurve(2.0f), FilmicCurve(4.0f));
}

TEST(TonemapToRgb8, AppliesExposureThenTheCurveAndRounds) {
    const std::vector<float> rgb = {0.0f, 0.5f, 1.0f, 0.25f, 2.0f, 0.1f};
    const std::vector<std::uint8_t> standard = TonemapToRgb8(rgb, {});
    // round(255 x sRGB(v)): 0, 187.52 -> 188, 255, 136.96 -> 137, clipped 255, 89.04 -> 89.
    EXPECT_EQ(standard, (std::vector<std::uint8_t>{0, 188, 255, 137, 255, 89}));
    // One stop up doubles every value before the curve.
    std::vector<float> doubled;
    for (float v : rgb) doubled.push_back(2.0f * v);
    EXPECT_EQ(TonemapToRgb8(rgb, {1.0, ToneCurve::Standard}), TonemapToRgb8(doubled, {}));
    const std::vector<std::uint8_t> filmic = TonemapToRgb8(rgb, {0.0, ToneCurve::Filmic});
    EXPECT_LT(filmic[4], 255);  // 2.0 is below the shoulder's clip
    EXPECT_EQ(filmic[0], 0);
}

TEST(ParseToneCurve, NamesTheChoices) {
    EXPECT_EQ(ParseToneCurve("standard"), ToneCurve::Standard);
    EXPECT_EQ(ParseToneCurve("filmic"), ToneCurve::Filmic);
    try {
        ParseToneCurve("aces");
        FAIL() << "accepted \"aces\"";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("expected \"standard\" or \"filmic\""),
                  std::string::npos);
    }
}

TEST(WritePngAtomic, WritesThePixelsAndLeavesNoTemporary) {
    const test::TempDir dir("tonemap_png");
    const std::string path = (dir / "sub" / "a.png").string();  // folder created
    const std::vector<std::uint8_t> rgb8 = {0, 10, 20, 30, 40, 50, 60, 70, 80, 250, 251, 252};
    WritePngAtomic(path, 2, 2, rgb8);
    const Image png = ReadImageParts(path).front();
    ASSERT_EQ(png.width, 2);
    ASSERT_EQ(png.height, 2);
    ASSERT_EQ(png.num_channels(), 3);
    for (size_t i = 0; i < rgb8.size(); ++i)
        EXPECT_EQ(std::lround(png.pixels[i] * 255.0f), rgb8[i]) << i;
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "sub"))
        files += e.is_regular_file();
    EXPECT_EQ(files, 1);
    EXPECT_THROW(WritePngAtomic(path, 3, 2, rgb8), std::runtime_error);  // wrong size
}

}  // namespace
}  // namespace smear::image
