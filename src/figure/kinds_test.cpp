// Each figure kind built from a scene in scenes/ (or a small scene written
// here where scenes/ has none that fits), its geometry checked against values
// computed independently of the figure code, and its drawing written as SVG.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "anim/arclength.h"
#include "figure/arclength_figure.h"
#include "figure/canvas.h"
#include "figure/channels_figure.h"
#include "figure/euler_figure.h"
#include "figure/figures.h"
#include "figure/slerp_figure.h"
#include "figure/speed_figure.h"
#include "figure/test_support.h"
#include "scene/loader.h"
#include "util/test_temp_dir.h"

namespace smear::figure {
namespace {

using testing::CountOccurrences;
using testing::ReadFile;
using testing::SvgFill;

constexpr double kDegrees = 180.0 / std::numbers::pi;

scene::Scene LoadShipped(const std::string& name) {
    return scene::LoadScene(std::string(SMEAR_SOURCE_DIR) + "/scenes/" + name,
                            scene::LoadOptions{.load_meshes = false, .limits = {}});
}

scene::Scene LoadText(const std::string& text) {
    return scene::LoadSceneFromString(text, std::string(SMEAR_SOURCE_DIR) + "/scenes/test.toml",
                                      scene::LoadOptions{.load_meshes = false, .limits = {}});
}

const anim::Track& TrackOf(const scene::Scene& s, const std::string& object) {
    const int index = s.FindObject(object);
    if (index < 0) throw std::runtime_error("test scene lacks object " + object);
    return s.objects[index].track;
}

size_t CountMarks(const Drawing& d, const std::string& id) {
    size_t n = 0;
    for (const PageMark& m : d.marks) n += m.id == id;
    return n;
}

// Writes the figure as SVG and returns the file's text.
std::string RenderSvg(const Figure& figure, Drawing* drawing, const std::string& name) {
    const test::TempDir dir("figure_" + name);
    const std::filesystem::path file = dir / (name + ".svg");
    *drawing = WriteFigure(figure, file.string());
    return ReadFile(file);
}

// ---------------------------------------------------------------- arclength

TEST(ArcLengthFigure, CentripetalFlyerMarksEqualParameterAndEqualLength) {
    const scene::Scene s = LoadShipped("flyer.toml");
    const anim::PathCurve& curve = *TrackOf(s, "dart").path();
    const ArcLengthGeometry g = ComputeArcLengthGeometry(curve, 10, std::nullopt);
    ASSERT_EQ(g.parameter_marks.size(), 11u);
    ASSERT_EQ(g.arclength_marks.size(), 11u);
    // The flyer's path is nearly level (y 0.8..2) and wide in x and z.
    EXPECT_EQ(g.plane, Plane::XZ);

    // Six keys, five segments: u = 2/10, 4/10, ... land exactly on keys 1, 2, ...
    const std::vector<anim::TrackKey>& keys = TrackOf(s, "dart").keys();
    ASSERT_EQ(keys.size(), 6u);
    for (int k = 0; k < 6; ++k)
        for (int c = 0; c < 3; ++c)
            // Hermite segments reproduce their end points to rounding.
            EXPECT_NEAR(g.parameter_marks[2 * k][c], keys[k].position[c], 1e-12) << k;

    // Arc length measured here on an independent dense polyline of the curve.
    const int n = 50000;
    std::vector<glm::dvec3> dense;
    std::vector<double> cumulative{0.0};
    for (int i = 0; i <= n; ++i) {
        dense.push_back(curve.Evaluate(curve.ParameterEnd() * i / n));
        if (i > 0) cumulative.push_back(cumulative.back() + glm::length(dense[i] - dense[i - 1]));
    }
    // A 50000-chord polyline of a path with curvature under 10/m is short by
    // less than L (h kappa)^2 / 24 ~ 1e-8 m.
    EXPECT_NEAR(g.length, cumulative.back(), 1e-6);
    for (int i = 0; i <= 10; ++i) {
        const double target = cumulative.back() * i / 10.0;
        // Nearest dense sample to the mark, and its distance along the path.
        size_t best = 0;
        for (size_t j = 0; j < dense.size(); ++j)
            if (glm::length(dense[j] - g.arclength_marks[i]) <
                glm::length(dense[best] - g.arclength_marks[i]))
                best = j;
        // Within one chord (16 m / 50000 = 3e-4 m) of where it should be.
        EXPECT_NEAR(cumulative[best], target, 5e-4) << "s mark " << i;
        EXPECT_NEAR(g.parameter_mark_s[i], cumulative[static_cast<size_t>(i) * n / 10], 1e-6);
    }
    // The point of the figure: uneven key spacing spreads equal-u marks unevenly.
    double shortest = 1e9, longest = 0.0;
    for (int i = 1; i <= 10; ++i) {
        const double step = g.parameter_mark_s[i] - g.parameter_mark_s[i - 1];
        shortest = std::min(shortest, step);
        longest = std::max(longest, step);
    }
    EXPECT_GT(longest / shortest, 2.0);
}

TEST(ArcLengthFigure, DrawsElevenMarksOfEachKindInTheSvg) {
    const scene::Scene s = LoadShipped("flyer.toml");
    const ArcLengthGeometry g =
        ComputeArcLengthGeometry(*TrackOf(s, "dart").path(), 10, std::nullopt);
    Drawing d;
    const std::string svg = RenderSvg(ArcLengthFigure(g, "flyer"), &d, "arclength");
    EXPECT_EQ(CountMarks(d, "u-marks"), 11u);
    EXPECT_EQ(CountMarks(d, "s-marks"), 11u);
    EXPECT_EQ(CountMarks(d, "u-marks-plot"), 11u);
    EXPECT_EQ(CountMarks(d, "s-marks-plot"), 11u);
    EXPECT_EQ(CountMarks(d, "keys"), 12u);  // six keys on each path panel
    // Blue circles: 11 on the path, 11 on the plot, one legend sample; orange squares alike.
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kBlue)), 23u);
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kOrange)), 23u);
    EXPECT_GT(svg.size(), 20000u);
    // Page positions of the u marks follow their projected world positions.
    std::vector<glm::dvec2> page;
    for (const PageMark& m : d.marks)
        if (m.id == "u-marks") page.push_back(m.center);
    const glm::dvec2 a = Project(g.parameter_marks[0], Plane::XZ);
    const glm::dvec2 b = Project(g.parameter_marks[10], Plane::XZ);
    const double scale_x = (page[10].x - page[0].x) / (b.x - a.x);
    const double scale_y = (page[10].y - page[0].y) / (b.y - a.y);
    EXPECT_NEAR(scale_x, -scale_y, 1e-9 * std::abs(scale_x));  // equal aspect, y flipped
}

