#pragma once
// The narrow interface between smear and its OpenImageIO plugin
// (libsmear_oiio_plugin.so, src/image/oiio_plugin/). OpenImageIO pulls in
// some 270 shared libraries whose static initialisers cost ~0.5 s and 130 MB
// at every start, so smear reads and writes OpenEXR itself and loads the
// plugin with dlopen only for a file in another format (image/oiio_plugin.h).
//
// Both sides are built together, by the same compiler, from this header:
// std::string and std::vector cross the boundary, exceptions do not.
// kAbiVersion changes whenever anything here does.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace smear::image::plugin {

inline constexpr int kAbiVersion = 1;

// One subimage's header, as OpenImageIO describes it.
struct PartHeader {
    int width = 0;
    int height = 0;
    int x_origin = 0;
    int y_origin = 0;
    int depth = 1;
    bool deep = false;
    std::string part_name;
    std::vector<std::string> channels;
    // Every extra attribute, formatted by OpenImageIO.
    std::vector<std::pair<std::string, std::string>> attributes;
};

// Called once per subimage with its header. Returns where to decode the
// pixels (width * height * channels floats, interleaved, rows top to bottom),
// or nullptr with *error set to stop reading.
using PixelSink = float* (*)(void* context, const PartHeader& header, std::string* error);

struct Api {
    int abi_version;
    // OpenImageIO's run-time version, e.g. "2.4.7".
    std::string (*oiio_version)();
    // OpenImageIO's limits:imagesize_MB and limits:channels.
    void (*set_limits)(std::int64_t image_mb, int channels);
    // Every file extension OpenImageIO reads, lower case, without the dot.
    std::vector<std::string> (*extensions)();
    // Reads every subimage of `path` at mip level 0, or only the headers when
    // `sink` is null. Returns an empty string on success, else the reason
    // (one line, without the path).
    std::string (*read)(const std::string& path, PixelSink sink, void* context,
                        std::vector<PartHeader>* headers);
};

}  // namespace smear::image::plugin

// The one symbol the plugin exports.
extern "C" const smear::image::plugin::Api* smear_oiio_plugin_api();
inline constexpr const char* kSmearOiioPluginEntry = "smear_oiio_plugin_api";
