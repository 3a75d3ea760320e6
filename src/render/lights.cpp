#include "render/lights.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "image/image_io.h"

namespace smear::render {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A direction sampled at the very rim of a cone must still count as inside it,
// else Pdf() would return 0 for a direction Sample() produced. The rim test is
// on 1 - cos computed as |a - b|^2 / 2, which has relative precision ~1e-10
// even for cones of 1e-6 radians; 1e-6 relative slack covers that with room.
constexpr double kConeRimSlack = 1e-6;

bool InCone(const glm::dvec3& w, const glm::dvec3& axis, double one_minus_cos_max) {
    glm::dvec3 diff = w - axis;
    return 0.5 * glm::dot(diff, diff) <= one_minus_cos_max * (1.0 + kConeRimSlack);
}

bool FiniteNonNegative(const glm::dvec3& v) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(v[i]) || v[i] < 0.0) return false;
    return true;
}

bool Finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string LightName(const scene::Light& l, size_t index) {
    const char* type = l.type == scene::Light::Type::Sphere        ? "sphere"
                       : l.type == scene::Light::Type::Directional ? "directional"
                                                                   : "environment";
    std::string where = l.loc.ToString();
    return fmt::format("{}light {} ({})", where.empty() ? "" : where + ": ", index, type);
}

[[noreturn]] void ThrowBadLight(const scene::Light& l, size_t index, const std::string& what) {
    throw std::invalid_argument(fmt::format("{}: {}", LightName(l, index), what));
}

// Solves |o + t d - c|^2 = r^2 for the nearest t in (0, t_max). The discriminant
// uses the perpendicular distance from c to the line (Ray Tracing Gems ch. 7),
// which stays accurate for small spheres far from the origin.
std::optional<double> IntersectSphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c,
                                      double r, double t_max) {
    double a = glm::dot(d, d);
    if (!(a > 0.0)) return std::nullopt;
    glm::dvec3 f = o - c;
    double b = glm::dot(f, d);  // half of the linear coefficient
    // From outside, heading away from the centre (or past it): both roots are
    // behind the origin. Decided before the division and square root, as it
    // is for about half of all rays.
    const double ff = glm::dot(f, f), r2 = r * r;
    if (b >= 0.0 && ff > r2) return std::nullopt;
    // Clear misses without the division below: computed directly, b^2 -
    // a (|f|^2 - r^2) loses ~1e-16 a |f|^2 to cancellation, so below
    // -1e-12 a |f|^2 it is certainly negative. Every ray tests every sphere.
    if (b * b - a * (ff - r2) < -1e-12 * a * ff) return std::nullopt;
    glm::dvec3 perpendicular = f - (b / a) * d;
    double disc = a * (r * r - glm::dot(perpendicular, perpendicular));  // = b^2 - a c
    if (disc < 0.0) return std::nullopt;
    double q = -(b + std::copysign(std::sqrt(disc), b));
    double cc = glm::dot(f, f) - r * r;
    if (q == 0.0) return std::nullopt;  // grazing tangent with o on the sphere
    double t0 = cc / q, t1 = q / a;
    if (t0 > t1) std::swap(t0, t1);
    double t = t0 > 0.0 ? t0 : t1;
    if (!(t > 0.0) || !(t < t_max)) return std::nullopt;
    return t;
}

}  // namespace

double Luminance(const glm::dvec3& rgb) {
    return 0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z;
}

