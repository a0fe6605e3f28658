#pragma once
// The scene's "physics" block: rigid bodies simulated by the runtime (runtime/physics) and the params
// they drive. For now: a set of balls whose centres feed a vec3_array param, inside a box of walls.
#include <array>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/diagnostics.h"

namespace sdfc {

struct Param;

struct PhysicsBox {
  std::array<double, 3> min{-3, 0, -3};
  std::array<double, 3> max{3, 6, 3};
};

struct BallSettings {
  std::string positions;  // the vec3_array param that receives the centres
  int param = -1;         // its index in Scene::params
  int count = 0;          // bodies at start (default: the param's default count)
  int max_count = 0;      // the param's max_count: the uniform array's size
  double radius = 0.5;    // collision radius
  double restitution = 0.9;
  double friction = 0.3;
  double mass = 1.0;
};

// A single sphere body whose centre drives a vec3 param (a uniform), e.g. a ball the scene places
// with translate {"param": NAME}.
struct BodySettings {
  std::string drives;     // the vec3 param
  int param = -1;
  double radius = 0.5;
  double restitution = 0.9;
  double friction = 0.3;
  double mass = 1.0;
  std::array<double, 3> start{0, 0, 0};  // the param's default, moved inside the box
};

struct PhysicsSettings {
  bool enabled = false;   // a physics block with bodies was given
  std::array<double, 3> gravity{0, -9.81, 0};
  double time_step = 1.0 / 120.0;  // fixed step, seconds
  int max_steps_per_advance = 8;   // the rest of a long frame is dropped (and reported)
  PhysicsBox box;
  // The bodies also collide with the scene's static geometry: the field without the shapes the
  // bodies themselves drive (runtime/physics/scene_collider.h). Off: the walls only, at no cost.
  bool collide_with_scene = false;
  BallSettings balls;
  std::vector<BodySettings> bodies;
};

// Reads the physics block (null: no physics), reporting problems at /physics/... pointers. Needs
// the scene's params, already read, to resolve "positions"; a name in `invalid_params` is a param
// whose own definition was reported as an error, so a use of it adds no second error.
bool read_physics_settings(const nlohmann::json& block, const std::vector<Param>& params, DiagnosticSink& sink,
                           PhysicsSettings& out, const std::set<std::string>& invalid_params = {});

}  // namespace sdfc