TEST(ArcLengthFigure, PlaneOptionAndBadInput) {
    const scene::Scene s = LoadShipped("flyer.toml");
    const anim::PathCurve& curve = *TrackOf(s, "dart").path();
    EXPECT_EQ(ComputeArcLengthGeometry(curve, 4, Plane::XY).plane, Plane::XY);
    EXPECT_EQ(ComputeArcLengthGeometry(curve, 4, std::nullopt).parameter_marks.size(), 5u);
    EXPECT_THROW(ComputeArcLengthGeometry(curve, 0, std::nullopt), std::invalid_argument);
    EXPECT_EQ(FractionLabel(0, 10, "u", "1"), "u = 0");
    EXPECT_EQ(FractionLabel(5, 10, "u", "1"), "5/10");
    EXPECT_EQ(FractionLabel(2, 4, "s", "L"), "1/2");
    EXPECT_EQ(FractionLabel(4, 4, "s", "L"), "s = L");
}

// ---------------------------------------------------------------- slerp

TEST(SlerpFigure, SpinningTopFirstStepIsA170DegreeArcAtConstantRate) {
    const scene::Scene s = LoadShipped("spinning_top.toml");
    const std::vector<anim::TrackKey>& keys = TrackOf(s, "top").keys();
    const SlerpGeometry g = ComputeSlerpGeometry(keys[0].rotation, keys[1].rotation, 10);
    // The file keys 0 and 170 degrees about one axis.
    EXPECT_NEAR(2.0 * g.half_angle * kDegrees, 170.0, 1e-3);  // axis written to 5 digits
    EXPECT_FALSE(g.flipped);
    ASSERT_EQ(g.slerp_marks.size(), 11u);
    for (int i = 0; i <= 10; ++i) {
        // The plane holds every slerped quaternion exactly: nothing is lost
        // outside it (rounding only).
        const anim::Quat q = anim::Slerp(i / 10.0, keys[0].rotation, keys[1].rotation);
        const glm::dvec4 v = ToVec4(q);
        const glm::dvec2 p = g.slerp_marks[i];
        EXPECT_NEAR(glm::length(v - (p.x * g.e1 + p.y * g.e2)), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(p), 1.0, 1e-12);
        // Slerp's marks sit at equal angles, 8.5 degrees of circle apart.
        EXPECT_NEAR(std::atan2(p.y, p.x) * kDegrees, 8.5 * i, 1e-3);
        // Lerp is inside the circle, nlerp on it in the same direction.
        const glm::dvec2 l = g.lerp_marks[i], nl = g.nlerp_marks[i];
        EXPECT_LE(glm::length(l), 1.0 + 1e-12);
        EXPECT_NEAR(glm::length(nl), 1.0, 1e-12);
        EXPECT_NEAR(l.x * nl.y - l.y * nl.x, 0.0, 1e-12);
    }
    // Rates: slerp 170 deg per unit u throughout; nlerp 2 sin(W)/|lerp|^2
    // radians, i.e. 2 sin(85 deg) at the ends and 4 tan(42.5 deg) halfway.
    // Central differences with h = 1e-5 are good to ~1e-8 of the value.
    for (const glm::dvec2& r : g.slerp_rate) EXPECT_NEAR(r.y, 170.0, 1e-3);
    const double w = g.half_angle;
    for (const glm::dvec2& r : g.nlerp_rate) {
        const double u = r.x;
        const double lerp2 = (1 - u) * (1 - u) + 2 * u * (1 - u) * std::cos(w) + u * u;
        EXPECT_NEAR(r.y, 2.0 * std::sin(w) / lerp2 * kDegrees, 1e-4) << "u = " << u;
    }
    EXPECT_NEAR(g.nlerp_rate.front().y, 2.0 * std::sin(85.0 / kDegrees) * kDegrees, 1e-3);
    EXPECT_NEAR(g.nlerp_rate[g.nlerp_rate.size() / 2].y, 4.0 * std::tan(w / 2.0) * kDegrees, 1e-4);
    EXPECT_NEAR(g.lerp_norm[g.lerp_norm.size() / 2].y, std::cos(w / 2.0), 1e-12);

    Drawing d;
    const std::string svg = RenderSvg(SlerpFigure(g, "top"), &d, "slerp");
    EXPECT_EQ(CountMarks(d, "slerp-marks"), 11u);
    EXPECT_EQ(CountMarks(d, "nlerp-marks"), 11u);
    EXPECT_EQ(CountMarks(d, "lerp-marks"), 11u);
    // Filled blue: 11 slerp marks and the legend's sample (lerp, nlerp are hollow).
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kBlue)), 12u);
    EXPECT_GT(svg.size(), 20000u);
}

