// glTF animation samplers against the specification's formulas (glTF 2.0,
// Appendix C), written out again here, independently of anim::Sample: every
// path (translation, rotation, scale) with every interpolation (STEP, LINEAR,
// CUBICSPLINE), from .gltf and from .glb files the tests write themselves.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <random>

#include "gltf/accessor.h"
#include "gltf/importer.h"
#include "gltf/test_support.h"
#include "scene/loader.h"

namespace smear::gltf {
namespace {

using testing::Container;
using testing::GltfBuilder;
using testing::json;
using testing::Load;

// Both sides evaluate the same cubic or slerp in double precision from the same
// float32 inputs; they differ only in the order of operations, a few ulps of
// values of order 1 (~1e-15). 1e-12 leaves three decades of margin.
constexpr double kTolerance = 1e-12;

// ---------------------------------------------------------------------------
// Appendix C, written out.

struct Key {
    double time;
    std::vector<double> value;  // 3 or 4 components (x, y, z[, w])
    std::vector<double> in_tangent, out_tangent;
};

// The interval holding t: the last key at or before t, and the fraction
// through the interval; clamped before the first key and after the last.
std::pair<size_t, double> Interval(const std::vector<Key>& keys, double t) {
    if (t <= keys.front().time) return {0, 0.0};
    if (t >= keys.back().time) return {keys.size() - 1, 0.0};
    size_t k = 0;
    while (keys[k + 1].time <= t) ++k;
    return {k, (t - keys[k].time) / (keys[k + 1].time - keys[k].time)};
}

std::vector<double> Normalized(std::vector<double> v) {
    double n = 0.0;
    for (double x : v) n += x * x;
    n = std::sqrt(n);
    for (double& x : v) x /= n;
    return v;
}

std::vector<double> SpecValue(const std::vector<Key>& keys, const std::string& interpolation,
                              bool rotation, double t) {
    const auto [k, u] = Interval(keys, t);
    const bool at_end = u == 0.0;
    if (interpolation == "STEP" || at_end)
        return rotation ? Normalized(keys[k].value) : keys[k].value;
    const size_t n = keys[k].value.size();
    std::vector<double> out(n);
    if (interpolation == "LINEAR") {
        if (!rotation) {
            for (size_t c = 0; c < n; ++c)
                out[c] = (1.0 - u) * keys[k].value[c] + u * keys[k + 1].value[c];
            return out;
        }
        // slerp(q_k, q_{k+1}, t) with the sign flip onto the short path.
        const std::vector<double> a = Normalized(keys[k].value), b = Normalized(keys[k + 1].value);
        double d = 0.0;
        for (size_t c = 0; c < 4; ++c) d += a[c] * b[c];
        const double s = d < 0.0 ? -1.0 : 1.0;
        const double angle = std::acos(std::min(1.0, std::abs(d)));
        for (size_t c = 0; c < 4; ++c)
            out[c] = std::sin(angle * (1.0 - u)) / std::sin(angle) * a[c] +
                     s * std::sin(angle * u) / std::sin(angle) * b[c];
        return out;
    }
    // CUBICSPLINE: p(t) = (2t³ - 3t² + 1) v_k + t_d (t³ - 2t² + t) b_k
    //                     + (-2t³ + 3t²) v_{k+1} + t_d (t³ - t²) a_{k+1}
    const double td = keys[k + 1].time - keys[k].time;
    const double u2 = u * u, u3 = u2 * u;
    for (size_t c = 0; c < n; ++c)
        out[c] = (2 * u3 - 3 * u2 + 1) * keys[k].value[c] +
                 td * (u3 - 2 * u2 + u) * keys[k].out_tangent[c] +
                 (-2 * u3 + 3 * u2) * keys[k + 1].value[c] +
                 td * (u3 - u2) * keys[k + 1].in_tangent[c];
    return rotation ? Normalized(out) : out;
}

// ---------------------------------------------------------------------------

struct ChannelCase {
    std::string path;
    std::string interpolation;
    Container container;
};

void PrintTo(const ChannelCase& c, std::ostream* os) {
    *os << c.path << " " << c.interpolation
        << (c.container == Container::Gltf ? " .gltf" : " .glb");
}

std::string CaseName(const ::testing::TestParamInfo<ChannelCase>& info) {
    return info.param.path + "_" + info.param.interpolation +
           (info.param.container == Container::Gltf ? "_gltf" : "_glb");
}

// Keys at uneven intervals (0.4 s, 0.6 s, 0.25 s), so a tangent that is not
// scaled by its own interval shows. Rotations include a pair on opposite
// hemispheres (keys 1 and 2: dot < 0), so a slerp that forgets the short path
// shows.
std::vector<Key> MakeKeys(const std::string& path, bool cubic) {
    const std::vector<float> times = {0.0f, 0.4f, 1.0f, 1.25f};
    std::vector<std::vector<float>> values;
    if (path == "translation")
        values = {{0, 0, 0}, {1, 2, -1}, {3, -1, 0.5f}, {2, 2, 2}};
    else if (path == "scale")
        values = {{1, 1, 1}, {2, 0.5f, 1}, {0.25f, 3, 1.5f}, {1, 1, 2}};
    else  // unit quaternions x, y, z, w
        values = {{0, 0, 0, 1},
                  {0, 0, 0.7071068f, 0.7071068f},
                  {0.5f, -0.5f, -0.5f, -0.5f},
                  {0.1825742f, 0.3651484f, 0.5477226f, 0.7302967f}};
    std::vector<Key> keys;
    for (size_t k = 0; k < times.size(); ++k) {
        Key key;
        key.time = times[k];
        for (float v : values[k]) key.value.push_back(v);
        if (cubic)
            for (size_t c = 0; c < values[k].size(); ++c) {
                // Distinct in and out tangents per key and component.
                const double dc = static_cast<double>(c + 1), dk = static_cast<double>(k);
                key.in_tangent.push_back(static_cast<float>(0.5 * dc - 0.3 * dk));
                key.out_tangent.push_back(static_cast<float>(-0.4 * dc + 0.7 * dk));
            }
        keys.push_back(std::move(key));
    }
    return keys;
}

class SamplerTest : public ::testing::TestWithParam<ChannelCase> {};

TEST_P(SamplerTest, MatchesAppendixC) {
    const ChannelCase& p = GetParam();
    const bool cubic = p.interpolation == "CUBICSPLINE";
    const bool rotation = p.path == "rotation";
    const std::vector<Key> keys = MakeKeys(p.path, cubic);
    std::vector<float> times, output;
    for (const Key& k : keys) {
        times.push_back(static_cast<float>(k.time));
        const auto push = [&output](const std::vector<double>& v) {
            for (double x : v) output.push_back(static_cast<float>(x));
        };
        if (cubic) push(k.in_tangent);
        push(k.value);
        if (cubic) push(k.out_tangent);
    }
    GltfBuilder b;
    // A rest pose for the other two paths, which must stay as they are.
    const json rest = {
        {"translation", {5, 6, 7}}, {"scale", {2, 2, 2}}, {"rotation", {0, 1, 0, 0}}};
    json node_json = rest;
    node_json["name"] = "n";
    const int node = b.AddNode(node_json);
    b.AddChannel(0, node, p.path, times, b.AddFloats(output, rotation ? "VEC4" : "VEC3"),
                 p.interpolation);
    const Import imported = Load(b, p.container);
    ASSERT_EQ(imported.objects.size(), 1u);
    const scene::Object& object = imported.objects[0];
    ASSERT_TRUE(object.channels);
    EXPECT_EQ(imported.start_time, 0.0);
    EXPECT_EQ(imported.end_time, 1.25f);

    std::vector<double> sample_times = {-0.3, 0.0, 0.1, 0.2, 0.3, 0.55, 0.7, 0.9, 1.1, 1.2, 2.0};
    for (const Key& k : keys) sample_times.push_back(k.time);  // exactly at each key
    for (double t : sample_times) {
        SCOPED_TRACE("t = " + std::to_string(t));
        const std::vector<double> e = SpecValue(keys, p.interpolation, rotation, t);
        const anim::Transform got = object.channels->Evaluate(t);
        if (p.path == "translation") {
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(got.translation[c], e[c], kTolerance);
        } else if (p.path == "scale") {
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(got.scale[c], e[c], kTolerance);
        } else {
            // q and -q are one rotation.
            const glm::dquat want(e[3], e[0], e[1], e[2]);
            const double same = glm::length(got.rotation - want);
            const double flipped = glm::length(got.rotation + want);
            EXPECT_LT(std::min(same, flipped), kTolerance);
        }
        // The paths without a channel keep the node's rest values.
        if (p.path != "translation") {
            EXPECT_EQ(got.translation, glm::dvec3(5, 6, 7));
        }
        if (p.path != "scale") {
            EXPECT_EQ(got.scale, glm::dvec3(2, 2, 2));
        }
        if (p.path != "rotation") {
            EXPECT_LT(glm::length(got.rotation - glm::dquat(0, 0, 1, 0)), kTolerance);
        }
    }
}

std::vector<ChannelCase> AllCases() {
    std::vector<ChannelCase> cases;
    for (Container c : {Container::Gltf, Container::Glb})
        for (const char* path : {"translation", "rotation", "scale"})
            for (const char* interpolation : {"STEP", "LINEAR", "CUBICSPLINE"})
                cases.push_back({path, interpolation, c});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryPathAndInterpolation, SamplerTest, ::testing::ValuesIn(AllCases()),
                         CaseName);

// ---------------------------------------------------------------------------
// Normalised-integer rotation outputs (§3.11 and the animation table of
// §5.6.2): signed byte max(c / 127, -1), unsigned byte c / 255, signed short
// max(c / 32767, -1), unsigned short c / 65535, then interpolated as unit
// quaternions.

template <typename T>
void CheckNormalizedRotation(int component_type, const std::vector<T>& xyzw, double divisor) {
    GltfBuilder b;
    const int node = b.AddNode({{"name", "n"}});
    b.AddChannel(0, node, "rotation", {0.0f, 1.0f},
                 b.AddAccessor(xyzw, component_type, "VEC4", /*normalized=*/true), "LINEAR");
    const Import imported = Load(b, Container::Gltf);
    std::vector<Key> keys(2);
    for (size_t k = 0; k < 2; ++k) {
        keys[k].time = static_cast<double>(k);
        for (size_t c = 0; c < 4; ++c)
            keys[k].value.push_back(std::max(static_cast<double>(xyzw[4 * k + c]) / divisor, -1.0));
    }
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
        const std::vector<double> e = SpecValue(keys, "LINEAR", true, t);
        const glm::dquat want(e[3], e[0], e[1], e[2]);
        const glm::dquat got = imported.objects[0].channels->Evaluate(t).rotation;
        EXPECT_LT(std::min(glm::length(got - want), glm::length(got + want)), kTolerance)
            << "t = " << t;
    }
}

TEST(NormalizedOutputs, SignedByte) {
    // -128 decodes to -1 exactly as -127 does (the max(.., -1) clamp).
    CheckNormalizedRotation<int8_t>(testing::kByte, {0, 0, 0, 127, 0, -128, 0, 90}, 127.0);
}
TEST(NormalizedOutputs, UnsignedByte) {
    CheckNormalizedRotation<uint8_t>(testing::kUByte, {0, 0, 0, 255, 0, 180, 0, 180}, 255.0);
}
TEST(NormalizedOutputs, SignedShort) {
    CheckNormalizedRotation<int16_t>(testing::kShort, {0, 0, 0, 32767, -32768, 0, 0, 23170},
                                     32767.0);
}
TEST(NormalizedOutputs, UnsignedShort) {
    CheckNormalizedRotation<uint16_t>(testing::kUShort, {0, 0, 0, 65535, 0, 0, 46341, 46341},
                                      65535.0);
}

TEST(NormalizedOutputs, DecodeTable) {
    struct Row {
        int type;
        int64_t c;
        double expected;
    };
    const Row rows[] = {
        {testing::kByte, 127, 1.0},
        {testing::kByte, -127, -1.0},
        {testing::kByte, -128, -1.0},
        {testing::kByte, 64, 64.0 / 127.0},
        {testing::kUByte, 255, 1.0},
        {testing::kUByte, 51, 0.2},
        {testing::kShort, 32767, 1.0},
        {testing::kShort, -32768, -1.0},
        {testing::kShort, -16384, -16384.0 / 32767.0},
        {testing::kUShort, 65535, 1.0},
        {testing::kUShort, 13107, 0.2},
    };
    for (const Row& r : rows)
        EXPECT_DOUBLE_EQ(DecodeNormalized(r.type, r.c), r.expected)
            << "type " << r.type << " c " << r.c;
}

// ---------------------------------------------------------------------------
// Channels of one node keep their own key times and interpolation.

TEST(Channels, EachPathHasItsOwnKeysAndInterpolation) {
    GltfBuilder b;
    const int node = b.AddNode({{"name", "n"}});
    b.AddChannel(0, node, "translation", {0.0f, 2.0f}, b.AddFloats({0, 0, 0, 4, 0, 0}, "VEC3"),
                 "LINEAR");
    b.AddChannel(0, node, "scale", {0.5f, 1.0f, 1.5f},
                 b.AddFloats({1, 1, 1, 2, 2, 2, 3, 3, 3}, "VEC3"), "STEP");
    const Import imported = Load(b, Container::Glb);
    const anim::TrsChannels& c = *imported.objects[0].channels;
    EXPECT_EQ(imported.start_time, 0.0);
    EXPECT_EQ(imported.end_time, 2.0);
    // Translation: linear over [0, 2]; scale: steps at 0.5, 1.0, 1.5.
    EXPECT_NEAR(c.Evaluate(0.75).translation.x, 1.5, kTolerance);
    EXPECT_EQ(c.Evaluate(0.75).scale, glm::dvec3(1.0));
    EXPECT_EQ(c.Evaluate(1.0).scale, glm::dvec3(2.0));
    EXPECT_EQ(c.Evaluate(1.9).scale, glm::dvec3(3.0));
    EXPECT_NEAR(c.Evaluate(1.9).translation.x, 3.8, kTolerance);
    EXPECT_FALSE(c.IsStatic());
}

// ---------------------------------------------------------------------------
// The hierarchy: a child's world transform is its parent's composed with its
// own, each evaluated at the same time.

glm::dmat4 Trs(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s) {
    glm::dmat4 m = glm::mat4_cast(r);
    for (int c = 0; c < 3; ++c) m[c] *= s[c];
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

TEST(Hierarchy, ChildComposesWithItsAnimatedParentAtEveryTime) {
    GltfBuilder b;
    const int child = b.AddNode({{"name", "child"}, {"translation", {1, 0, 0}}}, /*root=*/false);
    const int parent = b.AddNode({{"name", "parent"}, {"children", {child}}, {"scale", {2, 2, 2}}});
    // Parent turns 90° about Y over a second; child slides along its local X.
    b.AddChannel(0, parent, "rotation", {0.0f, 1.0f},
                 b.AddFloats({0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f}, "VEC4"), "LINEAR");
    b.AddChannel(0, child, "translation", {0.0f, 1.0f}, b.AddFloats({1, 0, 0, 3, 0, 0}, "VEC3"),
                 "LINEAR");
    const test::TempDir dir("gltf_animation");
    testing::WriteText(dir / "h.gltf", b.Gltf());
    testing::WriteText(dir / "scene.toml",
                       "[camera]\nposition = [0, 0, 5]\n[[import]]\ngltf = \"h.gltf\"\n");
    const scene::Scene scene = scene::LoadScene((dir / "scene.toml").string());
    const int p = scene.FindObject("parent"), c = scene.FindObject("child");
    ASSERT_GE(p, 0);
    ASSERT_GE(c, 0);
    EXPECT_EQ(scene.objects[static_cast<size_t>(c)].parent, p);
    for (double t : {0.0, 0.3, 0.5, 1.0}) {
        const std::vector<double> q =
            SpecValue({{0.0, {0, 0, 0, 1}, {}, {}}, {1.0, {0, 0.7071068f, 0, 0.7071068f}, {}, {}}},
                      "LINEAR", true, t);
        const glm::dmat4 expected =
            Trs({}, glm::dquat(q[3], q[0], q[1], q[2]), glm::dvec3(2)) *
            Trs({1.0 + 2.0 * t, 0, 0}, glm::dquat(1, 0, 0, 0), glm::dvec3(1));
        const glm::dmat4 got = anim::ToMatrix(scene.WorldTransform(c, t));
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) EXPECT_NEAR(got[i][j], expected[i][j], kTolerance) << t;
    }
}

// ---------------------------------------------------------------------------
// Animation choice and the frame range.

GltfBuilder TwoAnimations() {
    GltfBuilder b;
    const int node = b.AddNode({{"name", "n"}});
    b.AddChannel(0, node, "translation", {0.0f, 1.0f}, b.AddFloats({0, 0, 0, 1, 0, 0}, "VEC3"),
                 "LINEAR");
    b.AddChannel(1, node, "translation", {0.5f, 2.5f}, b.AddFloats({0, 0, 0, 0, 1, 0}, "VEC3"),
                 "LINEAR");
    b.doc()["animations"][0]["name"] = "walk";
    b.doc()["animations"][1]["name"] = "run";
    return b;
}

TEST(AnimationChoice, ByNameByIndexAndTheFirstByDefault) {
    const GltfBuilder b = TwoAnimations();
    ImportOptions by_name;
    by_name.animation_name = "run";
    ImportOptions by_index;
    by_index.animation_index = 1;
    for (const ImportOptions& o : {by_name, by_index}) {
        const Import i = Load(b, Container::Gltf, o);
        EXPECT_EQ(i.animation, 1);
        EXPECT_EQ(i.animation_name, "run");
        EXPECT_EQ(i.start_time, 0.5);
        EXPECT_EQ(i.end_time, 2.5);
        EXPECT_NEAR(i.objects[0].channels->Evaluate(1.5).translation.y, 0.5, kTolerance);
    }
    const Import first = Load(b, Container::Gltf);
    EXPECT_EQ(first.animation, 0);
    EXPECT_NEAR(first.objects[0].channels->Evaluate(0.5).translation.x, 0.5, kTolerance);
    ASSERT_FALSE(first.warnings.empty());  // several animations, none chosen: say which plays
    EXPECT_NE(first.warnings.back().message.find("plays animation 0 \"walk\" of 2"),
              std::string::npos);

    ImportOptions missing;
    missing.animation_name = "runn";
    try {
        Load(b, Container::Gltf, missing);
        FAIL() << "an unknown animation must not import";
    } catch (const UnknownAnimation& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean \"run\""), std::string::npos)
            << e.what();
    }
}

