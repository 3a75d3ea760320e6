// Render throughput on scenes/bench.toml, every figure against a baseline
// measured in the same run:
//   1. primary rays: smear's own render loop in eye-light mode (one ray per
//      camera sample, plus each pixel's centre ray for the AOVs) against a bare
//      Embree loop that replays the very same rays (renderer.h CameraRays) with
//      the very same Embree time steps; target ratio >= 0.85;
//   2. a full path-traced frame with motion blur against the same frame with
//      shutter = 0; target <= 1.5x;
//   3. thread scaling of the path-traced frame from 1 to 2 threads; target >= 1.8x.
//
// Run: cmake --build build --target render_bench && build/bench/render_bench
// (optional: --benchmark_filter=..., or SMEAR_BENCH_SCENE=path/to/scene.toml).
// Each benchmark keeps the best of its iterations (the least disturbed by the
// rest of the machine); the summary at the end divides those.

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "render/camera.h"
#include "render/device.h"
#include "render/embree_scene.h"
#include "render/renderer.h"
#include "scene/loader.h"

namespace smear::render {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kFrame = 24;      // mid-shot: every moving rock in view
constexpr int kPrimarySpp = 8;  // eye-light samples per pixel
constexpr int kPathSpp = 4;     // path-traced samples per pixel
constexpr int kIterations = 3;

// Benchmark name -> best iteration, in wall-clock and in CPU seconds. The
// machine may be shared: CPU time (summed over the render's threads) is what
// the work cost, wall time what a user waits; ratios of one-thread loops use
// CPU time, thread scaling can only use wall time.
std::map<std::string, double> g_best_wall;
std::map<std::string, double> g_best_cpu;
std::map<std::string, double> g_counts;  // extra figures (rays, hits)

void Record(const std::string& name, double wall, double cpu) {
    for (auto [map, value] : {std::pair{&g_best_wall, wall}, std::pair{&g_best_cpu, cpu}}) {
        auto [it, inserted] = map->emplace(name, value);
        if (!inserted) it->second = std::min(it->second, value);
    }
}

double ThreadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string ScenePath() {
    if (const char* env = std::getenv("SMEAR_BENCH_SCENE")) return env;
    return std::string(SMEAR_SOURCE_DIR) + "/scenes/bench.toml";
}

const scene::Scene& BenchScene() {
    static const scene::Scene scene = scene::LoadScene(ScenePath());
    return scene;
}

// The same scene with an instantaneous shutter: no motion blur at all.
const scene::Scene& SharpScene() {
    static const scene::Scene scene = [] {
        scene::Scene s = scene::LoadScene(ScenePath());
        s.render.shutter = 0.0;
        return s;
    }();
    return scene;
}

RenderOptions Options(int spp, int threads, Shading shading) {
    RenderOptions o;
    o.frame = kFrame;
    o.spp = spp;
    o.threads = threads;
    o.shading = shading;
    return o;
}

// --- 1. Primary rays ----------------------------------------------------------

// A top-level scene built with plain Embree calls and Embree's defaults from
// the meshes and the per-object time steps smear chose for this frame.
class BareEmbreeScene {
public:
    BareEmbreeScene(RTCDevice device, const scene::Scene& scene,
                    const std::vector<ObjectMotion>& motions) {
        for (const scene::Mesh& mesh : scene.meshes) {
            RTCScene sub = rtcNewScene(device);
            RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                       mesh.positions.data(), 0, sizeof(glm::vec3),
                                       mesh.positions.size());
            rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                       mesh.indices.data(), 0, 3 * sizeof(uint32_t),
                                       mesh.indices.size() / 3);
            rtcCommitGeometry(geom);
            rtcAttachGeometry(sub, geom);
            rtcReleaseGeometry(geom);
            rtcCommitScene(sub);
            meshes_.push_back(sub);
        }
        top_ = rtcNewScene(device);
        for (const ObjectMotion& m : motions) {
            if (m.steps.empty()) continue;
            RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(inst, meshes_[scene.objects[m.object].mesh]);
            rtcSetGeometryTimeStepCount(inst, static_cast<unsigned>(m.steps.size()));
            glm::dquat previous(1.0, 0.0, 0.0, 0.0);
            for (size_t s = 0; s < m.steps.size(); ++s) {
                const anim::Transform& t = m.steps[s];
                glm::dquat q = glm::normalize(t.rotation);
                if (s > 0 && glm::dot(q, previous) < 0.0)
                    q = -q;  // as smear: neighbours on one hemisphere
                previous = q;
                RTCQuaternionDecomposition qd;
                rtcInitQuaternionDecomposition(&qd);
                rtcQuaternionDecompositionSetScale(&qd, float(t.scale.x), float(t.scale.y),
                                                   float(t.scale.z));
                rtcQuaternionDecompositionSetQuaternion(&qd, float(q.w), float(q.x), float(q.y),
                                                        float(q.z));
                rtcQuaternionDecompositionSetTranslation(
                    &qd, float(t.translation.x), float(t.translation.y), float(t.translation.z));
                rtcSetGeometryTransformQuaternion(inst, static_cast<unsigned>(s), &qd);
            }
            rtcCommitGeometry(inst);
            rtcAttachGeometryByID(top_, inst, static_cast<unsigned>(m.object));
            rtcReleaseGeometry(inst);
        }
        rtcCommitScene(top_);
    }
    ~BareEmbreeScene() {
        rtcReleaseScene(top_);
        for (RTCScene s : meshes_) rtcReleaseScene(s);
    }
    RTCScene get() const { return top_; }

