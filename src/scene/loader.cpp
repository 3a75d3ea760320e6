#include "scene/loader.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "anim/error.h"
#include "anim/rotation.h"
#include "gltf/importer.h"
#include "scene/obj.h"
#include "scene/toml_reader.h"
#include "util/text.h"

namespace smear::scene {
namespace fs = std::filesystem;
using anim::Quat;

namespace {

// ---------------------------------------------------------------------------
// Names used in files.

constexpr EnumName<anim::PathKind> kPathKinds[] = {
    {"step", anim::PathKind::Step},
    {"linear", anim::PathKind::Linear},
    {"catmull-rom", anim::PathKind::CatmullRom},
    {"centripetal", anim::PathKind::Centripetal},
    {"tcb", anim::PathKind::Tcb},
    {"bezier", anim::PathKind::Bezier},
};
constexpr EnumName<anim::TimingMode> kTimingModes[] = {
    {"keys", anim::TimingMode::Keys},
    {"arc-length", anim::TimingMode::ArcLength},
};
constexpr EnumName<anim::OrientationMode> kOrientationModes[] = {
    {"slerp", anim::OrientationMode::Slerp},
    {"squad", anim::OrientationMode::Squad},
    {"follow-path", anim::OrientationMode::FollowPath},
    {"linear-euler", anim::OrientationMode::LinearEuler},
};
constexpr EnumName<anim::SpeedKind> kSpeedKinds[] = {
    {"constant", anim::SpeedKind::Constant},   {"ease-in", anim::SpeedKind::EaseIn},
    {"ease-out", anim::SpeedKind::EaseOut},    {"ease-in-out", anim::SpeedKind::EaseInOut},
    {"trapezoid", anim::SpeedKind::Trapezoid}, {"table", anim::SpeedKind::Table},
};
constexpr EnumName<anim::Extrapolation> kExtrapolations[] = {
    {"hold", anim::Extrapolation::Hold},
    {"linear", anim::Extrapolation::Linear},
    {"cycle", anim::Extrapolation::Cycle},
};
constexpr EnumName<anim::ChannelInterpolation> kChannelInterpolations[] = {
    {"step", anim::ChannelInterpolation::Step},
    {"linear", anim::ChannelInterpolation::Linear},
    {"catmull-rom", anim::ChannelInterpolation::CatmullRom},
};
constexpr EnumName<anim::ChannelDriver> kChannelDrivers[] = {
    {"time", anim::ChannelDriver::Time},
    {"arc-length", anim::ChannelDriver::ArcLength},
};
constexpr EnumName<anim::EulerOrder> kEulerOrders[] = {
    {"XYZ", anim::EulerOrder::XYZ}, {"XZY", anim::EulerOrder::XZY}, {"YXZ", anim::EulerOrder::YXZ},
    {"YZX", anim::EulerOrder::YZX}, {"ZXY", anim::EulerOrder::ZXY}, {"ZYX", anim::EulerOrder::ZYX},
};
constexpr EnumName<anim::EulerConvention> kEulerConventions[] = {
    {"extrinsic", anim::EulerConvention::Extrinsic},
    {"intrinsic", anim::EulerConvention::Intrinsic},
};
constexpr EnumName<ShutterPosition> kShutterPositions[] = {
    {"start", ShutterPosition::Start},
    {"center", ShutterPosition::Center},
    {"end", ShutterPosition::End},
};
constexpr EnumName<ShutterCurve> kShutterCurves[] = {
    {"box", ShutterCurve::Box},
    {"triangle", ShutterCurve::Triangle},
};
constexpr EnumName<Material::Type> kMaterialTypes[] = {
    {"diffuse", Material::Type::Diffuse},
    {"metal", Material::Type::Metal},
    {"glass", Material::Type::Glass},
    {"emissive", Material::Type::Emissive},
};
constexpr EnumName<Light::Type> kLightTypes[] = {
    {"sphere", Light::Type::Sphere},
    {"directional", Light::Type::Directional},
    {"environment", Light::Type::Environment},
};

template <typename E, size_t N>
std::string_view NameOf(const EnumName<E> (&names)[N], E value) {
    for (const auto& n : names)
        if (n.value == value) return n.name;
    return "?";
}

// ---------------------------------------------------------------------------
// Allowed keys of each table.

constexpr std::string_view kTopKeys[] = {"format", "render", "camera", "material",
                                         "light",  "object", "import"};
constexpr std::string_view kImportKeys[] = {"gltf",     "animation", "camera",
                                            "material", "materials", "prefix"};
constexpr std::string_view kRenderKeys[] = {
    "width",   "height",           "fps",           "frames",          "spp",
    "shutter", "shutter_position", "shutter_curve", "rolling_shutter", "max_bounces",
    "seed",    "output",
};
constexpr std::string_view kTrackSettingKeys[] = {
    "path",         "timing", "speed",    "orientation",
    "extrapolate",  "up",     "bank_deg", "scale_interpolation",
    "scale_driver",
};
constexpr std::string_view kObjectOwnKeys[] = {"name", "mesh",     "material", "parent",
                                               "key",  "position", "rotation", "scale"};
constexpr std::string_view kCameraOwnKeys[] = {"fov_deg", "key", "position", "look_at", "rotation"};
constexpr std::string_view kObjectKeyKeys[] = {
    "time",    "frame",      "position", "rotation",   "scale",       "tcb",
    "tension", "continuity", "bias",     "tangent_in", "tangent_out",
};
constexpr std::string_view kCameraKeyKeys[] = {
    "time", "frame",   "position",   "look_at", "up",         "rotation",
    "tcb",  "tension", "continuity", "bias",    "tangent_in", "tangent_out",
};
constexpr std::string_view kRotationKeys[] = {"axis",       "angle_deg", "euler_deg", "order",
                                              "convention", "quat_wxyz", "matrix"};
constexpr std::string_view kSpeedKeys[] = {"type", "accelerate", "decelerate", "points"};
constexpr std::string_view kShutterCurveKeys[] = {"table"};

struct TypedKeys {
    std::string_view type;
    std::vector<std::string_view> keys;
};
const std::vector<TypedKeys> kMaterialTypeKeys = {
    {"diffuse", {"color"}},
    {"metal", {"color", "roughness"}},
    {"glass", {"color", "ior"}},
    {"emissive", {"color", "emission", "strength"}},
};
const std::vector<TypedKeys> kLightTypeKeys = {
    {"sphere", {"color", "position", "radius", "power"}},
    {"directional", {"color", "direction", "angle_deg", "irradiance"}},
    {"environment", {"color", "intensity", "map"}},
};

std::vector<std::string_view> Concat(
    std::initializer_list<std::span<const std::string_view>> parts) {
    std::vector<std::string_view> all;
    for (auto part : parts) all.insert(all.end(), part.begin(), part.end());
    return all;
}

std::vector<std::string_view> UnionOfTypedKeys(std::string_view common_a, std::string_view common_b,
                                               const std::vector<TypedKeys>& typed) {
    std::vector<std::string_view> all = {common_a, common_b};
    for (const auto& t : typed)
        for (std::string_view k : t.keys)
            if (std::find(all.begin(), all.end(), k) == all.end()) all.push_back(k);
    return all;
}

// Keys that belong to another type: an error naming who uses them.
void CheckTypedKeys(TableReader& reader, std::string_view type, std::string_view noun,
                    const std::vector<TypedKeys>& typed) {
    const TypedKeys* mine = nullptr;
    for (const auto& t : typed)
        if (t.type == type) mine = &t;
    if (!mine) return;
    for (auto&& [key, value] : reader.table()) {
        const std::string_view name = key.str();
        if (name == "name" || name == "type") continue;
        if (std::find(mine->keys.begin(), mine->keys.end(), name) != mine->keys.end()) continue;
        std::string users;
        for (const auto& t : typed)
            if (std::find(t.keys.begin(), t.keys.end(), name) != t.keys.end())
                users += fmt::format("{}{}", users.empty() ? "" : " and ", t.type);
        if (users.empty()) continue;  // already reported as unknown
        reader.Error(name, fmt::format("\"{}\" is not used by {} {}s (only by {})", name, type,
                                       noun, users));
    }
}

std::string Vec3Text(const glm::dvec3& v) {
    return fmt::format("[{}, {}, {}]", FormatNumber(v.x), FormatNumber(v.y), FormatNumber(v.z));
}

// A zero (or denormal-small) vector cannot be normalised to a finite unit vector.
bool Normalizable(const glm::dvec3& v) {
    const double length = glm::length(v);
    return length > 0.0 && std::isfinite(length) && std::isfinite(1.0 / length);
}

// ---------------------------------------------------------------------------
// Rotations.

struct RotationRead {
    Quat rotation{1.0, 0.0, 0.0, 0.0};
    std::optional<glm::dvec3> euler_radians;
    anim::EulerOrder euler_order = anim::EulerOrder::XYZ;
    anim::EulerConvention euler_convention = anim::EulerConvention::Extrinsic;
};

// Orthonormal columns to this tolerance and det > 0: the default of
// anim::QuatFromRotationMatrix, loose enough for matrices typed with 6-7
// significant digits, tight enough to reject any real scale or shear.
constexpr double kRotationMatrixTolerance = 1e-6;

std::optional<RotationRead> ReadRotation(TableReader& parent, std::string_view key) {
    const toml::node* node = parent.Node(key);
    if (!node) return std::nullopt;
    const toml::table* table = node->as_table();
    if (!table) {
        parent.Error(
            key,
            fmt::format("\"{}\" must be a table such as {{ axis = [0, 1, 0], angle_deg = 90 }}, "
                        "got {}",
                        key, DescribeNode(*node)));
        return std::nullopt;
    }
    DiagnosticSink& sink = parent.sink();
    const size_t errors_before = sink.ErrorCount();
    TableReader r(*table, parent.context() + " " + std::string(key), sink, kRotationKeys);
    const bool axis_angle = r.Has("axis") || r.Has("angle_deg");
    const bool euler = r.Has("euler_deg");
    const bool quat = r.Has("quat_wxyz");
    const bool matrix = r.Has("matrix");
    const int forms = int(axis_angle) + int(euler) + int(quat) + int(matrix);
    if (forms == 0) {
        parent.Error(
            key, fmt::format("\"{}\" needs one of: axis + angle_deg, euler_deg, quat_wxyz, matrix",
                             key));
        return std::nullopt;
    }
    if (forms > 1) {
        parent.Error(
            key,
            fmt::format("\"{}\" must use exactly one of axis + angle_deg, euler_deg, quat_wxyz, "
                        "matrix",
                        key));
        return std::nullopt;
    }
    if (!euler) {
        if (r.Has("order")) r.Error("order", "\"order\" only applies to euler_deg");
        if (r.Has("convention")) r.Error("convention", "\"convention\" only applies to euler_deg");
    }
    RotationRead out;
    if (axis_angle) {
        std::optional<glm::dvec3> axis = r.Vec3("axis");
        std::optional<double> angle = r.Number("angle_deg");
        if (!r.Has("axis")) r.Missing("axis", "the rotation axis, e.g. [0, 1, 0]");
        if (!r.Has("angle_deg")) r.Missing("angle_deg", "the angle in degrees");
        if (axis && !Normalizable(*axis)) {
            r.Error("axis", fmt::format("rotation axis {} has zero length", Vec3Text(*axis)));
            axis.reset();
        }
        if (!axis || !angle) return std::nullopt;
        out.rotation = anim::QuatFromAxisAngle(*axis, glm::radians(*angle));
    } else if (euler) {
        std::optional<glm::dvec3> degrees = r.Vec3("euler_deg");
        if (r.Has("order")) {
            if (std::optional<std::string> text = r.String("order")) {
                std::string upper = *text;
                for (char& c : upper)
                    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                bool found = false;
                for (const auto& n : kEulerOrders)
                    if (n.name == upper) {
                        out.euler_order = n.value;
                        found = true;
                    }
                if (!found) {
                    std::vector<std::string_view> names;
                    for (const auto& n : kEulerOrders) names.push_back(n.name);
                    r.ReportBadEnum("order", *text, names);
                }
            }
        }
        if (auto c = r.Enum<anim::EulerConvention>("convention", kEulerConventions))
            out.euler_convention = *c;
        if (!degrees || sink.ErrorCount() != errors_before) return std::nullopt;
        out.euler_radians = glm::radians(*degrees);
        out.rotation =
            anim::QuatFromEuler(*out.euler_radians, out.euler_order, out.euler_convention);
    } else if (quat) {
        std::optional<std::vector<double>> q = r.Numbers("quat_wxyz");
        if (!q) return std::nullopt;
        if (q->size() != 4) {
            r.Error(
                "quat_wxyz",
                fmt::format("\"quat_wxyz\" must have 4 numbers [w, x, y, z], got {}", q->size()));
            return std::nullopt;
        }
        const double norm = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] + (*q)[2] * (*q)[2] +
                                      (*q)[3] * (*q)[3]);
        if (!(norm > 0.0) || !std::isfinite(1.0 / norm)) {
            r.Error("quat_wxyz",
                    "quaternion quat_wxyz has zero length; the identity is [1, 0, 0, 0]");
            return std::nullopt;
        }
        out.rotation =
            anim::QuatFromWxyz({(*q)[0] / norm, (*q)[1] / norm, (*q)[2] / norm, (*q)[3] / norm});
    } else {
        const toml::node* m = r.Node("matrix");
        const toml::array* rows = m->as_array();
        bool shape_ok = rows && rows->size() == 3;
        glm::dmat3 rotation(1.0);
        for (size_t row = 0; shape_ok && row < 3; ++row) {
            std::optional<std::vector<double>> values =
                NumbersOf(*rows->get(row), r.KeyLoc("matrix"),
                          r.context() + ": \"matrix\" row " + std::to_string(row + 1), sink);
            if (!values) return std::nullopt;
            if (values->size() != 3) {
                shape_ok = false;
                break;
            }
            // Rows in the file, columns in GLM.
            for (int col = 0; col < 3; ++col)
                rotation[col][static_cast<int>(row)] = (*values)[static_cast<size_t>(col)];
        }
        if (!shape_ok) {
            r.Error("matrix",
                    "\"matrix\" must be 3 rows of 3 numbers, [[r00, r01, r02], [r10, r11, r12], "
                    "[r20, r21, r22]]");
            return std::nullopt;
        }
        const double det = glm::determinant(rotation);
        double worst = 0.0;
        const glm::dmat3 gram = glm::transpose(rotation) * rotation;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                worst = std::max(worst, std::abs(gram[i][j] - (i == j ? 1.0 : 0.0)));
        if (det <= 0.0 || worst > kRotationMatrixTolerance) {
            std::string why;
            if (det <= 0.0) {
                why =
                    fmt::format("its determinant is {} (a rotation's is 1; a negative one mirrors)",
                                FormatNumber(det));
            } else {
                const glm::dvec3 lengths(glm::length(rotation[0]), glm::length(rotation[1]),
                                         glm::length(rotation[2]));
                if (std::abs(lengths.x - 1.0) > kRotationMatrixTolerance ||
                    std::abs(lengths.y - 1.0) > kRotationMatrixTolerance ||
                    std::abs(lengths.z - 1.0) > kRotationMatrixTolerance)
                    why =
                        fmt::format("its columns have lengths {}; put scale in the key's \"scale\"",
                                    Vec3Text(lengths));
                else
                    why = "its columns are not perpendicular (it shears)";
            }
            r.Error("matrix", fmt::format("\"matrix\" is not a rotation: {}", why));
            return std::nullopt;
        }
        out.rotation = anim::QuatFromRotationMatrix(rotation, kRotationMatrixTolerance);
    }
    return out;
}

