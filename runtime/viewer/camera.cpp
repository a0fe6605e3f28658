#include "viewer/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sdfc::viewer {

namespace {
constexpr double kMaxPitch = 1.55;  // about 89 degrees
constexpr double kMinDistance = 1e-3, kMaxDistance = 1e5;
}  // namespace

OrbitCamera::OrbitCamera(const RenderSettings& render)
    : fov(render.fov), target_(render.camera_target[0], render.camera_target[1], render.camera_target[2]) {
  glm::dvec3 eye(render.camera_position[0], render.camera_position[1], render.camera_position[2]);
  glm::dvec3 offset = eye - target_;
  distance_ = std::clamp(glm::length(offset), kMinDistance, kMaxDistance);
  yaw_ = std::atan2(offset.x, offset.z);
  pitch_ = std::clamp(std::asin(std::clamp(offset.y / glm::length(offset), -1.0, 1.0)), -kMaxPitch, kMaxPitch);
}

glm::dvec3 OrbitCamera::position() const {
  glm::dvec3 dir(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_));
  return target_ + distance_ * dir;
}

glm::dvec3 OrbitCamera::forward() const { return glm::normalize(target_ - position()); }

void OrbitCamera::orbit(double delta_yaw, double delta_pitch) {
  yaw_ = std::remainder(yaw_ + delta_yaw, 2 * std::numbers::pi);
  pitch_ = std::clamp(pitch_ + delta_pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::zoom(double steps) { distance_ = std::clamp(distance_ * std::pow(0.88, steps), kMinDistance, kMaxDistance); }

void OrbitCamera::fly(double right, double up, double forward_amount) {
  glm::dvec3 f = forward();
  glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));  // |pitch| < 90 degrees: never parallel
  target_ += right * r + up * glm::dvec3(0, 1, 0) + forward_amount * f;
}

}  // namespace sdfc::viewer
