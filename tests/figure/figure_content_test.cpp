// What `smear figure` draws, read back from its SVG and checked against
// `smear sample` on the same shipped scene: each mark or curve vertex must be
// an affine image of the value the scene gives there (a figure's axes are
// linear maps, whatever the layout picked), and there must be as many marks
// as the figure promises.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../scene/cli_support.h"
#include "scene/loader.h"
#include "svg_reading.h"

namespace {

using namespace smear::figure_test;
using smear::test::Quote;
using smear::test::ReadFile;
using smear::test::RunSmear;
using smear::test::TempDir;

const std::string kScenes = std::string(SMEAR_SOURCE_DIR) + "/scenes/";

// Each coordinate read back is within half a quantum of where the figure put
// it, and a least-squares fit through many such points is off by about as
// much again: two quanta bound the residual of an exactly placed figure.
constexpr double kPageTolerance = 2.0 * kSvgQuantum;

std::vector<SvgPath> FigurePaths(const TempDir& dir, const std::string& args) {
    const std::string out = (dir.path() / "figure.svg").string();
    const smear::test::RunResult run = RunSmear("figure " + args + " --out " + Quote(out), dir);
    EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
    return SvgPaths(ReadFile(out));
}

std::vector<Sampled> Sample(const TempDir& dir, const std::string& args) {
    const smear::test::RunResult run = RunSmear("sample " + args, dir);
    EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
    return ParseSamples(run.out);
}

// " --time T" for each, with every digit a double carries.
std::string TimeArgs(const std::vector<double>& times) {
    std::string args;
    char buffer[64];
    for (double t : times) {
        std::snprintf(buffer, sizeof buffer, " --time %.17g", t);
        args += buffer;
    }
    return args;
}

std::vector<glm::dvec2> FirstN(const std::vector<glm::dvec2>& v, size_t n) {
    return {v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(n, v.size()))};
}

std::vector<double> Component(const std::vector<glm::dvec2>& v, int c) {
    std::vector<double> out;
    for (const glm::dvec2& p : v) out.push_back(p[c]);
    return out;
}

// Rotates (0, 0, 1) by the sampled matrix: its third column (scale is 1 here).
glm::dvec3 ZTip(const Sampled& s) {
    return glm::normalize(glm::dvec3(s.matrix[2]));
}

// A curve value(t) plotted against time, read back. cairo merges runs of
// collinear segments, so the SVG keeps only some of the figure's vertices:
// each vertex's time is read from its page x instead, through the time axis
// that the curve's first and last vertex (never merged away) pin down.
struct PlottedCurve {
    double points_per_second = 0.0, x_at_start = 0.0, start = 0.0;
    std::vector<double> times;
    std::vector<double> page_y;
    double TimeAt(double page_x) const { return start + (page_x - x_at_start) / points_per_second; }
    double PageX(double t) const { return x_at_start + (t - start) * points_per_second; }
};

PlottedCurve ReadCurve(const std::vector<glm::dvec2>& vertices, double start, double end) {
    PlottedCurve c;
    c.start = start;
    c.x_at_start = vertices.front().x;
    c.points_per_second = (vertices.back().x - vertices.front().x) / (end - start);
    for (const glm::dvec2& v : vertices) {
        c.times.push_back(c.TimeAt(v.x));
        c.page_y.push_back(v.y);
    }
    return c;
}

// The residual allowed when fitting page y to values sampled at times read
// from page x: a time is off by up to half a quantum over the time scale,
// which moves the value by its fastest rate times that.
double FitTolerance(const PlottedCurve& c, const std::vector<double>& values,
                    double page_per_unit) {
    double fastest = 0.0;
    for (size_t i = 1; i < values.size(); ++i)
        if (c.times[i] > c.times[i - 1])
            fastest = std::max(fastest,
                               std::abs(values[i] - values[i - 1]) / (c.times[i] - c.times[i - 1]));
    return kPageTolerance +
           std::abs(page_per_unit) * fastest * 0.5 * kSvgQuantum / c.points_per_second;
}