namespace {
// A sphere light as seen from p: PointImportance, and the cone light sampling
// uses (one_minus_cos < 0 when p is inside), computed once for both.
struct SphereView {
    double importance;
    glm::dvec3 axis;
    double one_minus_cos;
};
inline SphereView ViewSphere(double power, const glm::dvec3& centre, double radius,
                             const glm::dvec3& p, const glm::dvec3& n) {
    const glm::dvec3 to_centre = centre - p;
    const double d2 = glm::dot(to_centre, to_centre);
    const double r2 = radius * radius;
    if (d2 <= r2) return {power / r2, glm::dvec3(0.0), -1.0};
    // One square root and one division for the distance: every vertex views
    // every light. Sampling and every pdf take the cone from here.
    const double inverse_d = 1.0 / std::sqrt(d2);
    const double sin_t = std::min(1.0, radius * inverse_d);
    const double sin_t2 = sin_t * sin_t;
    const double cos_t = std::sqrt(std::max(0.0, 1.0 - sin_t2));
    SphereView view{power * inverse_d * inverse_d, to_centre * inverse_d, sin_t2 / (1.0 + cos_t)};
    if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) return view;
    // The angle a between the axis and n, less the cone's half angle t:
    // cos(a - t) when the cone does not reach the normal, else 1.
    const double cos_a = glm::dot(to_centre, n) * inverse_d;
    if (cos_a >= cos_t) return view;
    const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
    const double bound = cos_a * cos_t + sin_a * sin_t;
    view.importance = bound > 0.0 ? view.importance * bound : 0.0;
    return view;
}
}  // namespace

double PointImportance(double power, const glm::dvec3& centre, double radius, const glm::dvec3& p,
                       const glm::dvec3& n) {
    return ViewSphere(power, centre, radius, p, n).importance;
}

glm::dvec3 EquirectDirection(glm::dvec2 uv) {
    double theta = kPi * uv.y;
    double phi = 2.0 * kPi * (uv.x - 0.5);
    double sin_theta = std::sin(theta);
    return {sin_theta * std::sin(phi), std::cos(theta), -sin_theta * std::cos(phi)};
}

glm::dvec2 EquirectUv(const glm::dvec3& d) {
    double phi = std::atan2(d.x, -d.z);  // 0 at -Z, +pi/2 at +X
    double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    return {std::clamp(phi / (2.0 * kPi) + 0.5, 0.0, 1.0), theta / kPi};
}

glm::dvec3 LightSet::EnvironmentMap::Lookup(glm::dvec2 uv) const {
    // Nearest texel: radiance is then exactly the piecewise-constant function
    // the sampling distribution follows, so bright texels are sampled in proportion.
    int x = std::clamp(static_cast<int>(uv.x * width), 0, width - 1);
    int y = std::clamp(static_cast<int>(uv.y * height), 0, height - 1);
    return texels[static_cast<size_t>(y) * width + x];
}

