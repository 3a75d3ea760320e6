#include "figure/strobe_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "anim/transform.h"
#include "render/camera.h"

namespace smear::figure {
namespace {

// Instants render at this many times the figure's size in each direction.
constexpr int kSupersample = 2;

bool MovesOver(const std::vector<double>& times, const auto& transform_at) {
    const glm::dmat4 first = anim::ToMatrix(transform_at(times.front()));
    for (double t : times)
        if (anim::ToMatrix(transform_at(t)) != first) return true;
    return false;
}

// One instant at kSupersample times the size, averaged down: colour, and the
// fraction of each output pixel's centre rays that hit a ghosted object.
struct Instant {
    std::vector<float> color;
    std::vector<float> coverage;
};

Instant RenderInstant(const scene::Scene& scene, double time, glm::ivec2 size, int sub_spp,
                      int threads, const std::vector<bool>& ghosted) {
    const glm::ivec2 big = kSupersample * size;
    const render::RenderedFrame f =
        RenderExposure(scene, ExposureOf(scene.render, time, time), big, sub_spp, threads);
    const size_t pixels = static_cast<size_t>(size.x) * size.y;
    Instant out;
    out.color.assign(3 * pixels, 0.0f);
    out.coverage.assign(pixels, 0.0f);
    const double per_pixel = 1.0 / (kSupersample * kSupersample);
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            double rgb[3] = {0.0, 0.0, 0.0};
            double covered = 0.0;
            for (int sy = 0; sy < kSupersample; ++sy)
                for (int sx = 0; sx < kSupersample; ++sx) {
                    const size_t q = static_cast<size_t>(kSupersample * y + sy) * big.x +
                                     static_cast<size_t>(kSupersample * x + sx);
                    for (int c = 0; c < 3; ++c) rgb[c] += f.image.color[3 * q + c];
                    const int id = static_cast<int>(f.image.object_id[q]) - 1;
                    covered += id >= 0 && ghosted[static_cast<size_t>(id)] ? 1.0 : 0.0;
                }
            const size_t p = static_cast<size_t>(y) * size.x + x;
            for (int c = 0; c < 3; ++c)
                out.color[3 * p + c] = static_cast<float>(rgb[c] * per_pixel);
            out.coverage[p] = static_cast<float>(covered * per_pixel);
        }
    return out;
}

std::string Seconds(double t) {
    return fmt::format("{:.4g}", t);
}

}  // namespace

std::vector<int> ObjectAndDescendants(const scene::Scene& scene, int object) {
    std::vector<int> out{object};
    // Parents come before children in Scene::objects, so one pass finds every level.
    for (int i = object + 1; i < static_cast<int>(scene.objects.size()); ++i)
        if (std::find(out.begin(), out.end(), scene.objects[i].parent) != out.end())
            out.push_back(i);
    return out;
}

