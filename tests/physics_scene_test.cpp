// Collision with the scene (physics.collide_with_scene, issues 15 and 26): the static geometry as
// the bodies' obstacle, a patch for each surface a body touches (a groove, a corner), and the
// obstacle as it is at the simulated time (params with "animate").
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include <cmath>
#include <cstdio>

#include "physics/scene_collider.h"
#include "physics/world.h"
#include "support/test_util.h"

using namespace sdfc;
using sdfc::physics::World;

namespace {

// One body driving `ball` above whatever `geometry` is, in a box whose floor is far below it.
std::string body_over(const std::string& geometry, const std::string& start, bool collide, double radius = 0.5,
                      const std::string& extra = "") {
  return R"({"version": 1,
    "params": {"ball": {"type": "vec3", "default": )" + start + R"(, "min": [-10, -10, -10], "max": [10, 10, 10]}},
    "physics": {"collide_with_scene": )" + std::string(collide ? "true" : "false") +
         R"(, "box": {"min": [-4, -4, -4], "max": [4, 6, 4]})" + extra + R"(,
      "bodies": [{"drives": "ball", "radius": )" + std::to_string(radius) + R"(, "restitution": 0.5}]},
    "root": {"op": "union", "children": [)" + geometry + R"(,
      {"op": "translate", "offset": {"param": "ball"}, "child": {"op": "sphere", "radius": )" + std::to_string(radius) + "}}]}}";
}

const char* kFloor = R"({"op": "plane", "normal": [0, 1, 0], "offset": -1.1})";
// A bowl: a box with a spherical dent, rim radius sqrt(2.6^2 - 1.2^2) = 2.31 at y = 0, bottom at y = -1.4.
const char* kBowl = R"({"op": "subtraction", "children": [
    {"op": "translate", "offset": [0, -1, 0], "child": {"op": "box", "half_size": [3.5, 1, 3.5]}},
    {"op": "translate", "offset": [0, 1.2, 0], "child": {"op": "sphere", "radius": 2.6}}]})";

physics::Vec3d body_position(const World& w) { return w.driven_params().at(0).second; }

}  // namespace

TEST_CASE("the scene collider leaves out the shapes the bodies drive", "[physics]") {
  // At the ball's own centre the full field is -0.5 (inside its sphere); the static field is the floor's.
  Scene s = test::scene_from(body_over(kFloor, "[0.3, 2, -0.2]", true));
  physics::SceneCollider c(s, {s.physics_settings.bodies[0].param});
  std::vector<physics::SceneCollider::Sample> out;
  c.query({{0.3, 2.0, -0.2}, {1.0, -1.6, 0.0}, {NAN, 0.0, 0.0}}, out);
  REQUIRE(out.size() == 3);
  CHECK(out[0].distance == Approx(3.1).margin(1e-12));  // 2 - (-1.1), in double
  CHECK(out[0].normal[1] == Approx(1.0).margin(1e-12));
  CHECK(out[1].distance == Approx(-0.5).margin(1e-12));  // inside the floor: negative, the normal still up
  CHECK(out[1].normal[1] == Approx(1.0).margin(1e-12));
  CHECK_FALSE(out[2].finite);  // what World resets and reports
  CHECK(c.queries() == 3);
  // A body far above the floor's half-space needs no query (bounds of the static geometry).
  CHECK_FALSE(c.may_touch({0, 5, 0}, 0.5, 0.5));
  CHECK(c.may_touch({0, -0.2, 0}, 0.5, 0.5));
  // The balls of an instances node are left out the same way.
  Scene b = test::scene_from(test::read_text(test::source_dir() + "/examples/marble_bowl.json"));
  physics::SceneCollider bowl(b, {b.physics_settings.balls.param});
  bowl.query({{0.0, -1.1, 0.0}}, out);  // 0.3 above the dent's bottom, where the example's balls' field is not
  CHECK(out[0].distance == Approx(0.3).margin(1e-9));
}

