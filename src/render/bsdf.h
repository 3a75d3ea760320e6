#pragma once
// Surface scattering for the four material types.
//
// All directions are in the LOCAL shading frame, normal = +z; wo points away from the
// surface towards the viewer; wi points away towards the light.
//
// Diffuse and Metal are two-sided (pbrt-v4 style): they scatter into the
// hemisphere of wo whichever side of the normal that is, and are zero when wo
// and wi are on opposite sides. Glass uses the sign of wo.z to tell outside
// (wo.z > 0, the normal points out of the glass) from inside, so the
// integrator must not flip the shading normal towards wo for glass.

#include <glm/glm.hpp>
#include <optional>

#include "scene/scene.h"

namespace smear::render {

struct BsdfSample {
    glm::dvec3 wi;
    glm::dvec3 f;
    double pdf;
    bool is_delta;
};

class Bsdf {
public:
    // Metal below this roughness is a perfect mirror (alpha = roughness^2 < 1e-6,
    // a lobe far narrower than a pixel's footprint).
    static constexpr double kMirrorRoughness = 1e-3;

    // Diffuse (Lambert), Metal (GGX microfacet, alpha = roughness^2, Schlick-Fresnel with the
    // colour as F0; roughness 0 -> perfect mirror, delta), Glass (smooth dielectric with IOR,
    // reflection+refraction chosen by Fresnel, delta, handles wo below the surface = inside),
    // Emissive (no scattering; black).
    //
    // Metal samples the GGX distribution of visible normals (Heitz 2018).
    // Glass: reflection is untinted, transmission is multiplied by the colour,
    // and transmitted radiance is divided by eta'^2 (eta' = ior entering, 1/ior
    // leaving): pbrt-v4's TransportMode::Radiance convention.
    static Bsdf FromMaterial(const scene::Material& m);
    glm::dvec3 Evaluate(const glm::dvec3& wo, const glm::dvec3& wi) const;  // f (without cos)
    double Pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;           // solid angle
    // u_lobe chooses reflection vs refraction for glass; unused otherwise.
    // nullopt when nothing is scattered (emissive, grazing wo, sampled
    // direction below the surface).
    std::optional<BsdfSample> Sample(const glm::dvec3& wo, double u_lobe, glm::dvec2 u) const;
    bool IsDelta() const;         // every lobe is a delta (mirror, glass)
    glm::dvec3 Albedo() const;    // for the albedo AOV
    glm::dvec3 Emission() const;  // radiance emitted (Emissive), else 0

    scene::Material::Type type() const { return type_; }
    double alpha() const { return alpha_; }

private:
    scene::Material::Type type_ = scene::Material::Type::Diffuse;
    glm::dvec3 color_{0.0};
    double alpha_ = 0.0;   // metal: roughness^2
    bool mirror_ = false;  // metal below kMirrorRoughness
    double ior_ = 1.5;
    glm::dvec3 emission_{0.0};
};

// Microfacet and Fresnel terms, exposed for tests.
double GgxD(const glm::dvec3& wm, double alpha);                        // normal distribution
double GgxLambda(const glm::dvec3& w, double alpha);                    // Smith auxiliary function
double GgxG1(const glm::dvec3& w, double alpha);                        // masking
double GgxG(const glm::dvec3& wo, const glm::dvec3& wi, double alpha);  // height-correlated
// A visible normal for wo (wo.z > 0), Heitz 2018; pdf = G1(wo) D(wm) max(0, wo.wm) / wo.z.
glm::dvec3 SampleGgxVisibleNormal(const glm::dvec3& wo, double alpha, glm::dvec2 u);
// Unpolarised Fresnel reflectance of a dielectric interface; cos_theta_i is
// measured from the side of the normal with the outside medium (negative =
// arriving from inside), eta = n_inside / n_outside.
double FresnelDielectric(double cos_theta_i, double eta);
glm::dvec3 FresnelSchlick(const glm::dvec3& f0, double cos_theta);
// Refracts w about n (same side as w) with eta = n_t / n_i; false on total internal reflection.
bool Refract(const glm::dvec3& w, const glm::dvec3& n, double eta, glm::dvec3* wt);

}  // namespace smear::render