TEST(FigureContent, ArcLengthMarksSitAtEqualDistancesAlongTheSampledPath) {
    TempDir dir("figure_content_arclength");
    const std::string flyer = Quote(kScenes + "flyer.toml");
    const std::vector<SvgPath> paths = FigurePaths(dir, "arclength " + flyer + " -o dart");
    // Orange squares: 11 on the path, 11 on the s(u) plot and the legend's
    // sample; blue circles alike.
    const std::vector<glm::dvec2> orange = FilledMarkCentres(paths, kOrange);
    ASSERT_EQ(orange.size(), 23u);
    EXPECT_EQ(FilledMarkCentres(paths, kBlue).size(), 23u);
    // Painting order: the middle panel's marks first, in order of s.
    const std::vector<glm::dvec2> marks = FirstN(orange, 11);

    // The dart is timed by arc length and arrives at 3 s, so its samples give
    // s(t) with the position; the points at s = i L / 10 follow by
    // interpolating between samples 1 ms apart (under 9 mm of path, so the
    // chord is within kappa h^2 / 8 < 1e-5 m of the curve: 3e-4 pt here).
    const std::vector<Sampled> samples = Sample(dir, flyer + " -o dart --range 0:3:3001");
    const double length = samples.back().s;
    std::vector<double> x, z;
    size_t j = 1;
    for (int i = 0; i <= 10; ++i) {
        const double target = length * i / 10.0;
        while (j + 1 < samples.size() && samples[j].s < target) ++j;
        const Sampled& a = samples[j - 1];
        const Sampled& b = samples[j];
        const double f = std::clamp((target - a.s) / (b.s - a.s), 0.0, 1.0);
        const glm::dvec3 p = glm::mix(a.translation, b.translation, f);
        x.push_back(p.x);
        z.push_back(p.z);
    }
    // The flyer is widest in x and z, so the default plane is xz.
    const Fit fx = AffineFit(x, Component(marks, 0));
    const Fit fz = AffineFit(z, Component(marks, 1));
    EXPECT_LT(fx.max_residual, kPageTolerance);
    EXPECT_LT(fz.max_residual, kPageTolerance);
    // Equal aspect, z drawn up the page (page y grows downwards).
    EXPECT_GT(fx.coefficients[0], 0.0);
    EXPECT_NEAR(fz.coefficients[0], -fx.coefficients[0], 1e-4 * fx.coefficients[0]);
}

TEST(FigureContent, SpeedCurveIsTheSampledDistanceAndKeysAreMarkedWhereTheyArePassed) {
    TempDir dir("figure_content_speed");
    const std::string flyer = Quote(kScenes + "flyer.toml");
    const std::vector<SvgPath> paths = FigurePaths(dir, "speed " + flyer + " -o dart");

    // s(t), blue, drawn over the keys' 0 to 3 s.
    const PlottedCurve curve = ReadCurve(LongestStroke(paths, kBlue), 0.0, 3.0);
    ASSERT_GT(curve.times.size(), 20u);
    std::vector<double> s;
    for (const Sampled& sample : Sample(dir, flyer + " -o dart" + TimeArgs(curve.times)))
        s.push_back(sample.s);
    const Fit fs = AffineFit(s, curve.page_y);
    EXPECT_LT(fs.max_residual, FitTolerance(curve, s, fs.coefficients[0]));

    // Red diamonds: six keys on each panel and a legend sample on each.
    const std::vector<glm::dvec2> red = FilledMarkCentres(paths, kRed);
    ASSERT_EQ(red.size(), 14u);
    // The distance panel's six, read back as times: the dart is at its keys
    // then. A mark's x is good to half a quantum, ~2e-5 s at this scale, in
    // which the dart moves less than 0.2 mm.
    std::vector<double> key_times;
    for (const glm::dvec2& mark : FirstN(red, 6)) key_times.push_back(curve.TimeAt(mark.x));
    const std::vector<Sampled> at_keys = Sample(dir, flyer + " -o dart" + TimeArgs(key_times));
    const smear::scene::Scene scene = smear::scene::LoadScene(
        kScenes + "flyer.toml", smear::scene::LoadOptions{.load_meshes = false, .limits = {}});
    const auto& keys = scene.objects[scene.FindObject("dart")].track.keys();
    ASSERT_EQ(keys.size(), at_keys.size());
    for (size_t k = 0; k < keys.size(); ++k)
        EXPECT_LT(glm::length(at_keys[k].translation - keys[k].position), 2e-4) << "key " << k;
}

TEST(FigureContent, SlerpMarksAreTheSampledRotationsAtTheirAnglesOnTheCircle) {
    TempDir dir("figure_content_slerp");
    const std::string top = Quote(kScenes + "spinning_top.toml");
    const std::vector<SvgPath> paths = FigurePaths(dir, "slerp " + top + " -o top");
    // Filled blue: the 11 slerp marks and the legend's sample.
    const std::vector<glm::dvec2> blue = FilledMarkCentres(paths, kBlue);
    ASSERT_EQ(blue.size(), 12u);
    const std::vector<glm::dvec2> marks = FirstN(blue, 11);

    // Keys 0 and 1 are 0.25 s apart and the top's orientation is slerp, so
    // its rotation at u = i / 10 is the sample at 0.025 i s.
    const std::vector<Sampled> samples = Sample(dir, top + " -o top --range 0:0.25:11");
    const glm::dvec4 e1 = samples.front().rotation_wxyz;
    glm::dvec4 q1 = samples.back().rotation_wxyz;
    if (glm::dot(q1, e1) < 0.0) q1 = -q1;
    const glm::dvec4 e2 = glm::normalize(q1 - glm::dot(q1, e1) * e1);
    std::vector<std::vector<double>> rows;
    std::vector<double> values;
    for (size_t i = 0; i < marks.size(); ++i) {
        glm::dvec4 q = samples[i].rotation_wxyz;
        if (glm::dot(q, e1) < 0.0) q = -q;  // q and -q are one rotation
        const double phi = std::atan2(glm::dot(q, e2), glm::dot(q, e1));
        // page = centre + radius (cos phi, -sin phi): q0 to the right, q1 counter-clockwise.
        rows.push_back({1.0, 0.0, std::cos(phi)});
        values.push_back(marks[i].x);
        rows.push_back({0.0, 1.0, -std::sin(phi)});
        values.push_back(marks[i].y);
        if (i == 10) {
            EXPECT_NEAR(phi * 180.0 / std::numbers::pi, 85.0, 1e-3);  // 5-digit axis
        }
    }
    const Fit fit = LeastSquares(rows, values);
    EXPECT_LT(fit.max_residual, kPageTolerance);
    EXPECT_GT(fit.coefficients[2], 50.0);  // a circle of real size, in points
}

