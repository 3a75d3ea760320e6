#include "render/renderer.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "render/camera.h"
#include "render/sampling.h"
#include "render/shutter.h"

namespace smear::render {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::int64_t ThreadCpuNanoseconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

// Fraction of the shutter interval at the centre of row `row`'s exposure.
double RowCentreFraction(const ShutterSampler& shutter, const scene::RenderSettings& settings,
                         int row, int height) {
    if (!(settings.rolling_shutter > 0.0)) return 0.5;
    return shutter.RowStart(row, height) + 0.5 * (1.0 - settings.rolling_shutter);
}

// The camera's rigid motion over one shutter interval, tabulated at equal
// steps of the shutter fraction and interpolated linearly (position and the
// rotation's matrix, element by element), so a camera sample costs a dozen
// multiply-adds instead of a track evaluation (spline, arc length, slerp).
// The table doubles from 8 steps until, at the quarter, half and
// three-quarter points of every step, it is within float precision of the
// track: position within 1e-7 x (1 + |position|), and the directions through
// the image centre and corners within 2e-8 rad. Embree receives float origins
// and directions, whose own rounding is larger (6e-8 relative), so these rays
// are the exact rays to the precision Embree sees. A motion that never gets
// there within 2^14 steps is evaluated exactly at every sample.
class ShutterCameraTable {
public:
    ShutterCameraTable(const CameraModel& camera, const scene::ShutterInterval& interval)
        : camera_(&camera), interval_(interval) {
        if (!(interval.close > interval.open)) {
            Build(1);
            return;
        }
        for (int steps = 8; steps <= (1 << 14); steps *= 2) {
            Build(steps);
            if (WithinTolerance()) return;
        }
        exact_ = true;
    }

    Ray GenerateRay(const glm::dvec2& raster, double fraction) const {
        if (exact_) return camera_->GenerateRay(raster, Time(fraction));
        glm::dvec3 position;
        glm::dmat3 rotation;
        Interpolate(fraction, &position, &rotation);
        return {position, glm::normalize(rotation * camera_->CameraDirection(raster))};
    }

private:
    double Time(double fraction) const {
        return interval_.open + fraction * (interval_.close - interval_.open);
    }

    void Build(int steps) {
        positions_.resize(static_cast<size_t>(steps) + 1);
        rotations_.resize(static_cast<size_t>(steps) + 1);
        for (int i = 0; i <= steps; ++i) {
            const glm::dmat4 m = camera_->CameraToWorld(Time(static_cast<double>(i) / steps));
            positions_[i] = glm::dvec3(m[3]);
            rotations_[i] = glm::dmat3(m);
        }
    }

    void Interpolate(double fraction, glm::dvec3* position, glm::dmat3* rotation) const {
        const int steps = static_cast<int>(positions_.size()) - 1;
        if (steps == 0) {
            *position = positions_[0];
            *rotation = rotations_[0];
            return;
        }
        const double u = std::clamp(fraction, 0.0, 1.0) * steps;
        const int i = std::min(static_cast<int>(u), steps - 1);
        const double t = u - i;
        *position = positions_[i] + t * (positions_[i + 1] - positions_[i]);
        const glm::dmat3& a = rotations_[i];
        const glm::dmat3& b = rotations_[i + 1];
        for (int c = 0; c < 3; ++c) (*rotation)[c] = a[c] + t * (b[c] - a[c]);
    }

    bool WithinTolerance() const {
        const int steps = static_cast<int>(positions_.size()) - 1;
        const double w = camera_->width(), h = camera_->height();
        const glm::dvec2 probes[] = {{0.5 * w, 0.5 * h}, {0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}};
        for (int i = 0; i < steps; ++i)
            for (double quarter : {0.25, 0.5, 0.75}) {
                const double fraction = (i + quarter) / steps;
                glm::dvec3 p_table;
                glm::dmat3 m_table;
                Interpolate(fraction, &p_table, &m_table);
                for (const glm::dvec2& raster : probes) {
                    const Ray exact = camera_->GenerateRay(raster, Time(fraction));
                    const glm::dvec3 d = glm::normalize(m_table * camera_->CameraDirection(raster));
                    // |a - b| of unit vectors is the angle between them, to first order.
                    if (glm::length(d - exact.direction) > 2e-8) return false;
                    if (glm::length(exact.origin - p_table) >
                        1e-7 * (1.0 + glm::length(exact.origin)))
                        return false;
                }
            }
        return true;
    }