// Tolerance 0.01 (2% of the radius): Bullet resolves a resting contact to within its linear slop
// and the solver's residual; measured -0.6000000238 (float rounding of Bullet's state).
TEST_CASE("a ball dropped on the plane y = -1.1 comes to rest on it", "[physics]") {
  auto w = World::create(test::scene_from(body_over(kFloor, "[0.3, 2, -0.2]", true)), 1);
  REQUIRE(w->collides_with_scene());
  w->step();
  CHECK(w->scene_queries() == 0);  // 3.1 above the floor: beyond its reach, no query
  for (int i = 0; i < 1200; ++i) w->step();
  auto p = body_position(*w);
  CHECK(p[1] == Approx(-1.1 + 0.5).margin(0.01));
  CHECK(p[0] == Approx(0.3).margin(1e-3));
  CHECK(w->scene_queries() == 1);
  CHECK(w->scene_contacts() == 1);
  // One surface: one probe (which finds nothing more) and one patch, in contact.
  CHECK(w->scene_probes() == 1);
  CHECK(w->scene_patches() == 1);
  CHECK(w->scene_patch_contacts() == 1);
  CHECK(w->reset_count() == 0);
  // Without the switch the floor is air: the ball falls to the box's floor at -4.
  auto air = World::create(test::scene_from(body_over(kFloor, "[0.3, 2, -0.2]", false)), 1);
  for (int i = 0; i < 1200; ++i) air->step();
  CHECK(body_position(*air)[1] == Approx(-4 + 0.5).margin(0.01));
}

TEST_CASE("a ball in a bowl stays in it for 10000 steps", "[physics]") {
  auto w = World::create(test::scene_from(body_over(kBowl, "[1.2, 1.0, 0.4]", true, 0.3)), 3);
  w->run_steps(1, 0);  // one seeded impulse: the ball rolls around the dent
  double lowest = 1e9, widest = 0;
  int most_patches = 0;
  for (int i = 0; i < 10000; ++i) {
    w->step();
    auto p = body_position(*w);
    widest = std::max(widest, std::hypot(p[0], p[2]));
    lowest = std::min(lowest, p[1]);
    most_patches = std::max(most_patches, w->scene_patches());
  }
  // The dent's curve is one surface: its normal turns 7.5 degrees across the ball, not a second face.
  CHECK(most_patches == 1);
  CHECK(widest < 2.31);  // inside the rim
  // Never below the dent's surface: its bottom is -1.4, so the centre stays above -1.4 + 0.3 (less
  // 0.01 of contact slop, as above).
  CHECK(lowest > -1.1 - 0.01);
  CHECK(w->reset_count() == 0);
  CHECK(body_position(*w)[1] < 0.0);  // still in the dent at the end
}

TEST_CASE("a body started inside the geometry is pushed out and not launched", "[physics]") {
  // Centre 0.4 below the floor's surface: the ball is 0.9 deep.
  auto w = World::create(test::scene_from(body_over(kFloor, "[0, -1.5, 0]", true)), 1);
  int out_after = -1;
  double highest = -1e9;
  for (int i = 0; i < 600; ++i) {
    w->step();
    auto p = body_position(*w);
    if (out_after < 0 && p[1] >= -0.6 - 0.01) out_after = i + 1;
    highest = std::max(highest, p[1]);
  }
  INFO("left after " << out_after << " steps, highest " << highest);
  CHECK(out_after > 0);
  CHECK(out_after <= 60);  // half a second at 120 Hz
  // Not launched: it never rises more than a radius above where it rests (a launch at the
  // penetration speed 0.9 * 120 m/s would fly to the box's ceiling).
  auto p = body_position(*w);
  CHECK(p[1] == Approx(-0.6).margin(0.01));
  CHECK(highest < -0.6 + 0.5);
}

