#include "render/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

#include "anim/resample.h"

namespace smear::render {
namespace {

anim::Bounds3 LocalBounds(const scene::Scene& scene, int object) {
    const int m = scene.objects[object].mesh;
    if (m < 0) return {};
    const scene::Mesh& mesh = scene.meshes[m];
    return {glm::dvec3(mesh.bounds_lower), glm::dvec3(mesh.bounds_upper)};
}

std::vector<glm::dvec3> Corners(const anim::Bounds3& b) {
    std::vector<glm::dvec3> corners;
    for (int i = 0; i < 8; ++i)
        corners.emplace_back(i & 1 ? b.upper.x : b.lower.x, i & 2 ? b.upper.y : b.lower.y,
                             i & 4 ? b.upper.z : b.lower.z);
    return corners;
}

bool ChainIsStatic(const scene::Scene& scene, int object) {
    for (int o = object; o >= 0; o = scene.objects[o].parent)
        if (!scene.objects[o].IsStatic()) return false;
    return true;
}

// World distance allowed for the motion error: tolerance_pixels pixels at the
// object's closest approach to the camera among shutter open, centre and close
// (the nearest point of its bounding sphere; never below a thousandth of the
// radius, so a camera inside an object still gets a finite bound).
double WorldTolerance(const scene::Scene& scene, int object, const scene::ShutterInterval& interval,
                      const CameraModel& camera, const MotionSettings& settings) {
    if (!(settings.tolerance_pixels > 0.0)) return 0.0;
    const anim::Bounds3 b = LocalBounds(scene, object);
    const glm::dvec3 centre = 0.5 * (b.lower + b.upper);
    const double local_radius = 0.5 * glm::length(b.upper - b.lower);
    double closest = std::numeric_limits<double>::infinity();
    double world_radius = 0.0;
    for (double u : {0.0, 0.5, 1.0}) {
        const double t = interval.open + u * (interval.close - interval.open);
        const anim::Transform w = scene.WorldTransform(object, t);
        const double radius =
            local_radius * std::max({std::abs(w.scale.x), std::abs(w.scale.y), std::abs(w.scale.z)});
        world_radius = std::max(world_radius, radius);
        const double d =
            glm::length(anim::TransformPoint(w, centre) - camera.Position(t)) - radius;
        closest = std::min(closest, d);
    }
    closest = std::max({closest, 1e-3 * world_radius, 1e-9});
    return settings.tolerance_pixels * camera.PixelAngle() * closest;
}

RTCQuaternionDecomposition ToEmbree(const anim::Transform& t, const glm::dquat& q) {
    RTCQuaternionDecomposition qd;
    rtcInitQuaternionDecomposition(&qd);
    rtcQuaternionDecompositionSetScale(&qd, static_cast<float>(t.scale.x),
                                       static_cast<float>(t.scale.y),
                                       static_cast<float>(t.scale.z));
    rtcQuaternionDecompositionSetQuaternion(&qd, static_cast<float>(q.w), static_cast<float>(q.x),
                                            static_cast<float>(q.y), static_cast<float>(q.z));
    rtcQuaternionDecompositionSetTranslation(&qd, static_cast<float>(t.translation.x),
                                             static_cast<float>(t.translation.y),
                                             static_cast<float>(t.translation.z));
    return qd;
}


}  // namespace

MeshLibrary::MeshLibrary(Device& device, const std::vector<scene::Mesh>& meshes)
    : meshes_(&meshes) {
    for (const scene::Mesh& mesh : meshes) {
        if (mesh.TriangleCount() == 0) {
            scenes_.emplace_back();
            continue;
        }
        SceneHandle sub(rtcNewScene(device.get()));
        rtcSetSceneBuildQuality(sub.get(), RTC_BUILD_QUALITY_HIGH);  // built once, traced often
        GeometryHandle geom(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
        auto* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh.positions.size()));
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.TriangleCount()));
        device.ThrowIfError("allocating the buffers of mesh " + mesh.path);
        for (size_t i = 0; i < mesh.positions.size(); ++i)
            for (int c = 0; c < 3; ++c) vertices[3 * i + c] = mesh.positions[i][c];
        for (size_t i = 0; i < mesh.indices.size(); ++i) {
            if (mesh.indices[i] >= mesh.positions.size())
                throw std::runtime_error("mesh " + mesh.path + ": vertex index out of range");
            indices[i] = mesh.indices[i];
        }
        rtcCommitGeometry(geom.get());
        rtcAttachGeometry(sub.get(), geom.get());
        rtcCommitScene(sub.get());
        device.ThrowIfError("building mesh " + mesh.path);
        scenes_.push_back(std::move(sub));
    }
}

