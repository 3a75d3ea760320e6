#include "anim/speed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "anim/error.h"

namespace smear::anim {
namespace {

constexpr double kPi = std::numbers::pi;

SpeedProfile Profile(SpeedKind kind) {
    SpeedProfile p;
    p.kind = kind;
    return p;
}

SpeedProfile TrapezoidProfile(double accelerate, double decelerate) {
    SpeedProfile p;
    p.kind = SpeedKind::Trapezoid;
    p.accelerate_fraction = accelerate;
    p.decelerate_fraction = decelerate;
    return p;
}

SpeedProfile TableProfile(std::vector<glm::dvec2> table) {
    SpeedProfile p;
    p.kind = SpeedKind::Table;
    p.table = std::move(table);
    return p;
}

struct NamedProfile {
    const char* name;
    SpeedProfile profile;
};

std::vector<NamedProfile> AllProfiles() {
    return {
        {"constant", Profile(SpeedKind::Constant)},
        {"ease in", Profile(SpeedKind::EaseIn)},
        {"ease out", Profile(SpeedKind::EaseOut)},
        {"ease in-out", Profile(SpeedKind::EaseInOut)},
        {"trapezoid 0.25/0.25", TrapezoidProfile(0.25, 0.25)},
        {"trapezoid 0.1/0.6", TrapezoidProfile(0.1, 0.6)},
        {"triangle", TrapezoidProfile(0.5, 0.5)},
        {"trapezoid no accel", TrapezoidProfile(0.0, 0.3)},
        {"trapezoid none", TrapezoidProfile(0.0, 0.0)},
        {"table ramp", TableProfile({{0, 0}, {1, 2}})},
        {"table stop-and-go", TableProfile({{0, 1}, {0.3, 3}, {0.5, 0}, {0.6, 0}, {1, 2}})},
    };
}

// Closed forms written out independently of speed.cpp, as a table per tau.
TEST(SpeedProfileTest, MatchesClosedForms) {
    struct Case {
        const char* name;
        SpeedProfile profile;
        double tau;
        double distance;
        double speed;
    };
    const double v = 2.0 / (2.0 - 0.25 - 0.25);  // trapezoid 0.25/0.25 peak: 4/3
    // Ramp v = 2 tau (area 1): s = tau², v = 2 tau. Stop-and-go pieces have
    // areas 0.6, 0.3, 0, 0.4 -> total 1.3.
    const Case cases[] = {
        {"constant", Profile(SpeedKind::Constant), 0.3, 0.3, 1.0},
        {"ease in", Profile(SpeedKind::EaseIn), 0.5, 1.0 - std::cos(kPi / 4),
         kPi / 2 * std::sin(kPi / 4)},
        {"ease in start", Profile(SpeedKind::EaseIn), 0.0, 0.0, 0.0},
        {"ease out", Profile(SpeedKind::EaseOut), 0.25, std::sin(kPi / 8),
         kPi / 2 * std::cos(kPi / 8)},
        {"ease out end", Profile(SpeedKind::EaseOut), 1.0, 1.0, 0.0},
        {"ease in-out middle", Profile(SpeedKind::EaseInOut), 0.5, 0.5, kPi / 2},
        {"ease in-out", Profile(SpeedKind::EaseInOut), 0.2, (1 - std::cos(0.2 * kPi)) / 2,
         kPi / 2 * std::sin(0.2 * kPi)},
        {"trapezoid accelerating", TrapezoidProfile(0.25, 0.25), 0.1, v * 0.01 / 0.5, v * 0.4},
        {"trapezoid end of accel", TrapezoidProfile(0.25, 0.25), 0.25, v * 0.125, v},
        {"trapezoid cruising", TrapezoidProfile(0.25, 0.25), 0.5, 0.5, v},
        {"trapezoid decelerating", TrapezoidProfile(0.25, 0.25), 0.9, 1.0 - v * 0.01 / 0.5,
         v * 0.4},
        {"triangle peak", TrapezoidProfile(0.5, 0.5), 0.5, 0.5, 2.0},
        {"triangle quarter", TrapezoidProfile(0.5, 0.5), 0.25, 0.125, 1.0},
        {"table ramp", TableProfile({{0, 0}, {1, 2}}), 0.5, 0.25, 1.0},
        {"table stop-and-go first piece",
         TableProfile({{0, 1}, {0.3, 3}, {0.5, 0}, {0.6, 0}, {1, 2}}), 0.15,
         (0.15 + 0.5 * (2.0 / 0.3) * 0.15 * 0.15) / 1.3, 2.0 / 1.3},
        {"table stop-and-go at a point",
         TableProfile({{0, 1}, {0.3, 3}, {0.5, 0}, {0.6, 0}, {1, 2}}), 0.3, 0.6 / 1.3, 3.0 / 1.3},
        {"table stop-and-go stopped", TableProfile({{0, 1}, {0.3, 3}, {0.5, 0}, {0.6, 0}, {1, 2}}),
         0.55, 0.9 / 1.3, 0.0},
        {"table stop-and-go last piece",
         TableProfile({{0, 1}, {0.3, 3}, {0.5, 0}, {0.6, 0}, {1, 2}}), 0.8,
         (0.9 + 0.5 * 5.0 * 0.2 * 0.2) / 1.3, 1.0 / 1.3},
    };
    for (const Case& c : cases) {
        ASSERT_NO_THROW(ValidateSpeedProfile(c.profile)) << c.name;
        // Both sides are a handful of floating-point operations on O(1) values.
        EXPECT_NEAR(DistanceFraction(c.profile, c.tau), c.distance, 1e-14) << c.name;
        EXPECT_NEAR(SpeedFraction(c.profile, c.tau), c.speed, 1e-14) << c.name;
    }
}

TEST(SpeedProfileTest, MapsZeroToZeroAndOneToOne) {
    for (const NamedProfile& p : AllProfiles()) {
        // sin/cos at pi/2 are within an ulp of 1 and 0.
        EXPECT_NEAR(DistanceFraction(p.profile, 0.0), 0.0, 1e-15) << p.name;
        EXPECT_NEAR(DistanceFraction(p.profile, 1.0), 1.0, 1e-15) << p.name;
        EXPECT_NEAR(DistanceFraction(p.profile, -0.5), 0.0, 1e-15) << p.name;  // clamped
        EXPECT_NEAR(DistanceFraction(p.profile, 1.5), 1.0, 1e-15) << p.name;
    }
}

TEST(SpeedProfileTest, IsMonotonic) {
    for (const NamedProfile& p : AllProfiles()) {
        double previous = 0.0;
        for (int k = 0; k <= 10000; ++k) {
            const double s = DistanceFraction(p.profile, k / 10000.0);
            EXPECT_GE(s, previous) << p.name << " tau = " << k / 10000.0;
            previous = s;
        }
    }
}

TEST(SpeedProfileTest, SpeedIsTheDerivativeOfDistance) {
    const double h = 1e-6;
    for (const NamedProfile& p : AllProfiles()) {
        for (int k = 1; k < 100; ++k) {
            const double tau = k / 100.0 + 0.003;  // off the trapezoid/table corners
            const double difference =
                (DistanceFraction(p.profile, tau + h) - DistanceFraction(p.profile, tau - h)) /
                (2.0 * h);
            // Central difference: h² |s'''| / 6 with |s'''| <= (pi/2)^3 for the
            // sines and 0 for the piecewise quadratics, plus rounding ~4 eps / h.
            const double tolerance = h * h / 6.0 * std::pow(kPi / 2.0, 3) + 4.0 * 2.3e-16 / h;
            EXPECT_NEAR(SpeedFraction(p.profile, tau), difference, tolerance)
                << p.name << " tau = " << tau;
        }
    }
}

TEST(SpeedProfileTest, MeanSpeedIsOne) {
    for (const NamedProfile& p : AllProfiles()) {
        // Composite Simpson, h = 1/2000: exact on the linear pieces, error
        // h^4/180 |v''''| < 1e-14 on the sines, and O(h²) = 2.5e-7 per unit
        // slope change at the corners of trapezoids and tables.
        constexpr int kPanels = 2000;
        double sum = SpeedFraction(p.profile, 0.0) + SpeedFraction(p.profile, 1.0);
        for (int k = 1; k < kPanels; ++k)
            sum += (k % 2 ? 4.0 : 2.0) * SpeedFraction(p.profile, static_cast<double>(k) / kPanels);
        EXPECT_NEAR(sum / (3.0 * kPanels), 1.0, 1e-6) << p.name;
    }
}

TEST(SpeedProfileTest, RejectsBadProfilesWithClearMessages) {
    struct Case {
        const char* name;
        SpeedProfile profile;
        int point;  // key_index expected, -1 for none
        const char* expected_text;
    };
    const double nan = std::nan("");
    const Case cases[] = {
        {"negative accel", TrapezoidProfile(-0.1, 0.2), -1, "accelerate_fraction"},
        {"decel over 1", TrapezoidProfile(0.0, 1.5), -1, "decelerate_fraction"},
        {"NaN accel", TrapezoidProfile(nan, 0.2), -1, "accelerate_fraction"},
        {"sum over 1", TrapezoidProfile(0.6, 0.5), -1, "exceeds 1"},
        {"one point", TableProfile({{0, 1}}), -1, "at least two points"},
        {"not starting at 0", TableProfile({{0.1, 1}, {1, 1}}), 0, "point 0: tau 0.1 must be 0"},
        {"not ending at 1", TableProfile({{0, 1}, {0.9, 1}}), 1, "point 1: tau 0.9 must be 1"},
        {"not increasing", TableProfile({{0, 1}, {0.6, 1}, {0.4, 1}, {1, 1}}), 2,
         "point 2: tau 0.4 must be greater than the previous point's 0.6"},
        {"repeated tau", TableProfile({{0, 1}, {0.5, 1}, {0.5, 2}, {1, 1}}), 2, "point 2"},
        {"negative speed", TableProfile({{0, 1}, {0.5, -1}, {1, 1}}), 1, "point 1: speed -1"},
        {"NaN speed", TableProfile({{0, 1}, {0.5, nan}, {1, 1}}), 1, "not finite"},
        {"all zero", TableProfile({{0, 0}, {1, 0}}), -1, "every speed is zero"},
    };
    for (const Case& c : cases) {
        try {
            ValidateSpeedProfile(c.profile);
            ADD_FAILURE() << c.name << ": accepted";
        } catch (const AnimError& e) {
            EXPECT_EQ(e.key_index(), c.point) << c.name;
            EXPECT_NE(std::string(e.what()).find(c.expected_text), std::string::npos)
                << c.name << ": " << e.what();
        }
    }
    // Fractions that sum to 1 in decimal are accepted despite rounding.
    EXPECT_NO_THROW(ValidateSpeedProfile(TrapezoidProfile(0.7, 0.3)));
    EXPECT_NO_THROW(ValidateSpeedProfile(TrapezoidProfile(0.1, 0.9)));
}

}  // namespace
}  // namespace smear::anim