TEST(AnimationChoice, TimeRangeBecomesTheFrameRange) {
    const GltfBuilder b = TwoAnimations();
    const test::TempDir dir("gltf_animation");
    testing::WriteText(dir / "a.gltf", b.Gltf());
    testing::WriteText(dir / "scene.toml",
                       "[render]\nfps = 10\n[camera]\nposition = [0, 0, 5]\n"
                       "[[import]]\ngltf = \"a.gltf\"\nanimation = \"run\"\n");
    const scene::Scene scene = scene::LoadScene((dir / "scene.toml").string());
    // 0.5 s .. 2.5 s at 10 fps, frame F at time F / fps.
    EXPECT_EQ(scene.render.first_frame, 5);
    EXPECT_EQ(scene.render.last_frame, 25);

    // [render] frames overrides the animation's range.
    testing::WriteText(dir / "scene2.toml",
                       "[render]\nfps = 10\nframes = [1, 3]\n[camera]\nposition = [0, 0, 5]\n"
                       "[[import]]\ngltf = \"a.gltf\"\nanimation = 1\n");
    const scene::Scene overridden = scene::LoadScene((dir / "scene2.toml").string());
    EXPECT_EQ(overridden.render.first_frame, 1);
    EXPECT_EQ(overridden.render.last_frame, 3);
}

