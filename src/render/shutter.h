#pragma once
// Shutter curves: how exposure is distributed over the open interval of a frame.

#include <vector>

#include "scene/scene.h"

namespace smear::render {

// Maps a uniform u in [0,1) to a time fraction in [0,1] of the OPEN interval, by the shutter
// curve (scene::ShutterCurve::Box uniform; Triangle: openness rising linearly to the middle and
// falling; Table: piecewise-linear openness at equally spaced points, inverted CDF).
class ShutterSampler {
public:
    // Validates the table (>= 2 values, all finite and >= 0, not all 0) and
    // rolling_shutter (finite, in [0,1]); throws std::invalid_argument naming the
    // settings' file position, the key and the value at fault.
    explicit ShutterSampler(const scene::RenderSettings& settings);
    double SampleFraction(double u) const;
    double Density(double fraction) const;  // pdf of SampleFraction over [0,1]
    // Rolling shutter: fraction of the open interval at which row `row` (0 = top) starts its
    // exposure; each row is exposed for (1 - rolling) of the interval. Returns the final time
    // fraction for a sample u on that row.
    double SampleFractionForRow(double u, int row, int height) const;
    // Start of row `row`'s exposure: rolling * row / (height - 1), so the last
    // row starts `rolling` after the first and ends with the interval.
    double RowStart(int row, int height) const;

private:
    scene::ShutterCurve curve_;
    double rolling_ = 0.0;
    std::vector<double> table_;      // openness at k / (n - 1)
    std::vector<double> table_cdf_;  // unnormalised area up to point k, size n
};

}  // namespace smear::render