TEST(SlerpFigure, AnglesPastHalfATurnTakeTheOtherHemisphere) {
    // 0 to 250 degrees about one axis: q1 = (cos 125, sin 125 axis) has w < 0,
    // so slerp heads for -q1 and turns 110 degrees the other way.
    const SlerpGeometry g = SlerpGeometryFromAngles(0.0, 250.0 / kDegrees, 10);
    EXPECT_TRUE(g.flipped);
    EXPECT_NEAR(2.0 * g.half_angle * kDegrees, 110.0, 1e-9);
    EXPECT_NEAR(g.p1.x, std::cos(125.0 / kDegrees), 1e-12);
    EXPECT_NEAR(g.p1.y, std::sin(125.0 / kDegrees), 1e-12);
    EXPECT_NEAR(glm::length(g.p1_near + g.p1), 0.0, 1e-12);
    // The chosen arc ends at q1_near; the other at -q1_near, the keyed q1.
    EXPECT_NEAR(glm::length(g.short_arc.back() - g.p1_near), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(g.long_arc.back() - g.p1), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(g.slerp_marks.back() - g.p1_near), 0.0, 1e-12);

    EXPECT_THROW(SlerpGeometryFromAngles(0.3, 0.3, 10), std::invalid_argument);
    EXPECT_THROW(SlerpGeometryFromAngles(0.0, std::numbers::pi, 10), std::invalid_argument);
}

