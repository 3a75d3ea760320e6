#pragma once
// Plots as plain values. A Figure is what to draw in data coordinates (panels
// of polylines, marks and labels, with axes and legends); LayoutFigure turns it
// into a Drawing, every primitive placed in page coordinates (points, y down),
// which the cairo canvas (canvas.h) only has to paint. Tests check figures and
// drawings exactly, without parsing SVG.

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace smear::figure {

struct Color {
    double r = 0.0, g = 0.0, b = 0.0;
    bool operator==(const Color&) const = default;
};

// Components are whole percentages so a colour reads back exactly from
// cairo's SVG output ("fill:rgb(84%,15%,16%)"), which tests rely on.
namespace palette {
inline constexpr Color kBlack{0.0, 0.0, 0.0};
inline constexpr Color kGrey{0.5, 0.5, 0.5};
inline constexpr Color kLightGrey{0.85, 0.85, 0.85};
inline constexpr Color kBlue{0.12, 0.47, 0.71};
inline constexpr Color kOrange{1.0, 0.5, 0.05};
inline constexpr Color kGreen{0.17, 0.63, 0.17};
inline constexpr Color kRed{0.84, 0.15, 0.16};
inline constexpr Color kPurple{0.58, 0.4, 0.74};
inline constexpr Color kBrown{0.55, 0.34, 0.29};
}  // namespace palette

enum class Dash { Solid, Dashed, Dotted };
enum class MarkShape { Circle, Square, Diamond, Triangle, Cross };
enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };

struct Polyline {
    std::vector<glm::dvec2> points;  // data coordinates
    Color color = palette::kBlack;
    double width = 1.5;  // points
    Dash dash = Dash::Solid;
    bool closed = false;
    std::string legend;  // empty: not in the legend
};

struct MarkSeries {
    std::vector<glm::dvec2> points;  // data coordinates
    MarkShape shape = MarkShape::Circle;
    Color color = palette::kBlack;
    double size = 6.0;  // points across
    bool filled = true;
    std::string legend;
    std::string id;  // names the series' PageMarks, for tests
};

struct TextLabel {
    glm::dvec2 at{0.0};      // data coordinates
    glm::dvec2 offset{0.0};  // points from `at`, +y up
    std::string text;        // UTF-8
    HAlign h = HAlign::Center;
    VAlign v = VAlign::Middle;
    double size = 9.0;
    Color color = palette::kBlack;
};

// An arrow between two data points. Its head is sized in points, so it reads
// the same at any data scale; arrows shorter than their head get a smaller one.
struct Arrow {
    glm::dvec2 from{0.0}, to{0.0};  // data coordinates
    Color color = palette::kBlack;
    double width = 1.2;  // points
    double head = 5.0;   // head length in points
    // Painted first, `outline_width` points wider, so the arrow stands out on an image.
    std::optional<Color> outline;
    double outline_width = 1.6;
};

// An 8-bit sRGB image (3 bytes a pixel, rows top to bottom) stretched over a
// data rectangle. Shared, because rendered frames are large and figures are
// copied by value.
struct RasterImage {
    int width = 0, height = 0;
    std::shared_ptr<const std::vector<uint8_t>> rgb;
    glm::dvec2 lower{0.0}, upper{0.0};  // data corners: lower left, upper right
    std::string id;                     // names the PageImage, for tests
};

struct Axis {
    std::string label;
    // At least this range is shown; without it the data's range plus 5%.
    std::optional<glm::dvec2> range;
};

struct Panel {
    std::string title;
    Axis x, y;
    bool equal_aspect = false;  // one data unit is as long on both axes
    bool frame = true;          // box, ticks and tick labels; off for pure geometry
    bool grid = false;
    std::vector<Polyline> lines;
    std::vector<MarkSeries> marks;
    std::vector<TextLabel> labels;
    std::vector<RasterImage> images;  // under everything else
    std::vector<Arrow> arrows;        // over the lines, under the marks
};

struct Figure {
    std::string title;
    double width = 960.0;  // points (1/72 inch)
    double height = 400.0;
    int columns = 1;  // panels fill rows left to right
    std::vector<Panel> panels;
};

// ---- page coordinates: points, origin top left, y down ----

struct Rect {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
    bool Contains(glm::dvec2 p, double slack = 0.0) const {
        return p.x >= x0 - slack && p.x <= x1 + slack && p.y >= y0 - slack && p.y <= y1 + slack;
    }
};

struct PagePath {
    std::vector<glm::dvec2> points;
    bool closed = false;
    Color stroke = palette::kBlack;
    double width = 1.0;
    Dash dash = Dash::Solid;
    std::optional<Color> fill;
    std::optional<Rect> clip;
};

struct PageMark {
    glm::dvec2 center{0.0};
    MarkShape shape = MarkShape::Circle;
    double size = 6.0;
    Color color = palette::kBlack;
    bool filled = true;
    std::string id;  // the MarkSeries id, or "legend" for a legend's sample
};

struct PageArrow {
    glm::dvec2 from{0.0}, to{0.0};
    Color color = palette::kBlack;
    double width = 1.2;
    double head = 5.0;  // as drawn: at most the arrow's length
    std::optional<Color> outline;
    double outline_width = 1.6;
};

struct PageImage {
    Rect rect;  // where the image lands on the page
    int width = 0, height = 0;
    std::shared_ptr<const std::vector<uint8_t>> rgb;
    std::string id;
};

struct PageText {
    glm::dvec2 at{0.0};
    std::string text;
    double size = 10.0;
    HAlign h = HAlign::Left;
    VAlign v = VAlign::Baseline;
    Color color = palette::kBlack;
    bool bold = false;
    bool vertical = false;  // reads bottom to top (a y-axis label)
};

struct Drawing {
    double width = 0.0, height = 0.0;
    // Painted in this order: images, paths, arrows, marks, texts.
    std::vector<PageImage> images;
    std::vector<PagePath> paths;
    std::vector<PageArrow> arrows;
    std::vector<PageMark> marks;
    std::vector<PageText> texts;
    std::vector<Rect> plot_areas;  // one per panel, for tests
};

struct TextExtents {
    double width = 0.0;
    double ascent = 0.0;   // above the baseline, positive
    double descent = 0.0;  // below the baseline, positive
};
using MeasureText = std::function<TextExtents(const std::string& text, double size, bool bold)>;

// Throws std::invalid_argument on a figure with no panels, non-finite data or
// a page too small for its panels.
Drawing LayoutFigure(const Figure& figure, const MeasureText& measure);

// Tick positions at 1, 2 or 5 times a power of ten, about `target_count` of
// them inside [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target_count);
// Tick text with as many decimals as the step needs and a true minus sign.
std::string FormatTick(double value, double step);

// The page rectangle text occupies when drawn at `at` with this alignment.
Rect TextBox(const PageText& text, const TextExtents& extents);

}  // namespace smear::figure
