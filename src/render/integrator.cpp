#include "render/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smear::render {
namespace {

bool IsBlack(const glm::dvec3& c) {
    return c.x <= 0.0 && c.y <= 0.0 && c.z <= 0.0;
}
double MaxComponent(const glm::dvec3& c) {
    return std::max({c.x, c.y, c.z});
}

// The per-bounce dimension layout (sampling.h), read in any order.
constexpr int kLightChoice = 0, kLightPosition = 1, kLobe = 3, kBsdfDirection = 4, kRoulette = 6,
              kDimensionsPerBounce = 7;
struct BounceDimensions {
    Sampler& sampler;
    int first;
    double Get1D(int offset) const {
        sampler.SkipToDimension(first + offset);
        return sampler.Get1D();
    }
    glm::dvec2 Get2D(int offset) const {
        sampler.SkipToDimension(first + offset);
        return sampler.Get2D();
    }
};

// Whether anything hides the light sample from p. The ray starts off the
// surface (OffsetRayOrigin) and, for a light at a finite distance, aims from
// there at the sampled point and stops just short of it: measured from p
// instead, the offset (which grows with the coordinates' magnitude) could
// carry the ray's end onto the light, and an emissive triangle, which is
// Embree geometry, would then shadow itself.
bool ShadowRayBlocked(const FrameGeometry& geometry, const glm::dvec3& p, const glm::dvec3& ng,
                      const LightSample& light, double time) {
    const glm::dvec3 origin = OffsetRayOrigin(p, ng, light.wi);
    if (!std::isfinite(light.distance))
        return geometry.Occluded(Ray{origin, light.wi}, std::numeric_limits<double>::infinity(),
                                 time);
    const glm::dvec3 to_light = p + light.distance * light.wi - origin;
    const double length = glm::length(to_light);
    if (!(length > 0.0)) return false;
    // 1e-4 relative is far above Embree's float error on the hit distance
    // (~1e-7 relative, more only at grazing angles, where the light's cosine
    // makes the sample's contribution vanish anyway).
    return geometry.Occluded(Ray{origin, to_light / length}, length * (1.0 - 1e-4), time);
}

// One light sample at p (normal n on wo's side): an emissive triangle with
// probability emitter_probability, else the LightSet's choice; the pdf
// includes the choice.
std::optional<LightSample> SampleLight(const LightSet& lights, const EmissiveTriangles* emitters,
                                       const LightSet::Choice& choice,
                                       const EmissiveTriangles::Choice& emitter_choice,
                                       double emitter_probability, const glm::dvec3& p, double time,
                                       const BounceDimensions& u) {
    // The choice is drawn only when there is one to make (see Li).
    double u_choice = lights.ChoosesALight() || emitters ? u.Get1D(kLightChoice) : 0.0;
    const glm::dvec2 u_position = u.Get2D(kLightPosition);
    if (emitters && u_choice < emitter_probability) {
        // The same uniform value, stretched over the part that chose a triangle.
        u_choice = std::min(u_choice / emitter_probability, kOneMinusEpsilon);
        const std::optional<EmitterSample> es =
            emitters->Sample(emitter_choice, p, u_choice, u_position, time);
        if (!es) return std::nullopt;
        return LightSample{es->wi, es->distance, es->radiance, emitter_probability * es->pdf,
                           false};
    }
    if (emitters)
        u_choice = std::min((u_choice - emitter_probability) / (1.0 - emitter_probability),
                            kOneMinusEpsilon);
    std::optional<LightSample> ls = lights.Sample(choice, p, u_choice, u_position);
    // A delta light's pdf is its choice probability: scaled alike.
    if (ls) ls->pdf *= 1.0 - emitter_probability;
    return ls;
}

scene::Material DefaultMaterial() {
    scene::Material m;
    m.name = "default";
    return m;
}

}  // namespace

MaterialTable::MaterialTable(const scene::Scene& scene)
    : scene_(&scene), fallback_(Bsdf::FromMaterial(DefaultMaterial())) {
    for (const scene::Material& m : scene.materials)
        scene_materials_.push_back(Bsdf::FromMaterial(m));
    for (const scene::Mesh& mesh : scene.meshes) {
        std::vector<Bsdf> bsdfs;
        for (const scene::Material& m : mesh.materials) bsdfs.push_back(Bsdf::FromMaterial(m));
        mesh_materials_.push_back(std::move(bsdfs));
    }
}

