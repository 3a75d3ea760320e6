// `smear sample` output checked against values worked out by hand from the
// keys in the scene below (not by calling the interpolator).

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace smear {
namespace {
using test::Quote;
using test::RunSmear;
using test::TempDir;

constexpr const char* kScene = R"(format = 1
[render]
fps = 10

[camera]
path = "linear"
  [[camera.key]]
  time = 0
  position = [0, 0, 5]
  look_at = [0, 0, 0]
  [[camera.key]]
  time = 1
  position = [5, 0, 0]
  look_at = [0, 0, 0]

[[object]]
name = "mover"
path = "linear"
  [[object.key]]
  time = 0
  position = [0, 0, 0]
  rotation = { axis = [0, 1, 0], angle_deg = 0 }
  scale = 1
  [[object.key]]
  time = 2
  position = [4, 2, -2]
  rotation = { axis = [0, 1, 0], angle_deg = 170 }
  scale = 3

[[object]]
name = "tilt"
path = "linear"
  [[object.key]]
  time = 0
  rotation = { axis = [1, 0, 0], angle_deg = 30 }
  [[object.key]]
  time = 3
  rotation = { axis = [1, 0, 0], angle_deg = 120 }

[[object]]
name = "rail"
path = "linear"
timing = "arc-length"
speed = "ease-in-out"
  [[object.key]]
  time = 0
  position = [0, 0, 0]
  [[object.key]]
  time = 1
  position = [1, 0, 0]
  [[object.key]]
  time = 2
  position = [3, 0, 0]

[[object]]
name = "child"
parent = "mover"
position = [1, 0, 0]
)";

// Linear interpolation and slerp of these keys take a handful of double
// operations (a sin/cos each); 1e-12 is some 5000 ulps at unit scale.
constexpr double kTol = 1e-12;
// Arc length: the interpolator's quadrature is exact for straight segments
// and its inverse converges to ~1e-12 of the path length (3 m); 1e-9 m leaves
// margin for the Newton/bisection stopping rule.
constexpr double kArcTol = 1e-9;

double Rad(double degrees) {
    return degrees * M_PI / 180.0;
}

struct Expected {
    double time;
    double t[3];
    double q[4];  // w, x, y, z (compared up to sign)
    double s[3];
};

class SampleCommand : public ::testing::Test {
protected:
    SampleCommand() : dir_("sample") { path_ = dir_.Write("anim.toml", kScene); }

    nlohmann::json Sample(const std::string& args) {
        const test::RunResult r = RunSmear("sample " + Quote(path_) + " " + args, dir_);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_TRUE(r.err.empty()) << r.err;
        return nlohmann::json::parse(r.out);
    }

    static void ExpectSample(const nlohmann::json& j, const Expected& e, double tol = kTol) {
        SCOPED_TRACE("time " + std::to_string(e.time));
        EXPECT_EQ(j.at("time").get<double>(), e.time);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(j.at("translation")[i].get<double>(), e.t[i], tol) << "translation " << i;
        const auto& q = j.at("rotation_wxyz");
        double dot = 0;
        for (int i = 0; i < 4; ++i) dot += q[i].get<double>() * e.q[i];
        const double sign = dot < 0 ? -1.0 : 1.0;
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(sign * q[i].get<double>(), e.q[i], kTol) << "rotation " << i;
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(j.at("scale")[i].get<double>(), e.s[i], kTol) << "scale " << i;
    }

    TempDir dir_;
    std::string path_;
};

TEST_F(SampleCommand, LinearPathSlerpAndScaleByHand) {
    // mover: u = t / 2 along its single segment. Position (4, 2, -2) u; angle
    // about +Y 170 u degrees (shortest path: forward, never the 190-degree
    // way round); scale 1 + 2 u.
    const nlohmann::json out = Sample("--object mover --time 0 --time 0.5 --time 1 --time 2");
    ASSERT_EQ(out.size(), 4u);
    for (size_t i = 0; i < out.size(); ++i) {
        const double t = out[i].at("time").get<double>();
        const double u = t / 2.0;
        const double half = Rad(170.0 * u) / 2.0;
        ExpectSample(out[i], {t,
                              {4 * u, 2 * u, -2 * u},
                              {std::cos(half), 0, std::sin(half), 0},
                              {1 + 2 * u, 1 + 2 * u, 1 + 2 * u}});
    }
    // At t = 1 the top has turned 85 degrees: w = cos(42.5 deg) > 0 with y > 0.
    EXPECT_NEAR(out[2]["rotation_wxyz"][0].get<double>() * out[2]["rotation_wxyz"][2].get<double>(),
                std::cos(Rad(42.5)) * std::sin(Rad(42.5)), kTol);
}

TEST_F(SampleCommand, MatrixIsRowMajorTranslateRotateScale) {
    // M = T R S at t = 0.5: u = 0.25, theta = 42.5 deg about Y, scale 1.5:
    // [[1.5 c, 0, 1.5 s, 1], [0, 1.5, 0, 0.5], [-1.5 s, 0, 1.5 c, -0.5], [0, 0, 0, 1]].
    const nlohmann::json out = Sample("--object mover --time 0.5");
    const double c = std::cos(Rad(42.5)), s = std::sin(Rad(42.5));
    const double expected[4][4] = {
        {1.5 * c, 0, 1.5 * s, 1}, {0, 1.5, 0, 0.5}, {-1.5 * s, 0, 1.5 * c, -0.5}, {0, 0, 0, 1}};
    const auto& m = out.at(0).at("matrix");
    ASSERT_EQ(m.size(), 4u);
    for (int r = 0; r < 4; ++r)
        for (int col = 0; col < 4; ++col)
            EXPECT_NEAR(m[r][col].get<double>(), expected[r][col], kTol) << "m" << r << col;
    EXPECT_FALSE(out.at(0).contains("s"));  // only in arc-length timing
}

TEST_F(SampleCommand, SlerpBetweenAxisAngleKeys) {
    // 30 -> 120 degrees about X over 3 s: at t = 1, 60 degrees; at t = 2, 90.
    const nlohmann::json out = Sample("--object tilt --time 1 --time 2");
    ExpectSample(out[0], {1, {0, 0, 0}, {std::cos(Rad(30)), std::sin(Rad(30)), 0, 0}, {1, 1, 1}});
    ExpectSample(out[1], {2, {0, 0, 0}, {std::cos(Rad(45)), std::sin(Rad(45)), 0, 0}, {1, 1, 1}});
}

TEST_F(SampleCommand, FramesRangesAndCommandLineOrder) {
    // fps 10: frame 5 is t = 0.5. The range 0:2:5 is 0, 0.5, 1, 1.5, 2.
    const nlohmann::json out =
        Sample("--object mover --time 1 --frame 5 --range 0:2:5 --time 0.25");
    const std::vector<double> times = {1, 0.5, 0, 0.5, 1, 1.5, 2, 0.25};
    ASSERT_EQ(out.size(), times.size());
    for (size_t i = 0; i < times.size(); ++i) {
        EXPECT_EQ(out[i]["time"].get<double>(), times[i]) << i;
        EXPECT_NEAR(out[i]["translation"][0].get<double>(), 2 * times[i], kTol) << i;
    }
}

TEST_F(SampleCommand, HoldsTheEndKeysOutsideTheKeyedSpan) {
    const nlohmann::json out = Sample("--object mover --time -1 --time 5");
    ExpectSample(out[0], {-1, {0, 0, 0}, {1, 0, 0, 0}, {1, 1, 1}});
    const double half = Rad(170) / 2;
    ExpectSample(out[1], {5, {4, 2, -2}, {std::cos(half), 0, std::sin(half), 0}, {3, 3, 3}});
}

TEST_F(SampleCommand, ArcLengthTimingWithEaseInOut) {
    // The rail's path is straight from x = 0 to 3 (length 3) over t in [0, 2];
    // ease-in-out puts it at s = 3 (1 - cos(pi tau)) / 2 with tau = t / 2,
    // whatever the middle key's time (so not at the key (1, 0, 0) at t = 1).
    const nlohmann::json out = Sample("--object rail --range 0:2:9");
    ASSERT_EQ(out.size(), 9u);
    for (const auto& j : out) {
        const double t = j["time"].get<double>();
        const double s = 3.0 * (1.0 - std::cos(M_PI * t / 2.0)) / 2.0;
        ASSERT_TRUE(j.contains("s"));
        EXPECT_NEAR(j["s"].get<double>(), s, kArcTol) << t;
        EXPECT_NEAR(j["translation"][0].get<double>(), s, kArcTol) << t;
        EXPECT_NEAR(j["translation"][1].get<double>(), 0.0, kArcTol) << t;
        EXPECT_NEAR(j["translation"][2].get<double>(), 0.0, kArcTol) << t;
    }
    EXPECT_NEAR(out[4]["translation"][0].get<double>(), 1.5, kArcTol);
}

TEST_F(SampleCommand, ChildrenComposeWithTheirParentUnlessLocal) {
    // World = mover(t) applied to the child's (1, 0, 0): at t = 0.5,
    // (1, 0.5, -0.5) + 1.5 * Ry(42.5 deg) (1, 0, 0) = (1 + 1.5 c, 0.5, -0.5 - 1.5 s).
    const double c = std::cos(Rad(42.5)), s = std::sin(Rad(42.5));
    const double half = Rad(42.5) / 2;
    const nlohmann::json world = Sample("--object child --time 0.5");
    ExpectSample(world[0], {0.5,
                            {1 + 1.5 * c, 0.5, -0.5 - 1.5 * s},
                            {std::cos(half), 0, std::sin(half), 0},
                            {1.5, 1.5, 1.5}});
    const nlohmann::json local = Sample("--object child --time 0.5 --local");
    ExpectSample(local[0], {0.5, {1, 0, 0}, {1, 0, 0, 0}, {1, 1, 1}});
}

TEST_F(SampleCommand, CameraLookAtKeys) {
    // From (0, 0, 5) looking at the origin the camera is unrotated; from
    // (5, 0, 0) it is turned +90 degrees about Y (its -Z then points along -X).
    // Half-way it has turned 45 degrees and moved to (2.5, 0, 2.5).
    const nlohmann::json out = Sample("--object camera --time 0 --time 0.5 --time 1");
    ExpectSample(out[0], {0, {0, 0, 5}, {1, 0, 0, 0}, {1, 1, 1}});
    ExpectSample(out[1],
                 {0.5, {2.5, 0, 2.5}, {std::cos(Rad(22.5)), 0, std::sin(Rad(22.5)), 0}, {1, 1, 1}});
    ExpectSample(out[2], {1, {5, 0, 0}, {std::cos(Rad(45)), 0, std::sin(Rad(45)), 0}, {1, 1, 1}});
    // The camera's +Z axis (matrix column 2) at t = 1 is +X: it looks down -X.
    const auto& m = out[2]["matrix"];
    EXPECT_NEAR(m[0][2].get<double>(), 1.0, kTol);
    EXPECT_NEAR(m[1][2].get<double>(), 0.0, kTol);
    EXPECT_NEAR(m[2][2].get<double>(), 0.0, kTol);
}

TEST_F(SampleCommand, CsvCarriesTheSameNumbers) {
    const nlohmann::json json = Sample("--object rail --time 0.5 --time 1.25");
    const test::RunResult r = RunSmear(
        "sample " + Quote(path_) + " --object rail --time 0.5 --time 1.25 --format csv", dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(r.out);
    std::string header;
    std::getline(lines, header);
    EXPECT_EQ(header,
              "time,tx,ty,tz,qw,qx,qy,qz,sx,sy,sz,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,"
              "m30,m31,m32,m33,s");
    for (size_t row = 0; row < 2; ++row) {
        std::string line;
        ASSERT_TRUE(std::getline(lines, line));
        std::vector<double> v;
        std::istringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
        ASSERT_EQ(v.size(), 28u);
        const auto& j = json[row];
        std::vector<double> want = {j["time"].get<double>()};
        for (const auto& x : j["translation"]) want.push_back(x.get<double>());
        for (const auto& x : j["rotation_wxyz"]) want.push_back(x.get<double>());
        for (const auto& x : j["scale"]) want.push_back(x.get<double>());
        for (const auto& r4 : j["matrix"])
            for (const auto& x : r4) want.push_back(x.get<double>());
        want.push_back(j["s"].get<double>());
        // Both formats print each double's shortest round-trip text: identical values.
        EXPECT_EQ(v, want) << line;
    }
    std::string extra;
    EXPECT_FALSE(std::getline(lines, extra)) << extra;
}

TEST_F(SampleCommand, BadRequestsExitNonZero) {
    struct Case {
        const char* args;
        const char* message;  // expected in stderr
    };
    const Case cases[] = {
        {"--object nope --time 0", "has no object \"nope\""},
        {"--object movr --time 0", "(did you mean \"mover\"?)"},
        {"--object mover", "needs at least one --time, --frame or --range"},
        {"--object mover --range 0:1", "must be START:END:COUNT"},
        {"--object mover --range 0:1:0", "must be START:END:COUNT"},
        {"--object mover --range a:1:3", "must be START:END:COUNT"},
        {"--object mover --time 0 --format xml", "format"},
    };
    for (const Case& c : cases) {
        const test::RunResult r = RunSmear("sample " + Quote(path_) + " " + c.args, dir_);
        EXPECT_NE(r.exit_code, 0) << c.args;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
    }
}

}  // namespace
}  // namespace smear
