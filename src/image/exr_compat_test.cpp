// smear writes and reads OpenEXR with OpenEXR itself (exr_file.h). These tests
// hold it to what other tools see: through OpenImageIO, every file must look
// exactly as it did when smear wrote it with OpenImageIO 2.4 (the writers
// below are the old code), and smear must read back what OpenImageIO reads.

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "image/exr_output.h"
#include "image/image_io.h"
#include "image/oiio_plugin.h"
#include "util/test_temp_dir.h"

namespace smear::image {
namespace {

namespace fs = std::filesystem;

// ---- The OpenImageIO writers smear used before (exr_output.cpp, image_io.cpp).

void OldWriteExrFrame(const std::string& path, const ExrFrame& frame) {
    const int nchannels = static_cast<int>(frame.channels.size());
    OIIO::ImageSpec spec(frame.width, frame.height, nchannels, OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    spec.channelformats.clear();
    for (const ExrChannel& c : frame.channels) {
        spec.channelnames.push_back(c.name);
        spec.channelformats.push_back(c.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    }
    spec.alpha_channel = -1;
    spec.z_channel = -1;
    for (int i = 0; i < nchannels; ++i) {
        if (frame.channels[i].name == "A") spec.alpha_channel = i;
        if (frame.channels[i].name == "Z") spec.z_channel = i;
    }
    spec.attribute("compression", frame.compression);
    for (const ExrAttribute& a : frame.attributes)
        std::visit(
            [&](const auto& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, double>)
                    spec.attribute(a.name, OIIO::TypeDesc::DOUBLE, &v);
                else if constexpr (std::is_same_v<T, ExrMatrix>)
                    spec.attribute(a.name, OIIO::TypeMatrix44, v.data());
                else
                    spec.attribute(a.name, v);
            },
            a.value);
    const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
    std::vector<float> interleaved(pixels * static_cast<size_t>(nchannels));
    for (size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < nchannels; ++c)
            interleaved[p * static_cast<size_t>(nchannels) + static_cast<size_t>(c)] =
                frame.channels[c].values[p];
    auto out = OIIO::ImageOutput::create("openexr");
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, interleaved.data())) << out->geterror();
    ASSERT_TRUE(out->close()) << out->geterror();
}

void OldWriteFloatExr(const std::string& path, std::span<const Image> parts) {
    std::vector<OIIO::ImageSpec> specs;
    for (const Image& image : parts) {
        OIIO::ImageSpec spec(image.width, image.height, image.num_channels(), OIIO::TypeFloat);
        spec.x = spec.full_x = image.x_origin;
        spec.y = spec.full_y = image.y_origin;
        spec.channelnames = image.channels;
        spec.alpha_channel = image.ChannelIndex("A");
        spec.attribute("compression", "zip");
        for (const auto& [name, value] : image.attributes) {
            char* end = nullptr;
            const long as_long = std::strtol(value.c_str(), &end, 10);
            if (!value.empty() && *end == '\0')
                spec.attribute(name, static_cast<int>(as_long));
            else
                spec.attribute(name, value);
        }
        if (!image.part_name.empty()) spec.attribute("name", image.part_name);
        specs.push_back(std::move(spec));
    }
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, static_cast<int>(specs.size()), specs.data())) << out->geterror();
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (i > 0) ASSERT_TRUE(out->open(path, specs[i], OIIO::ImageOutput::AppendSubimage));
        ASSERT_TRUE(out->write_image(OIIO::TypeFloat, parts[i].pixels.data())) << out->geterror();
    }
    ASSERT_TRUE(out->close()) << out->geterror();
}

// ---- What OpenImageIO sees in a file.

struct OiioPart {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;
    // name -> "type: value"
    std::map<std::string, std::string> attributes;
};