// ---------------------------------------------------------------------------
// Tracks (objects and the camera).

struct KeyDraft {
    anim::TrackKey key;
    FileLoc loc;
    bool has_rotation = false;
    bool rotation_is_euler = false;
    anim::EulerConvention euler_convention = anim::EulerConvention::Extrinsic;
};

struct TrackRead {
    anim::TrackSettings settings;
    bool speed_given = false;
};

std::optional<anim::SpeedProfile> ReadSpeed(TableReader& r) {
    const toml::node* node = r.Node("speed");
    if (!node) return std::nullopt;
    anim::SpeedProfile profile;
    if (node->is_string()) {
        auto kind = r.Enum<anim::SpeedKind>("speed", kSpeedKinds);
        if (!kind) return std::nullopt;
        if (*kind == anim::SpeedKind::Table) {
            r.Error("speed",
                    "speed \"table\" needs points: speed = { type = \"table\", points = [[0, 0], "
                    "[0.5, 1], [1, 0]] }");
            return std::nullopt;
        }
        profile.kind = *kind;
        return profile;
    }
    const toml::table* table = node->as_table();
    if (!table) {
        r.Error("speed",
                fmt::format("\"speed\" must be a name such as \"ease-in-out\" or a table, got {}",
                            DescribeNode(*node)));
        return std::nullopt;
    }
    const size_t errors_before = r.sink().ErrorCount();
    TableReader s(*table, r.context() + " speed", r.sink(), kSpeedKeys);
    auto kind = s.Enum<anim::SpeedKind>("type", kSpeedKinds);
    if (!s.Has("type"))
        s.Missing("type", "one of constant, ease-in, ease-out, ease-in-out, trapezoid, table");
    if (!kind) return std::nullopt;
    profile.kind = *kind;
    if (*kind != anim::SpeedKind::Trapezoid) {
        for (std::string_view k : {"accelerate", "decelerate"})
            if (s.Has(k)) s.Error(k, fmt::format("\"{}\" only applies to type = \"trapezoid\"", k));
    }
    if (*kind != anim::SpeedKind::Table && s.Has("points"))
        s.Error("points", "\"points\" only applies to type = \"table\"");
    if (auto a = s.NumberIn("accelerate", 0.0, 1.0)) profile.accelerate_fraction = *a;
    if (auto d = s.NumberIn("decelerate", 0.0, 1.0)) profile.decelerate_fraction = *d;
    if (*kind == anim::SpeedKind::Trapezoid &&
        profile.accelerate_fraction + profile.decelerate_fraction > 1.0)
        s.Error(
            s.Has("decelerate") ? "decelerate" : "accelerate",
            fmt::format("accelerate + decelerate must be at most 1, got {}",
                        FormatNumber(profile.accelerate_fraction + profile.decelerate_fraction)));
    if (*kind == anim::SpeedKind::Table) {
        const toml::node* points = s.Node("points");
        const toml::array* array = points ? points->as_array() : nullptr;
        if (!points) {
            s.Missing("points", "[[tau, speed], ...] with tau from 0 to 1");
        } else if (!array) {
            s.Error("points",
                    fmt::format("\"points\" must be an array of [tau, speed] pairs, got {}",
                                DescribeNode(*points)));
        } else {
            for (size_t i = 0; i < array->size(); ++i) {
                auto pair = NumbersOf(*array->get(i), s.KeyLoc("points"),
                                      s.context() + ": \"points\" entry " + std::to_string(i + 1),
                                      r.sink());
                if (!pair) break;
                if (pair->size() != 2) {
                    s.Error("points",
                            fmt::format("\"points\" entry {} must be [tau, speed]", i + 1));
                    break;
                }
                profile.table.emplace_back((*pair)[0], (*pair)[1]);
            }
        }
    }
    if (r.sink().ErrorCount() != errors_before) return std::nullopt;
    try {
        anim::ValidateSpeedProfile(profile);
    } catch (const std::exception& e) {
        r.Error("speed", e.what());
        return std::nullopt;
    }
    return profile;
}

