#include "render/sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smear::render {

uint64_t MixBits(uint64_t v) {
    v ^= v >> 33;
    v *= 0xff51afd7ed558ccdULL;
    v ^= v >> 33;
    v *= 0xc4ceb9fe1a85ec53ULL;
    v ^= v >> 33;
    return v;
}

uint64_t HashCombine(uint64_t h, uint64_t v) {
    // MixBits(v) first so that small consecutive inputs (pixel coordinates,
    // dimensions) are spread before they meet h; the golden-ratio constant keeps
    // HashCombine(0, 0) away from MixBits' fixed point at 0.
    return MixBits(h ^ (MixBits(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
}

namespace {

inline uint32_t ReverseBits32(uint32_t v) {
    v = __builtin_bswap32(v);
    v = ((v & 0x0f0f0f0fu) << 4) | ((v >> 4) & 0x0f0f0f0fu);
    v = ((v & 0x33333333u) << 2) | ((v >> 2) & 0x33333333u);
    v = ((v & 0x55555555u) << 1) | ((v >> 1) & 0x55555555u);
    return v;
}

// The Laine-Karras hash on a bit-reversed value (see FastOwenScramble).
inline uint32_t LaineKarrasPermutation(uint32_t v, uint32_t seed) {
    v ^= v * 0x3d20adeau;
    v += seed;
    v *= (seed >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return v;
}

// Generator matrix columns of Sobol' dimension 1 (primitive polynomial x + 1,
// m_j = 1): column j+1 = column j XOR (column j >> 1), i.e. Pascal's triangle mod 2.
constexpr std::array<uint32_t, 32> MakeSobolDimension1() {
    std::array<uint32_t, 32> c{};
    c[0] = 0x80000000u;
    for (int j = 1; j < 32; ++j) c[j] = c[j - 1] ^ (c[j - 1] >> 1);
    return c;
}
constexpr std::array<uint32_t, 32> kSobolDimension1 = MakeSobolDimension1();
static_assert(kSobolDimension1[1] == 0xc0000000u && kSobolDimension1[2] == 0xa0000000u &&
              kSobolDimension1[3] == 0xf0000000u && kSobolDimension1[4] == 0x88000000u);

// The same columns bit-reversed: the scrambler works on reversed values, so
// building the point reversed saves a reversal per value.
constexpr std::array<uint32_t, 32> MakeSobolDimension1Reversed() {
    std::array<uint32_t, 32> c{};
    for (int j = 0; j < 32; ++j) {
        uint32_t r = 0;
        for (int b = 0; b < 32; ++b)
            if (kSobolDimension1[j] & (1u << b)) r |= 1u << (31 - b);
        c[j] = r;
    }
    return c;
}
constexpr std::array<uint32_t, 32> kSobolDimension1Reversed = MakeSobolDimension1Reversed();

// Sobol' dimension 1 of index i, bit-reversed.
inline uint32_t SobolDimension1Reversed(uint32_t i) {
    uint32_t v = 0;
    // Branch-free: the index bits are as good as random to a branch predictor.
    for (int j = 0; i != 0; ++j, i >>= 1) v ^= kSobolDimension1Reversed[j] & (0u - (i & 1u));
    return v;
}

// 32-bit fixed point to [0,1): exact in double, so never rounds up to 1.
double FixedToUnit(uint32_t v) {
    return static_cast<double>(v) * 0x1p-32;
}

// Domain tags keep the hash streams of the different uses apart.
constexpr uint64_t kTagFrame = 0x736d6561722d6672ULL;
constexpr uint64_t kTagHashed = 0x6861736865642d64ULL;
constexpr uint64_t kTagSecondAxis = 0x7365636f6e642d79ULL;

}  // namespace

uint32_t SobolSample32(uint32_t i, int dimension) {
    if (dimension == 0) return ReverseBits32(i);
    if (dimension != 1) throw std::invalid_argument("SobolSample32: only dimensions 0 and 1");
    uint32_t v = 0;
    for (int j = 0; i != 0; ++j, i >>= 1)
        if (i & 1u) v ^= kSobolDimension1[j];
    return v;
}

uint32_t OwenScramble(uint32_t v, uint32_t seed) {
    // Most significant bit first: each bit's flip depends on every bit above it
    // (already scrambled, which is still a bijection of the prefix), so the map
    // is a random nested permutation of the elementary intervals and keeps the
    // net properties of the input.
    if (seed & 1u) v ^= 1u << 31;
    for (int b = 1; b < 32; ++b) {
        uint32_t mask = ~0u << (32 - b);
        if (static_cast<uint32_t>(MixBits((v & mask) ^ seed)) & (1u << b)) v ^= 1u << (31 - b);
    }
    return v;
}

uint32_t FastOwenScramble(uint32_t v, uint32_t seed) {
    return ReverseBits32(LaineKarrasPermutation(ReverseBits32(v), seed));
}

namespace {
// PermutationElement's body, inlined into the sampler's hot path.
// The smallest 2^k - 1 >= n - 1: the domain Permute's hash is a bijection on.
constexpr uint32_t PermutationMask(uint32_t n) {
    uint32_t w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    return w;
}

// w = PermutationMask(n), passed in so the Sampler computes it once.
inline __attribute__((always_inline)) uint32_t Permute(uint32_t i, uint32_t n, uint32_t w,
                                                       uint32_t seed) {
    // Kensler, "Correlated Multi-Jittered Sampling" (2013): a hash that is a
    // bijection on [0, 2^k), cycle-walked until it lands in [0, n).
    do {
        i ^= seed;
        i *= 0xe170893du;
        i ^= seed >> 16;
        i ^= (i & w) >> 4;
        i ^= seed >> 8;
        i *= 0x0929eb3fu;
        i ^= seed >> 23;
        i ^= (i & w) >> 1;
        i *= 1u | seed >> 27;
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5;
    } while (i >= n);
    // n a power of two (the usual spp): the same value without a division.
    return (n & (n - 1)) == 0 ? (i + seed) & (n - 1) : (i + seed) % n;
}
}  // namespace

uint32_t PermutationElement(uint32_t i, uint32_t n, uint32_t seed) {
    return Permute(i, n, PermutationMask(n), seed);
}

Sampler::Sampler(uint64_t seed, int frame, int samples_per_pixel)
    : frame_seed_(HashCombine(HashCombine(kTagFrame, seed),
                              static_cast<uint64_t>(static_cast<int64_t>(frame)))),
      samples_per_pixel_(samples_per_pixel),
      permutation_mask_(PermutationMask(static_cast<uint32_t>(std::max(samples_per_pixel, 1)))) {
    if (samples_per_pixel < 1)
        throw std::invalid_argument("Sampler: samples_per_pixel must be >= 1, got " +
                                    std::to_string(samples_per_pixel));
}

void Sampler::StartPixelSample(int x, int y, int sample_index) {
    if (!pixel_valid_ || x != pixel_x_ || y != pixel_y_) {
        pixel_hash_ =
            HashCombine(HashCombine(frame_seed_, static_cast<uint64_t>(static_cast<int64_t>(x))),
                        static_cast<uint64_t>(static_cast<int64_t>(y)));
        pixel_x_ = x;
        pixel_y_ = y;
        pixel_valid_ = true;
        dimension_hash_valid_ = 0;
    }
    sample_index_ = sample_index;
    sample_hash_valid_ = false;
    dimension_ = 0;
}

uint64_t Sampler::DimensionHash(int dimension) {
    if (dimension >= kLowDiscrepancyDimensions)
        return HashCombine(pixel_hash_, static_cast<uint64_t>(dimension));
    const uint64_t bit = uint64_t{1} << dimension;
    if (!(dimension_hash_valid_ & bit)) {
        const uint64_t h = HashCombine(pixel_hash_, static_cast<uint64_t>(dimension));
        dimension_hash_[dimension] = h;
        second_axis_seed_[dimension] = static_cast<uint32_t>(HashCombine(h, kTagSecondAxis) >> 32);
        dimension_hash_valid_ |= bit;
    }
    return dimension_hash_[dimension];
}

uint32_t Sampler::PermutedIndex(uint64_t hash) const {
    // Indices beyond spp continue the sequence block by block, each block permuted alike.
    uint32_t n = static_cast<uint32_t>(samples_per_pixel_);
    uint32_t i = static_cast<uint32_t>(sample_index_);
    const uint32_t seed = static_cast<uint32_t>(hash);
    if (i < n) return Permute(i, n, permutation_mask_, seed);  // no division
    return (i / n) * n + Permute(i % n, n, permutation_mask_, seed);
}

double Sampler::HashedUniform(int dimension) {
    if (!sample_hash_valid_) {
        sample_hash_ =
            HashCombine(HashCombine(pixel_hash_, kTagHashed), static_cast<uint64_t>(sample_index_));
        sample_hash_valid_ = true;
    }
    uint64_t h = HashCombine(sample_hash_, static_cast<uint64_t>(dimension));
    return static_cast<double>(h >> 11) * 0x1p-53;  // 53 bits: [0, 1 - 2^-53]
}

double Sampler::Get1D() {
    int d = dimension_++;
    if (d >= kLowDiscrepancyDimensions) return HashedUniform(d);
    uint64_t h = DimensionHash(d);
    uint32_t index = PermutedIndex(h);
    // FastOwenScramble(SobolSample32(index, 0)), with the two reversals of the
    // van der Corput point cancelled.
    return FixedToUnit(
        ReverseBits32(LaineKarrasPermutation(index, static_cast<uint32_t>(h >> 32))));
}

glm::dvec2 Sampler::Get2D() {
    int d = dimension_;
    dimension_ += 2;
    if (d + 1 >= kLowDiscrepancyDimensions) return {HashedUniform(d), HashedUniform(d + 1)};
    uint64_t h = DimensionHash(d);
    uint32_t index = PermutedIndex(h);
    const uint32_t seed_y = second_axis_seed_[d];  // cached with h
    // FastOwenScramble of SobolSample32(index, 0) and (index, 1), one reversal each.
    return {
        FixedToUnit(ReverseBits32(LaineKarrasPermutation(index, static_cast<uint32_t>(h >> 32)))),
        FixedToUnit(ReverseBits32(LaineKarrasPermutation(SobolDimension1Reversed(index), seed_y)))};
}

Frame Frame::FromZ(const glm::dvec3& n) {
    // Duff et al. 2017, "Building an Orthonormal Basis, Revisited": no branch
    // on a threshold, so no discontinuity in the tangent across the sphere.
    double sign = std::copysign(1.0, n.z);
    double a = -1.0 / (sign + n.z);
    double b = n.x * n.y * a;
    Frame f;
    f.x = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    f.y = {b, sign + n.y * n.y * a, -n.y};
    f.z = n;
    return f;
}

glm::dvec3 Frame::ToLocal(const glm::dvec3& v) const {
    return {glm::dot(v, x), glm::dot(v, y), glm::dot(v, z)};
}

glm::dvec3 Frame::FromLocal(const glm::dvec3& v) const {
    return v.x * x + v.y * y + v.z * z;
}

namespace {
// cos x and sin x for |x| <= pi/4, by their Taylor series to x^18 and x^17:
// the first omitted terms are below 1e-19, far under the double rounding of
// the sums (~1e-16), and no range reduction is needed. Sampling routines
// call this (through CosSin2Pi) for every direction they make, where libm's
// sincos spends most of its time on reduction for arguments of any size.
inline void SinCosQuarterPi(double x, double* sin_x, double* cos_x) {
    const double x2 = x * x;
    double s = 1.0 / 355687428096000.0;  // 1/17!
    s = s * x2 - 1.0 / 1307674368000.0;
    s = s * x2 + 1.0 / 6227020800.0;
    s = s * x2 - 1.0 / 39916800.0;
    s = s * x2 + 1.0 / 362880.0;
    s = s * x2 - 1.0 / 5040.0;
    s = s * x2 + 1.0 / 120.0;
    s = s * x2 - 1.0 / 6.0;
    *sin_x = x + x * x2 * s;
    double c = 1.0 / 6402373705728000.0;  // 1/18!
    c = c * x2 - 1.0 / 20922789888000.0;
    c = c * x2 + 1.0 / 87178291200.0;
    c = c * x2 - 1.0 / 479001600.0;
    c = c * x2 + 1.0 / 3628800.0;
    c = c * x2 - 1.0 / 40320.0;
    c = c * x2 + 1.0 / 720.0;
    c = c * x2 - 1.0 / 24.0;
    c = c * x2 + 0.5;
    *cos_x = 1.0 - x2 * c;
}
}  // namespace

glm::dvec2 CosSin2Pi(double u) {
    // 2 pi u = quarter * pi/2 + x with |x| <= pi/4. 4u and 4u - quarter are
    // exact in double, so the only rounding is x's own.
    const double four_u = 4.0 * u;
    const double quarter = std::floor(four_u + 0.5);
    double s, c;
    SinCosQuarterPi((four_u - quarter) * (kPi / 2.0), &s, &c);
    switch (static_cast<int64_t>(quarter) & 3) {
        case 0:
            return {c, s};
        case 1:
            return {-s, c};
        case 2:
            return {-c, -s};
        default:
            return {s, -c};
    }
}

namespace {
// Shirley-Chiu concentric map: area preserving, and keeps strata compact, which
// plain (sqrt(u), 2 pi u) would stretch near the centre.
glm::dvec2 SampleConcentricDisk(glm::dvec2 u) {
    glm::dvec2 o = 2.0 * u - 1.0;
    if (o.x == 0.0 && o.y == 0.0) return {0.0, 0.0};
    double s, c;
    if (std::abs(o.x) > std::abs(o.y)) {
        // theta = pi/4 (y/x), within [-pi/4, pi/4].
        SinCosQuarterPi((kPi / 4.0) * (o.y / o.x), &s, &c);
        return o.x * glm::dvec2(c, s);
    }
    // theta = pi/2 - a with a = pi/4 (x/y): cos theta = sin a, sin theta = cos a.
    SinCosQuarterPi((kPi / 4.0) * (o.x / o.y), &s, &c);
    return o.y * glm::dvec2(s, c);
}
}  // namespace

glm::dvec3 SampleCosineHemisphere(glm::dvec2 u) {
    glm::dvec2 d = SampleConcentricDisk(u);
    double z = std::sqrt(std::max(0.0, 1.0 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}

double CosineHemispherePdf(double cos_theta) {
    return std::max(0.0, cos_theta) * kInvPi;
}

glm::dvec3 SampleUniformSphere(glm::dvec2 u) {
    double z = 1.0 - 2.0 * u.x;
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const glm::dvec2 cos_sin = CosSin2Pi(u.y);
    return {r * cos_sin.x, r * cos_sin.y, z};
}

glm::dvec3 SampleUniformConeOneMinusCos(glm::dvec2 u, double one_minus_cos_theta_max) {
    double one_minus_cos = u.x * one_minus_cos_theta_max;
    double cos_theta = 1.0 - one_minus_cos;
    // sin^2 = (1 - cos)(1 + cos), exact for tiny cones where 1 - cos^2 cancels.
    double sin_theta = std::sqrt(std::max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
    const glm::dvec2 cos_sin = CosSin2Pi(u.y);
    return {sin_theta * cos_sin.x, sin_theta * cos_sin.y, cos_theta};
}

glm::dvec3 SampleUniformCone(glm::dvec2 u, double cos_theta_max) {
    return SampleUniformConeOneMinusCos(u, 1.0 - cos_theta_max);
}

double UniformConePdfOneMinusCos(double one_minus_cos_theta_max) {
    return 1.0 / (2.0 * kPi * one_minus_cos_theta_max);
}

double UniformConePdf(double cos_theta_max) {
    return UniformConePdfOneMinusCos(1.0 - cos_theta_max);
}

double PowerHeuristic(double pdf_a, double pdf_b) {
    if (std::isinf(pdf_a)) return 1.0;
    double a2 = pdf_a * pdf_a, b2 = pdf_b * pdf_b;
    if (a2 + b2 == 0.0) return 0.0;
    return a2 / (a2 + b2);
}

PiecewiseConstant1D::PiecewiseConstant1D(std::span<const double> weights)
    : func_(weights.begin(), weights.end()), cdf_(weights.size() + 1) {
    if (func_.empty()) throw std::invalid_argument("PiecewiseConstant1D: no weights");
    for (double w : func_)
        if (!std::isfinite(w) || w < 0.0)
            throw std::invalid_argument("PiecewiseConstant1D: weight " + std::to_string(w) +
                                        " is not finite and >= 0");
    const size_t n = func_.size();
    cdf_[0] = 0.0;
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + func_[i] / static_cast<double>(n);
    integral_ = cdf_[n];
    for (size_t i = 1; i <= n; ++i)
        cdf_[i] =
            integral_ > 0.0 ? cdf_[i] / integral_ : static_cast<double>(i) / static_cast<double>(n);
    cdf_[n] = 1.0;
}

double PiecewiseConstant1D::Sample(double u, double* pdf, int* cell) const {
    const int n = size();
    // The cell o with cdf[o] <= u < cdf[o+1]; it has positive width, so zero-weight cells are never
    // chosen.
    int o = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1;
    o = std::clamp(o, 0, n - 1);
    double width = cdf_[o + 1] - cdf_[o];
    double du = width > 0.0 ? (u - cdf_[o]) / width : 0.0;
    du = std::clamp(du, 0.0, 1.0);
    if (pdf) *pdf = integral_ > 0.0 ? func_[o] / integral_ : 1.0;
    if (cell) *cell = o;
    return std::min((o + du) / n, kOneMinusEpsilon);
}

double PiecewiseConstant1D::Pdf(double x) const {
    if (!(x >= 0.0 && x <= 1.0)) return 0.0;
    const int n = size();
    int o = std::min(static_cast<int>(x * n), n - 1);
    return integral_ > 0.0 ? func_[o] / integral_ : 1.0;
}

PiecewiseConstant2D::PiecewiseConstant2D(std::span<const double> weights, int nu, int nv) {
    if (nu < 1 || nv < 1 || weights.size() != static_cast<size_t>(nu) * static_cast<size_t>(nv))
        throw std::invalid_argument("PiecewiseConstant2D: weights do not match the grid size");
    conditional_.reserve(nv);
    std::vector<double> row_integrals(nv);
    for (int v = 0; v < nv; ++v) {
        conditional_.emplace_back(weights.subspan(static_cast<size_t>(v) * nu, nu));
        row_integrals[v] = conditional_.back().Integral();
    }
    marginal_ = PiecewiseConstant1D(row_integrals);
}

glm::dvec2 PiecewiseConstant2D::Sample(glm::dvec2 u, double* pdf) const {
    double pdf_v = 0.0, pdf_u = 0.0;
    int row = 0;
    double v = marginal_.Sample(u.y, &pdf_v, &row);
    double uu = conditional_[row].Sample(u.x, &pdf_u, nullptr);
    if (pdf) *pdf = pdf_u * pdf_v;
    return {uu, v};
}

double PiecewiseConstant2D::Pdf(glm::dvec2 p) const {
    double pdf_v = marginal_.Pdf(p.y);
    if (pdf_v == 0.0) return 0.0;
    int nv = static_cast<int>(conditional_.size());
    int row = std::min(static_cast<int>(p.y * nv), nv - 1);
    return pdf_v * conditional_[row].Pdf(p.x);
}

}  // namespace smear::render