ObjectMotion ResampleObjectMotion(const scene::Scene& scene, int object,
                                  const scene::ShutterInterval& interval,
                                  const CameraModel& camera, const MotionSettings& settings) {
    ObjectMotion motion;
    motion.object = object;
    if (ChainIsStatic(scene, object) || !(interval.close > interval.open)) {
        motion.steps = {scene.WorldTransform(object, interval.open)};
        return motion;
    }
    motion.tolerance = WorldTolerance(scene, object, interval, camera, settings);
    const anim::Bounds3 bounds = LocalBounds(scene, object);
    // A child's motion is its composed world transform: composing two slerped
    // motions is not a slerp, so the hierarchy is resampled, not its keys.
    anim::AdaptiveResampling r = anim::ResampleWithinTolerance(
        [&scene, object](double t) { return scene.WorldTransform(object, t); }, interval.open,
        interval.close, bounds, motion.tolerance);
    motion.steps = std::move(r.steps);
    motion.max_deviation = r.max_deviation;

    // Degenerate motion (every step within a hundredth of the tolerance of the
    // first) is static: Embree then builds no motion BVH for it.
    double largest_step_displacement = 0.0;
    for (const glm::dvec3& corner : Corners(bounds)) {
        const glm::dvec3 p0 = anim::TransformPoint(motion.steps.front(), corner);
        for (const anim::Transform& s : motion.steps)
            largest_step_displacement =
                std::max(largest_step_displacement, glm::length(anim::TransformPoint(s, corner) - p0));
    }
    if (largest_step_displacement <= 0.01 * motion.tolerance) {
        motion.steps.resize(1);
        motion.max_deviation = largest_step_displacement;
    }
    return motion;
}

FrameGeometry::FrameGeometry(Device& device, const scene::Scene& scene, const MeshLibrary& meshes,
                             const CameraModel& camera, const scene::ShutterInterval& interval,
                             const MotionSettings& settings)
    : device_(&device), scene_(&scene), meshes_(&meshes) {
    top_ = SceneHandle(rtcNewScene(device.get()));
    // Rebuilt every frame: a fast build beats a slightly better tree here.
    rtcSetSceneBuildQuality(top_.get(), RTC_BUILD_QUALITY_MEDIUM);
    motions_.resize(scene.objects.size());
    instances_.resize(scene.objects.size());
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const int object = static_cast<int>(i);
        const int mesh = scene.objects[i].mesh;
        motions_[i].object = object;
        if (mesh < 0 || !meshes.scene(mesh)) continue;
        motions_[i] = ResampleObjectMotion(scene, object, interval, camera, settings);
        const std::vector<anim::Transform>& steps = motions_[i].steps;

        GeometryHandle inst(rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_INSTANCE));
        rtcSetGeometryInstancedScene(inst.get(), meshes.scene(mesh));
        rtcSetGeometryTimeStepCount(inst.get(), static_cast<unsigned>(steps.size()));
        glm::dquat previous(1.0, 0.0, 0.0, 0.0);
        for (size_t s = 0; s < steps.size(); ++s) {
            glm::dquat q = glm::normalize(steps[s].rotation);
            // Each step on the previous one's hemisphere (as Cycles does), so
            // Embree's short-arc slerp between neighbours turns the way the
            // resampler measured.
            if (s > 0 && glm::dot(q, previous) < 0.0) q = -q;
            previous = q;
            const RTCQuaternionDecomposition qd = ToEmbree(steps[s], q);
            rtcSetGeometryTransformQuaternion(inst.get(), static_cast<unsigned>(s), &qd);
        }
        rtcCommitGeometry(inst.get());
        rtcAttachGeometryByID(top_.get(), inst.get(), static_cast<unsigned>(object));
        device.ThrowIfError("creating the instance of object " + scene.objects[i].name);
        instances_[i] = std::move(inst);
    }
    rtcCommitScene(top_.get());
    device.ThrowIfError("building the frame's top-level scene");
    static_normal_matrices_.resize(scene.objects.size());
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (instances_[i] && motions_[i].steps.size() == 1)
            static_normal_matrices_[i] = glm::inverse(
                glm::transpose(glm::dmat3(InstanceTransform(static_cast<int>(i), 0.0))));
}

