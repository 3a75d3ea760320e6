#pragma once
// The channels figure: every channel of a track that changes (x, y, z, the
// angle turned, scale) against time, keys marked, and for Kochanek-Bartels
// and Bezier paths the in and out tangents at each key.

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "anim/track.h"
#include "figure/plot.h"

namespace smear::figure {

struct TangentHandle {
    glm::dvec2 key{0.0};  // (t, value)
    // d value / dt arriving at and leaving the key; absent at the ends.
    std::optional<double> slope_in, slope_out;
    double reach = 0.0;  // seconds each handle spans
};

struct ChannelCurve {
    std::string name;                 // "x", "angle turned", "scale x", ...
    std::string unit;                 // "m", "°", ""
    std::vector<glm::dvec2> samples;  // (t, value)
    std::vector<glm::dvec2> keys;     // (t, value) where the track passes its keys
    std::vector<TangentHandle> tangents;
};

// Only channels whose value changes over the keyed time span; one "scale"
// channel when the scale stays uniform.
std::vector<ChannelCurve> ComputeChannels(const anim::Track& track, int samples = 600);

// Mark ids: "keys:<channel name>".
Figure ChannelsFigure(const std::vector<ChannelCurve>& channels, const std::string& title);

}  // namespace smear::figure
