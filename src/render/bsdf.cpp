#include "render/bsdf.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/sampling.h"

namespace smear::render {

namespace {

bool AllFiniteNonNegative(const glm::dvec3& v) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(v[i]) || v[i] < 0.0) return false;
    return true;
}

[[noreturn]] void ThrowBadMaterial(const scene::Material& m, const std::string& what) {
    std::string where = m.loc.ToString();
    throw std::invalid_argument(
        fmt::format("{}material \"{}\": {}", where.empty() ? "" : where + ": ", m.name, what));
}

// Diffuse and metal are evaluated in the hemisphere of wo: mirroring both
// directions through the surface when wo is below it makes them two-sided.
glm::dvec3 ToUpper(const glm::dvec3& w, double side) {
    return {w.x, w.y, side * w.z};
}

glm::dvec3 Reflect(const glm::dvec3& wo, const glm::dvec3& n) {
    return -wo + 2.0 * glm::dot(wo, n) * n;
}

}  // namespace

double GgxD(const glm::dvec3& wm, double alpha) {
    double cos2 = wm.z * wm.z;
    if (cos2 <= 0.0) return 0.0;
    double a2 = alpha * alpha;
    // alpha^2 / (pi (cos^2 (alpha^2 - 1) + 1)^2), equal to the tan^2 form but finite at the pole.
    double denom = cos2 * (a2 - 1.0) + 1.0;
    return a2 / (kPi * denom * denom);
}

double GgxLambda(const glm::dvec3& w, double alpha) {
    double cos2 = w.z * w.z;
    if (cos2 == 0.0) return std::numeric_limits<double>::infinity();
    double sin2 = std::max(0.0, 1.0 - cos2);
    double tan2 = sin2 / cos2;
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}

double GgxG1(const glm::dvec3& w, double alpha) {
    return 1.0 / (1.0 + GgxLambda(w, alpha));
}

double GgxG(const glm::dvec3& wo, const glm::dvec3& wi, double alpha) {
    return 1.0 / (1.0 + GgxLambda(wo, alpha) + GgxLambda(wi, alpha));
}

glm::dvec3 SampleGgxVisibleNormal(const glm::dvec3& wo, double alpha, glm::dvec2 u) {
    // Heitz 2018, "Sampling the GGX Distribution of Visible Normals": stretch
    // to the alpha = 1 configuration, sample the projected hemisphere, unstretch.
    glm::dvec3 vh = glm::normalize(glm::dvec3(alpha * wo.x, alpha * wo.y, wo.z));
    double lensq = vh.x * vh.x + vh.y * vh.y;
    glm::dvec3 t1 =
        lensq > 0.0 ? glm::dvec3(-vh.y, vh.x, 0.0) / std::sqrt(lensq) : glm::dvec3(1.0, 0.0, 0.0);
    glm::dvec3 t2 = glm::cross(vh, t1);
    double r = std::sqrt(u.x);
    const glm::dvec2 cos_sin = CosSin2Pi(u.y);
    double p1 = r * cos_sin.x;
    double p2 = r * cos_sin.y;
    double s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
    glm::dvec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::dvec3(alpha * nh.x, alpha * nh.y, std::max(0.0, nh.z)));
}

double FresnelDielectric(double cos_theta_i, double eta) {
    cos_theta_i = std::clamp(cos_theta_i, -1.0, 1.0);
    if (cos_theta_i < 0.0) {
        eta = 1.0 / eta;
        cos_theta_i = -cos_theta_i;
    }
    double sin2_i = 1.0 - cos_theta_i * cos_theta_i;
    double sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1.0) return 1.0;  // total internal reflection
    double cos_t = std::sqrt(1.0 - sin2_t);
    double r_parallel = (eta * cos_theta_i - cos_t) / (eta * cos_theta_i + cos_t);
    double r_perpendicular = (cos_theta_i - eta * cos_t) / (cos_theta_i + eta * cos_t);
    return 0.5 * (r_parallel * r_parallel + r_perpendicular * r_perpendicular);
}

glm::dvec3 FresnelSchlick(const glm::dvec3& f0, double cos_theta) {
    double m = 1.0 - std::clamp(cos_theta, 0.0, 1.0);
    double m5 = (m * m) * (m * m) * m;
    return f0 + (glm::dvec3(1.0) - f0) * m5;
}

bool Refract(const glm::dvec3& w, const glm::dvec3& n, double eta, glm::dvec3* wt) {
    double cos_i = glm::dot(n, w);
    double sin2_i = std::max(0.0, 1.0 - cos_i * cos_i);
    double sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1.0) return false;
    double cos_t = std::sqrt(1.0 - sin2_t);
    *wt = -w / eta + (cos_i / eta - cos_t) * n;
    return true;
}

Bsdf Bsdf::FromMaterial(const scene::Material& m) {
    if (!AllFiniteNonNegative(m.color))
        ThrowBadMaterial(m, fmt::format("color = [{}, {}, {}]: expected finite values >= 0",
                                        m.color.x, m.color.y, m.color.z));
    Bsdf b;
    b.type_ = m.type;
    b.color_ = m.color;
    switch (m.type) {
        case scene::Material::Type::Diffuse:
            break;
        case scene::Material::Type::Metal:
            if (!std::isfinite(m.roughness) || m.roughness < 0.0)
                ThrowBadMaterial(
                    m, fmt::format("roughness = {}: expected a finite value >= 0", m.roughness));
            b.alpha_ = m.roughness * m.roughness;
            b.mirror_ = m.roughness < kMirrorRoughness;
            break;
        case scene::Material::Type::Glass:
            if (!std::isfinite(m.ior) || m.ior <= 0.0)
                ThrowBadMaterial(m, fmt::format("ior = {}: expected a finite value > 0", m.ior));
            b.ior_ = m.ior;
            break;
        case scene::Material::Type::Emissive:
            if (!AllFiniteNonNegative(m.emission))
                ThrowBadMaterial(m,
                                 fmt::format("emission = [{}, {}, {}]: expected finite values >= 0",
                                             m.emission.x, m.emission.y, m.emission.z));
            b.emission_ = m.emission;
            b.color_ = glm::dvec3(0.0);
            break;
    }
    return b;
}

