#pragma once
// The speed figure: distance travelled s(t) and speed v(t) against time for an
// object's timing mode and speed profile, with the keys marked where the
// object passes them.

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "anim/track.h"
#include "figure/plot.h"

namespace smear::figure {

struct SpeedGeometry {
    double start_time = 0.0, end_time = 0.0;
    double length = 0.0;
    std::vector<glm::dvec2> distance;  // (t, s), dense
    // (t, v) per piece: speed may jump at a key (key timing), so each segment
    // between keys is its own piece.
    std::vector<std::vector<glm::dvec2>> speed;
    std::vector<double> key_times;          // when the object passes each key
    std::vector<glm::dvec2> distance_keys;  // (t, s) at the keys
    std::vector<glm::dvec2> speed_keys;     // (t, v) either side of each key
};

// Throws std::invalid_argument for a track without a path (fewer than 2 keys).
SpeedGeometry ComputeSpeedGeometry(const anim::Track& track, int samples_per_segment = 200);

// The time at which `track` has travelled `distance` (bisection on DistanceAt,
// which never decreases).
double TimeAtDistance(const anim::Track& track, double distance);

// Mark ids: "distance-keys", "speed-keys".
Figure SpeedFigure(const SpeedGeometry& geometry, const std::string& title);

}  // namespace smear::figure
