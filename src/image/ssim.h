#pragma once
// Structural similarity (Wang, Bovik, Sheikh, Simoncelli, "Image Quality
// Assessment: From Error Visibility to Structural Similarity", IEEE TIP 2004),
// written from the paper: an 11x11 circular-symmetric Gaussian window with
// sigma 1.5 normalised to unit sum, K1 = 0.01, K2 = 0.03, and the mean of the
// SSIM map over every window that lies wholly inside the image (the paper's
// MSSIM; no padding).
//
// HDR choice: our renders are linear radiance with no fixed peak, so values are
// clamped to [0, 1] first (what a display shows at exposure 0) and L = 1.
// NaN counts as 0 and +Inf as 1 after clamping. The figure is for reporting
// only; nothing gates on it.

#include <optional>
#include <span>

namespace smear::image {

inline constexpr int kSsimWindow = 11;
inline constexpr double kSsimSigma = 1.5;
inline constexpr double kSsimK1 = 0.01;
inline constexpr double kSsimK2 = 0.03;

// Mean SSIM of two single-channel planes whose samples are `x_stride` and
// `y_stride` floats apart (so channel c of an interleaved image is passed as
// pixels.subspan(c) with stride = channel count). Empty when the image is
// smaller than the window in either direction.
std::optional<double> Ssim(std::span<const float> x, int x_stride, std::span<const float> y,
                           int y_stride, int width, int height);

}  // namespace smear::image
