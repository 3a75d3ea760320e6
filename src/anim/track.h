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
// In ArcLength timing, rotation and (with ChannelDriver::ArcLength) scale keys
// sit at their keys' distances along the path, s_i = s(U = i), and are
// interpolated by distance: u = (s - s_i) / (s_{i+1} - s_i). Keys where the
// path does not move between them are passed in no time. A path of zero
// length interpolates rotation and scale by key times instead.

enum class OrientationMode {
    Slerp,        // shortest-path slerp between neighbouring keys
    Squad,        // C1 spherical cubic through every key
    FollowPath,   // -Z along the path tangent, up vector, rotation-minimising frame
    LinearEuler,  // componentwise Euler angles: WRONG on purpose, for figures only
};

// Outside [StartTime(), EndTime()]: Hold keeps the end values; Linear moves on
// with the end velocity (rotation and scale held); Cycle wraps time into the
// keyed span (period EndTime() - StartTime()).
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
    // Throws AnimError naming the key at fault (0-based index, also in
    // AnimError::key_index()): non-increasing times, NaN/Inf, zero-length
    // rotation, fewer keys than the curve needs (at least one; one is static).
    // Rotations are stored normalised.
    Track(std::vector<TrackKey> keys, TrackSettings settings);

    // Throws AnimError for a non-finite time. No allocation; O(log keys).
    Transform Evaluate(double time) const;
    // Distance travelled along the path at `time` (any timing mode), after
    // extrapolation: held at the ends for Hold and Linear, wrapped for Cycle.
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
    // Rotation-minimising frames at kFrameSamplesPerSegment equal steps of U
    // per segment (and U = end), FollowPath only.
    std::vector<Quat> follow_frames_;
    std::vector<double> follow_bank_;  // roll about -Z at the same samples, radians
    std::vector<Quat> squad_controls_;

    // Precomputed per-key and per-segment data so Evaluate only searches and
    // blends.
    static constexpr int kFrameSamplesPerSegment = 64;
    struct SlerpSegment {
        Quat from;     // key i's rotation
        Quat toward;   // unit, orthogonal to `from` in 4D, towards key i+1 (short arc)
        double angle;  // 4D angle from key i to key i+1 (half the rotation angle)
    };
    std::vector<double> times_;              // key times
    std::vector<double> inverse_durations_;  // 1 / (t_{i+1} - t_i)
    std::vector<double> key_lengths_;        // s(U = i), ArcLength timing and driver
    std::vector<double> inverse_key_spans_;  // 1 / (s_{i+1} - s_i), 0 where equal
    std::vector<Quat> aligned_rotations_;    // keys' rotations on one hemisphere
    std::vector<SlerpSegment> slerp_segments_;
    std::vector<glm::dvec3> euler_;                       // LinearEuler angles per key
    Channel<glm::dvec3> scale_channel_;                   // empty when every key has the same scale
    glm::dvec3 start_velocity_{0.0}, end_velocity_{0.0};  // dP/dt at the ends
    bool is_static_ = true;
    bool rotation_by_distance_ = false;  // ArcLength timing with a path that moves

    struct Location {
        double local_time;  // after extrapolation
        double U;           // path parameter
        double distance;    // s, only when needed (negative otherwise)
        int segment;        // rotation segment
        double u;           // rotation parameter within it
    };
    double LocalTime(double time) const;  // applies extrapolation
    Location Locate(double local_time, bool need_distance) const;
    Quat RotationAt(const Location& where) const;
    Quat FollowPathRotation(double U) const;
    void BuildFollowFrames();
    void BuildBankAngles();
};

}  // namespace smear::anim