const Bsdf& MaterialTable::ForHit(int object, unsigned primitive) const {
    const scene::Object& o = scene_->objects[object];
    if (o.material >= 0 && o.material < static_cast<int>(scene_materials_.size()))
        return scene_materials_[o.material];
    const scene::Mesh& mesh = scene_->meshes[o.mesh];
    const std::vector<Bsdf>& own = mesh_materials_[o.mesh];
    if (primitive < mesh.triangle_materials.size()) {
        const int m = mesh.triangle_materials[primitive];
        if (m >= 0 && m < static_cast<int>(own.size())) return own[m];
    }
    return own.empty() ? fallback_ : own.front();
}

PathSample EyeLightLi(const MaterialTable& materials, const Ray& camera_ray,
                      const std::optional<SurfaceHit>& hit) {
    PathSample result;
    result.rays = 1;
    if (!hit) return result;
    const Bsdf& bsdf = materials.ForHit(hit->object, hit->primitive);
    result.hit = true;
    result.albedo = bsdf.Albedo();
    result.normal = hit->shading_normal;
    result.radiance = result.albedo * std::abs(glm::dot(hit->shading_normal, camera_ray.direction));
    return result;
}

PathIntegrator::PathIntegrator(const FrameGeometry& geometry, const LightSet& lights,
                               const MaterialTable& materials, int max_bounces,
                               const EmissiveTriangles* emitters)
    : geometry_(&geometry),
      lights_(&lights),
      materials_(&materials),
      max_bounces_(max_bounces),
      emitters_(emitters && !emitters->empty() ? emitters : nullptr) {}

double PathIntegrator::EmitterProbability(const LightSet::Choice& choice,
                                          const EmissiveTriangles::Choice& emitter_choice) const {
    if (!emitters_) return 0.0;
    if (lights_->empty()) return 1.0;
    // As LightSet shares between its kinds: the finite lights (spheres and
    // the triangles together) by importance at p, with half of the choice
    // when an infinite light is sampled too. Without per-point importance
    // (too many lights) both are weighed by power.
    const bool per_point = lights_->ChoosesPerPoint() || lights_->SpherePower() == 0.0;
    const double triangles = per_point ? emitter_choice.importance : emitters_->TotalPower();
    const double spheres = choice.sphere_importance;
    if (!(triangles + spheres > 0.0)) return 0.0;
    const double finite_share = lights_->SamplesInfiniteLights() ? 0.5 : 1.0;
    return finite_share * triangles / (triangles + spheres);
}

PathSample PathIntegrator::Li(const Ray& camera_ray, double time, Sampler& sampler) const {
    return Li(camera_ray, time,
              geometry_->Intersect(camera_ray, std::numeric_limits<double>::infinity(), time),
              sampler);
}