TrackRead ReadTrackSettings(TableReader& r, bool is_camera) {
    TrackRead out;
    anim::TrackSettings& s = out.settings;
    if (auto v = r.Enum<anim::PathKind>("path", kPathKinds)) s.path = *v;
    if (auto v = r.Enum<anim::TimingMode>("timing", kTimingModes)) s.timing = *v;
    if (auto v = r.Enum<anim::OrientationMode>("orientation", kOrientationModes))
        s.orientation = *v;
    if (auto v = r.Enum<anim::Extrapolation>("extrapolate", kExtrapolations)) s.extrapolation = *v;
    if (auto v = r.Enum<anim::ChannelInterpolation>("scale_interpolation", kChannelInterpolations))
        s.scale_interpolation = *v;
    if (auto v = r.Enum<anim::ChannelDriver>("scale_driver", kChannelDrivers)) s.scale_driver = *v;
    if (r.Has("speed")) {
        out.speed_given = true;
        if (auto speed = ReadSpeed(r)) s.speed = *speed;
        if (s.timing != anim::TimingMode::ArcLength)
            r.Error("speed",
                    "\"speed\" only applies with timing = \"arc-length\" (key times set the speed "
                    "otherwise)");
    }
    const bool follow = s.orientation == anim::OrientationMode::FollowPath;
    if (auto up = r.Vec3("up")) {
        if (!Normalizable(*up))
            r.Error("up", fmt::format("\"up\" {} has zero length", Vec3Text(*up)));
        else
            s.up = glm::normalize(*up);
        // The camera's `up` also serves its look_at keys.
        if (!follow && !is_camera)
            r.Error("up", "\"up\" only applies with orientation = \"follow-path\"");
    }
    if (auto bank = r.Number("bank_deg")) {
        s.bank = glm::radians(*bank);
        if (!follow)
            r.Error("bank_deg", "\"bank_deg\" only applies with orientation = \"follow-path\"");
    }
    if (s.scale_driver == anim::ChannelDriver::ArcLength &&
        s.timing != anim::TimingMode::ArcLength && r.Has("scale_driver"))
        r.Warning("scale_driver", "scale follows arc length while the timing follows the keys");
    return out;
}

struct KeyContext {
    std::string owner;  // "object \"top\"" or "camera"
    bool is_camera = false;
    double fps = 24.0;
    const anim::TrackSettings* settings = nullptr;
    glm::dvec3 camera_up{0.0, 1.0, 0.0};
    std::int64_t max_keys = ResourceLimits{}.max_keys;
};

// Position, rotation, scale and the curve extras of one key, from `r` (a
// [[...key]] table, or the object/camera table itself for a static shorthand).
void ReadKeyValues(TableReader& r, const KeyContext& kc, KeyDraft* draft) {
    anim::TrackKey& key = draft->key;
    if (auto p = r.Vec3("position")) key.position = *p;
    if (auto rot = ReadRotation(r, "rotation")) {
        draft->has_rotation = true;
        key.rotation = rot->rotation;
        if (rot->euler_radians) {
            draft->rotation_is_euler = true;
            key.euler_radians = rot->euler_radians;
            key.euler_order = rot->euler_order;
            draft->euler_convention = rot->euler_convention;
        }
    } else if (r.Has("rotation")) {
        draft->has_rotation = true;
    }
    if (kc.is_camera && r.Has("look_at")) {
        if (r.Has("rotation"))
            r.Error("look_at", "give either \"look_at\" or \"rotation\", not both");
        std::optional<glm::dvec3> target = r.Vec3("look_at");
        glm::dvec3 up = kc.camera_up;
        if (r.Has("up")) {
            if (auto u = r.Vec3("up")) up = *u;
        }
        if (target && !r.Has("rotation")) {
            if (!Normalizable(up)) {
                r.Error(r.Has("up") ? "up" : "look_at",
                        fmt::format("up vector {} has zero length", Vec3Text(up)));
            } else if (!Normalizable(*target - key.position)) {
                r.Error("look_at", fmt::format("\"look_at\" {} is the camera position itself",
                                               Vec3Text(*target)));
            } else {
                try {
                    key.rotation = LookAtRotation(key.position, *target, up);
                    draft->has_rotation = true;
                } catch (const std::exception& e) {
                    r.Error("look_at", e.what());
                }
            }
        }
    } else if (kc.is_camera && r.Has("up")) {
        r.Error("up", "\"up\" in a camera key only applies with \"look_at\"");
    }
    if (r.Has("scale")) {
        const toml::node* node = r.Node("scale");
        std::optional<glm::dvec3> scale;
        if (node->is_number()) {
            if (auto s = r.Number("scale")) scale = glm::dvec3(*s);
        } else {
            scale = r.Vec3("scale");
        }
        if (scale) {
            if (scale->x <= 0.0 || scale->y <= 0.0 || scale->z <= 0.0)
                r.Error(
                    "scale",
                    fmt::format("\"scale\" must be positive, got {} (mirroring is not supported)",
                                node->is_number() ? FormatNumber(scale->x) : Vec3Text(*scale)));
            else
                key.scale = *scale;
        }
    }
    const bool tcb_path = kc.settings->path == anim::PathKind::Tcb;
    if (r.Has("tcb")) {
        if (r.Has("tension") || r.Has("continuity") || r.Has("bias"))
            r.Error("tcb", "give either \"tcb\" or tension/continuity/bias, not both");
        if (auto v = r.Vec3("tcb")) {
            if (glm::any(glm::lessThan(*v, glm::dvec3(-1.0))) ||
                glm::any(glm::greaterThan(*v, glm::dvec3(1.0))))
                r.Error("tcb",
                        fmt::format("\"tcb\" values must be in [-1, 1], got {}", Vec3Text(*v)));
            key.tension = v->x;
            key.continuity = v->y;
            key.bias = v->z;
        }
    }
    if (auto v = r.NumberIn("tension", -1.0, 1.0)) key.tension = *v;
    if (auto v = r.NumberIn("continuity", -1.0, 1.0)) key.continuity = *v;
    if (auto v = r.NumberIn("bias", -1.0, 1.0)) key.bias = *v;
    for (std::string_view k : {"tcb", "tension", "continuity", "bias"})
        if (r.Has(k) && !tcb_path)
            r.Error(k, fmt::format("\"{}\" only applies with path = \"tcb\"", k));
    const bool bezier = kc.settings->path == anim::PathKind::Bezier;
    if (auto t = r.Vec3("tangent_in")) key.tangent_in = *t;
    if (auto t = r.Vec3("tangent_out")) key.tangent_out = *t;
    for (std::string_view k : {"tangent_in", "tangent_out"})
        if (r.Has(k) && !bezier)
            r.Error(k, fmt::format("\"{}\" only applies with path = \"bezier\"", k));
}

std::string TimeText(const KeyDraft& d, bool from_frame, double frame) {
    if (from_frame)
        return fmt::format("frame {} (time {})", FormatNumber(frame), FormatNumber(d.key.time));
    return fmt::format("time {}", FormatNumber(d.key.time));
}

