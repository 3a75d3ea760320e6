#pragma once
// Display images from scene-referred renders: exposure, an optional filmic
// shoulder, the sRGB transfer function and 8-bit quantisation, for previews
// (`smear render --png`, `--preview`). The EXR stays the real output.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

typedef struct _cairo_surface cairo_surface_t;

namespace smear::image {

enum class ToneCurve {
    Standard,  // linear, values above 1 clip (Blender's "Standard" view transform)
    Filmic,    // Narkowicz's fit of the ACES RRT+ODT: a soft shoulder, no hard clip
};

struct TonemapSettings {
    double exposure = 0.0;  // stops: linear values are multiplied by 2^exposure
    ToneCurve curve = ToneCurve::Standard;
};

// "standard" or "filmic"; throws std::invalid_argument naming the text and the choices.
ToneCurve ParseToneCurve(std::string_view text);

// IEC 61966-2-1 sRGB encoding of a linear value in [0, 1] (clamped; NaN -> 0).
float SrgbEncode(float linear);
// Narkowicz 2015, "ACES Filmic Tone Mapping Curve", applied to 0.6 x the value
// as his post prescribes: monotonic from 0, with a shoulder that reaches 1 (and
// clips) at a linear value of about 12.
float FilmicCurve(float linear);

// Interleaved linear RGB floats (rows top to bottom) -> interleaved 8-bit sRGB,
// rounded to nearest. Deterministic: no dithering.
std::vector<std::uint8_t> TonemapToRgb8(const std::vector<float>& rgb,
                                        const TonemapSettings& settings);

// Writes an 8-bit RGB PNG through a temporary file and rename (util/atomic_file.h).
// Throws std::runtime_error naming the path.
void WritePngAtomic(const std::string& path, int width, int height,
                    const std::vector<std::uint8_t>& rgb8);

// A cairo image surface as PNG, encoded in memory, written with every call
// checked (util/checked_write.h), through a temporary file and rename.
void WritePngAtomic(const std::string& path, cairo_surface_t* surface);

}  // namespace smear::image
