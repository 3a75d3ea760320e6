#pragma once
// The scene's lights: selection, sampling, and the analytic parts (sphere
// lights, environment, sun discs) that are not Embree geometry.
//
// Light sampling is one mixture density over directions: q(wi) = sum over lights
// k of P(k) * pdf_k(wi). Sample() picks k with probability P(k), samples a direction
// from light k, and then reports the TOTAL light radiance arriving along that
// direction (the nearest sphere light, else environment + sun discs) with
// pdf = q(wi) = Pdf(p, wi). This stays unbiased where lights overlap as seen from p
// (a sphere in front of the environment or of another sphere) and gives the MIS
// weight the same density a BSDF-sampled ray sees, which is what Pdf() returns.
// The integrator only needs to test Embree occlusion up to LightSample::distance.
//
// Selection probability, proportional to an estimate of power:
//   sphere: power * luminance(color);
//   directional: irradiance * luminance(color);
//   environment map: pi * intensity * luminance(color) * mean map luminance
//   (the irradiance it delivers to a surface);
//   constant environment: 0, never light-sampled. Cosine-weighted (or any BSDF)
//   sampling integrates BSDF x constant with no more variance than the BSDF
//   itself, uniform sphere sampling wastes half its samples below the surface,
//   so the integrator finds it by BSDF-sampled rays alone (Pdf() is 0 for it:
//   full MIS weight), as Cycles does for a world shader without spatial variation.
// Sphere lights' power (watts) and the infinite lights' irradiance (W/m^2) are
// not comparable without the scene's size, so when both kinds exist each kind
// gets half of the probability, shared within the kind by the estimates above.
// Lights whose estimate is 0 are never chosen (they emit nothing).
//
// The integrator chooses per shading point instead (Choose(): the sphere
// lights' share split by PointImportance there, power / distance^2 bounded by
// the surface's horizon), when there are up to kMaxLightsChosenPerPoint
// lights and more than one to choose; the mixture above is then taken with
// those probabilities, for the sample and for the MIS weight alike. Past that
// many lights a light BVH (pbrt-v4's BVHLightSampler) would be the next step.

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "render/sampling.h"
#include "scene/scene.h"

namespace smear::render {

struct LightSample {
    glm::dvec3 wi;        // world, unit, from the shading point towards the light
    double distance;      // to the light surface (infinity for directional/environment)
    glm::dvec3 radiance;  // arriving along -wi (unoccluded)
    double pdf;           // solid-angle pdf INCLUDING the light-selection probability
    bool is_delta;        // directional with angle 0
};
struct LightHit {
    double distance;
    glm::dvec3 radiance;
    int light_index;  // index into the vector the LightSet was built from
};

// Equirectangular mapping (+Y up, u = 0.5 facing -Z, u growing towards +X,
// v = 0 at +Y): theta = pi v, phi = 2 pi (u - 0.5),
// d = (sin theta sin phi, cos theta, -sin theta cos phi).
glm::dvec3 EquirectDirection(glm::dvec2 uv);
glm::dvec2 EquirectUv(const glm::dvec3& d);  // d unit; u, v in [0,1]

double Luminance(const glm::dvec3& rgb);  // Rec. 709 / sRGB primaries

// How much a light of `power` bounded by the sphere (centre, radius) may
// contribute at p on a surface of normal n (unit, or 0 for none): power /
// distance^2 (power / radius^2 inside), times the largest cosine to n over the
// sphere's cone, 0 when the sphere is wholly below the surface. An estimate
// for choosing lights (pbrt-v4's light-bounds importance, for one sphere).
double PointImportance(double power, const glm::dvec3& centre, double radius, const glm::dvec3& p,
                       const glm::dvec3& n);

class LightSet {
public:
    // Environment maps (lat-long EXR, or HDR/PNG/... through the OIIO plugin; equirectangular,
    // +Y up, u=0.5 facing -Z) are read here and importance-sampled with a 2-D piecewise-constant
    // distribution (sin(theta) weighted). Throws std::runtime_error with the file name when a map
    // cannot be read. Throws std::invalid_argument (with the light's file position) for values no
    // light can have: radius <= 0, negative power/irradiance/intensity/colour,
    // directional angle outside [0, pi), a zero direction, more than one environment.
    explicit LightSet(const std::vector<scene::Light>& lights);
    bool empty() const;  // no light that can be sampled (none, or all emit nothing)
    // More than one light can be chosen: Sample() reads u_choice only then, so
    // callers may skip drawing it otherwise.
    bool ChoosesALight() const { return choosable_lights_ > 1; }
    // For choosing between these lights and emissive triangles (emitters.h):
    // the sphere lights' selection estimate (sum of power x luminance, W) and
    // whether an environment map or directional light is light-sampled.
    double SpherePower() const { return sphere_power_; }
    bool SamplesInfiniteLights() const { return infinite_weight_ > 0.0; }
    // Chooses a light (probability proportional to an estimate of its power) and samples it.
    // nullopt when the set is empty or nothing arrives along the sampled direction.
    std::optional<LightSample> Sample(const glm::dvec3& p, double u_choice, glm::dvec2 u) const;
    // Pdf (solid angle, including selection) that Sample would produce direction wi from p,
    // for MIS when a BSDF-sampled ray reaches a light. 0 for delta lights.
    double Pdf(const glm::dvec3& p, const glm::dvec3& wi) const;

