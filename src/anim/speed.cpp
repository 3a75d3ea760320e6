#include "anim/speed.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "anim/error.h"

namespace smear::anim {
namespace {

// Fractions may sum to 1 up to rounding of the user's decimals (0.7 + 0.3).
constexpr double kFractionSlack = 1e-12;

std::string Number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

void CheckFraction(const char* name, double value) {
    if (!std::isfinite(value) || value < 0.0 || value > 1.0)
        throw AnimError(std::string("speed profile: ") + name + " " + Number(value) +
                        " must be a number in [0, 1]");
}

struct TrapezoidShape {
    double accelerate, decelerate, peak;
};

TrapezoidShape Trapezoid(const SpeedProfile& profile) {
    const double a = profile.accelerate_fraction, d = profile.decelerate_fraction;
    // Area under the speed: v (1 - a/2 - d/2) = 1.
    return {a, d, 2.0 / (2.0 - a - d)};
}

// Area under the piecewise-linear table speed up to tau (clamped to [0, 1])
// and the total area, in one pass, without allocating.
struct TableArea {
    double up_to_tau = 0.0;
    double total = 0.0;
    double speed_at_tau = 0.0;
};

TableArea IntegrateTable(const std::vector<glm::dvec2>& table, double tau) {
    if (table.size() < 2)
        throw AnimError("speed table needs at least two points (tau 0 and tau 1), got " +
                        std::to_string(table.size()));
    TableArea area;
    for (std::size_t k = 0; k + 1 < table.size(); ++k) {
        const glm::dvec2 a = table[k], b = table[k + 1];
        const double width = b.x - a.x;
        const double piece = 0.5 * (a.y + b.y) * width;
        if (tau >= b.x) {
            area.up_to_tau += piece;
        } else if (tau >= a.x) {
            // Exact integral of the linear speed over [a.x, tau]: a quadratic.
            const double x = tau - a.x;
            const double slope = (b.y - a.y) / width;
            area.up_to_tau += a.y * x + 0.5 * slope * x * x;
            area.speed_at_tau = a.y + slope * x;
        }
        area.total += piece;
    }
    if (tau >= table.back().x) area.speed_at_tau = table.back().y;
    if (!(area.total > 0.0)) throw AnimError("speed table encloses no distance (all speeds zero)");
    return area;
}

}  // namespace

void ValidateSpeedProfile(const SpeedProfile& profile) {
    switch (profile.kind) {
        case SpeedKind::Constant:
        case SpeedKind::EaseIn:
        case SpeedKind::EaseOut:
        case SpeedKind::EaseInOut:
            return;
        case SpeedKind::Trapezoid: {
            CheckFraction("accelerate_fraction", profile.accelerate_fraction);
            CheckFraction("decelerate_fraction", profile.decelerate_fraction);
            const double sum = profile.accelerate_fraction + profile.decelerate_fraction;
            if (sum > 1.0 + kFractionSlack)
                throw AnimError("speed profile: accelerate_fraction + decelerate_fraction = " +
                                Number(sum) + " exceeds 1 (no time left to cruise)");
            return;
        }
        case SpeedKind::Table: {
            const std::vector<glm::dvec2>& table = profile.table;
            if (table.size() < 2)
                throw AnimError("speed table needs at least two points (tau 0 and tau 1), got " +
                                std::to_string(table.size()));
            double total = 0.0;
            for (std::size_t k = 0; k < table.size(); ++k) {
                const int index = static_cast<int>(k);
                const std::string where = "speed table point " + std::to_string(k) + ": ";
                const glm::dvec2 point = table[k];
                if (!std::isfinite(point.x) || !std::isfinite(point.y))
                    throw AnimError(
                        where + "(" + Number(point.x) + ", " + Number(point.y) + ") is not finite",
                        index);
                if (k == 0 && point.x != 0.0)
                    throw AnimError(where + "tau " + Number(point.x) +
                                        " must be 0 (the table "
                                        "starts at the first key)",
                                    index);
                if (k + 1 == table.size() && point.x != 1.0)
                    throw AnimError(where + "tau " + Number(point.x) +
                                        " must be 1 (the table "
                                        "ends at the last key)",
                                    index);
                if (k > 0 && !(point.x > table[k - 1].x))
                    throw AnimError(where + "tau " + Number(point.x) +
                                        " must be greater than the previous point's " +
                                        Number(table[k - 1].x),
                                    index);
                if (point.y < 0.0)
                    throw AnimError(where + "speed " + Number(point.y) + " must be >= 0", index);
                // IntegrateTable divides by the width for the slope.
                if (k > 0 &&
                    !std::isfinite((point.y - table[k - 1].y) / (point.x - table[k - 1].x)))
                    throw AnimError(where + "tau " + Number(point.x) +
                                        " is too close to the previous point's " +
                                        Number(table[k - 1].x) + " for its change of speed",
                                    index);
                if (k > 0) total += 0.5 * (point.y + table[k - 1].y) * (point.x - table[k - 1].x);
            }
            if (!std::isfinite(total))
                throw AnimError(
                    "speed table: the speeds are too large to integrate in double "
                    "precision (only their ratios matter; scale them down)");
            if (!(total > 0.0))
                throw AnimError("speed table: every speed is zero, so the object would never move");
            return;
        }
    }
    throw AnimError("speed profile: unknown kind " +
                    std::to_string(static_cast<int>(profile.kind)));
}

double DistanceFraction(const SpeedProfile& profile, double tau) {
    tau = std::clamp(tau, 0.0, 1.0);
    constexpr double pi = std::numbers::pi;
    switch (profile.kind) {
        case SpeedKind::Constant:
            return tau;
        case SpeedKind::EaseIn:
            return 1.0 - std::cos(0.5 * pi * tau);
        case SpeedKind::EaseOut:
            return std::sin(0.5 * pi * tau);
        case SpeedKind::EaseInOut:
            return 0.5 * (1.0 - std::cos(pi * tau));
        case SpeedKind::Trapezoid: {
            const TrapezoidShape t = Trapezoid(profile);
            if (tau < t.accelerate) return 0.5 * t.peak * tau * tau / t.accelerate;
            if (tau > 1.0 - t.decelerate) {
                const double remaining = 1.0 - tau;
                return 1.0 - 0.5 * t.peak * remaining * remaining / t.decelerate;
            }
            return t.peak * (tau - 0.5 * t.accelerate);
        }
        case SpeedKind::Table: {
            if (tau >= 1.0) return 1.0;
            const TableArea area = IntegrateTable(profile.table, tau);
            return std::min(area.up_to_tau / area.total, 1.0);
        }
    }
    return tau;
}

double SpeedFraction(const SpeedProfile& profile, double tau) {
    tau = std::clamp(tau, 0.0, 1.0);
    constexpr double pi = std::numbers::pi;
    switch (profile.kind) {
        case SpeedKind::Constant:
            return 1.0;
        case SpeedKind::EaseIn:
            return 0.5 * pi * std::sin(0.5 * pi * tau);
        case SpeedKind::EaseOut:
            return 0.5 * pi * std::cos(0.5 * pi * tau);
        case SpeedKind::EaseInOut:
            return 0.5 * pi * std::sin(pi * tau);
        case SpeedKind::Trapezoid: {
            const TrapezoidShape t = Trapezoid(profile);
            if (tau < t.accelerate) return t.peak * tau / t.accelerate;
            if (tau > 1.0 - t.decelerate) return t.peak * (1.0 - tau) / t.decelerate;
            return t.peak;
        }
        case SpeedKind::Table: {
            const TableArea area = IntegrateTable(profile.table, tau);
            return area.speed_at_tau / area.total;
        }
    }
    return 1.0;
}

}  // namespace smear::anim
