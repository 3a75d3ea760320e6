#pragma once
// Unidirectional path tracing with next-event estimation and multiple
// importance sampling (power heuristic) between light sampling and BSDF
// sampling. Every ray of a path carries the camera sample's time.
//
// Light sampling chooses between the LightSet (sphere, directional and
// environment lights) and the emissive triangles (emitters.h), weighing the
// finite lights by their importance at the shading point (power / distance^2,
// bounded by the surface's horizon) as LightSet weighs its spheres; BSDF-
// sampled rays that reach either kind are weighted against that same density.

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "render/bsdf.h"
#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/emitters.h"
#include "render/lights.h"
#include "render/sampling.h"
#include "scene/scene.h"

namespace smear::render {

// The BSDF of every (object, triangle): the object's material when it names
// one, else the mesh's own .mtl material of that triangle.
class MaterialTable {
public:
    explicit MaterialTable(const scene::Scene& scene);
    const Bsdf& ForHit(int object, unsigned primitive) const;

private:
    const scene::Scene* scene_;
    std::vector<Bsdf> scene_materials_;
    std::vector<std::vector<Bsdf>> mesh_materials_;
    Bsdf fallback_;
};

struct PathSample {
    glm::dvec3 radiance{0.0};
    bool hit = false;        // the camera ray hit geometry or a sphere light
    glm::dvec3 albedo{0.0};  // at the first hit (0 on a miss)
    glm::dvec3 normal{0.0};  // world shading normal at the first hit
    std::uint64_t rays = 0;  // rays traced, for the statistics
};

// What a camera sample computes.
enum class Shading {
    PathTraced,  // PathIntegrator: every light path up to max_bounces
    // One ray per camera sample, radiance = albedo * |cos| between the shading
    // normal and the ray ("eye light", a headlight at the camera); the
    // benchmark's primary-ray mode and a fast layout preview.
    EyeLight,
};

// The eye-light estimate for one camera ray (Shading::EyeLight) whose hit
// (FrameGeometry::Intersect) is `hit`. Misses are black.
PathSample EyeLightLi(const MaterialTable& materials, const Ray& camera_ray,
                      const std::optional<SurfaceHit>& hit);

class PathIntegrator {
public:
    // `emitters` may be null (no emissive triangles are light-sampled).
    PathIntegrator(const FrameGeometry& geometry, const LightSet& lights,
                   const MaterialTable& materials, int max_bounces,
                   const EmissiveTriangles* emitters = nullptr);

    // `time` is the fraction of the shutter interval (Embree's ray.time).
    // Consumes the sampler's dimensions from 3 on, 7 per bounce, in the order
    // sampling.h fixes.
    PathSample Li(const Ray& camera_ray, double time, Sampler& sampler) const;
    // The same, with the camera ray already traced (`camera_hit` is what
    // FrameGeometry::Intersect finds for it), so camera rays can be traced in
    // packets. The sampler must be at dimension 3 of the camera sample.
    PathSample Li(const Ray& camera_ray, double time, const std::optional<SurfaceHit>& camera_hit,
                  Sampler& sampler) const;

    // Bounces after which Russian roulette may end a path, with survival
    // probability min(1, sqrt(max component of the path throughput)). Ending
    // paths from the third vertex with probability max(throughput) cost more
    // in variance than it saved in rays: a constant-sky diffuse scene
    // (bench/cycles_race diffuse_env, 8 bounces, 16 spp) had 2.8x the variance
    // of no roulette for 9% less CPU; this rule 1.14x for 8% less.
    static constexpr int kRussianRouletteDepth = 4;

private:
    const FrameGeometry* geometry_;
    const LightSet* lights_;
    const MaterialTable* materials_;
    int max_bounces_;
    // Probability that light sampling at a point picks an emissive triangle
    // rather than the LightSet, from the two's choices there (the LightSet's
    // with its sphere importance): 0 without emitters, 1 without other
    // sampled lights.
    double EmitterProbability(const LightSet::Choice& choice,
                              const EmissiveTriangles::Choice& emitter_choice) const;

    const EmissiveTriangles* emitters_;
};

}  // namespace smear::render
