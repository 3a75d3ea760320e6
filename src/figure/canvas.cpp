#include "figure/canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "util/atomic_file.h"
#include "util/checked_write.h"

namespace smear::figure {
namespace {

struct CairoDeleter {
    void operator()(cairo_t* cr) const { cairo_destroy(cr); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Context = std::unique_ptr<cairo_t, CairoDeleter>;
using Surface = std::unique_ptr<cairo_surface_t, CairoDeleter>;

void SelectFont(cairo_t* cr, double size, bool bold) {
    cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

TextExtents Measure(cairo_t* cr, const std::string& text, double size, bool bold) {
    SelectFont(cr, size, bold);
    cairo_text_extents_t te;
    cairo_text_extents(cr, text.c_str(), &te);
    cairo_font_extents_t fe;
    cairo_font_extents(cr, &fe);
    // Font-wide ascent and descent, not the string's ink, so labels sharing a
    // row share a baseline.
    return {te.x_advance, fe.ascent, fe.descent};
}

void SetColor(cairo_t* cr, const Color& c) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

void SetDash(cairo_t* cr, Dash dash, double width) {
    switch (dash) {
        case Dash::Solid:
            cairo_set_dash(cr, nullptr, 0, 0.0);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            break;
        case Dash::Dashed: {
            const double pattern[] = {4.0 * width + 2.0, 2.5 * width + 1.5};
            cairo_set_dash(cr, pattern, 2, 0.0);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            break;
        }
        case Dash::Dotted: {
            const double pattern[] = {0.0, 2.5 * width + 1.0};
            cairo_set_dash(cr, pattern, 2, 0.0);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
            break;
        }
    }
}

void PaintPath(cairo_t* cr, const PagePath& path) {
    if (path.points.size() < 2 && !path.fill) return;
    cairo_save(cr);
    if (path.clip) {
        cairo_rectangle(cr, path.clip->x0, path.clip->y0, path.clip->width(), path.clip->height());
        cairo_clip(cr);
    }
    cairo_new_path(cr);
    cairo_move_to(cr, path.points[0].x, path.points[0].y);
    for (size_t i = 1; i < path.points.size(); ++i)
        cairo_line_to(cr, path.points[i].x, path.points[i].y);
    if (path.closed) cairo_close_path(cr);
    if (path.fill) {
        SetColor(cr, *path.fill);
        cairo_fill_preserve(cr);
    }
    SetColor(cr, path.stroke);
    cairo_set_line_width(cr, path.width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    SetDash(cr, path.dash, path.width);
    cairo_stroke(cr);
    cairo_restore(cr);
}

void PaintMark(cairo_t* cr, const PageMark& mark) {
    const double r = 0.5 * mark.size;
    const double x = mark.center.x;
    const double y = mark.center.y;
    cairo_new_path(cr);
    bool strokes_only = false;
    switch (mark.shape) {
        case MarkShape::Circle:
            cairo_arc(cr, x, y, r, 0.0, 2.0 * M_PI);
            break;
        case MarkShape::Square: {
            const double h = 0.85 * r;  // same visual weight as the circle
            cairo_rectangle(cr, x - h, y - h, 2.0 * h, 2.0 * h);
            break;
        }
        case MarkShape::Diamond:
            cairo_move_to(cr, x, y - 1.15 * r);
            cairo_line_to(cr, x + 1.15 * r, y);
            cairo_line_to(cr, x, y + 1.15 * r);
            cairo_line_to(cr, x - 1.15 * r, y);
            cairo_close_path(cr);
            break;
        case MarkShape::Triangle:
            cairo_move_to(cr, x, y - 1.15 * r);
            cairo_line_to(cr, x + r, y + 0.6 * r);
            cairo_line_to(cr, x - r, y + 0.6 * r);
            cairo_close_path(cr);
            break;
        case MarkShape::Cross:
            cairo_move_to(cr, x - r, y - r);
            cairo_line_to(cr, x + r, y + r);
            cairo_move_to(cr, x - r, y + r);
            cairo_line_to(cr, x + r, y - r);
            strokes_only = true;
            break;
    }
    SetColor(cr, mark.color);
    if (mark.filled && !strokes_only) {
        cairo_fill(cr);
    } else {
        cairo_set_dash(cr, nullptr, 0, 0.0);
        cairo_set_line_width(cr, 1.3);
        cairo_stroke(cr);
    }
}

void PaintImage(cairo_t* cr, const PageImage& image) {
    Surface pixels(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
    if (cairo_surface_status(pixels.get()) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(fmt::format("cannot make a {}x{} image for figure image \"{}\"",
                                             image.width, image.height, image.id));
    cairo_surface_flush(pixels.get());
    unsigned char* data = cairo_image_surface_get_data(pixels.get());
    const int stride = cairo_image_surface_get_stride(pixels.get());
    const std::vector<uint8_t>& rgb = *image.rgb;
    for (int y = 0; y < image.height; ++y) {
        auto* row = reinterpret_cast<uint32_t*>(data + static_cast<ptrdiff_t>(y) * stride);
        for (int x = 0; x < image.width; ++x) {
            const size_t i = 3 * (static_cast<size_t>(y) * image.width + x);
            // CAIRO_FORMAT_RGB24: one native-endian 32-bit word, 0x00RRGGBB.
            row[x] = (uint32_t{rgb[i]} << 16) | (uint32_t{rgb[i + 1]} << 8) | uint32_t{rgb[i + 2]};
        }
    }
    cairo_surface_mark_dirty(pixels.get());
    cairo_save(cr);
    cairo_rectangle(cr, image.rect.x0, image.rect.y0, image.rect.width(), image.rect.height());
    cairo_clip(cr);
    cairo_translate(cr, image.rect.x0, image.rect.y0);
    cairo_scale(cr, image.rect.width() / image.width, image.rect.height() / image.height);
    cairo_set_source_surface(cr, pixels.get(), 0.0, 0.0);
    // Bilinear when a slide enlarges a small render; edge pixels are not
    // blended with transparency outside the image.
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
    cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
    cairo_paint(cr);
    cairo_restore(cr);
}

// The shaft stops where the head starts, so the tip stays sharp at any width.
void ArrowOutline(cairo_t* cr, const PageArrow& arrow, double grow) {
    const glm::dvec2 d = arrow.to - arrow.from;
    const double length = glm::length(d);
    if (!(length > 0.0)) return;
    const glm::dvec2 u = d / length;
    const glm::dvec2 n(-u.y, u.x);
    const double head = arrow.head;
    const double half_head = 0.45 * head + 0.5 * grow;
    const glm::dvec2 base = arrow.to - head * u;
    cairo_set_line_width(cr, arrow.width + grow);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_new_path(cr);
    cairo_move_to(cr, arrow.from.x - 0.5 * grow * u.x, arrow.from.y - 0.5 * grow * u.y);
    cairo_line_to(cr, base.x + 0.1 * head * u.x, base.y + 0.1 * head * u.y);
    cairo_stroke(cr);
    const glm::dvec2 tip = arrow.to + 0.5 * grow * u;
    const glm::dvec2 back = base - 0.3 * grow * u;
    cairo_move_to(cr, tip.x, tip.y);
    cairo_line_to(cr, back.x + half_head * n.x, back.y + half_head * n.y);
    cairo_line_to(cr, back.x - half_head * n.x, back.y - half_head * n.y);
    cairo_close_path(cr);
    cairo_fill(cr);
}

void PaintArrow(cairo_t* cr, const PageArrow& arrow) {
    if (arrow.outline) {
        SetColor(cr, *arrow.outline);
        ArrowOutline(cr, arrow, arrow.outline_width);
    }
    SetColor(cr, arrow.color);
    ArrowOutline(cr, arrow, 0.0);
}

void PaintText(cairo_t* cr, const PageText& text) {
    const TextExtents e = Measure(cr, text.text, text.size, text.bold);
    PageText local = text;
    local.at = {0.0, 0.0};
    local.vertical = false;
    const Rect box = TextBox(local, e);
    cairo_save(cr);
    cairo_translate(cr, text.at.x, text.at.y);
    if (text.vertical) cairo_rotate(cr, -0.5 * M_PI);
    SetColor(cr, text.color);
    cairo_move_to(cr, box.x0, box.y0 + e.ascent);
    cairo_show_text(cr, text.text.c_str());
    cairo_new_path(cr);
    cairo_restore(cr);
}

void Paint(cairo_t* cr, const Drawing& drawing) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    for (const PageImage& image : drawing.images) PaintImage(cr, image);
    for (const PagePath& path : drawing.paths) PaintPath(cr, path);
    for (const PageArrow& arrow : drawing.arrows) PaintArrow(cr, arrow);
    for (const PageMark& mark : drawing.marks) PaintMark(cr, mark);
    for (const PageText& text : drawing.texts) PaintText(cr, text);
}

std::string Lowercase(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

void CheckStatus(cairo_status_t status, const std::string& path) {
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(
            fmt::format("cannot write figure \"{}\": {}", path, cairo_status_to_string(status)));
}

}  // namespace

OutputFormat OutputFormatForPath(std::string_view path) {
    const size_t dot = path.rfind('.');
    const size_t slash = path.find_last_of("/\\");
    const std::string ext =
        (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
            ? std::string()
            : Lowercase(path.substr(dot + 1));
    if (ext == "svg") return OutputFormat::Svg;
    if (ext == "pdf") return OutputFormat::Pdf;
    if (ext == "png") return OutputFormat::Png;
    throw std::invalid_argument(fmt::format(
        "figure output \"{}\": unknown extension \"{}\" (expected .svg, .pdf or .png)", path, ext));
}

MeasureText CairoTextMeasure() {
    auto surface = std::shared_ptr<cairo_surface_t>(
        cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1), cairo_surface_destroy);
    auto cr = std::shared_ptr<cairo_t>(cairo_create(surface.get()), cairo_destroy);
    return [surface, cr](const std::string& text, double size, bool bold) {
        return Measure(cr.get(), text, size, bold);
    };
}

void WriteDrawing(const Drawing& drawing, const std::string& path, const CanvasOptions& options) {
    const OutputFormat format = OutputFormatForPath(path);
    if (format == OutputFormat::Png && (!(options.png_dpi > 0.0) || options.png_dpi > 2400.0))
        throw std::invalid_argument(
            fmt::format("PNG dpi {} out of range (expected 1 to 2400)", options.png_dpi));
    // cairo encodes into memory; the bytes are then written with every
    // system call checked into a temporary renamed over the output, so a full
    // disk is an error (cairo's stdio output would lose a failed final flush)
    // and a failure never leaves half a figure.
    std::vector<unsigned char> encoded;
    const cairo_write_func_t append = [](void* closure, const unsigned char* data,
                                         unsigned int length) {
        auto* bytes = static_cast<std::vector<unsigned char>*>(closure);
        bytes->insert(bytes->end(), data, data + length);
        return CAIRO_STATUS_SUCCESS;
    };
    Surface surface;
    double scale = 1.0;
    switch (format) {
        case OutputFormat::Svg:
            surface.reset(cairo_svg_surface_create_for_stream(append, &encoded, drawing.width,
                                                              drawing.height));
            break;
        case OutputFormat::Pdf:
            surface.reset(cairo_pdf_surface_create_for_stream(append, &encoded, drawing.width,
                                                              drawing.height));
            break;
        case OutputFormat::Png: {
            scale = options.png_dpi / 72.0;
            surface.reset(cairo_image_surface_create(
                CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(drawing.width * scale)),
                static_cast<int>(std::ceil(drawing.height * scale))));
            break;
        }
    }
    CheckStatus(cairo_surface_status(surface.get()), path);
    {
        Context cr(cairo_create(surface.get()));
        cairo_scale(cr.get(), scale, scale);
        Paint(cr.get(), drawing);
        CheckStatus(cairo_status(cr.get()), path);
    }
    if (format == OutputFormat::Png)
        CheckStatus(cairo_surface_write_to_png_stream(surface.get(), append, &encoded), path);
    cairo_surface_finish(surface.get());
    CheckStatus(cairo_surface_status(surface.get()), path);
    surface.reset();
    AtomicFile file(path);
    WriteFileChecked(file.temp_path(), encoded);
    file.Commit();
}

Drawing WriteFigure(const Figure& figure, const std::string& path, const CanvasOptions& options) {
    Drawing drawing = LayoutFigure(figure, CairoTextMeasure());
    WriteDrawing(drawing, path, options);
    return drawing;
}

}  // namespace smear::figure
