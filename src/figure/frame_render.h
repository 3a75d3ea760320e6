#pragma once
// Rendering for the figures that show pictures (strobe, motion): the scene's
// frame, or any exposure interval, at a figure's small size, and the linear
// colour turned into display sRGB.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "render/renderer.h"
#include "scene/scene.h"

namespace smear::figure {

// What a figure asks of the renderer. Small and few samples by default so a
// figure takes seconds: a slide shows a frame a few hundred pixels wide.
struct FrameRequest {
    int frame = 1;
    std::optional<int> width;  // pixels; height keeps the scene's aspect (default 320)
    int spp = 8;
    int threads = 0;  // 0 = every core; the image does not depend on it
};

inline constexpr int kDefaultFigureRenderWidth = 320;

// The scene's aspect at `width` pixels (the scene's own width when unset).
// Throws std::invalid_argument outside 8 to 8192 pixels.
glm::ivec2 FigureRenderSize(const scene::RenderSettings& settings, std::optional<int> width);

// Render settings and a frame number whose shutter opens at `open` and closes
// at `close` (open == close: the one instant), keeping the scene's shutter
// curve; any time, not only frame times. Start-aligned shutter, frame +-1 or
// 0 and fps = frame / open, so frame / fps is `open` to within an ulp.
struct Exposure {
    scene::RenderSettings settings;
    int frame = 0;
};
Exposure ExposureOf(const scene::RenderSettings& base, double open, double close);

// Renders the scene with these settings at this size. The scene is copied, so
// the caller's is untouched.
render::RenderedFrame RenderExposure(const scene::Scene& scene, const Exposure& exposure,
                                     glm::ivec2 size, int spp, int threads);

// Linear to 8-bit sRGB (IEC 61966-2-1), clamped to [0, 1] first: the renders'
// radiance is displayed as is, without exposure or tone curve.
uint8_t LinearToSrgb8(double linear);
// Inverse of the sRGB curve on an 8-bit code, for tests and readers of figures.
double Srgb8ToLinear(uint8_t code);
std::shared_ptr<const std::vector<uint8_t>> ToSrgb8(const std::vector<float>& rgb);

}  // namespace smear::figure