StrobeGeometry ComputeStrobe(const scene::Scene& scene, const StrobeSettings& settings) {
    const int k = settings.instants;
    if (k < 2 || k > 32)
        throw std::invalid_argument(
            fmt::format("--instants {} out of range (expected 2 to 32)", k));
    if (scene.meshes.empty())
        throw std::invalid_argument("the strobe figure renders the scene, so it needs its meshes");
    StrobeGeometry g;
    g.frame = settings.render.frame;
    g.frame_shutter = !settings.span;
    if (settings.span) {
        g.interval = {(*settings.span)[0], (*settings.span)[1]};
        if (!(g.interval.close > g.interval.open))
            throw std::invalid_argument(fmt::format("--span {}:{}: expected START < END (seconds)",
                                                    g.interval.open, g.interval.close));
    } else {
        g.interval = scene::ShutterIntervalForFrame(scene.render, g.frame);
        if (!(g.interval.close > g.interval.open))
            throw std::invalid_argument(fmt::format(
                "frame {}'s shutter is closed (render.shutter = 0), so it shows one instant; give "
                "--span START:END to choose the exposure",
                g.frame));
    }
    for (int i = 0; i < k; ++i)
        g.times.push_back(g.interval.open + (g.interval.close - g.interval.open) * i / (k - 1));

    // Through the renderer's camera model, which knows every way a camera is animated.
    const render::CameraModel camera(scene.camera, scene.render.width, scene.render.height);
    bool camera_moves = false;
    for (double t : g.times)
        camera_moves = camera_moves || camera.CameraToWorld(t) != camera.CameraToWorld(g.times[0]);
    std::vector<bool> moves(scene.objects.size(), false);
    for (size_t i = 0; i < scene.objects.size(); ++i)
        moves[i] = camera_moves || MovesOver(g.times, [&](double t) {
                       return scene.WorldTransform(static_cast<int>(i), t);
                   });
    std::vector<bool> ghosted(scene.objects.size(), false);
    if (settings.object) {
        bool any = false;
        for (int i : ObjectAndDescendants(scene, *settings.object)) {
            ghosted[i] = true;
            any = any || moves[i];
        }
        if (!any)
            throw std::invalid_argument(fmt::format(
                "\"{}\" does not move between t = {} and {} s (nor does the camera), so every "
                "instant shows it in one place; pick another object, --frame or --span",
                scene.objects[*settings.object].name, Seconds(g.interval.open),
                Seconds(g.interval.close)));
    } else {
        ghosted = moves;
    }
    for (size_t i = 0; i < ghosted.size(); ++i)
        if (ghosted[i]) g.ghosted.push_back(static_cast<int>(i));
    if (g.ghosted.empty())
        throw std::invalid_argument(fmt::format(
            "nothing moves between t = {} and {} s, so every instant looks the same; pick "
            "another --frame or --span",
            Seconds(g.interval.open), Seconds(g.interval.close)));

    const glm::ivec2 size = FigureRenderSize(scene.render, settings.render.width);
    g.width = size.x;
    g.height = size.y;
    const int sub_spp = std::max(1, (settings.render.spp + 3) / 4);
    g.instant_spp = kSupersample * kSupersample * sub_spp;
    g.blur_spp = k * g.instant_spp;

    std::vector<Instant> instants;
    for (double t : g.times)
        instants.push_back(
            RenderInstant(scene, t, size, sub_spp, settings.render.threads, ghosted));

    const size_t pixels = static_cast<size_t>(size.x) * size.y;
    g.onion.assign(3 * pixels, 0.0f);
    for (size_t p = 0; p < pixels; ++p) {
        double rgb[3];
        if (settings.composite == StrobeComposite::Average) {
            for (int c = 0; c < 3; ++c) {
                rgb[c] = 0.0;
                for (const Instant& in : instants) rgb[c] += in.color[3 * p + c];
                rgb[c] /= k;
            }
        } else {
            // Linear light, "over": the last frame underneath, then each
            // instant's ghosted pixels from the oldest to the newest.
            for (int c = 0; c < 3; ++c) rgb[c] = instants.back().color[3 * p + c];
            for (int i = 0; i < k; ++i) {
                const double alpha = (i + 1.0) / k * instants[i].coverage[p];
                for (int c = 0; c < 3; ++c)
                    rgb[c] = alpha * instants[i].color[3 * p + c] + (1.0 - alpha) * rgb[c];
            }
        }
        for (int c = 0; c < 3; ++c) g.onion[3 * p + c] = static_cast<float>(rgb[c]);
    }

    const Exposure blur = g.frame_shutter
                              ? Exposure{scene.render, g.frame}
                              : ExposureOf(scene.render, g.interval.open, g.interval.close);
    g.blurred = RenderExposure(scene, blur, size, g.blur_spp, settings.render.threads).image.color;
    return g;
}

Figure StrobeFigure(const StrobeGeometry& g, const StrobeComposite composite,
                    const std::string& title) {
    Figure figure;
    figure.title = title;
    figure.width = 960.0;
    // Two images side by side under the titles, a caption line under each.
    figure.height = std::round(86.0 + 457.0 * g.height / g.width);
    figure.columns = 2;

    const int k = static_cast<int>(g.times.size());
    const double step = (g.interval.close - g.interval.open) / (k - 1);
    auto panel = [&](const std::string& panel_title, const std::vector<float>& rgb,
                     const std::string& id, const std::string& caption) {
        Panel p;
        p.title = panel_title;
        p.frame = false;
        p.equal_aspect = true;
        // Exactly the image: no 5% of air around the data.
        p.x.range = glm::dvec2(0.0, g.width);
        p.y.range = glm::dvec2(0.0, g.height);
        p.images.push_back(
            {g.width, g.height, ToSrgb8(rgb), {0.0, 0.0}, {double(g.width), double(g.height)}, id});
        TextLabel label;
        label.at = {0.5 * g.width, 0.0};
        label.offset = {0.0, -5.0};
        label.text = caption;
        label.size = 10.0;
        label.h = HAlign::Center;
        label.v = VAlign::Top;
        p.labels.push_back(label);
        return p;
    };
    const std::string exposure =
        fmt::format("t = {} to {} s", Seconds(g.interval.open), Seconds(g.interval.close));
    figure.panels.push_back(panel(composite == StrobeComposite::Fade
                                      ? fmt::format("{} sharp instants, the older fainter", k)
                                      : fmt::format("The mean of {} sharp instants", k),
                                  g.onion, "onion",
                                  fmt::format("{}, one every {} s; {} samples a pixel each",
                                              exposure, Seconds(step), g.instant_spp)));
    figure.panels.push_back(
        panel(g.frame_shutter ? fmt::format("Frame {} with motion blur", g.frame)
                              : std::string("The same exposure with motion blur"),
              g.blurred, "blurred",
              fmt::format("shutter open {}; {} samples a pixel", exposure, g.blur_spp)));
    return figure;
}

}  // namespace smear::figure
