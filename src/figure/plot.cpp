#include "figure/plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace smear::figure {
namespace {

// Sizes in points, chosen so a 960 pt wide figure stays readable when a slide
// shrinks it to half its width.
constexpr double kMargin = 10.0;
constexpr double kFigureTitleSize = 15.0;
constexpr double kPanelTitleSize = 12.0;
constexpr double kAxisLabelSize = 11.0;
constexpr double kTickLabelSize = 10.0;
constexpr double kLegendSize = 10.0;
constexpr double kTickLength = 4.0;
constexpr double kGap = 4.0;
constexpr double kCellSpacingX = 18.0;
constexpr double kCellSpacingY = 12.0;
constexpr double kLegendSample = 22.0;
constexpr double kLegendRowHeight = 15.0;
constexpr double kLegendEntryGap = 14.0;

double TextHeight(const MeasureText& measure, double size) {
    const TextExtents e = measure("Mg(", size, false);
    return e.ascent + e.descent;
}

struct LegendEntry {
    std::string text;
    std::optional<Polyline> line;
    std::optional<MarkSeries> mark;
};

std::vector<LegendEntry> LegendEntries(const Panel& panel) {
    std::vector<LegendEntry> entries;
    auto find = [&](const std::string& text) -> LegendEntry& {
        for (LegendEntry& e : entries)
            if (e.text == text) return e;
        entries.push_back({text, std::nullopt, std::nullopt});
        return entries.back();
    };
    for (const Polyline& line : panel.lines)
        if (!line.legend.empty() && !find(line.legend).line) find(line.legend).line = line;
    for (const MarkSeries& marks : panel.marks)
        if (!marks.legend.empty() && !find(marks.legend).mark) find(marks.legend).mark = marks;
    return entries;
}

// Rows of legend entries that fit `width`; each row lists entry indices.
std::vector<std::vector<size_t>> LegendRows(const std::vector<LegendEntry>& entries, double width,
                                            const MeasureText& measure,
                                            std::vector<double>* entry_widths) {
    std::vector<std::vector<size_t>> rows;
    double used = 0.0;
    entry_widths->clear();
    for (size_t i = 0; i < entries.size(); ++i) {
        const double w = kLegendSample + kGap + measure(entries[i].text, kLegendSize, false).width;
        entry_widths->push_back(w);
        if (rows.empty() || (used > 0.0 && used + w > width)) {
            rows.emplace_back();
            used = 0.0;
        }
        rows.back().push_back(i);
        used += w + kLegendEntryGap;
    }
    return rows;
}

void CheckFinite(glm::dvec2 p, const Panel& panel) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw std::invalid_argument(
            fmt::format("figure panel \"{}\" has a non-finite point", panel.title));
}

// The data's bounding box on one axis, widened to the axis' requested range.
glm::dvec2 DataRange(const Panel& panel, int axis, const Axis& settings) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    auto add = [&](glm::dvec2 p) {
        CheckFinite(p, panel);
        lo = std::min(lo, p[axis]);
        hi = std::max(hi, p[axis]);
    };
    for (const Polyline& line : panel.lines)
        for (glm::dvec2 p : line.points) add(p);
    for (const MarkSeries& marks : panel.marks)
        for (glm::dvec2 p : marks.points) add(p);
    for (const TextLabel& label : panel.labels) add(label.at);
    for (const RasterImage& image : panel.images) {
        add(image.lower);
        add(image.upper);
    }
    for (const Arrow& arrow : panel.arrows) {
        add(arrow.from);
        add(arrow.to);
    }
    if (settings.range) {
        lo = std::min(lo, (*settings.range)[0]);
        hi = std::max(hi, (*settings.range)[1]);
        return {lo, hi};
    }
    if (!(lo <= hi)) return {0.0, 1.0};
    const double span = hi - lo;
    const double magnitude = std::max(std::abs(lo), std::abs(hi));
    // A constant channel: show it in a window around its value rather than
    // dividing by a zero span.
    if (span <= 1e-9 * std::max(1.0, magnitude)) {
        const double half = std::max(0.5, 0.1 * magnitude);
        return {lo - half, hi + half};
    }
    return {lo - 0.05 * span, hi + 0.05 * span};
}