private:
    std::vector<RTCScene> meshes_;
    RTCScene top_ = nullptr;
};

// Traces every ray with rtcIntersect1 on one thread; returns the hits.
uint64_t TraceBare(RTCScene scene, const std::vector<CameraRaySample>& rays) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    uint64_t hits = 0;
    for (const CameraRaySample& r : rays) {
        RTCRayHit rh;
        rh.ray.org_x = r.origin.x;
        rh.ray.org_y = r.origin.y;
        rh.ray.org_z = r.origin.z;
        rh.ray.dir_x = r.direction.x;
        rh.ray.dir_y = r.direction.y;
        rh.ray.dir_z = r.direction.z;
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.time = r.time;
        rh.ray.mask = ~0u;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
}

// The same rays 16 at a time through rtcIntersect16 (two pixels' samples:
// coherent), for comparison with a packet-tracing render loop.
uint64_t TraceBare16(RTCScene scene, const std::vector<CameraRaySample>& rays) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    uint64_t hits = 0;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (size_t base = 0; base < rays.size(); base += 16) {
        const size_t n = std::min<size_t>(16, rays.size() - base);
        for (size_t k = 0; k < 16; ++k) {
            valid[k] = k < n ? -1 : 0;
            const CameraRaySample& r = rays[base + std::min(k, n - 1)];
            rh.ray.org_x[k] = r.origin.x;
            rh.ray.org_y[k] = r.origin.y;
            rh.ray.org_z[k] = r.origin.z;
            rh.ray.dir_x[k] = r.direction.x;
            rh.ray.dir_y[k] = r.direction.y;
            rh.ray.dir_z[k] = r.direction.z;
            rh.ray.tnear[k] = 0.0f;
            rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
            rh.ray.time[k] = r.time;
            rh.ray.mask[k] = ~0u;
            rh.ray.id[k] = 0;
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &rh);
        for (size_t k = 0; k < n; ++k) hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
}

// What the bare loops trace, built once: the rays and both Embree scenes.
struct PrimaryRayFixture {
    std::vector<CameraRaySample> rays;
    MeshLibrary meshes;
    CameraModel camera;
    FrameGeometry smear_geometry;  // smear's own top-level scene for the frame
    BareEmbreeScene bare;

