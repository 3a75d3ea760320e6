// The pieces under the rendered figure kinds: exposures at any time, sRGB,
// images and arrows through layout and cairo, and the strobe and motion
// figures on a small scene written here (tests/figure/ checks their content
// on the shipped scenes through the binary).

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "figure/canvas.h"
#include "figure/frame_render.h"
#include "figure/motion_figure.h"
#include "figure/strobe_figure.h"
#include "figure/test_support.h"
#include "scene/loader.h"
#include "util/test_temp_dir.h"

namespace smear::figure {
namespace {

using testing::FixedMeasure;

TEST(NiceFloor, LargestOneTwoOrFiveTimesAPowerOfTenNotAbove) {
    const struct {
        double value, expected;
    } cases[] = {{1.0, 1.0},   {1.9, 1.0},  {2.0, 2.0},   {4.99, 2.0},    {5.0, 5.0}, {9.9, 5.0},
                 {10.0, 10.0}, {0.37, 0.2}, {0.05, 0.05}, {123.0, 100.0}, {0.9, 0.5}};
    for (const auto& c : cases)
        // Powers of ten below 1 are not exact in binary: rounding only.
        EXPECT_NEAR(NiceFloor(c.value), c.expected, 1e-12 * c.expected) << c.value;
    EXPECT_THROW(NiceFloor(0.0), std::invalid_argument);
}

TEST(ExposureOf, AnyIntervalBecomesAFrameOfAdjustedSettings) {
    const scene::RenderSettings base;  // 24 fps, shutter 0.5, centred
    const struct {
        double open, close;
    } cases[] = {{0.5, 0.52}, {0.0, 0.1}, {-0.3, -0.2}, {1.25, 1.25}, {-0.5, 0.5}, {2.4, 3.0}};
    for (const auto& c : cases) {
        const Exposure e = ExposureOf(base, c.open, c.close);
        const scene::ShutterInterval i = scene::ShutterIntervalForFrame(e.settings, e.frame);
        // frame / (frame / open) and (close - open) * fps / fps: a few ulps.
        EXPECT_NEAR(i.open, c.open, 1e-15 * (1.0 + std::abs(c.open))) << c.open;
        EXPECT_NEAR(i.close, c.close, 1e-15 * (1.0 + std::abs(c.close))) << c.close;
        EXPECT_EQ(e.settings.shutter_curve, base.shutter_curve);
    }
    EXPECT_THROW(ExposureOf(base, 1.0, 0.5), std::invalid_argument);
    EXPECT_THROW(ExposureOf(base, NAN, 0.5), std::invalid_argument);
}

TEST(FigureRenderSize, KeepsTheScenesAspect) {
    scene::RenderSettings s;
    s.width = 640;
    s.height = 360;
    EXPECT_EQ(FigureRenderSize(s, std::nullopt), glm::ivec2(320, 180));
    EXPECT_EQ(FigureRenderSize(s, 100), glm::ivec2(100, 56));  // 56.25 rounds down
    s.width = 200;
    s.height = 200;
    EXPECT_EQ(FigureRenderSize(s, std::nullopt), glm::ivec2(200, 200));  // never upscaled
    EXPECT_THROW(FigureRenderSize(s, 7), std::invalid_argument);
}

TEST(Srgb, EncodesTheStandardCurveAndClamps) {
    EXPECT_EQ(LinearToSrgb8(0.0), 0);
    EXPECT_EQ(LinearToSrgb8(1.0), 255);
    EXPECT_EQ(LinearToSrgb8(0.5), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
    EXPECT_EQ(LinearToSrgb8(0.002), 7);  // linear toe: 12.92 * 0.002 * 255 = 6.6
    EXPECT_EQ(LinearToSrgb8(-1.0), 0);
    EXPECT_EQ(LinearToSrgb8(7.0), 255);
    EXPECT_EQ(LinearToSrgb8(NAN), 0);
    for (int code = 0; code < 256; ++code)
        EXPECT_EQ(LinearToSrgb8(Srgb8ToLinear(static_cast<uint8_t>(code))), code);
}

TEST(ImagesAndArrows, LayoutPlacesThemInDataCoordinates) {
    Panel p;
    p.frame = false;
    p.equal_aspect = true;
    p.x.range = glm::dvec2(0.0, 40.0);
    p.y.range = glm::dvec2(0.0, 20.0);
    auto rgb = std::make_shared<std::vector<uint8_t>>(40 * 20 * 3, 128);
    p.images.push_back({40, 20, rgb, {0.0, 0.0}, {40.0, 20.0}, "img"});
    Arrow long_arrow;
    long_arrow.from = {10.0, 10.0};
    long_arrow.to = {30.0, 10.0};
    long_arrow.head = 5.0;
    Arrow short_arrow = long_arrow;
    short_arrow.to = {10.1, 10.0};
    p.arrows = {long_arrow, short_arrow};
    Figure f;
    f.width = 500;
    f.height = 300;
    f.panels.push_back(p);
    const Drawing d = LayoutFigure(f, FixedMeasure());
    ASSERT_EQ(d.images.size(), 1u);
    const Rect r = d.images[0].rect;
    EXPECT_NEAR(r.width() / r.height(), 2.0, 1e-12);  // equal aspect
    EXPECT_TRUE(d.plot_areas[0].Contains({r.x0, r.y0}, 1e-9));
    EXPECT_TRUE(d.plot_areas[0].Contains({r.x1, r.y1}, 1e-9));
    ASSERT_EQ(d.arrows.size(), 2u);
    const double per_unit = r.width() / 40.0;
    // Data (10, 10) is the image's middle row, a quarter of the way across; y flips.
    EXPECT_NEAR(d.arrows[0].from.x, r.x0 + 10.0 * per_unit, 1e-9);
    EXPECT_NEAR(d.arrows[0].from.y, r.y1 - 10.0 * per_unit, 1e-9);
    EXPECT_NEAR(d.arrows[0].to.x - d.arrows[0].from.x, 20.0 * per_unit, 1e-9);
    EXPECT_EQ(d.arrows[0].head, 5.0);
    // A head never longer than half its arrow.
    EXPECT_NEAR(d.arrows[1].head, 0.05 * per_unit, 1e-9);

    p.images[0].rgb = std::make_shared<std::vector<uint8_t>>(5);
    f.panels[0] = p;
    EXPECT_THROW(LayoutFigure(f, FixedMeasure()), std::invalid_argument);
}

TEST(ImagesAndArrows, CairoPaintsImagePixelsInRgbOrder) {
    // A 2 x 1 image, red then blue, over a whole 100 x 50 pt page at 72 dpi.
    Drawing d;
    d.width = 100;
    d.height = 50;
    auto rgb =
        std::make_shared<std::vector<uint8_t>>(std::vector<uint8_t>{250, 20, 10, 5, 30, 240});
    d.images.push_back({{0.0, 0.0, 100.0, 50.0}, 2, 1, rgb, "two"});
    const test::TempDir dir("figure_image_png");
    const std::string file = (dir / "two.png").string();
    WriteDrawing(d, file, CanvasOptions{72.0});
    cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
    ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    auto pixel = [&](int x, int y) {
        uint32_t word;
        std::memcpy(&word, data + y * stride + 4 * x, 4);
        return glm::ivec3((word >> 16) & 0xFF, (word >> 8) & 0xFF, word & 0xFF);
    };
    // Far from the seam the bilinear filter returns the pixels as they are.
    EXPECT_EQ(pixel(5, 25), glm::ivec3(250, 20, 10));
    EXPECT_EQ(pixel(95, 25), glm::ivec3(5, 30, 240));
    cairo_surface_destroy(s);
}

// A cube crossing the view left to right at 2 m/s, 5 m in front of a still
// camera, over a ground plane.
scene::Scene MovingCube(const std::string& shutter = "0.5") {
    return scene::LoadSceneFromString(R"(
format = 1
[render]
width = 64
height = 36
fps = 24
frames = [0, 24]
shutter = )" + shutter + R"(
[camera]
fov_deg = 40
position = [0, 0.5, 5]
look_at = [0, 0.5, 0]
[[light]]
type = "environment"
intensity = 1
[[object]]
name = "ground"
mesh = "meshes/ground.obj"
[[object]]
name = "cube"
mesh = "meshes/cube.obj"
path = "linear"
  [[object.key]]
  time = 0.0
  position = [-1, 0.5, 0]
  [[object.key]]
  time = 1.0
  position = [1, 0.5, 0]
)",
                                      std::string(SMEAR_SOURCE_DIR) + "/scenes/moving_cube.toml");
}

TEST(Strobe, InstantsSpanTheExposureAndBothPanelsSpendTheSameSamples) {
    const scene::Scene s = MovingCube();
    StrobeSettings settings;
    settings.render.frame = 12;
    settings.render.width = 32;
    settings.render.spp = 1;
    settings.instants = 3;
    const StrobeGeometry g = ComputeStrobe(s, settings);
    EXPECT_EQ(g.width, 32);
    EXPECT_EQ(g.height, 18);
    // Frame 12, half-frame shutter centred on 0.5 s.
    ASSERT_EQ(g.times.size(), 3u);
    EXPECT_NEAR(g.times[0], 0.5 - 0.25 / 24.0, 1e-15);
    EXPECT_NEAR(g.times[1], 0.5, 1e-15);
    EXPECT_NEAR(g.times[2], 0.5 + 0.25 / 24.0, 1e-15);
    EXPECT_EQ(g.ghosted, std::vector<int>{1});  // the cube; the ground stays
    EXPECT_EQ(g.instant_spp, 4);                // one sample at each of 2 x 2 sub-pixels
    EXPECT_EQ(g.blur_spp, 12);
    EXPECT_EQ(g.onion.size(), 3u * 32u * 18u);
    EXPECT_EQ(g.blurred.size(), 3u * 32u * 18u);
    const Figure f = StrobeFigure(g, StrobeComposite::Fade, "cube");
    const Drawing d = LayoutFigure(f, FixedMeasure());
    ASSERT_EQ(d.images.size(), 2u);
    EXPECT_EQ(d.images[0].id, "onion");
    EXPECT_EQ(d.images[1].id, "blurred");
}

TEST(Strobe, RefusesExposuresThatShowNoMotion) {
    const scene::Scene s = MovingCube();
    StrobeSettings settings;
    settings.render.width = 16;
    settings.render.frame = 30;  // after the last key: the cube holds still
    EXPECT_THROW(ComputeStrobe(s, settings), std::invalid_argument);
    settings.render.frame = 12;
    settings.object = 0;  // the ground
    EXPECT_THROW(ComputeStrobe(s, settings), std::invalid_argument);
    settings.object.reset();
    settings.instants = 1;
    EXPECT_THROW(ComputeStrobe(s, settings), std::invalid_argument);
    settings.instants = 3;
    settings.span = glm::dvec2(0.6, 0.4);
    EXPECT_THROW(ComputeStrobe(s, settings), std::invalid_argument);
    const scene::Scene closed = MovingCube("0");
    settings.span.reset();
    try {
        ComputeStrobe(closed, settings);
        ADD_FAILURE() << "a closed shutter shows one instant";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--span"), std::string::npos) << e.what();
    }
}

TEST(Motion, ArrowsPointAlongTheCubesMotionAtTheDefaultScale) {
    const scene::Scene s = MovingCube();
    MotionSettings settings;
    settings.render.frame = 12;
    settings.render.spp = 1;
    const MotionGeometry g = ComputeMotion(s, settings);
    EXPECT_EQ(g.grid, 4);  // 64 / 32 = 2, raised to the smallest useful grid
    ASSERT_FALSE(g.arrows.empty());
    // 2 m/s over a 1/48 s shutter is 4.2 cm, at 5 m and 36 px per 40 degrees
    // about 0.41 px: every arrow points right (screen x) within rounding, as
    // the cube is translated only.
    for (const MotionArrowSample& a : g.arrows) {
        EXPECT_GT(a.motion.x, 0.3);
        EXPECT_LT(std::abs(a.motion.y), 0.05 * a.motion.x);
        EXPECT_EQ(a.pixel.x % g.grid, g.grid / 2);
        EXPECT_EQ(a.pixel.y % g.grid, g.grid / 2);
    }
    EXPECT_EQ(g.scale, NiceFloor(0.9 * g.grid / g.typical_motion));
    const Drawing d = LayoutFigure(MotionFigure(g, "cube"), FixedMeasure());
    EXPECT_EQ(d.arrows.size(), g.arrows.size() + 1);  // and the reference arrow

    settings.grid = 1;
    EXPECT_THROW(ComputeMotion(s, settings), std::invalid_argument);
    settings.grid.reset();
    settings.arrow_scale = -1.0;
    EXPECT_THROW(ComputeMotion(s, settings), std::invalid_argument);
}

}  // namespace
}  // namespace smear::figure
