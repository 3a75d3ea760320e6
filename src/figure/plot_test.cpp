#include "figure/plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "figure/canvas.h"
#include "figure/test_support.h"
#include "util/test_temp_dir.h"

namespace smear::figure {
namespace {

using testing::CountOccurrences;
using testing::FixedMeasure;
using testing::ReadFile;
using testing::SvgFill;

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
    struct Case {
        double lo, hi;
        int count;
        std::vector<double> expected;
    };
    const Case cases[] = {
        {0.0, 1.0, 5, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}},
        {0.0, 1.0, 2, {0.0, 0.5, 1.0}},
        {-0.3, 16.5, 8, {0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0}},
        {-5.2, 3.1, 4, {-4.0, -2.0, 0.0, 2.0}},
        {95.0, 1020.0, 4, {200.0, 400.0, 600.0, 800.0, 1000.0}},
        {0.7, 0.71, 2, {0.7, 0.705, 0.71}},
    };
    for (const Case& c : cases) {
        const std::vector<double> ticks = NiceTicks(c.lo, c.hi, c.count);
        ASSERT_EQ(ticks.size(), c.expected.size()) << c.lo << ".." << c.hi;
        // Ticks are k * step, so they differ from the decimal values by rounding only.
        for (size_t i = 0; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i], c.expected[i], 1e-12);
    }
    EXPECT_TRUE(NiceTicks(1.0, 1.0, 5).empty());
    EXPECT_TRUE(NiceTicks(2.0, 1.0, 5).empty());
}

TEST(FormatTick, DecimalsFollowTheStepAndMinusIsTypographic) {
    struct Case {
        double value, step;
        const char* expected;
    };
    const Case cases[] = {
        {0.0, 1.0, "0"},         {2.0, 2.0, "2"},         {0.5, 0.5, "0.5"},
        {0.25, 0.05, "0.25"},    {-4.0, 2.0, "\u22124"},  {-0.0, 0.1, "0.0"},
        {1000.0, 200.0, "1000"}, {0.705, 0.005, "0.705"},
    };
    for (const Case& c : cases) EXPECT_EQ(FormatTick(c.value, c.step), c.expected);
}

TEST(TextBox, AlignmentPlacesTheBoxAroundTheAnchor) {
    const TextExtents e{30.0, 8.0, 2.0};
    PageText t;
    t.at = {100.0, 50.0};
    struct Case {
        HAlign h;
        VAlign v;
        bool vertical;
        Rect expected;
    };
    const Case cases[] = {
        {HAlign::Left, VAlign::Baseline, false, {100.0, 42.0, 130.0, 52.0}},
        {HAlign::Center, VAlign::Middle, false, {85.0, 45.0, 115.0, 55.0}},
        {HAlign::Right, VAlign::Top, false, {70.0, 50.0, 100.0, 60.0}},
        {HAlign::Left, VAlign::Bottom, false, {100.0, 40.0, 130.0, 50.0}},
        // Reading upwards: the text's top faces left, its length runs up the page.
        {HAlign::Center, VAlign::Top, true, {100.0, 35.0, 110.0, 65.0}},
    };
    for (const Case& c : cases) {
        t.h = c.h;
        t.v = c.v;
        t.vertical = c.vertical;
        const Rect r = TextBox(t, e);
        EXPECT_DOUBLE_EQ(r.x0, c.expected.x0);
        EXPECT_DOUBLE_EQ(r.y0, c.expected.y0);
        EXPECT_DOUBLE_EQ(r.x1, c.expected.x1);
        EXPECT_DOUBLE_EQ(r.y1, c.expected.y1);
    }
}

Figure TwoPanelFigure() {
    Figure f;
    f.title = "A test figure";
    f.columns = 2;
    Panel a;
    a.title = "line";
    a.x.label = "x";
    a.y.label = "y";
    a.lines.push_back(
        {{{0.0, 0.0}, {1.0, 2.0}, {2.0, 1.0}}, palette::kBlack, 1.5, Dash::Solid, false, "data"});
    a.marks.push_back({{{0.0, 0.0}, {1.0, 2.0}, {2.0, 1.0}},
                       MarkShape::Circle,
                       palette::kRed,
                       6.0,
                       true,
                       "points",
                       "red"});
    a.labels.push_back({{2.0, 1.0},
                        {8.0, 0.0},
                        "a label that runs far to the right",
                        HAlign::Left,
                        VAlign::Middle,
                        9.0,
                        palette::kBlack});
    f.panels.push_back(a);
    Panel b;
    b.title = "square";
    b.equal_aspect = true;
    b.frame = false;
    b.marks.push_back({{{-1.0, -1.0}, {1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}},
                       MarkShape::Square,
                       palette::kBlue,
                       6.0,
                       true,
                       "",
                       "blue"});
    f.panels.push_back(b);
    return f;
}

TEST(LayoutFigure, MapsDataLinearlyIntoEachPlotArea) {
    const Drawing d = LayoutFigure(TwoPanelFigure(), FixedMeasure());
    ASSERT_EQ(d.plot_areas.size(), 2u);
    std::vector<glm::dvec2> red, blue;
    for (const PageMark& m : d.marks) {
        if (m.id == "red") red.push_back(m.center);
        if (m.id == "blue") blue.push_back(m.center);
    }
    ASSERT_EQ(red.size(), 3u);
    ASSERT_EQ(blue.size(), 4u);
    // Page y grows downwards: data (1, 2) is above (0, 0) and (2, 1) between.
    EXPECT_LT(red[1].y, red[2].y);
    EXPECT_LT(red[2].y, red[0].y);
    // Linear in x: the middle point is halfway across (to rounding).
    EXPECT_NEAR(red[1].x, 0.5 * (red[0].x + red[2].x), 1e-9);
    EXPECT_NEAR(red[2].y, 0.5 * (red[0].y + red[1].y), 1e-9);
    for (const glm::dvec2& p : red) EXPECT_TRUE(d.plot_areas[0].Contains(p));
    // Equal aspect: the square's corners are as far apart across as down.
    EXPECT_NEAR(std::abs(blue[1].x - blue[0].x), std::abs(blue[1].y - blue[0].y), 1e-9);
    for (const glm::dvec2& p : blue) EXPECT_TRUE(d.plot_areas[1].Contains(p));
}

