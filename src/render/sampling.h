#pragma once
// Sample generation and the small geometric sampling routines every other part
// of the renderer builds on.

#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

namespace smear::render {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 0.31830988618379067154;
inline constexpr double kInv4Pi = 0.07957747154594766788;
// The largest double below 1: every sample value is clamped to it so that
// u * n never reaches n.
inline constexpr double kOneMinusEpsilon = 0x1.fffffffffffffp-1;

// 64-bit finaliser (murmur3 / splitmix64 style): full avalanche, so seeds that
// differ in one bit give unrelated streams.
uint64_t MixBits(uint64_t v);
// Order-sensitive combination of several values into one hash.
uint64_t HashCombine(uint64_t h, uint64_t v);

// Deterministic sampler: every value depends only on (seed, frame, pixel x, pixel y,
// sample index, dimension) — never on thread, tile order or call history outside the pixel sample.
//
// Dimensions [0, kLowDiscrepancyDimensions) are low discrepancy: a Get2D uses the
// first two dimensions of Sobol' (a (0,2)-sequence in base 2), a Get1D its first
// dimension (van der Corput), each Owen scrambled (FastOwenScramble: the
// Laine-Karras hash, ~10 instructions instead of OwenScramble's 31 hashes) with
// a seed hashed from (seed, frame, pixel, dimension), and with the sample index put
// through a random permutation of [0, spp) from the same hash so different
// dimensions are decorrelated (pbrt-v4's PaddedSobolSampler). Guarantees, for
// spp = 2^m and sample indices 0..spp-1 of one pixel:
//   * Get2D at a low-discrepancy dimension: the spp points form a (0,m,2)-net,
//     i.e. every elementary interval [a/2^i,(a+1)/2^i) x [b/2^j,(b+1)/2^j) with
//     i + j = m holds exactly one point (so 256 spp: one per 16x16 stratum);
//   * Get1D at a low-discrepancy dimension: exactly one value in each [k/spp,(k+1)/spp).
//   For any spp, each 1-D interval of length 2^-k <= 1/spp holds floor or ceil
//   of spp * 2^-k values.
// Dimensions >= kLowDiscrepancyDimensions are independent hashed uniforms.
class Sampler {
public:
    // The camera's 3 dimensions and 7 per bounce (integrator.cpp) for 8
    // bounces: deeper paths carry so little of the image that i.i.d. values
    // cost nothing visible there.
    static constexpr int kLowDiscrepancyDimensions = 64;

    Sampler(uint64_t seed, int frame, int samples_per_pixel);
    void StartPixelSample(int x, int y, int sample_index);  // dimension counter -> 0
    double Get1D();                                         // in [0,1)
    glm::dvec2 Get2D();                                     // in [0,1)^2, consumes 2 dimensions
    int dimension() const { return dimension_; }
    // Continues the current pixel sample at `dimension` (a caller that drew
    // the first dimensions earlier): the values are those the sample has there.
    void SkipToDimension(int dimension) { dimension_ = dimension; }
    int samples_per_pixel() const { return samples_per_pixel_; }

private:
    uint64_t DimensionHash(int dimension);
    uint32_t PermutedIndex(uint64_t hash) const;
    double HashedUniform(int dimension);