    const CameraModel* camera_;
    scene::ShutterInterval interval_;
    std::vector<glm::dvec3> positions_;
    std::vector<glm::dmat3> rotations_;
    bool exact_ = false;
};

// The camera rays of a frame, shared by Render() and CameraRays() so the
// benchmark's bare Embree loop traces exactly the rays the renderer does.
struct FrameCamera {
    const ShutterCameraTable& table;
    const ShutterSampler& shutter;
    const scene::RenderSettings& settings;

    struct TimedRay {
        Ray ray;
        double fraction;  // of the shutter interval (Embree's ray.time)
    };
    // Pixel sample (x, y, s): consumes the sampler's dimensions 0-2.
    TimedRay Sample(Sampler& sampler, int x, int y, int s) const {
        sampler.StartPixelSample(x, y, s);
        const glm::dvec2 u_pixel = sampler.Get2D();
        const double u_time = sampler.Get1D();
        const double fraction = settings.rolling_shutter > 0.0
                                    ? shutter.SampleFractionForRow(u_time, y, settings.height)
                                    : shutter.SampleFraction(u_time);
        return {table.GenerateRay(glm::dvec2(x, y) + u_pixel, fraction), fraction};
    }
    // The centre ray of pixel (x, y), at the centre of its row's exposure.
    TimedRay Centre(int x, int y) const {
        const double fraction = RowCentreFraction(shutter, settings, y, settings.height);
        return {table.GenerateRay(glm::dvec2(x + 0.5, y + 0.5), fraction), fraction};
    }
};

struct TileBounds {
    int x0, y0, x1, y1;
};
TileBounds TileAt(int tile_index, int tile, int width, int height) {
    const int tiles_x = (width + tile - 1) / tile;
    const int x0 = (tile_index % tiles_x) * tile, y0 = (tile_index / tiles_x) * tile;
    return {x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height)};
}

// Raster position of `world` through a world-to-NDC matrix (CameraModel::
// WorldToNdc of one instant, computed once per frame), or nothing when the
// point is not in front of the camera (as CameraModel::Project).
std::optional<glm::dvec2> ProjectWith(const glm::dmat4& world_to_ndc, const glm::dvec3& world,
                                      int width, int height) {
    const glm::dvec4 h = world_to_ndc * glm::dvec4(world, 1.0);
    if (!(h.w > 1e-12)) return std::nullopt;
    return glm::dvec2(h.x / h.w * width, h.y / h.w * height);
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
CentreRay CentreFromHit(const FrameGeometry& geometry, const glm::dmat4& ndc_open,
                        const glm::dmat4& ndc_close, int width, int height, double fraction,
                        const std::optional<SurfaceHit>& hit) {
    CentreRay result;
    if (!hit) return result;
    result.depth = static_cast<float>(hit->distance);
    result.object_id = static_cast<float>(hit->object + 1);
    glm::dvec3 p_open = hit->position,
               p_close = hit->position;  // a static object's point stays put
    if (geometry.motions()[hit->object].steps.size() > 1) {
        const glm::dvec4 local = glm::inverse(geometry.InstanceTransform(hit->object, fraction)) *
                                 glm::dvec4(hit->position, 1.0);
        p_open = glm::dvec3(geometry.InstanceTransform(hit->object, 0.0) * local);
        p_close = glm::dvec3(geometry.InstanceTransform(hit->object, 1.0) * local);
    }
    const auto at_open = ProjectWith(ndc_open, p_open, width, height);
    const auto at_close = ProjectWith(ndc_close, p_close, width, height);
    if (at_open && at_close) result.motion = *at_close - *at_open;
    return result;
}

// Camera samples are generated and traced this many at a time (in packets of
// 16), then shaded in order: small enough to stay in cache.
constexpr int kSampleWindow = 256;

// Traces rays[0, count) in packets of 16.
void TraceCameraRays(const FrameGeometry& geometry, const FrameCamera::TimedRay* rays, int count,
                     std::optional<SurfaceHit>* hits) {
    Ray packet[16];
    double times[16];
    for (int base = 0; base < count; base += 16) {
        const int n = std::min(16, count - base);
        for (int k = 0; k < n; ++k) {
            packet[k] = rays[base + k].ray;
            times[k] = rays[base + k].fraction;
        }
        geometry.Intersect16(packet, times, n, hits + base);
    }
}

struct PixelSums {
    glm::dvec3 sum{0.0}, sum_squares{0.0}, albedo{0.0}, normal{0.0};
    double coverage = 0.0;
};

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
            throw std::invalid_argument("object " + o.name +
                                        ": mesh, material or parent index out of range");
}