TEST(FigureContent, EulerQuaternionTicksAreTheSampledTipsSeenOrthographically) {
    TempDir dir("figure_content_euler");
    const std::string top = Quote(kScenes + "spinning_top.toml");
    const std::vector<SvgPath> paths =
        FigurePaths(dir, "euler " + top + " -o top --axis z --marks 10");
    // Filled blue: 9 ticks inside each of the 8 segments and the legend's sample.
    const std::vector<glm::dvec2> blue = FilledMarkCentres(paths, kBlue);
    ASSERT_EQ(blue.size(), 8u * 9u + 1u);
    std::vector<double> times;
    for (int segment = 0; segment < 8; ++segment)
        for (int i = 1; i < 10; ++i) times.push_back(0.25 * segment + 0.025 * i);
    // The top's own orientation mode is slerp, so `smear sample` gives the
    // quaternion path the figure draws.
    const std::vector<Sampled> samples = Sample(dir, top + " -o top" + TimeArgs(times));
    // The top spins about one fixed axis, so every tip lies on one circle and
    // a 3-D fit would be singular: fit in the circle's plane instead, whose
    // image under any orthographic view is an affine map of the plane.
    const glm::dvec3 spin = glm::normalize(glm::dvec3(0.17365, 0.98481, 0.0));
    const glm::dvec3 e1 = glm::normalize(glm::cross(spin, glm::dvec3(0.0, 0.0, 1.0)));
    const glm::dvec3 e2 = glm::cross(spin, e1);
    std::vector<std::vector<double>> rows;
    for (const Sampled& s : samples) {
        const glm::dvec3 tip = ZTip(s);
        // On the circle: the tip keeps its height along the spin axis.
        EXPECT_NEAR(glm::dot(tip, spin), glm::dot(ZTip(samples.front()), spin), 1e-9);
        rows.push_back({glm::dot(tip, e1), glm::dot(tip, e2), 1.0});
    }
    const Fit fx = LeastSquares(rows, Component(FirstN(blue, times.size()), 0));
    const Fit fy = LeastSquares(rows, Component(FirstN(blue, times.size()), 1));
    EXPECT_LT(fx.max_residual, kPageTolerance);
    EXPECT_LT(fy.max_residual, kPageTolerance);
}

TEST(FigureContent, ChannelCurveIsTheSampledTranslationAndKeysSitOnIt) {
    TempDir dir("figure_content_channels");
    const std::string demo = Quote(kScenes + "demo.toml");
    const std::vector<SvgPath> paths = FigurePaths(dir, "channels " + demo + " -o cube");
    // The cube moves only in y (red, the first channel drawn) and turns; its
    // keys span 0 to 1.1 s.
    const PlottedCurve curve = ReadCurve(LongestStroke(paths, kRed), 0.0, 1.1);
    ASSERT_GT(curve.times.size(), 20u);
    std::vector<double> y;
    for (const Sampled& sample : Sample(dir, demo + " -o cube --local" + TimeArgs(curve.times)))
        y.push_back(sample.translation.y);
    const Fit fy = AffineFit(y, curve.page_y);
    EXPECT_LT(fy.max_residual, FitTolerance(curve, y, fy.coefficients[0]));

    // Filled black diamonds: three keys in each of the two panels and a legend
    // sample in each. The y panel's three sit at the keys' times and values.
    const std::vector<glm::dvec2> black = FilledMarkCentres(paths, kBlack);
    ASSERT_EQ(black.size(), 8u);
    const std::vector<Sampled> at_keys = Sample(dir, demo + " -o cube --local -t 0 -t 0.5 -t 1.1");
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(black[k].x, curve.PageX(at_keys[k].time), kPageTolerance) << "key " << k;
        EXPECT_NEAR(black[k].y, fy.coefficients[0] * at_keys[k].translation.y + fy.coefficients[1],
                    kPageTolerance)
            << "key " << k;
    }
}

}  // namespace
