// The physics block (validation) and the Bullet runtime (runtime/physics): determinism, walls, CCD,
// resets of broken bodies, ball counts, the accumulator, the bodies' uniforms (shader_state.h), and
// the CLI's simulate and render --time. Collision with the scene (physics.collide_with_scene) is in
// physics_scene_test.cpp.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "driver.h"
#include "physics/shader_state.h"
#include "physics/world.h"
#include "support/test_util.h"

using namespace sdfc;
using sdfc::physics::World;

namespace {

std::string ball_scene(const std::string& physics, int max_count = 16) {
  return R"({"version": 1,
    "params": {"balls": {"type": "vec3_array", "default": [[0, 1, 0], [1, 2, 0.5]], "max_count": )" +
         std::to_string(max_count) + R"(},
               "size": {"type": "float", "default": 0.4, "min": 0.1, "max": 1}},
    "root": {"op": "instances", "positions": "balls", "child": {"op": "sphere", "radius": {"param": "size"}}})" +
         (physics.empty() ? "" : ", \"physics\": " + physics) + "}";
}

const char* kBalls = R"({"gravity": [0, -9.81, 0], "time_step": 0.008333, "box": {"min": [-3, 0, -3], "max": [3, 6, 3]},
  "balls": {"positions": "balls", "count": 12, "radius": 0.4, "restitution": 0.9, "mass": 1}})";

bool inside(const World& w) {
  const auto& b = w.settings().box;
  for (int i = 0; i < w.ball_count(); ++i) {
    auto p = w.ball_position(i);
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= b.min[a] && p[a] <= b.max[a])) return false;
  }
  return true;
}

// Where these tests write: under the build tree, beside the sdfc they run.
std::filesystem::path build_scratch() {
  std::filesystem::path dir = std::filesystem::path(SDFC_BINARY).parent_path() / "physics-test";
  std::filesystem::create_directories(dir);
  return dir;
}

bool all_finite(const std::vector<float>& v) {
  for (float f : v)
    if (!std::isfinite(f)) return false;
  return true;
}

}  // namespace

TEST_CASE("the physics block is validated at /physics pointers", "[physics]") {
  using test::errors_of;
  using test::has_error;
  auto e = errors_of(ball_scene(R"({"gravty": [0, -9.8, 0], "balls": {"positions": "balls"}})"));
  CHECK(has_error(e, "/physics/gravty", "gravity"));
  e = errors_of(ball_scene(R"({"balls": {"positions": "size"}})"));
  CHECK(has_error(e, "/physics/balls/positions", "vec3_array"));
  e = errors_of(ball_scene(R"({"balls": {"positions": "bals"}})"));
  CHECK(has_error(e, "/physics/balls/positions", "did you mean \"balls\""));
  e = errors_of(ball_scene(R"({"balls": {"positions": "balls", "count": 17}})"));
  CHECK(has_error(e, "/physics/balls/count", "count 17"));
  e = errors_of(ball_scene(R"({"balls": {"positions": "balls", "radius": 0}})"));
  CHECK(has_error(e, "/physics/balls/radius", "out of range"));
  e = errors_of(ball_scene(R"({"box": {"min": [0, 0, 0], "max": [1, -1, 1]}, "balls": {"positions": "balls"}})"));
  CHECK(has_error(e, "/physics/box", "min is not below its max"));
  e = errors_of(ball_scene(R"({"time_step": 0.2, "balls": {"positions": "balls"}})"));
  CHECK(has_error(e, "/physics/time_step", "out of range"));
  e = errors_of(ball_scene(R"({"balls": {"positions": "balls", "restitution": 1.5}})"));
  CHECK(has_error(e, "/physics/balls/restitution", "out of range"));
  e = errors_of(ball_scene(R"([1, 2])"));
  CHECK(has_error(e, "/physics", "not an object"));

  Scene s = test::scene_from(ball_scene(kBalls));
  CHECK(s.physics_settings.enabled);
  CHECK(s.physics_settings.balls.count == 12);
  CHECK(s.physics_settings.balls.max_count == 16);
  CHECK(s.physics_settings.balls.radius == 0.4);
  // Without "count": the param's default count.
  Scene d = test::scene_from(ball_scene(R"({"balls": {"positions": "balls"}})"));
  CHECK(d.physics_settings.balls.count == 2);
}

