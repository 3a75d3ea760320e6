#include "anim/arclength.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace smear::anim {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Depth 50 halves a unit segment to 1e-15, below which rounding dominates.
constexpr int kMaxDepth = 50;

// Gauss-Legendre nodes and weights on [-1, 1], computed once by Newton's method
// on the Legendre polynomial to full double precision (no typed-in digits).
template <int N>
struct GaussLegendreRule {
    std::array<double, N> nodes{};
    std::array<double, N> weights{};
    GaussLegendreRule() {
        const double pi = std::acos(-1.0);
        for (int i = 0; i < N; ++i) {
            double x = std::cos(pi * (i + 0.75) / (N + 0.5));
            double derivative = 1.0;
            for (int iteration = 0; iteration < 100; ++iteration) {
                double p_previous = 1.0, p = x;
                for (int k = 2; k <= N; ++k) {
                    const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_previous) / k;
                    p_previous = p;
                    p = p_next;
                }
                derivative = N * (x * p - p_previous) / (x * x - 1.0);
                const double step = p / derivative;
                x -= step;
                if (std::abs(step) <= 1e-17) break;
            }
            nodes[i] = x;
            weights[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
        }
    }
};

// Seven points integrate polynomials of degree 13 exactly; |P'| is the root
// of a quartic, smooth wherever P' != 0, so on a 1/32 cell the rule is at
// rounding level for all but near-cusp cells (which the verification catches).
const GaussLegendreRule<7> kGauss7;
// For the last Newton corrections, over steps of at most 1/1024 of a cell:
// its error there is ~(1/1024)^6 of its error over the cell.
const GaussLegendreRule<3> kGauss3;

template <int N, typename SpeedFn>
double Integrate(const GaussLegendreRule<N>& rule, const SpeedFn& speed, double u0, double u1) {
    const double half = 0.5 * (u1 - u0), middle = 0.5 * (u0 + u1);
    double sum = 0.0;
    for (int i = 0; i < N; ++i) sum += rule.weights[i] * speed(middle + half * rule.nodes[i]);
    return half * sum;
}

template <typename SpeedFn>
double FixedRule(const SpeedFn& speed, double u0, double u1) {
    return Integrate(kGauss7, speed, u0, u1);
}

constexpr double kCellWidth = 1.0 / 32;  // 1 / kCells, exact as a power of two

}  // namespace

inline double ArcLength::Speed(int segment, double u) const {
    const DerivativePolynomial& d = derivatives_[segment];
    const glm::dvec3 v = d.c0 + u * (d.c1 + u * d.c2);
    return std::sqrt(glm::dot(v, v));
}

// Recursive halving: accept the halves when they agree with the whole to this
// interval's share of the budget. The halves' sum is far more accurate than
// the difference suggests, so the estimate is conservative. The budget never
// drops below rounding of the value itself, which would recurse forever.
double ArcLength::AdaptiveLength(int segment, double u0, double u1, double whole, double tolerance,
                                 int depth) const {
    const auto speed = [this, segment](double u) { return Speed(segment, u); };
    const double middle = 0.5 * (u0 + u1);
    const double left = FixedRule(speed, u0, middle);
    const double right = FixedRule(speed, middle, u1);
    const double halves = left + right;
    // An overflowed integrand (|P'|² beyond double range) never meets a
    // tolerance: halving it would recurse 2^kMaxDepth times. The caller
    // (Track) rejects the non-finite length.
    if (!std::isfinite(halves)) return halves;
    const double floor = 16.0 * kEpsilon * std::abs(halves);
    if (depth >= kMaxDepth || std::abs(halves - whole) <= std::max(tolerance, floor)) return halves;
    return AdaptiveLength(segment, u0, middle, left, 0.5 * tolerance, depth + 1) +
           AdaptiveLength(segment, middle, u1, right, 0.5 * tolerance, depth + 1);
}