std::vector<OiioPart> ReadWithOiio(const std::string& path) {
    std::vector<OiioPart> parts;
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return parts;
    for (int i = 0; in->seek_subimage(i, 0); ++i) {
        OiioPart part;
        part.spec = in->spec();
        part.pixels.resize(part.spec.image_pixels() * static_cast<size_t>(part.spec.nchannels));
        EXPECT_TRUE(
            in->read_image(i, 0, 0, part.spec.nchannels, OIIO::TypeFloat, part.pixels.data()))
            << in->geterror();
        for (const OIIO::ParamValue& p : part.spec.extra_attribs)
            part.attributes[p.name().string()] =
                std::string(p.type().c_str()) + ": " + p.get_string();
        parts.push_back(std::move(part));
    }
    return parts;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Everything OpenImageIO reports about the two files is the same, but the
// time each was written.
void ExpectSameThroughOiio(const std::string& old_path, const std::string& new_path) {
    const std::vector<OiioPart> old_parts = ReadWithOiio(old_path);
    const std::vector<OiioPart> new_parts = ReadWithOiio(new_path);
    ASSERT_EQ(old_parts.size(), new_parts.size());
    for (std::size_t i = 0; i < old_parts.size(); ++i) {
        SCOPED_TRACE("part " + std::to_string(i));
        const OIIO::ImageSpec& o = old_parts[i].spec;
        const OIIO::ImageSpec& n = new_parts[i].spec;
        EXPECT_EQ(n.x, o.x);
        EXPECT_EQ(n.y, o.y);
        EXPECT_EQ(n.width, o.width);
        EXPECT_EQ(n.height, o.height);
        EXPECT_EQ(n.full_x, o.full_x);
        EXPECT_EQ(n.full_y, o.full_y);
        EXPECT_EQ(n.full_width, o.full_width);
        EXPECT_EQ(n.full_height, o.full_height);
        EXPECT_EQ(n.tile_width, o.tile_width);
        EXPECT_EQ(n.channelnames, o.channelnames);
        ASSERT_EQ(n.nchannels, o.nchannels);
        for (int c = 0; c < n.nchannels; ++c)
            EXPECT_EQ(n.channelformat(c), o.channelformat(c)) << n.channelnames[c];
        EXPECT_EQ(n.alpha_channel, o.alpha_channel);
        EXPECT_EQ(n.z_channel, o.z_channel);
        std::map<std::string, std::string> old_attributes = old_parts[i].attributes;
        std::map<std::string, std::string> new_attributes = new_parts[i].attributes;
        // The write time: the same attribute and type, its value a clock reading.
        for (auto* attributes : {&old_attributes, &new_attributes}) {
            ASSERT_TRUE(attributes->count("DateTime"));
            EXPECT_EQ(attributes->at("DateTime").rfind("string: ", 0), 0u);
            attributes->erase("DateTime");
        }
        EXPECT_EQ(new_attributes, old_attributes);
        EXPECT_TRUE(SameBits(new_parts[i].pixels, old_parts[i].pixels));
    }
}

// Every value kind a render produces, and those half cannot hold: rounding,
// overflow to infinity, subnormals, NaN.
std::vector<float> Values(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(-2.0f, 10.0f);
    std::vector<float> v(n);
    for (float& x : v) x = u(rng);
    const float special[] = {0.0f,
                             -0.0f,
                             1e-7f,
                             65504.0f,
                             70000.0f,
                             1e-30f,
                             std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity()};
    for (std::size_t i = 0; i < std::size(special) && i < n; ++i) v[i * 3 % n] = special[i];
    return v;
}

ExrFrame RichFrame() {
    ExrFrame f;
    f.width = 9;
    f.height = 4;
    const std::size_t n = 36;
    std::uint64_t seed = 1;
    for (const char* name : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B"})
        f.channels.push_back({name, Values(n, seed++), true});
    for (const char* name : {"Z", "N.X", "N.Y", "N.Z", "motion.X", "motion.Y", "objectId",
                             "R.variance", "G.variance", "B.variance"})
        f.channels.push_back({name, Values(n, seed++), false});
    ExrMatrix m{};
    for (int i = 0; i < 16; ++i)
        m[static_cast<std::size_t>(i)] = 0.25f * static_cast<float>(i) - 1.5f;
    f.attributes = {
        {"spp", 64},
        {"smear/frame", 7},
        {"smear/shutterOpen", 0.0833333333333},
        {"smear/renderTime", 1.5e-3},
        {"smear/exposure", 0.75f},
        {"smear/seed", std::string("12345")},
        {"smear/hash", std::string("c7e0ec4447359452")},
        {"smear/objectId", std::string("index in the scene's objects + 1; 0 = background")},
        {"worldToCamera", m},
        {"worldToNDC", ExrMatrix{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5f, -2, 3, 1}},
    };
    return f;
}

TEST(ExrCompat, RenderedFrameLooksToOiioAsItDidWhenOiioWroteIt) {
    const test::TempDir dir("exr_compat");
    for (const char* compression : {"zip", "piz", "none"}) {
        SCOPED_TRACE(compression);
        ExrFrame frame = RichFrame();
        frame.compression = compression;
        const std::string old_path = (dir / "old.exr").string();
        const std::string new_path = (dir / "new.exr").string();
        OldWriteExrFrame(old_path, frame);
        WriteExrAtomic(new_path, frame);
        ExpectSameThroughOiio(old_path, new_path);
    }
}

std::vector<Image> DiffLikeParts(bool named) {
    std::vector<Image> parts;
    for (int p = 0; p < 2; ++p) {
        Image image = MakeImage(
            5, 3,
            p == 0 ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"Z"});
        image.pixels = Values(image.pixels.size(), 10 + static_cast<std::uint64_t>(p));
        image.x_origin = 3;
        image.y_origin = -2;
        if (named) image.part_name = p == 0 ? "beauty" : "depth";
        image.attributes = {{"spp", "64"}, {"note", "|REF-TEST|"}};
        parts.push_back(std::move(image));
    }
    return parts;
}

TEST(ExrCompat, FloatExrLooksToOiioAsItDidWhenOiioWroteIt) {
    const test::TempDir dir("exr_compat");
    for (const bool named : {true, false}) {
        SCOPED_TRACE(named ? "named parts" : "unnamed parts");
        const std::vector<Image> parts = DiffLikeParts(named);
        const std::string old_path = (dir / "old.exr").string();
        const std::string new_path = (dir / "new.exr").string();
        OldWriteFloatExr(old_path, parts);
        WriteFloatExr(new_path, parts);
        ExpectSameThroughOiio(old_path, new_path);
        // A single part is a single-part file, as before.
        OldWriteFloatExr(old_path, std::span<const Image>(parts.data(), 1));
        WriteFloatExr(new_path, std::span<const Image>(parts.data(), 1));
        ExpectSameThroughOiio(old_path, new_path);
    }
}

// smear's reader gives what OpenImageIO's gave: channel order (R, G, B, A
// first per layer, X Y Z in a vector layer), part names, pixels, and the
// attribute text smear reads (spp, smear/frame, smear/hash).
TEST(ExrCompat, ReaderAgreesWithOiio) {
    const test::TempDir dir("exr_compat");
    const std::string path = (dir / "frame.exr").string();
    ExrFrame frame = RichFrame();
    for (const char* name : {"foo", "P.X", "P.Y", "beauty.Alpha", "beauty.Red", "beauty.Blue",
                             "beauty.Green", "depth.Z", "uv.U", "uv.V", "Zback", "a.b.x"})
        frame.channels.push_back({name, Values(36, 99), false});
    OldWriteExrFrame(path, frame);
    const std::string parts_path = (dir / "parts.exr").string();
    OldWriteFloatExr(parts_path, DiffLikeParts(true));

    for (const std::string& file : {path, parts_path}) {
        SCOPED_TRACE(file);
        const std::vector<OiioPart> expected = ReadWithOiio(file);
        const std::vector<Image> read = ReadImageParts(file);
        ASSERT_EQ(read.size(), expected.size());
        for (std::size_t i = 0; i < read.size(); ++i) {
            const OIIO::ImageSpec& spec = expected[i].spec;
            EXPECT_EQ(read[i].channels, spec.channelnames);
            EXPECT_EQ(read[i].width, spec.width);
            EXPECT_EQ(read[i].height, spec.height);
            EXPECT_EQ(read[i].x_origin, spec.x);
            EXPECT_EQ(read[i].y_origin, spec.y);
            EXPECT_EQ(
                read[i].part_name,
                spec.get_string_attribute("oiio:subimagename", spec.get_string_attribute("name")));
            EXPECT_TRUE(SameBits(read[i].pixels, expected[i].pixels));
            for (const char* name : {"spp", "smear/frame", "smear/hash"}) {
                const OIIO::ParamValue* p = spec.find_attribute(name);
                if (!p) {
                    EXPECT_FALSE(read[i].attributes.count(name)) << name;
                    continue;
                }
                ASSERT_TRUE(read[i].attributes.count(name)) << name;
                EXPECT_EQ(read[i].attributes.at(name), p->get_string()) << name;
            }
        }
    }
    EXPECT_FALSE(OiioPluginLoaded()) << "reading OpenEXR must not load OpenImageIO";
}

// A format only OpenImageIO reads goes through the plugin, and decodes as
// OpenImageIO decodes it.
TEST(ExrCompat, NonExrImagesLoadThroughThePlugin) {
    const test::TempDir dir("exr_compat");
    // Powers of two are exact in Radiance's shared-exponent RGBE.
    const std::vector<float> rgb = {0.5f, 1.0f, 2.0f, 4.0f, 0.25f, 8.0f,
                                    1.0f, 1.0f, 1.0f, 0.0f, 0.0f,  0.0f};
    const std::string hdr = (dir / "sky.hdr").string();
    {
        auto out = OIIO::ImageOutput::create(hdr);
        ASSERT_TRUE(out);
        ASSERT_TRUE(out->open(hdr, OIIO::ImageSpec(2, 2, 3, OIIO::TypeFloat)));
        ASSERT_TRUE(out->write_image(OIIO::TypeFloat, rgb.data()));
        ASSERT_TRUE(out->close());
    }
    EXPECT_FALSE(OiioPluginLoaded());
    const Image image = ReadFirstImagePart(hdr);
    EXPECT_TRUE(OiioPluginLoaded());
    EXPECT_EQ(image.width, 2);
    EXPECT_EQ(image.height, 2);
    EXPECT_EQ(image.channels, (std::vector<std::string>{"R", "G", "B"}));
    EXPECT_EQ(image.pixels, rgb);
    EXPECT_EQ(ReadImageHeader(hdr).width, 2);
    EXPECT_TRUE(IsReadableImageExtension("HDR", hdr));
    EXPECT_FALSE(IsReadableImageExtension("txt", hdr));
}

}  // namespace
}  // namespace smear::image