LightSet::LightSet(const std::vector<scene::Light>& lights) {
    std::vector<double> weights;
    std::vector<bool> finite_kind;
    for (size_t i = 0; i < lights.size(); ++i) {
        const scene::Light& l = lights[i];
        if (!FiniteNonNegative(l.color))
            ThrowBadLight(l, i,
                          fmt::format("color = [{}, {}, {}]: expected finite values >= 0",
                                      l.color.x, l.color.y, l.color.z));
        Entry e;
        e.type = l.type;
        e.index = static_cast<int>(i);
        double weight = 0.0;
        switch (l.type) {
            case scene::Light::Type::Sphere: {
                if (!Finite(l.position))
                    ThrowBadLight(l, i, "position: expected finite coordinates");
                if (!std::isfinite(l.radius) || l.radius <= 0.0)
                    ThrowBadLight(
                        l, i, fmt::format("radius = {}: expected a finite value > 0", l.radius));
                if (!std::isfinite(l.power) || l.power < 0.0)
                    ThrowBadLight(l, i,
                                  fmt::format("power = {}: expected finite watts >= 0", l.power));
                e.position = l.position;
                e.radius = l.radius;
                // A Lambertian sphere emitter: Phi = L * pi * 4 pi r^2.
                e.radiance = l.power * l.color / (4.0 * kPi * kPi * l.radius * l.radius);
                weight = l.power * Luminance(l.color);
                break;
            }
            case scene::Light::Type::Directional: {
                double len = glm::length(l.direction);
                if (!Finite(l.direction) || !(len > 0.0))
                    ThrowBadLight(l, i, "direction: expected a finite non-zero vector");
                if (!std::isfinite(l.angle) || l.angle < 0.0 || l.angle >= kPi)
                    ThrowBadLight(l, i,
                                  fmt::format("angle = {} rad: expected an angular diameter "
                                              "in [0, pi)",
                                              l.angle));
                if (!std::isfinite(l.irradiance) || l.irradiance < 0.0)
                    ThrowBadLight(
                        l, i,
                        fmt::format("irradiance = {}: expected finite W/m^2 >= 0", l.irradiance));
                e.to_light = -l.direction / len;
                if (l.angle == 0.0) {
                    e.is_delta = true;
                    e.radiance = l.irradiance * l.color;  // irradiance, for a delta light
                } else {
                    double half = 0.5 * l.angle;
                    double sin_half = std::sin(half);
                    e.cos_half_angle = std::cos(half);
                    e.one_minus_cos_half_angle = 2.0 * std::sin(0.5 * half) * std::sin(0.5 * half);
                    // E = integral over the cone of L cos = L pi sin^2(half).
                    e.radiance = l.irradiance * l.color / (kPi * sin_half * sin_half);
                }
                weight = l.irradiance * Luminance(l.color);
                break;
            }
            case scene::Light::Type::Environment: {
                if (environment_ >= 0)
                    ThrowBadLight(l, i,
                                  fmt::format("a second environment light; light {} is "
                                              "already the environment",
                                              entries_[environment_].index));
                if (!std::isfinite(l.intensity) || l.intensity < 0.0)
                    ThrowBadLight(
                        l, i,
                        fmt::format("intensity = {}: expected a finite value >= 0", l.intensity));
                e.radiance = l.color * l.intensity;
                double mean_luminance = Luminance(e.radiance);
                if (!l.map_path.empty()) {
                    env_map_ = EnvironmentMap{};
                    std::string where = l.loc.ToString();
                    if (!where.empty()) where += ": ";
                    // OpenEXR directly; other formats through the OpenImageIO plugin.
                    image::Image decoded;
                    try {
                        decoded = image::ReadFirstImagePart(l.map_path);
                    } catch (const std::exception& error) {
                        throw std::runtime_error(
                            fmt::format("{}environment map \"{}\" cannot be read: {}", where,
                                        l.map_path, error.what()));
                    }
                    const int w = decoded.width, h = decoded.height, nch = decoded.num_channels();
                    if (w < 1 || h < 1 || nch < 1)
                        throw std::runtime_error(fmt::format(
                            "{}environment map \"{}\" has no pixels", where, l.map_path));
                    // The first three channels (R, G, B: image_io orders them
                    // first), or the only one as grey.
                    const int channels = nch >= 3 ? 3 : 1;
                    std::vector<float> pixels(static_cast<size_t>(w) * h * channels);
                    for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p)
                        for (int c = 0; c < channels; ++c)
                            pixels[p * channels + c] = decoded.pixels[p * nch + c];
                    EnvironmentMap& map = *env_map_;
                    map.width = w;
                    map.height = h;
                    map.texels.resize(static_cast<size_t>(w) * h);
                    std::vector<double> dist(map.texels.size());
                    for (int y = 0; y < h; ++y) {
                        const double sin_theta = std::sin(kPi * (y + 0.5) / h);
                        for (int x = 0; x < w; ++x) {
                            const size_t p = static_cast<size_t>(y) * w + x;
                            glm::dvec3 t;
                            for (int c = 0; c < 3; ++c)
                                t[c] = pixels[p * channels + (channels == 3 ? c : 0)];
                            if (!Finite(t))
                                throw std::runtime_error(fmt::format(
                                    "{}environment map \"{}\": pixel ({}, {}) is not finite "
                                    "(NaN or infinity); expected finite radiance",
                                    where, l.map_path, x, y));
                            // Small negative values come from filtering; no radiance is negative.
                            t = glm::max(t, glm::dvec3(0.0));
                            map.texels[p] = t;
                            dist[p] = Luminance(e.radiance * t) * sin_theta;
                        }
                    }
                    map.distribution = PiecewiseConstant2D(dist, w, h);
                    // Mean over the sphere of luminance: the grid mean of lum * sin(theta)
                    // times the area 2 pi^2 of the (u,v) -> sphere map, over 4 pi.
                    mean_luminance = map.distribution.Integral() * kPi / 2.0;
                }
                // A constant environment is left to BSDF sampling alone (as Cycles
                // does): its integrand is the BSDF lobe times a constant, which the
                // BSDF samples exactly, while uniform sphere samples waste half their
                // directions below the surface and the MIS blend adds variance.
                // Weight 0: never chosen and Pdf 0, so escaping rays get full weight.
                weight = env_map_ ? kPi * mean_luminance : 0.0;
                environment_ = static_cast<int>(entries_.size());
                break;
            }
        }
        entries_.push_back(e);
        weights.push_back(weight);
        finite_kind.push_back(l.type == scene::Light::Type::Sphere);
    }

    double finite_total = 0.0, infinite_total = 0.0;
    for (size_t k = 0; k < entries_.size(); ++k)
        (finite_kind[k] ? finite_total : infinite_total) += weights[k];
    sphere_power_ = finite_total;
    const double finite_share = finite_total > 0.0 ? (infinite_total > 0.0 ? 0.5 : 1.0) : 0.0;
    const double infinite_share = infinite_total > 0.0 ? 1.0 - finite_share : 0.0;
    select_cdf_.assign(entries_.size() + 1, 0.0);
    for (size_t k = 0; k < entries_.size(); ++k) {
        double p =
            finite_kind[k]
                ? (finite_total > 0.0 ? finite_share * weights[k] / finite_total : 0.0)
                : (infinite_total > 0.0 ? infinite_share * weights[k] / infinite_total : 0.0);
        entries_[k].select_pdf = p;
        entries_[k].weight = weights[k];
        select_cdf_[k + 1] = select_cdf_[k] + p;
        if (p > 0.0) ++choosable_lights_;
    }
    for (const Entry& e : entries_) {
        if (e.type == scene::Light::Type::Sphere)
            spheres_.push_back({e.position, e.radius, e.radiance, e.index});
        if (e.type == scene::Light::Type::Directional && !e.is_delta) escaped_is_constant_ = false;
    }
    if (env_map_) escaped_is_constant_ = false;
    infinite_weight_ = infinite_total;
    chooses_per_point_ = !spheres_.empty() && entries_.size() <= kMaxLightsChosenPerPoint;
    // With one light to choose the choice is the same everywhere (a light
    // below the surface gets no BSDF rays and contributes 0 when sampled).
    samples_per_point_ = chooses_per_point_ && choosable_lights_ > 1;
}