    uint64_t frame_seed_ = 0;  // hash of (seed, frame)
    int samples_per_pixel_ = 1;
    uint32_t permutation_mask_ = 0;  // of [0, samples_per_pixel_), for PermutedIndex
    uint64_t pixel_hash_ = 0;        // hash of (seed, frame, x, y)
    int sample_index_ = 0;
    int dimension_ = 0;
    // Caches of values that depend on the pixel (or the pixel sample) only, so
    // a pixel's spp samples hash them once: they never change the values.
    int pixel_x_ = 0, pixel_y_ = 0;
    bool pixel_valid_ = false;
    uint64_t dimension_hash_valid_ = 0;  // bit d: dimension_hash_[d] is current
    uint64_t dimension_hash_[kLowDiscrepancyDimensions] = {};
    uint32_t second_axis_seed_[kLowDiscrepancyDimensions] = {};  // Get2D's y scramble seed
    bool sample_hash_valid_ = false;
    uint64_t sample_hash_ = 0;  // hash of (pixel, hashed-domain tag, sample index)
};
// Fixed dimension order used by the integrator per camera sample:
//   0-1 pixel position (Get2D), 2 time (Get1D), then per bounce: light choice (1D),
//   light position (2D), BSDF lobe/choice (1D), BSDF direction (2D), russian roulette (1D).

// The building blocks of Sampler, exposed for tests and benchmarks.
// Sobol' dimension 0 (van der Corput) and 1 of index `i`, as 32-bit fixed point.
uint32_t SobolSample32(uint32_t i, int dimension);
// Nested uniform scrambling (Owen 1995) of a 32-bit fixed-point value: bit b is
// flipped by a hash of `seed` and all more significant bits.
uint32_t OwenScramble(uint32_t v, uint32_t seed);
// The Laine-Karras construction with Vegdahl's constants (as pbrt-v4's
// FastOwenScrambler): on the bit-reversed value, additions and multiplications
// only carry towards more significant bits, so output bit b depends on input
// bit b and the bits above it only: a nested scramble that keeps every net
// property of the input, at ~10 instructions. What the Sampler uses.
uint32_t FastOwenScramble(uint32_t v, uint32_t seed);
// Element i of a pseudo-random permutation of [0, n) selected by `seed` (Kensler 2013).
uint32_t PermutationElement(uint32_t i, uint32_t n, uint32_t seed);

struct Frame {  // orthonormal basis with z = the given normal
    glm::dvec3 x, y, z;
    static Frame FromZ(const glm::dvec3& n);  // n must be unit length
    glm::dvec3 ToLocal(const glm::dvec3& v) const;
    glm::dvec3 FromLocal(const glm::dvec3& v) const;
};
// (cos 2 pi u, sin 2 pi u) for u in [0, 1], within 1e-15 of the exact
// values, and exact at the quarter turns; faster than libm's sincos.
glm::dvec2 CosSin2Pi(double u);
glm::dvec3 SampleCosineHemisphere(glm::dvec2 u);  // local, z up; pdf = cos/pi
double CosineHemispherePdf(double cos_theta);
glm::dvec3 SampleUniformSphere(glm::dvec2 u);
inline constexpr double UniformSpherePdf() {
    return kInv4Pi;
}
glm::dvec3 SampleUniformCone(glm::dvec2 u, double cos_theta_max);  // about +z
double UniformConePdf(double cos_theta_max);
// Same cone given 1 - cos(theta_max) directly: for the tiny cones of distant
// sphere lights, 1 - cos suffers cancellation while sin^2/(1+cos) does not.
glm::dvec3 SampleUniformConeOneMinusCos(glm::dvec2 u, double one_minus_cos_theta_max);
double UniformConePdfOneMinusCos(double one_minus_cos_theta_max);
double PowerHeuristic(double pdf_a, double pdf_b);  // beta = 2

// Piecewise-constant density on [0,1) with n equal cells (pbrt's PiecewiseConstant1D).
// Weights must be finite and >= 0; an all-zero function samples uniformly.
class PiecewiseConstant1D {
public:
    PiecewiseConstant1D() = default;
    explicit PiecewiseConstant1D(std::span<const double> weights);
    // x in [0,1), pdf of x, and the cell it fell in.
    double Sample(double u, double* pdf, int* cell) const;
    double Pdf(double x) const;
    double Integral() const { return integral_; }  // mean of the weights
    int size() const { return static_cast<int>(func_.size()); }

private:
    std::vector<double> func_;
    std::vector<double> cdf_;  // size n + 1
    double integral_ = 0.0;
};

// Piecewise-constant density on [0,1)^2 over an nu x nv grid (row-major, v rows).
class PiecewiseConstant2D {
public:
    PiecewiseConstant2D() = default;
    PiecewiseConstant2D(std::span<const double> weights, int nu, int nv);
    glm::dvec2 Sample(glm::dvec2 u, double* pdf) const;
    double Pdf(glm::dvec2 p) const;
    double Integral() const { return marginal_.Integral(); }

private:
    std::vector<PiecewiseConstant1D> conditional_;  // one per row v
    PiecewiseConstant1D marginal_;
};

}  // namespace smear::render