// Reads `key` (the [[...key]] array) and the table's static shorthand, checks
// what the Track constructor would reject so the messages can point at keys,
// then builds the Track.
anim::Track ReadTrack(TableReader& r, const KeyContext& kc, const TrackRead& track_read) {
    DiagnosticSink& sink = r.sink();
    const size_t errors_before = sink.ErrorCount();
    std::vector<KeyDraft> drafts;
    const toml::node* keys_node = r.Node("key");
    const bool shorthand =
        r.Has("position") || r.Has("rotation") || r.Has("scale") || r.Has("look_at");
    if (keys_node) {
        const toml::array* keys = keys_node->as_array();
        if (!keys || !keys->is_array_of_tables()) {
            r.Error("key",
                    fmt::format("\"key\" must be an array of tables: write each key as [[{}.key]]",
                                kc.is_camera ? "camera" : "object"));
            return anim::Track();
        }
        // Each key costs a few KB once built (follow-path frames, arc-length tables).
        if (static_cast<std::int64_t>(keys->size()) > kc.max_keys) {
            r.Error("key", LimitMessage("the track", static_cast<std::int64_t>(keys->size()),
                                        kc.max_keys, "keys", limit_flags::kKeys));
            return anim::Track();
        }
        if (shorthand) {
            for (std::string_view k : {"position", "rotation", "scale", "look_at"})
                if (r.Has(k))
                    r.Error(
                        k,
                        fmt::format(
                            "\"{}\" here is the shorthand for a single static key; with [[{}.key]] "
                            "tables, put it in the keys",
                            k, kc.is_camera ? "camera" : "object"));
        }
        std::vector<double> frames(keys->size(), 0.0);
        std::vector<bool> from_frame(keys->size(), false);
        for (size_t i = 0; i < keys->size(); ++i) {
            const toml::table& table = *keys->get(i)->as_table();
            TableReader kr(table, fmt::format("{} key {}", kc.owner, i + 1), sink,
                           kc.is_camera ? std::span<const std::string_view>(kCameraKeyKeys)
                                        : std::span<const std::string_view>(kObjectKeyKeys));
            KeyDraft draft;
            draft.loc = kr.TableLoc();
            if (i > 0) {
                // A key that leaves a channel out keeps the previous key's value,
                // as keying only the rotation in an animation package does; the
                // defaults (origin, identity, 1) would make the object jump.
                const anim::TrackKey& previous = drafts[i - 1].key;
                draft.key.position = previous.position;
                draft.key.rotation = previous.rotation;
                draft.key.scale = previous.scale;
                draft.key.euler_radians = previous.euler_radians;
                draft.key.euler_order = previous.euler_order;
                draft.euler_convention = drafts[i - 1].euler_convention;
            }
            if (kr.Has("time") && kr.Has("frame"))
                kr.Error("frame", "give either \"time\" or \"frame\", not both");
            if (auto t = kr.Number("time")) {
                draft.key.time = *t;
            } else if (auto f = kr.Number("frame")) {
                draft.key.time = *f / kc.fps;
                frames[i] = *f;
                from_frame[i] = true;
            } else if (!kr.Has("time") && !kr.Has("frame") && keys->size() > 1) {
                kr.Missing("time", "seconds, or \"frame\" instead");
            }
            if (i > 0 && (kr.Has("time") || kr.Has("frame")) &&
                draft.key.time <= drafts[i - 1].key.time && sink.ErrorCount() == errors_before) {
                kr.Error(kr.Has("time") ? "time" : "frame",
                         fmt::format("{} is not after key {}'s {}",
                                     TimeText(draft, from_frame[i], frames[i]), i,
                                     TimeText(drafts[i - 1], from_frame[i - 1], frames[i - 1])));
            }
            ReadKeyValues(kr, kc, &draft);
            drafts.push_back(std::move(draft));
        }
    } else if (shorthand) {
        KeyDraft draft;
        draft.loc = r.TableLoc();
        ReadKeyValues(r, kc, &draft);
        drafts.push_back(std::move(draft));
    }

    const anim::TrackSettings& settings = track_read.settings;
    const char* what = kc.is_camera ? "camera" : "object";
    if (drafts.size() < 2) {
        if (settings.timing == anim::TimingMode::ArcLength && r.Has("timing"))
            r.Error("timing",
                    fmt::format("timing = \"arc-length\" needs at least 2 keys, the {} has {}",
                                what, drafts.size()));
        if (settings.orientation == anim::OrientationMode::FollowPath && r.Has("orientation"))
            r.Error(
                "orientation",
                fmt::format("orientation = \"follow-path\" needs at least 2 keys, the {} has {}",
                            what, drafts.size()));
    }
    if (settings.orientation == anim::OrientationMode::FollowPath) {
        for (size_t i = 0; i < drafts.size(); ++i)
            if (drafts[i].has_rotation)
                sink.Warning(drafts[i].loc,
                             fmt::format("{} key {}: its rotation is not used with orientation = "
                                         "\"follow-path\"",
                                         kc.owner, i + 1));
    }
    if (settings.orientation == anim::OrientationMode::LinearEuler) {
        for (size_t i = 0; i < drafts.size(); ++i) {
            if (drafts[i].has_rotation && !drafts[i].rotation_is_euler)
                sink.Error(
                    drafts[i].loc,
                    fmt::format("{} key {}: orientation = \"linear-euler\" needs the rotation "
                                "as euler_deg",
                                kc.owner, i + 1));
            else if (drafts[i].euler_convention == anim::EulerConvention::Intrinsic)
                sink.Error(drafts[i].loc,
                           fmt::format("{} key {}: orientation = \"linear-euler\" supports only "
                                       "extrinsic Euler angles",
                                       kc.owner, i + 1));
        }
        // Keys without rotation interpolate from zero angles in the first key's order.
        for (KeyDraft& d : drafts)
            if (!d.key.euler_radians) {
                d.key.euler_radians = glm::dvec3(0.0);
                d.key.euler_order = drafts.front().key.euler_order;
            }
        for (size_t i = 1; i < drafts.size(); ++i)
            if (drafts[i].key.euler_order != drafts[0].key.euler_order)
                sink.Error(
                    drafts[i].loc,
                    fmt::format("{} key {}: orientation = \"linear-euler\" needs every key in "
                                "the same Euler order",
                                kc.owner, i + 1));
    }

    if (sink.ErrorCount() != errors_before || drafts.empty()) return anim::Track();
    std::vector<anim::TrackKey> keys;
    keys.reserve(drafts.size());
    for (const KeyDraft& d : drafts) keys.push_back(d.key);
    try {
        return anim::Track(std::move(keys), settings);
    } catch (const anim::AnimError& e) {
        const int index = e.key_index();
        if (index >= 0 && static_cast<size_t>(index) < drafts.size())
            sink.Error(drafts[static_cast<size_t>(index)].loc,
                       fmt::format("{} key {}: {}", kc.owner, index + 1, e.what()));
        else
            sink.Error(r.TableLoc(), fmt::format("{}: {}", kc.owner, e.what()));
    } catch (const std::exception& e) {
        sink.Error(r.TableLoc(), fmt::format("{}: {}", kc.owner, e.what()));
    }
    return anim::Track();
}

// ---------------------------------------------------------------------------
// The loader.

std::optional<glm::dvec3> ReadColor(TableReader& r, std::string_view key,
                                    std::optional<double> max) {
    std::optional<glm::dvec3> c = r.Vec3(key);
    if (!c) return std::nullopt;
    const bool negative = glm::any(glm::lessThan(*c, glm::dvec3(0.0)));
    const bool too_bright = max && glm::any(glm::greaterThan(*c, glm::dvec3(*max)));
    if (negative || too_bright) {
        r.Error(key, fmt::format("\"{}\" components must be in [0, {}], got {}", key,
                                 max ? FormatNumber(*max) : std::string("inf"), Vec3Text(*c)));
        return std::nullopt;
    }
    return c;
}

struct ObjectDraft {
    Object object;
    std::string mesh_text;
    FileLoc mesh_loc;
    std::string material_name;
    FileLoc material_loc;
    std::string parent_name;
    FileLoc parent_loc;
    FileLoc name_loc;
};

class Loader {
public:
    Loader(std::string path_for_messages, const LoadOptions& options)
        : sink_(path_for_messages),
          options_(options),
          display_path_(std::move(path_for_messages)) {}

    Scene Load(std::string_view text) {
        std::error_code ec;
        fs::path absolute = fs::absolute(fs::path(display_path_), ec).lexically_normal();
        scene_.path = absolute.string();
        scene_.directory = absolute.parent_path().string();

        toml::table root;
        try {
            root = toml::parse(text, std::string_view(display_path_));
        } catch (const toml::parse_error& e) {
            throw DiagnosticError(
                Diagnostic{Severity::Error, sink_.At(e.source()), std::string(e.description())});
        }
        TableReader top(root, "scene", sink_, kTopKeys);
        if (auto format = top.Integer("format"); format && *format != 1)
            top.Error("format",
                      fmt::format("unsupported \"format\" {}; this smear reads format 1", *format));
        ReadRender(top);
        ReadMaterials(top);
        ReadLights(top);
        ReadCamera(top);
        ReadObjects(top);
        ReadImports(top);
        Finish();
        return std::move(scene_);
    }

private:
    DiagnosticSink sink_;
    LoadOptions options_;
    std::string display_path_;
    Scene scene_;
    std::int64_t triangles_ = 0;  // over the meshes loaded so far

    const toml::table* SubTable(TableReader& top, std::string_view key) {
        const toml::node* node = top.Node(key);
        if (!node) return nullptr;
        if (const toml::table* t = node->as_table()) return t;
        top.Error(key, fmt::format("\"{}\" must be a table: write [{}]", key, key));
        return nullptr;
    }

