#pragma once
// False-colour error maps for `smear diff --heatmap`: each image pixel maps
// 1:1 to a heatmap pixel (so a pixel position in the report is the same in the
// PNG), coloured with matplotlib's "inferno" (perceptually uniform, monotonic
// in luminance, readable in greyscale and by colour-blind viewers). A legend
// strip on the right shows the colour bar with tick marks and numeric labels
// drawn with cairo, plus the NaN/Inf swatch.

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace smear::image {

// Pixels that are NaN/Inf in either image; inferno never produces this green.
inline constexpr std::array<std::uint8_t, 3> kNonFiniteColour = {0, 255, 0};

// 8-bit sRGB inferno colour at t in [0, 1] (clamped; NaN gives kNonFiniteColour).
std::array<std::uint8_t, 3> Inferno(double t);

struct HeatmapLayout {
    int width = 0;   // image width + legend strip
    int height = 0;  // max(image height, kHeatmapMinHeight)
};
inline constexpr int kHeatmapLegendWidth = 110;
// Enough height for five readable tick labels and the NaN swatch.
inline constexpr int kHeatmapMinHeight = 180;
HeatmapLayout HeatmapCanvas(int image_width, int image_height);

struct HeatmapOptions {
    // Error mapped to the top of the scale; 0 means the largest finite error
    // (or 1 if every error is 0).
    double scale_max = 0.0;
    std::string title = "|REF-TEST|";
};

// `errors` is width*height, row-major. Writes an 8-bit RGB PNG; throws
// ImageWriteError (image_io.h) on failure.
void WriteHeatmapPng(const std::string& path, std::span<const float> errors, int width, int height,
                     const HeatmapOptions& options = {});

}  // namespace smear::image
