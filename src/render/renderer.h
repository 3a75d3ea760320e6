#pragma once
// Rendering one frame of a scene: the frame's Embree scene, the camera
// samples spread over the shutter, the path tracer, and the per-pixel
// accumulation into colour and AOV buffers; plus the frame's EXR layout.
//
// Determinism: every pixel's value depends only on its own samples (seed,
// frame, pixel, sample index), accumulated in a fixed order in double; tiles
// run in parallel but never share an accumulator, so the image is bit-identical
// whatever the thread count or tile order.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/exr_output.h"
#include "render/device.h"
#include "render/embree_scene.h"
#include "render/integrator.h"
#include "render/lights.h"
#include "scene/scene.h"

namespace smear::render {

struct RenderOptions {
    int frame = 1;
    std::optional<int> spp;        // overrides the scene's
    std::optional<uint64_t> seed;  // overrides the scene's
    int threads = 0;               // 0 = every core
    double motion_tolerance_pixels = 0.1;
    int tile_size = 16;
    Shading shading = Shading::PathTraced;
    // Called from the worker threads after each finished tile with the rays it
    // traced (for progress bars); must be thread-safe.
    std::function<void(std::uint64_t rays)> on_tile_done;
    // Polled before each tile; once it returns true the remaining tiles are
    // skipped and Render() throws RenderInterrupted.
    std::function<bool()> should_stop;
};

// Render() stopped early because RenderOptions::should_stop asked it to.
class RenderInterrupted : public std::runtime_error {
public:
    RenderInterrupted() : std::runtime_error("render interrupted") {}
};

// Tiles a frame of this size is split into (what on_tile_done counts up to).
int TileCount(int width, int height, int tile_size);

// One camera ray as Embree receives it (float, time = shutter fraction).
struct CameraRaySample {
    glm::vec3 origin;
    glm::vec3 direction;
    float time;
};
// The camera rays Render() traces for `options`, in its order: tile by tile,
// every pixel's spp samples (row-major), then every pixel's centre ray.
// Shading::EyeLight traces exactly these and no others (the benchmark replays
// them on bare Embree).
std::vector<CameraRaySample> CameraRays(const scene::Scene& scene, const RenderOptions& options);

// Per-pixel buffers, rows top to bottom. The AOVs:
//   alpha: fraction of camera samples that hit geometry or a sphere light;
//   normal, albedo: means over the camera samples of the first hit's world
//     shading normal and BSDF albedo (0 for samples that miss);
//   depth, object_id, motion: from one ray through the pixel centre at the
//     centre of the pixel row's exposure ("the centre ray", see renderer.cpp);
//     depth = distance from the camera to the hit (kNoHitDepth on a miss),
//     object_id = index in Scene::objects + 1 (0 = no object);
//   variance: per colour channel, the variance OF THE PIXEL MEAN (sample
//     variance / spp), the convention image/compare.h reads.
struct FrameBuffers {
    int width = 0;
    int height = 0;
    std::vector<float> color;      // RGB
    std::vector<float> alpha;
    std::vector<float> depth;
    std::vector<float> normal;     // XYZ
    std::vector<float> albedo;     // RGB
    std::vector<float> motion;     // XY, pixels
    std::vector<float> object_id;
    std::vector<float> variance;   // RGB
};

// Cycles' value for the background's depth: large, but finite so that image
// comparisons (which fail on Inf) still work.
inline constexpr float kNoHitDepth = 1e10f;

// The largest finite half: half colour channels saturate here (MakeExrFrame).
inline constexpr float kHalfMax = 65504.0f;

struct ObjectSteps {
    std::string name;
    int steps = 1;
    double tolerance = 0.0;  // world units
    double max_deviation = 0.0;
};

struct FrameStats {
    int frame = 0;
    scene::ShutterInterval interval;
    int spp = 0;
    uint64_t seed = 0;
    double build_seconds = 0.0;  // Embree top-level scene for this frame
    double trace_seconds = 0.0;
    // CPU time the tiles took, summed over threads: what the trace cost when
    // other processes share the cores and wall time overstates it.
    double trace_cpu_seconds = 0.0;
    std::uint64_t rays = 0;      // approximate (summed per tile)
    std::uint64_t nonfinite_samples = 0;  // NaN/Inf path samples dropped
    std::vector<ObjectSteps> objects;     // rendered objects only
};

struct RenderedFrame {
    FrameBuffers image;
    FrameStats stats;
};

class Renderer {
public:
    // Builds the mesh sub-scenes, materials and lights once; Render() may then
    // be called for any number of frames.
    explicit Renderer(const scene::Scene& scene, Device& device = SharedDevice());
    RenderedFrame Render(const RenderOptions& options) const;
    const scene::Scene& scene() const { return *scene_; }

private:
    const scene::Scene* scene_;
    Device* device_;
    MeshLibrary meshes_;
    MaterialTable materials_;
    LightSet lights_;
};

struct ExrOptions {
    bool full_float = false;  // colour as 32-bit float instead of half
    bool variance = false;    // R/G/B.variance channels
    std::string version = "unknown";
    std::string hash;         // smear/hash
};

// 64-bit FNV-1a over the scene file's bytes, every imported file's
// (Scene::source_files), every mesh file's bytes (or the in-memory mesh when
// there is no file) and every setting that changes pixels.
std::string SceneSettingsHash(const scene::Scene& scene, const RenderOptions& options,
                              const ExrOptions& exr);

// Channels R G B A Z N.X N.Y N.Z albedo.R/G/B motion.X motion.Y objectId
// [R/G/B.variance] and the metadata (see renderer.cpp for the list).
image::ExrFrame MakeExrFrame(const scene::Scene& scene, const RenderedFrame& frame,
                             const ExrOptions& options);

}  // namespace smear::render
