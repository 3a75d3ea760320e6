#include "image/tonemap.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/checked_write.h"

namespace smear::image {

ToneCurve ParseToneCurve(std::string_view text) {
    if (text == "standard") return ToneCurve::Standard;
    if (text == "filmic") return ToneCurve::Filmic;
    throw std::invalid_argument(
        fmt::format("tone curve \"{}\": expected \"standard\" or \"filmic\"", text));
}

float SrgbEncode(float linear) {
    if (!(linear > 0.0f)) return 0.0f;  // also NaN
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float FilmicCurve(float linear) {
    if (!(linear > 0.0f)) return 0.0f;
    if (std::isinf(linear)) return 1.0f;
    const float x = 0.6f * linear;
    constexpr float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
    return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

std::vector<std::uint8_t> TonemapToRgb8(const std::vector<float>& rgb,
                                        const TonemapSettings& settings) {
    const float scale = static_cast<float>(std::exp2(settings.exposure));
    std::vector<std::uint8_t> out(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) {
        float v = rgb[i] * scale;
        if (settings.curve == ToneCurve::Filmic) v = FilmicCurve(v);
        out[i] = static_cast<std::uint8_t>(std::lround(SrgbEncode(v) * 255.0f));
    }
    return out;
}

void WritePngAtomic(const std::string& path, int width, int height,
                    const std::vector<std::uint8_t>& rgb8) {
    if (width <= 0 || height <= 0 ||
        rgb8.size() != 3 * static_cast<size_t>(width) * static_cast<size_t>(height))
        throw std::runtime_error(fmt::format("cannot write {}: {} bytes for a {}x{} RGB image",
                                             path, rgb8.size(), width, height));
    AtomicFile file(path);
    auto out = OIIO::ImageOutput::create("png");
    if (!out) throw std::runtime_error("OpenImageIO has no PNG writer: " + OIIO::geterror());
    const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    // Encoded in memory and written with every call checked (util/checked_write.h).
    OIIO::Filesystem::IOVecOutput encoded;
    if (!out->set_ioproxy(&encoded) || !out->open(file.temp_path(), spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, rgb8.data()) || !out->close())
        throw std::runtime_error(fmt::format("cannot write {}: {}", path, out->geterror()));
    WriteFileChecked(file.temp_path(), encoded.buffer());
    file.Commit();
}

}  // namespace smear::image
