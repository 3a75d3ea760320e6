#pragma once
// The strobe figure: the picture of what motion blur integrates. Left, the
// moving objects rendered sharp at K equally spaced instants of an exposure
// and composited as an onion skin; right, the same exposure rendered with
// motion blur.

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "figure/frame_render.h"
#include "figure/plot.h"
#include "scene/scene.h"

namespace smear::figure {

enum class StrobeComposite {
    // Each instant's moving objects laid over the last instant's frame, the
    // latest opaque and each earlier one fainter (opacity (i + 1) / K).
    Fade,
    // The plain mean of the K frames: what a K-sample box shutter would give.
    Average,
};

struct StrobeSettings {
    FrameRequest render;  // frame, size, samples per pixel of each instant
    int instants = 5;     // K, at least 2
    // The exposure [open, close] in seconds; default: the frame's shutter.
    std::optional<glm::dvec2> span;
    StrobeComposite composite = StrobeComposite::Fade;
    // Ghost this object and its descendants; default: every object that moves
    // over the exposure (every object when the camera moves).
    std::optional<int> object;
};

struct StrobeGeometry {
    int width = 0, height = 0;
    scene::ShutterInterval interval;  // the exposure both panels show
    bool frame_shutter = true;        // interval is the frame's own shutter
    int frame = 0;
    std::vector<double> times;   // the K instants
    std::vector<int> ghosted;    // object indices layered from each instant
    int instant_spp = 0;         // per output pixel of each instant
    int blur_spp = 0;            // K times instant_spp: both panels cost the same samples
    std::vector<float> onion;    // linear RGB, rows top to bottom
    std::vector<float> blurred;  // linear RGB
};

// Renders the instants (at twice the size, a quarter of the samples each,
// then averaged down, so the ghost masks from the object-id AOV have
// anti-aliased edges) and the blurred exposure. Throws std::invalid_argument
// for a closed shutter, K out of range or an exposure in which nothing moves.
StrobeGeometry ComputeStrobe(const scene::Scene& scene, const StrobeSettings& settings);

// Image ids: "onion", "blurred".
Figure StrobeFigure(const StrobeGeometry& geometry, const StrobeComposite composite,
                    const std::string& title);

// The object and every object parented to it, directly or not.
std::vector<int> ObjectAndDescendants(const scene::Scene& scene, int object);

}  // namespace smear::figure