TEST_CASE("a static scene creates no physics world", "[physics]") {
  Scene s = test::scene_from(ball_scene(""));
  CHECK_FALSE(s.physics_settings.enabled);
  CHECK(World::create(s, 1) == nullptr);
  Scene b = test::scene_from(ball_scene(kBalls));
  auto w = World::create(b, 1);
  REQUIRE(w != nullptr);
  CHECK(w->has_world());
  CHECK(w->ball_count() == 12);
}

TEST_CASE("initial positions: the param's defaults first then seeded spots in the box", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto a = World::create(s, 5), b = World::create(s, 6);
  CHECK(a->ball_position(0) == physics::Vec3d{0, 1, 0});
  CHECK(std::abs(a->ball_position(1)[1] - 2.0) < 1e-6);
  CHECK(a->ball_position(5) != b->ball_position(5));  // seeded
  CHECK(inside(*a));
  auto a2 = World::create(s, 5);
  CHECK(a->state_json() == a2->state_json());
}

TEST_CASE("the same seed gives the same simulation in one process", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto a = World::create(s, 7), b = World::create(s, 7), c = World::create(s, 8);
  a->run_steps(600, 60);
  b->run_steps(600, 60);
  c->run_steps(600, 60);
  CHECK(a->state_json() == b->state_json());
  CHECK(a->state_json() != c->state_json());
  CHECK(a->state_json().find("\"steps\": 600") != std::string::npos);
}

TEST_CASE("sdfc simulate prints byte-identical JSON for the same scene and steps and seed", "[physics][cli]") {
  std::string scene = test::source_dir() + "/examples/bouncy_balls.json";
  auto r1 = test::run_sdfc("simulate " + scene + " --steps 240 --seed 3 --impulse-every 60");
  auto r2 = test::run_sdfc("simulate " + scene + " --steps 240 --seed 3 --impulse-every 60");
  auto r3 = test::run_sdfc("simulate " + scene + " --steps 240 --seed 4 --impulse-every 60");
  REQUIRE(r1.exit_code == 0);
  CHECK(r1.out == r2.out);
  CHECK(r1.out != r3.out);
  auto j = nlohmann::json::parse(r1.out);
  CHECK(j["balls"].size() == 40);
  CHECK(j["steps"] == 240);
  CHECK(j["balls"][0]["position"].size() == 3);
  CHECK(test::run_sdfc("simulate " + scene).exit_code == 2);  // --steps is required
  // A scene without bodies has nothing to simulate.
  auto none = test::run_sdfc("simulate " + test::source_dir() + "/examples/primitives.json --steps 1");
  CHECK(none.exit_code == 1);
  CHECK(none.err.find("no physics bodies") != std::string::npos);
}

TEST_CASE("balls stay inside the box over a long run with impulses", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto w = World::create(s, 11);
  bool ok = true;
  for (int i = 0; i < 5000 && ok; ++i) {
    if (i % 100 == 0) w->apply_random_impulses(12.0);
    w->step();
    ok = inside(*w) && all_finite(w->positions_floats());
  }
  CHECK(ok);
  CHECK(w->reset_count() == 0);
  CHECK(w->total_contact_points() > 0);
}

TEST_CASE("a ball fired at 500 m/s does not pass through a wall", "[physics]") {
  Scene s = test::scene_from(ball_scene(R"({"gravity": [0, 0, 0], "box": {"min": [-3, 0, -3], "max": [3, 6, 3]},
    "balls": {"positions": "balls", "count": 1, "radius": 0.25, "restitution": 0.9}})"));
  auto w = World::create(s, 1);
  w->set_ball_position(0, {0, 3, 0});
  w->set_ball_velocity(0, {500, 0, 0});
  bool ok = true, bounced = false;
  for (int i = 0; i < 120 && ok; ++i) {
    w->step();
    ok = inside(*w);
    if (w->ball_velocity(0)[0] < 0) bounced = true;
  }
  CHECK(ok);
  CHECK(bounced);
  CHECK(w->reset_count() == 0);
}

