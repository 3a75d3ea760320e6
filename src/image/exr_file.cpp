#include "image/exr_file.h"

#include <ImfBoxAttribute.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfCompressionAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfIO.h>
#include <ImfInputPart.h>
#include <ImfIntAttribute.h>
#include <ImfLineOrderAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfMultiPartInputFile.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfThreading.h>
#include <ImfVecAttribute.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

namespace smear::image::exr {
namespace {

// OpenImageIO ran OpenEXR's codecs on every core; so do we, set once.
void UseAllCores() {
    static std::once_flag once;
    std::call_once(once, [] {
        const unsigned cores = std::thread::hardware_concurrency();
        Imf::setGlobalThreadCount(static_cast<int>(std::max(cores, 1u)));
    });
}

std::string OneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (char& ch : text)
        if (ch == '\n') ch = ' ';
    return text.empty() ? std::string("unknown OpenEXR error") : text;
}

// An OpenEXR output stream into memory. OpenEXR seeks back to fill in the
// chunk offset table, so writes may land before the end.
class VectorOStream : public Imf::OStream {
public:
    VectorOStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        const std::size_t end = static_cast<std::size_t>(position_) + static_cast<std::size_t>(n);
        if (end > bytes_.size()) bytes_.resize(end);
        std::memcpy(bytes_.data() + position_, c, static_cast<std::size_t>(n));
        position_ = end;
    }
    uint64_t tellp() override { return position_; }
    void seekp(uint64_t pos) override { position_ = pos; }
    std::vector<unsigned char> Take() { return std::move(bytes_); }

private:
    std::vector<unsigned char> bytes_;
    uint64_t position_ = 0;
};

// OpenImageIO 2.4's channel order, which smear's Image and `smear diff` have
// always seen: channels grouped by layer (the name up to the last '.', no
// layer first), within a layer the reserved names first in a fixed order
// (R, G, B, ... A, ... Z; or X, Y, Z in a layer that has X and Y or Z, such as
// N.X/N.Y/N.Z), then the rest by name. Names compare case-insensitively.
bool SameName(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

int ReservedRank(std::string_view suffix, bool xyz_layer) {
    static constexpr std::array<const char*, 20> kUsual = {
        "R",     "Red", "G",  "Green", "B",  "Blue", "Y",  "real", "imag",  "A",
        "Alpha", "AR",  "RA", "AG",    "GA", "AB",   "BA", "Z",    "Depth", "Zback"};
    static constexpr std::array<const char*, 21> kXyz = {
        "R", "Red",   "G",  "Green", "B",  "Blue", "X",  "Y",  "Z",     "real", "imag",
        "A", "Alpha", "AR", "RA",    "AG", "GA",   "AB", "BA", "Depth", "Zback"};
    const auto rank = [&](const auto& names) {
        for (std::size_t i = 0; i < names.size(); ++i)
            if (SameName(suffix, names[i])) return static_cast<int>(i);
        return 10000;
    };
    return xyz_layer ? rank(kXyz) : rank(kUsual);
}

std::vector<std::string> OiioChannelOrder(const Imf::ChannelList& list) {
    struct Entry {
        std::string name, layer, suffix;
        int rank = 0;
    };
    std::vector<Entry> entries;
    for (auto it = list.begin(); it != list.end(); ++it) {
        Entry e;
        e.name = it.name();
        const std::size_t dot = e.name.rfind('.');
        e.layer = dot == std::string::npos ? std::string() : e.name.substr(0, dot + 1);
        e.suffix = dot == std::string::npos ? e.name : e.name.substr(dot + 1);
        entries.push_back(std::move(e));
    }
    for (Entry& e : entries) {
        const auto layer_has = [&](const char* suffix) {
            return std::any_of(entries.begin(), entries.end(), [&](const Entry& o) {
                return o.layer == e.layer && SameName(o.suffix, suffix);
            });
        };
        const bool xyz = layer_has("X") && (layer_has("Y") || layer_has("Z"));
        e.rank = ReservedRank(e.suffix, xyz);
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        if (a.layer != b.layer) return a.layer < b.layer;
        if (a.rank != b.rank) return a.rank < b.rank;
        return a.suffix < b.suffix;
    });
    std::vector<std::string> names;
    for (const Entry& e : entries) names.push_back(e.name);
    return names;
}

constexpr std::array<std::pair<const char*, Imf::Compression>, 10> kCompressions = {{
    {"none", Imf::NO_COMPRESSION},
    {"rle", Imf::RLE_COMPRESSION},
    {"zips", Imf::ZIPS_COMPRESSION},
    {"zip", Imf::ZIP_COMPRESSION},
    {"piz", Imf::PIZ_COMPRESSION},
    {"pxr24", Imf::PXR24_COMPRESSION},
    {"b44", Imf::B44_COMPRESSION},
    {"b44a", Imf::B44A_COMPRESSION},
    {"dwaa", Imf::DWAA_COMPRESSION},
    {"dwab", Imf::DWAB_COMPRESSION},
}};

