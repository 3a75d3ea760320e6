#pragma once
// The perspective camera, evaluated exactly at each sample's time so camera
// motion blurs. Raster space: x right, y down, pixel (i, j) covers
// [i, i+1) x [j, j+1); row 0 is the top of the image.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>

#include "scene/scene.h"

namespace smear::render {

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};  // unit
};

class CameraModel {
public:
    CameraModel(const scene::Camera& camera, int width, int height);

    // Rigid camera-to-world at scene time `time`; any scale on the track is
    // ignored (a camera has no size), so directions stay unit.
    glm::dmat4 CameraToWorld(double time) const;
    glm::dmat4 WorldToCamera(double time) const;
    // RenderMan-style NDC after the homogeneous divide: x = raster x / width,
    // y = raster y / height (top-left origin, y down), z = 1 / camera distance
    // along -Z. Row-vector (Imath) readers should transpose: see exr_output.
    glm::dmat4 WorldToNdc(double time) const;
    glm::dvec3 Position(double time) const;

    Ray GenerateRay(const glm::dvec2& raster, double time) const;
    // The same ray for a given camera-to-world (unit `rotation`), for callers
    // that tabulate the camera's motion (renderer.cpp).
    Ray GenerateRay(const glm::dvec2& raster, const glm::dvec3& position,
                    const glm::dquat& rotation) const;
    // The camera-space direction through `raster`, not normalised: (x, y, -1).
    glm::dvec3 CameraDirection(const glm::dvec2& raster) const {
        return {raster.x * x_per_raster_ - x_extent_, y_extent_ - raster.y * y_per_raster_, -1.0};
    }
    // Raster position of a world point, or nothing when it is not in front of
    // the camera.
    std::optional<glm::dvec2> Project(const glm::dvec3& world, double time) const;

    // Vertical angle one pixel subtends at the image centre (radians): a world
    // length at distance d covers about length / (d * PixelAngle()) pixels.
    double PixelAngle() const;

    int width() const { return width_; }
    int height() const { return height_; }

private:
    const scene::Camera* camera_;
    int width_;
    int height_;
    double tan_half_fov_;
    double aspect_;
    // x = (2 raster.x / width - 1) tan(fov/2) aspect as one multiply-add, y alike.
    double x_extent_, x_per_raster_, y_extent_, y_per_raster_;
};

}  // namespace smear::render
