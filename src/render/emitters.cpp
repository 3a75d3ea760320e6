#include "render/emitters.h"

#include <cmath>
#include <limits>

#include "render/integrator.h"
#include "render/lights.h"

namespace smear::render {

namespace {

bool Emits(const Bsdf& bsdf) {
    const glm::dvec3 e = bsdf.Emission();
    return e.x > 0.0 || e.y > 0.0 || e.z > 0.0;
}

glm::dvec3 Apply(const glm::dmat4& m, const glm::vec3& p) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

// Whether any triangle of object `o` can have an emissive material, so the
// per-triangle scan is skipped for the (usually many) objects that cannot.
bool MayEmit(const scene::Scene& scene, const MaterialTable& materials, int o) {
    const scene::Object& object = scene.objects[o];
    const scene::Mesh& mesh = scene.meshes[object.mesh];
    if (mesh.TriangleCount() == 0) return false;
    if (object.material >= 0) return Emits(materials.ForHit(o, 0));
    for (const scene::Material& m : mesh.materials)
        if (m.type == scene::Material::Type::Emissive) return true;
    // No materials of its own: the default (diffuse) material.
    return mesh.materials.empty() ? Emits(materials.ForHit(o, 0)) : false;
}

}  // namespace

EmissiveTriangles::EmissiveTriangles(const scene::Scene& scene, const MaterialTable& materials,
                                     const FrameGeometry& geometry)
    : scene_(&scene), geometry_(&geometry) {
    const int objects = static_cast<int>(scene.objects.size());
    emitter_of_primitive_.resize(static_cast<size_t>(objects));
    static_transforms_.resize(static_cast<size_t>(objects));
    std::vector<double> weights;
    glm::dvec3 lower(std::numeric_limits<double>::infinity()), upper(-lower);
    for (int o = 0; o < objects; ++o) {
        const std::vector<anim::Transform>& steps = geometry.motions()[o].steps;
        if (steps.empty() || !MayEmit(scene, materials, o)) continue;  // not rendered, or dark
        if (steps.size() == 1) static_transforms_[o] = geometry.InstanceTransform(o, 0.0);
        const scene::Mesh& mesh = scene.meshes[scene.objects[o].mesh];
        std::vector<int>& index = emitter_of_primitive_[o];
        index.assign(mesh.TriangleCount(), -1);
        // Selection by power at the shutter's centre; the density uses the
        // area at each ray's own time, so the choice only has to be positive.
        const glm::dmat4 centre =
            static_transforms_[o].value_or(geometry.InstanceTransform(o, 0.5));
        for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
            const Bsdf& bsdf = materials.ForHit(o, static_cast<unsigned>(t));
            if (!Emits(bsdf)) continue;
            const glm::dvec3 a = Apply(centre, mesh.positions[mesh.indices[3 * t]]);
            const glm::dvec3 b = Apply(centre, mesh.positions[mesh.indices[3 * t + 1]]);
            const glm::dvec3 c = Apply(centre, mesh.positions[mesh.indices[3 * t + 2]]);
            const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
            const double weight = Luminance(bsdf.Emission()) * area;
            // A degenerate or black-luminance triangle is never chosen, and a
            // BSDF ray that finds it keeps its full weight (Pdf() is 0).
            if (!(weight > 0.0) || !std::isfinite(weight)) continue;
            for (const glm::dvec3& v : {a, b, c}) {
                lower = glm::min(lower, v);
                upper = glm::max(upper, v);
            }
            index[t] = static_cast<int>(emitters_.size());
            emitters_.push_back({o, static_cast<unsigned>(t), bsdf.Emission(), weight});
            weights.push_back(weight);
            total_weight_ += weight;
        }
    }
    if (emitters_.empty()) return;
    choice_ = PiecewiseConstant1D(weights);
    total_power_ = 2.0 * kPi * total_weight_;
    bounds_centre_ = 0.5 * (lower + upper);
    bounds_radius_ = 0.5 * glm::length(upper - lower);
}

double EmissiveTriangles::Importance(const glm::dvec3& p, const glm::dvec3& n) const {
    // A flat lamp has a zero-radius box in one axis only; the sphere around
    // the box still holds it, which is all the bound needs.
    return PointImportance(total_power_, bounds_centre_, bounds_radius_, p, n);
}

EmissiveTriangles::WorldTriangle EmissiveTriangles::Place(const Emitter& e, double time) const {
    const glm::dmat4 m =
        static_transforms_[e.object].value_or(geometry_->InstanceTransform(e.object, time));
    const scene::Mesh& mesh = scene_->meshes[scene_->objects[e.object].mesh];
    const size_t first = 3 * static_cast<size_t>(e.primitive);
    return {Apply(m, mesh.positions[mesh.indices[first]]),
            Apply(m, mesh.positions[mesh.indices[first + 1]]),
            Apply(m, mesh.positions[mesh.indices[first + 2]])};
}

std::optional<EmitterSample> EmissiveTriangles::Sample(const glm::dvec3& p, double u_choice,
                                                       glm::dvec2 u, double time) const {
    if (emitters_.empty()) return std::nullopt;
    int chosen = 0;
    choice_.Sample(u_choice, nullptr, &chosen);
    const Emitter& e = emitters_[chosen];
    const WorldTriangle t = Place(e, time);
    // Uniform by area: b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0) (pbrt's mapping).
    const double su = std::sqrt(u.x);
    const double b0 = 1.0 - su, b1 = u.y * su;
    const glm::dvec3 point = b0 * t.p0 + b1 * t.p1 + (1.0 - b0 - b1) * t.p2;
    const glm::dvec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const double twice_area = glm::length(n);
    const glm::dvec3 to_point = point - p;
    const double distance2 = glm::dot(to_point, to_point);
    if (!(twice_area > 0.0) || !(distance2 > 0.0)) return std::nullopt;
    const double distance = std::sqrt(distance2);
    const glm::dvec3 wi = to_point / distance;
    const double cos_light = std::abs(glm::dot(n, wi)) / twice_area;
    if (!(cos_light > 0.0)) return std::nullopt;
    // Area density 1/A to solid angle: times d^2 / cos at the light.
    const double pdf = (e.weight / total_weight_) * distance2 / (0.5 * twice_area * cos_light);
    if (!std::isfinite(pdf)) return std::nullopt;
    return EmitterSample{wi, distance, e.emission, pdf};
}

double EmissiveTriangles::Pdf(const glm::dvec3& p, const SurfaceHit& hit, double time) const {
    if (hit.object < 0 || hit.object >= static_cast<int>(emitter_of_primitive_.size())) return 0.0;
    const std::vector<int>& index = emitter_of_primitive_[hit.object];
    if (hit.primitive >= index.size() || index[hit.primitive] < 0) return 0.0;
    const Emitter& e = emitters_[index[hit.primitive]];
    const WorldTriangle t = Place(e, time);
    const glm::dvec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const double twice_area = glm::length(n);
    const glm::dvec3 to_hit = hit.position - p;
    const double distance2 = glm::dot(to_hit, to_hit);
    if (!(twice_area > 0.0) || !(distance2 > 0.0)) return 0.0;
    const double cos_light = std::abs(glm::dot(n, to_hit)) / (twice_area * std::sqrt(distance2));
    if (!(cos_light > 0.0)) return 0.0;
    return (e.weight / total_weight_) * distance2 / (0.5 * twice_area * cos_light);
}

}  // namespace smear::render
