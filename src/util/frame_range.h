#pragma once
// Which frames a render covers: a range, a step, and a share of it for farm
// array jobs (`--chunk I/N`), so N independent processes split a shot with no
// coordinator.

#include <string_view>
#include <vector>

namespace smear {

struct FrameRange {
    int first = 1;
    int last = 1;  // inclusive
    int step = 1;
};

// "12", "1-48", "-5--1" (negative frames); throws std::invalid_argument with
// the text at fault and what was expected.
FrameRange ParseFrameRange(std::string_view text);

struct Chunk {
    int index = 1;  // 1-based
    int count = 1;
};
// "3/8"; throws std::invalid_argument unless 1 <= I <= N.
Chunk ParseChunk(std::string_view text);

// The frames of `range` (first, first+step, ... <= last), and of those the
// I-th of N contiguous shares, as equal as integer division allows (sizes
// differ by at most one; a share may be empty when N exceeds the frame count).
std::vector<int> FramesOf(const FrameRange& range);
std::vector<int> FramesOfChunk(const FrameRange& range, const Chunk& chunk);

}  // namespace smear
