#include "image/tonemap.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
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
    // cairo's RGB24 is one native-endian 0x00RRGGBB word per pixel; it
    // writes that as an 8-bit RGB PNG, the bytes unchanged.
    const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), &cairo_surface_destroy);
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(
            fmt::format("cannot write {}: {}", path,
                        cairo_status_to_string(cairo_surface_status(surface.get()))));
    cairo_surface_flush(surface.get());
    unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < height; ++y) {
        auto* row =
            reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = &rgb8[3 * (static_cast<size_t>(y) * static_cast<size_t>(width) +
                                               static_cast<size_t>(x))];
            row[x] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | std::uint32_t{p[2]};
        }
    }
    cairo_surface_mark_dirty(surface.get());

    WritePngAtomic(path, surface.get());
}

void WritePngAtomic(const std::string& path, cairo_surface_t* surface) {
    // Encoded in memory and written with every call checked (util/checked_write.h).
    std::vector<unsigned char> encoded;
    const auto append = [](void* closure, const unsigned char* bytes, unsigned int length) {
        auto* out = static_cast<std::vector<unsigned char>*>(closure);
        out->insert(out->end(), bytes, bytes + length);
        return CAIRO_STATUS_SUCCESS;
    };
    const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append, &encoded);
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(
            fmt::format("cannot write {}: {}", path, cairo_status_to_string(status)));
    AtomicFile file(path);
    WriteFileChecked(file.temp_path(), encoded);
    file.Commit();
}

}  // namespace smear::image