void LightSet::Choose(const glm::dvec3& p, const glm::dvec3& n, bool with_importance,
                      Choice* choice) const {
    choice->per_point = samples_per_point_;
    choice->sphere_importance = sphere_power_;
    if (!chooses_per_point_ || !(samples_per_point_ || with_importance)) return;
    const size_t count = entries_.size();
    double* probability = choice->probability;
    double finite = 0.0;
    for (size_t k = 0; k < count; ++k) {
        const Entry& e = entries_[k];
        if (e.type != scene::Light::Type::Sphere) {
            probability[k] = 0.0;
            continue;
        }
        const SphereView view = ViewSphere(e.weight, e.position, e.radius, p, n);
        probability[k] = view.importance;
        choice->cone_axis[k] = view.axis;
        choice->cone_one_minus_cos[k] = view.one_minus_cos;
        finite += view.importance;
    }
    choice->sphere_importance = finite;
    if (!samples_per_point_) return;
    // As the constructor shares between the kinds, with the spheres' weight
    // taken at this point (all of it to the infinite lights when no sphere can
    // light it).
    const bool infinite = infinite_weight_ > 0.0;
    const double finite_share = finite > 0.0 ? (infinite ? 0.5 : 1.0) : 0.0;
    const double infinite_share = infinite ? 1.0 - finite_share : 0.0;
    const double finite_scale = finite > 0.0 ? finite_share / finite : 0.0;
    const double infinite_scale = infinite ? infinite_share / infinite_weight_ : 0.0;
    for (size_t k = 0; k < count; ++k) {
        const Entry& e = entries_[k];
        probability[k] = e.type == scene::Light::Type::Sphere ? finite_scale * probability[k]
                                                              : infinite_scale * e.weight;
    }
}