    const toml::array* TableArray(TableReader& top, std::string_view key) {
        const toml::node* node = top.Node(key);
        if (!node) return nullptr;
        const toml::array* a = node->as_array();
        if (a && a->is_array_of_tables()) return a;
        top.Error(key, fmt::format("\"{}\" must be an array of tables: write each one as [[{}]]",
                                   key, key));
        return nullptr;
    }

    void ReadRender(TableReader& top) {
        RenderSettings& rs = scene_.render;
        const toml::table* table = SubTable(top, "render");
        if (!table) return;
        TableReader r(*table, "[render]", sink_, kRenderKeys);
        rs.loc = r.TableLoc();
        constexpr int64_t kMaxResolution = 65536;
        if (auto v = r.IntegerIn("width", 1, kMaxResolution)) rs.width = static_cast<int>(*v);
        if (auto v = r.IntegerIn("height", 1, kMaxResolution)) rs.height = static_cast<int>(*v);
        const ResourceLimits& limits = options_.limits;
        if (const std::int64_t pixels = std::int64_t{rs.width} * rs.height;
            pixels > limits.max_pixels)
            r.Error(r.Has("width") ? "width" : "height",
                    LimitMessage(fmt::format("width x height = {} x {}", rs.width, rs.height),
                                 pixels, limits.max_pixels, "pixels", limit_flags::kPixels));
        if (auto v = r.NumberIn("fps", 0.0, 10000.0, /*lo_open=*/true)) rs.fps = *v;
        if (const toml::node* frames = r.Node("frames")) {
            constexpr int64_t kFrameLimit = 100000000;
            const toml::array* a = frames->as_array();
            const bool single = frames->is_integer();
            const bool pair = a && a->size() == 2 && (*a)[0].is_integer() && (*a)[1].is_integer();
            if (!single && !pair) {
                r.Error("frames",
                        fmt::format(
                            "\"frames\" must be [first, last] (two integers, inclusive), got {}",
                            DescribeNode(*frames)));
            } else {
                const int64_t first =
                    single ? frames->as_integer()->get() : (*a)[0].as_integer()->get();
                const int64_t last = single ? first : (*a)[1].as_integer()->get();
                if (std::abs(first) > kFrameLimit || std::abs(last) > kFrameLimit)
                    r.Error("frames", fmt::format("\"frames\" must lie within +-{}", kFrameLimit));
                else if (first > last)
                    r.Error(
                        "frames",
                        fmt::format(
                            "\"frames\" [{}, {}] is reversed: the first frame comes after the last",
                            first, last));
                else if (last - first + 1 > limits.max_frames)
                    r.Error("frames", LimitMessage(fmt::format("\"frames\" [{}, {}]", first, last),
                                                   last - first + 1, limits.max_frames, "frames",
                                                   limit_flags::kFrames));
                else {
                    rs.first_frame = static_cast<int>(first);
                    rs.last_frame = static_cast<int>(last);
                }
            }
        }
        const toml::node* spp = r.Node("spp");
        if (spp && spp->is_integer() && spp->as_integer()->get() > limits.max_spp)
            r.Error("spp", LimitMessage("\"spp\"", spp->as_integer()->get(), limits.max_spp, "",
                                        limit_flags::kSpp));
        else if (auto v = r.IntegerIn("spp", 1, std::min<std::int64_t>(limits.max_spp, INT_MAX)))
            rs.spp = static_cast<int>(*v);
        if (auto v = r.NumberIn("shutter", 0.0, 1.0)) rs.shutter = *v;
        if (auto v = r.Enum<ShutterPosition>("shutter_position", kShutterPositions))
            rs.shutter_position = *v;
        if (const toml::node* curve = r.Node("shutter_curve")) {
            if (curve->is_string()) {
                if (auto v = r.Enum<ShutterCurve>("shutter_curve", kShutterCurves))
                    rs.shutter_curve = *v;
            } else if (const toml::table* t = curve->as_table()) {
                TableReader c(*t, "[render] shutter_curve", sink_, kShutterCurveKeys);
                auto values = c.Numbers("table");
                if (!c.Has("table"))
                    c.Missing("table",
                              "relative openness at equally spaced times, e.g. [0, 1, 1, 0]");
                if (values) {
                    const bool negative = std::any_of(values->begin(), values->end(),
                                                      [](double x) { return x < 0.0; });
                    const bool all_zero = std::all_of(values->begin(), values->end(),
                                                      [](double x) { return x == 0.0; });
                    if (values->size() < 2 || negative || all_zero)
                        c.Error("table",
                                "\"table\" needs at least 2 values, none negative and not all 0");
                    else {
                        rs.shutter_curve = ShutterCurve::Table;
                        rs.shutter_table = *values;
                    }
                }
            } else {
                r.Error(
                    "shutter_curve",
                    fmt::format(
                        "\"shutter_curve\" must be \"box\", \"triangle\" or {{ table = [...] }}, "
                        "got {}",
                        DescribeNode(*curve)));
            }
        }
        if (auto v = r.NumberIn("rolling_shutter", 0.0, 1.0)) rs.rolling_shutter = *v;
        if (auto v = r.IntegerIn("max_bounces", 0, 1024)) rs.max_bounces = static_cast<int>(*v);
        if (auto v = r.IntegerIn("seed", 0, std::nullopt)) rs.seed = static_cast<uint64_t>(*v);
        if (auto v = r.String("output")) {
            if (v->empty())
                r.Error("output", "\"output\" must not be empty");
            else
                rs.output = *v;
        }
        if (rs.last_frame > rs.first_frame && rs.output.find('#') == std::string::npos)
            r.Warning(r.Has("output") ? "output" : "frames",
                      fmt::format("\"output\" \"{}\" has no #### frame-number placeholder, so "
                                  "every frame writes the "
                                  "same file",
                                  rs.output));
    }

    void ReadMaterials(TableReader& top) {
        const toml::array* array = TableArray(top, "material");
        if (!array) return;
        static const std::vector<std::string_view> allowed =
            UnionOfTypedKeys("name", "type", kMaterialTypeKeys);
        std::map<std::string, FileLoc> seen;
        for (size_t i = 0; i < array->size(); ++i) {
            const toml::table& table = *array->get(i)->as_table();
            std::string context = fmt::format("material {}", i + 1);
            if (auto n = table.get_as<std::string>("name"))
                context = fmt::format("material \"{}\"", n->get());
            TableReader r(table, context, sink_, allowed);
            Material m;
            m.loc = r.TableLoc();
            if (auto name = r.String("name")) {
                m.name = *name;
                if (name->empty()) r.Error("name", "\"name\" must not be empty");
                auto [it, inserted] = seen.emplace(*name, r.KeyLoc("name"));
                if (!inserted)
                    r.Error("name", fmt::format("material name \"{}\" is already used at line {}",
                                                *name, it->second.line));
            } else if (!r.Has("name")) {
                r.Missing("name", "objects refer to materials by name");
            }
            std::string type_name = "diffuse";
            if (auto t = r.Enum<Material::Type>("type", kMaterialTypes)) {
                m.type = *t;
                type_name = std::string(NameOf(kMaterialTypes, *t));
                CheckTypedKeys(r, type_name, "material", kMaterialTypeKeys);
            } else if (!r.Has("type")) {
                CheckTypedKeys(r, "diffuse", "material", kMaterialTypeKeys);
            }
            const bool emissive = m.type == Material::Type::Emissive;
            if (auto c =
                    ReadColor(r, "color", emissive ? std::nullopt : std::optional<double>(1.0)))
                m.color = *c;
            if (m.type == Material::Type::Metal)
                if (auto v = r.NumberIn("roughness", 0.0, 1.0)) m.roughness = *v;
            if (m.type == Material::Type::Glass)
                if (auto v = r.NumberIn("ior", 1.0, 4.0)) m.ior = *v;
            if (emissive) {
                glm::dvec3 radiance = r.Has("emission") ? glm::dvec3(1.0) : m.color;
                if (auto e = ReadColor(r, "emission", std::nullopt)) radiance = *e;
                double strength = 1.0;
                if (auto s = r.NumberIn("strength", 0.0, std::nullopt)) strength = *s;
                m.emission = radiance * strength;
                // Each finite, the product may still overflow (1e300 x 1e10).
                if (!std::isfinite(m.emission.x + m.emission.y + m.emission.z))
                    r.Error(r.Has("strength") ? "strength" : "emission",
                            fmt::format("emission {} x strength {} overflows to infinity",
                                        Vec3Text(radiance), FormatNumber(strength)));
                if (!r.Has("emission") && !r.Has("color") && !r.Has("strength"))
                    r.Warning("type",
                              "emissive material without \"emission\", \"color\" or \"strength\" "
                              "glows at the "
                              "default colour [0.8, 0.8, 0.8]");
            }
            scene_.materials.push_back(std::move(m));
        }
    }

