#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "render/camera.h"
#include "render/sampling.h"
#include "render/shutter.h"

namespace smear::render {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Fraction of the shutter interval at the centre of row `row`'s exposure.
double RowCentreFraction(const ShutterSampler& shutter, const scene::RenderSettings& settings,
                         int row, int height) {
    if (!(settings.rolling_shutter > 0.0)) return 0.5;
    return shutter.RowStart(row, height) + 0.5 * (1.0 - settings.rolling_shutter);
}

struct CentreRay {
    float depth = kNoHitDepth;
    float object_id = 0.0f;
    glm::dvec2 motion{0.0};
};

// The centre ray at shutter fraction f_c hits object O at world point p. Its
// motion vector is where the same point of O (carried by O's motion as Embree
// interpolates it: p_local = M_O(f_c)^-1 p) projects at shutter close minus
// where it projects at shutter open, each with the camera of that instant:
//   motion = Project(close, M_O(1) p_local) - Project(open, M_O(0) p_local)
// in raster pixels (x right, y down). Zero on a miss or when the point is
// behind the camera at either end.
CentreRay TraceCentreRay(const FrameGeometry& geometry, const CameraModel& camera,
                         const scene::ShutterInterval& interval, int x, int y,
                         double fraction) {
    CentreRay result;
    const double time = interval.open + fraction * (interval.close - interval.open);
    const Ray ray = camera.GenerateRay(glm::dvec2(x + 0.5, y + 0.5), time);
    const std::optional<SurfaceHit> hit =
        geometry.Intersect(ray, std::numeric_limits<double>::infinity(), fraction);
    if (!hit) return result;
    result.depth = static_cast<float>(hit->distance);
    result.object_id = static_cast<float>(hit->object + 1);
    const glm::dvec4 local =
        glm::inverse(geometry.InstanceTransform(hit->object, fraction)) * glm::dvec4(hit->position, 1.0);
    const glm::dvec3 p_open = glm::dvec3(geometry.InstanceTransform(hit->object, 0.0) * local);
    const glm::dvec3 p_close = glm::dvec3(geometry.InstanceTransform(hit->object, 1.0) * local);
    const auto at_open = camera.Project(p_open, interval.open);
    const auto at_close = camera.Project(p_close, interval.close);
    if (at_open && at_close) result.motion = *at_close - *at_open;
    return result;
}

}  // namespace

Renderer::Renderer(const scene::Scene& scene, Device& device)
    : scene_(&scene),
      device_(&device),
      meshes_(device, scene.meshes),
      materials_(scene),
      lights_(scene.lights) {
    for (const scene::Object& o : scene.objects)
        if (o.mesh >= static_cast<int>(scene.meshes.size()) ||
            o.material >= static_cast<int>(scene.materials.size()) ||
            o.parent >= static_cast<int>(scene.objects.size()))
            throw std::invalid_argument("object " + o.name + ": mesh, material or parent index out of range");
}

