#pragma once
// Painting a laid-out Drawing with cairo, to SVG, PDF or PNG by the output
// file's extension. Text is set in DejaVu Sans (Debian's fonts-dejavu-core).

#include <string>
#include <string_view>

#include "figure/plot.h"

namespace smear::figure {

inline constexpr const char* kFontFamily = "DejaVu Sans";

enum class OutputFormat { Svg, Pdf, Png };

// By extension, case-insensitive. Throws std::invalid_argument naming the
// extensions it knows.
OutputFormat OutputFormatForPath(std::string_view path);

// Text extents as cairo will set them (toy font API, DejaVu Sans).
MeasureText CairoTextMeasure();

struct CanvasOptions {
    double png_dpi = 144.0;  // PNG pixels per inch; SVG and PDF stay in points
};

// Writes the drawing; throws std::runtime_error naming the file when cairo
// cannot create or write it.
void WriteDrawing(const Drawing& drawing, const std::string& path,
                  const CanvasOptions& options = {});

// LayoutFigure with cairo's metrics, then WriteDrawing.
Drawing WriteFigure(const Figure& figure, const std::string& path,
                    const CanvasOptions& options = {});

}  // namespace smear::figure