// Splits [u0, u1] at the segment's speed minima so that a cusp (|P'| = 0, a
// kink in |P'|) only ever sits at an end of an integration interval, where
// each side is smooth and the error estimate of the halving is reliable.
double ArcLength::SegmentLength(int segment, double u0, double u1) const {
    if (u1 <= u0) return 0.0;
    const auto speed = [this, segment](double u) { return Speed(segment, u); };
    const DerivativePolynomial& d = derivatives_[segment];
    double total = 0.0, start = u0;
    const auto add_piece = [&](double end) {
        total += AdaptiveLength(segment, start, end, FixedRule(speed, start, end),
                                absolute_tolerance_per_u_ * (end - start), 0);
        start = end;
    };
    for (int k = 0; k < d.speed_minimum_count; ++k)
        if (d.speed_minima[k] > start && d.speed_minima[k] < u1) add_piece(d.speed_minima[k]);
    add_piece(u1);
    return total;
}

namespace {

// Interior minima of |P'|² on (0, 1): sign changes from - to + of
// g(u) = P'(u) . P''(u), a cubic, bracketed on a grid and bisected. The grid
// step (1/64) can only miss a pair of minima closer together than that,
// which needs a maximum between them shallower than the cubic allows here.
int FindSpeedMinima(const glm::dvec3& c0, const glm::dvec3& c1, const glm::dvec3& c2,
                    double* minima) {
    const auto g = [&](double u) { return glm::dot(c0 + u * (c1 + u * c2), c1 + 2.0 * u * c2); };
    constexpr int kGrid = 64;
    int count = 0;
    double previous = g(0.0);
    for (int k = 1; k <= kGrid && count < 2; ++k) {
        double lo = (k - 1.0) / kGrid, hi = static_cast<double>(k) / kGrid;
        const double value = g(hi);
        if (previous < 0.0 && value >= 0.0 && hi < 1.0) {
            for (int iteration = 0; iteration < 60; ++iteration) {
                const double middle = 0.5 * (lo + hi);
                (g(middle) < 0.0 ? lo : hi) = middle;
            }
            minima[count++] = 0.5 * (lo + hi);
        }
        previous = value;
    }
    return count;
}

}  // namespace