template <typename T>
std::string JoinValues(const T* values, int count) {
    std::string text;
    for (int i = 0; i < count; ++i) text += (i ? ", " : "") + fmt::format("{}", values[i]);
    return text;
}

// An attribute's value as text, or nothing for a type smear has no use for.
std::optional<std::string> AttributeText(const Imf::Attribute& a) {
    if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a)) return s->value();
    if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&a))
        return fmt::format("{}", i->value());
    if (const auto* f = dynamic_cast<const Imf::FloatAttribute*>(&a))
        return fmt::format("{}", f->value());
    if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&a))
        return fmt::format("{}", d->value());
    if (const auto* m = dynamic_cast<const Imf::M44fAttribute*>(&a))
        return JoinValues(&m->value()[0][0], 16);
    if (const auto* m = dynamic_cast<const Imf::M44dAttribute*>(&a))
        return JoinValues(&m->value()[0][0], 16);
    if (const auto* m = dynamic_cast<const Imf::M33fAttribute*>(&a))
        return JoinValues(&m->value()[0][0], 9);
    if (const auto* v = dynamic_cast<const Imf::V2fAttribute*>(&a))
        return JoinValues(&v->value()[0], 2);
    if (const auto* v = dynamic_cast<const Imf::V2iAttribute*>(&a))
        return JoinValues(&v->value()[0], 2);
    if (const auto* v = dynamic_cast<const Imf::V3fAttribute*>(&a))
        return JoinValues(&v->value()[0], 3);
    if (const auto* v = dynamic_cast<const Imf::V3iAttribute*>(&a))
        return JoinValues(&v->value()[0], 3);
    if (const auto* b = dynamic_cast<const Imf::Box2iAttribute*>(&a))
        return fmt::format("{}, {}, {}, {}", b->value().min.x, b->value().min.y, b->value().max.x,
                           b->value().max.y);
    if (const auto* c = dynamic_cast<const Imf::CompressionAttribute*>(&a)) {
        for (const auto& [name, value] : kCompressions)
            if (value == c->value()) return std::string(name);
        return std::nullopt;
    }
    if (const auto* l = dynamic_cast<const Imf::LineOrderAttribute*>(&a)) {
        switch (l->value()) {
            case Imf::INCREASING_Y:
                return std::string("increasingY");
            case Imf::DECREASING_Y:
                return std::string("decreasingY");
            case Imf::RANDOM_Y:
                return std::string("randomY");
            default:
                return std::nullopt;
        }
    }
    if (const auto* sv = dynamic_cast<const Imf::StringVectorAttribute*>(&a)) {
        std::string text;
        for (const std::string& s : sv->value()) text += (text.empty() ? "" : ", ") + s;
        return text;
    }
    return std::nullopt;
}

// The header's layout rather than its metadata: Image has fields for these.
bool IsStructural(const std::string& name) {
    static constexpr std::array<const char*, 8> kStructural = {
        "channels", "dataWindow", "displayWindow", "name",
        "type",     "version",    "chunkCount",    "tiles"};
    return std::any_of(kStructural.begin(), kStructural.end(),
                       [&](const char* s) { return name == s; });
}

std::string PartWhere(int part) {
    return part > 0 ? fmt::format(" (part {})", part) : std::string();
}

}  // namespace

namespace {

bool HasExrMagic(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[4] = {};
    return in.read(reinterpret_cast<char*>(magic), sizeof(magic)) && magic[0] == 0x76 &&
           magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01;
}

// A *.exr that is not one gets a plain answer rather than OpenEXR's "File is
// not an image file".
void RequireExrMagic(const std::string& path) {
    if (!HasExrMagic(path))
        throw ImageReadError(path,
                             "not an OpenEXR file (it does not start with OpenEXR's "
                             "magic number 76 2f 31 01)");
}

}  // namespace

bool IsExrFile(const std::string& path) {
    if (HasExrMagic(path)) return true;
    std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".exr";
}

Imf::Compression ParseCompression(const std::string& name) {
    for (const auto& [known, value] : kCompressions)
        if (name == known) return value;
    std::string names;
    for (const auto& [known, value] : kCompressions)
        names += (names.empty() ? "" : ", ") + std::string(known);
    throw std::invalid_argument(
        fmt::format("unknown EXR compression \"{}\": expected one of {}", name, names));
}