TEST_CASE("a body gone NaN is reset and reported and positions stay finite", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto w = World::create(s, 2);
  w->run_steps(10, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w->set_ball_position(3, {nan, 1, 0});
  CHECK(all_finite(w->positions_floats()));  // never NaN to the shader, even before the check
  w->step();
  CHECK(w->reset_count() == 1);
  REQUIRE(w->reports().size() == 1);
  CHECK(w->reports()[0].find("ball 3") != std::string::npos);
  CHECK(w->reports()[0].find("non-finite") != std::string::npos);
  CHECK(all_finite(w->positions_floats()));
  CHECK(inside(*w));
  // A body put outside the box is reset too.
  w->set_ball_position(4, {100, 1, 0});
  w->step();
  CHECK(w->reset_count() == 2);
  CHECK(w->reports()[1].find("left the box") != std::string::npos);
  for (int i = 0; i < 100; ++i) w->step();
  CHECK(all_finite(w->positions_floats()));
  CHECK(inside(*w));
}

TEST_CASE("the collision radius changes the contacts", "[physics]") {
  auto run = [](const char* radius) {
    Scene s = test::scene_from(ball_scene(std::string(R"({"balls": {"positions": "balls", "count": 12, "radius": )") +
                                          radius + "}}"));
    auto w = World::create(s, 9);
    w->run_steps(300, 0);
    return std::make_pair(w->total_contact_points(), w->state_json());
  };
  auto small = run("0.2"), big = run("0.6");
  CHECK(small.first != big.first);
  CHECK(small.second != big.second);
  // The floor rests the balls at their radius.
  Scene s = test::scene_from(ball_scene(R"({"balls": {"positions": "balls", "count": 1, "radius": 0.6, "restitution": 0}})"));
  auto w = World::create(s, 1);
  w->run_steps(600, 0);
  CHECK(std::abs(w->ball_position(0)[1] - 0.6) < 0.05);
}

TEST_CASE("set_ball_count adds and removes bodies without a new world", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto w = World::create(s, 3);
  w->run_steps(20, 0);
  auto first = w->ball_position(0);
  w->set_ball_count(16);
  CHECK(w->ball_count() == 16);
  CHECK(w->positions_floats().size() == 48);
  CHECK(w->ball_position(0) == first);  // the others are untouched
  w->set_ball_count(100);
  CHECK(w->ball_count() == 16);  // clamped to max_count
  w->set_ball_count(3);
  CHECK(w->ball_count() == 3);
  CHECK(w->positions_floats().size() == 9);
  w->run_steps(20, 0);
  CHECK(inside(*w));
  w->set_ball_count(0);
  w->step();
  CHECK(w->positions_floats().empty());
}

TEST_CASE("advance steps at a fixed rate and keeps the remainder and drops time beyond the cap", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));
  auto w = World::create(s, 1);
  const double h = w->settings().time_step;
  CHECK(w->advance(0.6 * h).steps == 0);
  CHECK(w->advance(0.6 * h).steps == 1);  // the remainder was kept
  auto r = w->advance(100 * h);
  CHECK(r.steps == w->settings().max_steps_per_advance);
  CHECK(r.dropped_time > 0);
  CHECK(w->total_dropped_time() == r.dropped_time);
  CHECK(w->steps_taken() == 1 + w->settings().max_steps_per_advance);
}

TEST_CASE("sdfc render --stats says whether the scene has physics", "[physics][cli]") {
  std::string dir = test::source_dir() + "/examples/";
  std::string out = (build_scratch() / "sdfc_physics_test.png").string();
  auto balls = test::run_sdfc("render " + dir + "bouncy_balls.json --cpu --stats --time 0.5 --width 16 --height 12 -o " + out);
  CHECK(balls.exit_code == 0);
  CHECK(balls.err.find("physics: 40 bodies") != std::string::npos);
  auto none = test::run_sdfc("render " + dir + "primitives.json --cpu --stats --width 16 --height 12 -o " + out);
  CHECK(none.exit_code == 0);
  CHECK(none.err.find("physics: none") != std::string::npos);
  CHECK(test::run_sdfc("render " + dir + "bouncy_balls.json --cpu --time -1 -o " + out).exit_code == 2);
}

