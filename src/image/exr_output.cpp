#include "image/exr_output.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "util/checked_write.h"

namespace smear::image {
namespace {

std::runtime_error WriteError(const std::string& path, const std::string& message) {
    return std::runtime_error("cannot write " + path + ": " + message);
}

void SetAttribute(OIIO::ImageSpec& spec, const ExrAttribute& a) {
    std::visit(
        [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, int>) {
                spec.attribute(a.name, v);
            } else if constexpr (std::is_same_v<T, float>) {
                spec.attribute(a.name, v);
            } else if constexpr (std::is_same_v<T, double>) {
                spec.attribute(a.name, OIIO::TypeDesc::DOUBLE, &v);
            } else if constexpr (std::is_same_v<T, std::string>) {
                spec.attribute(a.name, v);
            } else {
                spec.attribute(a.name, OIIO::TypeMatrix44, v.data());
            }
        },
        a.value);
}

}  // namespace

void WriteExrAtomic(const std::string& path, const ExrFrame& frame) {
    namespace fs = std::filesystem;
    if (frame.width <= 0 || frame.height <= 0 || frame.channels.empty())
        throw WriteError(path, "empty image");
    const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
    for (const ExrChannel& c : frame.channels)
        if (c.values.size() != pixels)
            throw WriteError(path, "channel " + c.name + " has " + std::to_string(c.values.size()) +
                                       " values, expected " + std::to_string(pixels));

    const fs::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) {
        fs::create_directories(target.parent_path(), ec);
        if (ec) throw WriteError(path, "cannot create folder " + target.parent_path().string() + ": " + ec.message());
    }
    // Same folder, so rename() is atomic; hidden and pid-tagged so concurrent
    // writers and directory listings never see it as a frame.
    const fs::path temporary = target.parent_path() /
        ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) + ".exr");

    const int nchannels = static_cast<int>(frame.channels.size());
    OIIO::ImageSpec spec(frame.width, frame.height, nchannels, OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    spec.channelformats.clear();
    bool any_half = false;
    for (const ExrChannel& c : frame.channels) {
        spec.channelnames.push_back(c.name);
        spec.channelformats.push_back(c.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
        any_half = any_half || c.half;
    }
    spec.alpha_channel = -1;
    spec.z_channel = -1;
    for (int i = 0; i < nchannels; ++i) {
        if (frame.channels[i].name == "A") spec.alpha_channel = i;
        if (frame.channels[i].name == "Z") spec.z_channel = i;
    }
    spec.attribute("compression", frame.compression);
    for (const ExrAttribute& a : frame.attributes) SetAttribute(spec, a);
    (void)any_half;

    // Interleave once; OIIO converts each channel to its stored format.
    std::vector<float> interleaved(pixels * static_cast<size_t>(nchannels));
    for (size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < nchannels; ++c)
            interleaved[p * static_cast<size_t>(nchannels) + static_cast<size_t>(c)] =
                frame.channels[c].values[p];

    auto fail = [&](const std::string& message) {
        fs::remove(temporary, ec);
        return WriteError(path, message);
    };
    {
        auto out = OIIO::ImageOutput::create("openexr");
        if (!out) throw fail("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
        // Encoded in memory, then written with every system call checked: the
        // OpenEXR writer loses an error at its final flush (a full disk,
        // ulimit -f) and would leave a short file that looks written.
        OIIO::Filesystem::IOVecOutput encoded;
        if (!out->set_ioproxy(&encoded) || !out->open(temporary.string(), spec))
            throw fail(out->geterror());
        if (!out->write_image(OIIO::TypeDesc::FLOAT, interleaved.data())) {
            const std::string message = out->geterror();
            out->close();
            throw fail(message);
        }
        if (!out->close()) throw fail(out->geterror());
        try {
            WriteFileChecked(temporary.string(), encoded.buffer());
        } catch (const std::system_error& e) {
            throw fail(e.code().message());
        }
    }
    fs::rename(temporary, target, ec);
    if (ec) throw fail("cannot rename " + temporary.string() + " into place: " + ec.message());
}

void Fnv1a64::Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
        hash_ ^= bytes[i];
        hash_ *= 0x100000001b3ull;
    }
}

void Fnv1a64::AddFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        Add(path);
        return;
    }
    char buffer[1 << 16];
    while (in) {
        in.read(buffer, sizeof(buffer));
        Add(buffer, static_cast<std::size_t>(in.gcount()));
    }
}

std::string Fnv1a64::Hex() const {
    char text[17];
    std::snprintf(text, sizeof(text), "%016llx", hash_);
    return text;
}

}  // namespace smear::image