TEST_CASE("a fast ball does not tunnel through scene geometry thinner than its radius", "[physics]") {
  // A wall 0.1 thick at x = 0 (radius 0.5), no gravity, the ball fired at it at 8 and at 30 m/s
  // (a space-bar impulse gives at most about 7).
  const std::string wall = R"({"op": "box", "half_size": [0.05, 3, 3]})";
  for (double speed : {8.0, 30.0}) {
    INFO("speed " << speed);
    auto w = World::create(test::scene_from(body_over(wall, "[-2, 1, 0]", true, 0.5, R"(, "gravity": [0, 0, 0])")), 1);
    REQUIRE(w->body_count() == 1);
    w->set_body_velocity(0, {speed, 0, 0});
    double largest_x = -1e9;
    for (int i = 0; i < 240; ++i) {
      w->step();
      largest_x = std::max(largest_x, body_position(*w)[0]);
    }
    CHECK(largest_x < -0.05);  // never past the wall's near face
    CHECK(w->reset_count() == 0);
    // The control: without the switch the wall is air and the same shot goes through it.
    auto air = World::create(test::scene_from(body_over(wall, "[-2, 1, 0]", false, 0.5, R"(, "gravity": [0, 0, 0])")), 1);
    air->set_body_velocity(0, {speed, 0, 0});
    double air_x = -1e9;
    for (int i = 0; i < 240; ++i) {
      air->step();
      air_x = std::max(air_x, body_position(*air)[0]);
    }
    CHECK(air_x > 1.0);
  }
}

TEST_CASE("collision with the scene is deterministic", "[physics]") {
  Scene s = test::scene_from(test::read_text(test::source_dir() + "/examples/marble_bowl.json"));
  auto run = [&](std::uint64_t seed) {
    auto w = World::create(s, seed);
    w->run_steps(900, 300);
    return std::make_pair(w->state_json(), w->total_scene_queries());
  };
  auto a = run(4), b = run(4), c = run(5);
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
  CHECK(a.first != c.first);
  CHECK(a.second > 900);  // the marbles near the bowl are queried every step
}

TEST_CASE("sdfc simulate --stats reports the scene queries per step", "[physics][cli]") {
  std::string scene = test::source_dir() + "/examples/marble_bowl.json";
  auto r = test::run_sdfc("simulate " + scene + " --steps 120 --stats");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("scene queries") != std::string::npos);
  auto plain = test::run_sdfc("simulate " + test::source_dir() + "/examples/bouncy_balls.json --steps 10 --stats");
  CHECK(plain.err.find("no collision with the scene") != std::string::npos);
  CHECK(test::run_sdfc("simulate " + scene + " --steps 120").out == r.out);  // --stats changes nothing else
}

TEST_CASE("the geometry bodies collide with follows the params' values") {
  // The floor's height is a param, as a slider would move it: set to -2, the ball rests on -2.
  const std::string floor = R"({"op": "plane", "normal": [0, 1, 0], "offset": {"param": "h"}})";
  std::string text = body_over(floor, "[0, 2, 0]", true);
  text.replace(text.find("\"params\": {"), 11, R"("params": {"h": {"type": "float", "default": -1.1, "min": -3, "max": 0}, )");
  Scene s = test::scene_from(text);
  auto w = World::create(s, 1);
  std::vector<std::vector<double>> values(s.params.size());
  for (std::size_t i = 0; i < s.params.size(); ++i)
    if (s.params[i].name == "h") values[i] = {-2.0};
  w->set_param_values(values);
  for (int i = 0; i < 1200; ++i) w->step();
  CHECK(body_position(*w)[1] == Approx(-2.0 + 0.5).margin(0.01));  // the tolerance of the resting test above
  // Back at its default the floor is at -1.1 again, and the ball is pushed up onto it.
  for (auto& v : values) v.clear();
  w->set_param_values(values);
  for (int i = 0; i < 1200; ++i) w->step();
  CHECK(body_position(*w)[1] == Approx(-1.1 + 0.5).margin(0.01));
}

// ---- A patch for each surface (issue 26) ----

