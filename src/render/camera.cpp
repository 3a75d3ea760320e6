#include "render/camera.h"

#include <cmath>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

namespace smear::render {

CameraModel::CameraModel(const scene::Camera& camera, int width, int height)
    : camera_(&camera), width_(width), height_(height) {
    if (width <= 0 || height <= 0) throw std::invalid_argument("camera: image size must be positive");
    if (!(camera.fov_y > 0.0 && camera.fov_y < M_PI))
        throw std::invalid_argument("camera: vertical field of view must be in (0, 180) degrees");
    tan_half_fov_ = std::tan(0.5 * camera.fov_y);
    aspect_ = static_cast<double>(width) / static_cast<double>(height);
    x_extent_ = tan_half_fov_ * aspect_;
    x_per_raster_ = 2.0 * x_extent_ / width;
    y_extent_ = tan_half_fov_;
    y_per_raster_ = 2.0 * y_extent_ / height;
}

glm::dmat4 CameraModel::CameraToWorld(double time) const {
    const anim::Transform t = camera_->CameraToWorld(time);
    glm::dmat4 m(glm::mat3_cast(glm::normalize(t.rotation)));
    m[3] = glm::dvec4(t.translation, 1.0);
    return m;
}

glm::dmat4 CameraModel::WorldToCamera(double time) const {
    // Rigid: the inverse is the transposed rotation and the rotated-back translation.
    const glm::dmat4 c2w = CameraToWorld(time);
    const glm::dmat3 r_t = glm::transpose(glm::dmat3(c2w));
    glm::dmat4 m(r_t);
    m[3] = glm::dvec4(-(r_t * glm::dvec3(c2w[3])), 1.0);
    return m;
}

glm::dmat4 CameraModel::WorldToNdc(double time) const {
    // Rows act on camera space (xc, yc, zc, 1); w = -zc is the distance in front.
    glm::dmat4 p(0.0);  // column-major: p[column][row]
    const double sx = 0.5 / (tan_half_fov_ * aspect_);
    const double sy = 0.5 / tan_half_fov_;
    p[0][0] = sx;    // x*w = sx*xc + 0.5*w
    p[2][0] = -0.5;
    p[1][1] = -sy;   // y*w = -sy*yc + 0.5*w (y down)
    p[2][1] = -0.5;
    p[3][2] = 1.0;   // z*w = 1, so z = 1/w
    p[2][3] = -1.0;  // w = -zc
    return p * WorldToCamera(time);
}

glm::dvec3 CameraModel::Position(double time) const {
    return camera_->CameraToWorld(time).translation;
}

Ray CameraModel::GenerateRay(const glm::dvec2& raster, double time) const {
    const anim::Transform t = camera_->CameraToWorld(time);
    return GenerateRay(raster, t.translation, glm::normalize(t.rotation));
}

Ray CameraModel::GenerateRay(const glm::dvec2& raster, const glm::dvec3& position,
                             const glm::dquat& rotation) const {
    return {position, glm::normalize(rotation * CameraDirection(raster))};
}

std::optional<glm::dvec2> CameraModel::Project(const glm::dvec3& world, double time) const {
    const glm::dvec3 c = glm::dvec3(WorldToCamera(time) * glm::dvec4(world, 1.0));
    const double depth = -c.z;
    if (!(depth > 1e-12)) return std::nullopt;
    const double x = c.x / (depth * tan_half_fov_ * aspect_);
    const double y = c.y / (depth * tan_half_fov_);
    return glm::dvec2((x + 1.0) * 0.5 * width_, (1.0 - y) * 0.5 * height_);
}

double CameraModel::PixelAngle() const { return 2.0 * std::atan(tan_half_fov_ / height_); }

}  // namespace smear::render