TEST_CASE("the collision radius can change live as the viewer's slider does", "[physics]") {
  Scene s = test::scene_from(ball_scene(R"({"balls": {"positions": "balls", "count": 1, "radius": 0.3, "restitution": 0}})"));
  auto w = World::create(s, 1);
  w->run_steps(600, 0);
  CHECK(std::abs(w->ball_position(0)[1] - 0.3) < 0.05);  // resting on the floor at its radius
  w->set_collision_radius(0.8);
  CHECK(w->collision_radius() == 0.8);
  w->run_steps(600, 0);
  CHECK(std::abs(w->ball_position(0)[1] - 0.8) < 0.05);  // the same world, now resting higher
  w->set_collision_radius(1e9);                             // clamped to fit the box
  CHECK(w->collision_radius() < 1e9);
  for (double c : w->positions_doubles()) CHECK(std::isfinite(c));
}

namespace {
// A sphere placed by a vec3 param that a physics body drives.
const char* kBoundScene = R"({"version": 1,
  "params": {"ball": {"type": "vec3", "default": [0, 3, 0]}},
  "physics": {"box": {"min": [-2, 0, -2], "max": [2, 4, 2]}, "bodies": [{"drives": "ball", "radius": 0.5, "restitution": 0}]},
  "root": {"op": "translate", "offset": {"param": "ball"}, "child": {"op": "sphere", "radius": 0.5}}})";
}  // namespace

TEST_CASE("a body drives a vec3 param: it falls and the param follows", "[physics]") {
  Scene s = test::scene_from(kBoundScene);
  auto w = World::create(s, 1);
  REQUIRE(w != nullptr);
  CHECK(w->ball_count() == 0);
  CHECK(w->body_count() == 1);
  auto start = w->driven_params();
  REQUIRE(start.size() == 1);
  CHECK(start[0].second[1] == Approx(3.0));
  w->run_steps(600, 0);
  auto end = w->driven_params();
  CHECK(end[0].first == 0);                          // the param's index
  CHECK(std::abs(end[0].second[1] - 0.5) < 0.05);    // resting on the floor at its radius
  CHECK(w->state_json().find("\"drives\": \"ball\"") != std::string::npos);
  // The CLI: simulate reports the body, and render --time --cpu draws with it (the GL path draws it
  // in render_test.cpp: this suite runs under the sanitizers, without Mesa).
  std::string path = (build_scratch() / "sdfc-bound-body.json").string();
  std::ofstream(path) << kBoundScene;
  auto sim = test::run_sdfc("simulate " + path + " --steps 600");
  CHECK(sim.exit_code == 0);
  CHECK(sim.out.find("\"drives\": \"ball\"") != std::string::npos);
  auto r = test::run_sdfc("render " + path + " -o " + path + ".png --width 32 --height 24 --time 3 --stats --cpu");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("physics: 1 bodies") != std::string::npos);
}

TEST_CASE("bound bodies are validated", "[physics]") {
  auto e = test::errors_of(R"({"version": 1, "params": {"ball": {"type": "vec3", "default": [0, 1, 0], "min": -1, "max": 1},
      "fixed": {"type": "vec3", "default": [0, 1, 0], "static": true}},
      "physics": {"box": {"min": [-2, 0, -2], "max": [2, 4, 2]}, "bodies": [{"drives": "ball"}, {"drives": "fixed"}, {"drives": "bal"}]},
      "root": {"op": "sphere", "radius": 1}})");
  CHECK(test::has_error(e, "/physics/bodies/0/drives", "range does not cover the box"));
  CHECK(test::has_error(e, "/physics/bodies/1/drives", "is not a vec3 param that can be driven"));
  CHECK(test::has_error(e, "/physics/bodies/2/drives", "did you mean \"ball\"?"));
}

TEST_CASE("collide_with_scene is validated and off by default", "[physics]") {
  auto e = test::errors_of(ball_scene(R"({"collide_with_scene": 1, "balls": {"positions": "balls"}})"));
  CHECK(test::has_error(e, "/physics/collide_with_scene", "not a boolean"));
  CHECK_FALSE(test::scene_from(ball_scene(kBalls)).physics_settings.collide_with_scene);
  auto w = World::create(test::scene_from(ball_scene(kBalls)), 1);
  w->run_steps(10, 0);
  CHECK_FALSE(w->collides_with_scene());
  CHECK(w->total_scene_queries() == 0);  // a scene without the switch pays nothing
}

