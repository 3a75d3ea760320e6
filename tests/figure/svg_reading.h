#pragma once
// Reading back what `smear figure` wrote: cairo's SVG paths (marks, curves,
// arrows), its embedded images, `smear sample` output, and a small least
// squares fit that maps data to page coordinates, so tests can check that a
// figure's marks sit where the scene puts them without knowing the layout.

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace smear::figure_test {

// cairo writes a palette colour as whole percentages: rgb(84%,15%,16%).
struct Rgb {
    int r, g, b;  // percent
};
inline constexpr Rgb kBlue{12, 47, 71};
inline constexpr Rgb kOrange{100, 50, 5};
inline constexpr Rgb kRed{84, 15, 16};
inline constexpr Rgb kBlack{0, 0, 0};

inline std::string RgbText(Rgb c) {
    return "rgb(" + std::to_string(c.r) + "%," + std::to_string(c.g) + "%," + std::to_string(c.b) +
           "%)";
}

struct SvgPath {
    std::string style;
    std::vector<glm::dvec2> points;  // every coordinate pair of `d`, in order
    bool Fills(Rgb c) const { return style.find("fill:" + RgbText(c)) != std::string::npos; }
    bool Strokes(Rgb c) const {
        return style.find("fill:none") != std::string::npos &&
               style.find("stroke:" + RgbText(c)) != std::string::npos;
    }
    // The centre of a mark: cairo's circles, squares and diamonds are
    // symmetric about it, so the middle of their points' bounding box.
    glm::dvec2 Centre() const {
        glm::dvec2 lo(1e300), hi(-1e300);
        for (const glm::dvec2& p : points) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        return 0.5 * (lo + hi);
    }
};

// The text of attribute `name` in the element starting at `from`, or "".
inline std::string Attribute(const std::string& svg, size_t from, const std::string& name) {
    const size_t end_of_element = svg.find('>', from);
    const size_t at = svg.find(" " + name + "=\"", from);
    if (at == std::string::npos || at > end_of_element) return "";
    const size_t start = at + name.size() + 3;
    return svg.substr(start, svg.find('"', start) - start);
}

// Every number in `text`, in order.
inline std::vector<double> Numbers(const std::string& text) {
    std::vector<double> numbers;
    const char* s = text.c_str();
    while (*s) {
        if ((*s >= '0' && *s <= '9') || *s == '-' || *s == '.') {
            char* end = nullptr;
            numbers.push_back(std::strtod(s, &end));
            s = end;
        } else {
            ++s;
        }
    }
    return numbers;
}

// Every <path> in document (= painting) order. cairo's `d` holds only M, L, C
// and Z with absolute coordinates, so the numbers pair up as points.
// (Plain string search: std::regex recurses per character and overflows the
// stack on a long curve.)
inline std::vector<SvgPath> SvgPaths(const std::string& svg) {
    std::vector<SvgPath> paths;
    for (size_t at = svg.find("<path "); at != std::string::npos; at = svg.find("<path ", at + 1)) {
        SvgPath path;
        path.style = Attribute(svg, at, "style");
        const std::vector<double> numbers = Numbers(Attribute(svg, at, "d"));
        for (size_t i = 0; i + 1 < numbers.size(); i += 2)
            path.points.push_back({numbers[i], numbers[i + 1]});
        paths.push_back(std::move(path));
    }
    return paths;
}

inline std::vector<glm::dvec2> FilledMarkCentres(const std::vector<SvgPath>& paths, Rgb color) {
    std::vector<glm::dvec2> out;
    for (const SvgPath& p : paths)
        if (p.Fills(color)) out.push_back(p.Centre());
    return out;
}

// The longest stroked path of a colour: a plotted curve rather than its
// two-point legend sample.
inline std::vector<glm::dvec2> LongestStroke(const std::vector<SvgPath>& paths, Rgb color) {
    std::vector<glm::dvec2> best;
    for (const SvgPath& p : paths)
        if (p.Strokes(color) && p.points.size() > best.size()) best = p.points;
    return best;
}

// An image cairo embedded: its pixels (8-bit RGB, rows top to bottom) and the
// page transform page = scale * pixel + offset (cairo's patternTransform).
struct SvgImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;
    double scale = 0.0;
    glm::dvec2 offset{0.0};
    glm::dvec2 ToPixel(glm::dvec2 page) const { return (page - offset) / scale; }
    std::array<uint8_t, 3> At(int x, int y) const {
        const size_t i = 3 * (static_cast<size_t>(y) * width + x);
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

inline std::vector<uint8_t> Base64Decode(const std::string& text) {
    std::vector<uint8_t> out;
    uint32_t buffer = 0;
    int bits = 0;
    for (char c : text) {
        int v = -1;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        if (c >= '0' && c <= '9') v = c - '0' + 52;
        if (c == '+') v = 62;
        if (c == '/') v = 63;
        if (v < 0) continue;  // padding, line breaks
        buffer = (buffer << 6) | static_cast<uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<uint8_t>((buffer >> bits) & 0xFF));
        }
    }
    return out;
}

struct PngReader {
    const std::vector<uint8_t>* bytes;
    size_t at = 0;
    static cairo_status_t Read(void* closure, unsigned char* data, unsigned int length) {
        auto* r = static_cast<PngReader*>(closure);
        if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
        std::copy_n(r->bytes->data() + r->at, length, data);
        r->at += length;
        return CAIRO_STATUS_SUCCESS;
    }
};

