#include "render/emitters.h"

#include <algorithm>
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
    group_of_object_.assign(static_cast<size_t>(objects), -1);
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    glm::dvec3 all_lower(kInfinity), all_upper(-kInfinity);
    for (int o = 0; o < objects; ++o) {
        const std::vector<anim::Transform>& steps = geometry.motions()[o].steps;
        if (steps.empty() || !MayEmit(scene, materials, o)) continue;  // not rendered, or dark
        if (steps.size() == 1) static_transforms_[o] = geometry.InstanceTransform(o, 0.0);
        const scene::Mesh& mesh = scene.meshes[scene.objects[o].mesh];
        std::vector<int>& index = emitter_of_primitive_[o];
        index.assign(mesh.TriangleCount(), -1);
        // Choice by power at the shutter's centre; the density uses the
        // area at each ray's own time, so the choice only has to be positive.
        const glm::dmat4 centre =
            static_transforms_[o] ? *static_transforms_[o] : geometry.InstanceTransform(o, 0.5);
        Group group;
        group.first = static_cast<int>(emitters_.size());
        glm::dvec3 lower(kInfinity), upper(-kInfinity);
        std::vector<double> weights;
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
            // A static lamp's triangle is where it is at any time.
            static_world_.push_back(static_transforms_[o] ? WorldTriangle{a, b, c}
                                                          : WorldTriangle{});
            weights.push_back(weight);
            group.weight += weight;
        }
        if (weights.empty()) continue;
        group.centre = 0.5 * (lower + upper);
        group.radius = 0.5 * glm::length(upper - lower);
        group.triangles = PiecewiseConstant1D(weights);
        group_of_object_[o] = static_cast<int>(groups_.size());
        groups_.push_back(std::move(group));
        total_weight_ += groups_.back().weight;
        all_lower = glm::min(all_lower, lower);
        all_upper = glm::max(all_upper, upper);
    }
    if (emitters_.empty()) return;
    std::vector<double> group_weights;
    for (const Group& g : groups_) group_weights.push_back(g.weight);
    group_by_power_ = PiecewiseConstant1D(group_weights);
    total_power_ = 2.0 * kPi * total_weight_;
    bounds_centre_ = 0.5 * (all_lower + all_upper);
    bounds_radius_ = 0.5 * glm::length(all_upper - all_lower);
    by_power_.importance = total_power_;
}

void EmissiveTriangles::Choose(const glm::dvec3& p, const glm::dvec3& n, Choice* choice) const {
    choice->per_point = !groups_.empty() && groups_.size() <= kMaxObjectsChosenPerPoint;
    if (!choice->per_point) {
        // A flat lamp has a zero-radius box in one axis only; the sphere
        // around the box still holds it, which is all the bound needs.
        choice->importance =
            groups_.empty() ? 0.0
                            : PointImportance(total_power_, bounds_centre_, bounds_radius_, p, n);
        return;
    }
    double sum = 0.0;
    for (size_t g = 0; g < groups_.size(); ++g) {
        const Group& group = groups_[g];
        choice->probability[g] =
            PointImportance(2.0 * kPi * group.weight, group.centre, group.radius, p, n);
        sum += choice->probability[g];
    }
    choice->importance = sum;
    for (size_t g = 0; g < groups_.size(); ++g)
        choice->probability[g] = sum > 0.0 ? choice->probability[g] / sum : 0.0;
}

double EmissiveTriangles::GroupProbability(const Choice& choice, int group) const {
    return choice.per_point ? choice.probability[group] : groups_[group].weight / total_weight_;
}

EmissiveTriangles::WorldTriangle EmissiveTriangles::Place(const Emitter& e, double time) const {
    if (static_transforms_[e.object]) return static_world_[&e - emitters_.data()];
    const glm::dmat4 m = geometry_->InstanceTransform(e.object, time);
    const scene::Mesh& mesh = scene_->meshes[scene_->objects[e.object].mesh];
    const size_t first = 3 * static_cast<size_t>(e.primitive);
    return {Apply(m, mesh.positions[mesh.indices[first]]),
            Apply(m, mesh.positions[mesh.indices[first + 1]]),
            Apply(m, mesh.positions[mesh.indices[first + 2]])};
}

