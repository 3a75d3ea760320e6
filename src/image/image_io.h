#pragma once
// Reading any image OpenImageIO reads into plain float buffers, one Image per
// subimage (EXR part), for `smear diff` and the regression suite. Reads are
// bounded: the header is checked against ReadLimits before any pixel is read,
// so a corrupt or hostile header cannot make us allocate gigabytes.
//
// OpenEXR files are read and written with OpenEXR itself; any other format
// goes through the OpenImageIO plugin, loaded on first use (oiio_plugin.h),
// so a smear that only touches EXRs never loads OpenImageIO.

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace smear::image {

struct Image {
    int width = 0;
    int height = 0;
    // Origin of the data window; two images only compare when these agree.
    int x_origin = 0;
    int y_origin = 0;
    std::vector<std::string> channels;
    // Interleaved, rows top to bottom: pixels[(y * width + x) * channels.size() + c].
    std::vector<float> pixels;
    // Every header attribute as text, e.g. "spp" -> "64". For OpenEXR the
    // attribute names as stored (capDate, worldToCamera, ...), the layout
    // (channels, windows, name, type) left out; for other formats
    // OpenImageIO's names and formatting.
    std::map<std::string, std::string> attributes;
    // EXR part name; empty for single-part files and formats without names.
    std::string part_name;

    int num_channels() const { return static_cast<int>(channels.size()); }
    // Index of the channel called `name`, or -1.
    int ChannelIndex(const std::string& name) const;
    float At(int x, int y, int c) const {
        return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                       static_cast<std::size_t>(x)) *
                          channels.size() +
                      static_cast<std::size_t>(c)];
    }
};

// An image with every channel zero.
Image MakeImage(int width, int height, std::vector<std::string> channels);

struct ReadLimits {
    // Largest decoded image (all channels as 32-bit float) we agree to read, per part.
    std::int64_t max_image_mb = 4096;
    // More channels than this means a corrupt header, not a real render.
    int max_channels = 1024;
};

// Every failure to read or write names the file it happened to.
class ImageReadError : public std::runtime_error {
public:
    ImageReadError(const std::string& path, const std::string& message);
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

class ImageWriteError : public std::runtime_error {
public:
    ImageWriteError(const std::string& path, const std::string& message);
};

// All subimages of `path`, mip level 0 only. Throws ImageReadError for a missing,
// unreadable, truncated, deep or oversized file (and for a non-EXR file when
// the OpenImageIO plugin cannot be loaded, saying why).
std::vector<Image> ReadImageParts(const std::string& path, const ReadLimits& limits = {});

// The first subimage only: what an environment map needs.
Image ReadFirstImagePart(const std::string& path, const ReadLimits& limits = {});

struct ImageHeader {
    std::int64_t width = 0;
    std::int64_t height = 0;
    std::int64_t channels = 0;
};
// The first subimage's size, from the header alone. Throws ImageReadError.
ImageHeader ReadImageHeader(const std::string& path);

// Whether files named *.`extension` (no dot, any case) are images smear
// reads: "exr" without loading anything, other extensions by asking
// OpenImageIO (loading the plugin; `for_file` names the file in the error
// when it cannot be loaded).
bool IsReadableImageExtension(const std::string& extension, const std::string& for_file);

// Why a part with this header may not be read ("" when it may): the same
// words for every format. `part` > 0 is named in the message.
std::string HeaderLimitError(std::int64_t width, std::int64_t height, std::int64_t channels,
                             int part, const ReadLimits& limits);

// Writes `parts` as one (multi-part when more than one) 32-bit float EXR.
// Attributes are written as strings (as ints when the text is an integer),
// except names the EXR header already has (compression, pixelAspectRatio,
// ...: read back from another EXR, they keep the header's own values); part
// names become EXR part names.
void WriteFloatExr(const std::string& path, std::span<const Image> parts);

}  // namespace smear::image
