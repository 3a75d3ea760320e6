#include "image/heatmap.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "image/image_io.h"
#include "image/tonemap.h"

namespace smear::image {
namespace {

// matplotlib's inferno sampled at 17 even steps, sRGB in [0, 1]; obtained from
// OIIO's ImageBufAlgo::color_map("inferno") (the same data) and re-encoded from
// linear to sRGB. Linear interpolation between knots is visually exact at this
// density.
constexpr double kInferno[17][3] = {
    {0.0015, 0.0005, 0.0139}, {0.0423, 0.0281, 0.1411}, {0.1293, 0.0473, 0.2908},
    {0.2383, 0.0366, 0.3964}, {0.3415, 0.0623, 0.4294}, {0.4412, 0.0993, 0.4316},
    {0.5409, 0.1347, 0.4151}, {0.6401, 0.1714, 0.3811}, {0.7357, 0.2159, 0.3302},
    {0.8224, 0.2752, 0.2661}, {0.8943, 0.3534, 0.1936}, {0.9470, 0.4492, 0.1153},
    {0.9784, 0.5579, 0.0349}, {0.9879, 0.6753, 0.0653}, {0.9746, 0.7977, 0.2063},
    {0.9476, 0.9174, 0.4107}, {0.9884, 0.9984, 0.6449},
};

std::uint32_t Argb(std::array<std::uint8_t, 3> c) {
    return 0xff000000u | (static_cast<std::uint32_t>(c[0]) << 16) |
           (static_cast<std::uint32_t>(c[1]) << 8) | static_cast<std::uint32_t>(c[2]);
}

struct SurfaceDeleter {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
    void operator()(cairo_t* c) const { cairo_destroy(c); }
};

}  // namespace

std::array<std::uint8_t, 3> Inferno(double t) {
    if (std::isnan(t)) return kNonFiniteColour;
    t = std::clamp(t, 0.0, 1.0) * 16.0;
    const int i = std::min(static_cast<int>(t), 15);
    const double f = t - i;
    std::array<std::uint8_t, 3> out{};
    for (int c = 0; c < 3; ++c) {
        const double v = kInferno[i][c] * (1.0 - f) + kInferno[i + 1][c] * f;
        out[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(v * 255.0));
    }
    return out;
}

HeatmapLayout HeatmapCanvas(int image_width, int image_height) {
    return {image_width + kHeatmapLegendWidth, std::max(image_height, kHeatmapMinHeight)};
}

void WriteHeatmapPng(const std::string& path, std::span<const float> errors, int width, int height,
                     const HeatmapOptions& options) {
    double scale = options.scale_max;
    if (!(scale > 0.0)) {
        scale = 0.0;
        for (float e : errors)
            if (std::isfinite(e)) scale = std::max(scale, static_cast<double>(e));
        if (scale == 0.0) scale = 1.0;
    }
    const HeatmapLayout canvas = HeatmapCanvas(width, height);
    std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, canvas.width, canvas.height));
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
        throw ImageWriteError(path, cairo_status_to_string(cairo_surface_status(surface.get())));
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 0.15, 0.15, 0.15);
    cairo_paint(cr.get());
    cairo_surface_flush(surface.get());

    unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
        auto* row =
            reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
        row[x] = Argb(c);
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float e = errors[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                   static_cast<std::size_t>(x)];
            put(x, y, Inferno(std::isfinite(e) ? e / scale : std::nan("")));
        }

    // Legend: a vertical bar, low at the bottom, with five ticks and labels.
    const int bar_x = width + 10, bar_w = 16;
    const int bar_top = 22, bar_bottom = canvas.height - 34;
    for (int y = bar_top; y <= bar_bottom; ++y) {
        const double t = static_cast<double>(bar_bottom - y) / (bar_bottom - bar_top);
        for (int x = bar_x; x < bar_x + bar_w; ++x) put(x, y, Inferno(t));
    }
    for (int y = canvas.height - 22; y < canvas.height - 8; ++y)
        for (int x = bar_x; x < bar_x + bar_w; ++x) put(x, y, kNonFiniteColour);
    cairo_surface_mark_dirty(surface.get());

    cairo_t* c = cr.get();
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 10.0);
    cairo_set_source_rgb(c, 0.95, 0.95, 0.95);
    cairo_set_line_width(c, 1.0);
    cairo_move_to(c, width + 6, 13);
    cairo_show_text(c, options.title.c_str());
    constexpr int kTicks = 5;
    for (int i = 0; i < kTicks; ++i) {
        const double t = static_cast<double>(i) / (kTicks - 1);
        const double y = bar_bottom - t * (bar_bottom - bar_top) + 0.5;
        cairo_move_to(c, bar_x + bar_w, y);
        cairo_line_to(c, bar_x + bar_w + 5, y);
        cairo_stroke(c);
        cairo_move_to(c, bar_x + bar_w + 8, y + 3.5);
        cairo_show_text(c, fmt::format("{:.3g}", t * scale).c_str());
    }
    cairo_move_to(c, bar_x + bar_w + 8, canvas.height - 11);
    cairo_show_text(c, "NaN/Inf");
    cairo_surface_flush(surface.get());

    try {
        WritePngAtomic(path, surface.get());
    } catch (const std::exception& e) {
        throw ImageWriteError(path, e.what());
    }
}

}  // namespace smear::image
