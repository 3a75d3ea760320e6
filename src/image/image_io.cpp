#include "image/image_io.h"

#include <ImfChannelList.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <system_error>

#include "image/exr_file.h"
#include "image/oiio_plugin.h"
#include "util/checked_write.h"

namespace smear::image {

int Image::ChannelIndex(const std::string& name) const {
    for (std::size_t c = 0; c < channels.size(); ++c)
        if (channels[c] == name) return static_cast<int>(c);
    return -1;
}

Image MakeImage(int width, int height, std::vector<std::string> channels) {
    Image image;
    image.width = width;
    image.height = height;
    image.channels = std::move(channels);
    image.pixels.assign(
        static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * image.channels.size(),
        0.0f);
    return image;
}

ImageReadError::ImageReadError(const std::string& path, const std::string& message)
    : std::runtime_error(fmt::format("{}: {}", path, message)), path_(path) {}

ImageWriteError::ImageWriteError(const std::string& path, const std::string& message)
    : std::runtime_error(fmt::format("{}: cannot write: {}", path, message)) {}

std::string HeaderLimitError(std::int64_t width, std::int64_t height, std::int64_t channels,
                             int part, const ReadLimits& limits) {
    const std::string where = part > 0 ? fmt::format(" (part {})", part) : std::string();
    constexpr std::int64_t kMaxSide = std::numeric_limits<int>::max();
    if (width <= 0 || height <= 0 || channels <= 0 || width > kMaxSide || height > kMaxSide)
        return fmt::format("invalid header{}: {}x{} pixels, {} channels", where, width, height,
                           channels);
    if (channels > limits.max_channels)
        return fmt::format("header{} claims {} channels, over the limit of {}", where, channels,
                           limits.max_channels);
    // Saturated: a huge --max-image-mb must not overflow into a small limit.
    const std::int64_t limit_bytes =
        limits.max_image_mb > (std::numeric_limits<std::int64_t>::max() >> 20)
            ? std::numeric_limits<std::int64_t>::max()
            : std::max<std::int64_t>(limits.max_image_mb, 0) << 20;
    const std::int64_t pixel_bytes = channels * static_cast<std::int64_t>(sizeof(float));
    // Divided rather than multiplied out, so no product can overflow:
    // width > floor(floor(L / p) / h) exactly when width * h * p > L.
    if (width > limit_bytes / pixel_bytes / height) {
        const long double megabytes = static_cast<long double>(width) *
                                      static_cast<long double>(height) *
                                      static_cast<long double>(pixel_bytes) / (1024.0L * 1024.0L);
        return fmt::format(
            "image{} is {}x{} with {} channels ({} MB as float), over the limit of {} MB (raise "
            "it with --max-image-mb)",
            where, width, height, channels, static_cast<std::int64_t>(std::ceil(megabytes)),
            limits.max_image_mb);
    }
    return {};
}

namespace {

void CheckIsFile(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw ImageReadError(path, "no such file");
    if (std::filesystem::is_directory(status))
        throw ImageReadError(path, "is a directory, expected an image file");
}

const plugin::Api& PluginFor(const std::string& path) {
    try {
        return OiioPlugin(path);
    } catch (const std::runtime_error& e) {
        // OiioPlugin's message starts with the path already.
        const std::string what = e.what();
        throw ImageReadError(path, what.substr(std::min(what.size(), path.size() + 2)));
    }
}

// Decodes into Images through the plugin, checking each header first.
struct PluginRead {
    const ReadLimits* limits;
    int max_parts;
    std::vector<Image> images;