    PrimaryRayFixture()
        : rays(CameraRays(BenchScene(), Options(kPrimarySpp, 1, Shading::EyeLight))),
          meshes(SharedDevice(), BenchScene().meshes),
          camera(BenchScene().camera, BenchScene().render.width, BenchScene().render.height),
          smear_geometry(SharedDevice(), BenchScene(), meshes, camera,
                         scene::ShutterIntervalForFrame(BenchScene().render, kFrame),
                         MotionSettings{0.1}),
          bare(SharedDevice().get(), BenchScene(), smear_geometry.motions()) {}
};

PrimaryRayFixture& Primary() {
    static PrimaryRayFixture fixture;
    return fixture;
}

void BM_SmearEyeLight(benchmark::State& state) {
    const Renderer renderer(BenchScene());
    const RenderOptions options = Options(kPrimarySpp, 1, Shading::EyeLight);
    for (auto _ : state) {
        const RenderedFrame f = renderer.Render(options);
        state.SetIterationTime(f.stats.trace_seconds);
        Record("smear eye-light", f.stats.trace_seconds, f.stats.trace_cpu_seconds);
        g_counts["smear rays"] = static_cast<double>(f.stats.rays);
        // Camera-sample hits (alpha x spp) plus centre-ray hits (object id > 0).
        double hits = 0.0;
        for (size_t p = 0; p < f.image.alpha.size(); ++p)
            hits += std::round(f.image.alpha[p] * kPrimarySpp) +
                    (f.image.object_id[p] > 0.0f ? 1.0 : 0.0);
        g_counts["smear hits"] = hits;
    }
    state.counters["Mrays/s (CPU)"] = g_counts["smear rays"] / g_best_cpu["smear eye-light"] * 1e-6;
}

void BareLoop(benchmark::State& state, const char* name, RTCScene scene, bool packets = false) {
    const std::vector<CameraRaySample>& rays = Primary().rays;
    for (auto _ : state) {
        const Clock::time_point start = Clock::now();
        const double cpu_start = ThreadCpuSeconds();
        const uint64_t hits = packets ? TraceBare16(scene, rays) : TraceBare(scene, rays);
        const double cpu = ThreadCpuSeconds() - cpu_start;
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        state.SetIterationTime(seconds);
        Record(name, seconds, cpu);
        g_counts[std::string(name) + " hits"] = static_cast<double>(hits);
        benchmark::DoNotOptimize(hits);
    }
    state.counters["Mrays/s (CPU)"] = static_cast<double>(rays.size()) / g_best_cpu[name] * 1e-6;
}

void BM_BareEmbree(benchmark::State& state) {
    BareLoop(state, "bare Embree", Primary().bare.get());
}
void BM_BareEmbree16(benchmark::State& state) {
    BareLoop(state, "bare Embree, 16-ray packets", Primary().bare.get(), true);
}
void BM_BareEmbreeOnSmearScene(benchmark::State& state) {
    BareLoop(state, "bare Embree on smear's BVH", Primary().smear_geometry.embree_scene());
}

// --- 2. and 3. Path-traced frames --------------------------------------------------

void PathFrame(benchmark::State& state, const char* name, const scene::Scene& scene, int threads) {
    const Renderer renderer(scene);
    const RenderOptions options = Options(kPathSpp, threads, Shading::PathTraced);
    for (auto _ : state) {
        const RenderedFrame f = renderer.Render(options);
        const double seconds = f.stats.build_seconds + f.stats.trace_seconds;
        state.SetIterationTime(seconds);
        // The top-level build runs on one thread: its wall time is its CPU time.
        Record(name, seconds, f.stats.build_seconds + f.stats.trace_cpu_seconds);
        state.counters["Mrays/s"] =
            static_cast<double>(f.stats.rays) / f.stats.trace_seconds * 1e-6;
    }
}

void BM_PathBlur2Threads(benchmark::State& s) {
    PathFrame(s, "path, blur, 2 threads", BenchScene(), 2);
}
void BM_PathSharp2Threads(benchmark::State& s) {
    PathFrame(s, "path, shutter 0, 2 threads", SharpScene(), 2);
}
void BM_PathBlur1Thread(benchmark::State& s) {
    PathFrame(s, "path, blur, 1 thread", BenchScene(), 1);
}