struct Mapping {
    Rect inner;  // where the data range lands
    glm::dvec2 x_range, y_range;
    glm::dvec2 Map(glm::dvec2 p) const {
        return {inner.x0 + (p.x - x_range[0]) / (x_range[1] - x_range[0]) * inner.width(),
                inner.y1 - (p.y - y_range[0]) / (y_range[1] - y_range[0]) * inner.height()};
    }
    double XAt(double page_x) const {
        return x_range[0] + (page_x - inner.x0) / inner.width() * (x_range[1] - x_range[0]);
    }
    double YAt(double page_y) const {
        return y_range[0] + (inner.y1 - page_y) / inner.height() * (y_range[1] - y_range[0]);
    }
};

Mapping MakeMapping(const Rect& plot, const std::array<double, 4>& pad, glm::dvec2 x_range,
                    glm::dvec2 y_range, bool equal_aspect) {
    Mapping m;
    m.inner = {plot.x0 + pad[0], plot.y0 + pad[3], plot.x1 - pad[1], plot.y1 - pad[2]};
    if (m.inner.width() <= 1.0 || m.inner.height() <= 1.0)
        throw std::invalid_argument("figure page too small for its panels and labels");
    m.x_range = x_range;
    m.y_range = y_range;
    if (equal_aspect) {
        const double sx = m.inner.width() / (x_range[1] - x_range[0]);
        const double sy = m.inner.height() / (y_range[1] - y_range[0]);
        const double s = std::min(sx, sy);
        const double cx = 0.5 * (x_range[0] + x_range[1]);
        const double cy = 0.5 * (y_range[0] + y_range[1]);
        const double hx = 0.5 * m.inner.width() / s;
        const double hy = 0.5 * m.inner.height() / s;
        m.x_range = {cx - hx, cx + hx};
        m.y_range = {cy - hy, cy + hy};
    }
    return m;
}

PageText PlaceLabel(const TextLabel& label, const Mapping& mapping) {
    PageText t;
    t.at = mapping.Map(label.at) + glm::dvec2(label.offset.x, -label.offset.y);
    t.text = label.text;
    t.size = label.size;
    t.h = label.h;
    t.v = label.v;
    t.color = label.color;
    return t;
}

double TickStep(const std::vector<double>& ticks) {
    return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
}

