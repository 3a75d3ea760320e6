#pragma once
// Loading the OpenImageIO plugin (image/oiio_plugin_api.h) on first use, so
// a smear that only touches OpenEXR never maps OpenImageIO's ~270 libraries.

#include <cstdint>
#include <string>

#include "image/oiio_plugin_api.h"

namespace smear::image {

// The plugin, loaded on the first call. `needed_for` is the file that needs
// it; when the plugin cannot be loaded, the std::runtime_error names that
// file, every place looked in and dlopen's reason.
const plugin::Api& OiioPlugin(const std::string& needed_for);

// Whether the plugin is loaded in this process (for tests and --version).
bool OiioPluginLoaded();

// OpenImageIO's limits:imagesize_MB and limits:channels: applied now if the
// plugin is loaded, else when it loads.
void SetOiioLimits(std::int64_t image_mb, int channels);

}  // namespace smear::image
