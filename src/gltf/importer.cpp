#include "gltf/importer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "anim/error.h"
#include "anim/rotation.h"
#include "anim/trs_channels.h"
#include "gltf/accessor.h"
#include "util/text.h"

namespace smear::gltf {
namespace fs = std::filesystem;
using anim::Quat;

namespace {

// ---------------------------------------------------------------------------
// What each attribute and channel may be stored as (glTF 2.0 §3.7.2.1 and
// §3.11 for animations; KHR_mesh_quantization widens positions, texture
// coordinates, translations and scales to integers).

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;

constexpr int kScalar[] = {TINYGLTF_TYPE_SCALAR};
constexpr int kVec2[] = {TINYGLTF_TYPE_VEC2};
constexpr int kVec3[] = {TINYGLTF_TYPE_VEC3};
constexpr int kVec4[] = {TINYGLTF_TYPE_VEC4};
constexpr int kFloatOnly[] = {kFloat};
constexpr int kQuantized[] = {kFloat, kByte, kUByte, kShort, kUShort};
constexpr int kNormalizedAll[] = {kByte, kUByte, kShort, kUShort};
constexpr int kNormalizedSigned[] = {kByte, kShort};
constexpr int kIndexTypes[] = {kUByte, kUShort, kUInt};

const AccessorRule kTimeRule{kScalar, kFloatOnly, {}};
const AccessorRule kVec3ChannelRule{kVec3, kQuantized, kNormalizedAll};
const AccessorRule kRotationRule{kVec4, kFloatOnly, kNormalizedAll};
const AccessorRule kPositionRule{kVec3, kQuantized, kNormalizedAll};
const AccessorRule kNormalRule{kVec3, kFloatOnly, kNormalizedSigned};
const AccessorRule kUvRule{kVec2, kQuantized, kNormalizedAll};
const AccessorRule kIndexRule{kScalar, kIndexTypes, {}};

// Extensions whose content smear reads (or, for KHR_texture_transform, whose
// effect an averaged texture does not depend on).
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_mesh_quantization",
    "KHR_materials_ior",   "KHR_materials_transmission",      "KHR_texture_transform",
};

// A punctual light has no size; smear's sphere lights need one. A centimetre
// is invisible at scene scales in metres yet keeps the radiance finite.
constexpr double kPunctualLightRadius = 0.01;

// Off-diagonal stretch (relative to its largest diagonal entry) above which a
// node matrix is reported as sheared: float32 matrices written from a TRS
// decompose back to within ~1e-7; 1e-5 leaves room for rounding in exporters.
constexpr double kShearTolerance = 1e-5;

// The largest translation or scale a node may reach in world space (its own
// composed with its ancestors'), the limit anim::Track puts on key values:
// squares and products of what the renderer computes from it stay finite.
constexpr double kMaxWorldReach = 1e100;

std::string Quoted(const std::string& name) {
    return "\"" + name + "\"";
}

std::string Vec3Text(const glm::dvec3& v) {
    return fmt::format("[{:.4g}, {:.4g}, {:.4g}]", v.x, v.y, v.z);
}

const tinygltf::Value* Member(const tinygltf::Value& v, const std::string& key) {
    if (!v.IsObject() || !v.Has(key)) return nullptr;
    return &v.Get(key);
}

const tinygltf::Value* Extension(const tinygltf::ExtensionMap& extensions,
                                 const std::string& name) {
    auto it = extensions.find(name);
    return it == extensions.end() ? nullptr : &it->second;
}

double NumberOr(const tinygltf::Value* object, const std::string& key, double fallback) {
    if (!object) return fallback;
    const tinygltf::Value* v = Member(*object, key);
    return v && v->IsNumber() ? v->GetNumberAsDouble() : fallback;
}

double SrgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A float attribute can hold NaN or Inf; Embree and the shading would take
// it as a vertex, so the file is rejected at the first such element.
void CheckFiniteElements(const AccessorValues& a, int accessor, const std::string& what) {
    for (size_t e = 0; e < a.count; ++e)
        for (int c = 0; c < a.components; ++c)
            if (!std::isfinite(a.at(e, c)))
                throw ImportError(
                    fmt::format("{}: element {} is not finite", AccessorName(accessor, what), e));
}

// ---------------------------------------------------------------------------
// GLB container (glTF 2.0 §4.4), checked here so that a truncated or damaged
// file gets a message that says what is wrong with it.

uint32_t ReadU32(std::span<const unsigned char> bytes, size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

void CheckGlb(std::span<const unsigned char> bytes) {
    constexpr size_t kHeader = 12, kChunkHeader = 8;
    constexpr uint32_t kJson = 0x4E4F534A, kBin = 0x004E4942;
    if (bytes.size() < kHeader)
        throw ImportError(
            fmt::format("truncated GLB: {} bytes, less than its 12-byte header", bytes.size()));
    const uint32_t version = ReadU32(bytes, 4);
    const uint32_t length = ReadU32(bytes, 8);
    if (version != 2)
        throw ImportError(fmt::format("GLB container version {}; smear reads version 2", version));
    if (length > bytes.size())
        throw ImportError(fmt::format("truncated GLB: its header says {} bytes, the file has {}",
                                      length, bytes.size()));
    if (length < kHeader + kChunkHeader)
        throw ImportError(fmt::format("GLB length {} leaves no room for the JSON chunk", length));
    const uint32_t json_length = ReadU32(bytes, 12);
    const uint32_t json_type = ReadU32(bytes, 16);
    if (json_type != kJson)
        throw ImportError("GLB: the first chunk is not JSON (chunk type must be 0x4E4F534A)");
    if (json_length == 0 || json_length > length - kHeader - kChunkHeader)
        throw ImportError(
            fmt::format("truncated GLB: the JSON chunk says {} bytes, only {} follow its header",
                        json_length, length - kHeader - kChunkHeader));
    const size_t bin_at = kHeader + kChunkHeader + json_length;
    if (bin_at == length) return;  // no BIN chunk
    if (length - bin_at < kChunkHeader)
        throw ImportError(
            fmt::format("truncated GLB: {} stray bytes after the JSON chunk", length - bin_at));
    const uint32_t bin_length = ReadU32(bytes, bin_at);
    const uint32_t bin_type = ReadU32(bytes, bin_at + 4);
    if (bin_type != kBin) return;  // unknown chunks must be ignored (§4.4.3.1); tinygltf decides
    if (bin_length > length - bin_at - kChunkHeader)
        throw ImportError(
            fmt::format("truncated GLB: the BIN chunk says {} bytes, only {} follow its header",
                        bin_length, length - bin_at - kChunkHeader));
}

// ---------------------------------------------------------------------------

// The largest |value| a sampler takes at any time: Step and Linear stay
// between key values; a cubic Hermite segment's value basis functions sum to
// 1 and its tangent ones are at most 4/27 (bounded by 1 here) times t_d.
template <typename Norm, typename T>
double SamplerReach(const anim::KeySampler<T>& s, Norm norm) {
    double reach = 0.0;
    for (const T& v : s.values) reach = std::max(reach, norm(v));
    if (s.interpolation != anim::SamplerInterpolation::CubicSpline) return reach;
    double tangents = 0.0;
    for (size_t k = 0; k + 1 < s.times.size(); ++k)
        tangents = std::max(tangents, (s.times[k + 1] - s.times[k]) *
                                          (norm(s.out_tangents[k]) + norm(s.in_tangents[k + 1])));
    return reach + tangents;
}

// How far a node's own translation (length) and scale (largest component)
// reach over all time.
std::pair<double, double> LocalReach(const anim::TrsChannels& c) {
    const auto length = [](const glm::dvec3& v) { return glm::length(v); };
    const auto largest = [](const glm::dvec3& v) {
        return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    };
    return {c.translation() ? SamplerReach(*c.translation(), length) : length(c.rest().translation),
            c.scale() ? SamplerReach(*c.scale(), largest) : largest(c.rest().scale)};
}

struct NodeChannels {
    std::optional<anim::Vec3Sampler> translation;
    std::optional<anim::QuatSampler> rotation;
    std::optional<anim::Vec3Sampler> scale;
};

class Importer {
public:
    Importer(const tinygltf::Model& model, std::string path, std::string display_path,
             const ImportOptions& options)
        : model_(model), display_path_(std::move(display_path)), options_(options) {
        out_.path = std::move(path);
    }

    Import Run() {
        CheckExtensions();
        for (int i = -1; i < static_cast<int>(model_.materials.size()); ++i)
            out_.material_names.push_back(MaterialName(i));
        ReadAnimation();
        WalkScene();
        MakeObjects();
        if (options_.load_meshes) AttachMeshes();
        MakeCameras();
        MakeLights();
        WarnAboutIgnored();
        return std::move(out_);
    }

private:
    const tinygltf::Model& model_;
    std::string display_path_;
    ImportOptions options_;
    Import out_;
    std::map<int, NodeChannels> channels_;  // by node
    std::vector<int> order_;                // nodes of the scene, parents first
    std::vector<int> parent_node_;          // by node, -1 for roots and nodes outside the scene
    std::vector<int> object_of_node_;       // by node, -1 outside the scene
    std::vector<std::string> weight_channels_;
    std::map<int, int> mesh_of_gltf_mesh_;
    std::map<int, scene::Material> materials_;
    int64_t triangles_ = 0, vertices_ = 0;  // over the meshes built so far

    void Warn(std::string message) {
        out_.warnings.push_back({Severity::Warning, {display_path_, 0, 0}, std::move(message)});
    }

    std::string NodeText(int node) const {
        const std::string& name = model_.nodes[static_cast<size_t>(node)].name;
        return name.empty() ? fmt::format("node {}", node)
                            : fmt::format("node {} {}", node, Quoted(name));
    }

    std::string MeshText(int mesh) const {
        const std::string& name = model_.meshes[static_cast<size_t>(mesh)].name;
        return name.empty() ? fmt::format("mesh {}", mesh)
                            : fmt::format("mesh {} {}", mesh, Quoted(name));
    }

    void CheckExtensions() {
        for (const std::string& e : model_.extensionsRequired)
            if (!kSupportedExtensions.count(e))
                throw ImportError(
                    fmt::format("the file requires extension {}, which smear cannot read", e));
        std::string ignored;
        for (const std::string& e : model_.extensionsUsed)
            if (!kSupportedExtensions.count(e)) ignored += (ignored.empty() ? "" : ", ") + e;
        if (!ignored.empty()) Warn("ignores the extensions " + ignored);
    }

    // ---- animation ----------------------------------------------------------

    void ReadAnimation() {
        const auto& animations = model_.animations;
        std::vector<std::string> names;
        for (size_t i = 0; i < animations.size(); ++i)
            names.push_back(animations[i].name.empty() ? fmt::format("{}", i) : animations[i].name);
        const auto listing = [&]() {
            if (animations.empty()) return std::string("it has no animations");
            std::string text;
            for (size_t i = 0; i < animations.size(); ++i)
                text += fmt::format("{}{} {}", text.empty() ? "it has " : ", ", i,
                                    animations[i].name.empty() ? std::string("(unnamed)")
                                                               : Quoted(animations[i].name));
            return text;
        };
        int chosen = animations.empty() ? -1 : 0;
        if (options_.animation_name) {
            chosen = -1;
            for (size_t i = 0; i < animations.size(); ++i)
                if (animations[i].name == *options_.animation_name) chosen = static_cast<int>(i);
            if (chosen < 0) {
                std::vector<std::string_view> candidates;
                for (const auto& a : animations) candidates.push_back(a.name);
                throw UnknownAnimation(fmt::format("{} has no animation named {}{}; {}",
                                                   display_path_, Quoted(*options_.animation_name),
                                                   DidYouMean(*options_.animation_name, candidates),
                                                   listing()));
            }
        } else if (options_.animation_index) {
            if (*options_.animation_index < 0 ||
                static_cast<size_t>(*options_.animation_index) >= animations.size())
                throw UnknownAnimation(fmt::format("{} has no animation {}; {}", display_path_,
                                                   *options_.animation_index, listing()));
            chosen = static_cast<int>(*options_.animation_index);
        } else if (animations.size() > 1) {
            Warn(
                fmt::format("plays animation 0 {} of {} ({}); choose one with animation = \"name\" "
                            "or an index",
                            animations[0].name.empty() ? "(unnamed)" : Quoted(animations[0].name),
                            animations.size(), listing()));
        }
        if (chosen < 0) return;
        out_.animation = chosen;
        out_.animation_name = animations[static_cast<size_t>(chosen)].name;
        const tinygltf::Animation& animation = animations[static_cast<size_t>(chosen)];
        const std::string animation_text =
            animation.name.empty() ? fmt::format("animation {}", chosen)
                                   : fmt::format("animation {} {}", chosen, Quoted(animation.name));
        std::set<std::pair<int, std::string>> targets;
        bool any = false;
        for (size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = animation.channels[c];
            const std::string channel_text = fmt::format("{} channel {}", animation_text, c);
            if (channel.target_node < 0) {
                Warn(fmt::format("{} targets no node (its target path is {}); ignored",
                                 channel_text, channel.target_path));
                continue;
            }
            if (static_cast<size_t>(channel.target_node) >= model_.nodes.size())
                throw ImportError(fmt::format("{}: target node {} does not exist (the file has {})",
                                              channel_text, channel.target_node,
                                              model_.nodes.size()));
            const std::string& path = channel.target_path;
            if (path == "weights") {
                weight_channels_.push_back(NodeText(channel.target_node));
                continue;
            }
            if (path != "translation" && path != "rotation" && path != "scale") {
                Warn(
                    fmt::format("{}: unknown target path {}; ignored", channel_text, Quoted(path)));
                continue;
            }
            if (!targets.insert({channel.target_node, path}).second)
                throw ImportError(fmt::format("{}: {} {} is animated twice in one animation",
                                              channel_text, NodeText(channel.target_node), path));
            if (channel.sampler < 0 ||
                static_cast<size_t>(channel.sampler) >= animation.samplers.size())
                throw ImportError(
                    fmt::format("{}: sampler {} does not exist (the animation has {})",
                                channel_text, channel.sampler, animation.samplers.size()));
            const std::string where = fmt::format("{} {} of {}, sampler {}", channel_text, path,
                                                  NodeText(channel.target_node), channel.sampler);
            const tinygltf::AnimationSampler& sampler =
                animation.samplers[static_cast<size_t>(channel.sampler)];
            NodeChannels& node = channels_[channel.target_node];
            double first = 0.0, last = 0.0;
            if (path == "rotation") {
                node.rotation = ReadSampler<Quat>(sampler, where);
                first = node.rotation->times.front();
                last = node.rotation->times.back();
            } else {
                auto s = ReadSampler<glm::dvec3>(sampler, where);
                first = s.times.front();
                last = s.times.back();
                (path == "translation" ? node.translation : node.scale) = std::move(s);
            }
            out_.start_time = any ? std::min(out_.start_time, first) : first;
            out_.end_time = any ? std::max(out_.end_time, last) : last;
            any = true;
        }
    }

    template <typename T>
    anim::KeySampler<T> ReadSampler(const tinygltf::AnimationSampler& sampler,
                                    const std::string& where) {
        anim::KeySampler<T> out;
        if (sampler.interpolation == "LINEAR")
            out.interpolation = anim::SamplerInterpolation::Linear;
        else if (sampler.interpolation == "STEP")
            out.interpolation = anim::SamplerInterpolation::Step;
        else if (sampler.interpolation == "CUBICSPLINE")
            out.interpolation = anim::SamplerInterpolation::CubicSpline;
        else
            throw ImportError(fmt::format("{}: interpolation {} is not LINEAR, STEP or CUBICSPLINE",
                                          where, Quoted(sampler.interpolation)));
        const std::string input_what = "input of " + where;
        const std::string output_what = "output of " + where;
        const AccessorValues input = ReadAccessor(model_, sampler.input, kTimeRule, input_what);
        constexpr bool is_rotation = std::is_same_v<T, Quat>;
        const AccessorValues output = ReadAccessor(
            model_, sampler.output, is_rotation ? kRotationRule : kVec3ChannelRule, output_what);
        const bool cubic = out.interpolation == anim::SamplerInterpolation::CubicSpline;
        const size_t per_key = cubic ? 3 : 1;
        if (output.count != input.count * per_key)
            throw ImportError(fmt::format(
                "{}: {} values for {} key times{} ({} has count {}, {} has count {})", where,
                output.count, input.count,
                cubic ? " (CUBICSPLINE needs 3 per key: in-tangent, value, out-tangent)" : "",
                AccessorName(sampler.output, "output"), output.count,
                AccessorName(sampler.input, "input"), input.count));
        out.times = input.values;
        for (size_t k = 0; k < out.times.size(); ++k) {
            const double t = out.times[k];
            if (!std::isfinite(t))
                throw ImportError(fmt::format("{}: key {} time is not finite",
                                              AccessorName(sampler.input, input_what), k));
            if (k > 0 && !(t > out.times[k - 1]))
                throw ImportError(fmt::format(
                    "{}: key {} time {} is not after key {}'s time {} (key times must increase)",
                    AccessorName(sampler.input, input_what), k, t, k - 1, out.times[k - 1]));
        }
        const auto element = [&output](size_t i) -> T {
            if constexpr (is_rotation)  // glTF stores x, y, z, w
                return Quat(output.at(i, 3), output.at(i, 0), output.at(i, 1), output.at(i, 2));
            else
                return glm::dvec3(output.at(i, 0), output.at(i, 1), output.at(i, 2));
        };
        for (size_t k = 0; k < input.count; ++k) {
            if (cubic) {
                out.in_tangents.push_back(element(3 * k));
                out.values.push_back(element(3 * k + 1));
                out.out_tangents.push_back(element(3 * k + 2));
            } else {
                out.values.push_back(element(k));
            }
        }
        try {
            anim::ValidateSampler(out);
            // ValidateSampler leaves cubic-spline rotations unnormalised, but
            // sampling at or beyond a key normalises its value, so a zero one
            // would throw on every render of that time.
            if constexpr (is_rotation)
                if (cubic)
                    for (size_t k = 0; k < out.values.size(); ++k)
                        anim::NormalizeOrThrow(out.values[k], static_cast<int>(k));
        } catch (const anim::AnimError& e) {
            throw ImportError(
                fmt::format("{}: {}", AccessorName(sampler.output, output_what), e.what()));
        }
        return out;
    }

    // ---- hierarchy ----------------------------------------------------------

    void WalkScene() {
        const size_t n = model_.nodes.size();
        parent_node_.assign(n, -1);
        object_of_node_.assign(n, -1);
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            const int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (static_cast<size_t>(s) >= model_.scenes.size())
                throw ImportError(fmt::format("scene {} does not exist (the file has {})", s,
                                              model_.scenes.size()));
            roots = model_.scenes[static_cast<size_t>(s)].nodes;
        } else {
            // No scene: every node that is nobody's child is a root.
            std::vector<bool> is_child(n, false);
            for (const tinygltf::Node& node : model_.nodes)
                for (int c : node.children)
                    if (c >= 0 && static_cast<size_t>(c) < n)
                        is_child[static_cast<size_t>(c)] = true;
            for (size_t i = 0; i < n; ++i)
                if (!is_child[i]) roots.push_back(static_cast<int>(i));
        }
        std::vector<bool> visited(n, false);
        // Depth first, parents before children, without recursion (a file can
        // nest nodes deeper than a stack).
        std::vector<std::pair<int, int>> stack;  // node, parent
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -1});
        while (!stack.empty()) {
            const auto [node, parent] = stack.back();
            stack.pop_back();
            if (node < 0 || static_cast<size_t>(node) >= n)
                throw ImportError(
                    fmt::format("{} names node {} as a {}, which does not exist (the "
                                "file has {} nodes)",
                                parent < 0 ? std::string("the scene") : NodeText(parent), node,
                                parent < 0 ? "root" : "child", n));
            if (visited[static_cast<size_t>(node)])
                throw ImportError(fmt::format(
                    "{} is reached twice ({}): glTF nodes must form trees, each node with one "
                    "parent and no cycle",
                    NodeText(node),
                    parent < 0 ? std::string("a scene root listed twice")
                               : fmt::format("again as a child of {}", NodeText(parent))));
            visited[static_cast<size_t>(node)] = true;
            parent_node_[static_cast<size_t>(node)] = parent;
            order_.push_back(node);
            const auto& children = model_.nodes[static_cast<size_t>(node)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it)
                stack.push_back({*it, node});
        }
    }

    anim::Transform RestTransform(int index, bool animated) {
        const tinygltf::Node& node = model_.nodes[static_cast<size_t>(index)];
        anim::Transform rest;
        const auto finite = [&](const std::vector<double>& v, const char* what) {
            for (double x : v)
                if (!std::isfinite(x))
                    throw ImportError(fmt::format("{}: {} is not finite", NodeText(index), what));
        };
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16)
                throw ImportError(fmt::format("{}: matrix has {} numbers, not 16", NodeText(index),
                                              node.matrix.size()));
            finite(node.matrix, "matrix");
            const auto m = [&](int column, int row) {
                return node.matrix[static_cast<size_t>(4 * column + row)];
            };
            if (m(0, 3) != 0.0 || m(1, 3) != 0.0 || m(2, 3) != 0.0 || m(3, 3) != 1.0)
                throw ImportError(fmt::format(
                    "{}: matrix is not affine (its last row must be 0, 0, 0, 1)", NodeText(index)));
            glm::dmat3 linear;
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) linear[c][r] = m(c, r);
            anim::PolarDecomposition pd;
            try {
                pd = anim::PolarDecompose(linear);
            } catch (const anim::AnimError&) {
                throw ImportError(
                    fmt::format("{}: matrix is singular (a scale of zero)", NodeText(index)));
            }
            rest.translation = glm::dvec3(m(3, 0), m(3, 1), m(3, 2));
            rest.rotation = anim::QuatFromRotationMatrix(pd.rotation, 1e-6);
            rest.scale = glm::dvec3(pd.stretch[0][0], pd.stretch[1][1], pd.stretch[2][2]);
            const double largest =
                std::max({std::abs(rest.scale.x), std::abs(rest.scale.y), std::abs(rest.scale.z)});
            const double shear = std::max({std::abs(pd.stretch[1][0]), std::abs(pd.stretch[2][0]),
                                           std::abs(pd.stretch[2][1])});
            if (shear > kShearTolerance * largest)
                Warn(
                    fmt::format("{}: matrix shears or scales along rotated axes; smear keeps "
                                "translation, rotation and axis scale only",
                                NodeText(index)));
            if (animated)
                Warn(
                    fmt::format("{} has a matrix and is animated; glTF animates only "
                                "translation/rotation/scale nodes, so the matrix is decomposed",
                                NodeText(index)));
            return rest;
        }
        const auto sized = [&](const std::vector<double>& v, size_t size, const char* what) {
            if (!v.empty() && v.size() != size)
                throw ImportError(fmt::format("{}: {} has {} numbers, not {}", NodeText(index),
                                              what, v.size(), size));
            finite(v, what);
            return !v.empty();
        };
        if (sized(node.translation, 3, "translation"))
            rest.translation =
                glm::dvec3(node.translation[0], node.translation[1], node.translation[2]);
        if (sized(node.scale, 3, "scale"))
            rest.scale = glm::dvec3(node.scale[0], node.scale[1], node.scale[2]);
        if (sized(node.rotation, 4, "rotation")) {
            const Quat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            const double length = std::sqrt(glm::dot(q, q));
            if (!(length > 0.0))
                throw ImportError(fmt::format("{}: rotation has zero length", NodeText(index)));
            rest.rotation = q / length;
        }
        return rest;
    }

    void MakeObjects() {
        std::map<std::string, int> used;                           // name -> first node
        std::map<std::string, std::vector<std::string>> repeated;  // name -> renamed
        // By object: how far its world translation and scale can reach.
        std::vector<std::pair<double, double>> reach;
        for (int node : order_) {
            const tinygltf::Node& n = model_.nodes[static_cast<size_t>(node)];
            std::string name = n.name.empty() ? fmt::format("node{}", node) : n.name;
            // "camera" is how `smear sample --object camera` names the camera.
            if (name == "camera" || used.count(name)) {
                std::string renamed = fmt::format("{}#{}", name, node);
                // An earlier node may already be named "a#2" itself.
                while (used.count(renamed)) renamed += fmt::format("#{}", node);
                repeated[name].push_back(renamed);
                name = std::move(renamed);
            }
            used.emplace(name, node);
            scene::Object object;
            object.name = name;
            object.parent =
                parent_node_[static_cast<size_t>(node)] >= 0
                    ? object_of_node_[static_cast<size_t>(parent_node_[static_cast<size_t>(node)])]
                    : -1;
            object.loc = {display_path_, 0, 0};
            const bool animated = channels_.count(node) > 0;
            const NodeChannels& c = channels_[node];
            try {
                object.channels.emplace(RestTransform(node, animated), c.translation, c.rotation,
                                        c.scale);
            } catch (const anim::AnimError& e) {
                throw ImportError(fmt::format("{}: {}", NodeText(node), e.what()));
            }
            // |R (S t)| <= max|s| |t| and scales multiply, so these bound the
            // world transform at every time; past the limit Compose overflows.
            const auto [translation, scale] = LocalReach(*object.channels);
            const auto [parent_translation, parent_scale] =
                object.parent >= 0 ? reach[static_cast<size_t>(object.parent)]
                                   : std::pair{0.0, 1.0};
            const double world_translation = parent_translation + parent_scale * translation;
            const double world_scale = parent_scale * scale;
            if (!(world_translation <= kMaxWorldReach && world_scale <= kMaxWorldReach))
                throw ImportError(fmt::format(
                    "{}: its translations and scales, composed with its parents', reach {:.3g} "
                    "in world space, beyond {:.0e}",
                    NodeText(node), std::max(world_translation, world_scale), kMaxWorldReach));
            reach.emplace_back(world_translation, world_scale);
            object_of_node_[static_cast<size_t>(node)] = static_cast<int>(out_.objects.size());
            out_.objects.push_back(std::move(object));
            out_.object_nodes.push_back(node);
        }
        for (const auto& [name, renamed] : repeated) {
            std::string list;
            for (const std::string& r : renamed) list += (list.empty() ? "" : ", ") + r;
            Warn(fmt::format(
                "node name {} {}; renamed {}", Quoted(name),
                name == "camera" ? "is reserved for the camera" : "is used more than once", list));
        }
    }

    // The node's transform in world space at `time`, composed up its parents.
    anim::Transform NodeWorld(int node, double time) const {
        anim::Transform world =
            out_.objects[static_cast<size_t>(object_of_node_[static_cast<size_t>(node)])]
                .channels->Evaluate(time);
        for (int p = parent_node_[static_cast<size_t>(node)]; p >= 0;
             p = parent_node_[static_cast<size_t>(p)])
            world = anim::Compose(
                out_.objects[static_cast<size_t>(object_of_node_[static_cast<size_t>(p)])]
                    .channels->Evaluate(time),
                world);
        return world;
    }

    bool ChainIsStatic(int node) const {
        for (int p = node; p >= 0; p = parent_node_[static_cast<size_t>(p)])
            if (!out_.objects[static_cast<size_t>(object_of_node_[static_cast<size_t>(p)])]
                     .channels->IsStatic())
                return false;
        return true;
    }

    // ---- meshes -------------------------------------------------------------

    void AttachMeshes() {
        for (int node : order_) {
            const int mesh = model_.nodes[static_cast<size_t>(node)].mesh;
            if (mesh < 0) continue;
            if (static_cast<size_t>(mesh) >= model_.meshes.size())
                throw ImportError(fmt::format("{}: mesh {} does not exist (the file has {})",
                                              NodeText(node), mesh, model_.meshes.size()));
            auto [it, inserted] = mesh_of_gltf_mesh_.emplace(mesh, -1);
            if (inserted) {
                it->second = static_cast<int>(out_.meshes.size());
                out_.meshes.push_back(BuildMesh(mesh));
            }
            out_.objects[static_cast<size_t>(object_of_node_[static_cast<size_t>(node)])].mesh =
                it->second;
        }
    }

    std::string MaterialName(int index) const {
        if (index < 0) return "default";
        const std::string& name = model_.materials[static_cast<size_t>(index)].name;
        return name.empty() ? fmt::format("material{}", index) : name;
    }

    scene::Mesh BuildMesh(int index) {
        const tinygltf::Mesh& gm = model_.meshes[static_cast<size_t>(index)];
        scene::Mesh mesh;
        mesh.path = fmt::format("{}#meshes/{}", out_.path, index);
        std::map<int, int> slot_of_material;
        const auto is_triangles = [](const tinygltf::Primitive& p) {
            return p.mode == -1 || p.mode == TINYGLTF_MODE_TRIANGLES ||
                   p.mode == TINYGLTF_MODE_TRIANGLE_STRIP || p.mode == TINYGLTF_MODE_TRIANGLE_FAN;
        };
        const auto has = [](const tinygltf::Primitive& p, const char* attribute) {
            return p.attributes.count(attribute) > 0;
        };
        bool mesh_normals = false, mesh_uvs = false, morphs = false;
        for (const tinygltf::Primitive& p : gm.primitives) {
            if (!is_triangles(p) || !has(p, "POSITION")) continue;
            mesh_normals = mesh_normals || has(p, "NORMAL");
            mesh_uvs = mesh_uvs || has(p, "TEXCOORD_0");
        }
        for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
            const tinygltf::Primitive& p = gm.primitives[pi];
            const std::string where = fmt::format("{} primitive {}", MeshText(index), pi);
            morphs = morphs || !p.targets.empty();
            if (!is_triangles(p)) {
                Warn(fmt::format("{}: mode {} (points or lines) is not rendered", where, p.mode));
                continue;
            }
            if (!has(p, "POSITION")) {
                Warn(fmt::format("{} has no POSITION and is not rendered", where));
                continue;
            }
            const AccessorValues positions = ReadAccessor(model_, p.attributes.at("POSITION"),
                                                          kPositionRule, "POSITION of " + where);
            CheckFiniteElements(positions, p.attributes.at("POSITION"), "POSITION of " + where);
            const size_t vertices = positions.count;
            const auto same_count = [&](const AccessorValues& a, int accessor, const char* what) {
                if (a.count != vertices)
                    throw ImportError(
                        fmt::format("{}: {} vertices but POSITION has {}",
                                    AccessorName(accessor, std::string(what) + " of " + where),
                                    a.count, vertices));
            };
            std::optional<AccessorValues> normals, uvs;
            if (has(p, "NORMAL")) {
                normals = ReadAccessor(model_, p.attributes.at("NORMAL"), kNormalRule,
                                       "NORMAL of " + where);
                same_count(*normals, p.attributes.at("NORMAL"), "NORMAL");
                CheckFiniteElements(*normals, p.attributes.at("NORMAL"), "NORMAL of " + where);
            }
            if (has(p, "TEXCOORD_0")) {
                uvs = ReadAccessor(model_, p.attributes.at("TEXCOORD_0"), kUvRule,
                                   "TEXCOORD_0 of " + where);
                same_count(*uvs, p.attributes.at("TEXCOORD_0"), "TEXCOORD_0");
                CheckFiniteElements(*uvs, p.attributes.at("TEXCOORD_0"), "TEXCOORD_0 of " + where);
            }
            std::vector<uint32_t> corners;
            if (p.indices >= 0) {
                const std::string what = "indices of " + where;
                const AccessorValues idx = ReadAccessor(model_, p.indices, kIndexRule, what);
                corners.reserve(idx.count);
                for (size_t i = 0; i < idx.count; ++i) {
                    const double v = idx.values[i];
                    if (v >= static_cast<double>(vertices))
                        throw ImportError(
                            fmt::format("{}: index {} is {}, but there are only {} "
                                        "vertices",
                                        AccessorName(p.indices, what), i, v, vertices));
                    corners.push_back(static_cast<uint32_t>(v));
                }
            } else {
                corners.resize(vertices);
                for (size_t i = 0; i < vertices; ++i) corners[i] = static_cast<uint32_t>(i);
            }
            const std::vector<std::array<uint32_t, 3>> triangles =
                Triangles(p.mode, corners, where);
            const bool flat = mesh_normals && !normals;  // three vertices per triangle
            triangles_ += static_cast<int64_t>(triangles.size());
            vertices_ += static_cast<int64_t>(flat ? 3 * triangles.size() : vertices);
            if (triangles_ > options_.max_triangles)
                throw ImportError(LimitMessage(fmt::format("{}: the file's triangle count", where),
                                               triangles_, options_.max_triangles, "triangles",
                                               limit_flags::kTriangles));
            if (vertices_ > 3 * options_.max_triangles)
                throw ImportError(LimitMessage(
                    fmt::format("{}: the file's vertex count (3 per triangle allowed)", where),
                    vertices_, 3 * options_.max_triangles, "vertices", limit_flags::kTriangles));

            auto [slot, inserted] =
                slot_of_material.emplace(p.material, static_cast<int>(mesh.materials.size()));
            if (inserted) mesh.materials.push_back(MaterialFor(p.material, where));

            const auto position = [&](uint32_t v) {
                return glm::vec3(static_cast<float>(positions.at(v, 0)),
                                 static_cast<float>(positions.at(v, 1)),
                                 static_cast<float>(positions.at(v, 2)));
            };
            const auto uv = [&](uint32_t v) {
                return uvs ? glm::vec2(static_cast<float>(uvs->at(v, 0)),
                                       static_cast<float>(uvs->at(v, 1)))
                           : glm::vec2(0.0f);
            };
            if (flat) {
                // §3.7.2.1: without normals, flat normals; a mesh whose other
                // primitives have normals needs them per vertex, so these
                // triangles get their own vertices.
                for (const auto& t : triangles) {
                    // In double: a float cross product of positions near the
                    // float maximum overflows, and Inf / Inf is a NaN normal.
                    const glm::dvec3 a(position(t[0])), b(position(t[1])), c(position(t[2]));
                    const glm::dvec3 cross = glm::cross(b - a, c - a);
                    const double length = glm::length(cross);
                    const glm::vec3 n = length > 0.0 ? glm::vec3(cross / length) : glm::vec3(0.0f);
                    for (uint32_t v : t) {
                        mesh.indices.push_back(static_cast<uint32_t>(mesh.positions.size()));
                        mesh.positions.push_back(position(v));
                        mesh.normals.push_back(n);
                        if (mesh_uvs) mesh.uvs.push_back(uv(v));
                    }
                    mesh.triangle_materials.push_back(slot->second);
                }
                continue;
            }
            const auto base = static_cast<uint32_t>(mesh.positions.size());
            for (uint32_t v = 0; v < vertices; ++v) {
                mesh.positions.push_back(position(v));
                if (normals)
                    mesh.normals.push_back(glm::vec3(static_cast<float>(normals->at(v, 0)),
                                                     static_cast<float>(normals->at(v, 1)),
                                                     static_cast<float>(normals->at(v, 2))));
                if (mesh_uvs) mesh.uvs.push_back(uv(v));
            }
            for (const auto& t : triangles) {
                for (uint32_t v : t) mesh.indices.push_back(base + v);
                mesh.triangle_materials.push_back(slot->second);
            }
        }
        if (morphs)
            Warn(fmt::format("{}: morph targets are not supported; rendered with its base shape",
                             MeshText(index)));
        if (mesh.materials.empty()) mesh.materials.push_back(MaterialFor(-1, MeshText(index)));
        if (!mesh.positions.empty()) {
            mesh.bounds_lower = mesh.bounds_upper = mesh.positions.front();
            for (const glm::vec3& p : mesh.positions) {
                mesh.bounds_lower = glm::min(mesh.bounds_lower, p);
                mesh.bounds_upper = glm::max(mesh.bounds_upper, p);
            }
        }
        return mesh;
    }

    // §3.7.2.1 topology to a triangle list, winding kept.
    std::vector<std::array<uint32_t, 3>> Triangles(int mode, const std::vector<uint32_t>& c,
                                                   const std::string& where) {
        std::vector<std::array<uint32_t, 3>> t;
        if (mode == -1 || mode == TINYGLTF_MODE_TRIANGLES) {
            if (c.size() % 3 != 0)
                Warn(fmt::format("{}: {} indices is not a multiple of 3; the last {} are dropped",
                                 where, c.size(), c.size() % 3));
            for (size_t i = 0; i + 2 < c.size(); i += 3) t.push_back({c[i], c[i + 1], c[i + 2]});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < c.size(); ++i)
                t.push_back(i % 2 == 0 ? std::array{c[i], c[i + 1], c[i + 2]}
                                       : std::array{c[i + 1], c[i], c[i + 2]});
        } else {  // fan
            for (size_t i = 1; i + 1 < c.size(); ++i) t.push_back({c[i], c[i + 1], c[0]});
        }
        return t;
    }

    // ---- materials ----------------------------------------------------------

    // The linear-space average of a texture's RGB (decoded from sRGB when
    // `srgb`), or nothing when its image could not be decoded.
    std::optional<glm::dvec3> AverageTexture(int texture, bool srgb, const std::string& where) {
        if (texture < 0 || static_cast<size_t>(texture) >= model_.textures.size())
            throw ImportError(fmt::format("{}: texture {} does not exist (the file has {})", where,
                                          texture, model_.textures.size()));
        const int source = model_.textures[static_cast<size_t>(texture)].source;
        if (source < 0 || static_cast<size_t>(source) >= model_.images.size()) {
            Warn(fmt::format("{}: texture {} has no image smear can read; its factor alone is used",
                             where, texture));
            return std::nullopt;
        }
        const tinygltf::Image& image = model_.images[static_cast<size_t>(source)];
        const size_t bytes_per_channel = image.bits == 16 ? 2 : 1;
        const size_t channels = image.component > 0 ? static_cast<size_t>(image.component) : 0;
        const size_t texels =
            image.width > 0 && image.height > 0
                ? static_cast<size_t>(image.width) * static_cast<size_t>(image.height)
                : 0;
        if (texels == 0 || channels == 0 || (image.bits != 8 && image.bits != 16) ||
            image.image.size() != texels * channels * bytes_per_channel) {
            Warn(fmt::format("{}: image {} {}could not be decoded; its factor alone is used", where,
                             source, image.uri.empty() ? "" : Quoted(image.uri) + " "));
            return std::nullopt;
        }
        const double max = image.bits == 16 ? 65535.0 : 255.0;
        const auto channel = [&](size_t texel, size_t c) {
            const size_t at = (texel * channels + std::min(c, channels - 1)) * bytes_per_channel;
            const double v = bytes_per_channel == 2
                                 ? static_cast<double>(image.image[at] | (image.image[at + 1] << 8))
                                 : static_cast<double>(image.image[at]);
            return v / max;
        };
        // One- and two-channel images are grey (plus alpha).
        const size_t colour_channels = channels <= 2 ? 1 : 3;
        glm::dvec3 sum(0.0);
        for (size_t i = 0; i < texels; ++i)
            for (int c = 0; c < 3; ++c) {
                const double v = channel(i, colour_channels == 1 ? 0 : static_cast<size_t>(c));
                sum[c] += srgb ? SrgbToLinear(v) : v;
            }
        return sum / static_cast<double>(texels);
    }

    scene::Material MaterialFor(int index, const std::string& where) {
        auto found = materials_.find(index);
        if (found != materials_.end()) return found->second;
        scene::Material m;
        if (index < 0) {
            m.name = MaterialName(index);  // smear's default diffuse, not glTF's white metal
            return materials_[index] = m;
        }
        if (static_cast<size_t>(index) >= model_.materials.size())
            throw ImportError(fmt::format("{}: material {} does not exist (the file has {})", where,
                                          index, model_.materials.size()));
        const tinygltf::Material& gm = model_.materials[static_cast<size_t>(index)];
        m.name = MaterialName(index);
        m.loc = {display_path_, 0, 0};
        const std::string text = fmt::format("material {} {}", index, Quoted(m.name));
        std::vector<std::string> losses;

        const auto& pbr = gm.pbrMetallicRoughness;
        glm::dvec3 base(1.0);
        if (pbr.baseColorFactor.size() >= 3)
            base =
                glm::dvec3(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]);
        if (pbr.baseColorTexture.index >= 0)
            if (auto avg = AverageTexture(pbr.baseColorTexture.index, true, text)) {
                base *= *avg;
                losses.push_back(fmt::format("baseColorTexture averaged to {}", Vec3Text(*avg)));
            }
        double metallic = pbr.metallicFactor, roughness = pbr.roughnessFactor;
        if (pbr.metallicRoughnessTexture.index >= 0)
            if (auto avg = AverageTexture(pbr.metallicRoughnessTexture.index, false, text)) {
                roughness *= avg->y;  // §3.9.2: green is roughness, blue metalness
                metallic *= avg->z;
                losses.push_back("metallicRoughnessTexture averaged");
            }
        glm::dvec3 emissive(0.0);
        if (gm.emissiveFactor.size() >= 3)
            emissive = glm::dvec3(gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]);
        if (gm.emissiveTexture.index >= 0 && emissive != glm::dvec3(0.0))
            if (auto avg = AverageTexture(gm.emissiveTexture.index, true, text)) {
                emissive *= *avg;
                losses.push_back("emissiveTexture averaged");
            }
        emissive *= NumberOr(Extension(gm.extensions, "KHR_materials_emissive_strength"),
                             "emissiveStrength", 1.0);
        const double transmission = NumberOr(Extension(gm.extensions, "KHR_materials_transmission"),
                                             "transmissionFactor", 0.0);
        if (gm.normalTexture.index >= 0) losses.push_back("normalTexture ignored");
        if (gm.occlusionTexture.index >= 0) losses.push_back("occlusionTexture ignored");
        if (gm.alphaMode != "OPAQUE") losses.push_back("alphaMode " + gm.alphaMode + " ignored");
        if (!IsFinite(base) || !IsFinite(emissive) || !std::isfinite(metallic) ||
            !std::isfinite(roughness))
            throw ImportError(fmt::format("{}: a factor is not finite", text));
        base = glm::clamp(base, glm::dvec3(0.0), glm::dvec3(1.0));

        if (glm::any(glm::greaterThan(emissive, glm::dvec3(0.0)))) {
            m.type = scene::Material::Type::Emissive;
            m.color = base;
            m.emission = glm::max(emissive, glm::dvec3(0.0));
            if (base != glm::dvec3(0.0))
                losses.push_back("emissive: smear emitters reflect nothing, base colour dropped");
        } else if (transmission >= 0.5) {
            m.type = scene::Material::Type::Glass;
            m.color = base;
            m.ior = NumberOr(Extension(gm.extensions, "KHR_materials_ior"), "ior", 1.5);
            // What the renderer's glass divides by (render/bsdf.cpp).
            if (!(m.ior > 0.0) || !std::isfinite(m.ior))
                throw ImportError(fmt::format("{}: KHR_materials_ior ior {} must be finite and > 0",
                                              text, m.ior));
        } else if (metallic >= 0.5) {
            m.type = scene::Material::Type::Metal;
            m.color = base;
            m.roughness = std::clamp(roughness, 0.0, 1.0);  // both GGX alpha = roughness²
        } else {
            m.type = scene::Material::Type::Diffuse;
            m.color = base;
        }
        if (metallic > 0.0 && metallic < 1.0 && metallic != 0.5)
            losses.push_back(fmt::format("metallic {:.3g} rounded to {}", metallic,
                                         metallic >= 0.5 ? "metal" : "diffuse"));
        if (!losses.empty()) {
            std::string list;
            for (const std::string& l : losses) list += (list.empty() ? "" : "; ") + l;
            Warn(fmt::format("{} approximated (smear has no textures or layered materials): {}",
                             text, list));
        }
        return materials_[index] = m;
    }

    // ---- cameras and lights -------------------------------------------------

    void MakeCameras() {
        for (int node : order_) {
            const int index = model_.nodes[static_cast<size_t>(node)].camera;
            if (index < 0) continue;
            if (static_cast<size_t>(index) >= model_.cameras.size())
                throw ImportError(fmt::format("{}: camera {} does not exist (the file has {})",
                                              NodeText(node), index, model_.cameras.size()));
            const tinygltf::Camera& c = model_.cameras[static_cast<size_t>(index)];
            if (c.type != "perspective") {
                Warn(fmt::format(
                    "{}: camera {} is {}; smear renders perspective cameras only, so it "
                    "is not used",
                    NodeText(node), index, c.type));
                continue;
            }
            const double yfov = c.perspective.yfov;
            if (!(yfov > 0.0 && yfov < M_PI))
                throw ImportError(fmt::format("{}: camera {} yfov {} must be in (0, pi) radians",
                                              NodeText(node), index, yfov));
            ImportedCamera imported;
            imported.object = object_of_node_[static_cast<size_t>(node)];
            imported.node_name = out_.objects[static_cast<size_t>(imported.object)].name;
            imported.camera.fov_y = yfov;
            imported.camera.loc = {display_path_, 0, 0};
            imported.aspect_ratio =
                c.perspective.aspectRatio > 0.0 ? c.perspective.aspectRatio : 0.0;
            std::vector<int> chain;
            for (int p = node; p >= 0; p = parent_node_[static_cast<size_t>(p)]) chain.push_back(p);
            for (auto it = chain.rbegin(); it != chain.rend(); ++it)
                imported.camera.node_chain.push_back(
                    *out_.objects[static_cast<size_t>(object_of_node_[static_cast<size_t>(*it)])]
                         .channels);
            out_.cameras.push_back(std::move(imported));
        }
    }

    void MakeLights() {
        for (int node : order_) {
            const tinygltf::Value* ext = Extension(
                model_.nodes[static_cast<size_t>(node)].extensions, "KHR_lights_punctual");
            if (!ext) continue;
            const tinygltf::Value* light_index = Member(*ext, "light");
            if (!light_index || !light_index->IsNumber())
                throw ImportError(
                    fmt::format("{}: KHR_lights_punctual without a light index", NodeText(node)));
            // Not GetNumberAsInt: it casts a real such as 4e25 to int, which is
            // undefined behaviour.
            const double number = light_index->GetNumberAsDouble();
            if (!(number >= 0.0 && number < static_cast<double>(model_.lights.size())) ||
                number != std::floor(number))
                throw ImportError(fmt::format("{}: light {} does not exist (the file has {})",
                                              NodeText(node), number, model_.lights.size()));
            const int index = static_cast<int>(number);
            const tinygltf::Light& l = model_.lights[static_cast<size_t>(index)];
            const std::string text = fmt::format("light {} on {}", index, NodeText(node));
            scene::Light light;
            light.loc = {display_path_, 0, 0};
            light.color = glm::dvec3(1.0);
            if (l.color.size() >= 3) light.color = glm::dvec3(l.color[0], l.color[1], l.color[2]);
            if (!IsFinite(light.color) || !std::isfinite(l.intensity) || l.intensity < 0.0 ||
                glm::any(glm::lessThan(light.color, glm::dvec3(0.0))))
                throw ImportError(
                    fmt::format("{}: colour and intensity must be finite and >= 0", text));
            const double t = out_.start_time;
            const anim::Transform world = NodeWorld(node, t);
            if (!ChainIsStatic(node))
                Warn(
                    fmt::format("{} is animated; smear lights do not move, so it stays where it is "
                                "at time {}",
                                text, t));
            if (l.type == "directional") {
                light.type = scene::Light::Type::Directional;
                // Lights shine down their node's -Z; intensity is in lux (lm/m²),
                // read as irradiance in W/m².
                const glm::dvec3 d = anim::Rotate(world.rotation, glm::dvec3(0.0, 0.0, -1.0));
                light.direction = glm::normalize(d);
                light.irradiance = l.intensity;
            } else if (l.type == "point" || l.type == "spot") {
                if (l.type == "spot")
                    Warn(
                        fmt::format("{} is a spot light; smear has no cones, so it shines in every "
                                    "direction",
                                    text));
                light.type = scene::Light::Type::Sphere;
                light.position = world.translation;
                light.radius = kPunctualLightRadius;
                // Intensity is in candela (lm/sr), read as W/sr: an isotropic
                // source of intensity I emits 4 pi I in total.
                light.power = 4.0 * M_PI * l.intensity;
                if (!std::isfinite(light.power))
                    throw ImportError(
                        fmt::format("{}: intensity {} candela is {} W in all, beyond double range",
                                    text, l.intensity, light.power));
            } else {
                Warn(fmt::format("{} has unknown type {}; ignored", text, Quoted(l.type)));
                continue;
            }
            out_.lights.push_back(light);
        }
    }

    void WarnAboutIgnored() {
        std::string skinned;
        for (int node : order_)
            if (model_.nodes[static_cast<size_t>(node)].skin >= 0)
                skinned += (skinned.empty() ? "" : ", ") + NodeText(node);
        if (!skinned.empty())
            Warn(
                "skins are not supported; these nodes are rendered unskinned, their meshes as "
                "modelled at the node's transform: " +
                skinned);
        if (!weight_channels_.empty()) {
            std::string list;
            for (const std::string& n : weight_channels_) list += (list.empty() ? "" : ", ") + n;
            Warn("morph-target weight channels are not supported and are ignored: " + list);
        }
    }
};