RenderedFrame Renderer::Render(const RenderOptions& options) const {
    const scene::Scene& scene = *scene_;
    const scene::RenderSettings& settings = scene.render;
    RenderedFrame out;
    FrameStats& stats = out.stats;
    stats.frame = options.frame;
    stats.spp = options.spp.value_or(settings.spp);
    stats.seed = options.seed.value_or(settings.seed);
    if (stats.spp <= 0) throw std::invalid_argument(fmt::format("spp must be positive, got {}", stats.spp));
    if (options.tile_size <= 0) throw std::invalid_argument("tile size must be positive");
    if (!(options.motion_tolerance_pixels >= 0.0))
        throw std::invalid_argument("motion tolerance must be >= 0 pixels");
    stats.interval = scene::ShutterIntervalForFrame(settings, options.frame);

    const int width = settings.width;
    const int height = settings.height;
    const CameraModel camera(scene.camera, width, height);
    const ShutterSampler shutter(settings);

    const Clock::time_point build_start = Clock::now();
    const FrameGeometry geometry(*device_, scene, meshes_, camera, stats.interval,
                                 MotionSettings{options.motion_tolerance_pixels});
    stats.build_seconds = SecondsSince(build_start);
    for (const ObjectMotion& m : geometry.motions())
        if (!m.steps.empty())
            stats.objects.push_back({scene.objects[m.object].name, static_cast<int>(m.steps.size()),
                                     m.tolerance, m.max_deviation});

    const PathIntegrator integrator(geometry, lights_, materials_, settings.max_bounces);

    FrameBuffers& img = out.image;
    img.width = width;
    img.height = height;
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    img.color.assign(3 * pixels, 0.0f);
    img.alpha.assign(pixels, 0.0f);
    img.depth.assign(pixels, kNoHitDepth);
    img.normal.assign(3 * pixels, 0.0f);
    img.albedo.assign(3 * pixels, 0.0f);
    img.motion.assign(2 * pixels, 0.0f);
    img.object_id.assign(pixels, 0.0f);
    img.variance.assign(3 * pixels, 0.0f);

    const int tile = options.tile_size;
    const int tiles_x = (width + tile - 1) / tile;
    const int tiles_y = (height + tile - 1) / tile;
    std::atomic<std::uint64_t> rays{0};
    std::atomic<std::uint64_t> nonfinite{0};
    const int spp = stats.spp;
    const double shutter_length = stats.interval.close - stats.interval.open;

    const auto render_tile = [&](int tile_index) {
        Sampler sampler(stats.seed, options.frame, spp);
        std::uint64_t tile_rays = 0, tile_nonfinite = 0;
        const int x0 = (tile_index % tiles_x) * tile, y0 = (tile_index / tiles_x) * tile;
        const int x1 = std::min(x0 + tile, width), y1 = std::min(y0 + tile, height);
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                glm::dvec3 sum(0.0), sum_squares(0.0), albedo(0.0), normal(0.0);
                double coverage = 0.0;
                for (int s = 0; s < spp; ++s) {
                    sampler.StartPixelSample(x, y, s);
                    const glm::dvec2 u_pixel = sampler.Get2D();
                    const double u_time = sampler.Get1D();
                    const double fraction = settings.rolling_shutter > 0.0
                                                ? shutter.SampleFractionForRow(u_time, y, height)
                                                : shutter.SampleFraction(u_time);
                    const double time = stats.interval.open + fraction * shutter_length;
                    const Ray ray = camera.GenerateRay(glm::dvec2(x, y) + u_pixel, time);
                    const PathSample ps = integrator.Li(ray, fraction, sampler);
                    tile_rays += ps.rays;
                    glm::dvec3 L = ps.radiance;
                    if (!std::isfinite(L.x + L.y + L.z)) {
                        // Counted and reported; a NaN must not poison the pixel.
                        ++tile_nonfinite;
                        L = glm::dvec3(0.0);
                    }
                    sum += L;
                    sum_squares += L * L;
                    albedo += ps.albedo;
                    normal += ps.normal;
                    coverage += ps.hit ? 1.0 : 0.0;
                }
                const size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const double n = spp;
                const glm::dvec3 mean = sum / n;
                for (int c = 0; c < 3; ++c) {
                    img.color[3 * p + c] = static_cast<float>(mean[c]);
                    img.albedo[3 * p + c] = static_cast<float>(albedo[c] / n);
                    img.normal[3 * p + c] = static_cast<float>(normal[c] / n);
                    // Unbiased sample variance, divided by n for the mean's variance.
                    const double sample_variance =
                        spp > 1 ? std::max(0.0, (sum_squares[c] - sum[c] * mean[c]) / (n - 1.0)) : 0.0;
                    img.variance[3 * p + c] = static_cast<float>(sample_variance / n);
                }
                img.alpha[p] = static_cast<float>(coverage / n);
                const CentreRay centre = TraceCentreRay(
                    geometry, camera, stats.interval, x, y,
                    RowCentreFraction(shutter, settings, y, height));
                ++tile_rays;
                img.depth[p] = centre.depth;
                img.object_id[p] = centre.object_id;
                img.motion[2 * p] = static_cast<float>(centre.motion.x);
                img.motion[2 * p + 1] = static_cast<float>(centre.motion.y);
            }
        }
        rays += tile_rays;
        nonfinite += tile_nonfinite;
    };

    const Clock::time_point trace_start = Clock::now();
    const int tile_count = tiles_x * tiles_y;
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1),
                          [&](const tbb::blocked_range<int>& r) {
                              for (int t = r.begin(); t != r.end(); ++t) render_tile(t);
                          });
    });
    stats.trace_seconds = SecondsSince(trace_start);
    stats.rays = rays.load();
    stats.nonfinite_samples = nonfinite.load();
    return out;
}