namespace {

using V3 = physics::Vec3d;
double dot3(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
std::string num(double d) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
std::string json_vec(const V3& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

// Planes through `corner` with these outward normals, as one union: a V-groove (two) or a corner
// (three). The plane node normalizes its normal; these are unit already.
std::string planes_through(const V3& corner, const std::vector<V3>& normals) {
  std::string s = R"({"op": "union", "children": [)";
  for (std::size_t i = 0; i < normals.size(); ++i)
    s += std::string(i ? ", " : "") + R"({"op": "plane", "normal": )" + json_vec(normals[i]) +
         R"(, "offset": )" + num(dot3(normals[i], corner)) + "}";
  return s + "]}";
}

struct RestRun {
  double deepest = 0;         // the most the ball ever went into any face, radius less its distance
  double nearest_side = 1e9;  // the centre's least signed distance to any face (< 0: the other side)
  double jitter = 0;          // the largest extent of the centre, per axis, over the last 8,000 steps
  V3 end{};
  int patches = 0, touching = 0, resets = 0;
};

// The ball (radius 0.5) started 0.02 off its rest spot `rest`, pressed in by `gravity`, 10,000 steps.
RestRun rest_in(const V3& corner, const std::vector<V3>& normals, const V3& rest, const V3& gravity) {
  const double r = 0.5;
  V3 start{rest[0], rest[1] + 0.02, rest[2]};
  auto w = World::create(test::scene_from(body_over(planes_through(corner, normals), json_vec(start), true, r,
                                                    R"(, "gravity": )" + json_vec(gravity))),
                         1);
  RestRun out;
  V3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (int i = 0; i < 10000; ++i) {
    w->step();
    V3 p = body_position(*w);
    for (const V3& n : normals) {
      double d = dot3(n, p) - dot3(n, corner);
      out.deepest = std::max(out.deepest, r - d);
      out.nearest_side = std::min(out.nearest_side, d);
    }
    if (i >= 2000)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
  }
  for (int a = 0; a < 3; ++a) out.jitter = std::max(out.jitter, hi[a] - lo[a]);
  out.end = body_position(*w);
  out.patches = w->scene_patches();
  out.touching = w->scene_patch_contacts();
  out.resets = w->reset_count();
  return out;
}

}  // namespace

// Tolerances for both rest tests below (radius 0.5, time step 1/120 s). Depth 1e-3: resting on a
// patch, Bullet holds the ball within float rounding of the face (measured 7e-8 in the groove, 1.3e-7
// in the corner, 2e-8 on one plane), while one step's fall into a face that is air to Bullet that
// step is about g h^2 = 6.8e-4 and grows over the steps it slides (with one patch a step, the nearer
// face only: measured 1.6e-3 in the groove and 2.1e-3 in the corner). Jitter 1e-4 over the last
// 8,000 steps: measured 6.3e-6 (groove, a slow creep along it) and 1.5e-7 (corner); with one patch
// the next step's patch pushes the ball back out of the other face, over and over (measured 6.3e-4
// and 1.1e-3).
TEST_CASE("a ball resting in a V-groove touches both faces for 10000 steps", "[physics]") {
  // Faces 50 and 60 degrees from level, an opening of 70 degrees, the groove along z through (0, -1, 0).
  const double a = 50 * M_PI / 180, b = 60 * M_PI / 180;
  const V3 corner{0, -1, 0}, na{std::sin(a), std::cos(a), 0}, nb{-std::sin(b), std::cos(b), 0};
  // At rest the centre is r from both planes: solve na . (c - k) = nb . (c - k) = r in x and y.
  const double r = 0.5, det = na[0] * nb[1] - na[1] * nb[0];
  const V3 rest{corner[0] + r * (nb[1] - na[1]) / det, corner[1] + r * (na[0] - nb[0]) / det, 0};
  RestRun run = rest_in(corner, {na, nb}, rest, {0, -9.81, 0});
  INFO("deepest " << run.deepest << ", nearest side " << run.nearest_side << ", jitter " << run.jitter << ", end "
                  << run.end[0] << " " << run.end[1] << " " << run.end[2]);
  CHECK(run.deepest < 1e-3);
  CHECK(run.nearest_side > 0);  // never on the other side of either face
  CHECK(run.jitter < 1e-4);
  CHECK(std::abs(run.end[0] - rest[0]) < 0.01);
  CHECK(std::abs(run.end[1] - rest[1]) < 0.01);
  CHECK(run.patches == 2);
  CHECK(run.touching == 2);
  CHECK(run.resets == 0);
}

TEST_CASE("a ball resting in a box corner touches all three faces for 10000 steps", "[physics]") {
  // Three orthogonal faces turned 30 degrees about y (no face on an axis), gravity into the corner.
  const double t = 30 * M_PI / 180;
  const V3 corner{0.3, -1, -0.2}, n1{0, 1, 0}, n2{std::cos(t), 0, std::sin(t)}, n3{-std::sin(t), 0, std::cos(t)};
  const double r = 0.5;
  V3 rest, g;
  for (int k = 0; k < 3; ++k) {
    rest[k] = corner[k] + r * (n1[k] + n2[k] + n3[k]);
    g[k] = -9.81 * (n1[k] + n2[k] + n3[k]) / std::sqrt(3.0);
  }
  RestRun run = rest_in(corner, {n1, n2, n3}, rest, g);
  INFO("deepest " << run.deepest << ", nearest side " << run.nearest_side << ", jitter " << run.jitter);
  CHECK(run.deepest < 1e-3);
  CHECK(run.nearest_side > 0);
  CHECK(run.jitter < 1e-4);
  for (int k = 0; k < 3; ++k) CHECK(std::abs(run.end[k] - rest[k]) < 0.01);
  CHECK(run.patches == 3);
  CHECK(run.touching == 3);
  CHECK(run.resets == 0);
}

TEST_CASE("a ball on the floor beside a low block's edge is not pushed by it", "[physics]") {
  // The floor at y = -1.1, a block beyond x = 1 whose top is 0.4 above it; the ball (radius 0.5) at
  // rest on the floor 0.059 from the block's top edge. The probe above the ball sees that edge, with
  // a normal tilted 27 degrees: its plane is 0.34 from the centre, nearer than the floor (0.5), so it
  // is refused. Taken, its patch would stand in the air beside the edge and push the ball away.
  const std::string block = R"({"op": "translate", "offset": [3, -2.7, 0], "child": {"op": "box", "half_size": [2, 2, 3]}})";
  const std::string ground = R"({"op": "union", "children": [)" + std::string(kFloor) + ", " + block + "]}";
  auto w = World::create(test::scene_from(body_over(ground, "[0.45, -0.6, 0]", true)), 1);
  int most = 0;
  for (int i = 0; i < 600; ++i) {
    w->step();
    most = std::max(most, w->scene_patches());
  }
  CHECK(most == 1);
  CHECK(body_position(*w)[0] == Approx(0.45).margin(1e-3));
  CHECK(body_position(*w)[1] == Approx(-0.6).margin(0.01));
  CHECK(w->total_scene_probes() >= 600);  // the probe above the ball looked every step
  CHECK(w->reset_count() == 0);
}

// ---- The obstacle at the simulated time (issue 26) ----

namespace {

// A floor whose height h is animated: bounce from -2 towards 0 at 0.25 m/s (at t = 4 s it is -1).
std::string rising_floor_scene(const std::string& start) {
  const std::string floor = R"({"op": "plane", "normal": [0, 1, 0], "offset": {"param": "h"}})";
  std::string text = body_over(floor, start, true);
  text.replace(text.find("\"params\": {"), 11,
               R"("params": {"h": {"type": "float", "default": -2, "min": -2, "max": 0, "animate": {"rate": 0.25, "mode": "bounce"}}, )");
  return text;
}

double floor_at(const Scene& s, double t) { return s.params[static_cast<std::size_t>(s.find_param("h"))].value_at(t); }

}  // namespace

// Tolerance 0.02: the resting slop of 0.01 (above) plus the floor's rise in one step (2.1 mm) that a
// patch placed at the step's start trails by; where the ball would be on the floor as it was at t = 0
// is 1 below, and on the floor at t = 0 (the old behaviour) 0.5 below.
TEST_CASE("an animated floor is collided with where it is at the simulated time", "[physics]") {
  Scene s = test::scene_from(rising_floor_scene("[0, 1, 0]"));
  auto w = World::create(s, 1);
  for (int i = 0; i < 480; ++i) w->step();  // to t = 4.0 s (time step 1/120)
  const double t = w->simulated_time();
  CHECK(w->scene_time() == t);
  REQUIRE(floor_at(s, t) == Approx(-1.0).margin(1e-3));
  CHECK(body_position(*w)[1] == Approx(floor_at(s, t) + 0.5).margin(0.02));
  // sdfc simulate steps the same world: the body ends on the floor where it is at 4 s.
  std::filesystem::path dir = std::filesystem::path(SDFC_BINARY).parent_path() / "physics-test";  // the build tree
  std::filesystem::create_directories(dir);
  std::string path = (dir / "rising-floor.json").string();
  std::ofstream(path) << rising_floor_scene("[0, 1, 0]");
  auto sim = test::run_sdfc("simulate " + path + " --steps 480");
  REQUIRE(sim.exit_code == 0);
  auto j = nlohmann::json::parse(sim.out);
  CHECK(j["bodies"][0]["position"][1].get<double>() == Approx(floor_at(s, t) + 0.5).margin(0.02));
}

TEST_CASE("the viewer's clock sets the time the obstacle is collided at", "[physics]") {
  // The viewer's clock runs on where physics drops time and after a reload's new world: set_time
  // puts the world's clock there, and the steps go on from it.
  Scene s = test::scene_from(rising_floor_scene("[0, 1, 0]"));
  auto w = World::create(s, 1);
  w->set_time(2.0);
  for (int i = 0; i < 480; ++i) w->step();
  CHECK(w->scene_time() == Approx(6.0).margin(1e-9));
  CHECK(body_position(*w)[1] == Approx(floor_at(s, 6.0) + 0.5).margin(0.02));  // -0.5 + 0.5, not -1 + 0.5
}

TEST_CASE("an animation the static geometry does not read rebuilds nothing", "[physics]") {
  // The animated param sizes the body's own sphere, which is not an obstacle; the rising floor's is read.
  std::string text = body_over(kFloor, "[0, 1, 0]", true);
  text.replace(text.find("\"params\": {"), 11,
               R"("params": {"size": {"type": "float", "default": 0.5, "min": 0.1, "max": 1, "animate": {"rate": 1}}, )");
  const std::string own_sphere = R"("op": "sphere", "radius": 0.500000})";
  REQUIRE(text.find(own_sphere) != std::string::npos);
  text.replace(text.find(own_sphere), own_sphere.size(), R"("op": "sphere", "radius": {"param": "size"}})");
  Scene own = test::scene_from(text);
  CHECK_FALSE(physics::SceneCollider(own, {own.physics_settings.bodies[0].param}).animated());
  Scene rising = test::scene_from(rising_floor_scene("[0, 1, 0]"));
  CHECK(physics::SceneCollider(rising, {rising.physics_settings.bodies[0].param}).animated());
}

// Each body's patch list is kept by pointer while the world collides them with the scene: a world
// of 64 balls once moved the lists of earlier balls as it grew them (a crash in sdfc bench's physics
// section, and a heap use after free that the sanitized suite reports).
TEST_CASE("a bowl of 64 balls collides with the scene for 200 steps", "[physics]") {
  nlohmann::json doc = nlohmann::json::parse(test::read_text(test::source_dir() + "/examples/marble_bowl.json"));
  doc["params"]["marbles"]["max_count"] = 64;
  doc["physics"]["balls"]["count"] = 64;
  doc["physics"]["collide_with_scene"] = true;
  auto w = World::create(test::scene_from(doc.dump()), 1);
  REQUIRE(w);
  w->run_steps(200, 0);
  const std::vector<double> p = w->positions_doubles();
  REQUIRE(p.size() >= 3 * 64);
  for (double v : p) CHECK(std::isfinite(v));
  CHECK(w->total_scene_queries() > 0);
  CHECK(w->steps_taken() == 200);  // (64 marbles overflow the bowl: some leave it and are reset, as before)
}
