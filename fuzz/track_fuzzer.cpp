// libFuzzer target: random keys, settings and times -> anim::Track.
//
// The contract (anim/track.h): the constructor either builds a track or
// throws AnimError; Evaluate, DistanceAt and ParameterAt at a non-finite time
// throw AnimError; at a finite time they return finite values (or throw
// AnimError), never NaN or Inf, never crash.
//
// Numbers are drawn mostly from a moderate range (what scenes hold), with a
// selector byte now and then choosing an edge value: 0, -0, denormals, huge,
// NaN, Inf. Key times are built as increments so most inputs reach past the
// "times must increase" check.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "anim/error.h"
#include "anim/track.h"
#include "fuzz/fuzz_support.h"

namespace {

using smear::anim::Quat;

double Edge(FuzzedDataProvider& in) {
    constexpr double kEdges[] = {
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-300,
        std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::min(),
        1e-12,
        1e12,
        1e150,
        1e300,
        -1e300,
        std::numeric_limits<double>::max(),
        std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN(),
    };
    return kEdges[in.ConsumeIntegralInRange<size_t>(0, std::size(kEdges) - 1)];
}

double Number(FuzzedDataProvider& in, double range) {
    // One in eight numbers is an edge value.
    if (in.ConsumeIntegralInRange<int>(0, 7) == 0) return Edge(in);
    return in.ConsumeFloatingPointInRange<double>(-range, range);
}

glm::dvec3 Vec3(FuzzedDataProvider& in, double range) {
    const double x = Number(in, range), y = Number(in, range), z = Number(in, range);
    return {x, y, z};
}

template <typename E>
E Pick(FuzzedDataProvider& in, int count) {
    return static_cast<E>(in.ConsumeIntegralInRange<int>(0, count - 1));
}

void Check(bool ok, const std::string& what) {
    if (!ok) smear::fuzz::Fail(what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace smear::anim;
    FuzzedDataProvider in(data, size);

    TrackSettings settings;
    settings.path = Pick<PathKind>(in, 6);
    settings.timing = Pick<TimingMode>(in, 2);
    settings.orientation = Pick<OrientationMode>(in, 4);
    settings.extrapolation = Pick<Extrapolation>(in, 3);
    settings.scale_interpolation = Pick<ChannelInterpolation>(in, 3);
    settings.scale_driver = Pick<ChannelDriver>(in, 2);
    settings.speed.kind = Pick<SpeedKind>(in, 6);
    settings.speed.accelerate_fraction = Number(in, 1.0);
    settings.speed.decelerate_fraction = Number(in, 1.0);
    const int table_points = in.ConsumeIntegralInRange<int>(0, 6);
    double tau = 0.0;
    for (int i = 0; i < table_points; ++i) {
        settings.speed.table.emplace_back(tau, Number(in, 4.0));
        tau = i + 2 == table_points ? 1.0 : tau + in.ConsumeFloatingPointInRange<double>(0.0, 0.5);
    }
    if (in.ConsumeBool()) settings.up = Vec3(in, 1.0);
    if (in.ConsumeBool()) settings.bank = Number(in, 3.0);

    std::vector<TrackKey> keys(in.ConsumeIntegralInRange<size_t>(0, 10));
    double time = Number(in, 100.0);
    for (TrackKey& key : keys) {
        key.time = time;
        // Mostly increasing; sometimes equal or backwards to reach the checks.
        time += in.ConsumeBool() ? std::abs(Number(in, 10.0)) : Number(in, 10.0);
        key.position = Vec3(in, 100.0);
        if (in.ConsumeBool()) {
            key.rotation = Quat(Number(in, 1.0), Number(in, 1.0), Number(in, 1.0), Number(in, 1.0));
        }
        if (in.ConsumeBool()) key.scale = Vec3(in, 10.0);
        if (in.ConsumeBool()) {
            key.tension = Number(in, 1.0);
            key.continuity = Number(in, 1.0);
            key.bias = Number(in, 1.0);
        }
        if (in.ConsumeBool()) key.tangent_in = Vec3(in, 100.0);
        if (in.ConsumeBool()) key.tangent_out = Vec3(in, 100.0);
        if (in.ConsumeBool()) key.euler_radians = Vec3(in, 10.0);
        key.euler_order = Pick<EulerOrder>(in, 6);
    }

    // SMEAR_FUZZ_VERBOSE=1 ./track_fuzzer crash-file: print what the input decodes to.
    static const bool verbose = std::getenv("SMEAR_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
        std::fprintf(stderr, "path %d timing %d orientation %d extrapolation %d speed %d\n",
                     static_cast<int>(settings.path), static_cast<int>(settings.timing),
                     static_cast<int>(settings.orientation),
                     static_cast<int>(settings.extrapolation),
                     static_cast<int>(settings.speed.kind));
        for (const TrackKey& k : keys)
            std::fprintf(stderr, "key t=%.17g p=(%.17g %.17g %.17g) q=(%g %g %g %g) s=(%g %g %g)\n",
                         k.time, k.position.x, k.position.y, k.position.z, k.rotation.w,
                         k.rotation.x, k.rotation.y, k.rotation.z, k.scale.x, k.scale.y, k.scale.z);
        for (const TrackKey& k : keys)
            if (k.tangent_in || k.tangent_out) {
                const glm::dvec3 a = k.tangent_in.value_or(glm::dvec3(0.0));
                const glm::dvec3 b = k.tangent_out.value_or(glm::dvec3(0.0));
                std::fprintf(stderr, "tangents in=(%.17g %.17g %.17g) out=(%.17g %.17g %.17g)\n",
                             a.x, a.y, a.z, b.x, b.y, b.z);
            }
    }
    std::optional<Track> track;
    try {
        track.emplace(std::move(keys), settings);
    } catch (const AnimError&) {
        return 0;  // rejected with a message: fine
    } catch (const std::exception& e) {
        smear::fuzz::Fail(std::string("Track constructor threw a non-AnimError: ") + e.what());
    }

    const double start = track->StartTime(), end = track->EndTime();
    const double span = end - start;
    Check(std::isfinite(start) && std::isfinite(end) && span >= 0.0, "start/end time");
    Check(std::isfinite(track->PathLength()) && track->PathLength() >= 0.0, "path length");
    while (in.remaining_bytes() > 0) {
        // Times around the keyed span (extrapolation included), or anything.
        double t = in.ConsumeBool()
                       ? start + in.ConsumeFloatingPointInRange<double>(-2.0, 3.0) * (span + 1.0)
                       : Number(in, 1e4);
        try {
            const Transform x = track->Evaluate(t);
            const double s = track->DistanceAt(t);
            const double U = track->ParameterAt(t);
            Check(std::isfinite(t), "a non-finite time was accepted");
            if (!smear::fuzz::IsFinite(x)) {
                char text[256];
                std::snprintf(text, sizeof text,
                              "Evaluate returned a non-finite transform at t=%.17g: translation "
                              "(%g %g %g) rotation (%g %g %g %g) scale (%g %g %g)",
                              t, x.translation.x, x.translation.y, x.translation.z, x.rotation.w,
                              x.rotation.x, x.rotation.y, x.rotation.z, x.scale.x, x.scale.y,
                              x.scale.z);
                smear::fuzz::Fail(text);
            }
            Check(std::isfinite(s) && std::isfinite(U),
                  "distance " + std::to_string(s) + " or parameter " + std::to_string(U) +
                      " not finite at t=" + std::to_string(t));
            const double q = x.rotation.w * x.rotation.w + x.rotation.x * x.rotation.x +
                             x.rotation.y * x.rotation.y + x.rotation.z * x.rotation.z;
            // Rotations are unit quaternions; 1e-9 is far above double
            // rounding after a few normalised products, far below any real
            // drift.
            Check(std::abs(q - 1.0) < 1e-9, "rotation not unit length");
        } catch (const AnimError&) {
            // Once built, a track evaluates everywhere in its keyed span and
            // under Hold and Cycle everywhere at all. Only linear
            // extrapolation may leave double range, far from the keys.
            const bool may_overflow =
                settings.extrapolation == Extrapolation::Linear && (t < start || t > end);
            Check(!std::isfinite(t) || may_overflow, "Evaluate threw at time " + std::to_string(t));
        } catch (const std::exception& e) {
            smear::fuzz::Fail(std::string("Evaluate threw a non-AnimError: ") + e.what());
        }
    }
    return 0;
}