    void ReadLights(TableReader& top) {
        const toml::array* array = TableArray(top, "light");
        if (!array) return;
        static const std::vector<std::string_view> allowed =
            UnionOfTypedKeys("name", "type", kLightTypeKeys);
        FileLoc environment_loc;
        for (size_t i = 0; i < array->size(); ++i) {
            const toml::table& table = *array->get(i)->as_table();
            std::string context = fmt::format("light {}", i + 1);
            if (auto n = table.get_as<std::string>("name"))
                context = fmt::format("light \"{}\"", n->get());
            TableReader r(table, context, sink_, allowed);
            Light light;
            light.loc = r.TableLoc();
            (void)r.String("name");
            auto type = r.Enum<Light::Type>("type", kLightTypes);
            if (!r.Has("type")) r.Missing("type", "sphere, directional or environment");
            if (!type) continue;
            light.type = *type;
            CheckTypedKeys(r, NameOf(kLightTypes, *type), "light", kLightTypeKeys);
            if (auto c = ReadColor(r, "color", std::nullopt)) light.color = *c;
            switch (*type) {
                case Light::Type::Sphere:
                    if (auto p = r.Vec3("position")) light.position = *p;
                    if (auto v = r.NumberIn("radius", 0.0, std::nullopt, /*lo_open=*/true))
                        light.radius = *v;
                    if (auto v = r.NumberIn("power", 0.0, std::nullopt)) light.power = *v;
                    break;
                case Light::Type::Directional:
                    if (auto d = r.Vec3("direction")) {
                        if (!Normalizable(*d))
                            r.Error("direction",
                                    fmt::format("\"direction\" {} has zero length", Vec3Text(*d)));
                        else
                            light.direction = glm::normalize(*d);
                    }
                    if (auto v = r.NumberIn("angle_deg", 0.0, 90.0)) light.angle = glm::radians(*v);
                    if (auto v = r.NumberIn("irradiance", 0.0, std::nullopt)) light.irradiance = *v;
                    break;
                case Light::Type::Environment:
                    if (environment_loc.line > 0) {
                        r.Error(
                            "type",
                            fmt::format(
                                "a scene has at most one environment light; another is at line {}",
                                environment_loc.line));
                    }
                    environment_loc = r.TableLoc();
                    if (auto v = r.NumberIn("intensity", 0.0, std::nullopt)) light.intensity = *v;
                    if (auto map = r.String("map")) {
                        fs::path p = ResolvePath(*map);
                        std::error_code ec;
                        if (!fs::is_regular_file(p, ec))
                            r.Error("map",
                                    fmt::format("environment map \"{}\" not found (looked for {})",
                                                *map, p.string()));
                        else
                            light.map_path = p.string();
                    }
                    break;
            }
            scene_.lights.push_back(std::move(light));
        }
    }

    fs::path ResolvePath(const std::string& text) const {
        fs::path p(text);
        if (p.is_relative()) p = fs::path(scene_.directory) / p;
        return p.lexically_normal();
    }

    // What messages call a mesh: the path as seen from where the scene was named.
    std::string DisplayPath(const std::string& text) const {
        fs::path p(text);
        if (p.is_absolute()) return p.string();
        return (fs::path(display_path_).parent_path() / p).lexically_normal().string();
    }

    void ReadCamera(TableReader& top) {
        const toml::table* table = SubTable(top, "camera");
        if (!table) {
            // An imported glTF camera may stand in; ReadImports checks.
            if (!top.Has("camera") && !top.Has("import"))
                sink_.Error({display_path_, 1, 1},
                            "scene: missing [camera] table (fov_deg and a position or keys)");
            return;
        }
        static const std::vector<std::string_view> allowed =
            Concat({kCameraOwnKeys, kTrackSettingKeys});
        TableReader r(*table, "camera", sink_, allowed);
        scene_.camera.loc = r.TableLoc();
        if (auto fov = r.NumberIn("fov_deg", 0.0, 180.0, /*lo_open=*/true)) {
            if (*fov >= 180.0)
                r.Error("fov_deg", fmt::format("\"fov_deg\" must be less than 180, got {}",
                                               FormatNumber(*fov)));
            else
                scene_.camera.fov_y = glm::radians(*fov);
        }
        TrackRead settings = ReadTrackSettings(r, /*is_camera=*/true);
        KeyContext kc;
        kc.owner = "camera";
        kc.is_camera = true;
        kc.fps = scene_.render.fps;
        kc.settings = &settings.settings;
        kc.max_keys = options_.limits.max_keys;
        kc.camera_up = settings.settings.up;
        scene_.camera.track = ReadTrack(r, kc, settings);
    }

    void ReadObjects(TableReader& top) {
        const toml::array* array = TableArray(top, "object");
        if (!array) return;
        static const std::vector<std::string_view> allowed =
            Concat({kObjectOwnKeys, kTrackSettingKeys});
        std::vector<ObjectDraft> drafts;
        std::map<std::string, FileLoc> seen;
        for (size_t i = 0; i < array->size(); ++i) {
            const toml::table& table = *array->get(i)->as_table();
            std::string owner = fmt::format("object {}", i + 1);
            if (auto n = table.get_as<std::string>("name"))
                owner = fmt::format("object \"{}\"", n->get());
            TableReader r(table, owner, sink_, allowed);
            ObjectDraft d;
            d.object.loc = r.TableLoc();
            if (auto name = r.String("name")) {
                d.object.name = *name;
                d.name_loc = r.KeyLoc("name");
                if (name->empty()) r.Error("name", "\"name\" must not be empty");
                if (*name == "camera")
                    r.Error("name",
                            "\"camera\" is reserved for the camera (smear sample --object camera)");
                auto [it, inserted] = seen.emplace(*name, r.KeyLoc("name"));
                if (!inserted)
                    r.Error("name",
                            fmt::format("duplicate object name \"{}\" (first used at line {})",
                                        *name, it->second.line));
            } else if (!r.Has("name")) {
                r.Missing("name", "every object needs a unique name");
            }
            if (auto mesh = r.String("mesh")) {
                d.mesh_text = *mesh;
                d.mesh_loc = r.KeyLoc("mesh");
                if (mesh->empty()) r.Error("mesh", "\"mesh\" must not be empty");
            }
            if (auto material = r.String("material")) {
                d.material_name = *material;
                d.material_loc = r.KeyLoc("material");
                if (!r.Has("mesh"))
                    r.Error("material", "\"material\" needs a \"mesh\" to apply to");
            }
            if (auto parent = r.String("parent")) {
                d.parent_name = *parent;
                d.parent_loc = r.KeyLoc("parent");
            }
            TrackRead settings = ReadTrackSettings(r, /*is_camera=*/false);
            KeyContext kc;
            kc.owner = owner;
            kc.fps = scene_.render.fps;
            kc.settings = &settings.settings;
            kc.max_keys = options_.limits.max_keys;
            d.object.track = ReadTrack(r, kc, settings);
            drafts.push_back(std::move(d));
        }
        ResolveObjects(drafts);
    }