ArcLength::ArcLength(const PathCurve& curve, double relative_tolerance)
    : curve_(&curve), tolerance_(relative_tolerance) {
    static_assert(kCells == 32, "kCellWidth assumes 32 cells");
    const int segments = curve.SegmentCount();
    derivatives_.resize(segments);
    for (int i = 0; i < segments; ++i) {
        // Power basis of P'(u) from the Hermite form P = p0 + m0 u + c u² + d u³.
        const PathCurve::Segment& s = curve.segment(i);
        const glm::dvec3 c = 3.0 * (s.p1 - s.p0) - 2.0 * s.m0 - s.m1;
        const glm::dvec3 d = 2.0 * (s.p0 - s.p1) + s.m0 + s.m1;
        DerivativePolynomial& polynomial = derivatives_[i];
        polynomial.c0 = s.m0;
        polynomial.c1 = 2.0 * c;
        polynomial.c2 = 3.0 * d;
        polynomial.speed_minimum_count =
            FindSpeedMinima(polynomial.c0, polynomial.c1, polynomial.c2, polynomial.speed_minima);
    }

    // A first pass with the fixed rule per cell estimates the length, which
    // turns the relative tolerance into an absolute budget.
    std::vector<double> fixed(static_cast<std::size_t>(segments) * kCells);
    double estimate = 0.0;
    for (int i = 0; i < segments; ++i) {
        const auto speed = [this, i](double u) { return Speed(i, u); };
        for (int j = 0; j < kCells; ++j) {
            fixed[i * kCells + j] = FixedRule(speed, j * kCellWidth, (j + 1) * kCellWidth);
            estimate += fixed[i * kCells + j];
        }
    }
    absolute_tolerance_per_u_ = relative_tolerance * estimate / std::max(segments, 1);
    // Where |P'| overflows somewhere the estimate is Inf or NaN and so would
    // be every budget: no halving could ever meet it (2^kMaxDepth calls per
    // cell). Nothing is measurable then; take the first estimates and let
    // the non-finite total tell the caller (Track rejects it).
    if (!std::isfinite(absolute_tolerance_per_u_))
        absolute_tolerance_per_u_ = std::numeric_limits<double>::infinity();

    cumulative_.assign(segments + 1, 0.0);
    cell_start_length_.assign(static_cast<std::size_t>(segments) * (kCells + 1), 0.0);
    cell_start_speed_.assign(static_cast<std::size_t>(segments) * (kCells + 1), 0.0);
    cell_fixed_rule_ok_.assign(static_cast<std::size_t>(segments) * kCells, 0);
    const double cell_tolerance = absolute_tolerance_per_u_ * kCellWidth;
    for (int i = 0; i < segments; ++i) {
        const auto speed = [this, i](double u) { return Speed(i, u); };
        double* lengths = &cell_start_length_[static_cast<std::size_t>(i) * (kCells + 1)];
        double* speeds = &cell_start_speed_[static_cast<std::size_t>(i) * (kCells + 1)];
        for (int j = 0; j < kCells; ++j) {
            const double a = j * kCellWidth, b = (j + 1) * kCellWidth;
            const double cell = SegmentLength(i, a, b);
            lengths[j + 1] = lengths[j] + cell;
            speeds[j] = speed(a);
            // The fixed rule is trusted for partial integrals in this cell when
            // it matches the adaptive result on the whole cell and on its first
            // quarter, half and three quarters (twice the budget: both carry error).
            // A speed minimum inside the cell may be a cusp: never trusted.
            bool ok = true;
            for (int k = 0; k < derivatives_[i].speed_minimum_count; ++k)
                if (derivatives_[i].speed_minima[k] > a && derivatives_[i].speed_minima[k] < b)
                    ok = false;
            ok = ok && std::abs(fixed[i * kCells + j] - cell) <=
                           std::max(2.0 * cell_tolerance, 16.0 * kEpsilon * cell);
            for (double fraction : {0.25, 0.5, 0.75}) {
                if (!ok) break;
                const double u = a + fraction * kCellWidth;
                const double reference = SegmentLength(i, a, u);
                ok = std::abs(FixedRule(speed, a, u) - reference) <=
                     std::max(2.0 * cell_tolerance, 16.0 * kEpsilon * reference);
            }
            cell_fixed_rule_ok_[i * kCells + j] = ok ? 1 : 0;
        }
        speeds[kCells] = speed(1.0);
        cumulative_[i + 1] = cumulative_[i] + lengths[kCells];
    }
}

double ArcLength::CellPartialLength(int segment, int cell, double u) const {
    const double a = cell * kCellWidth;
    if (u <= a) return 0.0;
    const std::size_t row = static_cast<std::size_t>(segment) * (kCells + 1) + cell;
    const double cell_length = cell_start_length_[row + 1] - cell_start_length_[row];
    const auto speed = [this, segment](double x) { return Speed(segment, x); };
    double partial = FixedRule(speed, a, u);
    if (!cell_fixed_rule_ok_[static_cast<std::size_t>(segment) * kCells + cell])
        partial = SegmentLength(segment, a, u);
    // Keeps s(U) monotone and continuous across cell boundaries despite rounding.
    return std::clamp(partial, 0.0, cell_length);
}

double ArcLength::LengthAt(double U) const {
    const int segments = curve_->SegmentCount();
    if (segments == 0) return 0.0;
    U = std::clamp(U, 0.0, static_cast<double>(segments));
    const int segment = std::min(static_cast<int>(U), segments - 1);
    const double u = U - segment;
    const int cell = std::min(static_cast<int>(u * kCells), kCells - 1);
    return cumulative_[segment] +
           cell_start_length_[static_cast<std::size_t>(segment) * (kCells + 1) + cell] +
           CellPartialLength(segment, cell, u);
}

