#include "figure/motion_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "figure/strobe_figure.h"

namespace smear::figure {
namespace {

// Orange on a black rim stays visible on light and dark pixels alike.
constexpr Color kArrowColor = palette::kOrange;
constexpr Color kArrowOutline = palette::kBlack;

std::string Number(double v) {
    return fmt::format("{:.3g}", v);
}

}  // namespace

double NiceFloor(double value) {
    if (!(value > 0.0) || !std::isfinite(value))
        throw std::invalid_argument("NiceFloor needs a finite value > 0");
    const double magnitude = std::pow(10.0, std::floor(std::log10(value)));
    const double r = value / magnitude;
    // The 1e-9 keeps an exact 2 or 5 from rounding down a step.
    return (r >= 5.0 - 1e-9 ? 5.0 : r >= 2.0 - 1e-9 ? 2.0 : 1.0) * magnitude;
}

MotionGeometry ComputeMotion(const scene::Scene& scene, const MotionSettings& settings) {
    if (scene.meshes.empty())
        throw std::invalid_argument("the motion figure renders the scene, so it needs its meshes");
    const glm::ivec2 size = FigureRenderSize(scene.render, settings.render.width);
    MotionGeometry g;
    g.width = size.x;
    g.height = size.y;
    g.frame = settings.render.frame;
    g.spp = settings.render.spp;
    g.grid = settings.grid.value_or(std::max(4, static_cast<int>(std::lround(size.x / 32.0))));
    if (g.grid < 2 || g.grid > std::max(size.x, size.y))
        throw std::invalid_argument(fmt::format("--grid {} out of range (expected 2 to {} pixels)",
                                                g.grid, std::max(size.x, size.y)));
    if (settings.arrow_scale && !(*settings.arrow_scale > 0.0 && *settings.arrow_scale <= 1e6))
        throw std::invalid_argument(fmt::format(
            "--arrow-scale {}: expected a number > 0 (drawn length per pixel of motion)",
            *settings.arrow_scale));

    const render::RenderedFrame f = RenderExposure(scene, Exposure{scene.render, g.frame}, size,
                                                   g.spp, settings.render.threads);
    g.interval = f.stats.interval;
    g.color = f.image.color;

    std::vector<bool> wanted(scene.objects.size(), !settings.object);
    if (settings.object)
        for (int i : ObjectAndDescendants(scene, *settings.object)) wanted[i] = true;
    for (int y = g.grid / 2; y < size.y; y += g.grid)
        for (int x = g.grid / 2; x < size.x; x += g.grid) {
            const size_t p = static_cast<size_t>(y) * size.x + x;
            const int id = static_cast<int>(f.image.object_id[p]) - 1;
            if (id < 0 || !wanted[static_cast<size_t>(id)]) continue;
            const glm::dvec2 m(f.image.motion[2 * p], f.image.motion[2 * p + 1]);
            if (glm::length(m) < kSmallestMotionPixels) continue;
            g.arrows.push_back({{x, y}, m});
        }

    std::vector<double> lengths;
    for (const MotionArrowSample& a : g.arrows) lengths.push_back(glm::length(a.motion));
    std::sort(lengths.begin(), lengths.end());
    if (!lengths.empty())
        g.typical_motion =
            lengths[static_cast<size_t>(0.95 * static_cast<double>(lengths.size() - 1))];
    g.scale = settings.arrow_scale.value_or(
        g.typical_motion > 0.0 ? NiceFloor(0.9 * g.grid / g.typical_motion) : 1.0);
    return g;
}

Figure MotionFigure(const MotionGeometry& g, const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 760.0;
    // The image under the title, the reference arrow and legend under it.
    figure.height = std::round(100.0 + 1.06 * 736.0 * g.height / g.width);

    Panel p;
    p.frame = false;
    p.equal_aspect = true;
    const double below = -0.06 * g.height - 2.0;  // the reference arrow's row
    // Exactly the image and the reference arrow: no 5% of air around the data.
    p.x.range = glm::dvec2(0.0, g.width);
    p.y.range = glm::dvec2(below, g.height);
    p.images.push_back({g.width,
                        g.height,
                        ToSrgb8(g.color),
                        {0.0, 0.0},
                        {double(g.width), double(g.height)},
                        "frame"});
    const double h = g.height;
    for (const MotionArrowSample& a : g.arrows) {
        // Raster (y down) to data (y up); the pixel's centre is +0.5.
        const glm::dvec2 centre(a.pixel.x + 0.5, h - (a.pixel.y + 0.5));
        const glm::dvec2 half = 0.5 * g.scale * glm::dvec2(a.motion.x, -a.motion.y);
        Arrow arrow;
        arrow.from = centre - half;
        arrow.to = centre + half;
        arrow.color = kArrowColor;
        arrow.outline = kArrowOutline;
        arrow.width = 1.3;
        arrow.head = 5.0;
        p.arrows.push_back(arrow);
    }

    // A reference arrow below the image: a round number of pixels of motion
    // at the figure's scale, so lengths on the picture can be read off.
    const double reference = g.typical_motion > 0.0 ? NiceFloor(g.typical_motion) : 1.0;
    Arrow ref;
    ref.from = {0.0, below};
    ref.to = {g.scale * reference, below};
    ref.color = kArrowColor;
    ref.outline = kArrowOutline;
    ref.width = 1.3;
    ref.head = 5.0;
    p.arrows.push_back(ref);
    TextLabel ref_label;
    ref_label.at = ref.to;
    ref_label.offset = {8.0, 0.0};
    ref_label.text = fmt::format(
        "= {} px of motion, drawn \u00d7 {} ({} arrows, one per {} px; typical "
        "motion {} px)",
        Number(reference), Number(g.scale), g.arrows.size(), g.grid, Number(g.typical_motion));
    ref_label.h = HAlign::Left;
    ref_label.v = VAlign::Middle;
    ref_label.size = 10.0;
    p.labels.push_back(ref_label);

    // Legend entries carry no points: the arrows are explained, not plotted.
    p.lines.push_back({{},
                       kArrowColor,
                       2.0,
                       Dash::Solid,
                       false,
                       fmt::format("motion vector \u00d7 {}, centred on its pixel: where the "
                                   "surface goes from shutter open to close",
                                   Number(g.scale))});
    p.title = fmt::format("Shutter open t = {:.4g} to {:.4g} s, {} samples a pixel",
                          g.interval.open, g.interval.close, g.spp);
    figure.panels.push_back(p);
    return figure;
}

}  // namespace smear::figure
