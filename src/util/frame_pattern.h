#pragma once
// Output file names for frame sequences: "out/spin.####.exr" (one # per
// digit, zero padded) or printf-style "out/spin.%04d.exr", as Blender, Nuke and
// ffmpeg users write them.

#include <string>
#include <string_view>

namespace smear {

// Throws std::invalid_argument naming the pattern when it has no frame
// placeholder, more than one, or a malformed %d.
void ValidateFramePattern(std::string_view pattern);

// The file name for `frame`; negative frames keep their sign before the padding
// ("-001" for #### and -1), as Blender does.
std::string ExpandFramePattern(std::string_view pattern, int frame);

}  // namespace smear