// ---------------------------------------------------------------- speed

TEST(SpeedFigure, EaseInOutFlyerSpeedIsTheDerivativeOfDistance) {
    const scene::Scene s = LoadShipped("flyer.toml");
    const anim::Track& track = TrackOf(s, "dart");
    const SpeedGeometry g = ComputeSpeedGeometry(track);
    ASSERT_EQ(g.speed.size(), 1u);  // arc-length timing: one smooth piece
    EXPECT_NEAR(g.distance.back().y, g.length, 1e-9 * g.length);
    const double span = g.end_time - g.start_time;
    for (size_t i = 1; i + 1 < g.speed[0].size(); i += 37) {
        const double t = g.speed[0][i].x;
        const double h = 1e-5;
        const double numeric = (track.DistanceAt(t + h) - track.DistanceAt(t - h)) / (2.0 * h);
        // Central difference error ~ h^2 v''' plus U(s) inversion noise / h.
        EXPECT_NEAR(g.speed[0][i].y, numeric, 1e-4) << "t = " << t;
    }
    // Sine ease-in-out: v = L/T * pi/2 * sin(pi tau), zero at the ends.
    EXPECT_NEAR(g.speed[0].front().y, 0.0, 1e-12);
    EXPECT_NEAR(g.speed[0][g.speed[0].size() / 2].y, g.length / span * std::numbers::pi / 2.0,
                1e-9);
    // Keys are passed where the distance reaches their arc length.
    const anim::ArcLength arc(*track.path());
    ASSERT_EQ(g.key_times.size(), 6u);
    for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(track.DistanceAt(g.key_times[k]), arc.LengthAt(k), 1e-9) << k;

    Drawing d;
    const std::string svg = RenderSvg(SpeedFigure(g, "dart"), &d, "speed");
    EXPECT_EQ(CountMarks(d, "distance-keys"), 6u);
    EXPECT_EQ(CountMarks(d, "speed-keys"), 6u);
    // Red diamonds: 6 per panel and one legend sample per panel.
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kRed)), 14u);
}

TEST(SpeedFigure, KeyTimingJumpsInSpeedAtAKey) {
    const scene::Scene s = LoadText(R"(
format = 1
[camera]
fov_deg = 40
position = [0, 0, 5]
[[object]]
name = "box"
mesh = "meshes/cube.obj"
path = "linear"
  [[object.key]]
  time = 0.0
  position = [0, 0, 0]
  [[object.key]]
  time = 1.0
  position = [2, 0, 0]
  [[object.key]]
  time = 2.0
  position = [2, 3, 0]
)");
    const SpeedGeometry g = ComputeSpeedGeometry(TrackOf(s, "box"));
    ASSERT_EQ(g.speed.size(), 2u);
    for (const glm::dvec2& p : g.speed[0]) EXPECT_NEAR(p.y, 2.0, 1e-12);
    for (const glm::dvec2& p : g.speed[1]) EXPECT_NEAR(p.y, 3.0, 1e-12);
    // Keys 0 and 2 once, key 1 on both sides of the jump: 4 marks.
    ASSERT_EQ(g.speed_keys.size(), 4u);
    EXPECT_NEAR(g.speed_keys[1].y, 2.0, 1e-12);
    EXPECT_NEAR(g.speed_keys[2].y, 3.0, 1e-12);
    EXPECT_NEAR(g.distance.back().y, 5.0, 1e-12);
}

// ---------------------------------------------------------------- channels

TEST(ChannelsFigure, SpinningTopHasOnlyItsAngleWhichAddsUpTheSteps) {
    const scene::Scene s = LoadShipped("spinning_top.toml");
    const std::vector<ChannelCurve> channels = ComputeChannels(TrackOf(s, "top"));
    ASSERT_EQ(channels.size(), 1u);
    EXPECT_EQ(channels[0].name, "angle turned");
    // Eight slerped steps of 170 degrees; the axis is written to 5 digits.
    EXPECT_NEAR(channels[0].samples.back().y, 8 * 170.0, 1e-2);
    ASSERT_EQ(channels[0].keys.size(), 9u);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(channels[0].keys[k].y, 170.0 * k, 1e-2) << k;
}

