#pragma once
// The viewer's camera: an orbit around a target (yaw, pitch, distance) that can also fly, moving
// target and eye together. It starts from, and resets to, the scene's render camera.
#include <glm/glm.hpp>

#include "scene/render_settings.h"

namespace sdfc::viewer {

class OrbitCamera {
 public:
  explicit OrbitCamera(const RenderSettings& render);

  glm::dvec3 position() const;
  glm::dvec3 target() const { return target_; }
  glm::dvec3 forward() const;  // unit vector from the eye towards the target
  double distance() const { return distance_; }
  double fov = 45;             // vertical, degrees

  // Radians; pitch stays short of straight up or down, where the shader's basis degenerates.
  void orbit(double delta_yaw, double delta_pitch);
  // Positive steps move closer, each by a fixed fraction of the distance.
  void zoom(double steps);
  // right/forward follow the view direction (forward includes pitch); up is world up.
  void fly(double right, double up, double forward_amount);

 private:
  glm::dvec3 target_;
  double distance_ = 1, yaw_ = 0, pitch_ = 0;
};

}  // namespace sdfc::viewer