    static constexpr size_t kMaxLightsChosenPerPoint = 64;
    // The choice made for one shading point: each sphere light weighted by
    // PointImportance (power / distance^2, bounded by how high it can stand
    // above the surface of normal n: 0 when wholly below), the infinite lights
    // keeping their share as above. Computed once per path vertex and used both
    // for its light sample and for the MIS weight of what its BSDF ray finds.
    struct Choice {
        bool per_point = false;          // else the power-only choice above
        double sphere_importance = 0.0;  // sum of the spheres' weights at the point
        double probability[kMaxLightsChosenPerPoint];
        // Sphere k's cone seen from the point (one_minus_cos < 0: the point
        // is inside), so the mixture pdf at this point costs one test per light.
        glm::dvec3 cone_axis[kMaxLightsChosenPerPoint];
        double cone_one_minus_cos[kMaxLightsChosenPerPoint];
    };
    // n is the normal on wo's side (the hemisphere the BSDF scatters into), or
    // 0 for no surface. With more than kMaxLightsChosenPerPoint lights, or one
    // light to choose, the choice is the power-only one; sphere_importance is
    // computed only when `with_importance` (the integrator weighs spheres
    // against emissive triangles with it), else SpherePower().
    void Choose(const glm::dvec3& p, const glm::dvec3& n, bool with_importance,
                Choice* choice) const;
    std::optional<LightSample> Sample(const Choice& choice, const glm::dvec3& p, double u_choice,
                                      glm::dvec2 u) const;
    double Pdf(const Choice& choice, const glm::dvec3& p, const glm::dvec3& wi) const;
    // Whether sphere_importance depends on the point (else it is SpherePower()).
    bool ChoosesPerPoint() const { return chooses_per_point_; }

    // Sphere lights are not Embree geometry: rays test them here analytically.
    // Nearest hit with 0 < t < t_max along o + t d (d need not be unit; distance is that t).
    // A sphere emits the same radiance from both faces, so a ray starting inside
    // one sees its inner surface.
    std::optional<LightHit> IntersectSpheres(const glm::dvec3& o, const glm::dvec3& d,
                                             double t_max) const;
    // Radiance from the environment (constant or map) and directional lights with angle > 0
    // for a ray escaping the scene in direction d.
    glm::dvec3 Escaped(const glm::dvec3& d) const;

    // Selection probability of light `index` (into the constructor's vector).
    double SelectionProbability(int index) const;

private:
    struct Entry {
        scene::Light::Type type;
        int index;            // into the constructor's vector
        glm::dvec3 radiance;  // sphere: surface radiance; directional: radiance in the cone
                              // (irradiance when delta); environment: colour * intensity
        glm::dvec3 position{0.0};
        double radius = 0.0;
        glm::dvec3 to_light{0.0};  // directional: unit, towards the light (-direction)
        double cos_half_angle = 1.0;
        double one_minus_cos_half_angle = 0.0;
        bool is_delta = false;
        double select_pdf = 0.0;
        double weight = 0.0;  // the power estimate select_pdf is proportional to within its kind
    };
    struct EnvironmentMap {
        int width = 0;
        int height = 0;
        std::vector<glm::dvec3> texels;  // row-major, row 0 = top (+Y)
        PiecewiseConstant2D distribution;
        glm::dvec3 Lookup(glm::dvec2 uv) const;
    };

    double EntryPdf(const Entry& e, const glm::dvec3& p, const glm::dvec3& wi) const;
    std::optional<LightSample> SampleChosen(int k, double probability, const Choice* choice,
                                            const glm::dvec3& p, glm::dvec2 u) const;
    double MixturePdf(const Choice& choice, const glm::dvec3& p, const glm::dvec3& wi) const;
    glm::dvec3 EnvironmentRadiance(const glm::dvec3& d) const;

    // The sphere lights again, packed: every ray tests them (IntersectSpheres).
    struct Sphere {
        glm::dvec3 position;
        double radius;
        glm::dvec3 radiance;
        int index;
    };

    std::vector<Entry> entries_;
    std::vector<Sphere> spheres_;
    int choosable_lights_ = 0;  // entries with select_pdf > 0
    double sphere_power_ = 0.0;
    double infinite_weight_ = 0.0;     // sum of the infinite lights' weights
    bool chooses_per_point_ = false;   // Choose() weighs the spheres per point
    bool samples_per_point_ = false;   // Sample and Pdf with a Choice choose per point
    bool escaped_is_constant_ = true;  // no map, no directional light with a disc
    std::vector<double> select_cdf_;   // over entries_, size entries_.size() + 1
    int environment_ = -1;             // into entries_
    std::optional<EnvironmentMap> env_map_;
};

}  // namespace smear::render
