// libsmear_oiio_plugin.so: everything smear still needs OpenImageIO for —
// reading images that are not OpenEXR (environment maps in .hdr/.png/.jpg/
// .tif, `smear diff` on such files). Loaded with dlopen on first use by
// image/oiio_plugin.cpp; see image/oiio_plugin_api.h.

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <limits>

#include "image/oiio_plugin_api.h"

namespace smear::image::plugin {
namespace {

// OIIO error text often ends in a newline and repeats the file name; keep it
// to one line so smear's "file: message" stays readable.
std::string OneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (char& ch : text)
        if (ch == '\n') ch = ' ';
    return text.empty() ? std::string("unknown OpenImageIO error") : text;
}

std::string Version() {
    const int v = OIIO::openimageio_version();
    return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." +
           std::to_string(v % 100);
}

void SetLimits(std::int64_t image_mb, int channels) {
    OIIO::attribute("limits:imagesize_MB", static_cast<int>(std::clamp<std::int64_t>(
                                               image_mb, 0, std::numeric_limits<int>::max())));
    OIIO::attribute("limits:channels", channels);
}

std::vector<std::string> Extensions() {
    std::vector<std::string> out;
    for (const auto& [format, list] : OIIO::get_extension_map())
        for (std::string e : list) {
            for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            out.push_back(std::move(e));
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

PartHeader Describe(const OIIO::ImageSpec& spec) {
    PartHeader h;
    h.width = spec.width;
    h.height = spec.height;
    h.x_origin = spec.x;
    h.y_origin = spec.y;
    h.depth = spec.depth;
    h.deep = spec.deep;
    h.part_name = spec.get_string_attribute("oiio:subimagename", spec.get_string_attribute("name"));
    for (int c = 0; c < spec.nchannels; ++c) h.channels.push_back(spec.channel_name(c));
    for (const OIIO::ParamValue& p : spec.extra_attribs)
        h.attributes.emplace_back(p.name().string(), p.get_string());
    return h;
}

std::string ReadParts(const std::string& path, PixelSink sink, void* context,
                      std::vector<PartHeader>* headers) {
    try {
        auto in = OIIO::ImageInput::open(path);
        if (!in) return OneLine(OIIO::geterror());
        for (int part = 0; in->seek_subimage(part, 0); ++part) {
            const OIIO::ImageSpec spec = in->spec();
            PartHeader header = Describe(spec);
            if (sink) {
                std::string error;
                float* pixels = sink(context, header, &error);
                if (!pixels) return error;
                if (!in->read_image(part, 0, 0, spec.nchannels, OIIO::TypeFloat, pixels)) {
                    return (part > 0 ? "cannot read pixels of part " + std::to_string(part)
                                     : std::string("cannot read pixels")) +
                           ": " + OneLine(in->geterror());
                }
            }
            if (headers) headers->push_back(std::move(header));
        }
        // A failed seek past the last part sets an error we do not care about.
        (void)in->geterror();
        return {};
    } catch (const std::exception& e) {
        return OneLine(e.what());
    }
}

const Api kApi = {kAbiVersion, &Version, &SetLimits, &Extensions, &ReadParts};

}  // namespace
}  // namespace smear::image::plugin

extern "C" __attribute__((visibility("default"))) const smear::image::plugin::Api*
smear_oiio_plugin_api() {
    return &smear::image::plugin::kApi;
}
