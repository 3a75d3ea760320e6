#pragma once
// Chi-square goodness-of-fit machinery shared by the render sampling tests
// (pbrt-v4's src/pbrt/bsdfs_test.cpp procedure): histogram samples, integrate the
// claimed pdf over every bin for the expected counts, pool sparse bins, and
// compare the chi-square statistic's p-value against a Sidak-corrected level.
// Test-only: included by *_test.cpp, never by the library.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace smear::render::testing {

inline constexpr double kTestPi = 3.14159265358979323846;

// Uniform double in [0,1) from 53 random bits: std::uniform_real_distribution
// may round up to 1.0 in libstdc++.
inline double Uniform(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1p-53;
}

// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes 6.2: series
// below a + 1, Lentz continued fraction above), accurate to ~1e-14.
inline double RegularizedGammaQ(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1.0) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(log_prefactor);
    }
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-15) break;
    }
    return std::exp(log_prefactor) * h;
}

// P(X >= chi2) for X chi-square distributed with dof degrees of freedom.
inline double ChiSquarePValue(double chi2, int dof) {
    return RegularizedGammaQ(0.5 * dof, 0.5 * chi2);
}

// Per-test level so that `tests` independent tests together reject a correct
// sampler with probability `alpha` (Sidak correction).
inline double SidakLevel(double alpha, int tests) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / tests);
}

struct ChiSquareResult {
    bool passed = false;
    double chi2 = 0.0;
    int dof = 0;
    double p_value = 0.0;
    std::string message;
};

// observed/expected: counts per bin (expected may be fractional). Bins with an
// expected count below min_expected are pooled (smallest first) into one bin,
// because the chi-square approximation to the multinomial needs roughly >= 5
// expected counts per bin. A bin with expected 0 but more than 1e-5 of all
// samples fails outright (the sampler reaches where the pdf says it cannot).
inline ChiSquareResult ChiSquareTest(const std::vector<double>& observed,
                                     const std::vector<double>& expected, double sample_count,
                                     double level, double min_expected = 5.0) {
    std::vector<size_t> order(observed.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    ChiSquareResult r;
    double pooled_obs = 0.0, pooled_exp = 0.0;
    for (size_t idx : order) {
        double o = observed[idx], e = expected[idx];
        if (e <= 0.0) {
            if (o > sample_count * 1e-5) {
                std::ostringstream s;
                s << "bin " << idx << " has " << o << " samples but expected count " << e;
                r.message = s.str();
                return r;
            }
            pooled_obs += o;
        } else if (e < min_expected || (pooled_exp > 0.0 && pooled_exp < min_expected)) {
            pooled_obs += o;
            pooled_exp += e;
        } else {
            r.chi2 += (o - e) * (o - e) / e;
            ++r.dof;
        }
    }
    if (pooled_exp > 0.0) {
        r.chi2 += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        ++r.dof;
    }
    r.dof -= 1;  // the counts are constrained to sum to sample_count
    if (r.dof < 1) {
        r.message = "fewer than 2 bins with enough expected samples";
        return r;
    }
    r.p_value = ChiSquarePValue(r.chi2, r.dof);
    r.passed = r.p_value >= level;
    std::ostringstream s;
    s << "chi2 = " << r.chi2 << " with " << r.dof << " dof, p = " << r.p_value
      << ", level = " << level;
    r.message = s.str();
    return r;
}

// Composite Simpson's rule on [x0,x1] x [y0,y1] with n (even) intervals per axis.
// Exact for cubics; the pdfs integrated here are smooth inside every bin.
inline double IntegrateSimpson2D(const std::function<double(double, double)>& f, double x0,
                                 double x1, double y0, double y1, int n = 16) {
    auto weight = [n](int i) { return (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0); };
    const double hx = (x1 - x0) / n, hy = (y1 - y0) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) sum += weight(i) * weight(j) * f(x0 + i * hx, y0 + j * hy);
    return sum * hx * hy / 9.0;
}

