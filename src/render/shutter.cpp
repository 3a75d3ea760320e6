#include "render/shutter.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace smear::render {

namespace {

std::string Where(const scene::RenderSettings& s) {
    std::string where = s.loc.ToString();
    return where.empty() ? std::string() : where + ": ";
}

}  // namespace

ShutterSampler::ShutterSampler(const scene::RenderSettings& settings)
    : curve_(settings.shutter_curve), rolling_(settings.rolling_shutter) {
    if (!std::isfinite(rolling_) || rolling_ < 0.0 || rolling_ > 1.0)
        throw std::invalid_argument(fmt::format(
            "{}render.rolling_shutter = {}: expected a fraction of the open interval in [0, 1]",
            Where(settings), rolling_));
    if (curve_ != scene::ShutterCurve::Table) return;

    const std::vector<double>& t = settings.shutter_table;
    if (t.size() < 2)
        throw std::invalid_argument(fmt::format(
            "{}render.shutter_table has {} value(s): expected at least 2 (openness at the "
            "start and end of the open interval)",
            Where(settings), t.size()));
    bool any_open = false;
    for (size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i]) || t[i] < 0.0)
            throw std::invalid_argument(
                fmt::format("{}render.shutter_table[{}] = {}: expected a finite openness >= 0",
                            Where(settings), i, t[i]));
        any_open = any_open || t[i] > 0.0;
    }
    if (!any_open)
        throw std::invalid_argument(fmt::format(
            "{}render.shutter_table is all zeros: the shutter never opens; expected at least one "
            "value > 0",
            Where(settings)));

    table_ = t;
    table_cdf_.resize(t.size());
    table_cdf_[0] = 0.0;
    // Trapezoids of unit width; the 1/(n-1) spacing cancels on normalisation.
    for (size_t k = 0; k + 1 < t.size(); ++k)
        table_cdf_[k + 1] = table_cdf_[k] + 0.5 * (t[k] + t[k + 1]);
}

double ShutterSampler::SampleFraction(double u) const {
    u = std::clamp(u, 0.0, 1.0);
    switch (curve_) {
        case scene::ShutterCurve::Box:
            return u;
        case scene::ShutterCurve::Triangle:
            // CDF 2f^2 on [0, 1/2], 1 - 2(1-f)^2 on [1/2, 1].
            return u < 0.5 ? std::sqrt(0.5 * u) : 1.0 - std::sqrt(0.5 * (1.0 - u));
        case scene::ShutterCurve::Table:
            break;
    }
    const int pieces = static_cast<int>(table_.size()) - 1;
    const double target = u * table_cdf_.back();
    // First piece whose end lies beyond the target: positive area, so it can hold it.
    int k = static_cast<int>(std::upper_bound(table_cdf_.begin(), table_cdf_.end(), target) -
                             table_cdf_.begin()) -
            1;
    k = std::clamp(k, 0, pieces - 1);
    while (k > 0 && table_cdf_[k + 1] == table_cdf_[k])
        --k;  // u == 1 landing past the last open piece
    // Within piece k, openness v0 + (v1 - v0) t over local t in [0,1] has area
    // v0 t + (v1 - v0) t^2 / 2 = c. The root 2c / (v0 + sqrt(v0^2 + 2 (v1 - v0) c))
    // avoids the cancellation of the textbook form when v1 ~ v0.
    const double v0 = table_[k], v1 = table_[k + 1];
    const double c = std::max(0.0, target - table_cdf_[k]);
    const double disc = std::max(0.0, v0 * v0 + 2.0 * (v1 - v0) * c);
    const double denom = v0 + std::sqrt(disc);
    double t = denom > 0.0 ? 2.0 * c / denom : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::min((k + t) / pieces, 1.0);
}

double ShutterSampler::Density(double fraction) const {
    if (!(fraction >= 0.0 && fraction <= 1.0)) return 0.0;
    switch (curve_) {
        case scene::ShutterCurve::Box:
            return 1.0;
        case scene::ShutterCurve::Triangle:
            return fraction < 0.5 ? 4.0 * fraction : 4.0 * (1.0 - fraction);
        case scene::ShutterCurve::Table:
            break;
    }
    const int pieces = static_cast<int>(table_.size()) - 1;
    const double x = fraction * pieces;
    const int k = std::min(static_cast<int>(x), pieces - 1);
    const double t = x - k;
    const double openness = table_[k] + (table_[k + 1] - table_[k]) * t;
    // Total area is table_cdf_.back() / pieces in fraction units.
    return openness * pieces / table_cdf_.back();
}

double ShutterSampler::RowStart(int row, int height) const {
    if (height <= 1 || rolling_ == 0.0) return 0.0;
    return rolling_ * std::clamp(row, 0, height - 1) / static_cast<double>(height - 1);
}

double ShutterSampler::SampleFractionForRow(double u, int row, int height) const {
    return std::min(RowStart(row, height) + (1.0 - rolling_) * SampleFraction(u), 1.0);
}

}  // namespace smear::render