void LayoutPanel(const Panel& panel, const Rect& cell, const MeasureText& measure,
                 Drawing* drawing) {
    const double tick_label_h = TextHeight(measure, kTickLabelSize);
    const double axis_label_h = TextHeight(measure, kAxisLabelSize);

    double top = cell.y0;
    if (!panel.title.empty()) {
        PageText title;
        title.text = panel.title;
        title.size = kPanelTitleSize;
        title.bold = true;
        title.h = HAlign::Center;
        title.v = VAlign::Top;
        title.at = {0.5 * (cell.x0 + cell.x1), cell.y0};
        drawing->texts.push_back(title);
        top += TextHeight(measure, kPanelTitleSize) + kGap + 2.0;
    }
    top += 2.0;

    const std::vector<LegendEntry> legend = LegendEntries(panel);
    std::vector<double> entry_widths;
    const std::vector<std::vector<size_t>> legend_rows =
        LegendRows(legend, cell.width(), measure, &entry_widths);
    const double legend_h = legend_rows.empty()
                                ? 0.0
                                : kGap + kLegendRowHeight * static_cast<double>(legend_rows.size());

    double bottom = cell.y1 - legend_h;
    if (panel.frame) {
        bottom -= kTickLength + kGap + tick_label_h;
        if (!panel.x.label.empty()) bottom -= kGap + axis_label_h;
    }

    const glm::dvec2 x_data = DataRange(panel, 0, panel.x);
    const glm::dvec2 y_data = DataRange(panel, 1, panel.y);

    double max_mark = 0.0;
    for (const MarkSeries& marks : panel.marks) max_mark = std::max(max_mark, marks.size);
    std::array<double, 4> pad;  // left, right, bottom, top, in points
    pad.fill(0.5 * max_mark + 2.0);

    // The left margin depends on the y tick labels, which depend on the range
    // the margin leaves; and label overhang widens the padding. A few rounds
    // settle both (each only ever grows).
    double y_tick_width = measure("0.0", kTickLabelSize, false).width;
    double right_reserve = panel.frame ? 0.5 * measure("0.00", kTickLabelSize, false).width : 0.0;
    Rect plot;
    Mapping mapping;
    std::vector<double> x_ticks, y_ticks;
    for (int round = 0; round < 6; ++round) {
        double left = cell.x0;
        if (panel.frame) {
            left += y_tick_width + kGap + kTickLength;
            if (!panel.y.label.empty()) left += axis_label_h + kGap;
        }
        plot = {left, top, cell.x1 - right_reserve, bottom};
        mapping = MakeMapping(plot, pad, x_data, y_data, panel.equal_aspect);

        bool changed = false;
        // Labels and marks must stay inside the plot area.
        auto grow = [&](int side, double overhang) {
            if (overhang > 0.01) {
                pad[side] += overhang + 1.0;
                changed = true;
            }
        };
        for (const TextLabel& label : panel.labels) {
            const PageText t = PlaceLabel(label, mapping);
            const Rect box = TextBox(t, measure(t.text, t.size, t.bold));
            grow(0, plot.x0 - box.x0);
            grow(1, box.x1 - plot.x1);
            grow(2, box.y1 - plot.y1);
            grow(3, plot.y0 - box.y0);
        }
        if (panel.frame) {
            const glm::dvec2 x_visible{mapping.XAt(plot.x0), mapping.XAt(plot.x1)};
            const glm::dvec2 y_visible{mapping.YAt(plot.y1), mapping.YAt(plot.y0)};
            x_ticks = NiceTicks(x_visible[0], x_visible[1],
                                std::max(2, static_cast<int>(plot.width() / 70.0)));
            y_ticks = NiceTicks(y_visible[0], y_visible[1],
                                std::max(2, static_cast<int>(plot.height() / 40.0)));
            double widest = 0.0;
            for (double v : y_ticks)
                widest = std::max(
                    widest, measure(FormatTick(v, TickStep(y_ticks)), kTickLabelSize, false).width);
            if (widest > y_tick_width + 0.01) {
                y_tick_width = widest;
                changed = true;
            }
            if (!x_ticks.empty()) {
                const double last_x = mapping.Map({x_ticks.back(), 0.0}).x;
                const double half = 0.5 * measure(FormatTick(x_ticks.back(), TickStep(x_ticks)),
                                                  kTickLabelSize, false)
                                              .width;
                const double need = last_x + half - (cell.x1 - right_reserve);
                const double reserve = std::max(right_reserve, right_reserve + need);
                if (reserve > right_reserve + 0.01) {
                    right_reserve = reserve;
                    changed = true;
                }
            }
        }
        if (!changed) break;
    }
    drawing->plot_areas.push_back(plot);

    if (panel.frame) {
        const double x_step = TickStep(x_ticks);
        const double y_step = TickStep(y_ticks);
        if (panel.grid) {
            for (double v : x_ticks) {
                const double px = mapping.Map({v, 0.0}).x;
                drawing->paths.push_back({{{px, plot.y0}, {px, plot.y1}},
                                          false,
                                          palette::kLightGrey,
                                          0.6,
                                          Dash::Solid,
                                          std::nullopt,
                                          std::nullopt});
            }
            for (double v : y_ticks) {
                const double py = mapping.Map({0.0, v}).y;
                drawing->paths.push_back({{{plot.x0, py}, {plot.x1, py}},
                                          false,
                                          palette::kLightGrey,
                                          0.6,
                                          Dash::Solid,
                                          std::nullopt,
                                          std::nullopt});
            }
        }
        drawing->paths.push_back(
            {{{plot.x0, plot.y0}, {plot.x1, plot.y0}, {plot.x1, plot.y1}, {plot.x0, plot.y1}},
             true,
             palette::kBlack,
             0.8,
             Dash::Solid,
             std::nullopt,
             std::nullopt});
        for (double v : x_ticks) {
            const double px = mapping.Map({v, 0.0}).x;
            drawing->paths.push_back({{{px, plot.y1}, {px, plot.y1 + kTickLength}},
                                      false,
                                      palette::kBlack,
                                      0.8,
                                      Dash::Solid,
                                      std::nullopt,
                                      std::nullopt});
            PageText t;
            t.at = {px, plot.y1 + kTickLength + 2.0};
            t.text = FormatTick(v, x_step);
            t.size = kTickLabelSize;
            t.h = HAlign::Center;
            t.v = VAlign::Top;
            drawing->texts.push_back(t);
        }
        for (double v : y_ticks) {
            const double py = mapping.Map({0.0, v}).y;
            drawing->paths.push_back({{{plot.x0 - kTickLength, py}, {plot.x0, py}},
                                      false,
                                      palette::kBlack,
                                      0.8,
                                      Dash::Solid,
                                      std::nullopt,
                                      std::nullopt});
            PageText t;
            t.at = {plot.x0 - kTickLength - 2.0, py};
            t.text = FormatTick(v, y_step);
            t.size = kTickLabelSize;
            t.h = HAlign::Right;
            t.v = VAlign::Middle;
            drawing->texts.push_back(t);
        }
        if (!panel.x.label.empty()) {
            PageText t;
            t.at = {0.5 * (plot.x0 + plot.x1), plot.y1 + kTickLength + 2.0 + tick_label_h + kGap};
            t.text = panel.x.label;
            t.size = kAxisLabelSize;
            t.h = HAlign::Center;
            t.v = VAlign::Top;
            drawing->texts.push_back(t);
        }
        if (!panel.y.label.empty()) {
            PageText t;
            t.at = {cell.x0, 0.5 * (plot.y0 + plot.y1)};
            t.text = panel.y.label;
            t.size = kAxisLabelSize;
            t.h = HAlign::Center;
            t.v = VAlign::Top;
            t.vertical = true;
            drawing->texts.push_back(t);
        }
    }

    for (const RasterImage& image : panel.images) {
        if (image.width <= 0 || image.height <= 0 || image.rgb == nullptr ||
            image.rgb->size() != 3 * static_cast<size_t>(image.width) * image.height)
            throw std::invalid_argument(fmt::format(
                "figure panel \"{}\": image \"{}\" has no pixels or the wrong number of bytes",
                panel.title, image.id));
        const glm::dvec2 a = mapping.Map(image.lower);
        const glm::dvec2 b = mapping.Map(image.upper);
        drawing->images.push_back(
            {{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)},
             image.width,
             image.height,
             image.rgb,
             image.id});
    }

    const std::optional<Rect> clip =
        panel.frame ? std::optional<Rect>(plot) : std::optional<Rect>();
    for (const Polyline& line : panel.lines) {
        PagePath path;
        for (glm::dvec2 p : line.points) path.points.push_back(mapping.Map(p));
        path.closed = line.closed;
        path.stroke = line.color;
        path.width = line.width;
        path.dash = line.dash;
        path.clip = clip;
        drawing->paths.push_back(std::move(path));
    }
    for (const Arrow& arrow : panel.arrows) {
        PageArrow a;
        a.from = mapping.Map(arrow.from);
        a.to = mapping.Map(arrow.to);
        a.color = arrow.color;
        a.width = arrow.width;
        // A head longer than half the arrow would hide which way it points.
        a.head = std::min(arrow.head, 0.5 * glm::length(a.to - a.from));
        a.outline = arrow.outline;
        a.outline_width = arrow.outline_width;
        drawing->arrows.push_back(a);
    }
    for (const MarkSeries& marks : panel.marks)
        for (glm::dvec2 p : marks.points)
            drawing->marks.push_back(
                {mapping.Map(p), marks.shape, marks.size, marks.color, marks.filled, marks.id});
    for (const TextLabel& label : panel.labels)
        drawing->texts.push_back(PlaceLabel(label, mapping));

    // Legend rows under the axis label, starting at the plot's left edge.
    double row_y = cell.y1 - legend_h + kGap + 0.5 * kLegendRowHeight;
    for (const std::vector<size_t>& row : legend_rows) {
        double x = panel.frame ? plot.x0 : cell.x0;
        for (size_t i : row) {
            const LegendEntry& e = legend[i];
            if (e.line) {
                drawing->paths.push_back({{{x, row_y}, {x + kLegendSample, row_y}},
                                          false,
                                          e.line->color,
                                          e.line->width,
                                          e.line->dash,
                                          std::nullopt,
                                          std::nullopt});
            }
            if (e.mark) {
                drawing->marks.push_back({{x + 0.5 * kLegendSample, row_y},
                                          e.mark->shape,
                                          e.mark->size,
                                          e.mark->color,
                                          e.mark->filled,
                                          "legend"});
            }
            PageText t;
            t.at = {x + kLegendSample + kGap, row_y};
            t.text = e.text;
            t.size = kLegendSize;
            t.h = HAlign::Left;
            t.v = VAlign::Middle;
            drawing->texts.push_back(t);
            x += entry_widths[i] + kLegendEntryGap;
        }
        row_y += kLegendRowHeight;
    }
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {};
    const double raw = (hi - lo) / std::max(1, target_count);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double r = raw / magnitude;
    const double step = (r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0) * magnitude;
    std::vector<double> ticks;
    // The 1e-9 steps of slack keep a tick that lands on an end by rounding.
    const double first = std::ceil(lo / step - 1e-9);
    for (double k = first; k * step <= hi + 1e-9 * step; k += 1.0) {
        const double v = k * step;
        ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    }
    return ticks;
}

