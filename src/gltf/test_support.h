#pragma once
// Small glTF files written by the tests themselves: a JSON document and one
// binary buffer, saved as .gltf with a base64 data URI or as .glb. Each test
// builds exactly the file it needs, so what is in the file is in the test.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "gltf/importer.h"
#include "util/test_temp_dir.h"

namespace smear::gltf::testing {

using nlohmann::json;

// glTF component type codes (§3.6.2.2).
constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125,
              kFloat = 5126;

inline std::string Base64(std::span<const uint8_t> bytes) {
    static const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t n = static_cast<uint32_t>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) n |= static_cast<uint32_t>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) n |= bytes[i + 2];
        out += kAlphabet[(n >> 18) & 63];
        out += kAlphabet[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
    }
    return out;
}

inline int Components(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    return 4;
}

class GltfBuilder {
public:
    GltfBuilder() {
        doc_ = {{"asset", {{"version", "2.0"}}},
                {"scene", 0},
                {"scenes", {{{"nodes", json::array()}}}}};
    }

    json& doc() { return doc_; }
    std::vector<uint8_t>& bin() { return bin_; }

    // Appends `bytes` (4-byte aligned) to the buffer as a new bufferView.
    int AddView(std::span<const uint8_t> bytes, int byte_stride = 0) {
        while (bin_.size() % 4) bin_.push_back(0);
        json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes.size()}};
        if (byte_stride) view["byteStride"] = byte_stride;
        bin_.insert(bin_.end(), bytes.begin(), bytes.end());
        doc_["bufferViews"].push_back(view);
        return static_cast<int>(doc_["bufferViews"].size() - 1);
    }

    template <typename T>
    int AddAccessor(const std::vector<T>& values, int component_type, const std::string& type,
                    bool normalized = false) {
        std::vector<uint8_t> bytes(values.size() * sizeof(T));
        std::memcpy(bytes.data(), values.data(), bytes.size());
        const int view = AddView(bytes);
        json accessor = {{"bufferView", view},
                         {"componentType", component_type},
                         {"count", values.size() / static_cast<size_t>(Components(type))},
                         {"type", type}};
        if (normalized) accessor["normalized"] = true;
        doc_["accessors"].push_back(accessor);
        return static_cast<int>(doc_["accessors"].size() - 1);
    }
    int AddFloats(const std::vector<float>& values, const std::string& type) {
        return AddAccessor(values, kFloat, type);
    }

    // A node, listed among the scene's roots when `root`.
    int AddNode(json node, bool root = true) {
        doc_["nodes"].push_back(std::move(node));
        const int index = static_cast<int>(doc_["nodes"].size() - 1);
        if (root) doc_["scenes"][0]["nodes"].push_back(index);
        return index;
    }

    // A channel animating `path` of `node` in animation `animation` (created
    // as needed), with its own sampler.
    void AddChannel(int animation, int node, const std::string& path,
                    const std::vector<float>& times, int output_accessor,
                    const std::string& interpolation) {
        while (doc_["animations"].size() <= static_cast<size_t>(animation))
            doc_["animations"].push_back(
                {{"channels", json::array()}, {"samplers", json::array()}});
        json& a = doc_["animations"][static_cast<size_t>(animation)];
        const int input = AddFloats(times, "SCALAR");
        a["samplers"].push_back(
            {{"input", input}, {"output", output_accessor}, {"interpolation", interpolation}});
        a["channels"].push_back(
            {{"sampler", a["samplers"].size() - 1}, {"target", {{"node", node}, {"path", path}}}});
    }

    // A triangle mesh with positions only; returns the mesh index.
    int AddTriangleMesh(const std::vector<float>& positions, int material = -1) {
        json primitive = {{"attributes", {{"POSITION", AddFloats(positions, "VEC3")}}}};
        if (material >= 0) primitive["material"] = material;
        doc_["meshes"].push_back({{"primitives", {primitive}}});
        return static_cast<int>(doc_["meshes"].size() - 1);
    }

    // JSON with the buffer embedded as a base64 data URI, or naming
    // `external_buffer` (a file the test writes, or not) when that is set.
    std::string Gltf() const {
        json d = doc_;
        if (!bin_.empty())
            d["buffers"] = {{{"byteLength", bin_.size()},
                             {"uri", external_buffer.empty()
                                         ? "data:application/octet-stream;base64," + Base64(bin_)
                                         : external_buffer}}};
        return d.dump(1);
    }
    std::string external_buffer;

    // GLB (§4.4): 12-byte header, JSON chunk padded with spaces, BIN chunk
    // padded with zeros.
    std::vector<uint8_t> Glb() const {
        json d = doc_;
        std::vector<uint8_t> bin = bin_;
        while (bin.size() % 4) bin.push_back(0);
        if (!bin.empty()) d["buffers"] = {{{"byteLength", bin_.size()}}};
        std::string text = d.dump();
        while (text.size() % 4) text += ' ';
        std::vector<uint8_t> out;
        const auto u32 = [&out](uint32_t v) {
            for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
        };
        const size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
        out.reserve(total);
        for (char c : std::string("glTF")) out.push_back(static_cast<uint8_t>(c));
        u32(2);
        u32(static_cast<uint32_t>(total));
        u32(static_cast<uint32_t>(text.size()));
        u32(0x4E4F534A);
        out.insert(out.end(), text.begin(), text.end());
        if (!bin.empty()) {
            u32(static_cast<uint32_t>(bin.size()));
            u32(0x004E4942);
            out.insert(out.end(), bin.begin(), bin.end());
        }
        return out;
    }

private:
    json doc_;
    std::vector<uint8_t> bin_;
};

inline void WriteBytes(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}
inline void WriteText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::trunc) << text;
}

enum class Container { Gltf, Glb };

// Writes the file into a fresh folder and imports it; messages name it
// "file.gltf" or "file.glb".
inline Import Load(const GltfBuilder& b, Container container, const ImportOptions& options = {}) {
    const test::TempDir dir("gltf_load");
    const std::string name = container == Container::Gltf ? "file.gltf" : "file.glb";
    if (container == Container::Gltf)
        WriteText(dir / name, b.Gltf());
    else
        WriteBytes(dir / name, b.Glb());
    return ImportGltf((dir / name).string(), name, options);
}

}  // namespace smear::gltf::testing