double LightSet::MixturePdf(const Choice& choice, const glm::dvec3& p, const glm::dvec3& wi) const {
    double pdf = 0.0;
    for (size_t k = 0; k < entries_.size(); ++k) {
        const double probability = choice.probability[k];
        if (!(probability > 0.0)) continue;
        if (entries_[k].type != scene::Light::Type::Sphere) {
            pdf += probability * EntryPdf(entries_[k], p, wi);
            continue;
        }
        const double one_minus_cos = choice.cone_one_minus_cos[k];
        if (one_minus_cos < 0.0)
            pdf += probability * UniformSpherePdf();
        else if (InCone(wi, choice.cone_axis[k], one_minus_cos))
            pdf += probability * UniformConePdfOneMinusCos(one_minus_cos);
    }
    return pdf;
}

double LightSet::Pdf(const Choice& choice, const glm::dvec3& p, const glm::dvec3& wi_in) const {
    if (!choice.per_point) return Pdf(p, wi_in);
    return MixturePdf(choice, p, glm::normalize(wi_in));
}

std::optional<LightSample> LightSet::Sample(const Choice& choice, const glm::dvec3& p,
                                            double u_choice, glm::dvec2 u) const {
    if (!choice.per_point) return Sample(p, u_choice, u);
    int chosen = -1;
    double cumulative = 0.0;
    for (size_t k = 0; k < entries_.size(); ++k) {
        if (!(choice.probability[k] > 0.0)) continue;
        chosen = static_cast<int>(k);  // the last one if u_choice rounds past the end
        cumulative += choice.probability[k];
        if (u_choice < cumulative) break;
    }
    if (chosen < 0) return std::nullopt;  // no light can reach this point
    return SampleChosen(chosen, choice.probability[chosen], &choice, p, u);
}

bool LightSet::empty() const {
    return select_cdf_.empty() || !(select_cdf_.back() > 0.0);
}

double LightSet::SelectionProbability(int index) const {
    for (const Entry& e : entries_)
        if (e.index == index) return e.select_pdf;
    return 0.0;
}

glm::dvec3 LightSet::EnvironmentRadiance(const glm::dvec3& d) const {
    if (environment_ < 0) return glm::dvec3(0.0);
    const glm::dvec3& scale = entries_[environment_].radiance;
    if (!env_map_) return scale;
    return scale * env_map_->Lookup(EquirectUv(d));
}

glm::dvec3 LightSet::Escaped(const glm::dvec3& d_in) const {
    // Every escaping ray asks, and most scenes' answer needs no direction.
    if (escaped_is_constant_)
        return environment_ >= 0 ? entries_[environment_].radiance : glm::dvec3(0.0);
    const glm::dvec3 d = glm::normalize(d_in);
    glm::dvec3 L = EnvironmentRadiance(d);
    for (const Entry& e : entries_)
        if (e.type == scene::Light::Type::Directional && !e.is_delta &&
            InCone(d, e.to_light, e.one_minus_cos_half_angle))
            L += e.radiance;
    return L;
}

double LightSet::EntryPdf(const Entry& e, const glm::dvec3& p, const glm::dvec3& wi) const {
    switch (e.type) {
        case scene::Light::Type::Sphere: {
            const SphereView view = ViewSphere(e.weight, e.position, e.radius, p, glm::dvec3(0.0));
            if (view.one_minus_cos < 0.0) return UniformSpherePdf();
            if (!InCone(wi, view.axis, view.one_minus_cos)) return 0.0;
            return UniformConePdfOneMinusCos(view.one_minus_cos);
        }
        case scene::Light::Type::Directional:
            if (e.is_delta || !InCone(wi, e.to_light, e.one_minus_cos_half_angle)) return 0.0;
            return UniformConePdfOneMinusCos(e.one_minus_cos_half_angle);
        case scene::Light::Type::Environment: {
            if (!env_map_) return UniformSpherePdf();
            const double sin_theta = std::sqrt(wi.x * wi.x + wi.z * wi.z);
            if (sin_theta == 0.0) return 0.0;
            // (u,v) -> direction has Jacobian |d omega / du dv| = 2 pi^2 sin(theta).
            return env_map_->distribution.Pdf(EquirectUv(wi)) / (2.0 * kPi * kPi * sin_theta);
        }
    }
    return 0.0;
}