inline double IntegrateSimpson1D(const std::function<double(double)>& f, double x0, double x1,
                                 int n = 16) {
    const double h = (x1 - x0) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i)
        sum += ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f(x0 + i * h);
    return sum * h / 3.0;
}

inline glm::dvec3 SphericalToDirection(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Chi-square test of a direction sampler against its pdf, binned on a
// (theta, phi) grid over theta in [0, theta_max] (the sampler's support: keeps
// pdf discontinuities such as a cone's rim on bin edges) about +z. Samples that
// fail (nullopt) or fall outside theta_max go to one extra bin whose expected
// count is whatever probability the pdf leaves outside the grid.
struct SphericalChiSquareSetup {
    int theta_bins = 10;
    int phi_bins = 20;
    double theta_max = kTestPi;
    int samples = 1000000;
    double level = 0.01;
};

// Observed counts: theta_bins x phi_bins (row-major in theta), then the extra bin.
inline std::vector<double> SphericalHistogram(
    const std::function<std::optional<glm::dvec3>(std::mt19937_64&)>& sample,
    const SphericalChiSquareSetup& setup, uint64_t seed) {
    std::mt19937_64 rng(seed);
    const int nt = setup.theta_bins, np = setup.phi_bins;
    std::vector<double> observed(nt * np + 1, 0.0);
    for (int s = 0; s < setup.samples; ++s) {
        std::optional<glm::dvec3> w = sample(rng);
        if (!w) {
            observed[nt * np] += 1.0;
            continue;
        }
        glm::dvec3 d = glm::normalize(*w);
        double theta = std::acos(std::clamp(d.z, -1.0, 1.0));
        double phi = std::atan2(d.y, d.x);
        if (phi < 0.0) phi += 2.0 * kTestPi;
        if (theta > setup.theta_max) {
            observed[nt * np] += 1.0;
            continue;
        }
        int ti = std::min(static_cast<int>(theta / setup.theta_max * nt), nt - 1);
        int pi = std::min(static_cast<int>(phi / (2.0 * kTestPi) * np), np - 1);
        observed[ti * np + pi] += 1.0;
    }
    return observed;
}

// Expected counts: the pdf integrated over each bin (Simpson, with the sin(theta)
// solid-angle Jacobian), then what is left of the probability for the extra bin.
inline std::vector<double> SphericalExpected(const std::function<double(const glm::dvec3&)>& pdf,
                                             const SphericalChiSquareSetup& setup) {
    const int nt = setup.theta_bins, np = setup.phi_bins;
    std::vector<double> expected(nt * np + 1, 0.0);
    double total_expected = 0.0;
    for (int ti = 0; ti < nt; ++ti)
        for (int pi = 0; pi < np; ++pi) {
            double t0 = setup.theta_max * ti / nt, t1 = setup.theta_max * (ti + 1) / nt;
            double p0 = 2.0 * kTestPi * pi / np, p1 = 2.0 * kTestPi * (pi + 1) / np;
            double e = IntegrateSimpson2D(
                [&](double t, double p) { return pdf(SphericalToDirection(t, p)) * std::sin(t); },
                t0, t1, p0, p1);
            expected[ti * np + pi] = e * setup.samples;
            total_expected += e * setup.samples;
        }
    expected[nt * np] = std::max(0.0, setup.samples - total_expected);
    // Simpson's error on these smooth pdfs is ~1e-8 of the total, which would
    // otherwise show up here as probability the pdf assigns outside the grid.
    if (expected[nt * np] < 1e-6 * setup.samples) expected[nt * np] = 0.0;
    return expected;
}

inline ChiSquareResult SphericalChiSquare(
    const std::function<std::optional<glm::dvec3>(std::mt19937_64&)>& sample,
    const std::function<double(const glm::dvec3&)>& pdf, const SphericalChiSquareSetup& setup,
    uint64_t seed) {
    return ChiSquareTest(SphericalHistogram(sample, setup, seed), SphericalExpected(pdf, setup),
                         setup.samples, setup.level);
}

}  // namespace smear::render::testing