glm::dmat4 FrameGeometry::InstanceTransform(int object, double time) const {
    float xfm[12];
    rtcGetGeometryTransform(instances_[object].get(), static_cast<float>(time),
                            RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    glm::dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
        m[c] = glm::dvec4(xfm[3 * c], xfm[3 * c + 1], xfm[3 * c + 2], c == 3 ? 1.0 : 0.0);
    return m;
}

namespace {
void FillRay(RTCRay& r, const Ray& ray, double t_max, double time) {
    r.org_x = static_cast<float>(ray.origin.x);
    r.org_y = static_cast<float>(ray.origin.y);
    r.org_z = static_cast<float>(ray.origin.z);
    r.dir_x = static_cast<float>(ray.direction.x);
    r.dir_y = static_cast<float>(ray.direction.y);
    r.dir_z = static_cast<float>(ray.direction.z);
    r.tnear = 0.0f;
    r.tfar = t_max >= std::numeric_limits<float>::max() ? std::numeric_limits<float>::infinity()
                                                         : static_cast<float>(t_max);
    r.time = static_cast<float>(std::clamp(time, 0.0, 1.0));
    r.mask = ~0u;
    r.id = 0;
    r.flags = 0;
}
}  // namespace

std::optional<SurfaceHit> FrameGeometry::Intersect(const Ray& ray, double t_max,
                                                   double time) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    FillRay(rh.ray, ray, t_max, time);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(top_.get(), &context, &rh);
    return MakeHit(ray, time, rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.ray.tfar, rh.hit.u,
                   rh.hit.v, glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
}

void FrameGeometry::Intersect16(const Ray* rays, const double* times, int count,
                                std::optional<SurfaceHit>* hits) const {
    if (count < 1 || count > 16) throw std::invalid_argument("Intersect16: 1 to 16 rays");
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // camera rays of neighbouring pixels
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int k = 0; k < 16; ++k) {
        valid[k] = k < count ? -1 : 0;
        RTCRay r;
        FillRay(r, rays[std::min(k, count - 1)], std::numeric_limits<double>::infinity(),
                times[std::min(k, count - 1)]);
        rh.ray.org_x[k] = r.org_x;
        rh.ray.org_y[k] = r.org_y;
        rh.ray.org_z[k] = r.org_z;
        rh.ray.dir_x[k] = r.dir_x;
        rh.ray.dir_y[k] = r.dir_y;
        rh.ray.dir_z[k] = r.dir_z;
        rh.ray.tnear[k] = r.tnear;
        rh.ray.tfar[k] = r.tfar;
        rh.ray.time[k] = r.time;
        rh.ray.mask[k] = r.mask;
        rh.ray.id[k] = r.id;
        rh.ray.flags[k] = r.flags;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, top_.get(), &context, &rh);
    for (int k = 0; k < count; ++k)
        hits[k] = MakeHit(rays[k], times[k], rh.hit.geomID[k], rh.hit.instID[0][k],
                          rh.hit.primID[k], rh.ray.tfar[k], rh.hit.u[k], rh.hit.v[k],
                          glm::vec3(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
}

std::optional<SurfaceHit> FrameGeometry::MakeHit(const Ray& ray, double time, unsigned geom_id,
                                                 unsigned inst_id, unsigned prim_id, float tfar,
                                                 float hit_u, float hit_v,
                                                 const glm::vec3& embree_ng) const {
    if (geom_id == RTC_INVALID_GEOMETRY_ID || inst_id == RTC_INVALID_GEOMETRY_ID)
        return std::nullopt;

    SurfaceHit hit;
    hit.object = static_cast<int>(inst_id);
    hit.mesh = scene_->objects[hit.object].mesh;
    hit.primitive = prim_id;
    hit.distance = tfar;
    hit.position = ray.origin + hit.distance * ray.direction;

    // Normals with the transform Embree intersected at this ray's time.
    const scene::Mesh& mesh = meshes_->mesh(hit.mesh);
    const std::optional<glm::dmat3>& fixed = static_normal_matrices_[hit.object];
    const glm::dmat3 normal_matrix =
        fixed ? *fixed
              : glm::inverse(glm::transpose(glm::dmat3(InstanceTransform(hit.object, time))));
    // Embree's Ng is (v1 - v0) x (v2 - v0) in the mesh's own space, as smear
    // defines the geometric normal; using it saves fetching three vertices.
    const glm::dvec3 n_local(embree_ng);
    glm::dvec3 ng = normal_matrix * n_local;
    const double ng_length = glm::length(ng);
    ng = ng_length > 0.0 ? ng / ng_length : -ray.direction;
    hit.geometric_normal = ng;
    hit.shading_normal = ng;
    if (!mesh.normals.empty()) {
        const double u = hit_u, v = hit_v;
        const auto normal = [&](int corner) {
            return glm::dvec3(mesh.normals[mesh.indices[3 * hit.primitive + corner]]);
        };
        glm::dvec3 ns = normal_matrix * ((1.0 - u - v) * normal(0) + u * normal(1) + v * normal(2));
        const double ns_length = glm::length(ns);
        if (ns_length > 0.0 && std::isfinite(ns_length)) {
            ns /= ns_length;
            // The file's normals say which side is outside (glass needs it),
            // whatever the winding.
            if (glm::dot(ns, ng) < 0.0) hit.geometric_normal = -ng;
            hit.shading_normal = ns;
        }
    }
    return hit;
}

bool FrameGeometry::Occluded(const Ray& ray, double t_max, double time) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    FillRay(r, ray, t_max, time);
    rtcOccluded1(top_.get(), &context, &r);
    return r.tfar == -std::numeric_limits<float>::infinity();
}

glm::dvec3 OffsetRayOrigin(const glm::dvec3& position, const glm::dvec3& geometric_normal,
                           const glm::dvec3& direction) {
    // Embree works in float through an interpolated instance transform: its
    // hit points are good to a few float ulps of the coordinates' magnitude;
    // 5e-5 relative is a wide margin over that (~4e-7).
    const double magnitude =
        1.0 + std::max({std::abs(position.x), std::abs(position.y), std::abs(position.z)});
    const double offset = 5e-5 * magnitude;
    return position + (glm::dot(direction, geometric_normal) >= 0.0 ? offset : -offset) *
                          geometric_normal;
}

}  // namespace smear::render
