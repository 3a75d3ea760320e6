#include "image/ssim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace smear::image {
namespace {

std::array<double, kSsimWindow> GaussianWeights() {
    std::array<double, kSsimWindow> w{};
    double sum = 0.0;
    const int half = kSsimWindow / 2;
    for (int i = 0; i < kSsimWindow; ++i) {
        const double d = i - half;
        w[static_cast<std::size_t>(i)] = std::exp(-d * d / (2.0 * kSsimSigma * kSsimSigma));
        sum += w[static_cast<std::size_t>(i)];
    }
    // The 2D window is the outer product, so 1D unit sum gives 2D unit sum.
    for (double& v : w) v /= sum;
    return w;
}

double Display(float v) {
    if (std::isnan(v)) return 0.0;
    return std::clamp(static_cast<double>(v), 0.0, 1.0);
}

}  // namespace

std::optional<double> Ssim(std::span<const float> x, int x_stride, std::span<const float> y,
                           int y_stride, int width, int height) {
    if (width < kSsimWindow || height < kSsimWindow) return std::nullopt;
    const auto w = GaussianWeights();
    const std::size_t W = static_cast<std::size_t>(width);
    const std::size_t H = static_cast<std::size_t>(height);
    const std::size_t SX = static_cast<std::size_t>(x_stride);
    const std::size_t SY = static_cast<std::size_t>(y_stride);
    const std::size_t K = kSsimWindow;
    const std::size_t out_w = W - K + 1;
    const std::size_t out_h = H - K + 1;

    // The five local moments E[x], E[y], E[x^2], E[y^2], E[xy], filtered
    // separably: rows first into `rows`, then columns.
    constexpr int kMoments = 5;
    std::vector<double> rows(static_cast<std::size_t>(kMoments) * H * out_w);
    std::vector<double> a(W), b(W);
    for (std::size_t r = 0; r < H; ++r) {
        for (std::size_t c = 0; c < W; ++c) {
            a[c] = Display(x[(r * W + c) * SX]);
            b[c] = Display(y[(r * W + c) * SY]);
        }
        for (std::size_t c = 0; c < out_w; ++c) {
            double m[kMoments] = {};
            for (std::size_t k = 0; k < K; ++k) {
                const double wa = a[c + k], wb = b[c + k], wk = w[k];
                m[0] += wk * wa;
                m[1] += wk * wb;
                m[2] += wk * wa * wa;
                m[3] += wk * wb * wb;
                m[4] += wk * wa * wb;
            }
            for (int i = 0; i < kMoments; ++i)
                rows[(static_cast<std::size_t>(i) * H + r) * out_w + c] = m[i];
        }
    }

    const double c1 = (kSsimK1 * 1.0) * (kSsimK1 * 1.0);  // L = 1
    const double c2 = (kSsimK2 * 1.0) * (kSsimK2 * 1.0);
    double total = 0.0;
    for (std::size_t r = 0; r < out_h; ++r) {
        for (std::size_t c = 0; c < out_w; ++c) {
            double m[kMoments] = {};
            for (std::size_t k = 0; k < K; ++k)
                for (int i = 0; i < kMoments; ++i)
                    m[i] += w[k] * rows[(static_cast<std::size_t>(i) * H + r + k) * out_w + c];
            const double mx = m[0], my = m[1];
            const double vx = m[2] - mx * mx, vy = m[3] - my * my, cxy = m[4] - mx * my;
            total += ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) /
                     ((mx * mx + my * my + c1) * (vx + vy + c2));
        }
    }
    return total / static_cast<double>(out_w * out_h);
}

}  // namespace smear::image
