#pragma once
// Speed profiles v(t): how far along the path (as a fraction of its length)
// the object is at each fraction of the keyed time span. Every profile maps
// 0 to 0 and 1 to 1, so the object covers the whole path in the keyed time.

#include <vector>

#include <glm/glm.hpp>

namespace smear::anim {

enum class SpeedKind {
    Constant,   // s = tau
    EaseIn,     // sine ease-in: s = 1 - cos(pi tau / 2)
    EaseOut,    // sine ease-out: s = sin(pi tau / 2)
    EaseInOut,  // sine ease-in-out: s = (1 - cos(pi tau)) / 2
    Trapezoid,  // constant acceleration, cruise, constant deceleration
    Table,      // piecewise-linear relative speed (tau, v) given by the user
};

struct SpeedProfile {
    SpeedKind kind = SpeedKind::Constant;
    double accelerate_fraction = 0.25;  // Trapezoid: share of the time spent speeding up
    double decelerate_fraction = 0.25;  // Trapezoid: share spent slowing down
    // Table: points (tau, relative speed), tau strictly increasing from 0 to 1,
    // speeds >= 0 and not all zero. Integrated and normalised to distance 1.
    std::vector<glm::dvec2> table;
};

// Throws AnimError on fractions outside [0,1] or summing over 1, bad tables.
void ValidateSpeedProfile(const SpeedProfile& profile);

// Distance fraction s(tau) in [0,1] for a time fraction tau in [0,1].
double DistanceFraction(const SpeedProfile& profile, double tau);
// ds/dtau at tau (the normalised speed; its mean over [0,1] is 1).
double SpeedFraction(const SpeedProfile& profile, double tau);

}  // namespace smear::anim
