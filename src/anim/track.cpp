#include "anim/track.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>

#include "anim/error.h"

namespace smear::anim {
namespace {

// Shortest text that reads back as the same double ("0.5", "1", "0.1").
std::string Number(double value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string Vector(const glm::dvec3& v) {
    return "(" + Number(v.x) + ", " + Number(v.y) + ", " + Number(v.z) + ")";
}

bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Positions, scales and tangents enter cubic coefficients (a few times the
// values) that are squared for lengths: up to this magnitude that stays far
// inside double range (1.8e308), and it is far beyond any scene (the
// observable universe is ~1e27 m).
constexpr double kLargestValue = 1e100;

bool InRange(const glm::dvec3& v) {
    return std::abs(v.x) <= kLargestValue && std::abs(v.y) <= kLargestValue &&
           std::abs(v.z) <= kLargestValue;
}

[[noreturn]] void KeyError(int index, const std::string& what) {
    throw AnimError("key " + std::to_string(index) + ": " + what, index);
}

void ValidateKeys(std::vector<TrackKey>& keys, const TrackSettings& settings) {
    if (keys.empty()) throw AnimError("a track needs at least one key, got none");
    for (size_t k = 0; k < keys.size(); ++k) {
        const int i = static_cast<int>(k);
        TrackKey& key = keys[k];
        if (!std::isfinite(key.time)) KeyError(i, "time " + Number(key.time) + " is not finite");
        if (std::abs(key.time) > kLargestValue)
            KeyError(i, "time " + Number(key.time) + " is beyond +-" + Number(kLargestValue));
        if (k > 0 && !(key.time > keys[k - 1].time)) {
            KeyError(i, "time " + Number(key.time) + " is not after key " + std::to_string(i - 1) +
                            "'s time " + Number(keys[k - 1].time));
        }
        if (k > 0 && !std::isfinite(1.0 / (key.time - keys[k - 1].time))) {
            KeyError(i, "time " + Number(key.time) + " is too close to key " +
                            std::to_string(i - 1) + "'s time " + Number(keys[k - 1].time) +
                            " to interpolate between them");
        }
        const std::string beyond = " is beyond +-" + Number(kLargestValue);
        if (!IsFinite(key.position)) {
            KeyError(i, "position " + Vector(key.position) + " is not finite");
        }
        if (!InRange(key.position)) KeyError(i, "position " + Vector(key.position) + beyond);
        key.rotation = NormalizeOrThrow(key.rotation, i);
        if (!IsFinite(key.scale)) KeyError(i, "scale " + Vector(key.scale) + " is not finite");
        if (!InRange(key.scale)) KeyError(i, "scale " + Vector(key.scale) + beyond);
        const std::pair<const char*, double> tcb[] = {
            {"tension", key.tension}, {"continuity", key.continuity}, {"bias", key.bias}};
        for (const auto& [name, value] : tcb) {
            if (!std::isfinite(value)) {
                KeyError(i, std::string(name) + " " + Number(value) + " is not finite");
            }
        }
        if (key.tangent_in && !IsFinite(*key.tangent_in)) {
            KeyError(i, "tangent_in " + Vector(*key.tangent_in) + " is not finite");
        }
        if (key.tangent_in && !InRange(*key.tangent_in)) {
            KeyError(i, "tangent_in " + Vector(*key.tangent_in) + beyond);
        }
        if (key.tangent_out && !IsFinite(*key.tangent_out)) {
            KeyError(i, "tangent_out " + Vector(*key.tangent_out) + " is not finite");
        }
        if (key.tangent_out && !InRange(*key.tangent_out)) {
            KeyError(i, "tangent_out " + Vector(*key.tangent_out) + beyond);
        }
        if (key.euler_radians && !IsFinite(*key.euler_radians)) {
            KeyError(i, "Euler angles " + Vector(*key.euler_radians) + " are not finite");
        }
        if (settings.orientation == OrientationMode::LinearEuler &&
            key.euler_order != keys[0].euler_order) {
            KeyError(i,
                     "Euler order differs from key 0's; componentwise Euler interpolation "
                     "needs one order for the whole track");
        }
    }
}

void ValidateSettings(const TrackSettings& settings) {
    if (settings.orientation == OrientationMode::FollowPath) {
        if (!IsFinite(settings.up) || glm::length(settings.up) == 0.0) {
            throw AnimError("follow-path up vector " + Vector(settings.up) +
                            " must be finite and non-zero");
        }
        if (!std::isfinite(settings.bank)) {
            throw AnimError("bank " + Number(settings.bank) + " must be finite");
        }
    }
    if (settings.timing == TimingMode::ArcLength) ValidateSpeedProfile(settings.speed);
}

bool SameRotation(const Quat& a, const Quat& b) {
    return a == b || a == -b;
}

bool SameKeyValues(const TrackKey& a, const TrackKey& b, OrientationMode orientation) {
    if (a.position != b.position || a.scale != b.scale) return false;
    if (orientation == OrientationMode::LinearEuler) {
        return a.euler_radians == b.euler_radians &&
               (a.euler_radians || SameRotation(a.rotation, b.rotation));
    }
    // FollowPath ignores key rotations; a path that does not move is static.
    return orientation == OrientationMode::FollowPath || SameRotation(a.rotation, b.rotation);
}

double Dot4(const Quat& a, const Quat& b) {
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// The smallest rotation taking unit vector a onto unit vector b.
Quat RotationBetween(const glm::dvec3& a, const glm::dvec3& b) {
    const double c = glm::dot(a, b);
    if (c < -1.0 + 1e-12) {
        // Opposite: any half turn about an axis perpendicular to a.
        glm::dvec3 axis =
            glm::cross(a, std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
        axis = glm::normalize(axis);
        return Quat(0.0, axis.x, axis.y, axis.z);
    }
    const glm::dvec3 v = glm::cross(a, b);
    const Quat q(1.0 + c, v.x, v.y, v.z);
    return q * (1.0 / std::sqrt(Dot4(q, q)));
}

// An object frame whose -Z is `forward` and whose Y is `up` made
// perpendicular to it.
Quat FrameRotation(const glm::dvec3& forward, const glm::dvec3& up) {
    const glm::dvec3 z = -forward;
    const glm::dvec3 y = up;
    const glm::dvec3 x = glm::cross(y, z);
    return QuatFromRotationMatrix(glm::dmat3(x, y, z));
}

// A unit vector perpendicular to `forward`, as close to `up` as possible.
glm::dvec3 PerpendicularUp(const glm::dvec3& forward, const glm::dvec3& up) {
    glm::dvec3 r = up - glm::dot(up, forward) * forward;
    // Up along the tangent: fall back to the world axis least aligned with it.
    if (glm::length(r) < 1e-9 * glm::length(up)) {
        const glm::dvec3 a = glm::abs(forward);
        const glm::dvec3 axis = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0)
                                : a.y <= a.z             ? glm::dvec3(0, 1, 0)
                                                         : glm::dvec3(0, 0, 1);
        r = axis - glm::dot(axis, forward) * forward;
    }
    return glm::normalize(r);
}

}  // namespace

Track::Track() = default;

Track::Track(std::vector<TrackKey> keys, TrackSettings settings)
    : keys_(std::move(keys)), settings_(std::move(settings)) {
    ValidateSettings(settings_);
    ValidateKeys(keys_, settings_);
    const int count = static_cast<int>(keys_.size());

    is_static_ = std::all_of(keys_.begin(), keys_.end(), [&](const TrackKey& k) {
        return SameKeyValues(k, keys_[0], settings_.orientation);
    });

    times_.reserve(count);
    for (const TrackKey& k : keys_) times_.push_back(k.time);
    for (int i = 0; i + 1 < count; ++i) {
        inverse_durations_.push_back(1.0 / (times_[i + 1] - times_[i]));
    }

    // LinearEuler keys without angles take the angles of their quaternion.
    for (const TrackKey& k : keys_) {
        euler_.push_back(k.euler_radians ? *k.euler_radians : ToEuler(k.rotation, k.euler_order));
    }

    aligned_rotations_.reserve(count);
    for (int i = 0; i < count; ++i) {
        aligned_rotations_.push_back(
            i == 0 ? keys_[0].rotation
                   : AlignHemisphere(keys_[i].rotation, aligned_rotations_[i - 1]));
    }
    for (int i = 0; i + 1 < count; ++i) {
        // Slerp(u) = cos(u phi) q0 + sin(u phi) q_perp: one sincos per call.
        const Quat& q0 = aligned_rotations_[i];
        const Quat& q1 = aligned_rotations_[i + 1];
        const double angle = 0.5 * AngleBetween(q0, q1);
        const Quat perpendicular = q1 - q0 * Dot4(q0, q1);
        const double length = std::sqrt(Dot4(perpendicular, perpendicular));
        slerp_segments_.push_back(length > 0.0 && angle > 0.0
                                      ? SlerpSegment{q0, perpendicular * (1.0 / length), angle}
                                      : SlerpSegment{q0, Quat(0.0, 0.0, 0.0, 0.0), 0.0});
    }
    if (settings_.orientation == OrientationMode::Squad) {
        // The end keys are their own controls: that is what a phantom key
        // reflected through the end (q_{-1} = q_0 q_1^-1 q_0, as the curves'
        // P_{-1} = 2 P_0 - P_1) gives, since the two logs then cancel.
        for (int i = 0; i < count; ++i) {
            squad_controls_.push_back(i == 0 || i == count - 1
                                          ? aligned_rotations_[i]
                                          : SquadControlPoint(aligned_rotations_[i - 1],
                                                              aligned_rotations_[i],
                                                              aligned_rotations_[i + 1]));
        }
    }

    if (count >= 2) {
        std::vector<PathKey> path_keys;
        path_keys.reserve(count);
        for (const TrackKey& k : keys_) {
            path_keys.push_back(
                {k.position, k.tension, k.continuity, k.bias, k.tangent_in, k.tangent_out});
        }
        path_ = std::make_shared<const PathCurve>(std::move(path_keys), settings_.path);
        arc_length_ = std::make_shared<const ArcLength>(*path_);
        for (int i = 0; i < count; ++i) {
            key_lengths_.push_back(arc_length_->LengthAt(i));
            if (!std::isfinite(key_lengths_.back()))
                KeyError(i,
                         "the path up to this key is too long to measure in double precision "
                         "(its positions or tangents are too far apart)");
        }
        for (int i = 0; i + 1 < count; ++i) {
            const double span = key_lengths_[i + 1] - key_lengths_[i];
            inverse_key_spans_.push_back(span > 0.0 ? 1.0 / span : 0.0);
        }
        rotation_by_distance_ =
            settings_.timing == TimingMode::ArcLength && arc_length_->TotalLength() > 0.0;
    }

    const bool constant_scale = std::all_of(
        keys_.begin(), keys_.end(), [&](const TrackKey& k) { return k.scale == keys_[0].scale; });
    if (!constant_scale) {
        std::vector<Channel<glm::dvec3>::Key> scale_keys;
        for (int i = 0; i < count; ++i) {
            double parameter = keys_[i].time;
            if (settings_.scale_driver == ChannelDriver::ArcLength) {
                parameter = key_lengths_[i];
                if (i > 0 && !(parameter > key_lengths_[i - 1])) {
                    KeyError(i,
                             "scale is driven by distance, but the path does not move "
                             "between key " +
                                 std::to_string(i - 1) + " and key " + std::to_string(i) +
                                 "; give the keys different positions or "
                                 "drive scale by time");
                }
            }
            scale_keys.push_back({parameter, keys_[i].scale});
        }
        scale_channel_ = Channel<glm::dvec3>(std::move(scale_keys), settings_.scale_interpolation);
    }

    if (settings_.orientation == OrientationMode::FollowPath && path_) BuildFollowFrames();

    if (count >= 2 && settings_.extrapolation == Extrapolation::Linear) {
        const double end_u = path_->ParameterEnd();
        if (settings_.timing == TimingMode::Keys) {
            start_velocity_ = path_->Derivative(0.0) * inverse_durations_.front();
            end_velocity_ = path_->Derivative(end_u) * inverse_durations_.back();
        } else {
            // dP/dt = unit tangent * L * v(tau) / (tN - t0).
            const double rate = arc_length_->TotalLength() / (times_.back() - times_.front());
            auto velocity = [&](double U, double tau) {
                const glm::dvec3 d = path_->Derivative(U);
                const double speed = glm::length(d);
                return speed > 0.0 ? d * (rate * SpeedFraction(settings_.speed, tau) / speed)
                                   : glm::dvec3(0.0);
            };
            start_velocity_ = velocity(0.0, 0.0);
            end_velocity_ = velocity(end_u, 1.0);
        }
    }
}

void Track::BuildFollowFrames() {
    // Rotation-minimising frame by double reflection (Wang, Jüttler, Zheng &
    // Liu 2008): reflect the frame across the bisector plane of consecutive
    // sample points, then across the plane that takes the reflected tangent
    // onto the next tangent. Fourth-order accurate in the sample spacing; no
    // twist about the tangent accumulates, unlike Frenet frames, which flip
    // at inflections and are undefined on straight runs.
    const int samples = path_->SegmentCount() * kFrameSamplesPerSegment;
    std::vector<glm::dvec3> points(samples + 1), tangents(samples + 1);
    glm::dvec3 last_tangent(0.0);
    int first_defined = -1;
    for (int j = 0; j <= samples; ++j) {
        const double U = static_cast<double>(j) / kFrameSamplesPerSegment;
        points[j] = path_->Evaluate(U);
        const glm::dvec3 d = path_->Derivative(U);
        const double length = glm::length(d);
        // Where the path stops (coincident keys, step paths) keep heading.
        tangents[j] = length > 0.0 ? d / length : last_tangent;
        if (length > 0.0 && first_defined < 0) first_defined = j;
        last_tangent = tangents[j];
    }
    if (first_defined < 0) {
        // The path never moves: face -Z with the given up.
        follow_frames_.assign(samples + 1,
                              FrameRotation({0, 0, -1}, PerpendicularUp({0, 0, -1}, settings_.up)));
        return;
    }
    for (int j = 0; j < first_defined; ++j) tangents[j] = tangents[first_defined];

    follow_frames_.resize(samples + 1);
    glm::dvec3 r = PerpendicularUp(tangents[0], settings_.up);
    follow_frames_[0] = FrameRotation(tangents[0], r);
    for (int j = 0; j < samples; ++j) {
        const glm::dvec3 v1 = points[j + 1] - points[j];
        const double c1 = glm::dot(v1, v1);
        glm::dvec3 r_left = r, t_left = tangents[j];
        if (c1 > 0.0) {
            r_left = r - (2.0 / c1) * glm::dot(v1, r) * v1;
            t_left = tangents[j] - (2.0 / c1) * glm::dot(v1, tangents[j]) * v1;
        }
        const glm::dvec3 v2 = tangents[j + 1] - t_left;
        const double c2 = glm::dot(v2, v2);
        r = c2 > 0.0 ? r_left - (2.0 / c2) * glm::dot(v2, r_left) * v2 : r_left;
        // Reflections preserve length and angle; re-orthonormalise only to
        // stop rounding from accumulating over thousands of samples.
        r = PerpendicularUp(tangents[j + 1], r);
        follow_frames_[j + 1] = FrameRotation(tangents[j + 1], r);
    }
    BuildBankAngles();
}

void Track::BuildBankAngles() {
    follow_bank_.assign(follow_frames_.size(), 0.0);
    if (settings_.bank == 0.0) return;
    // Curvature of a C1 spline jumps at every key, and a roll that snaps as
    // the object passes a key is both wrong to the eye and unbounded work
    // for the motion-blur resampler. So the bank angle is tabulated at the
    // frame samples, with the two one-sided curvatures averaged at keys,
    // and blended linearly between samples: a continuous roll that matches
    // bank * curvature at every sample away from the keys.
    const double end = path_->ParameterEnd();
    const auto signed_curvature = [&](double U, const Quat& frame) {
        const glm::dvec3 d = path_->Derivative(U);
        const double speed = glm::length(d);
        if (speed == 0.0) return 0.0;
        const glm::dvec3 up = Rotate(frame, {0, 1, 0});
        return glm::dot(glm::cross(d, path_->SecondDerivative(U)), up) / (speed * speed * speed);
    };
    // Far below a sample spacing (1/64 of a segment), far above rounding of U.
    constexpr double kOneSided = 1e-9;
    for (size_t j = 0; j < follow_frames_.size(); ++j) {
        const double U = static_cast<double>(j) / kFrameSamplesPerSegment;
        const bool interior_key = j % kFrameSamplesPerSegment == 0 && U > 0.0 && U < end;
        const double curvature =
            interior_key ? 0.5 * (signed_curvature(U - kOneSided, follow_frames_[j]) +
                                  signed_curvature(U + kOneSided, follow_frames_[j]))
                         : signed_curvature(U, follow_frames_[j]);
        follow_bank_[j] = settings_.bank * curvature;
    }
}

Quat Track::FollowPathRotation(double U) const {
    const int last = static_cast<int>(follow_frames_.size()) - 1;
    const double x = std::clamp(U, 0.0, path_->ParameterEnd()) * kFrameSamplesPerSegment;
    const int j = std::min(static_cast<int>(x), last - 1);
    Quat q = last > 0 ? Slerp(x - j, follow_frames_[j], follow_frames_[j + 1]) : follow_frames_[0];
    // Between samples the blended frame's -Z is off the tangent by O(h²):
    // turn it onto the exact tangent by the smallest rotation.
    const glm::dvec3 d = path_->Derivative(U);
    const double speed = glm::length(d);
    if (speed > 0.0) {
        const glm::dvec3 forward = d / speed;
        q = RotationBetween(Rotate(q, {0, 0, -1}), forward) * q;
        if (settings_.bank != 0.0 && last > 0) {
            // Signed curvature about the frame's up is positive turning left,
            // which rolls the up vector towards the inside of the turn.
            const double w = std::clamp(x - j, 0.0, 1.0);
            const double bank = (1.0 - w) * follow_bank_[j] + w * follow_bank_[j + 1];
            q = q * QuatFromAxisAngle({0, 0, 1}, bank);
        }
    }
    return q;
}

double Track::LocalTime(double time) const {
    const double t0 = times_.front(), t1 = times_.back();
    if (time >= t0 && time <= t1) return time;
    if (settings_.extrapolation == Extrapolation::Cycle) {
        const double period = t1 - t0;
        const double wrapped = t0 + (time - t0) - period * std::floor((time - t0) / period);
        return std::clamp(wrapped, t0, t1);
    }
    return std::clamp(time, t0, t1);
}

Track::Location Track::Locate(double t, bool need_distance) const {
    Location where{t, 0.0, -1.0, 0, 0.0};
    if (settings_.timing == TimingMode::Keys || !rotation_by_distance_) {
        // The last key at or before t, as a segment start in [0, count - 2].
        const int i = static_cast<int>(std::upper_bound(times_.begin() + 1, times_.end() - 1, t) -
                                       times_.begin() - 1);
        const double u = std::clamp((t - times_[i]) * inverse_durations_[i], 0.0, 1.0);
        where.segment = i;
        where.u = u;
        if (settings_.timing == TimingMode::Keys) {
            where.U = i + u;
            if (need_distance) where.distance = arc_length_->LengthAt(where.U);
            return where;
        }
    }
    // ArcLength timing: distance from the speed profile over the keyed span.
    const double tau = (t - times_.front()) / (times_.back() - times_.front());
    const double s =
        DistanceFraction(settings_.speed, std::clamp(tau, 0.0, 1.0)) * arc_length_->TotalLength();
    where.distance = s;
    where.U = arc_length_->ParameterAt(s);
    if (rotation_by_distance_) {
        const int i =
            static_cast<int>(std::upper_bound(key_lengths_.begin() + 1, key_lengths_.end() - 1, s) -
                             key_lengths_.begin() - 1);
        where.segment = i;
        const double span = inverse_key_spans_[i];
        where.u = span > 0.0 ? std::clamp((s - key_lengths_[i]) * span, 0.0, 1.0) : 1.0;
    }
    return where;
}

Quat Track::RotationAt(const Location& where) const {
    const int i = where.segment;
    const double u = where.u;
    switch (settings_.orientation) {
        case OrientationMode::Slerp: {
            const SlerpSegment& s = slerp_segments_[i];
            if (s.angle == 0.0) return s.from;
            const double a = u * s.angle;
            const Quat q = s.from * std::cos(a) + s.toward * std::sin(a);
            return q * (1.0 / std::sqrt(Dot4(q, q)));
        }
        case OrientationMode::Squad:
            return Squad(u, aligned_rotations_[i], aligned_rotations_[i + 1], squad_controls_[i],
                         squad_controls_[i + 1]);
        case OrientationMode::FollowPath:
            return FollowPathRotation(where.U);
        case OrientationMode::LinearEuler:
            return QuatFromEuler(euler_[i] + u * (euler_[i + 1] - euler_[i]), keys_[0].euler_order);
    }
    return Quat(1.0, 0.0, 0.0, 0.0);
}

Transform Track::Evaluate(double time) const {
    if (!std::isfinite(time)) {
        throw AnimError("track evaluated at time " + Number(time) + "; expected a finite time");
    }
    if (keys_.empty()) return Transform{};
    // Exactly the key for static tracks, not a curve evaluation's rounding.
    if (is_static_ && settings_.orientation != OrientationMode::FollowPath) {
        return Transform{keys_[0].position, keys_[0].rotation, keys_[0].scale};
    }
    if (keys_.size() == 1) {
        return Transform{keys_[0].position, keys_[0].rotation, keys_[0].scale};
    }
    const double t = LocalTime(time);
    const bool distance_for_scale =
        !scale_channel_.empty() && settings_.scale_driver == ChannelDriver::ArcLength;
    const Location where = Locate(t, distance_for_scale);
    Transform x;
    x.translation = path_->Evaluate(where.U);
    x.rotation = RotationAt(where);
    x.scale = scale_channel_.empty()
                  ? keys_[0].scale
                  : scale_channel_.Evaluate(distance_for_scale ? where.distance : t);
    if (settings_.extrapolation == Extrapolation::Linear && time != t) {
        x.translation += (time < t ? start_velocity_ : end_velocity_) * (time - t);
        // Far enough from the keys, velocity * elapsed time leaves double range.
        if (!IsFinite(x.translation)) {
            throw AnimError("linear extrapolation to time " + Number(time) +
                            " moves the track beyond double range");
        }
    }
    return x;
}

double Track::DistanceAt(double time) const {
    if (!std::isfinite(time)) {
        throw AnimError("track distance asked at time " + Number(time) +
                        "; expected a finite time");
    }
    if (keys_.size() < 2) return 0.0;
    return Locate(LocalTime(time), true).distance;
}

double Track::PathLength() const {
    return arc_length_ ? arc_length_->TotalLength() : 0.0;
}

double Track::ParameterAt(double time) const {
    if (!std::isfinite(time)) {
        throw AnimError("track parameter asked at time " + Number(time) +
                        "; expected a finite time");
    }
    if (keys_.size() < 2) return 0.0;
    return Locate(LocalTime(time), false).U;
}

double Track::StartTime() const {
    return times_.empty() ? 0.0 : times_.front();
}
double Track::EndTime() const {
    return times_.empty() ? 0.0 : times_.back();
}
bool Track::IsStatic() const {
    return is_static_;
}

}  // namespace smear::anim
