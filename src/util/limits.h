#pragma once
// Resource limits: the largest request a scene file or a command line may
// make. Hostile or mistaken input (a 100000 x 100000 image, a million keys, a
// mesh path naming a 100 GB file) then fails at once with a message naming
// the limit and the flag that raises it, instead of running into the
// kernel's OOM killer an hour later. One place for every limit: the scene
// loader checks what a scene asks for, the CLI checks its own flags and hands
// the image limit to OpenImageIO. Each is overridable per run (see
// cli/limit_options.h for the flags).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace smear {

struct ResourceLimits {
    // width x height of one frame. 2^25 = 33.5 million pixels: 8K UHD
    // (7680 x 4320 = 33.2 M) fits; a frame's buffers cost ~70 bytes a pixel
    // in the renderer and as much again on the way to the EXR, so ~4.5 GB.
    std::int64_t max_pixels = std::int64_t{1} << 25;
    // Samples per pixel (time, not memory; 2^20 is what the loader always allowed).
    std::int64_t max_spp = std::int64_t{1} << 20;
    // Frames in one scene's range or one render command (an hour at 24 fps
    // is 86400).
    std::int64_t max_frames = 100000;
    // Keys in one track: follow-path orientation keeps 64 frames per segment,
    // ~2 KB a key, so 100000 keys is ~200 MB.
    std::int64_t max_keys = 100000;
    // Triangles over all meshes of a scene; with tinyobjloader's and Embree's
    // own copies a triangle costs ~200 bytes, so 20 M is ~4 GB.
    std::int64_t max_triangles = 20000000;
    // Decoded size (32-bit float, all channels) of any image read: environment
    // maps, diff inputs (OpenImageIO's limits:imagesize_MB).
    std::int64_t max_image_mb = 4096;
    // Scene and mesh files are read whole: no larger than this.
    std::int64_t max_file_mb = 1024;
};

// Thrown when a request exceeds a limit; what() names the limit and the flag.
class LimitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "<what> is <value>, over the limit of <limit> <unit>(raise it with <flag>)",
// e.g. "the resolution 10000 x 10000 is 100000000 pixels, over the limit of
// 33554432 pixels (raise it with --max-pixels)". `what` says what was asked
// for, with its own numbers when they help.
std::string LimitMessage(std::string_view what, std::int64_t value, std::int64_t limit,
                         std::string_view unit, std::string_view flag);

// Throws LimitError with LimitMessage when value > limit.
void CheckLimit(std::string_view what, std::int64_t value, std::int64_t limit,
                std::string_view unit, std::string_view flag);

// The flags, so messages and the CLI agree on the names.
namespace limit_flags {
inline constexpr std::string_view kPixels = "--max-pixels";
inline constexpr std::string_view kSpp = "--max-spp";
inline constexpr std::string_view kFrames = "--max-frames";
inline constexpr std::string_view kKeys = "--max-keys";
inline constexpr std::string_view kTriangles = "--max-triangles";
inline constexpr std::string_view kImageMb = "--max-image-mb";
inline constexpr std::string_view kFileMb = "--max-file-mb";
}  // namespace limit_flags

}  // namespace smear