TEST(ChannelsFigure, BezierKeysCarryTheirTangentsPerSecond) {
    const scene::Scene s = LoadText(R"(
format = 1
[camera]
fov_deg = 40
position = [0, 0, 5]
[[object]]
name = "ball"
mesh = "meshes/cube.obj"
path = "bezier"
  [[object.key]]
  time = 0.0
  position = [0, 0, 0]
  tangent_out = [3, 0, 0]
  scale = 1
  [[object.key]]
  time = 2.0
  position = [4, 1, 0]
  tangent_in = [0, 6, 0]
  scale = 2
)");
    const std::vector<ChannelCurve> channels = ComputeChannels(TrackOf(s, "ball"));
    std::vector<std::string> names;
    for (const ChannelCurve& c : channels) names.push_back(c.name);
    EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "scale"}));
    const ChannelCurve& x = channels[0];
    const ChannelCurve& y = channels[1];
    ASSERT_EQ(x.tangents.size(), 2u);
    // dP/dU over a 2 s segment: dx/dt = 3/2 leaving key 0, dy/dt = 6/2 arriving at key 1.
    ASSERT_TRUE(x.tangents[0].slope_out && y.tangents[1].slope_in);
    EXPECT_NEAR(*x.tangents[0].slope_out, 1.5, 1e-12);
    EXPECT_NEAR(*y.tangents[1].slope_in, 3.0, 1e-12);
    EXPECT_FALSE(x.tangents[0].slope_in);
    EXPECT_FALSE(x.tangents[1].slope_out);
    EXPECT_NEAR(x.keys[1].y, 4.0, 0.0);
    // The drawn curve leaves key 0 along the tangent: a finite difference agrees.
    const double h = x.samples[1].x - x.samples[0].x;
    EXPECT_NEAR((x.samples[1].y - x.samples[0].y) / h, 1.5, 0.05);  // O(h) one-sided error

    Drawing d;
    const std::string svg = RenderSvg(ChannelsFigure(channels, "ball"), &d, "channels");
    EXPECT_EQ(CountMarks(d, "keys:x"), 2u);
    EXPECT_EQ(CountMarks(d, "keys:scale"), 2u);
    EXPECT_EQ(d.plot_areas.size(), 3u);
    EXPECT_GT(svg.size(), 20000u);
}

// ---------------------------------------------------------------- euler

TEST(EulerFigure, DemoCubeTipsPassTheKeysAndSlerpKeepsAnEvenPace) {
    const scene::Scene s = LoadShipped("demo.toml");
    const anim::Track& track = TrackOf(s, "cube");
    const EulerGeometry g = ComputeEulerGeometry(track, glm::dvec3(0.0, 0.0, 1.0), 10);
    const std::vector<anim::TrackKey>& keys = track.keys();
    ASSERT_EQ(g.key_tips.size(), 3u);
    for (size_t k = 0; k < keys.size(); ++k) {
        // Both interpolations pass through each key orientation (the Euler
        // angles convert back to the key's quaternion to rounding).
        const glm::dvec3 tip = anim::Rotate(keys[k].rotation, glm::dvec3(0.0, 0.0, 1.0));
        EXPECT_NEAR(glm::length(g.key_tips[k] - tip), 0.0, 1e-12);
        EXPECT_NEAR(
            glm::length(anim::Rotate(EulerInterpolated(keys, keys[k].time), glm::dvec3(0, 0, 1)) -
                        tip),
            0.0, 1e-9);
    }
    for (const glm::dvec3& p : g.euler_path) EXPECT_NEAR(glm::length(p), 1.0, 1e-12);
    // The two paths differ between keys (Euler angles do not move along great circles).
    double apart = 0.0;
    for (size_t i = 0; i < g.euler_path.size(); ++i)
        apart = std::max(apart, glm::length(g.euler_path[i] - g.quaternion_path[i]));
    EXPECT_GT(apart, 0.01);
    // Slerp's angular speed is constant within each segment: the angle
    // between the keys over the segment's duration.
    const double first = anim::AngleBetween(keys[0].rotation, keys[1].rotation) /
                         (keys[1].time - keys[0].time) * kDegrees;
    for (const glm::dvec2& p : g.quaternion_speed)
        if (p.x < keys[1].time) {
            EXPECT_NEAR(p.y, first, 1e-6);
        }

    Drawing d;
    const std::string svg = RenderSvg(EulerFigure(g, "cube"), &d, "euler");
    EXPECT_EQ(CountMarks(d, "keys"), 3u);
    EXPECT_EQ(CountMarks(d, "euler-ticks"), 18u);  // 9 inner steps in each of 2 segments
    EXPECT_EQ(CountMarks(d, "quaternion-ticks"), 18u);
    // Filled black diamonds: three keys and the legend sample.
    EXPECT_EQ(CountOccurrences(svg, SvgFill(palette::kBlack)), 4u);
}

