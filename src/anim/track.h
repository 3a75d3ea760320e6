#pragma once
// A track: an object's (or the camera's) keyframes and how to interpolate
// them, evaluated at any time to a Transform.

#include <memory>
#include <optional>
#include <vector>

#include "anim/arclength.h"
#include "anim/channel.h"
#include "anim/curve.h"
#include "anim/speed.h"
#include "anim/transform.h"

namespace smear::anim {

enum class TimingMode {
    Keys,       // segment i's parameter runs linearly in time between keys i and i+1
    ArcLength,  // the whole path at the speed profile, first key time to last
};

enum class OrientationMode {
    Slerp,       // shortest-path slerp between neighbouring keys
    Squad,       // C1 spherical cubic through every key
    FollowPath,  // -Z along the path tangent, up vector, rotation-minimising frame
    LinearEuler, // componentwise Euler angles: WRONG on purpose, for figures only
};

enum class Extrapolation { Hold, Linear, Cycle };

// Which parameter drives scale and the other channels.
enum class ChannelDriver { Time, ArcLength };

struct TrackKey {
    double time = 0.0;  // seconds, strictly increasing over a track's keys
    glm::dvec3 position{0.0};
    Quat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    // Kochanek-Bartels parameters and explicit tangents (see PathKey).
    double tension = 0.0;
    double continuity = 0.0;
    double bias = 0.0;
    std::optional<glm::dvec3> tangent_in;
    std::optional<glm::dvec3> tangent_out;
    // Only for OrientationMode::LinearEuler: the angles as the user wrote them.
    std::optional<glm::dvec3> euler_radians;
    EulerOrder euler_order = EulerOrder::XYZ;
};

struct TrackSettings {
    PathKind path = PathKind::Centripetal;
    TimingMode timing = TimingMode::Keys;
    SpeedProfile speed;  // with TimingMode::ArcLength
    OrientationMode orientation = OrientationMode::Slerp;
    glm::dvec3 up{0.0, 1.0, 0.0};  // FollowPath: the frame's initial up
    double bank = 0.0;             // FollowPath: roll into curves, radians per unit curvature
    ChannelInterpolation scale_interpolation = ChannelInterpolation::Linear;
    ChannelDriver scale_driver = ChannelDriver::Time;
    Extrapolation extrapolation = Extrapolation::Hold;
};

class Track {
public:
    Track();  // the identity, forever
    // Throws AnimError naming the key at fault: non-increasing times, NaN/Inf,
    // zero-length rotation, fewer keys than the curve needs.
    Track(std::vector<TrackKey> keys, TrackSettings settings);

    Transform Evaluate(double time) const;
    // Distance travelled along the path at `time` (any timing mode).
    double DistanceAt(double time) const;
    double PathLength() const;
    // The path's global parameter U at `time` (0 .. keys-1).
    double ParameterAt(double time) const;

    double StartTime() const;
    double EndTime() const;
    // No key differs from the first: one step is enough for Embree.
    bool IsStatic() const;

    const std::vector<TrackKey>& keys() const { return keys_; }
    const TrackSettings& settings() const { return settings_; }
    const PathCurve* path() const { return path_.get(); }  // null for 0 or 1 key

private:
    std::vector<TrackKey> keys_;
    TrackSettings settings_;
    std::shared_ptr<const PathCurve> path_;
    std::shared_ptr<const ArcLength> arc_length_;
    // Rotation-minimising frames at the keys' parameters, FollowPath only.
    std::vector<Quat> follow_frames_;
    std::vector<Quat> squad_controls_;

    double LocalTime(double time) const;  // applies extrapolation
};

}  // namespace smear::anim
