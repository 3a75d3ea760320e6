// The rendered figure kinds (strobe, motion) through the real binary, their
// SVG read back (the embedded images' pixels and the arrows drawn over them)
// and checked against `smear sample` and `smear render` on shipped scenes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../scene/cli_support.h"
#include "image/image_io.h"
#include "scene/loader.h"
#include "svg_reading.h"

namespace {

using namespace smear::figure_test;
using smear::test::Quote;
using smear::test::ReadFile;
using smear::test::RunSmear;
using smear::test::TempDir;

const std::string kScenes = std::string(SMEAR_SOURCE_DIR) + "/scenes/";

double ToLinear(uint8_t code) {
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

std::string Smear(const TempDir& dir, const std::string& args) {
    const smear::test::RunResult run = RunSmear(args, dir);
    EXPECT_EQ(run.exit_code, 0) << args << ": " << run.err;
    return run.out;
}

// " -t T" for each time, with every digit a double carries.
std::string TimeArgs(const std::vector<double>& times) {
    std::string args;
    char buffer[64];
    for (double t : times) {
        std::snprintf(buffer, sizeof buffer, " -t %.17g", t);
        args += buffer;
    }
    return args;
}

// The pinhole camera of scene.h / camera.h, written out again here: camera
// looks down -Z, vertical field of view, raster y down, pixel centres at +0.5.
struct Pinhole {
    glm::dmat4 camera_to_world{1.0};
    double fov_y = 0.0;
    int width = 0, height = 0;
    glm::dvec2 Project(const glm::dvec3& world) const {
        const glm::dvec3 c = glm::dvec3(glm::inverse(camera_to_world) * glm::dvec4(world, 1.0));
        const double t = std::tan(0.5 * fov_y);
        const double aspect = static_cast<double>(width) / height;
        return {(c.x / (-c.z * t * aspect) + 1.0) * 0.5 * width,
                (1.0 - c.y / (-c.z * t)) * 0.5 * height};
    }
    // The world point at `distance` along the ray through a raster point.
    glm::dvec3 Unproject(glm::dvec2 raster, double distance) const {
        const double t = std::tan(0.5 * fov_y);
        const double aspect = static_cast<double>(width) / height;
        const glm::dvec3 d = glm::normalize(glm::dvec3((2.0 * raster.x / width - 1.0) * t * aspect,
                                                       (1.0 - 2.0 * raster.y / height) * t, -1.0));
        return glm::dvec3(camera_to_world * glm::dvec4(distance * d, 1.0));
    }
};

Pinhole SceneCamera(const TempDir& dir, const std::string& scene_file, int width, int height) {
    const smear::scene::Scene scene = smear::scene::LoadScene(
        scene_file, smear::scene::LoadOptions{.load_meshes = false, .limits = {}});
    Pinhole p;
    // The shipped scenes' cameras do not move, so any time will do.
    p.camera_to_world =
        ParseSamples(Smear(dir, "sample " + Quote(scene_file) + " -o camera -t 0")).front().matrix;
    p.fov_y = scene.camera.fov_y;
    p.width = width;
    p.height = height;
    return p;
}

struct Blob {
    int pixels = 0;
    glm::dvec2 centroid{0.0};  // raster, pixel centres at +0.5
    double mean_excess = 0.0;
};

// 8-connected components of `mask` (a thin dart's tail touches its body
// only diagonally at this size).
std::vector<Blob> Blobs(const std::vector<double>& excess, const std::vector<bool>& mask, int width,
                        int height) {
    std::vector<int> label(mask.size(), -1);
    std::vector<Blob> blobs;
    for (int start = 0; start < width * height; ++start) {
        if (!mask[start] || label[start] >= 0) continue;
        Blob blob;
        std::vector<int> stack{start};
        label[start] = static_cast<int>(blobs.size());
        while (!stack.empty()) {
            const int p = stack.back();
            stack.pop_back();
            const int x = p % width, y = p / width;
            ++blob.pixels;
            blob.centroid += glm::dvec2(x + 0.5, y + 0.5);
            blob.mean_excess += excess[p];
            const int neighbours[8][2] = {{x - 1, y},     {x + 1, y},     {x, y - 1},
                                          {x, y + 1},     {x - 1, y - 1}, {x + 1, y - 1},
                                          {x - 1, y + 1}, {x + 1, y + 1}};
            for (const auto& n : neighbours) {
                if (n[0] < 0 || n[1] < 0 || n[0] >= width || n[1] >= height) continue;
                const int q = n[1] * width + n[0];
                if (mask[q] && label[q] < 0) {
                    label[q] = label[start];
                    stack.push_back(q);
                }
            }
        }
        blob.centroid /= blob.pixels;
        blob.mean_excess /= blob.pixels;
        blobs.push_back(blob);
    }
    return blobs;
}

TEST(FigureRendered, StrobeShowsOneSilhouetteAtEachInstantWhereTheSampledDartProjects) {
    TempDir dir("figure_rendered_strobe");
    const std::string flyer = kScenes + "flyer.toml";
    const std::string out = (dir.path() / "strobe.svg").string();
    // Four instants 0.6 s apart: the dart is well clear of itself each time.
    Smear(dir, "figure strobe " + Quote(flyer) +
                   " -o dart --span 0.6:2.4 --instants 4 --render-width 160 --spp 4 --out " +
                   Quote(out));
    const std::vector<SvgImage> images = SvgImages(ReadFile(out));
    ASSERT_EQ(images.size(), 2u);
    const SvgImage& onion = images[0];
    const SvgImage& blurred = images[1];
    // 160 wide at the scene's 16:9, side by side at one scale.
    EXPECT_EQ(onion.width, 160);
    EXPECT_EQ(onion.height, 90);
    EXPECT_EQ(blurred.width, 160);
    EXPECT_EQ(blurred.height, 90);
    EXPECT_NEAR(onion.scale, blurred.scale, 1e-6);
    EXPECT_LT(onion.offset.x + onion.width * onion.scale, blurred.offset.x);

    // The blurred panel is the background with the dart smeared into a faint
    // streak over 1.8 s, so onion minus blurred picks out the ghosts. A ghost
    // is paper (albedo 0.9) laid over grass (0.25) at an opacity of at least
    // 1/4, which raises the red channel by >= (0.9 - 0.25) / 4 of the ~1.05
    // W/m^2/sr of light there: 0.17 in linear units. The 4-spp grass noise in
    // the difference stays under 0.08 (its 99th percentile is 0.074); the
    // threshold sits between the two.
    constexpr double kGhostThreshold = 0.12;
    const int w = onion.width, h = onion.height;
    std::vector<double> excess(static_cast<size_t>(w) * h);
    std::vector<bool> mask(excess.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = static_cast<size_t>(y) * w + x;
            excess[p] = ToLinear(onion.At(x, y)[0]) - ToLinear(blurred.At(x, y)[0]);
            mask[p] = excess[p] > kGhostThreshold;
        }
    const std::vector<Blob> blobs = Blobs(excess, mask, w, h);
    ASSERT_EQ(blobs.size(), 4u);

    // Where `smear sample` puts the dart at the four instants, projected.
    const std::vector<double> times = {0.6, 1.2, 1.8, 2.4};
    const std::vector<Sampled> samples =
        ParseSamples(Smear(dir, "sample " + Quote(flyer) + " -o dart" + TimeArgs(times)));
    const Pinhole camera = SceneCamera(dir, flyer, w, h);
    std::vector<const Blob*> matched;
    for (size_t i = 0; i < times.size(); ++i) {
        const glm::dvec2 predicted = camera.Project(samples[i].translation);
        const Blob* nearest = &blobs[0];
        for (const Blob& b : blobs)
            if (glm::length(b.centroid - predicted) < glm::length(nearest->centroid - predicted))
                nearest = &b;
        // The dart is ~6 px long here with its origin inside it: its
        // silhouette's centroid is within a pixel of the origin's projection
        // (0.54 px at worst, measured).
        EXPECT_LT(glm::length(nearest->centroid - predicted), 1.0)
            << "t = " << times[i] << ": predicted (" << predicted.x << ", " << predicted.y
            << "), nearest silhouette at (" << nearest->centroid.x << ", " << nearest->centroid.y
            << ")";
        matched.push_back(nearest);
    }
    // One silhouette per instant, none shared, and the older the fainter.
    for (size_t i = 1; i < matched.size(); ++i) {
        EXPECT_NE(matched[i], matched[i - 1]);
        EXPECT_GT(matched[i]->mean_excess, matched[i - 1]->mean_excess) << "instant " << i;
    }
}

TEST(FigureRendered, MotionArrowsAreTheRenderedMotionVectorsAtTheirGridPixels) {
    TempDir dir("figure_rendered_motion");
    const std::string top = kScenes + "spinning_top.toml";
    const std::string svg_file = (dir.path() / "motion.svg").string();
    const std::string exr_file = (dir.path() / "motion.exr").string();
    // At the scene's own 320 x 240 the figure's render is the one `smear
    // render` makes: the motion, depth and id AOVs come from one centre ray a
    // pixel, so they do not depend on the samples per pixel either.
    constexpr int kGrid = 10;
    constexpr double kScale = 0.5;
    Smear(dir, "figure motion " + Quote(top) + " --frame 6 --render-width 320 --spp 1 --grid 10 " +
                   "--arrow-scale 0.5 --out " + Quote(svg_file));
    Smear(dir, "render " + Quote(top) + " --frame 6 --spp 1 --out " + Quote(exr_file));
    const std::string svg = ReadFile(svg_file);
    const std::vector<SvgImage> images = SvgImages(svg);
    ASSERT_EQ(images.size(), 1u);
    const SvgImage& frame = images[0];
    ASSERT_EQ(frame.width, 320);
    ASSERT_EQ(frame.height, 240);
    const smear::image::Image exr = smear::image::ReadImageParts(exr_file).front();
    const int mx = exr.ChannelIndex("motion.X"), my = exr.ChannelIndex("motion.Y");
    const int id = exr.ChannelIndex("objectId"), z = exr.ChannelIndex("Z");
    ASSERT_GE(std::min({mx, my, id, z}), 0);

    // Every grid pixel that sees an object moving by a hundredth of a pixel
    // or more gets an arrow (figure/motion_figure.h).
    std::map<std::pair<int, int>, glm::dvec2> expected;
    for (int y = kGrid / 2; y < frame.height; y += kGrid)
        for (int x = kGrid / 2; x < frame.width; x += kGrid) {
            const glm::dvec2 m(exr.At(x, y, mx), exr.At(x, y, my));
            if (exr.At(x, y, id) > 0.0f && glm::length(m) >= 0.01) expected[{x, y}] = m;
        }
    ASSERT_GT(expected.size(), 30u);  // the top covers a good part of the frame

    // The arrows: each paints its orange shaft (a stroke from the tail) and
    // then its orange head (a fill starting at the tip).
    const std::vector<SvgPath> paths = SvgPaths(svg);
    struct DrawnArrow {
        glm::dvec2 tail, tip;  // raster pixels
    };
    std::vector<DrawnArrow> arrows;
    for (size_t i = 0; i + 1 < paths.size(); ++i)
        if (paths[i].Strokes(kOrange) && paths[i + 1].Fills(kOrange))
            arrows.push_back({frame.ToPixel(paths[i].points.front()),
                              frame.ToPixel(paths[i + 1].points.front())});
    // One per expected pixel and the reference arrow under the image.
    ASSERT_EQ(arrows.size(), expected.size() + 1);
    const DrawnArrow reference = arrows.back();
    arrows.pop_back();
    EXPECT_GT(reference.tail.y, frame.height);

    // Half a page quantum over the image's points per pixel, at both ends.
    const double read_back = kSvgQuantum / frame.scale;
    const double frame_time = 6.0 / 24.0, half_open = 0.5 * 0.5 / 24.0;
    const std::vector<Sampled> top_at = ParseSamples(
        Smear(dir, "sample " + Quote(top) + " -o top" +
                       TimeArgs({frame_time - half_open, frame_time, frame_time + half_open})));
    const Pinhole camera = SceneCamera(dir, top, frame.width, frame.height);
    double worst_known = 0.0;
    for (const DrawnArrow& a : arrows) {
        const glm::dvec2 centre = 0.5 * (a.tail + a.tip);
        const glm::ivec2 pixel(static_cast<int>(std::floor(centre.x)),
                               static_cast<int>(std::floor(centre.y)));
        const auto it = expected.find({pixel.x, pixel.y});
        ASSERT_NE(it, expected.end()) << "arrow at (" << centre.x << ", " << centre.y << ")";
        // Centred on the pixel's centre, scale times its motion long, y down.
        EXPECT_NEAR(centre.x, pixel.x + 0.5, read_back);
        EXPECT_NEAR(centre.y, pixel.y + 0.5, read_back);
        const glm::dvec2 drawn = (a.tip - a.tail) / kScale;
        EXPECT_NEAR(drawn.x, it->second.x, 2.0 * read_back / kScale);
        EXPECT_NEAR(drawn.y, it->second.y, 2.0 * read_back / kScale);

        // And the motion it shows is the top's: the point the centre ray
        // hits at the shutter's middle, carried by the sampled transforms to
        // shutter open and close and projected.
        const glm::dvec2 raster(pixel.x + 0.5, pixel.y + 0.5);
        const glm::dvec3 hit = camera.Unproject(raster, exr.At(pixel.x, pixel.y, z));
        const glm::dvec4 local = glm::inverse(top_at[1].matrix) * glm::dvec4(hit, 1.0);
        const glm::dvec2 known = camera.Project(glm::dvec3(top_at[2].matrix * local)) -
                                 camera.Project(glm::dvec3(top_at[0].matrix * local));
        worst_known = std::max(worst_known, glm::length(drawn - known) / glm::length(known));
    }
    // Embree interpolates the instance linearly between its motion steps, so
    // the hit point at mid-shutter sits up to a sagitta, r (1 - cos 7 deg) ~
    // 2 mm, off the exactly rotated surface that the sampled transforms
    // carry: well under 1% of the motion (0.2% measured).
    EXPECT_LT(worst_known, 0.01);
}

}  // namespace