std::string SceneSettingsHash(const scene::Scene& scene, const RenderOptions& options,
                              const ExrOptions& exr) {
    image::Fnv1a64 h;
    if (!scene.path.empty()) h.AddFile(scene.path);
    for (const scene::Mesh& mesh : scene.meshes) {
        if (!mesh.path.empty()) {
            h.AddFile(mesh.path);
        } else {
            h.Add(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
            h.Add(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
        }
    }
    const scene::RenderSettings& s = scene.render;
    h.Add(fmt::format("w{} h{} fps{} shutter{} pos{} curve{} rolling{} bounces{}", s.width, s.height,
                      s.fps, s.shutter, static_cast<int>(s.shutter_position),
                      static_cast<int>(s.shutter_curve), s.rolling_shutter, s.max_bounces));
    for (double v : s.shutter_table) h.AddValue(v);
    h.Add(fmt::format("frame{} spp{} seed{} tol{} float{} variance{}", options.frame,
                      options.spp.value_or(s.spp), options.seed.value_or(s.seed),
                      options.motion_tolerance_pixels, exr.full_float, exr.variance));
    return h.Hex();
}

namespace {
image::ExrMatrix ToImath(const glm::dmat4& m) {
    // glm stores column-major m[column][row]; Imath's row-vector matrix is the
    // transpose stored row-major, which is the same sequence of numbers.
    image::ExrMatrix out{};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out[4 * c + r] = static_cast<float>(m[c][r]);
    return out;
}

std::vector<float> Plane(const std::vector<float>& interleaved, int stride, int channel) {
    std::vector<float> plane(interleaved.size() / stride);
    for (size_t i = 0; i < plane.size(); ++i) plane[i] = interleaved[i * stride + channel];
    return plane;
}
}  // namespace

image::ExrFrame MakeExrFrame(const scene::Scene& scene, const RenderedFrame& frame,
                             const ExrOptions& options) {
    const FrameBuffers& b = frame.image;
    const FrameStats& s = frame.stats;
    image::ExrFrame exr;
    exr.width = b.width;
    exr.height = b.height;
    exr.compression = "zip";
    const bool half = !options.full_float;
    const char* rgb[] = {"R", "G", "B"};
    const char* xyz[] = {"X", "Y", "Z"};
    for (int c = 0; c < 3; ++c) exr.channels.push_back({rgb[c], Plane(b.color, 3, c), half});
    exr.channels.push_back({"A", b.alpha, half});
    exr.channels.push_back({"Z", b.depth, false});
    for (int c = 0; c < 3; ++c)
        exr.channels.push_back({std::string("N.") + xyz[c], Plane(b.normal, 3, c), false});
    for (int c = 0; c < 3; ++c)
        exr.channels.push_back({std::string("albedo.") + rgb[c], Plane(b.albedo, 3, c), half});
    exr.channels.push_back({"motion.X", Plane(b.motion, 2, 0), false});
    exr.channels.push_back({"motion.Y", Plane(b.motion, 2, 1), false});
    exr.channels.push_back({"objectId", b.object_id, false});
    if (options.variance)
        // Always float: a well-converged pixel's variance underflows half.
        for (int c = 0; c < 3; ++c)
            exr.channels.push_back({std::string(rgb[c]) + ".variance", Plane(b.variance, 3, c), false});

    std::string steps;
    for (const ObjectSteps& o : s.objects)
        steps += (steps.empty() ? "" : " ") + o.name + "=" + std::to_string(o.steps);
    const CameraModel camera(scene.camera, b.width, b.height);
    const double centre = 0.5 * (s.interval.open + s.interval.close);
    exr.attributes = {
        {"spp", s.spp},  // read by image/compare.h's noise-aware mode
        {"smear/frame", s.frame},
        {"smear/shutterOpen", s.interval.open},
        {"smear/shutterClose", s.interval.close},
        {"smear/spp", s.spp},
        {"smear/seed", std::to_string(s.seed)},
        {"smear/renderTime", s.build_seconds + s.trace_seconds},
        {"smear/version", options.version},
        {"smear/hash", options.hash},
        {"smear/timeSteps", steps},
        {"smear/objectId", std::string("index in the scene's objects + 1; 0 = background")},
        // Camera space looks down -Z with +Y up; NDC is RenderMan's (0,0) top
        // left to (1,1) bottom right. Both at the shutter centre.
        {"worldToCamera", ToImath(camera.WorldToCamera(centre))},
        {"worldToNDC", ToImath(camera.WorldToNdc(centre))},
    };
    return exr;
}

}  // namespace smear::render