std::string FormatTick(double value, double step) {
    const int decimals =
        step > 0.0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 0;
    std::string text = fmt::format("{:.{}f}", value, decimals);
    if (text.front() == '-') {
        if (text.find_first_not_of("-0.") == std::string::npos) return text.substr(1);
        return "\u2212" + text.substr(1);
    }
    return text;
}

Rect TextBox(const PageText& text, const TextExtents& e) {
    // Offsets from the anchor along the reading direction (dx) and down (dy).
    double dx0 = 0.0;
    switch (text.h) {
        case HAlign::Left:
            dx0 = 0.0;
            break;
        case HAlign::Center:
            dx0 = -0.5 * e.width;
            break;
        case HAlign::Right:
            dx0 = -e.width;
            break;
    }
    double dy0 = 0.0;  // top of the box relative to the anchor
    switch (text.v) {
        case VAlign::Top:
            dy0 = 0.0;
            break;
        case VAlign::Middle:
            dy0 = -0.5 * (e.ascent + e.descent);
            break;
        case VAlign::Baseline:
            dy0 = -e.ascent;
            break;
        case VAlign::Bottom:
            dy0 = -(e.ascent + e.descent);
            break;
    }
    const double dx1 = dx0 + e.width;
    const double dy1 = dy0 + e.ascent + e.descent;
    if (!text.vertical) return {text.at.x + dx0, text.at.y + dy0, text.at.x + dx1, text.at.y + dy1};
    // Rotated a quarter turn anticlockwise: reading direction up, text top left.
    return {text.at.x + dy0, text.at.y - dx1, text.at.x + dy1, text.at.y - dx0};
}