// ---------------------------------------------------------------------------
// The Khronos sample: five LINEAR rotation keys, 0° to 360° about Z, whose
// last two keys lie on opposite hemispheres. Shortest-path slerp keeps
// turning forward (315° at t = 0.875); forgetting the flip turns it back.

TEST(RealFiles, AnimatedTriangleTurnsForwardThroughTheLastSegment) {
    const std::string path = "/work/shared/testdata/gltf/AnimatedTriangle.gltf";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not on this machine";
    const Import i = ImportGltf(path, "AnimatedTriangle.gltf");
    ASSERT_EQ(i.objects.size(), 1u);
    ASSERT_EQ(i.meshes.size(), 1u);
    EXPECT_EQ(i.meshes[0].TriangleCount(), 1u);
    EXPECT_EQ(i.end_time, 1.0);
    for (double t : {0.0, 0.125, 0.5, 0.625, 0.875, 1.0}) {
        const glm::dvec3 x =
            anim::Rotate(i.objects[0].channels->Evaluate(t).rotation, glm::dvec3(1, 0, 0));
        // The rotation angle grows linearly, 360° per second. The file's
        // keys are float32 (0.707 typed as 0x3F3504F3): 1e-6 covers them.
        const double angle = 2.0 * M_PI * t;
        EXPECT_NEAR(x.x, std::cos(angle), 1e-6) << t;
        EXPECT_NEAR(x.y, std::sin(angle), 1e-6) << t;
    }
}

}  // namespace
}  // namespace smear::gltf
