#pragma once
// The motion figure: a rendered frame with its motion-vector AOV drawn over
// it as arrows, one at each pixel of a coarse grid, so a reader sees what the
// motion.X / motion.Y channels of the EXR hold.

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "figure/frame_render.h"
#include "figure/plot.h"
#include "scene/scene.h"

namespace smear::figure {

// Motion shorter than this (pixels over the shutter) gets no arrow: it would
// not show as blur, and a static object's motion is exactly 0.
inline constexpr double kSmallestMotionPixels = 0.01;

struct MotionSettings {
    FrameRequest render;
    std::optional<int> grid;            // pixels between arrows (default: width / 32)
    std::optional<double> arrow_scale;  // drawn length / motion (default: a 1-2-5 number)
    std::optional<int> object;          // arrows on this object only
};

struct MotionArrowSample {
    glm::ivec2 pixel{0};     // raster: x right, y down, row 0 at the top
    glm::dvec2 motion{0.0};  // the AOV: pixels from shutter open to close, y down
};

struct MotionGeometry {
    int width = 0, height = 0;
    int frame = 0;
    scene::ShutterInterval interval;
    int spp = 0;
    int grid = 0;
    double scale = 1.0;           // arrow length on the image / motion, both in pixels
    double typical_motion = 0.0;  // 95th percentile of the arrows' motion, pixels
    std::vector<float> color;     // linear RGB, rows top to bottom
    std::vector<MotionArrowSample> arrows;
};

// Grid pixels are (grid / 2 + i grid, grid / 2 + j grid). The default scale
// is the largest of 1, 2, 5 times a power of ten that keeps the 95th
// percentile arrow within 0.9 grid spacings, so arrows rarely overlap.
MotionGeometry ComputeMotion(const scene::Scene& scene, const MotionSettings& settings);

// Each arrow is centred on its pixel's centre and points the way the surface
// there moves: from -scale/2 to +scale/2 times its motion. Image id "frame";
// the arrows are Drawing::arrows in MotionGeometry::arrows order, then one
// reference arrow under the image.
Figure MotionFigure(const MotionGeometry& geometry, const std::string& title);

// The largest 1, 2 or 5 times a power of ten that is <= value (> 0).
double NiceFloor(double value);

}  // namespace smear::figure
