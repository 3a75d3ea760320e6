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

// The file name for `frame`; a negative frame's sign goes before its padded
// digits ("-0001" for #### and -1), so every frame of a shot has as many
// digits and negative frames sort together. (Blender counts the sign in the
// width and writes "-001".)
std::string ExpandFramePattern(std::string_view pattern, int frame);

}  // namespace smear