    static float* Sink(void* context, const plugin::PartHeader& h, std::string* error) {
        auto* self = static_cast<PluginRead*>(context);
        const int part = static_cast<int>(self->images.size());
        if (part >= self->max_parts) {
            *error = "";  // enough parts: stop without an error
            return nullptr;
        }
        const std::string where = part > 0 ? fmt::format(" (part {})", part) : std::string();
        if (h.deep)
            *error = "deep images are not supported" + where;
        else if (h.depth > 1)
            *error = "volume images are not supported" + where;
        else
            *error =
                HeaderLimitError(h.width, h.height, static_cast<std::int64_t>(h.channels.size()),
                                 part, *self->limits);
        if (!error->empty()) return nullptr;
        Image image = MakeImage(h.width, h.height, h.channels);
        image.x_origin = h.x_origin;
        image.y_origin = h.y_origin;
        image.part_name = h.part_name;
        for (const auto& [name, value] : h.attributes) image.attributes[name] = value;
        self->images.push_back(std::move(image));
        return self->images.back().pixels.data();
    }
};

std::vector<Image> ReadParts(const std::string& path, const ReadLimits& limits, int max_parts) {
    CheckIsFile(path);
    if (exr::IsExrFile(path)) return exr::ReadParts(path, limits, max_parts);
    const plugin::Api& api = PluginFor(path);
    // OpenImageIO's own limits too, for the readers that honour them; our
    // check in the sink covers every format.
    SetOiioLimits(limits.max_image_mb, limits.max_channels);
    PluginRead read{&limits, max_parts, {}};
    const std::string error = api.read(path, &PluginRead::Sink, &read, nullptr);
    if (!error.empty()) throw ImageReadError(path, error);
    if (read.images.empty()) throw ImageReadError(path, "file holds no images");
    return std::move(read.images);
}

}  // namespace

std::vector<Image> ReadImageParts(const std::string& path, const ReadLimits& limits) {
    return ReadParts(path, limits, std::numeric_limits<int>::max());
}

Image ReadFirstImagePart(const std::string& path, const ReadLimits& limits) {
    return std::move(ReadParts(path, limits, 1).front());
}

ImageHeader ReadImageHeader(const std::string& path) {
    CheckIsFile(path);
    if (exr::IsExrFile(path)) return exr::ReadHeader(path);
    std::vector<plugin::PartHeader> headers;
    const std::string error = PluginFor(path).read(path, nullptr, nullptr, &headers);
    if (!error.empty()) throw ImageReadError(path, error);
    if (headers.empty()) throw ImageReadError(path, "file holds no images");
    return {headers[0].width, headers[0].height,
            static_cast<std::int64_t>(headers[0].channels.size())};
}

bool IsReadableImageExtension(const std::string& extension, const std::string& for_file) {
    std::string ext = extension;
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == "exr") return true;
    static std::once_flag once;
    static std::set<std::string> known;
    const plugin::Api& api = OiioPlugin(for_file);
    std::call_once(once, [&] {
        for (std::string& e : api.extensions()) known.insert(std::move(e));
    });
    return known.count(ext) > 0;
}

void WriteFloatExr(const std::string& path, std::span<const Image> parts) {
    if (parts.empty()) throw ImageWriteError(path, "no images to write");
    try {
        std::vector<exr::OutputPart> out;
        for (std::size_t i = 0; i < parts.size(); ++i) {
            const Image& image = parts[i];
            if (image.width <= 0 || image.height <= 0 || image.channels.empty() ||
                image.pixels.size() != static_cast<std::size_t>(image.width) *
                                           static_cast<std::size_t>(image.height) *
                                           image.channels.size())
                throw ImageWriteError(path, fmt::format("part {}: {} values for {}x{} pixels and "
                                                        "{} channels",
                                                        i, image.pixels.size(), image.width,
                                                        image.height, image.channels.size()));
            exr::OutputPart part{exr::MakeHeader(image.width, image.height, image.x_origin,
                                                 image.y_origin, Imf::ZIP_COMPRESSION),
                                 {}};
            for (const auto& [name, value] : image.attributes) {
                if (part.header.find(name) != part.header.end()) continue;
                // Integers stay integers so a reader asking for an int "spp" gets one.
                int as_int = 0;
                const char* end = value.data() + value.size();
                const auto [ptr, err] = std::from_chars(value.data(), end, as_int);
                if (err == std::errc() && ptr == end && !value.empty())
                    part.header.insert(name, Imf::IntAttribute(as_int));
                else
                    part.header.insert(name, Imf::StringAttribute(value));
            }
            // Multi-part files need a name per part; OpenImageIO named them so.
            if (!image.part_name.empty())
                part.header.setName(image.part_name);
            else if (parts.size() > 1)
                part.header.setName(fmt::format("subimage{:02d}", i));
            const std::size_t stride = sizeof(float) * image.channels.size();
            const Imath::Box2i window = part.header.dataWindow();
            for (std::size_t c = 0; c < image.channels.size(); ++c) {
                part.header.channels().insert(image.channels[c], Imf::Channel(Imf::FLOAT));
                part.frame_buffer.insert(
                    image.channels[c],
                    Imf::Slice::Make(Imf::FLOAT, image.pixels.data() + c, window, stride,
                                     stride * static_cast<std::size_t>(image.width)));
            }
            out.push_back(std::move(part));
        }
        WriteFileChecked(path, exr::Encode(out));
    } catch (const ImageWriteError&) {
        throw;
    } catch (const std::system_error& e) {
        throw ImageWriteError(path, e.code().message());
    } catch (const std::exception& e) {
        throw ImageWriteError(path, e.what());
    }
}

}  // namespace smear::image
