#pragma once
// The physics runtime: a Bullet world for the bodies a scene's physics block declares (for now the
// balls that drive a vec3_array param), stepped at a fixed time step. A scene without bodies gets
// no world at all (World::create returns nullptr).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace sdfc::physics {

using Vec3d = std::array<double, 3>;

// splitmix64: the one source of randomness here (initial positions, impulses), the same on every
// platform and standard library.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next();
  double uniform();  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

struct AdvanceReport {
  int steps = 0;              // fixed steps taken
  double dropped_time = 0;    // seconds not simulated because of the per-advance step cap
};

class World {
 public:
  // nullptr when the scene declares no bodies.
  static std::unique_ptr<World> create(const Scene& scene, std::uint64_t seed = 0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  bool has_world() const;
  const PhysicsSettings& settings() const { return settings_; }
  const std::string& positions_param() const { return settings_.balls.positions; }

  // Fixed-step accumulator: whole steps for the time given plus what was left over before, at
  // most max_steps_per_advance of them; the time beyond the cap is dropped and reported.
  AdvanceReport advance(double seconds);
  // One fixed step, with the checks (non-finite or escaped bodies are reset and reported).
  void step();
  // n steps; a random impulse on every ball at step 0 and then every impulse_every steps (0: only at 0).
  void run_steps(int n, int impulse_every);
  // A random impulse on every ball, from the seeded splitmix64.
  void apply_random_impulses(double strength = 4.0);

  int ball_count() const;
  int max_ball_count() const { return settings_.balls.max_count; }
  // Adds or removes balls (clamped to 0..max_count) without rebuilding the world.
  void set_ball_count(int n);
  // The collision radius of every ball, live: the shared sphere shape is scaled, as in the seed
  // report, and the CCD radii follow. Clamped to (0, half the box's smallest side).
  void set_collision_radius(double radius);
  double collision_radius() const { return settings_.balls.radius; }
  Vec3d ball_position(int i) const;
  Vec3d ball_velocity(int i) const;
  void set_ball_position(int i, const Vec3d& p);  // for tests and tools: any value, NaN included
  void set_ball_velocity(int i, const Vec3d& v);

  // The centres as the shader's array uniform wants them: 3 floats a ball, always finite.
  std::vector<float> positions_floats() const;
  std::vector<double> positions_doubles() const;

  long long steps_taken() const { return steps_; }
  double simulated_time() const { return static_cast<double>(steps_) * settings_.time_step; }
  double total_dropped_time() const { return dropped_; }
  int reset_count() const { return resets_; }
  // Messages for each reset ("ball 3: non-finite position; reset to ..."), oldest first.
  const std::vector<std::string>& reports() const { return reports_; }
  // Contact points in the dispatcher's manifolds after the last step, and summed over all steps.
  int contact_points() const { return last_contacts_; }
  long long total_contact_points() const { return total_contacts_; }

  // Collision with the scene (physics.collide_with_scene): whether it is on, the scene queries
  // (body centres whose distance and gradient were evaluated) in the last step and in all steps, the
  // probes beyond them (points evaluated to find a second or third surface: one per queried body,
  // more for one near several surfaces), the patches placed before the last step (one per surface a
  // body is near), the bodies touching the scene after it and the patches in contact.
  bool collides_with_scene() const;
  // The params' current values (index by param, an empty entry: its default) for the geometry the
  // bodies collide with: the viewer passes its sliders each frame. Nothing without the switch.
  void set_param_values(const std::vector<std::vector<double>>& values);
  // The scene's clock, for params with "animate": the geometry collided with in the next step is
  // the scene at t (Param::value_at), and each step adds the time step. Without a call the clock is
  // simulated_time() (sdfc simulate, render --time); the viewer sets it to its own clock each frame,
  // which goes on where physics drops time and does not restart when a reload makes a new world.
  void set_time(double t);
  double scene_time() const;
  int scene_queries() const { return last_queries_; }
  long long total_scene_queries() const { return total_queries_; }
  int scene_probes() const { return last_probes_; }
  long long total_scene_probes() const { return total_probes_; }
  int scene_patches() const { return last_patches_; }
  int scene_contacts() const { return last_scene_contacts_; }
  int scene_patch_contacts() const { return last_patch_contacts_; }

  // The bound bodies' centres, each with the index of the vec3 param it drives; always finite.
  std::vector<std::pair<int, Vec3d>> driven_params() const;
  int body_count() const;
  void set_body_velocity(int i, const Vec3d& v);  // bound body i, for tests and tools

  // The state as JSON text: numbers with 17 significant digits, so equal states print equal bytes.
  std::string state_json() const;

  // The deterministic spot ball i is put at when created without a default, or when reset.
  Vec3d spawn_position(int i) const;

 private:
  struct Impl;
  struct Body;  // a ball or a bound body: one record for both (world_impl.h)
  World(const Scene& scene, std::uint64_t seed);
  void add_ball(std::size_t i);
  void add_body(Body& body, const Vec3d& at);  // the one creation path: into Bullet at `at`
  double radius(const Body& body) const;
  Vec3d home(const Body& body) const;  // where a reset puts it
  Vec3d shown_position(const Body& body) const;  // its centre, or home where that is not finite
  void reset(Body& body, const std::string& what);
  void check_bodies(const char* when);
  void collide_with_scene();  // before each step: a surface patch for each surface near each body

  PhysicsSettings settings_;
  std::vector<double> defaults_;  // the param's default centres
  std::uint64_t seed_;
  SplitMix64 impulse_rng_;
  std::unique_ptr<Impl> impl_;
  double accumulator_ = 0;
  double dropped_ = 0;
  long long steps_ = 0;
  int resets_ = 0;
  int last_contacts_ = 0;
  long long total_contacts_ = 0;
  int last_queries_ = 0;
  long long total_queries_ = 0;
  int last_probes_ = 0;
  long long total_probes_ = 0;
  int last_patches_ = 0;
  int last_scene_contacts_ = 0;
  int last_patch_contacts_ = 0;
  double clock_offset_ = 0;  // scene_time() - simulated_time()
  std::vector<std::string> reports_;
};

}  // namespace sdfc::physics
