#include "util/frame_range.h"

#include <fmt/format.h>

#include <charconv>
#include <stdexcept>
#include <string>

namespace smear {
namespace {

int ParseInt(std::string_view text, std::string_view whole, const char* expected) {
    int value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size())
        throw std::invalid_argument(fmt::format("\"{}\" is not {}", whole, expected));
    return value;
}

}  // namespace

FrameRange ParseFrameRange(std::string_view text) {
    constexpr const char* kExpected = "a frame range: F or A-B (for example 1-48)";
    // The separator is a '-' that is not a leading sign.
    size_t dash = text.find('-', 1);
    FrameRange range;
    if (dash == std::string_view::npos) {
        range.first = range.last = ParseInt(text, text, kExpected);
    } else {
        range.first = ParseInt(text.substr(0, dash), text, kExpected);
        range.last = ParseInt(text.substr(dash + 1), text, kExpected);
    }
    if (range.last < range.first)
        throw std::invalid_argument(fmt::format(
            "frame range \"{}\" is reversed: the last frame {} comes before the first {}", text,
            range.last, range.first));
    return range;
}

Chunk ParseChunk(std::string_view text) {
    constexpr const char* kExpected = "a chunk I/N with 1 <= I <= N (for example 3/8)";
    size_t slash = text.find('/');
    if (slash == std::string_view::npos)
        throw std::invalid_argument(fmt::format("\"{}\" is not {}", text, kExpected));
    Chunk chunk{ParseInt(text.substr(0, slash), text, kExpected),
                ParseInt(text.substr(slash + 1), text, kExpected)};
    if (chunk.count < 1 || chunk.index < 1 || chunk.index > chunk.count)
        throw std::invalid_argument(fmt::format("\"{}\" is not {}", text, kExpected));
    return chunk;
}

std::vector<int> FramesOf(const FrameRange& range) {
    if (range.step < 1)
        throw std::invalid_argument(fmt::format("frame step {} must be at least 1", range.step));
    std::vector<int> frames;
    for (long long f = range.first; f <= range.last; f += range.step)
        frames.push_back(static_cast<int>(f));
    return frames;
}

std::vector<int> FramesOfChunk(const FrameRange& range, const Chunk& chunk) {
    std::vector<int> all = FramesOf(range);
    const size_t n = all.size();
    const size_t begin =
        n * static_cast<size_t>(chunk.index - 1) / static_cast<size_t>(chunk.count);
    const size_t end = n * static_cast<size_t>(chunk.index) / static_cast<size_t>(chunk.count);
    return {all.begin() + static_cast<std::ptrdiff_t>(begin),
            all.begin() + static_cast<std::ptrdiff_t>(end)};
}

}  // namespace smear
