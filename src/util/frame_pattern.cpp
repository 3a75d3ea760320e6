#include "util/frame_pattern.h"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>

namespace smear {
namespace {

struct Placeholder {
    size_t begin = std::string_view::npos;
    size_t length = 0;
    int width = 0;
};

// Finds the single frame placeholder; throws on none, several or a bad one.
Placeholder FindPlaceholder(std::string_view pattern) {
    Placeholder found;
    int count = 0;
    for (size_t i = 0; i < pattern.size();) {
        if (pattern[i] == '#') {
            size_t j = i;
            while (j < pattern.size() && pattern[j] == '#') ++j;
            found = {i, j - i, static_cast<int>(j - i)};
            ++count;
            i = j;
        } else if (pattern[i] == '%') {
            if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
                i += 2;  // a literal percent sign
                continue;
            }
            size_t j = i + 1;
            bool zero_pad = j < pattern.size() && pattern[j] == '0';
            while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') ++j;
            if (j >= pattern.size() || pattern[j] != 'd')
                throw std::invalid_argument(
                    fmt::format("output pattern \"{}\": '%' at column {} must be a frame number "
                                "like %04d (write %% for a literal percent sign)",
                                pattern, i + 1));
            int width = 0;
            if (j > i + 1) width = std::atoi(std::string(pattern.substr(i + 1, j - i - 1)).c_str());
            if (!zero_pad && width > 0)
                throw std::invalid_argument(
                    fmt::format("output pattern \"{}\": frame numbers are zero padded; write %0{}d",
                                pattern, width));
            found = {i, j + 1 - i, width};
            ++count;
            i = j + 1;
        } else {
            ++i;
        }
    }
    if (count == 0)
        throw std::invalid_argument(fmt::format(
            "output pattern \"{}\" has no frame number: add #### or %04d where it goes", pattern));
    if (count > 1)
        throw std::invalid_argument(fmt::format(
            "output pattern \"{}\" has {} frame numbers; it needs exactly one", pattern, count));
    return found;
}

std::string Unescape(std::string_view text) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
        out += text[i];
        if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') ++i;
    }
    return out;
}

}  // namespace

void ValidateFramePattern(std::string_view pattern) {
    FindPlaceholder(pattern);
}

std::string ExpandFramePattern(std::string_view pattern, int frame) {
    const Placeholder p = FindPlaceholder(pattern);
    std::string number = fmt::format("{:0{}}", std::abs(frame), p.width);
    if (frame < 0) number.insert(number.begin(), '-');
    return Unescape(pattern.substr(0, p.begin)) + number +
           Unescape(pattern.substr(p.begin + p.length));
}

}  // namespace smear
