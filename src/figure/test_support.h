#pragma once
// Helpers shared by the figure tests (header only, never compiled into the library).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "figure/plot.h"

namespace smear::figure::testing {

// Every code point 0.6 em wide, ascent 0.8 em, descent 0.2 em: a fixed metric
// so layout tests do not depend on the installed font.
inline MeasureText FixedMeasure() {
    return [](const std::string& text, double size, bool) {
        double count = 0.0;
        for (unsigned char c : text)
            if ((c & 0xC0) != 0x80) count += 1.0;
        return TextExtents{0.6 * size * count, 0.8 * size, 0.2 * size};
    };
}

inline std::string ReadFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline size_t CountOccurrences(const std::string& text, const std::string& needle) {
    size_t count = 0;
    for (size_t at = text.find(needle); at != std::string::npos;
         at = text.find(needle, at + needle.size()))
        ++count;
    return count;
}

// cairo's SVG surface writes a filled shape as <path style="...fill:rgb(R%,G%,B%)...">
// with whole percentages for the palette; text becomes <use> of glyph symbols
// and strokes name "stroke:rgb", so this counts filled marks of one colour.
inline std::string SvgFill(const Color& c) {
    auto pct = [](double v) { return std::to_string(static_cast<int>(v * 100.0 + 0.5)); };
    return "fill-rule:nonzero;fill:rgb(" + pct(c.r) + "%," + pct(c.g) + "%," + pct(c.b) + "%)";
}

}  // namespace smear::figure::testing
