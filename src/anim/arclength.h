#pragma once
// Arc-length reparametrisation of a PathCurve: s(U) by adaptive Gauss-Legendre
// quadrature per segment, U(s) by Newton's method safeguarded with bisection
// where |P'| is near zero (Guenter & Parent 1990; Eberly).

#include <vector>

#include "anim/curve.h"

namespace smear::anim {

class ArcLength {
public:
    // relative_tolerance bounds the error of s relative to the path length.
    explicit ArcLength(const PathCurve& curve, double relative_tolerance = 1e-12);

    double TotalLength() const { return cumulative_.back(); }
    double LengthAt(double U) const;     // s(U), U clamped to the curve's range
    double ParameterAt(double s) const;  // U(s), s clamped to [0, TotalLength()]

    // The curve must outlive the ArcLength (it is held by pointer).
    const PathCurve& curve() const { return *curve_; }

private:
    const PathCurve* curve_;
    double tolerance_;
    std::vector<double> cumulative_;  // s at the start of each segment, then the total
    double SegmentLength(int segment, double u0, double u1) const;

    // Each segment is split into kCells equal cells in u. The table of s at the
    // cell boundaries (adaptive quadrature) and |P'| there lets ParameterAt
    // start Newton within a cell from a monotone cubic guess; the partial
    // integral over [cell start, u] is then one fixed Gauss rule where that
    // rule was verified against the adaptive one on the cell at construction.
    static constexpr int kCells = 32;
    struct DerivativePolynomial {
        glm::dvec3 c0, c1, c2;  // P'(u) = c0 + c1 u + c2 u² within a segment
        // Interior local minima of |P'| (at most two for a cubic), where a cusp
        // would put a kink in the integrand: quadrature splits there.
        double speed_minima[2] = {0.0, 0.0};
        int speed_minimum_count = 0;
    };
    std::vector<DerivativePolynomial> derivatives_;
    std::vector<double> cell_start_length_;  // per segment kCells + 1 values, from segment start
    std::vector<double> cell_start_speed_;   // |P'| at the same kCells + 1 points
    std::vector<unsigned char> cell_fixed_rule_ok_;  // per segment kCells flags
    double absolute_tolerance_per_u_ = 0.0;          // error budget per unit of U

    double Speed(int segment, double u) const;
    double AdaptiveLength(int segment, double u0, double u1, double whole, double tolerance,
                          int depth) const;
    double CellPartialLength(int segment, int cell, double u) const;
};

}  // namespace smear::anim