PathSample PathIntegrator::Li(const Ray& camera_ray, double time,
                              const std::optional<SurfaceHit>& camera_hit, Sampler& sampler) const {
    PathSample result;
    glm::dvec3 beta(1.0);
    Ray ray = camera_ray;
    int bounce_dimension = sampler.dimension();
    bool specular_bounce = false;  // the last bounce was a delta lobe: no MIS for what it hits
    double bsdf_pdf = 0.0;         // solid-angle pdf of the last BSDF-sampled direction
    // Where the last bounce was and how its light sampling chose, for the MIS
    // weight of a light this ray reaches.
    glm::dvec3 previous_point(0.0);
    double previous_emitter_probability = 0.0;
    // Two choices, this vertex's and the previous one's, written alternately.
    LightSet::Choice choices[2];
    EmissiveTriangles::Choice emitter_choices[2];
    int next_choice = 0;
    const LightSet::Choice* previous_choice = &choices[0];
    const EmissiveTriangles::Choice* previous_emitter_choice = &emitter_choices[0];
    constexpr double kInfinity = std::numeric_limits<double>::infinity();

    for (int depth = 0;; ++depth) {
        const std::optional<SurfaceHit> hit =
            depth == 0 ? camera_hit : geometry_->Intersect(ray, kInfinity, time);
        ++result.rays;
        const std::optional<LightHit> sphere =
            lights_->IntersectSpheres(ray.origin, ray.direction, hit ? hit->distance : kInfinity);

        // Radiance found by this (camera or BSDF) ray at a light, MIS-weighted
        // against the light sampling done at the previous vertex.
        const auto add_light = [&](const glm::dvec3& radiance) {
            if (IsBlack(radiance)) return;
            double weight = 1.0;
            if (depth > 0 && !specular_bounce)
                weight = PowerHeuristic(
                    bsdf_pdf, (1.0 - previous_emitter_probability) *
                                  lights_->Pdf(*previous_choice, previous_point, ray.direction));
            result.radiance += beta * radiance * weight;
        };

        if (sphere) {
            if (depth == 0) result.hit = true;
            add_light(sphere->radiance);
            break;
        }
        if (!hit) {
            add_light(lights_->Escaped(ray.direction));
            break;
        }

        const Bsdf& bsdf = materials_->ForHit(hit->object, hit->primitive);
        if (depth == 0) {
            result.hit = true;
            result.albedo = bsdf.Albedo();
            result.normal = hit->shading_normal;
        }
        const glm::dvec3 emitted = bsdf.Emission();
        if (!IsBlack(emitted)) {
            double weight = 1.0;
            if (depth > 0 && !specular_bounce && emitters_)
                weight = PowerHeuristic(bsdf_pdf, previous_emitter_probability *
                                                      emitters_->Pdf(*previous_emitter_choice,
                                                                     previous_point, *hit, time));
            result.radiance += beta * emitted * weight;
        }

        // Every bounce owns the same kDimensionsPerBounce dimensions whatever
        // happens below. A value depends on its dimension only, so those this
        // bounce does not use (the last vertex's, NEE without lights, the light
        // choice with one light, the lobe choice of a single-lobe BSDF,
        // roulette before it starts or when it cannot end the path) are skipped,
        // not drawn: the values used are the same.
        const BounceDimensions u{sampler, bounce_dimension};
        bounce_dimension += kDimensionsPerBounce;

        if (depth >= max_bounces_) break;
        if (bsdf.type() == scene::Material::Type::Emissive) break;

        // Diffuse and metal are two-sided and glass reads the side from wo, so
        // the shading normal is used as it is (see bsdf.h).
        const Frame frame = Frame::FromZ(hit->shading_normal);
        const glm::dvec3 wo = frame.ToLocal(-ray.direction);
        const glm::dvec3& p = hit->position;
        const glm::dvec3& ng = hit->geometric_normal;

        // The shading normal on wo's side: the hemisphere diffuse and metal
        // scatter into, where light sampling looks for lights.
        const glm::dvec3 normal = wo.z < 0.0 ? -hit->shading_normal : hit->shading_normal;
        LightSet::Choice& choice = choices[next_choice];
        EmissiveTriangles::Choice& emitter_choice = emitter_choices[next_choice];
        double emitter_probability = 0.0;
        if (!bsdf.IsDelta()) {
            lights_->Choose(p, normal, emitters_ != nullptr, &choice);
            if (emitters_) emitters_->Choose(p, normal, &emitter_choice);
            emitter_probability = EmitterProbability(choice, emitter_choice);
        }
        if (!bsdf.IsDelta() && (!lights_->empty() || emitters_)) {
            const std::optional<LightSample> ls = SampleLight(
                *lights_, emitters_, choice, emitter_choice, emitter_probability, p, time, u);
            if (ls && ls->pdf > 0.0 && !IsBlack(ls->radiance)) {
                const glm::dvec3 wi = frame.ToLocal(ls->wi);
                const glm::dvec3 f = bsdf.Evaluate(wo, wi) * std::abs(wi.z);
                if (!IsBlack(f)) {
                    ++result.rays;
                    if (!ShadowRayBlocked(*geometry_, p, ng, *ls, time)) {
                        const double weight =
                            ls->is_delta ? 1.0 : PowerHeuristic(ls->pdf, bsdf.Pdf(wo, wi));
                        result.radiance += beta * f * ls->radiance * (weight / ls->pdf);
                    }
                }
            }
        }

        // Only glass chooses a lobe (bsdf.h).
        const double u_lobe = bsdf.type() == scene::Material::Type::Glass ? u.Get1D(kLobe) : 0.0;
        const std::optional<BsdfSample> bs = bsdf.Sample(wo, u_lobe, u.Get2D(kBsdfDirection));
        if (!bs || !(bs->pdf > 0.0) || IsBlack(bs->f)) break;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        if (!std::isfinite(beta.x + beta.y + beta.z)) break;
        specular_bounce = bs->is_delta;
        bsdf_pdf = bs->pdf;
        previous_point = p;
        previous_choice = &choice;
        previous_emitter_choice = &emitter_choice;
        next_choice ^= 1;
        previous_emitter_probability = emitter_probability;
        const glm::dvec3 wi_world = frame.FromLocal(bs->wi);
        ray = Ray{OffsetRayOrigin(p, ng, wi_world), wi_world};

        if (depth + 1 >= kRussianRouletteDepth) {
            // The square root (as Cycles) ends dim paths less eagerly than
            // max(beta) would: beta is renormalised by every survival, so
            // max(beta) kills at each vertex with probability 1 - albedo.
            const double survive = std::sqrt(MaxComponent(beta));
            if (survive < 1.0) {
                if (!(u.Get1D(kRoulette) < survive)) break;
                beta /= survive;
            }
        }
    }
    return result;
}

}  // namespace smear::render
