#include "image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <limits>
#include <memory>
#include <system_error>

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

namespace {

// OIIO error text often ends in a newline and repeats the file name; keep it
// to one line so our "file: message" stays readable.
std::string OneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (char& ch : text)
        if (ch == '\n') ch = ' ';
    return text.empty() ? std::string("unknown OpenImageIO error") : text;
}

void CheckHeader(const std::string& path, const OIIO::ImageSpec& spec, int part,
                 const ReadLimits& limits) {
    const std::string where = part > 0 ? fmt::format(" (part {})", part) : std::string();
    if (spec.deep) throw ImageReadError(path, "deep images are not supported" + where);
    if (spec.depth > 1) throw ImageReadError(path, "volume images are not supported" + where);
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw ImageReadError(path, fmt::format("invalid header{}: {}x{} pixels, {} channels", where,
                                               spec.width, spec.height, spec.nchannels));
    if (spec.nchannels > limits.max_channels)
        throw ImageReadError(path, fmt::format("header{} claims {} channels, over the limit of {}",
                                               where, spec.nchannels, limits.max_channels));
    // 64-bit products of values each below 2^31 cannot overflow.
    const std::int64_t bytes = static_cast<std::int64_t>(spec.width) * spec.height *
                               spec.nchannels * static_cast<std::int64_t>(sizeof(float));
    const std::int64_t limit_bytes = limits.max_image_mb * 1024 * 1024;
    if (bytes > limit_bytes)
        throw ImageReadError(
            path, fmt::format("image{} is {}x{} with {} channels ({} MB as float), over the limit "
                              "of {} MB (raise it with --max-image-mb)",
                              where, spec.width, spec.height, spec.nchannels,
                              (bytes + 1024 * 1024 - 1) / (1024 * 1024), limits.max_image_mb));
}

std::string PartName(const OIIO::ImageSpec& spec) {
    return spec.get_string_attribute("oiio:subimagename", spec.get_string_attribute("name"));
}

}  // namespace

std::vector<Image> ReadImageParts(const std::string& path, const ReadLimits& limits) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw ImageReadError(path, "no such file");
    if (std::filesystem::is_directory(status))
        throw ImageReadError(path, "is a directory, expected an image file");

    // OIIO also checks these in the readers that honour them; our own check in
    // CheckHeader covers every format.
    OIIO::attribute("limits:imagesize_MB",
                    static_cast<int>(std::min<std::int64_t>(limits.max_image_mb,
                                                            std::numeric_limits<int>::max())));
    OIIO::attribute("limits:channels", limits.max_channels);

    auto in = OIIO::ImageInput::open(path);
    if (!in) throw ImageReadError(path, OneLine(OIIO::geterror()));

    std::vector<Image> parts;
    for (int part = 0; in->seek_subimage(part, 0); ++part) {
        const OIIO::ImageSpec spec = in->spec();
        CheckHeader(path, spec, part, limits);
        Image image = MakeImage(spec.width, spec.height, {});
        image.x_origin = spec.x;
        image.y_origin = spec.y;
        for (int c = 0; c < spec.nchannels; ++c) image.channels.push_back(spec.channel_name(c));
        image.part_name = PartName(spec);
        for (const OIIO::ParamValue& p : spec.extra_attribs)
            image.attributes[p.name().string()] = p.get_string();
        image.pixels.resize(static_cast<std::size_t>(spec.width) *
                            static_cast<std::size_t>(spec.height) *
                            static_cast<std::size_t>(spec.nchannels));
        if (!in->read_image(part, 0, 0, spec.nchannels, OIIO::TypeFloat, image.pixels.data())) {
            throw ImageReadError(
                path, fmt::format("cannot read pixels{}: {}",
                                  part > 0 ? fmt::format(" of part {}", part) : std::string(),
                                  OneLine(in->geterror())));
        }
        parts.push_back(std::move(image));
    }
    // A failed seek past the last part sets an error we do not care about.
    (void)in->geterror();
    if (parts.empty()) throw ImageReadError(path, "file holds no images");
    return parts;
}

void WriteFloatExr(const std::string& path, std::span<const Image> parts) {
    if (parts.empty()) throw ImageWriteError(path, "no images to write");
    std::vector<OIIO::ImageSpec> specs;
    for (const Image& image : parts) {
        OIIO::ImageSpec spec(image.width, image.height, image.num_channels(), OIIO::TypeFloat);
        spec.x = spec.full_x = image.x_origin;
        spec.y = spec.full_y = image.y_origin;
        spec.channelnames = image.channels;
        spec.alpha_channel = image.ChannelIndex("A");
        spec.attribute("compression", "zip");
        for (const auto& [name, value] : image.attributes) {
            // Integers stay integers so a reader asking for an int "spp" gets one.
            int as_int = 0;
            const char* end = value.data() + value.size();
            const auto [ptr, err] = std::from_chars(value.data(), end, as_int);
            if (err == std::errc() && ptr == end && !value.empty())
                spec.attribute(name, as_int);
            else
                spec.attribute(name, value);
        }
        if (!image.part_name.empty()) spec.attribute("name", image.part_name);
        specs.push_back(std::move(spec));
    }
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw ImageWriteError(path, OneLine(OIIO::geterror()));
    if (!out->open(path, static_cast<int>(specs.size()), specs.data()))
        throw ImageWriteError(path, OneLine(out->geterror()));
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (i > 0 && !out->open(path, specs[i], OIIO::ImageOutput::AppendSubimage))
            throw ImageWriteError(path, OneLine(out->geterror()));
        if (!out->write_image(OIIO::TypeFloat, parts[i].pixels.data()))
            throw ImageWriteError(path, OneLine(out->geterror()));
    }
    if (!out->close()) throw ImageWriteError(path, OneLine(out->geterror()));
}

}  // namespace smear::image