// The images in painting order. cairo's SVG surface writes each as an
// <image> of PNG data and places it with a <pattern patternTransform=...>
// that <use>s it; this reads both and pairs them by id.
inline std::vector<SvgImage> SvgImages(const std::string& svg) {
    std::vector<SvgImage> images;
    for (size_t at = svg.find("<pattern "); at != std::string::npos;
         at = svg.find("<pattern ", at + 1)) {
        const std::vector<double> m = Numbers(Attribute(svg, at, "patternTransform"));
        const size_t use = svg.find("<use xlink:href=\"#", at);
        if (m.size() != 6 || use == std::string::npos) continue;
        if (m[1] != 0.0 || m[2] != 0.0 || std::abs(m[0] - m[3]) > 1e-6)
            throw std::runtime_error("image rotated or scaled unevenly");
        SvgImage image;
        image.scale = m[0];
        image.offset = {m[4], m[5]};
        const size_t id_start = use + 18;
        const std::string id = svg.substr(id_start, svg.find('"', id_start) - id_start);
        const size_t element = svg.find("<image id=\"" + id + "\"");
        if (element == std::string::npos) throw std::runtime_error("no <image> " + id);
        const std::string href = Attribute(svg, element, "xlink:href");
        const size_t comma = href.find("base64,");
        if (comma == std::string::npos) throw std::runtime_error("image " + id + " not base64");
        const std::vector<uint8_t> png = Base64Decode(href.substr(comma + 7));
        PngReader reader{&png};
        cairo_surface_t* surface =
            cairo_image_surface_create_from_png_stream(&PngReader::Read, &reader);
        if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(surface);
            throw std::runtime_error("image " + id + " is not a PNG");
        }
        image.width = cairo_image_surface_get_width(surface);
        image.height = cairo_image_surface_get_height(surface);
        const int stride = cairo_image_surface_get_stride(surface);
        const unsigned char* pixels = cairo_image_surface_get_data(surface);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                uint32_t word;  // native-endian 0xAARRGGBB
                std::copy_n(pixels + static_cast<size_t>(y) * stride + 4 * x, 4,
                            reinterpret_cast<unsigned char*>(&word));
                image.rgb.push_back(static_cast<uint8_t>(word >> 16));
                image.rgb.push_back(static_cast<uint8_t>(word >> 8));
                image.rgb.push_back(static_cast<uint8_t>(word));
            }
        cairo_surface_destroy(surface);
        images.push_back(std::move(image));
    }
    return images;
}

// `smear sample --format json` output, one transform per requested time.
struct Sampled {
    double time = 0.0;
    glm::dvec3 translation{0.0};
    glm::dvec4 rotation_wxyz{1.0, 0.0, 0.0, 0.0};
    glm::dmat4 matrix{1.0};
    double s = 0.0;  // arc-length timing only
};

inline std::vector<Sampled> ParseSamples(const std::string& json_text) {
    std::vector<Sampled> out;
    for (const nlohmann::json& j : nlohmann::json::parse(json_text)) {
        Sampled s;
        s.time = j["time"];
        for (int c = 0; c < 3; ++c) s.translation[c] = j["translation"][c];
        for (int c = 0; c < 4; ++c) s.rotation_wxyz[c] = j["rotation_wxyz"][c];
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) s.matrix[c][r] = j["matrix"][r][c];
        if (j.contains("s")) s.s = j["s"];
        out.push_back(s);
    }
    return out;
}

// Least squares: coefficients c minimising sum (rows[i] . c - values[i])^2,
// by the normal equations (the fits here have at most 4 unknowns and
// well-spread data, so their conditioning is no concern).
struct Fit {
    std::vector<double> coefficients;
    double max_residual = 0.0;
};

inline Fit LeastSquares(const std::vector<std::vector<double>>& rows,
                        const std::vector<double>& values) {
    const size_t n = rows.front().size();
    std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
    for (size_t i = 0; i < rows.size(); ++i)
        for (size_t r = 0; r < n; ++r) {
            for (size_t c = 0; c < n; ++c) a[r][c] += rows[i][r] * rows[i][c];
            a[r][n] += rows[i][r] * values[i];
        }
    for (size_t col = 0; col < n; ++col) {
        size_t pivot = col;
        for (size_t r = col + 1; r < n; ++r)
            if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
        std::swap(a[col], a[pivot]);
        for (size_t r = 0; r < n; ++r) {
            if (r == col) continue;
            const double f = a[r][col] / a[col][col];
            for (size_t c = col; c <= n; ++c) a[r][c] -= f * a[col][c];
        }
    }
    Fit fit;
    for (size_t r = 0; r < n; ++r) fit.coefficients.push_back(a[r][n] / a[r][r]);
    for (size_t i = 0; i < rows.size(); ++i) {
        double predicted = 0.0;
        for (size_t c = 0; c < n; ++c) predicted += rows[i][c] * fit.coefficients[c];
        fit.max_residual = std::max(fit.max_residual, std::abs(predicted - values[i]));
    }
    return fit;
}

// page = a * data + b along one axis.
inline Fit AffineFit(const std::vector<double>& data, const std::vector<double>& page) {
    std::vector<std::vector<double>> rows;
    for (double d : data) rows.push_back({d, 1.0});
    return LeastSquares(rows, page);
}

// cairo stores path coordinates in 24.8 fixed point: 1/256 pt, so a point
// read back is within half of that of where the figure put it.
inline constexpr double kSvgQuantum = 1.0 / 256.0;

}  // namespace smear::figure_test
