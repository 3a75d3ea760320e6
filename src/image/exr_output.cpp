#include "image/exr_output.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "image/exr_file.h"
#include "util/checked_write.h"

namespace smear::image {
namespace {

std::runtime_error WriteError(const std::string& path, const std::string& message) {
    return std::runtime_error("cannot write " + path + ": " + message);
}

// The EXR attribute types OpenImageIO wrote for each value type: int, float,
// double, string and m44f, so readers asking for the old types still get them.
void SetAttribute(Imf::Header& header, const ExrAttribute& a) {
    std::visit(
        [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, int>) {
                header.insert(a.name, Imf::IntAttribute(v));
            } else if constexpr (std::is_same_v<T, float>) {
                header.insert(a.name, Imf::FloatAttribute(v));
            } else if constexpr (std::is_same_v<T, double>) {
                header.insert(a.name, Imf::DoubleAttribute(v));
            } else if constexpr (std::is_same_v<T, std::string>) {
                header.insert(a.name, Imf::StringAttribute(v));
            } else {
                Imath::M44f m;
                std::memcpy(&m[0][0], v.data(), sizeof(float) * 16);
                header.insert(a.name, Imf::M44fAttribute(m));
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

    auto fail = [&](const std::string& message) {
        fs::remove(temporary, ec);
        return WriteError(path, message);
    };
    {
        std::vector<unsigned char> encoded;
        try {
            exr::OutputPart part{exr::MakeHeader(frame.width, frame.height, 0, 0,
                                                 exr::ParseCompression(frame.compression)),
                                 {}};
            for (const ExrAttribute& a : frame.attributes) SetAttribute(part.header, a);
            // Each plane is its own slice, so nothing is interleaved. OpenEXR
            // converts only when reading, so half planes are converted here,
            // rounding to nearest even as OpenImageIO did.
            const Imath::Box2i window = part.header.dataWindow();
            std::vector<std::vector<Imath::half>> half_planes;
            half_planes.reserve(frame.channels.size());
            for (const ExrChannel& c : frame.channels) {
                part.header.channels().insert(c.name,
                                              Imf::Channel(c.half ? Imf::HALF : Imf::FLOAT));
                if (c.half) {
                    half_planes.emplace_back(c.values.begin(), c.values.end());
                    part.frame_buffer.insert(
                        c.name,
                        Imf::Slice::Make(Imf::HALF, half_planes.back().data(), window,
                                         sizeof(Imath::half),
                                         sizeof(Imath::half) * static_cast<size_t>(frame.width)));
                } else {
                    part.frame_buffer.insert(
                        c.name, Imf::Slice::Make(Imf::FLOAT, c.values.data(), window, sizeof(float),
                                                 sizeof(float) * static_cast<size_t>(frame.width)));
                }
            }
            // Encoded in memory, then written with every system call checked:
            // OpenEXR's file writer loses an error at its final flush (a full
            // disk, ulimit -f) and would leave a short file that looks written.
            encoded = exr::Encode({part});
        } catch (const std::exception& e) {
            throw fail(e.what());
        }
        try {
            WriteFileChecked(temporary.string(), encoded);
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