double EmissiveTriangles::PointPdf(const WorldTriangle& t, const glm::dvec3& p,
                                   const glm::dvec3& point) {
    const glm::dvec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const double twice_area = glm::length(n);
    const glm::dvec3 to_point = point - p;
    const double distance2 = glm::dot(to_point, to_point);
    if (!(twice_area > 0.0) || !(distance2 > 0.0)) return 0.0;
    const double cos_light = std::abs(glm::dot(n, to_point)) / (twice_area * std::sqrt(distance2));
    if (!(cos_light > 0.0)) return 0.0;
    // Area density 1/A to solid angle: times d^2 / cos at the light.
    return distance2 / (0.5 * twice_area * cos_light);
}

std::optional<EmitterSample> EmissiveTriangles::Sample(const Choice& choice, const glm::dvec3& p,
                                                       double u_choice, glm::dvec2 u,
                                                       double time) const {
    if (emitters_.empty()) return std::nullopt;
    // The object, then (the same uniform value stretched over the object's
    // part) one of its triangles.
    int group = -1;
    double probability = 0.0, u_triangle = 0.0;
    if (choice.per_point) {
        double before = 0.0;
        for (size_t g = 0; g < groups_.size(); ++g) {
            if (!(choice.probability[g] > 0.0)) continue;
            group = static_cast<int>(g);  // the last one if u_choice rounds past the end
            probability = choice.probability[g];
            if (u_choice < before + probability) break;
            before += probability;
        }
        if (group < 0) return std::nullopt;  // no emitter can light this point
        u_triangle = (u_choice - before) / probability;
    } else {
        // x = (cell + fraction) / cells: the fraction is u_choice stretched
        // over the chosen cell.
        const double x = group_by_power_.Sample(u_choice, nullptr, &group);
        probability = groups_[group].weight / total_weight_;
        u_triangle = x * static_cast<double>(groups_.size()) - group;
    }
    u_triangle = std::clamp(u_triangle, 0.0, kOneMinusEpsilon);
    const Group& g = groups_[group];
    int cell = 0;
    g.triangles.Sample(u_triangle, nullptr, &cell);
    const Emitter& e = emitters_[g.first + cell];

    const WorldTriangle t = Place(e, time);
    // Uniform by area: b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0) (pbrt's mapping).
    const double su = std::sqrt(u.x);
    const double b0 = 1.0 - su, b1 = u.y * su;
    const glm::dvec3 point = b0 * t.p0 + b1 * t.p1 + (1.0 - b0 - b1) * t.p2;
    const glm::dvec3 to_point = point - p;
    const double distance = glm::length(to_point);
    if (!(distance > 0.0)) return std::nullopt;
    const double pdf = probability * (e.weight / g.weight) * PointPdf(t, p, point);
    if (!(pdf > 0.0) || !std::isfinite(pdf)) return std::nullopt;
    return EmitterSample{to_point / distance, distance, e.emission, pdf};
}

double EmissiveTriangles::Pdf(const Choice& choice, const glm::dvec3& p, const SurfaceHit& hit,
                              double time) const {
    if (hit.object < 0 || hit.object >= static_cast<int>(emitter_of_primitive_.size())) return 0.0;
    const std::vector<int>& index = emitter_of_primitive_[hit.object];
    if (hit.primitive >= index.size() || index[hit.primitive] < 0) return 0.0;
    const Emitter& e = emitters_[index[hit.primitive]];
    const int group = group_of_object_[hit.object];
    return GroupProbability(choice, group) * (e.weight / groups_[group].weight) *
           PointPdf(Place(e, time), p, hit.position);
}

}  // namespace smear::render