Drawing LayoutFigure(const Figure& figure, const MeasureText& measure) {
    if (figure.panels.empty()) throw std::invalid_argument("figure has no panels");
    Drawing drawing;
    drawing.width = figure.width;
    drawing.height = figure.height;

    double top = kMargin;
    if (!figure.title.empty()) {
        PageText title;
        title.text = figure.title;
        title.size = kFigureTitleSize;
        title.bold = true;
        title.h = HAlign::Center;
        title.v = VAlign::Top;
        title.at = {0.5 * figure.width, top};
        drawing.texts.push_back(title);
        top += TextHeight(measure, kFigureTitleSize) + 2.0 * kGap;
    }
    const int columns = std::max(1, figure.columns);
    const int count = static_cast<int>(figure.panels.size());
    const int rows = (count + columns - 1) / columns;
    const double cell_w = (figure.width - 2.0 * kMargin - (columns - 1) * kCellSpacingX) / columns;
    const double cell_h = (figure.height - top - kMargin - (rows - 1) * kCellSpacingY) / rows;
    if (cell_w < 60.0 || cell_h < 60.0)
        throw std::invalid_argument(fmt::format("figure page {}x{} pt too small for {} panels",
                                                figure.width, figure.height, count));
    for (int i = 0; i < count; ++i) {
        const int row = i / columns;
        const int column = i % columns;
        const double x0 = kMargin + column * (cell_w + kCellSpacingX);
        const double y0 = top + row * (cell_h + kCellSpacingY);
        LayoutPanel(figure.panels[i], {x0, y0, x0 + cell_w, y0 + cell_h}, measure, &drawing);
    }
    return drawing;
}

}  // namespace smear::figure