RenderedFrame Renderer::Render(const RenderOptions& options) const {
    const scene::Scene& scene = *scene_;
    const scene::RenderSettings& settings = scene.render;
    RenderedFrame out;
    FrameStats& stats = out.stats;
    stats.frame = options.frame;
    stats.spp = options.spp.value_or(settings.spp);
    stats.seed = options.seed.value_or(settings.seed);
    if (stats.spp <= 0)
        throw std::invalid_argument(fmt::format("spp must be positive, got {}", stats.spp));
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

    // Emissive triangles are placed by this frame's instance transforms.
    const EmissiveTriangles emitters(scene, materials_, geometry);
    const PathIntegrator integrator(geometry, lights_, materials_, settings.max_bounces, &emitters);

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
    const ShutterCameraTable camera_table(camera, stats.interval);
    const FrameCamera frame_camera{camera_table, shutter, settings};
    const glm::dmat4 ndc_open = camera.WorldToNdc(stats.interval.open);
    const glm::dmat4 ndc_close = camera.WorldToNdc(stats.interval.close);

    std::atomic<bool> stopped{false};
    std::atomic<std::int64_t> cpu_nanoseconds{0};
    const bool eye_light = options.shading == Shading::EyeLight;
    const auto render_tile = [&](int tile_index) {
        if (stopped.load(std::memory_order_relaxed)) return;
        if (options.should_stop && options.should_stop()) {
            stopped.store(true);
            return;
        }
        const std::int64_t cpu_start = ThreadCpuNanoseconds();
        Sampler sampler(stats.seed, options.frame, spp);
        std::uint64_t tile_rays = 0, tile_nonfinite = 0;
        const TileBounds b = TileAt(tile_index, tile, width, height);
        const int tile_width = b.x1 - b.x0;
        const int tile_pixels = tile_width * (b.y1 - b.y0);
        // Per-thread scratch, reused by every tile the thread renders.
        thread_local std::vector<PixelSums> sums;
        thread_local std::vector<FrameCamera::TimedRay> window;
        thread_local std::vector<std::optional<SurfaceHit>> hits;
        sums.assign(static_cast<size_t>(tile_pixels), PixelSums{});
        window.resize(kSampleWindow);
        hits.resize(kSampleWindow);

        // The tile's camera samples, pixel by pixel (row-major) and each
        // pixel's in index order, so every pixel accumulates in a fixed order.
        struct Cursor {
            int pixel, x, y, s;
        };
        const auto advance = [&](Cursor& c) {
            if (++c.s < spp) return;
            c.s = 0;
            ++c.pixel;
            if (++c.x == b.x1) {
                c.x = b.x0;
                ++c.y;
            }
        };
        const int64_t samples = static_cast<int64_t>(tile_pixels) * spp;
        Cursor next{0, b.x0, b.y0, 0};
        for (int64_t first = 0; first < samples; first += kSampleWindow) {
            const int count = static_cast<int>(std::min<int64_t>(kSampleWindow, samples - first));
            const Cursor window_start = next;
            for (int k = 0; k < count; ++k, advance(next))
                window[k] = frame_camera.Sample(sampler, next.x, next.y, next.s);
            TraceCameraRays(geometry, window.data(), count, hits.data());
            Cursor c = window_start;
            for (int k = 0; k < count; ++k, advance(c)) {
                const Ray& ray = window[k].ray;
                PathSample ps;
                if (eye_light) {
                    ps = EyeLightLi(materials_, ray, hits[k]);
                } else {
                    sampler.StartPixelSample(c.x, c.y, c.s);
                    sampler.SkipToDimension(3);  // 0-2 made the camera ray
                    ps = integrator.Li(ray, window[k].fraction, hits[k], sampler);
                }
                tile_rays += ps.rays;
                glm::dvec3 L = ps.radiance;
                const double largest = std::max({std::abs(L.x), std::abs(L.y), std::abs(L.z)});
                if (!std::isfinite(L.x + L.y + L.z) ||
                    largest > std::numeric_limits<float>::max()) {
                    // Counted and reported; a NaN must not poison the pixel,
                    // nor a value no float pixel can hold (its square would
                    // also overflow the variance).
                    ++tile_nonfinite;
                    L = glm::dvec3(0.0);
                }
                PixelSums& sum = sums[static_cast<size_t>(c.pixel)];
                sum.sum += L;
                sum.sum_squares += L * L;
                sum.albedo += ps.albedo;
                sum.normal += ps.normal;
                sum.coverage += ps.hit ? 1.0 : 0.0;
            }
        }
        for (int pixel = 0; pixel < tile_pixels; ++pixel) {
            const int x = b.x0 + pixel % tile_width, y = b.y0 + pixel / tile_width;
            const PixelSums& sum = sums[static_cast<size_t>(pixel)];
            const size_t p =
                static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            const double n = spp;
            const glm::dvec3 mean = sum.sum / n;
            for (int c = 0; c < 3; ++c) {
                img.color[3 * p + c] = static_cast<float>(mean[c]);
                img.albedo[3 * p + c] = static_cast<float>(sum.albedo[c] / n);
                img.normal[3 * p + c] = static_cast<float>(sum.normal[c] / n);
                // Unbiased sample variance, divided by n for the mean's variance.
                const double sample_variance =
                    spp > 1 ? std::max(0.0, (sum.sum_squares[c] - sum.sum[c] * mean[c]) / (n - 1.0))
                            : 0.0;
                img.variance[3 * p + c] = static_cast<float>(
                    std::min(sample_variance / n, double{std::numeric_limits<float>::max()}));
            }
            img.alpha[p] = static_cast<float>(sum.coverage / n);
        }

        // The centre rays, in packets across the tile's pixels.
        for (int first = 0; first < tile_pixels; first += kSampleWindow) {
            const int count = std::min(kSampleWindow, tile_pixels - first);
            for (int k = 0; k < count; ++k) {
                const int pixel = first + k;
                window[k] =
                    frame_camera.Centre(b.x0 + pixel % tile_width, b.y0 + pixel / tile_width);
            }
            TraceCameraRays(geometry, window.data(), count, hits.data());
            for (int k = 0; k < count; ++k) {
                const int pixel = first + k;
                const int x = b.x0 + pixel % tile_width, y = b.y0 + pixel / tile_width;
                const size_t p =
                    static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const CentreRay centre = CentreFromHit(geometry, ndc_open, ndc_close, width, height,
                                                       window[k].fraction, hits[k]);
                ++tile_rays;
                img.depth[p] = centre.depth;
                img.object_id[p] = centre.object_id;
                img.motion[2 * p] = static_cast<float>(centre.motion.x);
                img.motion[2 * p + 1] = static_cast<float>(centre.motion.y);
            }
        }
        rays += tile_rays;
        nonfinite += tile_nonfinite;
        cpu_nanoseconds += ThreadCpuNanoseconds() - cpu_start;
        if (options.on_tile_done) options.on_tile_done(tile_rays);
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
    if (stopped.load()) throw RenderInterrupted();
    stats.trace_seconds = SecondsSince(trace_start);
    stats.trace_cpu_seconds = 1e-9 * static_cast<double>(cpu_nanoseconds.load());
    stats.rays = rays.load();
    stats.nonfinite_samples = nonfinite.load();
    return out;
}

std::vector<CameraRaySample> CameraRays(const scene::Scene& scene, const RenderOptions& options) {
    const scene::RenderSettings& settings = scene.render;
    const int spp = options.spp.value_or(settings.spp);
    const CameraModel camera(scene.camera, settings.width, settings.height);
    const ShutterSampler shutter(settings);
    const ShutterCameraTable camera_table(camera,
                                          scene::ShutterIntervalForFrame(settings, options.frame));
    const FrameCamera frame_camera{camera_table, shutter, settings};
    Sampler sampler(options.seed.value_or(settings.seed), options.frame, spp);
    std::vector<CameraRaySample> rays;
    rays.reserve(static_cast<size_t>(settings.width) * static_cast<size_t>(settings.height) *
                 static_cast<size_t>(spp + 1));
    const auto add = [&rays](const FrameCamera::TimedRay& r) {
        rays.push_back({glm::vec3(r.ray.origin), glm::vec3(r.ray.direction),
                        static_cast<float>(std::clamp(r.fraction, 0.0, 1.0))});
    };
    const int tiles = TileCount(settings.width, settings.height, options.tile_size);
    for (int t = 0; t < tiles; ++t) {
        const TileBounds b = TileAt(t, options.tile_size, settings.width, settings.height);
        for (int y = b.y0; y < b.y1; ++y)
            for (int x = b.x0; x < b.x1; ++x)
                for (int s = 0; s < spp; ++s) add(frame_camera.Sample(sampler, x, y, s));
        for (int y = b.y0; y < b.y1; ++y)
            for (int x = b.x0; x < b.x1; ++x) add(frame_camera.Centre(x, y));
    }
    return rays;
}

int TileCount(int width, int height, int tile_size) {
    if (width <= 0 || height <= 0 || tile_size <= 0) return 0;
    return ((width + tile_size - 1) / tile_size) * ((height + tile_size - 1) / tile_size);
}

std::string SceneSettingsHash(const scene::Scene& scene, const RenderOptions& options,
                              const ExrOptions& exr) {
    image::Fnv1a64 h;
    if (!scene.path.empty()) h.AddFile(scene.path);
    for (const std::string& file : scene.source_files) h.AddFile(file);  // imported glTF files
    for (const scene::Mesh& mesh : scene.meshes) {
        if (!mesh.path.empty()) {
            h.AddFile(mesh.path);
        } else {
            h.Add(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
            h.Add(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
        }
    }
    const scene::RenderSettings& s = scene.render;
    h.Add(fmt::format("w{} h{} fps{} shutter{} pos{} curve{} rolling{} bounces{}", s.width,
                      s.height, s.fps, s.shutter, static_cast<int>(s.shutter_position),
                      static_cast<int>(s.shutter_curve), s.rolling_shutter, s.max_bounces));
    for (double v : s.shutter_table) h.AddValue(v);
    // No frame number: every frame of one render carries the same hash (the
    // frame is in smear/frame), so a farm status can tell a whole stale render
    // from the current one without knowing the settings.
    h.Add(fmt::format("spp{} seed{} tol{} float{} variance{}", options.spp.value_or(s.spp),
                      options.seed.value_or(s.seed), options.motion_tolerance_pixels,
                      exr.full_float, exr.variance));
    if (options.shading != Shading::PathTraced)
        h.Add(fmt::format("shading{}", static_cast<int>(options.shading)));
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

// A pixel brighter than half can hold (a visible sun) would be written as Inf
// in a half channel: it saturates instead (--float keeps the value).
std::vector<float> HalfSafe(std::vector<float> values) {
    for (float& v : values) v = std::clamp(v, -kHalfMax, kHalfMax);
    return values;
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
    for (int c = 0; c < 3; ++c)
        exr.channels.push_back(
            {rgb[c], half ? HalfSafe(Plane(b.color, 3, c)) : Plane(b.color, 3, c), half});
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
            exr.channels.push_back(
                {std::string(rgb[c]) + ".variance", Plane(b.variance, 3, c), false});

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