double LightSet::Pdf(const glm::dvec3& p, const glm::dvec3& wi_in) const {
    const glm::dvec3 wi = glm::normalize(wi_in);
    double pdf = 0.0;
    for (const Entry& e : entries_)
        if (e.select_pdf > 0.0) pdf += e.select_pdf * EntryPdf(e, p, wi);
    return pdf;
}

std::optional<LightSample> LightSet::Sample(const glm::dvec3& p, double u_choice,
                                            glm::dvec2 u) const {
    if (empty()) return std::nullopt;
    int k = static_cast<int>(std::upper_bound(select_cdf_.begin(), select_cdf_.end(), u_choice) -
                             select_cdf_.begin()) -
            1;
    k = std::clamp(k, 0, static_cast<int>(entries_.size()) - 1);
    while (k > 0 && entries_[k].select_pdf == 0.0) --k;  // only when u_choice rounds past the end
    return SampleChosen(k, entries_[k].select_pdf, nullptr, p, u);
}

// Samples entry k, chosen with `probability`; the pdf is the mixture of
// `choice` (nullptr: the static choice, Pdf(p, wi)).
std::optional<LightSample> LightSet::SampleChosen(int k, double probability, const Choice* choice,
                                                  const glm::dvec3& p, glm::dvec2 u) const {
    const Entry& e = entries_[k];

    glm::dvec3 wi;
    switch (e.type) {
        case scene::Light::Type::Sphere: {
            // The cone the choice saw from p, or (power-only choice) seen now.
            const SphereView view =
                choice ? SphereView{0.0, choice->cone_axis[k], choice->cone_one_minus_cos[k]}
                       : ViewSphere(e.weight, e.position, e.radius, p, glm::dvec3(0.0));
            wi = view.one_minus_cos < 0.0
                     ? SampleUniformSphere(u)  // inside: every direction sees the sphere
                     : Frame::FromZ(view.axis).FromLocal(
                           SampleUniformConeOneMinusCos(u, view.one_minus_cos));
            break;
        }
        case scene::Light::Type::Directional:
            if (e.is_delta) {
                // A sphere light in front of the sun shades it.
                if (IntersectSpheres(p, e.to_light, kInfinity)) return std::nullopt;
                return LightSample{e.to_light, kInfinity, e.radiance, probability, true};
            }
            wi = Frame::FromZ(e.to_light)
                     .FromLocal(SampleUniformConeOneMinusCos(u, e.one_minus_cos_half_angle));
            break;
        case scene::Light::Type::Environment:
            if (env_map_) {
                double pdf_uv = 0.0;
                glm::dvec2 uv = env_map_->distribution.Sample(u, &pdf_uv);
                if (!(pdf_uv > 0.0)) return std::nullopt;
                wi = EquirectDirection(uv);
            } else {
                wi = SampleUniformSphere(u);
            }
            break;
    }
    wi = glm::normalize(wi);

    LightSample s{wi, kInfinity, glm::dvec3(0.0), 0.0, false};
    if (auto hit = IntersectSpheres(p, wi, kInfinity)) {
        s.distance = hit->distance;
        s.radiance = hit->radiance;
    } else {
        s.radiance = Escaped(wi);
    }
    s.pdf = choice ? MixturePdf(*choice, p, wi) : Pdf(p, wi);
    if (!(s.pdf > 0.0) || (s.radiance.x <= 0.0 && s.radiance.y <= 0.0 && s.radiance.z <= 0.0))
        return std::nullopt;
    return s;
}

std::optional<LightHit> LightSet::IntersectSpheres(const glm::dvec3& o, const glm::dvec3& d,
                                                   double t_max) const {
    std::optional<LightHit> best;
    for (const Sphere& e : spheres_) {
        double limit = best ? best->distance : t_max;
        if (auto t = IntersectSphere(o, d, e.position, e.radius, limit))
            best = LightHit{*t, e.radiance, e.index};
    }
    return best;
}

}  // namespace smear::render