// The no-op image loader for imports that need only the animation.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
    return true;
}

// A URI of a file beside the glTF: percent-escapes decoded (§2.8), resolved
// against `base_dir`; nothing for data: URIs.
std::optional<std::string> ExternalFile(const std::string& uri, const std::string& base_dir) {
    if (uri.empty() || uri.rfind("data:", 0) == 0) return std::nullopt;
    std::string decoded;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() &&
            std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
            decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            decoded += uri[i];
        }
    }
    return (fs::path(base_dir) / decoded).lexically_normal().string();
}

std::vector<std::string> Lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    return lines;
}

}  // namespace

Import ImportGltfFromMemory(std::span<const unsigned char> bytes, const std::string& display_path,
                            const std::string& base_dir, const ImportOptions& options) {
    const auto fail = [&](const std::string& message) {
        return DiagnosticError(Diagnostic{Severity::Error, {display_path, 0, 0}, message});
    };
    // tinygltf takes sizes as unsigned int.
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw fail("the file is larger than 4 GiB");
    try {
        tinygltf::TinyGLTF loader;
        if (!options.load_meshes) loader.SetImageLoader(&SkipImage, nullptr);
        tinygltf::Model model;
        std::string err, warn;
        bool ok = false;
        const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        if (glb) {
            CheckGlb(bytes);
            ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                             static_cast<unsigned int>(bytes.size()), base_dir);
        } else {
            ok = loader.LoadASCIIFromString(&model, &err, &warn,
                                            reinterpret_cast<const char*>(bytes.data()),
                                            static_cast<unsigned int>(bytes.size()), base_dir);
        }
        if (!ok) {
            std::vector<std::string> lines = Lines(err);
            std::string message = lines.empty() ? std::string("tinygltf could not parse it") : "";
            for (const std::string& l : lines) message += (message.empty() ? "" : "; ") + l;
            throw ImportError(fmt::format("not a readable glTF 2.0 {} file: {}",
                                          glb ? "binary (.glb)" : "JSON (.gltf)", message));
        }
        std::error_code ec;
        std::string absolute = fs::absolute(fs::path(display_path), ec).lexically_normal().string();
        Importer importer(model, absolute, display_path, options);
        Import result = importer.Run();
        for (const tinygltf::Buffer& b : model.buffers)
            if (auto f = ExternalFile(b.uri, base_dir)) result.external_files.push_back(*f);
        for (const tinygltf::Image& i : model.images)
            if (auto f = ExternalFile(i.uri, base_dir)) result.external_files.push_back(*f);
        for (const std::string& line : Lines(warn))
            result.warnings.insert(result.warnings.begin(),
                                   Diagnostic{Severity::Warning, {display_path, 0, 0}, line});
        return result;
    } catch (const ImportError& e) {
        throw fail(e.what());
    } catch (const anim::AnimError& e) {
        throw fail(e.what());
    } catch (const std::length_error& e) {
        throw fail(std::string("sizes beyond memory: ") + e.what());
    } catch (const std::bad_alloc&) {
        throw fail("not enough memory for what the file declares");
    }
}

Import ImportGltf(const std::string& path, const std::string& display_path,
                  const ImportOptions& options) {
    std::error_code ec;
    std::ifstream in(path, std::ios::binary);
    if (!in || fs::is_directory(path, ec))
        throw DiagnosticError(
            Diagnostic{Severity::Error, {display_path, 0, 0}, "cannot open the glTF file"});
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    Import result =
        ImportGltfFromMemory(bytes, display_path, fs::path(path).parent_path().string(), options);
    result.path = fs::absolute(fs::path(path), ec).lexically_normal().string();
    for (scene::Mesh& mesh : result.meshes) {
        const size_t hash = mesh.path.rfind("#meshes/");
        mesh.path = result.path + mesh.path.substr(hash);
    }
    return result;
}

}  // namespace smear::gltf