double ArcLength::ParameterAt(double s) const {
    const int segments = curve_->SegmentCount();
    if (segments == 0) return 0.0;
    // The ends exactly, whatever the rounding of the cumulative sums.
    if (!(s > 0.0)) return 0.0;
    if (s >= cumulative_.back()) return static_cast<double>(segments);

    // The last segment starting at or before s, then the cell within it.
    const auto segment_starts = cumulative_.begin() + 1;
    const int segment = static_cast<int>(
        std::upper_bound(segment_starts, cumulative_.begin() + segments, s) - segment_starts);
    const double local = s - cumulative_[segment];
    const double* lengths = &cell_start_length_[static_cast<std::size_t>(segment) * (kCells + 1)];
    const double* speeds = &cell_start_speed_[static_cast<std::size_t>(segment) * (kCells + 1)];
    const int cell =
        static_cast<int>(std::upper_bound(lengths + 1, lengths + kCells, local) - (lengths + 1));

    const double lo_u = cell * kCellWidth;
    const double cell_length = lengths[cell + 1] - lengths[cell];
    const double target = std::clamp(local - lengths[cell], 0.0, cell_length);
    if (cell_length <= 0.0 || target <= 0.0) return segment + lo_u;
    if (target >= cell_length) return segment + lo_u + kCellWidth;

    // Start from the cubic Hermite inverse of s(u) on the cell: du/ds = 1/|P'|
    // at both ends, in units of the cell. Slopes clipped to [0, 3] keep the
    // guess monotone (Fritsch-Carlson), which also covers |P'| = 0 at an end.
    const auto end_slope = [&](double speed) {
        return speed > 0.0 ? std::min(cell_length / (kCellWidth * speed), 3.0) : 3.0;
    };
    const double m0 = end_slope(speeds[cell]), m1 = end_slope(speeds[cell + 1]);
    const double t = target / cell_length, t2 = t * t, t3 = t2 * t;
    const double fraction = (t3 - 2.0 * t2 + t) * m0 + (-2.0 * t3 + 3.0 * t2) + (t3 - t2) * m1;

    // Newton on f(u) = s_cell(u) - target, f' = |P'(u)| >= 0, keeping a bracket
    // [lo, hi] around the root and bisecting when a step leaves it or |P'| = 0.
    const bool smooth_cell = cell_fixed_rule_ok_[static_cast<std::size_t>(segment) * kCells + cell];
    const auto speed_at = [this, segment](double x) { return Speed(segment, x); };
    double lo = lo_u, hi = lo_u + kCellWidth;
    double u = std::clamp(lo_u + kCellWidth * fraction, lo, hi);
    double partial = CellPartialLength(segment, cell, u);
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double f = partial - target;
        if (f == 0.0) break;
        (f > 0.0 ? hi : lo) = u;
        const double speed = Speed(segment, u);
        const double step = speed > 0.0 ? f / speed : std::numeric_limits<double>::infinity();
        // Quadratic convergence: after a Newton step of 1e-9 the error is of
        // order (|P''| / |P'|) 1e-18, i.e. at rounding level in U.
        if (std::abs(step) <= 1e-9) {
            u = std::clamp(u - step, lo, hi);
            break;
        }
        const double next = u - step;
        if (next > lo && next < hi) {
            // A short Newton step on a verified cell extends the integral
            // from u instead of redoing it from the cell start.
            partial = smooth_cell && std::abs(step) <= kCellWidth / 1024
                          ? partial + Integrate(kGauss3, speed_at, u, next)
                          : CellPartialLength(segment, cell, next);
            u = next;
        } else {
            u = 0.5 * (lo + hi);
            partial = CellPartialLength(segment, cell, u);
        }
        if (hi - lo <= 4.0 * kEpsilon) break;
    }
    return segment + u;
}

}  // namespace smear::anim