namespace {

const std::vector<float>* uniform_named(const std::vector<physics::UniformValues>& values, const std::string& name) {
  for (const auto& u : values)
    if (u.name == name) return &u.values;
  return nullptr;
}

CompileOutput full_shader_of(const Scene& s) {
  CompileOptions o;
  o.full_shader = true;
  return compile_scene(s, o, "physics.json");
}

}  // namespace

TEST_CASE("the bodies' uniforms are the whole positions array and its active count and groups and the bound params", "[physics]") {
  Scene s = test::scene_from(ball_scene(kBalls));  // 12 of at most 16 balls, culled in groups
  CompileOutput out = full_shader_of(s);
  auto w = World::create(s, 3);
  w->run_steps(30, 0);
  std::vector<physics::UniformValues> values = physics::shader_uniforms(*w, out.uniforms);
  CHECK(values.size() == 3);
  const std::vector<float>* positions = uniform_named(values, "u_balls");
  REQUIRE(positions);
  REQUIRE(positions->size() == 48);  // the whole array uniform
  const std::vector<float> active = w->positions_floats();
  CHECK(std::vector<float>(positions->begin(), positions->begin() + 36) == active);
  CHECK(std::all_of(positions->begin() + 36, positions->end(), [](float f) { return f == 0.0f; }));
  REQUIRE(uniform_named(values, "sdfc_count_balls"));
  CHECK(*uniform_named(values, "sdfc_count_balls") == std::vector<float>{12.0f});
  REQUIRE(uniform_named(values, "sdfc_groups_balls"));
  CHECK(*uniform_named(values, "sdfc_groups_balls") == instance_groups_for(out.uniforms, "balls", active));
  // The CPU evaluator's overrides: the centres in the balls' param, the other params' defaults.
  auto overrides = physics::param_overrides(*w, s.params.size());
  REQUIRE(overrides.size() == 2);
  CHECK(overrides[static_cast<std::size_t>(s.physics_settings.balls.param)] == w->positions_doubles());
  CHECK(overrides[static_cast<std::size_t>(1 - s.physics_settings.balls.param)].empty());
  // No ball: a count of 0 and an array of zeros.
  w->set_ball_count(0);
  values = physics::shader_uniforms(*w, out.uniforms);
  CHECK(*uniform_named(values, "sdfc_count_balls") == std::vector<float>{0.0f});
  CHECK(uniform_named(values, "u_balls")->size() == 48);

  // A bound body: its vec3 param, as floats.
  Scene bound = test::scene_from(kBoundScene);
  auto b = World::create(bound, 1);
  b->run_steps(60, 0);
  const physics::Vec3d p = b->driven_params().at(0).second;
  values = physics::shader_uniforms(*b, full_shader_of(bound).uniforms);
  REQUIRE(values.size() == 1);
  CHECK(values[0].name == "u_ball");
  CHECK(values[0].values == std::vector<float>{static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
  CHECK(physics::param_overrides(*b, 1).at(0) == std::vector<double>{p[0], p[1], p[2]});
}

TEST_CASE("balls that drive no geometry have no uniforms to set", "[physics]") {
  // The positions param is in no shape, so the shader declares no uniform for it: `sdfc render
  // --time` used to set u_balls regardless and stop with "no uniform named u_balls".
  Scene s = test::scene_from(R"({"version": 1,
    "params": {"balls": {"type": "vec3_array", "default": [[0, 1, 0]], "max_count": 4}},
    "physics": {"box": {"min": [-3, 0, -3], "max": [3, 6, 3]}, "balls": {"positions": "balls", "count": 2}},
    "root": {"op": "sphere", "radius": 1}})");
  auto w = World::create(s, 1);
  REQUIRE(w);
  w->run_steps(10, 0);
  CompileOutput out = full_shader_of(s);
  for (const auto& u : out.uniforms) REQUIRE(u.param != "balls");
  CHECK(physics::shader_uniforms(*w, out.uniforms).empty());
  CHECK(physics::param_overrides(*w, s.params.size()).at(0).size() == 6);  // the CPU evaluator still gets them
}