    void ResolveObjects(std::vector<ObjectDraft>& drafts) {
        std::vector<std::string_view> material_names;
        for (const Material& m : scene_.materials) material_names.push_back(m.name);
        std::vector<std::string_view> object_names;
        for (const ObjectDraft& d : drafts) object_names.push_back(d.object.name);

        std::vector<int> parent(drafts.size(), -1);
        for (size_t i = 0; i < drafts.size(); ++i) {
            ObjectDraft& d = drafts[i];
            if (!d.material_name.empty()) {
                auto it = std::find(material_names.begin(), material_names.end(), d.material_name);
                if (it == material_names.end())
                    sink_.Error(
                        d.material_loc,
                        fmt::format("object \"{}\": unknown material \"{}\"{}", d.object.name,
                                    d.material_name, DidYouMean(d.material_name, material_names)));
                else
                    d.object.material = static_cast<int>(it - material_names.begin());
            }
            if (!d.parent_name.empty()) {
                auto it = std::find(object_names.begin(), object_names.end(), d.parent_name);
                if (it == object_names.end())
                    sink_.Error(d.parent_loc, fmt::format("object \"{}\": unknown parent \"{}\"{}",
                                                          d.object.name, d.parent_name,
                                                          DidYouMean(d.parent_name, object_names)));
                else if (static_cast<size_t>(it - object_names.begin()) == i)
                    sink_.Error(d.parent_loc, fmt::format("object \"{}\" cannot be its own parent",
                                                          d.object.name));
                else
                    parent[i] = static_cast<int>(it - object_names.begin());
            }
            if (!d.mesh_text.empty()) d.object.mesh = LoadMesh(d);
        }

        // Cycles: walk up from every object; report each cycle once, at the
        // parent key of the object that appears first in the file.
        std::vector<int> state(drafts.size(), 0);  // 0 unvisited, 1 on the current walk, 2 done
        for (size_t start = 0; start < drafts.size(); ++start) {
            std::vector<int> walk;
            int at = static_cast<int>(start);
            while (at >= 0 && state[static_cast<size_t>(at)] == 0) {
                state[static_cast<size_t>(at)] = 1;
                walk.push_back(at);
                at = parent[static_cast<size_t>(at)];
            }
            if (at >= 0 && state[static_cast<size_t>(at)] == 1) {
                auto cycle_begin = std::find(walk.begin(), walk.end(), at);
                std::vector<int> cycle(cycle_begin, walk.end());
                const int first = *std::min_element(cycle.begin(), cycle.end());
                std::string chain;
                int c = first;
                do {
                    chain += fmt::format("\"{}\" -> ", drafts[static_cast<size_t>(c)].object.name);
                    c = parent[static_cast<size_t>(c)];
                } while (c != first);
                chain += fmt::format("\"{}\"", drafts[static_cast<size_t>(first)].object.name);
                sink_.Error(drafts[static_cast<size_t>(first)].parent_loc,
                            fmt::format("object \"{}\": the parent chain is a cycle: {}",
                                        drafts[static_cast<size_t>(first)].object.name, chain));
                for (int k : cycle) parent[static_cast<size_t>(k)] = -1;
            }
            for (int w : walk) state[static_cast<size_t>(w)] = 2;
        }

        // Parents before children, file order otherwise: emit each object's
        // not-yet-emitted ancestors (outermost first), then the object.
        std::vector<int> new_index(drafts.size(), -1);
        std::vector<size_t> order;
        for (size_t i = 0; i < drafts.size(); ++i) {
            std::vector<size_t> chain;
            for (int a = static_cast<int>(i); a >= 0 && new_index[static_cast<size_t>(a)] < 0;
                 a = parent[static_cast<size_t>(a)])
                chain.push_back(static_cast<size_t>(a));
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                new_index[*it] = static_cast<int>(order.size());
                order.push_back(*it);
            }
        }
        for (size_t k : order) {
            Object o = std::move(drafts[k].object);
            o.parent = parent[k] >= 0 ? new_index[static_cast<size_t>(parent[k])] : -1;
            scene_.objects.push_back(std::move(o));
        }
    }

    int LoadMesh(const ObjectDraft& d) {
        if (!options_.load_meshes) return -1;
        const fs::path path = ResolvePath(d.mesh_text);
        for (size_t i = 0; i < scene_.meshes.size(); ++i)
            if (scene_.meshes[i].path == path.string()) return static_cast<int>(i);
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) {
            sink_.Error(d.mesh_loc,
                        fmt::format("object \"{}\": mesh file \"{}\" not found (looked for {})",
                                    d.object.name, d.mesh_text, path.string()));
            return -1;
        }
        const ResourceLimits& limits = options_.limits;
        if (const std::uintmax_t bytes = fs::file_size(path, ec);
            !ec && bytes > static_cast<std::uintmax_t>(limits.max_file_mb) << 20) {
            sink_.Error(d.mesh_loc,
                        fmt::format("object \"{}\": ", d.object.name) +
                            LimitMessage(fmt::format("mesh file \"{}\"", d.mesh_text),
                                         static_cast<std::int64_t>((bytes + (1 << 20) - 1) >> 20),
                                         limits.max_file_mb, "MB", limit_flags::kFileMb));
            return -1;
        }
        std::vector<Diagnostic> messages;
        Mesh mesh;
        const bool ok = LoadObjMesh(path.string(), DisplayPath(d.mesh_text), &mesh, &messages);
        if (!ok)
            sink_.Error(d.mesh_loc, fmt::format("object \"{}\": could not load mesh \"{}\"",
                                                d.object.name, d.mesh_text));
        for (Diagnostic& m : messages) sink_.Add(std::move(m));
        if (!ok) return -1;
        triangles_ += static_cast<std::int64_t>(mesh.TriangleCount());
        if (triangles_ > limits.max_triangles) {
            sink_.Error(d.mesh_loc,
                        fmt::format("object \"{}\": ", d.object.name) +
                            LimitMessage(fmt::format("with mesh \"{}\" ({} triangles) the "
                                                     "scene's triangle count",
                                                     d.mesh_text, mesh.TriangleCount()),
                                         triangles_, limits.max_triangles, "triangles",
                                         limit_flags::kTriangles));
            return -1;
        }
        mesh.path = path.string();
        scene_.meshes.push_back(std::move(mesh));
        return static_cast<int>(scene_.meshes.size() - 1);
    }

    // [[import]] gltf = "shot.glb": the file's nodes become objects after the
    // scene's own, its meshes and lights join the scene's; its camera and its
    // animation's frame range apply unless the scene gives its own.
    void ReadImports(TableReader& top) {
        const toml::array* array = TableArray(top, "import");
        const toml::table* render = top.Node("render") ? top.Node("render")->as_table() : nullptr;
        const bool frames_given = render && render->contains("frames");
        const bool height_given = render && render->contains("height");
        const bool camera_given = top.Has("camera");
        bool camera_taken = false, frames_taken = false, all_imported = true;
        for (size_t i = 0; array && i < array->size(); ++i) {
            const toml::table& table = *array->get(i)->as_table();
            const std::string context = fmt::format("import {}", i + 1);
            TableReader r(table, context, sink_, kImportKeys);
            const size_t errors_before = sink_.ErrorCount();
            gltf::ImportOptions options;
            options.load_meshes = options_.load_meshes;
            options.max_triangles = options_.limits.max_triangles;
            const std::optional<std::string> file = r.String("gltf");
            if (!r.Has("gltf")) r.Missing("gltf", "the .gltf or .glb file to import");
            if (const toml::node* a = r.Node("animation")) {
                if (a->is_string())
                    options.animation_name = a->as_string()->get();
                else if (a->is_integer() && a->as_integer()->get() >= 0)
                    options.animation_index = a->as_integer()->get();
                else
                    r.Error("animation",
                            fmt::format("\"animation\" must be an animation's name or its index "
                                        "(0, 1, ...), got {}",
                                        DescribeNode(*a)));
            }
            const std::optional<std::string> camera = r.String("camera");
            const std::optional<std::string> prefix = r.String("prefix");
            int material = -1;
            if (auto name = r.String("material")) material = FindMaterial(r, "material", *name);
            std::vector<std::pair<std::string, int>> material_map;
            std::vector<FileLoc> material_map_locs;
            if (const toml::node* m = r.Node("materials")) {
                if (const toml::table* t = m->as_table()) {
                    for (auto&& [key, value] : *t) {
                        const FileLoc loc = sink_.At(key.source());
                        if (!value.is_string()) {
                            sink_.Error(loc,
                                        fmt::format("{}: materials.{} must name a [[material]], "
                                                    "got {}",
                                                    context, key.str(), DescribeNode(value)));
                            continue;
                        }
                        const int index = FindMaterialAt(loc, context, value.as_string()->get());
                        material_map.emplace_back(std::string(key.str()), index);
                        material_map_locs.push_back(loc);
                    }
                } else {
                    r.Error("materials",
                            fmt::format("\"materials\" must be a table of glTF material name = "
                                        "scene material name, got {}",
                                        DescribeNode(*m)));
                }
                if (material >= 0)
                    r.Error("materials",
                            "give either \"material\" (for every mesh) or "
                            "\"materials\", not both");
            }
            if (camera && camera_given)
                r.Warning("camera",
                          "\"camera\" is unused: the scene's [camera] table overrides "
                          "imported cameras");
            if (!file || file->empty() || sink_.ErrorCount() != errors_before) {
                if (file && file->empty()) r.Error("gltf", "\"gltf\" must not be empty");
                all_imported = false;
                continue;
            }
            const fs::path path = ResolvePath(*file);
            std::error_code ec;
            if (!fs::is_regular_file(path, ec)) {
                r.Error("gltf", fmt::format("glTF file \"{}\" not found (looked for {})", *file,
                                            path.string()));
                all_imported = false;
                continue;
            }
            gltf::Import imported;
            try {
                imported = gltf::ImportGltf(path.string(), DisplayPath(*file), options);
            } catch (const gltf::UnknownAnimation& e) {
                r.Error("animation", e.what());
                all_imported = false;
                continue;
            } catch (const DiagnosticError& e) {
                r.Error("gltf", fmt::format("could not import \"{}\"", *file));
                for (const Diagnostic& d : e.diagnostics()) sink_.Add(d);
                all_imported = false;
                continue;
            }
            for (Diagnostic& w : imported.warnings) sink_.Add(std::move(w));
            scene_.source_files.push_back(imported.path);
            for (const std::string& f : imported.external_files) scene_.source_files.push_back(f);

            // Material overrides, by the glTF material names.
            for (size_t k = 0; k < material_map.size(); ++k) {
                const std::string& name = material_map[k].first;
                const auto& names = imported.material_names;
                if (std::find(names.begin(), names.end(), name) == names.end()) {
                    std::vector<std::string_view> candidates(names.begin(), names.end());
                    std::string list;
                    for (const std::string& n : names)
                        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", n);
                    sink_.Error(
                        material_map_locs[k],
                        fmt::format("{}: \"{}\" has no material \"{}\"{}; it has {}", context,
                                    *file, name, DidYouMean(name, candidates), list));
                }
            }
            const int mesh_offset = static_cast<int>(scene_.meshes.size());
            for (Mesh& mesh : imported.meshes) {
                for (Material& m : mesh.materials)
                    for (const auto& [name, index] : material_map)
                        if (m.name == name && index >= 0)
                            m = scene_.materials[static_cast<size_t>(index)];
                scene_.meshes.push_back(std::move(mesh));
            }
            const int object_offset = static_cast<int>(scene_.objects.size());
            for (Object& o : imported.objects) {
                o.name = prefix.value_or("") + o.name;
                if (const int clash = scene_.FindObject(o.name); clash >= 0)
                    r.Error("gltf",
                            fmt::format("node \"{}\" of \"{}\" has the name of object \"{}\" "
                                        "({}); give this import a \"prefix\"",
                                        o.name, *file, o.name,
                                        scene_.objects[static_cast<size_t>(clash)].loc.ToString()));
                if (o.mesh >= 0) o.mesh += mesh_offset;
                if (o.parent >= 0) o.parent += object_offset;
                if (o.mesh >= 0 && material >= 0) o.material = material;
                o.loc = r.TableLoc();
                scene_.objects.push_back(std::move(o));
            }
            for (Light& light : imported.lights) {
                light.loc = r.TableLoc();
                scene_.lights.push_back(std::move(light));
            }

            if (!camera_given && !camera_taken) {
                const gltf::ImportedCamera* chosen = nullptr;
                for (const gltf::ImportedCamera& c : imported.cameras)
                    if (!camera || c.node_name == *camera ||
                        prefix.value_or("") + c.node_name == *camera) {
                        chosen = &c;
                        break;
                    }
                if (camera && !chosen) {
                    std::vector<std::string_view> names;
                    std::string list;
                    for (const gltf::ImportedCamera& c : imported.cameras) {
                        names.push_back(c.node_name);
                        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", c.node_name);
                    }
                    r.Error("camera",
                            fmt::format("\"{}\" has no perspective camera on a node named "
                                        "\"{}\"{}; {}",
                                        *file, *camera, DidYouMean(*camera, names),
                                        list.empty() ? "it has none" : "it has " + list));
                    all_imported = false;  // the camera error stands for the missing one
                } else if (chosen) {
                    scene_.camera = chosen->camera;
                    scene_.camera.loc = r.TableLoc();
                    camera_taken = true;
                    if (!height_given && chosen->aspect_ratio > 0.0) {
                        // The same range [render] height accepts; a tiny
                        // aspect ratio would make the height Inf (no int).
                        const double height =
                            std::round(scene_.render.width / chosen->aspect_ratio);
                        if (height >= 1.0 && height <= 65536.0)
                            scene_.render.height = static_cast<int>(height);
                        else
                            r.Error("camera",
                                    fmt::format("camera \"{}\"'s aspect ratio {} makes the "
                                                "height {} pixels at width {}, outside 1..65536; "
                                                "set [render] height",
                                                chosen->node_name, chosen->aspect_ratio, height,
                                                scene_.render.width));
                    }
                }
            } else if (camera && !camera_given) {
                r.Warning("camera", fmt::format("\"camera\" is unused: an earlier import "
                                                "already supplied the camera"));
            }

            // The animation's keyed span, frame F at time F / fps, rounded to
            // whole frames; several imports take the union.
            if (!frames_given && imported.animation >= 0) {
                const double fps = scene_.render.fps;
                const double first_frame = std::round(imported.start_time * fps);
                const double last_frame = std::round(imported.end_time * fps);
                // Frame numbers are ints; keyed times beyond their range
                // (the importer accepts any finite time) cannot be rendered.
                constexpr double kFrameLimit = 1e9;
                if (!(std::fabs(first_frame) <= kFrameLimit &&
                      std::fabs(last_frame) <= kFrameLimit)) {
                    r.Error("gltf", fmt::format("the animation's keys span {} s .. {} s, frames "
                                                "{} .. {} at {} fps: beyond +-{} frames; set "
                                                "[render] frames",
                                                imported.start_time, imported.end_time, first_frame,
                                                last_frame, fps, kFrameLimit));
                    continue;
                }
                const int first = static_cast<int>(first_frame);
                const int last = static_cast<int>(last_frame);
                RenderSettings& rs = scene_.render;
                rs.first_frame = frames_taken ? std::min(rs.first_frame, first) : first;
                rs.last_frame = frames_taken ? std::max(rs.last_frame, last) : last;
                frames_taken = true;
                if (rs.last_frame > rs.first_frame && rs.output.find('#') == std::string::npos)
                    r.Warning("gltf",
                              fmt::format("the animation spans frames {}..{} but \"output\" "
                                          "\"{}\" has no #### frame-number placeholder",
                                          rs.first_frame, rs.last_frame, rs.output));
            }
        }
        if (top.Has("import") && !camera_given && !camera_taken && all_imported)
            sink_.Error({display_path_, 1, 1},
                        "scene: missing [camera] table (fov_deg and a position or keys), and no "
                        "imported glTF file has a perspective camera");
    }

    int FindMaterial(TableReader& r, std::string_view key, const std::string& name) {
        return FindMaterialAt(r.KeyLoc(key), r.context(), name);
    }

    int FindMaterialAt(const FileLoc& loc, const std::string& context, const std::string& name) {
        std::vector<std::string_view> names;
        for (const Material& m : scene_.materials) names.push_back(m.name);
        auto it = std::find(names.begin(), names.end(), name);
        if (it != names.end()) return static_cast<int>(it - names.begin());
        sink_.Error(loc, fmt::format("{}: unknown material \"{}\"{}", context, name,
                                     DidYouMean(name, names)));
        return -1;
    }

    void Finish() {
        // Compiler order: by position in the scene file; a mesh's messages
        // stay right after the scene error that names the mesh.
        std::vector<Diagnostic>& all = sink_.diagnostics();
        std::vector<std::pair<std::pair<int, int>, size_t>> order;
        std::pair<int, int> last{0, 0};
        for (size_t i = 0; i < all.size(); ++i) {
            if (all[i].loc.file == display_path_) last = {all[i].loc.line, all[i].loc.column};
            order.push_back({last, i});
        }
        std::stable_sort(order.begin(), order.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::vector<Diagnostic> errors;
        for (const auto& [position, index] : order) {
            if (all[index].severity == Severity::Warning)
                scene_.warnings.push_back(all[index]);
            else
                errors.push_back(all[index]);
        }
        if (std::any_of(errors.begin(), errors.end(),
                        [](const Diagnostic& d) { return d.severity == Severity::Error; }))
            throw DiagnosticError(std::move(errors));
    }
};

}  // namespace