Imf::Header MakeHeader(int width, int height, int x_origin, int y_origin,
                       Imf::Compression compression) {
    const Imath::Box2i window(Imath::V2i(x_origin, y_origin),
                              Imath::V2i(x_origin + width - 1, y_origin + height - 1));
    Imf::Header header(window, window, 1.0f, Imath::V2f(0.0f, 0.0f), 1.0f, Imf::INCREASING_Y,
                       compression);
    header.setType(Imf::SCANLINEIMAGE);
    // OpenImageIO's writer stamped every file with its DateTime as capDate.
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char date[32];
    std::strftime(date, sizeof(date), "%Y:%m:%d %H:%M:%S", &local);
    header.insert("capDate", Imf::StringAttribute(date));
    return header;
}

std::vector<unsigned char> Encode(const std::vector<OutputPart>& parts) {
    UseAllCores();
    VectorOStream stream;
    if (parts.size() == 1) {
        Imf::OutputFile file(stream, parts[0].header);
        file.setFrameBuffer(parts[0].frame_buffer);
        file.writePixels(parts[0].header.dataWindow().max.y - parts[0].header.dataWindow().min.y +
                         1);
    } else {
        std::vector<Imf::Header> headers;
        for (const OutputPart& p : parts) headers.push_back(p.header);
        Imf::MultiPartOutputFile file(stream, headers.data(), static_cast<int>(headers.size()));
        for (std::size_t i = 0; i < parts.size(); ++i) {
            Imf::OutputPart out(file, static_cast<int>(i));
            out.setFrameBuffer(parts[i].frame_buffer);
            const Imath::Box2i& window = parts[i].header.dataWindow();
            out.writePixels(window.max.y - window.min.y + 1);
        }
    }
    return stream.Take();
}

std::vector<Image> ReadParts(const std::string& path, const ReadLimits& limits, int max_parts) {
    RequireExrMagic(path);
    UseAllCores();
    std::vector<Image> images;
    int part = 0;
    try {
        Imf::MultiPartInputFile file(path.c_str());
        const int parts = std::min(file.parts(), max_parts);
        for (part = 0; part < parts; ++part) {
            const Imf::Header& header = file.header(part);
            if (header.hasType() && Imf::isDeepData(header.type()))
                throw ImageReadError(path, "deep images are not supported" + PartWhere(part));
            const Imath::Box2i window = header.dataWindow();
            // In 64 bits: a hostile window spans more than 2^31 pixels.
            const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
            const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
            std::int64_t nchannels = 0;
            for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
                ++nchannels;
                if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
                    throw ImageReadError(
                        path, fmt::format("channel {}{} is subsampled, which is not supported",
                                          it.name(), PartWhere(part)));
            }
            if (const std::string why = HeaderLimitError(width, height, nchannels, part, limits);
                !why.empty())
                throw ImageReadError(path, why);

            Image image = MakeImage(static_cast<int>(width), static_cast<int>(height),
                                    OiioChannelOrder(header.channels()));
            image.x_origin = window.min.x;
            image.y_origin = window.min.y;
            if (header.hasName()) image.part_name = header.name();
            for (auto it = header.begin(); it != header.end(); ++it) {
                if (IsStructural(it.name())) continue;
                if (auto text = AttributeText(it.attribute())) image.attributes[it.name()] = *text;
            }
            const std::size_t stride = sizeof(float) * image.channels.size();
            Imf::FrameBuffer frame_buffer;
            for (std::size_t c = 0; c < image.channels.size(); ++c)
                frame_buffer.insert(
                    image.channels[c],
                    Imf::Slice::Make(Imf::FLOAT, image.pixels.data() + c, window, stride,
                                     stride * static_cast<std::size_t>(width)));
            Imf::InputPart in(file, part);
            in.setFrameBuffer(frame_buffer);
            try {
                in.readPixels(window.min.y, window.max.y);
            } catch (const std::exception& e) {
                throw ImageReadError(
                    path, fmt::format("cannot read pixels{}: {}",
                                      part > 0 ? fmt::format(" of part {}", part) : std::string(),
                                      OneLine(e.what())));
            }
            images.push_back(std::move(image));
        }
    } catch (const ImageReadError&) {
        throw;
    } catch (const std::exception& e) {
        throw ImageReadError(path, OneLine(e.what()) + PartWhere(part));
    }
    if (images.empty()) throw ImageReadError(path, "file holds no images");
    return images;
}

ImageHeader ReadHeader(const std::string& path) {
    RequireExrMagic(path);
    try {
        Imf::MultiPartInputFile file(path.c_str());
        if (file.parts() < 1) throw ImageReadError(path, "file holds no images");
        const Imf::Header& header = file.header(0);
        const Imath::Box2i window = header.dataWindow();
        ImageHeader out;
        out.width = std::int64_t{window.max.x} - window.min.x + 1;
        out.height = std::int64_t{window.max.y} - window.min.y + 1;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
            ++out.channels;
        return out;
    } catch (const ImageReadError&) {
        throw;
    } catch (const std::exception& e) {
        throw ImageReadError(path, OneLine(e.what()));
    }
}

}  // namespace smear::image::exr