glm::dvec3 Bsdf::Evaluate(const glm::dvec3& wo, const glm::dvec3& wi) const {
    if (wo.z * wi.z <= 0.0) return glm::dvec3(0.0);  // opposite sides or grazing
    switch (type_) {
        case scene::Material::Type::Diffuse:
            return color_ * kInvPi;
        case scene::Material::Type::Metal: {
            if (mirror_) return glm::dvec3(0.0);
            const double side = wo.z > 0.0 ? 1.0 : -1.0;
            const glm::dvec3 o = ToUpper(wo, side), i = ToUpper(wi, side);
            glm::dvec3 wm = o + i;
            if (glm::dot(wm, wm) == 0.0) return glm::dvec3(0.0);
            wm = glm::normalize(wm);
            return GgxD(wm, alpha_) * GgxG(o, i, alpha_) * FresnelSchlick(color_, glm::dot(o, wm)) /
                   (4.0 * o.z * i.z);
        }
        case scene::Material::Type::Glass:
        case scene::Material::Type::Emissive:
            return glm::dvec3(0.0);
    }
    return glm::dvec3(0.0);
}

double Bsdf::Pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
    if (wo.z * wi.z <= 0.0) return 0.0;
    switch (type_) {
        case scene::Material::Type::Diffuse:
            return std::abs(wi.z) * kInvPi;
        case scene::Material::Type::Metal: {
            if (mirror_) return 0.0;
            const double side = wo.z > 0.0 ? 1.0 : -1.0;
            const glm::dvec3 o = ToUpper(wo, side), i = ToUpper(wi, side);
            glm::dvec3 wm = o + i;
            if (glm::dot(wm, wm) == 0.0) return 0.0;
            wm = glm::normalize(wm);
            // Visible-normal density D_o(wm) = G1(o) D(wm) (o.wm) / o.z, times the
            // reflection Jacobian 1 / (4 o.wm).
            return GgxG1(o, alpha_) * GgxD(wm, alpha_) / (4.0 * o.z);
        }
        case scene::Material::Type::Glass:
        case scene::Material::Type::Emissive:
            return 0.0;
    }
    return 0.0;
}

std::optional<BsdfSample> Bsdf::Sample(const glm::dvec3& wo, double u_lobe, glm::dvec2 u) const {
    if (wo.z == 0.0) return std::nullopt;
    const double side = wo.z > 0.0 ? 1.0 : -1.0;
    switch (type_) {
        case scene::Material::Type::Diffuse: {
            glm::dvec3 wi = SampleCosineHemisphere(u);
            wi.z *= side;
            double pdf = Pdf(wo, wi);
            if (pdf == 0.0) return std::nullopt;
            return BsdfSample{wi, Evaluate(wo, wi), pdf, false};
        }
        case scene::Material::Type::Metal: {
            if (mirror_) {
                glm::dvec3 wi(-wo.x, -wo.y, wo.z);
                return BsdfSample{wi, FresnelSchlick(color_, std::abs(wo.z)) / std::abs(wi.z), 1.0,
                                  true};
            }
            const glm::dvec3 o = ToUpper(wo, side);
            const glm::dvec3 wm = SampleGgxVisibleNormal(o, alpha_, u);
            glm::dvec3 wi = Reflect(o, wm);
            if (wi.z <= 0.0) return std::nullopt;  // reflected into the surface: masked
            wi = ToUpper(wi, side);
            double pdf = Pdf(wo, wi);
            if (!(pdf > 0.0)) return std::nullopt;
            return BsdfSample{wi, Evaluate(wo, wi), pdf, false};
        }
        case scene::Material::Type::Glass: {
            const double reflectance = FresnelDielectric(wo.z, ior_);
            const double transmittance = 1.0 - reflectance;
            if (u_lobe < reflectance) {
                glm::dvec3 wi(-wo.x, -wo.y, wo.z);
                return BsdfSample{wi, glm::dvec3(reflectance / std::abs(wi.z)), reflectance, true};
            }
            // eta' = n_transmitted / n_incident along the light's path reversed:
            // from outside (wo.z > 0) the refracted ray enters the glass.
            const double eta = wo.z > 0.0 ? ior_ : 1.0 / ior_;
            glm::dvec3 wi;
            if (!Refract(wo, glm::dvec3(0.0, 0.0, side), eta, &wi)) return std::nullopt;
            if (wi.z == 0.0) return std::nullopt;
            // Radiance is compressed into the smaller solid angle of the denser
            // medium: L/n^2 is invariant, so radiance leaving towards wo is divided by eta'^2.
            glm::dvec3 f = color_ * (transmittance / (std::abs(wi.z) * eta * eta));
            return BsdfSample{wi, f, transmittance, true};
        }
        case scene::Material::Type::Emissive:
            return std::nullopt;
    }
    return std::nullopt;
}

bool Bsdf::IsDelta() const {
    return type_ == scene::Material::Type::Glass ||
           (type_ == scene::Material::Type::Metal && mirror_);
}

glm::dvec3 Bsdf::Albedo() const {
    return color_;
}

glm::dvec3 Bsdf::Emission() const {
    return type_ == scene::Material::Type::Emissive ? emission_ : glm::dvec3(0.0);
}

}  // namespace smear::render
