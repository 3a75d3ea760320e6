#pragma once
// OpenEXR through its own C++ API (no OpenImageIO): what image_io.cpp and
// exr_output.cpp share. Files are laid out as OpenImageIO 2.4 wrote them
// before smear stopped linking it — same attributes, names and types — so
// existing references, `smear diff` and farm status read them unchanged.

#include <ImfFrameBuffer.h>
#include <ImfHeader.h>

#include <string>
#include <vector>

#include "image/image_io.h"

namespace smear::image::exr {

// True when `path` starts with OpenEXR's magic number, or cannot be opened
// but is named *.exr (so its error comes from the EXR reader).
bool IsExrFile(const std::string& path);

// `name` ("zip", "piz", "none", ...) as OpenEXR's enum; throws
// std::invalid_argument listing the names it knows.
Imf::Compression ParseCompression(const std::string& name);

// A header as OpenImageIO's EXR writer made one: data and display window at
// (x, y), scanlines in increasing y, `compression`, type scanlineimage and a
// capDate of now (OpenImageIO's DateTime).
Imf::Header MakeHeader(int width, int height, int x_origin, int y_origin,
                       Imf::Compression compression);

struct OutputPart {
    Imf::Header header;
    Imf::FrameBuffer frame_buffer;
};

// Encodes `parts` (multi-part when more than one) into memory, to be written
// with WriteFileChecked. Throws std::exception (Iex) on failure.
std::vector<unsigned char> Encode(const std::vector<OutputPart>& parts);

// Reads up to `max_parts` parts, mip level 0. Channels come in OpenImageIO's
// order (per layer, R G B A first), every non-structural attribute as text.
// Throws ImageReadError naming the file.
std::vector<Image> ReadParts(const std::string& path, const ReadLimits& limits, int max_parts);

// The first part's size and channel count, from the header alone.
ImageHeader ReadHeader(const std::string& path);

}  // namespace smear::image::exr
