#include "figure/frame_render.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace smear::figure {

glm::ivec2 FigureRenderSize(const scene::RenderSettings& settings, std::optional<int> width) {
    const int w = width.value_or(std::min(settings.width, kDefaultFigureRenderWidth));
    if (w < 8 || w > 8192)
        throw std::invalid_argument(
            fmt::format("--render-width {} out of range (expected 8 to 8192 pixels)", w));
    const int h = std::max(1, static_cast<int>(std::lround(static_cast<double>(w) *
                                                           settings.height / settings.width)));
    return {w, h};
}

Exposure ExposureOf(const scene::RenderSettings& base, double open, double close) {
    if (!std::isfinite(open) || !std::isfinite(close) || close < open)
        throw std::invalid_argument(
            fmt::format("exposure [{}, {}] s: expected finite times, open <= close", open, close));
    Exposure e;
    e.settings = base;
    e.settings.shutter_position = scene::ShutterPosition::Start;
    if (open == 0.0) {
        e.frame = 0;
        e.settings.fps = 1.0;
    } else {
        e.frame = open > 0.0 ? 1 : -1;
        e.settings.fps = e.frame / open;
    }
    e.settings.shutter = (close - open) * e.settings.fps;
    return e;
}

render::RenderedFrame RenderExposure(const scene::Scene& scene, const Exposure& exposure,
                                     glm::ivec2 size, int spp, int threads) {
    if (spp < 1 || spp > 65536)
        throw std::invalid_argument(
            fmt::format("--spp {} out of range (expected 1 to 65536)", spp));
    scene::Scene copy = scene;
    copy.render = exposure.settings;
    copy.render.width = size.x;
    copy.render.height = size.y;
    const render::Renderer renderer(copy);
    render::RenderOptions options;
    options.frame = exposure.frame;
    options.spp = spp;
    options.threads = threads;
    return renderer.Render(options);
}

uint8_t LinearToSrgb8(double linear) {
    const double c = std::clamp(std::isfinite(linear) ? linear : 0.0, 0.0, 1.0);
    const double encoded = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    return static_cast<uint8_t>(std::lround(255.0 * encoded));
}

double Srgb8ToLinear(uint8_t code) {
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

std::shared_ptr<const std::vector<uint8_t>> ToSrgb8(const std::vector<float>& rgb) {
    auto out = std::make_shared<std::vector<uint8_t>>(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) (*out)[i] = LinearToSrgb8(rgb[i]);
    return out;
}

}  // namespace smear::figure
