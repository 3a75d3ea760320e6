#pragma once
// The figure kinds `smear figure KIND` draws, as a table: each kind turns a
// scene object (and the command's options) into a Figure. A new kind is one
// more row in FigureKinds().

#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "figure/plot.h"
#include "figure/projection.h"
#include "figure/strobe_figure.h"
#include "scene/scene.h"

namespace smear::figure {

struct FigureOptions {
    std::optional<Plane> plane;          // arclength: projection plane (default: widest)
    int marks = 10;                      // steps of u, s or time between marks
    std::optional<double> from_degrees;  // slerp: rotation angles instead of keys
    std::optional<double> to_degrees;
    std::optional<glm::dvec3> axis;       // euler: body axis to trace (default: widest path)
    std::optional<double> width, height;  // page size in points
    // strobe and motion render the scene:
    std::optional<int> frame;         // default: the scene's first frame
    std::optional<int> render_width;  // pixels (default 320 or the scene's, if smaller)
    std::optional<int> spp;           // per pixel (default 8; strobe: of each instant)
    int threads = 0;                  // 0 = every core
    int instants = 5;                 // strobe: K
    std::optional<glm::dvec2> span;   // strobe: exposure [start, end] in seconds
    StrobeComposite composite = StrobeComposite::Fade;
    std::optional<int> grid;            // motion: pixels between arrows
    std::optional<double> arrow_scale;  // motion: drawn length per pixel of motion
};

struct FigureRequest {
    const scene::Scene* scene = nullptr;
    int object = -1;  // index into scene->objects; -1 only where the kind allows it
    FigureOptions options;
};

struct FigureKind {
    std::string_view name;
    std::string_view summary;  // one line for --help
    // false: the kind can draw without an object (slerp with --from/--to).
    bool (*needs_object)(const FigureOptions& options);
    Figure (*build)(const FigureRequest& request);
    bool needs_meshes;  // it renders the scene; the others draw from the keys alone
};

std::span<const FigureKind> FigureKinds();
const FigureKind* FindFigureKind(std::string_view name);  // null if unknown

// Throws std::invalid_argument naming the bad value and what was expected.
Plane ParsePlane(std::string_view text);
// "x", "-y", "+z" or "a,b,c" (any length > 0), normalised.
glm::dvec3 ParseAxis(std::string_view text);
// "START:END" in seconds, START < END.
glm::dvec2 ParseSpan(std::string_view text);
StrobeComposite ParseComposite(std::string_view text);  // "fade" or "average"

}  // namespace smear::figure