TEST(EulerFigure, AutomaticAxisIsOneThatMoves) {
    const scene::Scene s = LoadShipped("spinning_top.toml");
    // The top spins about an axis tilted 10 degrees from +Y: +Y's tip barely moves.
    const EulerGeometry g = ComputeEulerGeometry(TrackOf(s, "top"), std::nullopt, 4);
    EXPECT_NE(g.axis, glm::dvec3(0.0, 1.0, 0.0));
}

// ---------------------------------------------------------------- the table

TEST(FigureKinds, EveryKindBuildsFromAShippedScene) {
    struct Case {
        const char* kind;
        const char* scene;
        const char* object;
    };
    const Case cases[] = {
        {"arclength", "flyer.toml", "dart"},   {"speed", "flyer.toml", "dart"},
        {"slerp", "spinning_top.toml", "top"}, {"euler", "demo.toml", "cube"},
        {"channels", "demo.toml", "cube"},
    };
    // The rendered kinds (they read meshes) are checked in rendered_kinds_test.cpp.
    size_t drawn_from_keys = 0;
    for (const FigureKind& kind : FigureKinds()) drawn_from_keys += !kind.needs_meshes;
    ASSERT_EQ(drawn_from_keys, std::size(cases));
    EXPECT_TRUE(FindFigureKind("strobe")->needs_meshes);
    EXPECT_TRUE(FindFigureKind("motion")->needs_meshes);
    for (const Case& c : cases) {
        const scene::Scene s = LoadShipped(c.scene);
        const FigureKind* kind = FindFigureKind(c.kind);
        ASSERT_NE(kind, nullptr) << c.kind;
        FigureRequest request;
        request.scene = &s;
        request.object = s.FindObject(c.object);
        const Figure f = kind->build(request);
        const Drawing d = LayoutFigure(f, CairoTextMeasure());
        EXPECT_FALSE(d.marks.empty()) << c.kind;
        EXPECT_FALSE(f.title.empty()) << c.kind;
    }
    EXPECT_EQ(FindFigureKind("strobes"), nullptr);
    FigureRequest none;
    EXPECT_THROW(FindFigureKind("arclength")->build(none), std::invalid_argument);
}

TEST(FigureKinds, OptionParsing) {
    EXPECT_EQ(ParsePlane("xz"), Plane::XZ);
    EXPECT_EQ(ParsePlane("zy"), Plane::YZ);
    EXPECT_THROW(ParsePlane("xx"), std::invalid_argument);
    EXPECT_EQ(ParseAxis("-y"), glm::dvec3(0.0, -1.0, 0.0));
    EXPECT_EQ(ParseAxis("z"), glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_NEAR(glm::length(ParseAxis("1,1,0") - glm::dvec3(std::sqrt(0.5), std::sqrt(0.5), 0.0)),
                0.0, 1e-15);
    EXPECT_THROW(ParseAxis("0,0,0"), std::invalid_argument);
    EXPECT_THROW(ParseAxis("1,2"), std::invalid_argument);
    EXPECT_THROW(ParseAxis("up"), std::invalid_argument);
    EXPECT_EQ(ParseSpan("0.5:1.25"), glm::dvec2(0.5, 1.25));
    EXPECT_EQ(ParseSpan("-1:0"), glm::dvec2(-1.0, 0.0));
    EXPECT_THROW(ParseSpan("1:1"), std::invalid_argument);
    EXPECT_THROW(ParseSpan("0.5"), std::invalid_argument);
    EXPECT_THROW(ParseSpan("a:1"), std::invalid_argument);
    EXPECT_EQ(ParseComposite("average"), StrobeComposite::Average);
    EXPECT_THROW(ParseComposite("max"), std::invalid_argument);
}

}  // namespace
}  // namespace smear::figure
