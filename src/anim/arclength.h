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

private:
    const PathCurve* curve_;
    double tolerance_;
    std::vector<double> cumulative_;  // s at the start of each segment, then the total
    double SegmentLength(int segment, double u0, double u1) const;
};

}  // namespace smear::anim