void PrintSummary() {
    const auto best = [](const std::map<std::string, double>& map, const std::string& name) {
        const auto it = map.find(name);
        return it == map.end() ? 0.0 : it->second;
    };
    const auto line = [](const char* what, double value, const char* target, bool met) {
        std::printf("  %-62s %7.3f   target %-7s %s\n", what, value, target,
                    value > 0.0 ? (met ? "met" : "MISSED") : "not run");
    };
    std::printf("\nsmear vs baselines on %s, frame %d (%dx%d):\n", ScenePath().c_str(), kFrame,
                BenchScene().render.width, BenchScene().render.height);
    const double smear = best(g_best_cpu, "smear eye-light");
    const double bare =
        std::min(best(g_best_cpu, "bare Embree"), best(g_best_cpu, "bare Embree on smear's BVH"));
    if (smear > 0.0 && bare > 0.0) {
        std::printf(
            "  rays traced: smear %.0f, bare %zu; hits: smear %.0f, bare %.0f / %.0f / %.0f "
            "(16-ray packets)\n",
            g_counts["smear rays"], Primary().rays.size(), g_counts["smear hits"],
            g_counts["bare Embree hits"], g_counts["bare Embree on smear's BVH hits"],
            g_counts["bare Embree, 16-ray packets hits"]);
        const double rays = static_cast<double>(Primary().rays.size());
        line("primary rays/CPU-s, smear eye-light / faster bare rtcIntersect1 loop",
             (g_counts["smear rays"] / smear) / (rays / bare), ">= 0.85",
             (g_counts["smear rays"] / smear) / (rays / bare) >= 0.85);
        const double packets = best(g_best_cpu, "bare Embree, 16-ray packets");
        if (packets > 0.0)
            std::printf("  %-62s %7.3f   (information: smear traces camera rays in packets too)\n",
                        "primary rays/CPU-s, smear / bare rtcIntersect16 loop",
                        (g_counts["smear rays"] / smear) / (rays / packets));
    }
    const double blur = best(g_best_cpu, "path, blur, 2 threads"),
                 sharp = best(g_best_cpu, "path, shutter 0, 2 threads");
    if (blur > 0.0 && sharp > 0.0)
        line("path-traced frame CPU time, blur / shutter 0", blur / sharp, "<= 1.5",
             blur / sharp <= 1.5);
    const double one = best(g_best_wall, "path, blur, 1 thread"),
                 two = best(g_best_wall, "path, blur, 2 threads");
    if (one > 0.0 && two > 0.0)
        line("thread scaling 1 -> 2 threads (wall clock)", one / two, ">= 1.8", one / two >= 1.8);
    const double one_cpu = best(g_best_cpu, "path, blur, 1 thread");
    if (one_cpu > 0.0 && blur > 0.0)
        std::printf("  %-62s %7.3f   (1.0 = no work lost to running in parallel)\n",
                    "CPU time, 1 thread / 2 threads", one_cpu / blur);
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0)
        std::printf(
            "  load average %.2f on %u cores: with other processes running, wall-clock figures "
            "(thread scaling) are lower bounds\n",
            load[0], std::thread::hardware_concurrency());
}

}  // namespace
}  // namespace smear::render

int main(int argc, char** argv) {
    using namespace smear::render;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    const auto add = [](const char* name, void (*fn)(benchmark::State&)) {
        benchmark::RegisterBenchmark(name, fn)
            ->UseManualTime()
            ->Iterations(kIterations)
            ->Unit(benchmark::kMillisecond);
    };
    add("SmearEyeLight/1thread", BM_SmearEyeLight);
    add("BareEmbree/1thread", BM_BareEmbree);
    add("BareEmbreeOnSmearBvh/1thread", BM_BareEmbreeOnSmearScene);
    add("BareEmbreePackets16/1thread", BM_BareEmbree16);
    add("PathBlur/2threads", BM_PathBlur2Threads);
    add("PathSharp/2threads", BM_PathSharp2Threads);
    add("PathBlur/1thread", BM_PathBlur1Thread);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    PrintSummary();
    return 0;
}