TEST(LayoutFigure, KeepsEveryTextOnThePageAndLabelsInsideTheirPlot) {
    const MeasureText measure = FixedMeasure();
    const Figure f = TwoPanelFigure();
    const Drawing d = LayoutFigure(f, measure);
    const Rect page{0.0, 0.0, d.width, d.height};
    for (const PageText& t : d.texts) {
        const Rect box = TextBox(t, measure(t.text, t.size, t.bold));
        EXPECT_TRUE(page.Contains({box.x0, box.y0}) && page.Contains({box.x1, box.y1})) << t.text;
        if (t.text == f.panels[0].labels[0].text) {
            // 1e-6 pt: the padding loop stops within a hundredth of a point and adds one.
            EXPECT_LE(box.x1, d.plot_areas[0].x1 + 1e-6);
        }
    }
}

TEST(LayoutFigure, LegendListsEachNamedSeriesOnce) {
    const Drawing d = LayoutFigure(TwoPanelFigure(), FixedMeasure());
    int legend_marks = 0, data_text = 0, points_text = 0;
    for (const PageMark& m : d.marks) legend_marks += m.id == "legend";
    for (const PageText& t : d.texts) {
        data_text += t.text == "data";
        points_text += t.text == "points";
    }
    EXPECT_EQ(legend_marks, 1);
    EXPECT_EQ(data_text, 1);
    EXPECT_EQ(points_text, 1);
}

TEST(LayoutFigure, RejectsBadFigures) {
    EXPECT_THROW(LayoutFigure(Figure{}, FixedMeasure()), std::invalid_argument);
    Figure nan = TwoPanelFigure();
    nan.panels[0].lines[0].points[1].y = std::nan("");
    EXPECT_THROW(LayoutFigure(nan, FixedMeasure()), std::invalid_argument);
    Figure tiny = TwoPanelFigure();
    tiny.width = 80.0;
    EXPECT_THROW(LayoutFigure(tiny, FixedMeasure()), std::invalid_argument);
}

TEST(Canvas, OutputFormatFollowsTheExtension) {
    EXPECT_EQ(OutputFormatForPath("a/b.svg"), OutputFormat::Svg);
    EXPECT_EQ(OutputFormatForPath("B.PDF"), OutputFormat::Pdf);
    EXPECT_EQ(OutputFormatForPath("x.y/fig.png"), OutputFormat::Png);
    EXPECT_THROW(OutputFormatForPath("fig.jpg"), std::invalid_argument);
    EXPECT_THROW(OutputFormatForPath("x.svg/fig"), std::invalid_argument);
}

TEST(Canvas, WritesOneSvgPathPerFilledMarkAndEveryFormat) {
    const test::TempDir dir("figure_canvas");
    const Figure f = TwoPanelFigure();
    const Drawing d = WriteFigure(f, (dir / "f.svg").string());
    const std::string svg = ReadFile(dir / "f.svg");
    ASSERT_NE(svg.find("<svg"), std::string::npos);
    // Three red marks plus the legend's sample; four blue squares, no legend.
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kRed)), 4u);
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kBlue)), 4u);
    EXPECT_EQ(d.marks.size(), 8u);

    WriteFigure(f, (dir / "f.pdf").string());
    WriteFigure(f, (dir / "f.png").string(), CanvasOptions{72.0});
    const std::string pdf = ReadFile(dir / "f.pdf");
    const std::string png = ReadFile(dir / "f.png");
    EXPECT_EQ(pdf.rfind("%PDF", 0), 0u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    // At 72 dpi one pixel per point: IHDR holds the width and height big-endian.
    auto be32 = [&](size_t at) {
        return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
               (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
               (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
               static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(be32(16), static_cast<unsigned>(f.width));
    EXPECT_EQ(be32(20), static_cast<unsigned>(f.height));
    // A folder that cannot exist (a file is in the way): an error naming it,
    // and the figure already written stays whole.
    EXPECT_THROW(WriteFigure(f, (dir / "f.png" / "f.svg").string()), std::runtime_error);
    EXPECT_EQ(ReadFile(dir / "f.png"), png);
    // Written through a temporary renamed into place: nothing else is left.
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        files += entry.is_regular_file();
    EXPECT_EQ(files, 3u);
}

TEST(CairoText, IsSetInDejaVuSansFromFontsDejavuCore) {
    // fontconfig falls back to any installed family for a name it lacks; the
    // advance widths tell which font cairo got. At 2048 pt, DejaVu Sans's own
    // units per em, they are the font's integer advances: 'M' 1767 and 'u'
    // 1298 in Book, 'M' 2038 in Bold (hinting off at that size).
    const MeasureText measure = CairoTextMeasure();
    EXPECT_NEAR(measure("M", 2048.0, false).width, 1767.0, 0.5);
    EXPECT_NEAR(measure("u", 2048.0, false).width, 1298.0, 0.5);
    EXPECT_NEAR(measure("M", 2048.0, true).width, 2038.0, 0.5);
}

}  // namespace
}  // namespace smear::figure