std::string_view PathKindName(anim::PathKind kind) {
    return NameOf(kPathKinds, kind);
}
std::string_view TimingModeName(anim::TimingMode mode) {
    return NameOf(kTimingModes, mode);
}
std::string_view OrientationModeName(anim::OrientationMode mode) {
    return NameOf(kOrientationModes, mode);
}
std::string_view SpeedKindName(anim::SpeedKind kind) {
    return NameOf(kSpeedKinds, kind);
}

// Below this sine of the angle between view and up, the camera's roll is
// decided by rounding noise (1e-6 rad is far below anything a user aims for).
constexpr double kMinUpSine = 1e-6;

Quat LookAtRotation(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up) {
    const glm::dvec3 view = target - eye;
    if (!Normalizable(view)) throw std::invalid_argument("look_at is the camera position itself");
    if (!Normalizable(up)) throw std::invalid_argument("the up vector has zero length");
    const glm::dvec3 forward = glm::normalize(view);
    const glm::dvec3 side = glm::cross(forward, glm::normalize(up));
    if (glm::length(side) < kMinUpSine)
        throw std::invalid_argument(fmt::format(
            "the view direction {} is parallel to the up vector {}; give another \"up\"",
            Vec3Text(forward), Vec3Text(up)));
    const glm::dvec3 right = glm::normalize(side);
    const glm::dvec3 true_up = glm::cross(right, forward);
    // Columns: camera +X, +Y, +Z in world space; the camera looks down -Z.
    const glm::dmat3 m(right, true_up, -forward);
    return anim::QuatFromRotationMatrix(m, kRotationMatrixTolerance);
}

Scene LoadSceneFromString(std::string_view text, const std::string& path_for_messages,
                          const LoadOptions& options) {
    Loader loader(path_for_messages, options);
    return loader.Load(text);
}

Scene LoadScene(const std::string& path, const LoadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    if (!in || fs::is_directory(path, ec))
        throw DiagnosticError(
            Diagnostic{Severity::Error, {path, 0, 0}, "cannot open the scene file"});
    // Read with a cap: the path may be a pipe, or /dev/zero, that never ends.
    const std::int64_t limit_mb = options.limits.max_file_mb;
    const std::uintmax_t cap = static_cast<std::uintmax_t>(limit_mb) << 20;
    const auto too_large = [&](std::string_view what, std::int64_t mb) {
        return DiagnosticError(
            Diagnostic{Severity::Error,
                       {path, 0, 0},
                       LimitMessage(what, mb, limit_mb, "MB", limit_flags::kFileMb)});
    };
    if (const std::uintmax_t bytes = fs::file_size(path, ec); !ec && bytes > cap)
        throw too_large("the scene file", static_cast<std::int64_t>((bytes + (1 << 20) - 1) >> 20));
    std::string text;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
        text.append(buffer, static_cast<size_t>(in.gcount()));
        if (text.size() > cap) throw too_large("the scene file (read so far)", limit_mb + 1);
    }
    return LoadSceneFromString(text, path, options);
}

}  // namespace smear::scene
