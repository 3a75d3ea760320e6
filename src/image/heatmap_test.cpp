#include "image/heatmap.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "util/test_temp_dir.h"

namespace smear::image {
namespace {

double Luma(std::array<std::uint8_t, 3> c) {
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

TEST(Inferno, EndpointsAreMatplotlibsAndLuminanceRises) {
    // matplotlib inferno(0) = (0.0015, 0.0005, 0.0139), inferno(1) = (0.9884, 0.9984, 0.6449).
    EXPECT_EQ(Inferno(0.0), (std::array<std::uint8_t, 3>{0, 0, 4}));
    EXPECT_EQ(Inferno(1.0), (std::array<std::uint8_t, 3>{252, 255, 164}));
    EXPECT_EQ(Inferno(-3.0), Inferno(0.0));
    EXPECT_EQ(Inferno(7.0), Inferno(1.0));
    EXPECT_EQ(Inferno(std::nan("")), kNonFiniteColour);
    // Perceptually ordered: luminance strictly increases along the map
    // (checked at 64 steps, coarser than one 8-bit step of change).
    for (int i = 1; i <= 64; ++i)
        EXPECT_GT(Luma(Inferno(i / 64.0)), Luma(Inferno((i - 1) / 64.0))) << i;
}

TEST(Heatmap, PngHasTheDocumentedSizeAndColours) {
    const test::TempDir dir("heatmap");
    const auto path = dir / "heatmap.png";
    constexpr int W = 40, H = 30;
    std::vector<float> errors(W * H, 0.0f);
    errors[0] = 2.0f;           // the maximum: top of the scale
    errors[1] = std::nanf("");  // non-finite swatch colour
    errors[W + 0] = 1.0f;       // half way
    WriteHeatmapPng(path.string(), errors, W, H);

    auto in = OIIO::ImageInput::open(path.string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec spec = in->spec();
    const HeatmapLayout layout = HeatmapCanvas(W, H);
    EXPECT_EQ(spec.width, W + kHeatmapLegendWidth);
    EXPECT_EQ(spec.height, kHeatmapMinHeight);  // 30 rows is below the legend's minimum
    EXPECT_EQ(spec.width, layout.width);
    EXPECT_EQ(spec.height, layout.height);
    std::vector<std::uint8_t> pixels(
        static_cast<std::size_t>(spec.width * spec.height * spec.nchannels));
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeUInt8, pixels.data()));
    auto rgb = [&](int x, int y) {
        const std::size_t i = static_cast<std::size_t>((y * spec.width + x) * spec.nchannels);
        return std::array<std::uint8_t, 3>{pixels[i], pixels[i + 1], pixels[i + 2]};
    };
    EXPECT_EQ(rgb(0, 0), Inferno(1.0));
    EXPECT_EQ(rgb(1, 0), kNonFiniteColour);
    EXPECT_EQ(rgb(0, 1), Inferno(0.5));
    EXPECT_EQ(rgb(5, 5), Inferno(0.0));
    // Something (bar, ticks, labels) is drawn in the legend strip.
    int coloured = 0;
    for (int y = 0; y < spec.height; ++y)
        for (int x = W; x < spec.width; ++x) coloured += rgb(x, y) != rgb(W, 0) ? 1 : 0;
    EXPECT_GT(coloured, 16 * 100);  // at least the 16-px-wide bar over most of its height
}

}  // namespace
}  // namespace smear::image
