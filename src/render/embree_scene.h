#pragma once
// Scene geometry in Embree: one sub-scene per distinct mesh, built once and
// shared by every object that uses it, and per frame a top-level scene of
// instances whose motion over the shutter is resampled onto equidistant
// Embree time steps (quaternion decomposition, slerped by Embree).

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "anim/transform.h"
#include "render/camera.h"
#include "render/device.h"
#include "scene/scene.h"

namespace smear::render {

// Sub-scenes for Scene::meshes, built once per scene and reused every frame.
class MeshLibrary {
public:
    MeshLibrary(Device& device, const std::vector<scene::Mesh>& meshes);
    // Null for a mesh with no triangles.
    RTCScene scene(int mesh) const { return scenes_[mesh].get(); }
    const scene::Mesh& mesh(int m) const { return (*meshes_)[m]; }

private:
    const std::vector<scene::Mesh>* meshes_;
    std::vector<SceneHandle> scenes_;
};

struct ObjectMotion {
    int object = -1;
    // World transforms at open + (close - open) * i / (steps - 1); one step = static.
    std::vector<anim::Transform> steps;
    double tolerance = 0.0;      // world units allowed (from the pixel footprint)
    double max_deviation = 0.0;  // measured by the resampler (0 when static)
};

struct MotionSettings {
    // Allowed deviation of Embree's piecewise motion from the true motion, in
    // pixels at the object's closest distance to the camera.
    double tolerance_pixels = 0.1;
};

// Resamples object `object`'s world motion over [interval.open, interval.close].
// Static tracks, a zero-length shutter and motion smaller than a hundredth of
// the tolerance all give one step.
ObjectMotion ResampleObjectMotion(const scene::Scene& scene, int object,
                                  const scene::ShutterInterval& interval,
                                  const CameraModel& camera, const MotionSettings& settings);

struct SurfaceHit {
    double distance = 0.0;        // along the (unit) ray direction
    glm::dvec3 position{0.0};     // world
    glm::dvec3 geometric_normal;  // world, unit, (v1-v0)x(v2-v0) of the triangle as stored
    glm::dvec3 shading_normal;    // world, unit, interpolated vertex normals on the same side
    int object = -1;              // index into Scene::objects
    int mesh = -1;
    unsigned primitive = 0;
};

// The top-level scene of one frame.
class FrameGeometry {
public:
    FrameGeometry(Device& device, const scene::Scene& scene, const MeshLibrary& meshes,
                  const CameraModel& camera, const scene::ShutterInterval& interval,
                  const MotionSettings& settings);

    // `time` is the fraction of the shutter interval in [0, 1] (Embree's ray.time).
    std::optional<SurfaceHit> Intersect(const Ray& ray, double t_max, double time) const;
    // `count` (1 to 16) unbounded rays traced as one rtcIntersect16 packet:
    // coherent camera rays trace about 3x faster than one by one (measured by
    // bench/render_bench on scenes/bench.toml). hits[i]
    // is what Intersect(rays[i], infinity, times[i]) finds, up to Embree's
    // packet and single-ray kernels rounding alike.
    void Intersect16(const Ray* rays, const double* times, int count,
                     std::optional<SurfaceHit>* hits) const;
    bool Occluded(const Ray& ray, double t_max, double time) const;

    // Object-to-world as Embree interpolates it at `time` (column-major 3x4 in a dmat4).
    glm::dmat4 InstanceTransform(int object, double time) const;

    const std::vector<ObjectMotion>& motions() const { return motions_; }
    // The frame's top-level Embree scene (for benchmarks tracing it directly).
    RTCScene embree_scene() const { return top_.get(); }

private:
    std::optional<SurfaceHit> MakeHit(const Ray& ray, double time, unsigned geom_id,
                                      unsigned inst_id, unsigned prim_id, float tfar, float u,
                                      float v, const glm::vec3& embree_ng) const;

    Device* device_;
    const scene::Scene* scene_;
    const MeshLibrary* meshes_;
    std::vector<ObjectMotion> motions_;
    std::vector<GeometryHandle> instances_;  // by object index (null when not rendered)
    // Inverse-transpose of the object-to-world matrix of objects with one time
    // step (computed once per frame instead of once per hit); empty otherwise.
    std::vector<std::optional<glm::dmat3>> static_normal_matrices_;
    SceneHandle top_;
};

// Offsets a surface point along the geometric normal, to the side `direction`
// leaves on, so a ray spawned there does not hit the surface it starts on.
glm::dvec3 OffsetRayOrigin(const glm::dvec3& position, const glm::dvec3& geometric_normal,
                           const glm::dvec3& direction);

}  // namespace smear::render
